# The Python tests' tuning: β alone on short.yaml, two Ipopt iterations (the comparison needs
# the same result from both front ends, not a converged one); validated on a 20 N push.
name: py-tune
training: [short.yaml]
validation:
  - name: py-short-20N
    controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: -20, start: 0.2, end: 0.7}
    duration: 1.2
    integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
parameters:
  beta: {lower: 0.05, upper: 0.76}
limits: {max_iterations: 2, max_wall_s: 300}
