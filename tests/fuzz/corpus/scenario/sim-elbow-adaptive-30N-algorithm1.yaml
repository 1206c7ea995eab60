# Thesis 6.1.5 at the elbow with the thesis's own stability enforcement (Algorithm 1, η = 1)
# instead of the robot code's rule: what line 8 does when s < 0 (the report's findings).
name: sim-elbow-adaptive-30N-algorithm1
role: subject
expect: {energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}   # what ecpd finds as written
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6,
             stability: thesis, eta: 1.0}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
