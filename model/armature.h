#pragma once
// The actuators' reflected inertia (armature) of a chain's joints: from an SRDF's
// <rotor_params> block, read as Pinocchio reads it (pinocchio::srdf::loadRotorParameters: the
// `mass` attribute is the rotor's inertia, kg·m², and `gear_ratio` its reduction), with
// armature = rotor_inertia × gear_ratio² (as example-robot-data's loaders form it), or given
// directly.
#include <Eigen/Core>
#include <map>
#include <string>

#include "model/chain.h"

namespace ecpd::model {

struct RotorParams {
  double rotor_inertia = 0.0;  // kg·m² (SRDF attribute `mass`)
  double gear_ratio = 1.0;     // motor turns per joint turn
  double armature() const { return rotor_inertia * gear_ratio * gear_ratio; }
};

// Joint name → rotor parameters. Throws InputError naming the file and the joint or attribute
// (not XML, no <rotor_params>, a missing, non-finite or negative number, a joint twice).
std::map<std::string, RotorParams> loadSrdfRotorParams(const std::string& path);
std::map<std::string, RotorParams> parseSrdfRotorParams(const std::string& xml,
                                                        const std::string& source);

// The armature of each chain joint from rotor parameters: joints the SRDF does not list get 0
// (and a note on the chain); SRDF joints off the chain are ignored (a whole-robot SRDF serves
// any of its chains).
Eigen::VectorXd armatureFromRotorParams(const std::map<std::string, RotorParams>& params,
                                        Chain& chain, const std::string& source);

// Sets ChainJoint::armature; throws InputError (naming `field`) unless one finite value ≥ 0
// per joint.
void setArmature(Chain& chain, const Eigen::VectorXd& armature, const std::string& field);

}  // namespace ecpd::model
