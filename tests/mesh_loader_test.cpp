// Meshes through assimp: formats, units, and unreadable or empty files.
#include "cellplan/mesh_loader.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cellplan/error.h"
#include "cellplan/triangle_mesh.h"
#include "test_support.h"

namespace cellplan {
namespace {

std::string write(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

Eigen::Vector3d max_corner(const TriangleMesh& m) {
  Eigen::Vector3d hi = m.vertices.front();
  for (const auto& v : m.vertices) hi = hi.cwiseMax(v);
  return hi;
}

TEST(MeshLoader, ReadsStlObjPlyAndCollada) {
  const auto stl = load_mesh(write("t.stl", R"(solid t
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 2 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 0 2 0
  vertex 0 0 3
 endloop
endfacet
endsolid t
)"));
  EXPECT_EQ(stl->triangles.size(), 2u);
  EXPECT_EQ(max_corner(*stl), Eigen::Vector3d(1, 2, 3));

  const auto obj = load_mesh(write("q.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_EQ(obj->triangles.size(), 2u);  // the quad, triangulated
  EXPECT_EQ(max_corner(*obj), Eigen::Vector3d(2, 1, 0));

  const auto ply = load_mesh(write("p.ply", R"(ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 0
0.5 0 0
0 0.25 0
3 0 1 2
)"));
  EXPECT_EQ(ply->triangles.size(), 1u);
  EXPECT_EQ(max_corner(*ply), Eigen::Vector3d(0.5, 0.25, 0));

  // COLLADA in centimetres: the unit is applied, so vertices come in metres.
  const auto dae = load_mesh(write("c.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="pos"><float_array id="pos-a" count="9">0 0 0 100 0 0 0 50 0</float_array>
        <technique_common><accessor source="#pos-a" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)"));
  EXPECT_EQ(dae->triangles.size(), 1u);
  EXPECT_NEAR(max_corner(*dae).x(), 1.0, 1e-9);
  EXPECT_NEAR(max_corner(*dae).y(), 0.5, 1e-9);
}

// The importer is reused per thread: a mesh reads the same whatever was read before it.
TEST(MeshLoader, AMeshReadsTheSameAfterOthers) {
  const std::vector<std::string> files = {"meshes/kuka_kr6_r700_sixx/link_1.stl", "meshes/tray.stl",
                                          "meshes/kuka_kr6_r700_sixx/link_3.stl", "meshes/obstacle.stl"};
  std::vector<TriangleMesh> first;
  for (const std::string& f : files) first.push_back(*load_mesh(testing::source_path(f)));
  for (int round = 0; round < 2; ++round) {
    for (std::size_t i = files.size(); i-- > 0;) {
      const TriangleMesh again = *load_mesh(testing::source_path(files[i]));
      EXPECT_EQ(again.vertices, first[i].vertices) << files[i] << " round " << round;
      EXPECT_EQ(again.triangles, first[i].triangles) << files[i] << " round " << round;
    }
  }
}

TEST(MeshLoader, TheCellMeshesLoad) {
  const auto tray = load_mesh(testing::source_path("meshes/tray.stl"));
  EXPECT_EQ(tray->triangles.size(), 5u * 12u);
  const auto obstacle = load_mesh(testing::source_path("meshes/obstacle.stl"));
  EXPECT_EQ(obstacle->triangles.size(), 12u);
  EXPECT_TRUE(point_inside(*obstacle, Eigen::Vector3d(0, 0, 0.2)));
  EXPECT_FALSE(point_inside(*obstacle, Eigen::Vector3d(0, 0, 0.5)));
}

TEST(MeshLoader, UnreadableAndEmptyMeshesAreErrors) {
  auto expect_error = [](const std::string& path, const std::string& needle) {
    try {
      load_mesh(path, "/cells/c.yaml", 7, "objects[0].mesh");
      ADD_FAILURE() << path;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("/cells/c.yaml:7: objects[0].mesh"), std::string::npos) << what;
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expect_error(write("garbage.stl", "this is not a mesh\n\x01\x02"), "mesh");
  expect_error(write("empty.stl", "solid e\nendsolid e\n"), "mesh");
  expect_error(write("nothing.obj", "# just a comment\n"), "mesh");
}

TEST(MeshLoader, FuzzerFindingsAreInputErrorsOrMeshes) {
  // tests/fuzz/regressions/mesh_loader: inputs the fuzzer found (first byte: the format).
  // Each loads or fails as bad input, and (in the sanitizer build) leaks nothing of ours.
  static const char* kExtensions[] = {".stl", ".obj", ".ply", ".dae"};
  int seen = 0;
  for (const auto& f : std::filesystem::directory_iterator(testing::source_path("tests/fuzz/regressions/mesh_loader"))) {
    const std::string data = testing::read_file(f.path().string());
    ASSERT_FALSE(data.empty());
    const std::string path = write("finding" + std::to_string(seen++) + kExtensions[static_cast<unsigned char>(data[0]) % 4], data.substr(1));
    try {
      const auto m = load_mesh(path);
      EXPECT_FALSE(m->triangles.empty()) << f.path();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(seen, 0);
}

TEST(Tessellation, PrimitivesContainTheExactShape) {
  Geometry cyl;
  cyl.shape = Geometry::Shape::kCylinder;
  cyl.radius = 0.1;
  cyl.length = 0.4;
  const TriangleMesh c = geometry_mesh(cyl);
  for (int i = 0; i < 100; ++i) {
    const double a = 0.0628 * i;
    EXPECT_TRUE(point_inside(c, Eigen::Vector3d(0.0999 * std::cos(a), 0.0999 * std::sin(a), 0.19)));
  }
  EXPECT_FALSE(point_inside(c, Eigen::Vector3d(0.0, 0.0, 0.21)));
  Geometry sph;
  sph.shape = Geometry::Shape::kSphere;
  sph.radius = 0.2;
  const TriangleMesh s = geometry_mesh(sph);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(std::sin(i * 1.3), std::cos(i * 0.7), std::sin(i * 2.1)).normalized();
    EXPECT_TRUE(point_inside(s, 0.1999 * d));
  }
  EXPECT_LT(s.radius(), 0.2 * 1.02);  // circumscribed, but close
}

}  // namespace
}  // namespace cellplan
