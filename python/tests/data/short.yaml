# The Python tests' scenario: the continuous-time law on the bundled arm, a 30 N push at the
# elbow for 0.5 s, 1.2 s in all (the energy crosses nothing here; it only has to be the same).
name: py-short
controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
disturbances:
  - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: -30, start: 0.2, end: 0.7}
duration: 1.2
settle: {joint: arm_right_2_joint, band: 0.05, relative_to: deflection}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
