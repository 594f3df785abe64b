#include "cellplan/robot_model.h"

#include <algorithm>

#include "cellplan/error.h"

namespace cellplan {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "?";
}

int RobotModel::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::VectorXd PlanningGroup::to_full(const Eigen::VectorXd& q_group) const {
  Eigen::VectorXd q = q_home;
  for (int i = 0; i < dof(); ++i) q[q_indices[i]] = q_group[i];
  return q;
}

std::optional<PlanningGroup> make_planning_group(const RobotModel& model,
                                                 const std::string& tool_link) {
  const int tool = model.link_index(tool_link);
  if (tool < 0) return std::nullopt;
  PlanningGroup group;
  group.tool_link = tool;
  for (int link = tool; model.links[link].parent_joint >= 0;) {
    const int j = model.links[link].parent_joint;
    group.chain_joints.push_back(j);
    link = model.joints[j].parent_link;
  }
  std::reverse(group.chain_joints.begin(), group.chain_joints.end());

  std::vector<std::string> names;
  std::vector<double> lo, hi, vel, eff;
  for (int j : group.chain_joints) {
    const int qi = model.joints[j].q_index;
    if (qi < 0) continue;
    group.q_indices.push_back(qi);
    names.push_back(model.joints[j].name);
    lo.push_back(model.limits.lower()[qi]);
    hi.push_back(model.limits.upper()[qi]);
    vel.push_back(model.limits.velocity()[qi]);
    eff.push_back(model.limits.effort()[qi]);
  }
  if (static_cast<int>(names.size()) > kMaxGroupDof) {
    throw InputError("", 0, "robot.tool_link",
                     "the chain to '" + tool_link + "' has " + std::to_string(names.size()) +
                         " movable joints; at most " + std::to_string(kMaxGroupDof) +
                         " are supported");
  }
  auto vec = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()))
        .eval();
  };
  group.joint_names = names;
  group.limits = JointLimits(names, vec(lo), vec(hi), vec(vel), vec(eff));

  // Joints off the path rest at 0, or at the nearest limit if 0 is outside.
  group.q_home = Eigen::VectorXd::Zero(model.dof);
  for (int i = 0; i < model.dof; ++i) {
    group.q_home[i] = std::clamp(0.0, model.limits.lower()[i], model.limits.upper()[i]);
  }
  return group;
}

}  // namespace cellplan
