#!/usr/bin/env python3
"""Writes panda_dual/: two Panda-like 7-DoF arms side by side on a bench, with mesh collisions.

Run from this folder: python3 make_panda_dual.py
The output (URDF, profile, 13 small binary STL files) is committed; this script documents how
its numbers were derived. It copies no file: the kinematics are the published facts of the
Franka Emika Panda (joint origins of Franka's URDF description, equivalently its modified DH
table: d1 = 0.333, d3 = 0.316, a4 = 0.0825, a5 = -0.0825, d5 = 0.384, a7 = 0.088, flange
0.107; the joint limits of its datasheet), and the collision shapes are our own capsule-like
meshes around the links, not Franka's.

Frames: world = the floor under the bench, x forward, y left, z up. Each arm's base (link0)
stands upright on the bench top at (BASE_X, +-HALF_WIDTH, BENCH_Z), facing +x; the right arm is the
left arm's mirror image about the xz-plane (identical Panda chains: a Panda at q = 0 lies in
its base's xz-plane), so the map build derives the right arm's maps from the left's.

Kinematic structure (why ctamp's semi-analytic IK applies, docs/formats/robot_profile.md):
axes 1, 2, 3 meet in the shoulder point S (0.333 above the base), axes 5 and 6 meet in the
point W, and axis 7 is offset by 0.088 from W. Not SRS (the elbow and the wrist are offset).

Collision meshes (all convex: ctamp wraps meshes in their convex hulls): a polygonal
cylinder along each link's own axis where it is symmetric about it, and spheres at the joints,
each circumscribing the shape it stands for (conservative). Mesh vertices are in metres.
"""
import math
import os
import shutil

from stl import write_stl

STL_HEADER = b"panda_dual (ctamp)"

# The arm bases: BASE_X forward, 2 * HALF_WIDTH apart, on a bench BENCH_Z high: the shoulders
# (0.333 above the bases) then sit at the default robot's shoulder positions in x and y, so the
# shipped scenes and the experiments' generators (which place cups relative to the left
# shoulder) fit this robot too, and the table (from x = 0.45) clears the bench.
BASE_X = 0.35
HALF_WIDTH = 0.256
BENCH_Z = 0.80
N = 16             # polygon sides around a cylinder
# Panda joint limits (radians), from Franka's datasheet.
LIMITS = [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
          (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)]
HALF_PI = math.pi / 2
# Joint origins (xyz, rpy) of the published URDF, each joint rotating about its own z.
JOINTS = [((0, 0, 0.333), (0, 0, 0)), ((0, 0, 0), (-HALF_PI, 0, 0)),
          ((0, -0.316, 0), (HALF_PI, 0, 0)), ((0.0825, 0, 0), (HALF_PI, 0, 0)),
          ((-0.0825, 0.384, 0), (-HALF_PI, 0, 0)), ((0, 0, 0), (HALF_PI, 0, 0)),
          ((0.088, 0, 0), (HALF_PI, 0, 0))]
FLANGE = 0.107


def f(x):
    return f"{x:.15g}"


def vec(v):
    return " ".join(f(x) for x in v)


def cylinder(r, z0, z1):
    """A polygonal prism around the z axis from z0 to z1, circumscribing radius r."""
    R = r / math.cos(math.pi / N)
    v = [(R * math.cos(2 * math.pi * k / N), R * math.sin(2 * math.pi * k / N), z)
         for z in (z0, z1) for k in range(N)]
    v += [(0, 0, z0), (0, 0, z1)]
    t = []
    for k in range(N):
        a, b = k, (k + 1) % N
        t += [(a, b, N + a), (b, N + b, N + a), (2 * N, b, a), (2 * N + 1, N + a, N + b)]
    return v, t


def sphere(r, c=(0, 0, 0)):
    """An octahedron subdivided once, pushed out so that every face stays outside radius r."""
    v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    t = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    cache, nt = {}, []

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in cache:
            p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
            n = math.sqrt(sum(x * x for x in p))
            v.append(tuple(x / n for x in p))
            cache[key] = len(v) - 1
        return cache[key]
    for a, b, cc in t:
        ab, bc, ca = mid(a, b), mid(b, cc), mid(cc, a)
        nt += [(a, ab, ca), (b, bc, ab), (cc, ca, bc), (ab, bc, ca)]
    worst = min(math.sqrt(sum(((v[a][i] + v[b][i] + v[k][i]) / 3) ** 2 for i in range(3)))
                for a, b, k in nt)
    R = r / worst
    return [tuple(R * p[i] + c[i] for i in range(3)) for p in v], nt


def merge(*parts):
    v, t = [], []
    for pv, pt in parts:
        t += [tuple(k + len(v) for k in tri) for tri in pt]
        v += pv
    return v, t




# Each link's meshes in its own frame (the URDF link frame), as (name, mesh) pairs; one mesh
# per convex part. Radii: the Panda's links are about 0.06 m in radius.
LINK_MESHES = {
    "link0": [("base", cylinder(0.08, 0.0, 0.20))],
    # Shoulder: a sphere at S (link1's origin is S).
    "link1": [("shoulder", sphere(0.085)), ("column", cylinder(0.07, -0.20, -0.04))],
    # Upper arm along axis 3 (link3's z), from S (z = -0.316) to the elbow.
    "link3": [("upper", cylinder(0.06, -0.28, 0.0))],
    # Elbow: a sphere around the elbow joint (link4's origin) and the offset back to axis 5.
    "link4": [("elbow", sphere(0.075)), ("elbow2", sphere(0.065, (-0.0825, 0.0, 0.0)))],
    # Forearm along axis 5 (link5's z), from the elbow offset (z = -0.384) to W.
    "link5": [("forearm", cylinder(0.055, -0.33, -0.04)), ("wrist", sphere(0.065))],
    # Wrist: joint 7's housing along axis 7 (link7's z) down to the flange.
    "link7": [("wrist7", cylinder(0.055, -0.06, FLANGE))],
}


def arm(side, sign, mesh_dir):
    p = f"{side}_arm"
    out = [f'  <joint name="{p}_mount" type="fixed">\n    <parent link="bench"/>\n'
           f'    <child link="{p}_link0"/>\n'
           f'    <origin xyz="{f(BASE_X)} {f(sign * HALF_WIDTH)} {f(BENCH_Z)}" rpy="0 0 0"/>\n'
           f'  </joint>\n']

    def link(name):
        key = name[len(p) + 1:]
        body = ""
        for part, mesh in LINK_MESHES.get(key, []):
            file = f"{key}_{part}.stl"
            if sign > 0:  # one file per part, shared by both arms (the shapes are symmetric)
                write_stl(os.path.join(mesh_dir, file), *mesh, STL_HEADER)
            body += (f'    <collision>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
                     f'      <geometry><mesh filename="meshes/{file}"/></geometry>\n'
                     f'    </collision>\n')
        return f'  <link name="{name}">\n{body}  </link>\n'
    out.append(link(f"{p}_link0"))
    for i, ((xyz, rpy), (lo, hi)) in enumerate(zip(JOINTS, LIMITS)):
        parent, child = f"{p}_link{i}", f"{p}_link{i + 1}"
        out.append(f'  <joint name="{p}_joint{i + 1}" type="revolute">\n'
                   f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
                   f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n    <axis xyz="0 0 1"/>\n'
                   f'    <limit lower="{f(lo)}" upper="{f(hi)}" effort="87" velocity="2.1"/>\n'
                   f'  </joint>\n')
        out.append(link(child))
    out.append(f'  <joint name="{p}_flange_joint" type="fixed">\n    <parent link="{p}_link7"/>\n'
               f'    <child link="{p}_flange"/>\n    <origin xyz="0 0 {f(FLANGE)}" rpy="0 0 0"/>\n'
               f'  </joint>\n  <link name="{p}_flange"/>\n')
    return "".join(out)


PROFILE = """# Robot profile of panda_dual.urdf (format: docs/formats/robot_profile.md). Generated by
# data/robots/make_panda_dual.py.
name: panda_dual
arms:
{arms}"""

ARM_PROFILE = """  {side}:
    base_link: {side}_arm_link0
    tip_link: {side}_arm_flange
    # The Panda hand sits at -45 degrees about the flange's z; its TCP is 0.1034 m beyond the
    # flange, between the fingertips; z_T is the approach axis.
    tcp_offset: {{xyz: [0, 0, 0.1034], rpy: [0, 0, -0.785398163397448]}}
    # A box around the hand, in the TCP frame: from the flange to 1 cm past the TCP.
    hand: {{size: [0.07, 0.21, 0.11], xyz: [0, 0, -0.045]}}
"""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = os.path.join(here, "panda_dual")
    mesh_dir = os.path.join(out_dir, "meshes")
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(mesh_dir)
    s = ['<?xml version="1.0"?>\n',
         '<!-- Generated by data/robots/make_panda_dual.py; see that script for the sources. -->\n',
         '<robot name="panda_dual">\n',
         '  <link name="bench">\n']
    # The bench: a box under both arm bases (x from 0.13 to 0.43), as a mesh of its own.
    v = [(x, y, z) for z in (0.0, BENCH_Z) for y in (-0.45, 0.45) for x in (0.13, 0.43)]
    t = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4), (2, 6, 3), (3, 6, 7),
         (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    write_stl(os.path.join(mesh_dir, "bench.stl"), v, t, STL_HEADER)
    s.append('    <collision>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
             '      <geometry><mesh filename="meshes/bench.stl"/></geometry>\n    </collision>\n'
             '  </link>\n')
    s.append(arm("left", 1, mesh_dir))
    s.append(arm("right", -1, mesh_dir))
    s.append("</robot>\n")
    with open(os.path.join(out_dir, "panda_dual.urdf"), "w") as out:
        out.write("".join(s))
    with open(os.path.join(out_dir, "panda_dual.profile.yaml"), "w") as out:
        out.write(PROFILE.format(arms="".join(ARM_PROFILE.format(side=x)
                                              for x in ("left", "right"))))


if __name__ == "__main__":
    main()
