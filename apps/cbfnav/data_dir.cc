#include "data_dir.h"

#include <system_error>

namespace cbfnav::app {

std::filesystem::path DataDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "cbfnav";
    if (std::filesystem::exists(installed / "scripts", ec)) return installed;
  }
  return CBFNAV_SOURCE_DIR;
}

std::string ResolveConfig(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return path;
  const std::filesystem::path bundled = DataDir() / "configs" / path;
  return std::filesystem::exists(bundled, ec) ? bundled.string() : path;
}

}  // namespace cbfnav::app
