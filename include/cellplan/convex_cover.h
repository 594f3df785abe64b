// A set of convex hulls that contains a triangle mesh: the geometry the search checks
// (node checks, lazy edges, proposals) instead of the vendor's mesh of thousands of
// triangles, so that a distance is a few GJK runs instead of a BVH traversal
// (docs/collision.md, "Two geometries").
//
// The guarantee the planner builds on: every point of the mesh's surface, and every
// point inside each closed shell of it, lies in one of the hulls. So a distance to the
// cover is never more than the distance to the mesh, and a motion free of the cover is
// free of the mesh (the verdict is still measured on the mesh).
//
// How: the mesh falls into its connected shells; each is a part. The part whose hull
// exceeds it most — excess = the largest distance from the centre of one of the hull's
// largest facets to the part (0 inside the solid), how far the hull bridges a hollow —
// is cut across one of its principal or frame axes through the median of its points,
// the axis whose cut leaves the smaller excess, until every excess is below `max_excess`
// or `max_hulls` parts exist. A part is the convex region R of its cuts with the
// surface inside it (triangles clipped to R); its hull is that of the clipped polygons
// and of R's corners inside the solid, which contains the solid's piece in R (an extreme
// point of that piece lies on the surface or at a corner of R).
// Hulls are computed by qhull (libqhull_r); their vertices are input points, unrounded.
#pragma once

#include <string>
#include <vector>

#include "cellplan/convex_distance.h"
#include "cellplan/disk_cache.h"  // default_cache_dir
#include "cellplan/triangle_mesh.h"

namespace cellplan {

struct ConvexCoverOptions {
  double max_excess = 0.005;  ///< m: stop cutting a part whose hull exceeds it by less
  int max_hulls = 32;         ///< parts per mesh at most
};

struct ConvexCover {
  std::vector<ConvexHull> hulls;
  std::vector<double> excess;  ///< m, per hull (see above)
  bool from_cache = false;     ///< read from the disk cache, not computed
};

/// The cover of `mesh` (in the mesh's frame). An empty mesh gives no hulls.
ConvexCover convex_cover(const TriangleMesh& mesh, const ConvexCoverOptions& options = {});

/// A facet of a hull: the mean of its vertices and its area.
struct HullFacet {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double area = 0.0;
};

/// The hull of a point set by qhull: its vertices (a subset of `points`, in lexicographic
/// order), and its volume, area and facets. Points in a plane or on a line (qhull cannot
/// build a 3-D hull) give all the distinct points back with volume 0 and no facets,
/// which GJK takes as their hull just as well.
ConvexHull qhull_hull(const std::vector<Eigen::Vector3d>& points, double* volume = nullptr, double* area = nullptr,
                      std::vector<HullFacet>* facets = nullptr);

/// Fills hull.neighbors from qhull's facets of its vertices (pairs of vertices sharing a
/// facet), for GJK's climbing support search; left empty for a flat or degenerate hull.
void add_adjacency(ConvexHull& hull);

/// The facet planes of a hull by qhull, (n, o) with unit outward n: n·x + o ≤ 0 inside.
/// Empty for a flat or degenerate hull.
std::vector<Eigen::Vector4d> hull_planes(const ConvexHull& hull);

/// The cover through a disk cache keyed by the mesh's content and the options
/// (`cache_dir`/hulls/<hash>.bin, written to a temporary file and renamed): a mesh
/// changed in any vertex gets a new key, so a stale cover is never read. An empty
/// `cache_dir`, a cache that cannot be written or a damaged file: computed anew.
ConvexCover cached_convex_cover(const TriangleMesh& mesh, const ConvexCoverOptions& options, const std::string& cache_dir);

}  // namespace cellplan
