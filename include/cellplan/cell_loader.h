// Cell files (YAML, schema `cellplan: 1`; see the README for the schema).
#pragma once

#include <string>

#include "cellplan/planner.h"

namespace cellplan {

/// Loads and validates a cell file; relative paths are taken from the cell
/// file's folder. Throws InputError with file, line and field for: unreadable or
/// malformed YAML, unknown key, missing key, wrong type, NaN/inf or non-numeric
/// value, wrong vector size, missing URDF or mesh file, tool_link not in the
/// URDF, empty point list, inverted joint limits (from the URDF).
Cell load_cell(const std::string& path);

/// Parses `metric` as written in a cell file or on the command line.
/// Throws InputError.
Metric parse_metric(const std::string& text);

}  // namespace cellplan
