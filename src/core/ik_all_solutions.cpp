// ELMO: multi-start Levenberg–Marquardt on the goal function (1.9).
#include "cellplan/ik_all_solutions.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "cellplan/forward_kinematics.h"
#include "cellplan/opw_kinematics.h"

namespace cellplan {
namespace detail {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxGroupDof, kMaxGroupDof>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGroupDof, 1>;
using Jac6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxGroupDof>;

/// How a coordinate is kept inside D_q during the search.
enum class Domain { kWrapped, kBounded, kRevoluteBounded };

struct Coordinate {
  Domain domain;
  double lo, hi;              ///< D_q bounds (kBounded, kRevoluteBounded)
  double start_lo, start_hi;  ///< where Monte-Carlo starts are drawn
  bool periodic;              ///< revolute or continuous: compare modulo 2π
  bool copies;                ///< revolute range > 2π: list every in-range copy
};

double wrap_pi(double x) { return x - kTwoPi * std::floor((x + M_PI) / kTwoPi); }

std::vector<Coordinate> make_coordinates(const RobotModel& model, const PlanningGroup& group,
                                         bool respect_limits) {
  std::vector<Coordinate> coords;
  int g = 0;
  for (int j : group.chain_joints) {
    const Joint& joint = model.joints[j];
    if (joint.q_index < 0) continue;
    const double lo = group.limits.lower()[g], hi = group.limits.upper()[g];
    ++g;
    Coordinate c{};
    const bool rotary = joint.type != JointType::kPrismatic;
    c.periodic = rotary;
    if (rotary && (!respect_limits || !std::isfinite(lo) || !std::isfinite(hi))) {
      c.domain = Domain::kWrapped;
      c.lo = -M_PI;
      c.hi = M_PI;
    } else if (rotary) {
      c.domain = Domain::kRevoluteBounded;
      c.lo = lo;
      c.hi = hi;
      c.copies = hi - lo > kTwoPi + 1e-12;
    } else {
      c.domain = Domain::kBounded;
      c.lo = respect_limits ? lo : -HUGE_VAL;
      c.hi = respect_limits ? hi : HUGE_VAL;
    }
    // One 2π window suffices for rotary joints: copies are added afterwards.
    c.start_lo = std::isfinite(c.lo) ? c.lo : (rotary ? -M_PI : -1.0);
    c.start_hi = std::isfinite(c.hi) ? c.hi : (rotary ? M_PI : 1.0);
    if (!std::isfinite(c.lo) && std::isfinite(lo)) c.start_lo = lo;
    if (!std::isfinite(c.hi) && std::isfinite(hi)) c.start_hi = hi;
    if (rotary) c.start_hi = std::min(c.start_hi, c.start_lo + kTwoPi);
    coords.push_back(c);
  }
  return coords;
}

/// Brings q into D_q: wraps angles, shifts revolute joints by 2π into their range
/// where possible, else clamps to the nearer bound.
void project(const std::vector<Coordinate>& coords, Eigen::VectorXd& q) {
  for (std::size_t a = 0; a < coords.size(); ++a) {
    const Coordinate& c = coords[a];
    double& x = q[static_cast<Eigen::Index>(a)];
    switch (c.domain) {
      case Domain::kWrapped:
        x = wrap_pi(x);
        break;
      case Domain::kBounded:
        x = std::clamp(x, c.lo, c.hi);
        break;
      case Domain::kRevoluteBounded: {
        if (x >= c.lo && x <= c.hi) break;
        const double shifted = x - kTwoPi * std::floor((x - c.lo) / kTwoPi);  // [lo, lo+2π)
        if (shifted <= c.hi) {
          x = shifted;
        } else {
          x = (shifted - c.hi < c.lo + kTwoPi - shifted) ? c.hi : c.lo;
        }
        break;
      }
    }
  }
}

/// Largest coordinate difference, angles compared modulo 2π where periodic.
double distance(const std::vector<Coordinate>& coords, const Eigen::VectorXd& a,
                const Eigen::VectorXd& b, bool modulo) {
  double d = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double di = a[i] - b[i];
    if (modulo && coords[static_cast<std::size_t>(i)].periodic) di = wrap_pi(di);
    d = std::max(d, std::abs(di));
  }
  return d;
}

/// distance(coords, a, b, true) < tol, leaving at the first coordinate that differs by
/// more (the check runs against every known solution in every iteration).
bool within(const std::vector<Coordinate>& coords, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double d = std::abs(a[i] - b[i]);
    if (d > tol && coords[static_cast<std::size_t>(i)].periodic) d = std::abs(d - kTwoPi * std::nearbyint(d / kTwoPi));
    if (!(d < tol)) return false;
  }
  return true;
}

/// Residual r(q) of (1.9) — the position error, then the three columns of R_target − R —
/// and the tool Jacobian J (6 × n). Returns F = |r|².
double residual(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                const Eigen::VectorXd& q, Vec12& r, Jac6& J) {
  Pose X_WT;
  tool_pose_and_jacobian(model, group, q, X_WT, J);
  r.head<3>() = target.p_WT - X_WT.translation();
  if (!target.R_WT) return r.head<3>().squaredNorm();
  const Eigen::Matrix3d& R_target = *target.R_WT;
  for (int col = 0; col < 3; ++col) r.segment<3>(3 + 3 * col) = R_target.col(col) - X_WT.linear().col(col);
  return r.squaredNorm();
}

/// The Gauss–Newton normal equations of r: A = JrᵀJr (its lower triangle) and g = Jrᵀr,
/// with Jr = dr/dq, from J without forming Jr. The position rows give −J_p; the column c
/// of R moves with dR_c/dq_a = ω_a × R_c, so Jr's rotation rows are −ω_a × R_c, and for
/// orthonormal R (Binet–Cauchy, Σ_c R_c R_cᵀ = I)
///   Σ_c (ω_a × R_c)·(ω_b × R_c) = 3 ω_a·ω_b − ω_a·ω_b = 2 ω_a·ω_b,
///   −Σ_c (ω_a × R_c)·(R_target,c − R_c) = ω_a · Σ_c r_c × R_target,c,
/// so A = J_pᵀJ_p + 2 J_ωᵀJ_ω and g = −J_pᵀ r_p + J_ωᵀ u, u = Σ_c r_c × R_target,c:
/// half the products of forming the 12 × n matrix Jr, every iteration.
void normal_equations(const PoseTarget& target, const Jac6& J, const Vec12& r, int n, MatN& A, VecN& g) {
  const bool orientation = target.R_WT.has_value();
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  if (orientation) {
    for (int col = 0; col < 3; ++col) u += r.segment<3>(3 + 3 * col).cross(target.R_WT->col(col));
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d pi = J.block<3, 1>(0, i), wi = J.block<3, 1>(3, i);
    for (int j = 0; j <= i; ++j) {
      A(i, j) = pi.dot(J.block<3, 1>(0, j)) + (orientation ? 2.0 * wi.dot(J.block<3, 1>(3, j)) : 0.0);
    }
    g[i] = -pi.dot(r.head<3>()) + (orientation ? wi.dot(u) : 0.0);
  }
}

/// x = −(A + μ (diag A + 1e-9))⁻¹ g by Cholesky on the leading n×n block: the damped
/// Levenberg–Marquardt system, symmetric positive definite for μ > 0. A plain loop over
/// at most kMaxGroupDof unknowns: several times faster than a general dynamic-size LDLT
/// for the six of an arm. False when a pivot is not positive (μ too small for rounding).
/// N > 0: the loops' bounds known to the compiler (unrolled for an arm's four or six
/// joints); N = 0: n at run time.
template <int N>
bool damped_solve_n(const MatN& A, double mu, const VecN& g, int n_runtime, VecN& x) {
  const int n = N > 0 ? N : n_runtime;
  double L[kMaxGroupDof][kMaxGroupDof];
  double inv[kMaxGroupDof];  // 1 / L_jj: one division per pivot instead of one per entry
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      double v = A(i, j);
      if (i == j) v += mu * (A(i, i) + 1e-9);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      if (i == j) {
        if (!(v > 0)) return false;
        L[i][i] = std::sqrt(v);
        inv[i] = 1.0 / L[i][i];
      } else {
        L[i][j] = v * inv[j];
      }
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = −g
    double v = -g[i];
    for (int k = 0; k < i; ++k) v -= L[i][k] * x[k];
    x[i] = v * inv[i];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double v = x[i];
    for (int k = i + 1; k < n; ++k) v -= L[k][i] * x[k];
    x[i] = v * inv[i];
  }
  return true;
}

bool damped_solve(const MatN& A, double mu, const VecN& g, int n, VecN& x) {
  switch (n) {  // the same arithmetic in the same order, whichever
    case 4: return damped_solve_n<4>(A, mu, g, n, x);
    case 6: return damped_solve_n<6>(A, mu, g, n, x);
    default: return damped_solve_n<0>(A, mu, g, n, x);
  }
}

/// How close a search must come to a known solution c to be merged into it: 1e-3 rad
/// for a well-conditioned c, shrinking with σ_min/σ_max below 1e-2. Near a singularity
/// two solutions can be closer than 1e-3 (at a fold they meet, their distance and σ_min
/// shrinking together): a fixed radius would merge the search heading to the other one.
double merge_radius(const Configuration& c) { return 1e-3 * std::min(1.0, c.sigma_ratio / 1e-2); }

/// Below this σ_min/σ_max a solution's neighbourhood along its weakest direction is
/// searched as well (branch exploration). Chosen on the six-axis study's poses.
constexpr double kFoldRatio = 5e-2;

struct Search {
  const RobotModel& model;
  const PlanningGroup& group;
  const PoseTarget& target;
  const IkOptions& options;
  const std::vector<Coordinate>& coords;
  int n;
  // Workspace, sized once.
  Vec12 r, r_trial;
  Jac6 J, J_trial;
  MatN A;
  VecN g, delta;
  Eigen::VectorXd q_trial;
  Eigen::LDLT<MatN> ldlt;
  MatN A_full;
  Eigen::SelfAdjointEigenSolver<MatN> eigen;

  Search(const RobotModel& mdl, const PlanningGroup& grp, const PoseTarget& tgt,
         const IkOptions& opt, const std::vector<Coordinate>& cs)
      : model(mdl), group(grp), target(tgt), options(opt), coords(cs),
        n(grp.dof()),
        J(6, grp.dof()), J_trial(6, grp.dof()), A(grp.dof(), grp.dof()), g(grp.dof()),
        delta(grp.dof()), q_trial(grp.dof()), ldlt(grp.dof()), A_full(grp.dof(), grp.dof()), eigen(grp.dof()) {}

  /// One local search from q (modified in place). Returns F at the end.
  /// Stops early (returning +inf) when q comes within the merge distance of a
  /// known solution: it would only find that one again.
  double descend(Eigen::VectorXd& q, const std::vector<Configuration>& known, int& iterations) {
    project(coords, q);
    double F = residual(model, group, target, q, r, J);
    double mu = 1e-3;
    for (int it = 0; it < options.max_iterations; ++it) {
      ++iterations;
      if (F < options.tolerance) break;
      // Within merge_radius of a known zero of F the search is inside its quadratic
      // basin: it would only find that solution again.
      if (it >= 1) {
        for (const Configuration& c : known) {
          if (within(coords, q, c.q, merge_radius(c))) return HUGE_VAL;
        }
      }
      if (it == options.abandon_after && F > options.abandon_above) return F;
      normal_equations(target, J, r, n, A, g);  // A: the lower triangle, all damped_solve reads
      // Coordinates held at a bound of D_q that the descent would push out of it stay
      // fixed (active set): the step is taken in the others, and a search that has
      // reached a minimum of F on the boundary with F > 0 stops there instead of
      // pressing against the bound until its iterations run out.
      for (int a = 0; a < n; ++a) {
        const Coordinate& c = coords[static_cast<std::size_t>(a)];
        if (c.domain == Domain::kWrapped) continue;
        const bool held = (q[a] <= c.lo && g[a] > 0) || (q[a] >= c.hi && g[a] < 0);
        if (!held) continue;
        for (int b = 0; b < n; ++b) A(std::max(a, b), std::min(a, b)) = 0.0;
        A(a, a) = 1.0;
        g[a] = 0.0;
      }
      // Stationary with a residual: the gradient Jᵀr has turned (nearly) orthogonal to
      // the columns of J, |Jᵀr|² < κ² tr(JᵀJ) F with κ = 1e-3 (a local minimum of F
      // with F > 0 here, or on the boundary; a zero of F would have |Jᵀr|² ~ σ² F).
      if (F > 1e-12 && g.squaredNorm() < 1e-6 * A.trace() * F) return F;
      bool improved = false;
      while (mu < 1e12) {
        if (!damped_solve(A, mu, g, n, delta)) {
          mu *= 8.0;
          continue;
        }
        q_trial = q + delta;
        project(coords, q_trial);
        // The trial's Jacobian comes with it: most LM steps are accepted.
        const double F_trial = residual(model, group, target, q_trial, r_trial, J_trial);
        if (F_trial < F) {
          q.swap(q_trial);
          r.swap(r_trial);
          J.swap(J_trial);
          F = F_trial;
          mu = std::max(mu * 0.2, 1e-15);
          improved = true;
          break;
        }
        mu *= 8.0;
      }
      if (!improved || delta.lpNorm<Eigen::Infinity>() < 1e-15) break;
    }
    return F;
  }

  /// Valley walk from q near a zero (F small, not yet ε): a predictor step along the
  /// weakest direction v of A = JrᵀJr — Newton's step for the residual's component along
  /// v, at most 0.3 rad — then Gauss–Newton correctors in the other directions, back to
  /// the valley floor; the step halves while F does not fall. Near a singularity the
  /// zeros lie in a long, curved valley of F (σ_min ≪ σ_max): the damped full steps of
  /// Levenberg–Marquardt leave it and are refused, the walk follows it.
  double valley_walk(Eigen::VectorXd& q, double F, int& iterations) {
    Eigen::VectorXd q_walk(n);
    Vec12 r_walk;
    Jac6 J_walk(6, n);
    for (int k = 0; k < 30 && !(F < options.tolerance); ++k) {
      ++iterations;
      decompose(J, r);
      const VecN v = eigen.eigenvectors().col(0);
      const double t_newton = -v.dot(g) / std::max(eigen.eigenvalues()[0], 1e-300);
      bool accepted = false;
      double t = std::clamp(t_newton, -0.3, 0.3);
      for (int halving = 0; halving < 5 && !accepted; ++halving, t *= 0.5) {
        q_walk = q + t * v;
        project(coords, q_walk);
        double F_walk = residual(model, group, target, q_walk, r_walk, J_walk);
        for (int c = 0; c < 3; ++c) {
          decompose(J_walk, r_walk);
          delta.setZero(n);  // Gauss–Newton without the weakest direction
          for (int i = 1; i < n; ++i) {
            delta -= (eigen.eigenvectors().col(i).dot(g) / eigen.eigenvalues()[i]) * eigen.eigenvectors().col(i);
          }
          q_trial = q_walk + delta;
          project(coords, q_trial);
          const double F_trial = residual(model, group, target, q_trial, r_trial, J_trial);
          if (!(F_trial < F_walk)) break;
          q_walk.swap(q_trial);
          r_walk.swap(r_trial);
          J_walk.swap(J_trial);
          F_walk = F_trial;
        }
        if (F_walk < F) {
          q.swap(q_walk);
          r.swap(r_walk);
          J.swap(J_walk);
          F = F_walk;
          accepted = true;
        }
      }
      if (!accepted) break;
    }
    return F;
  }

  /// The eigenvector of A's smallest eigenvalue at q: the direction in which the pose
  /// moves least (the singular direction near a singularity).
  VecN weakest_direction_at(const Eigen::VectorXd& q) {
    residual(model, group, target, q, r, J);
    decompose(J, r);
    return eigen.eigenvectors().col(0);
  }

  /// g and the eigen decomposition of A (eigenvalues ascending) at a point's J and r.
  void decompose(const Jac6& Jx, const Vec12& rx) {
    normal_equations(target, Jx, rx, n, A, g);
    A_full = A.selfadjointView<Eigen::Lower>();
    eigen.compute(A_full);
  }

  /// Gauss–Newton polish (Newton's method on the zero-residual problem).
  double polish(Eigen::VectorXd& q, double F) {
    for (int it = 0; it < 3; ++it) {
      normal_equations(target, J, r, n, A, g);
      ldlt.compute(A);  // reads the lower triangle
      delta = -ldlt.solve(g);
      if (!delta.allFinite()) break;
      q_trial = q + delta;
      project(coords, q_trial);
      const double F_trial = residual(model, group, target, q_trial, r_trial, J_trial);
      if (!(F_trial < F)) break;
      q = q_trial;
      r = r_trial;
      J = J_trial;
      F = F_trial;
    }
    return F;
  }
};

void flag_singularity(const RobotModel& model, const PlanningGroup& group, bool position_only,
                      double tol, Configuration& c) {
  Jac6 J(6, group.dof());
  Pose X_WT;
  tool_pose_and_jacobian(model, group, c.q, X_WT, J);
  const Eigen::MatrixXd Jt = position_only ? Eigen::MatrixXd(J.topRows<3>()) : Eigen::MatrixXd(J);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jt);
  const auto& s = svd.singularValues();
  const Eigen::Index rank = std::min<Eigen::Index>(Jt.rows(), Jt.cols());
  c.sigma_ratio = s[0] > 0 ? s[rank - 1] / s[0] : 0.0;
  c.singular = c.sigma_ratio < tol;
}

bool lexicographic_less(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > 1e-9) return a[i] < b[i];
  }
  return false;
}

/// Every in-range 2π copy of q for revolute joints with a range over 2π.
void add_copies(const std::vector<Coordinate>& coords, const Configuration& base,
                std::vector<Configuration>& out) {
  std::vector<Configuration> acc{base};
  for (std::size_t a = 0; a < coords.size(); ++a) {
    if (!coords[a].copies) continue;
    std::vector<Configuration> next;
    for (const Configuration& c : acc) {
      const auto i = static_cast<Eigen::Index>(a);
      double x = c.q[i] - kTwoPi * std::floor((c.q[i] - coords[a].lo + 1e-12) / kTwoPi);
      for (; x <= coords[a].hi + 1e-12; x += kTwoPi) {
        Configuration copy = c;
        copy.q[i] = x;
        next.push_back(copy);
      }
    }
    acc = std::move(next);
  }
  out.insert(out.end(), acc.begin(), acc.end());
}

}  // namespace
}  // namespace detail

double goal_function(const RobotModel& model, const PlanningGroup& group,
                     const PoseTarget& target, const Eigen::VectorXd& q) {
  detail::Vec12 r;
  detail::Jac6 J(6, group.dof());
  return detail::residual(model, group, target, q, r, J);
}

namespace {

/// F below which a closed-form branch is refined on the URDF: (100 × the model tolerance)².
constexpr double kRefineBelow = 1e4 * kAnalyticModelTolerance * kAnalyticModelTolerance;

}  // namespace

IkResult closed_form_solutions(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                               const IkOptions& options, const std::array<OpwSolution, 8>& branches) {
  using namespace detail;
  const auto coords = make_coordinates(model, group, options.respect_joint_limits);
  const int n = group.dof();
  IkResult result;
  result.best_residual = HUGE_VAL;
  std::vector<Configuration> found;  // canonical representatives (one 2π window)
  // Each branch brought into the canonical window of the joint ranges (copies follow
  // below) and kept if within the limits.
  for (const OpwSolution& sol : branches) {
    ++result.local_searches;
    if (!sol.valid) continue;
    Eigen::VectorXd qa = Eigen::Map<const Eigen::VectorXd>(sol.q.data(), 6);
    project(coords, qa);
    bool inside = true;
    for (int a = 0; a < n; ++a) {
      inside &= qa[a] >= group.limits.lower()[a] - 1e-12 && qa[a] <= group.limits.upper()[a] + 1e-12;
    }
    double F = goal_function(model, group, target, qa);
    // A model that reproduces the URDF only to its rounding (kAnalyticModelTolerance)
    // lands next to the URDF's solution: refined there by the local search, whose basin
    // it is deep inside. A model that reproduces it exactly lands on it: nothing to do.
    if (!(F < 1e-16) && F < kRefineBelow) {
      Search search(model, group, target, options, coords);
      F = search.descend(qa, {}, result.iterations);
      inside = true;
      for (int a = 0; a < n; ++a) {
        inside &= qa[a] >= group.limits.lower()[a] - 1e-12 && qa[a] <= group.limits.upper()[a] + 1e-12;
      }
    }
    if (F < result.best_residual) {
      result.best_residual = F;
      result.best_q = qa;
    }
    if (!inside || !(F < 1e-16)) continue;
    bool dup = false;
    for (const Configuration& c : found) dup |= distance(coords, qa, c.q, true) < options.duplicate_tolerance;
    if (dup) continue;
    Configuration c;
    c.q = qa;
    c.residual = F;
    c.singular = sol.wrist_singular;
    found.push_back(c);
  }
  for (Configuration& c : found) {
    const bool wrist = c.singular;
    flag_singularity(model, group, false, options.singular_tolerance, c);
    c.singular = c.singular || wrist;
    add_copies(coords, c, result.configurations);
  }
  std::sort(result.configurations.begin(), result.configurations.end(),
            [](const Configuration& a, const Configuration& b) { return lexicographic_less(a.q, b.q); });
  return result;
}

namespace detail {
namespace {

/// ELMO's local searches over D_q as `coords` give it: the seeds, the Monte-Carlo starts
/// of the sub-regions, then the branches' flips. Distinct zeros of F are appended to
/// `found` (canonical representatives, one 2π window). `closure`: explore the flips of
/// the flips' branches too, until no new one appears (a finite solution set).
void search_domain(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target, const IkOptions& options,
                   const std::vector<Coordinate>& coords, const std::vector<Eigen::VectorXd>& seeds, bool closure, Rng& rng,
                   IkResult& result, std::vector<Configuration>& found) {
  using namespace detail;
  const int n = group.dof();
  Search search(model, group, target, options, coords);

  Eigen::VectorXd q(n);
  auto run = [&](const Eigen::VectorXd& start) {
    q = start;
    ++result.local_searches;
    double F = search.descend(q, found, result.iterations);
    if (!std::isfinite(F)) return;  // merged into a known solution
    if (!(F < options.tolerance) && F < options.valley_below) F = search.valley_walk(q, F, result.iterations);
    if (F < options.tolerance * 1e4) F = search.polish(q, F);
    if (F < result.best_residual) {
      result.best_residual = F;
      result.best_q = q;
    }
    if (!(F < options.tolerance)) return;
    for (const Configuration& c : found) {
      if (distance(coords, q, c.q, true) < options.duplicate_tolerance) return;
    }
    Configuration c;
    c.q = q;
    c.residual = F;
    flag_singularity(model, group, !target.R_WT, options.singular_tolerance, c);  // merge_radius reads it
    found.push_back(c);
  };

  for (const Eigen::VectorXd& s : seeds) run(s);

  // Grid of sub-regions D'_q over the first joints, Monte-Carlo starts in each.
  int split = 0, regions = 1;
  while (split < n && regions * options.regions_per_joint <= options.max_regions) {
    regions *= options.regions_per_joint;
    ++split;
  }
  const int per_region = seeds.empty() ? options.starts_per_region
                                       : options.starts_per_region_continued;
  Eigen::VectorXd start(n);
  for (int region = 0; region < regions; ++region) {
    for (int s = 0; s < per_region; ++s) {
      int digits = region;
      for (int a = 0; a < n; ++a) {
        const auto& c = coords[static_cast<std::size_t>(a)];
        double lo = c.start_lo, hi = c.start_hi;
        if (a < split) {
          const int cell = digits % options.regions_per_joint;
          digits /= options.regions_per_joint;
          const double w = (hi - lo) / options.regions_per_joint;
          lo += cell * w;
          hi = lo + w;
        }
        start[a] = rng.uniform(lo, hi);
      }
      run(start);
    }
  }

  // Branch exploration: from every solution found, its flips (q_a + π, −q_b, q_c + π)
  // over three consecutive rotary joints. For a spherical wrist (axes meeting in a point,
  // the middle one at right angles to the others) the flip of the wrist joints is the
  // other wrist solution exactly, found in one iteration; elsewhere a start away from
  // the known branches. For arms of six or more joints, where the random starts miss
  // branches (the paper arm's 1000-target test needs none).
  if (options.explore_branches && target.R_WT && n >= 6) {
    // A finite set (six joints) is explored to closure: from the branches exploration
    // found as well, until no new one appears. A redundant arm's sample gets one pass.
    std::size_t from = 0;
    for (int round = 0; from < found.size() && (round == 0 || closure); ++round) {
      const std::size_t to = found.size();
      for (std::size_t i = from; i < to; ++i) {
        // A singular solution may lie on a continuum of them (a wrist at q5 = 0 turns
        // q4 against q6): its flips are more of the same continuum, each "new".
        if (found[i].singular) continue;
        for (int a = 0; a + 2 < n; ++a) {
          const auto k = static_cast<std::size_t>(a);
          if (!coords[k].periodic || !coords[k + 1].periodic || !coords[k + 2].periodic) continue;
          Eigen::VectorXd s = found[i].q;
          s[a] += M_PI;
          s[a + 1] = -s[a + 1];
          s[a + 2] += M_PI;
          run(s);
        }
        // Near a fold (σ_min/σ_max < kFoldRatio: an elbow almost stretched, a shoulder
        // almost over its axis) the other branch that meets this one lies along the
        // weakest direction, in a basin too narrow for the random starts.
        if (found[i].sigma_ratio < kFoldRatio) {
          const VecN v = search.weakest_direction_at(found[i].q);
          for (double t : {-0.6, -0.2, 0.2, 0.6}) {
            Eigen::VectorXd s = found[i].q + t * v;
            run(s);
          }
        }
      }
      from = to;
    }
  }
}

}  // namespace
}  // namespace detail

IkResult ik_all_solutions(const RobotModel& model, const PlanningGroup& group,
                          const PoseTarget& target, const IkOptions& options,
                          const std::vector<Eigen::VectorXd>& seeds, Rng& rng) {
  using namespace detail;
  auto coords = make_coordinates(model, group, options.respect_joint_limits);
  const int n = group.dof();
  IkResult result;
  result.best_residual = HUGE_VAL;
  std::vector<Configuration> found;  // canonical representatives (one 2π window)
  const int p = options.redundancy_joint;
  if (options.redundancy_samples > 0 && target.R_WT && n == 7 && p >= 0 && p < n) {
    // The self-motion sampled at values of joint p over its range (one turn where it is
    // unbounded); at each the remaining six joints have finitely many solutions, all
    // searched to closure. The joint is held by bounds [v, v] (the search's active set
    // keeps it there) and takes no part in the flips.
    const auto k = static_cast<std::size_t>(p);
    const double lo = std::isfinite(group.limits.lower()[p]) ? group.limits.lower()[p] : -M_PI;
    const double hi = std::isfinite(group.limits.upper()[p]) ? std::min(group.limits.upper()[p], lo + kTwoPi) : lo + kTwoPi;
    const int samples = options.redundancy_samples;
    const double spacing = (hi - lo) / samples;
    const Coordinate free = coords[k];
    for (int i = 0; i < samples; ++i) {
      const double v = lo + (i + 0.5) * spacing;
      coords[k] = Coordinate{};
      coords[k].domain = Domain::kBounded;
      coords[k].lo = coords[k].hi = coords[k].start_lo = coords[k].start_hi = v;
      coords[k].periodic = false;
      // The previous point's configurations at (about) this value continue here.
      std::vector<Eigen::VectorXd> near;
      for (const Eigen::VectorXd& s : seeds) {
        if (std::abs(s[p] - v) <= 0.5 * spacing) {
          near.push_back(s);
          near.back()[p] = v;
        }
      }
      search_domain(model, group, target, options, coords, near, true, rng, result, found);
    }
    coords[k] = free;
  } else {
    search_domain(model, group, target, options, coords, seeds, n == 6, rng, result, found);
  }
  for (const Configuration& c : found) add_copies(coords, c, result.configurations);
  std::sort(result.configurations.begin(), result.configurations.end(),
            [](const Configuration& a, const Configuration& b) {
              return lexicographic_less(a.q, b.q);
            });
  // Copies of distinct solutions never coincide, but guard boundary cases
  // (a solution exactly on a 2π-periodic seam) against double listing.
  std::vector<Configuration> unique;
  for (const Configuration& c : result.configurations) {
    if (!unique.empty() && distance(coords, unique.back().q, c.q, false) <
                               options.duplicate_tolerance) {
      continue;
    }
    unique.push_back(c);
  }
  result.configurations = std::move(unique);
  return result;
}

namespace {

/// From q on (or near) the target position, the nearest orientation that keeps the
/// position: the orientation error descends in the null space of the position Jacobian
/// (task priority: position first). Returns the orientation gap (rad) reached with the
/// position held to 1e-6 m, or infinity.
double nearest_orientation_at_position(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                                       Eigen::VectorXd q) {
  const int n = group.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Pose X;
  // Back onto the position: Gauss–Newton on the position alone (damped near singularity).
  auto hold_position = [&] {
    for (int it = 0; it < 50; ++it) {
      tool_pose_and_jacobian(model, group, q, X, J);
      const Eigen::Vector3d e_p = target.p_WT - X.translation();
      if (e_p.norm() < 1e-12) return true;
      const Eigen::MatrixXd Jv = J.topRows<3>();
      const Eigen::Matrix3d A = Jv * Jv.transpose() + 1e-12 * Eigen::Matrix3d::Identity();
      q += Jv.transpose() * A.ldlt().solve(e_p);
    }
    return (X.translation() - target.p_WT).norm() < 1e-9;
  };
  auto gap = [&] {
    tool_pose_and_jacobian(model, group, q, X, J);
    return std::abs(Eigen::AngleAxisd(X.linear().transpose() * *target.R_WT).angle());
  };
  if (!hold_position()) return HUGE_VAL;
  double best = gap();
  for (int it = 0; it < 200; ++it) {
    // One orientation step in the null space of the position Jacobian, then back on the
    // position; the step halves whenever it does not bring the orientation closer.
    tool_pose_and_jacobian(model, group, q, X, J);
    const Eigen::AngleAxisd aa(*target.R_WT * X.linear().transpose());
    const Eigen::MatrixXd Jv = J.topRows<3>(), Jw = J.bottomRows<3>();
    Eigen::JacobiSVD<Eigen::MatrixXd> sv(Jv, Eigen::ComputeFullU | Eigen::ComputeFullV);
    sv.setThreshold(1e-6);
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n) - sv.solve(Jv);
    Eigen::JacobiSVD<Eigen::MatrixXd> sw(Jw * N, Eigen::ComputeFullU | Eigen::ComputeFullV);
    sw.setThreshold(1e-6);
    Eigen::VectorXd dq = N * sw.solve(aa.angle() * aa.axis());
    const Eigen::VectorXd q0 = q;
    bool better = false;
    for (double scale = std::min(1.0, 0.2 / std::max(dq.cwiseAbs().maxCoeff(), 1e-300)); scale > 1e-6; scale *= 0.5) {
      q = q0 + scale * dq;
      if (hold_position()) {
        const double g = gap();
        if (g < best - 1e-12) {
          best = g;
          better = true;
          break;
        }
      }
    }
    if (!better) {
      q = q0;
      break;
    }
  }
  return best;
}

}  // namespace

ReachabilityDiagnosis diagnose_unreachable(const RobotModel& model, const PlanningGroup& group,
                                           const PoseTarget& target, const IkOptions& options,
                                           const IkResult& limited, Rng& rng) {
  ReachabilityDiagnosis d;
  d.best_residual = limited.best_residual;
  if (!limited.configurations.empty()) return d;
  IkOptions free = options;
  free.respect_joint_limits = false;
  // The gaps below come from the nearest point found: searches run to their minima.
  free.abandon_after = -1;
  const IkResult unlimited = ik_all_solutions(model, group, target, free, {}, rng);
  std::ostringstream msg;
  msg.precision(4);
  if (unlimited.configurations.empty()) {
    d.reason = Unreachability::kOutsideWorkspace;
    // In the engineer's units: how far the nearest reachable position is, or, when the
    // position is in reach, how far the nearest orientation there is.
    PoseTarget position_only = target;
    position_only.R_WT.reset();
    const IkResult pos = target.R_WT ? ik_all_solutions(model, group, position_only, free, {}, rng) : unlimited;
    msg.setf(std::ios::fixed);
    msg.precision(1);
    if (pos.configurations.empty()) {
      const Eigen::VectorXd& q = pos.best_q.size() ? pos.best_q : unlimited.best_q;
      if (q.size()) d.position_gap = (tool_pose(model, group, q).translation() - target.p_WT).norm();
      msg << "outside the workspace: the position is " << d.position_gap * 1e3
          << " mm beyond the arm's reach (even without joint limits)";
    } else {
      // The nearest orientation at the target position, from every position-only
      // solution found (each a start on the position's self-motion manifold).
      d.position_gap = 0;
      d.orientation_gap = HUGE_VAL;
      for (const Configuration& c : pos.configurations) {
        d.orientation_gap = std::min(d.orientation_gap, nearest_orientation_at_position(model, group, target, c.q));
      }
      msg << "outside the workspace: the position is in reach, the orientation is not";
      if (std::isfinite(d.orientation_gap)) {
        msg << " — at the position the nearest orientation found is " << d.orientation_gap * 180 / M_PI
            << " deg from the required one, even without joint limits";
      } else {
        d.orientation_gap = std::numeric_limits<double>::quiet_NaN();
        msg << ", even without joint limits";
      }
    }
  } else if (target.R_WT && [&] {
               // Is the position alone reachable within the limits? Then it is the hand
               // orientation the limits forbid.
               PoseTarget position_only = target;
               position_only.R_WT.reset();
               return !ik_all_solutions(model, group, position_only, options, {}, rng).configurations.empty();
             }()) {
    d.reason = Unreachability::kOrientationOutsideJointLimits;
    d.q_unlimited = unlimited.configurations.front().q;
    msg << "the position is reachable within the joint limits, but not with the required hand orientation "
           "(it is reachable only outside the limits)";
  } else {
    d.reason = Unreachability::kOutsideJointLimits;
    const Configuration& c = unlimited.configurations.front();
    d.q_unlimited = c.q;
    msg << "only outside the joint limits: the configuration q = [";
    for (Eigen::Index i = 0; i < c.q.size(); ++i) msg << (i ? ", " : "") << c.q[i];
    msg << "] reaches it, but";
    bool first = true;
    int a = 0;
    for (int j : group.chain_joints) {
      const Joint& joint = model.joints[j];
      if (joint.q_index < 0) continue;
      const double lo = group.limits.lower()[a], hi = group.limits.upper()[a];
      double x = c.q[a];
      // A rotary joint violates its range only if no 2π copy of the angle fits.
      if (joint.type != JointType::kPrismatic && std::isfinite(lo)) {
        x -= 2 * M_PI * std::floor((x - lo) / (2 * M_PI));
      }
      if (x < lo - 1e-9 || x > hi + 1e-9) {
        msg << (first ? " " : ", ") << joint.name << " = " << c.q[a] << " is outside [" << lo
            << ", " << hi << "]";
        first = false;
      }
      ++a;
    }
    if (first) msg << " the search within the limits found none";
  }
  d.message = msg.str();
  return d;
}

}  // namespace cellplan
