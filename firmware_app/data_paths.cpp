#include "data_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace talkface::app {

std::string data_dir(const std::string& override_dir) {
  if (!override_dir.empty()) return override_dir;
  if (const char* env = std::getenv("TALKFACE_DATA_DIR"); env != nullptr && *env != '\0')
    return env;
  // Running from a build tree: <build>/firmware_app/talkface next to <build>/assets.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto build_assets = exe.parent_path().parent_path() / "assets";
    if (std::filesystem::exists(build_assets / "lexicon.bin", ec)) return build_assets.string();
  }
  return TALKFACE_INSTALL_DATADIR;
}

}  // namespace talkface::app
