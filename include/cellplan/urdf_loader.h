// Robot model from URDF (urdfdom): revolute, continuous, prismatic and fixed
// joints; position, velocity and effort limits; inertials; collision geometry.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/robot_model.h"

namespace cellplan {

/// Where ROS packages live: package name -> its folder (the cell's robot.packages).
using PackagePaths = std::map<std::string, std::string>;

/// Loads a URDF file. Mesh paths are resolved relative to the URDF's folder, "file://"
/// as a path, and "package://NAME/rest" in NAME's folder: from `packages`, else from
/// ROS_PACKAGE_PATH (an entry that is the package, or holds it), else from the URDF's
/// ancestor folders (one whose package.xml names NAME, or holds NAME/package.xml).
/// effort="0" means unknown (ROS-Industrial): that joint gets no torque limit, with a
/// warning; a link moved by a joint without <inertial> makes the torques unknown
/// (model.dynamics_known). Throws InputError naming the file, the line of the offending
/// element where known, and the field: missing file, malformed XML, non-numeric or NaN
/// attribute, unsupported joint type (floating, planar), inverted or missing limits,
/// missing mesh file, unresolved package.
/// Where meshes may come from (README, Security): package://NAME/rest stays inside NAME's
/// folder after `..` and symbolic links are resolved; file:// and absolute paths lie
/// inside the URDF's folder, a folder of `packages` or one of `mesh_folders` (the cell
/// loader passes the cell's folder); a relative path is the URDF author's own layout.
RobotModel load_urdf(const std::string& path, const PackagePaths& packages = {}, const std::vector<std::string>& mesh_folders = {});

/// Every package find_package would resolve for a description at `description_path`:
/// `packages`, then those in ROS_PACKAGE_PATH and the description's ancestors (the first
/// of a name wins, as in the lookup). For xacro's $(find NAME), which names packages only
/// as it expands.
PackagePaths known_packages(const std::string& description_path, const PackagePaths& packages);

/// The URDF's rule for a body's inertia about its centre of mass (symmetric positive
/// semi-definite, principal moments obeying I1 + I2 >= I3, to 1 % of the largest), for
/// other files that give one. Throws InputError(path, line, field).
void require_body_inertia(const Eigen::Matrix3d& I, const std::string& path, int line, const std::string& field);

/// Same, from a string; `path` is used for messages and relative mesh paths.
RobotModel parse_urdf(const std::string& xml, const std::string& path, const PackagePaths& packages = {},
                      const std::vector<std::string>& mesh_folders = {});

}  // namespace cellplan
