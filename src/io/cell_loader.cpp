#include "cellplan/cell_loader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "cellplan/controller_export.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/generated_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/resource_limits.h"
#include "cellplan/srdf.h"
#include "cellplan/mesh_loader.h"
#include "cellplan/opw_parameters_file.h"
#include "cellplan/urdf_loader.h"
#include "cellplan/robot_dynamics_file.h"
#include "cellplan/xacro.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

/// Reads one cell file; every error names the file, the line and the field.
class CellReader {
 public:
  explicit CellReader(std::string path, std::optional<std::string> text = std::nullopt)
      : path_(std::move(path)), text_(std::move(text)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& message) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(path_, line, field, message);
  }

  static std::string describe(const YAML::Node& node) {
    if (node.IsScalar()) return excerpt(node.Scalar());
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    return "nothing";
  }

  void expect_map(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) fail(node, field, "expected a mapping, got " + describe(node));
  }

  /// Unknown keys are errors: a typo must not silently fall back to a default.
  void check_keys(const YAML::Node& node, const std::string& field,
                  const std::set<std::string>& allowed) const {
    expect_map(node, field);
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(field, key), "unknown key; expected one of: " + list);
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  YAML::Node require(const YAML::Node& parent, const std::string& field,
                     const std::string& key) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined() || n.IsNull()) fail(parent, join(field, key), "missing required key");
    return n;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a number, got " + describe(node));
    const std::string& s = node.Scalar();
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(x)) {
      fail(node, field, "expected a finite number, got " + excerpt(s));
    }
    return x;
  }

  /// A finite number in [lo, hi] (every numeric field has a physically sane range).
  double bounded(const YAML::Node& node, const std::string& field, double lo, double hi) const {
    const double x = number(node, field);
    if (!(x >= lo && x <= hi)) fail(node, field, "must be between " + format(lo) + " and " + format(hi) + ", got " + format(x));
    return x;
  }

  // Unit guards: an angle beyond ±2π was almost always meant in degrees, a position
  // beyond 10 m in millimetres (README, Cell files). Both are refused with the hint.
  struct UnitGuard {
    double max;
    const char* range;
    const char* hint;
  };
  static constexpr double kMaxPlainAngle = 2 * M_PI + 1e-9;  // rad
  static constexpr UnitGuard kAngle{kMaxPlainAngle, "-2π and 2π", "(degrees? this field is in radians)"};
  static constexpr UnitGuard kLength{10.0, "-10 and 10 m", "(millimetres? this field is in metres)"};

  double guarded(const YAML::Node& node, const std::string& field, const UnitGuard& g) const {
    const double x = number(node, field);
    if (!(std::abs(x) <= g.max)) fail(node, field, std::string("must be between ") + g.range + ", got " + format(x) + " " + g.hint);
    return x;
  }
  Eigen::VectorXd guarded_vector(const YAML::Node& node, const std::string& field, int size, const UnitGuard& g) const {
    Eigen::VectorXd v = vector(node, field, size);
    for (Eigen::Index i = 0; i < v.size(); ++i) (void)guarded(node[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]", g);
    return v;
  }
  double angle(const YAML::Node& node, const std::string& field) const { return guarded(node, field, kAngle); }
  double length(const YAML::Node& node, const std::string& field) const { return guarded(node, field, kLength); }
  Eigen::VectorXd angle_vector(const YAML::Node& node, const std::string& field, int size) const {
    return guarded_vector(node, field, size, kAngle);
  }
  Eigen::VectorXd length_vector(const YAML::Node& node, const std::string& field, int size) const {
    return guarded_vector(node, field, size, kLength);
  }
  /// A joint vector (home, start) inside the group's joint limits; a rotary value beyond
  /// ±2π gets the degrees hint.
  Eigen::VectorXd joint_vector(const YAML::Node& node, const std::string& field, const Cell& cell) const {
    const int n = cell.group.dof();
    const Eigen::VectorXd v = bounded_vector(node, field, n, -1e3, 1e3);
    for (int a = 0; a < n; ++a) {
      const double lo = cell.group.limits.lower()[a], hi = cell.group.limits.upper()[a];
      if (v[a] >= lo && v[a] <= hi) continue;
      const bool rotary = rotary_coordinate(cell.robot, cell.group, a);
      fail(node[static_cast<std::size_t>(a)], field + "[" + std::to_string(a) + "]",
           "joint " + cell.group.joint_names[static_cast<std::size_t>(a)] + " at " + format(v[a]) + " is outside its limits [" + format(lo) +
               ", " + format(hi) + "]" + (rotary && std::abs(v[a]) > kMaxPlainAngle ? " (degrees? this field is in radians)" : ""));
    }
    return v;
  }

  /// A list of `size` numbers, each in [lo, hi].
  Eigen::VectorXd bounded_vector(const YAML::Node& node, const std::string& field, int size, double lo, double hi) const {
    Eigen::VectorXd v = vector(node, field, size);
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!(v[i] >= lo && v[i] <= hi)) {
        fail(node[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]",
             "must be between " + format(lo) + " and " + format(hi) + ", got " + format(v[i]));
      }
    }
    return v;
  }

  /// Positive numbers of at most `hi`.
  Eigen::VectorXd positive_vector(const YAML::Node& node, const std::string& field, int size, double hi) const {
    Eigen::VectorXd v = positive_vector(node, field, size);
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!(v[i] <= hi)) {
        fail(node[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]",
             "must be at most " + format(hi) + ", got " + format(v[i]));
      }
    }
    return v;
  }

  long long integer(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected an integer, got " + describe(node));
    const std::string& s = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size()) {
      fail(node, field, "expected an integer, got " + excerpt(s));
    }
    if (errno == ERANGE) fail(node, field, "out of range: '" + s + "' (at most 9223372036854775807)");
    return x;
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a string, got " + describe(node));
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    const std::string s = text(node, field);
    if (s == "true") return true;
    if (s == "false") return false;
    fail(node, field, "expected true or false, got " + excerpt(s));
  }

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& field, int size) const {
    if (!node.IsSequence()) fail(node, field, "expected a list of numbers, got " + describe(node));
    if (size >= 0 && static_cast<int>(node.size()) != size) {
      fail(node, field, "expected " + std::to_string(size) + " values, got " +
                            std::to_string(node.size()));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
    for (std::size_t i = 0; i < node.size(); ++i) {
      v[static_cast<Eigen::Index>(i)] = number(node[i], field + "[" + std::to_string(i) + "]");
    }
    return v;
  }

  Eigen::VectorXd positive_vector(const YAML::Node& node, const std::string& field,
                                  int size) const {
    Eigen::VectorXd v = vector(node, field, size);
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!(v[i] > 0)) {
        fail(node[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]",
             "must be positive, got " + format(v[i]));
      }
    }
    return v;
  }

  static std::string format(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }

  std::string file_path(const YAML::Node& node, const std::string& field,
                        const std::string& what) const {
    fs::path p(text(node, field));
    if (p.is_relative()) p = fs::path(path_).parent_path() / p;
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) fail(node, field, "cannot open " + what + " " + p.string() + ": " + ec.message());
    if (!fs::exists(st)) fail(node, field, what + " not found: " + p.lexically_normal().string());
    if (!fs::is_regular_file(st)) fail(node, field, what + " " + p.lexically_normal().string() + " is not a regular file");
    const fs::path abs = fs::absolute(p, ec);
    return (ec ? p : abs).lexically_normal().string();
  }

  Pose pose(const YAML::Node& node, const std::string& field) const {
    check_keys(node, field, {"xyz", "rpy"});
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
    if (node["xyz"]) xyz = length_vector(node["xyz"], join(field, "xyz"), 3);
    if (node["rpy"]) rpy = angle_vector(node["rpy"], join(field, "rpy"), 3);
    return pose_from_xyz_rpy(xyz, rpy);
  }

  WorldObject object(const YAML::Node& node, const std::string& field) const {
    check_keys(node, field, {"name", "mesh", "scale", "box", "cylinder", "sphere", "pose"});
    WorldObject o;
    o.source_line = node.Mark().line + 1;
    o.name = text(require(node, field, "name"), join(field, "name"));
    o.geometry = shape(node, field);
    if (node["pose"]) o.X_WO = pose(node["pose"], join(field, "pose"));
    return o;
  }

  /// One of mesh (with scale), box, cylinder, sphere; the caller checks the keys.
  Geometry shape(const YAML::Node& node, const std::string& field) const {
    Geometry g;
    int shapes = 0;
    for (const char* k : {"mesh", "box", "cylinder", "sphere"}) shapes += node[k] ? 1 : 0;
    if (shapes != 1) {
      fail(node, field, "expected exactly one of mesh, box, cylinder, sphere; got " +
                            std::to_string(shapes));
    }
    if (node["mesh"]) {
      g.shape = Geometry::Shape::kMesh;
      g.mesh_path = file_path(node["mesh"], join(field, "mesh"), "mesh file");
      g.mesh = meshes_.get(g.mesh_path, path_, node["mesh"].Mark().line + 1, join(field, "mesh"));
      if (g.mesh->duplicates_removed > 0) {
        mesh_warnings_.push_back(join(field, "mesh") + ": " + g.mesh_path + " repeats " + std::to_string(g.mesh->duplicates_removed) +
                                 " triangles; the repeats were dropped");
      }
      if (node["scale"]) {
        const YAML::Node s = node["scale"];
        g.mesh_scale = s.IsSequence() ? Eigen::Vector3d(positive_vector(s, join(field, "scale"), 3, 1e3))
                                      : Eigen::Vector3d::Constant(bounded(s, join(field, "scale"), 1e-6, 1e3));
      }
    } else if (node["scale"]) {
      fail(node["scale"], join(field, "scale"), "scale applies to meshes only");
    }
    if (node["box"]) {
      g.shape = Geometry::Shape::kBox;
      g.box_size = bounded_vector(node["box"], join(field, "box"), 3, kMinExtent, kMaxExtent);
    }
    if (node["cylinder"]) {
      const std::string f = join(field, "cylinder");
      check_keys(node["cylinder"], f, {"radius", "length"});
      g.shape = Geometry::Shape::kCylinder;
      g.radius = bounded(require(node["cylinder"], f, "radius"), join(f, "radius"), kMinExtent, kMaxExtent);
      g.length = bounded(require(node["cylinder"], f, "length"), join(f, "length"), kMinExtent, kMaxExtent);
    }
    if (node["sphere"]) {
      const std::string f = join(field, "sphere");
      check_keys(node["sphere"], f, {"radius"});
      g.shape = Geometry::Shape::kSphere;
      g.radius = bounded(require(node["sphere"], f, "radius"), join(f, "radius"), kMinExtent, kMaxExtent);
    }
    return g;
  }

  /// [ixx, iyy, izz, ixy, ixz, iyz] (kg·m²), checked to be the inertia of a body.
  Eigen::Matrix3d inertia_tensor(const YAML::Node& node, const std::string& field) const {
    const Eigen::VectorXd v = bounded_vector(node, field, 6, -kMaxInertia, kMaxInertia);
    Eigen::Matrix3d I;
    I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double tol = 1e-12 * std::max(1.0, e.cwiseAbs().maxCoeff());
    if (e.minCoeff() < -tol || e[0] + e[1] < e[2] - tol) {
      fail(node, field,
           "is not the inertia of a body (principal moments " + format(e[0]) + ", " + format(e[1]) + ", " + format(e[2]) +
               " must be non-negative and each at most the sum of the other two)");
    }
    return I;
  }

  /// tool: {name, flange, tcp: {xyz, rpy}, mass, com, inertia, geometry: [...]}, all in
  /// the flange frame; inertia [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass.
  ToolDescription tool_description(const YAML::Node& node, const RobotModel& robot) const {
    const std::string f = "tool";
    check_keys(node, f, {"name", "flange", "tcp", "mass", "com", "inertia", "geometry"});
    ToolDescription t;
    if (node["name"]) {
      t.name = text(node["name"], join(f, "name"));
      if (t.name.empty()) fail(node["name"], join(f, "name"), "must not be empty");
    }
    const YAML::Node flange = require(node, f, "flange");
    t.flange_link = robot.link_index(text(flange, join(f, "flange")));
    if (t.flange_link < 0) {
      std::string links;
      for (const Link& l : robot.links) links += (links.empty() ? "" : ", ") + l.name;
      fail(flange, join(f, "flange"), "link '" + flange.Scalar() + "' is not in the URDF (links: " + links + ")");
    }
    for (const std::string& n : {t.name, t.name + "_tcp"}) {
      if (robot.link_index(n) >= 0) {
        fail(node["name"] ? node["name"] : node, join(f, "name"), "the URDF already has a link named '" + n + "'; name the tool differently");
      }
    }
    if (node["tcp"]) t.X_FT = pose(node["tcp"], join(f, "tcp"));
    if (node["mass"]) t.inertial.mass = bounded(node["mass"], join(f, "mass"), 0.0, kMaxMass);
    if (node["com"]) t.inertial.p_LCom = bounded_vector(node["com"], join(f, "com"), 3, -kMaxExtent, kMaxExtent);
    if (node["inertia"]) {
      if (!node["mass"]) fail(node["inertia"], join(f, "inertia"), "give the mass with the inertia");
      t.inertial.I_Com_L = inertia_tensor(node["inertia"], join(f, "inertia"));
    }
    if (node["geometry"]) {
      const YAML::Node gs = node["geometry"];
      if (!gs.IsSequence()) fail(gs, join(f, "geometry"), "expected a list of shapes, got " + describe(gs));
      for (std::size_t i = 0; i < gs.size(); ++i) {
        const std::string fi = join(f, "geometry") + "[" + std::to_string(i) + "]";
        check_keys(gs[i], fi, {"mesh", "scale", "box", "cylinder", "sphere", "pose"});
        Geometry g = shape(gs[i], fi);
        if (gs[i]["pose"]) g.X_LG = pose(gs[i]["pose"], join(fi, "pose"));
        t.collision.push_back(std::move(g));
      }
    }
    return t;
  }

  double positive(const YAML::Node& node, const std::string& field) const {
    const double x = number(node, field);
    if (!(x > 0)) fail(node, field, "must be positive, got " + format(x));
    return x;
  }

  TaskPoint point(const YAML::Node& node, const std::string& field, TaskCoordinates coords,
                  TaskOrientation orient) const {
    std::set<std::string> keys;
    std::vector<std::string> position =
        coords == TaskCoordinates::kCylindrical ? std::vector<std::string>{"r", "zeta", "theta"}
                                                : std::vector<std::string>{"x", "y", "z"};
    keys.insert(position.begin(), position.end());
    if (orient == TaskOrientation::kHandAngle) keys.insert("chi");
    if (orient == TaskOrientation::kRpy) keys.insert("rpy");
    keys.insert("label");
    check_keys(node, field, keys);
    TaskPoint p;
    if (node["label"]) p.label = text(node["label"], join(field, "label"));
    p.source_line = node.Mark().line + 1;
    for (int i = 0; i < 3; ++i) {
      const bool angle = coords == TaskCoordinates::kCylindrical && i == 2;  // theta
      const YAML::Node c = require(node, field, position[static_cast<std::size_t>(i)]);
      const std::string fc = join(field, position[static_cast<std::size_t>(i)]);
      p.c[i] = angle ? this->angle(c, fc) : length(c, fc);
    }
    if (orient == TaskOrientation::kHandAngle) {
      p.o = Eigen::VectorXd::Constant(1, angle(require(node, field, "chi"), join(field, "chi")));
    } else if (orient == TaskOrientation::kRpy) {
      p.o = angle_vector(require(node, field, "rpy"), join(field, "rpy"), 3);
    } else {
      p.o = Eigen::VectorXd(0);
    }
    return p;
  }

  /// Pick and place in `node` (the task or one of its jobs), as support points labelled
  /// with `prefix`: [pre-pick] pick [post-pick] via... [pre-place] place [post-place].
  template <class Add>
  void pick_and_place_points(const YAML::Node& node, const std::string& field, const std::string& prefix, const Cell& cell,
                             Add&& add) const {
    const TaskPoint pick = point(require(node, field, "pick"), join(field, "pick"), cell.coordinates, cell.orientation);
    const TaskPoint place = point(require(node, field, "place"), join(field, "place"), cell.coordinates, cell.orientation);
    // approach/retreat: a distance for both poses, or {pick: d, place: d}.
    double approach[2] = {0, 0}, retreat[2] = {0, 0};
    for (const char* key : {"approach", "retreat"}) {
      if (!node[key]) continue;
      const YAML::Node dist = node[key];
      double* out = std::string(key) == "approach" ? approach : retreat;
      auto read = [&](const YAML::Node& v, const std::string& f) {
        const double d = bounded(v, f, 0.0, 10.0);
        if (cell.orientation == TaskOrientation::kNone && d > 0) {
          fail(v, f, "needs a hand orientation (hand_angle or rpy) to know the hand axis");
        }
        return d;
      };
      const std::string fk = join(field, key);
      if (dist.IsMap()) {
        check_keys(dist, fk, {"pick", "place"});
        if (dist["pick"]) out[0] = read(dist["pick"], join(fk, "pick"));
        if (dist["place"]) out[1] = read(dist["place"], join(fk, "place"));
      } else {
        out[0] = out[1] = read(dist, fk);
      }
    }
    const TaskCoordinates c = cell.coordinates;
    const TaskOrientation o = cell.orientation;
    if (approach[0] > 0) add(back_off(c, o, pick, approach[0]), prefix + "pre-pick", GripperAction::kNone);
    add(pick, prefix + "pick", GripperAction::kGrasp);
    if (retreat[0] > 0) add(back_off(c, o, pick, retreat[0]), prefix + "post-pick", GripperAction::kNone);
    if (node["via"]) {
      const YAML::Node via = node["via"];
      const std::string fv = join(field, "via");
      if (!via.IsSequence()) fail(via, fv, "expected a list, got " + describe(via));
      for (std::size_t i = 0; i < via.size(); ++i) {
        const TaskPoint v = point(via[i], fv + "[" + std::to_string(i) + "]", c, o);
        add(v, prefix + (v.label.empty() ? "via" + std::to_string(i + 1) : v.label), GripperAction::kNone);
      }
    }
    if (approach[1] > 0) add(back_off(c, o, place, approach[1]), prefix + "pre-place", GripperAction::kNone);
    add(place, prefix + "place", GripperAction::kRelease);
    if (retreat[1] > 0) add(back_off(c, o, place, retreat[1]), prefix + "post-place", GripperAction::kNone);
  }

  Cell read() {
    const YAML::Node root = load_root();
    Cell cell;
    cell.file = path_;
    cell.name = root["name"] ? text(root["name"], "name") : fs::path(path_).stem().string();
    read_robot(require(root, "", "robot"), root["tool"], cell);
    read_objects(root["objects"], cell);
    read_task(require(root, "", "task"), cell);
    read_planner(root["planner"], cell);
    check_output_size(root, cell);
    // The loader's warnings travel with the model's into every plan's warnings.
    cell.robot.warnings.insert(cell.robot.warnings.end(), mesh_warnings_.begin(), mesh_warnings_.end());
    return cell;
  }

  /// Only where the cell's robot description comes from (`cellplan urdf CELL`): what
  /// read_robot reads first, nothing else checked, so that a cell whose robot does not
  /// load further (its IK, its tool) can still show its URDF.
  RobotDescriptionSource read_description() const {
    const YAML::Node root = load_root();
    const YAML::Node robot = require(root, "", "robot");
    expect_map(robot, "robot");
    return description_source(robot);
  }

  RobotDescriptionSource description_source(const YAML::Node& robot) const {
    RobotDescriptionSource d;
    d.path = file_path(require(robot, "robot", "urdf"), "robot.urdf", "URDF file");
    d.args = read_xacro_args(robot["xacro_args"]);
    if (!d.args.empty() && !is_xacro(d.path)) {
      fail(robot["xacro_args"], "robot.xacro_args", "robot.urdf is not a .xacro file: there is nothing to pass them to");
    }
    d.packages = read_packages(robot["packages"]);
    std::error_code ec;
    d.folders = {fs::absolute(fs::path(path_), ec).parent_path().string()};
    return d;
  }

  /// The file's YAML, refused unless it is a cell file of a version this reader knows.
  YAML::Node load_root() const {
    YAML::Node root;
    const std::string text_of_file = text_ ? *text_ : read_input_file(path_, kMaxCellFileBytes, "cell file");
    try {
      root = YAML::Load(text_of_file);
    } catch (const YAML::Exception& e) {
      throw InputError(path_, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                       "malformed YAML: " + e.msg);
    }
    // Anything else (a password file, a URDF given by mistake) is refused before any of
    // its text could reach a message.
    if (!root.IsMap() || !root["cellplan"]) {
      throw InputError(path_, 0, "", "not a cellplan cell file (a cell file is a YAML mapping with 'cellplan: 1' at its top)");
    }
    check_keys(root, "", {"cellplan", "name", "robot", "tool", "objects", "task", "planner"});
    const YAML::Node version = require(root, "", "cellplan");
    if (integer(version, "cellplan") != 1) {
      fail(version, "cellplan", "unsupported schema version " + excerpt(version.Scalar()) + "; this cellplan reads version 1");
    }
    return root;
  }

  void read_robot(const YAML::Node& robot, const YAML::Node& tool_node, Cell& cell) {
    check_keys(robot, "robot", {"urdf", "tool_link", "ik", "pose", "packages", "joint_limits", "controller", "rated_payload",
                                "limit_sources", "srdf", "xacro_args", "dynamics"});
    if (robot["rated_payload"]) cell.rated_payload = bounded(robot["rated_payload"], "robot.rated_payload", 0.0, kMaxMass);
    read_limit_sources(robot["limit_sources"], cell);
    const RobotDescriptionSource d = description_source(robot);
    cell.urdf_path = d.path;
    std::optional<RobotDynamicsFile> dynamics;
    if (robot["dynamics"]) dynamics = read_robot_dynamics_file(file_path(robot["dynamics"], "robot.dynamics", "dynamics file"));
    cell.robot = load_robot_description(d.path, d.args, d.packages, d.folders, &cell.description_files, dynamics ? &*dynamics : nullptr);
    read_guided_frame(robot, tool_node, cell);
    record_dynamics_sources(dynamics ? &*dynamics : nullptr, cell);
    if (robot["srdf"]) {
      // MoveIt's disable_collisions pairs, left out as the cell's own allowed pairs are.
      const std::string srdf = file_path(robot["srdf"], "robot.srdf", "SRDF file");
      const std::vector<AllowedCollision> pairs = read_srdf_allowed(srdf, cell.robot, d.args, d.packages, d.folders);
      cell.planner.collision.allowed.insert(cell.planner.collision.allowed.end(), pairs.begin(), pairs.end());
    }
    if (robot["joint_limits"]) {
      read_joint_limits(robot["joint_limits"], cell);
      cell.position_limits_source = "cell";
    }
    check_turns(robot["joint_limits"] ? robot["joint_limits"] : robot["urdf"], cell);
    if (robot["controller"]) cell.controller = read_controller(robot["controller"], cell);
  }

  void read_limit_sources(const YAML::Node& ls, Cell& cell) const {
    if (!ls) return;
    const std::string f = "robot.limit_sources";
    if (!ls.IsMap()) fail(ls, f, "expected a map of limit kinds to \"data sheet\" or \"estimate\", got " + describe(ls));
    check_keys(ls, f, {"position", "velocity", "acceleration", "jerk", "torque"});
    for (const auto& kv : ls) {
      const std::string kind = kv.first.as<std::string>(), field = join(f, kind);
      const std::string v = text(kv.second, field);
      if (v != "data sheet" && v != "estimate") fail(kv.second, field, "must be \"data sheet\" or \"estimate\", got " + excerpt(v));
      cell.limit_provenance[kind] = v;
    }
  }

  /// Where the group's links' masses and joints' efforts came from (plan.json
  /// dynamics_sources): the dynamics file where it names them, else the URDF where it
  /// gives them (a mass, a nonzero effort), else none.
  static void record_dynamics_sources(const RobotDynamicsFile* file, Cell& cell) {
    for (int j : cell.group.chain_joints) {
      const Joint& joint = cell.robot.joints[static_cast<std::size_t>(j)];
      if (joint.q_index < 0) continue;
      const Link& link = cell.robot.links[static_cast<std::size_t>(joint.child_link)];
      const bool link_in_file = file && file->links.count(link.name);
      cell.link_dynamics_source[link.name] = link_in_file ? "dynamics file" : link.inertial.mass > 0 ? "urdf" : "none";
      const bool effort_in_file = file && file->efforts.count(joint.name);
      cell.joint_effort_source[joint.name] =
          effort_in_file ? "dynamics file" : std::isfinite(cell.robot.limits.effort()[joint.q_index]) ? "urdf" : "none";
    }
  }

  /// robot.xacro_args: {name: value}, the values of xacro's $(arg name), as text.
  XacroArgs read_xacro_args(const YAML::Node& node) const {
    XacroArgs args;
    if (!node) return args;
    const std::string f = "robot.xacro_args";
    if (!node.IsMap()) fail(node, f, "expected a map of xacro argument names to values, got " + describe(node));
    for (const auto& kv : node) {
      const std::string name = kv.first.Scalar(), field = join(f, name);
      if (name.empty() || name.find_first_of(" \t\n:=$()") != std::string::npos) fail(kv.first, field, "not a xacro argument name");
      if (!kv.second.IsScalar()) fail(kv.second, field, "expected a value (text, number or true/false), got " + describe(kv.second));
      args[name] = kv.second.Scalar();
    }
    return args;
  }

  PackagePaths read_packages(const YAML::Node& pk) const {
    PackagePaths packages;
    if (!pk) return packages;
    if (!pk.IsMap()) fail(pk, "robot.packages", "expected a map of package name to folder, got " + describe(pk));
    for (const auto& kv : pk) {
      const std::string name = kv.first.Scalar(), field = "robot.packages." + kv.first.Scalar();
      fs::path dir(text(kv.second, field));
      if (dir.is_relative()) dir = fs::path(path_).parent_path() / dir;
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) fail(kv.second, field, "package folder not found: " + dir.lexically_normal().string());
      packages[name] = fs::absolute(dir, ec).lexically_normal().string();
    }
    return packages;
  }

  /// The planning group: base to the URDF's tool_link, or to the TCP of the cell's tool,
  /// with the analytic solver and the base pose.
  void read_guided_frame(const YAML::Node& robot, const YAML::Node& tool_node, Cell& cell) {
    // The guided frame: the URDF's tool_link, or the TCP of the cell's tool.
    if (tool_node && robot["tool_link"]) {
      fail(robot["tool_link"], "robot.tool_link", "give robot.tool_link or a tool (whose TCP is then the guided frame), not both");
    }
    std::optional<ToolDescription> tool;
    if (tool_node) tool = tool_description(tool_node, cell.robot);
    const YAML::Node flange = tool ? tool_node["flange"] : require(robot, "robot", "tool_link");
    const std::string flange_field = tool ? "tool.flange" : "robot.tool_link";
    const std::string flange_link = text(flange, flange_field);
    std::optional<PlanningGroup> group;
    try {
      group = make_planning_group(cell.robot, flange_link);
    } catch (const InputError& e) {
      fail(flange, flange_field, e.message());
    }
    if (!group) {
      std::string links;
      for (const Link& l : cell.robot.links) links += (links.empty() ? "" : ", ") + l.name;
      fail(flange, flange_field, "link '" + flange_link + "' is not in the URDF (links: " + links + ")");
    }
    cell.group = *group;
    if (cell.group.dof() == 0) fail(flange, flange_field, "no movable joint moves this link");
    // The analytic solver is derived and verified on the arm as the URDF gives it,
    // base to flange; the base pose and the tool are added to the model after.
    if (robot["ik"]) read_ik_solver(robot["ik"], cell);
    if (robot["pose"] || tool) {
      const Pose X_WB = robot["pose"] ? pose(robot["pose"], "robot.pose") : Pose::Identity();
      place_base(cell.robot, X_WB);
      int guided = cell.group.tool_link;
      if (tool) guided = attach_tool(cell.robot, *tool);
      PlanningGroup placed = *make_planning_group(cell.robot, cell.robot.links[static_cast<std::size_t>(guided)].name);
      placed.flange_link = cell.group.tool_link;
      placed.X_WB = X_WB;
      placed.X_FT = tool ? tool->X_FT : Pose::Identity();
      placed.mounted = true;
      cell.group = std::move(placed);
      cell.base_pose = X_WB;
      cell.tool = tool;
    }
  }

  void read_objects(const YAML::Node& objs, Cell& cell) const {
    if (!objs || objs.IsNull()) return;
    if (!objs.IsSequence()) fail(objs, "objects", "expected a list, got " + describe(objs));
    std::set<std::string> names;
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string f = "objects[" + std::to_string(i) + "]";
      WorldObject o = object(objs[i], f);
      if (!names.insert(o.name).second) fail(objs[i], f + ".name", "duplicate object name '" + o.name + "'");
      cell.objects.push_back(std::move(o));
    }
  }

  /// The support points of a task as read, with the gripper action at each (it closes at
  /// a pick, opens at a place); callable as the points' sink.
  struct PointList {
    std::vector<TaskPoint> points;
    std::vector<GripperAction> actions;
    void operator()(TaskPoint p, const std::string& label, GripperAction action) {
      if (!label.empty()) p.label = label;
      points.push_back(std::move(p));
      actions.push_back(action);
    }
  };

  void read_task(const YAML::Node& task, Cell& cell) {
    check_keys(task, "task", {"coordinates", "orientation", "points", "start", "pick", "place", "via",
                              "approach", "retreat", "free_axis", "gripper", "part", "jobs", "home"});
    read_task_frame(task, cell);
    PointList add;
    const YAML::Node pts = task["points"];
    const bool single = task["pick"] || task["place"];
    const int forms = (pts ? 1 : 0) + (single ? 1 : 0) + (task["jobs"] ? 1 : 0);
    if (forms > 1) fail(task, "task", "give one of points, pick and place, or jobs");
    // task.home: the loop starts here and comes back (a joint vector, as on the pendant).
    std::optional<Eigen::VectorXd> home;
    TaskPoint home_point;
    if (task["home"]) {
      if (task["start"]) fail(task["start"], "task.start", "give home or start, not both (the loop starts at home)");
      home = joint_vector(task["home"], "task.home", cell);
      home_point = task_point_of(cell.coordinates, cell.orientation, tool_pose(cell.robot, cell.group, *home));
      home_point.source_line = task["home"].Mark().line + 1;
      add(home_point, "home", GripperAction::kNone);
    }
    if (single) {
      cell.pick_and_place = true;
      pick_and_place_points(task, "task", "", cell, add);
    } else if (task["jobs"]) {
      cell.pick_and_place = true;
      read_jobs(task, cell, add);
    } else {
      read_point_list(task, cell, home.has_value(), add);
    }
    if (home) add(home_point, "home-return", GripperAction::kNone);
    if (add.points.size() > static_cast<std::size_t>(kMaxSupportPoints)) {
      fail(task, "task", std::to_string(add.points.size()) + " support points, more than the cap of " + std::to_string(kMaxSupportPoints));
    }
    for (const char* key : {"via", "approach", "retreat", "gripper", "part"}) {
      if (task[key] && !cell.pick_and_place) fail(task[key], join("task", key), "only with pick and place (or jobs)");
    }
    cell.support_points = make_support_points(cell.coordinates, cell.orientation, add.points);
    if (home) {  // the loop's ends are the home configuration itself, not any pose solution
      cell.support_points.front().pinned_q = *home;
      cell.support_points.back().pinned_q = *home;
      cell.start = *home;
    }
    if (task["gripper"] || task["part"]) read_gripper(task["gripper"], add.actions, cell);
    if (task["part"]) read_part(task["part"], cell);
    if (cell.part) {
      // In the hand from each pick up to its place.
      bool held = false;
      for (std::size_t k = 0; k < cell.support_points.size(); ++k) {
        if (add.actions[k] == GripperAction::kGrasp) held = true;
        if (add.actions[k] == GripperAction::kRelease) held = false;
        cell.support_points[k].carrying = held;
      }
    }
    check_labels(task, home.has_value(), cell);
    if (task["start"] && !home) cell.start = joint_vector(task["start"], "task.start", cell);
    if (task["free_axis"]) read_free_axis(task["free_axis"], cell);
  }

  void read_task_frame(const YAML::Node& task, Cell& cell) const {
    const YAML::Node cn = require(task, "task", "coordinates");
    const std::string c = text(cn, "task.coordinates");
    if (c == "cylindrical") cell.coordinates = TaskCoordinates::kCylindrical;
    else if (c == "cartesian") cell.coordinates = TaskCoordinates::kCartesian;
    else fail(cn, "task.coordinates", "expected cylindrical or cartesian, got " + excerpt(c));
    const YAML::Node on = require(task, "task", "orientation");
    const std::string o = text(on, "task.orientation");
    if (o == "hand_angle") cell.orientation = TaskOrientation::kHandAngle;
    else if (o == "rpy") cell.orientation = TaskOrientation::kRpy;
    else if (o == "none") cell.orientation = TaskOrientation::kNone;
    else fail(on, "task.orientation", "expected hand_angle, rpy or none, got " + excerpt(o));
  }

  /// A cycle of jobs in order, each a pick and place or a point curve; stretches between
  /// given points are planned as in the pick-and-place form.
  void read_jobs(const YAML::Node& task, const Cell& cell, PointList& add) const {
    const YAML::Node jobs = task["jobs"];
    if (!jobs.IsSequence() || jobs.size() == 0) fail(jobs, "task.jobs", "expected a non-empty list of jobs, got " + describe(jobs));
    for (const char* key : {"via", "approach", "retreat"}) {
      if (task[key]) fail(task[key], join("task", key), "belongs to a job (task.jobs[i]) in a cycle of jobs");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const YAML::Node job = jobs[i];
      const std::string f = "task.jobs[" + std::to_string(i) + "]";
      if (!job.IsMap()) fail(job, f, "expected a job {name, pick, place, ...} or {name, points}, got " + describe(job));
      check_keys(job, f, {"name", "pick", "place", "via", "approach", "retreat", "points"});
      const std::string name = job["name"] ? text(job["name"], join(f, "name")) : "job" + std::to_string(i + 1);
      if (name.empty()) fail(job["name"], join(f, "name"), "must not be empty");
      if (!names.insert(name).second) fail(job["name"] ? job["name"] : job, join(f, "name"), "duplicate job name '" + name + "'");
      if (job["points"]) {
        for (const char* key : {"pick", "place", "via", "approach", "retreat"}) {
          if (job[key]) fail(job[key], join(f, key), "give either points or pick and place, not both");
        }
        const YAML::Node jp = job["points"];
        if (!jp.IsSequence() || jp.size() == 0) fail(jp, join(f, "points"), "expected a non-empty list of points, got " + describe(jp));
        for (std::size_t j = 0; j < jp.size(); ++j) {
          TaskPoint p = point(jp[j], join(f, "points") + "[" + std::to_string(j) + "]", cell.coordinates, cell.orientation);
          add(p, name + "." + (p.label.empty() ? "P" + std::to_string(j + 1) : p.label), GripperAction::kNone);
        }
      } else {
        pick_and_place_points(job, f, name + ".", cell, add);
      }
    }
  }

  void read_point_list(const YAML::Node& task, const Cell& cell, bool home, PointList& add) const {
    const YAML::Node pts = task["points"];
    if (!pts || pts.IsNull()) fail(task, "task.points", "missing required key (or give pick and place, or jobs)");
    if (!pts.IsSequence()) fail(pts, "task.points", "expected a list, got " + describe(pts));
    if (pts.size() == 0) fail(pts, "task.points", "the point list is empty; a task needs at least one support point");
    if (pts.size() > static_cast<std::size_t>(kMaxSupportPoints)) {
      fail(pts, "task.points", std::to_string(pts.size()) + " points, more than the cap of " + std::to_string(kMaxSupportPoints));
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      add(point(pts[i], "task.points[" + std::to_string(i) + "]", cell.coordinates, cell.orientation), "", GripperAction::kNone);
    }
    if (home) {  // "home" is taken by the loop's ends
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (add.points[i + 1].label == "home" || add.points[i + 1].label == "home-return") {
          fail(pts[i]["label"], "task.points[" + std::to_string(i) + "].label", "'" + add.points[i + 1].label + "' names the loop's ends with task.home");
        }
      }
    }
  }

  /// The robot stops at each pick and place: the gripper closes, then opens.
  void read_gripper(const YAML::Node& g, const std::vector<GripperAction>& actions, Cell& cell) const {
    double close_time = 0, open_time = 0;
    if (g) {
      check_keys(g, "task.gripper", {"close_time", "open_time"});
      if (g["close_time"]) close_time = bounded(g["close_time"], "task.gripper.close_time", 0.0, 60.0);
      if (g["open_time"]) open_time = bounded(g["open_time"], "task.gripper.open_time", 0.0, 60.0);
    }
    for (std::size_t k = 0; k < cell.support_points.size(); ++k) {
      SupportPoint& sp = cell.support_points[k];
      sp.action = actions[k];
      if (actions[k] == GripperAction::kGrasp) sp.dwell = close_time;
      if (actions[k] == GripperAction::kRelease) sp.dwell = open_time;
    }
  }

  void read_part(const YAML::Node& pt, Cell& cell) const {
    const std::string f = "task.part";
    check_keys(pt, f, {"name", "mass", "com", "inertia", "geometry"});
    Inertial part;
    part.mass = bounded(require(pt, f, "mass"), join(f, "mass"), 0.0, kMaxMass);
    if (pt["com"]) part.p_LCom = bounded_vector(pt["com"], join(f, "com"), 3, -kMaxExtent, kMaxExtent);
    if (pt["inertia"]) part.I_Com_L = inertia_tensor(pt["inertia"], join(f, "inertia"));
    cell.part = part;
    if (pt["name"]) {
      cell.part_name = text(pt["name"], join(f, "name"));
      if (cell.part_name.empty()) fail(pt["name"], join(f, "name"), "must not be empty");
    }
    for (const WorldObject& obj : cell.objects) {
      if (obj.name == cell.part_name) {
        fail(pt["name"] ? pt["name"] : pt, join(f, "name"), "an object is already named '" + cell.part_name + "'; name the part differently");
      }
    }
    if (cell.robot.link_index(cell.part_name) >= 0) {
      fail(pt["name"] ? pt["name"] : pt, join(f, "name"), "the robot has a link named '" + cell.part_name + "'; name the part differently");
    }
    if (pt["geometry"]) {
      const YAML::Node gs = pt["geometry"];
      const std::string fg = join(f, "geometry");
      if (!gs.IsSequence() || gs.size() == 0) fail(gs, fg, "expected a non-empty list of shapes, got " + describe(gs));
      if (cell.orientation == TaskOrientation::kNone) fail(gs, fg, "needs a hand orientation (hand_angle or rpy): the part's pose follows the hand");
      for (std::size_t i = 0; i < gs.size(); ++i) {
        const std::string fi = fg + "[" + std::to_string(i) + "]";
        check_keys(gs[i], fi, {"mesh", "scale", "box", "cylinder", "sphere", "pose"});
        Geometry g = shape(gs[i], fi);
        if (gs[i]["pose"]) g.X_LG = pose(gs[i]["pose"], join(fi, "pose"));
        cell.part_geometry.push_back(std::move(g));
      }
    }
  }

  void check_labels(const YAML::Node& task, bool home, const Cell& cell) const {
    const YAML::Node pts = task["points"];
    std::set<std::string> labels;
    for (std::size_t i = 0; i < cell.support_points.size(); ++i) {
      if (labels.insert(cell.support_points[i].label).second) continue;
      if (!cell.pick_and_place) {
        const std::size_t j = home ? i - 1 : i;  // the index in task.points
        fail(pts[j], "task.points[" + std::to_string(j) + "].label", "duplicate label '" + cell.support_points[i].label + "'");
      }
      fail(task, "task", "two support points are labelled '" + cell.support_points[i].label + "'; label the via points differently");
    }
  }

  void read_free_axis(const YAML::Node& fa, Cell& cell) const {
    const std::string f = "task.free_axis";
    check_keys(fa, f, {"axis", "step_deg", "range_deg"});
    if (fa["axis"] && text(fa["axis"], join(f, "axis")) != "z") fail(fa["axis"], join(f, "axis"), "only the tool's z axis (the approach axis) may be free");
    if (cell.orientation == TaskOrientation::kNone) fail(fa, f, "needs an orientation (hand_angle or rpy)");
    const double step = fa["step_deg"] ? bounded(fa["step_deg"], join(f, "step_deg"), 0.01, 360.0) : 10.0;
    Eigen::VectorXd range = Eigen::Vector2d(-180, 180);
    if (fa["range_deg"]) range = bounded_vector(fa["range_deg"], join(f, "range_deg"), 2, -720.0, 720.0);
    if (!(range[0] <= range[1])) fail(fa["range_deg"], join(f, "range_deg"), "expected [lower, upper] with lower <= upper");
    const double count = std::floor((range[1] - range[0]) / step + 1e-9) + 1;
    if (count > kMaxFreeAxisAngles) {
      fail(fa["step_deg"] ? fa["step_deg"] : fa, join(f, "step_deg"),
           "samples the axis at " + format(count) + " angles, more than the cap of " + std::to_string(kMaxFreeAxisAngles));
    }
    for (double a = range[0]; a <= range[1] + 1e-9; a += step) {
      if (a > range[0] && std::abs(a - range[0] - 360) < 1e-9) break;  // a full turn: -180 and 180 are one
      cell.free_axis_angles.push_back(a * M_PI / 180);
    }
  }

  void read_planner(const YAML::Node& pl, Cell& cell) {
    const int n = cell.group.dof();
    PlannerOptions& p = cell.planner;
    p.velocity_limits = cell.group.limits.velocity();
    p.energy_coefficients = Eigen::VectorXd::Ones(n);
    if (n == 7) {
      // A seven-joint arm: its self-motion sampled at the third joint's values by default
      // (the upper arm's roll of the SRS arms: iiwa, Panda, Gen3).
      p.ik.redundancy_samples = kDefaultRedundancySamples;
      p.ik.redundancy_joint = 2;
    }
    if (pl) {
      check_keys(pl, "planner", {"metric", "velocity_limits", "energy_coefficients", "seed",
                                 "continuation", "ik", "selection", "candidates",
                                 "acceleration_limits", "timing", "dynamics", "clearance", "collision",
                                 "max_deviation", "max_orientation_deviation", "max_insertions", "proposal",
                                 "kinematics", "torque_limits", "jerk_limits", "threads", "joint_margin", "time_budget"});
      if (pl["metric"]) {
        try {
          p.metric = parse_metric(text(pl["metric"], "planner.metric"));
        } catch (const InputError& e) {
          fail(pl["metric"], "planner.metric", e.message());
        }
      }
      if (pl["velocity_limits"]) {
        p.velocity_limits = positive_vector(pl["velocity_limits"], "planner.velocity_limits", n, 1e3);
        cell.velocity_limits_source = "cell";
      }
      if (pl["energy_coefficients"]) p.energy_coefficients = positive_vector(pl["energy_coefficients"], "planner.energy_coefficients", n, 1e6);
      if (pl["seed"]) {
        const long long s = integer(pl["seed"], "planner.seed");
        if (s < 0) fail(pl["seed"], "planner.seed", "must not be negative");
        p.seed = static_cast<std::uint64_t>(s);
      }
      if (pl["continuation"]) p.continuation = boolean(pl["continuation"], "planner.continuation");
      if (pl["time_budget"]) p.time_budget = bounded(pl["time_budget"], "planner.time_budget", 0.001, 1e6);
      if (pl["joint_margin"]) p.joint_margin = bounded(pl["joint_margin"], "planner.joint_margin", 0.0, 90.0) * M_PI / 180.0;
      if (pl["threads"]) p.threads = static_cast<int>(bounded_integer(pl["threads"], "planner.threads", 0, 256));
      if (pl["ik"]) read_ik(pl["ik"], p.ik, cell);
      if (pl["selection"]) {
        const std::string v = text(pl["selection"], "planner.selection");
        if (v == "timed") p.selection = Selection::kTimed;
        else if (v == "proxy") p.selection = Selection::kProxy;
        else fail(pl["selection"], "planner.selection", "expected timed or proxy, got " + excerpt(v));
      }
      if (pl["candidates"]) p.candidates = static_cast<int>(bounded_integer(pl["candidates"], "planner.candidates", 1, 10000));
      if (pl["acceleration_limits"]) {
        p.timing.acceleration_limits = positive_vector(pl["acceleration_limits"], "planner.acceleration_limits", n, 1e6);
      }
      if (pl["timing"]) read_timing(pl["timing"], p.timing);
      if (pl["jerk_limits"]) {
        if (p.timing.method != TimingOptions::Method::kTopp) {
          fail(pl["jerk_limits"], "planner.jerk_limits", "jerk limits need planner.timing.method: topp");
        }
        p.timing.jerk_limits = positive_vector(pl["jerk_limits"], "planner.jerk_limits", n, 1e9);
      }
      if (pl["dynamics"]) read_dynamics(pl["dynamics"], p.dynamics, n);
      if (pl["clearance"]) {
        p.collision.clearance = bounded(pl["clearance"], "planner.clearance", 0.0, 1.0);
      }
      if (pl["max_deviation"]) p.max_deviation = bounded(pl["max_deviation"], "planner.max_deviation", 1e-6, kMaxExtent);
      if (pl["max_orientation_deviation"]) {
        p.max_orientation_deviation = bounded(pl["max_orientation_deviation"], "planner.max_orientation_deviation", 1e-6, M_PI);
      }
      if (pl["max_insertions"]) {
        p.max_insertions = static_cast<int>(bounded_integer(pl["max_insertions"], "planner.max_insertions", 0, 10000));
      }
      if (pl["collision"]) read_collision(pl["collision"], cell);
      if (pl["proposal"]) read_proposal(pl["proposal"], p.proposal);
      if (pl["kinematics"]) select_kinematics(pl["kinematics"], cell);
    }
    if (p.dynamics.gear_ratios.size() == 0) p.dynamics.gear_ratios = Eigen::VectorXd::Ones(n);
    read_torque_limits(pl ? pl["torque_limits"] : YAML::Node(), cell);
  }

  /// trajectory.csv's size, refused before anything is planned.
  void check_output_size(const YAML::Node& root, const Cell& cell) const {
    const PlannerOptions& p = cell.planner;
    const double rows = static_cast<double>(p.timing.output_samples) * static_cast<double>(cell.support_points.size());
    if (p.timing.output_period <= 0 && rows > static_cast<double>(kMaxOutputSamples)) {
      const YAML::Node at = root["planner"] && root["planner"]["timing"] ? root["planner"]["timing"]["output_samples"] : YAML::Node();
      fail(at ? at : root, "planner.timing.output_samples", "would write about " + format(rows) +
                                                              " samples to trajectory.csv, more than the cap of " +
                                                              std::to_string(kMaxOutputSamples));
    }
  }

  long long bounded_integer(const YAML::Node& node, const std::string& field, long long lo, long long hi) const {
    const long long v = integer(node, field);
    if (v < lo || v > hi) {
      fail(node, field, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " +
                            std::to_string(v));
    }
    return v;
  }

  /// planner.torque_limits: urdf (default: the URDF's effort over the gear ratio), none,
  /// or the drive-moment limits M_max per joint (N·m).
  void read_torque_limits(const YAML::Node& node, Cell& cell) const {
    const std::string f = "planner.torque_limits";
    DynamicsOptions& d = cell.planner.dynamics;
    const int n = cell.group.dof();
    if (node && node.IsSequence()) {
      if (cell.planner.timing.method != TimingOptions::Method::kTopp) {
        fail(node, f, "torque limits need planner.timing.method: topp");
      }
      if (!cell.robot.dynamics_known) {
        fail(node, f, "torque limits need the links' masses, and the URDF gives no <inertial> for some moving link");
      }
      d.limit_source = TorqueLimitSource::kCell;
      d.drive_moment_limits = positive_vector(node, f, n, 1e7);
      return;
    }
    const std::string v = node && !node.IsNull() ? text(node, f) : "urdf";
    if (v == "none" || cell.planner.timing.method != TimingOptions::Method::kTopp) {
      if (v != "none" && v != "urdf") fail(node, f, "expected urdf, none or a list of " + std::to_string(n) + " limits (N·m), got " + excerpt(v));
      // SOTOS has no torque limits: it reports the torques only.
      d.limit_source = TorqueLimitSource::kNone;
      d.drive_moment_limits.reset();
      return;
    }
    if (v != "urdf") fail(node, f, "expected urdf, none or a list of " + std::to_string(n) + " limits (N·m), got " + excerpt(v));
    if (!cell.robot.dynamics_known) {  // unknown torques: nothing to limit (the model's warning says so)
      d.limit_source = TorqueLimitSource::kNone;
      d.drive_moment_limits.reset();
      return;
    }
    d.limit_source = TorqueLimitSource::kUrdf;
    d.drive_moment_limits = cell.group.limits.effort().cwiseQuotient(d.gear_ratios);
  }

  void read_timing(const YAML::Node& node, TimingOptions& t) const {
    const std::string f = "planner.timing";
    check_keys(node, f, {"method", "output_samples", "output_period", "grid_intervals", "stretch", "rule", "check",
                         "z_steps", "quintic_ends", "mode", "max_iterations"});
    if (node["method"]) {
      const std::string v = text(node["method"], join(f, "method"));
      if (v == "topp") t.method = TimingOptions::Method::kTopp;
      else if (v == "sotos") t.method = TimingOptions::Method::kSotos;
      else fail(node["method"], join(f, "method"), "expected topp or sotos, got " + excerpt(v));
    }
    const bool sotos = t.method == TimingOptions::Method::kSotos;
    for (const char* key : {"stretch", "rule", "check", "z_steps", "quintic_ends", "mode", "max_iterations"}) {
      if (node[key] && !sotos) fail(node[key], join(f, key), "applies to planner.timing.method: sotos only");
    }
    if (node["grid_intervals"]) {
      if (sotos) fail(node["grid_intervals"], join(f, "grid_intervals"), "applies to planner.timing.method: topp only");
      t.grid_intervals = static_cast<int>(bounded_integer(node["grid_intervals"], join(f, "grid_intervals"), 10, 100000));
    }
    if (node["output_period"]) {
      t.output_period = number(node["output_period"], join(f, "output_period"));
      if (!(t.output_period >= 1e-4 && t.output_period <= 10)) {
        fail(node["output_period"], join(f, "output_period"), "must be between 0.0001 and 10 s, got " + format(t.output_period));
      }
      if (node["output_samples"]) fail(node["output_samples"], join(f, "output_samples"), "give output_samples or output_period, not both");
    }
    if (node["stretch"]) {
      t.stretch = number(node["stretch"], join(f, "stretch"));
      if (!(t.stretch > 1.0 && t.stretch <= 100.0)) {
        fail(node["stretch"], join(f, "stretch"), "must be greater than 1 and at most 100, got " + format(t.stretch));
      }
    }
    if (node["rule"]) {
      const std::string v = text(node["rule"], join(f, "rule"));
      if (v == "fixed") t.rule = TimingOptions::StretchRule::kFixed;
      else if (v == "exceedance") t.rule = TimingOptions::StretchRule::kExceedance;
      else fail(node["rule"], join(f, "rule"), "expected fixed or exceedance, got " + excerpt(v));
    }
    if (node["check"]) {
      const std::string v = text(node["check"], join(f, "check"));
      if (v == "exact") t.check = TimingOptions::Check::kExact;
      else if (v == "sampled") t.check = TimingOptions::Check::kSampled;
      else fail(node["check"], join(f, "check"), "expected exact or sampled, got " + excerpt(v));
    }
    if (node["mode"]) {
      const std::string v = text(node["mode"], join(f, "mode"));
      if (v == "default") t.check_quintic = true;
      else if (v == "paper") t.check_quintic = false;
      else fail(node["mode"], join(f, "mode"), "expected default or paper, got " + excerpt(v));
    }
    if (node["z_steps"]) t.z_steps = static_cast<int>(bounded_integer(node["z_steps"], join(f, "z_steps"), 1, 100000));
    if (node["quintic_ends"]) t.quintic_ends = boolean(node["quintic_ends"], join(f, "quintic_ends"));
    if (node["output_samples"]) {
      t.output_samples = static_cast<int>(bounded_integer(node["output_samples"], join(f, "output_samples"), 1, 10000));
    }
    if (node["max_iterations"]) {
      t.max_iterations = static_cast<int>(bounded_integer(node["max_iterations"], join(f, "max_iterations"), 0, 1000000));
    }
  }

  void read_collision(const YAML::Node& node, Cell& cell) const {
    const std::string f = "planner.collision";
    check_keys(node, f, {"enabled", "self_collision", "self_clearance", "near_miss_factor", "allowed", "lazy_edges",
                         "skip_never_touching", "geometry", "hull_excess", "max_hulls"});
    PlannerOptions& p = cell.planner;
    if (node["self_clearance"]) p.collision.self_clearance = bounded(node["self_clearance"], join(f, "self_clearance"), 0.0, 1.0);
    if (node["near_miss_factor"]) {
      p.collision.near_miss_factor = bounded(node["near_miss_factor"], join(f, "near_miss_factor"), 1.0, 100.0);
    }
    if (node["enabled"]) p.collision_checking = boolean(node["enabled"], join(f, "enabled"));
    if (node["self_collision"]) p.collision.self_collision = boolean(node["self_collision"], join(f, "self_collision"));
    if (node["lazy_edges"]) p.lazy_edges = boolean(node["lazy_edges"], join(f, "lazy_edges"));
    if (node["skip_never_touching"]) {
      p.collision.skip_never_touching = boolean(node["skip_never_touching"], join(f, "skip_never_touching"));
    }
    if (node["geometry"]) {
      const std::string v = text(node["geometry"], join(f, "geometry"));
      if (v == "hulls") p.collision.geometry = CollisionGeometry::kHulls;
      else if (v == "mesh") p.collision.geometry = CollisionGeometry::kMesh;
      else fail(node["geometry"], join(f, "geometry"), "expected hulls or mesh, got " + excerpt(v));
    }
    if (node["hull_excess"]) p.collision.hull_excess = bounded(node["hull_excess"], join(f, "hull_excess"), 1e-5, 1.0);
    if (node["max_hulls"]) {
      p.collision.max_hulls = static_cast<int>(bounded_integer(node["max_hulls"], join(f, "max_hulls"), 1, 1000));
    }
    if (node["allowed"]) {
      const YAML::Node a = node["allowed"];
      if (!a.IsSequence()) fail(a, join(f, "allowed"), "expected a list of [body, body] pairs, got " + describe(a));
      std::set<std::string> bodies;
      for (const Link& l : cell.robot.links) {
        if (!l.collision.empty()) bodies.insert(l.name);
      }
      for (const WorldObject& o : cell.objects) bodies.insert(o.name);
      for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string fi = join(f, "allowed") + "[" + std::to_string(i) + "]";
        if (!a[i].IsSequence() || a[i].size() != 2) fail(a[i], fi, "expected a pair [body, body]");
        const std::string x = text(a[i][0], fi + "[0]"), y = text(a[i][1], fi + "[1]");
        for (const auto& [name, idx] : {std::pair{x, 0}, std::pair{y, 1}}) {
          if (!bodies.count(name)) {
            std::string list;
            for (const auto& b : bodies) list += (list.empty() ? "" : ", ") + b;
            fail(a[i][static_cast<std::size_t>(idx)], fi + "[" + std::to_string(idx) + "]",
                 "unknown body '" + name + "' (bodies: " + list + ")");
          }
        }
        p.collision.allowed.push_back({x, y, "declared"});
      }
    }
  }

  /// robot.joint_limits: {lower, upper} (rad), the controller's configured soft limits,
  /// inside the URDF's: ELMO, the timing and the checks then keep to these.
  void read_joint_limits(const YAML::Node& node, Cell& cell) const {
    const std::string f = "robot.joint_limits";
    check_keys(node, f, {"lower", "upper"});
    const int n = cell.group.dof();
    const JointLimits& urdf = cell.group.limits;
    Eigen::VectorXd lo = urdf.lower(), hi = urdf.upper();
    if (node["lower"]) lo = bounded_vector(node["lower"], join(f, "lower"), n, -100.0, 100.0);
    if (node["upper"]) hi = bounded_vector(node["upper"], join(f, "upper"), n, -100.0, 100.0);
    for (int a = 0; a < n; ++a) {
      const std::string name = cell.group.joint_names[static_cast<std::size_t>(a)];
      const std::string ia = "[" + std::to_string(a) + "]";
      if (!(lo[a] < hi[a])) {
        fail(node, f, "joint '" + name + "': lower " + format(lo[a]) + " is not below upper " + format(hi[a]));
      }
      if (lo[a] < urdf.lower()[a] - 1e-12) {
        fail(node["lower"], join(f, "lower") + ia, "joint '" + name + "': " + format(lo[a]) + " is below the URDF's limit " + format(urdf.lower()[a]));
      }
      if (hi[a] > urdf.upper()[a] + 1e-12) {
        fail(node["upper"], join(f, "upper") + ia, "joint '" + name + "': " + format(hi[a]) + " is above the URDF's limit " + format(urdf.upper()[a]));
      }
    }
    cell.group.limits = JointLimits(urdf.names(), lo, hi, urdf.velocity(), urdf.effort());
  }

  /// ELMO lists every 2π copy of a configuration that a revolute joint's range holds; the
  /// copies multiply over the joints, and Γ_L's edges with their square. Ranges that would
  /// give more than kMaxTurnCopies copies of each configuration are refused here, naming
  /// the joints, before any stage sizes its work by them.
  void check_turns(const YAML::Node& at, const Cell& cell) const {
    const JointLimits& L = cell.group.limits;
    double copies = 1;
    std::string turns;
    for (int a = 0; a < cell.group.dof(); ++a) {
      if (!rotary_coordinate(cell.robot, cell.group, a)) continue;
      const double range = L.upper()[a] - L.lower()[a];
      if (!std::isfinite(range) || !(range > 2 * M_PI + 1e-12)) continue;  // an unlimited (continuous) joint: nothing to count
      const double k = std::floor(range / (2 * M_PI)) + 1;  // copies of one value in the range, at most
      copies *= k;
      turns += (turns.empty() ? "" : ", ") + cell.group.joint_names[static_cast<std::size_t>(a)] + " " + format(range / (2 * M_PI)) + " turns";
    }
    if (copies > kMaxTurnCopies) {
      fail(at, "robot.joint_limits",
           "the joint ranges (" + turns + ") hold up to " + format(copies) + " 2π copies of each configuration, more than the cap of " +
               std::to_string(kMaxTurnCopies) + ": narrow them with robot.joint_limits (the controller's soft limits)");
    }
  }

  /// robot.controller: {vendor: ur|abb|kuka, model, signs, offsets, j23_coupled, gripper_output}.
  ControllerConvention read_controller(const YAML::Node& node, const Cell& cell) const {
    const std::string f = "robot.controller";
    check_keys(node, f, {"vendor", "model", "signs", "offsets", "j23_coupled", "gripper_output"});
    ControllerConvention c;
    const int n = cell.group.dof();
    c.vendor = text(require(node, f, "vendor"), join(f, "vendor"));
    if (c.vendor != "ur" && c.vendor != "abb" && c.vendor != "kuka") {
      fail(node["vendor"], join(f, "vendor"), "expected ur, abb or kuka, got " + excerpt(c.vendor));
    }
    const std::string default_model = c.vendor == "ur" ? "e-series" : c.vendor == "abb" ? "irc5" : "krc4";
    c.model = node["model"] ? text(node["model"], join(f, "model")) : default_model;
    if (c.vendor == "ur" && c.model != "e-series" && c.model != "cb3") {
      fail(node["model"], join(f, "model"), "expected e-series or cb3 for a UR controller, got " + excerpt(c.model));
    }
    if (c.vendor != "ur" && c.model != default_model) {
      fail(node["model"], join(f, "model"), "expected " + default_model + " for a " + c.vendor + " controller, got " + excerpt(c.model));
    }
    if (n != 6) fail(node, f, "controller programs are written for six-axis arms, this one has " + std::to_string(n));
    c.signs = Eigen::VectorXd::Ones(n);
    c.offsets = Eigen::VectorXd::Zero(n);
    if (node["signs"]) {
      c.signs = vector(node["signs"], join(f, "signs"), n);
      for (int a = 0; a < n; ++a) {
        if (c.signs[a] != 1.0 && c.signs[a] != -1.0) fail(node["signs"], join(f, "signs") + "[" + std::to_string(a) + "]", "must be 1 or -1");
      }
    }
    if (node["offsets"]) c.offsets = bounded_vector(node["offsets"], join(f, "offsets"), n, -2 * M_PI, 2 * M_PI);
    if (node["j23_coupled"]) {
      c.j23_coupled = boolean(node["j23_coupled"], join(f, "j23_coupled"));
      if (c.j23_coupled && c.vendor != "abb") fail(node["j23_coupled"], join(f, "j23_coupled"), "only ABB controllers couple axes 2 and 3");
    }
    c.gripper_output = c.vendor == "ur" ? "0" : c.vendor == "abb" ? "doGripper" : "1";
    if (node["gripper_output"]) {
      c.gripper_output = text(node["gripper_output"], join(f, "gripper_output"));
      const std::string problem = gripper_output_problem(c.vendor, c.gripper_output);
      if (!problem.empty()) fail(node["gripper_output"], join(f, "gripper_output"), problem + ", got " + excerpt(c.gripper_output));
    }
    return c;
  }

  /// An analytic solver's forward kinematics against the URDF's (tool link) on 100 seeded
  /// random configurations within the limits (within ±π per joint if one_turn). A
  /// difference above kAnalyticModelTolerance is bad input; a smaller one than 1e-9 is
  /// the URDF's rounded numbers, said in the robot's warnings (the solutions are refined
  /// on the URDF: closed_form_solutions).
  template <class Forward>
  void check_against_urdf(const YAML::Node& node, const std::string& field, Cell& cell, const std::string& solver,
                          std::uint64_t seed, bool one_turn, const Forward& forward) const {
    Rng rng(seed);
    double worst = 0;
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::VectorXd q(6);
      for (int a = 0; a < 6; ++a) {
        const double lo = cell.group.limits.lower()[a], hi = cell.group.limits.upper()[a];
        q[a] = one_turn ? rng.uniform(std::max(-M_PI, lo), std::min(M_PI, hi)) : rng.uniform(lo, hi);
      }
      worst = std::max(worst, (tool_pose(cell.robot, cell.group, q).matrix() - forward(q).matrix()).cwiseAbs().maxCoeff());
    }
    const std::string& tool = cell.robot.links[static_cast<std::size_t>(cell.group.tool_link)].name;
    if (!(worst <= kAnalyticModelTolerance)) {
      fail(node, field, "the " + solver + " parameters do not match the URDF's forward kinematics of '" + tool +
                            "' (poses differ by up to " + format(worst) + " on random configurations; at most " +
                            format(kAnalyticModelTolerance) + " is the URDF's rounding)");
    }
    if (worst > 1e-9) {
      cell.robot.warnings.push_back(field + ": the " + solver + " parameters reproduce the URDF's forward kinematics of '" + tool +
                                    "' to " + format(worst) + ", not exactly (the URDF's numbers are rounded): each analytic "
                                    "solution is refined on the URDF's own kinematics");
    }
  }

  /// robot.ik: {solver: ur, d1, a2, a3, d4, d5, d6}: the Universal Robots closed form
  /// with the published Denavit–Hartenberg parameters, checked against the URDF.
  void read_ur_solver(const YAML::Node& node, Cell& cell) const {
    const std::string f = "robot.ik";
    check_keys(node, f, {"solver", "d1", "a2", "a3", "d4", "d5", "d6"});
    if (cell.group.dof() != 6) fail(node, f, "the UR solver needs a six-axis chain, this one has " + std::to_string(cell.group.dof()));
    const char* keys[] = {"d1", "a2", "a3", "d4", "d5", "d6"};
    if (std::none_of(std::begin(keys), std::end(keys), [&](const char* k) { return bool(node[k]); })) {
      // No parameters given: read them and the solver's frames off the URDF, as for OPW.
      std::string why;
      const std::optional<UrModel> derived = derive_ur_model(cell.robot, cell.group, &why);
      if (!derived) {
        fail(node, f, "cannot derive UR parameters of '" + cell.robot.name + "': " + why +
                          "; give d1 ... d6 of the arm's data sheet, or use solver: numeric, which works for any chain");
      }
      check_against_urdf(node, f, cell, "UR", seed_stream::kUrParameterCheck, true, [&](const Eigen::VectorXd& q) {
        return derived->frames.X_BS * ur_forward(derived->parameters, q.data()) * derived->frames.X_EF;
      });
      cell.ik_solver = std::make_shared<UrIkSolver>(derived->parameters, derived->frames);
      return;
    }
    UrParameters p;
    p.d1 = bounded(require(node, f, "d1"), join(f, "d1"), -10.0, 10.0);
    p.a2 = bounded(require(node, f, "a2"), join(f, "a2"), -10.0, 10.0);
    p.a3 = bounded(require(node, f, "a3"), join(f, "a3"), -10.0, 10.0);
    p.d4 = bounded(require(node, f, "d4"), join(f, "d4"), -10.0, 10.0);
    p.d5 = bounded(require(node, f, "d5"), join(f, "d5"), -10.0, 10.0);
    p.d6 = bounded(require(node, f, "d6"), join(f, "d6"), -10.0, 10.0);
    if (p.a2 == 0 || p.a3 == 0 || p.d6 == 0) fail(node, f, "a2, a3 and d6 must not be zero");
    // Within one turn: the limits of a UR joint span two.
    check_against_urdf(node, "robot.ik", cell, "UR", seed_stream::kUrParameterCheck, true, [&](const Eigen::VectorXd& q) { return ur_forward(p, q.data()); });
    cell.ik_solver = std::make_shared<UrIkSolver>(p);
  }

  /// robot.ik: {solver: numeric}, {solver: opw} (parameters derived from the URDF),
  /// {solver: opw, a1, a2, b, c1, c2, c3, c4, offsets, signs} or {solver: ur, d1..d6}.
  /// OPW parameters are checked against the URDF's forward kinematics on seeded random
  /// configurations; a mismatch is bad input.
  void read_ik_solver(const YAML::Node& node, Cell& cell) const {
    const std::string f = "robot.ik";
    const std::string solver = node.IsMap() ? text(require(node, f, "solver"), join(f, "solver")) : "";
    if (solver == "ur") return read_ur_solver(node, cell);
    check_keys(node, f, {"solver", "a1", "a2", "b", "c1", "c2", "c3", "c4", "offsets", "signs", "parameters"});
    if (solver == "numeric") return;
    if (solver != "opw") fail(node["solver"], join(f, "solver"), "expected numeric, opw or ur, got " + excerpt(solver));
    if (cell.group.dof() != 6) fail(node, f, "OPW needs a six-axis chain, this one has " + std::to_string(cell.group.dof()));
    const char* keys[] = {"a1", "a2", "b", "c1", "c2", "c3", "c4", "offsets", "signs"};
    const bool numbers = std::any_of(std::begin(keys), std::end(keys), [&](const char* k) { return bool(node[k]); });
    if (node["parameters"]) {
      // A ROS-Industrial opw_parameters_*.yaml, as the support packages publish it.
      if (numbers) fail(node["parameters"], join(f, "parameters"), "give a parameter file or the parameters (a1 ... c4), not both");
      const OpwParameters p = read_opw_parameters_file(file_path(node["parameters"], join(f, "parameters"), "OPW parameter file"));
      check_against_urdf(node["parameters"], join(f, "parameters"), cell, "OPW", seed_stream::kOpwParameterCheck, false,
                         [&](const Eigen::VectorXd& q) { return opw_forward(p, q.data()); });
      cell.ik_solver = std::make_shared<OpwIkSolver>(p);
      return;
    }
    if (!numbers) {
      // No parameters given: read them off the URDF.
      std::string why;
      const std::optional<OpwModel> derived = derive_opw_model(cell.robot, cell.group, &why);
      if (!derived) fail(node, f, "cannot derive OPW parameters of '" + cell.robot.name + "': " + why + "; solver: numeric works for any chain");
      // Measured as given ones are (the derivation fits to kAnalyticModelTolerance): a
      // URDF's rounding is said in the warnings.
      check_against_urdf(node, f, cell, "OPW", seed_stream::kOpwParameterCheck, false,
                         [&](const Eigen::VectorXd& q) { return opw_forward(derived->parameters, q.data()) * derived->frames.X_EF; });
      cell.ik_solver = std::make_shared<OpwIkSolver>(derived->parameters, derived->frames);
      return;
    }
    OpwParameters p;
    p.a1 = number(require(node, f, "a1"), join(f, "a1"));
    p.a2 = number(require(node, f, "a2"), join(f, "a2"));
    p.b = number(require(node, f, "b"), join(f, "b"));
    p.c1 = number(require(node, f, "c1"), join(f, "c1"));
    p.c2 = number(require(node, f, "c2"), join(f, "c2"));
    p.c3 = number(require(node, f, "c3"), join(f, "c3"));
    p.c4 = number(require(node, f, "c4"), join(f, "c4"));
    if (node["offsets"]) {
      const Eigen::VectorXd o = vector(node["offsets"], join(f, "offsets"), 6);
      for (int i = 0; i < 6; ++i) p.offsets[static_cast<std::size_t>(i)] = o[i];
    }
    if (node["signs"]) {
      const Eigen::VectorXd sg = vector(node["signs"], join(f, "signs"), 6);
      for (int i = 0; i < 6; ++i) {
        if (sg[i] != 1.0 && sg[i] != -1.0) fail(node["signs"], join(f, "signs") + "[" + std::to_string(i) + "]", "must be 1 or -1");
        p.signs[static_cast<std::size_t>(i)] = sg[i];
      }
    }
    check_against_urdf(node, "robot.ik", cell, "OPW", seed_stream::kOpwParameterCheck, false, [&](const Eigen::VectorXd& q) { return opw_forward(p, q.data()); });
    cell.ik_solver = std::make_shared<OpwIkSolver>(p);
  }

  /// `generated`: the compiled closed-form kinematics, checked against the generic
  /// code on this URDF before it is used.
  void select_kinematics(const YAML::Node& node, Cell& cell) const {
    const std::string v = text(node, "planner.kinematics");
    if (v == "generic") return;
    if (v != "generated") fail(node, "planner.kinematics", "expected generic or generated, got " + excerpt(v));
    const std::string tool = cell.robot.links[static_cast<std::size_t>(cell.group.flange_link)].name;
    const GeneratedKinematics* g = find_generated_kinematics(cell.robot.name, tool);
    if (!g || g->dof != cell.group.dof()) {
      fail(node, "planner.kinematics", "no generated kinematics for robot '" + cell.robot.name + "' and tool link '" + tool +
                                           "' (generate them with cellplan equations --format cpp)");
    }
    PlanningGroup with = cell.group;
    with.generated = g;
    Rng rng(seed_stream::kGeneratedKinematicsCheck);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Ja(6, cell.group.dof()), Jb(6, cell.group.dof());
    double worst = 0;
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd q(cell.group.dof());
      for (int a = 0; a < q.size(); ++a) {
        const double lo = std::isfinite(cell.group.limits.lower()[a]) ? cell.group.limits.lower()[a] : -M_PI;
        const double hi = std::isfinite(cell.group.limits.upper()[a]) ? cell.group.limits.upper()[a] : M_PI;
        q[a] = rng.uniform(lo, hi);
      }
      Pose Xa, Xb;
      tool_pose_and_jacobian(cell.robot, cell.group, q, Xa, Ja);
      tool_pose_and_jacobian(cell.robot, with, q, Xb, Jb);
      worst = std::max({worst, (Xa.matrix() - Xb.matrix()).cwiseAbs().maxCoeff(), (Ja - Jb).cwiseAbs().maxCoeff()});
    }
    if (worst > 1e-12) {
      fail(node, "planner.kinematics", "the generated kinematics of '" + cell.robot.name + "' do not match this URDF (differ by " +
                                           format(worst) + "); regenerate them");
    }
    cell.group.generated = g;
  }

  void read_proposal(const YAML::Node& node, ProposalOptions& o) const {
    const std::string f = "planner.proposal";
    check_keys(node, f, {"planner", "time_limit", "max_iterations", "support_spacing", "count", "timed_shortcuts",
                          "relax_sweeps", "relax_piece", "roadmap_points", "roadmap_alternatives"});
    if (node["count"]) o.count = static_cast<int>(bounded_integer(node["count"], join(f, "count"), 1, 64));
    if (node["timed_shortcuts"]) {
      o.timed_shortcuts = static_cast<int>(bounded_integer(node["timed_shortcuts"], join(f, "timed_shortcuts"), 0, 100000));
    }
    if (node["relax_sweeps"]) {
      o.relax_sweeps = static_cast<int>(bounded_integer(node["relax_sweeps"], join(f, "relax_sweeps"), 0, 100000));
    }
    if (node["roadmap_points"]) {
      o.roadmap_points = static_cast<int>(bounded_integer(node["roadmap_points"], join(f, "roadmap_points"), 0, 100000));
    }
    if (node["roadmap_alternatives"]) {
      o.roadmap_alternatives =
          static_cast<int>(bounded_integer(node["roadmap_alternatives"], join(f, "roadmap_alternatives"), 1, 16));
    }
    if (node["relax_piece"]) o.relax_piece = bounded(node["relax_piece"], join(f, "relax_piece"), 1e-3, 100.0);
    if (node["planner"]) {
      o.planner = text(node["planner"], join(f, "planner"));
      if (o.planner != "RRTConnect" && o.planner != "BITstar" && o.planner != "RRTstar" && o.planner != "PRMstar") {
        fail(node["planner"], join(f, "planner"), "expected RRTConnect, BITstar, RRTstar or PRMstar, got " + excerpt(o.planner));
      }
    }
    if (node["time_limit"]) o.time_limit = bounded(node["time_limit"], join(f, "time_limit"), 1e-3, 3600.0);
    if (node["max_iterations"]) {
      o.max_iterations = static_cast<int>(bounded_integer(node["max_iterations"], join(f, "max_iterations"), 1, 100000000));
    }
    if (node["support_spacing"]) o.support_spacing = bounded(node["support_spacing"], join(f, "support_spacing"), 1e-3, 10.0);
  }

  void read_dynamics(const YAML::Node& node, DynamicsOptions& d, int n) const {
    const std::string f = "planner.dynamics";
    check_keys(node, f, {"gravity", "gear_ratios", "peak_samples"});
    if (node["gravity"]) d.gravity = bounded_vector(node["gravity"], join(f, "gravity"), 3, -100.0, 100.0);
    if (node["gear_ratios"]) d.gear_ratios = positive_vector(node["gear_ratios"], join(f, "gear_ratios"), n, 1e5);
    if (node["peak_samples"]) {
      d.peak_samples = static_cast<int>(bounded_integer(node["peak_samples"], join(f, "peak_samples"), 1, 10000));
    }
  }

  void read_ik(const YAML::Node& node, IkOptions& ik, const Cell& cell) const {
    const std::string f = "planner.ik";
    check_keys(node, f, {"regions_per_joint", "max_regions", "starts_per_region",
                         "starts_per_region_continued", "tolerance", "max_iterations", "redundancy"});
    if (node["redundancy"]) read_redundancy(node["redundancy"], ik, cell);
    auto count = [&](const char* key, int& out, int min) {
      if (!node[key]) return;
      const long long v = integer(node[key], join(f, key));
      if (v < min || v > 100000) {
        fail(node[key], join(f, key), "must be between " + std::to_string(min) + " and 100000");
      }
      out = static_cast<int>(v);
    };
    count("regions_per_joint", ik.regions_per_joint, 1);
    count("max_regions", ik.max_regions, 1);
    count("starts_per_region", ik.starts_per_region, 1);
    count("starts_per_region_continued", ik.starts_per_region_continued, 0);
    count("max_iterations", ik.max_iterations, 1);
    if (node["tolerance"]) ik.tolerance = bounded(node["tolerance"], join(f, "tolerance"), 1e-40, 1e-6);
  }

  /// planner.ik.redundancy: {samples: N, parameter: joint NAME} — how ELMO samples a
  /// seven-joint arm's configurations at a pose (IkOptions::redundancy_*); samples: 0 turns
  /// the sampling off (the starts' distinct zeros, unbounded).
  void read_redundancy(const YAML::Node& node, IkOptions& ik, const Cell& cell) const {
    const std::string f = "planner.ik.redundancy";
    check_keys(node, f, {"samples", "parameter"});
    const int n = cell.group.dof();
    if (n != 7) {
      fail(node, f, "samples the one redundant degree of freedom of a seven-joint arm; this chain has " + std::to_string(n) +
                        " joints" + (n < 7 ? " (a finite set of configurations per pose: nothing to sample)" : ""));
    }
    if (node["samples"]) ik.redundancy_samples = static_cast<int>(bounded_integer(node["samples"], join(f, "samples"), 0, 4096));
    if (node["parameter"]) {
      const std::string v = text(node["parameter"], join(f, "parameter"));
      const std::string name = v.rfind("joint ", 0) == 0 ? v.substr(6) : "";
      const std::vector<std::string>& names = cell.group.limits.names();
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) {
        std::string list;
        for (const std::string& j : names) list += (list.empty() ? "" : ", ") + j;
        fail(node["parameter"], join(f, "parameter"), "expected joint NAME with NAME one of the group's joints (" + list + "), got " + excerpt(v));
      }
      ik.redundancy_joint = static_cast<int>(it - names.begin());
    }
  }

 private:
  std::string path_;
  std::optional<std::string> text_;  ///< the cell's text when it is not read from path_
  mutable MeshCache meshes_;
  mutable std::vector<std::string> mesh_warnings_;  // repaired meshes of the cell's own shapes
};

}  // namespace

Metric parse_metric(const std::string& text) {
  if (text == "time") return Metric::kTime;
  if (text == "energy") return Metric::kEnergy;
  throw InputError("", 0, "", "expected time or energy, got " + excerpt(text));
}

Cell load_cell(const std::string& path) { return load_cell_text(path, std::nullopt); }

RobotDescriptionSource robot_description_source(const std::string& path) { return CellReader(path).read_description(); }

Cell load_cell_text(const std::string& path, std::optional<std::string> text) {
  if (path.find('\0') != std::string::npos) throw InputError("", 0, "path", "a path cannot hold a NUL character");
  try {
    return CellReader(path, std::move(text)).read();
  } catch (const fs::filesystem_error& e) {
    // A path the file system refuses (too long, a loop of links): bad input, located.
    throw InputError(path, 0, "", std::string("file system error: ") + e.code().message() +
                                      (e.path1().empty() ? "" : " (" + e.path1().string() + ")"));
  }
}

}  // namespace cellplan
