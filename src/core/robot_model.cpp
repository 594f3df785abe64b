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

bool rotary_coordinate(const RobotModel& model, const PlanningGroup& group, int a) {
  const int q = group.q_indices[static_cast<std::size_t>(a)];
  return model.joints[static_cast<std::size_t>(model.joint_of_q[static_cast<std::size_t>(q)])].type != JointType::kPrismatic;
}

std::optional<PlanningGroup> make_planning_group(const RobotModel& model,
                                                 const std::string& tool_link) {
  const int tool = model.link_index(tool_link);
  if (tool < 0) return std::nullopt;
  PlanningGroup group;
  group.tool_link = tool;
  group.flange_link = tool;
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

void place_base(RobotModel& model, const Pose& X_WB) {
  const int root = model.root_link;
  for (Joint& j : model.joints) {
    if (j.parent_link == root) j.X_PJ = X_WB * j.X_PJ;
  }
  Link& base = model.links[static_cast<std::size_t>(root)];
  for (Geometry& g : base.collision) g.X_LG = X_WB * g.X_LG;
  base.inertial.p_LCom = X_WB * base.inertial.p_LCom;
  base.inertial.I_Com_L = X_WB.linear() * base.inertial.I_Com_L * X_WB.linear().transpose();
}

RobotModel with_payload(const RobotModel& model, int link, const Inertial& body) {
  RobotModel out = model;
  Inertial& a = out.links[static_cast<std::size_t>(link)].inertial;
  const double m = a.mass + body.mass;
  if (!(m > 0)) return out;
  const Eigen::Vector3d c = (a.mass * a.p_LCom + body.mass * body.p_LCom) / m;
  // Parallel axes: each body's inertia moved from its own centre of mass to the joint one.
  auto moved = [&](const Inertial& b) {
    const Eigen::Vector3d d = b.p_LCom - c;
    return Eigen::Matrix3d(b.I_Com_L + b.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d I = moved(a) + moved(body);
  a.mass = m;
  a.p_LCom = c;
  a.I_Com_L = I;
  return out;
}

int attach_tool(RobotModel& model, const ToolDescription& tool) {
  const std::string tcp_name = tool.name + "_tcp";
  for (const std::string& n : {tool.name, tcp_name}) {
    if (model.link_index(n) >= 0) {
      throw InputError("", 0, "tool.name", "the URDF already has a link named '" + n + "'; name the tool differently");
    }
  }
  auto add = [&](const std::string& name, int parent, const Pose& X_PJ, Link link) {
    Joint j;
    j.name = name + "_joint";
    j.type = JointType::kFixed;
    j.parent_link = parent;
    j.child_link = static_cast<int>(model.links.size());
    j.X_PJ = X_PJ;
    link.name = name;
    link.parent_joint = static_cast<int>(model.joints.size());
    model.links.push_back(std::move(link));
    model.joints.push_back(j);
    return j.child_link;
  };
  Link body;
  body.inertial = tool.inertial;
  body.collision = tool.collision;
  const int tool_link = add(tool.name, tool.flange_link, Pose::Identity(), std::move(body));
  return add(tcp_name, tool_link, tool.X_FT, Link{});
}

}  // namespace cellplan
