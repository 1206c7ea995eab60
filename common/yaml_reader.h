#pragma once
// Reads YAML nodes with messages that name the file and the dotted field (InputError, exit 2):
// the scenario, campaign and tuning files share it.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "common/errors.h"

namespace ecpd {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", source_, field, what));
  }

  void onlyKeys(const YAML::Node& map, const std::string& field,
                const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(field, "expected a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string keys;
        for (const auto& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
        fail(field.empty() ? key : field + "." + key, "unknown key (expected one of: " + keys + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(field, "expected a finite number, got " + node.Scalar());
      return v;
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got '" + node.Scalar() + "'");
    }
  }

  double number(const YAML::Node& parent, const char* key, const std::string& field,
                double fallback) const {
    const YAML::Node n = parent[key];
    return n ? number(n, field) : fallback;
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(field, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a string");
    return node.Scalar();
  }

  std::string choice(const YAML::Node& parent, const char* key, const std::string& field,
                     const std::vector<std::string>& options, const std::string& fallback) const {
    const YAML::Node n = parent[key];
    if (!n) return fallback;
    const std::string v = text(n, field);
    if (std::find(options.begin(), options.end(), v) == options.end()) {
      std::string list;
      for (const auto& o : options) list += (list.empty() ? "" : " | ") + o;
      fail(field, "'" + v + "', expected " + list);
    }
    return v;
  }

  // A number (every joint) or a list of one number per joint.
  Eigen::VectorXd jointVector(const YAML::Node& node, const std::string& field, int n) const {
    if (node.IsScalar()) return Eigen::VectorXd::Constant(n, number(node, field));
    if (!node.IsSequence()) fail(field, "expected a number or a list of numbers");
    if (static_cast<int>(node.size()) != n)
      fail(field, fmt::format("{} values, expected {} (one per joint)", node.size(), n));
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = number(node[i], fmt::format("{}[{}]", field, i));
    return v;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(field, "expected a list of 3 numbers");
    return Eigen::Vector3d(number(node[0], field + "[0]"), number(node[1], field + "[1]"),
                           number(node[2], field + "[2]"));
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace ecpd
