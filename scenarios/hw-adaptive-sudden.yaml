# Thesis 6.2.4: adaptive, large sudden push (thesis: kinetic energy crosses the limit within 0.3 s).
# Hardware-like: a person pushed link 1 against joint 1; here a force at the point of
# arm_right_1_link where arm_right_2_joint sits (0.137 m from joint 1's axis), tangent to
# arm_right_1_joint, negative direction. Magnitude and timing are estimates (the thesis gives
# neither); URDF friction on.
name: hw-adaptive-sudden
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  energy_bound:
    status: fail
    why: "As the thesis reports (6.2.4): the sudden push's kinetic energy crosses 0.15 J within 0.14 s of its onset (peak L 0.278 J, 0.12 s over) (docs/thesis-comparison.md)."
  stability_condition:
    status: fail
    why: "b > a on 27 % (gradual) to 41 % (sudden) of the 1 kHz ticks, by at most 0.38 W, with the hardware-like gains (kp0 5, kd_max 0.5) and the URDF's Coulomb friction: measured here, not explained further; the hardware-like runs are qualitative (docs/thesis-comparison.md)."
  convergence:
    status: fail
    why: "The URDF's Coulomb friction (1 N·m) against kp = 5 N·m/rad leaves a dead band of up to 0.2 rad, wider than the 5 % band (0.0125 rad): no hardware-like run settles; the thesis saw friction-driven wobble but settled in 4.3 s (docs/thesis-comparison.md)."
  integrator_agreement:
    status: fail
    why: "Inside the Coulomb friction's dead band (up to 0.2 rad against kp = 5 N·m/rad) where the arm comes to rest depends on small differences: rk4 and cvode-bdf end 0.01–0.05 rad apart, above the 1e-4 rad tolerance (docs/thesis-comparison.md)."
controller: {type: adaptive, kp0: 5, kd0: 0, kd_max: 0.5, energy_limit: 0.15, alpha: 3, beta: 0.13}
initial: {q: [-0.25, 0, 0, 0, 0, 0, 0]}
model: {joint_friction: urdf}
disturbances:
  - {type: force, link: arm_right_1_link, point: [0.00493, -0.1365, 0.04673], direction: {tangent_of: arm_right_1_joint},
     magnitude: -30, start: 2.8, end: 3.2, profile: step, rise: 0.05}
duration: 12.0
settle: {joint: arm_right_1_joint, band: 0.05, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
