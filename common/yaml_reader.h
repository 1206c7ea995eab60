#pragma once
// Reads YAML nodes with messages that name the file and the dotted field (InputError, exit 2):
// the scenario, campaign, tuning and falsification files share it. `loadYaml` is the one way
// in: it refuses what yaml-cpp accepts silently (a key given twice, of which it would keep the
// first; a key that is itself a list or mapping) and what would exhaust memory or the stack.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/input_file.h"

namespace ecpd {

inline constexpr int kMaxYamlDepth = 64;               // nested mappings and lists
inline constexpr std::size_t kMaxYamlNodes = 1000000;  // nodes after aliases are expanded

// Parses `text` (from `source`, for messages) and checks the whole tree: every mapping key a
// unique scalar, depth and size within the limits above. Throws InputError "source: line N:
// ...".
YAML::Node loadYaml(const std::string& text, const std::string& source);
// readInputFile (regular file, kMaxYamlBytes) then loadYaml; `what` names the kind of file.
YAML::Node loadYamlFile(const std::string& path, const std::string& what);

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", printableForMessage(source_),
                                 printableForMessage(field, 120), printableForMessage(what, 400)));
  }

  // A field that must be present.
  void require(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined() || node.IsNull()) fail(field, "missing");
  }

  void onlyKeys(const YAML::Node& map, const std::string& field,
                const std::set<std::string>& allowed) const {
    const std::string where = field.empty() ? "(top level)" : field;
    require(map, where);
    if (!map.IsMap()) fail(where, "expected a mapping");
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(where, "expected text keys");
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string keys;
        for (const auto& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
        fail(field.empty() ? key : field + "." + key,
             "unknown key (expected one of: " + keys + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    require(node, field);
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
    require(node, field);
    if (!node.IsScalar()) fail(field, "expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(field, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    require(node, field);
    if (!node.IsScalar()) fail(field, "expected a string");
    if (!isValidUtf8(node.Scalar())) fail(field, "expected UTF-8 text");
    return node.Scalar();
  }

  // A whole number in [lo, hi] (a count, an iteration limit, a seed).
  long long integer(const YAML::Node& node, const std::string& field, long long lo,
                    long long hi) const {
    const double v = number(node, field);
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(field, fmt::format("{}, expected a whole number from {} to {}", node.Scalar(), lo, hi));
    return static_cast<long long>(v);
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

  // A choice read into a value: `named` lists (name, value) in the order the message shows
  // them; absent, the field takes `fallback` (the struct's default, which must be among them).
  template <typename T>
  T choiceOf(const YAML::Node& parent, const char* key, const std::string& field,
             const std::vector<std::pair<std::string, T>>& named, const T& fallback) const {
    std::vector<std::string> names;
    std::string fallback_name;
    for (const auto& [name, value] : named) {
      names.push_back(name);
      if (value == fallback && fallback_name.empty()) fallback_name = name;
    }
    const std::string chosen = choice(parent, key, field, names, fallback_name);
    for (const auto& [name, value] : named)
      if (name == chosen) return value;
    return fallback;
  }

  // A number (every joint) or a list of one number per joint.
  Eigen::VectorXd jointVector(const YAML::Node& node, const std::string& field, int n) const {
    require(node, field);
    if (node.IsScalar()) return Eigen::VectorXd::Constant(n, number(node, field));
    if (!node.IsSequence()) fail(field, "expected a number or a list of numbers");
    if (static_cast<int>(node.size()) != n)
      fail(field, fmt::format("{} values, expected {} (one per joint)", node.size(), n));
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = number(node[i], fmt::format("{}[{}]", field, i));
    return v;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& field) const {
    require(node, field);
    if (!node.IsSequence() || node.size() != 3) fail(field, "expected a list of 3 numbers");
    return Eigen::Vector3d(number(node[0], field + "[0]"), number(node[1], field + "[1]"),
                           number(node[2], field + "[2]"));
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace ecpd
