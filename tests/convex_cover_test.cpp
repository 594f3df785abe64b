// The convex covers the search measures meshes on (convex_cover.h): they contain their
// mesh — every vertex, and every point inside a closed shell — so what is free on them
// is free on the mesh; the disk cache never returns a stale cover.
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <map>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/convex_cover.h"
#include "cellplan/error.h"
#include "cellplan/holding.h"
#include "cellplan/mesh_loader.h"
#include "cellplan/pipeline.h"
#include "cellplan/random.h"
#include "test_support.h"

namespace cellplan {
namespace {

using namespace cellplan::testing;

const std::string kKr6Meshes = "tests/data/robots/kuka_kr6_support/meshes/";

/// How far p lies outside the hull: the largest signed distance to its facet planes
/// (qhull's, of the hull's own vertices: not the cover's computation); for a flat hull,
/// GJK's upper bound of the distance.
double outside(const ConvexHull& hull, const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& p) {
  if (planes.empty()) {
    return convex_distance(hull, Eigen::Isometry3d::Identity(), ConvexHull{{p}, {}}, Eigen::Isometry3d::Identity()).upper;
  }
  double worst = -HUGE_VAL;
  for (const Eigen::Vector4d& f : planes) worst = std::max(worst, f.head<3>().dot(p) + f[3]);
  return worst;
}

/// A cover with each hull's planes, for the containment tests.
struct Planes {
  explicit Planes(const ConvexCover& c) : cover(c) {
    for (const ConvexHull& h : c.hulls) planes.push_back(hull_planes(h));
  }
  const ConvexCover& cover;
  std::vector<std::vector<Eigen::Vector4d>> planes;
};

bool covered(const Planes& c, const Eigen::Vector3d& p, double tolerance) {
  for (std::size_t h = 0; h < c.cover.hulls.size(); ++h) {
    if (outside(c.cover.hulls[h], c.planes[h], p) <= tolerance) return true;
  }
  return false;
}
bool covered(const ConvexCover& cover, const Eigen::Vector3d& p, double tolerance) { return covered(Planes(cover), p, tolerance); }

/// A closed U (three boxes welded into one concave shell, no shared interior faces): the
/// simplest mesh whose hull is far larger than itself.
TriangleMesh u_shape() {
  // The outline in x–z, extruded along y by 0.1: legs 0.05 wide, 0.3 high, 0.3 apart.
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {0.4, 0}, {0.4, 0.3}, {0.35, 0.3}, {0.35, 0.05},
                                                {0.05, 0.05}, {0.05, 0.3}, {0, 0.3}};
  TriangleMesh m;
  const int n = static_cast<int>(outline.size());
  for (double y : {0.0, 0.1}) {
    for (const auto& p : outline) m.vertices.emplace_back(p.x(), y, p.y());
  }
  // Side walls.
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, n + j, j);  // outward: the outline runs counter-clockwise in x–z
    m.triangles.emplace_back(i, n + i, n + j);
  }
  // End caps: the U as three rectangles' worth of triangles (a fan from a reflex-free split).
  const std::vector<Eigen::Vector3i> cap = {{0, 1, 4}, {0, 4, 5}, {1, 2, 3}, {1, 3, 4}, {0, 5, 6}, {0, 6, 7}};
  for (const auto& t : cap) {
    m.triangles.emplace_back(t[0], t[1], t[2]);  // −y at y = 0
    m.triangles.emplace_back(n + t[0], n + t[2], n + t[1]);
  }
  return m;
}

TEST(ConvexCover, AConcaveShellIsCutUntilItsHullsFitAndStillContainItAll) {
  const TriangleMesh m = u_shape();
  const ConvexCover one = convex_cover(m, {1.0, 32});  // no cut wanted: one hull
  ASSERT_EQ(one.hulls.size(), 1u);
  EXPECT_GT(one.excess[0], 0.005);  // the U's hull is mostly air
  const ConvexCover cover = convex_cover(m, {0.005, 32});
  EXPECT_GT(cover.hulls.size(), 1u);
  EXPECT_LE(cover.hulls.size(), 32u);
  for (double e : cover.excess) EXPECT_LE(e, 0.005 + 1e-12);
  const Planes planes(cover);
  for (const auto& v : m.vertices) EXPECT_TRUE(covered(planes, v, 1e-9)) << v.transpose();
  // Inside the solid (by the mesh's own ray-parity test): inside a hull; in the U's gap
  // (outside the solid, inside its hull): outside every hull once cut.
  Rng rng(7);
  int inside = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d p(rng.uniform(0, 0.4), rng.uniform(0, 0.1), rng.uniform(0, 0.3));
    if (point_inside(m, p)) {
      ++inside;
      EXPECT_TRUE(covered(planes, p, 1e-9)) << p.transpose();
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_FALSE(covered(planes, Eigen::Vector3d(0.2, 0.05, 0.2), 0.01));
}

TEST(ConvexCover, APublishedLinkMeshLiesInItsHullsVertexByVertexAndInside) {
  for (const std::string file : {"kr6r900sixx/collision/link_2.stl", "kr6_agilus/collision/link_3.stl",
                                 "kr6_agilus/collision/base_link.stl"}) {
    const auto mesh = load_mesh(source_path(kKr6Meshes + file));
    ASSERT_GT(mesh->triangles.size(), 1000u) << file;
    const ConvexCover cover = convex_cover(*mesh);
    ASSERT_FALSE(cover.hulls.empty());
    EXPECT_LE(cover.hulls.size(), 32u);
    std::size_t hull_vertices = 0;
    for (const ConvexHull& h : cover.hulls) hull_vertices += h.vertices.size();
    EXPECT_LT(hull_vertices, mesh->vertices.size()) << file << ": hulls should be smaller than the mesh";
    const Planes planes(cover);
    for (const auto& v : mesh->vertices) ASSERT_TRUE(covered(planes, v, 1e-9)) << file << ": " << v.transpose();
    // Points just inside the surface (a triangle's centroid moved inward by 0.1 mm).
    const RayParityIndex index = make_ray_parity_index(*mesh);
    int tested = 0;
    for (std::size_t t = 0; t < mesh->triangles.size(); t += 37) {
      const Eigen::Vector3i& tri = mesh->triangles[t];
      const Eigen::Vector3d a = mesh->vertices[static_cast<std::size_t>(tri[0])], b = mesh->vertices[static_cast<std::size_t>(tri[1])],
                            c = mesh->vertices[static_cast<std::size_t>(tri[2])];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-12) continue;
      const Eigen::Vector3d p = (a + b + c) / 3.0 - 1e-4 * n.normalized();
      if (!point_inside(*mesh, index, p)) continue;
      ++tested;
      EXPECT_TRUE(covered(planes, p, 1e-9)) << file << ": " << p.transpose();
    }
    EXPECT_GT(tested, 10) << file;
  }
}

TEST(ConvexCover, TheDiskCacheReturnsTheSameCoverAndNeverAStaleOne) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("cellplan_hulls_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  TriangleMesh m = u_shape();
  const ConvexCover fresh = cached_convex_cover(m, {}, dir.string());
  EXPECT_FALSE(fresh.from_cache);
  const ConvexCover again = cached_convex_cover(m, {}, dir.string());
  EXPECT_TRUE(again.from_cache);
  ASSERT_EQ(again.hulls.size(), fresh.hulls.size());
  for (std::size_t h = 0; h < fresh.hulls.size(); ++h) {
    EXPECT_EQ(again.hulls[h].vertices, fresh.hulls[h].vertices);  // bit for bit
    EXPECT_EQ(again.hulls[h].neighbors, fresh.hulls[h].neighbors);  // GJK's climb, cached with it
    if (fresh.hulls[h].vertices.size() >= 4) {
      EXPECT_EQ(fresh.hulls[h].neighbors.size(), fresh.hulls[h].vertices.size());
    }
    EXPECT_EQ(again.excess[h], fresh.excess[h]);
  }
  // Another option is another key.
  EXPECT_FALSE(cached_convex_cover(m, {0.002, 32}, dir.string()).from_cache);
  // A mesh changed in one vertex: computed anew, and it covers the moved vertex.
  m.vertices[2].z() += 0.05;
  const ConvexCover moved = cached_convex_cover(m, {}, dir.string());
  EXPECT_FALSE(moved.from_cache);
  EXPECT_TRUE(covered(moved, m.vertices[2], 1e-9));
  EXPECT_FALSE(covered(fresh, m.vertices[2], 1e-3));
  // A damaged file is not read.
  for (const auto& f : std::filesystem::directory_iterator(dir / "hulls")) {
    std::ofstream(f.path(), std::ios::trunc) << "cellplan-hulls-2 damaged";
  }
  EXPECT_FALSE(cached_convex_cover(m, {}, dir.string()).from_cache);
  EXPECT_TRUE(cached_convex_cover(m, {}, dir.string()).from_cache);  // rewritten
  std::filesystem::remove_all(dir);
}

TEST(ConvexCover, FlatAndTinyPointSetsAreTheirOwnHull) {
  const ConvexHull square = qhull_hull({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}});
  EXPECT_EQ(square.vertices.size(), 5u);  // qhull cannot: all distinct points kept
  double volume = -1, area = -1;
  const ConvexHull cube = qhull_hull({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                      {0.5, 0.5, 0.5}},
                                     &volume, &area);
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_NEAR(volume, 1.0, 1e-12);
  EXPECT_NEAR(area, 6.0, 1e-12);
}

/// The KR 6 R900 as published: the search on hulls, the exact meshes beside it.
class PublishedMeshes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell_ = new Cell(load_cell(source_path("tests/data/robots/cells/kr6r900_xacro_pick_place.yaml")));
  }
  static void TearDownTestSuite() {
    delete cell_;
    cell_ = nullptr;
  }
  static Cell* cell_;
};
Cell* PublishedMeshes::cell_ = nullptr;

Eigen::VectorXd random_configuration(const PlanningGroup& g, Rng& rng) {
  Eigen::VectorXd q(g.dof());
  for (int a = 0; a < g.dof(); ++a) q[a] = rng.uniform(std::max(g.limits.lower()[a], -M_PI), std::min(g.limits.upper()[a], M_PI));
  return q;
}

TEST_F(PublishedMeshes, DistancesOnTheHullsNeverExceedTheMeshesAndFreeMotionsAreFreeOnTheMeshes) {
  const CollisionScene scene(*cell_);
  const CoverSummary summary = scene.cover_summary();
  EXPECT_GE(summary.meshes, 6);  // every link's mesh but the convex ones
  EXPECT_LE(summary.hulls, summary.meshes * cell_->planner.collision.max_hulls);
  CollisionChecker search(scene);
  FeasibilityChecker& exact = search.verifier();  // the meshes, the covers as a first bound
  ASSERT_NE(&exact, static_cast<FeasibilityChecker*>(&search));
  // The reference: a scene on the meshes alone (FCL's BVH distances, no covers).
  CollisionOptions on_meshes = cell_->planner.collision;
  on_meshes.geometry = CollisionGeometry::kMesh;
  const CollisionScene mesh_scene(*cell_, on_meshes);
  ASSERT_EQ(mesh_scene.cover_summary().meshes, 0);
  CollisionChecker mesh(mesh_scene);
#ifdef CELLPLAN_SANITIZED
  const int motions = 6, samples = 40;  // the instrumented build is ~10x slower on FCL's meshes
#else
  const int motions = 24, samples = 100;
#endif
  Rng rng(11);
  int free_motions = 0, blocked_on_hulls_only = 0;
  for (int i = 0; i < motions; ++i) {
    const Eigen::VectorXd qa = random_configuration(cell_->group, rng);
    const Eigen::VectorXd qb = qa + 0.6 * (random_configuration(cell_->group, rng) - qa);
    const ContactReport on_hulls = search.proximity(qa), on_mesh = mesh.proximity(qa);
    EXPECT_LE(on_hulls.distance, on_mesh.distance + 1e-9) << i;
    EXPECT_NEAR(exact.proximity(qa).distance, on_mesh.distance, 1e-9) << i;  // the verifier's is the meshes'
    EXPECT_EQ(exact.check_configuration(qa).collision, mesh.check_configuration(qa).collision) << i;
    const MotionReport motion = search.check_motion(qa, qb);
    const MotionReport motion_exact = exact.check_motion(qa, qb);
    if (!motion.feasible) {
      blocked_on_hulls_only += motion_exact.feasible ? 1 : 0;
      continue;
    }
    ++free_motions;
    EXPECT_TRUE(motion_exact.feasible) << i;
    // Free on the hulls: free on the meshes, densely sampled, by FCL's exact distances.
    for (int k = 0; k <= samples; ++k) {
      const Eigen::VectorXd q = qa + (static_cast<double>(k) / samples) * (qb - qa);
      ASSERT_FALSE(mesh.check_configuration(q).collision) << i << " at s = " << static_cast<double>(k) / samples;
    }
  }
  EXPECT_GT(free_motions, motions / 4);
  // The hulls are close: few motions free on the meshes are blocked on them.
  EXPECT_LE(blocked_on_hulls_only, free_motions);
}

TEST_F(PublishedMeshes, AMeshDistanceStartedFromTheLastNearestTrianglesIsTheColdOneBitForBit) {
  // FCL's traversal starts from the triangles nearest at the pair's last query; the
  // distance must be what a checker that never measured before finds, to the bit (the
  // plans are the same on any number of threads, whose checkers have other histories).
  CollisionOptions on_meshes = cell_->planner.collision;
  on_meshes.geometry = CollisionGeometry::kMesh;
  const CollisionScene scene(*cell_, on_meshes);
  CollisionChecker warm(scene);
  Rng rng(5);
  const Eigen::VectorXd qa = random_configuration(cell_->group, rng);
  const Eigen::VectorXd qb = qa + 0.5 * (random_configuration(cell_->group, rng) - qa);
  int measured = 0;
  for (int k = 0; k <= 20; ++k) {
    const Eigen::VectorXd q = qa + (k / 20.0) * (qb - qa);
    const ContactReport w = warm.proximity(q);
    CollisionChecker cold(scene);
    const ContactReport c = cold.proximity(q);
    EXPECT_EQ(w.distance, c.distance) << k;
    EXPECT_EQ(w.body_a + "/" + w.body_b, c.body_a + "/" + c.body_b) << k;
    measured += std::isfinite(w.distance) ? 1 : 0;
  }
  EXPECT_EQ(measured, 21);
}

TEST_F(PublishedMeshes, ThePairSamplingDecidesAsMeasuringEverySampleOnTheMeshesWould) {
  // The sampling decides most pairs on the capsules and covers and tests the meshes only
  // where those cannot tell, until the pair is decided. The reference measures every
  // sample on the meshes alone (the same seeded configurations, no pair left out).
  CollisionOptions o = cell_->planner.collision;
  o.self_collision = true;
  o.skip_never_touching = true;
  o.sampling = 60;
  const CollisionScene scene(*cell_, o);
  CollisionOptions ref = o;
  ref.sampling = 0;
  ref.geometry = CollisionGeometry::kMesh;
  const CollisionScene all(*cell_, ref);
  CollisionChecker mesh(all);
  std::set<std::string> links;
  for (const Link& l : cell_->robot.links) {
    if (!l.collision.empty()) links.insert(l.name);
  }
  std::map<std::pair<std::string, std::string>, int> touches;
  Rng rng(derive_seed(cell_->planner.seed, seed_stream::kPairSampling));
  const PlanningGroup& g = cell_->group;
  for (int k = 0; k < o.sampling; ++k) {
    Eigen::VectorXd q(g.dof());
    for (int a = 0; a < g.dof(); ++a) {
      q[a] = rng.uniform(std::isfinite(g.limits.lower()[a]) ? g.limits.lower()[a] : -M_PI,
                         std::isfinite(g.limits.upper()[a]) ? g.limits.upper()[a] : M_PI);
    }
    for (const ContactReport& c : mesh.colliding_pairs(q, Holding{})) {
      if (links.count(c.body_a) && links.count(c.body_b)) ++touches[std::minmax(c.body_a, c.body_b)];
    }
  }
  std::map<std::pair<std::string, std::string>, std::string> allowed;
  for (const AllowedPair& p : scene.allowed_pairs()) allowed[std::minmax(p.a, p.b)] = p.reason;
  int never = 0, checked = 0;
  for (auto a = links.begin(); a != links.end(); ++a) {
    for (auto b = std::next(a); b != links.end(); ++b) {
      const auto key = std::minmax(*a, *b);
      const int n = touches.count(key) ? touches.at(key) : 0;
      const std::string reason = allowed.count(key) ? allowed.at(key) : "checked";
      if (reason == "always in contact (sampled)") {
        EXPECT_EQ(n, o.sampling) << key.first << "/" << key.second;
      } else if (reason == "never in contact (sampled)") {
        ++never;
        EXPECT_EQ(n, 0) << key.first << "/" << key.second;
      } else if (reason == "checked") {  // not adjacent, declared or from the SRDF
        ++checked;
        EXPECT_GT(n, 0) << key.first << "/" << key.second << " is checked but never touched";
        EXPECT_LT(n, o.sampling) << key.first << "/" << key.second << " is checked but always touched";
      }
    }
  }
  EXPECT_GT(never, 0);  // the sampling left pairs out on this arm ...
  EXPECT_GT(checked, 0);  // ... and kept others
}

TEST_F(PublishedMeshes, TheCellPlansOnHullsAndItsVerdictIsMeasuredOnTheMeshes) {
  Cell cell = *cell_;
  const Plan plan = plan_with_checks(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  EXPECT_EQ(plan.collision.geometry, "hulls");
  EXPECT_GE(plan.collision.hull_meshes, 6);
  EXPECT_TRUE(plan.collision.geometry_note.empty());
  // The reported clearance is the meshes' own: the same as an exact checker measures.
  const CollisionScene mesh_scene(cell, [&] {
    CollisionOptions o = cell.planner.collision;
    o.geometry = CollisionGeometry::kMesh;
    return o;
  }());
  EXPECT_EQ(mesh_scene.cover_summary().meshes, 0);
  CollisionChecker mesh(mesh_scene);
  const int k = 0;
  const ContactReport at_start = mesh.proximity(Eigen::Map<const Eigen::VectorXd>(plan.graph.config(k, plan.path.sequence[0]), plan.graph.dof));
  EXPECT_GE(at_start.distance, plan.collision.min_clearance.distance - 1e-9);
  EXPECT_GE(plan.collision.min_clearance.distance, cell.planner.collision.clearance);
}

/// cells/kr6_pick_place.yaml with its tray as 960 triangles (each of the tray's 60 cut
/// in 16): a concave mesh FCL would measure, so the search measures its hulls; the pick
/// lowered into the tray.
/// `collision` goes into planner.collision.
std::string fine_tray_cell(const std::string& dir, const std::string& collision) {
  const auto tray = load_mesh(source_path("meshes/tray.stl"));
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  for (const Eigen::Vector3i& t : tray->triangles) {
    tris.push_back({tray->vertices[static_cast<std::size_t>(t[0])], tray->vertices[static_cast<std::size_t>(t[1])],
                    tray->vertices[static_cast<std::size_t>(t[2])]});
  }
  for (int level = 0; level < 2; ++level) {
    std::vector<std::array<Eigen::Vector3d, 3>> finer;
    for (const auto& [a, b, c] : tris) {
      const Eigen::Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
      finer.push_back({a, ab, ca});
      finer.push_back({ab, b, bc});
      finer.push_back({ca, bc, c});
      finer.push_back({ab, bc, ca});
    }
    tris = std::move(finer);
  }
  std::ofstream stl(dir + "/fine_tray.stl");
  stl.precision(17);
  stl << "solid tray\n";
  for (const auto& t : tris) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    stl << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n outer loop\n";
    for (const auto& v : t) stl << "  vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    stl << " endloop\nendfacet\n";
  }
  stl << "endsolid tray\n";
  std::ifstream in(source_path("cells/kr6_pick_place.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("robots/kuka_kr6_r700_sixx.urdf", source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  replace("../meshes/tray.stl", "fine_tray.stl");
  replace("z: 0.36", "z: 0.34");  // the pick 3 cm above the tray's floor, between its walls
  replace("planner:\n", "planner:\n  collision: " + collision + "\n");
  const std::string path = dir + "/cell.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(HullSearch, ATrayAsOneFineMeshPlansOnItsHullsAsOnTheMeshAndFallsBackWhereHullsLeaveNoWay) {
  const std::string dir = make_temp_dir();
  const Plan on_hulls = plan_with_checks(load_cell(fine_tray_cell(dir, "{}")));
  const Plan on_mesh = plan_with_checks(load_cell(fine_tray_cell(dir, "{geometry: mesh}")));
  ASSERT_EQ(on_mesh.status, PlanStatus::kSuccess);
  ASSERT_EQ(on_hulls.status, PlanStatus::kSuccess);
  EXPECT_EQ(on_hulls.collision.geometry, "hulls");
  EXPECT_EQ(on_hulls.collision.hull_meshes, 1);
  EXPECT_GT(on_hulls.collision.hulls, 1);  // the tray's floor and walls, not one block
  EXPECT_EQ(on_mesh.collision.geometry, "mesh");
  // Within 5 % of the plan on the mesh (the acceptance's bound).
  EXPECT_NEAR(on_hulls.timing->duration / on_mesh.timing->duration, 1.0, 0.05);
  // One hull per mesh: the tray a solid block, the pick inside it. The search on hulls
  // finds no way; the task is planned again on the meshes, as the plan on them is.
  const Plan coarse = plan_with_checks(load_cell(fine_tray_cell(dir, "{max_hulls: 1, hull_excess: 1.0}")));
  ASSERT_EQ(coarse.status, PlanStatus::kSuccess) << (coarse.diagnosis.empty() ? "" : coarse.diagnosis.front());
  EXPECT_EQ(coarse.collision.geometry, "mesh");
  EXPECT_NE(coarse.collision.geometry_note.find("planned again on the meshes"), std::string::npos) << coarse.collision.geometry_note;
  EXPECT_EQ(coarse.timing->duration, on_mesh.timing->duration);
  EXPECT_EQ(coarse.path.sequence, on_mesh.path.sequence);
}

TEST(HullSearch, TheCellsGeometryKeysAreCheckedAtTheirLines) {
  const std::string dir = make_temp_dir();
  for (const auto& [collision, field] : {std::pair<std::string, std::string>{"{geometry: hull}", "planner.collision.geometry"},
                                         {"{max_hulls: 0}", "planner.collision.max_hulls"},
                                         {"{hull_excess: -1}", "planner.collision.hull_excess"},
                                         {"{hulls: 3}", "planner.collision"}}) {
    const std::string path = fine_tray_cell(dir, collision);
    try {
      (void)load_cell(path);
      ADD_FAILURE() << collision << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(field), std::string::npos) << what;
    }
  }
  const Cell mesh = load_cell(fine_tray_cell(dir, "{geometry: mesh, hull_excess: 0.002, max_hulls: 8}"));
  EXPECT_EQ(mesh.planner.collision.geometry, CollisionGeometry::kMesh);
  EXPECT_EQ(mesh.planner.collision.hull_excess, 0.002);
  EXPECT_EQ(mesh.planner.collision.max_hulls, 8);
}

}  // namespace
}  // namespace cellplan
