// libFuzzer harness: a mesh file in one of the formats cells use (the first byte picks
// STL, OBJ, PLY or COLLADA). Bad input must end as InputError.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "cellplan/error.h"
#include "cellplan/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".stl", ".obj", ".ply", ".dae"};
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("cellplan-fuzz-mesh-" + std::to_string(::getpid()) + kExtensions[data[0] % 4]))
                               .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    (void)cellplan::load_mesh(path);
  } catch (const cellplan::InputError&) {
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
