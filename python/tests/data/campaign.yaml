# The Python tests' campaign: two short runs of the continuous-time law on the bundled arm.
name: py-campaign
scenarios:
  - short.yaml
  - name: py-short-pd
    role: baseline
    controller: {type: pd, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, stability: none, energy_feedback: consistent}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: -30, start: 0.2, end: 0.7}
    duration: 1.2
    integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
