// The workspace (the paper's inverse use of (1.6)): the set of positions of a link's
// origin (by default the guided point) reachable within the joint limits, sampled.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/robot_model.h"

namespace cellplan {

struct WorkspaceOptions {
  int samples = 50000;         ///< seeded uniform samples of the group's joint ranges
  double resolution = 0.01;    ///< m, cell size of the r–ζ section
  std::uint64_t seed = 1;
  int link = -1;               ///< link whose origin is sampled; -1: the tool link
};

struct Workspace {
  std::vector<Eigen::Vector3d> points;  ///< positions in W
  // The section in the r–ζ plane (r = distance from the world z axis, ζ = height):
  // occupied[i][j] for r in [r_min + i·res, ...), ζ in [zeta_min + j·res, ...).
  double r_min = 0, zeta_min = 0, resolution = 0.01;
  std::vector<std::vector<std::uint8_t>> occupied;

  bool section_contains(double r, double zeta) const;
};

Workspace sample_workspace(const RobotModel& model, const PlanningGroup& group, const WorkspaceOptions& options);

}  // namespace cellplan
