#include "reports/model_report.h"

#include <fmt/format.h>

#include <cmath>

#include "ecpd/version.h"
#include "reports/json_array.h"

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

nlohmann::json modelReportJson(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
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
  out["armature"] = toJson(robot.model().armature());  // kg·m² per joint, in M's diagonal
  out["joint_details"] = jsonArray(chain.joints, [](const model::ChainJoint& j) -> nlohmann::json {
    return {{"name", j.name},
            {"type", model::toString(j.type)},
            {"lower", limitJson(j.limits.lower)},
            {"upper", limitJson(j.limits.upper)},
            {"effort", limitJson(j.limits.effort)},
            {"velocity", limitJson(j.limits.velocity)},
            {"damping", j.dynamics.damping},
            {"friction", j.dynamics.friction},
            {"armature", j.armature}};
  });
  out["bodies"] = jsonArray(chain.bodies, [](const model::ChainBody& b) -> nlohmann::json {
    return {{"name", b.name},
            {"links", b.links},
            {"mass_kg", b.mass.mass},
            {"com_m", toJson(b.mass.com)}};
  });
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

std::string modelReportText(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd) {
  const model::Chain& chain = robot.chain();
  std::string s;
  s += fmt::format("robot   {} ({})\n", chain.robot_name, chain.source);
  s += fmt::format("chain   {} -> {}, {} joints, gravity ({:g}, {:g}, {:g}) m/s²\n", chain.base,
                   chain.tip, chain.dof(), chain.gravity.x(), chain.gravity.y(), chain.gravity.z());
  s += fmt::format("moving mass {:.6g} kg in {} bodies\n\n", chain.movingMass(),
                   chain.bodies.size());
  s += fmt::format("{:<3} {:<24} {:<10} {:>9} {:>9} {:>8} {:>8} {:>7} {:>7}\n", "#", "joint",
                   "type", "lower", "upper", "effort", "vel", "damp", "fric");
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& j = chain.joints[i];
    s += fmt::format("{:<3} {:<24} {:<10} {:>9} {:>9} {:>8} {:>8} {:>7g} {:>7g}\n", i, j.name,
                     model::toString(j.type), limitText(j.limits.lower), limitText(j.limits.upper),
                     limitText(j.limits.effort), limitText(j.limits.velocity), j.dynamics.damping,
                     j.dynamics.friction);
  }
  if (robot.model().hasArmature()) {
    s += "\narmature (kg·m², added to M's diagonal)\n";
    for (int i = 0; i < chain.dof(); ++i)
      s += fmt::format("  {:<24} {:>9.6g}\n", chain.joints[i].name, chain.joints[i].armature);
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

namespace {

struct ContactSpeeds {
  double robot_mass_kg = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  struct Row {
    const model::BodyRegion* region;
    model::ContactType contact;
    double reduced_mass_kg, speed_m_s, energy_limit_J;
  };
  std::vector<Row> rows;
};

ContactSpeeds contactSpeeds(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                            const std::string& link, const Eigen::Vector3d& point,
                            const Eigen::Vector3d& direction, const model::BodyModel& table) {
  ContactSpeeds out;
  out.u = direction.normalized();
  out.robot_mass_kg = robot.effectiveMass(q, link, point, direction);
  for (const auto& region : table.regions) {
    const model::ContactType type =
        region.transient_allowed ? model::ContactType::Transient : model::ContactType::QuasiStatic;
    out.rows.push_back({&region, type, region.reducedMass(out.robot_mass_kg),
                        region.permissibleSpeed(type, out.robot_mass_kg),
                        region.energyLimit(type)});
  }
  return out;
}

}  // namespace

nlohmann::json contactReportJson(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                                 const std::string& link, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& direction, const model::BodyModel& table) {
  const ContactSpeeds c = contactSpeeds(robot, q, link, point, direction, table);
  nlohmann::json out;
  out["effective_mass_kg"] = limitJson(c.robot_mass_kg);
  nlohmann::json speeds = nlohmann::json::object(), contact = nlohmann::json::object();
  for (const auto& row : c.rows) {
    speeds[row.region->name] = row.speed_m_s;
    contact[row.region->name] = model::toString(row.contact);
  }
  out["permissible_speed_m_s"] = speeds;
  out["contact_by_region"] = contact;  // the contact type each speed is for
  out["link"] = link;
  out["point_m"] = toJson(point);
  out["direction"] = toJson(c.u);
  out["q"] = toJson(q);
  out["armature"] = toJson(robot.model().armature());
  out["body_model"] = table.source;
  return out;
}

std::string contactReportText(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                              const std::string& link, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& direction, const model::BodyModel& table) {
  const ContactSpeeds c = contactSpeeds(robot, q, link, point, direction, table);
  std::string s;
  s += fmt::format(
      "contact {} at [{:g}, {:g}, {:g}] m (link frame), direction [{:.4g}, {:.4g}, {:.4g}] "
      "(world)\n",
      link, point.x(), point.y(), point.z(), c.u.x(), c.u.y(), c.u.z());
  s += fmt::format("effective mass m_R = 1/(uᵀ J M⁻¹ Jᵀ u) {:.6g} kg{}\n", c.robot_mass_kg,
                   robot.model().hasArmature() ? " (M with the armature)" : "");
  s += fmt::format("body regions ({}): permissible speed F/√(μ k), μ = (1/m_R + 1/m_H)⁻¹\n",
                   table.source);
  s += fmt::format("  {:<18} {:<13} {:>8} {:>9} {:>8} {:>10} {:>10}\n", "region", "contact", "F N",
                   "k N/mm", "m_H kg", "L_max J", "v m/s");
  for (const auto& row : c.rows)
    s += fmt::format("  {:<18} {:<13} {:>8g} {:>9g} {:>8g} {:>10.4g} {:>10.4g}\n", row.region->name,
                     model::toString(row.contact), row.region->permissibleForce(row.contact),
                     row.region->spring_constant_N_per_mm, row.region->effective_mass_kg,
                     row.energy_limit_J, row.speed_m_s);
  return s;
}

}  // namespace ecpd::reports
