#pragma once
// URDF → Chain, through urdfdom, with every number validated (urdfdom accepts NaN and inf
// silently, and reports what it does reject as several console lines of its own).
#include <Eigen/Core>
#include <string>

#include "model/chain.h"

namespace urdf {
class ModelInterface;
}

namespace ecpd::model {

// Limits on a URDF (README, "Limits"): its file size is common/input_file.h's kMaxUrdfBytes.
inline constexpr int kMaxXmlDepth = 32;  // element nesting; a URDF nests about five
inline constexpr int kMaxJoints = 64;    // moving joints on the chain

// The deepest element nesting of an XML text, measured by a scanner that follows tags,
// comments, CDATA and quoted attributes only: checked against kMaxXmlDepth before TinyXML,
// which recurses per element, sees a URDF or SRDF (ARCHITECTURE.md, pitfall 17).
int xmlNestingDepth(const std::string& xml);

struct ChainOptions {
  std::string base = "torso_2_link";
  std::string tip = "arm_right_7_link";
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  // Replace a moving body's unphysical composite inertia by the nearest physical one
  // (repairCentralInertia) instead of refusing the model. Recorded in Chain::notes.
  bool repair_inertia = false;
};

// Throws InputError naming the file and the link, joint or attribute at fault.
Chain loadUrdfChain(const std::string& path, const ChainOptions& options);
// The same from URDF text; `source` names it in messages.
Chain parseUrdfChain(const std::string& xml, const std::string& source,
                     const ChainOptions& options);
// The same from a parsed urdfdom model: every number is checked to be finite here too, in
// case a urdfdom version lets one through.
Chain chainFromUrdf(const urdf::ModelInterface& urdf, const std::string& source,
                    const ChainOptions& options);

}  // namespace ecpd::model
