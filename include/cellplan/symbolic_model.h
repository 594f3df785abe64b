// LAGRANGE, formal-analytic: the kinematics and equations of motion of a robot in
// closed form (GiNaC), as the paper's LAGRANGE derived them in PL/1-FORMAC (Bild 9,
// Bild 14): forward kinematics f(q) of the guided frame, the goal function F(q, λ) of
// (1.9) and its Jacobian, the metric g_ab(q), the Christoffel symbols Γ_abc(q) and the
// generalized gravity forces.
//
// Derivation: every joint transform is exact (Rodrigues' formula in cos q, sin q;
// URDF rotations with entries that are integers to 1e-12 are made exact), the centre
// of mass X_k and rotation R_k of each link follow by products, and
//   g_ab = Σ_k m_k ∂_a X_k · ∂_b X_k + tr(∂_a R_k ϑ_k ∂_b R_kᵀ)
// with ϑ_k = ½ tr(Θ_k) I − Θ_k the Binet inertia tensor (the paper's TH), by exact
// differentiation; Γ_abc = ½ (∂_b g_ac + ∂_c g_ab − ∂_a g_bc); Q_a = Σ_k m_k g · ∂_a X_k.
// Trigonometric simplification: expanded polynomials in sin q_a, cos q_a with
// sin² q_a replaced by 1 − cos² q_a.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <ginac/ginac.h>

#include "cellplan/robot_model.h"

namespace cellplan {

struct SymbolicOptions {
  /// Keep link offsets, masses, centres of mass, inertia-tensor entries and g as
  /// symbols (as the paper's A, B, C, D, M(k), TH(k,i,j), GE), else the URDF's numbers.
  bool symbols = false;
  bool dynamics = true;  ///< derive g, Γ, Q (else kinematics only)
};

struct SymbolicModel {
  std::string robot;
  std::vector<std::string> joint_names;
  std::vector<GiNaC::symbol> q;          ///< q1 .. qn
  GiNaC::matrix p_WT{3, 1};              ///< position of the guided point
  GiNaC::matrix R_WT{3, 3};              ///< orientation of the guided frame
  GiNaC::matrix J{6, 1};                 ///< geometric Jacobian (6 × n)
  GiNaC::matrix metric{1, 1};            ///< g_ab
  std::vector<GiNaC::matrix> christoffel;  ///< [a](b, c) = Γ_abc
  GiNaC::matrix gravity{1, 1};           ///< Q_a (gravity part; the drive moments add z M)
  /// The symbols and the numbers they stand for (symbols mode).
  std::vector<std::pair<GiNaC::symbol, double>> parameters;
  GiNaC::symbol g{"g"};                  ///< gravity's magnitude (symbols mode)
};

/// Derives the model of the planning group (movable joints off the chain held at 0).
SymbolicModel symbolic_model(const RobotModel& model, const PlanningGroup& group, const SymbolicOptions& options);

/// The goal function (1.9) F(q, λ) = Σ_i (X_i − f_i)² [+ Σ_ij (E_ij − f_ij)²] with
/// symbols X1..X3 (and E11..E33 when `with_rotation`).
GiNaC::ex goal_function(const SymbolicModel& m, bool with_rotation);

/// Expanded, sin² → 1 − cos² reduced, collected.
GiNaC::ex trig_simplify(const GiNaC::ex& e);

/// The equations as readable text (the paper's printout style), LaTeX, or C++ source
/// of functions for FK, tool Jacobian, mass matrix, Christoffel symbols and gravity in
/// namespace cellplan::generated::<name>.
std::string equations_text(const SymbolicModel& m);
std::string equations_latex(const SymbolicModel& m);
std::string equations_cpp(const SymbolicModel& m, const std::string& name);

/// Numeric value of an expression at q (and the parameters' numbers).
double evaluate(const SymbolicModel& m, const GiNaC::ex& e, const Eigen::VectorXd& q);

}  // namespace cellplan
