# Tuning example (scenarios/tune-thesis.yaml), training: a 30 N step at the elbow
# (arm_right_4_link's origin) against arm_right_2_joint, from a start pose away from the joint
# limits. The proof's case (continuous-time law; the thesis's gains at 1 kHz are beyond this
# model's sampled-data stability bound, docs/thesis-comparison.md), with the URDF effort limits.
name: train-30N
role: subject
expect: {}
controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: -30, start: 1.0, end: 3.0, profile: step}
duration: 10.0
settle: {joint: arm_right_2_joint, band: 0.05, relative_to: deflection}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
