# Machine tending with a KUKA KR 6 R700 sixx, the whole cycle: from home, unload the
# finished part from the machine's fixture into the finished-parts tray, load a raw part
# from the raw-parts tray into the fixture, and go back home. Cartesian coordinates (m, in
# the robot's base frame) with rpy orientation: the flange's z axis points down
# (rpy = (pi, 0, 0)); the poses are the gripper's TCP, at the held part's centre. The part
# (a 6 cm x 5 cm cylinder under the gripper) is in the hand
# from each pick to its place: it is collision-checked against the cell and the arm, and
# it may touch only the tray or fixture it is lifted out of or set into, on the motions
# leaving and reaching them. The guard between table and machine blocks the straight
# transfers, so OMPL proposes curves over it (docs/proposals.md); the cycle time is the
# whole loop, the gripper's closing and opening included (plan.json events[]).
# kr6_pick_place.yaml is one pick and place of this cell.
cellplan: 1
name: kr6-machine-tending
robot:
  urdf: robots/kuka_kr6_r700_sixx.urdf
  # The URDF's efforts and the cell's acceleration limits are estimates (its header says
  # how they were made): check says the torques are not verified against the drives.
  limit_sources: {torque: estimate, acceleration: estimate}
  # OPW parameters of the KR 6 R700 sixx (checked against the URDF when the cell loads).
  ik: {solver: opw, a1: 0.025, a2: -0.035, b: 0.0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080,
       offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}
  # The URDF's joint values are the KR C4's axis values (ROS-Industrial's convention).
  controller: {vendor: kuka}
  rated_payload: 6          # kg, the KR 6 R700 sixx data sheet: check refuses a heavier tool and part
tool:                      # a parallel gripper on the flange; its TCP at the held part's centre
  name: gripper
  flange: tool0
  tcp: {xyz: [0, 0, 0.115]}
  mass: 0.8
  com: [0, 0, 0.045]
  geometry:
    - cylinder: {radius: 0.04, length: 0.09}
      pose: {xyz: [0, 0, 0.045]}
objects:
  - name: table            # the parts table, its top at z = 0.30
    box: [0.50, 0.30, 0.02]
    pose: {xyz: [0.32, -0.36, 0.29]}
  - name: finished_tray    # finished parts (floor top at z = 0.31)
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.42, -0.32, 0.30]}
  - name: raw_tray         # raw parts
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.20, -0.40, 0.30]}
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
  # Home: the KR C4's axis values (A2 -90 deg, A3 +90 deg, A5 +90 deg: the arm upright,
  # the flange down above the base). The loop starts here and comes back to it.
  home: [0, -1.5707963267948966, 1.5707963267948966, 0, 1.5707963267948966, 0]
  gripper: {close_time: 0.3, open_time: 0.2}   # s, the robot at rest meanwhile
  part:
    mass: 0.4                                  # kg, in the TCP frame
    geometry:                                  # its foot 2.5 cm below the TCP
      - cylinder: {radius: 0.03, length: 0.05}
  jobs:
    - name: unload         # the finished part out of the machine
      pick:  {x: 0.42, y: 0.33, z: 0.345, rpy: [3.141592653589793, 0, 0]}
      place: {x: 0.42, y: -0.32, z: 0.335, rpy: [3.141592653589793, 0, 0]}
      approach: 0.08
      retreat: 0.08
    - name: load           # a raw part into the machine
      pick:  {x: 0.20, y: -0.40, z: 0.335, rpy: [3.141592653589793, 0, 0]}
      place: {x: 0.42, y: 0.33, z: 0.345, rpy: [3.141592653589793, 0, 0]}
      approach: 0.08
      retreat: 0.08
planner:
  metric: time
  seed: 1
  acceleration_limits: [8, 8, 10, 15, 15, 20]   # rad/s², a cautious set-up for a part in the gripper
  max_deviation: 0.02
  # No roadmap proposals here (docs/proposals.md): the roadmap's shorter unload transfer
  # wins its stretch but leads the later stretches into a slower branch (whole cycle
  # 7.03 s against 6.82 s; each stretch's proposal is chosen on its own), and in six
  # joints it costs 0.45 s more planning.
  proposal: {planner: RRTConnect, time_limit: 5.0, support_spacing: 0.05, roadmap_points: 0}
