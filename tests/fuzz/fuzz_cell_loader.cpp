// libFuzzer harness: a cell file. The input is written as cell.yaml into a folder whose
// robots/ and ../meshes/ point at the repository's, so the seed cells load as they are.
// Bad input must end as InputError; anything else (a crash, another exception, a hang,
// a leak) is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"

namespace fs = std::filesystem;

namespace {

std::string cell_dir() {
  static const std::string dir = [] {
    const fs::path root = fs::temp_directory_path() / ("cellplan-fuzz-cell-" + std::to_string(::getpid()));
    fs::create_directories(root / "cells");
    const fs::path src = CELLPLAN_SOURCE_DIR;
    std::error_code ec;
    fs::create_directory_symlink(src / "cells" / "robots", root / "cells" / "robots", ec);
    fs::create_directory_symlink(src / "meshes", root / "meshes", ec);
    return (root / "cells").string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cell_dir() + "/cell.yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)cellplan::load_cell(path);
  } catch (const cellplan::InputError&) {
    // bad input, said so: fine
  }
  return 0;
}
