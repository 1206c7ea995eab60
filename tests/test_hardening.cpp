// Issue 9's findings, each on the input that found it: what an attacker or a careless user can
// feed ecpd (URDFs, scenarios, campaigns, tuning files, report folders) must give one line,
// exit 2 and nothing written; never a command run, a file written outside --out, a hang, a
// crash, a silent empty run or a mixed output folder.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <thread>

#include "common/errors.h"
#include "reports/atomic_file.h"
#include "simulation/scenario.h"
#include "tests/cli_fixture.h"
#include "tests/urdf_writer.h"
#include "verification/campaign.h"

namespace ecpd {
namespace {

using testing::ProgramRun;
using testing::slurp;
namespace fs = std::filesystem;

class Hardening : public testing::CliFixture {
 protected:
  // A scenario that runs in a fraction of a second: the continuous-time law, at rest.
  std::string quickScenario(const std::string& name = "quick", const std::string& extra = "") {
    return "name: " + name + "\ncontroller: {type: adaptive, rate_hz: 0}\nduration: 0.02\n" + extra;
  }
  std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
      text.replace(at, from.size(), to);
    return text;
  }
  bool exists(const fs::path& p) {
    std::error_code ec;
    return fs::exists(fs::symlink_status(p, ec));
  }
  // Entries of `folder` whose names start with `prefix`.
  int entriesStartingWith(const fs::path& folder, const std::string& prefix) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().filename().string().rfind(prefix, 0) == 0) ++n;
    return n;
  }
};

// --- Security ------------------------------------------------------------------------------

TEST_F(Hardening, AJointNameRunsNoCommandThroughGnuplot) {
  const fs::path touched = dir_ / "touched";
  const std::string joint = "arm_right_2_`touch " + touched.string() + "`_joint";
  const std::string urdf = write("edited.urdf", replaceAll(talos_, "arm_right_2_joint", joint));
  const std::string campaign =
      write("c.yaml", "name: c\nscenarios:\n  - name: quick\n    model: {urdf: " + urdf +
                          "}\n    controller: {type: adaptive, rate_hz: 0}\n    duration: 0.02\n"
                          "    settle: {joint: \"" +
                          joint +
                          "\"}\n    disturbances: [{link: arm_right_4_link, "
                          "direction: {tangent_of: \"" +
                          joint + "\"}, magnitude: 5, start: 0.0, end: 0.01}]\n");
  const ProgramRun verify = ecpd("verify " + campaign + " --out " + (dir_ / "v").string());
  EXPECT_TRUE(verify.exit_code == 0 || verify.exit_code == 1) << verify.err;
  EXPECT_FALSE(exists(touched)) << "gnuplot ran a backquoted command from a joint name (verify)";
  const std::string html = slurp(dir_ / "v" / "report.html");
  EXPECT_NE(html.find("`touch"), std::string::npos) << "the name must still be shown, as text";
  const ProgramRun report = ecpd("report " + (dir_ / "v").string());
  EXPECT_EQ(report.exit_code, 0) << report.err;
  EXPECT_FALSE(exists(touched)) << "gnuplot ran a backquoted command from a joint name (report)";
}

TEST_F(Hardening, AScenarioNameCannotBecomeAPathOutsideItsFolder) {
  const fs::path out = dir_ / "deep" / "out";
  for (const std::string name :
       {"../../escaped", "..", "\"\"", "report.html", "a/b", ".hidden", "verification"}) {
    SCOPED_TRACE(name);
    const std::string campaign = write(
        "c.yaml", "name: c\nscenarios:\n  - " + replaceAll(quickScenario(name), "\n", "\n    "));
    expectRejected("verify " + campaign + " --out " + out.string(), "name:");
    EXPECT_FALSE(exists(dir_ / "escaped"));
    EXPECT_FALSE(exists(out));
  }
  // The twin: an ordinary name is an ordinary folder inside --out.
  const std::string campaign =
      write("c.yaml",
            "name: c\nscenarios:\n  - " + replaceAll(quickScenario("ok-name_1.2"), "\n", "\n    "));
  const ProgramRun r = ecpd("verify " + campaign + " --out " + out.string());
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "ok-name_1.2" / "trace.csv"));
}

TEST_F(Hardening, APlantedLinkIsReplacedNeverFollowed) {
  const fs::path victim = dir_ / "victim.txt";
  std::ofstream(victim) << "precious";
  // writeFileAtomically over a link: the link is replaced, the file it names is untouched.
  const fs::path link = dir_ / "linked.csv";
  fs::create_symlink(victim, link);
  reports::writeFileAtomically(link.string(), "new\n");
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_FALSE(fs::is_symlink(link));
  EXPECT_EQ(slurp(link), "new\n");
  // Through the command: an earlier output folder with trace.csv pointing at the victim.
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{}";
  fs::create_symlink(victim, out / "trace.csv");
  fs::create_symlink(victim, out / "budget.csv");
  const ProgramRun r =
      ecpd("simulate " + write("s.yaml", quickScenario()) + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(victim), "precious");
  for (const char* f : {"trace.csv", "budget.csv", "summary.json"}) {
    EXPECT_FALSE(fs::is_symlink(out / f)) << f;
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  EXPECT_EQ(entriesStartingWith(dir_, ".out.ecpd-"), 0) << "the staging folder was left behind";
}

TEST_F(Hardening, AFolderOfOtherFilesIsNotReplaced) {
  const fs::path out = dir_ / "mine";
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "years of work";
  expectRejected("simulate " + write("s.yaml", quickScenario()) + " --out " + out.string(),
                 "not an ecpd output");
  EXPECT_EQ(slurp(out / "thesis.tex"), "years of work");
  expectRejected("simulate " + write("s.yaml", quickScenario()) + " --out .", "a name of its own");
}

// --- Wrong answers without an error ---------------------------------------------------------

TEST_F(Hardening, TickCountsThatOverflowOrCutTheRunShortAreRefused) {
  const std::string s = write("s.yaml", "name: s\ncontroller: {type: adaptive}\nduration: 0.4\n");
  const std::string out = (dir_ / "out").string();
  expectRejected("simulate " + s + " --out " + out + " --set duration=1e16",
                 "duration: 1e+16 s is");
  expectRejected("simulate " + s + " --out " + out + " --set controller.rate_hz=1e308",
                 "controller.rate_hz");
  expectRejected("simulate " + s + " --out " + out + " --set controller.rate_hz=4.9e-324",
                 "shorter than one");
  expectRejected(
      "simulate " + s + " --out " + out + " --set controller.rate_hz=1 --set duration=1.4",
      "not a whole number of control periods");
  expectRejected(
      "simulate " + s + " --out " + out + " --set controller.rate_hz=1000000 --set duration=3",
      "the limit is 2000000 rows");
  EXPECT_FALSE(exists(out));
  // The twin: 2 s at 1 Hz is two ticks, three rows (t = 0, 1, 2).
  const ProgramRun r =
      ecpd("simulate " + s + " --out " + out + " --set controller.rate_hz=1 --set duration=2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string trace = slurp(out + "/trace.csv");
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 4);
  EXPECT_NE(trace.find("\n2,"), std::string::npos);
}

TEST_F(Hardening, TwoScenariosOfOneNameInACampaignAreRefused) {
  const std::string twice = "name: c\nscenarios:\n  - " +
                            replaceAll(quickScenario("same"), "\n", "\n    ") + "\n  - " +
                            replaceAll(quickScenario("same"), "\n", "\n    ");
  expectRejected("verify " + write("c.yaml", twice) + " --out " + (dir_ / "v").string(),
                 "the name 'same' is taken by scenarios[0]");
  const std::string distinct = "name: c\nscenarios:\n  - " +
                               replaceAll(quickScenario("one"), "\n", "\n    ") + "\n  - " +
                               replaceAll(quickScenario("two"), "\n", "\n    ");
  EXPECT_EQ(verification::loadCampaign(write("c.yaml", distinct)).scenarios.size(), 2u);
}

TEST_F(Hardening, AKeyGivenTwiceIsRefusedNotResolvedToTheFirst) {
  const std::string out = (dir_ / "out").string();
  expectRejected(
      "simulate " +
          write("s.yaml", "name: s\ncontroller: {type: pd, kp0: 5, kp0: -5}\nduration: 0.02\n") +
          " --out " + out,
      "line 2: the key 'kp0' appears twice");
  expectRejected("simulate " + write("s.yaml", quickScenario() + "duration: 1\n") + " --out " + out,
                 "the key 'duration' appears twice");
  EXPECT_EQ(
      simulation::parseScenario("name: s\ncontroller: {type: pd, kp0: 5}\nduration: 0.02\n", "s")
          .controller.law.kp0[0],
      5.0);
}

TEST_F(Hardening, ThresholdsAreNumbersAboveZeroWithKnownNames) {
  const std::string head = "name: c\nscenarios:\n  - " +
                           replaceAll(quickScenario(), "\n", "\n    ") + "\nthresholds:\n  ";
  const std::string v = " --out " + (dir_ / "v").string();
  expectRejected(
      "verify " + write("c.yaml", head + "integrator_agreement: {tolerance_rad: .nan}\n") + v,
      "tolerance_rad: expected a finite number");
  expectRejected(
      "verify " + write("c.yaml", head + "integrator_agreement: {tolerance_rad: -1}\n") + v,
      "expected a number > 0");
  expectRejected(
      "verify " + write("c.yaml", head + "integrator_agreement: {tolerence_rad: 1e-4}\n") + v,
      "unknown key");
  expectRejected("verify " + write("c.yaml", head + "energy_bnd: {x: 1}\n") + v,
                 "thresholds.energy_bnd: unknown key");
  expectRejected(
      "verify " + write("c.yaml", head + "integrator_agreement: {tolerance_rad: [1]}\n") + v,
      "expected a number");
  EXPECT_EQ(verification::loadCampaign(
                write("c.yaml", head + "integrator_agreement: {tolerance_rad: 1e-3}\n"))
                .thresholds.at("integrator_agreement")
                .at("tolerance_rad"),
            1e-3);
}

TEST_F(Hardening, AJointNameThatWouldBreakTheCsvIsRefused) {
  for (const std::string& bad : {std::string("arm,right"), std::string("arm&quot;right"),
                                 std::string("arm&#10;right"), std::string("arm&#27;right")}) {
    SCOPED_TRACE(bad);
    const std::string urdf =
        write("bad.urdf", replaceAll(talos_, "\"arm_right_3_joint\"", "\"" + bad + "\""));
    expectRejected("model --urdf " + urdf, "joint '");
  }
  const std::string urdf =
      write("ok.urdf", replaceAll(talos_, "\"arm_right_3_joint\"", "\"arm right 3 (`elbow`)\""));
  EXPECT_EQ(ecpd("model --urdf " + urdf).exit_code, 0);
}

// --- Crashes, hangs, unbounded resources ----------------------------------------------------

// A <robot> with `depth` nested elements inside (XML nesting depth + 1).
std::string nestedRobot(int depth) {
  std::string xml = "<robot name=\"r\">";
  for (int i = 0; i < depth; ++i) xml += "<a>";
  for (int i = 0; i < depth; ++i) xml += "</a>";
  return xml + "</robot>";
}

TEST_F(Hardening, AUrdfNestedDeepIsRefusedBeforeTheXmlParserRecurses) {
  const std::string deep = nestedRobot(50000);
  expectRejected("model --urdf " + write("deep.urdf", deep), "nested 50001 deep");
  const ProgramRun twin =
      ecpd("model --urdf " + write("shallow.urdf", talos_));  // the bundled arm nests 4 deep
  EXPECT_EQ(twin.exit_code, 0) << twin.err;
}

TEST_F(Hardening, AFifoOrADeviceIsRefusedInsteadOfReadForever) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The fixture runs ecpd under `timeout`: a hang here is exit 124, a failure, not a stall.
  expectRejected("simulate " + fifo.string() + " --out " + (dir_ / "o").string(),
                 "not a regular file (a FIFO)");
  expectRejected("model --urdf " + fifo.string(), "not a regular file (a FIFO)");
  expectRejected("simulate /dev/zero --out " + (dir_ / "o").string(),
                 "not a regular file (a character device)");
  expectRejected("model --urdf /dev/zero", "not a regular file (a character device)");
  // A CSV of a report folder replaced by a FIFO.
  const fs::path v = dir_ / "v";
  const std::string campaign =
      write("c.yaml", "name: c\nscenarios:\n  - " + replaceAll(quickScenario(), "\n", "\n    "));
  ASSERT_LE(ecpd("verify " + campaign + " --out " + v.string()).exit_code, 1);
  fs::remove(v / "quick" / "trace.csv");
  ASSERT_EQ(::mkfifo((v / "quick" / "trace.csv").c_str(), 0600), 0);
  expectRejected("report " + v.string(), "trace.csv: the file is not a regular file (a FIFO)");
}

TEST_F(Hardening, AChainWithMoreJointsThanTheLimitIsRefused) {
  auto chain = [](int joints) {
    testing::UrdfWriter w;
    for (int i = 0; i <= joints; ++i)
      w.link({"l" + std::to_string(i), 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(),
              0.01 * Eigen::Matrix3d::Identity()});
    for (int i = 0; i < joints; ++i) {
      testing::TestJoint j;
      j.name = "j" + std::to_string(i), j.parent = "l" + std::to_string(i),
      j.child = "l" + std::to_string(i + 1);
      j.xyz = Eigen::Vector3d(0.2, 0, 0);
      w.joint(j);
    }
    return w.str();
  };
  expectRejected("model --urdf " + write("long.urdf", chain(65)) + " --base l0 --tip l65",
                 "has 65 moving joints; the limit is 64");
  const ProgramRun twin =
      ecpd("model --urdf " + write("ok.urdf", chain(12)) + " --base l0 --tip l12");
  EXPECT_EQ(twin.exit_code, 0) << twin.err;
}

TEST_F(Hardening, AFileLargerThanItsLimitIsRefusedUnread) {
  std::string big = quickScenario() + "# ";
  big.append((4u << 20) + 10, 'x');
  expectRejected("simulate " + write("big.yaml", big) + " --out " + (dir_ / "o").string(),
                 "larger than the limit of 4 MiB");
}

// The parsers added with armature, body regions and falsification read through the same gate.
TEST_F(Hardening, TheSrdfTheBodyTableAndTheFalsifySpecGoThroughTheSameChecks) {
  const std::string deep = nestedRobot(50000);
  expectRejected("model --srdf " + write("deep.srdf", deep), "nested 50001 deep");
  const fs::path fifo = dir_ / "table.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectRejected(
      "simulate " + write("s.yaml", quickScenario()) + " --out " + (dir_ / "o").string() +
          " --set controller.body_model=" + fifo.string() +
          " --set 'controller.energy_limit={body_region: hand_finger, contact: transient}'",
      "not a regular file (a FIFO)");
  const std::string spec =
      "name: f\nbase: " + write("b.yaml", quickScenario("b")) +
      "\nclass: {magnitude: [1, 2], magnitude: [3, 4], onset: [0, 0.01], duration: [0.005, 0.01], "
      "link: [arm_right_4_link], direction: {tangent_of: [arm_right_2_joint]}}\n";
  expectRejected("falsify " + write("f.yaml", spec) + " --out " + (dir_ / "f").string(),
                 "the key 'magnitude' appears twice");
  EXPECT_EQ(
      ecpd("model --srdf " + std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.srdf")
          .exit_code,
      0);
}

// --- Exit codes and messages ----------------------------------------------------------------

TEST_F(Hardening, MalformedFieldsAreBadInputNamingTheFieldNeverAnInternalError) {
  const std::string out = " --out " + (dir_ / "o").string();
  const std::string push =
      "disturbances: [{link: arm_right_5_link, direction: DIR, magnitude: 1, start: 0, end: "
      "0.01}]\n";
  expectRejected("simulate " + write("s.yaml", quickScenario() + "? [a, b]\n: 1\n") + out,
                 "a mapping key is a list or a mapping");
  expectRejected(
      "simulate " + write("s.yaml", quickScenario("q", replaceAll(push, "DIR", "{}"))) + out,
      "direction.tangent_of: missing");
  expectRejected("simulate " +
                     write("s.yaml", "name: s\ncontroller: {type: pd, kp0: 5}\nduration: 0.02\n") +
                     out + " --set controller.kp0.x=1",
                 "'kp0' is a value, not a mapping or a list");
  expectRejected("simulate " + write("s.yaml", quickScenario()) + out + " --set 'name=[a'",
                 "--set 'name=[a': the value");
  expectRejected(
      "verify " +
          write("c.yaml", "name: [a]\nscenarios: [" + write("s.yaml", quickScenario()) + "]\n") +
          out,
      "c.yaml: name: expected a string");
  expectRejected(
      "simulate " +
          write("s.yaml", "name: \"bad\xff\"\ncontroller: {type: adaptive}\nduration: 0.02\n") +
          out,
      "name: expected UTF-8 text");
  const std::string tuning = "name: t\ntraining: [" + std::string(ECPD_SOURCE_DIR) +
                             "/scenarios/sim-elbow-adaptive-30N.yaml]\n"
                             "parameters: {beta: {lower: 0.1, upper: 0.7}}\n";
  expectRejected("tune " + write("t.yaml", tuning + "limits: {max_iterations: 1e30}\n") + out,
                 "limits.max_iterations: 1e30, expected a whole number");
  expectRejected(
      "tune " + write("t.yaml", "name: [a]\n" + tuning.substr(tuning.find('\n') + 1)) + out,
      "t.yaml: name: expected a string");
  expectRejected("simulate " + (dir_ / std::string(5000, 'x')).string() + out,
                 "File name too long");
  expectRejected("simulate " +
                     write("s.yaml", std::string("a: ") + std::string(100000, '[') +
                                         std::string(100000, ']')) +
                     out,
                 "nested too deep");
  // A number JSON cannot hold, in a report's input.
  const fs::path v = dir_ / "v";
  const std::string campaign =
      write("c.yaml", "name: c\nscenarios:\n  - " + replaceAll(quickScenario(), "\n", "\n    "));
  ASSERT_LE(ecpd("verify " + campaign + " --out " + v.string()).exit_code, 1);
  std::string json = slurp(v / "verification.json");
  json.insert(json.find('{') + 1, "\"big\": 1e400,");
  std::ofstream(v / "verification.json") << json;
  expectRejected("report " + v.string(), "verification.json: not valid JSON");
}

TEST_F(Hardening, ADivergingRunIsANumericalFailureWithItsTraceKept) {
  const std::string s =
      write("s.yaml",
            "name: s\ncontroller: {type: adaptive, kp0: 5}\nduration: 0.3\n"
            "disturbances: [{link: arm_right_5_link, direction: {tangent_of: arm_right_2_joint}, "
            "magnitude: 30, start: 0.1, end: 0.2}]\n"
            "integrator: {method: cvode-bdf}\n");  // as in the finding (then the default)
  for (const std::string set :
       {"controller.kd0=1e308", "disturbances.0.magnitude=1e308", "integrator.rtol=1e308"}) {
    SCOPED_TRACE(set);
    const fs::path out = dir_ / "out";
    const ProgramRun r = ecpd("simulate " + s + " --out " + out.string() + " --set " + set);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("became"), std::string::npos) << r.err;
    // The trace holds every tick up to the one the message names (1 kHz: t/1 ms + 1 rows).
    std::smatch kept;
    ASSERT_TRUE(std::regex_search(r.err, kept, std::regex("trace up to t = ([0-9.e-]+) s is kept")))
        << r.err;
    const double t_kept = std::stod(kept[1]);
    const std::string trace = slurp(out / "trace.csv");
    EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), std::lround(t_kept / 1e-3) + 2)
        << "header and rows 0 … t";
    const std::string last = trace.substr(trace.rfind('\n', trace.size() - 2) + 1);
    EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), t_kept);
    EXPECT_NE(slurp(out / "summary.json").find("non-finite"), std::string::npos);
  }
  const ProgramRun twin = ecpd("simulate " + s + " --out " + (dir_ / "out").string());
  EXPECT_EQ(twin.exit_code, 0) << twin.err;
}

TEST_F(Hardening, EveryMessageIsOneLine) {
  expectRejected("frobnicate", "unknown command 'frobnicate'; expected one of: model, simulate");
  expectRejected("simulate", "scenario is required");
  expectRejected("simulate x.yaml --bogus", "--bogus");
  expectRejected(
      "simulate " +
          write("s.yaml", "name: \"two\\nlines\"\ncontroller: {type: adaptive}\nduration: 0.02\n"),
      "'two\\nlines' may hold only");
  // Simbody's own multi-line assertion text, for a link with inertia but no mass.
  const std::string urdf =
      write("m.urdf", replaceAll(talos_, "<mass value=\"1.47029\"/>", "<mass value=\"0\"/>"));
  expectRejected("model --urdf " + urdf, "the mass is 0 but the inertia is not");
}

// --- The output set -------------------------------------------------------------------------

TEST_F(Hardening, ASignalLeavesTheOldOutputWholeAndNoTemporaries) {
  // Long enough (≈ 4 s of computing) that every signal below comes while it runs.
  const std::string s = write("s.yaml", "name: s\ncontroller: {type: adaptive}\nduration: 60\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(ecpd("simulate " + s + " --out " + out.string() + " --set duration=0.01").exit_code, 0);
  const std::string before = slurp(out / "trace.csv");
  for (int sig : {SIGTERM, SIGINT, SIGKILL}) {
    SCOPED_TRACE(sig);
    const std::string cmd = std::string(ECPD_BINARY) + " simulate " + s + " --out " + out.string() +
                            " >/dev/null 2>&1 & echo $!";
    FILE* p = ::popen(cmd.c_str(), "r");
    int pid = 0;
    ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
    ::pclose(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ::kill(pid, sig);
    for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(slurp(out / "trace.csv"), before) << "the old output must stay whole";
    if (sig != SIGKILL) {
      EXPECT_EQ(entriesStartingWith(dir_, ".out.ecpd-"), 0) << "a staging folder was left";
    }
  }
  EXPECT_EQ(entriesStartingWith(dir_, ".out.ecpd-"), 1) << "SIGKILL cannot clean up: one is left";
  // The next run removes what the killed process left, and replaces the output whole.
  ASSERT_EQ(ecpd("simulate " + s + " --out " + out.string() + " --set duration=0.02").exit_code, 0);
  EXPECT_EQ(entriesStartingWith(dir_, ".out.ecpd-"), 0);
  EXPECT_NE(slurp(out / "trace.csv"), before);
}

}  // namespace
}  // namespace ecpd
