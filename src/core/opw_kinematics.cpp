#include "cellplan/opw_kinematics.h"

#include <cmath>

#include <Eigen/Dense>

#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/robot_model.h"

namespace cellplan {

Pose opw_forward(const OpwParameters& p, const double* qs) {
  double q[6];
  for (int i = 0; i < 6; ++i) q[i] = qs[i] * p.signs[static_cast<std::size_t>(i)] - p.offsets[static_cast<std::size_t>(i)];
  const double psi3 = std::atan2(p.a2, p.c3), k = std::hypot(p.a2, p.c3);
  // Wrist centre in the shoulder plane, then turned by θ1.
  const double cx1 = p.c2 * std::sin(q[1]) + k * std::sin(q[1] + q[2] + psi3) + p.a1;
  const double cy1 = p.b;
  const double cz1 = p.c2 * std::cos(q[1]) + k * std::cos(q[1] + q[2] + psi3);
  const Eigen::Vector3d c(cx1 * std::cos(q[0]) - cy1 * std::sin(q[0]), cx1 * std::sin(q[0]) + cy1 * std::cos(q[0]), cz1 + p.c1);
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s23 = std::sin(q[1] + q[2]), c23 = std::cos(q[1] + q[2]);
  Eigen::Matrix3d R0c;
  R0c << c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0, c23;
  const double s4 = std::sin(q[3]), c4 = std::cos(q[3]), s5 = std::sin(q[4]), c5 = std::cos(q[4]), s6 = std::sin(q[5]),
               c6 = std::cos(q[5]);
  Eigen::Matrix3d Rce;  // the spherical wrist: Rz(θ4) Ry(θ5) Rz(θ6)
  Rce << c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5, s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5,
      -s5 * c6, s5 * s6, c5;
  Pose X = Pose::Identity();
  X.linear() = R0c * Rce;
  X.translation() = c + p.c4 * X.linear().col(2);
  return X;
}

std::array<OpwSolution, 8> opw_inverse(const OpwParameters& p, const Pose& X) {
  std::array<OpwSolution, 8> out{};
  const Eigen::Matrix3d& R = X.linear();
  const Eigen::Vector3d c = X.translation() - p.c4 * R.col(2);  // wrist centre
  const double nx1 = std::sqrt(std::max(0.0, c.x() * c.x() + c.y() * c.y() - p.b * p.b)) - p.a1;
  const double t1 = std::atan2(c.y(), c.x()), t2 = std::atan2(p.b, nx1 + p.a1);
  const double th1[2] = {t1 - t2, t1 + t2 - M_PI};  // shoulder: front, back
  const double dz = c.z() - p.c1;
  const double s1sq = nx1 * nx1 + dz * dz;          // front: wrist centre from the shoulder
  const double nb = nx1 + 2 * p.a1, s2sq = nb * nb + dz * dz;  // back
  const double kappa2 = p.a2 * p.a2 + p.c3 * p.c3, c2sq = p.c2 * p.c2;
  const double s1 = std::sqrt(s1sq), s2 = std::sqrt(s2sq);
  const double psi = std::atan2(p.a2, p.c3), k2 = 2 * p.c2 * std::sqrt(kappa2);
  // Law of cosines for the shoulder (θ2) and the elbow (θ3), four arm branches.
  const double a_front = (s1sq + c2sq - kappa2) / (2 * s1 * p.c2), a_back = (s2sq + c2sq - kappa2) / (2 * s2 * p.c2);
  const double e_front = (s1sq - c2sq - kappa2) / k2, e_back = (s2sq - c2sq - kappa2) / k2;
  const bool ok_front = std::abs(a_front) <= 1 + 1e-12 && std::abs(e_front) <= 1 + 1e-12;
  const bool ok_back = std::abs(a_back) <= 1 + 1e-12 && std::abs(e_back) <= 1 + 1e-12;
  // Each transcendental once (the file is built with -fno-math-errno, so the compiler
  // may also merge a sin and a cos of one angle into one sincos).
  auto acos_c = [](double x) { return std::acos(std::clamp(x, -1.0, 1.0)); };
  const double acos_af = acos_c(a_front), acos_ab = acos_c(a_back), acos_ef = acos_c(e_front), acos_eb = acos_c(e_back);
  const double atan_f = std::atan2(nx1, dz), atan_b = std::atan2(nb, dz);
  const double th2[4] = {-acos_af + atan_f, acos_af + atan_f, -acos_ab - atan_b, acos_ab - atan_b};
  const double th3[4] = {acos_ef - psi, -acos_ef - psi, acos_eb - psi, -acos_eb - psi};
  // The sines and cosines of θ1 and θ2 + θ3 by the angle-addition formulas from the
  // lengths already at hand, not from the angles (twelve sines and cosines fewer per pose,
  // for two hypot and five square roots): θ1 = t1 ∓ t2 (− π), t1 and t2 the angles of
  // (c_x, c_y) and (nx1 + a1, b); θ2 + θ3 = φ ∓ (α − ε), α and ε the acos angles, and
  // φ = atan_f − ψ (front) or −atan_b − ψ (back).
  const double rho = std::hypot(c.x(), c.y()), rho2 = std::hypot(p.b, nx1 + p.a1);  // equal where reachable
  const double st1 = rho > 0 ? c.y() / rho : 0, ct1 = rho > 0 ? c.x() / rho : 1;
  const double st2 = rho2 > 0 ? p.b / rho2 : 0, ct2 = rho2 > 0 ? (nx1 + p.a1) / rho2 : 1;
  const double sin1[2] = {st1 * ct2 - ct1 * st2, -(st1 * ct2 + ct1 * st2)};
  const double cos1[2] = {ct1 * ct2 + st1 * st2, -(ct1 * ct2 - st1 * st2)};
  const double kappa = std::sqrt(kappa2), spsi = kappa > 0 ? p.a2 / kappa : 0, cpsi = kappa > 0 ? p.c3 / kappa : 1;
  auto clamp1 = [](double x) { return std::clamp(x, -1.0, 1.0); };
  double s23v[4], c23v[4];
  for (int side = 0; side < 2; ++side) {
    const double a = clamp1(side == 0 ? a_front : a_back), e = clamp1(side == 0 ? e_front : e_back);
    const double sa_ = std::sqrt(std::max(0.0, 1 - a * a)), se = std::sqrt(std::max(0.0, 1 - e * e));
    const double cd = a * e + sa_ * se, sd = sa_ * e - a * se;  // cos, sin of α − ε
    const double r = side == 0 ? s1 : s2, y = side == 0 ? nx1 : nb;
    const double st = r > 0 ? y / r : 0, ct = r > 0 ? dz / r : 1;  // the atan2(y, dz) angle
    // φ = ±t − ψ: front +t, back −t.
    const double sign = side == 0 ? 1.0 : -1.0;
    const double sphi = sign * st * cpsi - ct * spsi, cphi = ct * cpsi + sign * st * spsi;
    // θ2 + θ3 = φ − (α − ε) for the first arm of the side, φ + (α − ε) for the second.
    s23v[2 * side] = sphi * cd - cphi * sd;
    c23v[2 * side] = cphi * cd + sphi * sd;
    s23v[2 * side + 1] = sphi * cd + cphi * sd;
    c23v[2 * side + 1] = cphi * cd - sphi * sd;
  }
  for (int arm = 0; arm < 4; ++arm) {
    const double q1 = th1[arm / 2], q2 = th2[arm], q3 = th3[arm];
    const bool ok = arm < 2 ? ok_front : ok_back;
    const double sa = sin1[arm / 2], ca = cos1[arm / 2], s23 = s23v[arm], c23 = c23v[arm];
    // The wrist: Rce = R0cᵀ R; θ5 from its (2,2) entry, θ4 and θ6 from its third column and row.
    const double m = R(0, 2) * s23 * ca + R(1, 2) * s23 * sa + R(2, 2) * c23;  // cos θ5
    const double sin5 = std::sqrt(std::max(0.0, 1 - m * m));
    double q4 = std::atan2(R(1, 2) * ca - R(0, 2) * sa, R(0, 2) * c23 * ca + R(1, 2) * c23 * sa - R(2, 2) * s23);
    double q5 = std::atan2(sin5, m);
    double q6 = std::atan2(R(0, 1) * s23 * ca + R(1, 1) * s23 * sa + R(2, 1) * c23,
                           -R(0, 0) * s23 * ca - R(1, 0) * s23 * sa - R(2, 0) * c23);
    // Wrist singularity (sin θ5 ≈ 0): the axes of joints 4 and 6 line up and only θ4 + θ6
    // (θ5 = 0) or θ6 − θ4 (θ5 = π) is determined; take θ4 = 0 and θ6 from the wrist
    // rotation Rce = R0cᵀ R directly, so the pose stays exact.
    const bool singular = sin5 < 1e-6;
    if (singular) {
      Eigen::Matrix3d R0c;
      R0c << ca * c23, -sa, ca * s23, sa * c23, ca, sa * s23, -s23, 0, c23;
      const Eigen::Matrix3d Rce = R0c.transpose() * R;
      q4 = 0;
      if (m > 0) {
        q5 = 0;
        q6 = std::atan2(Rce(1, 0), Rce(0, 0));
      } else {
        q5 = M_PI;
        q6 = std::atan2(Rce(1, 0), -Rce(0, 0));
      }
    }
    const double wrist[2][3] = {{q4, q5, q6}, {q4 + M_PI, -q5, q6 - M_PI}};  // flip (at a singularity: the same pose)
    for (int flip = 0; flip < 2; ++flip) {
      OpwSolution& sol = out[static_cast<std::size_t>(arm + 4 * flip)];
      const double theta[6] = {q1, q2, q3, wrist[flip][0], wrist[flip][1], wrist[flip][2]};
      for (int i = 0; i < 6; ++i) {
        sol.q[static_cast<std::size_t>(i)] = (theta[i] + p.offsets[static_cast<std::size_t>(i)]) * p.signs[static_cast<std::size_t>(i)];
      }
      sol.valid = ok && std::isfinite(q4) && std::isfinite(q6);
      sol.wrist_singular = singular;
    }
  }
  return out;
}

namespace {

// Offsets tried per joint: URDFs of industrial arms put their zero at multiples of π/2
// from the OPW zero (upright arm, wrist straight).
constexpr double kOffsetChoices[4] = {0.0, -M_PI / 2, M_PI / 2, M_PI};

// Calls f(signs, offsets) for the 8 × 64 choices of three joints, in a fixed order
// (positive signs and zero offsets first, so the simplest description wins).
template <class F>
bool for_each_choice(F&& f) {
  for (int o = 0; o < 64; ++o) {
    for (int sg = 0; sg < 8; ++sg) {
      std::array<double, 3> signs{}, offsets{};
      for (int i = 0; i < 3; ++i) {
        signs[static_cast<std::size_t>(i)] = (sg >> i) & 1 ? -1.0 : 1.0;
        offsets[static_cast<std::size_t>(i)] = kOffsetChoices[(o >> (2 * i)) & 3];
      }
      if (f(signs, offsets)) return true;
    }
  }
  return false;
}

/// The flange position's columns for a1, a2, b, c1, c2, c3 (the wrist centre, linear in
/// them) at q, joints 1–3 with the given signs and offsets.
Eigen::Matrix<double, 3, 6> wrist_columns(const Eigen::VectorXd& q, const std::array<double, 3>& s13, const std::array<double, 3>& o13) {
  double th[3];
  for (int i = 0; i < 3; ++i) th[i] = q[i] * s13[static_cast<std::size_t>(i)] - o13[static_cast<std::size_t>(i)];
  const double c1 = std::cos(th[0]), s1 = std::sin(th[0]), s2 = std::sin(th[1]), c2 = std::cos(th[1]);
  const double s23 = std::sin(th[1] + th[2]), c23 = std::cos(th[1] + th[2]);
  Eigen::Matrix<double, 3, 6> W;
  W << c1, c1 * c23, -s1, 0, c1 * s2, c1 * s23,  //
      s1, s1 * c23, c1, 0, s1 * s2, s1 * s23,    //
      0, -s23, 0, 1, c2, c23;
  return W;
}

/// OPW parameters from the fitted lengths L (a1, a2, b, c1, c2, c3, c4) and joints 1–3's
/// choice; std::nullopt when the upper arm or forearm has no length.
std::optional<OpwParameters> fitted_parameters(Eigen::VectorXd L, const std::array<double, 3>& s13, const std::array<double, 3>& o13) {
  for (Eigen::Index i = 0; i < L.size(); ++i) {
    if (std::abs(L[i]) < 1e-12) L[i] = 0;
  }
  if (L[4] <= 0 || L[5] * L[5] + L[1] * L[1] <= 0) return std::nullopt;  // upper arm and forearm have length
  OpwParameters p;
  p.a1 = L[0], p.a2 = L[1], p.b = L[2], p.c1 = L[3], p.c2 = L[4], p.c3 = L[5], p.c4 = L[6];
  for (int i = 0; i < 3; ++i) {
    p.signs[static_cast<std::size_t>(i)] = s13[static_cast<std::size_t>(i)];
    p.offsets[static_cast<std::size_t>(i)] = o13[static_cast<std::size_t>(i)];
  }
  return p;
}

bool inverse_recovers(const OpwParameters& p, const std::vector<Eigen::VectorXd>& qs, const std::vector<Pose>& poses) {
  for (std::size_t t = 0; t < qs.size(); ++t) {
    bool found = false;
    for (const OpwSolution& s : opw_inverse(p, poses[t])) {
      if (!s.valid) continue;
      double d = 0;
      for (int a = 0; a < 6; ++a) d = std::max(d, std::abs(std::remainder(s.q[static_cast<std::size_t>(a)] - qs[t][a], 2 * M_PI)));
      if (d < 1e-4) found = true;  // a model off by kAnalyticModelTolerance moves q by about as much
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace

std::vector<Eigen::VectorXd> derivation_configurations(const PlanningGroup& group, std::uint64_t seed, int count) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> qs;
  for (int t = 0; t < count; ++t) {
    Eigen::VectorXd q(group.dof());
    for (int a = 0; a < group.dof(); ++a) {
      const double lo = std::max(group.limits.lower()[a], -M_PI), hi = std::min(group.limits.upper()[a], M_PI);
      q[a] = rng.uniform(lo, hi);
    }
    qs.push_back(q);
  }
  return qs;
}

std::optional<OpwParameters> derive_opw_parameters(const RobotModel& model, const PlanningGroup& group,
                                                   std::string* why_not) {
  auto refuse = [&](const std::string& why) -> std::optional<OpwParameters> {
    if (why_not) *why_not = why;
    return std::nullopt;
  };
  if (group.dof() != 6) return refuse("OPW needs a six-axis chain, this one has " + std::to_string(group.dof()));
  const std::vector<Eigen::VectorXd> qs = derivation_configurations(group, seed_stream::kOpwDerivation);
  std::vector<Pose> poses;
  for (const Eigen::VectorXd& q : qs) poses.push_back(tool_pose(model, group, q));
  const int rows = 3 * static_cast<int>(qs.size());
  Eigen::VectorXd rhs(rows);
  for (std::size_t t = 0; t < qs.size(); ++t) rhs.segment<3>(3 * static_cast<int>(t)) = poses[t].translation();

  std::optional<OpwParameters> result;
  for_each_choice([&](const std::array<double, 3>& s13, const std::array<double, 3>& o13) {
    // Flange position = wrist centre (linear in a1, a2, b, c1, c2, c3) + c4 · tool z axis.
    Eigen::MatrixXd A(rows, 7);
    for (std::size_t t = 0; t < qs.size(); ++t) {
      const int r = 3 * static_cast<int>(t);
      A.block<3, 6>(r, 0) = wrist_columns(qs[t], s13, o13);
      A.block<3, 1>(r, 6) = poses[t].linear().col(2);
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 7) return false;
    const Eigen::VectorXd L = qr.solve(rhs);
    if ((A * L - rhs).cwiseAbs().maxCoeff() > kAnalyticModelTolerance) return false;
    std::optional<OpwParameters> fitted = fitted_parameters(L, s13, o13);
    if (!fitted) return false;
    OpwParameters& p = *fitted;
    return for_each_choice([&](const std::array<double, 3>& s46, const std::array<double, 3>& o46) {
      for (int i = 0; i < 3; ++i) {
        p.signs[static_cast<std::size_t>(i + 3)] = s46[static_cast<std::size_t>(i)];
        p.offsets[static_cast<std::size_t>(i + 3)] = o46[static_cast<std::size_t>(i)];
      }
      for (std::size_t t = 0; t < qs.size(); ++t) {
        if ((opw_forward(p, qs[t].data()).matrix() - poses[t].matrix()).cwiseAbs().maxCoeff() > kAnalyticModelTolerance) {
          return false;
        }
      }
      if (!inverse_recovers(p, qs, poses)) return false;
      result = p;
      return true;
    });
  });
  if (!result) {
    return refuse("no OPW parameters reproduce the URDF's forward kinematics (the chain is not ortho-parallel with a "
                  "spherical wrist, its zero is not a multiple of 90 degrees from the OPW zero, or the tool frame is "
                  "not the flange frame with z along the last axis)");
  }
  return result;
}

std::optional<OpwModel> derive_opw_model(const RobotModel& model, const PlanningGroup& group, std::string* why_not) {
  std::string why;
  if (const std::optional<OpwParameters> direct = derive_opw_parameters(model, group, &why)) return OpwModel{*direct, {}};
  if (group.dof() != 6) {
    if (why_not) *why_not = why;
    return std::nullopt;
  }
  const std::vector<Eigen::VectorXd> qs = derivation_configurations(group, seed_stream::kOpwDerivation);
  std::vector<Pose> poses;
  std::vector<Eigen::Vector3d> axis6;
  Eigen::Matrix<double, 6, 6> J;
  for (const Eigen::VectorXd& q : qs) {
    Pose X;
    tool_pose_and_jacobian(model, group, q, X, J);
    poses.push_back(X);
    axis6.push_back(J.col(5).tail<3>().normalized());
  }
  // The last axis in the flange link's frame (fixed there), and two directions across it.
  const Eigen::Vector3d u = poses[0].linear().transpose() * axis6[0];
  const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  const int rows = 3 * static_cast<int>(qs.size());
  Eigen::VectorXd rhs(rows);
  for (std::size_t t = 0; t < qs.size(); ++t) rhs.segment<3>(3 * static_cast<int>(t)) = poses[t].translation();
  std::optional<OpwModel> result;
  for_each_choice([&](const std::array<double, 3>& s13, const std::array<double, 3>& o13) {
    Eigen::MatrixXd A(rows, 9);
    for (std::size_t t = 0; t < qs.size(); ++t) {
      const int r = 3 * static_cast<int>(t);
      A.block<3, 6>(r, 0) = wrist_columns(qs[t], s13, o13);
      A.block<3, 1>(r, 6) = axis6[t];
      A.block<3, 1>(r, 7) = poses[t].linear() * e1;
      A.block<3, 1>(r, 8) = poses[t].linear() * e2;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 9) return false;
    const Eigen::VectorXd L = qr.solve(rhs);
    if ((A * L - rhs).cwiseAbs().maxCoeff() > kAnalyticModelTolerance) return false;
    std::optional<OpwParameters> fitted = fitted_parameters(L.head<7>(), s13, o13);
    if (!fitted) return false;
    OpwParameters& p = *fitted;
    return for_each_choice([&](const std::array<double, 3>& s46, const std::array<double, 3>& o46) {
      if (o46[2] != 0.0) return false;  // joint 6's offset is the end frame's turn about its axis
      for (int i = 0; i < 3; ++i) {
        p.signs[static_cast<std::size_t>(i + 3)] = s46[static_cast<std::size_t>(i)];
        p.offsets[static_cast<std::size_t>(i + 3)] = o46[static_cast<std::size_t>(i)];
      }
      SolverFrames frames;
      frames.X_EF = opw_forward(p, qs[0].data()).inverse(Eigen::Isometry) * poses[0];
      frames.X_EF.linear() = nearest_rotation(frames.X_EF.linear());
      std::vector<Pose> at_end;
      for (std::size_t t = 0; t < qs.size(); ++t) {
        const Pose Y = opw_forward(p, qs[t].data()) * frames.X_EF;
        if ((Y.matrix() - poses[t].matrix()).cwiseAbs().maxCoeff() > kAnalyticModelTolerance) return false;
        at_end.push_back(poses[t] * frames.X_EF.inverse(Eigen::Isometry));
      }
      if (!inverse_recovers(p, qs, at_end)) return false;
      result = OpwModel{p, frames};
      return true;
    });
  });
  if (!result) {
    if (why_not) {
      *why_not = why + "; nor with the flange link's frame fixed anywhere on the last axis' end (its offset across the "
                       "axis and its rotation free)";
    }
    return std::nullopt;
  }
  return result;
}

}  // namespace cellplan
