# The KUKA KR 6 R900 sixx as ROS-Industrial's kuka_kr6_support publishes it (its .xacro
# and collision meshes, expanded by cellplan; the OPW parameters derived from the URDF):
# pick from a table, place on a fixture beside it. (Its 32 000-triangle meshes are
# searched on the convex hulls that contain them, docs/collision.md: about a second,
# where planning on the meshes alone takes some 20 s.)
cellplan: 1
name: kr6r900-xacro-pick-place
robot:
  urdf: ../kuka_kr6_support/urdf/kr6r900sixx.xacro
  tool_link: tool0
  ik: {solver: opw}
objects:
  - name: table
    box: [0.30, 0.30, 0.02]
    pose: {xyz: [0.50, -0.35, 0.29]}
  - name: fixture
    box: [0.12, 0.12, 0.32]
    pose: {xyz: [0.50, 0.35, 0.16]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.50, y: -0.35, z: 0.36, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.50, y: 0.35, z: 0.37, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.08}
  approach: {place: 0.08}
planner:
  metric: time
  seed: 1
  acceleration_limits: [8, 8, 10, 15, 15, 20]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
