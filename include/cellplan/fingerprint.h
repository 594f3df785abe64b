// What a result was computed from: a fingerprint of the cell's files, so that a plan
// folder's verdict (check --plan DIR) is shown only for the cell it was planned from.
#pragma once

#include <string>

#include "cellplan/cell.h"

namespace cellplan {

/// FNV-1a (64 bit) of `text`, as 16 hex digits: change detection, not security.
std::string fnv1a_hex(const std::string& text);

/// The fingerprint of everything the cell was loaded from: the cell file, the URDF and
/// every mesh of the robot, the objects and the carried part (by content).
std::string cell_fingerprint(const Cell& cell);

}  // namespace cellplan
