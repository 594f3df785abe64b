#include "cellplan/plan_output.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cellplan/output_folder.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/report.h"

namespace cellplan {

Json events_to_json(const TimingResult& timing) {
  Json events = Json::array();
  for (const TimedEvent& e : timing.events) {
    Json o = Json::object();
    o.set("time", e.time);
    o.set("event", to_string(e.action));
    o.set("point", e.label);
    o.set("duration", e.duration);
    events.push(o);
  }
  return events;
}

Json plan_to_json(const Cell& cell, const Plan& plan) {
  Json j = Json::object();
  j.set("cellplan", 1);
  j.set("cell", cell.name);
  j.set("status", to_string(plan.status));
  j.set("dof", cell.group.dof());
  j.set("joint_names", Json::array_of(cell.group.joint_names));
  j.set("tool_link", cell.robot.links[static_cast<std::size_t>(cell.group.tool_link)].name);
  auto pose_json = [](const Pose& X) {
    Json p = Json::object();
    p.set("xyz", Json(Eigen::VectorXd(X.translation())));
    p.set("rpy", Json(Eigen::VectorXd(rpy_from_rotation(X.linear()))));
    return p;
  };
  j.set("base_pose", pose_json(cell.base_pose));
  if (cell.tool) {
    const ToolDescription& t = *cell.tool;
    Json tool = Json::object();
    tool.set("name", t.name);
    tool.set("flange", cell.robot.links[static_cast<std::size_t>(t.flange_link)].name);
    tool.set("tcp", pose_json(t.X_FT));
    tool.set("mass", t.inertial.mass);
    tool.set("com", Json(Eigen::VectorXd(t.inertial.p_LCom)));
    const Eigen::Matrix3d& I = t.inertial.I_Com_L;
    tool.set("inertia", Json(Eigen::VectorXd((Eigen::VectorXd(6) << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)).finished())));
    j.set("tool", tool);
  }
  auto inertia6 = [](const Eigen::Matrix3d& I) {
    return Json(Eigen::VectorXd((Eigen::VectorXd(6) << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)).finished()));
  };
  if (cell.part) {  // in the guided (TCP) frame
    Json part = Json::object();
    part.set("name", cell.part_name);
    part.set("shapes", cell.part_geometry.size());  // collision-checked while carried when > 0
    part.set("mass", cell.part->mass);
    part.set("com", Json(Eigen::VectorXd(cell.part->p_LCom)));
    part.set("inertia", inertia6(cell.part->I_Com_L));
    j.set("part", part);
  } else {
    j.set("part", Json());
  }
  Json joint_limits = Json::object();
  joint_limits.set("lower", Json(cell.group.limits.lower()));
  joint_limits.set("upper", Json(cell.group.limits.upper()));
  j.set("joint_limits", joint_limits);
  if (cell.controller) {
    const ControllerConvention& c = *cell.controller;
    Json ctrl = Json::object();
    ctrl.set("vendor", c.vendor);
    ctrl.set("model", c.model);
    ctrl.set("signs", Json(c.signs));
    ctrl.set("offsets", Json(c.offsets));
    ctrl.set("j23_coupled", c.j23_coupled);
    ctrl.set("gripper_output", c.gripper_output);
    j.set("controller", ctrl);
  } else {
    j.set("controller", Json());
  }
  j.set("seed", static_cast<long long>(cell.planner.seed));

  Json points = Json::array();
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const SupportPointResult& r = plan.points[k];
    Json p = Json::object();
    p.set("label", r.point.label);
    p.set("lambda", r.point.lambda);
    p.set("position", Json(Eigen::VectorXd(r.point.target.p_WT)));
    if (r.point.target.R_WT) {
      Json R = Json::array();
      for (int row = 0; row < 3; ++row) R.push(Json(Eigen::VectorXd((*r.point.target.R_WT).row(row).transpose())));
      p.set("rotation", R);
    }
    p.set("inserted", r.point.inserted);
    p.set("proposed", r.point.proposed);
    Json configs = Json::array();
    Json singular = Json::array();
    for (const Configuration& c : r.ik.configurations) {
      configs.push(Json(c.q));
      singular.push(c.singular);
    }
    p.set("configurations", configs);
    p.set("singular", singular);
    if (!r.contacts.empty()) {
      Json feasible = Json::array(), contacts = Json::array();
      for (const ContactReport& c : r.contacts) {
        feasible.push(!c.collision);
        if (c.collision) {
          Json o = Json::object();
          o.set("body_a", c.body_a);
          o.set("body_b", c.body_b);
          o.set("distance", c.distance);
          contacts.push(o);
        } else {
          contacts.push(Json());
        }
      }
      p.set("feasible", feasible);
      p.set("collisions", contacts);
    }
    p.set("local_searches", r.ik.local_searches);
    if (r.diagnosis) {
      Json d = Json::object();
      d.set("reason", r.diagnosis->reason == Unreachability::kOutsideWorkspace         ? "outside_workspace"
                      : r.diagnosis->reason == Unreachability::kOutsideJointLimits     ? "outside_joint_limits"
                                                                                        : "orientation_outside_joint_limits");
      d.set("message", r.diagnosis->message);
      p.set("unreachable", d);
    }
    points.push(p);
  }
  j.set("support_points", points);

  j.set("metric", to_string(cell.planner.metric));
  j.set("velocity_limits", Json(cell.planner.velocity_limits));
  j.set("max_deviation", cell.planner.max_deviation);  // null: unbounded
  if (cell.planner.metric == Metric::kEnergy) {
    j.set("energy_coefficients", Json(cell.planner.energy_coefficients));
  }
  if (plan.start_index) j.set("start_configuration", *plan.start_index);
  else j.set("start_configuration", Json());
  j.set("selection", cell.planner.selection == Selection::kTimed ? "timed" : "proxy");
  if (plan.path.found) {
    j.set("sequence", Json::array_of(plan.path.sequence));
    j.set("path_cost", plan.path.cost);
    Json qs = Json::array();
    for (std::size_t k = 0; k < plan.path.sequence.size(); ++k) {
      const double* q = plan.graph.config(static_cast<int>(k), plan.path.sequence[k]);
      qs.push(Json(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q, plan.graph.dof))));
    }
    j.set("sequence_configurations", qs);
    Json mp = Json::object();
    mp.set("sequence", Json::array_of(plan.minpath.sequence));
    mp.set("path_cost", plan.minpath.cost);
    j.set("minpath", mp);
  } else {
    j.set("sequence", Json());
    j.set("path_cost", Json());
  }
  if (plan.timing) {
    const TimingResult& ts = *plan.timing;
    const TimingOptions& to = cell.planner.timing;
    j.set("time_scale", Json::array_of(ts.knot_of_support_point));
    j.set("initial_time_scale", Json::array_of(ts.initial_time_scale));
    j.set("duration", ts.duration);
    j.set("stretch_iterations", ts.stretch_iterations);
    Json timing = Json::object();
    timing.set("method", to_string(ts.method));
    if (ts.method == TimingMethod::kSotos) {
      timing.set("stretch", to.stretch);
      timing.set("rule", to.rule == TimingOptions::StretchRule::kFixed ? "fixed" : "exceedance");
      timing.set("check", to.check == TimingOptions::Check::kExact ? "exact" : "sampled");
      timing.set("quintic_ends", to.quintic_ends);
      timing.set("mode", to.check_quintic ? "default" : "paper");
      timing.set("rescaled", ts.rescaled);
    } else {
      Json path = Json::object();
      path.set("spline", "cubic");
      path.set("knots", "time_scale");
      path.set("ends", "natural");
      path.set("inserted_knots", ts.path ? ts.path->inserted_knots : 0);
      path.set("length", ts.path ? ts.path->length() : 0.0);
      timing.set("path", path);
      timing.set("grid_intervals", ts.grid_intervals);
      timing.set("repairs", ts.repairs);
      timing.set("slowdown", ts.slowdown);
      timing.set("rest_to_rest", ts.rest_to_rest);
      // Velocity limits alone: the kinematic optimum, ṡ jumps from rest at the ends.
      timing.set("velocity_jumps_at_ends", !ts.rest_to_rest);
      timing.set("jerk_window", to.jerk_limits ? Json(ts.jerk_window) : Json());
      timing.set("jerk_free_duration", to.jerk_limits ? Json(ts.jerk_free_duration) : Json());
      Json active = Json::array();
      for (const ActiveLimit& a : ts.active) {
        Json o = Json::object();
        o.set("limit", to_string(a.kind));
        o.set("joint", a.joint >= 0 ? Json(cell.group.joint_names[static_cast<std::size_t>(a.joint)]) : Json());
        o.set("s", Json::array_of(std::vector<double>{a.s0, a.s1}));
        o.set("t", Json::array_of(std::vector<double>{a.t0, a.t1}));
        active.push(o);
      }
      timing.set("active_limits", active);
    }
    timing.set("output_period", to.output_period > 0 ? Json(to.output_period) : Json());
    timing.set("output_samples", to.output_period > 0 ? Json() : Json(to.output_samples));
    j.set("timing", timing);
    // The delivered motion's exact maxima per joint against the limits.
    auto ratio = [](const Eigen::VectorXd& value, const Eigen::VectorXd& limit) {
      return Json(Eigen::VectorXd(value.cwiseQuotient(limit)));
    };
    Json limits = Json::object();
    limits.set("max_velocity", Json(ts.max_velocity));
    limits.set("velocity_limits", Json(cell.planner.velocity_limits));
    limits.set("velocity_ratio", ratio(ts.max_velocity, cell.planner.velocity_limits));
    limits.set("max_acceleration", Json(ts.max_acceleration));
    limits.set("acceleration_limits", to.acceleration_limits ? Json(*to.acceleration_limits) : Json());
    if (to.acceleration_limits) limits.set("acceleration_ratio", ratio(ts.max_acceleration, *to.acceleration_limits));
    limits.set("acceleration_continuous", ts.acceleration_continuous);
    // Without jerk limits q̈ jumps where s̈ does: max_jerk is the largest inside the pieces.
    limits.set("max_jerk", ts.max_jerk.size() ? Json(ts.max_jerk) : Json());
    limits.set("jerk_limits", to.jerk_limits ? Json(*to.jerk_limits) : Json());
    if (to.jerk_limits) limits.set("jerk_ratio", ratio(ts.max_jerk, *to.jerk_limits));
    const DynamicsOptions& dyn = cell.planner.dynamics;
    limits.set("torque_limits", dyn.limit_source == TorqueLimitSource::kUrdf   ? "urdf"
                                : dyn.limit_source == TorqueLimitSource::kNone ? "none"
                                                                               : "cell");
    limits.set("drive_moment_limits", dyn.drive_moment_limits ? Json(*dyn.drive_moment_limits) : Json());
    if (dyn.drive_moment_limits && ts.max_drive_moment.size()) {
      // A proven upper bound over the whole motion (interval enclosures of the dynamics).
      limits.set("max_drive_moment", Json(ts.max_drive_moment));
      limits.set("drive_moment_ratio", ratio(ts.max_drive_moment, *dyn.drive_moment_limits));
    }
    j.set("limits", limits);
    Json cands = Json::array();
    for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
      const CandidateTiming& c = plan.candidates[i];
      Json o = Json::object();
      o.set("kind", describe(c, plan.collision.checked));
      o.set("edges_checked", c.edges_checked);
      o.set("chosen", static_cast<int>(i) == plan.chosen_candidate);
      o.set("sequence", Json::array_of(c.sequence));
      o.set("path_cost", c.path_cost);
      o.set("time_scale_duration", c.time_scale_duration);
      o.set("duration", c.duration);
      o.set("stretch_iterations", c.stretch_iterations);
      o.set("respects_start", c.respects_start);
      o.set("gain", c.gain);
      cands.push(o);
    }
    j.set("candidates", cands);
    j.set("events", events_to_json(*plan.timing));
    Json carried = Json::array();
    for (const auto& [t0, t1] : plan.timing->carrying) carried.push(Json(Eigen::VectorXd(Eigen::Vector2d(t0, t1))));
    j.set("part_carried", carried);
    j.set("candidates_pruned", plan.candidates_pruned);
    const DynamicsSummary& d = plan.dynamics;
    // Unknown masses (no inertials) or an unknown effort ("0"): null, never 0 N·m.
    const bool known = cell.robot.dynamics_known;
    j.set("torques_known", known);
    j.set("peak_torque", known ? Json(d.peak_torque) : Json());
    j.set("peak_torque_time", known ? Json::array_of(d.peak_time) : Json());
    j.set("effort_limits", Json(cell.group.limits.effort()));  // an unknown one (+inf) is null
    j.set("torque_ratio", known ? Json(Eigen::VectorXd(d.peak_torque.cwiseQuotient(cell.group.limits.effort()).unaryExpr(
                                      [](double r) { return r == 0 ? std::numeric_limits<double>::quiet_NaN() : r; })))
                                : Json());
    j.set("peak_drive_moment", known ? Json(d.peak_drive_moment) : Json());
    j.set("peak_power", known ? Json(d.peak_power) : Json());
    Json ex = Json::array();
    for (const TorqueExceedance& e : d.exceedances) {
      Json o = Json::object();
      o.set("joint", cell.group.joint_names[static_cast<std::size_t>(e.joint)]);
      o.set("time", e.time);
      o.set("torque", e.torque);
      o.set("limit", e.limit);
      o.set("excess", std::abs(e.torque) / e.limit - 1.0);
      ex.push(o);
    }
    j.set("torque_exceedances", ex);
  }
  Json col = Json::object();
  const CollisionSummary& cs = plan.collision;
  col.set("checked", cs.checked);
  if (cs.checked) {
    col.set("clearance", cs.clearance);
    col.set("lazy_edges", cell.planner.lazy_edges);
    col.set("node_checks", static_cast<long long>(cs.node_checks));
    col.set("edge_checks", static_cast<long long>(cs.edge_checks));
    col.set("edges_in_graph", static_cast<long long>(cs.edges_in_graph));
    col.set("trajectory_checks", static_cast<long long>(cs.path_checks));
    col.set("distance_queries", static_cast<long long>(cs.distance_queries));
    col.set("infeasible_nodes", cs.infeasible_nodes);
    Json edges = Json::array();
    for (const BlockedEdge& b : cs.blocked_edges) {
      Json o = Json::object();
      o.set("from", plan.points[static_cast<std::size_t>(b.k)].point.label);
      o.set("to", plan.points[static_cast<std::size_t>(b.k + 1)].point.label);
      o.set("edge", Json::array_of(std::vector<int>{b.k, b.j, b.m}));
      o.set("s", b.s);
      o.set("body_a", b.contact.body_a);
      o.set("body_b", b.contact.body_b);
      edges.push(o);
    }
    col.set("infeasible_edges", edges);
    if (std::isfinite(cs.min_clearance.distance)) {
      Json mc = Json::object();
      mc.set("distance", cs.min_clearance.distance);
      mc.set("body_a", cs.min_clearance.body_a);
      mc.set("body_b", cs.min_clearance.body_b);
      mc.set("time", cs.min_clearance_time);
      col.set("min_clearance", mc);
    } else {
      col.set("min_clearance", Json());
    }
  }
  j.set("collision", col);
  if (!plan.stretches.empty()) {
    Json st = Json::array();
    for (const StretchReport& r : plan.stretches) {
      Json o = Json::object();
      o.set("from", r.from);
      o.set("to", r.to);
      o.set("curve", r.proposed ? "proposed" : "given");
      o.set("planner", r.proposed ? Json(r.planner) : Json());
      o.set("planning_ms", r.planning_ms);
      o.set("length", r.length);
      o.set("proposed_points", r.support_points);
      o.set("joint_path_length", r.joint_length);
      o.set("proposals", r.proposals);
      o.set("chosen_proposal", r.proposed ? Json(r.chosen_proposal) : Json());
      o.set("proposal_durations", Json::array_of(r.proposal_durations));  // s; null: not solved or not plannable
      st.push(o);
    }
    j.set("stretches", st);
  }
  j.set("insertions", plan.insertions);
  if (!plan.deviation.empty()) {
    Json dev = Json::array(), ori = Json::array();
    for (const DeviationReport& d : plan.deviation) {
      dev.push(d.position);
      ori.push(d.orientation);
    }
    Json d = Json::object();
    d.set("max_deviation", std::isfinite(cell.planner.max_deviation) ? Json(cell.planner.max_deviation) : Json());
    d.set("elementary_motions", dev);
    d.set("elementary_motions_orientation", ori);
    d.set("trajectory", plan.trajectory_deviation.position);
    d.set("trajectory_orientation", plan.trajectory_deviation.orientation);
    j.set("deviation", d);
  }
  j.set("warnings", Json::array_of(plan.warnings));
  j.set("diagnosis", Json::array_of(plan.diagnosis));

  Json t = Json::object();
  for (const StageTiming& s : plan.timings) t.set(s.stage, s.ms);
  j.set("timings_ms", t);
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
  j.set("cellplan", 1);
  j.set("dof", trajectory.dof);
  j.set("joint_names", Json::array_of(cell.group.joint_names));
  j.set("order", trajectory.order);
  j.set("knots", Json::array_of(trajectory.t));
  j.set("coefficients", Json::array_of(trajectory.coefficients));
  return j;
}

void add_plan_outputs(OutputFolder& out, const Cell& cell, const Plan& plan) {
  out.add("plan.json", plan_to_json(cell, plan).dump());
  // The trajectory only when it is delivered: a failed plan (exit 1) leaves none.
  if (plan.status == PlanStatus::kSuccess && plan.timing) {
    out.add("trajectory.csv", trajectory_csv(cell, plan));
    out.add("trajectory.json", trajectory_to_json(cell, plan.timing->trajectory).dump(0));
  }
  if (plan.status == PlanStatus::kSuccess && plan.timing && !plan.timing->events.empty()) {
    out.add("events.csv", events_csv(cell, plan));  // the gripper actions, beside the trajectory
  }
  add_report(out, cell, plan);
}

void write_plan_outputs(const std::string& dir, const Cell& cell, const Plan& plan) {
  OutputFolder out(dir);
  add_plan_outputs(out, cell, plan);
  out.commit();
}

std::string plan_summary(const Cell& cell, const Plan& plan) {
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
    if (r.point.proposed) out << "  (proposed)";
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
    if (plan.timing->method == TimingMethod::kSotos) out << " after " << plan.timing->stretch_iterations << " stretch iterations";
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
  }
  for (const StretchReport& r : plan.stretches) {
    out << "stretch " << r.from << " -> " << r.to << ": " << (r.proposed ? "proposed by " + r.planner : std::string("given"))
        << ", " << r.length << " m";
    if (r.proposed) out << ", " << r.support_points << " support points, planned in " << r.planning_ms << " ms";
    out << "\n";
  }
  for (const std::string& w : plan.warnings) out << "WARNING: " << w << "\n";
  for (const std::string& d : plan.diagnosis) out << "NOT PLANNED: " << d << "\n";
  return out.str();
}

}  // namespace cellplan
