# The Motoman SIA5D as ROS-Industrial's motoman_sia5d_support publishes it (its .xacro and
# collision meshes): seven joints, the self-motion sampled (planner.ik.redundancy). Used
# by bench/redundancy_study; a few seconds to plan (its meshes searched on their hulls).
cellplan: 1
name: sia5d-xacro-pick-place
robot:
  urdf: ../motoman_sia5d_support/urdf/sia5d.xacro
  tool_link: tool0
objects:
  - name: table
    box: [0.30, 0.30, 0.02]
    pose: {xyz: [0.45, -0.25, 0.09]}
  - name: fixture
    box: [0.12, 0.12, 0.12]
    pose: {xyz: [0.45, 0.25, 0.06]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.45, y: -0.25, z: 0.16, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.45, y: 0.25, z: 0.17, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.08}
  approach: {place: 0.08}
planner:
  metric: time
  seed: 1
  acceleration_limits: [5, 5, 5, 5, 5, 5, 5]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
