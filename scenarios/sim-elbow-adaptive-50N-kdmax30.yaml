# Thesis 6.3.2: adaptive, 50 N, kd_max 30 (thesis: holds the limit).
# Force at arm_right_4_link's frame origin, the elbow (0.27 m lever; fits the thesis's PD deflections better), tangent to arm_right_2_joint (its positive direction), from t = 1 s.
# The thesis does not give the push duration: 2 s here.
name: sim-elbow-adaptive-50N-kdmax30
role: subject
expect: {energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}   # what ecpd finds as written (docs/thesis-comparison.md)
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 30, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 50, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
