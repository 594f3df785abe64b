// GJK's distance between convex shapes (convex_distance.h) against FCL's triangle-mesh
// distance, the oracle the scene used before: on random poses of boxes and cylinders,
// separated, touching, overlapping and one inside the other; the convexity test; and a
// whole scene checked both ways.
#include "cellplan/convex_distance.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/random.h"
#include "cellplan/mesh_loader.h"
#include "cellplan/urdf_loader.h"
#include "fcl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

using testing::Bvh;
using testing::bvh_of;

Geometry box(double x, double y, double z) {
  Geometry g;
  g.shape = Geometry::Shape::kBox;
  g.box_size = {x, y, z};
  return g;
}

Geometry cylinder(double r, double l) {
  Geometry g;
  g.shape = Geometry::Shape::kCylinder;
  g.radius = r;
  g.length = l;
  return g;
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  X.translation() = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

TEST(ConvexDistance, BoxesAndCylindersAreConvexAnLShapeIsNot) {
  const ConvexHull b = convex_hull_of(geometry_mesh(box(0.1, 0.2, 0.3)));
  EXPECT_EQ(b.vertices.size(), 8u);  // the STL-style repeated vertices merged
  EXPECT_FALSE(convex_hull_of(geometry_mesh(cylinder(0.05, 0.4))).vertices.empty());
  // An L: two boxes' worth of outline, one inner corner.
  TriangleMesh l;
  const TriangleMesh a = geometry_mesh(box(0.2, 0.1, 0.1));
  TriangleMesh c = geometry_mesh(box(0.1, 0.2, 0.1));
  for (auto& v : c.vertices) v += Eigen::Vector3d(0.05, 0.15, 0);
  l = a;
  const int offset = static_cast<int>(l.vertices.size());
  l.vertices.insert(l.vertices.end(), c.vertices.begin(), c.vertices.end());
  for (const auto& t : c.triangles) l.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  EXPECT_TRUE(convex_hull_of(l).vertices.empty());
}

// A mesh made of closed convex shells one after the other is those solids; anything
// else is not decomposed (its triangles stay the pieces).
TEST(ConvexDistance, AMeshOfClosedConvexShellsIsItsSolids) {
  const TriangleMesh tray = *load_mesh(testing::source_path("meshes/tray.stl"));
  const std::vector<ConvexHull> parts = convex_parts_of(tray);
  ASSERT_EQ(parts.size(), 5u);  // scripts/make_meshes.py: the floor and four walls
  for (const ConvexHull& p : parts) EXPECT_EQ(p.vertices.size(), 8u);
  // The same triangles out of order: the first run never closes.
  TriangleMesh shuffled = tray;
  std::rotate(shuffled.triangles.begin(), shuffled.triangles.begin() + 1, shuffled.triangles.end());
  EXPECT_TRUE(convex_parts_of(shuffled).empty());
  // One convex box is its hull already, not parts.
  const TriangleMesh b = geometry_mesh(box(0.1, 0.2, 0.3));
  EXPECT_TRUE(convex_parts_of(b).empty());
  // Two boxes one after the other: two parts.
  TriangleMesh two = b;
  TriangleMesh c = geometry_mesh(box(0.1, 0.2, 0.1));
  for (auto& v : c.vertices) v += Eigen::Vector3d(0.05, 0.15, 0);
  const int offset = static_cast<int>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), c.vertices.begin(), c.vertices.end());
  for (const auto& t : c.triangles) two.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  EXPECT_EQ(convex_parts_of(two).size(), 2u);
  // A closed shell that is not convex (one corner of the second box pushed in past the
  // plane of its three neighbours): none.
  TriangleMesh dented = two;
  const Eigen::Vector3d corner = c.vertices.front();
  for (std::size_t v = static_cast<std::size_t>(offset); v < dented.vertices.size(); ++v) {
    if (dented.vertices[v] == corner) dented.vertices[v] = 0.2 * corner + 0.8 * Eigen::Vector3d(0.05, 0.15, 0);
  }
  EXPECT_TRUE(convex_parts_of(dented).empty());
  // An open one (a box less a triangle): none.
  TriangleMesh open = two;
  open.triangles.pop_back();
  EXPECT_TRUE(convex_parts_of(open).empty());
}

// The exact answers: two unit-free boxes face to face, edge to edge, and overlapping.
TEST(ConvexDistance, ExactOnAxisAlignedBoxes) {
  const ConvexHull b = convex_hull_of(geometry_mesh(box(1, 1, 1)));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.5, 0, 0);
  EXPECT_NEAR(convex_distance(b, Eigen::Isometry3d::Identity(), b, X).lower, 0.5, 1e-9);
  X.translation() = Eigen::Vector3d(2, 2, 0);  // corner edges: √2 · 1
  EXPECT_NEAR(convex_distance(b, Eigen::Isometry3d::Identity(), b, X).lower, std::sqrt(2.0), 1e-9);
  X.translation() = Eigen::Vector3d(0.9, 0.2, 0);
  EXPECT_EQ(convex_distance(b, Eigen::Isometry3d::Identity(), b, X).lower, 0.0);
  // One inside the other: the solids meet (FCL's surface distance would say 0.4).
  const ConvexHull small = convex_hull_of(geometry_mesh(box(0.2, 0.2, 0.2)));
  EXPECT_EQ(convex_distance(b, Eigen::Isometry3d::Identity(), small, Eigen::Isometry3d::Identity()).lower, 0.0);
}

// 4000 random pairs: never above FCL's distance, within 1e-8 m of it when apart, 0 when
// FCL finds the meshes intersecting or one inside the other.
TEST(ConvexDistance, MatchesFclOnRandomPosesAndNeverOverstates) {
  const std::vector<Geometry> shapes{box(0.1, 0.2, 0.3), box(0.5, 0.02, 0.02), cylinder(0.05, 0.4), cylinder(0.2, 0.05),
                                     box(0.3, 0.3, 0.3)};
  std::vector<TriangleMesh> meshes;
  std::vector<ConvexHull> hulls;
  std::vector<std::shared_ptr<Bvh>> bvhs;
  for (const Geometry& g : shapes) {
    meshes.push_back(geometry_mesh(g));
    hulls.push_back(convex_hull_of(meshes.back()));
    ASSERT_FALSE(hulls.back().vertices.empty());
    bvhs.push_back(bvh_of(meshes.back()));
  }
  std::mt19937_64 rng(7);
  int apart = 0, meeting = 0, worst_iterations = 0;
  double worst = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t i = static_cast<std::size_t>(trial) % shapes.size();
    const std::size_t j = static_cast<std::size_t>(trial / 5) % shapes.size();
    const Eigen::Isometry3d Xa = random_pose(rng, 0.3), Xb = random_pose(rng, 0.3);
    const ConvexDistance d = convex_distance(hulls[i], Xa, hulls[j], Xb);
    worst_iterations = std::max(worst_iterations, d.iterations);
    EXPECT_LE(d.lower, d.upper + 1e-12);
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    fcl::collide(bvhs[i].get(), Xa, bvhs[j].get(), Xb, creq, cres);
    fcl::DistanceRequestd dreq;
    fcl::DistanceResultd dres;
    fcl::distance(bvhs[i].get(), Xa, bvhs[j].get(), Xb, dreq, dres);
    // One wholly inside the other: FCL's surfaces do not touch, the solids do.
    const bool inside = point_inside(meshes[j], Xb.inverse() * (Xa * meshes[i].vertices[0])) ||
                        point_inside(meshes[i], Xa.inverse() * (Xb * meshes[j].vertices[0]));
    if (cres.isCollision() || inside) {
      ++meeting;
      EXPECT_LE(d.lower, 1e-9) << "trial " << trial;
      continue;
    }
    ++apart;
    EXPECT_LE(d.lower, dres.min_distance + 1e-12) << "trial " << trial;
    EXPECT_NEAR(d.lower, dres.min_distance, 1e-8) << "trial " << trial;
    worst = std::max(worst, std::abs(d.lower - dres.min_distance));
  }
  // Both kinds well represented, and GJK converging in a handful of steps.
  EXPECT_GT(apart, 1000);
  EXPECT_GT(meeting, 500);
  EXPECT_LE(worst_iterations, 40);
  RecordProperty("worst_difference_m", std::to_string(worst));
}

// The paper's cell checked with GJK and with FCL everywhere: the same verdict for every
// one of 300 random configurations, and the same distance within 1e-8 m.
TEST(ConvexDistance, SceneAnswersAsFclDoes) {
  const Cell cell = load_cell(testing::source_path("cells/paper_pick_place.yaml"));
  CollisionOptions fcl_only = cell.planner.collision;
  fcl_only.convex_distance = false;
  const CollisionScene gjk_scene(cell), fcl_scene(cell, fcl_only);
  CollisionChecker gjk(gjk_scene), fcl_checker(fcl_scene);
  Rng rng(11);
  int collisions = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd q(cell.group.dof());
    for (int a = 0; a < q.size(); ++a) {
      q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
    }
    const ContactReport a = gjk.check_configuration(q), b = fcl_checker.check_configuration(q);
    EXPECT_EQ(a.collision, b.collision) << "trial " << trial;
    collisions += a.collision ? 1 : 0;
    const ContactReport pa = gjk.proximity(q), pb = fcl_checker.proximity(q);
    if (pb.distance > 1e-6) {
      EXPECT_NEAR(pa.distance, pb.distance, 1e-8) << "trial " << trial;
    }
  }
  EXPECT_GT(collisions, 10);
  EXPECT_LT(collisions, 290);
}

// A convex link against a concave mesh (a tray: floor and walls as one surface) is the
// least over the mesh's convex solids (the tray's five boxes) or, its triangles out of
// order, over its triangles, by GJK: either way the same answers as FCL's mesh distance
// over 2000 random poses of a box and of a cylinder, hovering above, inside the tray
// between its walls, through a wall, and far away.
class ConvexAgainstConcave : public ::testing::TestWithParam<bool> {};

TEST_P(ConvexAgainstConcave, AnswersAsFclDoes) {
  const bool as_solids = GetParam();
  const char* urdf = R"(<?xml version="1.0"?>
<robot name="gantry"><link name="base"/>
  <joint name="x" type="prismatic"><parent link="base"/><child link="lx"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" velocity="1" effort="1"/></joint><link name="lx"/>
  <joint name="y" type="prismatic"><parent link="lx"/><child link="ly"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.2" velocity="1" effort="1"/></joint><link name="ly"/>
  <joint name="z" type="prismatic"><parent link="ly"/><child link="lz"/><axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.15" velocity="1" effort="1"/></joint><link name="lz"/>
  <joint name="r" type="revolute"><parent link="lz"/><child link="tool"/><axis xyz="0.3 0.2 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="tool">
    <collision><geometry><box size="0.03 0.02 0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.06" rpy="0.4 0 0"/><geometry><cylinder radius="0.01" length="0.06"/></geometry></collision>
  </link>
</robot>)";
  const RobotModel model = parse_urdf(urdf, "/tmp/gantry.urdf");
  const PlanningGroup group = *make_planning_group(model, "tool");
  WorldObject tray;
  tray.name = "tray";
  tray.geometry.shape = Geometry::Shape::kMesh;
  TriangleMesh mesh = *load_mesh(testing::source_path("meshes/tray.stl"));
  if (!as_solids) std::rotate(mesh.triangles.begin(), mesh.triangles.begin() + 1, mesh.triangles.end());
  ASSERT_EQ(convex_parts_of(mesh).empty(), !as_solids);
  tray.geometry.mesh = std::make_shared<const TriangleMesh>(mesh);
  ASSERT_TRUE(convex_hull_of(*tray.geometry.mesh).vertices.empty());  // concave
  CollisionOptions gjk_options, fcl_options;
  fcl_options.convex_distance = false;
  const CollisionScene gjk_scene(model, group, {tray}, gjk_options), fcl_scene(model, group, {tray}, fcl_options);
  CollisionChecker gjk(gjk_scene), fcl_checker(fcl_scene);
  Rng rng(5);
  int collisions = 0, near = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd q(4);
    for (int a = 0; a < 4; ++a) q[a] = rng.uniform(group.limits.lower()[a], group.limits.upper()[a]);
    const ContactReport a = gjk.check_configuration(q), b = fcl_checker.check_configuration(q);
    EXPECT_EQ(a.collision, b.collision) << "trial " << trial;
    collisions += a.collision ? 1 : 0;
    const ContactReport pa = gjk.proximity(q), pb = fcl_checker.proximity(q);
    EXPECT_LE(pa.distance, pb.distance + 1e-12) << "trial " << trial;
    if (pb.distance > 1e-6) {
      EXPECT_NEAR(pa.distance, pb.distance, 1e-8) << "trial " << trial;
      near += pb.distance < 0.02 ? 1 : 0;
    }
  }
  EXPECT_GT(collisions, 100);
  EXPECT_GT(near, 100);
}

INSTANTIATE_TEST_SUITE_P(ConvexDistance, ConvexAgainstConcave, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Solids" : "Triangles"; });

}  // namespace
}  // namespace cellplan
