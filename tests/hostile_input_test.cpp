// The hostile tester's cases (issue: hostile input, faults and sanitizers), each as a
// regression test: no exit 0 with a broken result, no crash, no hang, no unbounded
// output, no output folder that mixes two runs, internal failures told from bad input.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cellplan/collision_scene.h"
#include "cellplan/planner.h"
#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
  return s.replace(pos, from.size(), to);
}

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  int run(const std::string& args, std::string* out, const std::string& env = "") {
    return testing::run_command(env + " " + std::string(CELLPLAN_BINARY) + " " + args, out);
  }
  /// Bad input: exit 2, one line naming the field (and file and line where it has one),
  /// nothing written.
  void expect_bad(const std::string& cell_text, const std::string& field, const std::string& says = "") {
    const std::string cell = write("cell.yaml", cell_text);
    std::string out;
    EXPECT_EQ(run("plan '" + cell + "' --out '" + dir_ + "/out'", &out), 2) << out;
    EXPECT_NE(out.find(field), std::string::npos) << out;
    EXPECT_NE(out.find(says), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_FALSE(fs::exists(dir_ + "/out"));
  }
  std::string dir_;
};

TEST_F(Hostile, HugeOrNonFiniteNumbersAreRefused) {
  const std::string t = testing::paper_cell_text();
  // Exit 0 with "cycle time inf" before: the stretch factor overflowed.
  expect_bad(replace(t, "timing: {method: sotos}", "timing: {method: sotos, stretch: 1e308}"), "planner.timing.stretch",
             "at most 100");
  // Non-finite torques before.
  expect_bad(replace(t, "  seed: 1\n", "  seed: 1\n  dynamics: {gravity: [1e308, 0, 1e308]}\n"), "planner.dynamics.gravity[0]",
             "between");
  // Eigen's Jacobi transform never ended on these.
  expect_bad(replace(t, "pose: {xyz: [0.0, 0.42, 0.0], rpy: [0, 0, 0]}", "pose: {xyz: [1e20, 1e308, 0]}"), "objects[1].pose.xyz[0]",
             "between");
  expect_bad(replace(t, "  - name: obstacle\n    mesh: " + testing::source_path("meshes/obstacle.stl"),
                     "  - name: obstacle\n    box: [1e308, 1e308, 1e-9]"),
             "objects[1].box[0]", "between");
  // The free-axis loop never advanced.
  expect_bad(replace(t, "  start: [", "  free_axis: {step_deg: 1e-300}\n  start: ["), "task.free_axis.step_deg", "between");
  expect_bad(replace(t, "  start: [", "  free_axis: {range_deg: [-1e308, 0]}\n  start: ["), "task.free_axis.range_deg[0]",
             "between");
  expect_bad(replace(t, "  start: [", "  free_axis: {step_deg: 0.05, range_deg: [-360, 360]}\n  start: ["),
             "task.free_axis.step_deg", "cap of 3600");
  // 238 MB of report data before.
  expect_bad(replace(t, "timing: {method: sotos}", "timing: {method: sotos, output_samples: 20000}"),
             "planner.timing.output_samples", "between 1 and 10000");
  // Silently clamped before.
  expect_bad(replace(t, "  seed: 1\n", "  seed: 18446744073709551615\n"), "planner.seed", "out of range");
  // A mesh scale of 0 or −1 was accepted.
  expect_bad(replace(t, "mesh: " + testing::source_path("meshes/tray.stl"), "mesh: " + testing::source_path("meshes/tray.stl") + "\n    scale: 0"),
             "objects[0].scale", "between");
  expect_bad(replace(t, "mesh: " + testing::source_path("meshes/tray.stl"), "mesh: " + testing::source_path("meshes/tray.stl") + "\n    scale: -1"),
             "objects[0].scale", "between");
}

TEST_F(Hostile, SeedOnTheCommandLineMustFit) {
  std::string out;
  EXPECT_EQ(run("plan " + testing::source_path("cells/paper_pick_place.yaml") + " --out " + dir_ + "/o --seed 99999999999999999999999", &out), 2);
  EXPECT_NE(out.find("--seed"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ + "/o"));
}

TEST_F(Hostile, ASampledCheckThatMissesAPeakIsNotDelivered) {
  // SOTOS with the paper's Z-step check at Z = 1 misses q̈ peaks: the delivered motion
  // exceeds a_max. It used to exit 0 without a word; now it is exit 1 with the reason,
  // and no trajectory.csv.
  const std::string t = replace(testing::paper_cell_text(), "  timing: {method: sotos}",
                                "  timing: {method: sotos, check: sampled, z_steps: 1}\n  acceleration_limits: [1, 1, 1, 1]");
  const std::string cell = write("cell.yaml", t);
  std::string out;
  EXPECT_EQ(run("plan '" + cell + "' --out '" + dir_ + "/out'", &out), 1) << out;
  EXPECT_NE(out.find("exceeds the acceleration limit"), std::string::npos) << out;
  EXPECT_NE(out.find("sampled"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ + "/out/plan.json"));
  EXPECT_FALSE(fs::exists(dir_ + "/out/trajectory.csv"));
  EXPECT_EQ(testing::read_json(dir_ + "/out/plan.json")["status"], "limits_exceeded");
}

TEST_F(Hostile, ADeeplyNestedUrdfIsRefusedNotACrash) {
  // 30 000 nested elements overflowed the stack (SIGSEGV) before.
  std::string urdf = "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\">";
  for (int i = 0; i < 30000; ++i) urdf += "<x>";
  for (int i = 0; i < 30000; ++i) urdf += "</x>";
  urdf += "</link></robot>\n";
  const std::string path = write("deep.urdf", urdf);
  const std::string t = replace(testing::paper_cell_text(), testing::source_path("cells/robots/paper_arm.urdf"), path);
  const std::string cell = write("cell.yaml", t);
  std::string out;
  EXPECT_EQ(run("plan '" + cell + "' --out '" + dir_ + "/out'", &out), 2) << out;
  EXPECT_NE(out.find("deep.urdf:2:"), std::string::npos) << out;
  EXPECT_NE(out.find("nested deeper than 64"), std::string::npos) << out;
}

TEST_F(Hostile, DevicesPipesAndFoldersAreNotReadAsFiles) {
  const std::string t = testing::paper_cell_text();
  const std::string urdf = testing::source_path("cells/robots/paper_arm.urdf");
  // /dev/zero read forever; a FIFO blocked.
  expect_bad(replace(t, urdf, "/dev/zero"), "robot.urdf", "not a regular file");
  const std::string fifo = dir_ + "/fifo.urdf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_bad(replace(t, urdf, fifo), "robot.urdf", "not a regular file");
  // A folder given as a file, a name too long, a loop of symbolic links: FILE:LINE: FIELD.
  fs::create_directories(dir_ + "/folder.urdf");
  expect_bad(replace(t, urdf, dir_ + "/folder.urdf"), "cell.yaml:14: robot.urdf", "not a regular file");
  expect_bad(replace(t, urdf, dir_ + "/" + std::string(5000, 'x') + ".urdf"), "cell.yaml:14: robot.urdf", "");
  fs::create_symlink(dir_ + "/loop_b", dir_ + "/loop_a");
  fs::create_symlink(dir_ + "/loop_a", dir_ + "/loop_b");
  expect_bad(replace(t, urdf, dir_ + "/loop_a"), "cell.yaml:14: robot.urdf", "");
  std::string out;
  EXPECT_EQ(run("plan /dev/zero --out " + dir_ + "/o", &out), 2) << out;
  EXPECT_NE(out.find("not a regular file"), std::string::npos) << out;
}

/// A closed mesh of about `triangles` triangles (a latitude–longitude sphere), binary STL.
void write_sphere_stl(const std::string& path, int n, double radius) {
  std::ofstream f(path, std::ios::binary);
  const char header[80] = {0};
  f.write(header, 80);
  const std::uint32_t count = static_cast<std::uint32_t>(2 * n * n);
  f.write(reinterpret_cast<const char*>(&count), 4);
  auto point = [&](int i, int j) {
    const double th = M_PI * i / n, ph = 2 * M_PI * j / n;
    return std::array<float, 3>{static_cast<float>(radius * std::sin(th) * std::cos(ph)),
                                static_cast<float>(radius * std::sin(th) * std::sin(ph)), static_cast<float>(radius * std::cos(th))};
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const std::array<float, 3> a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      const std::array<float, 3>* tris[2][3] = {{&a, &b, &c}, {&a, &c, &d}};
      for (const auto& tri : tris) {
        const float normal[3] = {0, 0, 0};
        f.write(reinterpret_cast<const char*>(normal), 12);
        for (const std::array<float, 3>* v : tri) f.write(reinterpret_cast<const char*>(v->data()), 12);
        const char attr[2] = {0, 0};
        f.write(attr, 2);
      }
    }
  }
}

TEST_F(Hostile, LargeMeshesStayFastAndTooLargeOnesAreRefused) {
  // 100 000 triangles took 205 s before; now the scene builds in near-linear time (the
  // ctest timeout catches a regression), and above the cap the mesh is refused.
  write_sphere_stl(dir_ + "/big.stl", 224, 0.03);  // 100 352 triangles
  const std::string t = replace(testing::paper_cell_text(), testing::source_path("meshes/obstacle.stl"), dir_ + "/big.stl");
  const std::string cell = write("cell.yaml", t);
  std::string out;
  const int status = run("check '" + cell + "'", &out);
  EXPECT_TRUE(status == 0 || status == 1) << out;
  write_sphere_stl(dir_ + "/huge.stl", 320, 0.03);  // 204 800 triangles
  expect_bad(replace(t, dir_ + "/big.stl", dir_ + "/huge.stl"), "objects[1].mesh", "cap of 200000");
}

TEST_F(Hostile, AnOutputFolderNeverMixesTwoRuns) {
  const std::string out_dir = dir_ + "/out";
  std::string out;
  ASSERT_EQ(run("plan " + testing::source_path("cells/paper_pick_place.yaml") + " --out " + out_dir + " --quiet", &out), 0) << out;
  ASSERT_TRUE(fs::exists(out_dir + "/trajectory.csv"));
  // Then an unreachable plan into the same folder: the old trajectory.csv must go.
  const std::string far = write("far.yaml", replace(testing::paper_cell_text(), "{r: 0.28,  zeta: 0.40", "{r: 0.95,  zeta: 0.40"));
  EXPECT_EQ(run("plan '" + far + "' --out " + out_dir + " --quiet", &out), 1) << out;
  EXPECT_FALSE(fs::exists(out_dir + "/trajectory.csv"));
  EXPECT_EQ(testing::read_json(out_dir + "/plan.json")["status"], "unreachable");
  // The manifest names exactly the files there.
  std::set<std::string> listed, present;
  std::istringstream manifest(testing::read_file(out_dir + "/.cellplan-output"));
  for (std::string line; std::getline(manifest, line);) listed.insert(line);
  for (const auto& e : fs::directory_iterator(out_dir)) present.insert(e.path().filename().string());
  present.erase(".cellplan-output");
  EXPECT_EQ(listed, present);
}

TEST_F(Hostile, KilledWhileWritingLeavesOneCompleteSet) {
  // SIGKILL at 25 moments during a run that overwrites a previous one: the folder always
  // holds the files its manifest names — the old set or the new — and the next run
  // removes what the killed one left.
  const std::string out_dir = dir_ + "/out";
  const std::string cell = testing::source_path("cells/paper_pick_place.yaml");
  std::string out;
  ASSERT_EQ(run("plan " + cell + " --out " + out_dir + " --quiet", &out), 0) << out;
  for (int k = 0; k < 25; ++k) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::execl(CELLPLAN_BINARY, CELLPLAN_BINARY, "plan", cell.c_str(), "--out", out_dir.c_str(), "--quiet", "--seed",
              std::to_string(k + 2).c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(2000 * k + 500));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(fs::exists(out_dir + "/.cellplan-output")) << "kill " << k;
    std::set<std::string> listed, present;
    std::istringstream manifest(testing::read_file(out_dir + "/.cellplan-output"));
    for (std::string line; std::getline(manifest, line);) listed.insert(line);
    for (const auto& e : fs::directory_iterator(out_dir)) present.insert(e.path().filename().string());
    present.erase(".cellplan-output");
    EXPECT_EQ(listed, present) << "kill " << k;
    for (const std::string& f : present) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  }
  ASSERT_EQ(run("plan " + cell + " --out " + out_dir + " --quiet", &out), 0) << out;
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".cellplan-tmp-"), std::string::npos) << e.path();
  }
}

TEST_F(Hostile, OutIsRefusedAtTheRootAFileASymlinkOrAForeignFolder) {
  const std::string cell = testing::source_path("cells/paper_pick_place.yaml");
  std::string out;
  EXPECT_EQ(run("plan " + cell + " --out /", &out), 2);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  write("file.txt", "x");
  EXPECT_EQ(run("plan " + cell + " --out " + dir_ + "/file.txt", &out), 2);
  EXPECT_NE(out.find("not a folder"), std::string::npos) << out;
  fs::create_directories(dir_ + "/mine");
  write("mine/notes.txt", "my notes");
  EXPECT_EQ(run("plan " + cell + " --out " + dir_ + "/mine", &out), 2);
  EXPECT_NE(out.find("did not write"), std::string::npos) << out;
  EXPECT_EQ(testing::read_file(dir_ + "/mine/notes.txt"), "my notes");  // untouched
  fs::create_directory_symlink(dir_ + "/mine", dir_ + "/link");
  EXPECT_EQ(run("plan " + cell + " --out " + dir_ + "/link", &out), 2);
  EXPECT_NE(out.find("symbolic link"), std::string::npos) << out;
}

TEST_F(Hostile, AnInternalFailureIsNotCalledBadInput) {
  std::string out;
  const std::string cell = testing::source_path("cells/paper_pick_place.yaml");
  EXPECT_EQ(run("plan " + cell + " --out " + dir_ + "/o", &out, "CELLPLAN_FAULT=out_of_memory"), 3);
  EXPECT_NE(out.find("internal error: out of memory"), std::string::npos) << out;
  EXPECT_EQ(run("check " + cell, &out, "CELLPLAN_FAULT=internal"), 3);
  EXPECT_NE(out.find("internal error"), std::string::npos) << out;
  EXPECT_EQ(out.find("bad input"), std::string::npos) << out;
}

TEST_F(Hostile, UrdfdomErrorsNameTheLine) {
  const std::string urdf = write("bad.urdf",
                                 "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\"/>\n"
                                 "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"nolink\"/>"
                                 "<limit lower=\"0\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n</robot>\n");
  const std::string cell = write("cell.yaml", "cellplan: 1\nrobot: {urdf: " + urdf +
                                                  ", tool_link: a}\ntask: {coordinates: cartesian, orientation: none, points: [{x: 0, y: 0, z: 0}]}\n");
  std::string out;
  EXPECT_EQ(run("plan '" + cell + "' --out " + dir_ + "/o", &out), 2);
  EXPECT_NE(out.find("bad.urdf:4:"), std::string::npos) << out;
}

TEST(MotionCheck, ACheckThatReachesItsCapIsNotFree) {
  // With a cap of one advancement step, a motion that passes close to the obstacle
  // cannot be proven free: it must be reported infeasible, not free.
  const Cell& cell = testing::paper_cell();
  CollisionOptions options = cell.planner.collision;
  options.max_advancement_steps = 1;
  const CollisionScene scene(cell, options);
  CollisionChecker checker(scene);
  const Plan plan = plan_cell(cell);
  ASSERT_TRUE(plan.path.found);
  const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(plan.graph.config(0, plan.path.sequence[0]), 4);
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(plan.graph.config(10, plan.path.sequence[10]), 4);
  const MotionReport r = checker.check_motion(a, b);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.undecided || r.contact.distance <= 1e-9);
}

}  // namespace
}  // namespace cellplan
