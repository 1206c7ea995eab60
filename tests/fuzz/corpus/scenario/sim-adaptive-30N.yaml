# Thesis 6.1.5: adaptive, 30 N (thesis: under the limit, settles 3.31 s).
# Force at arm_right_5_link's frame origin, as the thesis writes (0.54 m lever about joint 2), tangent to arm_right_2_joint (its positive direction), from t = 1 s.
# The thesis does not give the push duration: 2 s here.
name: sim-adaptive-30N
role: subject
expect: {energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}   # what ecpd finds as written (docs/thesis-comparison.md)
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_5_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
