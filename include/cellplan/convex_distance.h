// Distance between convex polytopes by GJK (Gilbert, Johnson, Keerthi 1988), with a
// certified lower bound: what the collision checks need where a link or an object is
// convex, in place of the mesh–mesh BVH distance (tens of triangle pairs per query).
//
// GJK walks the Minkowski difference D = A − B towards the origin. Its current point v
// lies in D, so |v| bounds the distance from above; the support point w of D in the
// direction −v gives the plane v·x ≥ v·w that holds for all of D, so v·w / |v| bounds
// it from below. The answer is that lower bound, never more than the true distance
// (up to rounding), whatever the iteration count: conservative advancement and the
// contact test may take it as it is.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cellplan/triangle_mesh.h"

namespace cellplan {

/// A convex polytope as the convex hull of its vertices, in its own frame.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  /// Per vertex, the vertices it shares an edge (or a facet) with; when given, the
  /// support point is found by climbing along them instead of scanning every vertex (on a
  /// convex polytope a vertex no neighbour beats is a maximum). Empty: scanned.
  std::vector<std::vector<int>> neighbors;
};

/// Meshes with more vertices (as stored: an STL repeats them per facet) are not tested.
constexpr std::size_t kMaxConvexMeshVertices = 4096;

/// The mesh as a convex polytope, when it is one (and not larger than the cap above): every vertex on the inner side of
/// (or on) every triangle's plane, within `tolerance` of the mesh's size. Duplicated
/// vertices are merged. Empty when the mesh is not convex (then its triangles are
/// what counts). An open mesh whose vertices are in convex position counts as its hull:
/// the hull holds the surface, so distances to it never exceed those to the surface.
ConvexHull convex_hull_of(const TriangleMesh& mesh, double tolerance = 1e-9);

/// A concave mesh as the convex solids it was made of, when it is a sequence of closed
/// convex shells (a fixture or tray built from boxes, a CAD assembly exported as one
/// file): the triangles, in the file's order, fall into runs that each close up (every
/// edge, matched by vertex position, used once in each direction) and are convex
/// (convex_hull_of). The solid is then the union of the parts, so the distance to it is
/// the least over the parts, and 0 inside one. Empty when the mesh is not such a
/// sequence (a run does not close, or closes concave), or is a single part.
std::vector<ConvexHull> convex_parts_of(const TriangleMesh& mesh, double tolerance = 1e-9);

struct ConvexDistance {
  double lower = 0.0;  ///< certified: ≤ the distance between the hulls (0 when they meet)
  double upper = 0.0;  ///< ≥ the distance (|v|)
  int iterations = 0;
};

/// Distance between the hulls of `a` posed at X_Wa and `b` posed at X_Wb. Stops when the
/// bounds are within `abs_tol` (m) or `rel_tol` of each other, or after `max_iterations`
/// (the lower bound still holds then, only looser).
ConvexDistance convex_distance(const ConvexHull& a, const Eigen::Isometry3d& X_Wa, const ConvexHull& b,
                               const Eigen::Isometry3d& X_Wb, double abs_tol = 1e-9, double rel_tol = 1e-9,
                               int max_iterations = 64);

}  // namespace cellplan
