// The plan report: DIR/report.html, a self-contained folder that opens offline from the
// file system — the verdict and key figures, plots of q, q̇, q̈ and the drive torques
// with their limits, the configuration sequences in the r–ζ plane (the paper's Bild 10),
// the graph Γ_L with its feasible and infeasible edges and the MINPATH, the workspace
// section with C, and a 3-D view of the cell (three.js) animating the planned motion.
#pragma once

#include <string>

#include "cellplan/check_report.h"
#include "cellplan/output_folder.h"
#include "cellplan/planner.h"

namespace cellplan {

/// Where three.js is taken from: $CELLPLAN_THREE_DIR, else Debian's libjs-three
/// (/usr/share/javascript/three). Empty if not found.
std::string three_js_dir();

/// Writes report.html, report_data.js and the three.js files into dir (atomically
/// each). A failed plan still gets a report showing what blocked. Returns false (and
/// writes the report without the 3-D view) when three.js is not installed.
bool add_report(OutputFolder& out, const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

}  // namespace cellplan
