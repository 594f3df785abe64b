#include "cellplan/path_dynamics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace cellplan {

namespace {

// Midpoint-radius ("ball") arithmetic: a value m ± r, r ≥ 0 componentwise. Products
// enclose exactly: (m1 ± r1)(m2 ± r2) ⊂ m1 m2 ± (|m1| r2 + r1 (|m2| + r2)).
struct BScalar {
  double m = 0, r = 0;
};
struct BVec {
  Eigen::Vector3d m = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
};
struct BMat {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity(), r = Eigen::Matrix3d::Zero();
};

inline BVec operator+(const BVec& a, const BVec& b) { return {a.m + b.m, a.r + b.r}; }
inline BVec& operator+=(BVec& a, const BVec& b) {
  a.m += b.m;
  a.r += b.r;
  return a;
}
inline BVec point(const Eigen::Vector3d& v) { return {v, Eigen::Vector3d::Zero()}; }

inline BVec operator*(const BMat& M, const BVec& v) {
  return {M.m * v.m, M.m.cwiseAbs() * v.r + M.r * (v.m.cwiseAbs() + v.r)};
}
inline BVec operator*(const BMat& M, const Eigen::Vector3d& v) { return {M.m * v, M.r * v.cwiseAbs()}; }
inline BVec operator*(const Eigen::Matrix3d& P, const BVec& v) { return {P * v.m, P.cwiseAbs() * v.r}; }
inline BMat operator*(const BMat& A, const BMat& B) {
  return {A.m * B.m, A.m.cwiseAbs() * B.r + A.r * (B.m.cwiseAbs() + B.r)};
}
inline BMat operator*(const BMat& A, const Eigen::Matrix3d& P) { return {A.m * P, A.r * P.cwiseAbs()}; }
inline BMat transpose(const BMat& A) { return {A.m.transpose(), A.r.transpose()}; }

inline BVec scale(const BVec& v, const BScalar& s) {
  return {v.m * s.m, v.m.cwiseAbs() * s.r + v.r * (std::abs(s.m) + s.r)};
}
inline BVec scale(const BVec& v, double s) { return {v.m * s, v.r * std::abs(s)}; }

inline Eigen::Vector3d cross_abs(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return {u.y() * v.z() + u.z() * v.y(), u.z() * v.x() + u.x() * v.z(), u.x() * v.y() + u.y() * v.x()};
}
inline BVec cross(const BVec& a, const BVec& b) {
  return {a.m.cross(b.m), cross_abs(a.m.cwiseAbs(), b.r) + cross_abs(a.r, b.m.cwiseAbs() + b.r)};
}
inline BScalar dot(const BVec& a, const BVec& b) {
  return {a.m.dot(b.m), a.m.cwiseAbs().dot(b.r) + a.r.dot(b.m.cwiseAbs() + b.r)};
}

inline BScalar ball(const Interval& x) { return {x.mid(), x.radius()}; }

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Rotation about the unit `axis` by every angle in [mid − r, mid + r]: R(mid)·R(δ),
/// |δ| ≤ r, with R(δ) = I + sin δ K + (1 − cos δ) K².
BMat rotation_ball(const Eigen::Vector3d& axis, const BScalar& angle) {
  const Eigen::Matrix3d Rm = Eigen::AngleAxisd(angle.m, axis).toRotationMatrix();
  const double r = angle.r;
  const double sin_r = r < M_PI / 2 ? std::sin(r) : 1.0;
  const double one_minus_cos = r < M_PI ? 1.0 - std::cos(r) : 2.0;
  const Eigen::Matrix3d K = skew(axis), K2 = K * K;
  BMat d;
  d.m = Eigen::Matrix3d::Identity() + 0.5 * one_minus_cos * K2;
  d.r = sin_r * K.cwiseAbs() + 0.5 * one_minus_cos * K2.cwiseAbs();
  BMat out;
  out.m = Rm * d.m;
  out.r = Rm.cwiseAbs() * d.r;
  return out;
}

inline Interval to_interval(const BScalar& x) { return {x.m - x.r, x.m + x.r}; }

}  // namespace

PathDynamicsBounds path_dynamics_bounds(const RobotModel& model, const PlanningGroup& group,
                                        const std::vector<Interval>& q_box, const std::vector<Interval>& dq_box,
                                        const std::vector<Interval>& ddq_box, const Eigen::Vector3d& gravity) {
  const std::size_t L = model.links.size(), J = model.joints.size();
  // Group coordinate of each model q index (−1: held at home, at rest).
  std::vector<int> group_of_q(static_cast<std::size_t>(model.dof), -1);
  for (int i = 0; i < group.dof(); ++i) group_of_q[static_cast<std::size_t>(group.q_indices[static_cast<std::size_t>(i)])] = i;

  // Kinematics once for the box of q: link rotations, joint axes and the origin offsets.
  std::vector<BMat> R(L);
  std::vector<BVec> axis(J), ro(J), rc(J);  // per joint: z (W), parent origin → joint origin, parent → child origin
  std::vector<BScalar> x(J);
  const auto root = static_cast<std::size_t>(model.root_link);
  R[root] = BMat{};
  for (std::size_t ji = 0; ji < J; ++ji) {
    const Joint& j = model.joints[ji];
    const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
    const BMat R_WJ = R[p] * Eigen::Matrix3d(j.X_PJ.linear());
    ro[ji] = R[p] * Eigen::Vector3d(j.X_PJ.translation());
    if (j.q_index < 0) {
      R[c] = R_WJ;
      rc[ji] = ro[ji];
      continue;
    }
    const int gi = group_of_q[static_cast<std::size_t>(j.q_index)];
    x[ji] = gi >= 0 ? ball(q_box[static_cast<std::size_t>(gi)]) : BScalar{group.q_home[j.q_index], 0.0};
    axis[ji] = R_WJ * j.axis;
    if (j.type == JointType::kPrismatic) {
      R[c] = R_WJ;
      rc[ji] = ro[ji] + scale(axis[ji], x[ji]);
    } else {
      R[c] = R_WJ * rotation_ball(j.axis, x[ji]);
      rc[ji] = ro[ji];
    }
  }

  // One Newton–Euler pass for joint rates v, accelerations acc and gravity. Without
  // rates the angular velocities vanish (and without accelerations ω̇ too): those terms
  // are left out rather than multiplied by zero balls.
  thread_local std::vector<BVec> w, dw, a, f, nn;
  w.assign(L, BVec{});
  dw.assign(L, BVec{});
  a.assign(L, BVec{});
  f.assign(L, BVec{});
  nn.assign(L, BVec{});
  auto pass = [&](const std::vector<Interval>* v_box, const std::vector<Interval>* a_box, const Eigen::Vector3d& g) {
    std::vector<Interval> tau(static_cast<std::size_t>(group.dof()));
    const bool moving = v_box != nullptr, accelerating = a_box != nullptr || moving;
    w[root] = BVec{};
    dw[root] = BVec{};
    a[root] = point(-g);
    auto rate = [&](const std::vector<Interval>* box, int q_index) -> BScalar {
      const int gi = group_of_q[static_cast<std::size_t>(q_index)];
      return box && gi >= 0 ? ball((*box)[static_cast<std::size_t>(gi)]) : BScalar{};
    };
    for (std::size_t ji = 0; ji < J; ++ji) {
      const Joint& j = model.joints[ji];
      const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
      BVec a_o = a[p];
      if (accelerating) a_o += cross(dw[p], ro[ji]);
      if (moving) a_o += cross(w[p], cross(w[p], ro[ji]));
      if (j.q_index < 0) {
        w[c] = w[p];
        dw[c] = dw[p];
        a[c] = a_o;
        continue;
      }
      const BScalar acc = rate(a_box, j.q_index);
      if (j.type == JointType::kPrismatic) {
        w[c] = w[p];
        dw[c] = dw[p];
        a[c] = a_o + scale(axis[ji], acc);
        if (moving) {
          const BVec r = scale(axis[ji], x[ji]);
          const BVec zv = scale(axis[ji], rate(v_box, j.q_index));
          a[c] += cross(dw[p], r) + cross(w[p], cross(w[p], r)) + scale(cross(w[p], zv), 2.0);
        } else if (accelerating) {
          a[c] += cross(dw[p], scale(axis[ji], x[ji]));
        }
      } else {
        if (moving) {
          const BVec zv = scale(axis[ji], rate(v_box, j.q_index));
          w[c] = w[p] + zv;
          dw[c] = dw[p] + scale(axis[ji], acc) + cross(w[p], zv);
        } else {
          w[c] = w[p];
          dw[c] = accelerating ? dw[p] + scale(axis[ji], acc) : dw[p];
        }
        a[c] = a_o;
      }
    }
    for (std::size_t l = 0; l < L; ++l) {
      const Inertial& in = model.links[l].inertial;
      if (in.mass == 0.0 && in.I_Com_L.isZero(0.0)) {
        f[l] = BVec{};
        nn[l] = BVec{};
        continue;
      }
      const BVec r = R[l] * in.p_LCom;
      BVec a_com = a[l];
      if (accelerating) a_com += cross(dw[l], r);
      if (moving) a_com += cross(w[l], cross(w[l], r));
      const BVec F = scale(a_com, in.mass);
      f[l] = F;
      nn[l] = cross(r, F);
      if (accelerating) {
        const BMat Rt = transpose(R[l]);
        BVec n_L = in.I_Com_L * (Rt * dw[l]);
        if (moving) {
          const BVec w_L = Rt * w[l];
          n_L += cross(w_L, in.I_Com_L * w_L);
        }
        nn[l] += R[l] * n_L;
      }
    }
    for (std::size_t ji = J; ji-- > 0;) {
      const Joint& j = model.joints[ji];
      const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
      if (j.q_index >= 0) {
        const int gi = group_of_q[static_cast<std::size_t>(j.q_index)];
        // A revolute joint's child origin is the joint origin: τ = z · n.
        const BScalar t = j.type == JointType::kPrismatic ? dot(axis[ji], f[c]) : dot(axis[ji], nn[c]);
        if (gi >= 0) tau[static_cast<std::size_t>(gi)] = to_interval(t);
      }
      f[p] += f[c];
      nn[p] += nn[c] + cross(rc[ji], f[c]);
    }
    return tau;
  };
  PathDynamicsBounds out;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  out.g = pass(nullptr, nullptr, gravity);
  out.a = pass(nullptr, &dq_box, zero);
  out.b = pass(&dq_box, &ddq_box, zero);
  return out;
}

}  // namespace cellplan
