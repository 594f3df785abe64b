#include "cellplan/fingerprint.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace cellplan {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

/// The file's bytes, or a marker when it cannot be read (then the fingerprint differs
/// from any fingerprint of the file's content).
std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "\1unreadable\1" + path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string cell_fingerprint(const Cell& cell) {
  // Sorted, each once: the same files give the same fingerprint in any order of loading.
  std::set<std::string> meshes;
  const auto add = [&](const Geometry& g) {
    if (g.shape == Geometry::Shape::kMesh && !g.mesh_path.empty()) meshes.insert(g.mesh_path);
  };
  for (const Link& l : cell.robot.links) {
    for (const Geometry& g : l.collision) add(g);
  }
  for (const WorldObject& o : cell.objects) add(o.geometry);
  for (const Geometry& g : cell.part_geometry) add(g);
  std::string all = contents(cell.file) + '\0' + contents(cell.urdf_path);
  // A xacro's includes and YAML files are the robot as much as the xacro itself (by
  // content, in the order read: the fingerprint does not depend on where the cell lies).
  for (std::size_t i = 1; i < cell.description_files.size(); ++i) all += '\0' + contents(cell.description_files[i]);
  for (const std::string& m : meshes) all += '\0' + m + '\0' + contents(m);
  return fnv1a_hex(all);
}

}  // namespace cellplan
