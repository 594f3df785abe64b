#include "cellplan/motion_check.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "cellplan/curve_deviation.h"
#include "cellplan/holding.h"
#include "cellplan/parallel.h"
#include "cellplan/polynomial.h"

namespace cellplan {

void merge_approaches(std::vector<ClosestApproach>& into, const std::vector<ClosestApproach>& more) {
  for (const ClosestApproach& m : more) {
    const auto same = std::find_if(into.begin(), into.end(), [&](const ClosestApproach& a) {
      return (a.contact.body_a == m.contact.body_a && a.contact.body_b == m.contact.body_b) ||
             (a.contact.body_a == m.contact.body_b && a.contact.body_b == m.contact.body_a);
    });
    if (same == into.end()) {
      into.push_back(m);
    } else if (m.contact.distance < same->contact.distance) {
      *same = m;
    }
  }
  // Least margin first; ties by name and time, so the order is the same on every run.
  std::sort(into.begin(), into.end(), [](const ClosestApproach& a, const ClosestApproach& b) {
    const double ma = a.contact.distance - a.contact.clearance, mb = b.contact.distance - b.contact.clearance;
    if (ma != mb) return ma < mb;
    if (a.contact.body_a != b.contact.body_a) return a.contact.body_a < b.contact.body_a;
    if (a.contact.body_b != b.contact.body_b) return a.contact.body_b < b.contact.body_b;
    return a.time < b.time;
  });
}

std::string describe_failure(const MotionCheckResult& r) {
  switch (r.failure) {
    case MotionFailure::kNone: return "none";
    case MotionFailure::kDeviation: return "deviation";
    case MotionFailure::kCollision: return "collision: " + describe_contact(r.contact);
    case MotionFailure::kUndecided: return "not proven free of collisions: the continuous check reached its iteration cap";
  }
  return "none";
}

std::string describe_contact(const ContactReport& c) {
  std::ostringstream o;
  o.precision(4);
  o << c.body_a << " / " << c.body_b << " (distance " << c.distance << " m)";
  return o.str();
}

namespace {

/// One stretch q(σ), σ ∈ [0, 1], with a bound of |dq_a/dσ| and the time at σ.
struct Stretch {
  std::function<Eigen::VectorXd(double)> q_of_s;
  Eigen::VectorXd speed;
  std::function<double(double)> time_of_s;
};

}  // namespace

namespace {

/// Stretch k of the delivered motion: between the knots of support points k and k + 1
/// (none where they merged).
std::optional<Stretch> delivered_stretch(const TimingResult& timing, std::size_t k, int n) {
  Stretch st;
  st.speed = Eigen::VectorXd::Zero(n);
  if (timing.path) {
    // The geometric path between the two support points' knots.
    const JointPath& path = *timing.path;
    const int ka = timing.path_knot_of_support_point[k], kb = timing.path_knot_of_support_point[k + 1];
    const double s0 = path.s[static_cast<std::size_t>(ka)], s1 = path.s[static_cast<std::size_t>(kb)];
    if (s1 <= s0) return std::nullopt;  // merged knots
    st.q_of_s = [&path, s0, s1](double u) { return path.position(s0 + u * (s1 - s0)); };
    for (int piece = ka; piece < kb; ++piece) {
      for (int a = 0; a < n; ++a) {
        double lo, hi;
        path_piece_range(path, piece, a, 1, lo, hi);
        st.speed[a] = std::max(st.speed[a], std::max(std::abs(lo), std::abs(hi)));
      }
    }
    st.speed *= (s1 - s0) * (1 + 1e-9);
    st.time_of_s = [&timing, s0, s1](double u) { return time_at_path_parameter(timing, s0 + u * (s1 - s0)); };
    return st;
  }
  // SOTOS: the timed spline between the two knot times.
  const Trajectory& tr = timing.trajectory;
  const double t0 = timing.knot_of_support_point[k], t1 = timing.knot_of_support_point[k + 1];
  if (t1 <= t0) return std::nullopt;  // merged knots
  st.q_of_s = [&tr, t0, t1](double u) {
    Eigen::VectorXd q, qd, qdd;
    tr.evaluate(t0 + u * (t1 - t0), q, qd, qdd);
    return q;
  };
  // |dq_a/ds| ≤ (t1 − t0)·max|q̇_a| over the pieces between the two knots.
  for (int piece = 0; piece < tr.num_pieces(); ++piece) {
    const double a0 = tr.t[static_cast<std::size_t>(piece)], a1 = tr.t[static_cast<std::size_t>(piece + 1)];
    if (a1 <= t0 || a0 >= t1) continue;
    for (int a = 0; a < n; ++a) {
      st.speed[a] = std::max(st.speed[a], polynomial_max_abs(tr.coeffs(piece, a), tr.order, a1 - a0, 1));
    }
  }
  st.speed *= (t1 - t0) * (1 + 1e-9);
  st.time_of_s = [t0, t1](double u) { return t0 + u * (t1 - t0); };
  return st;
}

/// What one stretch's check found, merged in stretch order afterwards.
struct StretchResult {
  bool present = false;  ///< false: merged knots, or not reached (a stretch before failed)
  DeviationReport deviation;
  bool deviates = false;
  bool checked = false;
  MotionReport motion;
  double closest_time = 0;
  std::vector<ClosestApproach> approaches;
};

}  // namespace

MotionCheckResult check_delivered_motion(const PlanningProblem& problem, const std::vector<SupportPointResult>& points,
                                         const TimingResult& timing, FeasibilityChecker* checker, double approach_resolution) {
  const Cell& cell = problem.cell;
  const PlannerOptions& options = problem.planner;
  MotionCheckResult out;
  const int n = cell.group.dof();
  const std::size_t count = timing.knot_of_support_point.size();
  if (count < 2) return out;
  const std::size_t stretches = count - 1;
  // The stretches are independent: checked on the run's threads, each on a fork of the
  // checker of its own, dealt round-robin (the stretches near obstacles cost the most),
  // then merged in order up to the first that fails, as one thread would. Only the forks
  // of the stretches merged add their counters: the same counts on any number of threads.
  // A checker that cannot fork checks them in order itself.
  std::unique_ptr<FeasibilityChecker> probe = checker ? checker->fork() : nullptr;
  const bool forked = probe != nullptr;
  const int workers = forked ? std::max(1, std::min<int>(worker_threads(options.threads), static_cast<int>(stretches))) : 1;
  std::vector<StretchResult> results(stretches);
  std::vector<std::unique_ptr<FeasibilityChecker>> own(stretches);
  std::atomic<std::size_t> first_failed{stretches};
  parallel_for(static_cast<std::size_t>(workers), workers, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t w = begin; w < end; ++w) {
      for (std::size_t k = w; k < stretches; k += static_cast<std::size_t>(workers)) {
        if (k > first_failed.load()) break;  // the merge stops before it
        const std::optional<Stretch> st = delivered_stretch(timing, k, n);
        if (!st) continue;
        StretchResult& res = results[k];
        res.present = true;
        res.deviation = deviation_from_curve(cell, points[k].point, points[k + 1].point, st->q_of_s, 32);
        res.deviates = res.deviation.position > options.max_deviation || res.deviation.orientation > options.max_orientation_deviation;
        if (!res.deviates && checker) {
          if (forked) own[k] = k == 0 ? std::move(probe) : checker->fork();
          FeasibilityChecker& mine = forked ? *own[k] : *checker;
          res.motion = mine.check_path(st->q_of_s, st->speed,
                                       motion_holding(mine, points[k].point, st->q_of_s(0.0), points[k + 1].point, st->q_of_s(1.0)),
                                       approach_resolution);
          res.checked = true;
          res.closest_time = st->time_of_s(res.motion.s_closest);
          for (const Approach& a : res.motion.approaches) res.approaches.push_back({a.contact, st->time_of_s(a.s)});
        }
        if (res.deviates || (res.checked && !res.motion.feasible)) {
          std::size_t seen = first_failed.load();
          while (k < seen && !first_failed.compare_exchange_weak(seen, k)) {
          }
        }
      }
    }
  });
  if (forked) {
    for (std::size_t k = 0; k < stretches && k <= first_failed.load(); ++k) {
      if (own[k]) checker->absorb(*own[k]);
    }
  }
  for (std::size_t k = 0; k < stretches; ++k) {
    const StretchResult& res = results[k];
    if (!res.present) continue;
    out.deviation.position = std::max(out.deviation.position, res.deviation.position);
    out.deviation.orientation = std::max(out.deviation.orientation, res.deviation.orientation);
    if (res.deviates) {
      out.failed_stretch = static_cast<int>(k);
      out.failure = MotionFailure::kDeviation;
      return out;
    }
    if (!res.checked) continue;
    const MotionReport& r = res.motion;
    ++out.collision_checks;
    if (r.contact.distance < out.closest.distance) {
      out.closest = r.contact;
      out.closest_time = res.closest_time;
    }
    merge_approaches(out.approaches, res.approaches);
    if (!r.feasible) {
      out.failed_stretch = static_cast<int>(k);
      out.failure = r.undecided ? MotionFailure::kUndecided : MotionFailure::kCollision;
      out.contact = r.contact;
      return out;
    }
  }
  return out;
}

}  // namespace cellplan
