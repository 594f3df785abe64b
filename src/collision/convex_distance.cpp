#include "cellplan/convex_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include <Eigen/LU>

namespace cellplan {

ConvexHull convex_hull_of(const TriangleMesh& mesh, double tolerance) {
  ConvexHull hull;
  // The test is quadratic in the vertices: a large mesh stays with FCL's BVH, whose
  // queries grow only logarithmically with it.
  if (mesh.vertices.empty() || mesh.triangles.empty() || mesh.vertices.size() > kMaxConvexMeshVertices) return hull;
  const double scale = std::max(mesh.radius(), 1e-9);
  const double tol = tolerance * scale;
  // Merge duplicates (an STL repeats every vertex per facet).
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const bool seen = std::any_of(hull.vertices.begin(), hull.vertices.end(),
                                  [&](const Eigen::Vector3d& u) { return (u - v).cwiseAbs().maxCoeff() <= tol; });
    if (!seen) hull.vertices.push_back(v);
  }
  // Every triangle's plane must have all vertices on one side (either orientation).
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    const double len = n.norm();
    if (len <= tol * scale) continue;  // a sliver: its plane says nothing
    const Eigen::Vector3d u = n / len;
    double lo = 0, hi = 0;
    for (const Eigen::Vector3d& v : hull.vertices) {
      const double s = u.dot(v - a);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    if (-lo > tol && hi > tol) return {};
  }
  return hull;
}

std::vector<ConvexHull> convex_parts_of(const TriangleMesh& mesh, double tolerance) {
  // Vertices by position (an STL repeats them per facet), then each run of triangles
  // until its open directed edges cancel out.
  std::map<std::array<double, 3>, int> id_of;
  std::vector<int> id(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    id[v] = id_of.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(id_of.size())).first->second;
  }
  std::vector<ConvexHull> parts;
  std::set<std::pair<int, int>> open;  // directed edges of the run without their reverse
  TriangleMesh run;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> e{id[static_cast<std::size_t>(t[k])], id[static_cast<std::size_t>(t[(k + 1) % 3])]};
      if (e.first == e.second) continue;  // a degenerate triangle's edge
      if (!open.erase({e.second, e.first}) && !open.insert(e).second) return {};  // an edge used twice one way
    }
    const int base = static_cast<int>(run.vertices.size());
    for (int k = 0; k < 3; ++k) run.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
    run.triangles.emplace_back(base, base + 1, base + 2);
    if (!open.empty()) continue;
    ConvexHull hull = convex_hull_of(run, tolerance);
    if (hull.vertices.size() < 4) return {};  // concave, or flat
    parts.push_back(std::move(hull));
    run = TriangleMesh{};
  }
  if (!open.empty() || parts.size() < 2) return {};
  return parts;
}

namespace {

/// The vertex of `h` (posed at X) farthest along the world direction d, in the world.
/// `hint`: where the climb along the neighbours starts and, after, the vertex found
/// (GJK's next direction is near this one).
Eigen::Vector3d support(const ConvexHull& h, const Eigen::Isometry3d& X, const Eigen::Vector3d& d, std::size_t& hint) {
  const Eigen::Vector3d local = X.linear().transpose() * d;
  if (!h.neighbors.empty()) {
    std::size_t at = hint < h.vertices.size() ? hint : 0;
    double at_dot = h.vertices[at].dot(local);
    for (bool climbed = true; climbed;) {
      climbed = false;
      for (int j : h.neighbors[at]) {
        const double s = h.vertices[static_cast<std::size_t>(j)].dot(local);
        if (s > at_dot) {
          at_dot = s;
          at = static_cast<std::size_t>(j);
          climbed = true;
        }
      }
    }
    hint = at;
    return X * h.vertices[at];
  }
  std::size_t best = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.vertices.size(); ++i) {
    const double s = h.vertices[i].dot(local);
    if (s > best_dot) {
      best_dot = s;
      best = i;
    }
  }
  return X * h.vertices[best];
}

struct Simplex {
  std::array<Eigen::Vector3d, 4> p;
  int size = 0;
};

/// The affine hull of the face's points nearest the origin, when its barycentric weights
/// are all positive: Gram system of the edges from the first point, solved in closed
/// form (at most 3 × 3). False for a degenerate face (its sub-faces cover it) or a
/// weight ≤ 0. For a tetrahedron the affine hull is all of space: the origin itself.
bool face_point(const std::array<Eigen::Vector3d, 4>& f, int k, Eigen::Vector3d& x) {
  const Eigen::Vector3d& p0 = f[0];
  if (k == 1) {
    x = p0;
    return true;
  }
  if (k == 2) {
    const Eigen::Vector3d e = f[1] - p0;
    const double ee = e.squaredNorm();
    if (ee <= 1e-30) return false;
    const double mu = -e.dot(p0) / ee;
    if (mu <= 0 || mu >= 1) return false;
    x = p0 + mu * e;
    return true;
  }
  if (k == 3) {
    const Eigen::Vector3d e1 = f[1] - p0, e2 = f[2] - p0;
    const double g11 = e1.squaredNorm(), g12 = e1.dot(e2), g22 = e2.squaredNorm();
    const double det = g11 * g22 - g12 * g12;
    if (det <= 1e-12 * g11 * g22) return false;
    const double r1 = -e1.dot(p0), r2 = -e2.dot(p0);
    const double mu1 = (r1 * g22 - r2 * g12) / det, mu2 = (g11 * r2 - g12 * r1) / det;
    if (mu1 <= 0 || mu2 <= 0 || mu1 + mu2 >= 1) return false;
    x = p0 + mu1 * e1 + mu2 * e2;
    return true;
  }
  // Tetrahedron: the origin's barycentric weights.
  Eigen::Matrix3d E;
  E << f[1] - p0, f[2] - p0, f[3] - p0;
  const double det = E.determinant();
  const double scale = E.col(0).norm() * E.col(1).norm() * E.col(2).norm();
  if (std::abs(det) <= 1e-12 * scale) return false;
  const Eigen::Vector3d mu = E.inverse() * (-p0);
  if ((mu.array() <= 0).any() || mu.sum() >= 1) return false;
  x = Eigen::Vector3d::Zero();
  return true;
}

/// The point of the simplex's hull nearest the origin, found over its faces: the
/// affine hull's nearest point, kept where all its barycentric weights are positive;
/// the smallest of those. Only the faces holding the newest point are tried first (GJK's
/// new support point is always part of the nearest face), all of them if rounding leaves
/// none. The simplex is reduced to the face that holds it. Returns false when the origin
/// is inside the tetrahedron.
bool nearest_on_simplex(Simplex& simplex, Eigen::Vector3d& v) {
  const int m = simplex.size;
  double best = std::numeric_limits<double>::infinity();
  int best_mask = 0;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  const int newest = 1 << (m - 1);
  for (int pass = 0; pass < 2 && best_mask == 0; ++pass) {
    for (int mask = 1; mask < (1 << m); ++mask) {
      if (pass == 0 && !(mask & newest)) continue;
      if (pass == 1 && (mask & newest)) continue;
      std::array<Eigen::Vector3d, 4> f;
      int k = 0;
      for (int i = 0; i < m; ++i) {
        if (mask & (1 << i)) f[static_cast<std::size_t>(k++)] = simplex.p[static_cast<std::size_t>(i)];
      }
      Eigen::Vector3d x;
      if (!face_point(f, k, x)) continue;
      if (k == 4) return false;  // the origin inside the tetrahedron: the hulls meet
      const double n = x.squaredNorm();
      if (n < best) {
        best = n;
        best_mask = mask;
        best_point = x;
      }
    }
  }
  if (best_mask == 0) {  // rounding left no face: keep the nearest vertex
    int i = 0;
    for (int j = 1; j < m; ++j) {
      if (simplex.p[static_cast<std::size_t>(j)].squaredNorm() < simplex.p[static_cast<std::size_t>(i)].squaredNorm()) i = j;
    }
    best_point = simplex.p[static_cast<std::size_t>(i)];
    best_mask = 1 << i;
  }
  Simplex kept;
  for (int i = 0; i < m; ++i) {
    if (best_mask & (1 << i)) kept.p[static_cast<std::size_t>(kept.size++)] = simplex.p[static_cast<std::size_t>(i)];
  }
  simplex = kept;
  v = best_point;
  return true;
}

}  // namespace

ConvexDistance convex_distance(const ConvexHull& a, const Eigen::Isometry3d& X_Wa, const ConvexHull& b,
                               const Eigen::Isometry3d& X_Wb, double abs_tol, double rel_tol, int max_iterations) {
  ConvexDistance out;
  if (a.vertices.empty() || b.vertices.empty()) return out;
  // A point of D = A − B: the difference of the first vertices.
  Eigen::Vector3d v = X_Wa * a.vertices.front() - X_Wb * b.vertices.front();
  Simplex simplex;
  double lower = 0;
  std::size_t hint_a = 0, hint_b = 0;
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    const double vn = v.norm();
    if (vn <= 1e-15) {  // the origin on the simplex: touching
      out.upper = 0;
      out.lower = 0;
      return out;
    }
    const Eigen::Vector3d w = support(a, X_Wa, -v, hint_a) - support(b, X_Wb, v, hint_b);
    // All of D lies on v·x ≥ v·w: the origin is at least v·w / |v| away.
    lower = std::max(lower, v.dot(w) / vn);
    out.upper = vn;
    if (vn - lower <= std::max(abs_tol, rel_tol * vn)) break;
    const bool repeated = std::any_of(simplex.p.begin(), simplex.p.begin() + simplex.size,
                                      [&](const Eigen::Vector3d& p) { return (p - w).squaredNorm() <= 1e-28; });
    if (repeated || simplex.size == 4) break;  // no progress left: the bounds are as tight as rounding allows
    simplex.p[static_cast<std::size_t>(simplex.size++)] = w;
    if (!nearest_on_simplex(simplex, v)) {
      out.upper = 0;
      out.lower = 0;
      return out;
    }
  }
  // Rounding of v·w is a few ulps of |w|: keep the bound on the safe side of it.
  const double slack = 1e-13 * std::max(1.0, out.upper);
  out.lower = std::max(0.0, lower - slack);
  return out;
}

}  // namespace cellplan
