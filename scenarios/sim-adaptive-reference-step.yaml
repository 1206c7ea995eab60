# The thesis's simulation gains under a reference step instead of a push (no disturbance):
# arm_right_2_joint from -1 to -0.6 rad and arm_right_4_joint from 0 to -0.4 rad at t = 1 s.
# With energy_feedback: previous (the robot code) the energy the law sees (L_ctrl) lags the
# energy it holds (L) at the step: the report computes how far.
name: sim-adaptive-reference-step
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  stability_condition:
    status: fail
    why: "b > a on 31 % of the 1 kHz ticks: the thesis's kd0 = 6 is beyond the wrist's sampled-data stability bound (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2), whose limit cycle alternates the gains' change, and at the step the law sees L_ctrl = 1.54 J where the arm holds 0.02 J (docs/thesis-comparison.md)."
  integrator_agreement:
    status: fail
    why: "At 1 kHz with the thesis's kd0 = 6 the wrist is beyond its sampled-data stability bound (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2): two integrations part by more than 1e-4 rad (docs/thesis-comparison.md)."
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
reference:
  q: [0, -1, 0, 0, 0, 0, 0]
  steps: [{t: 1.0, q: [0, -0.6, 0, -0.4, 0, 0, 0]}]
duration: 4.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: arkode-erk, rtol: 1.0e-8, atol: 1.0e-10}
