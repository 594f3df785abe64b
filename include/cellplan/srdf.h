// MoveIt's semantic robot description (SRDF): the pairs of links its setup assistant found
// adjacent, always in contact or never in contact (`disable_collisions`), which the
// collision checks then leave out as MoveIt does (robot.srdf in a cell file).
#pragma once

#include <string>
#include <vector>

#include "cellplan/cell.h"
#include "cellplan/robot_model.h"
#include "cellplan/xacro.h"

namespace cellplan {

/// The SRDF's disable_collisions pairs as allowed collisions, each with its reason
/// ("srdf: Adjacent", "srdf: Never", ...). A link the URDF does not have is bad input
/// naming the SRDF's line; a pair with a link that has no collision geometry is skipped
/// (nothing of it is checked). An .srdf.xacro is expanded first (expand_xacro, with the
/// robot's xacro_args and packages). Throws InputError (file, line, field) on bad input.
std::vector<AllowedCollision> read_srdf_allowed(const std::string& path, const RobotModel& model, const XacroArgs& args = {},
                                               const PackagePaths& packages = {}, const std::vector<std::string>& folders = {});

}  // namespace cellplan
