#include "tuning/tuning_spec.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "common/errors.h"
#include "common/yaml_reader.h"
#include "simulation/scenario_list.h"

namespace ecpd::tuning {
namespace {

// The law's current value of a parameter in a scenario (the default start point).
std::vector<double> currentValue(const simulation::Scenario& sc, const std::string& name,
                                 bool per_joint) {
  const auto& c = sc.controller;
  if (name == "alpha") return {c.law.alpha};
  if (name == "beta") return {c.law.beta};
  if (name == "eta") return {c.eta};
  if (name == "gain_rise_rate") return {c.gain_rise_rate};
  const Eigen::VectorXd& kd = c.law.kd_max;
  if (per_joint) return std::vector<double>(kd.data(), kd.data() + kd.size());
  return {kd.size() ? kd[0] : 0.0};
}

}  // namespace

TuningSpec loadTuningSpec(const std::string& path) {
  return parseTuningSpec(readInputFile(path, "tuning file", kMaxYamlBytes), path);
}

TuningSpec parseTuningSpec(const std::string& text, const std::string& path) {
  const YAML::Node root = loadYaml(text, path);
  const Reader r(path);
  r.onlyKeys(root, "",
             {"name", "training", "validation", "parameters", "objective", "constraints",
              "smooth_max_sharpness", "limits"});
  TuningSpec spec;
  spec.source = path;
  spec.name =
      root["name"] ? r.text(root["name"], "name") : std::filesystem::path(path).stem().string();
  spec.training = simulation::scenarioList(root["training"], path, "training");
  if (root["validation"])
    spec.validation = simulation::scenarioList(root["validation"], path, "validation");

  for (const auto& sc : spec.training)
    if (sc.controller.type != controller::ControllerType::Adaptive)
      r.fail("training",
             fmt::format(
                 "scenario '{}' is a PD baseline; only the adaptive law has parameters to tune",
                 sc.name));
  std::set<std::string> names;
  for (const auto* list : {&spec.training, &spec.validation})
    for (const auto& sc : *list)
      if (!names.insert(sc.name).second)
        r.fail("training/validation", fmt::format("two scenarios are named '{}'", sc.name));

  const YAML::Node params = root["parameters"];
  if (!params || !params.IsMap() || params.size() == 0)
    r.fail("parameters",
           "expected a mapping of at least one of alpha, beta, kd_max, eta, gain_rise_rate");
  r.onlyKeys(params, "parameters", {"alpha", "beta", "kd_max", "eta", "gain_rise_rate"});
  double smallest_limit = INFINITY;
  for (const auto& sc : spec.training)
    smallest_limit = std::min(smallest_limit, sc.controller.law.energy_limit);
  for (const auto& sc : spec.validation)
    smallest_limit = std::min(smallest_limit, sc.controller.law.energy_limit);
  const simulation::Scenario& first = spec.training.front();
  const int n = static_cast<int>(first.q0.size());
  for (const char* name : {"alpha", "beta", "kd_max", "eta", "gain_rise_rate"}) {
    const YAML::Node p = params[name];
    if (!p) continue;
    const std::string field = std::string("parameters.") + name;
    r.onlyKeys(p, field, {"lower", "upper", "start", "per_joint"});
    TunedParameter t;
    t.name = name;
    if (!p["lower"] || !p["upper"]) r.fail(field, "expected lower and upper bounds");
    t.lower = r.number(p["lower"], field + ".lower");
    t.upper = r.number(p["upper"], field + ".upper");
    if (p["per_joint"]) t.per_joint = r.boolean(p["per_joint"], field + ".per_joint");
    if (t.per_joint && t.name != "kd_max")
      r.fail(field + ".per_joint", "only kd_max may be per joint");
    if (t.lower > t.upper)
      r.fail(field, fmt::format("lower {} is above upper {}", t.lower, t.upper));
    const std::string what = t.name;
    if (what == "alpha" && !(t.lower > 1.0))
      r.fail(field + ".lower", "expected > 1 (α > 1, eq. 3.8)");
    if (what == "beta" && !(t.lower > 0.0)) r.fail(field + ".lower", "expected > 0 (β > 0)");
    if (what == "beta" && !(t.upper < smallest_limit))
      r.fail(field + ".upper",
             fmt::format("expected below every scenario's energy_limit ({} J): β < L_lim",
                         smallest_limit));
    if (what == "kd_max" && t.lower < 0.0) r.fail(field + ".lower", "expected ≥ 0");
    if (what == "eta" && !(t.lower > 0.0 && t.upper <= 1.0))
      r.fail(field, "expected 0 < lower ≤ upper ≤ 1 (0 < η ≤ 1)");
    if (what == "gain_rise_rate" && t.lower < 0.0) r.fail(field + ".lower", "expected ≥ 0");
    for (const auto& sc : spec.training) {
      if (what == "eta" && sc.controller.stability != controller::Stability::Thesis)
        r.fail(field, fmt::format("scenario '{}' does not use Algorithm 1 (stability: thesis), so "
                                  "η does nothing there",
                                  sc.name));
      if (what == "gain_rise_rate" && sc.controller.stability != controller::Stability::Ros)
        r.fail(field, fmt::format("scenario '{}' does not use the robot code's rule (stability: "
                                  "ros), so gain_rise_rate does nothing there",
                                  sc.name));
    }
    if (const YAML::Node s = p["start"]) {
      if (s.IsSequence()) {
        if (!t.per_joint) r.fail(field + ".start", "expected a number (per_joint is false)");
        if (static_cast<int>(s.size()) != n)
          r.fail(field + ".start", fmt::format("expected {} values, one per joint", n));
        for (std::size_t i = 0; i < s.size(); ++i)
          t.start.push_back(r.number(s[i], fmt::format("{}.start[{}]", field, i)));
      } else {
        t.start.assign(t.per_joint ? n : 1, r.number(s, field + ".start"));
      }
    } else {
      t.start =
          currentValue(first, t.name, t.per_joint);  // the thesis's values in the bundled files
    }
    for (double v : t.start)
      if (v < t.lower || v > t.upper)
        r.fail(field + ".start", fmt::format("{} is outside [{}, {}]", v, t.lower, t.upper));
    spec.parameters.push_back(t);
  }

  if (const YAML::Node o = root["objective"]) {
    r.onlyKeys(o, "objective", {"settle", "compliance", "peak_torque", "excess"});
    auto weight = [&](const char* key, double& w) {
      if (!o[key]) return;
      w = r.number(o[key], std::string("objective.") + key);
      if (w < 0.0) r.fail(std::string("objective.") + key, "expected a weight ≥ 0");
    };
    weight("settle", spec.weights.settle);
    weight("compliance", spec.weights.compliance);
    weight("peak_torque", spec.weights.peak_torque);
    weight("excess", spec.weights.excess);
    if (spec.weights.settle + spec.weights.compliance + spec.weights.peak_torque +
            spec.weights.excess ==
        0.0)
      r.fail("objective", "every weight is 0: nothing to minimise");
  }
  if (const YAML::Node c = root["constraints"]) {
    r.onlyKeys(c, "constraints", {"energy", "min_compliance_rad"});
    if (c["energy"]) spec.energy_constraint = r.boolean(c["energy"], "constraints.energy");
    if (c["min_compliance_rad"]) {
      spec.min_compliance_rad = r.number(c["min_compliance_rad"], "constraints.min_compliance_rad");
      if (*spec.min_compliance_rad <= 0.0)
        r.fail("constraints.min_compliance_rad", "expected > 0 rad");
    }
  }
  if (root["smooth_max_sharpness"]) {
    spec.smooth_max_sharpness = r.number(root["smooth_max_sharpness"], "smooth_max_sharpness");
    if (spec.smooth_max_sharpness < 1.0) r.fail("smooth_max_sharpness", "expected ≥ 1");
  }
  if (const YAML::Node l = root["limits"]) {
    r.onlyKeys(l, "limits", {"max_iterations", "max_wall_s"});
    if (l["max_iterations"]) {
      spec.max_iterations =
          static_cast<int>(r.integer(l["max_iterations"], "limits.max_iterations", 0, 100000));
    }
    if (l["max_wall_s"]) {
      spec.max_wall_s = r.number(l["max_wall_s"], "limits.max_wall_s");
      if (spec.max_wall_s <= 0.0) r.fail("limits.max_wall_s", "expected > 0 s");
    }
  }
  return spec;
}

}  // namespace ecpd::tuning
