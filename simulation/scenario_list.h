#pragma once
// A YAML list of scenarios, each a file (relative to the listing file's folder) or written
// inline, or {file: F, set: [dotted.path=VALUE, ...]} (a file with its own overrides): the
// `scenarios` of a campaign, the `training` and `validation` of a tuning file.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "simulation/scenario.h"

namespace ecpd::simulation {

// `path` is the listing file, `key` the list's field name (for messages). Throws InputError
// naming the file and the entry.
std::vector<Scenario> scenarioList(const YAML::Node& list, const std::string& path,
                                   const std::string& key,
                                   const std::vector<std::string>& overrides = {});

}  // namespace ecpd::simulation
