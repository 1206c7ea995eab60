#include "common/paths.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "ecpd/version.h"

namespace ecpd {

std::string bundledFile(const std::string& relative) {
  namespace fs = std::filesystem;
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("ECPD_DATA_DIR"); env && *env) roots.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    roots.push_back(exe.parent_path().parent_path());
    roots.push_back(exe.parent_path());
  }
  roots.emplace_back(kSourceDir);
  for (const auto& root : roots)
    if (fs::exists(root / relative, ec)) return (root / relative).string();
  return (roots.back() / relative).string();
}

}  // namespace ecpd
