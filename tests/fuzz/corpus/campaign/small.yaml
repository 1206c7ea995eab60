name: fuzz-campaign
scenarios:
  - sim-pd-15N.yaml
  - name: inline-probe
    role: baseline
    expect: {energy_bound: {status: fail, why: "a probe for the fuzzer"}, convergence: pass}
    why: "the one-word form with a top-level reason"
    model: {joint_friction: urdf, mass_scale: 1.05}
    controller: {type: adaptive, rate_hz: 0, kp0: [10, 10, 10, 10, 10, 10, 10], kd_max: 30}
    initial: {q: [0, -1, 0, 0, 0, 0, 0], qd: 0}
    reference: {steps: [{t: 0.5, q: [0, -0.9, 0, 0, 0, 0, 0]}]}
    disturbances:
      - {link: arm_right_4_link, point: [0, 0, 0.1], direction: [0, 1, 0], magnitude: -20, start: 0.1, end: 0.3, profile: pulse}
    duration: 1.0
    settle: {joint: arm_right_2_joint, band: 0.05, relative_to: deflection}
    integrator: {method: cvode-adams, rtol: 1.0e-6, atol: 1.0e-8}
thresholds:
  integrator_agreement: {tolerance_rad: 1.0e-3}
claims:
  - claim: "the energy stays under the limit"
    scenario: inline-probe
    quantity: peak_energy_J
    below: 0.8
    thesis: 0.7
    why: "a probe"
