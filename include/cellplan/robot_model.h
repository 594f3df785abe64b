// The robot as a kinematic tree: an immutable model (Pinocchio's model/data split).
// Built by the URDF loader (io) or by hand; read-only once built, so threads can
// share it. Results of algorithms go into data objects (see forward_kinematics.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cellplan/frames.h"
#include "cellplan/joint_limits.h"
#include "cellplan/opw_kinematics.h"
#include "cellplan/ur_kinematics.h"

namespace cellplan {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

const char* to_string(JointType type);

/// Mass properties of a link: mass, centre of mass and the inertia tensor about
/// the centre of mass, both expressed in the link frame.
struct Inertial {
  double mass = 0.0;
  Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_Com_L = Eigen::Matrix3d::Zero();
};

struct TriangleMesh;

/// Collision geometry of a link or an object, kept for the collision stage.
struct Geometry {
  enum class Shape { kBox, kCylinder, kSphere, kMesh };
  Shape shape = Shape::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< kBox: full edge lengths
  double radius = 0.0;                                 ///< kCylinder, kSphere
  double length = 0.0;                                 ///< kCylinder (along local z)
  std::string mesh_path;                               ///< kMesh: absolute path
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  std::shared_ptr<const TriangleMesh> mesh;  ///< kMesh: the loaded triangles (unscaled)
  Pose X_LG = Pose::Identity();  ///< geometry frame in the link frame
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root link
  Inertial inertial;
  std::vector<Geometry> collision;
};

/// A joint between parent and child link. The child frame at configuration q is
/// X_PC(q) = X_PJ * motion(axis, q).
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_PJ = Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
  int q_index = -1;  ///< index into the model's q, -1 for fixed joints
};

/// Immutable kinematic tree. Joints are ordered so that every joint's parent link
/// is the root or the child of an earlier joint (forward kinematics is one pass).
struct RobotModel {
  std::string name;
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root_link = 0;
  int dof = 0;           ///< number of movable joints (size of q)
  JointLimits limits;    ///< of the movable joints, in q order
  std::vector<int> joint_of_q;  ///< joint index of each q entry
  /// False when a link moved by a joint has no inertial (ROS-Industrial packages ship
  /// none): the drive torques are then unknown — no torque limit, no torque figure.
  bool dynamics_known = true;
  /// What the model's source left open (an unknown effort, missing inertials), for the
  /// plan's warnings.
  std::vector<std::string> warnings;

  int link_index(const std::string& link_name) const;  ///< -1 if absent
};

/// The joints that move the guided frame: the path from the root link to the tool
/// link. ELMO, MINPATH and time scaling work on these "group" coordinates; movable
/// joints off the path are held at their home value.
struct GeneratedKinematics;

struct PlanningGroup {
  int tool_link = -1;  ///< the guided frame T: the TCP when the cell has a tool
  /// Where the analytic (OPW) and compiled kinematics, which know the arm from its base
  /// to its flange, meet the world: X_WT = X_WB · X_BF(q) · X_FT. The generic code needs
  /// neither: the base pose and the tool are part of the model's tree (place_base,
  /// attach_tool). mounted says that X_WB or X_FT is not the identity.
  int flange_link = -1;
  Pose X_WB = Pose::Identity();
  Pose X_FT = Pose::Identity();
  bool mounted = false;
  /// Compiled closed-form kinematics of this group, when selected (verified against
  /// the generic code by the cell loader); tool_pose_and_jacobian then uses it.
  const GeneratedKinematics* generated = nullptr;
  std::vector<int> chain_joints;  ///< joint indices from root to tool (fixed included)
  std::vector<int> q_indices;     ///< model q index of each group coordinate
  std::vector<std::string> joint_names;
  JointLimits limits;             ///< limits of the group coordinates
  Eigen::VectorXd q_home;         ///< full model q used for joints off the path

  int dof() const { return static_cast<int>(q_indices.size()); }
  /// Full model configuration from group coordinates.
  Eigen::VectorXd to_full(const Eigen::VectorXd& q_group) const;
};

/// A tool fixed to a flange link: its geometry and mass properties in the flange frame,
/// and its tool centre point X_FT.
struct ToolDescription {
  std::string name = "tool";
  int flange_link = -1;
  Pose X_FT = Pose::Identity();
  Inertial inertial;                ///< about the tool's centre of mass, flange axes
  std::vector<Geometry> collision;  ///< X_LG relative to the flange
};

/// Places the robot's root link at X_WB in the world. The root frame becomes the world
/// frame: the joints leaving the root, the root's geometry and its inertia are expressed
/// in W, so forward kinematics, dynamics and collision need no special case.
void place_base(RobotModel& model, const Pose& X_WB);

/// Adds the tool as a link fixed to its flange (carrying its geometry and mass) and the
/// TCP as a massless frame link fixed to the tool; returns the TCP link's index. The
/// names `<name>` and `<name>_tcp` must be new (InputError otherwise).
int attach_tool(RobotModel& model, const ToolDescription& tool);

/// The model with a rigid body (mass properties in `link`'s frame, inertia about its
/// own centre of mass) fixed to `link`: the link's inertial becomes the combined one.
RobotModel with_payload(const RobotModel& model, int link, const Inertial& body);

/// Max group dof supported by the fixed-size ELMO workspace.
constexpr int kMaxGroupDof = 12;

/// Builds the planning group of tool_link. Returns std::nullopt if the link does
/// not exist. Throws InputError if the chain has more than kMaxGroupDof joints.
/// Group coordinate a turns (a revolute or continuous joint): q and q + 2π place its
/// links alike, and its unit is the radian (a prismatic one's the metre).
bool rotary_coordinate(const RobotModel& model, const PlanningGroup& group, int a);

std::optional<PlanningGroup> make_planning_group(const RobotModel& model,
                                                 const std::string& tool_link);

}  // namespace cellplan
