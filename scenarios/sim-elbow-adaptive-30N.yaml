# Thesis 6.1.5: adaptive, 30 N (thesis: under the limit, settles 3.31 s).
# Force at arm_right_4_link's frame origin, the elbow (0.27 m lever; fits the thesis's PD deflections better), tangent to arm_right_2_joint (its positive direction), from t = 1 s.
# The thesis does not give the push duration: 2 s here.
name: sim-elbow-adaptive-30N
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  energy_bound:
    status: fail
    why: "As written the wrist limit cycle and the sag push L to 1.33 J, over 0.8 J for 0.88 s; the proof's idealisation stays under (0.767 J) (docs/thesis-comparison.md)."
  stability_condition:
    status: fail
    why: "b > a on about half of the 1 kHz ticks (43–51 % measured): the thesis's kd0 = 6 is beyond this model's sampled-data stability bound at arm_right_5_joint (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2), and the wrist's ±3 N·m limit cycle at 500 Hz alternates the sign of the gains' change (docs/thesis-comparison.md, 'Two properties of the model')."
  convergence:
    status: fail
    why: "The wrist's 1 kHz limit cycle and the sag under arm_right_2_joint's effort limit (G = 23.2 N·m needed at the start pose, 22.3 N·m allowed) keep arm_right_2_joint out of its 2 % band: it never settles (docs/thesis-comparison.md, table: settle never)."
  integrator_agreement:
    status: fail
    why: "The as-written 1 kHz run is chaotic: the thesis's kd0 = 6 is beyond this model's sampled-data stability bound at arm_right_5_joint (kd·dt·λmax(M⁻¹) = 6·0.001·527 ≈ 3.2 > 2), and the wrist's ±3 N·m limit cycle lets two integrations part by more than 1e-4 rad (docs/thesis-comparison.md)."
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: arkode-erk, rtol: 1.0e-8, atol: 1.0e-10}
