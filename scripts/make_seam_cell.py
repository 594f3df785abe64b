#!/usr/bin/env python3
"""Writes cells/kr6_seam_900.yaml: a closed weld seam on a table for the KR 6, as large
Cartesian jobs are run (descartes_light issue #55: 900 points with a free tool axis).

The seam is a 0.24 m x 0.16 m rectangle with 3 cm corner radii, 6 cm above the robot's
base plane, sampled at N points evenly by arc length (1.1 mm apart for N = 900); the
flange points down and may turn freely about its axis (sampled every 10 degrees).

    scripts/make_seam_cell.py [N] > cells/kr6_seam_900.yaml
"""
import math
import sys

N = int(sys.argv[1]) if len(sys.argv) > 1 else 900
CX, CY, W, H, R, Z = 0.45, 0.0, 0.24, 0.16, 0.03, 0.06

# The seam as straight pieces and quarter arcs, counter-clockwise from the lower left.
pieces = [
    ("line", (CX - W / 2 + R, CY - H / 2), (1, 0), W - 2 * R),
    ("arc", (CX + W / 2 - R, CY - H / 2 + R), -math.pi / 2),
    ("line", (CX + W / 2, CY - H / 2 + R), (0, 1), H - 2 * R),
    ("arc", (CX + W / 2 - R, CY + H / 2 - R), 0.0),
    ("line", (CX + W / 2 - R, CY + H / 2), (-1, 0), W - 2 * R),
    ("arc", (CX - W / 2 + R, CY + H / 2 - R), math.pi / 2),
    ("line", (CX - W / 2, CY + H / 2 - R), (0, -1), H - 2 * R),
    ("arc", (CX - W / 2 + R, CY - H / 2 + R), math.pi),
]


def length(p):
    return p[3] if p[0] == "line" else math.pi / 2 * R


def at(d):
    for p in pieces:
        if d <= length(p) + 1e-12:
            if p[0] == "line":
                return p[1][0] + p[2][0] * d, p[1][1] + p[2][1] * d
            a = p[2] + d / R
            return p[1][0] + R * math.cos(a), p[1][1] + R * math.sin(a)
        d -= length(p)
    raise ValueError(d)


total = sum(length(p) for p in pieces)
print(f"""# A closed weld seam on a table for the KUKA KR 6 R700 sixx: {N} points
# {1000 * total / N:.1f} mm apart on a 0.24 m x 0.16 m rectangle with 3 cm corner radii, the flange
# pointing down and free to turn about its axis (every 10 degrees: 36 orientations per
# point, 8 OPW branches each, fewer within the joint limits). A large Cartesian job as
# users run them; written by scripts/make_seam_cell.py.
cellplan: 1
name: kr6-seam-{N}
robot:
  urdf: robots/kuka_kr6_r700_sixx.urdf
  # The URDF's efforts and the cell's acceleration limits are estimates (its header says
  # how they were made): check says the torques are not verified against the drives.
  limit_sources: {{torque: estimate, acceleration: estimate}}
  tool_link: tool0
  ik: {{solver: opw, a1: 0.025, a2: -0.035, b: 0.0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080,
       offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}}
objects:
  - name: table            # its top at z = 0.02, 4 cm below the seam
    box: [0.50, 0.60, 0.04]
    pose: {{xyz: [0.45, 0.0, 0.0]}}
planner:
  metric: time
  seed: 1
task:
  coordinates: cartesian
  orientation: rpy
  free_axis: {{step_deg: 10}}
  points:""")
for i in range(N):
    x, y = at(total * i / N)
    print(f"    - {{x: {x:.5f}, y: {y:.5f}, z: {Z}, rpy: [3.141592653589793, 0, 0]}}")
