#include "cellplan/disk_cache.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace cellplan {

std::string default_cache_dir() {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  const std::string own = env("CELLPLAN_CACHE_DIR");
  if (own == "off") return "";
  if (!own.empty()) return own;
  if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty()) return xdg + "/cellplan";
  if (const std::string home = env("HOME"); !home.empty()) return home + "/.cache/cellplan";
  return "";
}

bool make_folders(const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  return std::filesystem::is_directory(folder, ec);
}

}  // namespace cellplan
