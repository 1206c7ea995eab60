# Tuning example, validation (never seen by the optimizer): a 20 N ramp over 2 s on the
# forearm (arm_right_5_link's origin) against the elbow, arm_right_4_joint.
name: validate-20N-ramp
role: subject
expect: {}
controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
disturbances:
  - {type: force, link: arm_right_5_link, point: [0, 0, 0], direction: {tangent_of: arm_right_4_joint},
     magnitude: 20, start: 1.0, end: 3.0, profile: ramp}
duration: 10.0
settle: {joint: arm_right_4_joint, band: 0.05, relative_to: deflection}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
