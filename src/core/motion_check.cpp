#include "cellplan/motion_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellplan/curve_deviation.h"
#include "cellplan/holding.h"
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

MotionCheckResult check_delivered_motion(const PlanningProblem& problem, const std::vector<SupportPointResult>& points,
                                         const TimingResult& timing, FeasibilityChecker* checker, double approach_resolution) {
  const Cell& cell = problem.cell;
  const PlannerOptions& options = problem.planner;
  MotionCheckResult out;
  const int n = cell.group.dof();
  const std::size_t count = timing.knot_of_support_point.size();
  for (std::size_t k = 0; k + 1 < count; ++k) {
    Stretch st;
    st.speed = Eigen::VectorXd::Zero(n);
    if (timing.path) {
      // The geometric path between the two support points' knots.
      const JointPath& path = *timing.path;
      const int ka = timing.path_knot_of_support_point[k], kb = timing.path_knot_of_support_point[k + 1];
      const double s0 = path.s[static_cast<std::size_t>(ka)], s1 = path.s[static_cast<std::size_t>(kb)];
      if (s1 <= s0) continue;  // merged knots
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
    } else {
      // SOTOS: the timed spline between the two knot times.
      const Trajectory& tr = timing.trajectory;
      const double t0 = timing.knot_of_support_point[k], t1 = timing.knot_of_support_point[k + 1];
      if (t1 <= t0) continue;  // merged knots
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
    }
    const DeviationReport d = deviation_from_curve(cell, points[k].point, points[k + 1].point, st.q_of_s, 32);
    out.deviation.position = std::max(out.deviation.position, d.position);
    out.deviation.orientation = std::max(out.deviation.orientation, d.orientation);
    if (d.position > options.max_deviation || d.orientation > options.max_orientation_deviation) {
      out.failed_stretch = static_cast<int>(k);
      out.failure = MotionFailure::kDeviation;
      return out;
    }
    if (!checker) continue;
    const MotionReport r =
        checker->check_path(st.q_of_s, st.speed, motion_holding(*checker, points[k].point, st.q_of_s(0.0), points[k + 1].point, st.q_of_s(1.0)),
                            approach_resolution);
    ++out.collision_checks;
    if (r.contact.distance < out.closest.distance) {
      out.closest = r.contact;
      out.closest_time = st.time_of_s(r.s_closest);
    }
    std::vector<ClosestApproach> here;
    for (const Approach& a : r.approaches) here.push_back({a.contact, st.time_of_s(a.s)});
    merge_approaches(out.approaches, here);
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
