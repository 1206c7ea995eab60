// Every bad input of `ecpd model` gets one clear line on stderr naming what is wrong, nothing
// on stdout, and exit code 2 (CONTRACT.md) — never a crash or a library's own messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli_fixture.h"
#include "tests/urdf_writer.h"

namespace ecpd {
namespace {

namespace fs = std::filesystem;

class BadInput : public testing::CliFixture {};
using testing::ProgramRun;
using testing::slurp;

TEST_F(BadInput, TheBundledModelIsAccepted) {  // the positive twin of every case below
  const ProgramRun r = ecpd("model --q 0,-1,0,0,0,0,0 --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("\"coriolis\""), std::string::npos);
  const ProgramRun edited =
      ecpd("model --urdf " + talosWith("<mass value=\"1.47029\"/>", "<mass value=\"1.47029\"/>"));
  EXPECT_EQ(edited.exit_code, 0) << edited.err;
}

TEST_F(BadInput, MissingFile) {
  expectRejected("model --urdf " + (dir_ / "absent.urdf").string(),
                 "absent.urdf: cannot open the URDF file");
}

TEST_F(BadInput, MalformedXml) {
  expectRejected("model --urdf " + write("broken.urdf", "<robot name=\"x\"><link name=\"a\">"),
                 "broken.urdf: not a valid URDF");
}

TEST_F(BadInput, NotARobot) {
  expectRejected("model --urdf " + write("other.urdf", "<?xml version=\"1.0\"?><world/>"),
                 "not a valid URDF");
}

TEST_F(BadInput, UnknownBaseAndTip) {
  expectRejected("model --base torso_9_link", "unknown base link 'torso_9_link'");
  expectRejected("model --tip arm_right_8_link", "unknown tip link 'arm_right_8_link'");
}

TEST_F(BadInput, NoChainBetweenBaseAndTip) {
  expectRejected("model --base arm_right_5_link --tip arm_right_2_link",
                 "no chain from base 'arm_right_5_link' to tip 'arm_right_2_link'");
}

TEST_F(BadInput, NegativeMass) {
  expectRejected(
      "model --urdf " + talosWith("<mass value=\"1.47029\"/>", "<mass value=\"-1.47029\"/>"),
      "link 'arm_right_3_link' <inertial>: mass is -1.47029 kg, expected a mass ≥ 0");
}

// `ecpd model` on the bundled URDF with one text replaced: {from, to, what the message says}.
struct UrdfEdit {
  std::string from, to, expected;
};

TEST_F(BadInput, NanAndInfValues) {
  for (const UrdfEdit& e : std::vector<UrdfEdit>{
           {"<origin xyz=\"-0.00655 -0.02107 -0.02612\"", "<origin xyz=\"nan -0.02107 -0.02612\"",
            "Could not parse inertial element for Link [arm_right_4_link]"},
           {"effort=\"22.32\"", "effort=\"inf\"",
            "effort value (inf) is not a valid float; Could not parse limit element for joint "
            "[arm_right_2_joint]"},
           {"ixx=\"0.002217\"", "ixx=\"nan\"",
            "inertia element ixx is not a valid double; Could not parse inertial element for Link "
            "[arm_right_4_link]"},
           {"<mass value=\"1.10216\"/>", "<mass value=\"1e400\"/>",
            "Could not parse inertial element for Link [arm_right_4_link]"}})
    expectRejected("model --urdf " + talosWith(e.from, e.to), e.expected);
}

TEST_F(BadInput, UnsupportedJointTypes) {
  // The last off the chain: a floating joint cannot be held rigid there either.
  for (const auto& [joint, type] :
       std::vector<std::pair<std::string, std::string>>{{"arm_right_4_joint", "floating"},
                                                        {"arm_right_4_joint", "planar"},
                                                        {"gripper_right_joint", "floating"}})
    expectRejected("model --urdf " + talosWith("\"" + joint + "\" type=\"revolute\"",
                                               "\"" + joint + "\" type=\"" + type + "\""),
                   "joint '" + joint + "' is " + type);
}

TEST_F(BadInput, LoopedStructure) {
  expectRejected(
      "model --urdf " +
          talosWith("</robot>",
                    "<joint name=\"loop\" type=\"fixed\"><parent link=\"arm_right_3_link\"/>"
                    "<child link=\"arm_right_5_link\"/></joint></robot>"),
      "looped structure: link 'arm_right_5_link'");
}

TEST_F(BadInput, JointVectorsOfTheWrongLength) {
  expectRejected("model --q 0,-1", "--q has 2 value(s), expected 7");
  expectRejected("model --qd 0,0,0,0,0,0,0,0", "--qd has 8 value(s), expected 7");
  expectRejected("model --q 0,x,0,0,0,0,0", "--q: entry 1 ('x') is not a finite number");
  expectRejected("model --q 0,nan,0,0,0,0,0", "--q: entry 1 ('nan') is not a finite number");
  expectRejected("model --gravity 0,-9.81", "--gravity: 2 values, expected 3");
}

// A two-joint chain base → a → b: a is 1 kg with 0.01 kg·m² about each axis, b is the link given.
std::string twoJointChain(const testing::TestLink& b) {
  testing::TestJoint j1{"j1", "revolute", "base", "a"},
      j2{"j2", "revolute", "a", "b", Eigen::Vector3d(0.3, 0, 0)};
  return testing::UrdfWriter()
      .link({"base"})
      .link({"a", 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(),
             Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal()})
      .link(b)
      .joint(j1)
      .joint(j2)
      .str();
}

TEST_F(BadInput, UnphysicalInertiaNeedsTheExplicitRepair) {
  const std::string urdf = write(
      "triangle.urdf", twoJointChain({"b", 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d(0.01, 0.01, 0.03).asDiagonal()}));
  expectRejected("model --urdf " + urdf + " --base base --tip b",
                 "link 'b' (moving body with 1 lumped link(s)): composite principal moments");
  const ProgramRun repaired =
      ecpd("model --urdf " + urdf + " --base base --tip b --repair-inertia");
  EXPECT_EQ(repaired.exit_code, 0) << repaired.err;
  EXPECT_NE(repaired.out.find("repaired (--repair-inertia)"), std::string::npos) << repaired.out;
}

TEST_F(BadInput, MasslessEndOfTheChain) {
  const std::string urdf = write("massless.urdf", twoJointChain({"b"}));
  expectRejected("model --urdf " + urdf + " --base base --tip b",
                 "joint 'j2' moves no mass or inertia");
}

TEST_F(BadInput, SimulateRefusesABadScenarioAndWritesNothing) {
  const std::string good = slurp(std::string(ECPD_SOURCE_DIR) + "/scenarios/sim-pd-15N.yaml");
  std::string bad = good;
  bad.replace(bad.find("kd0: 6"), 6, "kd0: [6, 6]");
  const std::string out = (dir_ / "out").string();
  expectRejected("simulate " + write("bad.yaml", bad) + " --out " + out,
                 "bad.yaml: controller.kd0: 2 values, expected 7 (one per joint)");
  EXPECT_FALSE(fs::exists(out + "/trace.csv"));
  expectRejected("simulate " + (dir_ / "absent.yaml").string() + " --out " + out,
                 "absent.yaml: cannot open the scenario file");
  expectRejected(
      "simulate " + write("good.yaml", good) + " --out " + out + " --set controller.kp0=-1",
      "controller.kp0: -1 for arm_right_1_joint is negative, expected gains ≥ 0");
  EXPECT_FALSE(fs::exists(out + "/trace.csv"));
  // An output folder that cannot be made is refused before any work.
  const std::string file = write("not_a_folder", "x");
  expectRejected("simulate " + write("good.yaml", good) + " --out " + file + "/sub",
                 "cannot create the folder");
}

TEST_F(BadInput, SimulateWritesBothOutputsForAGoodScenario) {  // the positive twin
  const std::string out = (dir_ / "good_out").string();
  const ProgramRun r = ecpd("simulate " + std::string(ECPD_SOURCE_DIR) +
                            "/scenarios/sim-pd-15N.yaml --set duration=0.05 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/trace.csv"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  EXPECT_NE(slurp(out + "/trace.csv").find("t,q_arm_right_1_joint"), std::string::npos);
  EXPECT_EQ(slurp(out + "/budget.csv")
                .rfind("t,dV_flow,dV_gain,dV_reference,damping,gravity_model,sampling,saturation,"
                       "external,friction,stops,gain_rate,tau_cmd_arm_right_1_joint",
                       0),
            0u);
}

TEST_F(BadInput, VerifyRefusesABadCampaignBeforeRunning) {
  const std::string out = (dir_ / "verify_out").string();
  expectRejected(
      "verify " + write("c.yaml", "name: c\nscenarios: [missing.yaml]\n") + " --out " + out,
      "missing.yaml: cannot open the scenario file");
  EXPECT_FALSE(fs::exists(out + "/verification.json"));
  expectRejected("verify " + (dir_ / "absent.yaml").string(),
                 "absent.yaml: cannot open the campaign file");
  // An expectation without its reason is refused before anything runs, naming the scenario and
  // the property; its twin with the reason runs (positive twin in test_campaign.cpp).
  expectRejected(
      "verify " +
          write("nowhy.yaml",
                "name: c\nscenarios:\n  - name: pushed\n    expect: {energy_bound: fail}\n"
                "    controller: {type: pd}\n    duration: 0.01\n") +
          " --out " + out,
      "scenarios[0]: expect.energy_bound: scenario 'pushed', property energy_bound: no reason "
      "recorded");
  EXPECT_FALSE(fs::exists(out + "/verification.json"));
}

// `ecpd report DIR` reads only DIR's files; each bad one is one line naming it, and report.html
// is not written (or is left as it was).
TEST_F(BadInput, ReportRefusesBadFilesAndWritesNothing) {
  const std::string campaign =
      write("tiny.yaml", "name: tiny\nscenarios:\n" + testing::shortPushEntry("probe", "0.2"));
  const fs::path good = dir_ / "verified";
  const ProgramRun verify = ecpd("verify " + campaign + " --out " + good.string());
  ASSERT_TRUE(verify.exit_code == 0 || verify.exit_code == 1) << verify.err;
  ASSERT_TRUE(fs::exists(good / "report.html"));
  // The positive twin: the intact folder is accepted and its report rebuilt.
  fs::remove(good / "report.html");
  const ProgramRun ok = ecpd("report " + good.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.err, "");
  EXPECT_TRUE(fs::exists(good / "report.html"));

  // Each case edits a fresh copy, without its report.html.
  int copies = 0;
  auto copy = [&] {
    const fs::path c = dir_ / ("copy" + std::to_string(++copies));
    fs::copy(good, c, fs::copy_options::recursive);
    fs::remove(c / "report.html");
    return c;
  };
  auto rejected = [&](const fs::path& c, const std::string& expected) {
    expectRejected("report " + c.string(), expected);
    EXPECT_FALSE(fs::exists(c / "report.html")) << expected;
  };
  expectRejected("report " + (dir_ / "absent").string(), "absent: no such folder");
  expectRejected("report " + write("plain_file", "x"), "plain_file: is not a folder");

  fs::path c = copy();
  fs::remove(c / "verification.json");
  rejected(c, c.string() + "/verification.json: cannot open the file");
  c = copy();
  std::ofstream(c / "verification.json") << "{\"verdict\": \"pass\", ";
  rejected(c, c.string() + "/verification.json: not valid JSON");
  c = copy();
  {
    nlohmann::json v = nlohmann::json::parse(slurp(c / "verification.json"));
    v["scenarios"][0].erase("figure_joint");
    std::ofstream(c / "verification.json") << v.dump(2);
  }
  rejected(c, "verification.json: scenarios[0].figure_joint: missing, expected a string");
  c = copy();
  {
    nlohmann::json v = nlohmann::json::parse(slurp(c / "verification.json"));
    v["properties"][0]["value"] = "high";
    std::ofstream(c / "verification.json") << v.dump(2);
  }
  rejected(c, "verification.json: properties[0].value: is string, expected a number or null");
  c = copy();
  fs::remove_all(c / "probe");
  rejected(c, c.string() + "/probe: no such folder");
  c = copy();
  fs::remove(c / "probe" / "budget.csv");
  rejected(c, c.string() + "/probe/budget.csv: cannot open the file");
  c = copy();
  std::ofstream(c / "probe" / "summary.json") << "{\"scenario\": \"probe\"}";
  rejected(c, "probe/summary.json: energy_limit_J: missing, expected a number");
  // A malformed row of trace.csv: a field that is not a number, then a row one field short.
  c = copy();
  {
    std::string text = slurp(c / "probe" / "trace.csv");
    const std::size_t row3 =
        text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // line 4
    text.replace(row3, text.find(',', row3) - row3, "0.0x3");
    std::ofstream(c / "probe" / "trace.csv") << text;
  }
  rejected(c, c.string() + "/probe/trace.csv: line 4: column 't' is '0.0x3', expected a number");
  c = copy();
  {
    std::string text = slurp(c / "probe" / "trace.csv");
    const std::size_t row1_end = text.find('\n', text.find('\n') + 1);
    text.erase(text.rfind(',', row1_end), row1_end - text.rfind(',', row1_end));
    std::ofstream(c / "probe" / "trace.csv") << text;
  }
  rejected(c, "probe/trace.csv: line 2: 55 fields, expected 56 (one per header column)");
  // A column missing from the header.
  c = copy();
  {
    std::string text = slurp(c / "probe" / "budget.csv");
    text.replace(text.find(",dV_gain,"), 9, ",dV_gains,");
    std::ofstream(c / "probe" / "budget.csv") << text;
  }
  rejected(c, "probe/budget.csv: no column 'dV_gain' in the header");
  // An existing report.html is left untouched by a refused rebuild.
  c = copy();
  std::ofstream(c / "report.html") << "earlier";
  std::ofstream(c / "probe" / "trace.csv") << "t,q\n0,1,2\n";
  expectRejected("report " + c.string(), "probe/trace.csv: line 2: 3 fields, expected 2");
  EXPECT_EQ(slurp(c / "report.html"), "earlier");
}

TEST_F(BadInput, UnknownFlag) {
  const ProgramRun r = ecpd("model --frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ecpd
