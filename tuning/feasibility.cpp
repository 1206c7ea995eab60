#include "tuning/feasibility.h"

#include <fmt/format.h>

#include "model/robot_model.h"
#include "model/urdf_chain.h"

namespace ecpd::tuning {

Feasibility checkFeasibility(const simulation::Scenario& sc) {
  const std::shared_ptr<const model::RobotModel> model = simulation::controllerModel(sc);
  model::RobotWorkspace robot(*model);
  const Eigen::VectorXd& q0 = sc.q0;
  std::vector<model::PointForce> forces;
  for (const auto& d : sc.disturbances) {
    model::PointForce f = model->pointOnBody(d.link, d.point);
    Eigen::Vector3d direction = d.world_direction;
    if (!d.tangent_of.empty()) {
      const int j = robot.chain().jointIndex(d.tangent_of);
      direction = robot.pointJacobian(q0, d.link, d.point).col(j).normalized();
    }
    f.force_world = d.magnitude * direction;
    forces.push_back(f);
  }
  const Eigen::VectorXd external =
      forces.empty() ? Eigen::VectorXd::Zero(q0.size()) : robot.generalizedForce(q0, forces);
  const Eigen::VectorXd holding = robot.gravity(q0) - external;
  Feasibility out;
  out.scenario = sc.name;
  const auto names = robot.chain().jointNames();
  // The tightest joint is the one with the smallest margin relative to its limit (a 3 N·m
  // wrist and a 22 N·m shoulder compare by the fraction of their limit left).
  double worst = INFINITY;
  for (int i = 0; i < q0.size(); ++i) {
    JointMargin m{names[i], std::abs(external[i]), std::abs(holding[i]),
                  robot.chain().joints[i].limits.effort, 0.0};
    m.margin_Nm = m.effort_Nm - m.holding_Nm;
    const double relative = m.margin_Nm / m.effort_Nm;
    if (relative < worst) worst = relative, out.worst = m;
  }
  out.reachable = !sc.controller.torque_limits || out.worst.margin_Nm >= 0.0;
  if (!sc.controller.torque_limits)
    out.message = fmt::format(
        "{}: no effort limits (torque_limits: none), so any push can be resisted.", sc.name);
  else if (out.reachable)
    out.message = fmt::format(
        "{}: reachable; the tightest joint is {}, which needs {:.2f} N·m to hold the start pose "
        "against the push and gravity ({:.2f} N·m of it the push's) of its {:.2f} N·m limit "
        "(margin {:.2f} N·m).",
        sc.name, out.worst.joint, out.worst.holding_Nm, out.worst.external_Nm, out.worst.effort_Nm,
        out.worst.margin_Nm);
  else
    out.message = fmt::format(
        "{}: the energy limit is out of reach: {} needs {:.2f} N·m to hold the start pose against "
        "the push ({:.2f} N·m) and gravity, beyond its {:.2f} N·m effort limit (margin {:.2f} "
        "N·m), "
        "so the arm accelerates whatever the gains.",
        sc.name, out.worst.joint, out.worst.holding_Nm, out.worst.external_Nm, out.worst.effort_Nm,
        out.worst.margin_Nm);
  return out;
}

}  // namespace ecpd::tuning
