#include "simulation/scenario_list.h"

#include <fmt/format.h>

#include <filesystem>

#include "common/errors.h"

namespace ecpd::simulation {
namespace {

std::string dump(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

}  // namespace

std::vector<Scenario> scenarioList(const YAML::Node& list, const std::string& path, const std::string& key,
                                   const std::vector<std::string>& overrides) {
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError(fmt::format("{}: {}: expected a non-empty list of scenario files or scenarios", path, key));
  const auto folder = std::filesystem::path(path).parent_path();
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].IsScalar()) {
      out.push_back(loadScenario((folder / list[i].Scalar()).string(), overrides));
    } else if (list[i].IsMap()) {
      out.push_back(parseScenario(dump(list[i]), fmt::format("{}: {}[{}]", path, key, i), overrides));
    } else {
      throw InputError(fmt::format("{}: {}[{}]: expected a file name or a scenario", path, key, i));
    }
    // Each scenario's output folder is named after it: two of one name would overwrite each other.
    for (std::size_t j = 0; j + 1 < out.size(); ++j)
      if (out[j].name == out.back().name)
        throw InputError(fmt::format("{}: {}[{}]: the name '{}' is taken by {}[{}]; expected each scenario once", path,
                                     key, i, out.back().name, key, j));
  }
  return out;
}

}  // namespace ecpd::simulation
