# The thesis's adaptive law (chapter 6: K_p0 = 10, K_d0 = 6, K_dmax = 20, L_lim = 0.8 J,
# α = 10, β = 0.6, 1 kHz) over every push a person might make in the range the thesis tried and
# beyond: 5–50 N at any of the links 3–7, tangent to the shoulder joint the thesis pushed
# (arm_right_2_joint), within 5 cm of each link's origin, starting at 1–4 s and lasting 0.1–2 s,
# from the thesis's start pose. 48 runs and 16 search evaluations take about 30 s on 2 cores.
# `ecpd falsify scenarios/falsify-thesis.yaml` (what it finds: docs/thesis-comparison.md).
name: falsify-thesis
base: sim-adaptive-30N.yaml
class:
  magnitude: [5, 50]
  onset: [1.0, 4.0]
  duration: [0.1, 2.0]
  profile: step
  link: [arm_right_3_link, arm_right_4_link, arm_right_5_link, arm_right_6_link, arm_right_7_link]
  point: {min: [-0.05, -0.05, -0.05], max: [0.05, 0.05, 0.05]}   # m, about each link's origin (arm_right_3_link's lies on the shoulder axis: its tangent is undefined there)
  direction: {tangent_of: [arm_right_2_joint]}
requirements: [energy]
sampling: {design: sobol, runs: 48, seed: 1}
search: {evaluations: 16, starts: 2}
confidence: 0.95
