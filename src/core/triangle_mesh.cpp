#include "cellplan/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace cellplan {

double TriangleMesh::radius() const {
  double r = 0;
  for (const Eigen::Vector3d& v : vertices) r = std::max(r, v.norm());
  return r;
}

namespace {

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

TriangleMesh cylinder_mesh(double radius, double length, int sides) {
  TriangleMesh m;
  const double R = radius / std::cos(M_PI / sides);  // circumscribed polygon
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * M_PI * i / sides;
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), -length / 2);
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), length / 2);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -length / 2);
  m.vertices.emplace_back(0, 0, length / 2);
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * i + 1);
    m.triangles.emplace_back(2 * j, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(bottom, 2 * j, 2 * i);
    m.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

TriangleMesh sphere_mesh(double radius, int subdivisions) {
  // Icosphere on the unit sphere, then scaled so every face lies outside the sphere.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.emplace_back(tri[0], a, c);
      g.emplace_back(tri[1], b, a);
      g.emplace_back(tri[2], c, b);
      g.emplace_back(a, b, c);
    }
    f = std::move(g);
  }
  double inradius = 1.0;
  for (const auto& tri : f) {
    const Eigen::Vector3d& a = v[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d n = (v[static_cast<std::size_t>(tri[1])] - a).cross(v[static_cast<std::size_t>(tri[2])] - a).normalized();
    inradius = std::min(inradius, std::abs(n.dot(a)));
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices.push_back(p * (radius / inradius));
  m.triangles = f;
  return m;
}

}  // namespace

TriangleMesh geometry_mesh(const Geometry& g) {
  switch (g.shape) {
    case Geometry::Shape::kBox: return box_mesh(g.box_size);
    case Geometry::Shape::kCylinder: return cylinder_mesh(g.radius, g.length, 24);
    case Geometry::Shape::kSphere: return sphere_mesh(g.radius, 2);
    case Geometry::Shape::kMesh: {
      TriangleMesh m = g.mesh ? *g.mesh : TriangleMesh{};
      for (auto& p : m.vertices) p = p.cwiseProduct(g.mesh_scale);
      return m;
    }
  }
  return {};
}

namespace {

// A fixed, irrational ray direction avoids edges and vertices of axis-aligned meshes;
// e1, e2 span the plane normal to it.
const Eigen::Vector3d kRay = Eigen::Vector3d(0.5773502691896258, 0.5856855434571508, 0.5687516463843637).normalized();
const Eigen::Vector3d kE1 = kRay.cross(Eigen::Vector3d::UnitZ()).normalized();
const Eigen::Vector3d kE2 = kRay.cross(kE1);

/// Does the ray p + t·kRay, t > 0, cross triangle t (Möller–Trumbore)?
bool crosses(const TriangleMesh& mesh, const Eigen::Vector3i& t, const Eigen::Vector3d& p) {
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  const Eigen::Vector3d e1 = mesh.vertices[static_cast<std::size_t>(t[1])] - a;
  const Eigen::Vector3d e2 = mesh.vertices[static_cast<std::size_t>(t[2])] - a;
  const Eigen::Vector3d h = kRay.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-15) return false;
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = kRay.dot(qv) / det;
  if (v < 0 || u + v > 1) return false;
  return e2.dot(qv) / det > 0;
}

}  // namespace

bool point_inside(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  int crossings = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) crossings += crosses(mesh, t, p) ? 1 : 0;
  return crossings % 2 == 1;
}

RayParityIndex make_ray_parity_index(const TriangleMesh& mesh) {
  RayParityIndex ix;
  if (mesh.triangles.empty()) return ix;
  ix.lo = ix.hi = mesh.vertices.front();
  Eigen::Vector2d lo(HUGE_VAL, HUGE_VAL), hi(-HUGE_VAL, -HUGE_VAL);
  std::vector<Eigen::Vector2d> q(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    ix.lo = ix.lo.cwiseMin(v);
    ix.hi = ix.hi.cwiseMax(v);
    q[i] = Eigen::Vector2d(kE1.dot(v), kE2.dot(v));
    lo = lo.cwiseMin(q[i]);
    hi = hi.cwiseMax(q[i]);
  }
  // About two triangles per cell, at most 1024 × 1024 cells.
  const double n = static_cast<double>(mesh.triangles.size());
  const Eigen::Vector2d size = (hi - lo).cwiseMax(1e-12);
  const double target = std::sqrt(size.x() * size.y() / std::max(1.0, n / 2));
  ix.cell = std::max({target, size.x() / 1024, size.y() / 1024, 1e-12});
  ix.origin = lo;
  ix.cols = std::max(1, static_cast<int>(std::ceil(size.x() / ix.cell)));
  ix.rows = std::max(1, static_cast<int>(std::ceil(size.y() / ix.cell)));
  auto range = [&](const Eigen::Vector3i& t, int& c0, int& c1, int& r0, int& r1) {
    Eigen::Vector2d a = q[static_cast<std::size_t>(t[0])], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(q[static_cast<std::size_t>(t[k])]);
      b = b.cwiseMax(q[static_cast<std::size_t>(t[k])]);
    }
    c0 = std::clamp(static_cast<int>((a.x() - lo.x()) / ix.cell), 0, ix.cols - 1);
    c1 = std::clamp(static_cast<int>((b.x() - lo.x()) / ix.cell), 0, ix.cols - 1);
    r0 = std::clamp(static_cast<int>((a.y() - lo.y()) / ix.cell), 0, ix.rows - 1);
    r1 = std::clamp(static_cast<int>((b.y() - lo.y()) / ix.cell), 0, ix.rows - 1);
  };
  const auto cells = static_cast<std::size_t>(ix.cols) * static_cast<std::size_t>(ix.rows);
  std::vector<int> count(cells + 1, 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    int c0, c1, r0, r1;
    range(t, c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) ++count[static_cast<std::size_t>(r) * static_cast<std::size_t>(ix.cols) + static_cast<std::size_t>(c)];
    }
  }
  ix.begin.assign(cells + 1, 0);
  for (std::size_t i = 0; i < cells; ++i) ix.begin[i + 1] = ix.begin[i] + count[i];
  ix.triangles.assign(static_cast<std::size_t>(ix.begin.back()), 0);
  std::vector<int> fill(ix.begin.begin(), ix.begin.end() - 1);
  for (std::size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    int c0, c1, r0, r1;
    range(mesh.triangles[ti], c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        ix.triangles[static_cast<std::size_t>(fill[static_cast<std::size_t>(r) * static_cast<std::size_t>(ix.cols) + static_cast<std::size_t>(c)]++)] =
            static_cast<int>(ti);
      }
    }
  }
  return ix;
}

bool point_inside(const TriangleMesh& mesh, const RayParityIndex& ix, const Eigen::Vector3d& p) {
  if (ix.cols == 0) return false;
  if ((p.array() < ix.lo.array()).any() || (p.array() > ix.hi.array()).any()) return false;  // outside the box
  const int c = static_cast<int>(std::floor((kE1.dot(p) - ix.origin.x()) / ix.cell));
  const int r = static_cast<int>(std::floor((kE2.dot(p) - ix.origin.y()) / ix.cell));
  if (c < 0 || r < 0 || c >= ix.cols || r >= ix.rows) return false;
  const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(ix.cols) + static_cast<std::size_t>(c);
  int crossings = 0;
  for (int k = ix.begin[cell]; k < ix.begin[cell + 1]; ++k) {
    crossings += crosses(mesh, mesh.triangles[static_cast<std::size_t>(ix.triangles[static_cast<std::size_t>(k)])], p) ? 1 : 0;
  }
  return crossings % 2 == 1;
}

}  // namespace cellplan
