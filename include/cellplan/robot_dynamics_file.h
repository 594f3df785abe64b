// robot.dynamics: FILE — the masses, centres of mass and inertias of links and the
// efforts of joints where a robot's URDF gives none (ROS-Industrial's support packages
// ship no <inertial> and effort="0"), from the data sheet or a CAD estimate:
//
//   links:
//     link_1: {mass: 3.4, com: [0, -0.03, 0.12], inertia: [0.02, 0.02, 0.005, 0, 0, 0]}
//   joints:
//     joint_a1: {effort: 176}
//
// inertia is [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass in the link's frame
// (kg·m²), com in the link's frame (m), effort in N·m (N for a prismatic joint). A value
// here replaces the URDF's; plan.json's dynamics_sources says for every moving link and
// joint whether its numbers came from the URDF, this file, or nowhere.
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>

namespace cellplan {

struct LinkDynamics {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> inertia = Eigen::Matrix<double, 6, 1>::Zero();  ///< ixx, iyy, izz, ixy, ixz, iyz
  int line = 0;
};

struct RobotDynamicsFile {
  std::string path;
  std::map<std::string, LinkDynamics> links;
  std::map<std::string, double> efforts;
  std::map<std::string, int> effort_lines;
};

/// Reads and checks the file (types, finite numbers in the URDF's ranges, a body's
/// inertia). Throws InputError naming the file, line and field.
RobotDynamicsFile read_robot_dynamics_file(const std::string& path);

/// The URDF text with the file's inertials and efforts written in. A link or joint the
/// URDF does not have is an InputError naming the file's line (a file of another robot).
std::string supplement_urdf(const std::string& urdf_text, const std::string& urdf_path, const RobotDynamicsFile& dynamics);

}  // namespace cellplan
