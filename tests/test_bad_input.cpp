// Every bad input of `ecpd model` gets one clear line on stderr naming what is wrong, nothing
// on stdout, and exit code 2 (CONTRACT.md) — never a crash or a library's own messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/urdf_writer.h"

namespace ecpd {
namespace {

namespace fs = std::filesystem;

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ecpd_bad_input_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    talos_ = slurp(std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // The bundled URDF with one piece of text replaced (which must exist).
  std::string talosWith(const std::string& from, const std::string& to) {
    std::string text = talos_;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return write("edited.urdf", text);
  }

  ProgramRun ecpd(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = std::string(ECPD_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    ProgramRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  // Exit 2, nothing on stdout, one line on stderr that starts "ecpd: " and says `expected`.
  void expectRejected(const std::string& args, const std::string& expected) {
    const ProgramRun r = ecpd(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
    EXPECT_EQ(r.err.rfind("ecpd: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected '" << expected << "' in:\n" << r.err;
  }

  fs::path dir_;
  std::string talos_;
};

TEST_F(BadInput, TheBundledModelIsAccepted) {  // the positive twin of every case below
  const ProgramRun r = ecpd("model --q 0,-1,0,0,0,0,0 --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("\"coriolis\""), std::string::npos);
  const ProgramRun edited = ecpd("model --urdf " + talosWith("<mass value=\"1.47029\"/>", "<mass value=\"1.47029\"/>"));
  EXPECT_EQ(edited.exit_code, 0) << edited.err;
}

TEST_F(BadInput, MissingFile) {
  expectRejected("model --urdf " + (dir_ / "absent.urdf").string(), "absent.urdf: cannot open the URDF file");
}

TEST_F(BadInput, MalformedXml) {
  expectRejected("model --urdf " + write("broken.urdf", "<robot name=\"x\"><link name=\"a\">"), "broken.urdf: not a valid URDF");
}

TEST_F(BadInput, NotARobot) {
  expectRejected("model --urdf " + write("other.urdf", "<?xml version=\"1.0\"?><world/>"), "not a valid URDF");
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
  expectRejected("model --urdf " + talosWith("<mass value=\"1.47029\"/>", "<mass value=\"-1.47029\"/>"),
                 "link 'arm_right_3_link' <inertial>: mass is -1.47029 kg, expected a mass ≥ 0");
}

TEST_F(BadInput, NanAndInfValues) {
  expectRejected("model --urdf " + talosWith("<origin xyz=\"-0.00655 -0.02107 -0.02612\"",
                                             "<origin xyz=\"nan -0.02107 -0.02612\""),
                 "Could not parse inertial element for Link [arm_right_4_link]");
  expectRejected("model --urdf " + talosWith("effort=\"22.32\"", "effort=\"inf\""),
                 "effort value (inf) is not a valid float; Could not parse limit element for joint [arm_right_2_joint]");
  expectRejected("model --urdf " + talosWith("ixx=\"0.002217\"", "ixx=\"nan\""),
                 "inertia element ixx is not a valid double; Could not parse inertial element for Link [arm_right_4_link]");
  expectRejected("model --urdf " + talosWith("<mass value=\"1.10216\"/>", "<mass value=\"1e400\"/>"),
                 "Could not parse inertial element for Link [arm_right_4_link]");
}

TEST_F(BadInput, UnsupportedJointTypes) {
  expectRejected("model --urdf " + talosWith("\"arm_right_4_joint\" type=\"revolute\"", "\"arm_right_4_joint\" type=\"floating\""),
                 "joint 'arm_right_4_joint' is floating");
  expectRejected("model --urdf " + talosWith("\"arm_right_4_joint\" type=\"revolute\"", "\"arm_right_4_joint\" type=\"planar\""),
                 "joint 'arm_right_4_joint' is planar");
  // Off the chain too: a floating joint cannot be held rigid.
  expectRejected("model --urdf " + talosWith("\"gripper_right_joint\" type=\"revolute\"", "\"gripper_right_joint\" type=\"floating\""),
                 "joint 'gripper_right_joint' is floating");
}

TEST_F(BadInput, LoopedStructure) {
  expectRejected("model --urdf " + talosWith("</robot>",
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

TEST_F(BadInput, UnphysicalInertiaNeedsTheExplicitRepair) {
  testing::TestJoint j1{"j1", "revolute", "base", "a"}, j2{"j2", "revolute", "a", "b", Eigen::Vector3d(0.3, 0, 0)};
  const std::string urdf = write("triangle.urdf",
      testing::UrdfWriter()
          .link({"base"})
          .link({"a", 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal()})
          .link({"b", 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.01, 0.03).asDiagonal()})
          .joint(j1).joint(j2).str());
  expectRejected("model --urdf " + urdf + " --base base --tip b",
                 "link 'b' (moving body with 1 lumped link(s)): composite principal moments");
  const ProgramRun repaired = ecpd("model --urdf " + urdf + " --base base --tip b --repair-inertia");
  EXPECT_EQ(repaired.exit_code, 0) << repaired.err;
  EXPECT_NE(repaired.out.find("repaired (--repair-inertia)"), std::string::npos) << repaired.out;
}

TEST_F(BadInput, MasslessEndOfTheChain) {
  testing::TestJoint j1{"j1", "revolute", "base", "a"}, j2{"j2", "revolute", "a", "b", Eigen::Vector3d(0.3, 0, 0)};
  const std::string urdf = write("massless.urdf",
      testing::UrdfWriter().link({"base"}).link({"a", 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal()})
          .link({"b"}).joint(j1).joint(j2).str());
  expectRejected("model --urdf " + urdf + " --base base --tip b", "joint 'j2' moves no mass or inertia");
}

TEST_F(BadInput, SimulateRefusesABadScenarioAndWritesNothing) {
  const std::string good = slurp(std::string(ECPD_SOURCE_DIR) + "/scenarios/sim-pd-15N.yaml");
  std::string bad = good;
  bad.replace(bad.find("kd0: 6"), 6, "kd0: [6, 6]");
  const std::string out = (dir_ / "out").string();
  expectRejected("simulate " + write("bad.yaml", bad) + " --out " + out,
                 "bad.yaml: controller.kd0: 2 values, expected 7 (one per joint)");
  EXPECT_FALSE(fs::exists(out + "/trace.csv"));
  expectRejected("simulate " + (dir_ / "absent.yaml").string() + " --out " + out, "absent.yaml: cannot open the scenario file");
  expectRejected("simulate " + write("good.yaml", good) + " --out " + out + " --set controller.kp0=-1",
                 "controller.kp0: -1 for arm_right_1_joint is negative, expected gains ≥ 0");
  EXPECT_FALSE(fs::exists(out + "/trace.csv"));
  // An output folder that cannot be made is refused before any work.
  const std::string file = write("not_a_folder", "x");
  expectRejected("simulate " + write("good.yaml", good) + " --out " + file + "/sub", "cannot create the folder");
}

TEST_F(BadInput, SimulateWritesBothOutputsForAGoodScenario) {  // the positive twin
  const std::string out = (dir_ / "good_out").string();
  const ProgramRun r = ecpd("simulate " + std::string(ECPD_SOURCE_DIR) + "/scenarios/sim-pd-15N.yaml --set duration=0.05 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/trace.csv"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  EXPECT_NE(slurp(out + "/trace.csv").find("t,q_arm_right_1_joint"), std::string::npos);
  EXPECT_EQ(slurp(out + "/budget.csv").rfind("t,dV_flow,dV_gain,dV_reference,damping,gravity_model,sampling,saturation,external,friction,stops,tau_cmd_arm_right_1_joint", 0), 0u);
}

TEST_F(BadInput, VerifyRefusesABadCampaignBeforeRunning) {
  const std::string out = (dir_ / "verify_out").string();
  expectRejected("verify " + write("c.yaml", "name: c\nscenarios: [missing.yaml]\n") + " --out " + out,
                 "missing.yaml: cannot open the scenario file");
  EXPECT_FALSE(fs::exists(out + "/verification.json"));
  expectRejected("verify " + (dir_ / "absent.yaml").string(), "absent.yaml: cannot open the campaign file");
}

TEST_F(BadInput, UnknownFlag) {
  const ProgramRun r = ecpd("model --frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ecpd
