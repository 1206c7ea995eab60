# The thesis's as-written experiments (1 kHz, URDF effort limits) of thesis-campaign.yaml, each
# run again with the TALOS actuators' reflected rotor inertia: model/talos/talos_right_arm.srdf,
# example-robot-data's generic <rotor_params> (rotor inertia 1e-5 kg·m² × gear ratio 100² =
# 0.1 kg·m² per joint, one value for every joint; see the caveat in that file). Its own file so
# that the default campaign does not double: run it with
#   build/ecpd verify scenarios/thesis-campaign-armature.yaml --out out/verify-armature
# Each `expect` records what ecpd finds with the armature (docs/thesis-comparison.md, the
# armature column, says why).
name: thesis-campaign-armature
scenarios:
  - {file: sim-pd-15N.yaml, set: [name=sim-pd-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-pd-30N.yaml, set: [name=sim-pd-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-adaptive-15N.yaml, set: [name=sim-adaptive-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-adaptive-30N.yaml, set: [name=sim-adaptive-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-adaptive-50N.yaml, set: [name=sim-adaptive-50N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-adaptive-50N-kdmax30.yaml, set: [name=sim-adaptive-50N-kdmax30-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-elbow-pd-15N.yaml, set: [name=sim-elbow-pd-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, convergence: fail}"]}
  - {file: sim-elbow-pd-30N.yaml, set: [name=sim-elbow-pd-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-elbow-adaptive-15N.yaml, set: [name=sim-elbow-adaptive-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-elbow-adaptive-30N.yaml, set: [name=sim-elbow-adaptive-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-elbow-adaptive-50N.yaml, set: [name=sim-elbow-adaptive-50N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: sim-elbow-adaptive-50N-kdmax30.yaml, set: [name=sim-elbow-adaptive-50N-kdmax30-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, lyapunov_identity: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
  - {file: hw-pd-gradual.yaml, set: [name=hw-pd-gradual-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, convergence: fail}"]}
  - {file: hw-adaptive-gradual.yaml, set: [name=hw-adaptive-gradual-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={stability_condition: fail, convergence: fail}"]}
  - {file: hw-adaptive-sudden.yaml, set: [name=hw-adaptive-sudden-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={energy_bound: fail, stability_condition: fail, convergence: fail, integrator_agreement: fail}"]}
thresholds:
  integrator_agreement: {tolerance_rad: 1.0e-4}

# The thesis's claims on the as-written runs (thesis-campaign.yaml's list), checked again with
# the armature. `why`: docs/thesis-comparison.md, "With the actuators' armature".
claims:
  - {claim: "PD at 30 N crosses the 0.8 J limit (6.1.2: U up to 1.417 J), as written at the elbow, with armature",
     scenario: sim-elbow-pd-30N-armature, quantity: peak_energy_J, above: 0.8, thesis: 1.417}
  - {claim: "The adaptive law keeps a 15 N push under 0.8 J (6.1.4), as written at the elbow, with armature",
     scenario: sim-elbow-adaptive-15N-armature, quantity: peak_energy_J, below: 0.8}
  - {claim: "The adaptive law keeps a 15 N push under 0.8 J (6.1.4), as written at link 5, with armature",
     scenario: sim-adaptive-15N-armature, quantity: peak_energy_J, below: 0.8,
     why: "The wrist limit cycle is gone (kd·dt·λmax(M⁻¹) = 0.06 with the armature), but G₂ = 23.2 N·m at the start pose still exceeds the 22.3 N·m effort limit: the arm sags and the push drives it into arm_right_2_joint's stop. Without effort limits the same 1 kHz run peaks at 0.770 J."}
  - {claim: "The adaptive law keeps a 30 N push under 0.8 J (6.1.5), as written at the elbow, with armature",
     scenario: sim-elbow-adaptive-30N-armature, quantity: peak_energy_J, below: 0.8,
     why: "The effort limits, as at link 5 for 15 N: without them the same 1 kHz run with the armature peaks at 0.771 J."}
  - {claim: "Hardware: PD crosses 0.15 J under a gradual push (6.2), with armature", scenario: hw-pd-gradual-armature,
     quantity: peak_energy_J, above: 0.15}
  - {claim: "Hardware: the adaptive law keeps a gradual push under 0.15 J (6.2), with armature",
     scenario: hw-adaptive-gradual-armature, quantity: peak_energy_J, below: 0.15}
  - {claim: "Hardware: a sudden push puts kinetic energy above 0.15 J (6.2), with armature",
     scenario: hw-adaptive-sudden-armature, quantity: peak_energy_J, above: 0.15}
