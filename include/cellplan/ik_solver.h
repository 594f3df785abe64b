// ELMO's solver: which inverse kinematics answers "every configuration at this pose".
// The cell chooses it (robot.ik in the cell file, verified against the URDF by the
// loader): the numeric search for any chain (the paper's ELMO, ik_all_solutions.h), the
// OPW closed form for an ortho-parallel six-axis arm, the UR closed form for a Universal
// Robots arm. The closed forms answer oriented targets within the joint limits; a target
// without an orientation, or the search without limits that tells "outside the
// workspace" from "outside the joint limits", goes to the numeric search.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/ik_all_solutions.h"
#include "cellplan/opw_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/robot_model.h"
#include "cellplan/support_points.h"
#include "cellplan/ur_kinematics.h"

namespace cellplan {

class IkSolver {
 public:
  virtual ~IkSolver() = default;
  /// "numeric", "opw" or "ur", as robot.ik.solver names it.
  virtual std::string name() const = 0;
  /// Every configuration (L_k) at the target, sorted lexicographically. `seeds` (the
  /// previous point's configurations) are used by the numeric search only.
  virtual IkResult solve(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                         const IkOptions& options, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) const = 0;
  /// Whether solve answers this target without seeds or random starts (a closed form):
  /// ELMO may then solve such points independently, on several threads.
  virtual bool closed_form_for(const PoseTarget& target, const IkOptions& options) const = 0;
};

/// The numeric search (ik_all_solutions) for any chain.
class NumericIkSolver final : public IkSolver {
 public:
  std::string name() const override { return "numeric"; }
  IkResult solve(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                 const IkOptions& options, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) const override;
  bool closed_form_for(const PoseTarget&, const IkOptions&) const override { return false; }
};


/// Closed forms of a six-axis arm from its base to its flange; the group's base pose and
/// tool (X_WB, X_FT) bring the target to the flange in the base, the solver frames to the
/// solver's end frame in its base.
class ClosedFormIkSolver : public IkSolver {
 public:
  explicit ClosedFormIkSolver(const SolverFrames& frames = {}) : frames_(frames) {}
  const SolverFrames& frames() const { return frames_; }
  IkResult solve(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                 const IkOptions& options, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) const override;
  bool closed_form_for(const PoseTarget& target, const IkOptions& options) const override {
    return target.R_WT.has_value() && options.respect_joint_limits;
  }

 protected:
  /// The eight branches at the end-frame pose X_SE in the solver's base.
  virtual std::array<OpwSolution, 8> branches(const Pose& X_SE) const = 0;

 private:
  SolverFrames frames_;
};

/// The OPW closed form (opw_kinematics.h).
class OpwIkSolver final : public ClosedFormIkSolver {
 public:
  explicit OpwIkSolver(const OpwParameters& parameters, const SolverFrames& frames = {})
      : ClosedFormIkSolver(frames), parameters_(parameters) {}
  std::string name() const override { return "opw"; }
  const OpwParameters& parameters() const { return parameters_; }

 private:
  std::array<OpwSolution, 8> branches(const Pose& X_SE) const override;
  OpwParameters parameters_;
};

/// The Universal Robots closed form (ur_kinematics.h).
class UrIkSolver final : public ClosedFormIkSolver {
 public:
  explicit UrIkSolver(const UrParameters& parameters, const SolverFrames& frames = {})
      : ClosedFormIkSolver(frames), parameters_(parameters) {}
  std::string name() const override { return "ur"; }
  const UrParameters& parameters() const { return parameters_; }

 private:
  std::array<OpwSolution, 8> branches(const Pose& X_SE) const override;
  UrParameters parameters_;
};

/// The shared numeric solver: a cell's default.
std::shared_ptr<const IkSolver> numeric_ik_solver();

}  // namespace cellplan
