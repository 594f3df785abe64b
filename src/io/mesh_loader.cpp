#include "cellplan/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <set>

#include "cellplan/error.h"
#include "cellplan/resource_limits.h"

namespace cellplan {

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const std::string& referenced_from, int line,
                                              const std::string& field) {
  // Errors are located where the mesh is referenced (cell or URDF) when known.
  const std::string where = referenced_from.empty() ? path : referenced_from;
  check_input_file(path, kMaxMeshBytes, "mesh file", referenced_from, line, field);
  // One importer per thread: building one registers every format's reader and every
  // post-processing step, which costs more than reading a small mesh. Its scene is freed
  // when this function returns, so nothing of one file survives into the next.
  thread_local Assimp::Importer importer;
  struct FreeScene {
    Assimp::Importer& i;
    ~FreeScene() { i.FreeScene(); }
  } free_scene{importer};
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Keep a COLLADA file's own axes (robot meshes are Z-up; assimp would turn them Y-up),
  // as ROS's mesh loaders do; its <unit> still applies.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType | aiProcess_FindDegenerates);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
    throw InputError(where, line, field, "cannot read mesh " + path + ": " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int base = static_cast<int>(mesh->vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh->vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                   base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (const Eigen::Vector3d& v : mesh->vertices) {
    if (!v.allFinite()) throw InputError(where, line, field, "mesh " + path + " has a non-finite vertex");
  }
  // Repeated triangles (assimp has joined identical vertices and dropped the zero-area
  // ones already) add nothing to the shape and cost every distance query: dropped, and a
  // mesh that is mostly repeats is not a body's surface.
  {
    std::set<std::array<int, 3>> seen;
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh->triangles.size());
    for (const Eigen::Vector3i& t : mesh->triangles) {
      std::array<int, 3> key{t[0], t[1], t[2]};
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) kept.push_back(t);
    }
    mesh->duplicates_removed = mesh->triangles.size() - kept.size();
    if (!kept.empty() && mesh->duplicates_removed > kept.size()) {
      throw InputError(where, line, field, "mesh " + path + " is degenerate: " + std::to_string(mesh->duplicates_removed) + " of its " +
                                               std::to_string(mesh->triangles.size()) + " triangles repeat another");
    }
    mesh->triangles.swap(kept);
  }
  if (mesh->empty()) throw InputError(where, line, field, "mesh " + path + " has no triangles");
  if (mesh->triangles.size() > kMaxMeshTriangles) {
    throw InputError(where, line, field, "mesh " + path + " has " + std::to_string(mesh->triangles.size()) +
                                             " triangles, more than the cap of " + std::to_string(kMaxMeshTriangles) +
                                             " (simplify it, e.g. with a decimation in MeshLab or Blender)");
  }
  return mesh;
}

std::shared_ptr<const TriangleMesh> MeshCache::get(const std::string& path, const std::string& referenced_from,
                                                   int line, const std::string& field) {
  auto it = meshes_.find(path);
  if (it != meshes_.end()) return it->second;
  return meshes_[path] = load_mesh(path, referenced_from, line, field);
}

}  // namespace cellplan
