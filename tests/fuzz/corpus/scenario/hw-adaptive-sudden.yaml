# Thesis 6.2.4: adaptive, large sudden push (thesis: kinetic energy crosses the limit within 0.3 s).
# Hardware-like: a person pushed link 1 against joint 1; here a force at the point of
# arm_right_1_link where arm_right_2_joint sits (0.137 m from joint 1's axis), tangent to
# arm_right_1_joint, negative direction. Magnitude and timing are estimates (the thesis gives
# neither); URDF friction on.
name: hw-adaptive-sudden
role: subject
expect: {energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}   # what ecpd finds as written (docs/thesis-comparison.md)
controller: {type: adaptive, kp0: 5, kd0: 0, kd_max: 0.5, energy_limit: 0.15, alpha: 3, beta: 0.13}
initial: {q: [-0.25, 0, 0, 0, 0, 0, 0]}
model: {joint_friction: urdf}
disturbances:
  - {type: force, link: arm_right_1_link, point: [0.00493, -0.1365, 0.04673], direction: {tangent_of: arm_right_1_joint},
     magnitude: -30, start: 2.8, end: 3.2, profile: step, rise: 0.05}
duration: 12.0
settle: {joint: arm_right_1_joint, band: 0.05, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
