# The KUKA LBR iiwa 14 R820 as ROS-Industrial's kuka_lbr_iiwa_support publishes it (its
# .xacro and collision meshes): seven joints, so every pose has a one-parameter family of
# configurations, which ELMO samples (planner.ik.redundancy) for MINPATH to choose from.
cellplan: 1
name: iiwa14-xacro-pick-place
robot:
  urdf: ../kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.xacro
  tool_link: tool0
objects:
  - name: table
    box: [0.30, 0.30, 0.02]
    pose: {xyz: [0.55, -0.30, 0.19]}
  - name: fixture
    box: [0.12, 0.12, 0.22]
    pose: {xyz: [0.55, 0.30, 0.11]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.55, y: -0.30, z: 0.26, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.55, y: 0.30, z: 0.27, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.08}
  approach: {place: 0.08}
planner:
  metric: time
  seed: 1
  acceleration_limits: [5, 5, 5, 5, 5, 5, 5]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
