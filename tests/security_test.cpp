// Security and data safety (issue 29): what a hostile cell, plan folder, URDF, package,
// mesh or shard file can and cannot do. Each case runs the real command line and asserts
// the exit status, what was written or kept, and the form of the message; the export
// cases parse every line of the program as a statement or a comment.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cellplan/controller_export.h"
#include "cellplan/error.h"
#include "cellplan/sweep.h"
#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status;
  std::string output;
};
CliRun cli(const std::string& args) {
  CliRun r;
  r.status = testing::run_command(std::string(CELLPLAN_BINARY) + " " + args + " 2>&1", &r.output);
  return r;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
  return s.replace(pos, from.size(), to);
}

/// The one-line message form: "cellplan: error: FILE:LINE: FIELD: message", a single line.
void expect_one_line_error(const CliRun& r, const std::string& located) {
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.rfind("cellplan: error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find(located), std::string::npos) << "expected '" << located << "' in: " << r.output;
}

/// Every entry of a folder with its content, to show that nothing changed.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    out[e.path().string()] = e.is_regular_file() ? testing::read_file(e.path().string()) : std::string("<") + "dir>";
  }
  return out;
}

// ---------------------------------------------------------------- controller programs

/// Text made to break out of any of the three languages' comments and strings.
const char* kHostile = R"(x\nsystem_halt()\n$OUT[7] = TRUE\nHALT\n;\"'#!&\\    SetDO doDanger, 1;\r\n    Stop;\n!)";

struct Format {
  const char* name;
  const char* cell;       // the shipped cell it exports
  const char* extension;  // of the program
  char comment;           // the language's comment character
  std::regex statement;   // every statement line the exporter writes
};

const std::vector<Format>& formats() {
  static const std::vector<Format> f = {
      {"urscript", "ur5e_pick_place.yaml", ".script", '#',
       std::regex(R"(^(def cellplan_\w+\(\):|end|set_tcp\(p\[[-0-9., e]+\]\)|set_payload\([-0-9.e]+, \[[-0-9., e]+\]\)|)"
                  R"(movej\(\[[-0-9., e]+\], a=[0-9.]+, v=[0-9.]+(, t=[0-9.e-]+, r=[0-9.]+)?\)|)"
                  R"(servoj\(\[[-0-9., e]+\], 0, 0, [0-9.e-]+, 0\.1, 300\)|set_standard_digital_out\([0-7], (True|False)\)|)"
                  R"(sleep\([0-9.e-]+\)|stopj\(4\.0\))$)")},
      {"rapid", "irb2400_pick_place.yaml", ".mod", '!',
       std::regex(R"(^(MODULE \w+|ENDMODULE|PROC main\(\)|ENDPROC|PERS tooldata \w+ := \[TRUE, \[\[[-0-9., \[\]]+\], \[[-0-9., \[\]E+]+\]\];|)"
                  R"(PERS loaddata \w+ := \[[-0-9., \[\]E+]+\];|CONST jointtarget \w+ := \[\[[-0-9., ]+\], \[[0-9E+, ]+\]\];|)"
                  R"(MoveAbsJ \w+\\NoEOffs, v[0-9]+(\\T:=[0-9.]+)?, (fine|z[0-9]+), \w+;|SetDO \w+, [01];|WaitTime [0-9.]+;|)"
                  R"(GripLoad \w+;)$)")},
      {"krl", "kr6_pick_place.yaml", ".src", ';',
       std::regex(R"(^(&ACCESS RVP|&REL 1|DEF \w+\( \)|END|DEFDAT \w+ PUBLIC|ENDDAT|)"
                  R"(DECL E6AXIS XP[0-9]+=\{(A[1-6] [-0-9.]+,){6}E1 0\.0,E2 0\.0,E3 0\.0,E4 0\.0,E5 0\.0,E6 0\.0\}|)"
                  R"(\$TOOL = \{[-XYZABC0-9., ]+\}|\$LOAD = \{M [-0-9.]+, CM \{[-XYZABC0-9., ]+\}, J \{[-XYZ0-9., ]+\}\}|)"
                  R"(\$APO\.CDIS = 10\.0|SPTP XP[0-9]+( WITH (\$VEL_AXIS\[[1-6]\] = SVEL_JOINT\([0-9.]+\)(, )?){6}( C_SPL)?)?|)"
                  R"(\$OUT\[[0-9]+\] = (TRUE|FALSE)|WAIT SEC [0-9.]+)$)")},
  };
  return f;
}

/// The statement lines of a program (comments cut off at the language's comment
/// character, blank lines dropped), each checked against the exporter's statement forms,
/// with the identifiers a label or a tool name shapes normalised.
std::vector<std::string> statements(const std::string& program, const Format& f, const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(program);
  for (std::string line; std::getline(in, line);) {
    std::string code = line.substr(0, line.find(f.comment));
    code.erase(0, code.find_first_not_of(' '));
    code.erase(code.find_last_not_of(' ') + 1);
    if (code.empty()) continue;
    EXPECT_TRUE(std::regex_match(code, f.statement)) << f.name << ": not a statement the exporter writes: '" << code << "'";
    code = std::regex_replace(code, std::regex(R"(\bjt([0-9]+)_\w*)"), "jt$1");
    code = std::regex_replace(code, std::regex(R"(\bt_\w+)"), "t_");
    out.push_back(std::regex_replace(code, std::regex("^(def cellplan_|MODULE |DEF |DEFDAT )" + name), "$1NAME"));
  }
  return out;
}

/// The shipped cell with hostile text as its name, its tool's name and its pick and place labels.
std::string hostile_cell(const std::string& cell, const std::string& text) {
  std::string t = testing::read_file(testing::source_path("cells/" + cell));
  t = std::regex_replace(t, std::regex("urdf: robots/"), "urdf: " + testing::source_path("cells/robots/"));
  t = std::regex_replace(t, std::regex("mesh: \\.\\./meshes/"), "mesh: " + testing::source_path("meshes/"));
  t = std::regex_replace(t, std::regex("\nname: [^\n]*"), "\nname: \"" + text + "\"");
  t = std::regex_replace(t, std::regex("\ntool:\n  name: [^\n]*"), "\ntool:\n  name: \"" + text + "\"");
  t = std::regex_replace(t, std::regex("  pick: *\\{"), "  pick: {label: \"" + text + " pick\", ");
  t = std::regex_replace(t, std::regex("  place: *\\{"), "  place: {label: \"" + text + " place\", ");
  return t;
}

TEST(SecurityTest, CellTextCannotAddAStatementToAnyControllerProgram) {
  const std::string dir = testing::make_temp_dir();
  for (const Format& f : formats()) {
    SCOPED_TRACE(f.name);
    std::map<std::string, std::vector<std::string>> programs;
    for (const std::string& which : {std::string("benign"), std::string("hostile")}) {
      const std::string cell = write(dir + "/" + which + "_" + f.name + ".yaml", hostile_cell(f.cell, which == "benign" ? "x" : kHostile));
      const CliRun planned = cli("plan '" + cell + "' --out '" + dir + "/" + which + "_" + f.name + "' --quiet --export " + f.name);
      ASSERT_EQ(planned.status, 0) << planned.output;
      // Named after the cell: the program's file name is an identifier whatever the name.
      std::string program;
      for (const auto& e : fs::directory_iterator(dir + "/" + which + "_" + f.name)) {
        if (e.path().extension() == f.extension) program = e.path().string();
      }
      ASSERT_FALSE(program.empty());
      EXPECT_TRUE(std::regex_match(fs::path(program).stem().string(), std::regex("[a-z][a-z0-9_]{0,23}"))) << program;
      std::string text = testing::read_file(program);
      if (std::string(f.name) == "krl") text += testing::read_file(fs::path(program).replace_extension(".dat").string());
      if (which == "hostile") {
        for (const char* danger : {"\nHALT", "\n    Stop;", "\n$OUT[7]", "\"", "\r"}) {
          EXPECT_EQ(text.find(danger), std::string::npos) << danger;
        }
      }
      programs[which] = statements(text, f, fs::path(program).stem().string());
    }
    // The hostile names change comments and nothing else: the same statements, line for line.
    EXPECT_EQ(programs["hostile"], programs["benign"]);
    EXPECT_GT(programs["benign"].size(), 10u);
  }
  fs::remove_all(dir);
}

TEST(SecurityTest, ProgramTextKeepsOnlySafeCharactersAndABoundedLength) {
  for (ExportFormat f : {ExportFormat::kUrscript, ExportFormat::kRapid, ExportFormat::kKrl}) {
    const std::string t = program_text(f, std::string(kHostile) + std::string(200, 'y'));
    EXPECT_LE(t.size(), 60u);
    EXPECT_EQ(t.find_first_of("\n\r\"'#!;&$\\"), std::string::npos) << t;
    EXPECT_EQ(program_text(f, "P2 pick (left), 0.3 m"), "P2 pick (left), 0.3 m");  // readable text stays
    EXPECT_EQ(program_text(f, "Greifer \xc3\xbc"), "Greifer __");                 // non-ASCII bytes are not trusted
  }
}

/// A planned KR 6 folder whose plan.json is edited by `edit` before export.
CliRun export_after_edit(const std::string& dir, const std::function<void(nlohmann::ordered_json&)>& edit, const std::string& out) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(testing::read_file(dir + "/plan/plan.json"));
  edit(j);
  fs::remove_all(dir + "/edited");
  fs::copy(dir + "/plan", dir + "/edited");
  write(dir + "/edited/plan.json", j.dump(2));
  return cli("export '" + dir + "/edited' --format rapid --out '" + out + "'");
}

TEST(SecurityTest, ExportValidatesAnEditedPlanFolderAsTheLoaderValidatesACell) {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = write(dir + "/irb.yaml", hostile_cell("irb2400_pick_place.yaml", "x"));
  ASSERT_EQ(cli("plan '" + cell + "' --out '" + dir + "/plan' --quiet").status, 0);
  const std::string out = dir + "/prog.mod";
  const std::vector<std::pair<std::function<void(nlohmann::ordered_json&)>, std::string>> cases = {
      {[](auto& j) { j["controller"]["gripper_output"] = "doGripper, 1;\n    Stop;\n    SetDO x"; }, "plan.json: controller.gripper_output"},
      {[](auto& j) { j["controller"]["offsets"][0] = 1e308; }, "plan.json: controller.offsets[0]"},
      {[](auto& j) { j["controller"]["signs"][2] = 3; }, "plan.json: controller.signs[2]"},
      {[](auto& j) { j["controller"]["vendor"] = "fanuc"; }, "plan.json: controller.vendor"},
      {[](auto& j) { j["controller"]["j23_coupled"] = "yes"; }, "plan.json: controller.j23_coupled"},
      {[](auto& j) { j["sequence_configurations"][1][0] = 1e300; }, "plan.json: sequence_configurations[1][0]"},
      {[](auto& j) { j["duration"] = -1; }, "plan.json: duration"},
      {[](auto& j) { j["tool"]["mass"] = -5; }, "plan.json: tool.mass"},
      {[](auto& j) { j["velocity_limits"][0] = 0; }, "plan.json: velocity_limits[0]"},
      {[](auto& j) { j["events"][0]["duration"] = 1e300; }, "plan.json: events[0].duration"},
  };
  for (const auto& [edit, located] : cases) {
    const CliRun r = export_after_edit(dir, edit, out);
    expect_one_line_error(r, located);
    EXPECT_FALSE(fs::exists(out)) << located;

  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- output targets

TEST(SecurityTest, OutputsNeverReplaceADeviceAFifoOrALink) {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = write(dir + "/kr6.yaml", hostile_cell("kr6_pick_place.yaml", "x"));
  ASSERT_EQ(cli("plan '" + cell + "' --out '" + dir + "/plan' --quiet").status, 0);
  const std::string fifo = dir + "/prog.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const CliRun to_fifo = cli("export '" + dir + "/plan' --format csv --out '" + fifo + "'");
  expect_one_line_error(to_fifo, "--out: '" + fifo + "' exists and is a FIFO");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO is still there";
  // A character device (the test does not touch /dev/null itself: a link to it).
  fs::create_symlink("/dev/null", dir + "/null.csv");
  expect_one_line_error(cli("export '" + dir + "/plan' --format csv --out '" + dir + "/null.csv'"), "is a symbolic link");
  EXPECT_TRUE(fs::is_symlink(dir + "/null.csv"));
  expect_one_line_error(cli("export '" + dir + "/plan' --format csv --out /dev/null"), "'/dev/null' exists and is a device");
  // KRL writes .src and .dat: a FIFO at the .dat refuses both before either is written.
  ASSERT_EQ(::mkfifo((dir + "/p.dat").c_str(), 0644), 0);
  expect_one_line_error(cli("export '" + dir + "/plan' --format krl --out '" + dir + "/p.src'"), "p.dat' exists and is a FIFO");
  EXPECT_FALSE(fs::exists(dir + "/p.src"));
  // bench --ompl-log likewise.
  expect_one_line_error(cli("bench '" + cell + "' --repeat 1 --ompl-log '" + fifo + "'"), "--ompl-log: '" + fifo + "' exists and is a FIFO");
  fs::remove_all(dir);
}

TEST(SecurityTest, ReplanningNeverDeletesAFileCellplanDidNotWrite) {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = write(dir + "/paper.yaml", testing::paper_cell_text());
  ASSERT_EQ(cli("plan '" + cell + "' --out '" + dir + "/out' --quiet").status, 0);
  write(dir + "/out/notes.txt", "my notes\n");
  const auto before = snapshot(dir + "/out");
  const CliRun again = cli("plan '" + cell + "' --out '" + dir + "/out' --quiet");
  expect_one_line_error(again, "--out: '" + dir + "/out' holds 'notes.txt', which cellplan did not write there");
  EXPECT_EQ(snapshot(dir + "/out"), before) << "the folder as it was";
  // Without the foreign file the re-plan goes ahead, and a folder with a subfolder is refused too.
  fs::remove(dir + "/out/notes.txt");
  ASSERT_EQ(cli("plan '" + cell + "' --out '" + dir + "/out' --quiet").status, 0);
  fs::create_directory(dir + "/out/mine");
  expect_one_line_error(cli("plan '" + cell + "' --out '" + dir + "/out' --quiet"), "holds 'mine'");
  EXPECT_TRUE(fs::is_directory(dir + "/out/mine"));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- messages

TEST(SecurityTest, AFileThatIsNotACellIsRefusedWithoutAnyOfItsText) {
  const std::string dir = testing::make_temp_dir();
  const std::string secret = "root:$6$SECRET-HASH-TOKEN:19000:0:99999:7:::";
  for (const std::string& text : {secret + "\nbin:x:1:1\n", "password: " + secret + "\n", "- " + secret + "\n", std::string("{")}) {
    const std::string file = write(dir + "/shadow", text);
    const CliRun r = cli("check '" + file + "'");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(r.output.find("SECRET"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("bin:x"), std::string::npos) << r.output;
  }
  const CliRun r = cli("check '" + write(dir + "/shadow", secret + "\n") + "'");
  expect_one_line_error(r, "shadow: not a cellplan cell file");
  // A sweep pointing at it: the same refusal, none of its text.
  write(dir + "/sweep.yaml", "cellplan_sweep: 1\ncell: shadow\nparameters:\n  - {name: v, path: planner.seed, mode: set, values: [1]}\n");
  const CliRun s = cli("sweep '" + dir + "/sweep.yaml' --out '" + dir + "/sw'");
  EXPECT_EQ(s.status, 2) << s.output;
  EXPECT_EQ(s.output.find("SECRET"), std::string::npos) << s.output;
  fs::remove_all(dir);
}

TEST(SecurityTest, AMessageQuotesAtMostFortyCharactersOfATokenEscaped) {
  const std::string dir = testing::make_temp_dir();
  const std::string token = "abc\x01" + std::string(100, 'z');
  const std::string cell = write(dir + "/c.yaml", replace(testing::paper_cell_text(), "metric: time", "metric: \"" + std::string("abc\\x01") + std::string(100, 'z') + "\""));
  const CliRun r = cli("check '" + cell + "'");
  expect_one_line_error(r, "planner.metric");
  EXPECT_NE(r.output.find("'abc\\x01" + std::string(36, 'z') + "...'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(std::string(37, 'z')), std::string::npos) << r.output;
  EXPECT_EQ(excerpt("a\nb"), "'a\\nb'");
  // Whatever a message is made of, what() is one line.
  EXPECT_EQ(std::string(InputError("f", 3, "x", "one\ntwo\r").what()), "f:3: x: one\\ntwo\\r");
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- packages and mesh paths

/// A package folder `pkg` (with package.xml) in dir holding the paper arm's URDF, whose
/// column mesh is named by `column` (the other meshes by package://).
std::string package_with_urdf(const std::string& dir, const std::string& column) {
  fs::create_directories(dir + "/pkg/urdf");
  fs::create_directories(dir + "/pkg/meshes");
  for (const auto& e : fs::directory_iterator(testing::source_path("meshes/paper_arm"))) fs::copy_file(e.path(), dir + "/pkg/meshes/" + e.path().filename().string());
  write(dir + "/pkg/package.xml", "<?xml version=\"1.0\"?>\n<package format=\"2\"><name>pkg</name><version>1.0.0</version></package>\n");
  std::string urdf = testing::read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  urdf = std::regex_replace(urdf, std::regex("\\.\\./\\.\\./meshes/paper_arm/"), "package://pkg/meshes/");
  urdf = replace(urdf, "package://pkg/meshes/column.stl", column);
  return write(dir + "/pkg/urdf/arm.urdf", urdf);
}

std::string cell_for(const std::string& urdf, const std::string& extra = "") {
  std::string t = testing::paper_cell_text();
  t = std::regex_replace(t, std::regex("urdf: [^\n]*"), "urdf: " + urdf + extra);
  return t;
}

TEST(SecurityTest, APackageUriStaysInsideItsPackage) {
  const std::string dir = testing::make_temp_dir();
  fs::copy_file(testing::source_path("meshes/paper_arm/column.stl"), dir + "/secret.stl");
  // `..` out of the package.
  std::string urdf = package_with_urdf(dir, "package://pkg/../secret.stl");
  CliRun r = cli("check '" + write(dir + "/cell.yaml", cell_for(urdf)) + "'");
  expect_one_line_error(r, "arm.urdf:");
  EXPECT_NE(r.output.find("'package://pkg/../secret.stl' leaves the folder of package 'pkg'"), std::string::npos) << r.output;
  // A symbolic link inside the package that leads out of it.
  fs::create_symlink(dir + "/secret.stl", dir + "/pkg/meshes/linked.stl");
  urdf = package_with_urdf(dir + "/b", "package://pkg/meshes/../../../secret.stl");
  fs::create_symlink(dir + "/secret.stl", dir + "/b/pkg/meshes/linked.stl");
  write(urdf, replace(testing::read_file(urdf), "package://pkg/meshes/../../../secret.stl", "package://pkg/meshes/linked.stl"));
  r = cli("check '" + write(dir + "/b/cell.yaml", cell_for(urdf)) + "'");
  expect_one_line_error(r, "'package://pkg/meshes/linked.stl' leaves the folder of package 'pkg'");
  // file:// and absolute paths outside the URDF's, the cell's and the packages' folders.
  for (const std::string& name : {"file://" + dir + "/secret.stl", dir + "/secret.stl"}) {
    urdf = package_with_urdf(dir + "/c", name);
    r = cli("check '" + write(dir + "/c/pkg/urdf/cell.yaml", cell_for(urdf)) + "'");
    expect_one_line_error(r, "is outside the folders a mesh may come from");
    fs::remove_all(dir + "/c");
  }
  // ... and the same file allowed once its folder is one of robot.packages.
  urdf = package_with_urdf(dir + "/d", dir + "/secret.stl");
  r = cli("check '" + write(dir + "/d/cell.yaml", cell_for(urdf, "\n  packages: {extra: " + dir + "}")) + "'");
  EXPECT_NE(r.status, 2) << r.output;
  // A package's own files load (the shipped form).
  urdf = package_with_urdf(dir + "/e", "package://pkg/meshes/column.stl");
  r = cli("check '" + write(dir + "/e/cell.yaml", cell_for(urdf)) + "'");
  EXPECT_NE(r.status, 2) << r.output;
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- URDF numbers and meshes

TEST(SecurityTest, UrdfNumbersOutsideTheResourcePolicyAreRefusedAtOnce) {
  const std::string dir = testing::make_temp_dir();
  std::string arm = testing::read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  arm = std::regex_replace(arm, std::regex("\\.\\./\\.\\./meshes/"), testing::meshes_from_temp_dir());
  const std::string limit = R"(<limit lower="-1.5707963267948966" upper="1.5707963267948966")";
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases = {
      {{limit, R"(<limit lower="-1.5707963267948966" upper="1e308")"}, "<limit upper>: must be between -100 and 100 rad"},
      {{limit, R"(<limit lower="-1e308" upper="1.5707963267948966")"}, "<limit lower>: must be between -100 and 100 rad"},
      {{limit, R"(<limit lower="-1.5707963267948966" upper="1e6")"}, "<limit upper>"},
      {{R"(<origin xyz="0 0 0.45" rpy="0 0 0"/>)", R"(<origin xyz="0 0 1e6" rpy="0 0 0"/>)"}, "<origin> xyz: must be between -100 and 100 m"},
      {{R"(<mass value=")", R"(<mass value="-)"}, "<mass value>"},
      {{R"(ixx=")", R"(ixx="-)"}, "<inertia>: not a body's inertia"},
  };
  for (const auto& [edit, message] : cases) {
    const std::string urdf = write(dir + "/arm.urdf", replace(arm, edit.first, edit.second));
    const CliRun r = cli("check '" + write(dir + "/cell.yaml", cell_for(urdf)) + "'");
    expect_one_line_error(r, "arm.urdf:");
    EXPECT_NE(r.output.find(message), std::string::npos) << message << "\n" << r.output;
  }
  // Every inertia -1, the triangle inequality broken, primitives of no or endless size.
  const std::string link = R"(<link name="extra"><inertial><mass value="1"/><inertia ixx="INERTIA"/></inertial>GEOMETRY</link>
  <joint name="fix" type="fixed"><parent link="base_link"/><child link="extra"/></joint>)";
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> bodies = {
      {{R"(-1" ixy="0" ixz="0" iyy="-1" iyz="0" izz="-1)", ""}, "a principal moment is negative"},
      {{R"(0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="1)", ""}, "break the triangle inequality"},
      {{R"(1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1)", R"(<collision><geometry><box size="-1 1 1"/></geometry></collision>)"}, "<box size>"},
      {{R"(1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1)", R"(<collision><geometry><cylinder radius="1e308" length="1"/></geometry></collision>)"},
       "<cylinder radius>: must be between"},
      {{R"(1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1)", R"(<collision><geometry><sphere radius="0"/></geometry></collision>)"}, "<sphere radius>"},
  };
  for (const auto& [parts, message] : bodies) {
    std::string extra = replace(replace(link, "INERTIA", parts.first), "GEOMETRY", parts.second);
    const std::string urdf = write(dir + "/arm.urdf", replace(arm, "</robot>", extra + "\n</robot>"));
    const CliRun r = cli("check '" + write(dir + "/cell.yaml", cell_for(urdf)) + "'");
    expect_one_line_error(r, "link 'extra'");
    EXPECT_NE(r.output.find(message), std::string::npos) << message << "\n" << r.output;
  }
  fs::remove_all(dir);
}

/// A binary STL of `count` copies of one triangle plus a closed box.
std::string repeated_triangle_stl(std::uint32_t count) {
  std::string s(80, '\0');
  auto u32 = [&](std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  auto f32 = [&](float v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  u32(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 0.1f, 0.f, 0.f, 0.f, 0.1f, 0.f}) f32(v);
    s.append(2, '\0');
  }
  return s;
}

TEST(SecurityTest, AMeshOfRepeatedTrianglesIsRefusedNotPlannedForMinutes) {
  const std::string dir = testing::make_temp_dir();
  write(dir + "/many.stl", repeated_triangle_stl(100000));
  // As an object of the cell (the tray).
  const std::string cell = write(dir + "/c.yaml", std::regex_replace(testing::paper_cell_text(), std::regex("mesh: [^\n]*tray.stl"), "mesh: many.stl"));
  CliRun r = cli("check '" + cell + "'");
  expect_one_line_error(r, "c.yaml:");
  EXPECT_NE(r.output.find("is degenerate: 99999 of its 100000 triangles repeat another"), std::string::npos) << r.output;
  // As a link's mesh.
  std::string arm = testing::read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  arm = std::regex_replace(arm, std::regex("\\.\\./\\.\\./meshes/"), testing::meshes_from_temp_dir());
  arm = std::regex_replace(arm, std::regex("filename=\"[^\"]*column.stl\""), "filename=\"many.stl\"");
  r = cli("check '" + write(dir + "/cell2.yaml", cell_for(write(dir + "/arm.urdf", arm))) + "'");
  expect_one_line_error(r, "link 'column' <mesh filename>");
  EXPECT_NE(r.output.find("is degenerate"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(SecurityTest, JointRangesAndFineToolAxesAreBoundedBeforeTheyCostHours) {
  const std::string dir = testing::make_temp_dir();
  // Joint ranges of 32 turns each: a million 2π copies of every configuration, refused at load.
  std::string arm = testing::read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  arm = std::regex_replace(arm, std::regex("\\.\\./\\.\\./meshes/"), testing::meshes_from_temp_dir());
  arm = std::regex_replace(arm, std::regex(R"(lower="[^"]*" upper="[^"]*")"), R"(lower="-100" upper="100")");
  const CliRun turns = cli("check '" + write(dir + "/c.yaml", cell_for(write(dir + "/arm.urdf", arm))) + "'");
  expect_one_line_error(turns, "robot.joint_limits: the joint ranges (q1 31.831 turns");
  EXPECT_NE(turns.output.find("2π copies of each configuration, more than the cap of 4096"), std::string::npos) << turns.output;
  // A tool axis sampled every 0.5° on four seam points: Γ_L would have 2.1e8 edges, a
  // diagnosis naming the cap (exit 1), not minutes of search.
  std::string seam = testing::read_file(testing::source_path("cells/kr6_seam_900.yaml"));
  std::string head = seam.substr(0, seam.find("    - {"));
  std::string points;
  std::istringstream in(seam.substr(seam.find("    - {")));
  for (std::string line; std::getline(in, line) && points.size() < 1000 && std::count(points.begin(), points.end(), '\n') < 4;) points += line + "\n";
  head = replace(replace(head, "urdf: robots/", "urdf: " + testing::source_path("cells/robots/")), "step_deg: 10", "step_deg: 0.5");
  const CliRun graph = cli("plan '" + write(dir + "/seam.yaml", head + points) + "' --out '" + dir + "/seam' --quiet");
  EXPECT_EQ(graph.status, 1) << graph.output;
  EXPECT_NE(graph.output.find("the graph of configuration sequences would have 2.1168e+08 edges, more than the cap of 2e+08"),
            std::string::npos) << graph.output;
  EXPECT_EQ(testing::read_json(dir + "/seam/plan.json")["status"], "no_sequence");
  fs::remove_all(dir);
}

TEST(SecurityTest, APlanThatOutrunsItsTimeBudgetStopsAsAFailedPlan) {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = write(dir + "/c.yaml", replace(testing::paper_cell_text(), "planner:\n", "planner:\n  time_budget: 0.001\n"));
  const CliRun r = cli("plan '" + cell + "' --out '" + dir + "/out' --quiet");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("not planned within 0.001 s (planner.time_budget): stopped in the stage '"), std::string::npos) << r.output;
  const Json plan = testing::read_json(dir + "/out/plan.json");
  EXPECT_EQ(plan["status"], "time_budget_exceeded");
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir + "/out/report.html"));
  EXPECT_EQ(cli("check '" + cell + "'").status, 1);
  // The budget is a planner option with a range, like every other.
  expect_one_line_error(cli("check '" + write(dir + "/d.yaml", replace(testing::paper_cell_text(), "planner:\n", "planner:\n  time_budget: -1\n")) + "'"),
                        "planner.time_budget");
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- sweeps

struct SweepFolder {
  std::string dir, out;
};
SweepFolder planned_sweep() {
  SweepFolder s;
  s.dir = testing::make_temp_dir();
  s.out = s.dir + "/out";
  write(s.dir + "/sweep.yaml", "cellplan_sweep: 1\ncell: " + testing::source_path("cells/paper_pick_place.yaml") +
                                   "\nshard_size: 1\nparameters:\n  - {name: v, path: planner.velocity_limits, mode: scale, values: [0.8, 1]}\n");
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " sweep '" + s.dir + "/sweep.yaml' --out '" + s.out + "' --quiet", &out), 0) << out;
  return s;
}

TEST(SecurityTest, ATamperedShardNeverReachesTheMergedTable) {
  const SweepFolder s = planned_sweep();
  const std::string shard0 = s.out + "/shards/shard-00000.jsonl";
  ASSERT_TRUE(fs::is_regular_file(shard0)) << shard0;
  const std::string original = testing::read_file(shard0);
  const auto before = snapshot(s.out);
  auto edited = [&](const std::function<void(nlohmann::ordered_json&)>& edit) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(original);
    edit(j);
    write(shard0, j.dump() + "\n");
    const CliRun r = cli("sweep --merge '" + s.out + "'");
    write(shard0, original);
    return r;
  };
  // A row that says more than it can: a deployable row without a cycle time, a range broken.
  CliRun r = edited([](auto& j) { j["cycle_time"] = nullptr; });
  expect_one_line_error(r, ":1: deployable: a deployable variant must have a finite cycle time (variant 0)");
  r = edited([](auto& j) { j["min_clearance"] = -3; });
  expect_one_line_error(r, ":1: min_clearance: must be between 0 and 1000");
  r = edited([](auto& j) { j["parameters"]["v"] = 0.5; });
  expect_one_line_error(r, "parameters: are not the sweep's values of variant 0");
  // The faster variant 0 said to be faster still: the re-planned best disagrees, exit 1.
  r = edited([](auto& j) { j["cycle_time"] = 1.0; });
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("shard 0 ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":1) says variant 0 is deployable in 1 s, but re-planned it gives"), std::string::npos) << r.output;
  // Nothing in the folder was rewritten by any of them.
  EXPECT_EQ(snapshot(s.out), before);
  fs::remove_all(s.dir);
}

TEST(SecurityTest, ARefusedShardWritesNothingAndCsvCellsAreNotFormulas) {
  const std::string dir = testing::make_temp_dir();
  write(dir + "/sweep.yaml", "cellplan_sweep: 1\ncell: " + testing::source_path("cells/paper_pick_place.yaml") +
                                 "\nparameters:\n  - {name: v, path: planner.velocity_limits, mode: scale, values: [0.8, 1]}\n");
  for (const char* shard : {"0/3", "5/1", "x"}) {
    const CliRun r = cli("sweep '" + dir + "/sweep.yaml' --out '" + dir + "/out' --shard " + shard);
    expect_one_line_error(r, "--shard: ");
    EXPECT_FALSE(fs::exists(dir + "/out")) << shard;
  }
  SweepSpec spec = load_sweep(dir + "/sweep.yaml");
  SweepRow row;
  row.variant = 0;
  row.values = {0.8};
  for (const std::string reason : {"=HYPERLINK(1)", "+1", "-1+2", "@SUM(A1)"}) {
    row.reason = reason;
    const std::string csv = results_csv(spec, {row});
    const std::string last = csv.substr(csv.find('\n') + 1);
    EXPECT_NE(last.find("'" + reason), std::string::npos) << last;  // an apostrophe first (inside the quotes, if any)
    EXPECT_EQ(last.find("," + reason.substr(0, 1)), std::string::npos) << last;
    EXPECT_EQ(last.find(",\"" + reason.substr(0, 1)), std::string::npos) << last;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellplan
