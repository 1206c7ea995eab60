#include "model/body_regions.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/paths.h"
#include "common/yaml_reader.h"

namespace ecpd::model {
namespace {

constexpr std::size_t kMaxTableBytes = 1u << 20;

bool safeRegionName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

double positive(const Reader& r, const YAML::Node& map, const char* key, const std::string& field) {
  if (!map[key]) r.fail(field, "missing");
  const double v = r.number(map[key], field);
  if (!(v > 0.0)) r.fail(field, fmt::format("{}, expected a number > 0", v));
  return v;
}

}  // namespace

const char* toString(ContactType type) {
  return type == ContactType::Transient ? "transient" : "quasi_static";
}

ContactType contactTypeFrom(const std::string& text, const std::string& field) {
  if (text == "transient") return ContactType::Transient;
  if (text == "quasi_static") return ContactType::QuasiStatic;
  throw InputError(fmt::format("{}: '{}', expected quasi_static | transient", field, text));
}

double BodyRegion::permissibleForce(ContactType type) const {
  if (type == ContactType::QuasiStatic) return quasi_static_force_N;
  if (!transient_allowed)
    throw InputError(
        fmt::format("body region '{}': the table does not allow transient contact there "
                    "(transient_allowed: false); use contact: quasi_static",
                    name));
  return 2.0 * quasi_static_force_N;
}

double BodyRegion::energyLimit(ContactType type) const {
  const double F = permissibleForce(type);
  return F * F / (2.0 * spring_constant_N_per_mm * 1000.0);
}

double BodyRegion::reducedMass(double robot_mass_kg) const {
  return 1.0 / (1.0 / robot_mass_kg + 1.0 / effective_mass_kg);
}

double BodyRegion::permissibleSpeed(ContactType type, double robot_mass_kg) const {
  return permissibleForce(type) /
         std::sqrt(reducedMass(robot_mass_kg) * spring_constant_N_per_mm * 1000.0);
}

const BodyRegion& BodyModel::region(const std::string& name, const std::string& field) const {
  for (const BodyRegion& r : regions)
    if (r.name == name) return r;
  std::string list;
  for (const BodyRegion& r : regions) list += (list.empty() ? "" : ", ") + r.name;
  throw InputError(fmt::format("{}: unknown body region '{}' (the table {} has: {})", field,
                               name.size() > 64 ? name.substr(0, 64) + "..." : name, source, list));
}

BodyModel parseBodyModel(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = loadYaml(yaml_text, source);
  const Reader r(source);
  if (!root.IsMap()) r.fail("(top level)", "expected a mapping with `regions`");
  r.onlyKeys(root, "", {"name", "sources", "caveat", "regions"});
  const YAML::Node regions = root["regions"];
  if (!regions || !regions.IsMap() || regions.size() == 0)
    r.fail("regions",
           "expected a mapping of region name: {quasi_static_force_N, transient_allowed, "
           "spring_constant_N_per_mm, effective_mass_kg}");
  BodyModel out;
  out.source = source;
  for (const auto& kv : regions) {
    const std::string name = kv.first.Scalar();
    if (!safeRegionName(name))
      r.fail("regions", fmt::format("region name '{}' is not 1 to 64 of a-z, 0-9, _",
                                    name.size() > 64 ? name.substr(0, 64) + "..." : name));
    const std::string f = "regions." + name;
    r.onlyKeys(kv.second, f,
               {"quasi_static_force_N", "transient_allowed", "spring_constant_N_per_mm",
                "effective_mass_kg"});
    BodyRegion b;
    b.name = name;
    b.quasi_static_force_N =
        positive(r, kv.second, "quasi_static_force_N", f + ".quasi_static_force_N");
    if (!kv.second["transient_allowed"])
      r.fail(f + ".transient_allowed", "missing (true or false)");
    b.transient_allowed = r.boolean(kv.second["transient_allowed"], f + ".transient_allowed");
    b.spring_constant_N_per_mm =
        positive(r, kv.second, "spring_constant_N_per_mm", f + ".spring_constant_N_per_mm");
    b.effective_mass_kg = positive(r, kv.second, "effective_mass_kg", f + ".effective_mass_kg");
    for (const BodyRegion& other : out.regions)
      if (other.name == name) r.fail(f, "listed twice");
    out.regions.push_back(b);
  }
  return out;
}

BodyModel loadBodyModel(const std::string& path) {
  return parseBodyModel(readInputFile(path, "body-region table", kMaxTableBytes), path);
}

std::string bundledBodyModelPath() { return bundledFile("model/iso_ts_15066_body_regions.yaml"); }

}  // namespace ecpd::model
