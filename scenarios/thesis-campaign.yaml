# The bundled verification campaign: the thesis's chapter 6 experiments on the bundled TALOS
# arm, as written (force at arm_right_5_link) and at the elbow, the PD runs as baselines, and
# the hardware-like runs. Each scenario's `expect` records what ecpd finds (see
# docs/thesis-comparison.md for why), so the verdict says whether anything changed.
name: thesis-campaign
scenarios:
  - sim-pd-15N.yaml
  - sim-pd-30N.yaml
  - sim-adaptive-15N.yaml
  - sim-adaptive-30N.yaml
  - sim-adaptive-50N.yaml
  - sim-adaptive-50N-kdmax30.yaml
  - sim-elbow-pd-15N.yaml
  - sim-elbow-pd-30N.yaml
  - sim-elbow-adaptive-15N.yaml
  - sim-elbow-adaptive-30N.yaml
  - sim-elbow-adaptive-50N.yaml
  - sim-elbow-adaptive-50N-kdmax30.yaml
  - hw-pd-gradual.yaml
  - hw-adaptive-gradual.yaml
  - hw-adaptive-sudden.yaml
thresholds:
  integrator_agreement: {tolerance_rad: 1.0e-4}
