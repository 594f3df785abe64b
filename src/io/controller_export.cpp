#include "cellplan/controller_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cellplan/error.h"
#include "cellplan/json.h"

namespace cellplan {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- reading the plan folder

namespace {

/// Inside the exporters only: a limit broken on the way, turned into
/// ExportResult::refused by export_motion (the API has one exception type, InputError).
struct Refused {
  explicit Refused(std::string m) : message(std::move(m)) {}
  std::string message;
};

}  // namespace

namespace {

/// One JSON file of the plan folder, with messages that name it and the field.
class PlanFile {
 public:
  PlanFile(const std::string& text, std::string path) : path_(std::move(path)) {
    try {
      root_ = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      const std::size_t upto = std::min<std::size_t>(e.byte, text.size());
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
      throw InputError(path_, line, "", "not valid JSON");
    }
    if (!root_.is_object()) throw InputError(path_, 1, "", "expected a JSON object");
  }
  const nlohmann::json& root() const { return root_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(path_, 0, field, message);
  }
  const nlohmann::json& at(const nlohmann::json& j, const std::string& key, const std::string& field) const {
    if (!j.is_object() || !j.contains(key)) fail(field, "missing");
    return j[key];
  }
  double number(const nlohmann::json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(field, "expected a finite number");
    return x;
  }
  /// A number in [lo, hi] (the ranges of the cell file's resource policy: a plan folder is
  /// read as carefully as a cell, since a program goes from it to a controller).
  double bounded(const nlohmann::json& j, const std::string& field, double lo, double hi) const {
    const double x = number(j, field);
    if (!(x >= lo && x <= hi)) fail(field, "must be between " + format_number(lo) + " and " + format_number(hi) + ", got " + format_number(x));
    return x;
  }
  Eigen::VectorXd bounded_vector(const nlohmann::json& j, const std::string& field, int size, double lo, double hi,
                                 bool null_is_inf = false) const {
    const Eigen::VectorXd v = vector(j, field, size, null_is_inf);
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (null_is_inf && std::isinf(v[i])) continue;
      if (!(v[i] >= lo && v[i] <= hi)) {
        fail(field + "[" + std::to_string(i) + "]", "must be between " + format_number(lo) + " and " + format_number(hi) + ", got " +
                                                         format_number(v[i]));
      }
    }
    return v;
  }
  /// null reads as +inf (how plan.json writes an unbounded value).
  double number_or_inf(const nlohmann::json& j, const std::string& field) const {
    return j.is_null() ? std::numeric_limits<double>::infinity() : number(j, field);
  }
  std::string text(const nlohmann::json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "expected a string");
    return j.get<std::string>();
  }
  Eigen::VectorXd vector(const nlohmann::json& j, const std::string& field, int size, bool null_is_inf = false) const {
    if (!j.is_array() || (size >= 0 && static_cast<int>(j.size()) != size)) {
      fail(field, "expected a list of " + (size >= 0 ? std::to_string(size) + " numbers" : std::string("numbers")));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string fi = field + "[" + std::to_string(i) + "]";
      v[static_cast<Eigen::Index>(i)] = null_is_inf ? number_or_inf(j[i], fi) : number(j[i], fi);
    }
    return v;
  }

 private:
  std::string path_;
  nlohmann::json root_;
};

// The cell file's ranges (README, resource policy), applied again to what plan.json says.
constexpr double kMaxLength = 100, kMaxAngle = 1000, kMaxTime = 1e6, kMaxMass = 1e5, kMaxInertia = 1e6;

Pose pose_of(const PlanFile& f, const nlohmann::json& j, const std::string& field) {
  const Eigen::VectorXd xyz = f.bounded_vector(f.at(j, "xyz", field + ".xyz"), field + ".xyz", 3, -kMaxLength, kMaxLength);
  const Eigen::VectorXd rpy = f.bounded_vector(f.at(j, "rpy", field + ".rpy"), field + ".rpy", 3, -kMaxAngle, kMaxAngle);
  Pose X = Pose::Identity();
  X.linear() = rotation_from_rpy(rpy[0], rpy[1], rpy[2]);
  X.translation() = xyz;
  return X;
}

Inertial inertial_of(const PlanFile& f, const nlohmann::json& j, const std::string& field) {
  Inertial in;
  in.mass = f.bounded(f.at(j, "mass", field + ".mass"), field + ".mass", 0, kMaxMass);
  in.p_LCom = f.bounded_vector(f.at(j, "com", field + ".com"), field + ".com", 3, -kMaxLength, kMaxLength);
  const Eigen::VectorXd I = f.bounded_vector(f.at(j, "inertia", field + ".inertia"), field + ".inertia", 6, -kMaxInertia, kMaxInertia);
  in.I_Com_L << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  return in;
}

}  // namespace

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot read the file (is this the --out folder of a successful cellplan plan?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

PlannedMotion read_plan_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "", "not a folder (give the --out folder of cellplan plan)");
  const fs::path plan_path = fs::path(dir) / "plan.json", trajectory_path = fs::path(dir) / "trajectory.json";
  const std::string plan_text = read_text(plan_path);
  // A failed plan has no trajectory.json: say that it failed, not that a file is missing.
  if (!fs::exists(trajectory_path, ec)) return read_plan_documents(plan_text, "", dir);
  return read_plan_documents(plan_text, read_text(trajectory_path), dir);
}

PlannedMotion read_plan_documents(const std::string& plan_json, const std::string& trajectory_json, const std::string& dir) {
  const PlanFile plan(plan_json, (fs::path(dir) / "plan.json").string());
  const nlohmann::json& j = plan.root();
  PlannedMotion m;
  m.source = plan.path();
  m.cell = plan.text(plan.at(j, "cell", "cell"), "cell");
  m.status = plan.text(plan.at(j, "status", "status"), "status");
  if (m.status != "success") return m;  // export_motion refuses it
  if (trajectory_json.empty()) {
    throw InputError((fs::path(dir) / "trajectory.json").string(), 0, "", "missing (the folder holds an incomplete plan)");
  }
  const nlohmann::json& names = plan.at(j, "joint_names", "joint_names");
  if (!names.is_array() || names.empty()) plan.fail("joint_names", "expected a list of joint names");
  for (std::size_t i = 0; i < names.size(); ++i) m.joint_names.push_back(plan.text(names[i], "joint_names[" + std::to_string(i) + "]"));
  const int n = static_cast<int>(m.joint_names.size());
  m.duration = plan.bounded(plan.at(j, "duration", "duration"), "duration", 0, kMaxTime);
  const nlohmann::json& limits = plan.at(j, "joint_limits", "joint_limits");
  // null is an unbounded (continuous) joint: -inf below, +inf above.
  m.lower = plan.bounded_vector(plan.at(limits, "lower", "joint_limits.lower"), "joint_limits.lower", n, -kMaxAngle, kMaxAngle, true);
  for (int a = 0; a < n; ++a) {
    if (std::isinf(m.lower[a])) m.lower[a] = -m.lower[a];
  }
  m.upper = plan.bounded_vector(plan.at(limits, "upper", "joint_limits.upper"), "joint_limits.upper", n, -kMaxAngle, kMaxAngle, true);
  for (int a = 0; a < n; ++a) {
    if (!(m.lower[a] <= m.upper[a])) plan.fail("joint_limits.lower[" + std::to_string(a) + "]", "is above the upper limit");
  }
  m.velocity_limits = plan.bounded_vector(plan.at(j, "velocity_limits", "velocity_limits"), "velocity_limits", n, 1e-9, 1e3, true);
  m.max_deviation = plan.at(j, "max_deviation", "max_deviation").is_null()
                        ? std::numeric_limits<double>::infinity()
                        : plan.bounded(j["max_deviation"], "max_deviation", 0, kMaxLength);

  const nlohmann::json& points = plan.at(j, "support_points", "support_points");
  const nlohmann::json& qs = plan.at(j, "sequence_configurations", "sequence_configurations");
  const nlohmann::json& times = plan.at(j, "time_scale", "time_scale");
  if (!points.is_array() || !qs.is_array() || !times.is_array() || points.size() != qs.size() || points.size() != times.size() ||
      points.size() < 2) {
    plan.fail("support_points", "expected as many support points, sequence_configurations and time_scale entries (at least 2)");
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string f = "support_points[" + std::to_string(k) + "]";
    PlannedMotion::Point p;
    p.label = plan.text(plan.at(points[k], "label", f + ".label"), f + ".label");
    p.position = plan.bounded_vector(plan.at(points[k], "position", f + ".position"), f + ".position", 3, -kMaxLength, kMaxLength);
    p.q = plan.bounded_vector(qs[k], "sequence_configurations[" + std::to_string(k) + "]", n, -kMaxAngle, kMaxAngle);
    p.time = plan.bounded(times[k], "time_scale[" + std::to_string(k) + "]", 0, kMaxTime);
    if (k > 0 && !(p.time >= m.points.back().time)) plan.fail("time_scale[" + std::to_string(k) + "]", "times must not decrease");
    m.points.push_back(std::move(p));
  }
  if (j.contains("events")) {
    const nlohmann::json& ev = j["events"];
    if (!ev.is_array()) plan.fail("events", "expected a list");
    for (std::size_t i = 0; i < ev.size(); ++i) {
      const std::string f = "events[" + std::to_string(i) + "]";
      PlannedMotion::Event e;
      e.time = plan.bounded(plan.at(ev[i], "time", f + ".time"), f + ".time", 0, kMaxTime);
      e.duration = plan.bounded(plan.at(ev[i], "duration", f + ".duration"), f + ".duration", 0, kMaxTime);
      const std::string kind = plan.text(plan.at(ev[i], "event", f + ".event"), f + ".event");
      if (kind != "close" && kind != "open") plan.fail(f + ".event", "expected close or open, got " + excerpt(kind));
      e.close = kind == "close";
      e.point = plan.text(plan.at(ev[i], "point", f + ".point"), f + ".point");
      m.events.push_back(e);
    }
  }
  if (j.contains("tool") && !j["tool"].is_null()) {
    PlannedMotion::Tool t;
    t.name = plan.text(plan.at(j["tool"], "name", "tool.name"), "tool.name");
    t.X_FT = pose_of(plan, plan.at(j["tool"], "tcp", "tool.tcp"), "tool.tcp");
    t.inertial = inertial_of(plan, j["tool"], "tool");
    m.tool = t;
  }
  if (j.contains("part") && !j["part"].is_null()) m.part = inertial_of(plan, j["part"], "part");
  if (j.contains("controller") && !j["controller"].is_null()) {
    const nlohmann::json& c = j["controller"];
    ControllerConvention cc;
    cc.vendor = plan.text(plan.at(c, "vendor", "controller.vendor"), "controller.vendor");
    cc.model = plan.text(plan.at(c, "model", "controller.model"), "controller.model");
    cc.signs = plan.vector(plan.at(c, "signs", "controller.signs"), "controller.signs", n);
    cc.offsets = plan.vector(plan.at(c, "offsets", "controller.offsets"), "controller.offsets", n);
    const nlohmann::json& coupled = plan.at(c, "j23_coupled", "controller.j23_coupled");
    if (!coupled.is_boolean()) plan.fail("controller.j23_coupled", "expected true or false");
    cc.j23_coupled = coupled.get<bool>();
    cc.gripper_output = plan.text(plan.at(c, "gripper_output", "controller.gripper_output"), "controller.gripper_output");
    // The cell loader's rules, again: plan.json may have been edited since it was written.
    if (const auto problem = controller_problem(cc, n)) {
      plan.fail(problem->field.empty() ? "controller" : "controller." + problem->field, problem->message);
    }
    m.controller = cc;
  }

  const PlanFile traj(trajectory_json, (fs::path(dir) / "trajectory.json").string());
  const nlohmann::json& t = traj.root();
  const nlohmann::json& dof = traj.at(t, "dof", "dof");
  if (!dof.is_number_integer() || dof.get<int>() != n) traj.fail("dof", "expected " + std::to_string(n) + " (the plan's joints)");
  const nlohmann::json& order = traj.at(t, "order", "order");
  if (!order.is_number_integer() || order.get<int>() < 1 || order.get<int>() > kMaxPolynomialOrder) {
    traj.fail("order", "expected a polynomial order from 1 to " + std::to_string(kMaxPolynomialOrder));
  }
  m.trajectory.dof = n;
  m.trajectory.order = order.get<int>();
  const Eigen::VectorXd knots = traj.bounded_vector(traj.at(t, "knots", "knots"), "knots", -1, 0, kMaxTime);
  const Eigen::VectorXd coefficients = traj.vector(traj.at(t, "coefficients", "coefficients"), "coefficients", -1);
  if (knots.size() < 2) traj.fail("knots", "expected at least two knots");
  for (Eigen::Index k = 1; k < knots.size(); ++k) {
    if (!(knots[k] >= knots[k - 1])) traj.fail("knots[" + std::to_string(k) + "]", "knots must not decrease");
  }
  if (coefficients.size() != (knots.size() - 1) * n * m.trajectory.order) {
    traj.fail("coefficients", "expected (knots − 1) · dof · order = " +
                                  std::to_string((knots.size() - 1) * n * m.trajectory.order) + " numbers");
  }
  if (std::abs(knots[knots.size() - 1] - m.duration) > 1e-9 * std::max(1.0, m.duration)) {
    traj.fail("knots", "the last knot is not the plan's duration (plan.json and trajectory.json are of different runs)");
  }
  m.trajectory.t.assign(knots.data(), knots.data() + knots.size());
  m.trajectory.coefficients.assign(coefficients.data(), coefficients.data() + coefficients.size());
  return m;
}

// ---------------------------------------------------------------- conventions and checks

namespace {

/// Letters and digits kept, every other character `_`, cut to max_length.
std::string identifier(const std::string& text, std::size_t max_length) {
  std::string s;
  for (char c : text) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (s.size() > max_length) s.resize(max_length);
  return s;
}

}  // namespace

ExportFormat parse_export_format(const std::string& text) {
  if (text == "urscript") return ExportFormat::kUrscript;
  if (text == "rapid") return ExportFormat::kRapid;
  if (text == "krl") return ExportFormat::kKrl;
  if (text == "csv") return ExportFormat::kCsv;
  throw InputError("", 0, "--format", "expected urscript, rapid, krl or csv, got " + excerpt(text));
}

std::string program_name(const std::string& text) {
  std::string s = identifier(text, std::string::npos);
  std::transform(s.begin(), s.end(), s.begin(), [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = "p_" + s;
  if (s.size() > 24) s.resize(24);
  return s;
}

std::string program_text(ExportFormat format, const std::string& text, std::size_t max_length) {
  // One set for every language: none of its characters opens a comment or a string or
  // ends a line in URScript, RAPID or KRL, so the format only bounds the length.
  (void)format;
  static const std::string kSafePunctuation = " _-.,:+()/=*%";
  std::string s;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    s += (u < 0x80 && (std::isalnum(u) || kSafePunctuation.find(c) != std::string::npos)) ? c : '_';
  }
  max_length = std::max<std::size_t>(max_length, 4);
  if (s.size() > max_length) s = s.substr(0, max_length - 3) + "...";
  return s;
}

std::string gripper_output_problem(const std::string& vendor, const std::string& output) {
  if (vendor == "abb") {
    bool name = !output.empty() && output.size() <= 32 && std::isalpha(static_cast<unsigned char>(output[0]));
    for (char ch : output) name = name && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    return name ? "" : "expected a RAPID signal name (a letter, then letters, digits or _, at most 32)";
  }
  const bool numeric = !output.empty() && output.size() <= 4 &&
                       std::all_of(output.begin(), output.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  if (!numeric) return "expected an output number";
  const int k = std::stoi(output);
  if (vendor == "ur" && k > 7) return "a UR controller has digital outputs 0..7";
  if (vendor == "kuka" && (k < 1 || k > 4096)) return "KUKA outputs are $OUT[1]..$OUT[4096]";
  return "";
}

std::optional<FieldProblem> controller_problem(const ControllerConvention& c, int dof) {
  if (c.vendor != "ur" && c.vendor != "abb" && c.vendor != "kuka") return FieldProblem{"vendor", "expected ur, abb or kuka"};
  const std::string default_model = c.vendor == "ur" ? "e-series" : c.vendor == "abb" ? "irc5" : "krc4";
  if (c.vendor == "ur" ? (c.model != "e-series" && c.model != "cb3") : c.model != default_model) {
    return FieldProblem{"model", c.vendor == "ur" ? "expected e-series or cb3 for a UR controller"
                                                  : "expected " + default_model + " for a " + c.vendor + " controller"};
  }
  if (dof != 6) return FieldProblem{"", "controller programs are written for six-axis arms"};
  if (c.signs.size() != dof) return FieldProblem{"signs", "expected " + std::to_string(dof) + " numbers"};
  if (c.offsets.size() != dof) return FieldProblem{"offsets", "expected " + std::to_string(dof) + " numbers"};
  for (int a = 0; a < dof; ++a) {
    if (c.signs[a] != 1.0 && c.signs[a] != -1.0) return FieldProblem{"signs[" + std::to_string(a) + "]", "must be 1 or -1"};
    if (!(std::abs(c.offsets[a]) <= 2 * M_PI)) {
      return FieldProblem{"offsets[" + std::to_string(a) + "]", "must be between -2π and 2π (rad)"};
    }
  }
  if (c.j23_coupled && c.vendor != "abb") return FieldProblem{"j23_coupled", "only ABB controllers couple axes 2 and 3"};
  const std::string output = gripper_output_problem(c.vendor, c.gripper_output);
  if (!output.empty()) return FieldProblem{"gripper_output", output};
  return std::nullopt;
}

const char* to_string(ExportFormat format) {
  switch (format) {
    case ExportFormat::kUrscript: return "urscript";
    case ExportFormat::kRapid: return "rapid";
    case ExportFormat::kKrl: return "krl";
    case ExportFormat::kCsv: return "csv";
  }
  return "?";
}

Eigen::VectorXd controller_axes(const ControllerConvention& c, const Eigen::VectorXd& q) {
  Eigen::VectorXd a = c.signs.cwiseProduct(q) + c.offsets;
  if (c.j23_coupled) a[2] += a[1];
  if (c.vendor != "ur") a *= 180.0 / M_PI;
  return a;
}

std::vector<double> stream_times(double duration, double period) {
  const double steps = std::ceil(duration / period - 1e-9);  // T a multiple of the period: no extra sample
  const auto count = static_cast<std::size_t>(std::max(0.0, steps)) + 1;
  std::vector<double> t(count);
  for (std::size_t i = 0; i < count; ++i) t[i] = static_cast<double>(i) * period;
  return t;
}

double export_period(const PlannedMotion& motion, const ExportOptions& options) {
  if (options.period > 0) return options.period;
  const ControllerConvention& c = *motion.controller;
  if (c.vendor == "ur") return c.model == "cb3" ? 0.008 : 0.002;
  return 0.004;  // KUKA RSI (IPO_FAST), ABB EGM
}

namespace {

const char* kVendorName(const std::string& v) { return v == "ur" ? "Universal Robots" : v == "abb" ? "ABB" : "KUKA"; }

/// Every number of a program goes through here or exact(): a value that is not finite
/// never reaches a controller.
void require_finite(double x) {
  if (!std::isfinite(x)) {
    throw InputError("", 0, "", "a value to be written into the program is not finite (the plan folder is damaged): nothing exported");
  }
}

std::string fixed(double x, int decimals) {
  require_finite(x);
  if (x == 0) x = 0;  // no "-0.000"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s(buf);
  if (s.find_first_not_of("-0.") == std::string::npos) s = std::string("0.") + std::string(static_cast<std::size_t>(decimals), '0');
  return s;
}

/// The shortest text that reads back as the same double.
std::string exact(double x) {
  require_finite(x);
  return format_number(x);
}

std::string axis_list(const Eigen::VectorXd& a, bool round_trip, int decimals) {
  std::string s;
  for (Eigen::Index i = 0; i < a.size(); ++i) s += (i ? ", " : "") + (round_trip ? exact(a[i]) : fixed(a[i], decimals));
  return s;
}

/// The time q(t) is evaluated at for a stream sample (the robot rests at its end after T).
Eigen::VectorXd position_at(const Trajectory& trajectory, double t) {
  Eigen::VectorXd q, qd, qdd;
  trajectory.evaluate(std::min(t, trajectory.duration()), q, qd, qdd);
  return q;
}

void check_targets(const PlannedMotion& m) {
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    const PlannedMotion::Point& p = m.points[k];
    for (Eigen::Index a = 0; a < p.q.size(); ++a) {
      if (p.q[a] < m.lower[a] - 1e-9 || p.q[a] > m.upper[a] + 1e-9) {
        throw Refused("support point " + p.label + ": joint '" + m.joint_names[static_cast<std::size_t>(a)] + "' at " +
                            fixed(p.q[a], 6) + " rad is outside its limits [" + fixed(m.lower[a], 6) + ", " + fixed(m.upper[a], 6) +
                            "]: not exported");
      }
    }
    if (k == 0) continue;
    const double dt = p.time - m.points[k - 1].time;
    for (Eigen::Index a = 0; a < p.q.size(); ++a) {
      const double dq = std::abs(p.q[a] - m.points[k - 1].q[a]);
      if (dq > m.velocity_limits[a] * dt * (1 + 1e-9) + 1e-12) {
        throw Refused("segment " + m.points[k - 1].label + " -> " + p.label + ": joint '" +
                            m.joint_names[static_cast<std::size_t>(a)] + "' would need " + fixed(dq / std::max(dt, 1e-300), 4) +
                            " rad/s on average, above its limit " + fixed(m.velocity_limits[a], 4) + ": not exported");
      }
    }
  }
}

/// The samples of the stream, checked: every sample inside the joint limits, every
/// difference quotient within the velocity limits (it is a mean of q̇ over the step).
std::vector<Eigen::VectorXd> stream_samples(const PlannedMotion& m, const std::vector<double>& times) {
  std::vector<Eigen::VectorXd> qs;
  qs.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    qs.push_back(position_at(m.trajectory, times[i]));
    const Eigen::VectorXd& q = qs.back();
    for (Eigen::Index a = 0; a < q.size(); ++a) {
      const std::string joint = m.joint_names[static_cast<std::size_t>(a)];
      if (q[a] < m.lower[a] - 1e-9 || q[a] > m.upper[a] + 1e-9) {
        throw Refused("stream sample " + std::to_string(i) + " (t = " + fixed(times[i], 4) + " s): joint '" + joint +
                            "' outside its limits: not exported");
      }
      if (i > 0) {
        const double v = std::abs(q[a] - qs[i - 1][a]) / (times[i] - times[i - 1]);
        if (v > m.velocity_limits[a] * (1 + 1e-9) + 1e-12) {
          throw Refused("stream sample " + std::to_string(i) + " (t = " + fixed(times[i], 4) + " s): joint '" + joint +
                              "' moves at " + fixed(v, 4) + " rad/s, above its limit " + fixed(m.velocity_limits[a], 4) +
                              ": not exported");
        }
      }
    }
  }
  return qs;
}

/// The events in time order with the index of the point they happen at.
struct PointEvent {
  const PlannedMotion::Event* event;
  std::size_t point;
};
std::vector<PointEvent> point_events(const PlannedMotion& m) {
  std::vector<PointEvent> out;
  for (const PlannedMotion::Event& e : m.events) {
    std::size_t best = 0;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < m.points.size(); ++k) {
      if (m.points[k].label == e.point && std::abs(m.points[k].time - e.time) < gap) {
        gap = std::abs(m.points[k].time - e.time);
        best = k;
      }
    }
    if (!(gap < 1e-6)) throw InputError("", 0, "events", "the gripper action at " + e.point + " is at no support point of the plan");
    out.push_back({&e, best});
  }
  return out;
}

/// Dwell at point k (the sum of its actions' durations): the next segment starts after it.
double dwell_at(const std::vector<PointEvent>& events, std::size_t k) {
  double d = 0;
  for (const PointEvent& e : events) {
    if (e.point == k) d += e.event->duration;
  }
  return d;
}

bool stops_at(const std::vector<PointEvent>& events, std::size_t k) {
  return std::any_of(events.begin(), events.end(), [&](const PointEvent& e) { return e.point == k; });
}

/// A blend radius (m) for passing point k: within the allowed deviation from C and at most
/// 40 % of the TCP's distance to either neighbour (blends may not overlap); 0 at stops and ends.
double blend_radius(const PlannedMotion& m, const std::vector<PointEvent>& events, std::size_t k) {
  if (k == 0 || k + 1 >= m.points.size() || stops_at(events, k)) return 0;
  const double d = std::min((m.points[k].position - m.points[k - 1].position).norm(),
                            (m.points[k + 1].position - m.points[k].position).norm());
  // Rounded down to 0.1 mm: what the programs print is what the checks saw.
  return std::floor(1e4 * std::min({0.4 * d, std::isfinite(m.max_deviation) ? m.max_deviation : 0.01, 0.05})) / 1e4;
}

/// The largest |q̇_a| on [t0, t1], sampled every millisecond (a programming hint only).
Eigen::VectorXd segment_peak_velocity(const Trajectory& trajectory, double t0, double t1) {
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(trajectory.dof), q, qd, qdd;
  const int steps = std::max(8, static_cast<int>(std::ceil((t1 - t0) / 1e-3)));
  for (int i = 0; i <= steps; ++i) {
    trajectory.evaluate(t0 + (t1 - t0) * i / steps, q, qd, qdd);
    peak = peak.cwiseMax(qd.cwiseAbs());
  }
  return peak;
}

/// Mass properties of everything on the flange: the tool (flange frame) and, when
/// carried, the part (TCP frame); about the combined centre of mass, flange axes.
Inertial flange_load(const PlannedMotion& m, bool with_part) {
  Inertial total;
  std::vector<Inertial> bodies;
  Pose X_FT = Pose::Identity();
  if (m.tool) {
    bodies.push_back(m.tool->inertial);
    X_FT = m.tool->X_FT;
  }
  if (with_part && m.part) {
    Inertial p = *m.part;
    p.p_LCom = X_FT * m.part->p_LCom;
    p.I_Com_L = X_FT.linear() * m.part->I_Com_L * X_FT.linear().transpose();
    bodies.push_back(p);
  }
  for (const Inertial& b : bodies) total.mass += b.mass;
  if (total.mass <= 0) return total;
  for (const Inertial& b : bodies) total.p_LCom += b.mass * b.p_LCom / total.mass;
  for (const Inertial& b : bodies) {
    const Eigen::Vector3d r = b.p_LCom - total.p_LCom;
    total.I_Com_L += b.I_Com_L + b.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return total;
}

/// Principal moments and the rotation to the principal axes (det +1), as ABB and KUKA
/// load data want them.
void principal_axes(const Eigen::Matrix3d& I, Eigen::Vector3d& moments, Eigen::Matrix3d& axes) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (I + I.transpose()));
  moments = es.eigenvalues().cwiseMax(0.0);
  axes = es.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  if ((I - Eigen::Matrix3d(I.diagonal().asDiagonal())).cwiseAbs().maxCoeff() < 1e-15) {  // already principal: keep the axes
    moments = I.diagonal().cwiseMax(0.0);
    axes.setIdentity();
  }
}

std::string header_lines(const PlannedMotion& m, ExportFormat f, const std::string& comment, const std::string& what) {
  std::ostringstream o;
  o << comment << " cellplan export of cell '" << program_text(f, m.cell) << "': " << what << "\n";
  o << comment << " Planned cycle time " << fixed(m.duration, 4) << " s through " << m.points.size() << " support points";
  if (!m.events.empty()) o << ", " << m.events.size() << " gripper action(s)";
  o << ".\n";
  o << comment << " Joint targets are the plan's, in this controller's convention (axis order, signs, zero offsets).\n";
  return o.str();
}


void require_controller(const PlannedMotion& m, ExportFormat f) {
  check_exportable(m.controller, static_cast<int>(m.joint_names.size()), f, m.cell, m.source);
}

// ---------------------------------------------------------------- URScript

std::string ur_pose(const Pose& X) {
  const Eigen::AngleAxisd aa(X.linear());
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  return "p[" + exact(X.translation().x()) + ", " + exact(X.translation().y()) + ", " + exact(X.translation().z()) + ", " + exact(r.x()) +
         ", " + exact(r.y()) + ", " + exact(r.z()) + "]";
}

std::string ur_payload(const PlannedMotion& m, bool with_part) {
  const Inertial load = flange_load(m, with_part);
  const Eigen::Vector3d c = load.mass > 0 ? load.p_LCom : Eigen::Vector3d::Zero();
  return "set_payload(" + exact(load.mass) + ", [" + exact(c.x()) + ", " + exact(c.y()) + ", " + exact(c.z()) + "])";
}

std::string ur_output(const PlannedMotion& m, bool close) {
  return "set_standard_digital_out(" + m.controller->gripper_output + ", " + (close ? "True" : "False") + ")";
}

std::string ur_text(const std::string& text) { return program_text(ExportFormat::kUrscript, text); }

std::string urscript(const PlannedMotion& m, const ExportOptions& o) {
  const ControllerConvention& c = *m.controller;
  const std::vector<PointEvent> events = point_events(m);
  std::ostringstream s;
  const std::string series = c.model == "cb3" ? "CB3 (PolyScope 3.x)" : "e-Series (PolyScope 5.x)";
  if (!o.urscript_movej) {
    const double period = export_period(m, o);
    const std::vector<double> times = stream_times(m.duration, period);
    const std::vector<Eigen::VectorXd> qs = stream_samples(m, times);
    s << header_lines(m, ExportFormat::kUrscript, "#", "URScript servoj stream for a UR " + series + " controller");
    s << "# " << times.size() << " servoj targets every " << exact(period) << " s reproduce the planned motion q(t) at the\n"
      << "# controller's period; lookahead_time 0.1 s smooths them with a lag of up to 0.1 s, gain 300 is the\n"
      << "# controller's default stiffness. The program first moves to the start with movej at the controller's pace.\n";
    s << "def cellplan_" << o.name << "():\n";
    if (m.tool) s << "  set_tcp(" << ur_pose(m.tool->X_FT) << ")\n";
    s << "  " << ur_payload(m, false) << "\n";
    s << "  movej([" << axis_list(controller_axes(c, qs.front()), true, 0) << "], a=1.0, v=0.5)\n";
    // Actions start at the first sample at or after their time; the payload changes once
    // the gripper has closed, or opened.
    std::size_t next_event = 0;
    std::vector<std::pair<double, std::string>> pending;
    for (std::size_t i = 0; i < times.size(); ++i) {
      while (next_event < events.size() && events[next_event].event->time <= times[i] + 1e-12) {
        const PlannedMotion::Event& e = *events[next_event].event;
        s << "  " << ur_output(m, e.close) << "  # " << (e.close ? "close" : "open") << " at " << ur_text(e.point) << ", "
          << exact(e.duration) << " s\n";
        pending.emplace_back(e.time + e.duration, ur_payload(m, e.close));
        ++next_event;
      }
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->first <= times[i] + 1e-12) {
          s << "  " << it->second << "\n";
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      s << "  servoj([" << axis_list(controller_axes(c, qs[i]), true, 0) << "], 0, 0, " << exact(period) << ", 0.1, 300)\n";
    }
    for (const auto& p : pending) s << "  " << p.second << "\n";
    s << "  stopj(4.0)\n";
    s << "end\n";
    return s.str();
  }
  check_targets(m);
  s << header_lines(m, ExportFormat::kUrscript, "#", "URScript movej program for a UR " + series + " controller");
  s << "# Each movej takes the planned segment time t (a and v are then ignored); blend radii r round the\n"
    << "# pass-through points within the cell's allowed deviation, so the controller's motion differs from the\n"
    << "# plan near them. For the planned timing exactly, export the servoj stream.\n";
  s << "def cellplan_" << o.name << "():\n";
  if (m.tool) s << "  set_tcp(" << ur_pose(m.tool->X_FT) << ")\n";
  s << "  " << ur_payload(m, false) << "\n";
  s << "  movej([" << axis_list(controller_axes(c, m.points.front().q), true, 0) << "], a=1.0, v=0.5)  # " << ur_text(m.points.front().label)
    << ", at the controller's pace\n";
  auto actions = [&](std::size_t k) {
    for (const PointEvent& pe : events) {
      if (pe.point != k) continue;
      s << "  " << ur_output(m, pe.event->close) << "\n";
      s << "  sleep(" << exact(pe.event->duration) << ")\n";
      s << "  " << ur_payload(m, pe.event->close) << "\n";
    }
  };
  actions(0);
  for (std::size_t k = 1; k < m.points.size(); ++k) {
    const double start = m.points[k - 1].time + dwell_at(events, k - 1);
    const double t = m.points[k].time - start;
    if (t <= 0) continue;  // a merged point: nothing to move
    s << "  movej([" << axis_list(controller_axes(c, m.points[k].q), true, 0) << "], a=1.4, v=1.05, t=" << exact(t)
      << ", r=" << fixed(blend_radius(m, events, k), 4) << ")  # " << ur_text(m.points[k].label) << "\n";
    actions(k);
  }
  s << "end\n";
  return s.str();
}

// ---------------------------------------------------------------- ABB RAPID

std::string rapid_quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return "[" + fixed(q.w(), 9) + ", " + fixed(q.x(), 9) + ", " + fixed(q.y(), 9) + ", " + fixed(q.z(), 9) + "]";
}

/// [mass, [cog mm], [aom], ix, iy, iz] of loaddata.
std::string rapid_load(const Inertial& in) {
  Eigen::Vector3d moments;
  Eigen::Matrix3d axes;
  principal_axes(in.I_Com_L, moments, axes);
  const Eigen::Vector3d c = 1000.0 * in.p_LCom;
  return "[" + fixed(in.mass, 4) + ", [" + fixed(c.x(), 3) + ", " + fixed(c.y(), 3) + ", " + fixed(c.z(), 3) + "], " +
         rapid_quaternion(axes) + ", " + fixed(moments.x(), 6) + ", " + fixed(moments.y(), 6) + ", " + fixed(moments.z(), 6) + "]";
}

/// The largest standard zonedata whose TCP zone (mm) fits in the blend radius.
std::string rapid_zone(double radius_m) {
  static const std::pair<double, const char*> zones[] = {{200, "z200"}, {150, "z150"}, {100, "z100"}, {80, "z80"}, {60, "z60"},
                                                         {50, "z50"},   {40, "z40"},   {30, "z30"},   {20, "z20"}, {15, "z15"},
                                                         {10, "z10"},   {5, "z5"},     {1, "z1"},     {0.3, "z0"}};
  for (const auto& [mm, name] : zones) {
    if (radius_m * 1000 >= mm) return name;
  }
  return "fine";
}

std::string rapid_text(const std::string& text) { return program_text(ExportFormat::kRapid, text); }

std::string rapid(const PlannedMotion& m, const ExportOptions& o) {
  check_targets(m);
  const ControllerConvention& c = *m.controller;
  const std::vector<PointEvent> events = point_events(m);
  std::ostringstream s;
  s << "MODULE " << o.name << "\n";
  s << header_lines(m, ExportFormat::kRapid, "  !", "RAPID module for an ABB IRC5 controller (RobotWare 6)");
  s << "  ! MoveAbsJ reaches each support point in the planned segment time (\\T); zones round the\n"
    << "  ! pass-through points within the cell's allowed deviation, and the controller's own path planner\n"
    << "  ! times the moves between the targets, so the motion in between may differ from the plan. Joint\n"
    << "  ! values in degrees" << (c.j23_coupled ? " (axis 3 with axis 2 added: the parallel linkage)" : "") << ".\n";
  const std::string tool_name = m.tool ? "t_" + identifier(m.tool->name, 28) : "tool0";
  if (m.tool) {
    Inertial tool_load = m.tool->inertial;
    const bool massless = !(tool_load.mass > 0);
    if (massless) {
      s << "  ! The cell gives the tool no mass; the controller needs one: 0.001 kg is written, set the real one.\n";
      tool_load.mass = 0.001;
    }
    const Eigen::Vector3d p = 1000.0 * m.tool->X_FT.translation();
    s << "  PERS tooldata " << tool_name << " := [TRUE, [[" << fixed(p.x(), 3) << ", " << fixed(p.y(), 3) << ", " << fixed(p.z(), 3) << "], "
      << rapid_quaternion(m.tool->X_FT.linear()) << "], " << rapid_load(tool_load) << "];\n";
  }
  if (m.part) s << "  PERS loaddata l_part := " << rapid_load(*m.part) << ";\n";
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    s << "  CONST jointtarget " << "jt" << k << "_" << identifier(m.points[k].label, 20) << " := [["
      << axis_list(controller_axes(c, m.points[k].q), false, 6) << "], [9E+09, 9E+09, 9E+09, 9E+09, 9E+09, 9E+09]];\n";
  }
  s << "\n  PROC main()\n";
  auto target = [&](std::size_t k) { return "jt" + std::to_string(k) + "_" + identifier(m.points[k].label, 20); };
  s << "    MoveAbsJ " << target(0) << "\\NoEOffs, v200, fine, " << tool_name << ";  ! " << rapid_text(m.points[0].label)
    << ", at the controller's pace\n";
  auto actions = [&](std::size_t k) {
    for (const PointEvent& pe : events) {
      if (pe.point != k) continue;
      s << "    SetDO " << c.gripper_output << ", " << (pe.event->close ? 1 : 0) << ";  ! " << (pe.event->close ? "close" : "open")
        << " the gripper at " << rapid_text(m.points[k].label) << "\n";
      s << "    WaitTime " << fixed(pe.event->duration, 4) << ";\n";
      if (m.part) s << "    GripLoad " << (pe.event->close ? "l_part" : "load0") << ";\n";
    }
  };
  actions(0);
  for (std::size_t k = 1; k < m.points.size(); ++k) {
    const double start = m.points[k - 1].time + dwell_at(events, k - 1);
    const double t = m.points[k].time - start;
    if (t <= 0) continue;
    const double r = blend_radius(m, events, k);
    s << "    MoveAbsJ " << target(k) << "\\NoEOffs, v1000\\T:=" << fixed(t, 4) << ", " << (r > 0 ? rapid_zone(r) : "fine") << ", "
      << tool_name << ";\n";
    actions(k);
  }
  s << "  ENDPROC\nENDMODULE\n";
  return s.str();
}

// ---------------------------------------------------------------- KUKA KRL

std::string krl_frame(const Pose& X) {
  const Eigen::Vector3d p = 1000.0 * X.translation(), rpy = rpy_from_rotation(X.linear()) * 180.0 / M_PI;
  return "{X " + fixed(p.x(), 3) + ", Y " + fixed(p.y(), 3) + ", Z " + fixed(p.z(), 3) + ", A " + fixed(rpy.z(), 4) + ", B " +
         fixed(rpy.y(), 4) + ", C " + fixed(rpy.x(), 4) + "}";
}

std::string krl_load(const Inertial& in) {
  Eigen::Vector3d moments;
  Eigen::Matrix3d axes;
  principal_axes(in.I_Com_L, moments, axes);
  Pose X = Pose::Identity();
  X.linear() = axes;
  X.translation() = in.p_LCom;
  return "{M " + fixed(in.mass, 4) + ", CM " + krl_frame(X) + ", J {X " + fixed(moments.x(), 6) + ", Y " + fixed(moments.y(), 6) + ", Z " +
         fixed(moments.z(), 6) + "}}";
}

std::string krl_text(const std::string& text) { return program_text(ExportFormat::kKrl, text); }

std::vector<ExportedFile> krl(const PlannedMotion& m, const ExportOptions& o) {
  check_targets(m);
  const ControllerConvention& c = *m.controller;
  const std::vector<PointEvent> events = point_events(m);
  auto target = [&](std::size_t k) { return "XP" + std::to_string(k + 1); };
  std::ostringstream dat, src;
  dat << "&ACCESS RVP\n&REL 1\nDEFDAT " << o.name << " PUBLIC\n";
  dat << header_lines(m, ExportFormat::kKrl, ";", "the joint targets (KRL .dat)");
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    const Eigen::VectorXd a = controller_axes(c, m.points[k].q);
    dat << "DECL E6AXIS " << target(k) << "={";
    for (int i = 0; i < 6; ++i) dat << (i ? "," : "") << "A" << i + 1 << " " << fixed(a[i], 6);
    dat << ",E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0}  ; " << krl_text(m.points[k].label) << "\n";
  }
  dat << "ENDDAT\n";

  src << "&ACCESS RVP\n&REL 1\nDEF " << o.name << "( )\n";
  src << header_lines(m, ExportFormat::kKrl, ";", "KRL program for a KUKA KR C4 controller (KSS 8.3 or later)");
  src << "; SPTP moves through the support points with the axis velocities ($VEL_AXIS, % of each axis's\n"
      << "; maximum) the plan needs on each segment; the controller's own spline planner times the moves, so\n"
      << "; the cycle may differ from the planned one (each segment's planned time is in its comment). For\n"
      << "; the planned timing exactly, stream the csv export through RSI.\n";
  if (m.tool) {
    src << "$TOOL = " << krl_frame(m.tool->X_FT) << "\n";
    src << "$LOAD = " << krl_load(flange_load(m, false)) << "\n";
  } else {
    src << "; The cell names no tool (it guides the flange): $TOOL and $LOAD stay as the controller has them.\n";
  }
  src << "$APO.CDIS = 10.0\n";
  src << "SPTP " << target(0) << "  ; " << krl_text(m.points[0].label) << ", at the controller's pace\n";
  auto actions = [&](std::size_t k) {
    for (const PointEvent& pe : events) {
      if (pe.point != k) continue;
      src << "$OUT[" << c.gripper_output << "] = " << (pe.event->close ? "TRUE" : "FALSE") << "  ; " << (pe.event->close ? "close" : "open")
          << " the gripper at " << krl_text(m.points[k].label) << "\n";
      src << "WAIT SEC " << fixed(pe.event->duration, 4) << "\n";
      if (m.part) src << "$LOAD = " << krl_load(flange_load(m, pe.event->close)) << "\n";
    }
  };
  actions(0);
  for (std::size_t k = 1; k < m.points.size(); ++k) {
    const double start = m.points[k - 1].time + dwell_at(events, k - 1);
    const double t = m.points[k].time - start;
    if (t <= 0) continue;
    const Eigen::VectorXd peak = segment_peak_velocity(m.trajectory, start, m.points[k].time);
    src << "SPTP " << target(k) << " WITH ";
    for (int i = 0; i < 6; ++i) {
      const double pct = std::clamp(std::ceil(1000.0 * peak[i] / m.velocity_limits[i]) / 10.0, 0.1, 100.0);
      src << (i ? ", " : "") << "$VEL_AXIS[" << i + 1 << "] = SVEL_JOINT(" << fixed(pct, 1) << ")";
    }
    src << (blend_radius(m, events, k) > 0 ? " C_SPL" : "") << "  ; " << krl_text(m.points[k].label) << ", planned " << fixed(t, 4) << " s\n";
    actions(k);
  }
  src << "END\n";
  return {{".src", src.str()}, {".dat", dat.str()}};
}

// ---------------------------------------------------------------- csv stream

std::string csv_stream(const PlannedMotion& m, const ExportOptions& o) {
  const ControllerConvention& c = *m.controller;
  const double period = export_period(m, o);
  const std::vector<double> times = stream_times(m.duration, period);
  const std::vector<Eigen::VectorXd> qs = stream_samples(m, times);
  const std::string unit = c.vendor == "ur" ? "rad" : "deg";
  std::ostringstream s;
  s << "t";
  for (int i = 0; i < 6; ++i) s << "," << (c.vendor == "kuka" ? "A" : "j") << i + 1 << "_" << unit;
  s << ",gripper\n";
  // The gripper output's state from its switching time on (the last action at or before t).
  for (std::size_t i = 0; i < times.size(); ++i) {
    bool closed = false;
    for (const PlannedMotion::Event& e : m.events) {
      if (e.time <= times[i] + 1e-12) closed = e.close;
    }
    s << exact(times[i]);
    const Eigen::VectorXd a = controller_axes(c, qs[i]);
    for (int k = 0; k < 6; ++k) s << "," << exact(a[k]);
    s << "," << (closed ? 1 : 0) << "\n";
  }
  return s.str();
}

}  // namespace

void check_exportable(const std::optional<ControllerConvention>& controller, int dof, ExportFormat f, const std::string& cell,
                      const std::string& file) {
  if (!controller) {
    throw InputError(file, 0, "robot.controller",
                     "the robot of cell '" + cell + "' has no controller convention (axis signs, zero offsets, units): add "
                     "robot.controller {vendor: ur|abb|kuka, ...} to the cell file and plan again; cellplan does not guess");
  }
  const std::string& v = controller->vendor;
  const char* want = f == ExportFormat::kUrscript ? "ur" : f == ExportFormat::kRapid ? "abb" : f == ExportFormat::kKrl ? "kuka" : nullptr;
  if (want && v != want) {
    throw InputError("", 0, "--format", std::string(to_string(f)) + " is for " + kVendorName(want) + " controllers; this robot's is " +
                                            kVendorName(v) + " (robot.controller.vendor " + v + ")");
  }
  if (dof != 6) throw InputError("", 0, "robot.controller", "controller programs are written for six-axis arms");
}

ExportResult export_motion(const PlannedMotion& motion, const ExportOptions& options) {
  if (motion.status != "success") {
    return {{}, "the plan in " + std::filesystem::path(motion.source).parent_path().string() + " did not succeed (status " +
                    motion.status + "): there is no motion to export"};
  }
  require_controller(motion, options.format);
  if (const auto problem = controller_problem(*motion.controller, static_cast<int>(motion.joint_names.size()))) {
    throw InputError(motion.source, 0, "controller." + problem->field, problem->message);
  }
  if (options.name.empty() || program_name(options.name) != options.name) {
    throw InputError("", 0, "name", "a program name is lower-case letters, digits and _, a letter first, at most 24 characters");
  }
  if (options.period != 0 && !(options.period >= 1e-4 && options.period <= 1.0)) {
    throw InputError("", 0, "--period", "must be between 0.0001 and 1 s, got " + format_number(options.period));
  }
  const std::size_t samples = static_cast<std::size_t>(std::ceil(motion.duration / export_period(motion, options))) + 1;
  if ((options.format == ExportFormat::kCsv || (options.format == ExportFormat::kUrscript && !options.urscript_movej)) &&
      samples > 10000000) {
    throw InputError("", 0, "--period", "the stream would have " + std::to_string(samples) + " samples, more than the cap of 10000000");
  }
  ExportResult r;
  try {
    switch (options.format) {
      case ExportFormat::kUrscript: r.files = {{".script", urscript(motion, options)}}; break;
      case ExportFormat::kRapid: r.files = {{".mod", rapid(motion, options)}}; break;
      case ExportFormat::kKrl: r.files = krl(motion, options); break;
      case ExportFormat::kCsv: r.files = {{".csv", csv_stream(motion, options)}}; break;
    }
  } catch (const Refused& e) {
    r.files.clear();
    r.refused = e.message;
  }
  return r;
}

}  // namespace cellplan
