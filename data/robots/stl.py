"""Binary STL writing shared by the robot generators (make_panda_dual.py, make_ur_dual.py)."""

import struct


def write_stl(path, v, f, header):
    """Writes triangles f (index triples into the vertices v) to `path` as binary STL, with
    zero normals (readers recompute them) and `header` as the 80-byte header."""
    with open(path, "wb") as out:
        out.write(header.ljust(80, b" "))
        out.write(struct.pack("<I", len(f)))
        for t in f:
            out.write(struct.pack("<3f", 0, 0, 0))
            for k in t:
                out.write(struct.pack("<3f", *v[k]))
            out.write(b"\0\0")
