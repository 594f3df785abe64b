// From plan to robot: the planned motion as a controller program or a fixed-rate joint
// stream (docs/export.md). The exporters read a plan folder (plan.json and the exact
// trajectory.json), convert the joint values into the controller's convention
// (robot.controller in the cell: axis order, signs, zero offsets, ABB's J2/J3 coupling,
// degrees or radians) and write
//   urscript  a URScript program: servoj at the controller's period (500 Hz e-Series,
//             125 Hz CB3) reproducing the planned timing, or movej with blend radii;
//   rapid     an ABB RAPID module: MoveAbsJ to every support point with \T segment
//             times, zones, tooldata and loaddata, SetDO/WaitTime at the gripper actions;
//   krl       a KUKA KRL program (.src and .dat): SPTP through the support points with
//             axis velocities, $TOOL, $LOAD, $OUT[] and WAIT SEC at the gripper actions;
//   csv       a joint stream at a fixed period (KUKA RSI 4 or 12 ms, ABB EGM 4 ms, UR 2 ms),
//             in the controller's units, with the gripper output's state.
// Every joint value and speed is checked against the plan's limits before anything is
// written.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/frames.h"
#include "cellplan/robot_model.h"
#include "cellplan/trajectory.h"

namespace cellplan {

/// What the exporters need of a plan, as read back from its folder.
struct PlannedMotion {
  std::string cell;
  std::string source;  ///< the plan.json it was read from, for messages
  /// plan.json's status: a plan that did not succeed is read as far as this, and
  /// export_motion refuses it.
  std::string status = "success";
  double duration = 0;  ///< the planned cycle time T
  std::vector<std::string> joint_names;
  Trajectory trajectory;  ///< q(t), exact
  struct Point {
    std::string label;
    Eigen::VectorXd q;         ///< the planned configuration (URDF joint values, rad)
    double time = 0;           ///< when the motion reaches it
    Eigen::Vector3d position;  ///< the TCP position (m), for blend radii
  };
  std::vector<Point> points;
  struct Event {
    double time = 0, duration = 0;
    bool close = true;  ///< close (grasp) or open (release)
    std::string point;
  };
  std::vector<Event> events;
  Eigen::VectorXd lower, upper, velocity_limits;  ///< rad, rad/s
  double max_deviation = std::numeric_limits<double>::infinity();  ///< m, allowed deviation from C
  std::optional<ControllerConvention> controller;
  struct Tool {
    std::string name;
    Pose X_FT = Pose::Identity();  ///< the TCP in the flange frame
    Inertial inertial;             ///< in the flange frame
  };
  std::optional<Tool> tool;
  std::optional<Inertial> part;  ///< in the TCP frame
};

/// Reads DIR/plan.json and DIR/trajectory.json. InputError (naming the file and the
/// field) when they are missing or malformed; a plan that did not succeed has only its
/// cell, source and status.
PlannedMotion read_plan_folder(const std::string& dir);
/// The same from the two documents' text (`dir` names them in messages).
PlannedMotion read_plan_documents(const std::string& plan_json, const std::string& trajectory_json, const std::string& dir);


enum class ExportFormat { kUrscript, kRapid, kKrl, kCsv };
ExportFormat parse_export_format(const std::string& text);  ///< InputError (field --format)
const char* to_string(ExportFormat format);

/// A program name every controller accepts: lower-case letters, digits and _, a letter
/// first, at most 24 characters (KRL's limit; RAPID and URScript allow more).
std::string program_name(const std::string& text);

/// Text from the cell (its name, point labels, the tool's name) as it may stand in a
/// comment of a program in `format`: only letters, digits, space and `_-.,:+()/=*%` (no
/// line break, no comment or string delimiter of any of the languages: URScript `#` `"`
/// `'`, RAPID `!` `"` `\`, KRL `;` `"` `&` `$`), every other character `_`, at most
/// `max_length` characters (a longer text ends in "..."). The one way cell text enters a
/// program: a program runs only the statements the exporter writes.
std::string program_text(ExportFormat format, const std::string& text, std::size_t max_length = 60);

/// Why a gripper output is not one of `vendor`'s (empty when it is): UR digital_out 0..7,
/// an ABB RAPID signal name (a letter, then letters, digits or _, at most 32), a KUKA
/// $OUT number 1..4096. Shared by the cell loader and the reader of plan.json.
std::string gripper_output_problem(const std::string& vendor, const std::string& output);

/// The first field of a controller convention that breaks the cell file's rules, as
/// {field below robot.controller, message}; nullopt when it keeps them.
struct FieldProblem {
  std::string field, message;
};
std::optional<FieldProblem> controller_problem(const ControllerConvention& c, int dof);

/// InputError (exit 2) unless the robot has a controller convention that fits the format.
void check_exportable(const std::optional<ControllerConvention>& controller, int dof, ExportFormat format, const std::string& cell,
                      const std::string& file);

struct ExportOptions {
  ExportFormat format = ExportFormat::kCsv;
  /// Stream period (s); 0: the controller's (UR e-Series 0.002, CB3 0.008, KUKA RSI
  /// 0.004, ABB EGM 0.004).
  double period = 0;
  bool urscript_movej = false;  ///< urscript: movej with blends instead of the servoj stream
  std::string name = "cellplan";  ///< program / module name (a valid identifier)
};

struct ExportedFile {
  std::string extension;  ///< ".script", ".mod", ".src", ".dat", ".csv"
  std::string content;
};

/// The stream's sample times: i·period for i = 0..⌈T/period⌉ (the last at or past T,
/// where the robot rests at its final configuration).
std::vector<double> stream_times(double duration, double period);

/// The period an export uses for the plan's controller.
double export_period(const PlannedMotion& motion, const ExportOptions& options);

/// The controller's axis values (its units: rad for UR, degrees otherwise) of URDF joint
/// values q.
Eigen::VectorXd controller_axes(const ControllerConvention& c, const Eigen::VectorXd& q);

/// An export's outcome: the program's files, or why the plan is not exported (it did not
/// succeed, or a target or a sample breaks a limit when checked again): an ordinary
/// outcome, exit status 1.
struct ExportResult {
  std::vector<ExportedFile> files;  ///< KRL: the .src, then the .dat
  std::string refused;              ///< empty when exported
  bool exported() const { return refused.empty(); }
};

/// The program. InputError (bad input, exit 2) when the format does not fit the robot's
/// controller, the robot has no convention or an option is out of range.
ExportResult export_motion(const PlannedMotion& motion, const ExportOptions& options);

}  // namespace cellplan
