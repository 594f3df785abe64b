// ROS-Industrial's OPW parameter files (opw_parameters_*.yaml / opw_kinematics_*.yaml in
// the makers' support packages, as moveit_opw_kinematics_plugin reads them): the
// geometric parameters, the joint offsets (numbers or deg(x)) and the sign corrections.
// A cell names one with robot.ik: {solver: opw, parameters: FILE}.
#pragma once

#include <string>

#include "cellplan/opw_kinematics.h"

namespace cellplan {

/// The parameters of the file; InputError naming the file, line and key on anything else
/// (a missing key, a number that is not one, a sign other than ±1, an unknown key).
OpwParameters read_opw_parameters_file(const std::string& path);

}  // namespace cellplan
