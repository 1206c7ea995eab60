# Tuning example: α, β and kd_max of the thesis's simulation law (start: its values, α 10,
# β 0.6, kd_max 20, the training files' own) tuned so that the energy stays under 0.8 J on a 30 N
# and a 50 N push at the elbow, settling as fast as it can; then verified on two pushes the
# optimizer never saw. `ecpd tune scenarios/tune-thesis.yaml` (CONTRACT.md).
name: tune-thesis
training: [tune/train-30N.yaml, tune/train-50N.yaml]
validation: [tune/validate-40N.yaml, tune/validate-20N-ramp.yaml]
parameters:
  alpha: {lower: 1.5, upper: 40}
  beta: {lower: 0.05, upper: 0.76}
  kd_max: {lower: 0, upper: 60}
# Terms normalised at the start point: the settle surrogate ∫(t − t_end) q_e² dt, and the
# excess over L_lim where the feasibility check says the limit is out of reach.
objective: {settle: 1, compliance: 0, peak_torque: 0, excess: 10}
constraints: {energy: true}
smooth_max_sharpness: 1000
limits: {max_iterations: 40, max_wall_s: 110}
