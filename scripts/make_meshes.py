#!/usr/bin/env python3
"""Writes the cell meshes in meshes/ (ASCII STL, metres). Run from the repository root:
    python3 scripts/make_meshes.py
The outputs are committed; the build never runs this script.

tray.stl      open tray 0.16 x 0.16 m, 0.04 m deep, 0.01 m walls; its frame is the
              centre of the underside of the floor.
obstacle.stl  a closed block 0.14 x 0.12 x 0.45 m; its frame is the centre of its base.
paper_arm/*.stl  collision meshes of the paper arm's links, each in its URDF link frame
              (cells/robots/paper_arm.urdf): column (24-gon prism, r = 0.06, z 0..0.40),
              upper_arm (0.24 x 0.05 x 0.05 along +x from 0.03), forearm (0.15 x 0.04 x
              0.04 along -x from -0.025), hand (0.03 x 0.05 x 0.03 from 0.015 to 0.045).
"""
import math
import os


def box_triangles(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
             (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    return [(v[a], v[b], v[c]) for a, b, c in faces]


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    l = sum(c * c for c in n) ** 0.5
    return tuple(c / l for c in n)


def write_stl(path, name, triangles):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in triangles:
            n = normal(t)
            f.write(f"  facet normal {n[0]:.6g} {n[1]:.6g} {n[2]:.6g}\n    outer loop\n")
            for p in t:
                f.write(f"      vertex {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}\n")
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def prism_triangles(radius, z0, z1, sides=24):
    r = radius / math.cos(math.pi / sides)  # circumscribed: contains the cylinder
    ring = [(r * math.cos(2 * math.pi * i / sides), r * math.sin(2 * math.pi * i / sides)) for i in range(sides)]
    tris = []
    for i in range(sides):
        (xa, ya), (xb, yb) = ring[i], ring[(i + 1) % sides]
        tris.append(((xa, ya, z0), (xb, yb, z0), (xa, ya, z1)))
        tris.append(((xb, yb, z0), (xb, yb, z1), (xa, ya, z1)))
        tris.append(((0, 0, z0), (xb, yb, z0), (xa, ya, z0)))
        tris.append(((0, 0, z1), (xa, ya, z1), (xb, yb, z1)))
    return tris


def main():
    out = os.path.join(os.path.dirname(__file__), "..", "meshes")
    os.makedirs(out, exist_ok=True)
    h, w, d, t = 0.08, 0.08, 0.04, 0.01  # half extents, depth, wall
    tray = box_triangles((-h, -w, 0), (h, w, t))
    tray += box_triangles((-h, -w, t), (-h + t, w, d))
    tray += box_triangles((h - t, -w, t), (h, w, d))
    tray += box_triangles((-h + t, -w, t), (h - t, -w + t, d))
    tray += box_triangles((-h + t, w - t, t), (h - t, w, d))
    write_stl(os.path.join(out, "tray.stl"), "tray", tray)
    write_stl(os.path.join(out, "obstacle.stl"), "obstacle",
              box_triangles((-0.07, -0.06, 0), (0.07, 0.06, 0.45)))
    arm = os.path.join(out, "paper_arm")
    os.makedirs(arm, exist_ok=True)
    write_stl(os.path.join(arm, "column.stl"), "column", prism_triangles(0.06, 0.0, 0.40))
    write_stl(os.path.join(arm, "upper_arm.stl"), "upper_arm", box_triangles((0.03, -0.025, -0.025), (0.27, 0.025, 0.025)))
    write_stl(os.path.join(arm, "forearm.stl"), "forearm", box_triangles((-0.175, -0.02, -0.02), (-0.025, 0.02, 0.02)))
    write_stl(os.path.join(arm, "hand.stl"), "hand", box_triangles((0.015, -0.025, -0.015), (0.045, 0.025, 0.015)))


if __name__ == "__main__":
    main()
