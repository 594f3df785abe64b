#include "cellplan/plan_output.h"

#include "cellplan/check_report.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cellplan/fingerprint.h"
#include "cellplan/output_folder.h"
#include "cellplan/output_records.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/report.h"

namespace cellplan {

Json events_to_json(const TimingResult& timing) {
  Json events = Json::array();
  for (const TimedEvent& e : timing.events) events.push_back(e);
  return events;
}

Json plan_to_json(const Cell& cell, const Plan& plan) { return plan_to_json(cell, plan, check_verdict(cell, plan)); }

namespace {

Json pose_json(const Pose& X) {
  Json p = Json::object();
  p["xyz"] = Json(Eigen::VectorXd(X.translation()));
  p["rpy"] = Json(Eigen::VectorXd(rpy_from_rotation(X.linear())));
  return p;
}

Json inertia6(const Eigen::Matrix3d& I) {
  return Json(Eigen::VectorXd((Eigen::VectorXd(6) << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)).finished()));
}

/// The cell as planned: robot, tool, part, limits, controller, seed.
Json cell_header(const Cell& cell, const Plan& plan) {
  Json j = Json::object();
  j["cellplan"] = 1;
  j["cell"] = cell.name;
  j["status"] = to_string(plan.status);
  j["dof"] = cell.group.dof();
  j["joint_names"] = Json(cell.group.joint_names);
  j["tool_link"] = cell.robot.links[static_cast<std::size_t>(cell.group.tool_link)].name;
  j["base_pose"] = pose_json(cell.base_pose);
  if (cell.tool) {
    const ToolDescription& t = *cell.tool;
    Json tool = Json::object();
    tool["name"] = t.name;
    tool["flange"] = cell.robot.links[static_cast<std::size_t>(t.flange_link)].name;
    tool["tcp"] = pose_json(t.X_FT);
    tool["mass"] = t.inertial.mass;
    tool["com"] = Json(Eigen::VectorXd(t.inertial.p_LCom));
    tool["inertia"] = inertia6(t.inertial.I_Com_L);
    j["tool"] = tool;
  }
  if (cell.part) {  // in the guided (TCP) frame
    Json part = Json::object();
    part["name"] = cell.part_name;
    part["shapes"] = cell.part_geometry.size();  // collision-checked while carried when > 0
    part["mass"] = cell.part->mass;
    part["com"] = Json(Eigen::VectorXd(cell.part->p_LCom));
    part["inertia"] = inertia6(cell.part->I_Com_L);
    j["part"] = part;
  } else {
    j["part"] = Json();
  }
  Json joint_limits = Json::object();
  joint_limits["lower"] = Json(cell.group.limits.lower());
  joint_limits["upper"] = Json(cell.group.limits.upper());
  j["joint_limits"] = joint_limits;
  if (cell.controller) {
    const ControllerConvention& c = *cell.controller;
    Json ctrl = Json::object();
    ctrl["vendor"] = c.vendor;
    ctrl["model"] = c.model;
    ctrl["signs"] = Json(c.signs);
    ctrl["offsets"] = Json(c.offsets);
    ctrl["j23_coupled"] = c.j23_coupled;
    ctrl["gripper_output"] = c.gripper_output;
    j["controller"] = ctrl;
  } else {
    j["controller"] = Json();
  }
  j["seed"] = static_cast<long long>(cell.planner.seed);

  return j;
}

/// Where each limit in force comes from (null: no such limit).
Json limit_sources(const Cell& cell) {
  Json src = Json::object();
  src["position"] = cell.position_limits_source;
  src["velocity"] = cell.velocity_limits_source;
  src["acceleration"] = cell.planner.timing.acceleration_limits ? Json("cell") : Json();
  src["jerk"] = cell.planner.timing.jerk_limits ? Json("cell") : Json();
  const TorqueLimitSource t = cell.planner.dynamics.limit_source;
  src["torque"] = t == TorqueLimitSource::kUrdf ? Json("urdf") : t == TorqueLimitSource::kCell ? Json("cell") : Json();
  // What the numbers are, where the cell says so (robot.limit_sources).
  for (const auto& [kind, what] : cell.limit_provenance) {
    if (!src[kind].is_null()) src[kind] = what;
  }
  return src;
}

/// The timing method and its details (SOTOS's stretching, or the TOPP's path and
/// active limits).
Json timing_details(const Cell& cell, const TimingResult& ts) {
  const TimingOptions& to = cell.planner.timing;
  Json timing = Json::object();
  timing["method"] = to_string(ts.method);
  if (ts.method == TimingMethod::kSotos) {
    timing["stretch"] = to.stretch;
    timing["rule"] = to.rule == TimingOptions::StretchRule::kFixed ? "fixed" : "exceedance";
    timing["check"] = to.check == TimingOptions::Check::kExact ? "exact" : "sampled";
    timing["quintic_ends"] = to.quintic_ends;
    timing["mode"] = to.check_quintic ? "default" : "paper";
    timing["rescaled"] = ts.sotos.rescaled;
  } else {
    Json path = Json::object();
    path["spline"] = "cubic";
    path["knots"] = "time_scale";
    path["ends"] = "natural";
    path["inserted_knots"] = ts.path ? ts.path->inserted_knots : 0;
    path["length"] = ts.path ? ts.path->length() : 0.0;
    timing["path"] = path;
    timing["grid_intervals"] = ts.topp.grid_intervals;
    timing["repairs"] = ts.topp.repairs;
    timing["slowdown"] = ts.topp.slowdown;
    timing["rest_to_rest"] = ts.topp.rest_to_rest;
    // Velocity limits alone: the kinematic optimum, ṡ jumps from rest at the ends.
    timing["velocity_jumps_at_ends"] = !ts.topp.rest_to_rest;
    timing["jerk_window"] = to.jerk_limits ? Json(ts.topp.jerk_window) : Json();
    timing["jerk_free_duration"] = to.jerk_limits ? Json(ts.topp.jerk_free_duration) : Json();
    Json active = Json::array();
    for (const ActiveLimit& a : ts.topp.active) {
      Json o = Json::object();
      o["limit"] = to_string(a.kind);
      o["joint"] = a.joint >= 0 ? Json(cell.group.joint_names[static_cast<std::size_t>(a.joint)]) : Json();
      o["s"] = Json(std::vector<double>{a.s0, a.s1});
      o["t"] = Json(std::vector<double>{a.t0, a.t1});
      active.push_back(o);
    }
    timing["active_limits"] = active;
  }
  timing["output_period"] = to.output_period > 0 ? Json(to.output_period) : Json();
  timing["output_samples"] = to.output_period > 0 ? Json() : Json(to.output_samples);
  return timing;
}

Json limits_json(const Cell& cell, const TimingResult& ts) {
  const TimingOptions& to = cell.planner.timing;
  // The delivered motion's exact maxima per joint against the limits.
  auto ratio = [](const Eigen::VectorXd& value, const Eigen::VectorXd& limit) {
    return Json(Eigen::VectorXd(value.cwiseQuotient(limit)));
  };
  Json limits = Json::object();
  limits["max_velocity"] = Json(ts.max_velocity);
  limits["velocity_limits"] = Json(cell.planner.velocity_limits);
  limits["velocity_ratio"] = ratio(ts.max_velocity, cell.planner.velocity_limits);
  limits["max_acceleration"] = Json(ts.max_acceleration);
  limits["acceleration_limits"] = to.acceleration_limits ? Json(*to.acceleration_limits) : Json();
  if (to.acceleration_limits) limits["acceleration_ratio"] = ratio(ts.max_acceleration, *to.acceleration_limits);
  limits["acceleration_continuous"] = ts.acceleration_continuous;
  // Without jerk limits q̈ jumps where s̈ does: max_jerk is the largest inside the pieces.
  limits["max_jerk"] = ts.max_jerk.size() ? Json(ts.max_jerk) : Json();
  limits["jerk_limits"] = to.jerk_limits ? Json(*to.jerk_limits) : Json();
  if (to.jerk_limits) limits["jerk_ratio"] = ratio(ts.max_jerk, *to.jerk_limits);
  const DynamicsOptions& dyn = cell.planner.dynamics;
  limits["torque_limits"] = dyn.limit_source == TorqueLimitSource::kUrdf   ? "urdf"
                              : dyn.limit_source == TorqueLimitSource::kNone ? "none"
                                                                             : "cell";
  limits["drive_moment_limits"] = dyn.drive_moment_limits ? Json(*dyn.drive_moment_limits) : Json();
  if (dyn.drive_moment_limits && ts.max_drive_moment.size()) {
    // A proven upper bound over the whole motion (interval enclosures of the dynamics).
    limits["max_drive_moment"] = Json(ts.max_drive_moment);
    limits["drive_moment_ratio"] = ratio(ts.max_drive_moment, *dyn.drive_moment_limits);
  }
  return limits;
}

Json candidate_json(const CandidateTiming& c, bool collision_checked, bool chosen) {
  Json o = Json::object();
  o["kind"] = describe(c, collision_checked);
  o["edges_checked"] = c.edges_checked;
  o["chosen"] = chosen;
  o["sequence"] = Json(c.sequence);
  o["path_cost"] = c.path_cost;
  o["time_scale_duration"] = c.time_scale_duration;
  o["duration"] = c.duration;
  o["stretch_iterations"] = c.stretch_iterations;
  o["respects_start"] = c.respects_start;
  o["gain"] = c.gain;
  return o;
}

/// The drive torques of the delivered motion.
void add_dynamics(Json& j, const Cell& cell, const Plan& plan) {
  const DynamicsSummary& d = plan.dynamics;
  // Unknown masses (no inertials) or an unknown effort ("0"): null, never 0 N·m.
  const bool known = cell.robot.dynamics_known;
  j["torques_known"] = known;
  j["peak_torque"] = known ? Json(d.peak_torque) : Json();
  j["peak_torque_time"] = known ? Json(d.peak_time) : Json();
  j["effort_limits"] = Json(cell.group.limits.effort());  // an unknown one (+inf) is null
  // Against the limits in force (planner.torque_limits when given, else the URDF's effort).
  j["torque_ratio"] = known ? Json(torque_ratios(cell, plan)) : Json();
  j["peak_drive_moment"] = known ? Json(d.peak_drive_moment) : Json();
  j["peak_power"] = known ? Json(d.peak_power) : Json();
  Json ex = Json::array();
  for (const TorqueExceedance& e : d.exceedances) {
    Json o = Json::object();
    o["joint"] = cell.group.joint_names[static_cast<std::size_t>(e.joint)];
    o["time"] = e.time;
    o["torque"] = e.torque;
    o["limit"] = e.limit;
    o["excess"] = std::abs(e.torque) / e.limit - 1.0;
    ex.push_back(o);
  }
  j["torque_exceedances"] = ex;
}

Json collision_json(const Cell& cell, const Plan& plan) {
  Json col = Json::object();
  const CollisionSummary& cs = plan.collision;
  col["checked"] = cs.checked;
  if (cs.checked) {
    col["clearance"] = cs.clearance;
    col["self_clearance"] = cs.self_clearance;
    col["lazy_edges"] = cell.planner.lazy_edges;
    col["node_checks"] = static_cast<long long>(cs.node_checks);
    col["edge_checks"] = static_cast<long long>(cs.edge_checks);
    col["edges_in_graph"] = static_cast<long long>(cs.edges_in_graph);
    col["trajectory_checks"] = static_cast<long long>(cs.path_checks);
    col["distance_queries"] = static_cast<long long>(cs.distance_queries);
    col["infeasible_nodes"] = cs.infeasible_nodes;
    Json edges = Json::array();
    for (const BlockedEdge& b : cs.blocked_edges) {
      Json o = Json::object();
      o["from"] = plan.points[static_cast<std::size_t>(b.k)].point.label;
      o["to"] = plan.points[static_cast<std::size_t>(b.k + 1)].point.label;
      o["edge"] = Json(std::vector<int>{b.k, b.j, b.m});
      o["s"] = b.s;
      o["body_a"] = b.contact.body_a;
      o["body_b"] = b.contact.body_b;
      edges.push_back(o);
    }
    col["infeasible_edges"] = edges;
    col["min_clearance"] = closest_approach_to_json(cs.min_clearance, cs.min_clearance_time);
    Json approaches = Json::array();
    for (const ClosestApproach& a : cs.closest_approaches) approaches.push_back(closest_approach_to_json(a.contact, a.time));
    col["closest_approaches"] = approaches;
    // What the search measured on; the clearances above are always the meshes'.
    col["geometry"] = cs.geometry;
    if (cs.geometry == "hulls") {
      Json hulls = Json::object();
      hulls["meshes"] = cs.hull_meshes;
      hulls["hulls"] = cs.hulls;
      hulls["triangles"] = cs.hull_triangles;
      hulls["max_excess"] = cs.max_hull_excess;
      col["hulls"] = hulls;
    }
    if (!cs.geometry_note.empty()) col["geometry_note"] = cs.geometry_note;
  }
  return col;
}

Json deviation_json(const Cell& cell, const Plan& plan) {
  Json dev = Json::array(), ori = Json::array();
  for (const DeviationReport& d : plan.deviation) {
    dev.push_back(d.position);
    ori.push_back(d.orientation);
  }
  Json d = Json::object();
  d["max_deviation"] = std::isfinite(cell.planner.max_deviation) ? Json(cell.planner.max_deviation) : Json();
  d["elementary_motions"] = dev;
  d["elementary_motions_orientation"] = ori;
  d["trajectory"] = plan.trajectory_deviation.position;
  d["trajectory_orientation"] = plan.trajectory_deviation.orientation;
  return d;
}

}  // namespace

void to_json(Json& j, const SupportPointResult& r) {
  Json p = Json::object();
  p["label"] = r.point.label;
  p["lambda"] = r.point.lambda;
  p["position"] = Json(Eigen::VectorXd(r.point.target.p_WT));
  if (r.point.target.R_WT) {
    Json R = Json::array();
    for (int row = 0; row < 3; ++row) R.push_back(Json(Eigen::VectorXd((*r.point.target.R_WT).row(row).transpose())));
    p["rotation"] = R;
  }
  p["kind"] = support_point_kind(r.point);
  p["inserted"] = r.point.inserted;  // kind's two cases as flags, as before it
  p["proposed"] = r.point.curve == CurveKind::kTraced;
  Json configs = Json::array();
  Json singular = Json::array();
  for (const Configuration& c : r.ik.configurations) {
    configs.push_back(Json(c.q));
    singular.push_back(c.singular);
  }
  p["configurations"] = configs;
  p["singular"] = singular;
  if (!r.contacts.empty()) {
    Json feasible = Json::array(), contacts = Json::array();
    for (const ContactReport& c : r.contacts) {
      feasible.push_back(!c.collision);
      if (c.collision) {
        contacts.push_back(c);
      } else {
        contacts.push_back(Json());
      }
    }
    p["feasible"] = feasible;
    p["collisions"] = contacts;
  }
  p["local_searches"] = r.ik.local_searches;
  if (r.diagnosis) p["unreachable"] = *r.diagnosis;
  j = std::move(p);
}

void to_json(Json& j, const StretchReport& r) {
  Json o = Json::object();
  o["from"] = r.from;
  o["to"] = r.to;
  o["curve"] = r.proposed ? "proposed" : "given";
  o["planner"] = r.proposed ? Json(r.planner) : Json();
  o["planning_ms"] = r.planning_ms;
  o["length"] = r.length;
  o["proposed_points"] = r.support_points;
  o["joint_path_length"] = r.joint_length;
  o["proposals"] = r.proposals;
  o["roadmap_proposal"] = r.roadmap;
  o["chosen_proposal"] = r.proposed ? Json(r.chosen_proposal) : Json();
  o["proposal_durations"] = Json(r.proposal_durations);  // s; null: not solved or not plannable
  j = std::move(o);
}

Json plan_to_json(const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  Json j = cell_header(cell, plan);
  Json points = Json::array();
  for (const SupportPointResult& r : plan.points) points.push_back(r);
  j["support_points"] = points;

  j["metric"] = to_string(cell.planner.metric);
  j["velocity_limits"] = Json(cell.planner.velocity_limits);
  j["limit_sources"] = limit_sources(cell);
  j["dynamics_sources"] = {{"links", cell.link_dynamics_source}, {"joints", cell.joint_effort_source}};
  j["max_deviation"] = cell.planner.max_deviation;  // null: unbounded
  if (cell.planner.metric == Metric::kEnergy) {
    j["energy_coefficients"] = Json(cell.planner.energy_coefficients);
  }
  if (plan.start_index) j["start_configuration"] = *plan.start_index;
  else j["start_configuration"] = Json();
  j["selection"] = cell.planner.selection == Selection::kTimed ? "timed" : "proxy";
  if (plan.path.found) {
    j["sequence"] = Json(plan.path.sequence);
    j["path_cost"] = plan.path.cost;
    Json qs = Json::array();
    for (std::size_t k = 0; k < plan.path.sequence.size(); ++k) {
      const double* q = plan.graph.config(static_cast<int>(k), plan.path.sequence[k]);
      qs.push_back(Json(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q, plan.graph.dof))));
    }
    j["sequence_configurations"] = qs;
    Json mp = Json::object();
    mp["sequence"] = Json(plan.minpath.sequence);
    mp["path_cost"] = plan.minpath.cost;
    j["minpath"] = mp;
  } else {
    j["sequence"] = Json();
    j["path_cost"] = Json();
  }
  if (plan.timing) {
    const TimingResult& ts = *plan.timing;
    j["time_scale"] = Json(ts.knot_of_support_point);
    j["initial_time_scale"] = Json(ts.initial_time_scale);
    j["duration"] = ts.duration;
    j["stretch_iterations"] = ts.sotos.stretch_iterations;
    j["timing"] = timing_details(cell, ts);
    j["limits"] = limits_json(cell, ts);
    Json cands = Json::array();
    for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
      cands.push_back(candidate_json(plan.candidates[i], plan.collision.checked, static_cast<int>(i) == plan.chosen_candidate));
    }
    j["candidates"] = cands;
    j["events"] = events_to_json(ts);
    Json carried = Json::array();
    for (const auto& [t0, t1] : ts.carrying) carried.push_back(Json(Eigen::VectorXd(Eigen::Vector2d(t0, t1))));
    j["part_carried"] = carried;
    j["candidates_pruned"] = plan.candidates_pruned;
    add_dynamics(j, cell, plan);
  }
  j["collision"] = collision_json(cell, plan);
  if (!plan.stretches.empty()) j["stretches"] = Json(plan.stretches);
  j["insertions"] = plan.insertions;
  if (!plan.deviation.empty()) j["deviation"] = deviation_json(cell, plan);
  j["warnings"] = Json(verdict.warnings);  // the one list (check_report.h)
  j["diagnosis"] = Json(plan.diagnosis);

  Json t = Json::object();
  for (const StageTiming& s : plan.timings) t[s.stage] = s.ms;
  j["timings_ms"] = t;
  return j;
}

std::string trajectory_csv(const Cell& cell, const Plan& plan) {
  const int n = cell.group.dof();
  std::string out = "t";
  for (const char* prefix : {"q", "qd", "qdd", "tau", "power"}) {
    for (int a = 1; a <= n; ++a) out += std::string(",") + prefix + std::to_string(a);
  }
  out += "\n";
  const TrajectorySamples& s = plan.samples;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    out += format_number(s.t[i]);
    for (const auto* v : {&s.q[i], &s.qd[i], &s.qdd[i]}) {
      for (int a = 0; a < n; ++a) out += "," + format_number((*v)[a]);
    }
    for (const auto* v : {&s.torque[i], &s.power[i]}) {
      // Unknown masses: the fields stay empty rather than claim 0 N·m.
      for (int a = 0; a < n; ++a) out += "," + (cell.robot.dynamics_known ? format_number((*v)[a]) : std::string());
    }
    out += "\n";
  }
  return out;
}

std::string events_csv(const Cell& cell, const Plan& plan) {
  (void)cell;
  std::string out = "t,event,point,duration\n";
  if (!plan.timing) return out;
  for (const TimedEvent& e : plan.timing->events) {
    out += format_number(e.time) + "," + to_string(e.action) + "," + e.label + "," + format_number(e.duration) + "\n";
  }
  return out;
}

Json trajectory_to_json(const Cell& cell, const Trajectory& trajectory) {
  Json j = Json::object();
  j["cellplan"] = 1;
  j["dof"] = trajectory.dof;
  j["joint_names"] = Json(cell.group.joint_names);
  j["order"] = trajectory.order;
  j["knots"] = Json(trajectory.t);
  j["coefficients"] = Json(trajectory.coefficients);
  return j;
}

CheckVerdict add_plan_outputs(OutputFolder& out, const Cell& cell, const Plan& plan) {
  const CheckVerdict verdict = check_verdict(cell, plan);
  out.add("plan.json", dump_json(plan_to_json(cell, plan, verdict)));
  // The verdict as `check --json` gives it, with what it was planned from: `check CELL
  // --plan DIR` shows it without planning again.
  Json check = check_to_json(cell, plan, verdict);
  check["cell_fingerprint"] = cell_fingerprint(cell);
  check["cellplan_version"] = CELLPLAN_VERSION;
  out.add("check.json", dump_json(check));
  // The trajectory only when it is delivered: a failed plan (exit 1) leaves none.
  if (plan.status == PlanStatus::kSuccess && plan.timing) {
    out.add("trajectory.csv", trajectory_csv(cell, plan));
    out.add("trajectory.json", dump_json(trajectory_to_json(cell, plan.timing->trajectory), 0));
  }
  if (plan.status == PlanStatus::kSuccess && plan.timing && !plan.timing->events.empty()) {
    out.add("events.csv", events_csv(cell, plan));  // the gripper actions, beside the trajectory
  }
  add_report(out, cell, plan, verdict);
  return verdict;
}

void write_plan_outputs(const std::string& dir, const Cell& cell, const Plan& plan) {
  OutputFolder out(dir);
  add_plan_outputs(out, cell, plan);
  out.commit();
}

std::string plan_summary(const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  const int n = cell.group.dof();
  out << "cell " << cell.name << ": " << cell.support_points.size() << " support points, "
      << n << " joints (";
  for (int a = 0; a < n; ++a) out << (a ? ", " : "") << cell.group.joint_names[static_cast<std::size_t>(a)];
  out << "), metric " << to_string(cell.planner.metric) << "\n";
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const SupportPointResult& r = plan.points[k];
    out << "  " << std::left << std::setw(10) << r.point.label << std::right
        << " lambda " << r.point.lambda << "  " << r.ik.configurations.size()
        << " configuration(s)";
    if (r.point.inserted) out << "  (inserted)";
    if (r.point.curve == CurveKind::kTraced) out << "  (proposed)";
    if (r.diagnosis) out << "  UNREACHABLE: " << r.diagnosis->message;
    out << "\n";
    // Bounded: the first 16 configurations and the planned one (a free tool axis gives
    // hundreds per point; plan.json lists them all).
    constexpr std::size_t kShown = 16;
    std::size_t hidden = 0;
    for (std::size_t j = 0; j < r.ik.configurations.size(); ++j) {
      const bool chosen = plan.path.found && plan.path.sequence[k] == static_cast<int>(j);
      if (j >= kShown && !chosen) {
        ++hidden;
        continue;
      }
      out << "      " << (chosen ? "*" : " ") << " j=" << j + 1 << "  q = [";
      const Eigen::VectorXd& q = r.ik.configurations[j].q;
      for (Eigen::Index a = 0; a < q.size(); ++a) out << (a ? ", " : "") << std::setw(8) << q[a];
      out << "]" << (r.ik.configurations[j].singular ? "  singular" : "");
      if (!collision_free(r, j)) {
        out << "  COLLIDES: " << r.contacts[j].body_a << " / " << r.contacts[j].body_b;
      }
      out << "\n";
    }
    if (hidden) out << "        ... " << hidden << " more (plan.json lists every configuration)\n";
  }
  if (plan.path.found) {
    out << "MINPATH (" << to_string(cell.planner.metric) << "):";
    for (int j : plan.minpath.sequence) out << " " << j + 1;
    out << "  cost " << plan.minpath.cost
        << (cell.planner.metric == Metric::kTime ? " s (tau)" : " (rho)")
        << (plan.start_index ? ", start fixed at configuration " + std::to_string(*plan.start_index + 1)
                             : std::string(", free start"))
        << "\n";
    out << "planned sequence (configuration per point):";
    for (int j : plan.path.sequence) out << " " << j + 1;
    out << "\n";
  }
  if (plan.timing) {
    out << to_string(plan.timing->method) << " candidates (" << (cell.planner.selection == Selection::kTimed ? "timed" : "proxy")
        << " selection):\n";
    for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
      const CandidateTiming& c = plan.candidates[i];
      out << "  " << (static_cast<int>(i) == plan.chosen_candidate ? "*" : " ") << " " << std::left
          << std::setw(22) << describe(c, plan.collision.checked) << std::right << " T(3.1) " << std::setw(7) << c.time_scale_duration
          << " s  T " << std::setw(7) << c.duration << " s  gain " << std::setw(6) << 100 * c.gain << " %"
          << (c.respects_start ? "" : "  (violates task.start)") << "\n";
    }
    out << "cycle time " << plan.timing->duration << " s";
    if (plan.timing->method == TimingMethod::kSotos) out << " after " << plan.timing->sotos.stretch_iterations << " stretch iterations";
    out << " (" << to_string(plan.timing->method) << ")\n";
    out << "peak |qd| / v_max:";
    for (int a = 0; a < n; ++a) out << " " << plan.timing->max_velocity[a] / cell.planner.velocity_limits[a];
    out << "\npeak torque [N·m] (limit):";
    for (int a = 0; a < n; ++a) {
      const double limit = cell.group.limits.effort()[a];
      out << " " << std::setprecision(2);
      if (cell.robot.dynamics_known) out << plan.dynamics.peak_torque[a];
      else out << "unknown";
      if (std::isfinite(limit)) out << " (" << limit << ")";
      else out << " (limit unknown)";
    }
    out << std::setprecision(4) << "\n";
  }
  if (plan.collision.checked) {
    const CollisionSummary& c = plan.collision;
    out << "collision: " << c.node_checks << " node checks, " << c.edge_checks << " edge checks"
        << (cell.planner.lazy_edges ? " (lazy; " : " (eager; ") << c.edges_in_graph << " edges in the final graph), "
        << c.infeasible_nodes << " infeasible nodes, " << c.blocked_edges.size() << " infeasible edges";
    if (std::isfinite(c.min_clearance.distance)) {
      out << "; minimum clearance " << c.min_clearance.distance << " m (" << c.min_clearance.body_a << " / "
          << c.min_clearance.body_b << ", t = " << c.min_clearance_time << " s)";
    }
    out << "\n";
    if (c.geometry == "hulls") {
      out << "collision geometry: the search on " << c.hulls << " convex hulls of " << c.hull_meshes << " meshes ("
          << c.hull_triangles << " triangles, largest excess " << c.max_hull_excess * 1000 << " mm); clearances measured on the meshes\n";
    }
    if (!c.geometry_note.empty()) out << "collision geometry: " << c.geometry_note << "\n";
  }
  for (const StretchReport& r : plan.stretches) {
    out << "stretch " << r.from << " -> " << r.to << ": " << (r.proposed ? "proposed by " + r.planner : std::string("given"))
        << ", " << r.length << " m";
    if (r.proposed) out << ", " << r.support_points << " support points, planned in " << r.planning_ms << " ms";
    out << "\n";
  }
  for (const std::string& w : verdict.warnings) out << "WARNING: " << w << "\n";
  for (const std::string& d : plan.diagnosis) out << "NOT PLANNED: " << d << "\n";
  return out.str();
}

}  // namespace cellplan
