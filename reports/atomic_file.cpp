#include "reports/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <stdio.h>  // renameat2
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "common/cleanup.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "ecpd/version.h"

namespace ecpd::reports {
namespace {

namespace fs = std::filesystem;

// The marker that says a folder is ecpd's to replace.
constexpr const char* kMarker = ".ecpd-output";

std::string shown(const std::string& path) { return printableForMessage(path); }

// The process's umask, read from /proc: calling umask() to read it would change it for every
// thread for a moment. New files get 0666 & ~umask, new folders 0777 & ~umask, as open() and
// mkdir() would give them (mkostemp and mkdtemp make them private).
mode_t processUmask() {
  static const mode_t mask = [] {
    mode_t m = 022;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Umask:", 0) == 0)
        m = static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
    return m;
  }();
  return mask;
}
mode_t fileMode() { return 0666 & ~processUmask(); }

void writeAll(int fd, const char* p, std::size_t left, const std::string& path) {
  while (left > 0) {
    const ssize_t wrote = ::write(fd, p, left);
    if (wrote < 0) {
      if (errno == EINTR) continue;
      throw InputError(fmt::format("{}: writing failed ({})", shown(path), std::strerror(errno)));
    }
    p += wrote;
    left -= static_cast<std::size_t>(wrote);
  }
}

// Is `dir` a folder ecpd may replace whole: empty, marked, or an output of an earlier ecpd
// (written before the marker existed)?
bool replaceable(const fs::path& dir, std::string& stranger) {
  static const char* known[] = {kMarker, "verification.json", "summary.json", "tuning.json",
                                "trace.csv"};
  bool any = false;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    any = true;
    for (const char* k : known)
      if (it->path().filename() == k) return true;
    if (stranger.empty()) stranger = it->path().filename().string();
  }
  return !any;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter file(path);
  file.write(content);
  file.commit();
}

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // mkostemp: a random name, created with O_EXCL (a planted file or link makes it fail, never
  // followed), in the target's own folder so that the rename stays within one file system.
  std::string name = (folder / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> buffer(name.begin(), name.end());
  buffer.push_back('\0');
  fd_ = ::mkostemp(buffer.data(), O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(fmt::format("{}: cannot write ({})", shown(path), std::strerror(errno)));
  temp_ = buffer.data();
  registerTemporary(temp_);
  if (::fchmod(fd_, fileMode()) != 0) {
    const int error = errno;  // the temporary file goes: the constructor does not complete
    ::close(fd_);
    ::unlink(temp_.c_str());
    unregisterTemporary(temp_);
    throw InputError(fmt::format("{}: cannot write ({})", shown(path), std::strerror(error)));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    unregisterTemporary(temp_);
    temp_.clear();
  }
}

void AtomicFileWriter::write(const char* data, std::size_t bytes) {
  writeAll(fd_, data, bytes, path_);
}

void AtomicFileWriter::commit() {
  int error = ::fsync(fd_) != 0 ? errno : 0;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error != 0)
    throw InputError(fmt::format("{}: writing failed ({})", shown(path_), std::strerror(error)));
  // rename() replaces a link at `path` itself, never the file it points to.
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw InputError(
        fmt::format("{}: cannot replace the file ({})", shown(path_), std::strerror(errno)));
  unregisterTemporary(temp_);
  temp_.clear();
}

OutputFolder::OutputFolder(const std::string& dir) {
  std::error_code ec;
  fs::path target(dir);
  if (dir.empty()) throw InputError("--out: empty, expected a folder");
  if (fs::is_symlink(fs::symlink_status(target, ec))) {  // replace what the link names
    target = fs::canonical(target, ec);
    if (ec)
      throw InputError(fmt::format("--out {}: a link to nowhere ({})", shown(dir), ec.message()));
  }
  target = target.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // a trailing slash
  const std::string base = target.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw InputError(fmt::format(
        "--out {}: expected a folder with a name of its own (ecpd replaces it whole)", shown(dir)));
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent, ec))
    throw InputError(fmt::format("--out {}: cannot create the folder {} ({})", shown(dir),
                                 shown(parent.string()),
                                 ec ? ec.message() : "a file is in the way"));
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec))
      throw InputError(fmt::format("--out {}: exists and is not a folder", shown(dir)));
    std::string stranger;
    if (!replaceable(target, stranger))
      throw InputError(fmt::format(
          "--out {}: the folder holds files that are not an ecpd output (e.g. '{}'); ecpd "
          "replaces its output folder whole, so give a new or an empty folder",
          shown(dir), shown(stranger)));
  }
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("--out {}: cannot write in {} ({})", shown(dir),
                                 shown(parent.string()), std::strerror(errno)));
  const std::string prefix = "." + base + ".ecpd-";
  removeStaleTemporaries(parent.string(), prefix);
  std::string pattern = (parent / (temporaryPrefix(prefix) + "XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!::mkdtemp(buffer.data()))
    throw InputError(fmt::format("--out {}: cannot create a folder beside it ({})", shown(dir),
                                 std::strerror(errno)));
  dir_ = target.string();
  staging_ = buffer.data();
  registerTemporary(staging_);
  ::chmod(staging_.c_str(), 0777 & ~processUmask());
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  unregisterTemporary(staging_);
}

void OutputFolder::commit() {
  writeFileAtomically(staging_ + "/" + kMarker,
                      fmt::format("ecpd {} ({}) output folder\n", kVersion, kGitRevision));
  std::error_code ec;
  if (!fs::exists(dir_, ec)) {
    if (std::rename(staging_.c_str(), dir_.c_str()) != 0)
      throw InputError(fmt::format("--out {}: cannot put the output in place ({})", shown(dir_),
                                   std::strerror(errno)));
  } else {
    // One atomic exchange: the staged folder takes dir's name and the old content the staging
    // name, which is then removed.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS)
        throw InputError(fmt::format("--out {}: cannot put the output in place ({})", shown(dir_),
                                     std::strerror(errno)));
      // A file system without the exchange: two renames, the old folder kept until the new is in.
      const std::string old = staging_ + ".old";
      if (std::rename(dir_.c_str(), old.c_str()) != 0 ||
          std::rename(staging_.c_str(), dir_.c_str()) != 0)
        throw InputError(fmt::format("--out {}: cannot put the output in place ({})", shown(dir_),
                                     std::strerror(errno)));
      fs::rename(old, staging_, ec);
    }
    fs::remove_all(staging_, ec);  // now the old content
  }
  committed_ = true;
  unregisterTemporary(staging_);
}

void prepareOutputDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("{}: cannot create the folder ({})", shown(dir), ec.message()));
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: exists and is not a folder", shown(dir)));
}

void requireWritableDirectory(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(
        fmt::format("{}: no such folder (expected the output folder of ecpd verify)", shown(dir)));
  if (!fs::is_directory(dir, ec))
    throw InputError(
        fmt::format("{}: is not a folder (expected the output folder of ecpd verify)", shown(dir)));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(
        fmt::format("{}: the folder is not writable ({})", shown(dir), std::strerror(errno)));
}

}  // namespace ecpd::reports
