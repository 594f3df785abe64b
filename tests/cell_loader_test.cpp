// Cell files: the schema, the hand_angle orientation, and errors with file, line
// and field.
#include "cellplan/cell_loader.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "cellplan/collision_scene.h"
#include "cellplan/error.h"
#include "test_support.h"

namespace cellplan {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// A small valid cell; tests replace parts of it.
std::string base_cell() {
  return "cellplan: 1\n"
         "name: small\n"
         "robot:\n"
         "  urdf: " + testing::source_path("cells/robots/paper_arm.urdf") + "\n"
         "  tool_link: tip\n"
         "objects:\n"
         "  - name: block\n"
         "    box: [0.1, 0.2, 0.3]\n"
         "    pose: {xyz: [0.5, 0, 0], rpy: [0, 0, 0.5]}\n"
         "  - name: tray\n"
         "    mesh: " + testing::source_path("meshes/tray.stl") + "\n"
         "task:\n"
         "  coordinates: cylindrical\n"
         "  orientation: hand_angle\n"
         "  points:\n"
         "    - {r: 0.4, zeta: 0.15, theta: 1.0471975511965976, chi: 0}\n"
         "    - {r: 0.4, zeta: 0.20, theta: 1.0471975511965976, chi: 0}\n"
         "planner:\n"
         "  metric: time\n"
         "  velocity_limits: [1, 1, 1, 1]\n";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "' in cell text");
  return s.replace(pos, from.size(), to);
}

void expect_error(const std::string& text, int line, const std::string& field,
                  const std::string& needle) {
  const std::string path = write_temp("bad.yaml", text);
  try {
    load_cell(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path) << what;
    if (line > 0) {
      EXPECT_EQ(e.line(), line) << what;
    }
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(CellLoader, ReadsTheSchema) {
  const Cell cell = load_cell(write_temp("ok.yaml", base_cell()));
  EXPECT_EQ(cell.name, "small");
  EXPECT_EQ(cell.group.dof(), 4);
  ASSERT_EQ(cell.objects.size(), 2u);
  EXPECT_EQ(cell.objects[0].geometry.shape, Geometry::Shape::kBox);
  EXPECT_DOUBLE_EQ(cell.objects[0].geometry.box_size.y(), 0.2);
  EXPECT_DOUBLE_EQ(cell.objects[0].X_WO.translation().x(), 0.5);
  EXPECT_EQ(cell.objects[1].geometry.shape, Geometry::Shape::kMesh);
  ASSERT_EQ(cell.support_points.size(), 2u);
  EXPECT_DOUBLE_EQ(cell.support_points[1].lambda, 1.0);
  EXPECT_EQ(cell.support_points[0].label, "P1");
  EXPECT_FALSE(cell.start);
  EXPECT_EQ(cell.planner.velocity_limits, Eigen::Vector4d::Ones());
}

// The proposals' relaxation (planner.proposal.relax_sweeps, relax_piece): read, and
// refused outside their range with the field and line named.
TEST(CellLoader, ProposalRelaxationKeys) {
  const std::string with = base_cell() + "  proposal: {relax_sweeps: 3, relax_piece: 0.2}\n";
  const Cell cell = load_cell(write_temp("relax.yaml", with));
  EXPECT_EQ(cell.planner.proposal.relax_sweeps, 3);
  EXPECT_DOUBLE_EQ(cell.planner.proposal.relax_piece, 0.2);
  const Cell defaults = load_cell(write_temp("ok.yaml", base_cell()));
  EXPECT_EQ(defaults.planner.proposal.relax_sweeps, 8);
  EXPECT_DOUBLE_EQ(defaults.planner.proposal.relax_piece, 0.1);
  expect_error(base_cell() + "  proposal: {relax_piece: 0}\n", 21, "planner.proposal.relax_piece", "must be between");
  expect_error(base_cell() + "  proposal: {relax_sweeps: -1}\n", 21, "planner.proposal.relax_sweeps", "");
}

// The deterministic roadmap's keys (planner.proposal.roadmap_points, roadmap_alternatives).
TEST(CellLoader, ProposalRoadmapKeys) {
  const Cell cell = load_cell(write_temp("roadmap.yaml", base_cell() + "  proposal: {roadmap_points: 0, roadmap_alternatives: 5}\n"));
  EXPECT_EQ(cell.planner.proposal.roadmap_points, 0);
  EXPECT_EQ(cell.planner.proposal.roadmap_alternatives, 5);
  const Cell defaults = load_cell(write_temp("ok.yaml", base_cell()));
  EXPECT_EQ(defaults.planner.proposal.roadmap_points, 300);
  EXPECT_EQ(defaults.planner.proposal.roadmap_alternatives, 3);
  expect_error(base_cell() + "  proposal: {roadmap_alternatives: 0}\n", 21, "planner.proposal.roadmap_alternatives", "");
  expect_error(base_cell() + "  proposal: {roadmap_points: -5}\n", 21, "planner.proposal.roadmap_points", "");
}

TEST(CellLoader, DefaultsComeFromTheUrdf) {
  const std::string text = replace(base_cell(), "  velocity_limits: [1, 1, 1, 1]\n", "");
  const Cell cell = load_cell(write_temp("defaults.yaml", text));
  EXPECT_EQ(cell.planner.velocity_limits, Eigen::Vector4d::Constant(2.0));
  EXPECT_EQ(cell.planner.energy_coefficients, Eigen::Vector4d::Ones());
}

TEST(CellLoader, RelativePathsAreTakenFromTheCellFile) {
  const Cell& cell = testing::paper_cell();  // robots/..., ../meshes/...
  EXPECT_EQ(cell.urdf_path, testing::source_path("cells/robots/paper_arm.urdf"));
  ASSERT_EQ(cell.objects.size(), 2u);
  EXPECT_EQ(cell.objects[0].geometry.mesh_path, testing::source_path("meshes/tray.stl"));
  ASSERT_TRUE(cell.start);
}

TEST(HandAngle, ToolAxesAreAsSpecified) {
  // R_WT = Rz(theta) Ry(pi - chi): z = sin chi e_r - cos chi e_3, y = e_theta.
  for (double theta : {0.0, 1.0, 2.5, -2.0}) {
    for (double chi : {0.0, M_PI / 4, M_PI / 2, 2.0}) {
      const Eigen::Matrix3d R = hand_angle_rotation(theta, chi);
      const Eigen::Vector3d e_r(std::cos(theta), std::sin(theta), 0), e_3(0, 0, 1);
      const Eigen::Vector3d e_theta(-std::sin(theta), std::cos(theta), 0);
      EXPECT_LT((R.col(2) - (std::sin(chi) * e_r - std::cos(chi) * e_3)).norm(), 1e-15);
      EXPECT_LT((R.col(1) - e_theta).norm(), 1e-15);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    }
  }
  EXPECT_LT((hand_angle_rotation(0.3, 0).col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);  // down
}

TEST(HandAngle, CartesianPointsTakeThetaFromTheirPosition) {
  TaskPoint p;
  p.c = Eigen::Vector3d(-0.2, 0.3, 0.4);
  p.o = Eigen::VectorXd::Constant(1, M_PI / 2);
  const PoseTarget t = make_target(TaskCoordinates::kCartesian, TaskOrientation::kHandAngle, p);
  EXPECT_EQ(t.p_WT, p.c);
  EXPECT_LT((*t.R_WT - hand_angle_rotation(std::atan2(0.3, -0.2), M_PI / 2)).norm(), 1e-15);
  TaskPoint q;
  q.c = Eigen::Vector3d(0.3, 0.2, 0.1);
  q.o = Eigen::Vector3d(0.1, 0.2, 0.3);
  const PoseTarget u = make_target(TaskCoordinates::kCartesian, TaskOrientation::kRpy, q);
  EXPECT_LT((*u.R_WT - rotation_from_rpy(0.1, 0.2, 0.3)).norm(), 1e-15);
  q.o = Eigen::VectorXd(0);
  EXPECT_FALSE(make_target(TaskCoordinates::kCartesian, TaskOrientation::kNone, q).R_WT);
}

TEST(CellLoader, CartesianRpyTask) {
  std::string text = replace(base_cell(), "coordinates: cylindrical", "coordinates: cartesian");
  text = replace(text, "orientation: hand_angle", "orientation: rpy");
  text = replace(text, "    - {r: 0.4, zeta: 0.15, theta: 1.0471975511965976, chi: 0}\n"
                       "    - {r: 0.4, zeta: 0.20, theta: 1.0471975511965976, chi: 0}\n",
                 "    - {x: 0.2, y: 0.3, z: 0.2, rpy: [3.14159, 0, 1.0]}\n");
  const Cell cell = load_cell(write_temp("cart.yaml", text));
  ASSERT_EQ(cell.support_points.size(), 1u);
  EXPECT_DOUBLE_EQ(cell.support_points[0].target.p_WT.y(), 0.3);
}

// Line numbers below refer to base_cell(): line 16 is the first point, 20 velocity_limits.
TEST(CellLoaderErrors, MalformedYaml) {
  expect_error(replace(base_cell(), "  tool_link: tip\n", "  tool_link: [tip\n"), 0, "", "malformed YAML");
}

TEST(CellLoaderErrors, UnknownKey) {
  expect_error(replace(base_cell(), "  metric: time\n", "  metric: time\n  metirc: energy\n"), 20,
               "planner.metirc", "unknown key");
  expect_error(replace(base_cell(), "chi: 0}\n    - {r: 0.4, zeta: 0.20", "chi: 0, spin: 1}\n    - {r: 0.4, zeta: 0.20"),
               16, "task.points[0].spin", "unknown key");
}

TEST(CellLoaderErrors, MissingUrdf) {
  expect_error(replace(base_cell(), testing::source_path("cells/robots/paper_arm.urdf"), "nowhere/arm.urdf"), 4,
               "robot.urdf", "URDF file not found");
}

TEST(CellLoaderErrors, MissingMesh) {
  expect_error(replace(base_cell(), testing::source_path("meshes/tray.stl"), "../meshes/nothing.stl"), 11,
               "objects[1].mesh", "mesh file not found");
}

TEST(CellLoaderErrors, NanOrNonNumericCoordinate) {
  expect_error(replace(base_cell(), "{r: 0.4, zeta: 0.15", "{r: .nan, zeta: 0.15"), 16,
               "task.points[0].r", "expected a finite number, got '.nan'");
  expect_error(replace(base_cell(), "{r: 0.4, zeta: 0.15", "{r: 0.4, zeta: high"), 16,
               "task.points[0].zeta", "got 'high'");
}

TEST(CellLoaderErrors, InvertedJointLimitsInTheUrdf) {
  std::ifstream in(testing::source_path("cells/robots/paper_arm.urdf"));
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (auto pos = urdf.find("../../meshes/"); pos != std::string::npos; pos = urdf.find("../../meshes/")) {
    urdf.replace(pos, 13, testing::meshes_from_temp_dir());  // the copy lives elsewhere
  }
  urdf = replace(urdf, R"(lower="-1.5707963267948966" upper="1.5707963267948966")",
                 R"(lower="1.5707963267948966" upper="-1.5707963267948966")");
  const std::string urdf_path = write_temp("inverted.urdf", urdf);
  try {
    load_cell(write_temp("inv.yaml", replace(base_cell(), testing::source_path("cells/robots/paper_arm.urdf"), urdf_path)));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), urdf_path);
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("joint 'q2'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inverted"), std::string::npos) << e.what();
  }
}

TEST(CellLoaderErrors, ToolLinkNotInTheUrdf) {
  expect_error(replace(base_cell(), "tool_link: tip", "tool_link: gripper"), 5, "robot.tool_link",
               "link 'gripper' is not in the URDF");
}

TEST(CellLoaderErrors, EmptyPointList) {
  const std::string text = replace(base_cell(),
                                   "  points:\n    - {r: 0.4, zeta: 0.15, theta: 1.0471975511965976, chi: 0}\n"
                                   "    - {r: 0.4, zeta: 0.20, theta: 1.0471975511965976, chi: 0}\n",
                                   "  points: []\n");
  expect_error(text, 15, "task.points", "empty");
}

TEST(CellLoaderErrors, SizesSignsAndChoices) {
  expect_error(replace(base_cell(), "[1, 1, 1, 1]", "[1, 1, 1]"), 20, "planner.velocity_limits",
               "expected 4 values, got 3");
  expect_error(replace(base_cell(), "[1, 1, 1, 1]", "[1, 0, 1, 1]"), 20, "planner.velocity_limits[1]",
               "must be positive");
  expect_error(replace(base_cell(), "metric: time", "metric: fastest"), 19, "planner.metric",
               "expected time or energy");
  expect_error(replace(base_cell(), "coordinates: cylindrical", "coordinates: polar"), 13,
               "task.coordinates", "expected cylindrical or cartesian");
  expect_error(replace(base_cell(), "cellplan: 1", "cellplan: 2"), 1, "cellplan", "unsupported schema version");
  expect_error(replace(base_cell(), "    box: [0.1, 0.2, 0.3]\n", "    box: [0.1, 0.2, 0.3]\n    sphere: {radius: 1}\n"),
               7, "objects[0]", "exactly one of");
  expect_error(replace(base_cell(), "chi: 0}\n    - {r: 0.4, zeta: 0.20", "}\n    - {r: 0.4, zeta: 0.20"), 16,
               "task.points[0].chi", "missing required key");
  expect_error(replace(base_cell(), "planner:\n", "  start: [0, 0, 0]\nplanner:\n"), 18, "task.start",
               "expected 4 values");
}

}  // namespace
}  // namespace cellplan

namespace cellplan {
namespace {

// Unit guards (README, Cell files): an angle beyond ±2π is refused with the degrees hint,
// a position beyond 10 m with the millimetres hint, a joint vector outside the limits
// always (the paper cell's joint ranges: q1, q3 in [0, 2π], q2 in ±π/2, q4 in [−π/2, 3π/2]).
TEST(UnitGuards, DegreesAndMillimetresWhereRadiansAndMetresAreExpectedAreNamed) {
  const std::string degrees = "(degrees? this field is in radians)", millimetres = "(millimetres? this field is in metres)";
  expect_error(replace(base_cell(), "theta: 1.0471975511965976, chi: 0}\n    - {r: 0.4, zeta: 0.20", "theta: 60, chi: 0}\n    - {r: 0.4, zeta: 0.20"),
               16, "task.points[0].theta", "must be between -2π and 2π, got 60 " + degrees);
  expect_error(replace(base_cell(), "theta: 1.0471975511965976, chi: 0}\n    - {r: 0.4, zeta: 0.20", "theta: 1.0471975511965976, chi: 90}\n    - {r: 0.4, zeta: 0.20"),
               16, "task.points[0].chi", degrees);
  expect_error(replace(base_cell(), "rpy: [0, 0, 0.5]", "rpy: [180, 0, 0]"), 9, "objects[0].pose.rpy[0]", degrees);
  expect_error(replace(base_cell(), "{r: 0.4, zeta: 0.15", "{r: 400, zeta: 0.15"), 16, "task.points[0].r",
               "must be between -10 and 10 m, got 400 " + millimetres);
  expect_error(replace(base_cell(), "xyz: [0.5, 0, 0]", "xyz: [500, 0, 0]"), 9, "objects[0].pose.xyz[0]", millimetres);
  // A start outside the joint limits is refused whatever its size; far outside, with the hint.
  expect_error(base_cell().insert(base_cell().find("planner:"), "  start: [60, -47.7, 219.6, 98.1]\n"), 18, "task.start[0]",
               "joint q1 at 60 is outside its limits [0, 6.28319] " + degrees);
  expect_error(base_cell().insert(base_cell().find("planner:"), "  start: [1, 1.6, 1, 1]\n"), 18, "task.start[1]",
               "joint q2 at 1.6 is outside its limits");
  // Within ±2π and 10 m, and inside the limits: loads.
  const std::string ok = replace(replace(base_cell(), "rpy: [0, 0, 0.5]", "rpy: [-6.28, 0, 6.28]"), "xyz: [0.5, 0, 0]", "xyz: [9.5, 0, 0]");
  EXPECT_NO_THROW(load_cell(write_temp("ok.yaml", ok.substr(0, ok.find("planner:")) + "  start: [1, 1.5, 1, 1]\n" + ok.substr(ok.find("planner:")))));
}

}  // namespace
}  // namespace cellplan

namespace cellplan {
namespace {

/// An SRDF for the paper arm, as MoveIt's setup assistant writes one.
std::string paper_arm_srdf(const std::string& extra = "") {
  return "<?xml version=\"1.0\"?>\n"
         "<robot name=\"paper_arm\">\n"
         "  <group name=\"arm\"><chain base_link=\"base_link\" tip_link=\"tip\"/></group>\n"
         "  <disable_collisions link1=\"upper_arm\" link2=\"forearm\" reason=\"Adjacent\"/>\n"
         "  <disable_collisions link1=\"column\" link2=\"hand\" reason=\"Never\"/>\n"
         "  <disable_collisions link1=\"hand\" link2=\"tip\" reason=\"Adjacent\"/>\n" +
         extra + "</robot>\n";
}

TEST(Srdf, ItsDisabledPairsAreLeftOutWithTheirReasons) {
  const std::string srdf = write_temp("arm.srdf", paper_arm_srdf());
  const Cell cell = load_cell(write_temp("srdf.yaml", replace(base_cell(), "  tool_link: tip\n", "  tool_link: tip\n  srdf: " + srdf + "\n")));
  // Both pairs of links with geometry; hand/tip says nothing (tip has no collision geometry).
  ASSERT_EQ(cell.planner.collision.allowed.size(), 2u);
  EXPECT_EQ(cell.planner.collision.allowed[1].a, "column");
  EXPECT_EQ(cell.planner.collision.allowed[1].b, "hand");
  EXPECT_EQ(cell.planner.collision.allowed[1].reason, "srdf: Never");
  // The scene leaves them out and says why; without the SRDF column/hand is checked.
  const CollisionScene with(cell);
  bool listed = false;
  for (const AllowedPair& p : with.allowed_pairs()) listed |= p.a == "column" && p.b == "hand" && p.reason == "srdf: Never";
  EXPECT_TRUE(listed);
  const Cell plain = load_cell(write_temp("plain.yaml", base_cell()));
  const CollisionScene without(plain);
  EXPECT_LT(with.num_checked_pairs(), without.num_checked_pairs());
}

TEST(Srdf, ALinkOfAnotherRobotOrBadXmlIsNamedAtItsLine) {
  const auto load_with = [&](const std::string& srdf_text, const std::string& name) {
    const std::string srdf = write_temp(name, srdf_text);
    try {
      load_cell(write_temp("srdf_" + name + ".yaml", replace(base_cell(), "  tool_link: tip\n", "  tool_link: tip\n  srdf: " + srdf + "\n")));
      ADD_FAILURE() << "no error for " << name;
      return InputError("", 0, "", "");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), srdf) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      return e;
    }
  };
  const InputError other = load_with(paper_arm_srdf("  <disable_collisions link1=\"shoulder_link\" link2=\"hand\" reason=\"Never\"/>\n"),
                                     "other.srdf");
  EXPECT_EQ(other.line(), 7);
  EXPECT_EQ(other.field(), "disable_collisions link1");
  EXPECT_NE(std::string(other.what()).find("'shoulder_link' is not in the URDF"), std::string::npos) << other.what();
  const InputError broken = load_with("<robot name=\"x\">\n  <disable_collisions link1=\"a\"\n", "broken.srdf");
  EXPECT_NE(std::string(broken.what()).find("malformed XML"), std::string::npos) << broken.what();
  const InputError half = load_with(paper_arm_srdf("  <disable_collisions link1=\"hand\"/>\n"), "half.srdf");
  EXPECT_EQ(half.field(), "disable_collisions link2");
  // An .srdf.xacro is expanded first; its errors name the xacro's line.
  const InputError xacro = load_with(paper_arm_srdf("  <disable_collisions link1=\"${nothing}\" link2=\"hand\"/>\n"), "bad.srdf.xacro");
  EXPECT_EQ(xacro.field(), "xacro");
  EXPECT_EQ(xacro.line(), 7);
  EXPECT_NE(std::string(xacro.what()).find("nothing"), std::string::npos) << xacro.what();
}

TEST(Srdf, AnSrdfXacroIsExpandedWithTheRobotsProperties) {
  const std::string text = replace(paper_arm_srdf(), "link1=\"column\" link2=\"hand\"", "link1=\"column\" link2=\"${l}\"");
  const std::string srdf = write_temp("arm.srdf.xacro", replace(text, "<robot name=\"paper_arm\">",
                                                                "<robot name=\"paper_arm\" xmlns:xacro=\"http://wiki.ros.org/xacro\">\n"
                                                                "  <xacro:property name=\"l\" value=\"hand\"/>"));
  const Cell cell = load_cell(write_temp("srdf_xacro.yaml", replace(base_cell(), "  tool_link: tip\n", "  tool_link: tip\n  srdf: " + srdf + "\n")));
  ASSERT_EQ(cell.planner.collision.allowed.size(), 2u);
  EXPECT_EQ(cell.planner.collision.allowed[1].b, "hand");
}

}  // namespace
}  // namespace cellplan
