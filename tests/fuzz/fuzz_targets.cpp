#include "tests/fuzz/fuzz_targets.h"

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "common/errors.h"
#include "common/paths.h"
#include "model/urdf_chain.h"
#include "reports/numeric_csv.h"
#include "reports/verification_report.h"
#include "simulation/scenario.h"
#include "tuning/tuning_spec.h"
#include "verification/campaign.h"

namespace ecpd::fuzz {
namespace {

template <class Parse>
bool refusedOrAccepted(Parse parse) {
  try {
    parse();
    return true;
  } catch (const InputError&) {
    return false;  // refused, as bad input should be
  }
}

// The target of a file type whose files name others, looked up beside them: parse(text, path)
// with the path of a file that pretends to sit with the bundled scenarios.
template <class Parse>
std::function<bool(const std::string&)> besideTheBundledScenarios(Parse parse) {
  return [parse](const std::string& text) {
    return refusedOrAccepted([&] { parse(text, bundledFile("scenarios") + "/fuzz-input.yaml"); });
  };
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all{
      {"scenario", besideTheBundledScenarios([](const std::string& text, const std::string& path) {
         simulation::parseScenario(text, path);
       })},
      {"campaign", besideTheBundledScenarios([](const std::string& text, const std::string& path) {
         verification::parseCampaign(text, path);
       })},
      {"tuning", besideTheBundledScenarios([](const std::string& text, const std::string& path) {
         tuning::parseTuningSpec(text, path);
       })},
      {"urdf",
       [](const std::string& text) {
         return refusedOrAccepted([&] {
           model::ChainOptions options;
           model::parseUrdfChain(text, "fuzz.urdf", options);
         });
       }},
      {"csv",
       [](const std::string& text) {
         return refusedOrAccepted([&] { reports::parseNumericCsv(text, "fuzz.csv"); });
       }},
      {"verification_json",
       [](const std::string& text) {
         nlohmann::json j;
         try {
           j = nlohmann::json::parse(text);
         } catch (const nlohmann::json::exception&) {
           return false;  // the report's reader turns these into InputError (tests/test_hardening.cpp)
         }
         return refusedOrAccepted([&] { reports::verdictHtml(j, ""); });
       }},
  };
  return all;
}

const Target& target(const std::string& name) {
  for (const auto& t : targets())
    if (t.name == name) return t;
  throw std::invalid_argument("no fuzz target named " + name);
}

}  // namespace ecpd::fuzz
