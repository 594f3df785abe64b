// Triangle meshes: the one geometry representation the collision stage works on.
// Meshes come from files (io, assimp); primitives are tessellated here so that
// every query is a mesh–mesh query (FCL's BVH traversal with exact triangle
// distances, avoiding GJK on primitives, fcl#127/#275/#319).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cellplan/robot_model.h"

namespace cellplan {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
  /// Triangles the mesh loader dropped as repeats of another (same three vertices, either
  /// orientation); a mesh made mostly of them is refused (README, Resource limits).
  std::size_t duplicates_removed = 0;

  bool empty() const { return triangles.empty(); }
  /// Largest distance of a vertex from the frame origin.
  double radius() const;
};

/// The mesh of a geometry in its own frame G: a file mesh scaled, or a primitive
/// tessellated so that it contains the exact shape (boxes exactly; cylinders and
/// spheres circumscribed, so a clearance is never overstated by more than the
/// tessellation's sagitta: 0.9 % of the radius for the 24-gon, 1.6 % for the sphere).
TriangleMesh geometry_mesh(const Geometry& geometry);

/// True if p lies inside the closed mesh (ray parity; the mesh must be a closed
/// surface or a union of disjoint closed surfaces). Linear in the triangles.
bool point_inside(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// The same test in constant expected time: the triangles binned on a grid in the plane
/// normal to the fixed ray direction, so a query tests only the triangles whose
/// projection shares its cell. Built once per mesh, linear in its size.
struct RayParityIndex {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< the mesh's bounding box
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 1.0;
  int cols = 0, rows = 0;
  std::vector<int> begin;      ///< per cell: offset into triangles, size cols·rows + 1
  std::vector<int> triangles;  ///< triangle indices, cell by cell
};
RayParityIndex make_ray_parity_index(const TriangleMesh& mesh);
bool point_inside(const TriangleMesh& mesh, const RayParityIndex& index, const Eigen::Vector3d& p);

}  // namespace cellplan
