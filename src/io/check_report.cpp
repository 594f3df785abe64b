#include "cellplan/check_report.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cellplan/error.h"
#include "cellplan/fingerprint.h"
#include "cellplan/output_records.h"
#include "cellplan/resource_limits.h"

namespace cellplan {

namespace {

std::string fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}



}  // namespace

Eigen::VectorXd torque_ratios(const Cell& cell, const Plan& plan) {
  const int n = cell.group.dof();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd r = Eigen::VectorXd::Constant(n, nan);
  if (!cell.robot.dynamics_known || plan.dynamics.peak_torque.size() != n) return r;
  const DynamicsOptions& d = cell.planner.dynamics;
  const bool cell_limits = d.limit_source == TorqueLimitSource::kCell && d.drive_moment_limits &&
                           plan.dynamics.peak_drive_moment.size() == n;
  for (int a = 0; a < n; ++a) {
    const double peak = cell_limits ? plan.dynamics.peak_drive_moment[a] : plan.dynamics.peak_torque[a];
    const double limit = cell_limits ? (*d.drive_moment_limits)[a] : cell.group.limits.effort()[a];
    if (std::isfinite(limit) && limit > 0 && peak != 0) r[a] = peak / limit;
  }
  return r;
}

std::string verdict_text(const CheckVerdict& verdict) {
  if (!verdict.deployable) return "NOT DEPLOYABLE";
  if (verdict.torques_not_verified.empty()) return "DEPLOYABLE";
  std::string s;
  for (const std::string& t : verdict.torques_not_verified) s += (s.empty() ? "" : "; ") + t;
  return "DEPLOYABLE (torques not verified: " + s + ")";
}

namespace {

/// What cannot be verified about the torques, and a warning for efforts that look like
/// placeholders (every joint the same round number, as some published packages ship).
void torque_coverage(const Cell& cell, CheckVerdict& v) {
  const int n = cell.group.dof();
  const DynamicsOptions& d = cell.planner.dynamics;
  if (!cell.robot.dynamics_known) v.torques_not_verified.push_back("the URDF gives no <inertial> for a moving link");
  // Limits the cell says are estimates (robot.limit_sources): torques then are not
  // verified, and the other limits hold the cycle time only as far as the robot meets them.
  for (const auto& [kind, what] : cell.limit_provenance) {
    if (what != "estimate") continue;
    if (kind == "torque") {
      v.torques_not_verified.push_back("the torque limits are estimates (robot.limit_sources.torque), not the drives' data");
    } else {
      v.warnings.push_back("the " + kind + " limits are estimates (robot.limit_sources." + kind +
                           "): the cycle time holds as far as the robot meets them");
    }
  }
  // planner.torque_limits: none still has the peaks checked against the URDF's efforts
  // (check_verdict's torque ratios): verified, only not a limit of the timing.
  if (d.limit_source == TorqueLimitSource::kCell) return;  // the cell's own limits
  const Eigen::VectorXd& e = cell.group.limits.effort();
  std::string unknown;
  for (int a = 0; a < n; ++a) {
    if (!std::isfinite(e[a])) unknown += (unknown.empty() ? "" : ", ") + cell.group.joint_names[static_cast<std::size_t>(a)];
  }
  if (!unknown.empty()) v.torques_not_verified.push_back("the effort of " + unknown + " is unknown (effort=\"0\" in the URDF)");
  bool placeholder = n >= 3 && std::isfinite(e[0]) && e[0] > 0 && std::fmod(e[0], 10.0) == 0;
  for (int a = 1; a < n; ++a) placeholder = placeholder && e[a] == e[0];
  if (placeholder) {
    const std::string what = "every joint's effort is " + fixed(e[0], 0) + " N·m in the URDF, a placeholder rather than the drives' data";
    v.torques_not_verified.push_back(what);
    v.warnings.push_back(what + ": give planner.torque_limits from the data sheet");
  }
}

/// What the clearance a pair keeps is called: the object one or the self one.
std::string clearance_name(const ContactReport& c, const Cell& cell) {
  const auto link = [&](const std::string& name) {
    if (name == cell.part_name) return false;
    for (const Link& l : cell.robot.links) {
      if (l.name == name) return true;
    }
    return false;
  };
  return link(c.body_a) && link(c.body_b) ? "planner.collision.self_clearance" : "planner.clearance";
}

/// A pair within its clearance is a reason; one within near_miss_factor times it a
/// warning, with the distance, the time and the clearance it was held to.
void near_misses(const Cell& cell, const Plan& plan, CheckVerdict& v) {
  const double factor = cell.planner.collision.near_miss_factor;
  for (const ClosestApproach& a : plan.collision.closest_approaches) {
    const ContactReport& c = a.contact;
    const std::string what = c.body_a + " and " + c.body_b + " come within " + fixed(c.distance * 1e3, 1) + " mm at t = " +
                             fixed(a.time, 3) + " s";
    if (c.collision) {
      v.reasons.push_back("the planned motion: " + what + ", closer than their clearance of " + fixed(c.clearance * 1e3, 1) +
                          " mm (" + clearance_name(c, cell) + ")");
    } else if (c.clearance > 0 && c.distance < factor * c.clearance) {
      v.warnings.push_back("near miss: " + what + ", less than " + fixed(factor, 1) + " x their clearance of " +
                           fixed(c.clearance * 1e3, 1) + " mm (" + clearance_name(c, cell) + ")");
    }
  }
}

}  // namespace

CheckVerdict check_verdict(const Cell& cell, const Plan& plan) {
  CheckVerdict v;
  const PlannerOptions& opt = cell.planner;
  for (const std::string& d : plan.diagnosis) v.reasons.push_back(d);
  // The plan's warnings (the loader's among them); a plan that failed has only the loader's.
  v.warnings = plan.status == PlanStatus::kSuccess ? plan.warnings : cell.robot.warnings;
  torque_coverage(cell, v);
  if (plan.status == PlanStatus::kSuccess && plan.timing) {
    const int n = cell.group.dof();
    const JointLimits& L = cell.group.limits;
    v.joints.assign(static_cast<std::size_t>(n), JointMargin{});
    const Eigen::VectorXd ratios = torque_ratios(cell, plan);
    for (int a = 0; a < n; ++a) {
      JointMargin& m = v.joints[static_cast<std::size_t>(a)];
      m.to_lower = m.to_upper = HUGE_VAL;
      for (const Eigen::VectorXd& q : plan.samples.q) {
        m.to_lower = std::min(m.to_lower, q[a] - L.lower()[a]);
        m.to_upper = std::min(m.to_upper, L.upper()[a] - q[a]);
      }
      m.velocity_ratio = plan.timing->max_velocity[a] / cell.planner.velocity_limits[a];
      m.torque_ratio = ratios[a];
      const std::string& name = cell.group.joint_names[static_cast<std::size_t>(a)];
      if (m.to_lower < -1e-9 || m.to_upper < -1e-9) v.reasons.push_back("joint " + name + " leaves its position limits");
      if (m.velocity_ratio > 1 + 1e-9) v.reasons.push_back("joint " + name + " exceeds its velocity limit");
      if (m.torque_ratio > 1) v.reasons.push_back("drive " + name + " exceeds its " + (opt.dynamics.limit_source == TorqueLimitSource::kCell ? "torque limit (planner.torque_limits)" : "effort limit"));
      const bool rotary = rotary_coordinate(cell.robot, cell.group, a);
      const double margin = std::min(m.to_lower, m.to_upper);
      if (rotary && margin >= -1e-9 && margin < opt.joint_margin) {
        v.warnings.push_back("joint " + name + " comes within " + fixed(margin * 180 / M_PI, 1) + " deg of its " +
                             (m.to_lower < m.to_upper ? "lower" : "upper") + " limit (planner.joint_margin " +
                             fixed(opt.joint_margin * 180 / M_PI, 1) + " deg)");
      }
    }
    if (cell.rated_payload) {
      const double tool = cell.tool ? cell.tool->inertial.mass : 0.0, part = cell.part ? cell.part->mass : 0.0;
      if (tool + part > *cell.rated_payload * (1 + 1e-12)) {
        v.reasons.push_back("the tool (" + fixed(tool, 2) + " kg) and the part (" + fixed(part, 2) + " kg) weigh " +
                            fixed(tool + part, 2) + " kg, more than the robot's rated payload of " +
                            fixed(*cell.rated_payload, 2) + " kg (robot.rated_payload)");
      }
    }
    if (plan.collision.checked) near_misses(cell, plan, v);
  } else if (v.reasons.empty()) {
    v.reasons.push_back("not planned");
  }
  v.deployable = v.reasons.empty();
  return v;
}

namespace {

/// The solver ELMO ran with, as check prints it (derived parameters are worth seeing).
std::string ik_description(const Cell& cell) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  if (const auto* opw = dynamic_cast<const OpwIkSolver*>(cell.ik_solver.get())) {
    const OpwParameters& o = opw->parameters();
    out << "analytic OPW, a1 " << o.a1 << ", a2 " << o.a2 << ", b " << o.b << ", c1 " << o.c1 << ", c2 " << o.c2 << ", c3 "
        << o.c3 << ", c4 " << o.c4 << " m; offsets [";
    for (std::size_t i = 0; i < 6; ++i) out << (i ? ", " : "") << o.offsets[i];
    out << "] rad; signs [";
    for (std::size_t i = 0; i < 6; ++i) out << (i ? ", " : "") << static_cast<int>(o.signs[i]);
    out << "]";
    if (!opw->frames().identity()) out << "; the URDF's flange link fixed to the OPW end frame (not the OPW flange)";
  } else if (const auto* ur = dynamic_cast<const UrIkSolver*>(cell.ik_solver.get())) {
    const UrParameters& u = ur->parameters();
    out << "analytic UR, d1 " << u.d1 << ", a2 " << u.a2 << ", a3 " << u.a3 << ", d4 " << u.d4 << ", d5 " << u.d5 << ", d6 "
        << u.d6 << " m";
    if (!ur->frames().identity()) {
      const Eigen::AngleAxisd turn(ur->frames().X_BS.linear());
      out << "; the solver's base turned by " << std::setprecision(1) << turn.angle() * 180 / M_PI
          << "° from the URDF's, its flange frame " << (ur->frames().X_EF.matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-9) ? "the URDF's" : "fixed to the URDF's");
    }
  } else {
    out << "numeric (all solutions)";
  }
  return out.str();
}

double number(const Json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

std::string reach_text(const Json& p) {
  if (p.at("reachable").get<bool>()) return "yes";
  const std::string r = p.at("unreachable").at("reason").get<std::string>();
  return r == "outside_workspace" ? "no: outside workspace" : r == "outside_joint_limits" ? "no: joint limits" : "no: orientation (limits)";
}

/// A margin in the joint's own unit: degrees, or millimetres for a prismatic joint.
std::string margin_text(bool prismatic, double margin) {
  return prismatic ? fixed(margin * 1e3, 1) + " mm" : fixed(margin * 180 / M_PI, 2) + " deg";
}

}  // namespace

std::string check_table(const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  return check_text(check_to_json(cell, plan, verdict));
}

std::string check_text(const Json& doc) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  out << "cell " << doc.at("cell").get<std::string>() << " (" << doc.at("file").get<std::string>() << ")\n";
  out << "inverse kinematics: " << doc.at("inverse_kinematics").get<std::string>() << "\n\n";
  out << "given pose      x [m]     y [m]     z [m]   roll [deg] pitch [deg]  yaw [deg]\n";
  for (const Json& g : doc.at("given_poses")) {
    const Json& x = g.at("position");
    out << std::left << std::setw(12) << g.at("label").get<std::string>() << std::right << std::setw(10) << number(x[0])
        << std::setw(10) << number(x[1]) << std::setw(10) << number(x[2]);
    if (g.at("rpy_deg").is_array()) {
      const Json& e = g.at("rpy_deg");
      out << std::setprecision(2) << std::setw(13) << number(e[0]) << std::setw(12) << number(e[1]) << std::setw(11)
          << number(e[2]) << std::setprecision(4);
    } else {
      out << "   (position only)";
    }
    out << "\n";
  }
  const bool checked = doc.at("collision_checked").get<bool>();
  out << "\nsupport point   lambda   reachable                 configurations  collision-free\n";
  for (const Json& p : doc.at("support_points")) {
    out << std::left << std::setw(16) << (p.at("label").get<std::string>() + (p.at("inserted").get<bool>() ? " (ins)" : ""))
        << std::right << std::setw(6) << number(p.at("lambda")) << "   " << std::left << std::setw(26) << reach_text(p)
        << std::right << std::setw(14) << p.at("configurations").get<int>() << std::setw(16)
        << (checked ? std::to_string(p.at("collision_free").get<int>()) : std::string("not checked")) << "\n";
  }
  const Json& joints = doc.at("joints");
  if (!joints.empty()) {
    out << "\njoint          margin to lower  margin to upper  peak |qd|/v_max  peak |tau|/limit\n";
    for (const Json& m : joints) {
      const bool prismatic = m.at("prismatic").get<bool>();
      const double torque = number(m.at("torque_ratio"));
      out << std::left << std::setw(12) << m.at("joint").get<std::string>() << std::right << std::setw(18)
          << margin_text(prismatic, number(m.at("margin_to_lower"))) << std::setw(17)
          << margin_text(prismatic, number(m.at("margin_to_upper"))) << std::setw(17) << number(m.at("velocity_ratio"))
          << std::setw(18) << (std::isnan(torque) ? std::string("unknown") : fixed(torque, 4)) << "\n";
    }
    out << "\ncycle time " << number(doc.at("cycle_time")) << " s";
    const Json& closest = doc.at("min_clearance");
    if (checked && closest.is_object()) {
      out << ", minimum clearance " << fixed(number(closest.at("distance")) * 1e3, 1) << " mm between "
          << closest.at("body_a").get<std::string>() << " and " << closest.at("body_b").get<std::string>();
    } else if (!checked) {
      out << ", collisions not checked";
    }
    out << ", " << doc.at("insertions").get<int>() << " support point(s) inserted\n";
    if (checked) {
      out << "clearance kept: " << fixed(number(doc.at("clearance_margin")) * 1e3, 1)
          << " mm from objects and the carried part (planner.clearance), " << fixed(number(doc.at("self_clearance")) * 1e3, 1)
          << " mm between links (planner.collision.self_clearance)\n";
      if (!doc.at("closest_approaches").empty()) {
        out << "\nclosest approaches                          distance [mm]  clearance [mm]   t [s]\n";
        for (const Json& a : doc.at("closest_approaches")) {
          out << std::left << std::setw(44) << (a.at("body_a").get<std::string>() + " / " + a.at("body_b").get<std::string>())
              << std::right << std::setw(13) << fixed(number(a.at("distance")) * 1e3, 1) << std::setw(16)
              << fixed(number(a.at("clearance")) * 1e3, 1) << std::setw(8) << fixed(number(a.at("time")), 3) << "\n";
        }
      }
    }
  }
  out << "\nverdict: " << doc.at("verdict").get<std::string>() << "\n";
  for (const Json& r : doc.at("reasons")) out << "  - " << r.get<std::string>() << "\n";
  for (const Json& w : doc.at("warnings")) out << "WARNING: " << w.get<std::string>() << "\n";
  if (doc.contains("from_plan")) {
    out << "(the verdict of the plan in " << doc.at("from_plan").get<std::string>()
        << ", written when it was planned; not re-planned)\n";
  }
  return out.str();
}

Json read_check_document(const std::string& dir, const Cell& cell) {
  const std::string path = (std::filesystem::path(dir) / "check.json").string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, 0, "--plan", "no check.json in '" + dir + "': not a folder written by cellplan plan (or by a " +
                                            "cellplan before check.json was written); plan again, or check without --plan");
  }
  Json doc;
  try {
    doc = Json::parse(read_input_file(path, std::size_t{64} << 20, "check document"));
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, 0, "", "not a check document (the JSON does not parse)");
  }
  if (!doc.is_object() || doc.value("cellplan_check", 0) != 1) throw InputError(path, 0, "cellplan_check", "not a check document");
  const Json fingerprint = doc.value("cell_fingerprint", Json());
  if (!fingerprint.is_string() || fingerprint.get<std::string>() != cell_fingerprint(cell)) {
    throw InputError(path, 0, "cell_fingerprint", "the plan in '" + dir + "' was made from other files than " + cell.file +
                                                      " and its URDF and meshes as they are now; plan again, or check without --plan");
  }
  // Rendered once here, so a document that lacks a field the table needs is refused now.
  try {
    doc["from_plan"] = dir;
    (void)check_text(doc);
    if (!doc.at("deployable").is_boolean()) throw InputError(path, 0, "deployable", "must be true or false");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not a complete check document: ") + e.what());
  }
  return doc;
}

Json check_to_json(const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  Json j = Json::object();
  j["cellplan_check"] = 1;
  j["cell"] = cell.name;
  j["file"] = cell.file;
  j["deployable"] = verdict.deployable;
  j["reasons"] = Json(verdict.reasons);
  j["warnings"] = Json(verdict.warnings);
  j["verdict"] = verdict_text(verdict);
  j["torques_not_verified"] = Json(verdict.torques_not_verified);
  j["inverse_kinematics"] = ik_description(cell);
  Json given = Json::array();
  for (const SupportPointResult& p : plan.points) {
    if (p.point.inserted || p.point.curve == CurveKind::kTraced) continue;
    Json o = Json::object();
    o["label"] = p.point.label;
    const Eigen::Vector3d& x = p.point.target.p_WT;
    o["position"] = Json(std::vector<double>{x.x(), x.y(), x.z()});
    if (p.point.target.R_WT) {
      Eigen::Vector3d e = rpy_from_rotation(*p.point.target.R_WT) * (180 / M_PI);
      for (int i = 0; i < 3; ++i) e[i] = std::abs(e[i]) < 5e-3 ? 0.0 : e[i];  // no "-0.00"
      o["rpy_deg"] = Json(std::vector<double>{e.x(), e.y(), e.z()});
    } else {
      o["rpy_deg"] = Json();
    }
    given.push_back(o);
  }
  j["given_poses"] = given;
  Json pts = Json::array();
  for (const SupportPointResult& p : plan.points) {
    Json o = support_point_summary(p, plan.collision.checked);
    o["inserted"] = p.point.inserted;  // kind == "inserted", as a flag (as before kind)
    pts.push_back(o);
  }
  j["support_points"] = pts;
  Json joints = Json::array();
  for (std::size_t a = 0; a < verdict.joints.size(); ++a) {
    const JointMargin& m = verdict.joints[a];
    Json o = Json::object();
    o["joint"] = cell.group.joint_names[a];
    o["prismatic"] = !rotary_coordinate(cell.robot, cell.group, static_cast<int>(a));
    o["margin_to_lower"] = m.to_lower;
    o["margin_to_upper"] = m.to_upper;
    o["velocity_ratio"] = m.velocity_ratio;
    o["torque_ratio"] = m.torque_ratio;
    joints.push_back(o);
  }
  j["joints"] = joints;
  j["cycle_time"] = plan.timing ? Json(plan.timing->trajectory.duration()) : Json();
  j["collision_checked"] = plan.collision.checked;
  j["min_clearance"] = plan.collision.checked ? closest_approach_to_json(plan.collision.min_clearance, plan.collision.min_clearance_time)
                                              : Json();
  j["clearance_margin"] = cell.planner.collision.clearance;
  j["self_clearance"] = cell.planner.collision.self_clearance;
  j["near_miss_factor"] = cell.planner.collision.near_miss_factor;
  Json approaches = Json::array();
  for (const ClosestApproach& a : plan.collision.closest_approaches) approaches.push_back(closest_approach_to_json(a.contact, a.time));
  j["closest_approaches"] = approaches;
  j["insertions"] = plan.insertions;
  return j;
}

}  // namespace cellplan
