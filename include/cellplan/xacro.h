// A robot description given as xacro (the makers' support packages ship .urdf.xacro or
// .xacro only), expanded to URDF by the npm package xacro-parser run with node
// (scripts/xacro/, installed by scripts/setup.sh), or by the program CELLPLAN_XACRO names
// (ROS's own `xacro`, called as `xacro FILE name:=value ...`).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cellplan/robot_dynamics_file.h"
#include "cellplan/robot_model.h"
#include "cellplan/urdf_loader.h"

namespace cellplan {

/// robot.xacro_args: xacro's $(arg NAME) values.
using XacroArgs = std::map<std::string, std::string>;

/// Whether `path` names a xacro file (.xacro, also .urdf.xacro and .srdf.xacro).
bool is_xacro(const std::string& path);

struct ExpandedDescription {
  std::string text;                ///< the URDF (or SRDF) text
  std::vector<std::string> files;  ///< every file the expansion read, the xacro first
  bool from_cache = false;         ///< taken from the disk cache, not expanded anew
};

/// Expands the xacro file at `path`. $(find NAME) resolves as package:// does
/// (known_packages); files are read only inside the xacro's folder, `folders` (the
/// cell's) and the packages' folders. Throws InputError naming the xacro file (or the
/// included one) and its line where the error can be placed; a missing node or
/// xacro-parser is an InputError saying what to install.
/// An expansion by xacro-parser is kept in the disk cache (default_cache_dir()/xacro,
/// keyed by the request and the expander) with every file it read and a hash of each;
/// it is used again only while every one of them still has that content (node takes
/// some 0.4 s to expand a maker's arm, the cache a millisecond). Errors are not kept.
ExpandedDescription expand_xacro(const std::string& path, const XacroArgs& args = {}, const PackagePaths& packages = {},
                                 const std::vector<std::string>& folders = {});

/// A robot from a URDF or a xacro file (expanded first): load_urdf's rules for meshes and
/// errors. An error in the expanded text names the xacro file, the line of the expanded
/// URDF and how to print it (`cellplan urdf`). `files`, if given, receives every file a xacro's
/// expansion read, the xacro first (none for a URDF).
/// `dynamics` (robot.dynamics), if given, writes its inertials and efforts into the
/// description before it is read.
RobotModel load_robot_description(const std::string& path, const XacroArgs& args = {}, const PackagePaths& packages = {},
                                  const std::vector<std::string>& folders = {}, std::vector<std::string>* files = nullptr,
                                  const RobotDynamicsFile* dynamics = nullptr);

}  // namespace cellplan
