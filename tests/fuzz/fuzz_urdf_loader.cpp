// libFuzzer harness: a URDF (parsed from memory). Bad input must end as InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cellplan/error.h"
#include "cellplan/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    (void)cellplan::parse_urdf(xml, std::string(CELLPLAN_SOURCE_DIR) + "/cells/robots/fuzz.urdf");
  } catch (const cellplan::InputError&) {
  }
  return 0;
}
