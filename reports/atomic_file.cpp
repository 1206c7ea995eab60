#include "reports/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/errors.h"

namespace ecpd::reports {

void writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string temp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("{}: cannot write ({})", path, std::strerror(errno)));
    out << content;
    out.flush();
    if (!out) {
      std::remove(temp.c_str());
      throw InputError(fmt::format("{}: writing failed ({})", path, std::strerror(errno)));
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    throw InputError(fmt::format("{}: cannot replace the file ({})", path, why));
  }
}

void prepareOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create the folder ({})", dir, ec.message()));
  if (!std::filesystem::is_directory(dir))
    throw InputError(fmt::format("--out {}: exists and is not a folder", dir));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("--out {}: the folder is not writable ({})", dir, std::strerror(errno)));
}

void requireWritableDirectory(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec))
    throw InputError(fmt::format("{}: no such folder (expected the output folder of ecpd verify)", dir));
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(fmt::format("{}: is not a folder (expected the output folder of ecpd verify)", dir));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("{}: the folder is not writable ({})", dir, std::strerror(errno)));
}

}  // namespace ecpd::reports
