#include "cellplan/convex_cover.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "cellplan/atomic_file.h"
#include "cellplan/fingerprint.h"

namespace cellplan {
namespace {

using Polygon = std::vector<Eigen::Vector3d>;  // convex, counter-clockwise seen from outside

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

/// The mesh the parts come from, with its inside test (ray parity: meaningful where the
/// mesh is closed, a best guess where it is nearly so).
struct Solid {
  const TriangleMesh* mesh = nullptr;
  RayParityIndex index;
  bool closed = false;
};

/// A half-space s·(n·x − c) ≤ 0 of a part's region.
struct HalfSpace {
  Eigen::Vector3d n;
  double c;
  double side;
};

/// A part of the mesh: the convex region R (the cuts so far) and the mesh's surface
/// inside it, clipped; its points are the polygons' vertices and the corners of R that
/// lie inside the solid. Their hull contains the solid's piece S ∩ R: an extreme point of
/// that piece's hull lies on the surface, or is a point of R's boundary inside the solid
/// that no segment of R's faces passes through — a corner of R.
struct Part {
  std::vector<Polygon> polygons;
  std::vector<HalfSpace> region;
  std::vector<Eigen::Vector3d> corners;  ///< of R, inside the solid
  ConvexHull hull;
  double excess = 0.0;
  /// The point of the part nearest to the hull facet farthest from it: the deepest
  /// hollow, where a cut separates what the hull bridges.
  Eigen::Vector3d concavity = Eigen::Vector3d::Zero();
  bool splittable = true;
};

std::vector<Eigen::Vector3d> points_of(const Part& part) {
  std::vector<Eigen::Vector3d> pts = part.corners;
  for (const Polygon& p : part.polygons) pts.insert(pts.end(), p.begin(), p.end());
  return pts;
}

/// The corners of the region (where three of its planes meet, inside the others) that
/// lie inside the solid.
std::vector<Eigen::Vector3d> region_corners(const std::vector<HalfSpace>& region, const Solid& solid) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = region.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix3d A;
        A << region[i].n.transpose(), region[j].n.transpose(), region[k].n.transpose();
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
        if (!lu.isInvertible()) continue;
        const Eigen::Vector3d x = lu.solve(Eigen::Vector3d(region[i].c, region[j].c, region[k].c));
        bool inside = true;
        for (const HalfSpace& h : region) inside = inside && h.side * (h.n.dot(x) - h.c) <= 1e-12;
        if (inside && point_inside(*solid.mesh, solid.index, x)) out.push_back(x);
      }
    }
  }
  return out;
}

/// The point of the triangle abc nearest to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// How far the hull reaches beyond the part: the largest distance from a point of the
/// hull's surface (the centres of its largest facets) to the part — 0 inside the mesh's
/// solid, else the distance to the part's piece of the surface. A hull that bridges a
/// hollow (a tray's inside, the gap of a fork) has a facet far from the part.
void evaluate(Part& part, const Solid& solid) {
  std::vector<HullFacet> facets;
  part.hull = qhull_hull(points_of(part), nullptr, nullptr, &facets);
  constexpr std::size_t kSampledFacets = 48;
  std::sort(facets.begin(), facets.end(), [](const HullFacet& a, const HullFacet& b) { return a.area > b.area; });
  if (facets.size() > kSampledFacets) facets.resize(kSampledFacets);
  part.excess = 0;
  for (const HullFacet& f : facets) {
    if (solid.closed && point_inside(*solid.mesh, solid.index, f.center)) continue;
    double nearest = HUGE_VAL;
    Eigen::Vector3d at = f.center;
    for (std::size_t k = 0; k < part.polygons.size() && nearest > part.excess; ++k) {
      const Polygon& p = part.polygons[k];
      for (std::size_t i = 1; i + 1 < p.size() && nearest > part.excess; ++i) {
        const Eigen::Vector3d x = closest_on_triangle(f.center, p[0], p[i], p[i + 1]);
        const double d = (x - f.center).norm();
        if (d < nearest) {
          nearest = d;
          at = x;
        }
      }
    }
    if (std::isfinite(nearest) && nearest > part.excess) {
      part.excess = nearest;
      part.concavity = at;
    }
  }
}

/// Cuts a part by the plane n·x = c: each side keeps its polygons clipped to it
/// (Sutherland–Hodgman) and the plane in its region. False when a side would hold
/// nothing (no surface and no corner inside the solid).
bool cut(const Part& part, const Solid& solid, const Eigen::Vector3d& n, double c, Part& below, Part& above) {
  for (const Polygon& poly : part.polygons) {
    Polygon lo, hi;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector3d &a = poly[i], &b = poly[(i + 1) % poly.size()];
      const double da = n.dot(a) - c, db = n.dot(b) - c;
      if (da <= 0) lo.push_back(a);
      if (da >= 0) hi.push_back(a);
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        // The same point for the edge's both polygons: computed from the ordered pair.
        const bool swap = lexicographic_less(b, a);
        const Eigen::Vector3d &p = swap ? b : a, &q = swap ? a : b;
        const double dp = swap ? db : da, dq = swap ? da : db;
        const Eigen::Vector3d x = p + (q - p) * (dp / (dp - dq));
        lo.push_back(x);
        hi.push_back(x);
      }
    }
    if (lo.size() >= 3) below.polygons.push_back(std::move(lo));
    if (hi.size() >= 3) above.polygons.push_back(std::move(hi));
  }
  below.region = above.region = part.region;
  below.region.push_back({n, c, 1.0});
  above.region.push_back({n, c, -1.0});
  below.corners = region_corners(below.region, solid);
  above.corners = region_corners(above.region, solid);
  const auto empty = [](const Part& p) { return p.polygons.empty() && p.corners.empty(); };
  return !empty(below) && !empty(above);
}

/// The best of twelve cuts, each across one of the part's principal axes or the frame's
/// axes, through its deepest hollow or the median of its points (the middle of its extent
/// when the median lies at an end): the one whose larger excess is least, evaluated.
/// False when no cut gives two sides.
bool split(const Part& part, const Solid& solid, Part& below, Part& above) {
  const std::vector<Eigen::Vector3d> pts = points_of(part);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::Matrix3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  // The principal axes, the longest first (it wins ties), then the frame's axes (a tray,
  // a bracket: CAD parts are mostly drawn along them).
  const std::vector<Eigen::Vector3d> axes = {principal.col(2).normalized(), principal.col(1).normalized(), principal.col(0).normalized(),
                                             Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  bool found = false;
  double best = HUGE_VAL;
  for (const Eigen::Vector3d& n : axes) {
    std::vector<double> t(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) t[i] = n.dot(pts[i]);
    std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
    const double median = t[t.size() / 2];
    const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
    for (double plane : {n.dot(part.concavity), (median <= *lo || median >= *hi) ? 0.5 * (*lo + *hi) : median}) {
      if (!(plane > *lo && plane < *hi)) continue;
      Part b, a;
      if (!cut(part, solid, n, plane, b, a)) continue;
      evaluate(b, solid);
      evaluate(a, solid);
      const double score = std::max(b.excess, a.excess);
      if (score < best) {
        best = score;
        below = std::move(b);
        above = std::move(a);
        found = true;
      }
    }
  }
  return found;
}

/// Whether the inside test may guide the cuts: at least 99 % of the edges (matched by
/// vertex position) bound two triangles. (Where it errs, only the cover's tightness
/// suffers: what the hulls contain does not depend on it.)
bool nearly_closed(const TriangleMesh& mesh) {
  std::map<std::tuple<double, double, double>, int> id;
  std::vector<int> vid(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    vid[i] = id.emplace(std::make_tuple(v.x(), v.y(), v.z()), static_cast<int>(id.size())).first->second;
  }
  std::map<std::pair<int, int>, int> uses;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = vid[static_cast<std::size_t>(t[k])], b = vid[static_cast<std::size_t>(t[(k + 1) % 3])];
      ++uses[std::minmax(a, b)];
    }
  }
  std::size_t twice = 0;
  for (const auto& [edge, n] : uses) twice += n == 2 ? 1 : 0;
  return !uses.empty() && static_cast<double>(twice) >= 0.99 * static_cast<double>(uses.size());
}

/// The mesh's connected shells (triangles sharing a vertex position), as polygons.
std::vector<std::vector<Polygon>> shells(const TriangleMesh& mesh) {
  std::map<std::tuple<double, double, double>, int> id;
  std::vector<int> vid(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    vid[i] = id.emplace(std::make_tuple(v.x(), v.y(), v.z()), static_cast<int>(id.size())).first->second;
  }
  std::vector<int> parent(id.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      const int a = find(vid[static_cast<std::size_t>(t[0])]), b = find(vid[static_cast<std::size_t>(t[k])]);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::map<int, std::size_t> shell_of;
  std::vector<std::vector<Polygon>> out;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int root = find(vid[static_cast<std::size_t>(t[0])]);
    const auto it = shell_of.emplace(root, out.size()).first;
    if (it->second == out.size()) out.emplace_back();
    out[it->second].push_back({mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                               mesh.vertices[static_cast<std::size_t>(t[2])]});
  }
  return out;
}

}  // namespace

namespace {

/// One run of qhull (reentrant) on 3-D points, its messages to /dev/null, its memory
/// freed when the run goes out of scope.
class QhullRun {
 public:
  explicit QhullRun(const std::vector<Eigen::Vector3d>& points) {
    coords_.reserve(3 * points.size());
    for (const auto& p : points) coords_.insert(coords_.end(), {p.x(), p.y(), p.z()});
    quiet_ = std::fopen("/dev/null", "w");
    qh_zero(&qh_, quiet_);
    char command[] = "qhull";
    ok_ = qh_new_qhull(&qh_, 3, static_cast<int>(points.size()), coords_.data(), False, command, nullptr, quiet_) == 0;
  }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (quiet_) std::fclose(quiet_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  bool ok() const { return ok_; }
  qhT* qh() { return &qh_; }
  /// The input index of each of a facet's vertices.
  std::vector<int> facet_points(facetT* facet) {
    std::vector<int> ids;
    qhT* qh = &qh_;
    vertexT *vertex, **vertexp;
    FOREACHvertex_(facet->vertices) { ids.push_back(qh_pointid(qh, vertex->point)); }
    return ids;
  }

 private:
  std::vector<coordT> coords_;
  FILE* quiet_ = nullptr;
  qhT qh_;
  bool ok_ = false;
};

}  // namespace

ConvexHull qhull_hull(const std::vector<Eigen::Vector3d>& points, double* volume, double* area,
                      std::vector<HullFacet>* facets) {
  std::vector<Eigen::Vector3d> u = points;
  std::sort(u.begin(), u.end(), lexicographic_less);
  u.erase(std::unique(u.begin(), u.end()), u.end());
  if (volume) *volume = 0;
  if (area) *area = 0;
  ConvexHull out;
  if (u.size() >= 4) {
    QhullRun run(u);
    if (run.ok()) {
      qhT* qh = run.qh();
      vertexT* vertex;
      FORALLvertices { out.vertices.push_back(u[static_cast<std::size_t>(qh_pointid(qh, vertex->point))]); }
      std::sort(out.vertices.begin(), out.vertices.end(), lexicographic_less);  // qhull's order varies
      qh_getarea(qh, qh->facet_list);
      if (volume) *volume = qh->totvol;
      if (area) *area = qh->totarea;
      facetT* facet;
      FORALLfacets {
        if (!facets) break;
        HullFacet f;
        const std::vector<int> ids = run.facet_points(facet);
        for (int i : ids) f.center += u[static_cast<std::size_t>(i)];
        if (!ids.empty()) f.center /= static_cast<double>(ids.size());
        f.area = facet->f.area;
        facets->push_back(f);
      }
      return out;
    }
  }
  out.vertices = std::move(u);  // few, flat or degenerate: the points span their own hull
  return out;
}

void add_adjacency(ConvexHull& hull) {
  hull.neighbors.clear();
  if (hull.vertices.size() < 4) return;
  QhullRun run(hull.vertices);
  // Every input point must be a vertex of the hull (the cover's hulls are): a point qhull
  // left inside could never be reached by the climb, so the scan stays.
  if (!run.ok() || run.qh()->num_vertices != static_cast<int>(hull.vertices.size())) return;
  std::vector<std::set<int>> adjacent(hull.vertices.size());
  qhT* qh = run.qh();
  facetT* facet;
  FORALLfacets {
    const std::vector<int> ids = run.facet_points(facet);
    for (int a : ids) {
      for (int b : ids) {
        if (a != b) adjacent[static_cast<std::size_t>(a)].insert(b);
      }
    }
  }
  hull.neighbors.resize(hull.vertices.size());
  for (std::size_t i = 0; i < adjacent.size(); ++i) hull.neighbors[i].assign(adjacent[i].begin(), adjacent[i].end());
}

std::vector<Eigen::Vector4d> hull_planes(const ConvexHull& hull) {
  std::vector<Eigen::Vector4d> out;
  if (hull.vertices.size() < 4) return out;
  QhullRun run(hull.vertices);
  if (!run.ok()) return out;
  qhT* qh = run.qh();
  facetT* facet;
  FORALLfacets { out.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], facet->offset); }
  return out;
}

ConvexCover convex_cover(const TriangleMesh& mesh, const ConvexCoverOptions& options) {
  ConvexCover cover;
  if (mesh.empty()) return cover;
  Solid solid;
  solid.mesh = &mesh;
  solid.closed = nearly_closed(mesh);
  solid.index = make_ray_parity_index(mesh);
  std::vector<std::vector<Polygon>> groups = shells(mesh);
  const std::size_t cap = static_cast<std::size_t>(std::max(1, options.max_hulls));
  if (groups.size() > cap) {
    // More shells than hulls: neighbours along the x axis share a hull.
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.front()[0].x() < b.front()[0].x(); });
    std::vector<std::vector<Polygon>> merged(cap);
    for (std::size_t i = 0; i < groups.size(); ++i) {
      auto& into = merged[i * cap / groups.size()];
      into.insert(into.end(), groups[i].begin(), groups[i].end());
    }
    groups = std::move(merged);
  }
  std::vector<Part> parts;
  for (auto& g : groups) {
    Part p;
    p.polygons = std::move(g);
    evaluate(p, solid);
    parts.push_back(std::move(p));
  }
  while (parts.size() < cap) {
    std::size_t worst = parts.size();
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].splittable && parts[i].excess > options.max_excess && (worst == parts.size() || parts[i].excess > parts[worst].excess)) worst = i;
    }
    if (worst == parts.size()) break;
    Part below, above;
    if (!split(parts[worst], solid, below, above)) {
      parts[worst].splittable = false;
      continue;
    }
    parts[worst] = std::move(below);
    parts.push_back(std::move(above));
  }
  for (Part& p : parts) {
    cover.hulls.push_back(std::move(p.hull));
    cover.excess.push_back(p.excess);
    add_adjacency(cover.hulls.back());  // cached with the hull: qhull again at each load was half of it
  }
  return cover;
}

namespace {

constexpr char kCacheMagic[] = "cellplan-hulls-3";

std::string cover_key(const TriangleMesh& mesh, const ConvexCoverOptions& options) {
  std::string bytes(kCacheMagic);
  const auto add = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  add(&options.max_excess, sizeof options.max_excess);
  add(&options.max_hulls, sizeof options.max_hulls);
  for (const auto& v : mesh.vertices) add(v.data(), 3 * sizeof(double));
  for (const auto& t : mesh.triangles) add(t.data(), 3 * sizeof(int));
  return fnv1a_hex(bytes);
}

bool read_cover(const std::string& path, std::size_t vertices, std::size_t triangles, ConvexCover& cover) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string magic(sizeof kCacheMagic - 1, '\0');
  std::uint64_t nv = 0, nt = 0, nh = 0;
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  in.read(reinterpret_cast<char*>(&nv), sizeof nv);
  in.read(reinterpret_cast<char*>(&nt), sizeof nt);
  in.read(reinterpret_cast<char*>(&nh), sizeof nh);
  if (!in || magic != kCacheMagic || nv != vertices || nt != triangles || nh > 100000) return false;
  ConvexCover c;
  for (std::uint64_t h = 0; h < nh; ++h) {
    std::uint64_t n = 0;
    double excess = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    in.read(reinterpret_cast<char*>(&excess), sizeof excess);
    if (!in || n > vertices + 3 * triangles) return false;
    ConvexHull hull;
    hull.vertices.resize(n);
    for (auto& v : hull.vertices) in.read(reinterpret_cast<char*>(v.data()), 3 * sizeof(double));
    std::uint64_t lists = 0;  // the vertices' neighbours: none, or one list per vertex
    in.read(reinterpret_cast<char*>(&lists), sizeof lists);
    if (!in || (lists != 0 && lists != n)) return false;
    hull.neighbors.resize(lists);
    for (std::vector<int>& list : hull.neighbors) {
      std::uint32_t m = 0;
      in.read(reinterpret_cast<char*>(&m), sizeof m);
      if (!in || m >= n) return false;
      list.resize(m);
      for (int& j : list) {
        std::uint32_t id = 0;
        in.read(reinterpret_cast<char*>(&id), sizeof id);
        if (!in || id >= n) return false;
        j = static_cast<int>(id);
      }
    }
    c.hulls.push_back(std::move(hull));
    c.excess.push_back(excess);
  }
  if (in.peek() != std::char_traits<char>::eof()) return false;
  cover = std::move(c);
  cover.from_cache = true;
  return true;
}

std::string cover_bytes(const ConvexCover& cover, std::size_t vertices, std::size_t triangles) {
  std::string out(kCacheMagic);
  const auto add = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const std::uint64_t nv = vertices, nt = triangles, nh = cover.hulls.size();
  add(&nv, sizeof nv);
  add(&nt, sizeof nt);
  add(&nh, sizeof nh);
  for (std::size_t h = 0; h < cover.hulls.size(); ++h) {
    const std::uint64_t n = cover.hulls[h].vertices.size();
    add(&n, sizeof n);
    add(&cover.excess[h], sizeof(double));
    for (const auto& v : cover.hulls[h].vertices) add(v.data(), 3 * sizeof(double));
    const std::uint64_t lists = cover.hulls[h].neighbors.size();
    add(&lists, sizeof lists);
    for (const std::vector<int>& list : cover.hulls[h].neighbors) {
      const std::uint32_t m = static_cast<std::uint32_t>(list.size());
      add(&m, sizeof m);
      for (int j : list) {
        const std::uint32_t id = static_cast<std::uint32_t>(j);
        add(&id, sizeof id);
      }
    }
  }
  return out;
}

}  // namespace

ConvexCover cached_convex_cover(const TriangleMesh& mesh, const ConvexCoverOptions& options, const std::string& cache_dir) {
  if (cache_dir.empty() || mesh.empty()) return convex_cover(mesh, options);
  const std::string folder = cache_dir + "/hulls";
  const std::string path = folder + "/" + cover_key(mesh, options) + ".bin";
  ConvexCover cover;
  if (read_cover(path, mesh.vertices.size(), mesh.triangles.size(), cover)) return cover;
  cover = convex_cover(mesh, options);
  try {
    if (!make_folders(folder)) return cover;
    write_file_atomically(path, cover_bytes(cover, mesh.vertices.size(), mesh.triangles.size()), "hull cache");
  } catch (const std::exception&) {
    // A cache that cannot be written costs time, never correctness.
  }
  return cover;
}

}  // namespace cellplan
