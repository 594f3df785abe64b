# Pick from the tray, place beyond the obstacle: only the pick and place poses are given.
# The same cell as paper_pick_place.yaml (arm, tray, obstacle), the same pick (P1) and
# place (P11) poses. The 5 cm retreat after the pick and approach before the place are
# the paper's P2 and P10. The straight curve between the retreat and approach poses
# crosses the obstacle, so OMPL proposes a curve around it; ELMO, MINPATH, insertion and
# SOTOS make the motion along it optimal and timed.
cellplan: 1
name: pick-around-obstacle
robot:
  urdf: robots/paper_arm.urdf
  limit_sources: {acceleration: estimate}   # the paper gives none (planner.acceleration_limits)
  tool_link: tip
objects:
  - name: tray
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.2, 0.34641016151377546, 0.10], rpy: [0, 0, 1.0471975511965976]}
  - name: obstacle
    mesh: ../meshes/obstacle.stl
    pose: {xyz: [0.0, 0.42, 0.0], rpy: [0, 0, 0]}
task:
  coordinates: cylindrical
  orientation: hand_angle
  pick:  {r: 0.40, zeta: 0.15, theta: 1.0471975511965976, chi: 0}                  # the paper's P1
  place: {r: 0.40, zeta: 0.55, theta: 2.0943951023931957, chi: 1.5707963267948966} # the paper's P11
  retreat: {pick: 0.05}    # after the pick, up along the hand axis (the paper's P2)
  approach: {place: 0.05}  # before the place, along the horizontal hand axis (the paper's P10)
  start: [1.0472, -0.8321, 3.8322, 1.7121]
planner:
  metric: time
  velocity_limits: [1, 1, 1, 1]
  # The paper gives no acceleration limits; 2 rad/s² (full speed in 0.5 s) is an estimate
  # for an arm of this size carrying a part, the value the comparisons use throughout.
  acceleration_limits: [2, 2, 2, 2]
  seed: 1
  max_deviation: 0.02        # m: the timed motion keeps within 2 cm of the proposed curve
  proposal:
    planner: RRTConnect
    time_limit: 5.0
    support_spacing: 0.05
