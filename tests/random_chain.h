#pragma once
// Random serial chains for property tests: random joint types, axes, offsets, masses and
// physically valid inertias, 2–9 moving joints, with fixed joints and lumped links mixed in.
#include <Eigen/Geometry>
#include <random>
#include <string>

#include "tests/urdf_writer.h"

namespace ecpd::testing {

struct RandomChain {
  std::string urdf;
  std::string tip;
  int dof = 0;
};

inline Eigen::Matrix3d randomValidInertia(std::mt19937& rng) {
  // Positive second moments d_i give principal moments I_i = d_j + d_k, which satisfy the
  // triangle inequality; a random rotation makes the products of inertia non-zero.
  std::uniform_real_distribution<double> d(0.0005, 0.02), a(-M_PI, M_PI);
  const double d1 = d(rng), d2 = d(rng), d3 = d(rng);
  const Eigen::Vector3d principal(d2 + d3, d1 + d3, d1 + d2);
  const double yaw = a(rng), pitch = a(rng), roll = a(rng);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return R * principal.asDiagonal() * R.transpose();
}

inline RandomChain randomChain(std::mt19937& rng, int dof) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), mass(0.1, 3.0), angle(-M_PI, M_PI);
  std::uniform_int_distribution<int> kind(0, 9);
  // Draws are sequenced one by one: argument evaluation order is unspecified in C++.
  auto draw3 = [&](auto& dist) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = dist(rng);
    return v;
  };
  auto vec = [&](double scale) { return Eigen::Vector3d(draw3(unit) * scale); };
  auto body = [&](const std::string& name) {
    TestLink l;
    l.name = name;
    l.mass = mass(rng);
    l.com = vec(0.15);
    l.com_rpy = draw3(angle);
    l.inertia = randomValidInertia(rng);
    return l;
  };
  auto joint = [&](const std::string& name, const std::string& type, const std::string& parent,
                   const std::string& child, double offset) {
    TestJoint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.xyz = vec(offset);
    j.rpy = draw3(angle);
    return j;
  };
  UrdfWriter w;
  w.link({"base"});
  std::string parent = "base";
  int extra = 0;
  for (int j = 0; j < dof; ++j) {
    const std::string child = "link" + std::to_string(j);
    const int k = kind(rng);
    TestJoint moving = joint("joint" + std::to_string(j),
                             k < 6   ? "revolute"
                             : k < 8 ? "continuous"
                                     : "prismatic",
                             parent, child, 0.3);
    moving.axis = vec(1.0);
    if (moving.axis.norm() < 0.1) moving.axis = Eigen::Vector3d::UnitZ();
    w.link(body(child)).joint(moving);
    // Sometimes a rigidly attached link (fixed joint), sometimes a branch off the chain.
    if (kind(rng) < 3) {
      const std::string attached = "attached" + std::to_string(extra++);
      const bool branch = kind(rng) < 5;
      w.link(body(attached))
          .joint(joint("attach" + std::to_string(extra), branch ? "revolute" : "fixed", child,
                       attached, 0.2));
    }
    parent = child;
  }
  // A fixed tool below the tip.
  w.link(body("tool")).joint(joint("tool_joint", "fixed", parent, "tool", 0.1));
  return {w.str(), parent, dof};
}

}  // namespace ecpd::testing
