// The trace store (simulation/trace.h): rows in an unnamed temporary file, read back exactly,
// at a memory cost that does not grow with the trace, and a full disk as one clean error.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/errors.h"
#include "simulation/closed_loop.h"
#include "tests/cli_fixture.h"

namespace ecpd::simulation {
namespace {

namespace fs = std::filesystem;

// A row of n joints whose every field holds a different value, with -0, a NaN, a subnormal
// and an infinity among them (a store that converts doubles would change those).
TraceRow randomRow(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  auto vec = [&] {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
  };
  TraceRow r;
  r.t = u(rng);
  r.q = vec(), r.qd = vec(), r.q_ref = vec(), r.tau = vec(), r.kp = vec(), r.kd = vec(),
  r.tau_cmd = vec();
  double* scalars[] = {&r.T,
                       &r.U,
                       &r.L,
                       &r.L_ctrl,
                       &r.r,
                       &r.r_T,
                       &r.a,
                       &r.b,
                       &r.s,
                       &r.V,
                       &r.Vdot_formula,
                       &r.Vdot_measured,
                       &r.P_ext,
                       &r.stop_energy,
                       &r.dV_flow,
                       &r.dV_gain,
                       &r.dV_reference};
  for (double* x : scalars) *x = u(rng);
  for (double& x : r.budget) x = u(rng);
  r.s = std::nan("");
  r.a = -0.0;
  r.b = 4.9e-324;
  r.P_ext = INFINITY;
  return r;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field of the view holds the row's bits; names the first that does not.
template <class View>
std::string difference(const View& v, const TraceRow& r) {
  // A field: its name, written once, with its value in the view and in the row.
#define ECPD_FIELD(name) std::make_pair(#name, std::make_pair(v.name, r.name))
  const std::pair<const char*, std::pair<Eigen::VectorXd, Eigen::VectorXd>> vectors[] = {
      ECPD_FIELD(q),  ECPD_FIELD(qd), ECPD_FIELD(q_ref),  ECPD_FIELD(tau),
      ECPD_FIELD(kp), ECPD_FIELD(kd), ECPD_FIELD(tau_cmd)};
  for (const auto& [name, pair] : vectors) {
    if (pair.first.size() != pair.second.size()) return name;
    for (Eigen::Index i = 0; i < pair.first.size(); ++i)
      if (!same(pair.first[i], pair.second[i])) return name;
  }
  const std::pair<const char*, std::pair<double, double>> scalars[] = {
      ECPD_FIELD(t),
      ECPD_FIELD(T),
      ECPD_FIELD(U),
      ECPD_FIELD(L),
      ECPD_FIELD(L_ctrl),
      ECPD_FIELD(r),
      ECPD_FIELD(r_T),
      ECPD_FIELD(a),
      ECPD_FIELD(b),
      ECPD_FIELD(s),
      ECPD_FIELD(V),
      ECPD_FIELD(Vdot_formula),
      ECPD_FIELD(Vdot_measured),
      ECPD_FIELD(P_ext),
      ECPD_FIELD(stop_energy),
      ECPD_FIELD(dV_flow),
      ECPD_FIELD(dV_gain),
      ECPD_FIELD(dV_reference),
  };
#undef ECPD_FIELD
  for (const auto& [name, pair] : scalars)
    if (!same(pair.first, pair.second)) return name;
  for (int b = 0; b < kBudgetTerms; ++b)
    if (!same(v.budget[b], r.budget[b])) return "budget";
  return "";
}

TEST(Trace, GivesBackEveryFieldBitForBitAndSeesAChangedBit) {
  std::mt19937_64 rng(9);
  std::vector<TraceRow> rows;
  Trace trace;
  for (int k = 0; k < 3000; ++k) rows.push_back(randomRow(7, rng)), trace.push_back(rows.back());
  ASSERT_EQ(trace.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    ASSERT_EQ(difference(trace[k], rows[k]), "") << "row " << k;
  std::size_t k = 0;
  for (const auto& row : trace) ASSERT_EQ(difference(row, rows[k++]), "");
  EXPECT_EQ(k, rows.size());
  EXPECT_EQ(difference(trace.back(), rows.back()), "");
  EXPECT_EQ(difference(trace[17].copy(), rows[17]), "");
  // The twin: one bit of one field changed through a mutable view is seen, and only there.
  trace[1234].kd[6] = std::nextafter(rows[1234].kd[6], INFINITY);
  trace[2000].budget[kStops] = -rows[2000].budget[kStops];
  EXPECT_EQ(difference(trace[1234], rows[1234]), "kd");
  EXPECT_EQ(difference(trace[2000], rows[2000]), "budget");
  EXPECT_EQ(difference(trace[1233], rows[1233]), "");
}

// Eigen reduces a vector in an order that depends on where its data starts: on a 64-byte
// boundary, as Eigen's own VectorXd, a mapped row gives the same sums and products.
TEST(Trace, VectorsStartWhereEigensOwnDoSoReductionsAgreeBitForBit) {
  std::mt19937_64 rng(10);
  Trace trace;
  std::vector<TraceRow> rows;
  for (int k = 0; k < 50; ++k) rows.push_back(randomRow(7, rng)), trace.push_back(rows.back());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const TraceView v = trace[k];
    for (const double* p :
         {v.q.data(), v.qd.data(), v.q_ref.data(), v.tau.data(), v.kp.data(), v.kd.data()})
      ASSERT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u);
    EXPECT_TRUE(same(v.qd.dot(v.kd.cwiseProduct(v.qd)),
                     rows[k].qd.dot(rows[k].kd.cwiseProduct(rows[k].qd))));
    EXPECT_TRUE(same((v.q - v.q_ref).squaredNorm(), (rows[k].q - rows[k].q_ref).squaredNorm()));
  }
  EXPECT_EQ(trace.rowBytes() % 64, 0u);
}

TEST(Trace, ACopyIsItsOwnAndAMoveLeavesNothingBehind) {
  std::mt19937_64 rng(11);
  Trace trace;
  std::vector<TraceRow> rows;
  for (int k = 0; k < 5000; ++k) rows.push_back(randomRow(3, rng)), trace.push_back(rows.back());
  Trace copy = trace;
  ASSERT_EQ(copy.size(), trace.size());
  for (std::size_t k = 0; k < rows.size(); k += 97) EXPECT_EQ(difference(copy[k], rows[k]), "");
  copy[10].L = 1e9;
  EXPECT_EQ(difference(trace[10], rows[10]), "");  // the original is untouched
  EXPECT_EQ(difference(copy[10], rows[10]), "L");
  copy.push_back(rows[0]);
  EXPECT_EQ(copy.size(), trace.size() + 1);
  Trace moved = std::move(trace);
  EXPECT_EQ(moved.size(), rows.size());
  EXPECT_EQ(difference(moved[4999], rows[4999]), "");
  EXPECT_TRUE(trace.empty());  // NOLINT(bugprone-use-after-move): the moved-from trace is empty
}

std::size_t openFiles() {
  std::size_t n = 0;
  for (auto it = fs::directory_iterator("/proc/self/fd"); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

// The last rows wait in a buffer until it fills or the trace is sealed: they read back the
// same before and after, and a change made through a view while they wait goes to the file.
TEST(Trace, RowsStillInTheBufferReadBackAndReachTheFileWhenSealed) {
  std::mt19937_64 rng(19);
  Trace trace;
  std::vector<TraceRow> rows;
  for (int k = 0; k < 1000; ++k) rows.push_back(randomRow(7, rng)), trace.push_back(rows.back());
  for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(difference(trace[k], rows[k]), "");
  trace.back().L = -rows.back().L;  // a buffered row
  trace.seal();
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) ASSERT_EQ(difference(trace[k], rows[k]), "");
  EXPECT_EQ(difference(trace.back(), rows.back()), "L");  // the twin: the change stayed
  EXPECT_EQ(trace.back().L, -rows.back().L);
}

TEST(Trace, ASealedTraceHoldsNoFileAndStaysReadableAndExtensible) {
  std::mt19937_64 rng(18);
  const std::size_t before = openFiles();
  Trace trace;
  std::vector<TraceRow> rows;
  for (int k = 0; k < 200; ++k) rows.push_back(randomRow(7, rng)), trace.push_back(rows.back());
  EXPECT_EQ(openFiles(), before + 1);  // the twin: an open trace holds its file
  trace.seal();
  EXPECT_EQ(openFiles(), before);
  for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(difference(trace[k], rows[k]), "");
  rows.push_back(randomRow(7, rng));
  trace.push_back(rows.back());
  ASSERT_EQ(trace.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(difference(trace[k], rows[k]), "");
}

TEST(Trace, RefusesARowOfAnotherShape) {
  std::mt19937_64 rng(12);
  Trace trace;
  trace.push_back(randomRow(7, rng));
  EXPECT_THROW(trace.push_back(randomRow(6, rng)), std::logic_error);
  TraceRow no_tau_cmd = randomRow(7, rng);
  no_tau_cmd.tau_cmd.resize(0);
  EXPECT_THROW(trace.push_back(no_tau_cmd), std::logic_error);
  EXPECT_EQ(trace.size(), 1u);
  // A trace whose first row has an empty vector keeps it empty.
  Trace partial;
  partial.push_back(no_tau_cmd);
  EXPECT_EQ(partial[0].tau_cmd.size(), 0);
  EXPECT_EQ(difference(partial[0], no_tau_cmd), "");
}

// $TMPDIR for the duration of a test.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const fs::path& dir) : dir_(dir) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old, had_ = true;
    ::setenv("TMPDIR", dir.c_str(), 1);
  }
  ~TemporaryFolder() {
    if (had_)
      ::setenv("TMPDIR", old_.c_str(), 1);
    else
      ::unsetenv("TMPDIR");
  }

 private:
  fs::path dir_;
  std::string old_;
  bool had_ = false;
};

fs::path freshFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Trace, TheFileHasNoNameInTheTemporaryFolder) {
  const fs::path dir = freshFolder("ecpd_trace_names");
  {
    TemporaryFolder tmp(dir);
    std::mt19937_64 rng(13);
    Trace trace;
    for (int k = 0; k < 100; ++k) trace.push_back(randomRow(7, rng));
    EXPECT_TRUE(fs::is_empty(dir));
    // The twin: the check sees a file that does have a name there.
    std::ofstream(dir / "named") << "x";
    EXPECT_FALSE(fs::is_empty(dir));
  }
  fs::remove_all(dir);
}

TEST(Trace, AFolderItCannotWriteInIsAResourceErrorNamingIt) {
  const fs::path missing =
      fs::temp_directory_path() / ("ecpd_trace_missing_" + std::to_string(::getpid()));
  TemporaryFolder tmp(missing);
  std::mt19937_64 rng(14);
  Trace trace;
  try {
    trace.push_back(randomRow(7, rng));
    FAIL() << "no error";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("set TMPDIR to a folder"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(trace.empty());
}

// A full disk, as a file-size limit (RLIMIT_FSIZE; SIGXFSZ ignored, so that write() fails with
// EFBIG instead): a ResourceError after the rows that fit, which stay readable.
TEST(Trace, AFullDiskIsAResourceErrorAndTheRowsWrittenStay) {
  std::mt19937_64 rng(15);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1u << 20;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  Trace trace;
  std::vector<TraceRow> rows;
  bool failed = false;
  std::string message;
  try {
    for (int k = 0; k < 100000; ++k)
      rows.push_back(randomRow(7, rng)), trace.push_back(rows.back());
  } catch (const ResourceError& e) {
    failed = true;
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  ASSERT_TRUE(failed);
  EXPECT_NE(message.find("writing failed after"), std::string::npos) << message;
  EXPECT_LT(trace.size() * trace.rowBytes(), std::size_t{1} << 20);
  EXPECT_GT(trace.size(), 1000u);
  for (std::size_t k = 0; k < trace.size(); k += 101) EXPECT_EQ(difference(trace[k], rows[k]), "");
  // The twin: without the limit the same rows go in.
  Trace unlimited;
  for (const auto& r : rows) unlimited.push_back(r);
  EXPECT_EQ(unlimited.size(), rows.size());
}

// The reservation of a run's rows (runScenario reserves ticks + 1) claims the space at once:
// more than the disk can hold fails at the first row, not at the end of the run.
TEST(Trace, AReservationTheDiskCannotHoldFailsAtTheFirstRow) {
  std::mt19937_64 rng(16);
  Trace huge;
  huge.reserve(std::size_t{1} << 50);  // 2^50 rows of 704 B: far beyond any disk
  EXPECT_THROW(huge.push_back(randomRow(7, rng)), ResourceError);
  Trace fits;
  fits.reserve(1000);
  fits.push_back(randomRow(7, rng));
  EXPECT_EQ(fits.size(), 1u);
}

long rssFileKiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("RssFile:", 0) == 0) return std::stol(line.substr(8));
  return -1;
}

// A pass over 30 MB of rows maps about 3 MiB of them at a time into the process (the rest
// stays in the page cache, the kernel's to reclaim).
TEST(Trace, APassOverALongTraceKeepsAFewMiBMapped) {
  std::mt19937_64 rng(17);
  Trace trace;
  const TraceRow row = randomRow(7, rng);
  for (int k = 0; k < 45000; ++k) trace.push_back(row);
  ASSERT_GT(trace.size() * trace.rowBytes(), 30u << 20);
  const long before = rssFileKiB();
  ASSERT_GE(before, 0);
  double sum = 0.0;
  for (const auto& r : trace) sum += r.q.sum() + r.T;
  for (std::size_t k = trace.size(); k-- > 0;) sum += trace[k].kd[3];  // and backwards
  EXPECT_TRUE(std::isfinite(sum));
  const long grew = rssFileKiB() - before;
  EXPECT_LT(grew, 6 * 1024) << "KiB";
  // The twin: the same measure sees a file of that size mapped and read whole.
  const fs::path file = freshFolder("ecpd_trace_rss") / "whole";
  const std::size_t bytes = trace.size() * trace.rowBytes();
  fs::resize_file((std::ofstream(file), file), bytes);
  const int fd = ::open(file.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  const auto* p =
      static_cast<const volatile char*>(::mmap(nullptr, bytes, PROT_READ, MAP_SHARED, fd, 0));
  ASSERT_NE(p, MAP_FAILED);
  const long before_whole = rssFileKiB();
  for (std::size_t at = 0; at < bytes; at += 4096) (void)p[at];
  EXPECT_GT(rssFileKiB() - before_whole, 24 * 1024) << "KiB";
  ::munmap(const_cast<char*>(p), bytes);
  ::close(fd);
  fs::remove_all(file.parent_path());
}

// The command line: a full disk during a run is one line and exit 3, and leaves neither the
// output folder nor a temporary file behind; the same run without the limit succeeds.
class TraceCli : public ecpd::testing::CliFixture {
 protected:
  ecpd::testing::ProgramRun simulate(const fs::path& out, const fs::path& tmp, long fsize_limit) {
    const std::string scenario = std::string(ECPD_SOURCE_DIR) + "/scenarios/sim-adaptive-30N.yaml";
    return run({"simulate", scenario, "--set", "duration=0.4", "--set", "controller.rate_hz=10000",
                "--out", out.string()},
               tmp, fsize_limit);
  }
  ecpd::testing::ProgramRun run(const std::vector<std::string>& args, const fs::path& tmp,
                                long fsize_limit) {
    const fs::path so = dir_ / "stdout", se = dir_ / "stderr";
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (fsize_limit > 0) {
        rlimit l{static_cast<rlim_t>(fsize_limit), static_cast<rlim_t>(fsize_limit)};
        ::setrlimit(RLIMIT_FSIZE, &l);
        std::signal(SIGXFSZ, SIG_IGN);
      }
      ::setenv("TMPDIR", tmp.c_str(), 1);
      if (!std::freopen(so.c_str(), "w", stdout) || !std::freopen(se.c_str(), "w", stderr))
        ::_exit(126);
      std::vector<char*> argv{const_cast<char*>(ECPD_BINARY)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(ECPD_BINARY, argv.data());
      ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ecpd::testing::ProgramRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = ecpd::testing::slurp(so);
    r.err = ecpd::testing::slurp(se);
    return r;
  }
};

TEST_F(TraceCli, AFullDiskDuringARunIsOneLineAndExit3WithNothingLeftBehind) {
  const fs::path tmp = dir_ / "tmp", out = dir_ / "out";
  fs::create_directories(tmp);
  // 4001 rows of 704 bytes: 2.8 MB of trace against a 1 MiB limit on any one file.
  const auto r = simulate(out, tmp, 1 << 20);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ecpd: the trace's temporary file in " + tmp.string(), 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(tmp));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".out.ecpd-"), std::string::npos) << e.path();
  // The twin: without the limit the run completes, its trace of 4001 rows in out/.
  const auto ok = simulate(out, tmp, 0);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const std::string csv = ecpd::testing::slurp(out / "trace.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4002);
  EXPECT_TRUE(fs::is_empty(tmp));
}

// Falsification and tuning stop at a full disk (each run would fail alike) rather than record
// every run as failed: one line, exit 3. The twin is the simulate test above, where the same
// folder works.
TEST_F(TraceCli, FalsifyAndTuneStopAtTheFirstRunThatCannotWriteItsTrace) {
  const fs::path missing = dir_ / "no-such-folder";
  const std::string src = ECPD_SOURCE_DIR;
  const auto falsify = run({"falsify", src + "/scenarios/falsify-thesis.yaml", "--runs", "2",
                            "--threads", "1", "--quiet", "--out", (dir_ / "falsify").string()},
                           missing, 0);
  const auto tune = run(
      {"tune", src + "/scenarios/tune-thesis.yaml", "--quiet", "--out", (dir_ / "tune").string()},
      missing, 0);
  for (const auto* r : {&falsify, &tune}) {
    EXPECT_EQ(r->exit_code, 3) << r->err;
    EXPECT_EQ(std::count(r->err.begin(), r->err.end(), '\n'), 1) << r->err;
    EXPECT_EQ(
        r->err.rfind(
            "ecpd: the trace's temporary file in " + missing.string() + ": cannot create it", 0),
        0u)
        << r->err;
  }
}

}  // namespace
}  // namespace ecpd::simulation
