// Tuning on closed-loop scenarios: the tuning file is validated; the feasibility check finds a
// push beyond the effort limits; `ecpd tune` lowers the energy on a short problem, writes a
// controller block that loads back bit for bit, is deterministic, and an infeasible problem
// exits 3 with a plain message and still writes what it found.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "tests/browser_check.h"
#include "tests/cli_fixture.h"
#include "tuning/feasibility.h"
#include "tuning/scenario_problem.h"
#include "tuning/tuning_spec.h"

namespace ecpd::tuning {
namespace {

namespace fs = std::filesystem;

std::string bundled(const std::string& f) { return std::string(ECPD_SOURCE_DIR) + "/" + f; }

using testing::slurp;

class Tuning : public testing::TestFolder {
 protected:
  Tuning() : TestFolder("ecpd_tuning_") {}

  // A shorter training problem: the 30 N elbow push of the bundled tuning example (2 s, which
  // drives the arm far enough that the energy crosses 0.8 J on the way back), 5.5 s in all;
  // `extra` is appended to the tuning file.
  std::string shortProblem(const std::string& parameters, const std::string& extra) {
    write("train.yaml", R"(
name: short-30N
controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
disturbances:
  - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: -30, start: 0.2, end: 2.2}
duration: 5.5
settle: {joint: arm_right_2_joint, band: 0.05, relative_to: deflection}
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
)");
    return write("tune.yaml",
                 "name: short\ntraining: [train.yaml]\nparameters:\n" + parameters + extra);
  }

  // The exit code; the standard error in *err.
  int ecpd(const std::string& args, std::string* err = nullptr) {
    const testing::ProgramRun r = TestFolder::ecpd(args);
    if (err) *err = r.err;
    return r.exit_code;
  }
};

TEST_F(Tuning, TheTuningFileIsValidatedFieldByField) {
  const std::string ok = "  kd_max: {lower: 0, upper: 60}\n";
  EXPECT_NO_THROW(loadTuningSpec(shortProblem(ok, "")));
  const std::vector<std::pair<std::string, std::string>> cases{
      {"  alpha: {lower: 1, upper: 20}\n", "parameters.alpha.lower: expected > 1"},
      {"  beta: {lower: 0.1, upper: 0.8}\n",
       "parameters.beta.upper: expected below every scenario's energy_limit"},
      {"  kd_max: {lower: 0, upper: 10}\n", "parameters.kd_max.start: 20 is outside [0, 10]"},
      {"  kd_max: {lower: 5, upper: 1}\n", "parameters.kd_max: lower 5 is above upper 1"},
      {"  eta: {lower: 0.5, upper: 1}\n",
       "parameters.eta: scenario 'short-30N' does not use Algorithm 1"},
      {"  alpha: {lower: 2, upper: 20, per_joint: true}\n",
       "parameters.alpha.per_joint: only kd_max"},
      {"  gamma: {lower: 2, upper: 20}\n", "parameters.gamma: unknown key"},
      {"  kd_max: {lower: 0, upper: 60, start: [1, 2]}\n",
       "parameters.kd_max.start: expected a number"},
  };
  for (const auto& [params, expected] : cases) {
    try {
      loadTuningSpec(shortProblem(params, ""));
      ADD_FAILURE() << "accepted: " << params;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("tune.yaml"), std::string::npos) << e.what();
    }
  }
  for (const auto& [extra, expected] : std::vector<std::pair<std::string, std::string>>{
           {"objective: {settle: -1}\n", "objective.settle: expected a weight ≥ 0"},
           {"limits: {max_iterations: 2.5}\n",
            "limits.max_iterations: 2.5, expected a whole number"},
           {"colour: red\n", "colour: unknown key"}}) {
    try {
      loadTuningSpec(shortProblem(ok, extra));
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  // Through the program: exit 2, one line, nothing written.
  std::string err;
  EXPECT_EQ(ecpd("tune " + shortProblem("  alpha: {lower: 1, upper: 20}\n", "") + " --out " +
                     (dir_ / "o").string(),
                 &err),
            2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "tuning.json"));
}

// kd_max per joint: one parameter per joint, set back into the scenario's vector in order.
TEST_F(Tuning, KdMaxPerJointIsOneParameterPerJoint) {
  const TuningSpec spec = loadTuningSpec(shortProblem(
      "  kd_max: {lower: 0, upper: 60, per_joint: true}\n  beta: {lower: 0.1, upper: 0.7}\n", ""));
  const std::vector<Parameter> p = parametersOf(spec);
  ASSERT_EQ(
      p.size(),
      8u);  // beta is read after kd_max in the file, but tuned in the fixed order alpha, beta, kd_max
  EXPECT_EQ(p[0].name, "beta");
  EXPECT_EQ(p[1].name, "kd_max[arm_right_1_joint]");
  EXPECT_EQ(p[7].name, "kd_max[arm_right_7_joint]");
  std::vector<double> x = startOf(spec);
  for (std::size_t i = 1; i < x.size(); ++i) x[i] = static_cast<double>(i);
  x[0] = 0.3;
  const simulation::Scenario sc = withParameters(spec.training[0], spec, x);
  EXPECT_EQ(sc.controller.law.beta, 0.3);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(sc.controller.law.kd_max[j], j + 1.0);
  EXPECT_EQ(sc.controller.law.alpha, 10.0);  // untouched
}

// The issue's example: 50 N at arm_right_5_link's origin puts ≈ 27 N·m on arm_right_2_joint
// (limit 22.3 N·m) at the thesis's start pose, where gravity needs another 23 N·m.
TEST_F(Tuning, TheFeasibilityCheckFindsAPushBeyondTheEffortLimits) {
  const Feasibility far =
      checkFeasibility(simulation::loadScenario(bundled("scenarios/sim-adaptive-50N.yaml")));
  EXPECT_FALSE(far.reachable);
  EXPECT_EQ(far.worst.joint, "arm_right_2_joint");
  EXPECT_NEAR(far.worst.external_Nm, 27.0, 1.0);
  EXPECT_LT(far.worst.margin_Nm, 0.0);
  EXPECT_NE(far.message.find("out of reach"), std::string::npos) << far.message;
  // Twins: the same push without effort limits, and the tuning example's 50 N at the elbow
  // from a pose gravity loads less, are reachable.
  EXPECT_TRUE(checkFeasibility(simulation::loadScenario(bundled("scenarios/sim-adaptive-50N.yaml"),
                                                        {"controller.torque_limits=none"}))
                  .reachable);
  const Feasibility near =
      checkFeasibility(simulation::loadScenario(bundled("scenarios/tune/train-50N.yaml")));
  EXPECT_TRUE(near.reachable) << near.message;
  EXPECT_GT(near.worst.margin_Nm, 0.0);
}

// β alone (measured: Ipopt succeeds after 17 iterations at β ≈ 0.08 J, 58 simulations).
TEST_F(Tuning, TunesBetaUnderTheLimitAndWritesAControllerBlockThatLoadsBack) {
  const std::string file =
      shortProblem("  beta: {lower: 0.05, upper: 0.76}\n", "limits: {max_iterations: 30}\n");
  const std::string out = (dir_ / "out").string();
  std::string err;
  const int rc = ecpd("tune " + file + " --out " + out + " --pdf", &err);
  ASSERT_TRUE(rc == 0 || rc == 1) << rc << ": "
                                  << err;  // Ipopt succeeded; the verdict decides 0 or 1
  // Progress went to stderr, one line per step (not a terminal); --quiet silences it (below).
  EXPECT_NE(err.find("[tune "), std::string::npos) << err;
  EXPECT_NE(err.find("Ipopt iteration 0"), std::string::npos) << err;
  EXPECT_NE(err.find("re-verified short-30N"), std::string::npos) << err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/tuning.json"));
  EXPECT_TRUE(j["ipopt"]["success"].get<bool>()) << j["ipopt"].dump();
  const auto& c = j["constraints"][0];
  EXPECT_GT(c["start"].get<double>(), 0.8);         // the start point exceeds 0.8 J
  EXPECT_LE(c["tuned"].get<double>(), 0.8 + 1e-3);  // the tuned one holds it (smooth max ≥ max L)
  const auto& s = j["scenarios"][0];
  EXPECT_LT(s["after"]["excess_J"].get<double>(), s["before"]["excess_J"].get<double>());
  EXPECT_EQ(s["after"]["excess_J"].get<double>(), 0.0);
  EXPECT_GT(j["evaluations"].size(), 1u);
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  EXPECT_TRUE(fs::exists(out + "/verification/verification.json"));
  // tuned.yaml is a controller block: a scenario with it runs the tuned gains, bit for bit.
  const YAML::Node tuned = YAML::LoadFile(out + "/tuned.yaml");
  YAML::Node scenario = YAML::LoadFile((dir_ / "train.yaml").string());
  scenario["controller"] = tuned["controller"];
  YAML::Emitter e;
  e << scenario;
  const simulation::Scenario reloaded = simulation::parseScenario(e.c_str(), "reloaded");
  const double beta = j["parameters"][0]["tuned"].get<double>();
  EXPECT_NE(beta, 0.6);
  EXPECT_EQ(reloaded.controller.law.beta, beta);
  EXPECT_EQ(reloaded.controller.law.alpha, 10.0);
  EXPECT_EQ(reloaded.controller.law.kd_max[0], 20.0);

  // `ecpd report` rebuilds the tuning report from the folder's files alone, byte for byte; a
  // missing trace is refused (exit 2, the file named) and the report is left as it was.
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("Energy margins"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("requirements <b>"), std::string::npos);
  // The page renders: every panel has a box in Chromium; its PDF's first page is not blank.
  std::string error;
  const auto boxes = testing_support::renderedPanelBoxes(out + "/report.html", &error);
  EXPECT_EQ(boxes.size(), 2u + 2u * j["scenarios"].size())
      << error;  // convergence (2), then 2 per scenario
  EXPECT_EQ(testing_support::emptyBoxes(boxes), 0u);
  EXPECT_TRUE(testing_support::screenshot(out + "/report.html",
                                          testing_support::artefactDir() / "tuning-report.png"));
  EXPECT_GT(testing_support::inkOnFirstPage(
                out + "/report.pdf", testing_support::artefactDir() / "tuning-report-page1.png"),
            0.005);
  EXPECT_TRUE(fs::exists(out + "/verification/report.pdf"));
  fs::remove(out + "/report.html");
  ASSERT_EQ(ecpd("report " + out, &err), 0) << err;
  EXPECT_EQ(slurp(out + "/report.html"), html);
  fs::rename(out + "/before/short-30N/trace.csv", out + "/trace.moved");
  EXPECT_EQ(ecpd("report " + out, &err), 2);
  EXPECT_NE(err.find("before/short-30N/trace.csv"), std::string::npos) << err;
  EXPECT_EQ(slurp(out + "/report.html"), html);
  fs::rename(out + "/trace.moved", out + "/before/short-30N/trace.csv");

  // The same inputs give the same tuning, bit for bit (the evaluations and the tuned block).
  const std::string again = (dir_ / "again").string();
  err.clear();
  ecpd("tune " + file + " --out " + again + " --quiet", &err);
  EXPECT_EQ(err.find("[tune "), std::string::npos) << err;
  EXPECT_EQ(slurp(out + "/tuned.yaml"), slurp(again + "/tuned.yaml"));
  const nlohmann::json k = nlohmann::json::parse(slurp(again + "/tuning.json"));
  EXPECT_EQ(j["evaluations"], k["evaluations"]);
}

// No kd_max in [0, 0.5] with β held at 0.6 keeps a 30 N push under 0.8 J: Ipopt cannot meet the
// constraint. The program says so, exits 3, and still writes the best point it found.
TEST_F(Tuning, AnInfeasibleProblemExitsThreeAndStillWritesWhatItFound) {
  const std::string file = shortProblem("  kd_max: {lower: 0, upper: 0.5, start: 0.2}\n",
                                        "limits: {max_iterations: 20}\n");
  const std::string out = (dir_ / "out").string();
  std::string err;
  EXPECT_EQ(ecpd("tune " + file + " --out " + out, &err), 3) << err;
  EXPECT_NE(err.find("the optimization did not succeed: Ipopt"), std::string::npos) << err;
  EXPECT_NE(err.find("best point found"), std::string::npos) << err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/tuning.json"));
  EXPECT_FALSE(j["ipopt"]["success"].get<bool>());
  EXPECT_EQ(j["ipopt"]["status"], "Infeasible_Problem_Detected");  // measured: after 6 iterations
  EXPECT_NE(err.find("Infeasible_Problem_Detected"), std::string::npos) << err;
  EXPECT_GT(j["constraints"][0]["tuned"].get<double>(), 0.8);
  EXPECT_TRUE(fs::exists(out + "/tuned.yaml"));
}

// The settle surrogate is in the settle band's unit: an exponential return gives τ²/4 whatever
// the deflection (a smaller push is not a faster settle).
TEST(SettleSurrogate, IsIndependentOfTheDeflectionsSize) {
  auto surrogate = [](double deflection, double tau = 0.4) {
    simulation::Scenario sc = simulation::loadScenario(bundled("scenarios/tune/train-30N.yaml"));
    simulation::RunResult run;
    run.joints = {"arm_right_1_joint", "arm_right_2_joint", "arm_right_3_joint",
                  "arm_right_4_joint", "arm_right_5_joint", "arm_right_6_joint",
                  "arm_right_7_joint"};
    const double t_end = sc.lastDisturbanceEnd();
    for (int k = 0; k <= 10000; ++k) {
      simulation::TraceRow r;
      r.t = k * 1e-3;
      r.q_ref = sc.q_ref;
      r.q = sc.q_ref;
      r.q[1] += r.t < t_end ? (r.t >= 1.0 ? deflection : 0.0)
                            : deflection * std::exp(-(r.t - t_end) / tau);
      r.tau = Eigen::VectorXd::Zero(7);
      run.trace.push_back(r);
    }
    run.summary.max_abs_error_rad = Eigen::VectorXd::Constant(7, deflection);
    return measuresOf(sc, run, 1000.0)[kSettleSurrogate];
  };
  EXPECT_NEAR(surrogate(0.5), 0.4 * 0.4 / 4, 2e-3);
  // Equal up to the smooth maximum's relative bias on the deflection (≤ log(N)/1000 ≈ 0.8 %).
  EXPECT_NEAR(surrogate(0.5), surrogate(1.5), 1e-3 * surrogate(0.5));
  // Twin: a slower return (τ twice as long) is a larger surrogate, by τ²: about 4×.
  EXPECT_NEAR(surrogate(0.5, 0.8) / surrogate(0.5), 4.0, 0.1);
}

}  // namespace
}  // namespace ecpd::tuning
