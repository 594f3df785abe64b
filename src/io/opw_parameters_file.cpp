#include "cellplan/opw_parameters_file.h"

#include <cmath>
#include <cstdlib>
#include <set>

#include <yaml-cpp/yaml.h>

#include "cellplan/error.h"
#include "cellplan/resource_limits.h"

namespace cellplan {
namespace {

constexpr const char* kGeometry = "opw_kinematics_geometric_parameters";
constexpr const char* kOffsets = "opw_kinematics_joint_offsets";
constexpr const char* kSigns = "opw_kinematics_joint_sign_corrections";

class OpwFileReader {
 public:
  explicit OpwFileReader(std::string path) : path_(std::move(path)) {}

  OpwParameters read() const {
    const std::string text = read_input_file(path_, 1u << 20, "OPW parameter file");
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError(path_, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
    }
    if (!root.IsMap() || !root[kGeometry]) {
      throw InputError(path_, 0, kGeometry, "missing: not a ROS-Industrial OPW parameter file");
    }
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      if (key != kGeometry && key != kOffsets && key != kSigns) fail(kv.first, key, "unknown key (expected " + std::string(kGeometry) + ", " + kOffsets + ", " + kSigns + ")");
    }
    OpwParameters p;
    const YAML::Node g = root[kGeometry];
    if (!g.IsMap()) fail(g, kGeometry, "expected a map of a1, a2, b, c1, c2, c3, c4");
    const std::set<std::string> names{"a1", "a2", "b", "c1", "c2", "c3", "c4"};
    for (const auto& kv : g) {
      if (!names.count(kv.first.Scalar())) fail(kv.first, std::string(kGeometry) + "." + kv.first.Scalar(), "unknown key");
    }
    double* fields[] = {&p.a1, &p.a2, &p.b, &p.c1, &p.c2, &p.c3, &p.c4};
    const char* keys[] = {"a1", "a2", "b", "c1", "c2", "c3", "c4"};
    for (int i = 0; i < 7; ++i) {
      const std::string field = std::string(kGeometry) + "." + keys[i];
      if (!g[keys[i]]) fail(g, field, "missing");
      *fields[i] = value(g[keys[i]], field);
      if (std::abs(*fields[i]) > 100) fail(g[keys[i]], field, "a length over 100 m");
    }
    if (root[kOffsets]) {
      const YAML::Node o = six(root[kOffsets], kOffsets);
      for (std::size_t i = 0; i < 6; ++i) {
        p.offsets[i] = value(o[i], std::string(kOffsets) + "[" + std::to_string(i) + "]");
        if (std::abs(p.offsets[i]) > 4 * M_PI) fail(o[i], std::string(kOffsets) + "[" + std::to_string(i) + "]", "an offset beyond ±4π rad (degrees? write deg(x))");
      }
    }
    if (root[kSigns]) {
      const YAML::Node s = six(root[kSigns], kSigns);
      for (std::size_t i = 0; i < 6; ++i) {
        const std::string field = std::string(kSigns) + "[" + std::to_string(i) + "]";
        p.signs[i] = value(s[i], field);
        if (p.signs[i] != 1.0 && p.signs[i] != -1.0) fail(s[i], field, "must be 1 or -1");
      }
    }
    return p;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    throw InputError(path_, node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0, field, message);
  }

  YAML::Node six(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 6) fail(node, field, "expected a list of 6 values");
    return node;
  }

  /// A number, or deg(x): x degrees (the ROS-Industrial files' form).
  double value(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a number or deg(x)");
    std::string s = node.Scalar();
    double scale = 1.0;
    if (s.size() > 5 && s.compare(0, 4, "deg(") == 0 && s.back() == ')') {
      s = s.substr(4, s.size() - 5);
      scale = M_PI / 180.0;
    }
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    while (end && *end == ' ') ++end;
    if (s.empty() || !end || *end || !std::isfinite(x)) fail(node, field, "expected a finite number or deg(x), got " + excerpt(node.Scalar()));
    return x * scale;
  }

  std::string path_;
};

}  // namespace

OpwParameters read_opw_parameters_file(const std::string& path) { return OpwFileReader(path).read(); }

}  // namespace cellplan
