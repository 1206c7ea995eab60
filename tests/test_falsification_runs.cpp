// `ecpd falsify` end to end on small campaigns of short continuous-time scenarios: the exit
// codes (a violating class and a harmless twin), the counterexample files reproducing their
// runs bit for bit under `ecpd simulate`, the same falsification.json for 1 or 2 threads (and
// 1 or 2 MPI ranks when built with MPI), a kill -9 resumed without losing or repeating a run,
// failed runs recorded, and bad specs refused with one line.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using ecpd::testing::ProgramRun;
using ecpd::testing::slurp;

// The continuous-time law (no effort limits: fast and smooth) over 1.2 s; pushes at the elbow
// tangent to the shoulder joint.
constexpr const char* kBase =
    "controller: {type: adaptive, rate_hz: 0, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, "
    "alpha: 10, beta: 0.6,\n"
    "             torque_limits: none}\n"
    "initial: {q: [0, -1, 0, -0.5, 0, 0, 0]}\nduration: 1.2\n";

class Falsify : public ecpd::testing::TestFolder {
 protected:
  Falsify() : TestFolder("ecpd_falsify_") {}
  void SetUp() override {
    TestFolder::SetUp();
    std::ofstream(dir_ / "base.yaml") << kBase;
    std::string low_beta =
        kBase;  // β = 0.4: lets the failure test draw energy limits down to 0.5 J
    low_beta.replace(low_beta.find("beta: 0.6"), 9, "beta: 0.4");
    std::ofstream(dir_ / "base-low-beta.yaml") << low_beta;
  }
  std::string spec(const std::string& name, const std::string& magnitude, std::size_t runs,
                   std::size_t evaluations, const std::string& extra = "",
                   const std::string& base = "base.yaml") {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nbase: " << base
                     << "\nclass:\n  magnitude: " << magnitude
                     << "\n  onset: [0.05, 0.3]\n  duration: [0.2, 0.8]\n  link: "
                        "[arm_right_4_link, arm_right_5_link]\n"
                        "  direction: {tangent_of: [arm_right_2_joint]}\n"
                     << extra << "requirements: " << requirements_
                     << "\nsampling: {design: sobol, runs: " << runs
                     << ", seed: 3}\nsearch: {evaluations: " << evaluations << ", starts: 2}\n";
    return p.string();
  }
  static json result(const fs::path& out) {
    json j = json::parse(slurp(out / "falsification.json"));
    j.erase("provenance");
    return j;
  }
  static int rows(const fs::path& db, const std::string& where = "") {
    sqlite3* h = nullptr;
    int n = -1;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(h, ("SELECT COUNT(*) FROM runs " + where).c_str(), -1, &st, nullptr) ==
              SQLITE_OK &&
          sqlite3_step(st) == SQLITE_ROW)
        n = sqlite3_column_int(st, 0);
      sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return n;
  }
  std::string requirements_ = "[energy]";
};

TEST_F(Falsify, FindsAViolationAndItsFilesReproduceIt) {
  const std::string s = spec("strong", "[-60, -30]", 12, 6);
  const fs::path out = dir_ / "out";
  const ProgramRun r = ecpd("falsify " + s + " --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("Violation: ρ = -"), std::string::npos) << r.out;
  const json j = result(out);
  EXPECT_GT(j["violations"].get<int>(), 0);
  EXPECT_EQ(j["runs"], 12);
  EXPECT_LT(j["worst"]["robustness"].get<double>(), 0.0);
  EXPECT_EQ(rows(out / "runs.sqlite", "WHERE phase = 'sampling'"), 12);
  EXPECT_EQ(rows(out / "runs.sqlite", "WHERE phase = 'search'"),
            j["search"]["evaluations"].get<int>());
  // The worst case and one counterexample, simulated from their files: the same peak energy.
  const double recorded = j["worst"]["peak_energy_J"];
  ASSERT_EQ(ecpd("simulate " + (out / "worst/scenario.yaml").string() + " --out " +
                 (dir_ / "sim").string())
                .exit_code,
            0);
  EXPECT_EQ(json::parse(slurp(dir_ / "sim/summary.json"))["peak_energy_J"].get<double>(), recorded);
  const std::string first = j["counterexamples"][0];
  ASSERT_EQ(
      ecpd("simulate " + (out / first).string() + " --out " + (dir_ / "sim2").string()).exit_code,
      0);
  EXPECT_LT(0.8 - json::parse(slurp(dir_ / "sim2/summary.json"))["peak_energy_J"].get<double>(),
            0.0);
  EXPECT_TRUE(fs::exists(out / "counterexamples/campaign.yaml"));
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("<p class=\"statement\">Violation"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
}

// contact_energy as the requirement: ρ = 1 − the largest ½ μ v² / L_max at the base's contact
// points. The elbow pushed hard against a face (quasi-static, L_max 0.028 J) violates it; the
// same pushes against a hand (transient) at 1 N do not.
TEST_F(Falsify, ContactEnergyIsARequirementWithItsTwin) {
  auto base =
      [&](const std::string& name, const std::string& region, const std::string& contact) {
        std::ofstream(dir_ / name)
            << kBase
            << "contacts: [{link: arm_right_4_link, point: [0, 0, 0], body_region: " << region
            << ", contact: " << contact << "}]\n";
        return name;
      };
  requirements_ = "[contact_energy]";
  const fs::path hard = dir_ / "hard", soft = dir_ / "soft";
  const ProgramRun face =
      ecpd("falsify " +
           spec("face", "[-50, -30]", 4, 0, "", base("base-face.yaml", "face", "quasi_static")) +
           " --quiet --out " + hard.string());
  ASSERT_EQ(face.exit_code, 1) << face.err << face.out;
  EXPECT_EQ(result(hard)["requirement"], "contact_energy");
  EXPECT_LT(result(hard)["worst"]["robustness"].get<double>(), 0.0);
  const ProgramRun hand =
      ecpd("falsify " +
           spec("hand", "[1, 2]", 4, 0, "", base("base-hand.yaml", "hand_finger", "transient")) +
           " --quiet --out " + soft.string());
  ASSERT_EQ(hand.exit_code, 0) << hand.err << hand.out;
  EXPECT_GT(result(soft)["worst"]["robustness"].get<double>(), 0.0);
  EXPECT_LE(result(soft)["worst"]["robustness"].get<double>(), 1.0);
}

TEST_F(Falsify, AHarmlessClassHasNoViolationAndABound) {
  const fs::path out = dir_ / "out";
  const ProgramRun r =
      ecpd("falsify " + spec("weak", "[1, 3]", 10, 4) + " --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const json j = result(out);
  EXPECT_EQ(j["violations"], 0);
  EXPECT_TRUE(j["counterexamples"].empty());
  EXPECT_NEAR(j["violation_probability_upper"].get<double>(), 1.0 - std::pow(0.05, 1.0 / 10),
              1e-12);
  EXPECT_GT(j["worst"]["robustness"].get<double>(), 0.0);
  EXPECT_NE(r.out.find("10 runs, no violation: P(violation) ≤ 0.259 at 95 %"), std::string::npos)
      << r.out;
}

TEST_F(Falsify, TheSameResultForAnyNumberOfThreads) {
  const std::string s = spec("threads", "[-50, -5]", 8, 4);
  ASSERT_EQ(
      ecpd("falsify " + s + " --quiet --threads 1 --out " + (dir_ / "one").string()).exit_code, 1);
  ASSERT_EQ(
      ecpd("falsify " + s + " --quiet --threads 2 --out " + (dir_ / "two").string()).exit_code, 1);
  EXPECT_EQ(result(dir_ / "one"), result(dir_ / "two"));
  // The twin: another seed is another design, and another result.
  ASSERT_GE(ecpd("falsify " + s + " --quiet --seed 4 --out " + (dir_ / "seed").string()).exit_code,
            0);
  EXPECT_NE(result(dir_ / "one"), result(dir_ / "seed"));
}

#ifdef ECPD_HAVE_MPI
TEST_F(Falsify, TheSameResultForOneOrTwoMpiRanks) {
  const std::string s = spec("mpi", "[-50, -5]", 8, 4);
  const std::string mpirun = "mpirun --allow-run-as-root --oversubscribe -n ";
  const ProgramRun one =
      ecpd("falsify " + s + " --quiet --threads 1 --out " + (dir_ / "one").string(), mpirun + "1 ");
  ASSERT_EQ(one.exit_code, 1) << one.err;
  const ProgramRun two =
      ecpd("falsify " + s + " --quiet --threads 1 --out " + (dir_ / "two").string(), mpirun + "2 ");
  ASSERT_EQ(two.exit_code, 1) << two.err;
  EXPECT_EQ(result(dir_ / "one"), result(dir_ / "two"));
  EXPECT_EQ(json::parse(slurp(dir_ / "two/falsification.json"))["provenance"]["ranks"], 2);
}
#endif

TEST_F(Falsify, AKilledCampaignResumesWithoutLosingOrRepeatingARun) {
  const std::string s = spec("resume", "[-50, -5]", 16, 4);
  const fs::path whole = dir_ / "whole", cut = dir_ / "cut";
  ASSERT_EQ(ecpd("falsify " + s + " --quiet --threads 1 --out " + whole.string()).exit_code, 1);
  // Start the same campaign, kill -9 it once a few runs are in the database.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(ECPD_BINARY, ECPD_BINARY, "falsify", s.c_str(), "--quiet", "--threads", "1", "--out",
            cut.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (rows(cut / "runs.sqlite") < 4 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign ended before it could be killed";
  const int before = rows(cut / "runs.sqlite");
  EXPECT_GE(before, 4);
  EXPECT_LT(before, 16);
  const ProgramRun resumed =
      ecpd("falsify " + s + " --quiet --threads 2 --resume --out " + cut.string());
  ASSERT_EQ(resumed.exit_code, 1) << resumed.err;
  EXPECT_EQ(result(whole), result(cut));
  const json j = json::parse(slurp(cut / "falsification.json"));
  EXPECT_EQ(j["provenance"]["resumed_runs"].get<int>(), before);
  EXPECT_EQ(rows(cut / "runs.sqlite"), rows(whole / "runs.sqlite"));
  // Resuming with another seed is refused: the rows belong to the first.
  const ProgramRun other =
      ecpd("falsify " + s + " --quiet --seed 9 --resume --out " + cut.string());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("runs.sqlite: holds the runs of another spec"), std::string::npos)
      << other.err;
}

TEST_F(Falsify, RunsThatFailAreRecordedAndAllFailingExitsThree) {
  // beta and energy_limit drawn independently: beta ≥ energy_limit is no valid law (thesis eq. 3.8),
  // so those members fail; the others run.
  const std::string mixed =
      spec("mixed", "[-50, -5]", 8, 0,
           "  parameters: {controller.beta: [0.3, 0.79], controller.energy_limit: [0.5, 0.9]}\n",
           "base-low-beta.yaml");
  const fs::path out = dir_ / "mixed";
  const ProgramRun r = ecpd("falsify " + mixed + " --quiet --out " + out.string());
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const json j = result(out);
  EXPECT_GT(j["failed_runs"].get<int>(), 0);
  EXPECT_LT(j["failed_runs"].get<int>(), 8);
  EXPECT_EQ(rows(out / "runs.sqlite", "WHERE status = 'failed' AND failure LIKE '%beta%'"),
            j["failed_runs"].get<int>());
  const std::string none =
      spec("none", "[-50, -5]", 4, 2,
           "  parameters: {controller.beta: [0.56, 0.59], controller.energy_limit: [0.5, 0.55]}\n",
           "base-low-beta.yaml");
  const ProgramRun all = ecpd("falsify " + none + " --quiet --out " + (dir_ / "none").string());
  EXPECT_EQ(all.exit_code, 3) << all.err;
  EXPECT_EQ(result(dir_ / "none")["failed_runs"], 4);
}

TEST_F(Falsify, BadSpecsExitTwoWithOneLine) {
  for (const std::string magnitude : {"[20, 5]", "[]"}) {
    const ProgramRun r =
        ecpd("falsify " + spec("bad", magnitude, 4, 0) + " --out " + (dir_ / "bad").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("class.magnitude"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const ProgramRun runs = ecpd("falsify " + spec("bad", "[5, 20]", 4, 0) + " --runs 0 --out " +
                               (dir_ / "bad").string());
  EXPECT_EQ(runs.exit_code, 2);
  EXPECT_NE(runs.err.find("--runs"), std::string::npos) << runs.err;
}

}  // namespace
