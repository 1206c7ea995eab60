#include "simulation/scenario.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "common/paths.h"
#include "model/urdf_chain.h"
#include "common/yaml_reader.h"

namespace ecpd::simulation {

// --set a.b.0.c=VALUE on the YAML tree (VALUE parsed as YAML).
void applyOverride(YAML::Node root, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected KEY=VALUE, e.g. controller.kd_max=30",
                                 assignment));
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("--set '{}': the value is not valid YAML: {}", assignment, e.msg));
  }
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot; (dot = path.find('.', from)) != std::string::npos; from = dot + 1)
    parts.push_back(path.substr(from, dot - from));
  parts.push_back(path.substr(from));
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node here = chain.back();
    const std::string& key = parts[i];
    if (here.IsSequence()) {
      std::size_t index = 0;
      try {
        index = std::stoul(key);
      } catch (const std::exception&) {
        throw InputError(fmt::format("--set {}: '{}' indexes a list, expected a number", path, key));
      }
      if (index >= here.size())
        throw InputError(fmt::format("--set {}: {}: index {} out of range (the list has {})",
                                     path, source, index, here.size()));
      chain.push_back(here[index]);
    } else {
      chain.push_back(here[key]);
    }
  }
  YAML::Node last = chain.back();
  if (last.IsSequence()) {
    std::size_t index = 0;
    try {
      index = std::stoul(parts.back());
    } catch (const std::exception&) {
      throw InputError(fmt::format("--set {}: '{}' indexes a list, expected a number", path, parts.back()));
    }
    if (index >= last.size())
      throw InputError(fmt::format("--set {}: index {} out of range", path, index));
    last[index] = value;
  } else {
    last[parts.back()] = value;
  }
}

namespace {

controller::Stability stabilityFrom(const std::string& s) {
  return s == "thesis" ? controller::Stability::Thesis
         : s == "none" ? controller::Stability::None
                       : controller::Stability::Ros;
}

}  // namespace

double ForceDisturbance::magnitudeAt(double t) const {
  switch (profile) {
    case ForceProfile::Step:
      if (t < start || t >= end) return 0.0;
      return rise > 0.0 ? magnitude * std::min(1.0, (t - start) / rise) : magnitude;
    case ForceProfile::Ramp:
      if (t < start || t >= end) return 0.0;
      return magnitude * (t - start) / (end - start);
    case ForceProfile::Pulse:
      if (t < start || t > end) return 0.0;
      return magnitude * std::sin(M_PI * (t - start) / (end - start));
  }
  return 0.0;
}

std::vector<double> ForceDisturbance::switchTimes() const {
  std::vector<double> times{start, end};
  if (profile == ForceProfile::Step && rise > 0.0 && start + rise < end) times.push_back(start + rise);
  return times;
}

const Eigen::VectorXd& Scenario::referenceAt(double t) const {
  const Eigen::VectorXd* q = &q_ref;
  for (const auto& step : reference_steps)
    if (t >= step.t) q = &step.q;
  return *q;
}

double Scenario::lastDisturbanceEnd() const {
  double end = 0.0;
  for (const auto& d : disturbances) end = std::max(end, d.end);
  return end;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}: line {}: not valid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  for (const auto& o : overrides) applyOverride(root, o, source);
  const Reader r(source);
  if (!root.IsMap()) r.fail("(top level)", "expected a mapping of scenario fields");
  r.onlyKeys(root, "", {"name", "role", "expect", "model", "controller", "initial", "reference",
                        "disturbances", "duration", "settle", "integrator"});
  Scenario sc;
  sc.source = source;
  sc.name = root["name"] ? r.text(root["name"], "name")
                         : std::filesystem::path(source).stem().string();
  sc.role = r.choice(root, "role", "role", {"subject", "baseline"}, "subject");
  if (const YAML::Node e = root["expect"]) {
    if (!e.IsMap()) r.fail("expect", "expected a mapping of property: pass | fail");
    static const std::set<std::string> known{"energy_bound", "lyapunov_identity", "stability_condition",
                                             "skew_symmetry", "coriolis_consistency", "mass_matrix_pd",
                                             "gain_positivity", "convergence", "integrator_agreement"};
    for (const auto& kv : e) {
      const std::string prop = kv.first.as<std::string>();
      if (!known.count(prop)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        r.fail("expect." + prop, "unknown property (expected one of: " + list + ")");
      }
      const std::string v = r.text(kv.second, "expect." + prop);
      if (v != "pass" && v != "fail") r.fail("expect." + prop, "'" + v + "', expected pass | fail");
      sc.expect[prop] = v;
    }
  }

  // --- model ---
  const YAML::Node model = root["model"];
  std::string urdf = bundledFile(kBundledUrdf);
  if (model) {
    r.onlyKeys(model, "model", {"urdf", "base", "tip", "joint_friction", "joint_stops", "mass_scale"});
    if (model["urdf"]) {
      urdf = r.text(model["urdf"], "model.urdf");
      // Relative to the scenario's folder first, then to the bundled data.
      const auto beside = std::filesystem::path(source).parent_path() / urdf;
      urdf = std::filesystem::exists(beside) ? beside.string() : bundledFile(urdf);
    }
    if (model["base"]) sc.base = r.text(model["base"], "model.base");
    if (model["tip"]) sc.tip = r.text(model["tip"], "model.tip");
    sc.joint_friction = r.choice(model, "joint_friction", "model.joint_friction", {"none", "urdf"}, "none") == "urdf";
    sc.joint_stops = r.choice(model, "joint_stops", "model.joint_stops", {"urdf", "none"}, "urdf") == "urdf";
    sc.mass_scale = r.number(model, "mass_scale", "model.mass_scale", 1.0);
    if (!(sc.mass_scale > 0.0)) r.fail("model.mass_scale", "expected a number > 0");
  }
  sc.urdf = urdf;
  model::ChainOptions chain_options;
  chain_options.base = sc.base;
  chain_options.tip = sc.tip;
  const model::Chain chain = model::loadUrdfChain(sc.urdf, chain_options);
  const int n = chain.dof();

  // --- controller ---
  const YAML::Node c = root["controller"];
  if (!c) r.fail("controller", "missing (controller.type is required)");
  r.onlyKeys(c, "controller", {"type", "rate_hz", "kp0", "kd0", "kd_max", "energy_limit", "alpha",
                               "beta", "stability", "eta", "gain_rise_rate", "energy_feedback",
                               "torque_limits"});
  if (!c["type"]) r.fail("controller.type", "missing, expected adaptive | pd");
  sc.controller.type = r.choice(c, "type", "controller.type", {"adaptive", "pd"}, "adaptive") == "pd"
                ? controller::ControllerType::Pd
                : controller::ControllerType::Adaptive;
  sc.controller.rate_hz = r.number(c, "rate_hz", "controller.rate_hz", 1000.0);
  if (sc.controller.rate_hz < 0.0) r.fail("controller.rate_hz", "expected ≥ 0 (0 = continuous-time law)");
  sc.controller.law.kp0 = c["kp0"] ? r.jointVector(c["kp0"], "controller.kp0", n) : Eigen::VectorXd::Constant(n, 10.0);
  sc.controller.law.kd0 = c["kd0"] ? r.jointVector(c["kd0"], "controller.kd0", n) : Eigen::VectorXd::Constant(n, 6.0);
  sc.controller.law.kd_max = c["kd_max"] ? r.jointVector(c["kd_max"], "controller.kd_max", n) : Eigen::VectorXd::Constant(n, 20.0);
  for (const auto& [v, what] : {std::pair{&sc.controller.law.kp0, "kp0"}, {&sc.controller.law.kd0, "kd0"}, {&sc.controller.law.kd_max, "kd_max"}})
    for (int i = 0; i < n; ++i)
      if ((*v)[i] < 0.0)
        r.fail(fmt::format("controller.{}", what),
               fmt::format("{} for {} is negative, expected gains ≥ 0", (*v)[i], chain.joints[i].name));
  sc.controller.law.energy_limit = r.number(c, "energy_limit", "controller.energy_limit", 0.8);
  if (!(sc.controller.law.energy_limit > 0.0)) r.fail("controller.energy_limit", "expected L_lim > 0 J");
  sc.controller.law.alpha = r.number(c, "alpha", "controller.alpha", 10.0);
  const bool adaptive = sc.controller.type == controller::ControllerType::Adaptive;  // the law's own parameters
  if (adaptive && !(sc.controller.law.alpha > 1.0)) r.fail("controller.alpha", fmt::format("{}, expected α > 1 (thesis eq. 3.8)", sc.controller.law.alpha));
  sc.controller.law.beta = r.number(c, "beta", "controller.beta", std::min(0.6, 0.75 * sc.controller.law.energy_limit));
  if (adaptive && !(sc.controller.law.beta > 0.0 && sc.controller.law.beta < sc.controller.law.energy_limit))
    r.fail("controller.beta", fmt::format("{}, expected 0 < β < energy_limit = {} (thesis eq. 3.8)", sc.controller.law.beta, sc.controller.law.energy_limit));
  const bool continuous = sc.controller.rate_hz == 0.0;
  const std::string stability = r.choice(c, "stability", "controller.stability", {"ros", "thesis", "none"}, continuous ? "none" : "ros");
  sc.controller.stability = stabilityFrom(stability);
  sc.controller.eta = r.number(c, "eta", "controller.eta", 1.0);
  if (!(sc.controller.eta > 0.0 && sc.controller.eta <= 1.0)) r.fail("controller.eta", fmt::format("{}, expected 0 < η ≤ 1", sc.controller.eta));
  sc.controller.gain_rise_rate = r.number(c, "gain_rise_rate", "controller.gain_rise_rate", 0.01);
  if (sc.controller.gain_rise_rate < 0.0) r.fail("controller.gain_rise_rate", "expected ≥ 0 N·m/rad per tick");
  const std::string feedback = r.choice(c, "energy_feedback", "controller.energy_feedback", {"previous", "consistent"}, continuous ? "consistent" : "previous");
  sc.controller.energy_feedback = feedback == "consistent" ? controller::EnergyFeedback::Consistent
                                                : controller::EnergyFeedback::Previous;
  if (continuous && sc.controller.type == controller::ControllerType::Adaptive) {
    // Both need a previous tick, which the continuous-time law does not have.
    if (sc.controller.stability != controller::Stability::None)
      r.fail("controller.stability", "'" + stability + "' needs a sampled controller (rate_hz > 0); the continuous-time law takes none");
    if (sc.controller.energy_feedback != controller::EnergyFeedback::Consistent)
      r.fail("controller.energy_feedback", "'previous' needs a sampled controller (rate_hz > 0); the continuous-time law takes consistent");
  }
  sc.controller.torque_limits = r.choice(c, "torque_limits", "controller.torque_limits", {"urdf", "none"}, "urdf") == "urdf";

  // --- initial state, reference ---
  sc.q0 = Eigen::VectorXd::Zero(n);
  sc.qd0 = Eigen::VectorXd::Zero(n);
  if (const YAML::Node init = root["initial"]) {
    r.onlyKeys(init, "initial", {"q", "qd"});
    if (init["q"]) sc.q0 = r.jointVector(init["q"], "initial.q", n);
    if (init["qd"]) sc.qd0 = r.jointVector(init["qd"], "initial.qd", n);
  }
  sc.q_ref = sc.q0;
  if (const YAML::Node ref = root["reference"]) {
    r.onlyKeys(ref, "reference", {"q", "steps"});
    if (ref["q"]) sc.q_ref = r.jointVector(ref["q"], "reference.q", n);
    if (const YAML::Node steps = ref["steps"]) {
      if (!steps.IsSequence()) r.fail("reference.steps", "expected a list of {t, q}");
      double last = -INFINITY;
      for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string f = fmt::format("reference.steps[{}]", i);
        r.onlyKeys(steps[i], f, {"t", "q"});
        if (!steps[i]["t"] || !steps[i]["q"]) r.fail(f, "expected both t and q");
        ReferenceStep step{r.number(steps[i]["t"], f + ".t"), r.jointVector(steps[i]["q"], f + ".q", n)};
        if (step.t < 0.0 || step.t <= last) r.fail(f + ".t", "expected times ≥ 0 in increasing order");
        last = step.t;
        sc.reference_steps.push_back(step);
      }
    }
  }

  // --- disturbances ---
  if (const YAML::Node ds = root["disturbances"]) {
    if (!ds.IsSequence()) r.fail("disturbances", "expected a list");
    for (std::size_t i = 0; i < ds.size(); ++i) {
      const std::string f = fmt::format("disturbances[{}]", i);
      const YAML::Node d = ds[i];
      r.onlyKeys(d, f, {"type", "link", "point", "direction", "magnitude", "start", "end", "profile", "rise"});
      r.choice(d, "type", f + ".type", {"force"}, "force");
      ForceDisturbance fd;
      if (!d["link"]) r.fail(f + ".link", "missing");
      fd.link = r.text(d["link"], f + ".link");
      if (!chain.links.count(fd.link) || chain.links.at(fd.link).body < 0)
        r.fail(f + ".link", "'" + fd.link + "' is not a moving link of the chain " + sc.base + " -> " + sc.tip);
      if (d["point"]) fd.point = r.vector3(d["point"], f + ".point");
      const YAML::Node dir = d["direction"];
      if (!dir) r.fail(f + ".direction", "missing, expected {tangent_of: JOINT} or [x, y, z]");
      if (dir.IsMap()) {
        r.onlyKeys(dir, f + ".direction", {"tangent_of"});
        fd.tangent_of = r.text(dir["tangent_of"], f + ".direction.tangent_of");
        if (chain.jointIndex(fd.tangent_of) < 0)
          r.fail(f + ".direction.tangent_of", "'" + fd.tangent_of + "' is not a joint of the chain");
      } else {
        fd.world_direction = r.vector3(dir, f + ".direction");
        if (fd.world_direction.norm() < 1e-12) r.fail(f + ".direction", "the zero vector has no direction");
        fd.world_direction.normalize();
      }
      if (!d["magnitude"]) r.fail(f + ".magnitude", "missing (newtons)");
      fd.magnitude = r.number(d["magnitude"], f + ".magnitude");
      if (!d["start"] || !d["end"]) r.fail(f, "expected start and end (seconds)");
      fd.start = r.number(d["start"], f + ".start");
      fd.end = r.number(d["end"], f + ".end");
      if (fd.start < 0.0) r.fail(f + ".start", "expected ≥ 0 s");
      if (!(fd.end > fd.start)) r.fail(f + ".end", fmt::format("{} s ends before it starts ({} s)", fd.end, fd.start));
      const std::string profile = r.choice(d, "profile", f + ".profile", {"step", "ramp", "pulse"}, "step");
      fd.profile = profile == "ramp" ? ForceProfile::Ramp : profile == "pulse" ? ForceProfile::Pulse : ForceProfile::Step;
      fd.rise = r.number(d, "rise", f + ".rise", 0.0);
      if (fd.rise < 0.0) r.fail(f + ".rise", "expected ≥ 0 s");
      if (fd.rise > 0.0 && fd.profile != ForceProfile::Step) r.fail(f + ".rise", "only a step has a rise");
      sc.disturbances.push_back(fd);
    }
  }

  if (!root["duration"]) r.fail("duration", "missing (seconds of simulated time)");
  sc.duration = r.number(root["duration"], "duration");
  if (!(sc.duration > 0.0)) r.fail("duration", "expected > 0 s");

  if (const YAML::Node s = root["settle"]) {
    r.onlyKeys(s, "settle", {"joint", "band", "relative_to"});
    SettleSpec spec;
    if (!s["joint"]) r.fail("settle.joint", "missing");
    spec.joint = r.text(s["joint"], "settle.joint");
    if (chain.jointIndex(spec.joint) < 0) r.fail("settle.joint", "'" + spec.joint + "' is not a joint of the chain");
    spec.band = r.number(s, "band", "settle.band", 0.02);
    if (!(spec.band > 0.0)) r.fail("settle.band", "expected > 0");
    spec.relative_to = r.choice(s, "relative_to", "settle.relative_to", {"reference", "deflection"}, "reference") == "deflection"
                           ? SettleRelativeTo::Deflection
                           : SettleRelativeTo::Reference;
    sc.settle = spec;
  }

  if (const YAML::Node in = root["integrator"]) {
    r.onlyKeys(in, "integrator", {"method", "rtol", "atol"});
    if (in["method"]) {
      try {
        sc.method = integrators::methodFromString(r.text(in["method"], "integrator.method"));
      } catch (const InputError& e) {
        r.fail("integrator.method", e.what());
      }
    }
    sc.tolerances.rtol = r.number(in, "rtol", "integrator.rtol", 1e-8);
    sc.tolerances.atol = r.number(in, "atol", "integrator.atol", 1e-10);
    if (!(sc.tolerances.rtol > 0.0) || !(sc.tolerances.atol > 0.0))
      r.fail("integrator", "rtol and atol must be > 0");
  }
  if (sc.method == integrators::Method::Rk4 && sc.controller.rate_hz == 0.0)
    r.fail("integrator.method", "rk4 takes its step from rate_hz, which is 0 (continuous); give rate_hz > 0 or another method");
  return sc;
}

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the scenario file", path));
  std::stringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path, overrides);
}

}  // namespace ecpd::simulation
