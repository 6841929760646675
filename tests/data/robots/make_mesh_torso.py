#!/usr/bin/env python3
"""Writes mesh_torso/: the default robot with every collision primitive replaced by a mesh, as
published URDFs give them (a ROS package `mesh_torso` with `package://mesh_torso/meshes/...`).

Run from this folder: python3 make_mesh_torso.py ../../../data/robots/justin_torso.urdf
The output is committed; the tests use it as a robot that a user brings. Formats: binary STL
for most links, one OBJ, one COLLADA file in millimetres (its <unit> applies) and one STL in
millimetres scaled by the URDF's `scale`. Each mesh circumscribes its primitive (polygons
around circles, a subdivided octahedron pushed out around spheres), so it is conservative.
"""
import math
import os
import re
import shutil
import struct
import sys

N = 24  # polygon sides around a cylinder


def box(sx, sy, sz):
    v = [(x * sx / 2, y * sy / 2, z * sz / 2) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
    f = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4), (2, 6, 3), (3, 6, 7),
         (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return v, f


def cylinder(r, length):
    R = r / math.cos(math.pi / N)  # circumscribed polygon
    v = [(R * math.cos(2 * math.pi * k / N), R * math.sin(2 * math.pi * k / N), s * length / 2)
         for s in (-1, 1) for k in range(N)]
    v += [(0, 0, -length / 2), (0, 0, length / 2)]
    f = []
    for k in range(N):
        a, b = k, (k + 1) % N
        f += [(a, b, N + a), (b, N + b, N + a), (2 * N, b, a), (2 * N + 1, N + a, N + b)]
    return v, f


def sphere(r):
    # An octahedron subdivided twice, vertices on a sphere of radius R > r so that every face
    # stays outside the sphere (R = r / cos of the largest vertex-to-face-centre angle).
    v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    for _ in range(2):
        cache, nf = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
                n = math.sqrt(sum(c * c for c in p))
                v.append(tuple(c / n for c in p))
                cache[key] = len(v) - 1
            return cache[key]
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    worst = 1.0
    for a, b, c in f:
        m = [(v[a][i] + v[b][i] + v[c][i]) / 3 for i in range(3)]
        worst = min(worst, math.sqrt(sum(x * x for x in m)))
    R = r / worst
    return [tuple(R * c for c in p) for p in v], f


def write_stl(path, v, f, unit=1.0):
    with open(path, "wb") as out:
        out.write(b"mesh_torso".ljust(80, b" "))
        out.write(struct.pack("<I", len(f)))
        for t in f:
            out.write(struct.pack("<3f", 0, 0, 0))
            for k in t:
                out.write(struct.pack("<3f", *(c / unit for c in v[k])))
            out.write(b"\0\0")


def write_obj(path, v, f):
    with open(path, "w") as out:
        out.write("# mesh_torso\n")
        for p in v:
            out.write("v %.9g %.9g %.9g\n" % p)
        for t in f:
            out.write("f %d %d %d\n" % tuple(k + 1 for k in t))


def write_dae(path, v, f):
    """A minimal COLLADA 1.4 file in millimetres (unit meter="0.001"), Z up."""
    pos = " ".join("%.9g" % (c * 1000) for p in v for c in p)
    tri = " ".join(str(k) for t in f for k in t)
    with open(path, "w") as out:
        out.write(f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="g-pos"><float_array id="g-pos-a" count="{3 * len(v)}">{pos}</float_array>
        <technique_common><accessor source="#g-pos-a" count="{len(v)}" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="g-v"><input semantic="POSITION" source="#g-pos"/></vertices>
      <triangles count="{len(f)}"><input semantic="VERTEX" source="#g-v" offset="0"/><p>{tri}</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")


def main():
    src = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = os.path.join(here, "mesh_torso")
    meshes = os.path.join(out_dir, "meshes")
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(meshes)
    text = open(src).read()
    text = text.replace('<robot name="justin_torso">', '<robot name="mesh_torso">')
    count = [0]

    def replace(m):
        link = m.group(1)
        body = m.group(2)

        def geometry(g):
            kind = g.group(1)
            attrs = dict(re.findall(r'(\w+)="([^"]*)"', g.group(2)))
            k = count[0]
            count[0] += 1
            if kind == "box":
                v, f = box(*(float(x) for x in attrs["size"].split()))
            elif kind == "cylinder":
                v, f = cylinder(float(attrs["radius"]), float(attrs["length"]))
            else:
                v, f = sphere(float(attrs["radius"]))
            name = f"{link}_{k}"
            scale = ""
            if link == "pedestal":
                write_obj(os.path.join(meshes, name + ".obj"), v, f)
                name += ".obj"
            elif link == "torso" and k % 3 == 1:
                write_dae(os.path.join(meshes, name + ".dae"), v, f)
                name += ".dae"
            elif link.endswith("link4"):
                write_stl(os.path.join(meshes, name + ".stl"), v, f, unit=0.001)
                name += ".stl"
                scale = ' scale="0.001 0.001 0.001"'
            else:
                write_stl(os.path.join(meshes, name + ".stl"), v, f)
                name += ".stl"
            return f'<mesh filename="package://mesh_torso/meshes/{name}"{scale}/>'
        body = re.sub(r'<collision>(.*?)</collision>',
                      lambda c: "<collision>" + re.sub(r'<(box|cylinder|sphere) ([^/]*)/>',
                                                       geometry, c.group(1)) + "</collision>",
                      body, flags=re.S)
        return f'<link name="{link}">{body}</link>'

    text = re.sub(r'<link name="([^"]+)">(.*?)</link>', replace, text, flags=re.S)
    text = text.replace("<!-- Generated by make_justin_torso.py; see that script for the "
                        "conventions. -->",
                        "<!-- Generated by tests/data/robots/make_mesh_torso.py from the "
                        "default robot. -->")
    with open(os.path.join(out_dir, "mesh_torso.urdf"), "w") as out:
        out.write(text)
    profile = open(os.path.join(os.path.dirname(src), "justin_torso.profile.yaml")).read()
    with open(os.path.join(out_dir, "mesh_torso.profile.yaml"), "w") as out:
        out.write(profile.replace("name: justin_torso", "name: mesh_torso"))
    with open(os.path.join(out_dir, "package.xml"), "w") as out:
        out.write('<?xml version="1.0"?>\n<package format="3"><name>mesh_torso</name>'
                  '<version>0.1.0</version><description>ctamp test robot</description>'
                  '<maintainer email="ctamp@example.org">ctamp</maintainer>'
                  '<license>BSD</license></package>\n')


if __name__ == "__main__":
    main()
