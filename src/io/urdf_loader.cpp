#include "cellplan/urdf_loader.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "cellplan/error.h"
#include "cellplan/mesh_loader.h"
#include "cellplan/resource_limits.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

/// Collects urdfdom's error messages instead of letting it print them.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

struct ScopedCapture {
  explicit ScopedCapture(CapturedLog& log) { console_bridge::useOutputHandler(&log); }
  ~ScopedCapture() { console_bridge::restorePreviousOutputHandler(); }
};

/// Line numbers of <link> and <joint> elements by name, for messages.
struct XmlLines {
  std::map<std::string, int> link, joint;
};

const std::set<std::string> kNumericAttributes = {
    "xyz", "rpy", "lower", "upper", "effort", "velocity", "value", "ixx", "ixy", "ixz",
    "iyy", "iyz", "izz", "radius", "length", "size", "scale", "damping", "friction"};

/// Checks every numeric attribute (urdfdom's own messages do not say where), iteratively:
/// a deeply nested file cannot exhaust the stack.
void check_numbers(const TiXmlElement* first, const std::string& path) {
  std::vector<const TiXmlElement*> stack;
  for (const TiXmlElement* e = first; e; e = e->NextSiblingElement()) stack.push_back(e);
  while (!stack.empty()) {
    const TiXmlElement* e = stack.back();
    stack.pop_back();
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (!kNumericAttributes.count(a->Name())) continue;
      if (std::string(e->Value()) == "mesh" && std::string(a->Name()) != "scale") continue;
      std::istringstream in(a->Value());
      std::string token;
      while (in >> token) {
        char* end = nullptr;
        const double x = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || !std::isfinite(x)) {
          throw InputError(path, e->Row(), std::string("<") + e->Value() + " " + a->Name() + ">",
                           "expected a finite number, got " + excerpt(token));
        }
      }
    }
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
}

/// The nesting depth of the XML elements, from the text alone (the XML parsers recurse):
/// deeper than kMaxXmlDepth is refused before any of them runs.
void check_depth(const std::string& xml, const std::string& path) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<' || i + 1 >= xml.size()) continue;
    const char next = xml[i + 1];
    if (next == '!' || next == '?') {
      // Comment, CDATA, declaration: skip to its end.
      const char* close = xml.compare(i, 4, "<!--") == 0 ? "-->" : ">";
      const std::size_t end = xml.find(close, i + 2);
      for (std::size_t k = i; k < std::min(end, xml.size()); ++k) line += xml[k] == '\n';
      if (end == std::string::npos) return;  // the parser reports it
      i = end;
      continue;
    }
    if (next == '/') {
      --depth;
      continue;
    }
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return;
    if (xml[end - 1] != '/' && ++depth > kMaxXmlDepth) {
      throw InputError(path, line, "", "elements nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
    }
  }
}

XmlLines scan_xml(const std::string& xml, const std::string& path) {
  check_depth(xml, path);
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw InputError(path, doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(path, 1, "", "no <robot> element");
  check_numbers(robot->FirstChildElement(), path);
  XmlLines lines;
  // The tree, checked here with the line (and before urdfdom, which leaks the links of a
  // graph that is not a tree): unique names, one parent per link, no cycle.
  std::map<std::string, std::pair<std::string, int>> parent_of;  // child link → (parent link, joint line)
  std::map<std::string, std::string> joint_of;                     // child link → joint name
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string kind = e->Value();
    if (kind != "link" && kind != "joint") continue;
    auto& table = kind == "link" ? lines.link : lines.joint;
    if (!table.emplace(name, e->Row()).second) {
      throw InputError(path, e->Row(), "", "a second " + kind + " named '" + std::string(name) + "' (the first is on line " +
                                               std::to_string(table[name]) + ")");
    }
    if (kind != "joint") continue;
    const TiXmlElement* pe = e->FirstChildElement("parent");
    const TiXmlElement* ce = e->FirstChildElement("child");
    const char* parent = pe ? pe->Attribute("link") : nullptr;
    const char* child = ce ? ce->Attribute("link") : nullptr;
    if (!parent || !child) continue;  // urdfdom says which is missing
    if (std::string(parent) == child) {
      throw InputError(path, e->Row(), "", "joint '" + std::string(name) + "' connects link '" + child + "' to itself");
    }
    if (parent_of.count(child)) {
      throw InputError(path, e->Row(), "", "link '" + std::string(child) + "' is the child of joint '" + joint_of[child] +
                                               "' already (line " + std::to_string(parent_of[child].second) +
                                               "), and joint '" + name + "' makes it one again: in a kinematic tree each link has one parent");
    }
    parent_of[child] = {parent, e->Row()};
    joint_of[child] = name;
  }
  // A cycle: walk up from each link, marking the walk; meeting the walk's own mark is a
  // cycle, meeting an earlier walk's (or the root) is not. Linear in the links.
  std::map<std::string, int> walk;
  int id = 0;
  for (const auto& entry : parent_of) {
    ++id;
    for (std::string at = entry.first;;) {
      auto [it, fresh] = walk.emplace(at, id);
      if (!fresh) {
        if (it->second == id) {
          throw InputError(path, parent_of.at(at).second, "", "the joints form a cycle through link '" + at + "' (joint '" +
                                                                  joint_of.at(at) + "'): a kinematic tree has none");
        }
        break;
      }
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;
      at = up->second.first;
    }
  }
  return lines;
}

/// Where urdfdom's complaint points when it names no link or joint: the first element it
/// can mean ("joint limit: no velocity": a <limit> without velocity=; "Inertial element
/// must have inertia element": an <inertial> without <inertia>; a <mass>, <origin> or
/// geometry it names), else the <robot> element. Sets `field` to that element.
int urdfdom_error_line(const std::string& xml, const std::string& message, std::string& field) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return 1;
  std::vector<const TiXmlElement*> all;  // document order, iteratively
  std::vector<const TiXmlElement*> stack{robot};
  while (!stack.empty()) {
    const TiXmlElement* e = stack.back();
    stack.pop_back();
    all.push_back(e);
    std::vector<const TiXmlElement*> children;
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) children.push_back(c);
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  auto first = [&](const std::function<bool(const TiXmlElement&)>& match, const std::string& what) {
    for (const TiXmlElement* e : all) {
      if (match(*e)) {
        field = what;
        return e->Row();
      }
    }
    return 0;
  };
  for (const char* attribute : {"velocity", "effort", "lower", "upper"}) {
    if (message.find(std::string("no ") + attribute) == std::string::npos) continue;
    if (const int row = first([&](const TiXmlElement& e) { return std::string(e.Value()) == "limit" && !e.Attribute(attribute); },
                              std::string("<limit ") + attribute + ">")) {
      return row;
    }
  }
  for (const char* tag : {"inertia", "mass", "origin", "geometry", "mesh", "box", "cylinder", "sphere", "material", "axis"}) {
    if (message.find(tag) == std::string::npos && message.find(std::string(1, static_cast<char>(std::toupper(tag[0]))) + (tag + 1)) == std::string::npos) {
      continue;
    }
    // An element that should hold `tag` and does not, or the first `tag` itself.
    const std::string t = tag;
    const std::string holder = t == "inertia" || t == "mass" ? "inertial" : t == "mesh" || t == "box" || t == "cylinder" || t == "sphere" ? "geometry" : "";
    if (!holder.empty()) {
      if (const int row = first([&](const TiXmlElement& e) { return holder == e.Value() && !e.FirstChildElement(tag); }, "<" + holder + ">")) {
        return row;
      }
    }
    if (const int row = first([&](const TiXmlElement& e) { return t == e.Value(); }, "<" + t + ">")) return row;
  }
  field = "<robot>";
  return robot->Row();
}

Pose to_pose(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

/// The <name> of a package.xml, or empty.
std::string package_name(const fs::path& folder) {
  std::error_code ec;
  const fs::path xml = folder / "package.xml";
  if (!fs::is_regular_file(xml, ec) || fs::file_size(xml, ec) > (1u << 20)) return "";
  std::ifstream in(xml);
  std::stringstream text;
  text << in.rdbuf();
  const std::string t = text.str();
  const std::size_t b = t.find("<name>"), e = t.find("</name>");
  if (b == std::string::npos || e == std::string::npos || e < b) return "";
  std::string name = t.substr(b + 6, e - b - 6);
  const auto first = name.find_first_not_of(" \t\r\n"), last = name.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : name.substr(first, last - first + 1);
}

/// Where packages are looked for after the cell's map, in order: the entries of
/// ROS_PACKAGE_PATH, then the description's folder and its ancestors. A package is such a
/// folder (its package.xml names it) or a folder NAME inside one whose package.xml names NAME.
std::vector<fs::path> package_search_folders(const std::string& description_path) {
  std::vector<fs::path> folders;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream entries(env);
    for (std::string e; std::getline(entries, e, ':');) {
      if (!e.empty()) folders.emplace_back(e);
    }
  }
  std::error_code ec;
  for (fs::path d = fs::absolute(description_path, ec).parent_path(); !d.empty(); d = d.parent_path()) {
    folders.push_back(d);
    if (d == d.root_path()) break;
  }
  return folders;
}

/// The folder of package `name`, or empty: the cell's map, then package_search_folders.
fs::path find_package(const std::string& name, const std::string& urdf_path, const PackagePaths& packages) {
  if (const auto it = packages.find(name); it != packages.end()) return it->second;
  for (const fs::path& d : package_search_folders(urdf_path)) {
    if (package_name(d) == name) return d;
    if (package_name(d / name) == name) return d / name;
  }
  return {};
}

/// The path with `..` and symbolic links resolved (as far as it exists).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

/// Whether `p` (resolved) lies inside folder `dir` (resolved).
bool inside(const fs::path& p, const fs::path& dir) {
  const fs::path rp = resolved(p), rd = resolved(dir);
  auto a = rd.begin(), b = rp.begin();
  for (; a != rd.end(); ++a, ++b) {
    if (a->empty()) continue;  // a trailing separator
    if (b == rp.end() || *a != *b) return false;
  }
  return true;
}

std::string resolve_mesh(const std::string& filename, const std::string& urdf_path, int line,
                         const std::string& link, const PackagePaths& packages, const std::vector<std::string>& mesh_folders) {
  std::string f = filename;
  const std::string field = "link '" + link + "' <mesh filename>";
  if (f.rfind("package://", 0) == 0) {
    const std::string rest = f.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const fs::path folder = name.empty() ? fs::path() : find_package(name, urdf_path, packages);
    if (folder.empty()) {
      throw InputError(urdf_path, line, "link '" + link + "' <mesh filename>",
                       "package '" + name + "' of " + filename +
                           " not found: give its folder in the cell's robot.packages, in ROS_PACKAGE_PATH, or keep the "
                           "URDF inside the package (a folder with its package.xml)");
    }
    f = (folder / (slash == std::string::npos ? "" : rest.substr(slash + 1))).string();
    // A package's file stays in its package: no `..` out of it, no symbolic link leading
    // elsewhere (a vendor's URDF must not read the user's files into the outputs).
    if (!inside(f, folder)) {
      throw InputError(urdf_path, line, field,
                       excerpt(filename, 120) + " leaves the folder of package '" + name + "' (" + folder.string() +
                           ") after resolving '..' and symbolic links: refused");
    }
  }
  const bool by_uri = f.rfind("file://", 0) == 0;
  if (by_uri) f = f.substr(7);
  fs::path p(f);
  if ((by_uri || p.is_absolute()) && filename.rfind("package://", 0) != 0) {
    // file:// and absolute paths only inside the URDF's folder, the cell's folder or a
    // folder of robot.packages (README, Security).
    bool allowed = inside(p, fs::path(urdf_path).parent_path());
    for (const std::string& d : mesh_folders) allowed = allowed || inside(p, d);
    for (const auto& [n, d] : packages) allowed = allowed || inside(p, d);
    if (!allowed) {
      throw InputError(urdf_path, line, field,
                       excerpt(filename, 120) +
                           " is outside the folders a mesh may come from (the URDF's folder, the cell's folder, the folders "
                           "of robot.packages): give it relative to the URDF or as package://, or list its folder in "
                           "robot.packages");
    }
  }
  if (p.is_relative()) p = fs::path(urdf_path).parent_path() / p;
  // The error_code forms: a name the file system refuses (too long, a loop of links) is
  // bad input, not an exception from the standard library.
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InputError(urdf_path, line, "link '" + link + "' <mesh filename>",
                     "cannot open mesh file " + p.string() + ": " + ec.message());
  }
  if (!fs::exists(st)) {
    throw InputError(urdf_path, line, "link '" + link + "' <mesh filename>",
                     "mesh file not found: " + p.string());
  }
  const fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal().string();
}

// ---- the resource policy for a URDF's numbers (README, "Resource limits"): a model
// that no robot has (a joint range of 1e308 rad, a negative inertia) is refused before
// any stage sizes its work by it.
constexpr double kMaxRevoluteRange = 100.0;  // rad, |lower|, |upper| of a revolute joint
constexpr double kMaxMeshScale = 1e3;

void require_range(double x, double lo, double hi, const std::string& path, int line, const std::string& field, const char* unit) {
  if (!(x >= lo && x <= hi)) {
    std::ostringstream msg;
    msg << "must be between " << lo << " and " << hi << " " << unit << ", got " << x;
    throw InputError(path, line, field, msg.str());
  }
}

void require_origin(const urdf::Pose& p, const std::string& path, int line, const std::string& field) {
  for (double v : {p.position.x, p.position.y, p.position.z}) require_range(v, -kMaxExtent, kMaxExtent, path, line, field + " xyz", "m");
  for (double v : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w}) {
    if (!std::isfinite(v)) throw InputError(path, line, field + " rpy", "expected finite angles");
  }
}

/// A body's inertia about its centre of mass: symmetric positive semi-definite with
/// principal moments that satisfy the triangle inequality (I1 + I2 >= I3), to 1 % of the
/// largest moment (CAD exports round).
void require_inertia(const Eigen::Matrix3d& I, const std::string& path, int line, const std::string& field) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) require_range(I(r, c), -kMaxLinkInertia, kMaxLinkInertia, path, line, field, "kg·m²");
  }
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
  const double tol = 1e-2 * std::max(std::abs(m[2]), 1e-12);
  if (m[0] < -tol) {
    std::ostringstream msg;
    msg << "not a body's inertia: a principal moment is negative (" << m[0] << " kg·m²)";
    throw InputError(path, line, field, msg.str());
  }
  if (m[0] + m[1] < m[2] - tol) {
    std::ostringstream msg;
    msg << "not a body's inertia: the principal moments " << m[0] << ", " << m[1] << ", " << m[2]
        << " kg·m² break the triangle inequality (I1 + I2 >= I3)";
    throw InputError(path, line, field, msg.str());
  }
}

Geometry to_geometry(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& path,
                     int line, const std::string& link, const PackagePaths& packages, const std::vector<std::string>& mesh_folders) {
  Geometry out;
  const std::string where = "link '" + link + "' <collision>";
  require_origin(origin, path, line, where + " <origin>");
  out.X_LG = to_pose(origin);
  auto size = [&](double x, const std::string& field) { require_range(x, kMinExtent, kMaxExtent, path, line, where + " " + field, "m"); };
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      size(b.dim.x, "<box size>");
      size(b.dim.y, "<box size>");
      size(b.dim.z, "<box size>");
      out.shape = Geometry::Shape::kBox;
      out.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      size(c.radius, "<cylinder radius>");
      size(c.length, "<cylinder length>");
      out.shape = Geometry::Shape::kCylinder;
      out.radius = c.radius;
      out.length = c.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      out.shape = Geometry::Shape::kSphere;
      out.radius = static_cast<const urdf::Sphere&>(g).radius;
      size(out.radius, "<sphere radius>");
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      for (double sc : {m.scale.x, m.scale.y, m.scale.z}) {
        if (!(std::abs(sc) >= kMinExtent && std::abs(sc) <= kMaxMeshScale)) {
          std::ostringstream msg;
          msg << "each factor's size must be between " << kMinExtent << " and " << kMaxMeshScale << ", got " << sc;
          throw InputError(path, line, "link '" + link + "' <mesh scale>", msg.str());
        }
      }
      out.shape = Geometry::Shape::kMesh;
      out.mesh_path = resolve_mesh(m.filename, path, line, link, packages, mesh_folders);
      out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      out.mesh = load_mesh(out.mesh_path, path, line, "link '" + link + "' <mesh filename>");
      break;
    }
  }
  return out;
}

/// urdfdom's model of the text; its error, when it rejects it, at the line it means.
urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, const XmlLines& lines, const std::string& path) {
  CapturedLog log;
  urdf::ModelInterfaceSharedPtr urdf;
  {
    ScopedCapture capture(log);
    urdf = urdf::parseURDF(xml);
  }
  if (!urdf) {
    // urdfdom names the element, not the line: find the named link or joint.
    int line = 0;
    const std::string& m = log.first_error;
    for (const auto* names : {&lines.joint, &lines.link}) {
      for (const auto& [name, row] : *names) {
        if (line == 0 && (m.find("[" + name + "]") != std::string::npos || m.find("'" + name + "'") != std::string::npos)) line = row;
      }
    }
    std::string field;
    if (line == 0) line = urdfdom_error_line(xml, m, field);
    throw InputError(path, line, field, "invalid URDF: " + (m.empty() ? "urdfdom rejected it" : m));
  }
  return urdf;
}

/// A link: its inertial (checked) and its collision geometry (meshes loaded).
Link to_link(const urdf::Link& ul, const XmlLines& lines, const std::string& path, const PackagePaths& packages,
             const std::vector<std::string>& mesh_folders, std::vector<std::string>& warnings) {
  const urdf::Link* l = &ul;
  Link link;
  link.name = l->name;
  const int line = lines.link.count(l->name) ? lines.link.at(l->name) : 0;
  if (l->inertial) {
    const auto& in = *l->inertial;
    const Pose X_LI = to_pose(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    link.inertial.mass = in.mass;
    link.inertial.p_LCom = X_LI.translation();
    link.inertial.I_Com_L = X_LI.linear() * I * X_LI.linear().transpose();
    if (in.mass < 0) {
      throw InputError(path, line, "link '" + l->name + "' <mass value>",
                       "mass must not be negative, got " + std::to_string(in.mass));
    }
    require_range(in.mass, 0, kMaxLinkMass, path, line, "link '" + l->name + "' <mass value>", "kg");
    require_origin(in.origin, path, line, "link '" + l->name + "' <inertial> <origin>");
    require_inertia(I, path, line, "link '" + l->name + "' <inertia>");
  }
  for (const auto& c : l->collision_array) {
    if (!c || !c->geometry) continue;
    link.collision.push_back(to_geometry(*c->geometry, c->origin, path, line, l->name, packages, mesh_folders));
    if (const auto& mesh = link.collision.back().mesh; mesh && mesh->duplicates_removed > 0) {
      warnings.push_back("link '" + l->name + "': mesh " + link.collision.back().mesh_path + " repeats " +
                       std::to_string(mesh->duplicates_removed) + " triangles; the repeats were dropped");
    }
  }
  return link;
}

/// A movable joint's range, velocity and effort limits, checked.
struct JointRange {
  double lower = 0, upper = 0, velocity = 0, effort = 0;
};
JointRange joint_range(const urdf::JointLimits& L, const Joint& joint, const std::string& path, int line,
                       const std::string& field, std::vector<std::string>& warnings) {
  double lower = L.lower, upper = L.upper;
  if (joint.type == JointType::kContinuous) {
    lower = -HUGE_VAL;
    upper = HUGE_VAL;
  } else if (lower > upper) {
    std::ostringstream msg;
    msg << "inverted position limits: lower " << lower << " > upper " << upper;
    throw InputError(path, line, field + " <limit>", msg.str());
  }
  if (joint.type != JointType::kContinuous) {
    // A revolute joint turns at most 100 rad either way (16 turns), a prismatic one
    // travels at most 100 m: beyond that, stages that sample the range would not end.
    const double cap = joint.type == JointType::kRevolute ? kMaxRevoluteRange : kMaxExtent;
    const char* unit = joint.type == JointType::kRevolute ? "rad" : "m";
    require_range(lower, -cap, cap, path, line, field + " <limit lower>", unit);
    require_range(upper, -cap, cap, path, line, field + " <limit upper>", unit);
  }
  require_range(L.velocity, -1e3, 1e3, path, line, field + " <limit velocity>", "(rad/s or m/s)");
  require_range(L.effort, -1e7, 1e7, path, line, field + " <limit effort>", "(N·m or N)");
  if (!(L.velocity > 0)) {
    throw InputError(path, line, field + " <limit velocity>",
                     "must be positive, got " + std::to_string(L.velocity));
  }
  double effort = L.effort;
  if (effort == 0) {
    // ROS-Industrial's "unknown": no torque limit for this joint, none claimed.
    effort = HUGE_VAL;
    warnings.push_back("joint '" + joint.name + "' has effort=\"0\" (unknown) in the URDF: its torque limit is off");
  } else if (!(effort > 0)) {
    throw InputError(path, line, field + " <limit effort>",
                     "must be positive (or 0 for unknown), got " + std::to_string(L.effort));
  }
  return {lower, upper, L.velocity, effort};
}

}  // namespace

RobotModel parse_urdf(const std::string& text, const std::string& path, const PackagePaths& packages,
                      const std::vector<std::string>& mesh_folders) {
  // TinyXML 2.6.2 (Debian's, under urdfdom too) steps over a UTF-8 sequence whole even
  // where the end of the text cuts it short, and then reads on past the end — into
  // whatever the heap holds there, so it shows only sometimes (the URDF fuzzer found it
  // after 10⁵ runs: tests/fuzz/regressions/urdf_loader/utf8-cut-at-the-end.urdf). Both
  // parse a copy followed by NUL bytes, so such a step lands inside the string; the first
  // NUL still ends the text for TinyXML.
  const std::string xml = text + std::string(8, '\0');
  const XmlLines lines = scan_xml(xml, path);
  const urdf::ModelInterfaceSharedPtr urdf = parse_with_urdfdom(xml, lines, path);

  RobotModel model;
  model.name = urdf->getName();
  // Breadth-first from the root: every joint comes after its parent link's joint.
  std::vector<urdf::LinkConstSharedPtr> order{urdf->getRoot()};
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const auto& child : order[i]->child_links) order.push_back(child);
  }
  std::map<std::string, int> link_index;
  for (const auto& l : order) {
    const int idx = static_cast<int>(model.links.size());
    link_index[l->name] = idx;
    Link link = to_link(*l, lines, path, packages, mesh_folders, model.warnings);
    model.links.push_back(std::move(link));
  }
  model.root_link = 0;

  std::vector<std::string> names;
  std::vector<double> lo, hi, vel, eff;
  std::vector<std::string> no_inertial;  // links moved by a joint, without mass data
  for (std::size_t i = 1; i < order.size(); ++i) {
    const auto& uj = order[i]->parent_joint;
    const int line = lines.joint.count(uj->name) ? lines.joint.at(uj->name) : 0;
    const std::string field = "joint '" + uj->name + "'";
    Joint joint;
    joint.name = uj->name;
    joint.parent_link = link_index.at(uj->parent_link_name);
    joint.child_link = link_index.at(uj->child_link_name);
    require_origin(uj->parent_to_joint_origin_transform, path, line, field + " <origin>");
    joint.X_PJ = to_pose(uj->parent_to_joint_origin_transform);
    joint.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      default:
        throw InputError(path, line, field, "unsupported joint type (floating and planar joints "
                                            "are not supported)");
    }
    if (joint.type != JointType::kFixed) {
      if (joint.axis.norm() < 1e-12) throw InputError(path, line, field + " <axis>", "zero axis");
      joint.axis.normalize();
      if (!uj->limits) throw InputError(path, line, field + " <limit>", "missing <limit>");
      const JointRange r = joint_range(*uj->limits, joint, path, line, field, model.warnings);
      joint.q_index = model.dof++;
      model.joint_of_q.push_back(static_cast<int>(model.joints.size()));
      names.push_back(joint.name);
      lo.push_back(r.lower);
      hi.push_back(r.upper);
      vel.push_back(r.velocity);
      eff.push_back(r.effort);
    }
    model.links[joint.child_link].parent_joint = static_cast<int>(model.joints.size());
    if (joint.type != JointType::kFixed && !order[i]->inertial) {
      no_inertial.push_back(uj->child_link_name);
    }
    model.joints.push_back(joint);
  }
  if (!no_inertial.empty()) {
    model.dynamics_known = false;
    std::string list;
    for (const std::string& l : no_inertial) list += (list.empty() ? "" : ", ") + l;
    model.warnings.push_back("the URDF gives no <inertial> for " + list +
                             ": the drive torques are unknown — no torque limits, no torque figures");
  }
  auto vec = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval();
  };
  try {
    model.limits = JointLimits(names, vec(lo), vec(hi), vec(vel), vec(eff));
  } catch (const InputError& e) {
    throw InputError(path, 0, "", e.message());
  }
  return model;
}

void require_body_inertia(const Eigen::Matrix3d& I, const std::string& path, int line, const std::string& field) {
  require_inertia(I, path, line, field);
}

PackagePaths known_packages(const std::string& description_path, const PackagePaths& packages) {
  PackagePaths known = packages;
  for (const fs::path& d : package_search_folders(description_path)) {
    if (const std::string n = package_name(d); !n.empty()) known.emplace(n, d.string());
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path c = it->path();
      if (!known.count(c.filename().string()) && package_name(c) == c.filename().string()) known.emplace(c.filename().string(), c.string());
    }
  }
  return known;
}

RobotModel load_urdf(const std::string& path, const PackagePaths& packages, const std::vector<std::string>& mesh_folders) {
  return parse_urdf(read_input_file(path, kMaxUrdfBytes, "URDF file"), path, packages, mesh_folders);
}

}  // namespace cellplan
