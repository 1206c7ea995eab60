#include "model/urdf_chain.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/names.h"

namespace ecpd::model {
namespace {

// urdfdom reports through console_bridge, several lines per problem; collect them so the user
// gets one message. console_bridge's handler is process-global, hence the lock.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      errors.push_back(text);
    else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      warnings.push_back(text);
  }
  std::string joinedErrors() const {
    std::string out;
    for (const auto& m : errors) out += (out.empty() ? "" : "; ") + m;
    return out;
  }
  std::vector<std::string> errors, warnings;
};

struct ParsedUrdf {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> warnings;
};

// urdfdom 3.0 logs an error for an unparsable number ("nan", "1e400") in an <inertial> and
// then returns the model anyway with that link's inertial zeroed: any logged error rejects.
ParsedUrdf parseQuietly(const std::string& xml, const std::string& source) {
  static std::mutex console_mutex;
  std::lock_guard<std::mutex> lock(console_mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model || !handler.errors.empty() || !exception_text.empty()) {
    std::string why = handler.joinedErrors();
    if (!exception_text.empty()) why += (why.empty() ? "" : "; ") + exception_text;
    if (why.empty()) why = "urdfdom rejected the file";
    throw InputError(fmt::format("{}: not a valid URDF: {}", source, why));
  }
  return {model, handler.warnings};
}

// Every name of the file ends up in CSV headers, reports or a terminal (common/names.h).
void checkNames(const urdf::ModelInterface& urdf, const std::string& source) {
  for (const auto& [name, link] : urdf.links_)
    if (const auto why = modelNameProblem(name))
      throw InputError(
          fmt::format("{}: link '{}': the name {}", source, printableForMessage(name, 80), *why));
  for (const auto& [name, joint] : urdf.joints_)
    if (const auto why = modelNameProblem(name))
      throw InputError(
          fmt::format("{}: joint '{}': the name {}", source, printableForMessage(name, 80), *why));
}

// --- every number urdfdom hands back is checked here (it accepts nan and inf) -------------

void requireFinite(double value, const std::string& source, const std::string& where,
                   const char* what) {
  if (!std::isfinite(value))
    throw InputError(
        fmt::format("{}: {}: {} is {}, expected a finite number", source, where, what, value));
}

void requireFinitePose(const urdf::Pose& pose, const std::string& source,
                       const std::string& where) {
  requireFinite(pose.position.x, source, where, "origin xyz[0]");
  requireFinite(pose.position.y, source, where, "origin xyz[1]");
  requireFinite(pose.position.z, source, where, "origin xyz[2]");
  const auto& r = pose.rotation;
  for (double c : {r.x, r.y, r.z, r.w}) requireFinite(c, source, where, "origin rpy");
}

void validateLink(const urdf::Link& link, const std::string& source) {
  if (!link.inertial) return;
  const auto& in = *link.inertial;
  const std::string where = "link '" + link.name + "' <inertial>";
  requireFinitePose(in.origin, source, where);
  requireFinite(in.mass, source, where, "mass");
  if (in.mass < 0.0)
    throw InputError(
        fmt::format("{}: {}: mass is {} kg, expected a mass ≥ 0", source, where, in.mass));
  const std::pair<const char*, double> entries[] = {{"ixx", in.ixx}, {"ixy", in.ixy},
                                                    {"ixz", in.ixz}, {"iyy", in.iyy},
                                                    {"iyz", in.iyz}, {"izz", in.izz}};
  for (const auto& [name, value] : entries) requireFinite(value, source, where, name);
}

void validateJoint(const urdf::Joint& joint, const std::string& source) {
  const std::string where = "joint '" + joint.name + "'";
  requireFinitePose(joint.parent_to_joint_origin_transform, source, where);
  requireFinite(joint.axis.x, source, where, "axis[0]");
  requireFinite(joint.axis.y, source, where, "axis[1]");
  requireFinite(joint.axis.z, source, where, "axis[2]");
  if (joint.limits) {
    requireFinite(joint.limits->lower, source, where, "limit lower");
    requireFinite(joint.limits->upper, source, where, "limit upper");
    requireFinite(joint.limits->effort, source, where, "limit effort");
    requireFinite(joint.limits->velocity, source, where, "limit velocity");
  }
  if (joint.dynamics) {
    requireFinite(joint.dynamics->damping, source, where, "dynamics damping");
    requireFinite(joint.dynamics->friction, source, where, "dynamics friction");
    if (joint.dynamics->damping < 0.0 || joint.dynamics->friction < 0.0)
      throw InputError(fmt::format("{}: {}: <dynamics> damping {} and friction {} must both be ≥ 0",
                                   source, where, joint.dynamics->damping,
                                   joint.dynamics->friction));
  }
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  const auto& r = pose.rotation;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

MassProperties linkMassProperties(const urdf::Link& link) {
  MassProperties mp;
  if (!link.inertial) return mp;
  const auto& in = *link.inertial;
  mp.mass = in.mass;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  mp.inertia_about_com = I;
  // The inertial frame's pose in the link frame: COM at its origin, inertia in its axes.
  return mp.expressedIn(toIsometry(in.origin));
}

const char* urdfTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

bool isMoving(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS ||
         type == urdf::Joint::PRISMATIC;
}

class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& urdf, std::string source, const ChainOptions& options)
      : urdf_(urdf), source_(std::move(source)), options_(options) {}

  Chain build() {
    chain_.source = source_;
    chain_.robot_name = urdf_.getName();
    chain_.base = options_.base;
    chain_.tip = options_.tip;
    chain_.gravity = options_.gravity;
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(options_.gravity(i)))
        throw InputError(
            fmt::format("gravity[{}] is {}, expected a finite number", i, options_.gravity(i)));
    validateAll();
    const std::vector<urdf::JointConstSharedPtr> path = pathFromBaseToTip();
    placeLink(options_.base, -1, Eigen::Isometry3d::Identity());
    // Walk the chain: a moving joint starts a new body, a fixed joint extends the current one.
    int body = -1;
    Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
    std::set<std::string> on_chain{options_.base};
    for (const auto& joint : path) on_chain.insert(joint->child_link_name);
    std::vector<std::pair<std::string, int>> chain_links{{options_.base, -1}};
    for (const auto& joint : path) {
      const Eigen::Isometry3d X_body_joint =
          X_body_link * toIsometry(joint->parent_to_joint_origin_transform);
      if (joint->type == urdf::Joint::FIXED) {
        X_body_link = X_body_joint;
      } else {
        addMovingJoint(*joint, body, X_body_joint);
        body = chain_.dof() - 1;
        X_body_link = Eigen::Isometry3d::Identity();
      }
      placeLink(joint->child_link_name, body, X_body_link);
      chain_links.emplace_back(joint->child_link_name, body);
    }
    if (chain_.joints.empty())
      throw InputError(
          fmt::format("{}: the chain from '{}' to '{}' has no revolute, "
                      "continuous or prismatic joint",
                      source_, options_.base, options_.tip));
    // Everything hanging off the chain rides rigidly on the chain link it hangs from.
    for (const auto& [link_name, link_body] : chain_links) {
      const auto link = urdf_.getLink(link_name);
      for (const auto& child : link->child_joints)
        if (!on_chain.count(child->child_link_name))
          lumpSubtree(*child, link_body, chain_.links.at(link_name).X_body_link);
    }
    computeBodyMasses();
    return std::move(chain_);
  }

 private:
  void validateAll() {
    std::map<std::string, std::string> parent_joint_of;
    for (const auto& [name, joint] : urdf_.joints_) {
      validateJoint(*joint, source_);
      auto [it, fresh] = parent_joint_of.emplace(joint->child_link_name, name);
      if (!fresh)
        throw InputError(fmt::format(
            "{}: looped structure: link '{}' is the child of both joint '{}' and joint '{}'; "
            "ecpd needs a tree",
            source_, joint->child_link_name, it->second, name));
    }
    for (const auto& [name, link] : urdf_.links_) validateLink(*link, source_);
  }

  std::string knownLinks() const {
    std::string out;
    int shown = 0;
    for (const auto& [name, link] : urdf_.links_) {
      if (shown++ == 12) return out + ", ...";
      out += (out.empty() ? "" : ", ") + name;
    }
    return out;
  }

  std::vector<urdf::JointConstSharedPtr> pathFromBaseToTip() const {
    for (const auto& [what, name] :
         {std::pair<const char*, std::string>{"base", options_.base}, {"tip", options_.tip}})
      if (!urdf_.getLink(name))
        throw InputError(
            fmt::format("{}: unknown {} link '{}' (links: {})", source_, what, name, knownLinks()));
    std::vector<urdf::JointConstSharedPtr> path;
    auto link = urdf_.getLink(options_.tip);
    while (link->name != options_.base) {
      if (!link->parent_joint || path.size() > urdf_.links_.size())
        throw InputError(fmt::format(
            "{}: no chain from base '{}' to tip '{}': '{}' is not an ancestor of '{}' in the "
            "URDF tree",
            source_, options_.base, options_.tip, options_.base, options_.tip));
      path.push_back(link->parent_joint);
      link = urdf_.getLink(link->parent_joint->parent_link_name);
    }
    return {path.rbegin(), path.rend()};
  }

  void addMovingJoint(const urdf::Joint& joint, int parent_body,
                      const Eigen::Isometry3d& X_body_joint) {
    if (!isMoving(joint.type))
      throw InputError(fmt::format(
          "{}: joint '{}' is {}; ecpd supports revolute, continuous, prismatic and fixed "
          "joints on the chain",
          source_, joint.name, urdfTypeName(joint.type)));
    if (joint.mimic)
      throw InputError(
          fmt::format("{}: joint '{}' on the chain mimics '{}'; mimic joints are "
                      "not supported on the chain",
                      source_, joint.name, joint.mimic->joint_name));
    ChainJoint j;
    j.name = joint.name;
    j.type = joint.type == urdf::Joint::PRISMATIC    ? JointType::Prismatic
             : joint.type == urdf::Joint::CONTINUOUS ? JointType::Continuous
                                                     : JointType::Revolute;
    j.parent_link = joint.parent_link_name;
    j.child_link = joint.child_link_name;
    j.parent_body = parent_body;
    j.X_parentbody_joint = X_body_joint;
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (axis.norm() < 1e-9)
      throw InputError(
          fmt::format("{}: joint '{}': axis is zero, expected a direction", source_, joint.name));
    j.axis = axis.normalized();
    if (joint.limits && j.type != JointType::Continuous) {
      if (joint.limits->lower > joint.limits->upper)
        throw InputError(fmt::format("{}: joint '{}': limit lower {} > upper {}", source_,
                                     joint.name, joint.limits->lower, joint.limits->upper));
      // URDF writes lower = upper = 0 for "no position limit".
      if (joint.limits->lower < joint.limits->upper) {
        j.limits.lower = joint.limits->lower;
        j.limits.upper = joint.limits->upper;
      }
    }
    if (joint.limits) {
      if (joint.limits->effort > 0.0) j.limits.effort = joint.limits->effort;
      if (joint.limits->velocity > 0.0) j.limits.velocity = joint.limits->velocity;
    }
    if (joint.dynamics) j.dynamics = {joint.dynamics->damping, joint.dynamics->friction};
    chain_.joints.push_back(j);
    chain_.bodies.push_back(ChainBody{joint.child_link_name, {}, {}});
  }

  void placeLink(const std::string& name, int body, const Eigen::Isometry3d& X_body_link) {
    chain_.links[name] = LinkPlacement{body, X_body_link};
    if (body >= 0) chain_.bodies[body].links.push_back(name);
  }

  void lumpSubtree(const urdf::Joint& joint, int body, const Eigen::Isometry3d& X_body_parent) {
    if (joint.type == urdf::Joint::FLOATING || joint.type == urdf::Joint::PLANAR ||
        joint.type == urdf::Joint::UNKNOWN)
      throw InputError(fmt::format(
          "{}: joint '{}' is {}; it cannot be held rigid below the chain (ecpd supports "
          "revolute, continuous, prismatic and fixed joints)",
          source_, joint.name, urdfTypeName(joint.type)));
    if (joint.type != urdf::Joint::FIXED) {
      chain_.notes.push_back(fmt::format(
          "joint '{}' ({}) is off the chain: held at 0, its links ride on '{}'", joint.name,
          urdfTypeName(joint.type), body < 0 ? options_.base : chain_.bodies[body].name));
    }
    const Eigen::Isometry3d X_body_child =
        X_body_parent * toIsometry(joint.parent_to_joint_origin_transform);
    placeLink(joint.child_link_name, body, X_body_child);
    const auto child = urdf_.getLink(joint.child_link_name);
    for (const auto& grandchild : child->child_joints) lumpSubtree(*grandchild, body, X_body_child);
  }

  void computeBodyMasses() {
    for (auto& body : chain_.bodies) {
      MassProperties total;
      for (const auto& link_name : body.links) {
        const auto link = urdf_.getLink(link_name);
        const MassProperties own = linkMassProperties(*link);
        if (own.mass == 0.0 && !own.inertia_about_com.isZero(0.0))  // Simbody asserts on it
          throw InputError(fmt::format(
              "{}: link '{}' <inertial>: the mass is 0 but the inertia is not; expected a "
              "mass > 0 with an inertia, or neither",
              source_, link_name));
        if (own.mass > 0.0 && own.inertia_about_com.isZero(0.0))
          chain_.notes.push_back(
              fmt::format("link '{}' is a point mass ({} kg, no rotational "
                          "inertia)",
                          link_name, own.mass));
        const InertiaValidity own_ok = checkCentralInertia(own.inertia_about_com);
        if (!own_ok.valid && body.links.size() > 1)
          chain_.notes.push_back(fmt::format(
              "link '{}': {}; lumped into body '{}', whose composite inertia is checked instead",
              link_name, own_ok.reason, body.name));
        total = combine(total, own.expressedIn(chain_.links.at(link_name).X_body_link));
      }
      const InertiaValidity ok = checkCentralInertia(total.inertia_about_com);
      if (!ok.valid) {
        if (!options_.repair_inertia)
          throw InputError(fmt::format(
              "{}: link '{}' (moving body with {} lumped link(s)): composite {}; fix the "
              "URDF or pass --repair-inertia to use the nearest physical inertia",
              source_, body.name, body.links.size(), ok.reason));
        const Eigen::Matrix3d repaired = repairCentralInertia(total.inertia_about_com);
        chain_.notes.push_back(fmt::format(
            "link '{}': composite {}; repaired (--repair-inertia) by {:.3g} kg·m² (Frobenius)",
            body.name, ok.reason, (repaired - total.inertia_about_com).norm()));
        total.inertia_about_com = repaired;
      }
      body.mass = total;
    }
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  ChainOptions options_;
  Chain chain_;
};

}  // namespace

const char* toString(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
  }
  return "?";
}

std::vector<std::string> Chain::jointNames() const {
  std::vector<std::string> names;
  for (const auto& j : joints) names.push_back(j.name);
  return names;
}

int Chain::jointIndex(const std::string& name) const {
  for (int i = 0; i < dof(); ++i)
    if (joints[i].name == name) return i;
  return -1;
}

double Chain::movingMass() const {
  double total = 0.0;
  for (const auto& b : bodies) total += b.mass.mass;
  return total;
}

// The deepest element nesting of an XML text, found by a scanner that follows only tags,
// comments, CDATA and quoted attribute values: TinyXML (under urdfdom) recurses per level, so a
// file nested 50,000 deep would exhaust the stack before any check could run.
int xmlNestingDepth(const std::string& xml) {
  int depth = 0, deepest = 0;
  const std::size_t n = xml.size();
  auto skipPast = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? n : at + std::strlen(end);
  };
  // Markup that opens no element (comment, CDATA, processing instruction, declaration) and what
  // ends each; "<!" last, as it begins the first two.
  const std::pair<std::string_view, const char*> skipped[] = {
      {"<!--", "-->"}, {"<![CDATA[", "]]>"}, {"<?", "?>"}, {"<!", ">"}};
  for (std::size_t i = 0; i < n;) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    const auto skip = std::find_if(std::begin(skipped), std::end(skipped), [&](const auto& s) {
      return xml.compare(i, s.first.size(), s.first) == 0;
    });
    if (skip != std::end(skipped)) {
      i = skipPast(i + skip->first.size(), skip->second);
      continue;
    }
    const bool closing = i + 1 < n && xml[i + 1] == '/';
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < n; ++j) {
      if (quote) {
        if (xml[j] == quote) quote = 0;
      } else if (xml[j] == '"' || xml[j] == '\'') {
        quote = xml[j];
      } else if (xml[j] == '>') {
        break;
      }
    }
    const bool self_closing = j < n && j > i + 1 && xml[j - 1] == '/';
    if (closing)
      --depth;
    else if (!self_closing)
      deepest = std::max(deepest, ++depth);
    i = j + 1;
  }
  return deepest;
}

Chain chainFromUrdf(const urdf::ModelInterface& urdf, const std::string& source,
                    const ChainOptions& options) {
  return ChainBuilder(urdf, source, options).build();
}

Chain parseUrdfChain(const std::string& xml, const std::string& source,
                     const ChainOptions& options) {
  if (const int depth = xmlNestingDepth(xml); depth > kMaxXmlDepth)
    throw InputError(
        fmt::format("{}: elements nested {} deep; a URDF nests a few levels, the limit is {}",
                    source, depth, kMaxXmlDepth));
  const ParsedUrdf parsed = parseQuietly(xml, source);
  checkNames(*parsed.model, source);
  Chain chain = chainFromUrdf(*parsed.model, source, options);
  if (chain.dof() > kMaxJoints)
    throw InputError(fmt::format("{}: the chain {} -> {} has {} moving joints; the limit is {}",
                                 source, options.base, options.tip, chain.dof(), kMaxJoints));
  for (const auto& w : parsed.warnings) chain.notes.push_back("urdfdom: " + w);
  return chain;
}

Chain loadUrdfChain(const std::string& path, const ChainOptions& options) {
  return parseUrdfChain(readInputFile(path, "URDF file", kMaxUrdfBytes), path, options);
}

}  // namespace ecpd::model
