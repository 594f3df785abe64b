// The workspace of the paper arm's wrist against the analytic annulus of reach.
#include "cellplan/workspace.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_support.h"

namespace cellplan {
namespace {

/// The wrist P reaches (r, ζ) of the arm's plane (r may be negative: behind the column)
/// iff a 2R solution has q2 ∈ [−π/2, π/2] (q3 ∈ [0, 2π] takes both elbows).
bool wrist_reachable_in_plane(double r, double zeta) {
  using testing::kL1;
  using testing::kL2;
  using testing::kL3;
  const double x = r, y = zeta - kL1;
  const double c = (x * x + y * y - kL2 * kL2 - kL3 * kL3) / (2 * kL2 * kL3);
  if (std::abs(c) > 1) return false;
  const double e = std::acos(c);
  for (double rel : {e, -e}) {
    double q2 = std::atan2(y, x) - std::atan2(kL3 * std::sin(rel), kL2 + kL3 * std::cos(rel));
    q2 -= 2 * M_PI * std::floor((q2 + M_PI) / (2 * M_PI));
    if (q2 >= -M_PI / 2 && q2 <= M_PI / 2) return true;
  }
  return false;
}

/// The column turns a full circle: (r ≥ 0, ζ) is reached from either side of the axis.
bool wrist_reachable(double r, double zeta) { return wrist_reachable_in_plane(r, zeta) || wrist_reachable_in_plane(-r, zeta); }

TEST(Workspace, PaperArmWristSectionMatchesTheAnnulusCutByTheLimits) {
  const Cell& cell = testing::paper_cell();
  WorkspaceOptions opt;
  opt.samples = 200000;
  opt.resolution = 0.02;
  opt.link = cell.robot.link_index("hand");  // the wrist P
  const Workspace w = sample_workspace(cell.robot, cell.group, opt);
  ASSERT_EQ(w.points.size(), 200000u);
  // Every sample within the annulus |L2 − L3| ≤ |P − shoulder| ≤ L2 + L3.
  for (const Eigen::Vector3d& p : w.points) {
    const double d = std::hypot(std::hypot(p.x(), p.y()), p.z() - testing::kL1);
    EXPECT_GE(d, 0.1 - 1e-9);
    EXPECT_LE(d, 0.5 + 1e-9);
  }
  // The section against the analytic set, cell by cell, away from its boundary by the
  // sampling resolution: reachable cells are occupied, unreachable ones empty.
  int compared = 0, wrong = 0;
  const double res = opt.resolution;
  for (double r = res / 2; r < 0.6; r += res) {
    for (double z = -0.2 + res / 2; z < 1.1; z += res) {
      bool inner = true, outer = true;  // the cell and its neighbourhood agree
      for (double dr : {-res, 0.0, res}) {
        for (double dz : {-res, 0.0, res}) {
          const bool in = wrist_reachable(std::max(0.0, r + dr), z + dz);
          inner &= in;
          outer &= !in;
        }
      }
      if (!inner && !outer) continue;
      ++compared;
      if (w.section_contains(r, z) != inner) ++wrong;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace cellplan
