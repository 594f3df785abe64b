// Robot model from URDF (urdfdom): revolute, continuous, prismatic and fixed
// joints; position, velocity and effort limits; inertials; collision geometry.
#pragma once

#include <string>

#include "cellplan/robot_model.h"

namespace cellplan {

/// Loads a URDF file. Mesh paths are resolved relative to the URDF's folder
/// ("package://" is not supported; "file://" is). Throws InputError naming the
/// file, the line of the offending element where known, and the field: missing
/// file, malformed XML, non-numeric or NaN attribute, unsupported joint type
/// (floating, planar), inverted or missing limits, missing mesh file.
RobotModel load_urdf(const std::string& path);

/// Same, from a string; `path` is used for messages and relative mesh paths.
RobotModel parse_urdf(const std::string& xml, const std::string& path);

}  // namespace cellplan
