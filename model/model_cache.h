#pragma once
// Models built once and shared (issue 10): every scenario and thread that names the same URDF
// — the same path and the same bytes — with the same chain options gets the same parsed Chain,
// and with the same armature and mass scale the same immutable RobotModel. Each user then makes
// its own RobotWorkspace. Thread-safe; the same inputs give the same model whichever thread
// builds it first, so sharing cannot change a result.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "model/chain.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"

namespace ecpd::model {

// The chain of a URDF file (loadUrdfChain), parsed once per (path, content, options). The file
// is read at every call, so a file that changed is parsed again.
std::shared_ptr<const Chain> sharedChain(const std::string& urdf_path, const ChainOptions& options);

// What a model is built from beyond its URDF chain.
struct ModelVariant {
  Eigen::VectorXd armature;  // per joint, kg·m² (setArmature); empty: the URDF's, none
  double mass_scale = 1.0;  // every link's mass and inertia × this (a plant heavier than its model)
};

// The model of sharedChain(urdf_path, options) with `variant` applied, built once per variant.
// `field` names the armature in a message should it be refused.
std::shared_ptr<const RobotModel> sharedModel(const std::string& urdf_path,
                                              const ChainOptions& options,
                                              const ModelVariant& variant = {},
                                              const std::string& field = "model.armature");

// How many chains and models the caches hold and how many times each was built (for tests).
struct ModelCacheStatistics {
  long chains_parsed = 0, models_built = 0;
};
ModelCacheStatistics modelCacheStatistics();

}  // namespace ecpd::model
