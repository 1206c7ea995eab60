#include "verification/properties.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "verification/dynamics_properties.h"

namespace ecpd::verification {

PropertyResult energyBound(const simulation::Scenario& sc, const simulation::RunResult& run) {
  const simulation::RunSummary& s = run.summary;
  PropertyResult p{
      "energy_bound", sc.name, false, s.peak_energy_J, sc.controller.law.energy_limit, ""};
  p.pass = s.time_over_limit_s == 0.0 && s.peak_energy_J <= sc.controller.law.energy_limit;
  p.detail = fmt::format(
      "peak L = T + U {:.4f} J (T {:.4f} J, U {:.4f} J) against L_lim {:g} J; "
      "{:.3f} s over the limit{}",
      s.peak_energy_J, s.peak_kinetic_J, s.peak_potential_J, sc.controller.law.energy_limit,
      s.time_over_limit_s,
      s.first_limit_crossing_s
          ? fmt::format(", first crossing at t = {:.4f} s", *s.first_limit_crossing_s)
          : std::string());
  return p;
}

Eigen::VectorXd positionError(const simulation::Scenario& sc, const simulation::TraceView& row) {
  return controller::wrappedError(row.q, row.q_ref, sc.wraps);
}

double appliedB(const simulation::Scenario& sc, const simulation::TraceView& now,
                const simulation::TraceView& before, double dt) {
  const Eigen::VectorXd qe = positionError(sc, now);
  return 0.5 * qe.dot(((now.kp - before.kp) / dt).cwiseProduct(qe));
}

namespace {

// Which a (eq. 4.14) the trace holds: the controller's own, whose q̇_e depends on the rule.
std::string dampingTermUsed(const controller::ControllerConfig& c) {
  if (c.type == controller::ControllerType::Pd)
    return "the PD baseline's gains are fixed (b = 0; a is not computed)";
  if (c.stability == controller::Stability::Ros)
    return "a = q̇_eᵀK_d q̇_e as the robot code computes it, q̇_e the finite difference of q_e over "
           "the tick "
           "(Appendix B.2)";
  return "a = q̇ᵀK_d q̇ of eq. 4.14 (q̇_e = q̇ between reference steps), as the controller computed it";
}

}  // namespace

PropertyResult stabilityCondition(const simulation::Scenario& sc,
                                  const simulation::RunResult& run) {
  PropertyResult p{"stability_condition", sc.name, false, 0.0, 0.0, ""};
  const double dt = sc.controller.rate_hz > 0.0 ? 1.0 / sc.controller.rate_hz : 0.0;
  const bool robot_code = sc.controller.type == controller::ControllerType::Adaptive &&
                          sc.controller.stability == controller::Stability::Ros;
  long ticks = 0, violated = 0, rose = 0, violated_eq414 = 0;
  double worst = 0.0, worst_t = 0.0;
  for (std::size_t k = 1; k < run.trace.size(); ++k) {
    const simulation::TraceView row = run.trace[k];
    const simulation::TraceView before = run.trace[k - 1];
    if (dt == 0.0) break;  // the continuous-time law has no tick to hold it to
    ++ticks;
    const Eigen::VectorXd qe = positionError(sc, row);
    const double b = appliedB(sc, row, before, dt);
    const double margin = b - row.a;  // > 0: eq. 4.11 does not hold
    // Rounding: the gain difference is exact to ~1e-16 of the gains themselves, so b is known to
    // ~1e-16 · ½ q_eᵀ (|K_p,k| + |K_p,k−1|)/dt q_e; Algorithm 1 with η = 1 lands on b = a exactly.
    const double scale =
        0.5 * qe.dot(((row.kp.cwiseAbs() + before.kp.cwiseAbs()) / dt).cwiseProduct(qe));
    const double tolerance = 1e-12 * scale + 1e-15;
    // The robot code's finite-difference a beside eq. 4.14's, for the evidence only.
    if (robot_code && b - row.qd.dot(row.kd.cwiseProduct(row.qd)) > tolerance) ++violated_eq414;
    if (margin > tolerance) {
      ++violated;
      if (margin > worst) {
        worst = margin;
        worst_t = row.t;
      }
      if (k + 1 < run.trace.size() && run.trace[k + 1].V > row.V) ++rose;
    }
  }
  p.value = static_cast<double>(violated);
  p.pass = violated == 0;
  p.detail =
      dt == 0.0
          ? "continuous-time law: no sampled gain change to check"
          : fmt::format(
                "{} of {} ticks with b > a ({:.2f} %); largest b − a {:.4g} W at t = {:.3f} s; "
                "V rose over the next tick in {} of them; {}{}",
                violated, ticks, ticks ? 100.0 * violated / ticks : 0.0, worst, worst_t, rose,
                dampingTermUsed(sc.controller),
                robot_code
                    ? fmt::format(" (against eq. 4.14's q̇ᵀK_d q̇ instead: {} ticks)", violated_eq414)
                    : std::string());
  return p;
}

PropertyResult lyapunovIdentity(const simulation::Scenario& sc, const simulation::RunResult& run) {
  PropertyResult p{"lyapunov_identity", sc.name, true, 0.0, 1.0, ""};
  if (!run.budgeted) {
    const bool simbody = sc.method == integrators::Method::SimbodyRkm ||
                         sc.method == integrators::Method::SimbodyCpodes;
    p.detail = simbody ? "not evaluated: " + integrators::toString(sc.method) +
                             " integrates Simbody's (q, u) only, so no power budget was integrated"
                       : std::string("not evaluated: the run integrated no power budget");
    return p;
  }
  double totals[simulation::kBudgetTerms] = {};
  double gain_jumps = 0.0, reference_jumps = 0.0, worst_abs = 0.0, worst_t = 0.0;
  long checked = 0;
  for (std::size_t k = 0; k + 1 < run.trace.size(); ++k) {
    const simulation::TraceView row = run.trace[k];
    gain_jumps += run.trace[k + 1].dV_gain;
    double sum = row.dV_reference, scale = std::abs(row.dV_flow) + std::abs(row.dV_reference);
    reference_jumps += row.dV_reference;
    for (int b = 0; b < simulation::kBudgetTerms; ++b) {
      sum += row.budget[b];
      scale += std::abs(row.budget[b]);
      totals[b] += row.budget[b];
    }
    const double residual = std::abs(row.dV_flow - sum);
    // Integration accuracy: relative to the tick's energy flows, with an absolute floor at the
    // integrator's atol on J-scale quantities. 1e4·rtol, because restarting a multistep method
    // every tick costs it two to three orders of accuracy (measured; ARCHITECTURE.md pitfall 9).
    const double tolerance = std::max(1e4 * sc.tolerances.rtol, 1e-9) * scale +
                             std::max(sc.tolerances.atol, 1e-12) * 100.0;
    ++checked;
    if (residual / tolerance > p.value) {
      p.value = residual / tolerance;
      worst_abs = residual;
      worst_t = row.t;
    }
  }
  p.pass = p.value <= p.limit;
  std::string terms;
  for (int b = 0; b < simulation::kBudgetTerms; ++b)
    terms += fmt::format("{}{} {:.4g} J", b ? ", " : "", simulation::budgetTermName(b), totals[b]);
  p.detail = fmt::format(
      "over {} ticks the largest |ΔV − Σ budget| is {:.3g} times its tolerance "
      "(1e4·rtol of the tick's Σ|terms| + 100·atol; {:.3g} J at t = {:.3f} s). "
      "Totals over the run: {}; gain changes ½q_eᵀΔK_p q_e {:.4g} J; reference steps "
      "inside ticks {:.4g} J",
      checked, p.value, worst_abs, worst_t, terms, gain_jumps, reference_jumps);
  return p;
}

PropertyResult gainPositivity(const simulation::Scenario& sc, const simulation::RunResult& run) {
  PropertyResult p{"gain_positivity", sc.name, false, INFINITY, 0.0, ""};
  double kd_min = INFINITY, t_kp = 0.0;
  for (const auto& row : run.trace) {
    if (row.kp.minCoeff() < p.value) {
      p.value = row.kp.minCoeff();
      t_kp = row.t;
    }
    kd_min = std::min(kd_min, row.kd.minCoeff());
  }
  p.pass = p.value > 0.0 && kd_min >= 0.0;
  p.detail =
      fmt::format("smallest K_p {:.4g} N·m/rad (t = {:.3f} s), smallest K_d {:.4g} N·m·s/rad",
                  p.value, t_kp, kd_min);
  return p;
}

PropertyResult convergence(const simulation::Scenario& sc, const simulation::RunResult& run) {
  PropertyResult p{"convergence", sc.name, true, 0.0, 0.0, ""};
  if (!sc.settle) {
    p.detail = "no settle band in the scenario";
    return p;
  }
  p.limit = sc.duration - sc.lastDisturbanceEnd();
  p.pass = run.summary.settle_time_s.has_value();
  p.value = p.pass ? *run.summary.settle_time_s : p.limit;
  p.detail = p.pass
                 ? fmt::format("{} back inside its band {:.4g} s after the last disturbance ended",
                               sc.settle->joint, p.value)
                 : fmt::format(
                       "{} still outside its band at the end ({:.3g} s after the last disturbance)",
                       sc.settle->joint, p.limit);
  return p;
}

ContactEnergySample contactEnergyAt(const simulation::ContactPoint& contact,
                                    model::RobotWorkspace& plant,
                                    const simulation::TraceView& row) {
  ContactEnergySample e;
  e.t = row.t;
  const Eigen::Vector3d v = plant.pointJacobian(row.q, contact.link, contact.point) * row.qd;
  e.speed_m_s = v.norm();
  if (e.speed_m_s == 0.0) return e;  // at rest: no energy to transfer, and no direction
  e.robot_mass_kg = plant.effectiveMass(row.q, contact.link, contact.point, v);
  e.reduced_mass_kg = contact.region.reducedMass(e.robot_mass_kg);
  e.energy_J = 0.5 * e.reduced_mass_kg * e.speed_m_s * e.speed_m_s;
  e.ratio = e.energy_J / contact.energy_limit_J;
  return e;
}

std::vector<std::vector<ContactEnergySample>> contactEnergySeries(const simulation::Scenario& sc,
                                                                  const simulation::RunResult& run,
                                                                  model::RobotWorkspace* plant) {
  std::vector<std::vector<ContactEnergySample>> out(sc.contacts.size());
  if (sc.contacts.empty()) return out;
  std::shared_ptr<const model::RobotModel> model;
  std::unique_ptr<model::RobotWorkspace> own;
  if (!plant) {
    model = simulation::plantModel(sc);
    own = std::make_unique<model::RobotWorkspace>(*model);
    plant = own.get();
  }
  for (std::size_t c = 0; c < sc.contacts.size(); ++c) {
    out[c].reserve(run.trace.size());
    for (const auto& row : run.trace)
      out[c].push_back(contactEnergyAt(sc.contacts[c], *plant, row));
  }
  return out;
}

PropertyResult contactEnergy(const simulation::Scenario& sc, const simulation::RunResult& run,
                             model::RobotWorkspace* plant) {
  PropertyResult p{"contact_energy", sc.name, true, 0.0, 1.0, ""};
  if (sc.contacts.empty()) {
    p.detail = "no contacts in the scenario";
    return p;
  }
  const auto series = contactEnergySeries(sc, run, plant);
  ContactEnergySample worst;
  std::size_t worst_contact = 0;
  for (std::size_t c = 0; c < series.size(); ++c)
    for (const ContactEnergySample& e : series[c])
      if (e.ratio > worst.ratio) worst = e, worst_contact = c;
  p.value = worst.ratio;
  p.pass = p.value <= p.limit;
  const simulation::ContactPoint& at = sc.contacts[worst_contact];
  const auto permissible = [&](double m_R) { return at.region.permissibleSpeed(at.contact, m_R); };
  p.detail =
      worst.ratio == 0.0
          ? fmt::format("{} contact point(s); none moved", sc.contacts.size())
          : fmt::format(
                "largest ½ μ v² / L_max {:.4g} at contact {} ({} [{:g}, {:g}, {:g}] m, {} {}) at "
                "t = {:.3f} s: |v| {:.4g} m/s, m_R {:.4g} kg, m_H {:g} kg, μ {:.4g} kg, ½ μ v² "
                "{:.4g} J against L_max = F²/(2k) {:.4g} J; permissible speed there {:.4g} m/s",
                worst.ratio, worst_contact, at.link, at.point.x(), at.point.y(), at.point.z(),
                at.region.name, model::toString(at.contact), worst.t, worst.speed_m_s,
                worst.robot_mass_kg, at.region.effective_mass_kg, worst.reduced_mass_kg,
                worst.energy_J, at.energy_limit_J, permissible(worst.robot_mass_kg));
  return p;
}

StructuralChecks structuralChecks(const simulation::Scenario& sc, const simulation::RunResult& run,
                                  model::RobotWorkspace& robot, int stride, int random_configs,
                                  const CoriolisMatrixFn& coriolis_matrix) {
  const CoriolisMatrixFn C_of =
      coriolis_matrix ? coriolis_matrix
                      : [&robot](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
                          return robot.coriolisMatrix(q, qd);
                        };
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> states;
  for (std::size_t k = 0; k < run.trace.size(); k += static_cast<std::size_t>(std::max(stride, 1)))
    states.emplace_back(run.trace[k].q, run.trace[k].qd);
  const std::size_t on_trajectory = states.size();
  std::mt19937 rng(20261214);
  const int n = robot.dof();
  for (int s = 0; s < random_configs; ++s) {
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) {
      const auto& lim = robot.chain().joints[i].limits;
      const double lo = std::isfinite(lim.lower) ? lim.lower : -M_PI;
      const double hi = std::isfinite(lim.upper) ? lim.upper : M_PI;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      qd[i] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    }
    states.emplace_back(q, qd);
  }
  double skew = 0.0, cor = 0.0, eig = INFINITY;
  for (const auto& [q, qd] : states) {
    const Eigen::MatrixXd C = C_of(q, qd);
    skew = std::max(skew, skewSymmetryResidual(robot.massMatrixDerivative(q, qd), C));
    cor = std::max(cor, coriolisResidual(C, qd, robot.coriolis(q, qd)));
    eig = std::min(eig, smallestEigenvalue(robot.massMatrix(q)));
  }
  const std::string where =
      fmt::format("{} states on the trajectory and {} random ones inside the joint limits",
                  on_trajectory, random_configs);
  StructuralChecks out;
  out.skew_symmetry = {
      "skew_symmetry",
      sc.name,
      skew <= 1e-9,
      skew,
      1e-9,
      fmt::format("largest ‖N + Nᵀ‖/(‖Ṁ‖ + 2‖C‖), N = Ṁ − 2C: {:.3g} over {}", skew, where)};
  out.coriolis_consistency = {
      "coriolis_consistency",
      sc.name,
      cor <= 1e-9,
      cor,
      1e-9,
      fmt::format(
          "largest ‖C q̇ − c‖/max(‖C q̇‖, ‖c‖) against Simbody's inverse dynamics: {:.3g} over {}",
          cor, where)};
  out.mass_matrix_pd = {"mass_matrix_pd",
                        sc.name,
                        eig > 0.0,
                        eig,
                        0.0,
                        fmt::format("smallest eigenvalue of M {:.4g} kg·m² over {}", eig, where)};
  return out;
}

}  // namespace ecpd::verification
