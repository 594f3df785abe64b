# Pick and place with a Universal Robots UR5e: a part from a tray on the left of the
# table into a fixture on the right, over a low box between them. The UR closed form
# (robot.ik: ur) gives ELMO all eight configurations per pose; the controller's joint
# ranges are narrowed to one turn so that MINPATH chooses among those eight and not
# among 2π copies. The plan exports to URScript (servoj at 500 Hz or movej) — see
# docs/export.md:  cellplan plan cells/ur5e_pick_place.yaml --out out/ur5e --export urscript
cellplan: 1
name: ur5e-pick-place
robot:
  urdf: robots/ur5e.urdf
  ik: {solver: ur, d1: 0.1625, a2: -0.425, a3: -0.3922, d4: 0.1333, d5: 0.0997, d6: 0.0996}
  joint_limits:
    lower: [-3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    upper: [3.141592653589793, 0, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  controller: {vendor: ur, model: e-series, gripper_output: 0}
  rated_payload: 5          # kg, the UR5e data sheet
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
  - name: table            # its top at z = 0 (the robot stands on it)
    box: [1.2, 1.2, 0.02]
    pose: {xyz: [0.3, 0, -0.011]}
  - name: tray             # the parts tray (floor top at z = 0.01)
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.40, -0.35, 0.0]}
  - name: box              # a box between tray and fixture, up to z = 0.12
    box: [0.16, 0.10, 0.12]
    pose: {xyz: [0.45, 0.0, 0.06]}
  - name: fixture          # the fixture plate, its top at z = 0.04
    box: [0.12, 0.12, 0.04]
    pose: {xyz: [0.40, 0.35, 0.02]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.40, y: -0.35, z: 0.06, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.40, y: 0.35, z: 0.09, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.10}
  approach: {place: 0.10}
  gripper: {close_time: 0.3, open_time: 0.2}
  part: {mass: 0.5, com: [0, 0, 0.02]}
planner:
  metric: time
  seed: 1
  collision: {allowed: [[base_link, table]], self_clearance: 0.005}   # the robot stands on the table; 5 mm between its simplified links
  acceleration_limits: [10, 10, 10, 15, 15, 15]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
