// Shared helpers of the test suites.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/json.h"
#include "cellplan/planner.h"

namespace cellplan::testing {

std::string source_path(const std::string& relative);  ///< path inside the repository
std::string paper_path(const std::string& file);       ///< tests/data/paper/<file>

/// The paper's cell, loaded from cells/paper_pick_place.yaml.
const Cell& paper_cell();

/// Link lengths of the paper's arm (cells/robots/paper_arm.urdf).
constexpr double kL1 = 0.45, kL2 = 0.3, kL3 = 0.2, kL4 = 0.05;

/// Closed-form inverse kinematics of the paper's arm (the paper's (1.8), with atan2
/// so that it also covers r <= 0), for a tip target in the hand_angle form
/// (r, zeta, theta, chi): every solution inside the arm's joint ranges.
std::vector<Eigen::Vector4d> paper_arm_closed_form(double r, double zeta, double theta, double chi);

/// A table read from a CSV file with a header: column name -> values per row.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;
};
CsvTable read_csv(const std::string& path);

/// The whole text of a file.
std::string read_file(const std::string& path);

/// Runs a shell command; returns its exit status and captures stdout+stderr.
int run_command(const std::string& command, std::string* output);

/// The text of cells/paper_pick_place.yaml with absolute paths, so copies can live in a
/// temporary folder.
std::string paper_cell_text();

/// A JSON text parsed strictly: a syntax error or a key twice in one object fails the
/// calling test (what names the text in the message) and returns null.
Json parse_json(const std::string& text, const std::string& what = "JSON");
/// The same for a file (report_data.js: the object after "window.CELLPLAN_REPORT = ").
Json read_json(const std::string& path);

/// A fresh empty temporary folder.
std::string make_temp_dir();

/// Chromium as the browser tests run it: headless, software WebGL, no network chatter,
/// its profile under `dir`; `args` are the page and what to do with it.
std::string chromium(const std::string& dir, const std::string& args);
/// A page's self-test result: the JSON it prints after "SELFTEST " when opened at
/// `page`#selftest; null when it did not run it.
Json page_selftest(const std::string& page);

/// The repository's meshes/ folder relative to a folder of make_temp_dir(), with a
/// trailing slash: for a copy of a URDF there (a URDF's absolute mesh paths must lie in
/// its own, the cell's or a package's folder; README, Security).
std::string meshes_from_temp_dir();

/// True in the sanitizer build (scripts/test.sh's second suite), where a test that only
/// repeats the same code on more inputs may take fewer: the Release suite runs them all.
constexpr bool sanitized() {
#ifdef CELLPLAN_SANITIZED
  return true;
#else
  return false;
#endif
}

}  // namespace cellplan::testing
