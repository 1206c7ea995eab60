#include "reports/model_report.h"

#include <fmt/format.h>

#include <cmath>

#include "ecpd/version.h"

namespace ecpd::reports {
namespace {

nlohmann::json toJson(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

nlohmann::json toJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) rows.push_back(toJson(Eigen::VectorXd(m.row(r).transpose())));
  return rows;
}

nlohmann::json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// JSON has no infinity: an absent limit is null.
nlohmann::json limitJson(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

std::string limitText(double v) { return std::isfinite(v) ? fmt::format("{:g}", v) : "none"; }

}  // namespace

nlohmann::json modelReportJson(const model::RobotModel& robot, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd) {
  const model::Chain& chain = robot.chain();
  nlohmann::json out;
  out["ecpd_version"] = kVersion;
  out["urdf"] = chain.source;
  out["robot"] = chain.robot_name;
  out["base"] = chain.base;
  out["tip"] = chain.tip;
  out["gravity_m_s2"] = toJson(chain.gravity);
  out["joints"] = chain.jointNames();
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : chain.joints)
    joints.push_back({{"name", j.name},
                      {"type", model::toString(j.type)},
                      {"lower", limitJson(j.limits.lower)},
                      {"upper", limitJson(j.limits.upper)},
                      {"effort", limitJson(j.limits.effort)},
                      {"velocity", limitJson(j.limits.velocity)},
                      {"damping", j.dynamics.damping},
                      {"friction", j.dynamics.friction}});
  out["joint_details"] = joints;
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& b : chain.bodies)
    bodies.push_back({{"name", b.name},
                      {"links", b.links},
                      {"mass_kg", b.mass.mass},
                      {"com_m", toJson(b.mass.com)}});
  out["bodies"] = bodies;
  out["moving_mass_kg"] = chain.movingMass();
  out["notes"] = chain.notes;
  out["q"] = toJson(q);
  out["qd"] = toJson(qd);
  out["M"] = toJson(robot.massMatrix(q));
  out["G"] = toJson(robot.gravity(q));
  out["coriolis"] = toJson(robot.coriolis(q, qd));
  out["C"] = toJson(robot.coriolisMatrix(q, qd));
  out["Mdot"] = toJson(robot.massMatrixDerivative(q, qd));
  out["kinetic_energy_J"] = robot.kineticEnergy(q, qd);
  return out;
}

std::string modelReportText(const model::RobotModel& robot, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd) {
  const model::Chain& chain = robot.chain();
  std::string s;
  s += fmt::format("robot   {} ({})\n", chain.robot_name, chain.source);
  s += fmt::format("chain   {} -> {}, {} joints, gravity ({:g}, {:g}, {:g}) m/s²\n", chain.base,
                   chain.tip, chain.dof(), chain.gravity.x(), chain.gravity.y(),
                   chain.gravity.z());
  s += fmt::format("moving mass {:.6g} kg in {} bodies\n\n", chain.movingMass(),
                   chain.bodies.size());
  s += fmt::format("{:<3} {:<24} {:<10} {:>9} {:>9} {:>8} {:>8} {:>7} {:>7}\n", "#", "joint",
                   "type", "lower", "upper", "effort", "vel", "damp", "fric");
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& j = chain.joints[i];
    s += fmt::format("{:<3} {:<24} {:<10} {:>9} {:>9} {:>8} {:>8} {:>7g} {:>7g}\n", i, j.name,
                     model::toString(j.type), limitText(j.limits.lower),
                     limitText(j.limits.upper), limitText(j.limits.effort),
                     limitText(j.limits.velocity), j.dynamics.damping, j.dynamics.friction);
  }
  s += "\nbodies (mass kg, links lumped)\n";
  for (const auto& b : chain.bodies) {
    std::string links;
    for (std::size_t i = 1; i < b.links.size(); ++i) links += (i > 1 ? ", " : "") + b.links[i];
    s += fmt::format("  {:<24} {:>9.6g}  {}\n", b.name, b.mass.mass, links.empty() ? "-" : links);
  }
  if (!chain.notes.empty()) {
    s += "\nnotes\n";
    for (const auto& n : chain.notes) s += "  - " + n + "\n";
  }
  const auto vec = [](const Eigen::VectorXd& v) {
    std::string out;
    for (int i = 0; i < v.size(); ++i) out += fmt::format(" {:>11.5g}", v[i]);
    return out;
  };
  s += fmt::format("\nat q  = [{}] rad\n   qd = [{}] rad/s\n", vec(q), vec(qd));
  s += fmt::format("G(q)        [{}] N·m\n", vec(robot.gravity(q)));
  s += fmt::format("C(q,qd)·qd  [{}] N·m\n", vec(robot.coriolis(q, qd)));
  s += fmt::format("T           {:.6g} J\n", robot.kineticEnergy(q, qd));
  s += "M(q) (kg·m²)\n";
  const Eigen::MatrixXd M = robot.massMatrix(q);
  for (int r = 0; r < M.rows(); ++r) s += "  " + vec(M.row(r).transpose()) + "\n";
  return s;
}

}  // namespace ecpd::reports
