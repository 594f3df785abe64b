// Drive torques from the equations of motion (the paper's section 4, LAGRANGE).
//
// Lagrange form (4.1): g_ab(q) q̈^b + Γ_abc(q) q̇^b q̇^c = Q_a, with
//   g_ab  = Σ_k [ m_k ∂_a X_k · ∂_b X_k + ω_k,a · I_k ω_k,b ]   (the metric = mass matrix;
//           X_k the centre of mass of link k, ω_k,a its angular-velocity column),
//   Γ_abc = ½ (∂_b g_ac + ∂_c g_ab − ∂_a g_bc)   (Christoffel symbols of the first kind,
//           from exact, analytic derivatives of g),
//   Q_a   = y_a + z_as M^s  (4.3): y_a the generalized gravity force Σ_k m_k g · ∂_a X_k,
//           M^s the drive moments, z the drive matrix (identity for direct drives,
//           diag(gear ratio) for geared ones).
// The drive moments follow from (4.2): M^s = z^{sa} (E_a − y_a), E_a = g_ab q̈^b + Γ_abc q̇^b q̇^c.
//
// A second, independent formulation is the recursive Newton–Euler algorithm; both
// give the joint torques τ_a = E_a − y_a and agree to rounding (tested, and against
// KDL). All functions work on the full model q (size model.dof).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cellplan/robot_model.h"

namespace cellplan {

/// Standard gravity in the world frame, m/s².
inline Eigen::Vector3d standard_gravity() { return {0.0, 0.0, -9.80665}; }

/// The terms of (4.1) at one configuration.
struct LagrangeTerms {
  Eigen::MatrixXd metric;                     ///< g_ab
  std::vector<Eigen::MatrixXd> metric_derivative;  ///< [c](a, b) = ∂_c g_ab
  std::vector<Eigen::MatrixXd> christoffel;   ///< [a](b, c) = Γ_abc
  Eigen::VectorXd gravity_force;              ///< y_a = Σ_k m_k g · ∂_a X_k
};

/// g_ab, ∂_c g_ab, Γ_abc and y_a at q.
LagrangeTerms lagrange_terms(const RobotModel& model, const Eigen::VectorXd& q,
                             const Eigen::Vector3d& gravity);

/// The metric g_ab(q) alone (no derivatives).
Eigen::MatrixXd mass_matrix(const RobotModel& model, const Eigen::VectorXd& q);

/// Joint torques τ = E − y by the Lagrange form (4.1)-(4.2).
Eigen::VectorXd inverse_dynamics_lagrange(const RobotModel& model, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                          const Eigen::Vector3d& gravity);

/// Scratch of the recursive Newton–Euler algorithm, sized once from a model.
struct RneaData {
  explicit RneaData(const RobotModel& model);
  std::vector<Pose> X_WL;
  std::vector<Eigen::Vector3d> w, dw, a;   ///< per link: ω, ω̇, acceleration of the origin (W)
  std::vector<Eigen::Vector3d> f, n;       ///< per link: force and moment about its origin
  std::vector<Eigen::Vector3d> axis, origin;  ///< per joint, in W
  Eigen::VectorXd tau;
};

/// Joint torques by recursive Newton–Euler (world-frame form). No allocation when
/// `data` is reused.
const Eigen::VectorXd& inverse_dynamics_rnea(const RobotModel& model, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                             const Eigen::Vector3d& gravity, RneaData& data);

/// Drive moments M^s = z^{sa} τ_a for a diagonal drive matrix z = diag(ratios).
inline Eigen::VectorXd drive_moments(const Eigen::VectorXd& joint_torques, const Eigen::VectorXd& ratios) {
  return joint_torques.cwiseQuotient(ratios);
}

}  // namespace cellplan
