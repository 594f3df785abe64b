#!/usr/bin/env python3
"""Writes the six-axis robots' URDFs (cells/robots/) and their simple collision meshes
(meshes/<robot>/). Run from the repository root:  python3 scripts/make_robots.py
The outputs are committed; the build never runs this script.

Kinematics follow the ROS-Industrial support packages' joint frames, so that the OPW
parameters of opw_kinematics (Brandstoetter et al. 2014) hold:
  KUKA KR 6 R700 sixx: a1 0.025, a2 -0.035, b 0, c1 0.400, c2 0.315, c3 0.365, c4 0.080,
                       offsets (0, -pi/2, 0, 0, 0, 0), signs (-1, 1, 1, -1, 1, -1)
  ABB IRB 2400/10:     a1 0.100, a2 -0.135, b 0, c1 0.615, c2 0.705, c3 0.755, c4 0.085,
                       offsets (0, 0, -pi/2, 0, 0, 0), signs (1, 1, 1, 1, 1, 1)
Joint limits, speeds, rated payloads and weights from the makers' data sheets (cited in
the URDFs). KR 6 and IRB 2400: link shapes are convex capsules, prisms and boxes around the
joint axes, overlapping at the joints; link masses an estimate adding up to the data
sheet's weight, inertias those of each link's main shape (the URDF header says which
figure comes from where).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from make_meshes import box_triangles, prism_triangles, write_stl  # noqa: E402

ROOT = os.path.join(os.path.dirname(__file__), "..")


def deg(x):
    return x * math.pi / 180.0


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12, m * (sx * sx + sz * sz) / 12, m * (sx * sx + sy * sy) / 12)


def _frame(p0, p1):
    """Unit axis from p0 to p1 and two unit vectors across it."""
    d = [b - a for a, b in zip(p0, p1)]
    length = math.sqrt(sum(c * c for c in d))
    u = [c / length for c in d]
    t = [1.0, 0.0, 0.0] if abs(u[0]) < 0.9 else [0.0, 1.0, 0.0]
    v = [u[1] * t[2] - u[2] * t[1], u[2] * t[0] - u[0] * t[2], u[0] * t[1] - u[1] * t[0]]
    nv = math.sqrt(sum(c * c for c in v))
    v = [c / nv for c in v]
    w = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    return u, v, w, length


def capsule_triangles(p0, p1, radius, sides=8, rings=2):
    """A closed convex capsule around the segment p0-p1 that contains the true capsule of
    `radius` (its polygons circumscribe the circles and the hemispheres)."""
    u, v, w, _ = _frame(p0, p1)
    r = radius / (math.cos(math.pi / sides) * math.cos(math.pi / (4 * rings)))

    def point(c, along, across, phi):
        return tuple(c[i] + along * u[i] + across * (math.cos(phi) * v[i] + math.sin(phi) * w[i]) for i in range(3))

    # Rings from the pole at p0 (polar angle pi) over the hemisphere, then the other.
    rows = []
    for k in range(1, rings + 1):
        a = math.pi / 2 * k / rings  # from the pole (0) to the equator (pi/2)
        rows.append((p0, -r * math.cos(a), r * math.sin(a)))
    for k in range(rings, 0, -1):
        a = math.pi / 2 * k / rings
        rows.append((p1, r * math.cos(a), r * math.sin(a)))
    ring_pts = [[point(c, al, ac, 2 * math.pi * i / sides) for i in range(sides)] for c, al, ac in rows]
    pole0 = point(p0, -r, 0, 0)
    pole1 = point(p1, r, 0, 0)
    tris = []
    first, last = ring_pts[0], ring_pts[-1]
    for i in range(sides):
        j = (i + 1) % sides
        tris.append((pole0, first[j], first[i]))
        tris.append((pole1, last[i], last[j]))
    for ra, rb in zip(ring_pts, ring_pts[1:]):
        for i in range(sides):
            j = (i + 1) % sides
            tris.append((ra[i], ra[j], rb[j]))
            tris.append((ra[i], rb[j], rb[i]))
    return tris


def cylinder_triangles(p0, p1, radius, sides=8):
    """A closed prism around the segment p0-p1 containing the cylinder of `radius`."""
    u, v, w, _ = _frame(p0, p1)
    r = radius / math.cos(math.pi / sides)
    ring = [[tuple(c[k] + r * (math.cos(2 * math.pi * i / sides) * v[k] + math.sin(2 * math.pi * i / sides) * w[k])
                   for k in range(3)) for i in range(sides)] for c in (p0, p1)]
    tris = []
    for i in range(sides):
        j = (i + 1) % sides
        tris.append((tuple(p0), ring[0][j], ring[0][i]))
        tris.append((tuple(p1), ring[1][i], ring[1][j]))
        tris.append((ring[0][i], ring[0][j], ring[1][j]))
        tris.append((ring[0][i], ring[1][j], ring[1][i]))
    return tris


def shape_triangles(shape):
    kind = shape[0]
    if kind == "capsule":
        return capsule_triangles(*shape[1:])
    if kind == "rod":  # a prism reaching `radius` past both ends: it covers the joint there
        _, p0, p1, r = shape
        u, _, _, _ = _frame(p0, p1)
        return cylinder_triangles([a - r * c for a, c in zip(p0, u)], [b + r * c for b, c in zip(p1, u)], r, sides=8)
    if kind == "cylinder":
        return cylinder_triangles(*shape[1:])
    return box_triangles(*shape[1:])


def shape_extent(shape):
    """(centre, axis or None, length, radius) of a shape, for its inertia."""
    if shape[0] in ("capsule", "cylinder", "rod"):
        _, p0, p1, r = shape
        u, _, _, length = _frame(p0, p1)
        return [(a + b) / 2 for a, b in zip(p0, p1)], u, length + (0 if shape[0] == "cylinder" else 2 * r), r
    _, lo, hi = shape
    return [(a + b) / 2 for a, b in zip(lo, hi)], None, [b - a for a, b in zip(lo, hi)], None


def link_inertial(mass, shape):
    """Centre of mass and inertia (about it, link axes) of `mass` spread as the solid main
    shape: a cylinder of the shape's length and radius, or its box."""
    c, u, length, r = shape_extent(shape)
    if u is None:
        ixx, iyy, izz = box_inertia(mass, *length)
        return c, [[ixx, 0, 0], [0, iyy, 0], [0, 0, izz]]
    i_axis = mass * r * r / 2
    i_across = mass * (3 * r * r + length * length) / 12
    inertia = [[i_across * (1 if a == b else 0) + (i_axis - i_across) * u[a] * u[b] for b in range(3)] for a in range(3)]
    return c, inertia


def robot(name, title, source, joints, links, tool_rpy, data_note):
    """joints: (name, parent, child, xyz, axis, lower_deg, upper_deg, vel_deg_s, effort);
    links: name -> (mass, [shapes]) in the link frame, the first shape the main one (its
    solid carries the mass); shapes ("capsule", p0, p1, r), ("cylinder", p0, p1, r) or
    ("box", lo, hi)."""
    mesh_dir = os.path.join(ROOT, "meshes", name)
    os.makedirs(mesh_dir, exist_ok=True)
    for old in os.listdir(mesh_dir):
        if old.endswith(".stl"):
            os.remove(os.path.join(mesh_dir, old))
    out = ['<?xml version="1.0"?>', "<!--", f"  {title}.", f"  Generated by scripts/make_robots.py. Joint limits and speeds: {source}."]
    out += [f"  {line}" for line in data_note]
    out += ["-->", f'<robot name="{name}">']
    for link, (m, shapes) in links.items():
        out.append(f'  <link name="{link}">')
        c, inertia = link_inertial(m, shapes[0])
        out.append(f'    <inertial><origin xyz="{c[0]:.4f} {c[1]:.4f} {c[2]:.4f}"/><mass value="{m}"/>')
        out.append(f'      <inertia ixx="{inertia[0][0]:.6f}" ixy="{inertia[0][1]:.6f}" ixz="{inertia[0][2]:.6f}" '
                   f'iyy="{inertia[1][1]:.6f}" iyz="{inertia[1][2]:.6f}" izz="{inertia[2][2]:.6f}"/></inertial>')
        for i, shape in enumerate(shapes):
            stl = f"{link}.stl" if len(shapes) == 1 else f"{link}_{i}.stl"
            write_stl(os.path.join(mesh_dir, stl), link, shape_triangles(shape))
            out.append(f'    <collision><geometry><mesh filename="../../meshes/{name}/{stl}"/></geometry></collision>')
        out.append("  </link>")
    for (jn, parent, child, xyz, axis, lo, hi, vel, eff) in joints:
        out.append(f'  <joint name="{jn}" type="revolute"><parent link="{parent}"/><child link="{child}"/>')
        out.append(f'    <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="0 0 0"/><axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>')
        out.append(f'    <limit lower="{deg(lo):.6f}" upper="{deg(hi):.6f}" velocity="{deg(vel):.6f}" effort="{eff}"/></joint>')
    out.append('  <link name="tool0"/>')
    out.append(f'  <joint name="flange" type="fixed"><parent link="link_6"/><child link="tool0"/>'
               f'<origin xyz="0 0 0" rpy="{tool_rpy[0]} {tool_rpy[1]} {tool_rpy[2]}"/></joint>')
    out.append("</robot>")
    with open(os.path.join(ROOT, "cells", "robots", f"{name}.urdf"), "w") as f:
        f.write("\n".join(out) + "\n")


def ur_robot(name, title, source, dh, links, masses, coms, limit_deg, vel_deg_s, efforts):
    """A Universal Robots arm from its published standard DH parameters dh = (d1, a2, a3,
    d4, d5, d6), alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Link i's frame is DH frame i-1
    turned by joint i, so joint i+1 sits at Tz(d_i) Tx(a_i) Rx(alpha_i) in it, base_link is
    the controller's base frame and tool0 the tool flange (the joint values are the
    controller's). links: name -> (box lo, box hi) in the link frame; coms: the maker's
    centres of mass in DH frame i, moved here into link i's frame."""
    d1, a2, a3, d4, d5, d6 = dh
    d = (d1, 0, 0, d4, d5, d6)
    a = (0, a2, a3, 0, 0, 0)
    alpha = (math.pi / 2, 0, 0, math.pi / 2, -math.pi / 2, 0)
    mesh_dir = os.path.join(ROOT, "meshes", name)
    os.makedirs(mesh_dir, exist_ok=True)
    out = ['<?xml version="1.0"?>', "<!--", f"  {title}.", f"  Generated by scripts/make_robots.py. {source}.",
           "  Masses and centres of mass: Universal Robots' published dynamics parameters; inertias: solid boxes of",
           "  the collision shapes about those centres (not makers' data). Collision shapes: boxes enclosing each link coarsely.",
           "-->", f'<robot name="{name}">']
    names = ["base_link"] + [f"link_{i}" for i in range(1, 7)]
    for i, link in enumerate(names):
        lo, hi = links[link]
        out.append(f'  <link name="{link}">')
        if i > 0:
            k = i - 1  # DH index of this link
            ca, sa = math.cos(alpha[k]), math.sin(alpha[k])
            cx, cy, cz = coms[k]
            c = (a[k] + cx, ca * cy - sa * cz, d[k] + sa * cy + ca * cz)  # Trans(a, 0, d) Rx(alpha) c
            ixx, iyy, izz = box_inertia(masses[k], *[y - x for x, y in zip(lo, hi)])
            out.append(f'    <inertial><origin xyz="{c[0]:.5f} {c[1]:.5f} {c[2]:.5f}"/><mass value="{masses[k]}"/>')
            out.append(f'      <inertia ixx="{ixx:.6f}" ixy="0" ixz="0" iyy="{iyy:.6f}" iyz="0" izz="{izz:.6f}"/></inertial>')
        write_stl(os.path.join(mesh_dir, f"{link}.stl"), link, box_triangles(lo, hi))
        out.append(f'    <collision><geometry><mesh filename="../../meshes/{name}/{link}.stl"/></geometry></collision>')
        out.append("  </link>")
    jn = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    for i in range(6):
        if i == 0:
            xyz, rpy = (0, 0, 0), (0, 0, 0)
        else:
            xyz, rpy = (a[i - 1], 0, d[i - 1]), (alpha[i - 1], 0, 0)
        out.append(f'  <joint name="{jn[i]}" type="revolute"><parent link="{names[i]}"/><child link="{names[i + 1]}"/>')
        out.append(f'    <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]!r} 0 0"/><axis xyz="0 0 1"/>')
        out.append(f'    <limit lower="{deg(-limit_deg):.6f}" upper="{deg(limit_deg):.6f}" velocity="{deg(vel_deg_s[i]):.6f}" effort="{efforts[i]}"/></joint>')
    out.append('  <link name="tool0"/>')
    out.append(f'  <joint name="flange" type="fixed"><parent link="link_6"/><child link="tool0"/><origin xyz="0 0 {d6}" rpy="0 0 0"/></joint>')
    out.append("</robot>")
    with open(os.path.join(ROOT, "cells", "robots", f"{name}.urdf"), "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    half_pi = math.pi / 2
    ur_robot("ur5e", "Universal Robots UR5e, six axes, 5 kg payload, 850 mm reach",
             "DH parameters d1 0.1625, a2 -0.425, a3 -0.3922, d4 0.1333, d5 0.0997, d6 0.0996 (Universal Robots, "
             "DH parameters for calculations of kinematics and dynamics); joint ranges +-360 deg at 180 deg/s, "
             "torques 150 N m (base, shoulder, elbow) and 28 N m (wrists) (UR5e technical specifications)",
             (0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996),
             {"base_link": ((-0.075, -0.075, 0.0), (0.075, 0.075, 0.085)),
              "link_1": ((-0.06, -0.06, 0.095), (0.06, 0.06, 0.22)),
              "link_2": ((-0.47, -0.055, 0.08), (0.05, 0.055, 0.19)),
              "link_3": ((-0.43, -0.045, -0.04), (0.04, 0.045, 0.06)),
              "link_4": ((-0.04, -0.04, 0.09), (0.04, 0.04, 0.17)),
              "link_5": ((-0.04, -0.04, 0.02), (0.04, 0.04, 0.13)),
              "link_6": ((-0.035, -0.035, 0.02), (0.035, 0.035, 0.094))},
             (3.761, 8.058, 2.846, 1.37, 1.3, 0.365),
             ((0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265), (0, -0.0018, 0.01634),
              (0, 0.0018, 0.01634), (0, 0, -0.001159)),
             360, (180, 180, 180, 180, 180, 180), (150, 150, 150, 28, 28, 28))
    # KR 6 R700 sixx. Rated payload 6 kg, weight approx. 50 kg (KR AGILUS sixx
    # specification). The link shapes are convex capsules and prisms around the joint
    # axes of the kinematics (the data sheet's main dimensions: A1 height 400, offsets 25,
    # 315, 35, 365, 80 mm), their radii estimated from the dimension drawing's link widths,
    # overlapping at every joint so no gap is left between links. Link masses: an estimate
    # that adds up to the data sheet's 50 kg (heavier near the base, as the motors sit
    # there); each spread as the solid of its main shape.
    kr6_links = {
        "base_link": (13.0, [("cylinder", (0, 0, 0), (0, 0, 0.215), 0.11)]),
        "link_1": (11.0, [("rod", (0, 0, -0.12), (0.025, 0, 0), 0.095)]),
        "link_2": (9.5, [("rod", (0, 0, 0), (0.315, 0, 0), 0.065)]),
        "link_3": (7.5, [("rod", (-0.04, 0, 0.035), (0.11, 0, 0.035), 0.06)]),
        "link_4": (5.5, [("rod", (0.09, 0, 0), (0.30, 0, 0), 0.045)]),
        "link_5": (2.5, [("rod", (0, 0, 0), (0.03, 0, 0), 0.045)]),
        "link_6": (1.0, [("cylinder", (-0.012, 0, 0), (0, 0, 0), 0.032)]),
    }
    kr6_joints = [("joint_a1", "base_link", "link_1", (0, 0, 0.400), (0, 0, -1), -170, 170, 360),
                  ("joint_a2", "link_1", "link_2", (0.025, 0, 0), (0, 1, 0), -190, 45, 300),
                  ("joint_a3", "link_2", "link_3", (0.315, 0, 0), (0, 1, 0), -120, 156, 360),
                  ("joint_a4", "link_3", "link_4", (0, 0, 0.035), (-1, 0, 0), -185, 185, 381),
                  ("joint_a5", "link_4", "link_5", (0.365, 0, 0), (0, 1, 0), -120, 120, 388),
                  ("joint_a6", "link_5", "link_6", (0.080, 0, 0), (-1, 0, 0), -350, 350, 615)]
    robot("kuka_kr6_r700_sixx", "KUKA KR 6 R700 sixx (KR AGILUS), six axes, rated payload 6 kg, 706.7 mm reach, 50 kg",
          "KUKA KR AGILUS sixx specification (KR 6 R700 sixx): A1 +-170 deg at 360 deg/s, A2 -190/+45 deg at 300 deg/s, "
          "A3 -120/+156 deg at 360 deg/s, A4 +-185 deg at 381 deg/s, A5 +-120 deg at 388 deg/s, A6 +-350 deg at 615 deg/s",
          with_efforts(kr6_joints, kr6_links, 6.0, (100, None, None, 20, 20, 10)), kr6_links, (0, half_pi, 0),
          data_note(6.0, 50.0))
    # IRB 2400/10. Rated payload 12 kg (the /10 variant's handling capacity), weight 380 kg
    # (ABB IRB 2400 product specification). Shapes and masses estimated as for the KR 6
    # (main dimensions: shoulder 615 mm up and 100 mm out, upper arm 705, forearm offset
    # 135, 755 mm to the wrist, flange 85 mm); the masses add up to 380 kg.
    irb_links = {
        "base_link": (123.0, [("box", (-0.35, -0.26, 0.0), (0.27, 0.26, 0.2))]),
        "link_1": (105.0, [("rod", (0, 0, 0.4), (0.1, 0, 0.615), 0.22)]),
        "link_2": (50.0, [("rod", (0, 0, 0), (0, 0, 0.705), 0.11)]),
        "link_3": (55.0, [("rod", (-0.25, 0, 0.135), (0.2, 0, 0.135), 0.12)]),
        "link_4": (30.0, [("rod", (0.02, 0, 0), (0.37, 0, 0), 0.07)]),
        "link_5": (14.0, [("rod", (0, -0.05, 0), (0, 0.05, 0), 0.065)]),
        "link_6": (3.0, [("cylinder", (-0.025, 0, 0), (0, 0, 0), 0.045)]),
    }
    irb_joints = [("joint_1", "base_link", "link_1", (0, 0, 0), (0, 0, 1), -180, 180, 150),
                  ("joint_2", "link_1", "link_2", (0.1, 0, 0.615), (0, 1, 0), -100, 110, 150),
                  ("joint_3", "link_2", "link_3", (0, 0, 0.705), (0, 1, 0), -60, 65, 150),
                  ("joint_4", "link_3", "link_4", (0.258, 0, 0.135), (1, 0, 0), -200, 200, 360),
                  ("joint_5", "link_4", "link_5", (0.497, 0, 0), (0, 1, 0), -120, 120, 360),
                  ("joint_6", "link_5", "link_6", (0.085, 0, 0), (1, 0, 0), -400, 400, 450)]
    robot("abb_irb2400", "ABB IRB 2400/10, six axes, rated payload 12 kg, 1.55 m reach, 380 kg",
          "ABB IRB 2400 product specification: axis 1 +-180 deg at 150 deg/s, axis 2 -100/+110 deg at 150 deg/s, "
          "axis 3 -60/+65 deg at 150 deg/s, axis 4 +-200 deg at 360 deg/s, axis 5 +-120 deg at 360 deg/s, axis 6 +-400 deg at 450 deg/s",
          with_efforts(irb_joints, irb_links, 12.0, (1000, None, None, 100, 100, 50)), irb_links, (0, half_pi, 0),
          data_note(12.0, 380.0))


def data_note(payload, weight):
    return [f"  Rated payload {payload} kg and weight {weight} kg: the data sheet. Link masses: an estimate adding up to the",
            "  weight; inertias: each link's mass as the solid of its main collision shape (an estimate). Collision shapes:",
            "  convex capsules, prisms and boxes around the joint axes, fitted to the data sheet's main dimensions, radii",
            "  estimated, overlapping at the joints (no gaps). Efforts (N m, joint side): the makers publish no axis torques;",
            "  the pitch axes get twice the static torque of the stretched arm holding the rated payload (horizontal),",
            "  the others an estimate. Acceleration limits are the cells' (planner.acceleration_limits), estimates too.",
            "  Joint values are the controller's axis values (ROS-Industrial convention)."]


def with_efforts(joints, links, payload, fixed):
    """Joint tuples with their effort: `fixed` where given, else (pitch axes) twice the
    static gravity torque of the arm stretched horizontally with the rated payload at the
    flange: each downstream mass at its distance from the joint in the joint's plane."""
    origin = {"base_link": (0.0, 0.0, 0.0)}
    for (jn, parent, child, xyz, *_rest) in joints:
        origin[child] = tuple(o + x for o, x in zip(origin[parent], xyz))
    out = []
    names = [j[2] for j in joints]
    for i, (jn, parent, child, xyz, axis, lo, hi, vel) in enumerate(joints):
        if fixed[i] is not None:
            out.append((jn, parent, child, xyz, axis, lo, hi, vel, fixed[i]))
            continue
        pivot = origin[child]
        torque = 0.0
        for link in names[i:]:
            m, shapes = links[link]
            c = link_inertial(m, shapes[0])[0]
            p = [o + x for o, x in zip(origin[link], c)]
            torque += m * 9.81 * math.hypot(p[0] - pivot[0], p[2] - pivot[2])
        flange = origin["link_6"]
        torque += payload * 9.81 * math.hypot(flange[0] - pivot[0], flange[2] - pivot[2])
        out.append((jn, parent, child, xyz, axis, lo, hi, vel, int(math.ceil(2 * torque / 10.0)) * 10))
    return out


if __name__ == "__main__":
    main()
