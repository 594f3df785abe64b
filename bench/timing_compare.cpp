// Timing side by side: cellplan's time-optimal parameterisation (topp), the paper's SOTOS,
// and — when built with CELLPLAN_PEERS_PREFIX pointing at their installs — TOPP-RA (C++),
// TOTG (Kunz & Stilman) and Ruckig, on the same inputs in one run:
//   paper_v        the paper's planned path (configuration 1, 11 points), v_max = 1 rad/s
//   paper_va       the same with a_max = 2 rad/s²
//   kr6_vat        the KR 6 machine-tending plan's configurations, v, a and the URDF's
//                  effort limits
//   kr6_heavy_vat  the same path with every link 2.2× heavier (torque limits active)
// Per method: the duration T, the compute time (thread CPU time, median over rounds with
// the order of the methods rotated), and the largest ratio of |q̇|, |q̈| and |τ| to the
// limits on dense samples of the method's own output (100 per grid interval or 20 000).
// Then the scaling of topp with the number of support points. Prints JSON.
//
//   timing_compare [--rounds N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cellplan/candidates.h"
#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/dynamics.h"
#include "cellplan/json.h"
#include "cellplan/planner.h"
#include "cellplan/random.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "cellplan/time_optimal.h"
#include "cellplan/time_scaling.h"

#ifdef CELLPLAN_WITH_PEERS
#include <Path.h>
#include <Trajectory.h>
#include <ruckig/ruckig.hpp>
#include <toppra/algorithm/toppra.hpp>
#include <toppra/constraint/joint_torque.hpp>
#include <toppra/constraint/linear_joint_acceleration.hpp>
#include <toppra/constraint/linear_joint_velocity.hpp>
#include <toppra/geometric_path/piecewise_poly_path.hpp>
#include <toppra/parametrizer/const_accel.hpp>
#endif

using namespace cellplan;

namespace {

double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// One timing problem: configurations through which to move, and the limits.
struct Case {
  std::string name;
  std::vector<Eigen::VectorXd> q;
  PathLimits limits;
  const RobotModel* model = nullptr;  // for torques
  const PlanningGroup* group = nullptr;
};

/// What a method delivered: its duration and a way to sample q, q̇, q̈ at t.
struct Outcome {
  bool ok = false;
  std::string note;
  double duration = 0;
  std::function<void(double, Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&)> sample;
  int samples = 20000;
};

/// The largest |q̇|/v, |q̈|/a, |τ|/M over dense samples of an outcome.
Json violations(const Case& c, const Outcome& o) {
  const int n = static_cast<int>(c.q.front().size());
  double rv = 0, ra = 0, rt = 0;
  Eigen::VectorXd q, qd, qdd;
  std::optional<RneaData> data;
  if (c.limits.drive_moment) data.emplace(*c.model);
  for (int i = 0; i <= o.samples; ++i) {
    o.sample(o.duration * i / o.samples, q, qd, qdd);
    rv = std::max(rv, qd.cwiseAbs().cwiseQuotient(c.limits.velocity).maxCoeff());
    if (c.limits.acceleration) ra = std::max(ra, qdd.cwiseAbs().cwiseQuotient(*c.limits.acceleration).maxCoeff());
    if (data) {
      Eigen::VectorXd Qd = Eigen::VectorXd::Zero(c.model->dof), Qdd = Qd;
      for (int a = 0; a < n; ++a) {
        Qd[c.group->q_indices[static_cast<std::size_t>(a)]] = qd[a];
        Qdd[c.group->q_indices[static_cast<std::size_t>(a)]] = qdd[a];
      }
      const Eigen::VectorXd& tau = inverse_dynamics_rnea(*c.model, c.group->to_full(q), Qd, Qdd, c.limits.gravity, *data);
      for (int a = 0; a < n; ++a) rt = std::max(rt, std::abs(tau[c.group->q_indices[static_cast<std::size_t>(a)]]) / (*c.limits.drive_moment)[a]);
    }
  }
  double rj = 0;  // jerk from differences of q̈ (1e-4 s apart), when limited
  if (c.limits.jerk) {
    Eigen::VectorXd a0, a1;
    for (int i = 0; i < o.samples; ++i) {
      const double t = o.duration * (i + 0.5) / o.samples, h = 1e-4;
      o.sample(std::max(0.0, t - h), q, qd, a0);
      o.sample(std::min(o.duration, t + h), q, qd, a1);
      rj = std::max(rj, ((a1 - a0) / (2 * h)).cwiseAbs().cwiseQuotient(*c.limits.jerk).maxCoeff());
    }
  }
  Json j = Json::object();
  j["velocity_ratio"] = rv;
  j["jerk_ratio_finite_difference"] = c.limits.jerk ? Json(rj) : Json();
  j["acceleration_ratio"] = c.limits.acceleration ? Json(ra) : Json();
  j["torque_ratio"] = c.limits.drive_moment ? Json(rt) : Json();
  return j;
}

Outcome from_trajectory(const cellplan::Trajectory& tr) {
  Outcome o;
  o.ok = true;
  o.duration = tr.duration();
  o.samples = std::max(20000, 100 * tr.num_pieces());
  o.sample = [tr](double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) { tr.evaluate(t, q, qd, qdd); };
  return o;
}

using Method = std::function<Outcome(const Case&)>;

Outcome run_topp(const Case& c) {
  const JointPathResult jp = make_joint_path(c.q, c.limits.velocity, c.group->limits.lower(), c.group->limits.upper());
  const ToppResult r = time_optimal_parameterization(jp.path, c.limits);
  Outcome o = from_trajectory(r.trajectory);
  o.ok = r.ok;
  o.note = r.ok ? "" : r.message;
  return o;
}

/// topp as the timed selection calls it for each candidate: the duration only.
Outcome run_topp_ranking(const Case& c) {
  const JointPathResult jp = make_joint_path(c.q, c.limits.velocity, c.group->limits.lower(), c.group->limits.upper());
  ToppOptions opt;
  opt.trajectory = false;
  opt.phase_plane = false;
  PathLimits lim = c.limits;
  lim.jerk.reset();  // candidates are ranked by their jerk-free optimum
  const ToppResult r = time_optimal_parameterization(jp.path, lim, opt);
  Outcome o;
  o.ok = r.ok;
  o.duration = r.duration;
  o.note = "duration only (no trajectory, no dense check)";
  return o;
}

Outcome run_sotos(const Case& c) {
  TimingOptions opt;
  opt.method = TimingOptions::Method::kSotos;
  opt.acceleration_limits = c.limits.acceleration;
  const TimeScalingResult r = time_scale(c.q, c.limits.velocity, opt);
  Outcome o = from_trajectory(r.trajectory);
  o.note = c.limits.drive_moment ? "no torque limits in SOTOS" : "";
  return o;
}

#ifdef CELLPLAN_WITH_PEERS
/// Our RNEA as TOPP-RA's inverse dynamics (joint torque constraint).
class RneaTorque : public toppra::constraint::JointTorque {
 public:
  RneaTorque(const Case& c)
      : JointTorque(-*c.limits.drive_moment, *c.limits.drive_moment, Eigen::VectorXd::Zero(c.q.front().size())),
        c_(c), data_(*c.model) {}
  void computeInverseDynamics(const toppra::Vector& q, const toppra::Vector& v, const toppra::Vector& a,
                              toppra::Vector& tau) override {
    const int n = static_cast<int>(q.size());
    Eigen::VectorXd Qd = Eigen::VectorXd::Zero(c_.model->dof), Qdd = Qd;
    for (int i = 0; i < n; ++i) {
      Qd[c_.group->q_indices[static_cast<std::size_t>(i)]] = v[i];
      Qdd[c_.group->q_indices[static_cast<std::size_t>(i)]] = a[i];
    }
    const Eigen::VectorXd& full = inverse_dynamics_rnea(*c_.model, c_.group->to_full(q), Qd, Qdd, c_.limits.gravity, data_);
    tau.resize(n);
    for (int i = 0; i < n; ++i) tau[i] = full[c_.group->q_indices[static_cast<std::size_t>(i)]];
  }

 private:
  const Case& c_;
  RneaData data_;
};

/// TOPP-RA on a cubic spline through the configurations: `uniform` knots (as a user
/// calls it) or our geometric path (the same geometry as topp).
Outcome run_toppra(const Case& c, bool our_path, int grid) {
  const int n = static_cast<int>(c.q.front().size());
  if (c.limits.jerk) {
    Outcome o;
    o.note = "TOPP-RA has no jerk limits";
    return o;
  }
  toppra::PiecewisePolyPath pp;
  if (our_path) {
    const JointPathResult jp = make_joint_path(c.q, c.limits.velocity, c.group->limits.lower(), c.group->limits.upper());
    toppra::Matrices coeffs;
    for (int k = 0; k < jp.path.num_pieces(); ++k) {
      toppra::Matrix m(4, n);
      for (int a = 0; a < n; ++a) {
        const double* cf = jp.path.coeffs(k, a);
        for (int i = 0; i < 4; ++i) m(3 - i, a) = cf[i];
      }
      coeffs.push_back(m);
    }
    pp = toppra::PiecewisePolyPath(coeffs, jp.path.s);
  } else {
    toppra::Vectors pos(c.q.begin(), c.q.end());
    const toppra::Vector times = toppra::Vector::LinSpaced(static_cast<int>(c.q.size()), 0, 1);
    pp = toppra::PiecewisePolyPath::CubicSpline(pos, times, {toppra::BoundaryCond("natural"), toppra::BoundaryCond("natural")});
  }
  auto path = std::make_shared<toppra::PiecewisePolyPath>(pp);
  toppra::LinearConstraintPtrs cons;
  auto vel = std::make_shared<toppra::constraint::LinearJointVelocity>(-c.limits.velocity, c.limits.velocity);
  vel->discretizationType(toppra::DiscretizationType::Interpolation);
  cons.push_back(vel);
  if (c.limits.acceleration) {
    auto acc = std::make_shared<toppra::constraint::LinearJointAcceleration>(-*c.limits.acceleration, *c.limits.acceleration);
    acc->discretizationType(toppra::DiscretizationType::Interpolation);
    cons.push_back(acc);
  }
  if (c.limits.drive_moment) {
    auto tq = std::make_shared<RneaTorque>(c);
    tq->discretizationType(toppra::DiscretizationType::Collocation);
    cons.push_back(tq);
  }
  toppra::algorithm::TOPPRA algo(cons, path);
  algo.setN(grid);
  Outcome o;
  if (algo.computePathParametrization(0, 0) != toppra::ReturnCode::OK) {
    o.note = "TOPP-RA failed";
    return o;
  }
  const toppra::ParametrizationData& d = algo.getParameterizationData();
  auto param = std::make_shared<toppra::parametrizer::ConstAccel>(path, d.gridpoints, d.parametrization);
  const toppra::Bound I = param->pathInterval();
  o.ok = true;
  o.duration = I[1] - I[0];
  o.samples = std::max(20000, 100 * grid);
  o.sample = [param, I](double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
    toppra::Vector tt(1);
    tt[0] = std::min(I[0] + t, I[1]);
    q = param->eval(tt, 0)[0];
    qd = param->eval(tt, 1)[0];
    qdd = param->eval(tt, 2)[0];
  };
  return o;
}

/// TOTG on straight segments blended within max_deviation (rad) of the configurations.
Outcome run_totg(const Case& c, double max_deviation) {
  Outcome o;
  if (!c.limits.acceleration || c.limits.jerk) {
    o.note = c.limits.jerk ? "TOTG has no jerk limits" : "TOTG needs acceleration limits";
    return o;
  }
  std::list<Eigen::VectorXd> wp(c.q.begin(), c.q.end());
  auto traj = std::make_shared<::Trajectory>(Path(wp, max_deviation), c.limits.velocity, *c.limits.acceleration);
  if (!traj->isValid()) {
    o.note = "TOTG failed";
    return o;
  }
  o.ok = true;
  o.duration = traj->getDuration();
  o.note = "passes within " + std::to_string(max_deviation) + " rad of the configurations (blends)";
  o.sample = [traj](double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
    q = traj->getPosition(t);
    qd = traj->getVelocity(t);
    const double h = 1e-5;  // TOTG gives no accelerations: central difference
    qdd = (traj->getVelocity(std::min(t + h, traj->getDuration())) - traj->getVelocity(std::max(t - h, 0.0))) / (2 * h);
  };
  return o;
}

/// Ruckig, rest to rest between consecutive configurations (a controller's PTP blocks),
/// with the given jerk limits (infinite: second order).
Outcome run_ruckig(const Case& c, double jerk) {
  const int n = static_cast<int>(c.q.front().size());
  Outcome o;
  if (!c.limits.acceleration) {
    o.note = "Ruckig needs acceleration limits";
    return o;
  }
  ruckig::Ruckig<ruckig::DynamicDOFs> otg(static_cast<std::size_t>(n));
  auto segments = std::make_shared<std::vector<ruckig::Trajectory<ruckig::DynamicDOFs>>>();
  ruckig::InputParameter<ruckig::DynamicDOFs> in(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k + 1 < c.q.size(); ++k) {
    for (int a = 0; a < n; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      in.current_position[aa] = c.q[k][a];
      in.current_velocity[aa] = in.current_acceleration[aa] = 0;
      in.target_position[aa] = c.q[k + 1][a];
      in.target_velocity[aa] = in.target_acceleration[aa] = 0;
      in.max_velocity[aa] = c.limits.velocity[a];
      in.max_acceleration[aa] = (*c.limits.acceleration)[a];
      in.max_jerk[aa] = c.limits.jerk ? (*c.limits.jerk)[a] : jerk;
    }
    ruckig::Trajectory<ruckig::DynamicDOFs> tr(static_cast<std::size_t>(n));
    if (otg.calculate(in, tr) < 0) {
      o.note = "Ruckig failed";
      return o;
    }
    segments->push_back(tr);
    o.duration += tr.get_duration();
  }
  o.ok = true;
  o.note = "stops at every configuration";
  o.sample = [segments, n](double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
    std::vector<double> p(static_cast<std::size_t>(n)), v(p.size()), a(p.size());
    for (const auto& s : *segments) {
      if (t <= s.get_duration() || &s == &segments->back()) {
        s.at_time(std::min(t, s.get_duration()), p, v, a);
        break;
      }
      t -= s.get_duration();
    }
    q = Eigen::Map<Eigen::VectorXd>(p.data(), n);
    qd = Eigen::Map<Eigen::VectorXd>(v.data(), n);
    qdd = Eigen::Map<Eigen::VectorXd>(a.data(), n);
  };
  return o;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  int rounds = 15;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--rounds") rounds = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string src = CELLPLAN_SOURCE_DIR;
  // The paper's planned path.
  const Cell paper = load_cell(src + "/cells/paper_pick_place.yaml");
  const Plan pp = plan_cell(paper);
  // The KR 6 pick and place (one job of the machine-tending cell; OMPL proposes the curve).
  Cell kr6 = load_cell(src + "/cells/kr6_pick_place.yaml");
  kr6.planner.proposal.count = 1;  // the configurations docs/timing.md was measured on (one OMPL proposal)
  const CollisionScene scene(kr6);
  CollisionChecker checker(scene);
  const Plan kp = plan_task(kr6, &checker);
  if (pp.status != PlanStatus::kSuccess || kp.status != PlanStatus::kSuccess) {
    std::fprintf(stderr, "timing_compare: a reference plan failed\n");
    return 1;
  }
  RobotModel heavy = kr6.robot;
  for (Link& l : heavy.links) {
    l.inertial.mass *= 2.2;
    l.inertial.I_Com_L *= 2.2;
  }

  std::vector<Case> cases;
  {
    Case c{"paper_v", sequence_configurations(pp.graph, pp.path.sequence), {}, &paper.robot, &paper.group};
    c.limits.velocity = paper.planner.velocity_limits;
    cases.push_back(c);
    c.name = "paper_va";
    c.limits.acceleration = Eigen::VectorXd::Constant(4, 2.0);
    cases.push_back(c);
    c.name = "paper_vaj";
    c.limits.jerk = Eigen::VectorXd::Constant(4, 20.0);
    cases.push_back(c);
  }
  for (const RobotModel* m : {static_cast<const RobotModel*>(&kr6.robot), static_cast<const RobotModel*>(&heavy)}) {
    Case c{m == &kr6.robot ? "kr6_vat" : "kr6_heavy_vat", sequence_configurations(kp.graph, kp.path.sequence), {}, m, &kr6.group};
    c.limits.velocity = kr6.planner.velocity_limits;
    c.limits.acceleration = kr6.planner.timing.acceleration_limits;
    c.limits.drive_moment = kr6.group.limits.effort();
    c.limits.model = m;
    c.limits.group = &kr6.group;
    cases.push_back(c);
  }

  std::vector<std::pair<std::string, Method>> methods{
      {"cellplan_topp", run_topp}, {"cellplan_topp_ranking", run_topp_ranking}, {"cellplan_sotos", run_sotos}};
#ifdef CELLPLAN_WITH_PEERS
  methods.push_back({"toppra_uniform_knots_N1000", [](const Case& c) { return run_toppra(c, false, 1000); }});
  methods.push_back({"toppra_our_path_N1000", [](const Case& c) { return run_toppra(c, true, 1000); }});
  methods.push_back({"toppra_our_path_N100", [](const Case& c) { return run_toppra(c, true, 100); }});
  methods.push_back({"totg_deviation_0.01", [](const Case& c) { return run_totg(c, 0.01); }});
  methods.push_back({"ruckig_rest_to_rest", [](const Case& c) { return run_ruckig(c, std::numeric_limits<double>::infinity()); }});
#endif

  Json out = Json::object();
  out["rounds"] = rounds;
  out["peers"] = methods.size() > 3;
  Json jc = Json::array();
  for (const Case& c : cases) {
    std::map<std::string, std::vector<double>> cpu;
    std::map<std::string, Outcome> last;
    for (int r = 0; r < rounds; ++r) {
      for (std::size_t m = 0; m < methods.size(); ++m) {
        const auto& [name, run] = methods[(m + static_cast<std::size_t>(r)) % methods.size()];
        const double t0 = thread_cpu_ms();
        Outcome o = run(c);
        cpu[name].push_back(thread_cpu_ms() - t0);
        last[name] = std::move(o);
      }
    }
    Json cj = Json::object();
    cj["case"] = c.name;
    cj["support_points"] = static_cast<int>(c.q.size());
    cj["kinematic_lower_bound"] = kinematic_lower_bound(c.q, c.limits);
    Json ms = Json::array();
    for (const auto& [name, run] : methods) {
      const Outcome& o = last[name];
      Json mj = Json::object();
      mj["method"] = name;
      mj["ok"] = o.ok;
      mj["duration"] = o.ok ? Json(o.duration) : Json();
      mj["cpu_ms_median"] = median(cpu[name]);
      if (o.ok && o.sample) mj["dense_check"] = violations(c, o);
      if (!o.note.empty()) mj["note"] = o.note;
      ms.push_back(mj);
    }
    cj["methods"] = ms;
    jc.push_back(cj);
  }
  out["cases"] = jc;

  // The path's shape is part of the optimum: knot spacing and end conditions of the
  // spline through the paper's configurations, each timed by topp (v; v + a).
  Json choices = Json::array();
  const char* knot_names[] = {"time_scale", "chordal", "centripetal", "uniform"};
  const char* end_names[] = {"natural", "clamped"};
  for (int k = 0; k < 4; ++k) {
    for (int e = 0; e < 2; ++e) {
      JointPathOptions po;
      po.knots = static_cast<KnotSpacing>(k);
      po.ends = static_cast<PathEnds>(e);
      const Case& c = cases[1];  // paper_va
      const JointPathResult jp = make_joint_path(c.q, c.limits.velocity, c.group->limits.lower(), c.group->limits.upper(), po);
      Json row = Json::object();
      row["knots"] = knot_names[k];
      row["ends"] = end_names[e];
      for (bool acc : {false, true}) {
        PathLimits lim = c.limits;
        if (!acc) lim.acceleration.reset();
        const ToppResult r = time_optimal_parameterization(jp.path, lim);
        row[acc ? "duration_va" : "duration_v"] = r.ok ? Json(r.duration) : Json();
      }
      choices.push_back(row);
    }
  }
  out["path_choices"] = choices;

  // topp against the number of support points: a smooth random 6-joint path.
  Json scaling = Json::array();
  Rng rng(5);
  for (int M : {10, 30, 100, 300, 1000}) {
    std::vector<Eigen::VectorXd> q;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6), v = Eigen::VectorXd::Zero(6);
    for (int k = 0; k < M; ++k) {
      for (int a = 0; a < 6; ++a) {
        v[a] = 0.8 * v[a] + rng.uniform(-0.05, 0.05);
        x[a] += v[a];
      }
      q.push_back(x);
    }
    JointPathResult jp = make_joint_path(q, Eigen::VectorXd::Ones(6), Eigen::VectorXd::Constant(6, -1e9), Eigen::VectorXd::Constant(6, 1e9));
    PathLimits lim;
    lim.velocity = Eigen::VectorXd::Ones(6);
    lim.acceleration = Eigen::VectorXd::Constant(6, 5.0);
    ToppOptions o;
    o.trajectory = false;
    o.phase_plane = false;
    std::vector<double> cpu;
    ToppResult r;
    for (int i = 0; i < std::max(3, rounds / 3); ++i) {
      const double t0 = thread_cpu_ms();
      r = time_optimal_parameterization(jp.path, lim, o);
      cpu.push_back(thread_cpu_ms() - t0);
    }
    Json row = Json::object();
    row["support_points"] = M;
    row["grid_intervals"] = r.details.grid_intervals;
    row["duration"] = r.duration;
    row["cpu_ms_median"] = median(cpu);
    row["us_per_support_point"] = 1e3 * median(cpu) / M;
    scaling.push_back(row);
  }
  out["topp_scaling"] = scaling;
  std::printf("%s\n", cellplan::dump_json(out).c_str());
  return 0;
}
