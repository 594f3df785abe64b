#include "cellplan/collision_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "cellplan/convex_cover.h"
#include "cellplan/convex_distance.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/triangle_mesh.h"

namespace cellplan {
namespace detail {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

/// Concave meshes of more triangles stay with FCL's BVH (its traversal is logarithmic).
constexpr std::size_t kMaxTrianglePieces = 512;
/// A cover's hulls of more vertices find GJK's support point by climbing their edges.
constexpr std::size_t kClimbingSupport = 24;

/// FCL's BVH of a mesh, built at its first exact query: the search on covers needs none,
/// and on vendors' meshes building all of them was a third of the scene's construction.
struct LazyBvh {
  std::once_flag built;
  std::shared_ptr<Bvh> bvh;
};

struct Geom {
  std::shared_ptr<LazyBvh> bvh = std::make_shared<LazyBvh>();  ///< see bvh_of
  TriangleMesh mesh;                ///< in the geometry frame (containment tests)
  RayParityIndex inside_index;      ///< of `mesh`, for constant-time containment
  ConvexHull hull;                  ///< `mesh` as a convex polytope, when it is one (else empty)
  Eigen::Vector3d hull_center = Eigen::Vector3d::Zero();  ///< a ball around `hull`, for pruning
  double hull_radius = 0.0;
  /// A concave mesh of up to kMaxTrianglePieces triangles as convex pieces, each with a
  /// ball around it: its distance to a convex shape is the least over its pieces by GJK,
  /// the balls skipping the far ones. The pieces are the convex solids the mesh is made
  /// of when it is a sequence of them (convex_parts_of: a tray of five boxes is five
  /// pieces, not 60 triangles), else its triangles.
  struct Piece {
    ConvexHull hull;
    Eigen::Vector3d center;
    double radius;
  };
  std::vector<Piece> pieces;
  bool pieces_are_solids = false;  ///< then GJK's 0 inside a piece is the containment test
  /// planner.collision.geometry hulls: a concave mesh FCL would measure (over
  /// kMaxTrianglePieces triangles), as the hulls that contain it (convex_cover.h), for
  /// the search's checks.
  std::vector<Piece> cover;
  std::vector<double> cover_excess;
  /// What the search measures where any geometry has a cover: the cover, the hull of a
  /// convex mesh, or the solids a mesh is made of (each exact).
  std::vector<Piece> search_parts;
  bool cover_cached = false;
  Pose X_BG = Pose::Identity();     ///< geometry in its body frame (link frame, or world for objects)
  // Bounding capsule in G (segment a–b, radius r): a cheap, tight lower bound of
  // distances for elongated links; exact FCL queries only where it cannot decide.
  Eigen::Vector3d cap_a = Eigen::Vector3d::Zero(), cap_b = Eigen::Vector3d::Zero();
  double cap_r = 0.0;
};

struct Body {
  std::string name;
  int link = -1;  ///< robot link index, -1 for an object (fixed in the world)
  std::vector<Geom> geoms;
  std::vector<double> reach;  ///< R_a: bound on |∂p/∂q_a| for points of the body, per group joint
};

struct Pair {
  int a, b;
  std::vector<double> reach;  ///< R_a of both bodies summed: bound on the relative motion
  /// m the pair must keep: planner.clearance with an object or the carried part in it,
  /// planner.collision.self_clearance between two links.
  double clearance = 0.0;
  /// m: within this the pair is a near miss (near_miss_factor times its clearance),
  /// measured closely when approaches are recorded. 0 for a pair allowed to touch.
  double band = 0.0;
};

struct SceneData {
  const RobotModel* model;
  const PlanningGroup* group;
  std::vector<int> group_joint;        ///< model joint index of each group coordinate
  std::vector<bool> group_prismatic;
  std::vector<Body> bodies;
  std::vector<Pair> pairs;
  /// The carried part (the last body) against objects and links, checked while held.
  std::vector<Pair> part_pairs;
  int part_body = -1;
  std::vector<AllowedPair> allowed;
  double clearance = 0.0;  ///< objects and the carried part (each pair holds its own)
  long long max_steps = 10000000;
  bool convex_distance = true;
  bool hulls = false;  ///< some geometry has a cover: the search measures on it
};

struct CheckerData {
  explicit CheckerData(const RobotModel& m) : kin(m) {}
  KinematicsData kin;
  std::vector<std::vector<Pose>> X_WG;  ///< per body, per geometry
  std::vector<Eigen::Vector3d> axis_W, origin_W;  ///< per group coordinate
  std::vector<const Pair*> active;  ///< the pairs of the current check
  std::vector<std::pair<double, int>> piece_order;  ///< scratch of pieces_distance
  std::vector<std::tuple<double, int, int>> part_order;  ///< scratch of cover_distance
  /// Per pair of meshes FCL measures: the triangles nearest at its last query, the next
  /// one's first bound (warm_mesh_distance).
  std::map<std::pair<const void*, const void*>, std::pair<int, int>> witness;
  /// Measure on the exact meshes (the verdict) rather than on the covers (the search).
  bool exact = false;
  long long configuration_checks = 0, distance_queries = 0;
};

namespace {

std::shared_ptr<Bvh> make_bvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> pts(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(pts.size()));
  bvh->addSubModel(pts, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

void bounding_ball(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& c, double& r) {
  Eigen::Vector3d lo = pts.front(), hi = lo;
  for (const auto& v : pts) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  c = 0.5 * (lo + hi);
  r = 0;
  for (const auto& v : pts) r = std::max(r, (v - c).norm());
}

Geom make_geom(const Geometry& g, const Pose& X_BG, const CollisionOptions& options) {
  Geom out;
  out.mesh = geometry_mesh(g);
  out.inside_index = make_ray_parity_index(out.mesh);
  if (out.mesh.empty()) throw InputError("", 0, "", "collision geometry without triangles");
  out.hull = convex_hull_of(out.mesh);
  const auto ball = bounding_ball;
  if (!out.hull.vertices.empty()) {
    ball(out.hull.vertices, out.hull_center, out.hull_radius);
  } else if (out.mesh.triangles.size() <= kMaxTrianglePieces) {
    std::vector<ConvexHull> parts = convex_parts_of(out.mesh);
    out.pieces_are_solids = !parts.empty();
    if (parts.empty()) {
      for (const Eigen::Vector3i& t : out.mesh.triangles) {
        ConvexHull& triangle = parts.emplace_back();
        for (int k = 0; k < 3; ++k) triangle.vertices.push_back(out.mesh.vertices[static_cast<std::size_t>(t[k])]);
      }
    }
    for (ConvexHull& part : parts) {
      Geom::Piece piece;
      piece.hull = std::move(part);
      ball(piece.hull.vertices, piece.center, piece.radius);
      out.pieces.push_back(std::move(piece));
    }
  }
  // A mesh FCL would measure (concave, over kMaxTrianglePieces triangles) gets a cover;
  // smaller ones are measured exactly by GJK on their pieces already.
  if (options.geometry == CollisionGeometry::kHulls && out.hull.vertices.empty() && out.pieces.empty()) {
    ConvexCover cover = cached_convex_cover(out.mesh, {options.hull_excess, options.max_hulls},
                                            options.cache_dir ? *options.cache_dir : default_cache_dir());
    out.cover_cached = cover.from_cache;
    out.cover_excess = std::move(cover.excess);
    for (ConvexHull& hull : cover.hulls) {
      Geom::Piece piece;
      piece.hull = std::move(hull);
      if (piece.hull.vertices.size() <= kClimbingSupport) {
        piece.hull.neighbors.clear();  // a scan is faster on a small hull
      } else if (piece.hull.neighbors.empty()) {
        add_adjacency(piece.hull);
      }
      ball(piece.hull.vertices, piece.center, piece.radius);
      out.cover.push_back(std::move(piece));
    }
  }
  if (!out.cover.empty()) {
    out.search_parts = out.cover;
  } else if (!out.hull.vertices.empty()) {
    out.search_parts.push_back({out.hull, out.hull_center, out.hull_radius});
  } else if (out.pieces_are_solids) {
    out.search_parts = out.pieces;
  }
  out.X_BG = X_BG;
  Eigen::Vector3d lo = out.mesh.vertices.front(), hi = lo;
  for (const auto& v : out.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  // The capsule's axis: the vertices' principal direction (a slanted link's own axis),
  // or the box's longest side when that gives the thinner capsule.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : out.mesh.vertices) mean += v;
  mean /= static_cast<double>(out.mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : out.mesh.vertices) cov += (v - mean) * (v - mean).transpose();
  const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  auto radius_about = [&](const Eigen::Vector3d& dir) {
    double r = 0;
    for (const auto& v : out.mesh.vertices) r = std::max(r, (v - center - (v - center).dot(dir) * dir).norm());
    return r;
  };
  const Eigen::Vector3d u = radius_about(principal) < radius_about(Eigen::Vector3d::Unit(axis)) ? principal
                                                                                               : Eigen::Vector3d(Eigen::Vector3d::Unit(axis));
  double t_lo = HUGE_VAL, t_hi = -HUGE_VAL;
  for (const auto& v : out.mesh.vertices) {
    const double t = (v - center).dot(u);
    t_lo = std::min(t_lo, t);
    t_hi = std::max(t_hi, t);
    out.cap_r = std::max(out.cap_r, (v - center - t * u).norm());
  }
  // Every vertex projects onto the segment and lies within cap_r of it.
  out.cap_a = center + t_lo * u;
  out.cap_b = center + t_hi * u;
  return out;
}

/// Movable joints on the tree path between two links.
int movable_joints_between(const RobotModel& m, int a, int b) {
  std::vector<int> pa, pb;  // joints from each link up to the root
  for (int l = a; m.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = m.links[static_cast<std::size_t>(l)].parent_joint;
    pa.push_back(j);
    l = m.joints[static_cast<std::size_t>(j)].parent_link;
  }
  for (int l = b; m.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = m.links[static_cast<std::size_t>(l)].parent_joint;
    pb.push_back(j);
    l = m.joints[static_cast<std::size_t>(j)].parent_link;
  }
  while (!pa.empty() && !pb.empty() && pa.back() == pb.back()) {
    pa.pop_back();
    pb.pop_back();
  }
  int count = 0;
  for (int j : pa) count += m.joints[static_cast<std::size_t>(j)].q_index >= 0 ? 1 : 0;
  for (int j : pb) count += m.joints[static_cast<std::size_t>(j)].q_index >= 0 ? 1 : 0;
  return count;
}

/// Per group coordinate: is its joint on the path from the root to both links?
std::vector<bool> common_joints(const RobotModel& m, const PlanningGroup& g, int a, int b) {
  const auto ancestors = [&](int l) {
    std::set<int> q;
    while (l >= 0 && m.links[static_cast<std::size_t>(l)].parent_joint >= 0) {
      const Joint& j = m.joints[static_cast<std::size_t>(m.links[static_cast<std::size_t>(l)].parent_joint)];
      if (j.q_index >= 0) q.insert(j.q_index);
      l = j.parent_link;
    }
    return q;
  };
  const std::set<int> qa = ancestors(a), qb = ancestors(b);
  std::vector<bool> out(static_cast<std::size_t>(g.dof()), false);
  for (int k = 0; k < g.dof(); ++k) {
    const int q = g.q_indices[static_cast<std::size_t>(k)];
    out[static_cast<std::size_t>(k)] = qa.count(q) > 0 && qb.count(q) > 0;
  }
  return out;
}

/// R_a for a robot body: joint a's origin to the link origin is at most the sum of
/// the joint offsets on the path (plus prismatic strokes), then the geometry radius.
std::vector<double> body_reach(const RobotModel& m, const PlanningGroup& g, const Body& body) {
  std::vector<double> reach(static_cast<std::size_t>(g.dof()), 0.0);
  if (body.link < 0) return reach;
  double geom_radius = 0;
  for (const Geom& ge : body.geoms) {
    for (const auto& v : ge.mesh.vertices) geom_radius = std::max(geom_radius, (ge.X_BG * v).norm());
  }
  // The chain joints from the root to the body's link.
  std::vector<int> path;
  for (int l = body.link; m.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = m.links[static_cast<std::size_t>(l)].parent_joint;
    path.push_back(j);
    l = m.joints[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(path.begin(), path.end());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Joint& ja = m.joints[static_cast<std::size_t>(path[i])];
    if (ja.q_index < 0) continue;
    int ga = -1;
    for (int k = 0; k < g.dof(); ++k) {
      if (g.q_indices[static_cast<std::size_t>(k)] == ja.q_index) ga = k;
    }
    if (ga < 0) continue;  // held joint, off the group
    if (ja.type == JointType::kPrismatic) {
      reach[static_cast<std::size_t>(ga)] = 1.0;
      continue;
    }
    double r = geom_radius;
    for (std::size_t k = i + 1; k < path.size(); ++k) {
      const Joint& jk = m.joints[static_cast<std::size_t>(path[k])];
      r += jk.X_PJ.translation().norm();
      if (jk.type == JointType::kPrismatic && jk.q_index >= 0) {
        r += std::max(std::abs(m.limits.lower()[jk.q_index]), std::abs(m.limits.upper()[jk.q_index]));
      }
    }
    reach[static_cast<std::size_t>(ga)] = r;
  }
  return reach;
}

void update_poses(const SceneData& s, CheckerData& d, const Eigen::VectorXd& q) {
  forward_kinematics(*s.model, s.group->to_full(q), d.kin);
  d.axis_W.resize(s.group_joint.size());
  d.origin_W.resize(s.group_joint.size());
  for (std::size_t a = 0; a < s.group_joint.size(); ++a) {
    const Joint& j = s.model->joints[static_cast<std::size_t>(s.group_joint[a])];
    const Pose X_WJ = d.kin.X_WL[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
    d.axis_W[a] = X_WJ.linear() * j.axis;
    d.origin_W[a] = X_WJ.translation();
  }
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const Body& body = s.bodies[b];
    const Pose X_WB = body.link >= 0 ? d.kin.X_WL[static_cast<std::size_t>(body.link)] : Pose::Identity();
    for (std::size_t g = 0; g < body.geoms.size(); ++g) d.X_WG[b][g] = X_WB * body.geoms[g].X_BG;
  }
}

/// Distance between segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection 5.1.9).
double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                        const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  constexpr double kEps = 1e-18;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

/// Lower bound of a pair's distance from the bounding capsules.
double sphere_bound(const SceneData& s, const CheckerData& d, const Pair& p) {
  double lb = HUGE_VAL;
  const Body &A = s.bodies[static_cast<std::size_t>(p.a)], &B = s.bodies[static_cast<std::size_t>(p.b)];
  for (std::size_t i = 0; i < A.geoms.size(); ++i) {
    const Pose& Xa = d.X_WG[static_cast<std::size_t>(p.a)][i];
    const Eigen::Vector3d a0 = Xa * A.geoms[i].cap_a, a1 = Xa * A.geoms[i].cap_b;
    for (std::size_t j = 0; j < B.geoms.size(); ++j) {
      const Pose& Xb = d.X_WG[static_cast<std::size_t>(p.b)][j];
      lb = std::min(lb, segment_distance(a0, a1, Xb * B.geoms[j].cap_a, Xb * B.geoms[j].cap_b) - A.geoms[i].cap_r -
                            B.geoms[j].cap_r);
    }
  }
  return lb;
}

/// Distance from a convex geometry to a concave mesh's pieces (its surface, or its solid
/// parts), or a value ≥ `known` when none comes closer than that: each piece's ball gives
/// a lower bound, the pieces are measured by GJK nearest bound first, and the search
/// stops at the first bound not below the best so far.
double pieces_distance(const Geom& convex, const Pose& Xc, const Geom& concave, const Pose& Xm, double known,
                                CheckerData& d) {
  const Eigen::Vector3d c = Xm.inverse() * (Xc * convex.hull_center);  // in the mesh's frame
  auto& order = d.piece_order;
  order.clear();
  for (std::size_t i = 0; i < concave.pieces.size(); ++i) {
    const Geom::Piece& piece = concave.pieces[i];
    const double lb = (c - piece.center).norm() - convex.hull_radius - piece.radius;
    if (lb < known) order.emplace_back(lb, static_cast<int>(i));
  }
  std::sort(order.begin(), order.end());
  double best = known;
  for (const auto& [lb, i] : order) {
    if (lb >= best) break;
    best = std::min(best, convex_distance(convex.hull, Xc, concave.pieces[static_cast<std::size_t>(i)].hull, Xm).lower);
    if (best <= 0) break;
  }
  return best;
}

/// Distance between two geometries as their search parts (a cover's hulls, a convex
/// hull, solids), or a value ≥ `known` when none comes closer: the pairs of parts whose
/// balls could beat the best so far, by GJK, nearest bound first.
double cover_distance(const Geom& ga, const Pose& Xa, const Geom& gb, const Pose& Xb, double known, CheckerData& d) {
  auto& order = d.part_order;
  order.clear();
  for (std::size_t i = 0; i < ga.search_parts.size(); ++i) {
    const Eigen::Vector3d ca = Xa * ga.search_parts[i].center;
    for (std::size_t j = 0; j < gb.search_parts.size(); ++j) {
      const double lb = (ca - Xb * gb.search_parts[j].center).norm() - ga.search_parts[i].radius - gb.search_parts[j].radius;
      if (lb < known) order.emplace_back(lb, static_cast<int>(i), static_cast<int>(j));
    }
  }
  // Nearest bound first from a heap: the search mostly stops after a few of the up to
  // max_hulls² pairs, which a full sort would have ordered (a sixth of a plan's time).
  const auto later = [](const std::tuple<double, int, int>& x, const std::tuple<double, int, int>& y) { return x > y; };
  std::make_heap(order.begin(), order.end(), later);
  double best = known;
  while (!order.empty()) {
    std::pop_heap(order.begin(), order.end(), later);
    const auto [lb, i, j] = order.back();
    order.pop_back();
    if (lb >= best) break;
    best = std::min(best, convex_distance(ga.search_parts[static_cast<std::size_t>(i)].hull, Xa,
                                          gb.search_parts[static_cast<std::size_t>(j)].hull, Xb).lower);
    if (best <= 0) break;
  }
  return best;
}

/// One closed mesh wholly inside the other: a vertex of either inside the other (the
/// surfaces do not meet, so one vertex decides).
bool one_inside_other(const Geom& ga, const Pose& Xa, const Geom& gb, const Pose& Xb) {
  const Eigen::Vector3d va = Xb.inverse() * (Xa * ga.mesh.vertices.front());
  const Eigen::Vector3d vb = Xa.inverse() * (Xb * gb.mesh.vertices.front());
  return point_inside(gb.mesh, gb.inside_index, va) || point_inside(ga.mesh, ga.inside_index, vb);
}

/// A lower bound of a pair's exact distance from the covers (the geometries' search
/// parts, which contain them), at least `lb`: where the verdict is measured on the meshes,
/// what decides most queries without them.
double cover_bound(const SceneData& s, CheckerData& d, const Pair& p, double lb, double known = HUGE_VAL) {
  const Body &A = s.bodies[static_cast<std::size_t>(p.a)], &B = s.bodies[static_cast<std::size_t>(p.b)];
  double best = known;
  for (std::size_t i = 0; i < A.geoms.size(); ++i) {
    for (std::size_t j = 0; j < B.geoms.size(); ++j) {
      const Geom &ga = A.geoms[i], &gb = B.geoms[j];
      if (ga.search_parts.empty() || gb.search_parts.empty()) return lb;
      best = std::min(best, cover_distance(ga, d.X_WG[static_cast<std::size_t>(p.a)][i], gb, d.X_WG[static_cast<std::size_t>(p.b)][j], best, d));
    }
  }
  return std::max(lb, best);
}

/// The geometry's BVH (thread-safe: the scene is shared by the checker's forks).
const Bvh& bvh_of(const Geom& g) {
  std::call_once(g.bvh->built, [&] { g.bvh->bvh = make_bvh(g.mesh); });
  return *g.bvh->bvh;
}

/// FCL's distance of two meshes, started from the triangles nearest at this pair's last
/// query: their distance now is the traversal's first bound, so it prunes from the start
/// (along a motion the nearest triangles change little; on vendors' meshes of 10³
/// triangles this halves a query). Still the least over all triangle pairs, computed as
/// FCL's leaves compute it (the same relative transform, the same triDistance).
double warm_mesh_distance(const Geom& ga, const Pose& Xa, const Geom& gb, const Pose& Xb, CheckerData& d) {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;  // fresh per call (FCL keeps state in results)
  const auto key = std::make_pair(static_cast<const void*>(&ga), static_cast<const void*>(&gb));
  const auto it = d.witness.find(key);
  const Bvh &a = bvh_of(ga), &b = bvh_of(gb);
  if (it != d.witness.end()) {
    const Pose X_ab = Xa.inverse(Eigen::Isometry) * Xb;
    const fcl::Triangle& ta = a.tri_indices[it->second.first];
    const fcl::Triangle& tb = b.tri_indices[it->second.second];
    const fcl::Vector3d* va = a.vertices;
    const fcl::Vector3d* vb = b.vertices;
    fcl::Vector3d p, q;
    const double warm = fcl::detail::TriangleDistance<double>::triDistance(va[ta[0]], va[ta[1]], va[ta[2]], vb[tb[0]], vb[tb[1]],
                                                                           vb[tb[2]], X_ab.linear(), X_ab.translation(), p, q);
    result.update(warm, &a, &b, it->second.first, it->second.second);
  }
  fcl::distance(&a, Xa, &b, Xb, request, result);
  if (result.b1 >= 0 && result.b2 >= 0) d.witness[key] = {static_cast<int>(result.b1), static_cast<int>(result.b2)};
  return result.min_distance;
}

/// How a pair of geometries is measured: on the covers (the search), by GJK on both
/// hulls, by GJK on a convex shape against a concave mesh's pieces, or by FCL on the meshes.
enum class Measure { kCovers, kHulls, kPieces, kMeshes };

Measure how_measured(const SceneData& s, const CheckerData& d, const Geom& ga, const Geom& gb) {
  if (!d.exact && (!ga.cover.empty() || !gb.cover.empty()) && !ga.search_parts.empty() && !gb.search_parts.empty()) return Measure::kCovers;
  if (!s.convex_distance) return Measure::kMeshes;
  const bool a_convex = !ga.hull.vertices.empty(), b_convex = !gb.hull.vertices.empty();
  if (a_convex && b_convex) return Measure::kHulls;
  if ((a_convex && !gb.pieces.empty()) || (b_convex && !ga.pieces.empty())) return Measure::kPieces;
  return Measure::kMeshes;
}

/// The distance of two of a pair's geometries (0 when touching or intersecting), or a
/// value ≥ `known` when they are not closer than that.
double geom_distance(const SceneData& s, CheckerData& d, const Geom& ga, const Pose& Xa, const Geom& gb, const Pose& Xb,
                     bool containment, double known) {
  ++d.distance_queries;
  switch (how_measured(s, d, ga, gb)) {
    case Measure::kCovers:
      // The search on a cover: it contains the mesh (and its closed shells' insides),
      // so its distance is never more than the mesh's, 0 inside included.
      return cover_distance(ga, Xa, gb, Xb, known, d);
    case Measure::kHulls:
      // Both convex: GJK's certified lower bound (0 when they meet, containment included).
      return convex_distance(ga.hull, Xa, gb.hull, Xb).lower;
    case Measure::kPieces: {
      // A convex shape and a concave mesh: the least over the mesh's triangles.
      const bool a_convex = !ga.hull.vertices.empty();
      const Geom& convex = a_convex ? ga : gb;
      const Geom& concave = a_convex ? gb : ga;
      const Pose& Xc = a_convex ? Xa : Xb;
      const Pose& Xm = a_convex ? Xb : Xa;
      double dist = pieces_distance(convex, Xc, concave, Xm, known, d);
      if (containment && dist > 0 && !concave.pieces_are_solids && one_inside_other(ga, Xa, gb, Xb)) dist = 0;
      return dist;
    }
    case Measure::kMeshes:
      break;
  }
  double dist = std::max(0.0, warm_mesh_distance(ga, Xa, gb, Xb, d));
  if (containment && dist > 0 && one_inside_other(ga, Xa, gb, Xb)) dist = 0;
  return dist;
}

/// Exact distance of a pair (0 when touching or intersecting); with `containment`,
/// a body wholly inside the other's closed mesh also gives 0. Below `known` the exact
/// distance; else a value ≥ `known` (parts no nearer are not measured).
double pair_distance(const SceneData& s, CheckerData& d, const Pair& p, bool containment, double known = HUGE_VAL) {
  double best = known;
  const Body &A = s.bodies[static_cast<std::size_t>(p.a)], &B = s.bodies[static_cast<std::size_t>(p.b)];
  for (std::size_t i = 0; i < A.geoms.size(); ++i) {
    for (std::size_t j = 0; j < B.geoms.size(); ++j) {
      best = std::min(best, geom_distance(s, d, A.geoms[i], d.X_WG[static_cast<std::size_t>(p.a)][i], B.geoms[j],
                                          d.X_WG[static_cast<std::size_t>(p.b)][j], containment, best));
    }
  }
  return best;
}

/// m: a contact test measures only the parts that may be this close (any positive value
/// proves a pair apart).
constexpr double kTouch = 1e-9;

/// Whether a pair touches (pair_distance 0, without containment): where FCL measures the
/// meshes, its collision test, which stops at the first intersecting triangles instead of
/// finding the nearest (the pair sampling's contact test; 0.1 s of a vendor cell's load).
bool pair_touches(const SceneData& s, CheckerData& d, const Pair& p) {
  const Body &A = s.bodies[static_cast<std::size_t>(p.a)], &B = s.bodies[static_cast<std::size_t>(p.b)];
  for (std::size_t i = 0; i < A.geoms.size(); ++i) {
    for (std::size_t j = 0; j < B.geoms.size(); ++j) {
      const Geom &ga = A.geoms[i], &gb = B.geoms[j];
      const Pose& Xa = d.X_WG[static_cast<std::size_t>(p.a)][i];
      const Pose& Xb = d.X_WG[static_cast<std::size_t>(p.b)][j];
      if (how_measured(s, d, ga, gb) != Measure::kMeshes) {
        if (geom_distance(s, d, ga, Xa, gb, Xb, false, kTouch) <= 0) return true;
        continue;
      }
      ++d.distance_queries;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      if (fcl::collide(&bvh_of(ga), Xa, &bvh_of(gb), Xb, request, result) > 0) return true;
    }
  }
  return false;
}

/// The largest step Δs along a path with |dq_a/ds| ≤ D_a over which the pair's
/// relative displacement stays within `gap`. A point p of a body moves with
/// |dp/ds| ≤ Σ_a D_a·dist(p, axis_a) (revolute) + Σ_a D_a (prismatic); its distance
/// from axis a can grow by at most its own displacement δ, so
///   δ ≤ Δs (Σ_rev D_a r_a + Σ_pris D_a) + Δs (Σ_rev D_a) δ,
/// with r_a the body's largest distance from axis a now (capsule ends plus radius).
double safe_step(const SceneData& s, const CheckerData& d, const Pair& p, const Eigen::VectorXd& D, double gap) {
  double linear = 0, growth = 0;
  for (int which : {p.a, p.b}) {
    const Body& body = s.bodies[static_cast<std::size_t>(which)];
    if (body.link < 0) continue;
    for (std::size_t a = 0; a < s.group_joint.size(); ++a) {
      const double Da = D[static_cast<Eigen::Index>(a)];
      if (Da <= 0 || body.reach[a] <= 0 || p.reach[a] <= 0) continue;  // not moving this body, or both alike
      if (s.group_prismatic[a]) {
        linear += Da;
        continue;
      }
      double r = 0;
      for (std::size_t g = 0; g < body.geoms.size(); ++g) {
        const Pose& X = d.X_WG[static_cast<std::size_t>(which)][g];
        for (const Eigen::Vector3d& e : {X * body.geoms[g].cap_a, X * body.geoms[g].cap_b}) {
          const Eigen::Vector3d v = e - d.origin_W[a];
          r = std::max(r, (v - v.dot(d.axis_W[a]) * d.axis_W[a]).norm() + body.geoms[g].cap_r);
        }
      }
      linear += Da * r;
      growth += Da;
    }
  }
  const double denom = linear + gap * growth;
  return denom > 0 ? gap / denom : HUGE_VAL;
}

ContactReport contact(const SceneData& s, const Pair& p, double dist, bool collision) {
  ContactReport r;
  r.collision = collision;
  r.distance = dist;
  r.body_a = s.bodies[static_cast<std::size_t>(p.a)].name;
  r.body_b = s.bodies[static_cast<std::size_t>(p.b)].name;
  r.clearance = p.clearance;
  return r;
}

/// What the sampling found of a pair: in contact in every sampled configuration, or in
/// none (found only with `need_never`; else false).
struct SampledContact {
  bool always = false;
  bool never = false;
};

/// Each pair's contacts in `sampling` random configurations (within the joint limits),
/// as far as "in every one" and, with `need_never`, "in none" need. First every sample
/// on the cheap bounds (the capsules, then the covers): a pair apart on them in one
/// sample is not always in contact, whatever the meshes say elsewhere. Only the samples
/// where the bounds cannot tell are then tested on the meshes (FCL's collision test,
/// which stops at the first intersecting triangles), and only until the pair is decided.
std::vector<SampledContact> sampled_contacts(const SceneData& scene, const std::vector<std::pair<int, int>>& self,
                                             int sampling, bool need_never, std::uint64_t seed) {
  std::vector<SampledContact> out(self.size());
  if (self.empty() || sampling <= 0) return out;
  const RobotModel& model = *scene.model;
  const PlanningGroup& group = *scene.group;
  CheckerData scratch(model);
  scratch.exact = true;  // the pairs left out are chosen on the meshes themselves
  scratch.X_WG.resize(scene.bodies.size());
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) scratch.X_WG[b].resize(scene.bodies[b].geoms.size());
  Rng rng(derive_seed(seed, seed_stream::kPairSampling));
  std::vector<Eigen::VectorXd> samples(static_cast<std::size_t>(sampling), Eigen::VectorXd(group.dof()));
  for (Eigen::VectorXd& q : samples) {
    for (int a = 0; a < group.dof(); ++a) {
      const double lo = std::isfinite(group.limits.lower()[a]) ? group.limits.lower()[a] : -M_PI;
      const double hi = std::isfinite(group.limits.upper()[a]) ? group.limits.upper()[a] : M_PI;
      q[a] = rng.uniform(lo, hi);
    }
  }
  // Pass 1, the bounds: per pair, whether it was seen apart, and the samples left to the meshes.
  std::vector<bool> apart(self.size(), false);
  std::vector<std::vector<int>> undecided(self.size());
  for (int k = 0; k < sampling; ++k) {
    update_poses(scene, scratch, samples[static_cast<std::size_t>(k)]);
    for (std::size_t p = 0; p < self.size(); ++p) {
      if (apart[p] && !need_never) continue;  // decided: not always in contact
      const Pair pair{self[p].first, self[p].second, {}};
      const double lb = sphere_bound(scene, scratch, pair);
      // Apart on the covers: apart (only hulls whose balls meet are measured, kTouch).
      if (lb > 0 || (scene.hulls && cover_bound(scene, scratch, pair, lb, kTouch) > 0)) {
        apart[p] = true;
      } else {
        undecided[p].push_back(k);
      }
    }
  }
  // Pass 2, the meshes, in sample order, until the pair is decided.
  for (std::size_t p = 0; p < self.size(); ++p) {
    if (apart[p] && !need_never) continue;
    const Pair pair{self[p].first, self[p].second, {}};
    bool touched = false;
    for (int k : undecided[p]) {
      update_poses(scene, scratch, samples[static_cast<std::size_t>(k)]);
      if (pair_touches(scene, scratch, pair)) {
        touched = true;
        if (apart[p]) break;  // seen both ways
      } else {
        apart[p] = true;
        if (touched || !need_never) break;
      }
    }
    out[p].always = !apart[p];
    out[p].never = need_never && !touched;
  }
  return out;
}

constexpr double kContactTolerance = 1e-5;  // m: within 10 µm of the clearance is contact

}  // namespace
}  // namespace detail

CollisionScene::CollisionScene(const Cell& cell) : CollisionScene(cell, cell.planner.collision) {}

CollisionScene::CollisionScene(const Cell& cell, const CollisionOptions& options)
    : CollisionScene(cell.robot, cell.group, cell.objects, options,
                     CarriedPartGeometry{cell.part_geometry, cell.group.tool_link, cell.part_name}, cell.planner.seed) {}

CollisionScene::CollisionScene(const RobotModel& model, const PlanningGroup& group, const std::vector<WorldObject>& objects,
                               const CollisionOptions& options, const CarriedPartGeometry& part, std::uint64_t seed) {
  using namespace detail;
  auto data = std::make_shared<SceneData>();
  data->model = &model;
  data->group = &group;
  data->clearance = options.clearance;
  data->max_steps = options.max_advancement_steps;
  data->convex_distance = options.convex_distance;
  for (int j : group.chain_joints) {
    if (model.joints[static_cast<std::size_t>(j)].q_index < 0) continue;
    data->group_joint.push_back(j);
    data->group_prismatic.push_back(model.joints[static_cast<std::size_t>(j)].type == JointType::kPrismatic);
  }
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Link& link = model.links[l];
    if (link.collision.empty()) continue;
    Body b;
    b.name = link.name;
    b.link = static_cast<int>(l);
    for (const Geometry& g : link.collision) b.geoms.push_back(make_geom(g, g.X_LG, options));
    data->bodies.push_back(std::move(b));
  }
  const int robot_bodies = static_cast<int>(data->bodies.size());
  for (const WorldObject& o : objects) {
    Body b;
    b.name = o.name;
    b.geoms.push_back(make_geom(o.geometry, o.X_WO, options));
    data->bodies.push_back(std::move(b));
  }
  const bool has_part = !part.shapes.empty() && part.link >= 0;
  if (has_part) {
    Body b;
    b.name = part.name;
    b.link = part.link;
    for (const Geometry& g : part.shapes) b.geoms.push_back(make_geom(g, g.X_LG, options));
    data->part_body = static_cast<int>(data->bodies.size());
    data->bodies.push_back(std::move(b));
  }
  for (Body& b : data->bodies) b.reach = body_reach(model, group, b);
  for (const Body& b : data->bodies) {
    for (const Geom& g : b.geoms) data->hulls |= !g.cover.empty();
  }

  auto find_link_body = [&](const std::string& name) {
    for (int i = 0; i < robot_bodies; ++i) {
      if (data->bodies[static_cast<std::size_t>(i)].name == name) return i;
    }
    for (const WorldObject& o : objects) {
      if (o.name == name) return -2;
    }
    if (has_part && name == part.name) return -3;
    return -1;
  };
  std::set<std::pair<int, int>> skip;
  for (const AllowedCollision& pair : options.allowed) {
    const std::string &a = pair.a, &b = pair.b;
    const int ia = find_link_body(a), ib = find_link_body(b);
    if (ia == -1 || ib == -1) {
      throw InputError("", 0, "planner.collision.allowed",
                       "unknown body '" + (ia == -1 ? a : b) + "' (links with collision geometry and objects)");
    }
    if (ia >= 0 && ib >= 0) skip.insert(std::minmax(ia, ib));
    data->allowed.push_back({a, b, pair.reason});
  }
  auto object_allowed = [&](int link_body, const std::string& object) {
    for (const AllowedCollision& pair : options.allowed) {
      const std::string &a = pair.a, &b = pair.b;
      const std::string& ln = data->bodies[static_cast<std::size_t>(link_body)].name;
      if ((a == ln && b == object) || (b == ln && a == object)) return true;
    }
    return false;
  };
  // The carried part against the environment (declared pairs skipped).
  if (has_part) {
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (object_allowed(data->part_body, objects[o].name)) continue;
      data->part_pairs.push_back({data->part_body, robot_bodies + static_cast<int>(o),
                                  data->bodies[static_cast<std::size_t>(data->part_body)].reach, options.clearance});
    }
  }
  // Robot against the environment.
  for (int i = 0; i < robot_bodies; ++i) {
    for (std::size_t o = 0; o < objects.size(); ++o) {
      const int j = robot_bodies + static_cast<int>(o);
      if (object_allowed(i, objects[o].name)) continue;
      data->pairs.push_back({i, j, data->bodies[static_cast<std::size_t>(i)].reach, options.clearance});
    }
  }
  // Self-collision: not adjacent (at most one movable joint between), not declared,
  // not in contact in every sampled configuration.
  if (options.self_collision) {
    std::vector<std::pair<int, int>> self;
    for (int i = 0; i < robot_bodies; ++i) {
      for (int j = i + 1; j < robot_bodies; ++j) {
        const Body &A = data->bodies[static_cast<std::size_t>(i)], &B = data->bodies[static_cast<std::size_t>(j)];
        if (skip.count({i, j})) continue;
        if (movable_joints_between(model, A.link, B.link) <= 1) {
          data->allowed.push_back({A.name, B.name, "adjacent"});
          continue;
        }
        self.emplace_back(i, j);
      }
    }
    // The part against the arm: not the links fixed to the hand that holds it.
    const std::size_t part_from = self.size();
    if (has_part) {
      for (int i = 0; i < robot_bodies; ++i) {
        const Body& A = data->bodies[static_cast<std::size_t>(i)];
        if (object_allowed(i, part.name)) continue;  // listed as declared above
        if (movable_joints_between(model, A.link, part.link) == 0) {
          data->allowed.push_back({A.name, part.name, "holds the part"});
          continue;
        }
        self.emplace_back(i, data->part_body);
      }
    }
    const std::vector<SampledContact> sampled = sampled_contacts(*data, self, options.sampling, options.skip_never_touching, seed);
    for (std::size_t p = 0; p < self.size(); ++p) {
      const Body &A = data->bodies[static_cast<std::size_t>(self[p].first)], &B = data->bodies[static_cast<std::size_t>(self[p].second)];
      if (options.sampling > 0 && sampled[p].always) {
        data->allowed.push_back({A.name, B.name, "always in contact (sampled)"});
        continue;
      }
      if (options.sampling > 0 && options.skip_never_touching && sampled[p].never) {
        data->allowed.push_back({A.name, B.name, "never in contact (sampled)"});
        continue;
      }
      // Two links move relative to each other only by the joints between them: a joint
      // both hang from turns them together, and distances do not change under a common
      // rigid motion (so the pair's motion bound leaves it out).
      const std::vector<bool> common = common_joints(model, group, A.link, B.link);
      std::vector<double> reach(A.reach.size());
      for (std::size_t a = 0; a < reach.size(); ++a) reach[a] = common[a] ? 0.0 : A.reach[a] + B.reach[a];
      // The carried part keeps the object clearance from the arm as well: it is not the
      // robot's own geometry, and its size is the cell's estimate.
      if (p >= part_from) {
        data->part_pairs.push_back({self[p].first, self[p].second, reach, options.clearance});
      } else {
        data->pairs.push_back({self[p].first, self[p].second, reach, options.self_clearance});
      }
    }
  }
  for (std::vector<Pair>* list : {&data->pairs, &data->part_pairs}) {
    for (Pair& p : *list) p.band = options.near_miss_factor * p.clearance;
  }
  data_ = std::move(data);
}

std::vector<AllowedPair> suggested_allowed_pairs(const Cell& cell, int samples) {
  CollisionOptions o = cell.planner.collision;
  o.self_collision = true;
  o.skip_never_touching = true;
  o.sampling = samples;
  const CollisionScene scene(cell, o);
  std::vector<AllowedPair> out;
  for (const AllowedPair& p : scene.allowed_pairs()) {
    const bool declared = std::any_of(cell.planner.collision.allowed.begin(), cell.planner.collision.allowed.end(),
                                      [&](const AllowedCollision& a) { return (a.a == p.a && a.b == p.b) || (a.a == p.b && a.b == p.a); });
    if (!declared && p.reason != "holds the part") out.push_back(p);
  }
  return out;
}

CollisionScene::~CollisionScene() = default;
CollisionScene::CollisionScene(CollisionScene&&) noexcept = default;
const std::vector<AllowedPair>& CollisionScene::allowed_pairs() const { return data_->allowed; }
int CollisionScene::num_checked_pairs() const { return static_cast<int>(data_->pairs.size()); }
int CollisionScene::num_part_pairs() const { return static_cast<int>(data_->part_pairs.size()); }
double CollisionScene::clearance() const { return data_->clearance; }

CoverSummary CollisionScene::cover_summary() const {
  CoverSummary out;
  for (const detail::Body& b : data_->bodies) {
    for (const detail::Geom& g : b.geoms) {
      if (g.cover.empty()) continue;
      ++out.meshes;
      out.hulls += static_cast<int>(g.cover.size());
      out.cached += g.cover_cached ? 1 : 0;
      for (double e : g.cover_excess) out.max_excess = std::max(out.max_excess, e);
      out.triangles += static_cast<long long>(g.mesh.triangles.size());
    }
  }
  return out;
}

CollisionChecker::CollisionChecker(const CollisionScene& scene) : CollisionChecker(scene.data_) {}

CollisionChecker::CollisionChecker(std::shared_ptr<const detail::SceneData> scene)
    : scene_(std::move(scene)), data_(std::make_unique<detail::CheckerData>(*scene_->model)) {
  data_->X_WG.resize(scene_->bodies.size());
  for (std::size_t b = 0; b < scene_->bodies.size(); ++b) data_->X_WG[b].resize(scene_->bodies[b].geoms.size());
}

std::unique_ptr<FeasibilityChecker> CollisionChecker::fork() const {
  auto out = std::unique_ptr<CollisionChecker>(new CollisionChecker(scene_));
  out->data_->exact = data_->exact;
  return out;
}

void CollisionChecker::absorb(const FeasibilityChecker& fork) {
  if (const auto* c = dynamic_cast<const CollisionChecker*>(&fork)) {
    data_->configuration_checks += c->data_->configuration_checks;
    data_->distance_queries += c->data_->distance_queries;
    if (c->exact_) absorb(*c->exact_);
  }
}

FeasibilityChecker& CollisionChecker::verifier() {
  if (!scene_->hulls || data_->exact) return *this;
  if (!exact_) {
    exact_ = std::unique_ptr<CollisionChecker>(new CollisionChecker(scene_));
    exact_->data_->exact = true;
  }
  return *exact_;
}

CollisionChecker::~CollisionChecker() = default;
long long CollisionChecker::configuration_checks() const {
  return data_->configuration_checks + (exact_ ? exact_->configuration_checks() : 0);
}
long long CollisionChecker::distance_queries() const { return data_->distance_queries + (exact_ ? exact_->distance_queries() : 0); }

namespace detail {
namespace {

/// The pairs a check looks at: the scene's, and the carried part's while it is held
/// (less those with an object it may touch).
const std::vector<const Pair*>& active_pairs(const SceneData& s, CheckerData& d, const Holding& h) {
  d.active.clear();
  for (const Pair& p : s.pairs) d.active.push_back(&p);
  if (h.part) {
    for (const Pair& p : s.part_pairs) {
      const std::string& other = s.bodies[static_cast<std::size_t>(p.b)].name;
      if (std::find(h.may_touch.begin(), h.may_touch.end(), other) == h.may_touch.end()) d.active.push_back(&p);
    }
  }
  return d.active;
}

}  // namespace
}  // namespace detail

ContactReport CollisionChecker::check_configuration(const Eigen::VectorXd& q, const Holding& holding) {
  using namespace detail;
  ++data_->configuration_checks;
  update_poses(*scene_, *data_, q);
  const bool tiered = data_->exact && scene_->hulls;
  for (const Pair* p : active_pairs(*scene_, *data_, holding)) {
    const double limit = p->clearance + kContactTolerance;
    const double lb = sphere_bound(*scene_, *data_, *p);
    if (lb > limit) continue;
    // Only whether the pair is within its clearance matters here: the hulls and pieces
    // no nearer than twice the tolerance beyond it are not measured.
    const double known = limit + kContactTolerance;
    if (tiered && cover_bound(*scene_, *data_, *p, lb, known) > limit) continue;
    const double d = pair_distance(*scene_, *data_, *p, true, known);
    if (d <= limit) return contact(*scene_, *p, d, true);
  }
  return ContactReport{};
}

ContactReport CollisionChecker::proximity(const Eigen::VectorXd& q, const Holding& holding) {
  using namespace detail;
  update_poses(*scene_, *data_, q);
  ContactReport best;
  const std::vector<const Pair*>& pairs = active_pairs(*scene_, *data_, holding);
  // Branch and bound: exact distances only where the sphere bound could beat the best.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < pairs.size(); ++i) order.emplace_back(sphere_bound(*scene_, *data_, *pairs[i]), i);
  std::sort(order.begin(), order.end());
  const bool tiered = data_->exact && scene_->hulls;
  for (const auto& [lb, i] : order) {
    if (lb >= best.distance) break;
    if (tiered && cover_bound(*scene_, *data_, *pairs[i], lb) >= best.distance) continue;
    const double d = pair_distance(*scene_, *data_, *pairs[i], true);
    if (d < best.distance) best = contact(*scene_, *pairs[i], d, d <= pairs[i]->clearance + kContactTolerance);
  }
  return best;
}

std::vector<ContactReport> CollisionChecker::colliding_pairs(const Eigen::VectorXd& q, const Holding& holding) {
  using namespace detail;
  update_poses(*scene_, *data_, q);
  std::vector<ContactReport> out;
  for (const Pair* p : active_pairs(*scene_, *data_, holding)) {
    if (sphere_bound(*scene_, *data_, *p) > p->clearance + kContactTolerance) continue;
    const double d = pair_distance(*scene_, *data_, *p, true);
    if (d <= p->clearance + kContactTolerance) out.push_back(contact(*scene_, *p, d, true));
  }
  return out;
}

std::vector<std::string> CollisionChecker::part_contacts(const Eigen::VectorXd& q) {
  using namespace detail;
  std::vector<std::string> out;
  if (scene_->part_body < 0) return out;
  // What the part rests on becomes what it may touch: decided on the exact meshes.
  if (&verifier() != this) return verifier().part_contacts(q);
  update_poses(*scene_, *data_, q);
  for (const Pair& p : scene_->part_pairs) {
    const Body& other = scene_->bodies[static_cast<std::size_t>(p.b)];
    if (other.link >= 0) continue;  // an arm link is never the part's support
    if (sphere_bound(*scene_, *data_, p) > p.clearance + kContactTolerance) continue;
    if (pair_distance(*scene_, *data_, p, true) <= p.clearance + kContactTolerance) out.push_back(other.name);
  }
  return out;
}

MotionReport CollisionChecker::check_path(const std::function<Eigen::VectorXd(double)>& q_of_s,
                                          const Eigen::VectorXd& speed_bound, const Holding& holding,
                                          double approach_resolution) {
  using namespace detail;
  MotionReport report;
  const long long queries0 = data_->distance_queries;
  // The start is a configuration check (containment included).
  const ContactReport start = check_configuration(q_of_s(0.0), holding);
  if (start.collision) {
    report.feasible = false;
    report.s_blocked = 0.0;
    report.contact = start;
    report.queries = static_cast<int>(data_->distance_queries - queries0);
    return report;
  }
  const bool tiered = data_->exact && scene_->hulls;
  // Conservative advancement per pair: pair p, measured at s_p with distance d_p, is
  // safe up to s_p + safe_step(d_p − c). Advance to the earliest horizon and re-measure
  // only the pair that set it, so far pairs are measured once.
  const std::vector<const Pair*> pairs = active_pairs(*scene_, *data_, holding);  // a copy: the end check reuses the scratch
  const std::size_t P = pairs.size();
  std::vector<double> horizon(P, HUGE_VAL);
  std::vector<Approach> nearest(P);
  const auto finish = [&] {
    report.queries = static_cast<int>(data_->distance_queries - queries0);
    for (Approach& a : nearest) {
      if (std::isfinite(a.contact.distance)) report.approaches.push_back(std::move(a));
    }
    return report;
  };
  auto measure = [&](std::size_t i, double s) -> bool {
    const Pair& p = *pairs[i];
    const double c = p.clearance;
    double lb = sphere_bound(*scene_, *data_, p);
    double d = lb;
    // Its approach is recorded (to within approach_resolution) inside its near-miss band,
    // and wherever it could be the motion's closest approach.
    const auto recorded = [&](double bound) {
      return approach_resolution > 0 &&
             (bound < p.band || (std::isfinite(report.contact.distance) && bound < report.contact.distance + approach_resolution));
    };
    bool close = recorded(lb);
    // The capsule bound alone is enough while it allows a step over the rest of the path.
    bool exact = close || lb - c <= kContactTolerance || s + safe_step(*scene_, *data_, p, speed_bound, lb - c) < 1.0;
    if (exact && tiered) {
      // On the meshes, the covers' bound steps the advancement wherever it keeps the pair
      // out of its clearance and its near-miss band; the meshes are measured only there.
      d = lb = cover_bound(*scene_, *data_, p, lb);
      close = recorded(lb);
      exact = close || lb - c <= kContactTolerance;
    }
    if (exact) {
      d = pair_distance(*scene_, *data_, p, false);
      if (d < nearest[i].contact.distance) nearest[i] = {contact(*scene_, p, d, false), s};
      if (d < report.contact.distance) {
        report.contact = contact(*scene_, p, d, false);
        report.s_closest = s;
      }
      if (d - c <= kContactTolerance) {
        report.feasible = false;
        report.s_blocked = s;
        report.contact = contact(*scene_, p, d, true);
        return false;
      }
    }
    // A recorded pair moves at most approach_resolution between its measurements, so
    // its closest approach is at most that closer than the closest measured.
    const double gap = close ? std::min(d - c, approach_resolution) : d - c;
    horizon[i] = s + safe_step(*scene_, *data_, p, speed_bound, gap);
    return true;
  };
  update_poses(*scene_, *data_, q_of_s(0.0));
  for (std::size_t i = 0; i < P; ++i) {
    if (!measure(i, 0.0)) {
      return finish();
    }
  }
  bool proven = false;
  double s_reached = 0.0;
  for (long long iteration = 0; iteration < scene_->max_steps; ++iteration) {
    const auto it = std::min_element(horizon.begin(), horizon.end());
    if (it == horizon.end() || *it >= 1.0) {
      proven = true;
      break;
    }
    s_reached = *it;
    const double s = *it;
    update_poses(*scene_, *data_, q_of_s(s));
    // Re-measure every pair whose horizon is (numerically) this one.
    for (std::size_t i = 0; i < P; ++i) {
      if (horizon[i] <= s) {
        if (!measure(i, s)) {
          return finish();
        }
      }
    }
  }
  if (!proven) {
    // The step bound shrank too far (bodies grazing for the whole motion): not proven
    // free is not free.
    report.feasible = false;
    report.undecided = true;
    report.s_blocked = s_reached;
    return finish();
  }
  // The end point itself (horizons reach 1 without measuring at 1).
  if (approach_resolution > 0) {
    update_poses(*scene_, *data_, q_of_s(1.0));
    for (std::size_t i = 0; i < P; ++i) {
      if (sphere_bound(*scene_, *data_, *pairs[i]) >= pairs[i]->band) continue;
      const double d = pair_distance(*scene_, *data_, *pairs[i], false);
      if (d < nearest[i].contact.distance) nearest[i] = {contact(*scene_, *pairs[i], d, false), 1.0};
    }
  }
  const ContactReport end = check_configuration(q_of_s(1.0), holding);
  if (end.collision) {
    report.feasible = false;
    report.s_blocked = 1.0;
    report.contact = end;
  }
  return finish();
}

}  // namespace cellplan
