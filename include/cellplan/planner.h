// The pipeline of a cell: ELMO at every support point, then MINPATH.
// Plain data in (Cell), plain data out (Plan); the CLI and the outputs only
// read a Plan.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/configuration_graph.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/robot_model.h"
#include "cellplan/support_points.h"

namespace cellplan {

/// An object of the environment (tray, obstacle, fixture).
struct WorldObject {
  std::string name;
  Geometry geometry;
  Pose X_WO = Pose::Identity();
  int source_line = 0;
};

struct PlannerOptions {
  Metric metric = Metric::kTime;
  Eigen::VectorXd velocity_limits;      ///< v^a_max per group joint
  Eigen::VectorXd energy_coefficients;  ///< d^a per group joint
  std::uint64_t seed = 1;
  bool continuation = true;  ///< seed ELMO at λ_{k+1} with the solutions at λ_k
  IkOptions ik;
};

/// Everything a plan needs, loaded and validated (see cell_loader.h).
struct Cell {
  std::string name;
  std::string file;  ///< the cell file, for messages
  RobotModel robot;
  PlanningGroup group;
  std::string urdf_path;
  std::vector<WorldObject> objects;
  TaskCoordinates coordinates = TaskCoordinates::kCylindrical;
  TaskOrientation orientation = TaskOrientation::kHandAngle;
  std::vector<SupportPoint> support_points;
  std::optional<Eigen::VectorXd> start;  ///< the robot's current joint vector
  PlannerOptions planner;
};

enum class PlanStatus { kSuccess, kUnreachable, kNoSequence };
const char* to_string(PlanStatus status);

struct SupportPointResult {
  SupportPoint point;
  IkResult ik;
  std::optional<ReachabilityDiagnosis> diagnosis;  ///< set when ik found nothing
};

struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

struct Plan {
  PlanStatus status = PlanStatus::kSuccess;
  std::vector<SupportPointResult> points;
  ConfigurationGraph graph;
  std::optional<int> start_index;   ///< fixed start configuration in layer 0
  MinPathResult path;
  std::vector<std::string> diagnosis;  ///< readable reasons when status != kSuccess
  std::vector<StageTiming> timings;    ///< per stage, then "total"
};

/// Runs ELMO on every support point and MINPATH over Γ_L. Unreachable points are
/// an ordinary outcome (status kUnreachable with a diagnosis per point).
Plan plan_cell(const Cell& cell);

/// All configurations of every support point (ELMO over the whole curve), with
/// continuation when enabled. Exposed for benchmarks and tests.
std::vector<SupportPointResult> elmo(const Cell& cell);

}  // namespace cellplan
