// Cell files (YAML, schema `cellplan: 1`; see the README for the schema).
#pragma once

#include <optional>
#include <string>

#include "cellplan/planner.h"
#include "cellplan/xacro.h"

namespace cellplan {

/// Loads and validates a cell file; relative paths are taken from the cell
/// file's folder. Throws InputError with file, line and field for: unreadable or
/// malformed YAML, unknown key, missing key, wrong type, NaN/inf or non-numeric
/// value, wrong vector size, missing URDF or mesh file, tool_link not in the
/// URDF, empty point list, inverted joint limits (from the URDF).
Cell load_cell(const std::string& path);

/// The same for a cell given as text (a variant of a layout sweep): `path` names it in
/// messages and its folder is where relative paths are taken from; nothing is read from
/// `path` itself. Without text, reads the file (load_cell).
Cell load_cell_text(const std::string& path, std::optional<std::string> text);

/// Where a cell's robot description comes from: robot.urdf (a URDF or a xacro file),
/// robot.xacro_args, robot.packages and the cell's folder, read without loading the rest.
struct RobotDescriptionSource {
  std::string path;
  XacroArgs args;
  PackagePaths packages;
  std::vector<std::string> folders;
};
RobotDescriptionSource robot_description_source(const std::string& cell_path);

/// Parses `metric` as written in a cell file or on the command line.
/// Throws InputError.
Metric parse_metric(const std::string& text);

}  // namespace cellplan
