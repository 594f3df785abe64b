// The URDF loader: joint types, limits, inertials, collision geometry, and errors
// that name the file, line and field.
#include "cellplan/urdf_loader.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "cellplan/error.h"
#include "cellplan/triangle_mesh.h"
#include "test_support.h"

namespace cellplan {
namespace {

std::string robot_xml(const std::string& joints_and_links) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n" +
         joints_and_links + "</robot>\n";
}

/// Expects parse_urdf to throw an InputError whose message contains every needle.
void expect_error(const std::string& xml, std::vector<std::string> needles, int line = -1) {
  try {
    parse_urdf(xml, "/cells/r.urdf");
    ADD_FAILURE() << "no error for:\n" << xml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/cells/r.urdf");
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

TEST(UrdfLoader, ReadsThePaperArm) {
  const RobotModel m = load_urdf(testing::source_path("cells/robots/paper_arm.urdf"));
  EXPECT_EQ(m.name, "paper_arm");
  EXPECT_EQ(m.dof, 4);
  ASSERT_EQ(m.limits.size(), 4);
  EXPECT_EQ(m.limits.names(), (std::vector<std::string>{"q1", "q2", "q3", "q4"}));
  EXPECT_DOUBLE_EQ(m.limits.lower()[3], -M_PI / 2);
  EXPECT_DOUBLE_EQ(m.limits.upper()[3], 1.5 * M_PI);
  EXPECT_DOUBLE_EQ(m.limits.upper()[3] - m.limits.lower()[3], 2 * M_PI);
  EXPECT_DOUBLE_EQ(m.limits.velocity()[0], 2.0);
  EXPECT_DOUBLE_EQ(m.limits.effort()[1], 80.0);
  const Link& ua = m.links[static_cast<std::size_t>(m.link_index("upper_arm"))];
  EXPECT_DOUBLE_EQ(ua.inertial.mass, 3.0);
  EXPECT_DOUBLE_EQ(ua.inertial.p_LCom.x(), 0.15);
  ASSERT_EQ(ua.collision.size(), 1u);
  EXPECT_EQ(ua.collision[0].shape, Geometry::Shape::kMesh);
  EXPECT_EQ(ua.collision[0].mesh_path, testing::source_path("meshes/paper_arm/upper_arm.stl"));
  ASSERT_TRUE(ua.collision[0].mesh);
  EXPECT_EQ(ua.collision[0].mesh->triangles.size(), 12u);  // a box
  const Link& column = m.links[static_cast<std::size_t>(m.link_index("column"))];
  ASSERT_TRUE(column.collision[0].mesh);
  EXPECT_EQ(column.collision[0].mesh->triangles.size(), 4u * 24u);  // a 24-gon prism
  EXPECT_EQ(m.joints.back().type, JointType::kFixed);
}

TEST(UrdfLoader, AllJointTypesInertialsAndGeometry) {
  const std::string mesh = testing::source_path("meshes/tray.stl");
  const RobotModel m = parse_urdf(robot_xml(R"(
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 2"/><limit velocity="1.5" effort="20"/></joint>
  <link name="a">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/><mass value="2"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><mesh filename=")" + mesh + R"(" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" velocity="0.5" effort="100"/></joint>
  <link name="b"/>
  <joint name="j3" type="fixed"><parent link="b"/><child link="c"/></joint>
  <link name="c"/>
)"), testing::source_path("meshes/r.urdf"));  // an absolute mesh path: inside the URDF's folder (README, Security)
  EXPECT_EQ(m.dof, 2);
  EXPECT_EQ(m.joints[0].type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(m.limits.lower()[0]) && m.limits.lower()[0] < 0);
  EXPECT_TRUE(std::isinf(m.limits.upper()[0]) && m.limits.upper()[0] > 0);
  EXPECT_DOUBLE_EQ(m.joints[0].axis.norm(), 1.0);  // normalised
  EXPECT_EQ(m.joints[1].type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(m.limits.lower()[1], -0.2);
  EXPECT_DOUBLE_EQ(m.limits.velocity()[1], 0.5);
  EXPECT_EQ(m.joints[2].type, JointType::kFixed);
  EXPECT_EQ(m.joints[2].q_index, -1);
  // The inertia tensor, given in a frame rotated by 90° about z, is expressed in the
  // link frame: ixx and iyy swap.
  const Link& a = m.links[1];
  EXPECT_NEAR(a.inertial.I_Com_L(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(a.inertial.I_Com_L(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(a.inertial.I_Com_L(2, 2), 3.0, 1e-12);
  ASSERT_EQ(a.collision.size(), 2u);
  EXPECT_EQ(a.collision[0].shape, Geometry::Shape::kSphere);
  EXPECT_EQ(a.collision[1].shape, Geometry::Shape::kMesh);
  EXPECT_EQ(a.collision[1].mesh_path, mesh);
  EXPECT_DOUBLE_EQ(a.collision[1].mesh_scale.x(), 0.001);
  EXPECT_DOUBLE_EQ(a.collision[1].X_LG.translation().z(), 0.1);
}

TEST(UrdfLoader, InvertedLimitsNameTheJointAndLine) {
  expect_error(robot_xml(R"(  <joint name="elbow" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="2" upper="1" velocity="1" effort="1"/></joint>
  <link name="a"/>
)"), {"r.urdf:4", "joint 'elbow'", "inverted"}, 4);
}

TEST(UrdfLoader, NanAttributeIsRejectedWithItsLine) {
  expect_error(robot_xml(R"(  <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 nan 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="a"/>
)"), {"r.urdf:5", "<origin xyz>", "'nan'"}, 5);
  expect_error(robot_xml(R"(  <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="one" velocity="1" effort="1"/></joint>
  <link name="a"/>
)"), {"<limit upper>", "'one'"}, 5);
}

TEST(UrdfLoader, MalformedXmlGivesTheLine) {
  expect_error("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n", {"malformed XML"});
}

TEST(UrdfLoader, MissingLimitsAndUnsupportedJoints) {
  expect_error(robot_xml(R"(  <joint name="j" type="floating"><parent link="base"/><child link="a"/></joint>
  <link name="a"/>
)"), {"joint 'j'", "unsupported"});
  expect_error(robot_xml(R"(  <joint name="j" type="continuous"><parent link="base"/><child link="a"/></joint>
  <link name="a"/>
)"), {"joint 'j'", "<limit>"});
  expect_error(robot_xml(R"(  <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="1" velocity="0" effort="1"/></joint>
  <link name="a"/>
)"), {"joint 'j'", "velocity"});
}

TEST(UrdfLoader, AGraphThatIsNotATreeNamesTheJointAndLine) {
  // Found by the fuzzer: urdfdom leaks the links of such a graph, so the loader checks
  // the tree itself first, with the line.
  expect_error(robot_xml(R"(  <joint name="j1" type="fixed"><parent link="base"/><child link="a"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j3" type="fixed"><parent link="b"/><child link="a"/></joint>
  <link name="a"/>
  <link name="b"/>
)"), {"link 'a'", "joint 'j1'", "line 4", "joint 'j3'", "one parent"}, 6);
  expect_error(robot_xml(R"(  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>
  <link name="a"/>
  <link name="b"/>
)"), {"cycle", "link '"}, -1);
  expect_error(robot_xml(R"(  <joint name="j" type="fixed"><parent link="a"/><child link="a"/></joint>
  <link name="a"/>
)"), {"joint 'j'", "to itself"}, 4);
  expect_error(robot_xml(R"(  <link name="a"/>
  <link name="a"/>
)"), {"a second link named 'a'", "line 4"}, 5);
}

TEST(UrdfLoader, FuzzerFindingsAreInputErrors) {
  // tests/fuzz/regressions/urdf_loader: inputs the fuzzer found; each is bad input.
  int seen = 0;
  for (const auto& f : std::filesystem::directory_iterator(testing::source_path("tests/fuzz/regressions/urdf_loader"))) {
    ++seen;
    // A copy whose buffer ends right after the text, as the fuzzer's did (whether a read
    // past it is seen depends on the heap beyond; the loader pads its copy, src/io/urdf_loader.cpp).
    const std::string text = testing::read_file(f.path().string());
    const std::string exact(text.begin(), text.end());
    EXPECT_THROW(parse_urdf(exact, testing::source_path("cells/robots/finding.urdf")), InputError) << f.path();
  }
  EXPECT_GT(seen, 0);
}

TEST(UrdfLoader, MissingMeshFileNamesTheLink) {
  expect_error(robot_xml(R"(  <joint name="j" type="fixed"><parent link="base"/><child link="a"/></joint>
  <link name="a"><collision><geometry><mesh filename="no_such.stl"/></geometry></collision></link>
)"), {"link 'a'", "mesh file not found", "no_such.stl"}, 5);
}

TEST(UrdfLoader, MissingFile) {
  try {
    load_urdf("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

}  // namespace
}  // namespace cellplan
