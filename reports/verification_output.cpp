#include "reports/verification_output.h"

#include <fmt/format.h>

#include <filesystem>

#include "common/input_file.h"
#include "common/parallel.h"
#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/simulation_output.h"
#include "reports/verification_report.h"

#include <openssl/evp.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <set>
#include <sstream>

namespace ecpd::reports {
namespace {

std::string sha256OfFile(const std::string& path) {
  const std::string bytes = readInputFile(path, "input file", kMaxUrdfBytes);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

// The joint the figures follow: the settle joint, else the one that moved most.
std::string jointOfInterest(const verification::ScenarioOutcome& o) {
  const auto& names = o.run.joints;
  if (names.empty()) return "";
  if (o.scenario.settle)
    for (const auto& name : names)
      if (name == o.scenario.settle->joint) return name;
  const auto& error = o.run.summary.max_abs_error_rad;
  if (error.size() != static_cast<Eigen::Index>(names.size())) return names.front();
  int best = 0;
  error.maxCoeff(&best);
  return names[best];
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

template <class T>
nlohmann::json optional(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The controller as the scenario file writes it (the run adds the URDF's effort limits).

}  // namespace

std::string utcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return date;
}

nlohmann::json controllerJson(const controller::ControllerConfig& c) {
  return {{"type", c.type == controller::ControllerType::Pd ? "pd" : "adaptive"},
          {"rate_hz", c.rate_hz},
          {"kp0", vec(c.law.kp0)},
          {"kd0", vec(c.law.kd0)},
          {"kd_max", vec(c.law.kd_max)},
          {"energy_limit", c.law.energy_limit},
          {"alpha", c.law.alpha},
          {"beta", c.law.beta},
          {"stability", controller::toString(c.stability)},
          {"eta", c.eta},
          {"gain_rise_rate", c.gain_rise_rate},
          {"energy_feedback",
           c.energy_feedback == controller::EnergyFeedback::Consistent ? "consistent" : "previous"},
          {"torque_limits", c.torque_limits ? "urdf" : "none"}};
}

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome) {
  nlohmann::json j;
  j["verdict"] = verification::toString(outcome.verdict);
  j["requirements_verdict"] = verification::toString(outcome.requirements);
  j["campaign"] = campaign.name;
  j["source"] = campaign.source;
  j["ecpd_version"] = kVersion;
  j["git_revision"] = kGitRevision;
  // Provenance: every input file with its SHA-256, and the date (the only field that changes
  // between two runs on the same inputs).
  std::set<std::string> files{campaign.source};
  for (const auto& o : outcome.scenarios) {
    files.insert(o.scenario.source.substr(0, o.scenario.source.find(": ")));
    files.insert(o.scenario.urdf);
    if (!o.scenario.srdf.empty()) files.insert(o.scenario.srdf);  // the armature's source
    if (!o.scenario.body_model.empty())
      files.insert(o.scenario.body_model);  // the ISO/TS 15066 table
  }
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : files) inputs.push_back({{"file", f}, {"sha256", sha256OfFile(f)}});
  j["provenance"] = {{"inputs", inputs}, {"date", utcTimestamp()}};
  j["properties"] = nlohmann::json::array();
  j["scenarios"] = nlohmann::json::array();
  for (const auto& o : outcome.scenarios) {
    for (std::size_t i = 0; i < o.properties.size(); ++i) {
      const auto& p = o.properties[i];
      j["properties"].push_back({{"id", p.id},
                                 {"scenario", p.scenario},
                                 {"role", simulation::toString(o.scenario.role)},
                                 {"requirement", verification::isRequirement(p.id)},
                                 {"status", p.pass ? "pass" : "fail"},
                                 {"expected", simulation::toString(o.expected[i].status)},
                                 {"why", o.expected[i].why},
                                 {"value", p.value},
                                 {"limit", p.limit},
                                 {"detail", p.detail}});
    }
    // What the report's figures need beyond the scenario's files, and the provenance of the run.
    nlohmann::json pushes = nlohmann::json::array();
    for (const auto& d : o.scenario.disturbances) pushes.push_back({d.start, d.end});
    j["scenarios"].push_back({{"name", o.scenario.name},
                              {"file", o.scenario.source},
                              {"role", simulation::toString(o.scenario.role)},
                              {"figure_joint", jointOfInterest(o)},
                              {"disturbance_intervals_s", pushes},
                              {"integrator",
                               {{"method", integrators::toString(o.scenario.method)},
                                {"rtol", o.scenario.tolerances.rtol},
                                {"atol", o.scenario.tolerances.atol}}},
                              {"controller", controllerJson(o.scenario.controller)},
                              {"summary", summaryJson(o.scenario, o.run)}});
  }
  j["findings"] = nlohmann::json::array();
  for (const auto& f : outcome.findings)
    j["findings"].push_back({{"id", f.id},
                             {"scenario", f.scenario},
                             {"title", f.title},
                             {"value", optional(f.value)},
                             {"unit", f.unit},
                             {"text", f.text}});
  j["claims"] = nlohmann::json::array();
  for (const auto& c : outcome.claims)
    j["claims"].push_back({{"claim", c.claim},
                           {"scenario", c.scenario},
                           {"quantity", c.quantity},
                           {"condition", c.condition},
                           {"thesis", optional(c.thesis)},
                           {"ecpd", optional(c.ecpd)},
                           {"holds", c.holds},
                           {"why", c.why}});
  return j;
}

void writeScenarioFolder(const std::string& dir, const verification::ScenarioOutcome& o) {
  const std::string folder = dir + "/" + o.scenario.name;
  prepareOutputDirectory(folder);
  writeSimulation(folder, o.scenario, o.run);
}

void writeVerificationSummary(const std::string& dir, const verification::Campaign& campaign,
                              const verification::CampaignOutcome& outcome) {
  writeFileAtomically(dir + "/verification.json",
                      verificationJson(campaign, outcome).dump(2) + "\n");
  // The report is always built from the files just written, as `ecpd report DIR` builds it.
  writeReportFromDirectory(dir);
}

void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome) {
  // Each scenario's folder on its own (the CSVs' formatting is most of the time), one per core,
  // as the report's panels are drawn.
  parallelFor(outcome.scenarios.size(), 0,
              [&](std::size_t i) { writeScenarioFolder(dir, outcome.scenarios[i]); });
  writeVerificationSummary(dir, campaign, outcome);
}

verification::CampaignOutcome runAndWriteVerification(
    const std::string& dir, const verification::Campaign& campaign, unsigned threads,
    const std::function<void(const std::string&)>& finished) {
  const verification::CampaignOutcome outcome = verification::runCampaign(
      campaign, threads, finished,
      [&](std::size_t, const verification::ScenarioOutcome& o) { writeScenarioFolder(dir, o); });
  writeVerificationSummary(dir, campaign, outcome);
  return outcome;
}

}  // namespace ecpd::reports
