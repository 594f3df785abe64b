#include "cellplan/robot_dynamics_file.h"

#include <cmath>
#include <sstream>

#include <tinyxml.h>
#include <yaml-cpp/yaml.h>

#include "cellplan/error.h"
#include "cellplan/resource_limits.h"
#include "cellplan/urdf_loader.h"

namespace cellplan {
namespace {

int line_of(const YAML::Node& n) { return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

double number(const YAML::Node& n, const std::string& path, const std::string& field, double lo, double hi) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(path, line_of(n), field, "expected a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream msg;
    msg << "must be a finite number from " << lo << " to " << hi << ", got " << v;
    throw InputError(path, line_of(n), field, msg.str());
  }
  return v;
}

void only_keys(const YAML::Node& n, const std::string& path, const std::string& field, std::initializer_list<const char*> keys) {
  if (!n.IsMap()) throw InputError(path, line_of(n), field, "expected a mapping");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    bool known = false;
    for (const char* a : keys) known = known || k == a;
    if (!known) throw InputError(path, line_of(kv.first), field.empty() ? k : field + "." + k, "unknown key");
  }
}

std::string text_of(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

}  // namespace

RobotDynamicsFile read_robot_dynamics_file(const std::string& path) {
  RobotDynamicsFile d;
  d.path = path;
  YAML::Node root;
  try {
    root = YAML::Load(read_input_file(path, kMaxCellFileBytes, "dynamics file"));
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
  only_keys(root, path, "", {"links", "joints", "source"});
  if (const YAML::Node links = root["links"]) {
    if (!links.IsMap()) throw InputError(path, line_of(links), "links", "expected a mapping of link names");
    for (const auto& kv : links) {
      const std::string name = kv.first.Scalar(), f = "links." + name;
      only_keys(kv.second, path, f, {"mass", "com", "inertia"});
      LinkDynamics l;
      l.line = line_of(kv.first);
      if (!kv.second["mass"]) throw InputError(path, l.line, f + ".mass", "missing required key");
      l.mass = number(kv.second["mass"], path, f + ".mass", 0, kMaxLinkMass);
      if (const YAML::Node c = kv.second["com"]) {
        if (!c.IsSequence() || c.size() != 3) throw InputError(path, line_of(c), f + ".com", "expected [x, y, z] (m)");
        for (int i = 0; i < 3; ++i) l.com[i] = number(c[static_cast<std::size_t>(i)], path, f + ".com", -kMaxExtent, kMaxExtent);
      }
      const YAML::Node in = kv.second["inertia"];
      if (!in || !in.IsSequence() || in.size() != 6) {
        throw InputError(path, in ? line_of(in) : l.line, f + ".inertia", "expected [ixx, iyy, izz, ixy, ixz, iyz] (kg·m²)");
      }
      for (int i = 0; i < 6; ++i) l.inertia[i] = number(in[static_cast<std::size_t>(i)], path, f + ".inertia", -kMaxLinkInertia, kMaxLinkInertia);
      Eigen::Matrix3d I;
      I << l.inertia[0], l.inertia[3], l.inertia[4], l.inertia[3], l.inertia[1], l.inertia[5], l.inertia[4], l.inertia[5], l.inertia[2];
      require_body_inertia(I, path, line_of(in), f + ".inertia");
      d.links[name] = l;
    }
  }
  if (const YAML::Node joints = root["joints"]) {
    if (!joints.IsMap()) throw InputError(path, line_of(joints), "joints", "expected a mapping of joint names");
    for (const auto& kv : joints) {
      const std::string name = kv.first.Scalar(), f = "joints." + name;
      only_keys(kv.second, path, f, {"effort"});
      if (!kv.second["effort"]) throw InputError(path, line_of(kv.first), f + ".effort", "missing required key");
      const double e = number(kv.second["effort"], path, f + ".effort", 0, 1e7);
      if (!(e > 0)) throw InputError(path, line_of(kv.second["effort"]), f + ".effort", "must be positive");
      d.efforts[name] = e;
      d.effort_lines[name] = line_of(kv.first);
    }
  }
  return d;
}

std::string supplement_urdf(const std::string& urdf_text, const std::string& urdf_path, const RobotDynamicsFile& dynamics) {
  TiXmlDocument doc;
  doc.Parse((urdf_text + std::string(8, '\0')).c_str(), nullptr, TIXML_ENCODING_UTF8);
  TiXmlElement* robot = doc.RootElement();
  if (doc.Error() || !robot) return urdf_text;  // the URDF loader says what is wrong with it
  auto find = [&](const char* tag, const std::string& name) -> TiXmlElement* {
    for (TiXmlElement* e = robot->FirstChildElement(tag); e; e = e->NextSiblingElement(tag)) {
      if (const char* n = e->Attribute("name"); n && name == n) return e;
    }
    return nullptr;
  };
  for (const auto& [name, l] : dynamics.links) {
    TiXmlElement* link = find("link", name);
    if (!link) throw InputError(dynamics.path, l.line, "links." + name, "the URDF " + urdf_path + " has no link " + excerpt(name) + " (a file of another robot?)");
    while (TiXmlElement* old = link->FirstChildElement("inertial")) link->RemoveChild(old);
    TiXmlElement inertial("inertial"), origin("origin"), mass("mass"), inertia("inertia");
    origin.SetAttribute("xyz", text_of(l.com.x()) + " " + text_of(l.com.y()) + " " + text_of(l.com.z()));
    origin.SetAttribute("rpy", "0 0 0");
    mass.SetAttribute("value", text_of(l.mass));
    const char* keys[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
    for (int i = 0; i < 6; ++i) inertia.SetAttribute(keys[i], text_of(l.inertia[i]));
    inertial.InsertEndChild(origin);
    inertial.InsertEndChild(mass);
    inertial.InsertEndChild(inertia);
    link->InsertEndChild(inertial);
  }
  for (const auto& [name, effort] : dynamics.efforts) {
    TiXmlElement* joint = find("joint", name);
    TiXmlElement* limit = joint ? joint->FirstChildElement("limit") : nullptr;
    if (!limit) {
      throw InputError(dynamics.path, dynamics.effort_lines.at(name), "joints." + name,
                       "the URDF " + urdf_path + " has no moving joint " + excerpt(name) + " with a <limit>");
    }
    limit->SetAttribute("effort", text_of(effort));
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace cellplan
