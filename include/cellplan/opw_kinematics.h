// Analytic inverse kinematics of ortho-parallel six-axis arms with a spherical wrist
// (the OPW parameterisation of Brandstötter, Angerer and Hofbaur, 2014): a1, a2, b,
// c1..c4, per-joint offsets and sign corrections. Joint value q_i = θ_i·sign_i − offset_i
// maps the canonical OPW angle θ_i to the robot's joint; IK returns all 8 solutions
// (shoulder left/right × elbow up/down × wrist flip).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/frames.h"

namespace cellplan {

struct RobotModel;
struct PlanningGroup;

struct OpwParameters {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  std::array<double, 6> offsets{};
  std::array<double, 6> signs{1, 1, 1, 1, 1, 1};
};

/// Pose of the flange (the OPW end frame) for joint values q.
Pose opw_forward(const OpwParameters& p, const double* q);

struct OpwSolution {
  std::array<double, 6> q;
  bool valid = false;          ///< false: the pose is out of reach for this branch
  bool wrist_singular = false; ///< θ5 ≈ 0: θ4 and θ6 are coupled (their sum is what counts)
};

/// All 8 branches for the flange pose X. Invalid branches are marked, not dropped:
/// ALL 8 SLOTS ARE ALWAYS WRITTEN.
std::array<OpwSolution, 8> opw_inverse(const OpwParameters& p, const Pose& X);

/// How far (m, and rad as matrix entries) an analytic model (OPW or UR parameters) may
/// differ from the URDF's forward kinematics and still be used: the makers' URDFs print
/// π and π/2 rounded (Motoman's GP7: `3.1415926`, `-1.570796`, off by 3.3e-7), which no
/// parameter set reproduces exactly. Every analytic solution is then refined on the
/// URDF's own kinematics (closed_form_solutions), so FK(IK(x)) = x holds on the URDF to
/// the numeric solver's precision; a larger difference is a wrong model, refused.
inline constexpr double kAnalyticModelTolerance = 1e-6;

/// The configurations the analytic models are derived on: `count` seeded ones inside the
/// group's limits, ranges wider than one turn clamped to (−π, π).
std::vector<Eigen::VectorXd> derivation_configurations(const PlanningGroup& group, std::uint64_t seed, int count = 24);

/// OPW parameters of a six-joint chain, read off its forward kinematics: for every choice
/// of signs and of offsets in {0, ±π/2, π} of joints 1–3 the flange position is linear in
/// (a1, a2, b, c1, c2, c3, c4), fitted by least squares on seeded configurations; joints
/// 4–6 are then matched on the whole pose. Accepted only if the forward kinematics agree
/// to kAnalyticModelTolerance and the inverse recovers every sample configuration. std::nullopt, with the
/// reason in *why_not, when the chain is not ortho-parallel with a spherical wrist whose
/// tool frame is the OPW flange frame.
std::optional<OpwParameters> derive_opw_parameters(const RobotModel& model, const PlanningGroup& group,
                                                   std::string* why_not);

/// An OPW arm as a URDF describes it: the parameters and where the URDF's flange link
/// sits in the OPW end frame (the base is the URDF's).
struct OpwModel {
  OpwParameters parameters;
  SolverFrames frames;
};

/// derive_opw_parameters, and where it fails because the URDF's flange link is not the
/// OPW flange frame (a package without tool0: its last link's frame has x, not z, along
/// the last axis, or sits off it), the fit again with the end frame's offset across the
/// last axis and its rotation free: the flange position is then the wrist centre + c4 ·
/// the last axis + the offset (linear in all of them), the rotation read off one sample
/// and checked on all. Frames are the identity when the first succeeds.
std::optional<OpwModel> derive_opw_model(const RobotModel& model, const PlanningGroup& group, std::string* why_not);

}  // namespace cellplan
