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
  }
  return out;
}

}  // namespace ecpd::simulation
