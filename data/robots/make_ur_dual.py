#!/usr/bin/env python3
"""Writes ur_dual/: a torso with two UR5e-like 6-DoF arms and mesh collision geometry.

Run from this folder: python3 make_ur_dual.py
The output (ur_dual.urdf, ur_dual.profile.yaml, meshes/) is committed; this script documents
how its numbers were derived. Nothing is copied from a published URDF: the arms follow the
UR5e's published Denavit-Hartenberg parameters (Universal Robots, "DH parameters for
calculations of kinematics and dynamics"):

    d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 (metres),
    alpha = (pi/2, 0, 0, pi/2, -pi/2, 0),

i.e. joint i+1's URDF origin is Tz(d_i) Tx(a_i) Rx(alpha_i) in link i's frame, the flange
Tz(d6) after joint 6; joints 2, 3 and 4 are parallel, axes 5 and 6 meet (UR-like: ctamp solves
its IK analytically, src/ctamp/robot/ur_ik.h). Joint limits: +-2 pi, the elbow +-pi (the
manufacturer's default configuration).

Frames: world = the torso's foot, x forward, y left, z up. The torso is a column 0.30 m deep,
0.40 m wide and 1.40 m high; a bracket on each side carries an arm base at (0.36, +-0.28,
0.86), 6 cm above the shipped scenes' table top (0.80 m, from x = 0.45 m on). Each base is
turned about z so that the stretched arm at q = 0 points sideways out of the torso (the left
arm to +y, the right to -y), clear of the table and of the objects on it: the scenes without
an `initial_q` start there.

Collision model: every link is a few cylinders and boxes, each a <mesh> of one shared unit
shape (meshes/cylinder.stl, radius 1 and length 1 along z, circumscribed 16-gon; meshes/box.stl,
1 m cube) scaled by the URDF's `scale` and referenced by a path relative to the URDF. ctamp
checks meshes as convex hulls, so a link of several parts gets one <collision> per part. The
upper arm sits 0.138 m along the joint axes from the forearm (as on the real arm), so the
elbow folds without the two tubes touching.
"""
import math
import os

from stl import write_stl

STL_HEADER = b"ctamp ur_dual"

D1, A2, A3, D4, D5, D6 = 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996
TWO_PI = 2 * math.pi
N = 16  # polygon sides of the unit cylinder
BASE_X, BASE_Y, BASE_Z = 0.36, 0.28, 0.86
UPPER_ARM_OFFSET = 0.138  # along the joint-2 axis, shoulder to upper-arm tube


def cylinder_mesh():
    R = 1 / math.cos(math.pi / N)  # circumscribed: the mesh contains the unit cylinder
    v = [(R * math.cos(2 * math.pi * k / N), R * math.sin(2 * math.pi * k / N), s * 0.5)
         for s in (-1, 1) for k in range(N)]
    v += [(0, 0, -0.5), (0, 0, 0.5)]
    f = []
    for k in range(N):
        a, b = k, (k + 1) % N
        f += [(a, b, N + a), (b, N + b, N + a), (2 * N, b, a), (2 * N + 1, N + a, N + b)]
    return v, f


def box_mesh():
    v = [(x * 0.5, y * 0.5, z * 0.5) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
    f = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4), (2, 6, 3), (3, 6, 7),
         (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return v, f




def num(x):
    return "%.15g" % x


def cylinder(radius, length, xyz, rpy=(0, 0, 0)):
    return collision("cylinder", (radius, radius, length), xyz, rpy)


def box(size, xyz):
    return collision("box", size, xyz, (0, 0, 0))


def collision(shape, scale, xyz, rpy):
    return (f'    <collision>\n'
            f'      <origin xyz="{" ".join(map(num, xyz))}" rpy="{" ".join(map(num, rpy))}"/>\n'
            f'      <geometry><mesh filename="meshes/{shape}.stl" '
            f'scale="{" ".join(map(num, scale))}"/></geometry>\n'
            f'    </collision>\n')


def link(name, collisions=()):
    return f'  <link name="{name}">\n' + "".join(collisions) + "  </link>\n"


def joint(name, kind, parent, child, xyz, rpy, limit=None):
    text = (f'  <joint name="{name}" type="{kind}">\n'
            f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{" ".join(map(num, xyz))}" rpy="{" ".join(map(num, rpy))}"/>\n')
    if kind == "revolute":
        text += (f'    <axis xyz="0 0 1"/>\n'
                 f'    <limit lower="{num(-limit)}" upper="{num(limit)}" effort="150" '
                 f'velocity="3.14"/>\n')
    return text + "  </joint>\n"


def arm(side, y, yaw):
    p = side + "_"
    h = math.pi / 2
    out = joint(p + "arm_mount", "fixed", "torso", p + "base_link", (BASE_X, y, BASE_Z),
                (0, 0, yaw))
    # The base: a drum below the shoulder.
    out += link(p + "base_link", [cylinder(0.075, 0.09, (0, 0, 0.045))])
    out += joint(p + "shoulder_pan_joint", "revolute", p + "base_link", p + "shoulder_link",
                 (0, 0, 0), (0, 0, 0), TWO_PI)
    # The shoulder: a drum about joint 1 and a drum about joint 2 (along -y here, which is the
    # joint-2 axis: Rx(pi/2) z = -y).
    out += link(p + "shoulder_link", [cylinder(0.06, 0.10, (0, 0, 0.13)),
                                      cylinder(0.06, 0.16, (0, -0.02, D1), (h, 0, 0))])
    out += joint(p + "shoulder_lift_joint", "revolute", p + "shoulder_link", p + "upper_arm_link",
                 (0, 0, D1), (h, 0, 0), TWO_PI)
    # The upper arm: a tube along x to the elbow, offset along the joint axes, with a drum at
    # each end.
    out += link(p + "upper_arm_link", [
        cylinder(0.054, -A2, (A2 / 2, 0, UPPER_ARM_OFFSET), (0, h, 0)),
        cylinder(0.06, 0.13, (0, 0, 0.125)),
        cylinder(0.055, 0.13, (A2, 0, 0.125))])
    out += joint(p + "elbow_joint", "revolute", p + "upper_arm_link", p + "forearm_link",
                 (A2, 0, 0), (0, 0, 0), math.pi)
    out += link(p + "forearm_link", [cylinder(0.045, -A3, (A3 / 2, 0, 0), (0, h, 0)),
                                     cylinder(0.05, 0.11, (0, 0, 0.005))])
    out += joint(p + "wrist_1_joint", "revolute", p + "forearm_link", p + "wrist_1_link",
                 (A3, 0, 0), (0, 0, 0), TWO_PI)
    out += link(p + "wrist_1_link", [cylinder(0.045, 0.13, (0, 0, 0.115))])
    out += joint(p + "wrist_2_joint", "revolute", p + "wrist_1_link", p + "wrist_2_link",
                 (0, 0, D4), (h, 0, 0), TWO_PI)
    out += link(p + "wrist_2_link", [cylinder(0.045, 0.09, (0, 0, 0.06))])
    out += joint(p + "wrist_3_joint", "revolute", p + "wrist_2_link", p + "wrist_3_link",
                 (0, 0, D5), (-h, 0, 0), TWO_PI)
    out += link(p + "wrist_3_link", [cylinder(0.04, 0.055, (0, 0, D6 - 0.0275))])
    out += joint(p + "flange_joint", "fixed", p + "wrist_3_link", p + "flange", (0, 0, D6),
                 (0, 0, 0))
    out += link(p + "flange")
    return out


PROFILE = """\
# Robot profile of ur_dual (format: docs/formats/robot_profile.md). Generated by
# data/robots/make_ur_dual.py.
name: ur_dual
arms:
  left:
    base_link: left_base_link
    tip_link: left_flange
    # The TCP 0.10 m beyond the flange, between the fingers; z_T is the approach axis.
    tcp_offset: {xyz: [0, 0, 0.10], rpy: [0, 0, 0]}
    # A box around the hand, in the TCP frame: from the flange to 2 cm past the TCP.
    hand: {size: [0.08, 0.16, 0.12], xyz: [0, 0, -0.04], rpy: [0, 0, 0]}
  right:
    base_link: right_base_link
    tip_link: right_flange
    tcp_offset: {xyz: [0, 0, 0.10], rpy: [0, 0, 0]}
    hand: {size: [0.08, 0.16, 0.12], xyz: [0, 0, -0.04], rpy: [0, 0, 0]}
"""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = os.path.join(here, "ur_dual")
    os.makedirs(os.path.join(out_dir, "meshes"), exist_ok=True)
    write_stl(os.path.join(out_dir, "meshes", "cylinder.stl"), *cylinder_mesh(), STL_HEADER)
    write_stl(os.path.join(out_dir, "meshes", "box.stl"), *box_mesh(), STL_HEADER)
    text = ('<?xml version="1.0"?>\n<!-- Generated by data/robots/make_ur_dual.py; see that '
            'script for the conventions. -->\n<robot name="ur_dual">\n')
    # The torso column and the two arm brackets (top 0.86 m, under the arm bases).
    text += link("torso", [box((0.30, 0.40, 1.40), (0, 0, 0.70)),
                           box((0.30, 0.16, 0.06), (0.25, BASE_Y, BASE_Z - 0.03)),
                           box((0.30, 0.16, 0.06), (0.25, -BASE_Y, BASE_Z - 0.03))])
    # At q = 0 the stretched arm points along -x of its base: yaw -pi/2 turns it to +y.
    text += arm("left", BASE_Y, -math.pi / 2)
    text += arm("right", -BASE_Y, math.pi / 2)
    text += "</robot>\n"
    with open(os.path.join(out_dir, "ur_dual.urdf"), "w") as out:
        out.write(text)
    with open(os.path.join(out_dir, "ur_dual.profile.yaml"), "w") as out:
        out.write(PROFILE)


if __name__ == "__main__":
    main()
