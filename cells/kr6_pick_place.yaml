# One pick and place of the machine-tending cell (kr6_machine_tending.yaml has the whole
# load/unload cycle) with a KUKA KR 6 R700 sixx: pick a part from a tray on a table, move
# around the guard, place it into the machine's fixture. Cartesian coordinates (m, in the
# robot's base frame) with rpy orientation: the flange's z axis points down (rpy = (pi, 0, 0)).
# Only the pick and place poses are given, with 8 cm retreat and approach along the tool
# axis; the guard blocks the straight transfer, so OMPL proposes the curve (docs/proposals.md)
# and ELMO (analytic, OPW) / MINPATH / SOTOS time it.
cellplan: 1
name: kr6-pick-place
robot:
  urdf: robots/kuka_kr6_r700_sixx.urdf
  # The URDF's efforts and the cell's acceleration limits are estimates (its header says
  # how they were made): check says the torques are not verified against the drives.
  limit_sources: {torque: estimate, acceleration: estimate}
  tool_link: tool0
  # OPW parameters of the KR 6 R700 sixx (checked against the URDF when the cell loads).
  ik: {solver: opw, a1: 0.025, a2: -0.035, b: 0.0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080,
       offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}
  # The URDF's joint values are the KR C4's axis values (ROS-Industrial's convention), in degrees
  # on the controller: cellplan export --format krl|csv writes them as they are.
  controller: {vendor: kuka}
  rated_payload: 6          # kg, the KR 6 R700 sixx data sheet: check refuses a heavier tool and part
objects:
  - name: table            # the parts table, its top at z = 0.30
    box: [0.30, 0.30, 0.02]
    pose: {xyz: [0.42, -0.32, 0.29]}
  - name: tray             # the parts tray on it (floor top at z = 0.31)
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.42, -0.32, 0.30]}
  - name: guard            # a fence between table and machine, up to z = 0.55
    box: [0.34, 0.02, 0.55]
    pose: {xyz: [0.42, 0.0, 0.275]}
  - name: machine          # the machine housing below the fixture
    box: [0.26, 0.22, 0.30]
    pose: {xyz: [0.42, 0.33, 0.15]}
  - name: fixture          # the fixture plate on the machine, its top at z = 0.32
    box: [0.12, 0.12, 0.02]
    pose: {xyz: [0.42, 0.33, 0.31]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.42, y: -0.32, z: 0.36, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.42, y: 0.33, z: 0.37, rpy: [3.141592653589793, 0, 0]}
  retreat: {pick: 0.08}
  approach: {place: 0.08}
planner:
  metric: time
  seed: 1
  acceleration_limits: [8, 8, 10, 15, 15, 20]   # rad/s², a cautious set-up for a part in the gripper
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05}
