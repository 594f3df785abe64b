#include "cellplan/dynamics.h"

#include <cassert>

#include "cellplan/forward_kinematics.h"

namespace cellplan {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// World axis and origin of every movable joint, and which joints move which link.
struct JointGeometry {
  std::vector<Eigen::Vector3d> axis, origin;  ///< per q index
  std::vector<bool> revolute;
  /// supports[l][a]: joint a lies on the path from the root to link l.
  std::vector<std::vector<bool>> supports;
  /// before[a][c]: joint c lies on the path to joint a's parent link (moves joint a).
  std::vector<std::vector<bool>> before;
};

JointGeometry joint_geometry(const RobotModel& model, const std::vector<Pose>& X_WL) {
  const int n = model.dof;
  JointGeometry g;
  g.axis.resize(static_cast<std::size_t>(n));
  g.origin.resize(static_cast<std::size_t>(n));
  g.revolute.resize(static_cast<std::size_t>(n));
  g.supports.assign(model.links.size(), std::vector<bool>(static_cast<std::size_t>(n), false));
  g.before.assign(static_cast<std::size_t>(n), std::vector<bool>(static_cast<std::size_t>(n), false));
  for (const Joint& j : model.joints) {  // parents before children
    const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
    g.supports[c] = g.supports[p];
    if (j.q_index < 0) continue;
    const auto a = static_cast<std::size_t>(j.q_index);
    const Pose X_WJ = X_WL[p] * j.X_PJ;
    g.axis[a] = X_WJ.linear() * j.axis;
    g.origin[a] = X_WJ.translation();
    g.revolute[a] = j.type != JointType::kPrismatic;
    g.before[a] = g.supports[p];
    g.supports[c][a] = true;
  }
  return g;
}

}  // namespace

LagrangeTerms lagrange_terms(const RobotModel& model, const Eigen::VectorXd& q,
                             const Eigen::Vector3d& gravity) {
  const int n = model.dof;
  KinematicsData kin(model);
  forward_kinematics(model, q, kin);
  const JointGeometry G = joint_geometry(model, kin.X_WL);

  LagrangeTerms out;
  out.metric = Eigen::MatrixXd::Zero(n, n);
  out.metric_derivative.assign(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(n, n));
  out.gravity_force = Eigen::VectorXd::Zero(n);

  // ∂_c z_a and ∂_c o_a: nonzero when joint c moves joint a.
  auto d_axis = [&](int c, int a) -> Eigen::Vector3d {
    if (!G.before[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)] || !G.revolute[static_cast<std::size_t>(c)]) return Eigen::Vector3d::Zero();
    return G.axis[static_cast<std::size_t>(c)].cross(G.axis[static_cast<std::size_t>(a)]);
  };
  auto d_point = [&](int c, const Eigen::Vector3d& p, bool moved) -> Eigen::Vector3d {
    if (!moved) return Eigen::Vector3d::Zero();
    const auto cc = static_cast<std::size_t>(c);
    return G.revolute[cc] ? Eigen::Vector3d(G.axis[cc].cross(p - G.origin[cc])) : G.axis[cc];
  };

  Eigen::Matrix3Xd Jv(3, n), Jw(3, n), dJv(3, n), dJw(3, n);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Inertial& in = model.links[l].inertial;
    if (in.mass <= 0 && in.I_Com_L.isZero()) continue;
    const Pose& X = kin.X_WL[l];
    const Eigen::Vector3d com = X * in.p_LCom;
    const Eigen::Matrix3d I = X.linear() * in.I_Com_L * X.linear().transpose();
    const auto& sup = G.supports[l];
    Jv.setZero();
    Jw.setZero();
    for (int a = 0; a < n; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      if (!sup[aa]) continue;
      if (G.revolute[aa]) {
        Jv.col(a) = G.axis[aa].cross(com - G.origin[aa]);
        Jw.col(a) = G.axis[aa];
      } else {
        Jv.col(a) = G.axis[aa];
      }
    }
    out.metric.noalias() += in.mass * Jv.transpose() * Jv + Jw.transpose() * I * Jw;
    out.gravity_force.noalias() += in.mass * Jv.transpose() * gravity;

    for (int c = 0; c < n; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      if (!sup[cc]) continue;  // q_c does not move link l
      const Eigen::Vector3d dcom = Jv.col(c);
      const Eigen::Matrix3d dI = G.revolute[cc] ? Eigen::Matrix3d(skew(G.axis[cc]) * I - I * skew(G.axis[cc]))
                                                : Eigen::Matrix3d::Zero();
      dJv.setZero();
      dJw.setZero();
      for (int a = 0; a < n; ++a) {
        const auto aa = static_cast<std::size_t>(a);
        if (!sup[aa]) continue;
        const Eigen::Vector3d dz = d_axis(c, a);
        if (G.revolute[aa]) {
          const Eigen::Vector3d dorigin = d_point(c, G.origin[aa], G.before[aa][cc]);
          dJv.col(a) = dz.cross(com - G.origin[aa]) + G.axis[aa].cross(dcom - dorigin);
          dJw.col(a) = dz;
        } else {
          dJv.col(a) = dz;
        }
      }
      Eigen::MatrixXd& dg = out.metric_derivative[cc];
      const Eigen::MatrixXd mv = in.mass * dJv.transpose() * Jv;
      const Eigen::MatrixXd mw = dJw.transpose() * I * Jw;
      dg.noalias() += mv + mv.transpose() + mw + mw.transpose() + Jw.transpose() * dI * Jw;
    }
  }
  // Γ_abc = ½ (∂_b g_ac + ∂_c g_ab − ∂_a g_bc).
  out.christoffel.assign(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(n, n));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      for (int c = 0; c < n; ++c) {
        out.christoffel[static_cast<std::size_t>(a)](b, c) =
            0.5 * (out.metric_derivative[static_cast<std::size_t>(b)](a, c) +
                   out.metric_derivative[static_cast<std::size_t>(c)](a, b) -
                   out.metric_derivative[static_cast<std::size_t>(a)](b, c));
      }
    }
  }
  return out;
}

Eigen::MatrixXd mass_matrix(const RobotModel& model, const Eigen::VectorXd& q) {
  const int n = model.dof;
  KinematicsData kin(model);
  forward_kinematics(model, q, kin);
  const JointGeometry G = joint_geometry(model, kin.X_WL);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix3Xd Jv(3, n), Jw(3, n);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Inertial& in = model.links[l].inertial;
    const Pose& X = kin.X_WL[l];
    const Eigen::Vector3d com = X * in.p_LCom;
    const Eigen::Matrix3d I = X.linear() * in.I_Com_L * X.linear().transpose();
    Jv.setZero();
    Jw.setZero();
    for (int a = 0; a < n; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      if (!G.supports[l][aa]) continue;
      if (G.revolute[aa]) {
        Jv.col(a) = G.axis[aa].cross(com - G.origin[aa]);
        Jw.col(a) = G.axis[aa];
      } else {
        Jv.col(a) = G.axis[aa];
      }
    }
    g.noalias() += in.mass * Jv.transpose() * Jv + Jw.transpose() * I * Jw;
  }
  return g;
}

Eigen::VectorXd inverse_dynamics_lagrange(const RobotModel& model, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                          const Eigen::Vector3d& gravity) {
  const LagrangeTerms L = lagrange_terms(model, q, gravity);
  Eigen::VectorXd E = L.metric * qdd;  // (4.2)
  for (int a = 0; a < model.dof; ++a) E[a] += qd.dot(L.christoffel[static_cast<std::size_t>(a)] * qd);
  return E - L.gravity_force;
}

RneaData::RneaData(const RobotModel& model)
    : X_WL(model.links.size(), Pose::Identity()),
      w(model.links.size()), dw(model.links.size()), a(model.links.size()),
      f(model.links.size()), n(model.links.size()),
      axis(model.joints.size()), origin(model.joints.size()), tau(model.dof) {}

const Eigen::VectorXd& inverse_dynamics_rnea(const RobotModel& model, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                             const Eigen::Vector3d& gravity, RneaData& d) {
  const auto root = static_cast<std::size_t>(model.root_link);
  d.X_WL[root] = Pose::Identity();
  d.w[root].setZero();
  d.dw[root].setZero();
  d.a[root] = -gravity;  // gravity as an upward acceleration of the base
  // Forward: velocities and accelerations, parents before children.
  for (std::size_t ji = 0; ji < model.joints.size(); ++ji) {
    const Joint& j = model.joints[ji];
    const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
    const Eigen::Matrix3d R_WJ = d.X_WL[p].linear() * j.X_PJ.linear();
    const Eigen::Vector3d o = d.X_WL[p].linear() * j.X_PJ.translation() + d.X_WL[p].translation();
    // The joint origin o is fixed in the parent (and, for a rotary joint, in the child).
    const Eigen::Vector3d ro = o - d.X_WL[p].translation();
    const Eigen::Vector3d a_o = d.a[p] + d.dw[p].cross(ro) + d.w[p].cross(d.w[p].cross(ro));
    d.origin[ji] = o;
    if (j.q_index < 0) {
      d.X_WL[c].linear() = R_WJ;
      d.X_WL[c].translation() = o;
      d.w[c] = d.w[p];
      d.dw[c] = d.dw[p];
      d.a[c] = a_o;
      continue;
    }
    const Eigen::Vector3d z = R_WJ * j.axis;
    d.axis[ji] = z;
    const double x = q[j.q_index], v = qd[j.q_index], acc = qdd[j.q_index];
    if (j.type == JointType::kPrismatic) {
      d.X_WL[c].linear() = R_WJ;
      d.X_WL[c].translation() = o + z * x;
      const Eigen::Vector3d r = d.X_WL[c].translation() - o;
      d.w[c] = d.w[p];
      d.dw[c] = d.dw[p];
      d.a[c] = a_o + d.dw[p].cross(r) + d.w[p].cross(d.w[p].cross(r)) + 2.0 * d.w[p].cross(z * v) + z * acc;
    } else {
      d.X_WL[c].linear() = R_WJ * Eigen::AngleAxisd(x, j.axis).toRotationMatrix();
      d.X_WL[c].translation() = o;
      d.w[c] = d.w[p] + z * v;
      d.dw[c] = d.dw[p] + z * acc + d.w[p].cross(z * v);
      d.a[c] = a_o;  // the child origin is the joint origin
    }
  }
  // Net wrench of each link about its origin (inertia applied in the link frame).
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Inertial& in = model.links[l].inertial;
    if (in.mass == 0.0 && in.I_Com_L.isZero(0.0)) {
      d.f[l].setZero();
      d.n[l].setZero();
      continue;
    }
    const Eigen::Matrix3d& R = d.X_WL[l].linear();
    const Eigen::Vector3d rc = R * in.p_LCom;
    const Eigen::Vector3d a_com = d.a[l] + d.dw[l].cross(rc) + d.w[l].cross(d.w[l].cross(rc));
    const Eigen::Vector3d w_L = R.transpose() * d.w[l], dw_L = R.transpose() * d.dw[l];
    const Eigen::Vector3d n_L = in.I_Com_L * dw_L + w_L.cross(in.I_Com_L * w_L);
    const Eigen::Vector3d F = in.mass * a_com;
    d.f[l] = F;
    d.n[l] = R * n_L + rc.cross(F);
  }
  // Backward: children pass their wrench to the parent.
  for (std::size_t ji = model.joints.size(); ji-- > 0;) {
    const Joint& j = model.joints[ji];
    const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
    if (j.q_index >= 0) {
      d.tau[j.q_index] = j.type == JointType::kPrismatic
                             ? d.axis[ji].dot(d.f[c])
                             : d.axis[ji].dot(d.n[c] + (d.X_WL[c].translation() - d.origin[ji]).cross(d.f[c]));
    }
    const Eigen::Vector3d r = d.X_WL[c].translation() - d.X_WL[p].translation();
    d.f[p] += d.f[c];
    d.n[p] += d.n[c] + r.cross(d.f[c]);
  }
  return d.tau;
}

}  // namespace cellplan
