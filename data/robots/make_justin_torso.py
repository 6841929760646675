#!/usr/bin/env python3
"""Writes justin_torso.urdf: a fixed two-arm torso with Justin's published proportions.

Run from this folder: python3 make_justin_torso.py > justin_torso.urdf
The URDF is committed; this script documents how its numbers were derived.

Frames: world = base plate, x forward, y left, z up. Each arm is an SRS 7-DoF chain in its own
base frame B: joints z-y-z (shoulder, all through the shoulder point), y (elbow, 0.40 m along
z), z-y-z (wrist, 0.39 m further), flange 0.118 m beyond the wrist centre. At q = 0 the arm is
straight along +z_B. Arm bases are 0.512 m apart, 1.48 m above the plate, at SHOULDER_X in
front of the torso's vertical axis (the torso leans forward), and B's z axis points sideways
out of the torso tilted TILT_DEG downwards (about the world x axis).

Collision model of an arm: URDF has no capsule, so each arm is a chain of capsules made of
primitives every URDF tool reads: a sphere at the shoulder, the elbow and the wrist centre, and
a cylinder along each segment from joint centre to joint centre (reaching OVERLAP into the next
shape), each sphere at least as wide as the cylinders that end in it. The upper arm's cylinder
starts UPPER_START beyond the shoulder centre, where its end still lies inside the shoulder
sphere, so that it does not sweep the mounting flange behind the shoulder when the arm turns. The shapes therefore leave
no gap from the shoulder to the hand (robot_model_test.cc, DefaultArmCollisionModelIsContinuous).
A segment's cylinder sits on the link that rotates about the segment's own axis (joint 3 for the
upper arm, joint 5 for the forearm, joint 7 for the wrist), where its pose does not depend on
that joint. Neighbouring segments overlap at every configuration, so the collision world never
checks them against each other (they overlap at q = 0: FclWorldOptions).
"""
import math

SHOULDER_X = 0.35
SHOULDER_Z = 1.48
HALF_WIDTH = 0.256
TILT_DEG = 30.0
TORSO_Z = 0.80  # the torso link's origin above the plate (hip height)
D_SE, D_EW, D_WF = 0.40, 0.39, 0.118
# Radii of the arm's collision shapes: joint spheres and segment cylinders.
R_SHOULDER, R_UPPER, R_ELBOW, R_FOREARM, R_WRIST, R_HAND_CYL = 0.085, 0.065, 0.07, 0.055, 0.06, 0.045
OVERLAP = 0.01  # how far a segment's cylinder reaches past a joint centre (or into the hand box)
UPPER_START = 0.05  # where the upper arm's cylinder starts, inside the shoulder sphere
LIMITS_DEG = [(-170, 170), (-120, 120), (-170, 170), (-120, 120), (-170, 170), (-45, 80),
              (-45, 135)]


def f(x):
    return f"{x:.15g}"


def vec(v):
    return " ".join(f(x) for x in v)


def shape(kind, dims, xyz=(0, 0, 0), rpy=(0, 0, 0)):
    if kind == "box":
        g = f'<box size="{vec(dims)}"/>'
    elif kind == "cylinder":
        g = f'<cylinder radius="{f(dims[0])}" length="{f(dims[1])}"/>'
    else:
        g = f'<sphere radius="{f(dims[0])}"/>'
    return (f'    <collision>\n      <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n'
            f'      <geometry>{g}</geometry>\n    </collision>\n'
            f'    <visual>\n      <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n'
            f'      <geometry>{g}</geometry>\n    </visual>\n')


def link(name, shapes=()):
    return f'  <link name="{name}">\n' + "".join(shapes) + '  </link>\n'


def fixed(name, parent, child, xyz, rpy=(0, 0, 0)):
    return (f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>\n'
            f'  </joint>\n')


def revolute(name, parent, child, xyz, axis, lim):
    lo, hi = (math.radians(v) for v in lim)
    return (f'  <joint name="{name}" type="revolute">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{vec(xyz)}" rpy="0 0 0"/>\n'
            f'    <axis xyz="{vec(axis)}"/>\n'
            f'    <limit lower="{f(lo)}" upper="{f(hi)}" effort="100" velocity="1.7"/>\n'
            f'  </joint>\n')


def arm(side, sign):
    p = side + "_arm"
    out = []
    # B's z axis: out of the torso (+y for the left arm), tilted down by TILT_DEG. A rotation
    # about world x by -sign*(90 + TILT) degrees takes z to (0, sign*cos(tilt), -sin(tilt))
    # and keeps x_B = x_W (forward).
    roll = -sign * math.radians(90.0 + TILT_DEG)
    out.append(fixed(f"{p}_mount", "torso", f"{p}_base", (SHOULDER_X, sign * HALF_WIDTH,
                                                          SHOULDER_Z - TORSO_Z), (roll, 0, 0)))
    # The mounting flange, behind the shoulder sphere.
    out.append(link(f"{p}_base", [shape("cylinder", (0.045, 0.04), (0, 0, -0.09))]))
    offsets = [(0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 0, D_SE), (0, 0, D_EW), (0, 0, 0), (0, 0, 0)]
    axes = [(0, 0, 1), (0, 1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1)]
    upper = D_SE + OVERLAP - UPPER_START  # shoulder to elbow; link3's origin is the shoulder
    forearm = D_EW + 2 * OVERLAP  # elbow to wrist; link5's origin is the wrist
    wrist = D_WF + 2 * OVERLAP  # wrist to flange (into the hand box); link7's origin: the wrist
    shapes = [
        [],
        [shape("sphere", (R_SHOULDER,))],
        [shape("cylinder", (R_UPPER, upper), (0, 0, UPPER_START + 0.5 * upper))],
        [shape("sphere", (R_ELBOW,))],
        [shape("cylinder", (R_FOREARM, forearm), (0, 0, -0.5 * D_EW))],
        [shape("sphere", (R_WRIST,))],
        [shape("cylinder", (R_HAND_CYL, wrist), (0, 0, 0.5 * D_WF))],
    ]
    assert R_SHOULDER >= R_UPPER and R_ELBOW >= max(R_UPPER, R_FOREARM)
    assert UPPER_START**2 + R_UPPER**2 <= R_SHOULDER**2  # the cylinder's end inside the sphere
    assert R_WRIST >= max(R_FOREARM, R_HAND_CYL)
    parent = f"{p}_base"
    for i in range(7):
        child = f"{p}_link{i + 1}"
        out.append(revolute(f"{p}_joint{i + 1}", parent, child, offsets[i], axes[i],
                            LIMITS_DEG[i]))
        out.append(link(child, shapes[i]))
        parent = child
    out.append(fixed(f"{p}_flange_joint", parent, f"{p}_flange", (0, 0, D_WF)))
    out.append(link(f"{p}_flange"))
    return "".join(out)


def main():
    s = ['<?xml version="1.0"?>\n',
         '<!-- Generated by make_justin_torso.py; see that script for the conventions. -->\n',
         '<robot name="justin_torso">\n']
    # Base plate (the world frame), a pedestal column, and a torso leaning forward so that
    # the shoulders sit SHOULDER_X in front of the column's axis.
    s.append(link("base_plate", [shape("box", (0.5, 0.6, 0.04), (0, 0, 0.02))]))
    s.append(fixed("pedestal_joint", "base_plate", "pedestal", (0, 0, 0.04)))
    s.append(link("pedestal", [shape("cylinder", (0.13, 0.76), (0, 0, 0.38))]))
    s.append(fixed("torso_joint", "pedestal", "torso", (0, 0, 0.76)))
    lean = math.atan2(SHOULDER_X - 0.05, SHOULDER_Z - 0.06 - 0.80)
    length = math.hypot(SHOULDER_X - 0.05, SHOULDER_Z - 0.06 - 0.80)
    s.append(link("torso", [
        shape("box", (0.26, 0.30, 0.22), (0, 0, 0.11)),
        shape("box", (0.22, 0.30, length),
              (0.5 * (SHOULDER_X - 0.05), 0, 0.04 + 0.5 * (SHOULDER_Z - 0.80 - 0.06)),
              (0, lean, 0)),
        shape("sphere", (0.11,), (SHOULDER_X - 0.08, 0, SHOULDER_Z - 0.76 + 0.27)),
    ]))
    s.append(arm("left", 1))
    s.append(arm("right", -1))
    s.append("</robot>\n")
    print("".join(s), end="")


if __name__ == "__main__":
    main()
