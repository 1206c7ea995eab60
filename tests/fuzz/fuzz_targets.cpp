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

// Files a campaign or tuning file names are looked up beside it: pretend it sits with the
// bundled scenarios.
std::string besideTheBundledScenarios() { return bundledFile("scenarios") + "/fuzz-input.yaml"; }

template <class Parse>
bool refusedOrAccepted(Parse parse) {
  try {
    parse();
    return true;
  } catch (const InputError&) {
    return false;  // refused, as bad input should be
  }
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all{
      {"scenario",
       [](const std::string& text) {
         return refusedOrAccepted(
             [&] { simulation::parseScenario(text, besideTheBundledScenarios()); });
       }},
      {"campaign",
       [](const std::string& text) {
         return refusedOrAccepted(
             [&] { verification::parseCampaign(text, besideTheBundledScenarios()); });
       }},
      {"tuning",
       [](const std::string& text) {
         return refusedOrAccepted(
             [&] { tuning::parseTuningSpec(text, besideTheBundledScenarios()); });
       }},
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
