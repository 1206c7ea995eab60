#include "reports/browser.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/errors.h"
#include "reports/atomic_file.h"

namespace ecpd::reports {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A temporary folder, removed with everything in it when the object goes.
struct TempDir {
  fs::path path;
  TempDir() {
    char pattern[] = "/tmp/ecpd_chromium_XXXXXX";
    if (!::mkdtemp(pattern)) throw InputError("cannot make a temporary folder for chromium");
    path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::string chromiumExecutable() {
  if (const char* env = std::getenv("ECPD_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
  return "";
}

std::string fileUrl(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string url = "file://";
  for (unsigned char c : fs::absolute(path).lexically_normal().string()) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
        c == '_' || c == '.' || c == '~' || c == '/')
      url += static_cast<char>(c);
    else
      url += {'%', hex[c >> 4], hex[c & 15]};
  }
  return url;
}

BrowserRun runChromium(const std::vector<std::string>& args, double timeout_s,
                       const std::string& purpose) {
  const std::string exe = chromiumExecutable();
  if (exe.empty())
    throw InputError(
        fmt::format("{}: needs headless Chromium, and there is no chromium on PATH (Debian package "
                    "chromium; scripts/install-deps.sh installs it)",
                    purpose));
  TempDir tmp;
  std::vector<std::string> argv{exe,
                                "--headless",
                                "--disable-gpu",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--disable-extensions",
                                "--disable-default-apps",
                                "--no-first-run",
                                "--no-default-browser-check",
                                "--mute-audio",
                                "--user-data-dir=" + (tmp.path / "profile").string()};
  if (::geteuid() == 0) argv.push_back("--no-sandbox");
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const fs::path out = tmp.path / "stdout", err = tmp.path / "stderr";

  BrowserRun run;
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError(fmt::format("{}: cannot start chromium (fork failed)", purpose));
  if (pid == 0) {
    ::setpgid(0, 0);  // its own process group: the time limit ends it and every child it started
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(127);
    ::dup2(in_fd, 0), ::dup2(out_fd, 1), ::dup2(err_fd, 2);
    ::execv(exe.c_str(), cargv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from here, whichever runs first
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) {
      status = -1;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      run.timed_out = true;
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(-pid, SIGKILL);  // helpers it left behind, if any (the group is ours alone)
  run.exit_code = !run.timed_out && status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

void printToPdf(const std::string& html_path, const std::string& pdf_path, double timeout_s) {
  TempDir tmp;
  const fs::path pdf = tmp.path / "report.pdf";
  const BrowserRun run =
      runChromium({"--no-pdf-header-footer", "--run-all-compositor-stages-before-draw",
                   "--print-to-pdf=" + pdf.string(), fileUrl(html_path)},
                  timeout_s, pdf_path);
  std::error_code ec;
  if (run.timed_out)
    throw InputError(fmt::format("{}: chromium did not finish printing {} within {:g} s", pdf_path,
                                 html_path, timeout_s));
  if (run.exit_code != 0 || !fs::is_regular_file(pdf, ec) || fs::file_size(pdf, ec) == 0) {
    std::string last = run.err;
    while (!last.empty() && (last.back() == '\n' || last.back() == '\r')) last.pop_back();
    if (const auto nl = last.rfind('\n'); nl != std::string::npos) last = last.substr(nl + 1);
    throw InputError(fmt::format("{}: chromium could not print {} (exit {}{})", pdf_path, html_path,
                                 run.exit_code, last.empty() ? "" : ": " + last));
  }
  writeFileAtomically(pdf_path, slurp(pdf));
}

}  // namespace ecpd::reports
