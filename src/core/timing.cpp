#include "cellplan/timing.h"

#include <algorithm>
#include <cmath>

#include "cellplan/error.h"
#include "cellplan/resource_limits.h"
#include "cellplan/time_scaling.h"

namespace cellplan {

const char* to_string(TimingMethod method) { return method == TimingMethod::kTopp ? "topp" : "sotos"; }

PathLimits path_limits(const Cell& cell) {
  PathLimits lim;
  lim.velocity = cell.planner.velocity_limits;
  lim.acceleration = cell.planner.timing.acceleration_limits;
  lim.jerk = cell.planner.timing.jerk_limits;
  const DynamicsOptions& d = cell.planner.dynamics;
  if (d.drive_moment_limits) {
    lim.drive_moment = d.drive_moment_limits;
    lim.gear_ratios = d.gear_ratios;
    lim.model = &cell.robot;
    lim.group = &cell.group;
    lim.gravity = d.gravity;
  }
  return lim;
}

namespace {

TimingResult sotos(const Cell& cell, const std::vector<Eigen::VectorXd>& q) {
  TimeScalingResult s = time_scale(q, cell.planner.velocity_limits, cell.planner.timing);
  TimingResult r;
  r.method = TimingMethod::kSotos;
  r.duration = s.trajectory.duration();
  r.trajectory = std::move(s.trajectory);
  r.initial_time_scale = std::move(s.initial_time_scale);
  r.knot_of_support_point = std::move(s.knot_of_support_point);
  r.max_velocity = s.max_velocity;
  r.max_acceleration = s.max_acceleration;
  r.stretch_iterations = s.stretch_iterations;
  r.rescaled = s.rescaled;
  r.notes = std::move(s.notes);
  // SOTOS's splines are C² with quintic (or cubic) pieces: q̈ is continuous.
  const DerivativeMaxima m = derivative_maxima(r.trajectory);
  r.max_jerk = m.jerk;
  r.acceleration_continuous = m.acceleration_continuous;
  return r;
}

}  // namespace

TimingResult time_configurations(const Cell& cell, const std::vector<Eigen::VectorXd>& q, TimingDetail detail) {
  if (cell.planner.timing.method == TimingMethod::kSotos) return sotos(cell, q);
  TimingResult r;
  r.method = TimingMethod::kTopp;
  r.initial_time_scale = initial_time_scale(q, cell.planner.velocity_limits);
  JointPathResult jp = make_joint_path(q, cell.planner.velocity_limits, cell.group.limits.lower(), cell.group.limits.upper());
  r.notes = jp.notes;
  r.path_knot_of_support_point = jp.path.knot_of_point;
  if (!jp.ok) {
    r.ok = false;
    r.message = jp.message;
    return r;
  }
  ToppOptions opt;
  opt.grid_intervals = cell.planner.timing.grid_intervals;
  opt.period = cell.planner.timing.output_period;
  opt.trajectory = detail == TimingDetail::kFull;
  opt.phase_plane = detail == TimingDetail::kFull;
  PathLimits limits = path_limits(cell);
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
  if (cell.planner.dynamics.drive_moment_limits) r.max_drive_moment = t.max_drive_moment;
  r.acceleration_continuous = t.acceleration_continuous;
  r.phase = std::move(t.phase);
  r.active = std::move(t.active);
  r.grid_intervals = t.grid_intervals;
  r.repairs = t.repairs;
  r.slowdown = t.slowdown;
  r.rest_to_rest = t.rest_to_rest;
  r.jerk_window = t.jerk_window;
  r.jerk_free_duration = t.jerk_free_duration;
  r.profile_s = std::move(t.profile_s);
  r.profile_t = std::move(t.profile_t);
  r.path = std::move(jp.path);
  return r;
}

double time_at_path_parameter(const TimingResult& timing, double s) {
  const auto& S = timing.profile_s;
  const auto& T = timing.profile_t;
  if (S.empty()) return 0.0;
  if (s <= S.front()) return T.front();
  if (s >= S.back()) return T.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(S.begin(), S.end(), s) - S.begin()) - 1;
  const double ds = S[i + 1] - S[i];
  return ds > 0 ? T[i] + (T[i + 1] - T[i]) * (s - S[i]) / ds : T[i];
}

std::vector<double> output_sample_times(const Cell& cell, const TimingResult& timing) {
  const double period = cell.planner.timing.output_period;
  // The resource policy: trajectory.csv has at most kMaxOutputSamples rows.
  const double rows = period > 0 ? std::ceil(timing.duration / period - 1e-9) + 1
                                 : static_cast<double>(cell.planner.timing.output_samples) *
                                           static_cast<double>(std::max<std::size_t>(1, timing.knot_of_support_point.size()) - 1) +
                                       1;
  if (rows > static_cast<double>(kMaxOutputSamples)) {
    throw InputError(cell.file, 0, period > 0 ? "planner.timing.output_period" : "planner.timing.output_samples",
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
  return sample_times_between(timing.knot_of_support_point, cell.planner.timing.output_samples);
}

}  // namespace cellplan
