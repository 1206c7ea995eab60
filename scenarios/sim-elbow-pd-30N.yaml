# Thesis 6.1.4: PD baseline, 30 N (thesis: crosses 0.8 J, U up to 1.417 J).
# Force at arm_right_4_link's frame origin, the elbow (0.27 m lever; fits the thesis's PD deflections better), tangent to arm_right_2_joint (its positive direction), from t = 1 s.
# The thesis does not give the push duration: 2 s here.
name: sim-elbow-pd-30N
role: baseline
controller: {type: pd, kp0: 10, kd0: 6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: arkode-erk, rtol: 1.0e-8, atol: 1.0e-10}
