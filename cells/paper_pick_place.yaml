# The paper's example (Denk, Maißer, Rothe, section 5): pick a workpiece at P1 from a
# tray with the hand vertical (chi = 0), carry it around an obstacle and place it at
# P11 with the hand horizontal (chi = pi/2).
#
# Reading of Table 1 (docs/paper_reproduction.md): the gripper
# tip Q is guided (tool_link: tip, L4 = 0.05 m) and its targets are Table 1's points
# lowered by L4, i.e. (r, zeta - 0.05, theta, chi); with chi = 0 that puts the wrist P
# exactly on Table 1's point. P8's r = 0.26 in the printed table is an OCR slip for
# 0.28 (the printed configurations give 0.28). P3, P5, P6, P7 and P9 are the points the
# paper's engineer inserted by hand to keep the gripper close to C.
cellplan: 1
name: paper-pick-place
robot:
  urdf: robots/paper_arm.urdf
  tool_link: tip
objects:
  # The tray under P1 (r = 0.4, theta = pi/3 -> x = 0.2, y = 0.3464): floor top at
  # z = 0.11, walls up to z = 0.14, below the tip's z = 0.15 at P1.
  - name: tray
    mesh: ../meshes/tray.stl
    pose: {xyz: [0.2, 0.34641016151377546, 0.10], rpy: [0, 0, 1.0471975511965976]}
  # The obstacle between pick and place, at theta = pi/2, r from 0.36 to 0.48 and up
  # to z = 0.45: the paper's curve passes inside it (r = 0.28 at P5-P7) and over it
  # (z = 0.55 from P8 on); a direct move from P2 to P10 crosses it.
  - name: obstacle
    mesh: ../meshes/obstacle.stl
    pose: {xyz: [0.0, 0.42, 0.0], rpy: [0, 0, 0]}
task:
  coordinates: cylindrical
  orientation: hand_angle
  points:
    - {r: 0.40,  zeta: 0.15, theta: 1.0471975511965976, chi: 0}                   # P1 pick
    - {r: 0.40,  zeta: 0.20, theta: 1.0471975511965976, chi: 0}                   # P2
    - {r: 0.34,  zeta: 0.20, theta: 1.0471975511965976, chi: 0}                   # P3
    - {r: 0.28,  zeta: 0.20, theta: 1.0471975511965976, chi: 0}                   # P4
    - {r: 0.28,  zeta: 0.30, theta: 1.3089969389957472, chi: 0}                   # P5
    - {r: 0.28,  zeta: 0.40, theta: 1.5707963267948966, chi: 0}                   # P6
    - {r: 0.28,  zeta: 0.50, theta: 1.8325957145940461, chi: 0}                   # P7
    - {r: 0.28,  zeta: 0.55, theta: 2.0943951023931957, chi: 0}                   # P8
    - {r: 0.315, zeta: 0.55, theta: 2.0943951023931957, chi: 0.7853981633974483}  # P9
    - {r: 0.35,  zeta: 0.55, theta: 2.0943951023931957, chi: 1.5707963267948966}  # P10
    - {r: 0.40,  zeta: 0.55, theta: 2.0943951023931957, chi: 1.5707963267948966}  # P11 place
  # The robot's current joint vector: the paper's configuration 1 at P1. Its nearest
  # configuration at P1 is fixed as the start ("MINPATH begins in start level 1").
  start: [1.0472, -0.8321, 3.8322, 1.7121]
planner:
  metric: time
  velocity_limits: [1, 1, 1, 1]   # v_max = 1 rad/s for all four drives, as in the paper
  seed: 1
  # The paper's timing (SOTOS, section 3), so that this cell reproduces its figures; the
  # time-optimal default (topp) is compared with it in docs/timing.md.
  timing: {method: sotos}
