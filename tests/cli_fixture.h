#pragma once
// Runs the ecpd program on files a test writes into its own temporary folder, and checks the
// contract for bad input: exit 2, nothing on stdout, one line on stderr naming what is wrong.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace ecpd::testing {

namespace fs = std::filesystem;

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An entry of a campaign's `scenarios:` list (YAML, indented for it): a sampled adaptive run of
// the bundled arm with one 8 N push at the elbow from 0.1 s to 0.2 s, `duration` s long;
// `extra` (indented lines) is appended to it.
inline std::string shortPushEntry(const std::string& name, const std::string& duration,
                                  const std::string& extra = "") {
  return "  - name: " + name +
         "\n"
         "    controller: {type: adaptive, rate_hz: 1000}\n"
         "    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}\n"
         "    disturbances:\n"
         "      - {type: force, link: arm_right_4_link, direction: {tangent_of: "
         "arm_right_2_joint}, magnitude: 8, "
         "start: 0.1, end: 0.2}\n"
         "    duration: " +
         duration + "\n" + extra;
}

// A test's own temporary folder, `prefix` + the process id + the test's name, made empty before
// the test and removed after it; the ecpd program run on files written there.
class TestFolder : public ::testing::Test {
 protected:
  explicit TestFolder(std::string prefix = "ecpd_cli_") : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // `prefix` goes before the program (mpirun ...). `timeout`: a hang (a FIFO read, a run that
  // never ends) fails the test with exit 124 instead of stalling the suite.
  ProgramRun ecpd(const std::string& args, const std::string& prefix = "") const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = "timeout 600 " + prefix + std::string(ECPD_BINARY) + " " + args + " >" +
                            out.string() + " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    ProgramRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path dir_;

 private:
  std::string prefix_;
};

// The bad-input tests' fixture: the folder, and the bundled URDF to edit.
class CliFixture : public TestFolder {
 protected:
  void SetUp() override {
    TestFolder::SetUp();
    talos_ = slurp(std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf");
  }

  // The bundled URDF with one piece of text replaced (which must exist).
  std::string talosWith(const std::string& from, const std::string& to) {
    std::string text = talos_;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return write("edited.urdf", text);
  }

  // Exit 2, nothing on stdout, one line on stderr that starts "ecpd: " and says `expected`.
  void expectRejected(const std::string& args, const std::string& expected) {
    const ProgramRun r = ecpd(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
    EXPECT_EQ(r.err.rfind("ecpd: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected '" << expected << "' in:\n"
                                                       << r.err;
  }

  std::string talos_;
};

}  // namespace ecpd::testing
