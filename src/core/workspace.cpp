#include "cellplan/workspace.h"

#include <cmath>

#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"

namespace cellplan {

bool Workspace::section_contains(double r, double zeta) const {
  const long i = static_cast<long>(std::floor((r - r_min) / resolution));
  const long j = static_cast<long>(std::floor((zeta - zeta_min) / resolution));
  if (i < 0 || j < 0 || i >= static_cast<long>(occupied.size())) return false;
  const auto& col = occupied[static_cast<std::size_t>(i)];
  return j < static_cast<long>(col.size()) && col[static_cast<std::size_t>(j)] != 0;
}

Workspace sample_workspace(const RobotModel& model, const PlanningGroup& group, const WorkspaceOptions& options) {
  Workspace w;
  w.resolution = options.resolution;
  const int link = options.link >= 0 ? options.link : group.tool_link;
  KinematicsData kin(model);
  Rng rng(options.seed);
  Eigen::VectorXd q(group.dof());
  w.points.reserve(static_cast<std::size_t>(options.samples));
  for (int s = 0; s < options.samples; ++s) {
    for (int a = 0; a < group.dof(); ++a) {
      const double lo = std::isfinite(group.limits.lower()[a]) ? group.limits.lower()[a] : -M_PI;
      const double hi = std::isfinite(group.limits.upper()[a]) ? group.limits.upper()[a] : M_PI;
      q[a] = rng.uniform(lo, hi);
    }
    forward_kinematics(model, group.to_full(q), kin);
    w.points.push_back(kin.X_WL[static_cast<std::size_t>(link)].translation());
  }
  double r_max = 0, zeta_max = -HUGE_VAL;
  w.zeta_min = HUGE_VAL;
  for (const Eigen::Vector3d& p : w.points) {
    r_max = std::max(r_max, std::hypot(p.x(), p.y()));
    w.zeta_min = std::min(w.zeta_min, p.z());
    zeta_max = std::max(zeta_max, p.z());
  }
  w.r_min = 0;
  const auto nr = static_cast<std::size_t>(std::floor(r_max / w.resolution)) + 1;
  const auto nz = static_cast<std::size_t>(std::floor((zeta_max - w.zeta_min) / w.resolution)) + 1;
  w.occupied.assign(nr, std::vector<std::uint8_t>(nz, 0));
  for (const Eigen::Vector3d& p : w.points) {
    const auto i = static_cast<std::size_t>(std::floor(std::hypot(p.x(), p.y()) / w.resolution));
    const auto j = static_cast<std::size_t>(std::floor((p.z() - w.zeta_min) / w.resolution));
    w.occupied[std::min(i, nr - 1)][std::min(j, nz - 1)] = 1;
  }
  return w;
}

}  // namespace cellplan
