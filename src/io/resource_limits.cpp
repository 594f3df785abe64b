#include "cellplan/resource_limits.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cellplan/error.h"

namespace cellplan {

namespace fs = std::filesystem;

void check_input_file(const std::string& path, std::size_t cap, const std::string& what, const std::string& where,
                      int line, const std::string& field) {
  const std::string at = where.empty() ? path : where;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InputError(at, line, field, "cannot open " + what + " " + path + ": " + ec.message());
  }
  if (!fs::exists(st)) throw InputError(at, line, field, what + " not found: " + path);
  if (fs::is_directory(st)) throw InputError(at, line, field, what + " " + path + " is a folder, not a file");
  if (!fs::is_regular_file(st)) {
    throw InputError(at, line, field, what + " " + path + " is not a regular file (a device or pipe cannot be read)");
  }
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(at, line, field, "cannot open " + what + " " + path + ": " + ec.message());
  if (size > cap) {
    throw InputError(at, line, field, what + " " + path + " has " + std::to_string(size) + " bytes, more than the cap of " +
                                          std::to_string(cap));
  }
}

std::string read_input_file(const std::string& path, std::size_t cap, const std::string& what, const std::string& where,
                            int line, const std::string& field) {
  check_input_file(path, cap, what, where, line, field);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where.empty() ? path : where, line, field, "cannot open " + what + " " + path);
  // In chunks up to one byte past the cap (not a buffer of the cap's size: that zero-fills
  // 50 MiB for every URDF).
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= cap && in.read(chunk, sizeof chunk).gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > cap) {  // it grew since it was checked
    throw InputError(where.empty() ? path : where, line, field, what + " " + path + " is larger than the cap of " + std::to_string(cap) + " bytes");
  }
  return text;
}

}  // namespace cellplan
