// The shipped six-axis robots as the makers publish them: joint ranges and speeds from the
// data sheets, the total mass equal to the data sheet's weight, and link shapes that leave
// no gap at any joint (each pair of links joined by a joint overlaps in every
// configuration), so a cell's clearance is measured to the arm as built, not to boxes
// floating apart.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/triangle_mesh.h"
#include "cellplan/urdf_loader.h"
#include "fcl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

struct DataSheet {
  std::string urdf;
  double weight;  ///< kg
  std::vector<double> lower_deg, upper_deg, speed_deg_s;
};

// KUKA KR AGILUS sixx specification (KR 6 R700 sixx) and ABB IRB 2400 product
// specification (IRB 2400/10).
const std::vector<DataSheet> kSheets = {
    {"cells/robots/kuka_kr6_r700_sixx.urdf", 50.0, {-170, -190, -120, -185, -120, -350}, {170, 45, 156, 185, 120, 350},
     {360, 300, 360, 381, 388, 615}},
    {"cells/robots/abb_irb2400.urdf", 380.0, {-180, -100, -60, -200, -120, -400}, {180, 110, 65, 200, 120, 400},
     {150, 150, 150, 360, 360, 450}},
};

using testing::Bvh;
using testing::bvh_of;

TEST(RobotData, LimitsSpeedsAndWeightAreTheDataSheets) {
  for (const DataSheet& sheet : kSheets) {
    const RobotModel m = load_urdf(testing::source_path(sheet.urdf));
    ASSERT_EQ(m.dof, 6) << sheet.urdf;
    double mass = 0;
    for (const Link& l : m.links) mass += l.inertial.mass;
    EXPECT_NEAR(mass, sheet.weight, 1e-9) << sheet.urdf;
    for (int a = 0; a < 6; ++a) {
      EXPECT_NEAR(m.limits.lower()[a] * 180 / M_PI, sheet.lower_deg[static_cast<std::size_t>(a)], 1e-4) << sheet.urdf << " axis " << a + 1;
      EXPECT_NEAR(m.limits.upper()[a] * 180 / M_PI, sheet.upper_deg[static_cast<std::size_t>(a)], 1e-4) << sheet.urdf << " axis " << a + 1;
      EXPECT_NEAR(m.limits.velocity()[a] * 180 / M_PI, sheet.speed_deg_s[static_cast<std::size_t>(a)], 1e-4) << sheet.urdf << " axis " << a + 1;
      EXPECT_GT(m.limits.effort()[a], 0) << "every drive has a torque limit";
    }
    for (const Link& l : m.links) {
      if (l.collision.empty()) continue;
      EXPECT_GT(l.inertial.mass, 0) << l.name;
      const Eigen::Vector3d I = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertial.I_Com_L).eigenvalues();
      EXPECT_GT(I.minCoeff(), 0) << l.name;
      EXPECT_LE(I[2], I[0] + I[1] + 1e-12) << l.name << ": the inertia of a body";
    }
  }
}

TEST(RobotData, NoGapAtAnyJointInAnyConfiguration) {
  Rng rng(7);
  for (const DataSheet& sheet : kSheets) {
    const RobotModel m = load_urdf(testing::source_path(sheet.urdf));
    std::vector<std::vector<std::pair<std::shared_ptr<Bvh>, Pose>>> shapes(m.links.size());
    for (std::size_t l = 0; l < m.links.size(); ++l) {
      for (const Geometry& g : m.links[l].collision) shapes[l].emplace_back(bvh_of(geometry_mesh(g)), g.X_LG);
    }
    KinematicsData kin(m);
    int joints_checked = 0;
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(m.dof);
      if (trial > 0) {
        for (int a = 0; a < m.dof; ++a) q[a] = rng.uniform(m.limits.lower()[a], m.limits.upper()[a]);
      }
      forward_kinematics(m, q, kin);
      for (const Joint& j : m.joints) {
        const auto& pa = shapes[static_cast<std::size_t>(j.parent_link)];
        const auto& ch = shapes[static_cast<std::size_t>(j.child_link)];
        if (pa.empty() || ch.empty()) continue;
        double d = HUGE_VAL;
        for (const auto& [A, XA] : pa) {
          for (const auto& [B, XB] : ch) {
            fcl::DistanceRequestd request;
            fcl::DistanceResultd result;
            fcl::distance(A.get(), kin.X_WL[static_cast<std::size_t>(j.parent_link)] * XA, B.get(),
                          kin.X_WL[static_cast<std::size_t>(j.child_link)] * XB, request, result);
            d = std::min(d, std::max(0.0, result.min_distance));
          }
        }
        EXPECT_EQ(d, 0.0) << sheet.urdf << ": a gap of " << d << " m at " << j.name << " (trial " << trial << ")";
        if (trial == 0) ++joints_checked;
      }
    }
    EXPECT_EQ(joints_checked, 6) << sheet.urdf << ": every axis joins two links with geometry";
  }
}

}  // namespace
}  // namespace cellplan
