// Meshes from files (assimp): STL, OBJ, PLY, COLLADA and the other formats assimp
// reads. Node transforms and COLLADA's <unit> are applied, its <up_axis> is not (the
// file's own axes are kept, as ROS tools do); points and lines are dropped; polygons
// are triangulated.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "cellplan/triangle_mesh.h"

namespace cellplan {

/// Loads a mesh file in metres (before any scale the cell or URDF applies).
/// Throws InputError naming the file: unreadable, unsupported format, or no
/// triangles. `field`/`line` locate the reference in the cell or URDF for messages.
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const std::string& referenced_from = "",
                                              int line = 0, const std::string& field = "");

/// Loads each path once.
class MeshCache {
 public:
  std::shared_ptr<const TriangleMesh> get(const std::string& path, const std::string& referenced_from, int line,
                                          const std::string& field);

 private:
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes_;
};

}  // namespace cellplan
