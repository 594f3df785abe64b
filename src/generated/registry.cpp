#include "cellplan/generated_kinematics.h"

namespace cellplan {

const GeneratedKinematics* find_generated_kinematics(const std::string& robot, const std::string& tool_link) {
  static const GeneratedKinematics kTable[] = {
      {"paper_arm", "tip", 4, &generated::paper_arm::tool_pose_jacobian, &generated::paper_arm::mass_matrix,
       &generated::paper_arm::christoffel, &generated::paper_arm::gravity},
  };
  for (const GeneratedKinematics& g : kTable) {
    if (robot == g.robot && tool_link == g.tool_link) return &g;
  }
  return nullptr;
}

}  // namespace cellplan
