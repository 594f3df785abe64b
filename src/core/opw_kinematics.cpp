#include "cellplan/opw_kinematics.h"

#include <cmath>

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
  auto acos_c = [](double x) { return std::acos(std::clamp(x, -1.0, 1.0)); };
  const double th2[4] = {-acos_c(a_front) + std::atan2(nx1, dz), acos_c(a_front) + std::atan2(nx1, dz),
                         -acos_c(a_back) - std::atan2(nb, dz), acos_c(a_back) - std::atan2(nb, dz)};
  const double th3[4] = {acos_c(e_front) - psi, -acos_c(e_front) - psi, acos_c(e_back) - psi, -acos_c(e_back) - psi};
  for (int arm = 0; arm < 4; ++arm) {
    const double q1 = th1[arm / 2], q2 = th2[arm], q3 = th3[arm];
    const bool ok = arm < 2 ? ok_front : ok_back;
    const double sa = std::sin(q1), ca = std::cos(q1), s23 = std::sin(q2 + q3), c23 = std::cos(q2 + q3);
    // The wrist: Rce = R0cᵀ R; θ5 from its (2,2) entry, θ4 and θ6 from its third column and row.
    const double m = R(0, 2) * s23 * ca + R(1, 2) * s23 * sa + R(2, 2) * c23;  // cos θ5
    double q4 = std::atan2(R(1, 2) * ca - R(0, 2) * sa, R(0, 2) * c23 * ca + R(1, 2) * c23 * sa - R(2, 2) * s23);
    double q5 = std::atan2(std::sqrt(std::max(0.0, 1 - m * m)), m);
    double q6 = std::atan2(R(0, 1) * s23 * ca + R(1, 1) * s23 * sa + R(2, 1) * c23,
                           -R(0, 0) * s23 * ca - R(1, 0) * s23 * sa - R(2, 0) * c23);
    // Wrist singularity (sin θ5 ≈ 0): the axes of joints 4 and 6 line up and only θ4 + θ6
    // (θ5 = 0) or θ6 − θ4 (θ5 = π) is determined; take θ4 = 0 and θ6 from the wrist
    // rotation Rce = R0cᵀ R directly, so the pose stays exact.
    const bool singular = std::sqrt(std::max(0.0, 1 - m * m)) < 1e-6;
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

}  // namespace cellplan
