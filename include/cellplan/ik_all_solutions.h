// ELMO: every inverse-kinematics solution (configuration) of one support point.
//
// Solving x(λ_k) = f(q) is posed as minimising (1.9)
//   F(q) = Σ_i (p_i − f_i(q))² + Σ_ij (R_ij − f_ij(q))²   over q ∈ D_q
// (position and rotation-matrix residuals of the guided frame). As in the paper,
// D_q is split into sub-regions D'_q, local searches start from seeded Monte-Carlo
// points in each, descend (Levenberg–Marquardt here, the paper used Gauss–Seidel),
// are polished by Gauss–Newton (Newton's method on the zero-residual problem) and
// are accepted at F < ε. Beyond the paper: searches far from any zero after a few
// iterations are abandoned, searches that stall in the narrow valley of F near a
// singularity walk along it, and on six-joint arms every solution's flips and (near a
// fold) its weakest direction are searched (docs/six_axis.md). Distinct solutions are
// numbered j = 1, 2, ... in
// lexicographic order of q. Solutions of the previous support point seed the search
// (continuation).
//
// A revolute joint whose range exceeds 2π yields every in-range 2π copy of each
// solution, each listed separately. An infinite solution set (redundant arm) comes
// back as a sample: at evenly spaced values of one joint (IkOptions::redundancy_*), or
// else the distinct points the starts converged to.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/random.h"
#include "cellplan/robot_model.h"
#include "cellplan/support_points.h"

namespace cellplan {

/// planner.ik.redundancy.samples when a cell does not say: enough that doubling it moves
/// a seven-joint pick and place's cycle time by less than 2 % (bench/, redundancy).
inline constexpr int kDefaultRedundancySamples = 32;

struct IkOptions {
  int regions_per_joint = 2;   ///< the paper's K#, per joint (grid of sub-regions)
  int max_regions = 64;        ///< only the first joints are split beyond this
  int starts_per_region = 2;   ///< Monte-Carlo starts per sub-region
  /// With continuation seeds, random starts per region (new branches may appear).
  int starts_per_region_continued = 1;
  double tolerance = 1e-20;     ///< ε: accept F < ε (F is a sum of squares)
  int max_iterations = 60;      ///< per local search
  double duplicate_tolerance = 1e-6;   ///< max |Δq| for two solutions to be one
  double singular_tolerance = 1e-6;    ///< σ_min/σ_max below this flags a singularity
  bool respect_joint_limits = true;    ///< false: search all of R^n (diagnosis)
  /// From every solution, searches from its flips: for each three consecutive rotary
  /// joints (a, b, c), q_a + π, −q_b, q_c + π — exactly the other solution of a
  /// spherical wrist, a nearby start elsewhere. Used for chains of six or more joints.
  bool explore_branches = true;
  /// Early rejection: a local search that after this many iterations still has
  /// F > abandon_above is abandoned. Measured on 10⁴ poses of two six-axis arms such a
  /// search almost never ends at a zero that no other start reaches, and it costs about
  /// as many iterations again to run it to its local minimum (six_axis_study).
  /// Negative: never (the diagnosis of an unreachable point wants the minima).
  int abandon_after = 5;
  double abandon_above = 3e-2;
  /// A search that stops near a zero (F < valley_below) without reaching ε walks along
  /// the weakest direction of JᵀJ: near a singularity the zeros sit in a narrow, curved
  /// valley of F that Levenberg–Marquardt crosses only in tiny steps.
  double valley_below = 1e-6;
  /// A redundant arm (seven joints at an oriented target: the paper's dim L_λ = 1) has a
  /// curve of configurations at every pose. With redundancy_samples > 0 ELMO samples it:
  /// joint redundancy_joint (group index) held at that many values evenly spaced over its
  /// range, the other six solved for every branch at each value, so that a point has at
  /// most samples × branches configurations (planner.ik.redundancy). 0: the starts'
  /// distinct zeros, unbounded.
  int redundancy_samples = 0;
  int redundancy_joint = -1;
};

/// One configuration q_j(k).
struct Configuration {
  Eigen::VectorXd q;
  double residual = 0.0;   ///< F(q) at acceptance
  bool singular = false;   ///< rank-deficient tool Jacobian (bifurcation point)
  double sigma_ratio = 0;  ///< σ_min/σ_max of the tool Jacobian
};

struct IkResult {
  std::vector<Configuration> configurations;  ///< L_k, sorted
  double best_residual = 0.0;  ///< smallest F met by any search (diagnosis)
  Eigen::VectorXd best_q;      ///< where it was met
  int local_searches = 0;
  int iterations = 0;
};

/// ELMO's numeric search for one target, on any chain. `seeds` (may be empty) are tried
/// first. Deterministic for a given rng state. (ik_solver.h chooses between it and the
/// closed forms.)
IkResult ik_all_solutions(const RobotModel& model, const PlanningGroup& group,
                          const PoseTarget& target, const IkOptions& options,
                          const std::vector<Eigen::VectorXd>& seeds, Rng& rng);

/// ELMO from a closed form's eight branches (OPW or UR) at an oriented target: each
/// valid branch brought into the joint ranges' canonical window and kept if within the
/// limits and on the target, then its 2π copies, sorted as ik_all_solutions sorts.
IkResult closed_form_solutions(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                               const IkOptions& options, const std::array<OpwSolution, 8>& branches);

/// F(q) of (1.9) for a target.
double goal_function(const RobotModel& model, const PlanningGroup& group,
                     const PoseTarget& target, const Eigen::VectorXd& q);

/// Why a support point has no configuration.
enum class Unreachability {
  kReachable,
  kOutsideWorkspace,    ///< no q in R^n reaches the target
  kOutsideJointLimits,  ///< some q reaches it, none within the joint limits
  /// The position is reachable within the limits, the required orientation is not.
  kOrientationOutsideJointLimits,
};

struct ReachabilityDiagnosis {
  Unreachability reason = Unreachability::kReachable;
  double best_residual = 0.0;   ///< F of the best search within limits
  Eigen::VectorXd q_unlimited;  ///< a solution ignoring limits (kOutsideJointLimits)
  /// kOutsideWorkspace: how far the nearest pose the arm reaches (without joint limits)
  /// is from the target — its position (m) and, when the position is in reach, its
  /// orientation (rad); NaN when not measured.
  double position_gap = std::numeric_limits<double>::quiet_NaN();
  double orientation_gap = std::numeric_limits<double>::quiet_NaN();
  std::string message;          ///< one readable sentence
};

/// Re-runs the search without joint limits to tell "outside the workspace" from
/// "only outside the joint limits".
ReachabilityDiagnosis diagnose_unreachable(const RobotModel& model, const PlanningGroup& group,
                                           const PoseTarget& target, const IkOptions& options,
                                           const IkResult& limited, Rng& rng);

}  // namespace cellplan
