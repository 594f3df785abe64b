#include "cellplan/ur_kinematics.h"

#include <algorithm>
#include <cmath>

namespace cellplan {

namespace {

/// One standard Denavit–Hartenberg link: Rz(θ) Tz(d) Tx(a) Rx(α).
Pose dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Pose X = Pose::Identity();
  X.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
  X.translation() << a * ct, a * st, d;
  return X;
}

constexpr double kAlpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};

std::array<double, 6> d_of(const UrParameters& p) { return {p.d1, 0, 0, p.d4, p.d5, p.d6}; }
std::array<double, 6> a_of(const UrParameters& p) { return {0, p.a2, p.a3, 0, 0, 0}; }

Pose link(const UrParameters& p, int i, double theta) {
  return dh(theta, d_of(p)[static_cast<std::size_t>(i)], a_of(p)[static_cast<std::size_t>(i)], kAlpha[i]);
}

double wrap(double x) {
  x = std::remainder(x, 2 * M_PI);
  return x <= -M_PI ? x + 2 * M_PI : x;
}

}  // namespace

Pose ur_forward(const UrParameters& p, const double* q) {
  Pose X = Pose::Identity();
  for (int i = 0; i < 6; ++i) X = X * link(p, i, q[i]);
  return X;
}

std::array<UrSolution, 8> ur_inverse(const UrParameters& p, const Pose& X) {
  std::array<UrSolution, 8> out{};
  const Eigen::Matrix3d& R = X.linear();
  const Eigen::Vector3d p06 = X.translation();
  // The origin of frame 5 lies d4 off the plane of the parallel axes 2–4.
  const Eigen::Vector3d p05 = p06 - p.d6 * R.col(2);
  const double r = std::hypot(p05.x(), p05.y());
  const double psi = std::atan2(p05.y(), p05.x());
  const bool shoulder_ok = r >= std::abs(p.d4) - 1e-12 && r > 0;
  const double phi = shoulder_ok ? std::acos(std::clamp(p.d4 / r, -1.0, 1.0)) : 0.0;
  const double th1[2] = {psi + phi + M_PI / 2, psi - phi + M_PI / 2};
  for (int s = 0; s < 2; ++s) {
    const double q1 = th1[s], s1 = std::sin(q1), c1 = std::cos(q1);
    // The flange's offset along axis 2 is d4 + d6 cos θ5 ... up to the sign of the axis.
    const double c5 = (p06.x() * s1 - p06.y() * c1 - p.d4) / p.d6;
    const bool wrist_ok = shoulder_ok && std::abs(c5) <= 1 + 1e-12;
    const double a5 = std::acos(std::clamp(c5, -1.0, 1.0));
    for (int w = 0; w < 2; ++w) {
      const double q5 = w == 0 ? a5 : -a5, s5 = std::sin(q5);
      double q6 = 0;
      const bool singular = std::abs(s5) < 1e-6;  // flagged; θ6 still solved where it is defined
      if (std::abs(s5) > 1e-12) {
        // Rows of R are the base axes seen from the flange.
        q6 = std::atan2((-R(0, 1) * s1 + R(1, 1) * c1) / s5, (R(0, 0) * s1 - R(1, 0) * c1) / s5);
      }
      // The planar arm: frame 3's origin seen from frame 1.
      const Pose T14 = link(p, 0, q1).inverse(Eigen::Isometry) * X * link(p, 5, q6).inverse(Eigen::Isometry) *
                       link(p, 4, q5).inverse(Eigen::Isometry);
      const Eigen::Vector3d p13 = T14 * Eigen::Vector3d(0, -p.d4, 0);
      const double l2 = p13.squaredNorm(), l = std::sqrt(l2);
      const double c3 = (l2 - p.a2 * p.a2 - p.a3 * p.a3) / (2 * p.a2 * p.a3);
      const bool elbow_ok = wrist_ok && std::abs(c3) <= 1 + 1e-12 && l > 0;
      const double a3 = std::acos(std::clamp(c3, -1.0, 1.0));
      for (int e = 0; e < 2; ++e) {
        UrSolution& sol = out[static_cast<std::size_t>(4 * s + 2 * w + e)];
        const double q3 = e == 0 ? a3 : -a3;
        const double q2 =
            elbow_ok ? -std::atan2(p13.y(), -p13.x()) + std::asin(std::clamp(p.a3 * std::sin(q3) / l, -1.0, 1.0)) : 0.0;
        const Pose T34 = (link(p, 1, q2) * link(p, 2, q3)).inverse(Eigen::Isometry) * T14;
        const double q4 = std::atan2(T34.linear()(1, 0), T34.linear()(0, 0));
        sol.q = {wrap(q1), wrap(q2), wrap(q3), wrap(q4), wrap(q5), wrap(q6)};
        sol.wrist_singular = singular;
        sol.valid = elbow_ok;
        if (sol.valid) {
          // Guards the branch choices above against a pose the arm only nearly reaches.
          const Pose Y = ur_forward(p, sol.q.data());
          sol.valid = (Y.matrix() - X.matrix()).cwiseAbs().maxCoeff() < 1e-7;
        }
      }
    }
  }
  return out;
}

}  // namespace cellplan
