#include "cellplan/planner.h"

#include "cellplan/forward_kinematics.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <sstream>

namespace cellplan {
namespace {

class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// Index in `configs` nearest (Euclidean in joint space) to q.
int nearest(const std::vector<Configuration>& configs, const Eigen::VectorXd& q) {
  int best = -1;
  double best_d = HUGE_VAL;
  for (std::size_t j = 0; j < configs.size(); ++j) {
    const double d = (configs[j].q - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(j);
    }
  }
  return best;
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kUnreachable: return "unreachable";
    case PlanStatus::kNoSequence: return "no_sequence";
  }
  return "?";
}

IkResult free_axis_ik(const Cell& cell, const PoseTarget& target, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) {
  if (cell.free_axis_angles.empty() || !target.R_WT) {
    return ik_all_solutions(cell.robot, cell.group, target, cell.planner.ik, seeds, rng);
  }
  // The configuration manifold along the free rotation about the tool's z axis, sampled.
  IkResult all;
  all.best_residual = HUGE_VAL;
  for (double angle : cell.free_axis_angles) {
    PoseTarget t = target;
    t.R_WT = *target.R_WT * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    IkResult r = ik_all_solutions(cell.robot, cell.group, t, cell.planner.ik, seeds, rng);
    all.local_searches += r.local_searches;
    all.iterations += r.iterations;
    if (r.best_residual < all.best_residual) {
      all.best_residual = r.best_residual;
      all.best_q = r.best_q;
    }
    for (Configuration& c : r.configurations) {
      bool dup = false;
      for (const Configuration& d : all.configurations) dup |= (c.q - d.q).cwiseAbs().maxCoeff() < cell.planner.ik.duplicate_tolerance;
      if (!dup) all.configurations.push_back(std::move(c));
    }
  }
  return all;
}

std::vector<SupportPointResult> elmo(const Cell& cell) {
  std::vector<SupportPointResult> out;
  out.reserve(cell.support_points.size());
  std::vector<Eigen::VectorXd> seeds;
  for (std::size_t k = 0; k < cell.support_points.size(); ++k) {
    SupportPointResult r;
    r.point = cell.support_points[k];
    Rng rng(derive_seed(cell.planner.seed, k));
    r.ik = free_axis_ik(cell, r.point.target, seeds, rng);
    if (r.ik.configurations.empty()) {
      r.diagnosis = diagnose_unreachable(cell.robot, cell.group, r.point.target, cell.planner.ik,
                                         r.ik, rng);
    }
    if (cell.planner.continuation) {
      seeds.clear();
      for (const Configuration& c : r.ik.configurations) seeds.push_back(c.q);
    }
    out.push_back(std::move(r));
  }
  return out;
}

TimeScalingResult time_scale_sequence(const Cell& cell, const ConfigurationGraph& graph,
                                      const std::vector<int>& sequence) {
  std::vector<Eigen::VectorXd> q;
  q.reserve(sequence.size());
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    q.push_back(Eigen::Map<const Eigen::VectorXd>(graph.config(static_cast<int>(k), sequence[k]), graph.dof));
  }
  return time_scale(q, cell.planner.velocity_limits, cell.planner.timing);
}

void trajectory_dynamics(const Cell& cell, const TimeScalingResult& timing, TrajectorySamples& samples,
                         DynamicsSummary& summary) {
  const RobotModel& model = cell.robot;
  const PlanningGroup& group = cell.group;
  const int n = group.dof();
  const DynamicsOptions& opt = cell.planner.dynamics;
  const Eigen::VectorXd ratios = opt.gear_ratios.size() == n ? opt.gear_ratios : Eigen::VectorXd::Ones(n);
  RneaData data(model);
  Eigen::VectorXd q, qd, qdd;
  Eigen::VectorXd Q = group.q_home, Qd = Eigen::VectorXd::Zero(model.dof), Qdd = Eigen::VectorXd::Zero(model.dof);
  auto joint_torque = [&](double t) -> Eigen::VectorXd {
    timing.trajectory.evaluate(t, q, qd, qdd);
    for (int i = 0; i < n; ++i) {
      const int qi = group.q_indices[static_cast<std::size_t>(i)];
      Q[qi] = q[i];
      Qd[qi] = qd[i];
      Qdd[qi] = qdd[i];
    }
    const Eigen::VectorXd& full = inverse_dynamics_rnea(model, Q, Qd, Qdd, opt.gravity, data);
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau[i] = full[group.q_indices[static_cast<std::size_t>(i)]];
    return tau;
  };

  samples = TrajectorySamples{};
  for (double t : timing.trajectory.sample_times(cell.planner.timing.output_samples)) {
    const Eigen::VectorXd tau = joint_torque(t);
    samples.t.push_back(t);
    samples.q.push_back(q);
    samples.qd.push_back(qd);
    samples.qdd.push_back(qdd);
    samples.torque.push_back(drive_moments(tau, ratios));
    samples.power.push_back(tau.cwiseProduct(qd));
  }

  summary = DynamicsSummary{};
  summary.peak_torque = Eigen::VectorXd::Zero(n);
  summary.peak_drive_moment = Eigen::VectorXd::Zero(n);
  summary.peak_power = Eigen::VectorXd::Zero(n);
  summary.peak_time.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<double> peak_signed(static_cast<std::size_t>(n), 0.0);
  for (double t : timing.trajectory.sample_times(opt.peak_samples)) {
    const Eigen::VectorXd tau = joint_torque(t);
    for (int a = 0; a < n; ++a) {
      if (std::abs(tau[a]) > summary.peak_torque[a]) {
        summary.peak_torque[a] = std::abs(tau[a]);
        summary.peak_time[static_cast<std::size_t>(a)] = t;
        peak_signed[static_cast<std::size_t>(a)] = tau[a];
      }
      summary.peak_drive_moment[a] = std::max(summary.peak_drive_moment[a], std::abs(tau[a] / ratios[a]));
      summary.peak_power[a] = std::max(summary.peak_power[a], std::abs(tau[a] * qd[a]));
    }
  }
  for (int a = 0; a < n; ++a) {
    const double limit = group.limits.effort()[a];
    if (summary.peak_torque[a] > limit) {
      summary.exceedances.push_back({a, summary.peak_time[static_cast<std::size_t>(a)], peak_signed[static_cast<std::size_t>(a)], limit});
    }
  }
}

namespace {

/// ELMO at one support point, with optional continuation seeds.
SupportPointResult solve_point(const Cell& cell, const SupportPoint& point, const std::vector<Eigen::VectorXd>& seeds,
                               std::uint64_t stream) {
  SupportPointResult r;
  r.point = point;
  Rng rng(derive_seed(cell.planner.seed, stream));
  r.ik = free_axis_ik(cell, point.target, seeds, rng);
  if (r.ik.configurations.empty()) {
    r.diagnosis = diagnose_unreachable(cell.robot, cell.group, point.target, cell.planner.ik, r.ik, rng);
  }
  return r;
}

/// Group coordinates whose joint turns (revolute or continuous): q and q + 2π put the
/// links in the same place.
std::vector<bool> rotary_coordinates(const Cell& cell) {
  std::vector<bool> rotary;
  for (int j : cell.group.chain_joints) {
    const Joint& joint = cell.robot.joints[static_cast<std::size_t>(j)];
    if (joint.q_index >= 0) rotary.push_back(joint.type != JointType::kPrismatic);
  }
  return rotary;
}

/// Same placement of every link: equal, or a whole number of turns apart on rotary joints.
bool same_placement(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<bool>& rotary) {
  for (int i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    if (d == 0) continue;
    if (!rotary[static_cast<std::size_t>(i)] || std::abs(std::remainder(d, 2 * M_PI)) > 1e-12) return false;
  }
  return true;
}

// A 2π copy of a configuration (A4 and A6 of a KR 6 turn ±185° and ±350°) places the
// links exactly where the original does: it shares the original's node check.
void check_nodes(SupportPointResult& r, FeasibilityChecker* checker, long long& checks, const std::vector<bool>& rotary) {
  r.contacts.clear();
  if (!checker) return;
  const auto& cs = r.ik.configurations;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    std::size_t same = 0;
    while (same < i && !same_placement(cs[same].q, cs[i].q, rotary)) ++same;
    if (same < i) {
      r.contacts.push_back(r.contacts[same]);
      continue;
    }
    r.contacts.push_back(checker->check_configuration(cs[i].q));
    ++checks;
  }
}

ConfigurationGraph graph_of(const std::vector<SupportPointResult>& points, int dof) {
  std::vector<std::vector<Eigen::VectorXd>> layers;
  for (const SupportPointResult& p : points) {
    std::vector<Eigen::VectorXd> layer;
    for (const Configuration& c : p.ik.configurations) layer.push_back(c.q);
    layers.push_back(std::move(layer));
  }
  return make_configuration_graph(dof, layers);
}

Eigen::VectorXd config_vector(const ConfigurationGraph& g, int k, int j) {
  return Eigen::Map<const Eigen::VectorXd>(g.config(k, j), g.dof);
}

BlockedEdge check_edge(const ConfigurationGraph& g, int k, int j, int m, FeasibilityChecker& checker, bool& feasible) {
  const MotionReport r = checker.check_motion(config_vector(g, k, j), config_vector(g, k + 1, m));
  feasible = r.feasible;
  return BlockedEdge{k, j, m, r.s_blocked, r.contact};
}

double rotation_angle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

std::string describe_contact(const ContactReport& c) {
  std::ostringstream o;
  o.precision(4);
  o << c.body_a << " / " << c.body_b << " (distance " << c.distance << " m)";
  return o.str();
}

}  // namespace

PoseTarget curve_target(const Cell& cell, const SupportPoint& a, const SupportPoint& b, double s) {
  if ((a.proposed || b.proposed) && a.trace_q && b.trace_q) {
    // A proposed stretch of C is the guided frame's trace of OMPL's joint path.
    const Pose X = tool_pose(cell.robot, cell.group, (1 - s) * *a.trace_q + s * *b.trace_q);
    PoseTarget t;
    t.p_WT = X.translation();
    if (cell.orientation != TaskOrientation::kNone) t.R_WT = X.linear();
    return t;
  }
  return make_target(cell.coordinates, cell.orientation, interpolate(a.point, b.point, s));
}

DeviationReport deviation_from_curve(const Cell& cell, const SupportPoint& a, const SupportPoint& b,
                                     const std::function<Eigen::VectorXd(double)>& q_of_s, int samples) {
  // C between a and b as a polyline of 32 pieces, with its orientations.
  constexpr int kCurve = 32;
  std::vector<PoseTarget> c;
  for (int i = 0; i <= kCurve; ++i) c.push_back(curve_target(cell, a, b, static_cast<double>(i) / kCurve));
  DeviationReport dev;
  for (int i = 0; i <= samples; ++i) {
    const Pose X = tool_pose(cell.robot, cell.group, q_of_s(static_cast<double>(i) / samples));
    const Eigen::Vector3d p = X.translation();
    double best = HUGE_VAL;
    int nearest_piece = 0;
    double nearest_u = 0;
    for (int k = 0; k < kCurve; ++k) {
      const Eigen::Vector3d& p0 = c[static_cast<std::size_t>(k)].p_WT;
      const Eigen::Vector3d d = c[static_cast<std::size_t>(k + 1)].p_WT - p0;
      const double u = d.squaredNorm() > 0 ? std::clamp((p - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      const double dist = (p0 + u * d - p).norm();
      if (dist < best) {
        best = dist;
        nearest_piece = k;
        nearest_u = u;
      }
    }
    dev.position = std::max(dev.position, best);
    const auto& ta = c[static_cast<std::size_t>(nearest_piece)];
    if (ta.R_WT) {
      const auto& tb = c[static_cast<std::size_t>(nearest_piece + 1)];
      const Eigen::Quaterniond qa(*ta.R_WT), qb(*tb.R_WT);
      const Eigen::Matrix3d R_C = qa.slerp(nearest_u, qb).toRotationMatrix();
      dev.orientation = std::max(dev.orientation, rotation_angle(R_C.transpose() * X.linear()));
    }
  }
  return dev;
}

FeasiblePathResult feasible_min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                                     std::optional<int> fixed_start, GraphMask& mask,
                                     std::vector<std::uint8_t>& edge_state, FeasibilityChecker& checker, bool lazy) {
  FeasiblePathResult out;
  auto check = [&](int k, int j, int m) {
    const std::size_t e = mask.edge_index(graph, k, j, m);
    if (edge_state[e] != 0) return edge_state[e] == 1;
    bool ok = false;
    const BlockedEdge b = check_edge(graph, k, j, m, checker, ok);
    ++out.edge_checks;
    edge_state[e] = ok ? 1 : 2;
    if (!ok) {
      mask.edge_blocked[e] = 1;
      out.blocked.push_back(b);
    }
    return ok;
  };
  if (!lazy) {
    for (int k = 0; k + 1 < graph.num_layers(); ++k) {
      for (int j = 0; j < graph.layer_size(k); ++j) {
        for (int m = 0; m < graph.layer_size(k + 1); ++m) {
          const std::size_t a = static_cast<std::size_t>(graph.layer_begin[k] + j);
          const std::size_t b = static_cast<std::size_t>(graph.layer_begin[k + 1] + m);
          if (!mask.node_blocked[a] && !mask.node_blocked[b]) check(k, j, m);
        }
      }
    }
    out.path = min_path(graph, metric, fixed_start, &mask);
    return out;
  }
  // Lazy: solve, check the path's unknown edges, re-solve on a failure.
  for (;;) {
    out.path = min_path(graph, metric, fixed_start, &mask);
    if (!out.path.found) return out;
    bool all_free = true;
    for (int k = 0; k + 1 < graph.num_layers(); ++k) {
      if (!check(k, out.path.sequence[static_cast<std::size_t>(k)], out.path.sequence[static_cast<std::size_t>(k + 1)])) {
        all_free = false;
        break;
      }
    }
    if (all_free) return out;
  }
}

Plan plan_cell(const Cell& cell, FeasibilityChecker* checker) {
  Plan plan;
  Stopwatch total;
  const PlannerOptions& opt = cell.planner;
  const bool insertion = std::isfinite(opt.max_deviation) || std::isfinite(opt.max_orientation_deviation);
  plan.collision.checked = checker != nullptr;
  plan.collision.clearance = opt.clearance;
  double ms_elmo = 0, ms_graph = 0, ms_minpath = 0, ms_timing = 0, ms_trajectory = 0;

  Stopwatch t_elmo;
  plan.points = elmo(cell);
  const std::vector<bool> rotary = rotary_coordinates(cell);
  for (SupportPointResult& p : plan.points) check_nodes(p, checker, plan.collision.node_checks, rotary);
  ms_elmo += t_elmo.ms();

  for (const SupportPointResult& p : plan.points) {
    if (p.diagnosis) {
      plan.status = PlanStatus::kUnreachable;
      plan.diagnosis.push_back("support point " + p.point.label + " (lambda = " + std::to_string(p.point.lambda) +
                               ") is unreachable: " + p.diagnosis->message);
    }
  }
  if (plan.status != PlanStatus::kSuccess) {
    plan.timings.push_back({"elmo", ms_elmo});
    plan.timings.push_back({"total", total.ms()});
    return plan;
  }
  const EdgeMetric metric = make_edge_metric(opt.metric, opt.velocity_limits, opt.energy_coefficients);

  // Inserts a support point at the λ midpoint between points k and k+1.
  double ms_insertion = 0;
  ContactReport closest;  // of the timed motion, from its continuous check
  double closest_time = 0;
  auto insert_between = [&](int k) {
    Stopwatch t_insert;
    const SupportPoint& a = plan.points[static_cast<std::size_t>(k)].point;
    const SupportPoint& b = plan.points[static_cast<std::size_t>(k + 1)].point;
    SupportPoint mid;
    mid.lambda = 0.5 * (a.lambda + b.lambda);
    mid.target = curve_target(cell, a, b, 0.5);
    if ((a.proposed || b.proposed) && a.trace_q && b.trace_q) {
      mid.trace_q = 0.5 * (*a.trace_q + *b.trace_q);
      Pose X = Pose::Identity();
      X.translation() = mid.target.p_WT;
      if (mid.target.R_WT) X.linear() = *mid.target.R_WT;
      mid.point = task_point_of(cell.coordinates, cell.orientation, X);
      mid.proposed = true;  // on the proposed trace
    } else {
      mid.point = interpolate(a.point, b.point, 0.5);
    }
    mid.inserted = true;
    mid.label = "I" + std::to_string(++plan.insertions);
    std::vector<Eigen::VectorXd> seeds;  // continuation from both neighbours
    for (int n : {k, k + 1}) {
      for (const Configuration& c : plan.points[static_cast<std::size_t>(n)].ik.configurations) seeds.push_back(c.q);
    }
    SupportPointResult r = solve_point(cell, mid, seeds, 1000000u + static_cast<std::uint64_t>(plan.insertions));
    check_nodes(r, checker, plan.collision.node_checks, rotary);
    plan.points.insert(plan.points.begin() + k + 1, std::move(r));
    ms_insertion += t_insert.ms();
  };
  auto fail_insertion = [&](const std::string& why) {
    plan.status = PlanStatus::kNoSequence;
    plan.diagnosis.push_back(why);
  };

  GraphMask mask;
  std::vector<std::uint8_t> edge_state;
  // The cached continuous check of one elementary motion of the current graph.
  auto edge_free = [&](int k, int j, int m) {
    const std::size_t e = mask.edge_index(plan.graph, k, j, m);
    if (edge_state[e] == 0) {
      bool ok = false;
      BlockedEdge b = check_edge(plan.graph, k, j, m, *checker, ok);
      ++plan.collision.edge_checks;
      edge_state[e] = ok ? 1 : 2;
      if (!ok) {
        mask.edge_blocked[e] = 1;
        plan.collision.blocked_edges.push_back(b);
      }
    }
    return edge_state[e] == 1;
  };
  for (int round = 0;; ++round) {
    // The unreachable-point case of an inserted point: C itself leaves the workspace.
    for (const SupportPointResult& p : plan.points) {
      if (p.diagnosis && plan.status == PlanStatus::kSuccess) {
        plan.status = PlanStatus::kUnreachable;
        plan.diagnosis.push_back("inserted support point " + p.point.label + " (lambda = " + std::to_string(p.point.lambda) +
                                 ") is unreachable: " + p.diagnosis->message);
      }
    }
    if (plan.status != PlanStatus::kSuccess) break;

    Stopwatch t_graph;
    plan.graph = graph_of(plan.points, cell.group.dof());
    mask = GraphMask(plan.graph);
    edge_state.assign(mask.num_edges(), 0);
    plan.collision.infeasible_nodes = 0;
    for (int k = 0; k < plan.graph.num_layers(); ++k) {
      const auto& contacts = plan.points[static_cast<std::size_t>(k)].contacts;
      for (std::size_t j = 0; j < contacts.size(); ++j) {
        if (contacts[j].collision) {
          mask.node_blocked[static_cast<std::size_t>(plan.graph.layer_begin[k]) + j] = 1;
          ++plan.collision.infeasible_nodes;
        }
      }
    }
    plan.collision.edges_in_graph = static_cast<long long>(mask.num_edges());
    ms_graph += t_graph.ms();

    Stopwatch t_minpath;
    plan.start_index.reset();
    if (cell.start) plan.start_index = nearest(plan.points.front().ik.configurations, *cell.start);
    if (checker) {
      FeasiblePathResult fr = feasible_min_path(plan.graph, metric, plan.start_index, mask, edge_state, *checker, opt.lazy_edges);
      plan.minpath = fr.path;
      plan.collision.edge_checks += fr.edge_checks;
      plan.collision.blocked_edges = std::move(fr.blocked);
    } else {
      plan.minpath = min_path(plan.graph, metric, plan.start_index);
    }
    ms_minpath += t_minpath.ms();

    if (!plan.minpath.found) {
      // A stretch whose every motion (between free nodes) collides: insert there.
      int blocked_stretch = -1;
      if (checker) {
        for (int k = 0; k + 1 < plan.graph.num_layers() && blocked_stretch < 0; ++k) {
          bool any_free = false, any_pair = false;
          for (int j = 0; j < plan.graph.layer_size(k) && !any_free; ++j) {
            for (int m = 0; m < plan.graph.layer_size(k + 1) && !any_free; ++m) {
              if (mask.node_blocked[static_cast<std::size_t>(plan.graph.layer_begin[k] + j)] ||
                  mask.node_blocked[static_cast<std::size_t>(plan.graph.layer_begin[k + 1] + m)]) continue;
              any_pair = true;
              any_free = edge_free(k, j, m);
            }
          }
          if (any_pair && !any_free) blocked_stretch = k;
        }
      }
      if (insertion && blocked_stretch >= 0 && plan.insertions < opt.max_insertions) {
        insert_between(blocked_stretch);
        continue;
      }
      // Diagnosis: points with every configuration in collision, blocked stretches.
      plan.status = PlanStatus::kNoSequence;
      for (const SupportPointResult& p : plan.points) {
        bool all = !p.contacts.empty();
        for (const ContactReport& c : p.contacts) all = all && c.collision;
        if (all) {
          plan.diagnosis.push_back("support point " + p.point.label + ": every configuration collides, e.g. " +
                                   describe_contact(p.contacts.front()));
        }
      }
      for (const BlockedEdge& b : plan.collision.blocked_edges) {
        std::ostringstream o;
        o.precision(3);
        o << "elementary motion " << plan.points[static_cast<std::size_t>(b.k)].point.label << " configuration " << b.j + 1
          << " -> " << plan.points[static_cast<std::size_t>(b.k + 1)].point.label << " configuration " << b.m + 1
          << " collides at s = " << b.s << ": " << describe_contact(b.contact);
        plan.diagnosis.push_back(o.str());
      }
      plan.diagnosis.push_back(checker ? "no collision-free configuration sequence connects the support points"
                                       : "no configuration sequence connects the support points");
      break;
    }

    // Candidates: the k best feasible sequences (timed) or MINPATH's, and the pure ones.
    Stopwatch t_timing;
    std::vector<std::pair<std::vector<int>, std::string>> seqs;
    auto feasible_sequence = [&](const std::vector<int>& seq) {
      for (int k = 0; k < plan.graph.num_layers(); ++k) {
        if (mask.node_blocked[static_cast<std::size_t>(plan.graph.layer_begin[k] + seq[static_cast<std::size_t>(k)])]) return false;
      }
      if (!checker) return true;
      for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
        if (!edge_free(k, seq[static_cast<std::size_t>(k)], seq[static_cast<std::size_t>(k + 1)])) return false;
      }
      return true;
    };
    seqs.emplace_back(plan.minpath.sequence, opt.selection == Selection::kTimed ? "k-best #1" : "minpath");
    // Candidates are timed in order; one whose (3.1) time — a lower bound of its SOTOS
    // duration — is not below the best duration so far cannot win and is skipped
    // before any collision check of its edges.
    auto lower_bound = [&](const std::vector<int>& seq) {
      std::vector<Eigen::VectorXd> q;
      for (std::size_t k = 0; k < seq.size(); ++k) q.push_back(config_vector(plan.graph, static_cast<int>(k), seq[k]));
      return initial_time_scale(q, opt.velocity_limits).back();
    };
    std::vector<std::pair<std::vector<int>, std::string>> ranked;
    if (opt.selection == Selection::kTimed) {
      int rank = 1;
      for (RankedPath& p : k_best_paths(plan.graph, metric, plan.start_index, opt.candidates, &mask)) {
        if (rank++ == 1 && p.sequence == plan.minpath.sequence) continue;
        ranked.emplace_back(std::move(p.sequence), "k-best #" + std::to_string(rank - 1));
      }
    }
    int pruned = 0;
    // The pure configuration sequences (configuration j at every point), the paper's
    // comparison, are always timed.
    // Only where every point has the same few configurations does "configuration j
    // throughout" name one arm branch (the paper's case); else there are none.
    int min_layer = plan.graph.layer_size(0);
    for (int k = 0; k < plan.graph.num_layers(); ++k) {
      if (plan.graph.layer_size(k) != plan.graph.layer_size(0)) min_layer = 0;
    }
    if (min_layer > 8) min_layer = 0;
    for (int j = 0; j < min_layer; ++j) {
      std::vector<int> pure(static_cast<std::size_t>(plan.graph.num_layers()), j);
      if (pure == plan.minpath.sequence) continue;
      // One that violates the fixed start is timed for the comparison but never chosen,
      // so its edges are not collision-checked (reported as such).
      const bool violates_start = plan.start_index && j != *plan.start_index;
      if (violates_start || feasible_sequence(pure)) {
        seqs.emplace_back(std::move(pure), "pure configuration " + std::to_string(j + 1) +
                                               (violates_start && checker ? " (edges not collision-checked)" : ""));
      }
      for (auto it = ranked.begin(); it != ranked.end(); ++it) {
        if (it->first == seqs.back().first) {
          ranked.erase(it);
          break;
        }
      }
    }
    // Deviation of the planned motion from C: insert points where it is too large.
    if (insertion) {
      std::vector<int> violating;
      const std::vector<int>& seq = plan.minpath.sequence;
      for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
        const Eigen::VectorXd qa = config_vector(plan.graph, k, seq[static_cast<std::size_t>(k)]);
        const Eigen::VectorXd qb = config_vector(plan.graph, k + 1, seq[static_cast<std::size_t>(k + 1)]);
        const DeviationReport d = deviation_from_curve(
            cell, plan.points[static_cast<std::size_t>(k)].point, plan.points[static_cast<std::size_t>(k + 1)].point,
            [&](double s) -> Eigen::VectorXd { return qa + s * (qb - qa); }, 16);
        if (d.position > opt.max_deviation || d.orientation > opt.max_orientation_deviation) violating.push_back(k);
      }
      if (!violating.empty()) {
        if (plan.insertions + static_cast<int>(violating.size()) > opt.max_insertions) {
          std::ostringstream o;
          o << "the motion still deviates from C by more than planner.max_deviation after " << plan.insertions
            << " inserted support points (planner.max_insertions = " << opt.max_insertions << "), between "
            << plan.points[static_cast<std::size_t>(violating.front())].point.label << " and "
            << plan.points[static_cast<std::size_t>(violating.front() + 1)].point.label;
          fail_insertion(o.str());
          break;
        }
        for (auto it = violating.rbegin(); it != violating.rend(); ++it) insert_between(*it);
        ms_timing += t_timing.ms();
        continue;
      }
    }

    plan.candidates.clear();
    std::vector<TimeScalingResult> timings;
    double best_duration = HUGE_VAL;
    auto evaluate = [&](const std::vector<int>& seq, const std::string& kind) {
      CandidateTiming c;
      c.sequence = seq;
      c.kind = kind;
      c.path_cost = path_cost(plan.graph, metric, seq);
      c.respects_start = !plan.start_index || seq.front() == *plan.start_index;
      timings.push_back(time_scale_sequence(cell, plan.graph, seq));
      c.time_scale_duration = timings.back().initial_time_scale.back();
      c.duration = timings.back().trajectory.duration();
      c.stretch_iterations = timings.back().stretch_iterations;
      if (c.respects_start) best_duration = std::min(best_duration, c.duration);
      plan.candidates.push_back(std::move(c));
    };
    for (const auto& [seq, kind] : seqs) evaluate(seq, kind);
    for (const auto& [seq, kind] : ranked) {
      if (lower_bound(seq) >= best_duration) {
        ++pruned;
        continue;
      }
      // Time it first: only a candidate faster than the best so far can be chosen, so
      // only then are its edges collision-checked (a slower one is reported unchecked).
      const TimeScalingResult ts = time_scale_sequence(cell, plan.graph, seq);
      if (ts.trajectory.duration() >= best_duration) {
        evaluate(seq, kind + (checker ? " (slower; edges not collision-checked)" : ""));
        continue;
      }
      if (!feasible_sequence(seq)) continue;
      evaluate(seq, kind);
    }
    plan.candidates_pruned = pruned;
    int chosen = 0;
    if (opt.selection == Selection::kTimed) {
      for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
        const CandidateTiming& c = plan.candidates[i];
        if (c.respects_start && c.duration < plan.candidates[static_cast<std::size_t>(chosen)].duration) chosen = static_cast<int>(i);
      }
    }
    plan.chosen_candidate = chosen;
    const double T = plan.candidates[static_cast<std::size_t>(chosen)].duration;
    for (CandidateTiming& c : plan.candidates) c.gain = T > 0 ? (c.duration - T) / T : 0.0;
    plan.path.found = true;
    plan.path.sequence = plan.candidates[static_cast<std::size_t>(chosen)].sequence;
    plan.path.cost = plan.candidates[static_cast<std::size_t>(chosen)].path_cost;
    plan.timing = std::move(timings[static_cast<std::size_t>(chosen)]);
    ms_timing += t_timing.ms();

    // The timed motion is a spline, not the joint-space line: check it too.
    Stopwatch t_trajectory;
    plan.deviation.clear();
    for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
      const Eigen::VectorXd qa = config_vector(plan.graph, k, plan.path.sequence[static_cast<std::size_t>(k)]);
      const Eigen::VectorXd qb = config_vector(plan.graph, k + 1, plan.path.sequence[static_cast<std::size_t>(k + 1)]);
      plan.deviation.push_back(deviation_from_curve(
          cell, plan.points[static_cast<std::size_t>(k)].point, plan.points[static_cast<std::size_t>(k + 1)].point,
          [&](double s) -> Eigen::VectorXd { return qa + s * (qb - qa); }, 16));
    }
    int bad_piece = -1;
    std::string why;
    closest = ContactReport{};
    plan.trajectory_deviation = DeviationReport{};
    const Trajectory& tr = plan.timing->trajectory;
    const auto& knot_t = plan.timing->knot_of_support_point;
    for (int k = 0; k + 1 < static_cast<int>(knot_t.size()) && bad_piece < 0; ++k) {
      const double t0 = knot_t[static_cast<std::size_t>(k)], t1 = knot_t[static_cast<std::size_t>(k + 1)];
      if (t1 <= t0) continue;  // merged knots
      Eigen::VectorXd q, qd, qdd;
      auto q_of_s = [&](double s) -> Eigen::VectorXd {
        tr.evaluate(t0 + s * (t1 - t0), q, qd, qdd);
        return q;
      };
      const DeviationReport d = deviation_from_curve(cell, plan.points[static_cast<std::size_t>(k)].point,
                                                     plan.points[static_cast<std::size_t>(k + 1)].point, q_of_s, 32);
      plan.trajectory_deviation.position = std::max(plan.trajectory_deviation.position, d.position);
      plan.trajectory_deviation.orientation = std::max(plan.trajectory_deviation.orientation, d.orientation);
      if (d.position > opt.max_deviation || d.orientation > opt.max_orientation_deviation) {
        bad_piece = k;
        why = "deviation";
        break;
      }
      if (checker) {
        // |dq_a/ds| ≤ (t1 − t0)·max|q̇_a| over the pieces between the two knots.
        Eigen::VectorXd speed = Eigen::VectorXd::Zero(cell.group.dof());
        for (int piece = 0; piece < tr.num_pieces(); ++piece) {
          const double a0 = tr.t[static_cast<std::size_t>(piece)], a1 = tr.t[static_cast<std::size_t>(piece + 1)];
          if (a1 <= t0 || a0 >= t1) continue;
          for (int a = 0; a < cell.group.dof(); ++a) {
            speed[a] = std::max(speed[a], max_abs_derivative(tr.coeffs(piece, a), a1 - a0, 1));
          }
        }
        speed *= (t1 - t0) * (1 + 1e-9);
        const MotionReport r = checker->check_path(q_of_s, speed);
        ++plan.collision.path_checks;
        if (r.contact.distance < closest.distance) {
          closest = r.contact;
          closest_time = t0 + r.s_closest * (t1 - t0);
        }
        if (!r.feasible) {
          bad_piece = k;
          why = "collision: " + describe_contact(r.contact);
        }
      }
    }
    ms_trajectory += t_trajectory.ms();
    if (bad_piece >= 0) {
      if (plan.insertions < opt.max_insertions && (insertion || checker)) {
        insert_between(bad_piece);
        continue;
      }
      fail_insertion("the timed motion between " + plan.points[static_cast<std::size_t>(bad_piece)].point.label + " and " +
                     plan.points[static_cast<std::size_t>(bad_piece + 1)].point.label + " fails its check (" + why +
                     ") and no more support points may be inserted");
      break;
    }
    break;
  }
  plan.edge_state = edge_state;
  plan.timings.push_back({"elmo", ms_elmo});
  plan.timings.push_back({"insertion", ms_insertion});
  plan.timings.push_back({"graph", ms_graph});
  plan.timings.push_back({"minpath", ms_minpath});
  plan.timings.push_back({"time_scaling", ms_timing});
  plan.timings.push_back({"trajectory_check", ms_trajectory});
  if (plan.status != PlanStatus::kSuccess) {
    plan.path = MinPathResult{};
    plan.timing.reset();
    plan.timings.push_back({"total", total.ms()});
    return plan;
  }

  for (const std::string& note : plan.timing->notes) plan.warnings.push_back(note);
  for (int a = 0; a < cell.group.dof(); ++a) {
    const double ratio = plan.timing->max_velocity[a] / cell.planner.velocity_limits[a];
    if (ratio > 1 + 1e-9) {
      std::ostringstream msg;
      msg << "the delivered trajectory exceeds v_max of " << cell.group.joint_names[static_cast<std::size_t>(a)]
          << " by " << 100 * (ratio - 1) << " %"
          << (cell.planner.timing.check_quintic ? "" : " (timing mode 'paper' checks only the cubic spline)");
      plan.warnings.push_back(msg.str());
    }
  }
  if (plan.timing->rescaled) {
    plan.warnings.push_back("SOTOS reached its iteration cap; a uniform rescale met the limits");
  }
  if (plan.insertions > 0) {
    plan.warnings.push_back(std::to_string(plan.insertions) + " support point(s) inserted");
  }

  Stopwatch t_dyn;
  trajectory_dynamics(cell, *plan.timing, plan.samples, plan.dynamics);
  for (const TorqueExceedance& e : plan.dynamics.exceedances) {
    std::ostringstream msg;
    msg << "drive torque of " << cell.group.joint_names[static_cast<std::size_t>(e.joint)] << " reaches "
        << e.torque << " N·m at t = " << e.time << " s, above its effort limit " << e.limit << " N·m by "
        << 100.0 * (std::abs(e.torque) / e.limit - 1.0) << " %";
    plan.warnings.push_back(msg.str());
  }
  plan.timings.push_back({"dynamics", t_dyn.ms()});

  if (checker) {
    // The minimum clearance: the closest approach the continuous check measured (it
    // measures densely where bodies are close), and the exact distances at the knots.
    Stopwatch t_clear;
    plan.collision.min_clearance = closest;
    plan.collision.min_clearance_time = closest_time;
    for (std::size_t k = 0; k < plan.timing->knot_of_support_point.size(); ++k) {
      const ContactReport c = checker->proximity(config_vector(plan.graph, static_cast<int>(k), plan.path.sequence[k]));
      if (c.distance < plan.collision.min_clearance.distance) {
        plan.collision.min_clearance = c;
        plan.collision.min_clearance_time = plan.timing->knot_of_support_point[k];
      }
    }
    plan.collision.min_clearance.collision = plan.collision.min_clearance.distance <= opt.clearance + 1e-5;
    plan.timings.push_back({"clearance", t_clear.ms()});
  }
  plan.timings.push_back({"total", total.ms()});
  return plan;
}

}  // namespace cellplan
