#include "simulation/scenario.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/names.h"
#include "common/paths.h"
#include "common/yaml_reader.h"
#include "model/armature.h"
#include "model/body_regions.h"
#include "model/model_cache.h"
#include "model/urdf_chain.h"

namespace ecpd::simulation {

// --set a.b.0.c=VALUE on the YAML tree (VALUE parsed as YAML). Every step of the path must
// exist up to the last, which may be new.
void applyOverride(YAML::Node root, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  const std::string shown = printableForMessage(assignment, 120);
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        fmt::format("--set '{}': expected KEY=VALUE, e.g. controller.kd_max=30", shown));
  const std::string path = assignment.substr(0, eq);
  const YAML::Node value =
      loadYaml(assignment.substr(eq + 1), fmt::format("--set '{}': the value", shown));
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot; (dot = path.find('.', from)) != std::string::npos; from = dot + 1)
    parts.push_back(path.substr(from, dot - from));
  parts.push_back(path.substr(from));
  for (const auto& part : parts)
    if (part.empty())
      throw InputError(fmt::format("--set '{}': an empty step in the dotted path", shown));
  const std::string where = printableForMessage(path, 120);
  auto listIndex = [&](const YAML::Node& list, const std::string& key) {
    if (key.empty() || key.size() > 9 || key.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("--set {}: '{}' indexes a list, expected a number", where,
                                   printableForMessage(key)));
    const std::size_t index = std::stoul(key);
    if (index >= list.size())
      throw InputError(fmt::format("--set {}: {}: index {} out of range (the list has {})", where,
                                   printableForMessage(source), index, list.size()));
    return index;
  };
  YAML::Node here = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& key = parts[i];
    const bool last = i + 1 == parts.size();
    if (here.IsSequence()) {
      const std::size_t index = listIndex(here, key);
      if (last)
        here[index] = value;
      else
        here.reset(here[index]);
    } else if (here.IsMap() || (here.IsNull() && i == 0)) {
      if (last)
        here[key] = value;
      else if (!here[key].IsDefined() || here[key].IsNull())
        here[key] = YAML::Node(YAML::NodeType::Map), here.reset(here[key]);
      else
        here.reset(here[key]);
    } else {
      throw InputError(fmt::format(
          "--set {}: '{}' is a value, not a mapping or a list; expected a path to a field", where,
          i == 0 ? std::string("(top level)") : printableForMessage(parts[i - 1])));
    }
  }
}

// A run is a whole number of output periods (control ticks, or the continuous-time law's
// output instants), each a row of trace.csv: counted in floating point, so that no overflow
// turns a huge run into an empty one, and bounded.
void checkTickCount(const Scenario& sc, const Reader& r) {
  const double period = sc.outputPeriod();
  const double ticks = sc.duration / period;
  const std::string what =
      sc.controller.rate_hz > 0.0
          ? fmt::format("control periods of {:g} s (rate_hz {:g})", period, sc.controller.rate_hz)
          : fmt::format("output periods of {:g} s (the continuous-time law)", period);
  if (!(ticks >= 1.0 - 1e-9))
    r.fail("duration", fmt::format("{:g} s is shorter than one of the {}", sc.duration, what));
  if (ticks > static_cast<double>(kMaxTicks))
    r.fail("duration", fmt::format("{:g} s is {:.4g} {}; the limit is {} rows of trace",
                                   sc.duration, ticks, what, kMaxTicks));
  if (std::fabs(ticks - std::round(ticks)) > 1e-9 * ticks)
    r.fail("duration",
           fmt::format("{:g} s is not a whole number of {}; expected a multiple of {:g} s",
                       sc.duration, what, period));
}

// A file the scenario names: relative to the scenario's folder first, then to the bundled data.
std::string resolveBesideOrBundled(const std::string& source, const std::string& name) {
  const auto beside = std::filesystem::path(source).parent_path() / name;
  return std::filesystem::exists(beside) ? beside.string() : bundledFile(name);
}

// The body-region table, read once per scenario and only when something needs it.
class BodyTable {
 public:
  BodyTable(const Reader& r, std::string path, std::string field)
      : r_(r), path_(std::move(path)), field_(std::move(field)) {}
  const model::BodyModel& get() {
    if (!loaded_) {
      try {
        table_ = model::loadBodyModel(path_);
      } catch (const InputError& e) {
        r_.fail(field_, e.what());
      }
      loaded_ = true;
    }
    return table_;
  }
  const std::string& path() const { return path_; }
  bool loaded() const { return loaded_; }

 private:
  const Reader& r_;
  std::string path_, field_;
  model::BodyModel table_;
  bool loaded_ = false;
};

// {body_region, contact} against the table: the region and the contact type, both checked
// (a transient contact where the table forbids it is refused).
std::pair<model::BodyRegion, model::ContactType> regionAndContact(const Reader& r,
                                                                  const YAML::Node& node,
                                                                  const std::string& field,
                                                                  BodyTable& table) {
  if (!node["body_region"])
    r.fail(field + ".body_region", "missing (a region of the body-region table)");
  if (!node["contact"]) r.fail(field + ".contact", "missing, expected quasi_static | transient");
  const std::string name = r.text(node["body_region"], field + ".body_region");
  model::BodyRegion region;
  try {
    region = table.get().region(name, field + ".body_region");
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", r.source(), e.what()));
  }
  model::ContactType contact{};
  try {
    contact =
        model::contactTypeFrom(r.text(node["contact"], field + ".contact"), field + ".contact");
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", r.source(), e.what()));
  }
  try {
    region.permissibleForce(contact);  // refuses transient contact where the table forbids it
  } catch (const InputError& e) {
    r.fail(field + ".contact", e.what());
  }
  return {region, contact};
}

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
  if (profile == ForceProfile::Step && rise > 0.0 && start + rise < end)
    times.push_back(start + rise);
  return times;
}

double Scenario::outputPeriod() const {
  return controller.rate_hz > 0.0 ? 1.0 / controller.rate_hz : kContinuousOutputPeriod_s;
}

long Scenario::ticks() const { return std::lround(duration / outputPeriod()); }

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

namespace {

// `expect`: property -> {status: pass | fail, why: "..."}, or property -> pass | fail with the
// reason in the scenario's top-level `why`. Every entry carries its reason.
std::map<std::string, Expect> parseExpect(const YAML::Node& root, const Reader& r,
                                          const std::string& scenario) {
  std::map<std::string, Expect> out;
  const YAML::Node e = root["expect"];
  if (!e) return out;
  if (!e.IsMap())
    r.fail("expect", "expected a mapping of property: {status: pass | fail, why: \"...\"}");
  const std::string shared_why = root["why"] ? r.text(root["why"], "why") : "";
  static const std::set<std::string> known{
      "energy_bound",         "lyapunov_identity", "stability_condition", "skew_symmetry",
      "coriolis_consistency", "mass_matrix_pd",    "gain_positivity",     "convergence",
      "integrator_agreement", "contact_energy"};
  auto status = [&](const YAML::Node& node, const std::string& field) {
    const std::string v = r.text(node, field);
    if (v != "pass" && v != "fail") r.fail(field, "'" + v + "', expected pass | fail");
    return v == "pass" ? Expectation::Pass : Expectation::Fail;
  };
  for (const auto& kv : e) {
    const std::string prop = kv.first.as<std::string>();
    const std::string field = "expect." + prop;
    if (!known.count(prop)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      r.fail(field, "unknown property (expected one of: " + list + ")");
    }
    Expect x;
    if (kv.second.IsMap()) {
      r.onlyKeys(kv.second, field, {"status", "why"});
      if (!kv.second["status"]) r.fail(field + ".status", "missing, expected pass | fail");
      x.status = status(kv.second["status"], field + ".status");
      if (kv.second["why"]) x.why = r.text(kv.second["why"], field + ".why");
    } else {
      x.status = status(kv.second, field);
      x.why = shared_why;
    }
    if (x.why.find_first_not_of(" \t\r\n") == std::string::npos)
      r.fail(field, fmt::format("scenario '{}', property {}: no reason recorded (expected "
                                "{{status: {}, why: \"...\"}}, "
                                "or a top-level why: for the one-word form)",
                                scenario, prop, x.status == Expectation::Pass ? "pass" : "fail"));
    out[prop] = x;
  }
  return out;
}

}  // namespace

const char* toString(Role role) { return role == Role::Baseline ? "baseline" : "subject"; }
const char* toString(Expectation expectation) {
  return expectation == Expectation::Fail ? "fail" : "pass";
}

namespace {

using controller::ControllerType;
using controller::EnergyFeedback;
using controller::Stability;

// Each section reads its fields into `sc` and checks them, in the file's order, so that the
// first fault found is the one reported. A field left out keeps the struct's initialiser.

// `name` (the file's stem by default), `role`, `expect`.
void parseIdentity(const YAML::Node& root, const Reader& r, Scenario& sc) {
  sc.name = root["name"] ? r.text(root["name"], "name")
                         : std::filesystem::path(sc.source).stem().string();
  if (const auto why = fileNameProblem(sc.name))
    r.fail("name", fmt::format("'{}' {}", printableForMessage(sc.name, 60), *why));
  sc.role = r.choiceOf(root, "role", "role",
                       {{"subject", Role::Subject}, {"baseline", Role::Baseline}}, sc.role);
  sc.expect = parseExpect(root, r, sc.name);
}

// `model`'s own fields; the URDF and the SRDF relative to the scenario's folder first, then to
// the bundled data.
void parseModelFields(const YAML::Node& model, const Reader& r, Scenario& sc) {
  sc.urdf = bundledFile(kBundledUrdf);
  if (!model) return;
  r.onlyKeys(
      model, "model",
      {"urdf", "base", "tip", "joint_friction", "joint_stops", "mass_scale", "armature", "srdf"});
  if (model["srdf"])
    sc.srdf = resolveBesideOrBundled(sc.source, r.text(model["srdf"], "model.srdf"));
  if (model["urdf"])
    sc.urdf = resolveBesideOrBundled(sc.source, r.text(model["urdf"], "model.urdf"));
  if (model["base"]) sc.base = r.text(model["base"], "model.base");
  if (model["tip"]) sc.tip = r.text(model["tip"], "model.tip");
  sc.joint_friction = r.choiceOf(model, "joint_friction", "model.joint_friction",
                                 {{"none", false}, {"urdf", true}}, sc.joint_friction);
  sc.joint_stops = r.choiceOf(model, "joint_stops", "model.joint_stops",
                              {{"urdf", true}, {"none", false}}, sc.joint_stops);
  sc.mass_scale = r.number(model, "mass_scale", "model.mass_scale", sc.mass_scale);
  if (!(sc.mass_scale > 0.0)) r.fail("model.mass_scale", "expected a number > 0");
}

// The reflected rotor inertia: the SRDF's, replaced by model.armature where that is given.
Eigen::VectorXd parseArmature(const YAML::Node& model, const Reader& r, model::Chain& chain,
                              const Scenario& sc) {
  const int n = chain.dof();
  Eigen::VectorXd armature = Eigen::VectorXd::Zero(n);
  if (!sc.srdf.empty()) {
    try {
      armature =
          model::armatureFromRotorParams(model::loadSrdfRotorParams(sc.srdf), chain, sc.srdf);
    } catch (const InputError& e) {
      r.fail("model.srdf", e.what());
    }
  }
  if (!model || !model["armature"]) return armature;
  armature = r.jointVector(model["armature"], "model.armature", n);
  for (int i = 0; i < n; ++i)
    if (armature[i] < 0.0)
      r.fail("model.armature",
             fmt::format("{} kg·m² for {}, expected ≥ 0", armature[i], chain.joints[i].name));
  return armature;
}

// controller.kp0, kd0, kd_max: one number for every joint or one per joint, each ≥ 0.
void parseGains(const YAML::Node& c, const Reader& r, const model::Chain& chain,
                controller::LawParameters& law) {
  using Law = controller::LawParameters;
  const int n = chain.dof();
  const auto gain = [&](const char* key, double fallback) {
    return c[key] ? r.jointVector(c[key], std::string("controller.") + key, n)
                  : Eigen::VectorXd::Constant(n, fallback);
  };
  law.kp0 = gain("kp0", Law::kDefaultKp0);
  law.kd0 = gain("kd0", Law::kDefaultKd0);
  law.kd_max = gain("kd_max", Law::kDefaultKdMax);
  for (const auto& [v, what] :
       {std::pair{&law.kp0, "kp0"}, {&law.kd0, "kd0"}, {&law.kd_max, "kd_max"}})
    for (int i = 0; i < n; ++i)
      if ((*v)[i] < 0.0)
        r.fail(fmt::format("controller.{}", what),
               fmt::format("{} for {} is negative, expected gains ≥ 0", (*v)[i],
                           chain.joints[i].name));
}

// controller.energy_limit (J, or {body_region, contact} from the body-region table), alpha, beta.
void parseEnergyShape(const YAML::Node& c, const Reader& r, BodyTable& table, Scenario& sc) {
  controller::LawParameters& law = sc.controller.law;
  if (c["energy_limit"] && c["energy_limit"].IsMap()) {
    const YAML::Node el = c["energy_limit"];
    r.onlyKeys(el, "controller.energy_limit", {"body_region", "contact"});
    const auto [region, contact] = regionAndContact(r, el, "controller.energy_limit", table);
    law.energy_limit = region.energyLimit(contact);
    sc.energy_limit_source =
        fmt::format("body_region:{}:{}", region.name, model::toString(contact));
  } else {
    law.energy_limit = r.number(c, "energy_limit", "controller.energy_limit", law.energy_limit);
  }
  if (!(law.energy_limit > 0.0)) r.fail("controller.energy_limit", "expected L_lim > 0 J");
  law.alpha = r.number(c, "alpha", "controller.alpha", law.alpha);
  const bool adaptive = sc.controller.type == ControllerType::Adaptive;  // the law's own parameters
  if (adaptive && !(law.alpha > 1.0))
    r.fail("controller.alpha", fmt::format("{}, expected α > 1 (thesis eq. 3.8)", law.alpha));
  law.beta = r.number(c, "beta", "controller.beta",
                      std::min(law.beta, controller::LawParameters::kDefaultBetaFractionOfLimit *
                                             law.energy_limit));
  if (adaptive && !(law.beta > 0.0 && law.beta < law.energy_limit))
    r.fail("controller.beta", fmt::format("{}, expected 0 < β < energy_limit = {} (thesis eq. 3.8)",
                                          law.beta, law.energy_limit));
}

// controller.stability, eta, gain_rise_rate, energy_feedback: the sampled law's defaults are
// the struct's; the continuous-time law takes no enforcement and the consistent energy.
void parseEnforcement(const YAML::Node& c, const Reader& r, controller::ControllerConfig& cfg) {
  const bool continuous = cfg.rate_hz == 0.0;
  cfg.stability = r.choiceOf(
      c, "stability", "controller.stability",
      {{"ros", Stability::Ros}, {"thesis", Stability::Thesis}, {"none", Stability::None}},
      continuous ? Stability::None : cfg.stability);
  cfg.eta = r.number(c, "eta", "controller.eta", cfg.eta);
  if (!(cfg.eta > 0.0 && cfg.eta <= 1.0))
    r.fail("controller.eta", fmt::format("{}, expected 0 < η ≤ 1", cfg.eta));
  cfg.gain_rise_rate =
      r.number(c, "gain_rise_rate", "controller.gain_rise_rate", cfg.gain_rise_rate);
  if (cfg.gain_rise_rate < 0.0)
    r.fail("controller.gain_rise_rate", "expected ≥ 0 N·m/rad per tick");
  cfg.energy_feedback = r.choiceOf(
      c, "energy_feedback", "controller.energy_feedback",
      {{"previous", EnergyFeedback::Previous}, {"consistent", EnergyFeedback::Consistent}},
      continuous ? EnergyFeedback::Consistent : cfg.energy_feedback);
  if (continuous && cfg.type == ControllerType::Adaptive) {
    // Both need a previous tick, which the continuous-time law does not have.
    if (cfg.stability != Stability::None)
      r.fail(
          "controller.stability",
          fmt::format(
              "'{}' needs a sampled controller (rate_hz > 0); the continuous-time law takes none",
              controller::toString(cfg.stability)));
    if (cfg.energy_feedback != EnergyFeedback::Consistent)
      r.fail("controller.energy_feedback",
             "'previous' needs a sampled controller (rate_hz > 0); the continuous-time law takes "
             "consistent");
  }
}

// `controller` (already checked for unknown keys): type, rate, the law and its enforcement.
void parseController(const YAML::Node& c, const Reader& r, const model::Chain& chain,
                     BodyTable& table, Scenario& sc) {
  controller::ControllerConfig& cfg = sc.controller;
  if (!c["type"]) r.fail("controller.type", "missing, expected adaptive | pd");
  cfg.type =
      r.choiceOf(c, "type", "controller.type",
                 {{"adaptive", ControllerType::Adaptive}, {"pd", ControllerType::Pd}}, cfg.type);
  cfg.rate_hz = r.number(c, "rate_hz", "controller.rate_hz", cfg.rate_hz);
  if (cfg.rate_hz < 0.0 || cfg.rate_hz > kMaxRate_hz)
    r.fail("controller.rate_hz",
           fmt::format("{} Hz, expected 0 (the continuous-time law) or a rate up to {:g} Hz",
                       cfg.rate_hz, kMaxRate_hz));
  parseGains(c, r, chain, cfg.law);
  parseEnergyShape(c, r, table, sc);
  parseEnforcement(c, r, cfg);
  cfg.torque_limits = r.choiceOf(c, "torque_limits", "controller.torque_limits",
                                 {{"urdf", true}, {"none", false}}, cfg.torque_limits);
}

// `initial` (q, qd; zero by default) and `reference` (q, the initial q by default; steps).
void parseInitialAndReference(const YAML::Node& root, const Reader& r, int n, Scenario& sc) {
  sc.q0 = Eigen::VectorXd::Zero(n);
  sc.qd0 = Eigen::VectorXd::Zero(n);
  if (const YAML::Node init = root["initial"]) {
    r.onlyKeys(init, "initial", {"q", "qd"});
    if (init["q"]) sc.q0 = r.jointVector(init["q"], "initial.q", n);
    if (init["qd"]) sc.qd0 = r.jointVector(init["qd"], "initial.qd", n);
  }
  sc.q_ref = sc.q0;
  const YAML::Node ref = root["reference"];
  if (!ref) return;
  r.onlyKeys(ref, "reference", {"q", "steps"});
  if (ref["q"]) sc.q_ref = r.jointVector(ref["q"], "reference.q", n);
  const YAML::Node steps = ref["steps"];
  if (!steps) return;
  if (!steps.IsSequence()) r.fail("reference.steps", "expected a list of {t, q}");
  double last = -INFINITY;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string f = fmt::format("reference.steps[{}]", i);
    r.onlyKeys(steps[i], f, {"t", "q"});
    if (!steps[i]["t"] || !steps[i]["q"]) r.fail(f, "expected both t and q");
    ReferenceStep step{r.number(steps[i]["t"], f + ".t"),
                       r.jointVector(steps[i]["q"], f + ".q", n)};
    if (step.t < 0.0 || step.t <= last) r.fail(f + ".t", "expected times ≥ 0 in increasing order");
    last = step.t;
    sc.reference_steps.push_back(step);
  }
}

// `field`.link, which must name a link that moves with the chain.
std::string movingLink(const YAML::Node& node, const Reader& r, const std::string& field,
                       const model::Chain& chain, const Scenario& sc) {
  if (!node["link"]) r.fail(field + ".link", "missing");
  const std::string link = r.text(node["link"], field + ".link");
  if (!chain.links.count(link) || chain.links.at(link).body < 0)
    r.fail(field + ".link",
           "'" + link + "' is not a moving link of the chain " + sc.base + " -> " + sc.tip);
  return link;
}

// A disturbance's direction: {tangent_of: JOINT} or a world vector (normalised).
void parseDirection(const YAML::Node& dir, const Reader& r, const std::string& f,
                    const model::Chain& chain, ForceDisturbance& fd) {
  if (!dir) r.fail(f + ".direction", "missing, expected {tangent_of: JOINT} or [x, y, z]");
  if (dir.IsMap()) {
    r.onlyKeys(dir, f + ".direction", {"tangent_of"});
    fd.tangent_of = r.text(dir["tangent_of"], f + ".direction.tangent_of");
    if (chain.jointIndex(fd.tangent_of) < 0)
      r.fail(f + ".direction.tangent_of", "'" + fd.tangent_of + "' is not a joint of the chain");
  } else {
    fd.world_direction = r.vector3(dir, f + ".direction");
    if (fd.world_direction.norm() < 1e-12)
      r.fail(f + ".direction", "the zero vector has no direction");
    fd.world_direction.normalize();
  }
}

// One entry of `disturbances` (field `f`).
ForceDisturbance parseDisturbance(const YAML::Node& d, const Reader& r, const std::string& f,
                                  const model::Chain& chain, const Scenario& sc) {
  r.onlyKeys(
      d, f, {"type", "link", "point", "direction", "magnitude", "start", "end", "profile", "rise"});
  r.choice(d, "type", f + ".type", {"force"}, "force");
  ForceDisturbance fd;
  fd.link = movingLink(d, r, f, chain, sc);
  if (d["point"]) fd.point = r.vector3(d["point"], f + ".point");
  parseDirection(d["direction"], r, f, chain, fd);
  if (!d["magnitude"]) r.fail(f + ".magnitude", "missing (newtons)");
  fd.magnitude = r.number(d["magnitude"], f + ".magnitude");
  if (!d["start"] || !d["end"]) r.fail(f, "expected start and end (seconds)");
  fd.start = r.number(d["start"], f + ".start");
  fd.end = r.number(d["end"], f + ".end");
  if (fd.start < 0.0) r.fail(f + ".start", "expected ≥ 0 s");
  if (!(fd.end > fd.start))
    r.fail(f + ".end", fmt::format("{} s ends before it starts ({} s)", fd.end, fd.start));
  fd.profile = r.choiceOf(
      d, "profile", f + ".profile",
      {{"step", ForceProfile::Step}, {"ramp", ForceProfile::Ramp}, {"pulse", ForceProfile::Pulse}},
      fd.profile);
  fd.rise = r.number(d, "rise", f + ".rise", fd.rise);
  if (fd.rise < 0.0) r.fail(f + ".rise", "expected ≥ 0 s");
  if (fd.rise > 0.0 && fd.profile != ForceProfile::Step)
    r.fail(f + ".rise", "only a step has a rise");
  return fd;
}

void parseDisturbances(const YAML::Node& ds, const Reader& r, const model::Chain& chain,
                       Scenario& sc) {
  if (!ds) return;
  if (!ds.IsSequence()) r.fail("disturbances", "expected a list");
  for (std::size_t i = 0; i < ds.size(); ++i)
    sc.disturbances.push_back(
        parseDisturbance(ds[i], r, fmt::format("disturbances[{}]", i), chain, sc));
}

// `contacts`: points where the robot may touch a person, with the region's energy limit.
void parseContacts(const YAML::Node& cs, const Reader& r, const model::Chain& chain,
                   BodyTable& table, Scenario& sc) {
  if (!cs) return;
  if (!cs.IsSequence())
    r.fail("contacts", "expected a list of {link, point, body_region, contact}");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const std::string f = fmt::format("contacts[{}]", i);
    r.onlyKeys(cs[i], f, {"link", "point", "body_region", "contact"});
    ContactPoint cp;
    cp.link = movingLink(cs[i], r, f, chain, sc);
    if (cs[i]["point"]) cp.point = r.vector3(cs[i]["point"], f + ".point");
    std::tie(cp.region, cp.contact) = regionAndContact(r, cs[i], f, table);
    cp.energy_limit_J = cp.region.energyLimit(cp.contact);
    sc.contacts.push_back(cp);
  }
}

// `duration`: required, > 0, a whole number of output periods within the limits.
void parseDuration(const YAML::Node& root, const Reader& r, Scenario& sc) {
  if (!root["duration"]) r.fail("duration", "missing (seconds of simulated time)");
  sc.duration = r.number(root["duration"], "duration");
  if (!(sc.duration > 0.0)) r.fail("duration", "expected > 0 s");
  checkTickCount(sc, r);
}

// `settle`: the joint whose settling time is measured, and its band.
void parseSettle(const YAML::Node& s, const Reader& r, const model::Chain& chain, Scenario& sc) {
  if (!s) return;
  r.onlyKeys(s, "settle", {"joint", "band", "relative_to"});
  SettleSpec spec;
  if (!s["joint"]) r.fail("settle.joint", "missing");
  spec.joint = r.text(s["joint"], "settle.joint");
  if (chain.jointIndex(spec.joint) < 0)
    r.fail("settle.joint", "'" + spec.joint + "' is not a joint of the chain");
  spec.band = r.number(s, "band", "settle.band", spec.band);
  if (!(spec.band > 0.0)) r.fail("settle.band", "expected > 0");
  spec.relative_to = r.choiceOf(
      s, "relative_to", "settle.relative_to",
      {{"reference", SettleRelativeTo::Reference}, {"deflection", SettleRelativeTo::Deflection}},
      spec.relative_to);
  sc.settle = spec;
}

// `integrator`: method and tolerances, then what the method cannot do with this scenario.
// Without a method the law's kind picks one (defaultMethod), so the controller is parsed first.
void parseIntegrator(const YAML::Node& in, const Reader& r, Scenario& sc) {
  sc.method = defaultMethod(sc.controller);
  if (in) {
    r.onlyKeys(in, "integrator", {"method", "rtol", "atol"});
    if (in["method"]) {
      try {
        sc.method = integrators::methodFromString(r.text(in["method"], "integrator.method"));
      } catch (const InputError& e) {
        r.fail("integrator.method", e.what());
      }
    }
    sc.tolerances.rtol = r.number(in, "rtol", "integrator.rtol", sc.tolerances.rtol);
    sc.tolerances.atol = r.number(in, "atol", "integrator.atol", sc.tolerances.atol);
    if (!(sc.tolerances.rtol > 0.0) || !(sc.tolerances.atol > 0.0))
      r.fail("integrator", "rtol and atol must be > 0");
  }
  if ((sc.method == integrators::Method::SimbodyRkm ||
       sc.method == integrators::Method::SimbodyCpodes) &&
      (sc.armature.array() != 0.0).any())
    r.fail("integrator.method",
           integrators::toString(sc.method) +
               " integrates Simbody's own system, which carries no armature; with model.armature "
               "or model.srdf use cvode-bdf, cvode-adams, arkode-erk or rk4");
  if (sc.method == integrators::Method::Rk4 && sc.controller.rate_hz == 0.0)
    r.fail("integrator.method",
           "rk4 takes its step from rate_hz, which is 0 (continuous); give rate_hz > 0 or another "
           "method");
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::vector<std::string>& overrides) {
  YAML::Node root = loadYaml(yaml_text, source);
  for (const auto& o : overrides) applyOverride(root, o, source);
  const Reader r(source);
  if (!root.IsMap()) r.fail("(top level)", "expected a mapping of scenario fields");
  r.onlyKeys(root, "",
             {"name", "role", "expect", "why", "model", "controller", "initial", "reference",
              "disturbances", "duration", "settle", "integrator", "contacts"});
  Scenario sc;
  sc.source = source;
  parseIdentity(root, r, sc);

  parseModelFields(root["model"], r, sc);
  model::ChainOptions chain_options;
  chain_options.base = sc.base;
  chain_options.tip = sc.tip;
  model::Chain chain = *model::sharedChain(sc.urdf, chain_options);  // parsed once per URDF
  sc.armature = parseArmature(root["model"], r, chain, sc);
  for (const auto& joint : chain.joints)
    sc.wraps.push_back(joint.type == model::JointType::Continuous);

  const YAML::Node c = root["controller"];
  if (!c) r.fail("controller", "missing (controller.type is required)");
  r.onlyKeys(
      c, "controller",
      {"type", "rate_hz", "kp0", "kd0", "kd_max", "energy_limit", "alpha", "beta", "stability",
       "eta", "gain_rise_rate", "energy_feedback", "torque_limits", "body_model"});
  BodyTable table(r,
                  c["body_model"] ? resolveBesideOrBundled(
                                        source, r.text(c["body_model"], "controller.body_model"))
                                  : model::bundledBodyModelPath(),
                  c["body_model"] ? "controller.body_model" : "controller.energy_limit");
  parseController(c, r, chain, table, sc);
  parseInitialAndReference(root, r, chain.dof(), sc);
  parseDisturbances(root["disturbances"], r, chain, sc);
  parseContacts(root["contacts"], r, chain, table, sc);
  if (table.loaded())
    sc.body_model = table.path();
  else if (c["body_model"])
    table.get(), sc.body_model = table.path();  // a named table is checked even if unused

  parseDuration(root, r, sc);
  parseSettle(root["settle"], r, chain, sc);
  parseIntegrator(root["integrator"], r, sc);
  return sc;
}

integrators::Method defaultMethod(const controller::ControllerConfig& controller) {
  return controller.rate_hz > 0.0 ? integrators::Method::ArkodeErk : integrators::Method::CvodeBdf;
}

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parseScenario(readInputFile(path, "scenario file", kMaxYamlBytes), path, overrides);
}

}  // namespace ecpd::simulation

namespace ecpd::simulation {

namespace {
model::ChainOptions chainOptions(const Scenario& sc) {
  model::ChainOptions options;
  options.base = sc.base;
  options.tip = sc.tip;
  return options;
}
}  // namespace

std::shared_ptr<const model::RobotModel> controllerModel(const Scenario& sc) {
  return model::sharedModel(sc.urdf, chainOptions(sc), {sc.armature, 1.0},
                            sc.source + ": model.armature");
}

std::shared_ptr<const model::RobotModel> plantModel(const Scenario& sc) {
  return model::sharedModel(sc.urdf, chainOptions(sc), {sc.armature, sc.mass_scale},
                            sc.source + ": model.armature");
}

}  // namespace ecpd::simulation
