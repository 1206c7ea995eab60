#include "falsification/falsify_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "common/yaml_reader.h"
#include "model/urdf_chain.h"

namespace ecpd::falsification {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string num17(double v) { return fmt::format("{:.17g}", v); }

std::string readText(const std::string& path, const std::string& what) {
  return readInputFile(path, what, kMaxYamlBytes);
}

// A number fixes the dimension; [low, high] draws it. `min_lo` is the smallest value allowed.
Dimension range(const Reader& r, const YAML::Node& node, const std::string& field,
                const std::string& name, const std::string& unit, double min_lo, bool strict_min) {
  Dimension d = Dimension::continuous(name, unit, 0.0, 0.0);
  if (node.IsScalar()) {
    d.lo = d.hi = r.number(node, field);
  } else if (node.IsSequence()) {
    if (node.size() == 0) r.fail(field, "empty range [], expected a number or [low, high]");
    if (node.size() != 2)
      r.fail(field, fmt::format("{} values, expected a number or [low, high]", node.size()));
    d.lo = r.number(node[0], field + "[0]");
    d.hi = r.number(node[1], field + "[1]");
    if (d.lo > d.hi)
      r.fail(field, fmt::format("reversed range [{:g}, {:g}], expected low <= high", d.lo, d.hi));
  } else {
    r.fail(field, "expected a number or [low, high]");
  }
  if (strict_min ? !(d.lo > min_lo) : d.lo < min_lo)
    r.fail(field, fmt::format("{:g} {}, expected {} {:g} {}", d.lo, unit,
                              strict_min ? ">" : ">=", min_lo, unit));
  return d;
}

// A name fixes it; a list of names draws one of them.
Dimension names(const Reader& r, const YAML::Node& node, const std::string& field,
                const std::string& name,
                const std::function<void(const std::string&, const std::string&)>& check) {
  Dimension d = Dimension::named(name, {});
  if (node.IsScalar()) {
    d.choices.push_back(r.text(node, field));
  } else if (node.IsSequence()) {
    if (node.size() == 0) r.fail(field, "empty list, expected one name or a list of names");
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string v = r.text(node[i], fmt::format("{}[{}]", field, i));
      if (std::find(d.choices.begin(), d.choices.end(), v) != d.choices.end())
        r.fail(fmt::format("{}[{}]", field, i), "'" + v + "' is listed twice");
      d.choices.push_back(v);
    }
  } else {
    r.fail(field, "expected a name or a list of names");
  }
  for (std::size_t i = 0; i < d.choices.size(); ++i)
    check(d.choices[i], node.IsSequence() ? fmt::format("{}[{}]", field, i) : field);
  return d;
}

std::size_t count(const Reader& r, const YAML::Node& node, const std::string& field, double min) {
  const double v = r.number(node, field);
  if (v != std::floor(v) || v < min || v > 1e12)
    r.fail(field, fmt::format("{}, expected a whole number >= {:g}", node.Scalar(), min));
  return static_cast<std::size_t>(v);
}

// The base scenario: a file (relative to the spec) or inline; its model.urdf made absolute so
// that the drawn scenario files stand alone wherever they are written.
void readBase(const Reader& r, const YAML::Node& node, FalsifySpec& spec) {
  if (!node)
    r.fail("base", "missing (a scenario file relative to this spec, or an inline scenario)");
  std::string text;
  if (node.IsScalar()) {
    const std::string file = r.text(node, "base");
    const auto path = std::filesystem::path(spec.source).parent_path() / file;
    spec.base_source = path.string();
    text = readText(spec.base_source, "the base scenario (the spec's `base`)");
  } else if (node.IsMap()) {
    spec.base_source = spec.source;
    text = YAML::Dump(node);
  } else {
    r.fail("base", "expected a scenario file name or an inline scenario mapping");
  }
  spec.base = loadYaml(text, spec.base_source);
  spec.base_scenario = simulation::parseScenario(text, spec.base_source);
  if (spec.base["model"] && spec.base["model"]["urdf"])
    spec.base["model"]["urdf"] =
        std::filesystem::absolute(spec.base_scenario.urdf).lexically_normal().string();
  spec.base.remove("expect");  // what the base expected says nothing about a drawn member
  spec.base.remove("disturbances");
  spec.base["role"] = "subject";
}

}  // namespace

double Dimension::value(double u) const {
  if (categorical()) {
    const double k = static_cast<double>(choices.size());
    return std::min(k - 1.0, std::floor(u * k));
  }
  if (!drawn()) return lo;
  if (map == Map::CosPolar) return std::acos(1.0 - u * (1.0 - std::cos(hi * kDeg))) / kDeg;
  return lo + u * (hi - lo);
}

std::vector<std::size_t> FalsifySpec::drawnDims() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < dims.size(); ++i)
    if (dims[i].drawn()) out.push_back(i);
  return out;
}

const std::vector<std::string>& knownRequirements() {
  static const std::vector<std::string> known{"energy", "contact_energy"};
  return known;
}

FalsifySpec parseFalsifySpec(const std::string& yaml_text, const std::string& source,
                             std::optional<std::size_t> runs, std::optional<std::uint64_t> seed) {
  const YAML::Node root = loadYaml(yaml_text, source);
  const Reader r(source);
  if (!root.IsMap())
    r.fail("(top level)", "expected a mapping with base, class, requirements, sampling");
  r.onlyKeys(root, "",
             {"name", "base", "class", "requirements", "sampling", "search", "confidence"});
  FalsifySpec spec;
  spec.source = source;
  spec.name =
      root["name"] ? r.text(root["name"], "name") : std::filesystem::path(source).stem().string();
  readBase(r, root["base"], spec);
  const simulation::Scenario& base = spec.base_scenario;
  const std::shared_ptr<const model::RobotModel> robot = simulation::controllerModel(base);
  const model::Chain& chain = robot->chain();
  spec.joint_names = chain.jointNames();
  const int n = chain.dof();

  // --- the class ---
  const YAML::Node c = root["class"];
  if (!c)
    r.fail("class",
           "missing (the pushes to draw: magnitude, onset, duration, link, direction, ...)");
  r.onlyKeys(c, "class",
             {"magnitude", "onset", "duration", "rise", "profile", "link", "point", "direction",
              "initial_q", "parameters"});
  for (const char* key : {"magnitude", "onset", "duration", "link", "direction"})
    if (!c[key]) r.fail(std::string("class.") + key, "missing");
  spec.dims.push_back(
      range(r, c["magnitude"], "class.magnitude", "magnitude", "N", -INFINITY, false));
  spec.dims.push_back(range(r, c["onset"], "class.onset", "onset", "s", 0.0, false));
  spec.dims.push_back(range(r, c["duration"], "class.duration", "duration", "s", 0.0, true));
  spec.dims.push_back(c["rise"] ? range(r, c["rise"], "class.rise", "rise", "s", 0.0, false)
                                : Dimension::continuous("rise", "s", 0.0, 0.0));
  const auto is_profile = [&](const std::string& v, const std::string& field) {
    if (v != "step" && v != "ramp" && v != "pulse")
      r.fail(field, "'" + v + "', expected step | ramp | pulse");
  };
  spec.dims.push_back(c["profile"] ? names(r, c["profile"], "class.profile", "profile", is_profile)
                                   : Dimension::named("profile", {"step"}));
  const Dimension& profile = spec.dims.back();
  if (spec.dims[3].hi > 0.0 &&
      std::find(profile.choices.begin(), profile.choices.end(), "step") == profile.choices.end())
    r.fail("class.rise", "only a step has a rise, and class.profile has no step");
  const auto is_link = [&](const std::string& v, const std::string& field) {
    if (!chain.links.count(v) || chain.links.at(v).body < 0)
      r.fail(field,
             "'" + v + "' is not a moving link of the chain " + base.base + " -> " + base.tip);
  };
  spec.dims.push_back(names(r, c["link"], "class.link", "link", is_link));

  // Point: fixed [x, y, z] or a box {min, max}, m, in the link's frame.
  const char* axes[] = {"point_x", "point_y", "point_z"};
  if (const YAML::Node p = c["point"]; p && p.IsMap()) {
    r.onlyKeys(p, "class.point", {"min", "max"});
    if (!p["min"] || !p["max"]) r.fail("class.point", "expected both min and max ([x, y, z] in m)");
    const Eigen::Vector3d lo = r.vector3(p["min"], "class.point.min"),
                          hi = r.vector3(p["max"], "class.point.max");
    for (int k = 0; k < 3; ++k) {
      if (lo[k] > hi[k])
        r.fail(fmt::format("class.point.min[{}]", k),
               fmt::format("{:g} m is above max {:g} m (reversed box)", lo[k], hi[k]));
      spec.dims.push_back(Dimension::continuous(axes[k], "m", lo[k], hi[k]));
    }
  } else {
    const Eigen::Vector3d v = p ? r.vector3(p, "class.point") : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      spec.dims.push_back(Dimension::continuous(axes[k], "m", v[k], v[k]));
  }

  // Direction: tangent to a joint from a list, within a cone, or any.
  const YAML::Node dir = c["direction"];
  if (!dir.IsMap() || dir.size() != 1)
    r.fail("class.direction",
           "expected one of {tangent_of: [JOINT, ...]}, {cone: {axis: [x, y, z], half_angle_deg: "
           "a}}, {any: true}");
  r.onlyKeys(dir, "class.direction", {"tangent_of", "cone", "any"});
  if (dir["tangent_of"]) {
    spec.direction = DirectionMode::Tangent;
    spec.dims.push_back(names(r, dir["tangent_of"], "class.direction.tangent_of", "tangent_of",
                              [&](const std::string& v, const std::string& field) {
                                if (chain.jointIndex(v) < 0)
                                  r.fail(field, "'" + v + "' is not a joint of the chain");
                              }));
  } else {
    spec.direction = DirectionMode::Cone;
    double half = 180.0;
    if (dir["cone"]) {
      const YAML::Node cone = dir["cone"];
      r.onlyKeys(cone, "class.direction.cone", {"axis", "half_angle_deg"});
      if (!cone["axis"] || !cone["half_angle_deg"])
        r.fail("class.direction.cone", "expected axis and half_angle_deg");
      spec.cone_axis = r.vector3(cone["axis"], "class.direction.cone.axis");
      if (spec.cone_axis.norm() < 1e-12)
        r.fail("class.direction.cone.axis", "the zero vector has no direction");
      spec.cone_axis.normalize();
      half = r.number(cone["half_angle_deg"], "class.direction.cone.half_angle_deg");
      if (!(half > 0.0 && half <= 180.0))
        r.fail("class.direction.cone.half_angle_deg",
               fmt::format("{:g}°, expected an angle in (0°, 180°]", half));
    } else if (!r.boolean(dir["any"], "class.direction.any")) {
      r.fail("class.direction.any", "false; give tangent_of or cone instead");
    }
    Dimension polar = Dimension::continuous("direction_polar_deg", "deg", 0.0, half);
    polar.map = Dimension::Map::CosPolar;
    spec.dims.push_back(polar);
    spec.dims.push_back(Dimension::continuous("direction_azimuth_deg", "deg", 0.0, 360.0));
  }

  // Start pose: a box inside the joint limits, or the base's pose.
  if (const YAML::Node q = c["initial_q"]) {
    r.onlyKeys(q, "class.initial_q", {"min", "max"});
    if (!q["min"] || !q["max"])
      r.fail("class.initial_q", "expected both min and max (one value per joint, rad)");
    const Eigen::VectorXd lo = r.jointVector(q["min"], "class.initial_q.min", n);
    const Eigen::VectorXd hi = r.jointVector(q["max"], "class.initial_q.max", n);
    spec.draw_initial_q = true;
    for (int j = 0; j < n; ++j) {
      const auto& lim = chain.joints[j].limits;
      const std::string& jn = chain.joints[j].name;
      if (lo[j] > hi[j])
        r.fail(
            fmt::format("class.initial_q.min[{}]", j),
            fmt::format("{:g} rad is above max {:g} rad for {} (reversed box)", lo[j], hi[j], jn));
      if (lo[j] < lim.lower)
        r.fail(fmt::format("class.initial_q.min[{}]", j),
               fmt::format("{:g} rad is below {}'s lower limit {:g} rad", lo[j], jn, lim.lower));
      if (hi[j] > lim.upper)
        r.fail(fmt::format("class.initial_q.max[{}]", j),
               fmt::format("{:g} rad is above {}'s upper limit {:g} rad", hi[j], jn, lim.upper));
      spec.dims.push_back(Dimension::continuous("q0." + jn, "rad", lo[j], hi[j]));
    }
  }

  // Any numeric scenario field by its dotted path; each end of its range must give a valid
  // scenario (checked by parsing the base with it).
  spec.first_parameter = spec.dims.size();
  if (const YAML::Node ps = c["parameters"]) {
    if (!ps.IsMap()) r.fail("class.parameters", "expected a mapping dotted.path: [low, high]");
    for (const auto& kv : ps) {
      const std::string path = kv.first.as<std::string>();
      const std::string field = "class.parameters." + path;
      const bool plain = !path.empty() && std::all_of(path.begin(), path.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.';
      });
      if (!plain)
        r.fail(field, "expected a dotted path of letters, digits and _ (e.g. model.mass_scale)");
      const std::string head = path.substr(0, path.find('.'));
      if (head == "disturbances" || head == "initial" || head == "name" || head == "role" ||
          head == "expect")
        r.fail(field,
               "the class sets " + head + " itself (use the class's push fields and initial_q)");
      Dimension d = range(r, kv.second, field, path, "", -INFINITY, false);
      for (double v : {d.lo, d.hi}) {
        YAML::Node tree = YAML::Clone(spec.base);
        try {
          simulation::applyOverride(tree, path + "=" + num17(v), spec.base_source);
          simulation::parseScenario(YAML::Dump(tree), spec.base_source);
        } catch (const InputError& e) {
          r.fail(field, fmt::format("{:g} does not give a valid scenario: {}", v, e.what()));
        }
      }
      spec.dims.push_back(d);
    }
  }

  // --- requirements, sampling, search ---
  const YAML::Node req = root["requirements"];
  if (!req) {
    spec.requirements = {"energy"};
  } else {
    if (!req.IsSequence() || req.size() == 0)
      r.fail("requirements", "expected a non-empty list, e.g. [energy]");
    for (std::size_t i = 0; i < req.size(); ++i) {
      const std::string v = r.text(req[i], fmt::format("requirements[{}]", i));
      const auto& known = knownRequirements();
      if (std::find(known.begin(), known.end(), v) == known.end())
        r.fail(
            fmt::format("requirements[{}]", i),
            "'" + v +
                "' is not a requirement this build computes (expected: energy | contact_energy)");
      if (v == "contact_energy" && !spec.base["contacts"])
        r.fail(fmt::format("requirements[{}]", i),
               "contact_energy needs contact points: the base scenario has no contacts: list");
      if (std::find(spec.requirements.begin(), spec.requirements.end(), v) ==
          spec.requirements.end())
        spec.requirements.push_back(v);
    }
  }
  if (const YAML::Node s = root["sampling"]) {
    r.onlyKeys(s, "sampling", {"design", "runs", "seed"});
    spec.design =
        r.choice(s, "design", "sampling.design", {"sobol", "lhs", "uniform"}, spec.design);
    if (s["runs"]) spec.runs = count(r, s["runs"], "sampling.runs", 1);
    if (s["seed"]) spec.seed = count(r, s["seed"], "sampling.seed", 0);
  }
  if (runs) {
    if (*runs < 1) throw InputError(fmt::format("--runs {}: expected a whole number >= 1", *runs));
    spec.runs = *runs;
  }
  if (seed) spec.seed = *seed;
  if (const YAML::Node s = root["search"]) {
    r.onlyKeys(s, "search", {"evaluations", "starts", "algorithm"});
    if (s["evaluations"]) spec.evaluations = count(r, s["evaluations"], "search.evaluations", 0);
    if (s["starts"]) spec.starts = count(r, s["starts"], "search.starts", 1);
    spec.algorithm = r.choice(s, "algorithm", "search.algorithm",
                              {"cobyla", "bobyqa", "neldermead"}, spec.algorithm);
  }
  if (root["confidence"]) {
    spec.confidence = r.number(root["confidence"], "confidence");
    if (!(spec.confidence > 0.0 && spec.confidence < 1.0))
      r.fail("confidence",
             fmt::format("{:g}, expected a probability in (0, 1), e.g. 0.95", spec.confidence));
  }
  return spec;
}

FalsifySpec loadFalsifySpec(const std::string& path, std::optional<std::size_t> runs,
                            std::optional<std::uint64_t> seed) {
  return parseFalsifySpec(readText(path, "the falsification spec"), path, runs, seed);
}

Member memberAt(const FalsifySpec& spec, const std::vector<double>& u) {
  Member m;
  m.values.reserve(spec.dims.size());
  std::size_t k = 0;
  for (const Dimension& d : spec.dims)
    m.values.push_back(d.drawn() ? d.value(u.at(k++)) : d.value(0.0));
  return m;
}

std::string valueText(const Dimension& dim, double value) {
  if (dim.categorical()) return dim.choices.at(static_cast<std::size_t>(value));
  return fmt::format("{:.6g}", value);
}

DrawnScenario buildScenario(const FalsifySpec& spec, const Member& m, const std::string& name) {
  // The indices of the fixed order (falsify_spec.h).
  enum {
    kMagnitude,
    kOnset,
    kDuration,
    kRise,
    kProfile,
    kLink,
    kPointX,
    kPointY,
    kPointZ,
    kDirection
  };
  const auto& v = m.values;
  const auto choice = [&](int i) {
    return spec.dims[i].choices.at(static_cast<std::size_t>(v[i]));
  };
  YAML::Node tree = YAML::Clone(spec.base);
  tree["name"] = name;
  YAML::Node push;
  push["type"] = "force";
  push["link"] = choice(kLink);
  YAML::Node point;
  point.SetStyle(YAML::EmitterStyle::Flow);
  for (int k = kPointX; k <= kPointZ; ++k) point.push_back(num17(v[k]));
  push["point"] = point;
  std::size_t next = kDirection;
  if (spec.direction == DirectionMode::Tangent) {
    YAML::Node dir;
    dir.SetStyle(YAML::EmitterStyle::Flow);
    dir["tangent_of"] = choice(kDirection);
    push["direction"] = dir;
    next += 1;
  } else {
    const double polar = v[kDirection] * kDeg, azimuth = v[kDirection + 1] * kDeg;
    const Eigen::Vector3d& a = spec.cone_axis;
    // A fixed orthonormal pair perpendicular to the axis.
    const Eigen::Vector3d helper =
        std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = a.cross(helper).normalized(), e2 = a.cross(e1);
    const Eigen::Vector3d d =
        std::cos(polar) * a + std::sin(polar) * (std::cos(azimuth) * e1 + std::sin(azimuth) * e2);
    YAML::Node dir;
    dir.SetStyle(YAML::EmitterStyle::Flow);
    for (int k = 0; k < 3; ++k) dir.push_back(num17(d[k]));
    push["direction"] = dir;
    next += 2;
  }
  push["magnitude"] = num17(v[kMagnitude]);
  push["start"] = num17(v[kOnset]);
  push["end"] = num17(v[kOnset] + v[kDuration]);
  const std::string profile = choice(kProfile);
  push["profile"] = profile;
  if (profile == "step" && v[kRise] > 0.0) push["rise"] = num17(v[kRise]);
  push.SetStyle(YAML::EmitterStyle::Flow);
  tree["disturbances"].push_back(push);
  if (spec.draw_initial_q) {
    YAML::Node q;
    q.SetStyle(YAML::EmitterStyle::Flow);
    for (std::size_t j = 0; j < spec.joint_names.size(); ++j) q.push_back(num17(v[next + j]));
    tree["initial"]["q"] = q;
  }
  for (std::size_t i = spec.first_parameter; i < spec.dims.size(); ++i)
    simulation::applyOverride(tree, spec.dims[i].name + "=" + num17(v[i]), spec.source);
  DrawnScenario out;
  out.yaml =
      "# A member of a falsification class, written by ecpd falsify: `ecpd simulate` on this file\n"
      "# reproduces its run (numbers with 17 significant digits).\n" +
      YAML::Dump(tree) + "\n";
  out.scenario = simulation::parseScenario(out.yaml, name + ".yaml");
  return out;
}

}  // namespace ecpd::falsification
