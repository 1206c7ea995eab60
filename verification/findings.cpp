#include "verification/findings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "verification/campaign.h"
#include "verification/properties.h"

namespace ecpd::verification {
namespace {

using controller::ControllerType;
using controller::EnergyFeedback;
using controller::Stability;

bool sampledAdaptive(const simulation::Scenario& sc) {
  return sc.controller.type == ControllerType::Adaptive && sc.controller.rate_hz > 0.0;
}

// Algorithm 1 (eq. 4.17) when s < 0: a > 0 and the law lowers K_p (b < 0). Line 8 then sets
// K_p = η(s K_pc + (1 − s) K_pp), which for s < 0 lies beyond K_pp on the side away from K_pc.
// Says when the first such rise happens, and whether that is before the first push: with the
// wrist's sampled-data limit cycle the runaway needs no push to start.
std::optional<Finding> algorithm1NegativeS(const ScenarioOutcome& o) {
  const simulation::Scenario& sc = o.scenario;
  if (!sampledAdaptive(sc) || sc.controller.stability != Stability::Thesis) return std::nullopt;
  const auto& tr = o.run.trace;
  long negative = 0, rose = 0;
  double largest_rise = 0.0, largest_rise_t = 0.0, first_rise_t = -1.0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    if (!(tr[k].s < 0.0)) continue;
    ++negative;
    if (appliedB(sc, tr[k], tr[k - 1], 1.0 / sc.controller.rate_hz) > 0.0) {
      ++rose;
      if (first_rise_t < 0.0) first_rise_t = tr[k].t;
    }
    const double rise = (tr[k].kp - tr[k - 1].kp).maxCoeff();
    if (rise > largest_rise) largest_rise = rise, largest_rise_t = tr[k].t;
  }
  Finding f{"algorithm1_negative_s",       sc.name, "What Algorithm 1 does when s < 0",
            static_cast<double>(negative), "ticks", ""};
  if (negative == 0) {
    f.text =
        fmt::format("s was never negative over {} ticks (η = {}).", tr.size(), sc.controller.eta);
  } else {
    f.text = fmt::format(
        "s < 0 on {} of {} ticks (the law lowered K_p while a > 0). Line 8 of Algorithm 1 (eq. "
        "4.17, η = {}) "
        "then moves K_p beyond K_pp, away from K_pc: the applied gains rose on {} of those ticks "
        "(b > 0 with "
        "the applied gains), by up to {:.4g} N·m/rad in one tick (t = {:.3f} s), where the law "
        "asked them to fall.",
        negative, tr.size(), sc.controller.eta, rose, largest_rise, largest_rise_t);
    if (first_rise_t >= 0.0) {
      double first_push = INFINITY;
      for (const auto& d : sc.disturbances) first_push = std::min(first_push, d.start);
      f.text += fmt::format(" The first such rise is at t = {:.3f} s, {}.", first_rise_t,
                            std::isinf(first_push) ? "in a run with no push"
                            : first_rise_t < first_push
                                ? fmt::format("before the first push begins ({:g} s)", first_push)
                                : fmt::format("after the first push began ({:g} s)", first_push));
    }
  }
  return f;
}

// With energy_feedback: previous, r is computed from U with the last tick's gains: right after
// a reference step the error jumps and the energy the law sees (L_ctrl) departs from L.
std::optional<Finding> lctrlDeparture(const ScenarioOutcome& o) {
  const simulation::Scenario& sc = o.scenario;
  if (!sampledAdaptive(sc) || sc.reference_steps.empty()) return std::nullopt;
  const auto& tr = o.run.trace;
  double worst = 0.0, worst_t = 0.0, L_at = 0.0, Lctrl_at = 0.0;
  for (const auto& step : sc.reference_steps)
    for (const auto& row : tr) {
      if (row.t < step.t || row.t > step.t + 0.5) continue;
      const double d = std::abs(row.L_ctrl - row.L);
      if (d > worst) worst = d, worst_t = row.t, L_at = row.L, Lctrl_at = row.L_ctrl;
    }
  const char* feedback =
      sc.controller.energy_feedback == EnergyFeedback::Previous ? "previous" : "consistent";
  Finding f{"lctrl_departure_after_reference_step",
            sc.name,
            "How far L_ctrl (the energy the law sees) departs from L after a reference step",
            worst,
            "J",
            ""};
  f.text = fmt::format(
      "energy_feedback: {}. Within 0.5 s of each reference step, |L_ctrl − L| peaks at {:.4g} J at "
      "t = {:.3f} s "
      "(L = {:.4g} J, L_ctrl = {:.4g} J; L_lim = {} J): {:.1f} % of L_lim.",
      feedback, worst, worst_t, L_at, Lctrl_at, sc.controller.law.energy_limit,
      100.0 * worst / sc.controller.law.energy_limit);
  return f;
}

// After the last push the energy drops, r rises towards 1 and K_p recovers to K_po: does L
// cross L_lim while it does?
std::optional<Finding> energyWhileGainsRecover(const ScenarioOutcome& o) {
  const simulation::Scenario& sc = o.scenario;
  if (sc.controller.type != ControllerType::Adaptive || sc.disturbances.empty())
    return std::nullopt;
  const auto& tr = o.run.trace;
  const double end = sc.lastDisturbanceEnd(), limit = sc.controller.law.energy_limit;
  double peak = 0.0, peak_t = end, over = 0.0;
  std::optional<double> first_crossing;
  bool above_before = false, over_at_end = false;
  bool first = true;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    if (tr[k].t < end) continue;
    const bool above = tr[k].L > limit;
    if (first)
      above_before = over_at_end = above;
    else if (above && !above_before && !first_crossing)
      first_crossing = tr[k].t;
    if (!first && above) over += tr[k].t - tr[k - 1].t;
    if (tr[k].L > peak) peak = tr[k].L, peak_t = tr[k].t;
    above_before = above;
    first = false;
  }
  Finding f{"energy_while_gains_recover",
            sc.name,
            "Does L cross L_lim while the gains recover after the push?",
            peak,
            "J",
            ""};
  f.text = fmt::format(
      "After the last push ends (t = {:.3f} s) L peaks at {:.4g} J at t = {:.3f} s against L_lim = "
      "{} J; {} "
      "Time over the limit after the push: {:.3f} s (sampled at the ticks).",
      end, peak, peak_t, limit,
      first_crossing
          ? fmt::format("it crosses the limit upward at t = {:.3f} s while the gains recover.",
                        *first_crossing)
          : std::string(over_at_end ? "it is over the limit when the push ends."
                                    : "it does not cross the limit."),
      over);
  return f;
}

const ScenarioOutcome* findScenario(const std::vector<ScenarioOutcome>& all,
                                    const std::string& name) {
  for (const auto& o : all)
    if (o.scenario.name == name) return &o;
  return nullptr;
}

std::optional<double> quantity(const ScenarioOutcome& o, const std::string& q) {
  const simulation::RunSummary& s = o.run.summary;
  if (q == "peak_energy_J") return s.peak_energy_J;
  if (q == "peak_potential_J") return s.peak_potential_J;
  if (q == "time_over_limit_s") return s.time_over_limit_s;
  if (q == "settle_time_s") return s.settle_time_s;
  if (q == "peak_stop_energy_J") return s.peak_stop_energy_J;
  if (q ==
      "deflection_rad") {  // the settle joint's largest |q − q_ref|, else the largest of any joint
    if (s.max_abs_error_rad.size() == 0) return std::nullopt;
    if (o.scenario.settle)
      for (std::size_t i = 0; i < o.run.joints.size(); ++i)
        if (o.run.joints[i] == o.scenario.settle->joint) return s.max_abs_error_rad[i];
    return s.max_abs_error_rad.maxCoeff();
  }
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& claimQuantities() {
  static const std::vector<std::string> names{"peak_energy_J",     "peak_potential_J",
                                              "time_over_limit_s", "settle_time_s",
                                              "deflection_rad",    "peak_stop_energy_J"};
  return names;
}

std::vector<Finding> computeFindings(const std::vector<ScenarioOutcome>& scenarios) {
  std::vector<Finding> out;
  for (const auto& o : scenarios)
    for (auto f : {algorithm1NegativeS(o), lctrlDeparture(o), energyWhileGainsRecover(o)})
      if (f) out.push_back(*f);
  return out;
}

std::vector<ClaimCheck> checkClaims(const std::vector<ClaimSpec>& claims,
                                    const std::vector<ScenarioOutcome>& scenarios) {
  std::vector<ClaimCheck> out;
  for (const auto& c : claims) {
    ClaimCheck k{c.claim, c.scenario, c.quantity, "", c.thesis, std::nullopt, false, c.why};
    if (c.op == "above")
      k.condition = fmt::format("> {}", c.lo);
    else if (c.op == "below")
      k.condition = fmt::format("< {}", c.hi);
    else
      k.condition = fmt::format("within [{}, {}]", c.lo, c.hi);
    if (const ScenarioOutcome* o = findScenario(scenarios, c.scenario))
      k.ecpd = quantity(*o, c.quantity);
    if (k.ecpd) {
      const double v = *k.ecpd;
      k.holds = c.op == "above" ? v > c.lo : c.op == "below" ? v < c.hi : (v >= c.lo && v <= c.hi);
    }
    out.push_back(k);
  }
  return out;
}

}  // namespace ecpd::verification
