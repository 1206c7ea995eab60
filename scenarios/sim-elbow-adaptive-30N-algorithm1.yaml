# Thesis 6.1.5 at the elbow with the thesis's own stability enforcement (Algorithm 1, η = 1)
# instead of the robot code's rule: what line 8 does when s < 0 (the report's findings).
name: sim-elbow-adaptive-30N-algorithm1
role: subject
expect:   # what ecpd finds, each with its reason (the report lists them as accepted deviations)
  energy_bound:
    status: fail
    why: "Algorithm 1 with s < 0 (on most ticks here): line 8 raises the gains where the law lowers them, by up to 1e5 N·m/rad in one tick, and U reaches 2e7 J; the thesis presents line 8 for 0 < s ≤ 1 (docs/thesis-comparison.md, 'Algorithm 1 when s < 0')."
  convergence:
    status: fail
    why: "The gains run away (K_p up to 1e5 N·m/rad in a tick): the arm never returns into the 2 % band (docs/thesis-comparison.md)."
  integrator_agreement:
    status: fail
    why: "With the gains running away (up to 1e5 N·m/rad in a tick) the run is stiff and chaotic: rk4 and cvode-bdf part by up to 5 rad (docs/thesis-comparison.md)."
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6,
             stability: thesis, eta: 1.0}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_4_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02, relative_to: reference}
integrator: {method: arkode-erk, rtol: 1.0e-8, atol: 1.0e-10}
