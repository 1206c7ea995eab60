# Thesis 6.2.3: PD baseline, gradual push (thesis: crosses 0.15 J at 6.02 s, peak torque 1.37 N·m).
# Hardware-like: a person pushed link 1 against joint 1; here a force at the point of
# arm_right_1_link where arm_right_2_joint sits (0.137 m from joint 1's axis), tangent to
# arm_right_1_joint, negative direction. Magnitude and timing are estimates (the thesis gives
# neither); URDF friction on.
name: hw-pd-gradual
role: baseline
controller: {type: pd, kp0: 5, kd0: 0, energy_limit: 0.15}   # the limit the baseline is measured against
initial: {q: [-0.25, 0, 0, 0, 0, 0, 0]}
model: {joint_friction: urdf}
disturbances:
  - {type: force, link: arm_right_1_link, point: [0.00493, -0.1365, 0.04673], direction: {tangent_of: arm_right_1_joint},
     magnitude: -18, start: 2.8, end: 6.3, profile: ramp}
duration: 12.0
settle: {joint: arm_right_1_joint, band: 0.05, relative_to: reference}
# cvode-bdf with the closed loop's analytic Jacobian of the friction and stops: the smoothed
# Coulomb friction's stiff mode (~5e4 1/s on the wrist) bounds arkode-erk's step; measured on
# this file, 0.60-0.68x (PD) and 0.82-0.88x (adaptive) arkode-erk's CPU time, 4.4x and 3.2x fewer
# right-hand sides (ARCHITECTURE.md, Performance).
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
