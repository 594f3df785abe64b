// FCL's own BVH of a cellplan mesh, for tests that compare against FCL directly.
#pragma once

#include <memory>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include "cellplan/triangle_mesh.h"

namespace cellplan::testing {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

inline std::shared_ptr<Bvh> bvh_of(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> pts(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> tris;
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(pts.size()));
  bvh->addSubModel(pts, tris);
  bvh->endModel();
  return bvh;
}

}  // namespace cellplan::testing
