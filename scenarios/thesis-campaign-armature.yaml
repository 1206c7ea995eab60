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
  - {file: sim-pd-15N.yaml, set: [name=sim-pd-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-pd-30N.yaml, set: [name=sim-pd-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-adaptive-15N.yaml, set: [name=sim-adaptive-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-adaptive-30N.yaml, set: [name=sim-adaptive-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-adaptive-50N.yaml, set: [name=sim-adaptive-50N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-adaptive-50N-kdmax30.yaml, set: [name=sim-adaptive-50N-kdmax30-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-pd-15N.yaml, set: [name=sim-elbow-pd-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-pd-30N.yaml, set: [name=sim-elbow-pd-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-adaptive-15N.yaml, set: [name=sim-elbow-adaptive-15N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-adaptive-30N.yaml, set: [name=sim-elbow-adaptive-30N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-adaptive-50N.yaml, set: [name=sim-elbow-adaptive-50N-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: sim-elbow-adaptive-50N-kdmax30.yaml, set: [name=sim-elbow-adaptive-50N-kdmax30-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: hw-pd-gradual.yaml, set: [name=hw-pd-gradual-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: hw-adaptive-gradual.yaml, set: [name=hw-adaptive-gradual-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
  - {file: hw-adaptive-sudden.yaml, set: [name=hw-adaptive-sudden-armature, model.srdf=model/talos/talos_right_arm.srdf, "expect={}"]}
thresholds:
  integrator_agreement: {tolerance_rad: 1.0e-4}
