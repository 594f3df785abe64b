#include "cellplan/ur_kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Dense>

#include "cellplan/forward_kinematics.h"
#include "cellplan/opw_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/robot_model.h"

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

namespace {

std::string degrees_text(double rad) {
  std::ostringstream o;
  o.precision(3);
  o << rad * 180 / M_PI;
  return o.str();
}

/// A rotation taking the base's z to `z` (the smallest one; the identity for z = e_z).
Eigen::Matrix3d align_z(const Eigen::Vector3d& z) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
}

}  // namespace

std::optional<UrModel> derive_ur_model(const RobotModel& model, const PlanningGroup& group, std::string* why_not) {
  auto refuse = [&](const std::string& why) -> std::optional<UrModel> {
    if (why_not) *why_not = why;
    return std::nullopt;
  };
  if (group.dof() != 6) return refuse("the UR solver needs a six-axis chain, this one has " + std::to_string(group.dof()));
  // The axes at the zero configuration, in the URDF's base.
  Pose X0;
  Eigen::Matrix<double, 6, 6> J;
  tool_pose_and_jacobian(model, group, Eigen::VectorXd::Zero(6), X0, J);
  std::array<Eigen::Vector3d, 6> z;
  for (int i = 0; i < 6; ++i) {
    if (J.col(i).tail<3>().norm() < 0.5) return refuse("joint " + std::to_string(i + 1) + " is not revolute");
    z[static_cast<std::size_t>(i)] = J.col(i).tail<3>().normalized();
  }
  constexpr double kAxisTolerance = 1e-6;
  auto angle = [&](int a, int b) { return std::acos(std::clamp(z[static_cast<std::size_t>(a)].dot(z[static_cast<std::size_t>(b)]), -1.0, 1.0)); };
  auto perpendicular = [&](int a, int b) { return std::abs(angle(a, b) - M_PI / 2) < kAxisTolerance; };
  auto parallel = [&](int a, int b) { return std::abs(std::remainder(angle(a, b), M_PI)) < kAxisTolerance; };
  for (const auto& [a, b] : {std::pair{1, 2}, std::pair{2, 3}}) {
    if (!parallel(a, b)) {
      return refuse("axes " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " are not parallel (" + degrees_text(angle(a, b)) +
                    "° apart at the zero configuration; a UR arm's shoulder, elbow and wrist-1 axes are)");
    }
  }
  for (const auto& [a, b] : {std::pair{0, 1}, std::pair{3, 4}, std::pair{4, 5}}) {
    if (!perpendicular(a, b)) {
      return refuse("axes " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " are not perpendicular (" + degrees_text(angle(a, b)) +
                    "° at the zero configuration, as a UR arm's are)");
    }
  }
  const std::vector<Eigen::VectorXd> qs = derivation_configurations(group, seed_stream::kUrDerivation);
  std::vector<Pose> poses;
  for (const Eigen::VectorXd& q : qs) poses.push_back(tool_pose(model, group, q));
  // For a base rotation R0 the flange position is linear in the six lengths, the base
  // offset (x, y in the solver's base; along axis 1 it is d1's) and the flange offset
  // (x, y in the end frame; along axis 6 it is d6's).
  const Eigen::Matrix3d R_align = align_z(z[0]);
  double best = std::numeric_limits<double>::infinity();
  std::optional<UrModel> result;
  for (int k = 0; k < 4 && !result; ++k) {
    const Eigen::Matrix3d R0 = R_align * Eigen::AngleAxisd(k * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const int rows = 3 * static_cast<int>(qs.size());
    Eigen::MatrixXd A(rows, 10);
    Eigen::VectorXd rhs(rows);
    for (std::size_t t = 0; t < qs.size(); ++t) {
      const int r = 3 * static_cast<int>(t);
      for (int i = 0; i < 6; ++i) {
        UrParameters unit;
        double* lengths[6] = {&unit.d1, &unit.a2, &unit.a3, &unit.d4, &unit.d5, &unit.d6};
        *lengths[i] = 1;
        A.block<3, 1>(r, i) = ur_forward(unit, qs[t].data()).translation();
      }
      const Eigen::Matrix3d R_S = ur_forward(UrParameters{}, qs[t].data()).linear();
      A.block<3, 1>(r, 6) = Eigen::Vector3d::UnitX();
      A.block<3, 1>(r, 7) = Eigen::Vector3d::UnitY();
      A.block<3, 1>(r, 8) = R_S.col(0);
      A.block<3, 1>(r, 9) = R_S.col(1);
      rhs.segment<3>(r) = R0.transpose() * poses[t].translation();
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 10) continue;
    Eigen::VectorXd L = qr.solve(rhs);
    const double residual = (A * L - rhs).cwiseAbs().maxCoeff();
    best = std::min(best, residual);
    if (residual > kAnalyticModelTolerance) continue;
    for (int i = 0; i < 10; ++i) {
      if (std::abs(L[i]) < 1e-12) L[i] = 0;
    }
    UrModel m;
    m.parameters = {L[0], L[1], L[2], L[3], L[4], L[5]};
    if (m.parameters.a2 == 0 || m.parameters.a3 == 0 || m.parameters.d6 == 0) continue;
    m.frames.X_BS.linear() = R0;
    m.frames.X_BS.translation() = R0 * Eigen::Vector3d(L[6], L[7], 0);
    const Pose X_SE0 = ur_forward(m.parameters, qs[0].data());
    m.frames.X_EF.translation() = Eigen::Vector3d(L[8], L[9], 0);
    m.frames.X_EF.linear() = (R0 * X_SE0.linear()).transpose() * poses[0].linear();
    m.frames.X_EF.linear() = nearest_rotation(m.frames.X_EF.linear());  // after the rounding of one sample
    bool fits = true;
    for (std::size_t t = 0; t < qs.size() && fits; ++t) {
      const Pose Y = m.frames.X_BS * ur_forward(m.parameters, qs[t].data()) * m.frames.X_EF;
      fits = (Y.matrix() - poses[t].matrix()).cwiseAbs().maxCoeff() <= kAnalyticModelTolerance;
      if (!fits) continue;
      // The inverse recovers the sample (a model off by the tolerance moves q about as much).
      const Pose X_SE = m.frames.X_BS.inverse(Eigen::Isometry) * poses[t] * m.frames.X_EF.inverse(Eigen::Isometry);
      bool found = false;
      for (const UrSolution& s : ur_inverse(m.parameters, X_SE)) {
        double d = 0;
        for (int a = 0; a < 6; ++a) d = std::max(d, std::abs(std::remainder(s.q[static_cast<std::size_t>(a)] - qs[t][a], 2 * M_PI)));
        found = found || (s.valid && d < 1e-4);
      }
      fits = found;
    }
    if (fits) result = m;
  }
  if (!result) {
    std::ostringstream why;
    why << "the axes have the UR structure, but no UR parameters reproduce the URDF's flange positions with the "
           "solver's base turned about axis 1 by a multiple of 90° (best fit off by "
        << best << " m; the URDF's joint zero may differ from the UR zero, or the wrist is not a UR wrist)";
    return refuse(why.str());
  }
  return result;
}

}  // namespace cellplan
