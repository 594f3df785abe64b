// libFuzzer harness: a sweep file. The input is written as cells/sweeps/sweep.yaml beside
// links to the repository's cells, robots and meshes, so the seed sweeps load as they
// are; a sweep that loads has its first variants made into cells and loaded (paths
// resolved, numbers changed, YAML emitted and read back). Bad input must end as
// InputError; anything else (a crash, another exception, a hang, a leak) is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/sweep.h"

namespace fs = std::filesystem;

namespace {

std::string sweep_dir() {
  static const std::string dir = [] {
    const fs::path root = fs::temp_directory_path() / ("cellplan-fuzz-sweep-" + std::to_string(::getpid()));
    fs::create_directories(root / "cells" / "sweeps");
    const fs::path src = CELLPLAN_SOURCE_DIR;
    std::error_code ec;
    fs::create_directory_symlink(src / "cells" / "robots", root / "cells" / "robots", ec);
    fs::create_directory_symlink(src / "meshes", root / "meshes", ec);
    for (const auto& e : fs::directory_iterator(src / "cells")) {
      if (e.path().extension() == ".yaml") fs::create_symlink(e.path(), root / "cells" / e.path().filename(), ec);
    }
    return (root / "cells" / "sweeps").string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = sweep_dir() + "/sweep.yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const cellplan::SweepSpec spec = cellplan::load_sweep(path);
    if (cellplan::variant_count(spec) > 256) return 0;  // the variants of huge sweeps are the same code
    const auto variants = cellplan::sweep_variants(spec);
    for (std::size_t v = 0; v < variants.size() && v < 3; ++v) {
      try {
        (void)cellplan::load_cell_text(spec.cell_file, cellplan::variant_cell_text(spec, variants[v]));
      } catch (const cellplan::InputError&) {
        // a variant the cell refuses: a row with its reason in a sweep
      }
    }
  } catch (const cellplan::InputError&) {
    // bad input, said so: fine
  }
  return 0;
}
