# The bundled verification campaign: the thesis's chapter 6 experiments on the bundled TALOS
# arm, as written (force at arm_right_5_link) and at the elbow, each elbow experiment also in the
# proof's idealisation (continuous-time law, no effort limits), the PD runs as baselines, the
# hardware-like runs, and two probes of the law itself (Algorithm 1; a reference step). Each
# scenario's `expect` records what ecpd finds, each entry with its reason (`why`, measured in
# docs/thesis-comparison.md), so the regression verdict says whether anything changed and the
# report lists the recorded failures as accepted deviations beside the requirements verdict. The as-written 1 kHz runs are chaotic (the wrist's
# sampled-data limit cycle; integrator_agreement fails on them): their marginal properties
# (convergence, a single tick of stability_condition) can flip with any change to how they are
# integrated, even one that leaves the continuous-time runs as they were to 1e-9 rad.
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
  - ideal-elbow-pd-15N.yaml
  - ideal-elbow-pd-30N.yaml
  - ideal-elbow-adaptive-15N.yaml
  - ideal-elbow-adaptive-30N.yaml
  - ideal-elbow-adaptive-50N.yaml
  - ideal-elbow-adaptive-50N-kdmax30.yaml
  - sim-elbow-adaptive-30N-algorithm1.yaml
  - sim-adaptive-reference-step.yaml
  - hw-pd-gradual.yaml
  - hw-adaptive-gradual.yaml
  - hw-adaptive-sudden.yaml
thresholds:
  integrator_agreement: {tolerance_rad: 1.0e-4}

# The thesis's claims (chapter 6), each checked on ecpd's run: `holds` is computed from the
# run's number; a claim with a thesis figure is held to ±20 % of it (a band, because the Gazebo
# set-up is not fully specified); `why` is the explanation measured in docs/thesis-comparison.md.
claims:
  - {claim: "PD at 30 N crosses the 0.8 J limit (6.1.2: U up to 1.417 J)", scenario: sim-elbow-pd-30N,
     quantity: peak_energy_J, above: 0.8, thesis: 1.417}
  - {claim: "PD at 30 N crosses the 0.8 J limit (6.1.2), proof's idealisation", scenario: ideal-elbow-pd-30N,
     quantity: peak_energy_J, above: 0.8, thesis: 1.417}
  - {claim: "PD at 15 N deflects arm_right_2_joint by 0.127 rad (6.1.1)", scenario: ideal-elbow-pd-15N,
     quantity: deflection_rad, within: [0.1016, 0.1524], thesis: 0.127,
     why: "The static deflection is F·lever/kp: 0.127 rad needs a lever under 0.1 m, nearer the shoulder than any link origin the thesis names; at the elbow (0.27 m) it is 0.39 rad."}
  - {claim: "PD at 15 N settles in 1.06 s (6.1.1)", scenario: ideal-elbow-pd-15N,
     quantity: settle_time_s, within: [0.848, 1.272], thesis: 1.06}
  - {claim: "PD at 30 N settles in 1.67 s (6.1.2)", scenario: ideal-elbow-pd-30N,
     quantity: settle_time_s, within: [1.336, 2.004], thesis: 1.67}
  - {claim: "The adaptive law keeps a 15 N push under 0.8 J (6.1.4)", scenario: ideal-elbow-adaptive-15N,
     quantity: peak_energy_J, below: 0.8}
  - {claim: "The adaptive law keeps a 15 N push under 0.8 J (6.1.4), as written at the elbow", scenario: sim-elbow-adaptive-15N,
     quantity: peak_energy_J, below: 0.8}
  - {claim: "The adaptive law keeps a 15 N push under 0.8 J (6.1.4), as written at link 5", scenario: sim-adaptive-15N,
     quantity: peak_energy_J, below: 0.8,
     why: "At 1 kHz the thesis's kd0 = 6 is beyond the sampled-data stability bound of arm_right_5_joint (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2): a ±3 N·m wrist limit cycle adds kinetic energy, and G₂ = 23.2 N·m at the start pose exceeds the 22.3 N·m effort limit (the arm sags)."}
  - {claim: "The adaptive law keeps a 30 N push under 0.8 J (6.1.5)", scenario: ideal-elbow-adaptive-30N,
     quantity: peak_energy_J, below: 0.8}
  - {claim: "The adaptive law keeps a 30 N push under 0.8 J (6.1.5), as written at the elbow", scenario: sim-elbow-adaptive-30N,
     quantity: peak_energy_J, below: 0.8,
     why: "The wrist limit cycle of the 1 kHz loop and the sag under the effort limits (see the 15 N claim at link 5)."}
  - {claim: "At 15 N the adaptive law deflects about 1 rad (6.1.4)", scenario: ideal-elbow-adaptive-15N,
     quantity: deflection_rad, within: [0.8, 1.2], thesis: 1.0}
  - {claim: "The adaptive law settles a 15 N push in 3.14 s (6.1.4)", scenario: ideal-elbow-adaptive-15N,
     quantity: settle_time_s, within: [2.512, 3.768], thesis: 3.14}
  - {claim: "The adaptive law settles a 30 N push in 3.31 s (6.1.5)", scenario: ideal-elbow-adaptive-30N,
     quantity: settle_time_s, within: [2.648, 3.972], thesis: 3.31,
     why: "ecpd's arm returns faster; the thesis's push duration and Gazebo's joint damping are not given, and the recovery time depends on both."}
  - {claim: "At 50 N, kd_max 20 does not hold the limit (6.3.2)", scenario: ideal-elbow-adaptive-50N,
     quantity: peak_energy_J, above: 0.8}
  - {claim: "At 50 N, kd_max 30 holds the limit (6.3.2)", scenario: ideal-elbow-adaptive-50N-kdmax30,
     quantity: peak_energy_J, below: 0.8,
     why: "kd_max 30 shortens the excess (0.17 s against 0.28 s over) but the energy still crosses, near the end of the push as the arm stops against arm_right_2_joint's limit; the thesis's Gazebo stop and damping are not specified."}
  - {claim: "Hardware: PD crosses 0.15 J under a gradual push (6.2)", scenario: hw-pd-gradual,
     quantity: peak_energy_J, above: 0.15}
  - {claim: "Hardware: the adaptive law keeps a gradual push under 0.15 J (6.2)", scenario: hw-adaptive-gradual,
     quantity: peak_energy_J, below: 0.15}
  - {claim: "Hardware: a sudden push puts kinetic energy above 0.15 J (6.2)", scenario: hw-adaptive-sudden,
     quantity: peak_energy_J, above: 0.15}
