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

std::vector<Scenario> scenarioList(const YAML::Node& list, const std::string& path,
                                   const std::string& key,
                                   const std::vector<std::string>& overrides) {
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError(
        fmt::format("{}: {}: expected a non-empty list of scenario files or scenarios", path, key));
  const auto folder = std::filesystem::path(path).parent_path();
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].IsScalar()) {
      out.push_back(loadScenario((folder / list[i].Scalar()).string(), overrides));
    } else if (list[i].IsMap() && list[i]["file"]) {
      // {file: F, set: [dotted.path=VALUE, ...]}: a scenario file with its own overrides, applied
      // before the command line's (a campaign of variants without copies of the files).
      const std::string where = fmt::format("{}: {}[{}]", path, key, i);
      std::vector<std::string> entry_overrides;
      for (const auto& kv : list[i]) {
        const std::string k = kv.first.as<std::string>();
        if (k != "file" && k != "set")
          throw InputError(fmt::format("{}.{}: unknown key (expected file, set)", where, k));
      }
      if (!list[i]["file"].IsScalar())
        throw InputError(where + ".file: expected a scenario file name");
      if (const YAML::Node set = list[i]["set"]) {
        if (!set.IsSequence())
          throw InputError(where + ".set: expected a list of dotted.path=VALUE strings");
        for (std::size_t k = 0; k < set.size(); ++k) {
          if (!set[k].IsScalar())
            throw InputError(
                fmt::format("{}.set[{}]: expected a dotted.path=VALUE string", where, k));
          entry_overrides.push_back(set[k].Scalar());
        }
      }
      entry_overrides.insert(entry_overrides.end(), overrides.begin(), overrides.end());
      out.push_back(loadScenario((folder / list[i]["file"].Scalar()).string(), entry_overrides));
    } else if (list[i].IsMap()) {
      out.push_back(
          parseScenario(dump(list[i]), fmt::format("{}: {}[{}]", path, key, i), overrides));
    } else {
      throw InputError(fmt::format("{}: {}[{}]: expected a file name or a scenario", path, key, i));
    }
    // Each scenario's output folder is named after it: two of one name would overwrite each other.
    for (std::size_t j = 0; j + 1 < out.size(); ++j)
      if (out[j].name == out.back().name)
        throw InputError(
            fmt::format("{}: {}[{}]: the name '{}' is taken by {}[{}]; expected each scenario once",
                        path, key, i, out.back().name, key, j));
  }
  return out;
}

}  // namespace ecpd::simulation
