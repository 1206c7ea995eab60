#include "model/armature.h"

#include <fmt/format.h>
#include <tinyxml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/input_file.h"
#include "model/urdf_chain.h"

namespace ecpd::model {
namespace {

constexpr std::size_t kMaxSrdfBytes = 16u << 20;  // a whole-robot SRDF is ~100 kB

double attributeNumber(const TiXmlElement& joint, const char* attribute, const std::string& where) {
  const char* text = joint.Attribute(attribute);
  if (!text)
    throw InputError(
        fmt::format("{}: missing attribute '{}', expected a number", where, attribute));
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == text || !end || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(
        fmt::format("{}: {}=\"{}\", expected a finite number", where, attribute, text));
  if (v < 0.0) throw InputError(fmt::format("{}: {}={}, expected ≥ 0", where, attribute, v));
  return v;
}

}  // namespace

std::map<std::string, RotorParams> parseSrdfRotorParams(const std::string& xml,
                                                        const std::string& source) {
  if (const int depth = xmlNestingDepth(xml); depth > kMaxXmlDepth)
    throw InputError(
        fmt::format("{}: elements nested {} deep; an SRDF nests a few levels, the limit is {}",
                    source, depth, kMaxXmlDepth));
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error())
    throw InputError(
        fmt::format("{}: line {}: not valid XML: {}", source, doc.ErrorRow(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || robot->ValueStr() != "robot")
    throw InputError(fmt::format("{}: expected an SRDF (<robot> root element)", source));
  const TiXmlElement* block = robot->FirstChildElement("rotor_params");
  if (!block)
    throw InputError(fmt::format(
        "{}: no <rotor_params> block (rotor inertia and gear ratio per joint)", source));
  if (block->NextSiblingElement("rotor_params"))
    throw InputError(fmt::format("{}: more than one <rotor_params> block", source));
  std::map<std::string, RotorParams> out;
  for (const TiXmlElement* j = block->FirstChildElement(); j; j = j->NextSiblingElement()) {
    if (j->ValueStr() != "joint")
      throw InputError(fmt::format(
          "{}: line {}: <rotor_params> holds <{}>, expected <joint name mass gear_ratio/>", source,
          j->Row(), j->ValueStr()));
    const char* name = j->Attribute("name");
    if (!name || !*name)
      throw InputError(
          fmt::format("{}: line {}: <rotor_params><joint> without a name", source, j->Row()));
    const std::string where = fmt::format("{}: rotor_params joint '{}'", source, name);
    RotorParams p;
    p.rotor_inertia = attributeNumber(*j, "mass", where);
    p.gear_ratio = attributeNumber(*j, "gear_ratio", where);
    if (!out.emplace(name, p).second)
      throw InputError(fmt::format("{}: joint listed twice", where));
  }
  return out;
}

std::map<std::string, RotorParams> loadSrdfRotorParams(const std::string& path) {
  return parseSrdfRotorParams(readInputFile(path, "SRDF file", kMaxSrdfBytes), path);
}

Eigen::VectorXd armatureFromRotorParams(const std::map<std::string, RotorParams>& params,
                                        Chain& chain, const std::string& source) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto it = params.find(chain.joints[i].name);
    if (it == params.end()) {
      chain.notes.push_back(fmt::format("{}: no rotor_params for joint '{}': its armature is 0",
                                        source, chain.joints[i].name));
      continue;
    }
    a[i] = it->second.armature();
    if (!std::isfinite(a[i]))
      throw InputError(
          fmt::format("{}: rotor_params joint '{}': rotor inertia × gear ratio² is not finite",
                      source, chain.joints[i].name));
  }
  return a;
}

void setArmature(Chain& chain, const Eigen::VectorXd& armature, const std::string& field) {
  if (armature.size() != chain.dof())
    throw InputError(fmt::format("{}: {} values, expected {} (one per joint)", field,
                                 armature.size(), chain.dof()));
  for (int i = 0; i < chain.dof(); ++i) {
    if (!(std::isfinite(armature[i]) && armature[i] >= 0.0))
      throw InputError(fmt::format("{}: {} kg·m² for joint '{}', expected a finite number ≥ 0",
                                   field, armature[i], chain.joints[i].name));
    chain.joints[i].armature = armature[i];
  }
}

}  // namespace ecpd::model
