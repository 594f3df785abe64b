#include "cellplan/triangle_mesh.h"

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

bool point_inside(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  // Parity of crossings of a ray in a fixed, irrational direction (Möller–Trumbore),
  // which avoids edges and vertices of axis-aligned meshes.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773502691896258, 0.5856855434571508, 0.5687516463843637).normalized();
  int crossings = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d e1 = mesh.vertices[static_cast<std::size_t>(t[1])] - a;
    const Eigen::Vector3d e2 = mesh.vertices[static_cast<std::size_t>(t[2])] - a;
    const Eigen::Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qv = s.cross(e1);
    const double v = dir.dot(qv) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(qv) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

}  // namespace cellplan
