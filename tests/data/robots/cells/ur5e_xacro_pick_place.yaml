# The UR5e as ur_description publishes it (its .xacro, expanded by cellplan; the UR
# closed form's parameters and frames derived from it): pick from the left of a table,
# place on the right, over a box between them.
cellplan: 1
name: ur5e-xacro-pick-place
robot:
  urdf: ../ur_description/urdf/ur5e.xacro
  ik: {solver: ur}
  joint_limits:
    lower: [-3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    upper: [3.141592653589793, 0, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793]
tool:
  name: gripper
  flange: tool0
  tcp: {xyz: [0, 0, 0.12]}
  mass: 0.9
  com: [0, 0, 0.05]
  geometry:
    - box: [0.06, 0.08, 0.10]
      pose: {xyz: [0, 0, 0.05]}
objects:
  - name: table
    box: [1.2, 1.2, 0.02]
    pose: {xyz: [0.3, 0, -0.011]}
  - name: box
    box: [0.16, 0.10, 0.12]
    pose: {xyz: [0.45, 0.0, 0.06]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.40, y: -0.35, z: 0.06, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.40, y: 0.35, z: 0.09, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.10}
  approach: {place: 0.10}
  gripper: {close_time: 0.3, open_time: 0.2}
planner:
  metric: time
  seed: 1
  collision: {allowed: [[base_link_inertia, table]], self_clearance: 0.005}
  acceleration_limits: [10, 10, 10, 15, 15, 15]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
