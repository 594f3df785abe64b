# Pick and place with an ABB IRB 2400/10: a part from a conveyor-side tray into a fixture
# on a table, over a fence. Analytic inverse kinematics (OPW, parameters read off the
# URDF), a gripper that stops the robot at the pick and the place, the part's mass on the
# TCP in between. The plan exports to RAPID (docs/export.md):
#   cellplan plan cells/irb2400_pick_place.yaml --out out/irb2400 --export rapid
cellplan: 1
name: irb2400-pick-place
robot:
  urdf: robots/abb_irb2400.urdf
  # The URDF's efforts and the cell's acceleration limits are estimates (its header says
  # how they were made): check says the torques are not verified against the drives.
  limit_sources: {torque: estimate, acceleration: estimate}
  ik: {solver: opw}
  # The URDF's joint values are the IRC5's axis values (a serial model; a URDF that keeps
  # the parallel linkage's angle would set j23_coupled: true), in degrees on the controller.
  controller: {vendor: abb, gripper_output: doGripper}
  rated_payload: 12         # kg, the IRB 2400/10 data sheet (handling capacity)
tool:
  name: gripper
  flange: tool0
  tcp: {xyz: [0, 0, 0.20]}
  mass: 3.0
  com: [0, 0, 0.08]
  inertia: [0.012, 0.012, 0.006, 0, 0, 0]
  geometry:
    - box: [0.12, 0.16, 0.16]
      pose: {xyz: [0, 0, 0.08]}
objects:
  - name: tray             # the tray, its floor top at z = 0.41
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.95, -0.55, 0.40]}
  - name: tray_stand
    box: [0.30, 0.30, 0.40]
    pose: {xyz: [0.95, -0.55, 0.20]}
  - name: fence            # between tray and fixture, up to z = 0.70
    box: [0.40, 0.03, 0.70]
    pose: {xyz: [0.95, 0.0, 0.35]}
  - name: fixture_table    # its top at z = 0.45
    box: [0.40, 0.40, 0.45]
    pose: {xyz: [0.95, 0.55, 0.225]}
task:
  coordinates: cartesian
  orientation: rpy
  pick:  {x: 0.95, y: -0.55, z: 0.46, rpy: [3.141592653589793, 0, 0]}
  place: {x: 0.95, y: 0.55, z: 0.50, rpy: [3.141592653589793, 0, 1.5707963267948966]}
  retreat: {pick: 0.12}
  approach: {place: 0.12}
  gripper: {close_time: 0.25, open_time: 0.2}
  part: {mass: 4.0, com: [0, 0, 0.04], inertia: [0.008, 0.008, 0.008, 0, 0, 0]}
planner:
  metric: time
  seed: 1
  clearance: 0.01
  acceleration_limits: [4, 4, 5, 10, 10, 12]
  max_deviation: 0.02
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.08}
