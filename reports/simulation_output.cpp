#include "reports/simulation_output.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstddef>

#include "reports/atomic_file.h"
#include "verification/properties.h"

namespace ecpd::reports {
namespace {

nlohmann::json vec(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

template <class T>
nlohmann::json optional(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// One CSV number, after a comma unless it opens the row: printf's %.10g (10 significant
// digits, correctly rounded), by std::to_chars, which gives those bytes at about 0.7× the
// time of fmt's "{:.10g}" (the CSVs' formatting is most of an output's time). A NaN is "nan"
// whatever its sign bit (the law's s is NaN where a = b = 0).
void put(fmt::memory_buffer& b, double x, bool first = false) {
  if (!first) b.push_back(',');
  if (std::isnan(x)) {
    b.append(std::string_view("nan"));
    return;
  }
  char digits[32];  // "-1.234567891e-308" is 17
  const auto end = std::to_chars(digits, digits + sizeof digits, x, std::chars_format::general, 10);
  b.append(digits, end.ptr);
}

// The CSVs in pieces of about 1 MiB, handed to `sink` (a string, or a file being written), so
// that a long trace is never whole in memory.
constexpr std::size_t kPiece = 1u << 20;

template <class Sink>
void traceCsvTo(const simulation::RunResult& run, Sink&& sink) {
  std::string header = "t";
  for (const char* prefix : {"q_", "qd_", "qref_", "tau_", "kp_", "kd_"})
    for (const auto& j : run.joints) header += std::string(",") + prefix + j;
  header += ",T,U,L,L_ctrl,r,r_T,a,b,s,V,Vdot_formula,Vdot_measured,P_ext\n";
  sink(header.data(), header.size());
  fmt::memory_buffer b;
  for (const auto& row : run.trace) {
    put(b, row.t, true);
    for (const auto* v : {&row.q, &row.qd, &row.q_ref, &row.tau, &row.kp, &row.kd})
      for (int i = 0; i < v->size(); ++i) put(b, (*v)[i]);
    for (double x : {row.T, row.U, row.L, row.L_ctrl, row.r, row.r_T, row.a, row.b, row.s, row.V,
                     row.Vdot_formula, row.Vdot_measured, row.P_ext})
      put(b, x);
    b.push_back('\n');
    if (b.size() >= kPiece) sink(b.data(), b.size()), b.clear();
  }
  sink(b.data(), b.size());
}

template <class Sink>
void budgetCsvTo(const simulation::RunResult& run, Sink&& sink) {
  std::string header = "t,dV_flow,dV_gain,dV_reference";
  for (int b = 0; b < simulation::kBudgetTerms; ++b)
    header += std::string(",") + simulation::budgetTermName(b);
  for (const auto& j : run.joints) header += ",tau_cmd_" + j;
  header += "\n";
  sink(header.data(), header.size());
  fmt::memory_buffer b;
  for (const auto& row : run.trace) {
    put(b, row.t, true);
    for (double x : {row.dV_flow, row.dV_gain, row.dV_reference}) put(b, x);
    for (int k = 0; k < simulation::kBudgetTerms; ++k) put(b, row.budget[k]);
    for (int i = 0; i < row.tau_cmd.size(); ++i) put(b, row.tau_cmd[i]);
    b.push_back('\n');
    if (b.size() >= kPiece) sink(b.data(), b.size()), b.clear();
  }
  sink(b.data(), b.size());
}

}  // namespace

std::string traceCsv(const simulation::RunResult& run) {
  std::string out;
  traceCsvTo(run, [&out](const char* p, std::size_t n) { out.append(p, n); });
  return out;
}

std::string budgetCsv(const simulation::RunResult& run) {
  std::string out;
  budgetCsvTo(run, [&out](const char* p, std::size_t n) { out.append(p, n); });
  return out;
}

std::string contactEnergyCsv(const simulation::Scenario& sc, const simulation::RunResult& run) {
  // One column per contact, by index (summary.json's `contacts` names them): ½ μ v² / L_max.
  std::string out = "t";
  for (std::size_t c = 0; c < sc.contacts.size(); ++c) out += fmt::format(",ratio_{}", c);
  out += "\n";
  const auto series = verification::contactEnergySeries(sc, run);
  fmt::memory_buffer b;
  for (std::size_t k = 0; k < run.trace.size(); ++k) {
    put(b, run.trace[k].t, true);
    for (const auto& s : series) put(b, s[k].ratio);
    b.push_back('\n');
  }
  return out + fmt::to_string(b);
}

nlohmann::json summaryJson(const simulation::Scenario& sc, const simulation::RunResult& run) {
  const auto& s = run.summary;
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["joints"] = run.joints;
  j["energy_limit_J"] = sc.controller.law.energy_limit;
  j["energy_limit_source"] = sc.energy_limit_source;  // "value" or "body_region:REGION:CONTACT"
  j["armature_kg_m2"] = vec(sc.armature);
  j["peak_energy_J"] = s.peak_energy_J;
  j["peak_kinetic_J"] = s.peak_kinetic_J;
  j["peak_potential_J"] = s.peak_potential_J;
  j["time_over_limit_s"] = s.time_over_limit_s;
  j["first_limit_crossing_s"] = optional(s.first_limit_crossing_s);
  j["max_abs_error_rad"] = vec(s.max_abs_error_rad);
  j["settle_time_s"] = optional(s.settle_time_s);
  j["peak_torque_Nm"] = vec(s.peak_torque_Nm);
  j["peak_stop_energy_J"] = s.peak_stop_energy_J;
  j["limit_crossings_s"] = s.limit_crossings_s;
  j["power_budget_integrated"] = run.budgeted;  // budget.csv holds evidence only when true
  j["integrator"] = {{"method", integrators::toString(sc.method)},
                     {"rtol", sc.tolerances.rtol},
                     {"atol", sc.tolerances.atol},
                     {"steps", s.integrator.steps},
                     {"rhs_evals", s.integrator.rhs_evaluations},
                     {"error_test_failures", s.integrator.error_test_failures},
                     {"solver_failures", s.integrator.solver_failures},
                     {"restarts", s.integrator.restarts},
                     {"wall_s", s.wall_s}};
  if (!s.failure.empty()) j["failure"] = s.failure;
  if (!sc.contacts.empty()) {
    nlohmann::json contacts = nlohmann::json::array();
    for (const auto& c : sc.contacts)
      contacts.push_back({{"link", c.link},
                          {"point_m", {c.point.x(), c.point.y(), c.point.z()}},
                          {"body_region", c.region.name},
                          {"contact", model::toString(c.contact)},
                          {"energy_limit_J", c.energy_limit_J},
                          {"effective_body_mass_kg", c.region.effective_mass_kg}});
    j["contacts"] = contacts;  // contact_energy.csv's columns ratio_0, ratio_1, ... in this order
  }
  return j;
}

void writeSimulation(const std::string& dir, const simulation::Scenario& sc,
                     const simulation::RunResult& run) {
  AtomicFileWriter trace(dir + "/trace.csv");
  traceCsvTo(run, [&trace](const char* p, std::size_t n) { trace.write(p, n); });
  trace.commit();
  AtomicFileWriter budget(dir + "/budget.csv");
  budgetCsvTo(run, [&budget](const char* p, std::size_t n) { budget.write(p, n); });
  budget.commit();
  writeFileAtomically(dir + "/summary.json", summaryJson(sc, run).dump(2) + "\n");
  if (!sc.contacts.empty())
    writeFileAtomically(dir + "/contact_energy.csv", contactEnergyCsv(sc, run));
}

}  // namespace ecpd::reports
