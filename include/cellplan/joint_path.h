// The geometric path q(s) through the planned configurations: the shape of the motion,
// fixed before it is timed (the time-optimal parameterisation only chooses how fast
// to run along it, so deviation and collision checks run on q(s) once).
//
// Each joint is a C² cubic spline through (s_k, q(k)). The knots follow the paper's
// time scale (3.1), s_{k+1} = s_k + max_a |q^a(k+1) − q^a(k)| / v^a_max, so s is "time
// at full speed" and pieces that take long get long parameter intervals; the ends are
// natural (q''(0) = q''(S) = 0). docs/timing.md compares other choices. The path stays
// inside the joint position limits, checked exactly on every cubic piece: where a piece
// would overshoot, a knot is inserted at the joint-space midpoint of the piece (the
// straight segment between two configurations inside the box stays inside it).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace cellplan {

/// How the knots s_k are spaced.
enum class KnotSpacing {
  kTimeScale,    ///< (3.1): max_a |Δq^a| / v^a_max (default)
  kChordal,      ///< Euclidean length of Δq scaled by 1/v_max
  kCentripetal,  ///< square root of the chordal length
  kUniform,      ///< 1 per interval
};

/// End conditions of the cubic splines.
enum class PathEnds {
  kNatural,  ///< q''(0) = q''(S) = 0 (default)
  kClamped,  ///< q'(0) = q'(S) = 0
};

struct JointPathOptions {
  KnotSpacing knots = KnotSpacing::kTimeScale;
  PathEnds ends = PathEnds::kNatural;
  int max_limit_insertions = 512;  ///< knots inserted to keep within the position limits
};

/// q(s) on [0, S]: piece k spans [s_k, s_{k+1}]; joint a on it is Σ_{i<4} c(k, a, i) σ^i,
/// σ = s − s_k.
struct JointPath {
  int dof = 0;
  std::vector<double> s;             ///< knots s_0 = 0 .. s_K = S
  std::vector<double> coefficients;  ///< piece-major, then joint, 4 per joint
  /// Path knot of each input configuration (consecutive equal configurations share one).
  std::vector<int> knot_of_point;
  int inserted_knots = 0;  ///< inserted to stay inside the position limits

  int num_pieces() const { return static_cast<int>(s.size()) - 1; }
  double length() const { return s.empty() ? 0.0 : s.back(); }
  const double* coeffs(int piece, int joint) const {
    return &coefficients[(static_cast<std::size_t>(piece) * static_cast<std::size_t>(dof) + static_cast<std::size_t>(joint)) * 4];
  }
  int piece_at(double s_value) const;  ///< clamped to [0, S]
  /// q(s), q'(s), q''(s).
  void evaluate(double s_value, Eigen::VectorXd& q, Eigen::VectorXd& dq, Eigen::VectorXd& ddq) const;
  Eigen::VectorXd position(double s_value) const;
};

struct JointPathResult {
  JointPath path;
  bool ok = true;
  std::string message;  ///< when !ok: which joint leaves its range, where, by how much
  std::vector<std::string> notes;  ///< merged configurations, inserted knots
};

/// The path through `configurations`. lower/upper: position limits per joint
/// (±inf for none). Preconditions (asserted): velocity_limits > 0, sizes agree.
JointPathResult make_joint_path(const std::vector<Eigen::VectorXd>& configurations, const Eigen::VectorXd& velocity_limits,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                const JointPathOptions& options = {});

/// The smallest and largest value of joint a on piece k, exactly (ends and the
/// roots of q'). Also of q' and q'' (derivative 1, 2).
void path_piece_range(const JointPath& path, int piece, int joint, int derivative, double& lo, double& hi);

}  // namespace cellplan
