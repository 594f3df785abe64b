#include "cellplan/timing.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellplan/dynamics.h"
#include "cellplan/error.h"
#include "cellplan/resource_limits.h"
#include "cellplan/time_scaling.h"

namespace cellplan {

const char* to_string(TimingMethod method) { return method == TimingMethod::kTopp ? "topp" : "sotos"; }

PathLimits path_limits(const PlanningProblem& problem, const RobotModel& robot) {
  PathLimits lim;
  lim.velocity = problem.planner.velocity_limits;
  lim.acceleration = problem.planner.timing.acceleration_limits;
  lim.jerk = problem.planner.timing.jerk_limits;
  const DynamicsOptions& d = problem.planner.dynamics;
  if (d.drive_moment_limits) {
    lim.drive_moment = d.drive_moment_limits;
    lim.gear_ratios = d.gear_ratios;
    lim.model = &robot;
    lim.group = &problem.cell.group;
    lim.gravity = d.gravity;
  }
  return lim;
}

namespace {

TimingResult sotos(const PlannerOptions& options, const std::vector<Eigen::VectorXd>& q) {
  TimeScalingResult s = time_scale(q, options.velocity_limits, options.timing);
  TimingResult r;
  r.method = TimingMethod::kSotos;
  r.duration = s.trajectory.duration();
  r.trajectory = std::move(s.trajectory);
  r.initial_time_scale = std::move(s.initial_time_scale);
  r.knot_of_support_point = std::move(s.knot_of_support_point);
  r.max_velocity = s.max_velocity;
  r.max_acceleration = s.max_acceleration;
  r.sotos = s.details;
  r.notes = std::move(s.notes);
  // SOTOS's splines are C² with quintic (or cubic) pieces: q̈ is continuous.
  const DerivativeMaxima m = derivative_maxima(r.trajectory);
  r.max_jerk = m.jerk;
  r.acceleration_continuous = m.acceleration_continuous;
  r.ok = true;
  return r;
}

}  // namespace

namespace {

/// One segment timed on `robot` (the cell's, or the one carrying the part).
TimingResult time_segment(const PlanningProblem& problem, const RobotModel& robot, const std::vector<Eigen::VectorXd>& q,
                          TimingDetail detail) {
  const PlannerOptions& options = problem.planner;
  const PlanningGroup& group = problem.cell.group;
  if (options.timing.method == TimingMethod::kSotos) return sotos(options, q);
  TimingResult r;
  r.method = TimingMethod::kTopp;
  r.initial_time_scale = initial_time_scale(q, options.velocity_limits);
  JointPathResult jp = make_joint_path(q, options.velocity_limits, group.limits.lower(), group.limits.upper());
  r.notes = jp.notes;
  r.path_knot_of_support_point = jp.path.knot_of_point;
  if (!jp.ok) {
    r.ok = false;
    r.message = jp.message;
    return r;
  }
  ToppOptions opt;
  opt.grid_intervals = options.timing.grid_intervals;
  opt.period = options.timing.output_period;
  opt.trajectory = detail == TimingDetail::kFull;
  opt.phase_plane = detail == TimingDetail::kFull;
  PathLimits limits = path_limits(problem, robot);
  if (detail == TimingDetail::kRanking) limits.jerk.reset();
  ToppResult t = time_optimal_parameterization(jp.path, limits, opt);
  if (q.size() == 1) r.notes.push_back("a single support point: nothing to traverse, duration 0");
  if (!t.ok) {
    r.ok = false;
    r.message = t.message;
    return r;
  }
  r.duration = t.duration;
  r.trajectory = std::move(t.trajectory);
  for (int knot : jp.path.knot_of_point) r.knot_of_support_point.push_back(t.knot_times[static_cast<std::size_t>(knot)]);
  r.max_velocity = t.max_velocity;
  r.max_acceleration = t.max_acceleration;
  r.max_jerk = t.max_jerk;
  if (options.dynamics.drive_moment_limits) r.max_drive_moment = t.max_drive_moment;
  r.acceleration_continuous = t.acceleration_continuous;
  r.topp = std::move(t.details);
  r.path = std::move(jp.path);
  r.ok = true;
  return r;
}

}  // namespace

RobotModel robot_with_part(const Cell& cell) {
  return cell.part ? with_payload(cell.robot, cell.group.tool_link, *cell.part) : cell.robot;
}

namespace {

/// A constant piece: the robot at rest at q for `duration`.
void append_rest(Trajectory& out, const Eigen::VectorXd& q, double duration) {
  const double t0 = out.t.empty() ? 0.0 : out.t.back();
  if (out.t.empty()) out.t.push_back(0.0);
  out.t.push_back(t0 + duration);
  for (int a = 0; a < out.dof; ++a) {
    out.coefficients.push_back(q[a]);
    for (int i = 1; i < out.order; ++i) out.coefficients.push_back(0.0);
  }
}

/// Appends the pieces of `seg` shifted to start at the end of `out` (coefficients padded
/// to out.order).
void append_pieces(Trajectory& out, const Trajectory& seg) {
  const double t0 = out.t.empty() ? 0.0 : out.t.back();
  if (out.t.empty()) out.t.push_back(0.0);
  for (int k = 0; k < seg.num_pieces(); ++k) {
    out.t.push_back(t0 + seg.t[static_cast<std::size_t>(k) + 1]);
    for (int a = 0; a < seg.dof; ++a) {
      const double* c = seg.coeffs(k, a);
      for (int i = 0; i < out.order; ++i) out.coefficients.push_back(i < seg.order ? c[i] : 0.0);
    }
  }
}

/// A segment's TOPP details appended to the motion's: its profile, phase plane and
/// active limits shifted to start at path parameter s0 and time t0 (the phase planes side
/// by side along s), its counts added.
void append_topp_details(ToppDetails& into, const ToppDetails& seg, double s0, double t0, double seg_duration) {
  for (double t : seg.profile_t) into.profile_t.push_back(t0 + t);
  for (double x : seg.profile_s) into.profile_s.push_back(s0 + x);
  for (ActiveLimit a : seg.active) {
    a.s0 += s0;
    a.s1 += s0;
    a.t0 += t0;
    a.t1 += t0;
    into.active.push_back(a);
  }
  for (std::size_t i = 0; i < seg.phase.s.size(); ++i) {
    into.phase.s.push_back(s0 + seg.phase.s[i]);
    into.phase.sd.push_back(seg.phase.sd[i]);
    into.phase.sd_max.push_back(seg.phase.sd_max[i]);
  }
  into.grid_intervals += seg.grid_intervals;
  into.repairs += seg.repairs;
  into.solves += seg.solves;
  into.slowdown = std::max(into.slowdown, seg.slowdown);
  into.rest_to_rest = into.rest_to_rest && seg.rest_to_rest;
  into.jerk_window = std::max(into.jerk_window, seg.jerk_window);
  into.jerk_free_duration += seg.jerk_free_duration > 0 ? seg.jerk_free_duration : seg_duration;
}

Eigen::VectorXd max_of(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() == 0) return b;
  if (b.size() == 0) return a;
  return a.cwiseMax(b);
}

}  // namespace

TimingResult time_configurations(const PlanningProblem& problem, const std::vector<Eigen::VectorXd>& q,
                                 TimingDetail detail, const MotionStops* stops) {
  const Cell& cell = problem.cell;
  const PlannerOptions& options = problem.planner;
  if (!stops || stops->empty() || q.size() < 2) return time_segment(problem, cell.robot, q, detail);
  // Segments between the stops (and the ends), each timed at rest at both ends; one
  // after a grasp and before the release on the cell with the part.
  std::vector<std::size_t> bounds{0};
  for (int k : stops->index) {
    if (k > 0 && static_cast<std::size_t>(k) + 1 < q.size()) bounds.push_back(static_cast<std::size_t>(k));
  }
  bounds.push_back(q.size() - 1);
  auto stop_at = [&](std::size_t k) -> int {
    for (std::size_t i = 0; i < stops->index.size(); ++i) {
      if (static_cast<std::size_t>(stops->index[i]) == k) return static_cast<int>(i);
    }
    return -1;
  };
  TimingResult r;
  r.method = options.timing.method;
  r.segments = static_cast<int>(bounds.size()) - 1;
  // Time the segments (the part is carried after a grasp, until a release).
  std::vector<TimingResult> seg;
  std::vector<bool> carried;
  bool carrying = false;
  auto pass = [&](std::size_t k) {
    const int i = stop_at(k);
    if (i < 0) return;
    if (stops->action[static_cast<std::size_t>(i)] == GripperAction::kGrasp) carrying = true;
    if (stops->action[static_cast<std::size_t>(i)] == GripperAction::kRelease) carrying = false;
  };
  pass(0);
  for (std::size_t b = 0; b + 1 < bounds.size(); ++b) {
    const std::size_t k0 = bounds[b], k1 = bounds[b + 1];
    const std::vector<Eigen::VectorXd> part(q.begin() + static_cast<std::ptrdiff_t>(k0), q.begin() + static_cast<std::ptrdiff_t>(k1) + 1);
    const RobotModel& on = carrying && stops->carrying ? *stops->carrying : cell.robot;
    carried.push_back(carrying);
    seg.push_back(time_segment(problem, on, part, detail));
    TimingResult& sr = seg.back();
    for (const std::string& note : sr.notes) {
      if (std::find(r.notes.begin(), r.notes.end(), note) == r.notes.end()) r.notes.push_back(note);
    }
    if (!sr.ok) {
      r.ok = false;
      r.message = "the segment from support point " + std::to_string(k0 + 1) + " to " + std::to_string(k1 + 1) + ": " + sr.message;
      return r;
    }
    pass(k1);
  }
  // At every stop the drives hold the arm (with the part while it is held) at rest for
  // the dwell: a drive too weak for that is a diagnosis, not a slower motion.
  if (options.dynamics.drive_moment_limits) {
    const Eigen::VectorXd& limit = *options.dynamics.drive_moment_limits;
    const DynamicsOptions& d = options.dynamics;
    const PlanningGroup& group = cell.group;
    for (std::size_t i = 0; i < stops->index.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(stops->index[i]);
      if (k >= q.size()) continue;
      const bool holding = stops->carrying && stops->action[i] == GripperAction::kRelease;
      const RobotModel& on = holding ? *stops->carrying : cell.robot;
      RneaData data(on);
      Eigen::VectorXd Q = group.to_full(q[k]);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(Q.size());
      const Eigen::VectorXd g = inverse_dynamics_rnea(on, Q, zero, zero, d.gravity, data);
      for (int a = 0; a < group.dof(); ++a) {
        const double ratio = d.gear_ratios.size() == group.dof() ? d.gear_ratios[a] : 1.0;
        const double m = std::abs(g[group.q_indices[static_cast<std::size_t>(a)]]) / ratio;
        if (m > limit[a] * (1 + 1e-9)) {
          std::ostringstream msg;
          msg << "at " << stops->label[i] << " the drive of " << group.joint_names[static_cast<std::size_t>(a)]
              << " cannot hold the arm" << (holding ? " with the part" : "") << " at rest: it needs " << m
              << " N·m, its limit is " << limit[a] << " N·m";
          r.ok = false;
          r.message = msg.str();
          return r;
        }
      }
    }
  }
  // Assemble: rest, segment, rest, ...
  const int n = static_cast<int>(q.front().size());
  r.trajectory.dof = n;
  r.trajectory.order = 1;
  for (const TimingResult& sr : seg) r.trajectory.order = std::max(r.trajectory.order, sr.trajectory.order);
  double s_offset = 0;  // the phase planes side by side along s
  double carry_from = 0;
  auto rest = [&](std::size_t k, bool carried_before, bool carried_after) {
    const int i = stop_at(k);
    if (i < 0) return;
    const double dwell = stops->dwell[static_cast<std::size_t>(i)];
    const double t = r.duration;
    r.events.push_back({t, dwell, stops->action[static_cast<std::size_t>(i)], stops->label[static_cast<std::size_t>(i)]});
    if (!carried_before && carried_after) carry_from = t + dwell;        // once the gripper has closed
    if (carried_before && !carried_after) r.carrying.emplace_back(carry_from, t + dwell);  // until it has opened
    if (dwell > 0) {
      if (detail == TimingDetail::kFull) append_rest(r.trajectory, q[k], dwell);
      r.duration += dwell;
      r.topp.jerk_free_duration += dwell;
    }
  };
  for (std::size_t b = 0; b < seg.size(); ++b) {
    const TimingResult& sr = seg[b];
    if (b == 0) rest(bounds[0], false, carried[0]);
    const double t0 = r.duration;
    if (detail == TimingDetail::kFull) append_pieces(r.trajectory, sr.trajectory);
    const double tau0 = r.initial_time_scale.empty() ? 0.0 : r.initial_time_scale.back();
    for (std::size_t i = b == 0 ? 0 : 1; i < sr.initial_time_scale.size(); ++i) r.initial_time_scale.push_back(tau0 + sr.initial_time_scale[i]);
    // A support point's knot is when the robot arrives there (a dwell follows it).
    if (b == 0) r.knot_of_support_point.push_back(0.0);
    for (std::size_t i = 1; i < sr.knot_of_support_point.size(); ++i) r.knot_of_support_point.push_back(t0 + sr.knot_of_support_point[i]);
    append_topp_details(r.topp, sr.topp, s_offset, t0, sr.duration);
    if (sr.path) s_offset += sr.path->length();
    r.max_velocity = max_of(r.max_velocity, sr.max_velocity);
    r.max_acceleration = max_of(r.max_acceleration, sr.max_acceleration);
    r.max_jerk = max_of(r.max_jerk, sr.max_jerk);
    r.max_drive_moment = max_of(r.max_drive_moment, sr.max_drive_moment);
    r.sotos.stretch_iterations += sr.sotos.stretch_iterations;
    r.sotos.rescaled = r.sotos.rescaled || sr.sotos.rescaled;
    r.duration += sr.duration;
    rest(bounds[b + 1], carried[b], b + 1 < seg.size() ? carried[b + 1] : false);
  }
  if (carried.back() && stop_at(bounds.back()) < 0) r.carrying.emplace_back(carry_from, r.duration);  // held to the end
  // Each segment ends at rest, so q̇ is continuous at the joins; q̈ generally is not.
  r.acceleration_continuous = false;
  if (detail == TimingDetail::kFull) r.max_jerk = derivative_maxima(r.trajectory).jerk;
  r.ok = true;
  return r;
}

double time_at_path_parameter(const TimingResult& timing, double s) {
  const auto& S = timing.topp.profile_s;
  const auto& T = timing.topp.profile_t;
  if (S.empty()) return 0.0;
  if (s <= S.front()) return T.front();
  if (s >= S.back()) return T.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), s) - S.begin()) - 1;
  const double ds = S[i + 1] - S[i];
  return ds > 0 ? T[i] + (T[i + 1] - T[i]) * (s - S[i]) / ds : T[i];
}

std::vector<double> output_sample_times(const PlanningProblem& problem, const TimingResult& timing) {
  const TimingOptions& options = problem.planner.timing;
  const double period = options.output_period;
  // The resource policy: trajectory.csv has at most kMaxOutputSamples rows.
  const double rows = period > 0 ? std::ceil(timing.duration / period - 1e-9) + 1
                                 : static_cast<double>(options.output_samples) *
                                           static_cast<double>(std::max<std::size_t>(1, timing.knot_of_support_point.size()) - 1) +
                                       1;
  if (rows > static_cast<double>(kMaxOutputSamples)) {
    throw InputError(problem.cell.file, 0, period > 0 ? "planner.timing.output_period" : "planner.timing.output_samples",
                     "the plan would write " + std::to_string(static_cast<long long>(rows)) +
                         " samples to trajectory.csv, more than the cap of " + std::to_string(kMaxOutputSamples));
  }
  if (period > 0) {
    std::vector<double> out;
    const double T = timing.duration;
    const long long n = static_cast<long long>(std::ceil(T / period - 1e-9));
    for (long long i = 0; i < n; ++i) out.push_back(static_cast<double>(i) * period);
    out.push_back(T);
    return out;
  }
  std::vector<double> out = sample_times_between(timing.knot_of_support_point, options.output_samples);
  // A cycle that ends in a gripper dwell ends at T, the robot at rest through it: the
  // dwell sampled as an interval of its own.
  if (!out.empty() && timing.duration > out.back()) {
    const std::vector<double> dwell = sample_times_between({out.back(), timing.duration}, options.output_samples);
    out.insert(out.end(), dwell.begin() + 1, dwell.end());
  }
  return out;
}

}  // namespace cellplan
