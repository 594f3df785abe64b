// libFuzzer harness: the controller exporters. The input is either
//   mode 0: hostile names — the cell's name, the tool's name and the support points'
//           labels (split at NUL bytes) put into a fixed six-axis motion, exported as
//           URScript (servoj and movej), RAPID and KRL. Every program must consist of
//           exactly the statements of the same export with plain names (comments cut
//           off at the language's comment character; the identifiers a label shapes
//           normalised): a name can change comments, never add or alter a statement.
//   mode 1: a plan.json document, read back with a fixed trajectory.json and exported
//           when it is accepted: bad input ends as InputError or a refused export, never
//           anything else, and an accepted one writes only finite numbers.
// The first byte picks the mode.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cellplan/controller_export.h"
#include "cellplan/error.h"

namespace {

using cellplan::ControllerConvention;
using cellplan::ExportFormat;
using cellplan::PlannedMotion;

/// Three support points of a six-axis arm, a smooth cubic between each, a grasp at the
/// middle one: the structure of a pick-and-place, with numbers well inside any limit.
PlannedMotion fixed_motion(const std::string& vendor) {
  PlannedMotion m;
  m.cell = "cell";
  m.source = "fuzz/plan.json";
  m.duration = 2.0;
  m.joint_names = {"a1", "a2", "a3", "a4", "a5", "a6"};
  m.lower = Eigen::VectorXd::Constant(6, -3.0);
  m.upper = Eigen::VectorXd::Constant(6, 3.0);
  m.velocity_limits = Eigen::VectorXd::Constant(6, 3.0);
  m.max_deviation = 0.01;
  const Eigen::VectorXd q[3] = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Constant(6, 0.5), Eigen::VectorXd::Constant(6, -0.5)};
  m.trajectory.dof = 6;
  m.trajectory.order = 4;
  m.trajectory.t = {0.0, 1.0, 2.0};
  for (int piece = 0; piece < 2; ++piece) {
    for (int a = 0; a < 6; ++a) {
      const double d = q[piece + 1][a] - q[piece][a];  // q0 + d (3u² − 2u³) on u in [0, 1]
      for (double c : {q[piece][a], 0.0, 3 * d, -2 * d}) m.trajectory.coefficients.push_back(c);
    }
  }
  for (int k = 0; k < 3; ++k) {
    PlannedMotion::Point p;
    p.label = "P" + std::to_string(k);
    p.q = q[k];
    p.time = k;
    p.position = Eigen::Vector3d(0.4 + 0.1 * k, 0.1 * k, 0.3);
    m.points.push_back(p);
  }
  m.events.push_back({1.0, 0.0, true, "P1"});
  PlannedMotion::Tool tool;
  tool.name = "gripper";
  tool.inertial.mass = 1.0;
  tool.X_FT.translation() = Eigen::Vector3d(0, 0, 0.1);
  m.tool = tool;
  ControllerConvention c;
  c.vendor = vendor;
  c.model = vendor == "ur" ? "e-series" : vendor == "abb" ? "irc5" : "krc4";
  c.signs = Eigen::VectorXd::Ones(6);
  c.offsets = Eigen::VectorXd::Zero(6);
  c.gripper_output = vendor == "abb" ? "doGripper" : "1";
  m.controller = c;
  return m;
}

struct Case {
  const char* vendor;
  ExportFormat format;
  bool movej;
  char comment;
};
const Case kCases[] = {{"ur", ExportFormat::kUrscript, false, '#'},
                       {"ur", ExportFormat::kUrscript, true, '#'},
                       {"abb", ExportFormat::kRapid, false, '!'},
                       {"kuka", ExportFormat::kKrl, false, ';'}};

std::vector<std::string> statements(const std::vector<cellplan::ExportedFile>& files, char comment) {
  static const std::regex target(R"(\bjt([0-9]+)_\w*)"), tool(R"(\bt_\w+)");
  std::vector<std::string> out;
  for (const cellplan::ExportedFile& f : files) {
    std::istringstream in(f.content);
    for (std::string line; std::getline(in, line);) {
      std::string code = line.substr(0, line.find(comment));
      if (code.find_first_not_of(' ') == std::string::npos) continue;
      out.push_back(std::regex_replace(std::regex_replace(code, target, "jt$1"), tool, "t_"));
    }
  }
  return out;
}

cellplan::ExportResult run(const PlannedMotion& m, const Case& c) {
  cellplan::ExportOptions o;
  o.format = c.format;
  o.urscript_movej = c.movej;
  o.name = "prog";
  o.period = 0.05;  // a short stream: the statements, not their count, are under test
  return cellplan::export_motion(m, o);
}

/// The fixed motion exports whatever its names: a refusal there is a finding.
std::vector<cellplan::ExportedFile> exported(const cellplan::ExportResult& r) {
  if (!r.exported()) std::abort();
  return r.files;
}

void hostile_names(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\0') {
      parts.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  parts.resize(5);
  for (const Case& c : kCases) {
    PlannedMotion m = fixed_motion(c.vendor);
    const std::vector<std::string> plain = statements(exported(run(m, c)), c.comment);
    m.cell = parts[0];
    m.tool->name = parts[1];
    for (int k = 0; k < 3; ++k) m.points[static_cast<std::size_t>(k)].label = parts[static_cast<std::size_t>(2 + k)];
    m.events[0].point = m.points[1].label;
    // Two points with one label: the grasp still belongs to the one at its time.
    if (statements(exported(run(m, c)), c.comment) != plain) std::abort();
  }
}

void plan_document(const std::string& text) {
  // The trajectory of the fixed motion, as trajectory.json writes it.
  static const std::string trajectory = [] {
    const PlannedMotion m = fixed_motion("kuka");
    std::ostringstream o;
    o.precision(17);
    o << "{\"dof\": 6, \"order\": 4, \"knots\": [0, 1, 2], \"coefficients\": [";
    for (std::size_t i = 0; i < m.trajectory.coefficients.size(); ++i) o << (i ? ", " : "") << m.trajectory.coefficients[i];
    o << "]}";
    return o.str();
  }();
  PlannedMotion m;
  try {
    m = cellplan::read_plan_documents(text, trajectory, "fuzz");
  } catch (const cellplan::InputError&) {
    return;
  }
  for (const Case& c : kCases) {
    try {
      static const std::regex not_finite(R"(\b(inf|nan|null)\b)", std::regex::icase);
      for (const std::string& s : statements(run(m, c).files, c.comment)) {  // refused: no statements
        if (std::regex_search(s, not_finite)) std::abort();
      }
    } catch (const cellplan::InputError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0) hostile_names(text);
  else plan_document(text);
  return 0;
}
