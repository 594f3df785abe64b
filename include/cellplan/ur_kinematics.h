// Analytic inverse kinematics of the Universal Robots arms (UR3/5/10/16/20, CB3 and
// e-Series): six revolute joints, three parallel axes (2, 3, 4) and an offset wrist, so
// no spherical wrist and no OPW. The arm is given by its Denavit–Hartenberg parameters
// as Universal Robots publishes them (d1, a2, a3, d4, d5, d6, with α = π/2, 0, 0, π/2,
// −π/2, 0); the joint values are the controller's, frame 0 is the controller's `base`
// and frame 6 its tool flange (ur_description's `base` and `tool0`). The closed form
// follows the geometry of the parallel axes: θ1 from the wrist-2 position's offset d4
// from the shoulder plane, θ5 from the flange position, θ6 from the orientation, θ2, θ3,
// θ4 as a planar three-link arm. Eight branches: shoulder left/right × wrist up/down ×
// elbow up/down.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "cellplan/frames.h"

namespace cellplan {

struct UrParameters {
  double d1 = 0, a2 = 0, a3 = 0, d4 = 0, d5 = 0, d6 = 0;
};

/// Pose of the flange in the base frame for joint values q (6 of them).
Pose ur_forward(const UrParameters& p, const double* q);

struct UrSolution {
  std::array<double, 6> q{};
  bool valid = false;           ///< false: this branch does not reach the pose
  bool wrist_singular = false;  ///< |sin θ5| < 1e-6: axes 4 and 6 (nearly) align; at sin θ5 = 0, θ6 is chosen 0
};

/// All 8 branches for the flange pose X, angles in (−π, π]. Invalid branches are marked,
/// not dropped: all 8 slots are always written.
std::array<UrSolution, 8> ur_inverse(const UrParameters& p, const Pose& X);

struct RobotModel;
struct PlanningGroup;

/// A UR arm as a URDF describes it: the parameters and where the solver's base and end
/// frame sit on the URDF's chain.
struct UrModel {
  UrParameters parameters;
  SolverFrames frames;
};

/// The UR parameters of a six-joint chain read off its forward kinematics, with the
/// solver's base turned about axis 1 by a multiple of 90° against the URDF's base link
/// (ur_description's base_link: π) and any fixed flange frame: the axes are tested for
/// the UR structure (2, 3, 4 parallel and perpendicular to 1; 5 perpendicular to 4 and
/// 6), the lengths and the frames' offsets fitted by least squares on seeded
/// configurations (the flange position is linear in them), the flange rotation read off
/// one sample. Accepted only if the whole pose agrees to kAnalyticModelTolerance and the
/// inverse recovers every sample. std::nullopt, with the failed test in *why_not.
std::optional<UrModel> derive_ur_model(const RobotModel& model, const PlanningGroup& group, std::string* why_not);

}  // namespace cellplan
