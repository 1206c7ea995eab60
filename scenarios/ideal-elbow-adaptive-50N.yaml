# The proof's idealisation of sim-elbow-adaptive-50N.yaml: the continuous-time law (no sampling, so no
# zero-order hold) without effort limits, everything else as that file. It isolates the law
# itself from the 1 kHz sampling bound and the sag (docs/thesis-comparison.md).
name: ideal-elbow-adaptive-50N
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  energy_bound:
    status: fail
    why: "kd_max 20 does not hold a 50 N push, as the thesis reports (6.3.2): peak L 0.817 J, 0.28 s over, near the end of the push (docs/thesis-comparison.md)."
  convergence:
    status: fail
    why: "L is still over the limit as the push ends and the arm sits at arm_right_2_joint's upper limit: it does not settle into the 2 % band within the 8 s run (docs/thesis-comparison.md, table: settle never)."
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6, rate_hz: 0, torque_limits: none}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 50, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
