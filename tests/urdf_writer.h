#pragma once
// Writes small URDF documents for tests: links with inertia, joints between them.
#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

namespace ecpd::testing {

struct TestLink {
  std::string name;
  double mass = 0.0;  // 0 and no inertia: written without <inertial>
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_rpy = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, in the COM frame
};

struct TestJoint {
  std::string name;
  std::string type = "revolute";
  std::string parent, child;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = -3.0, upper = 3.0, effort = 10.0, velocity = 2.0;
};

class UrdfWriter {
 public:
  explicit UrdfWriter(std::string robot = "test_robot") : robot_(std::move(robot)) {}
  UrdfWriter& link(const TestLink& l) {
    links_.push_back(l);
    return *this;
  }
  UrdfWriter& joint(const TestJoint& j) {
    joints_.push_back(j);
    return *this;
  }

  std::string str() const {
    std::ostringstream s;
    s.precision(17);
    s << "<?xml version=\"1.0\"?>\n<robot name=\"" << robot_ << "\">\n";
    for (const auto& l : links_) {
      s << "  <link name=\"" << l.name << "\">\n";
      if (l.mass != 0.0 || !l.inertia.isZero(0.0)) {
        const auto& I = l.inertia;
        s << "    <inertial><origin xyz=\"" << v(l.com) << "\" rpy=\"" << v(l.com_rpy)
          << "\"/><mass value=\"" << l.mass << "\"/><inertia ixx=\"" << I(0, 0) << "\" ixy=\""
          << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyy=\"" << I(1, 1) << "\" iyz=\"" << I(1, 2)
          << "\" izz=\"" << I(2, 2) << "\"/></inertial>\n";
      }
      s << "  </link>\n";
    }
    for (const auto& j : joints_) {
      s << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
        << "    <parent link=\"" << j.parent << "\"/><child link=\"" << j.child << "\"/>\n"
        << "    <origin xyz=\"" << v(j.xyz) << "\" rpy=\"" << v(j.rpy) << "\"/>\n";
      if (j.type != "fixed") {
        s << "    <axis xyz=\"" << v(j.axis) << "\"/>\n";
        s << "    <limit lower=\"" << j.lower << "\" upper=\"" << j.upper << "\" effort=\""
          << j.effort << "\" velocity=\"" << j.velocity << "\"/>\n";
      }
      s << "  </joint>\n";
    }
    s << "</robot>\n";
    return s.str();
  }

 private:
  static std::string v(const Eigen::Vector3d& x) {
    std::ostringstream s;
    s.precision(17);
    s << x.x() << " " << x.y() << " " << x.z();
    return s.str();
  }
  std::string robot_;
  std::vector<TestLink> links_;
  std::vector<TestJoint> joints_;
};

}  // namespace ecpd::testing
