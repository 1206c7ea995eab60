# Thesis 6.3.2: adaptive, 50 N, kd_max 20 (thesis: fails to hold the limit).
# Force at arm_right_4_link's frame origin, the elbow (0.27 m lever; fits the thesis's PD deflections better), tangent to arm_right_2_joint (its positive direction), from t = 1 s.
# The thesis does not give the push duration: 2 s here.
name: sim-elbow-adaptive-50N
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  energy_bound:
    status: fail
    why: "kd_max 20 does not hold a 50 N push, as the thesis reports (6.3.2); as written the wrist limit cycle adds to it (peak L 3.54 J, 0.72 s over) (docs/thesis-comparison.md)."
  stability_condition:
    status: fail
    why: "b > a on about half of the 1 kHz ticks (43–51 % measured): the thesis's kd0 = 6 is beyond this model's sampled-data stability bound at arm_right_5_joint (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2), and the wrist's ±3 N·m limit cycle at 500 Hz alternates the sign of the gains' change (docs/thesis-comparison.md, 'Two properties of the model')."
  convergence:
    status: fail
    why: "At the band's edge: arm_right_2_joint ends 0.02005 rad from its reference against a 0.02 rad band (2 % of |q_ref| = 1 rad), 0.3 % outside; with cvode-bdf the same chaotic run ends 0.01977 rad away and settles at 7.84 s. Which side it falls is the integration's noise (integrator_agreement fails here)."
  integrator_agreement:
    status: fail
    why: "The as-written 1 kHz run is chaotic: the thesis's kd0 = 6 is beyond this model's sampled-data stability bound at arm_right_5_joint (kd·dt·λmax(M⁻¹) = 6·0.001·527 ≈ 3.2 > 2), and the wrist's ±3 N·m limit cycle lets two integrations part by more than 1e-4 rad (docs/thesis-comparison.md)."
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 50, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: arkode-erk, rtol: 1.0e-8, atol: 1.0e-10}
