#!/usr/bin/env python3
"""Writes the Fig 7.6 room (room.obj + room.mtl) next to this script.

The room is a box open at the front (+z), where the camera stands:
x in [0, W] (side walls), y in [0, H] (floor, ceiling), z in [0, D]
(back wall at z = 0). Every face is a quad wound counter-clockwise seen from
inside the room, so its normal points into the room (scanlux shades surfaces
two-sided anyway). Vertices are shared between faces, so the mesh is
conforming (no T-junctions).

Usage: python3 generate.py [--subdiv N] [--out DIR]
  --subdiv N  split every wall into N x N quads (default 1: five quads);
              used for the renderer's polygon-count scaling table.
Standard library only; the output is deterministic.
"""

import argparse
import os

W, H, D = 6.0, 3.0, 5.0  # metres


def fmt(v):
    """Shortest decimal that round-trips, without a trailing '.0' fuss."""
    return repr(float(v))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subdiv", type=int, default=1)
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    args = ap.parse_args()
    n = args.subdiv
    if n < 1:
        raise SystemExit("--subdiv must be at least 1")

    verts = []
    index = {}

    def vid(p):
        key = tuple(round(c, 12) for c in p)
        if key not in index:
            verts.append(key)
            index[key] = len(verts)  # OBJ indices are 1-based
        return index[key]

    faces = []  # (material, [vertex ids])

    def wall(material, origin, du, dv):
        # Quads origin + i/n du + j/n dv; CCW when du x dv points into the room.
        for j in range(n):
            for i in range(n):
                def at(a, b):
                    return tuple(origin[k] + a / n * du[k] + b / n * dv[k] for k in range(3))
                ids = [vid(at(i, j)), vid(at(i + 1, j)), vid(at(i + 1, j + 1)), vid(at(i, j + 1))]
                faces.append((material, ids))

    # du x dv must point into the room.
    wall("floor", (0, 0, D), (W, 0, 0), (0, 0, -D))      # (+x) x (-z) = +y
    wall("ceiling", (0, H, 0), (W, 0, 0), (0, 0, D))     # (+x) x (+z) = -y
    wall("wall", (0, 0, 0), (W, 0, 0), (0, H, 0))        # back: (+x) x (+y) = +z
    wall("wall", (0, 0, D), (0, 0, -D), (0, H, 0))       # left: (-z) x (+y) = +x
    wall("wall", (W, 0, 0), (0, 0, D), (0, H, 0))        # right: (+z) x (+y) = -x

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "room.obj"), "w", newline="\n") as f:
        f.write("# Fig 7.6 room, written by generate.py (--subdiv %d). Metres, y up.\n" % n)
        f.write("mtllib room.mtl\n")
        for v in verts:
            f.write("v %s %s %s\n" % tuple(fmt(c) for c in v))
        current = None
        for material, ids in faces:
            if material != current:
                f.write("usemtl %s\n" % material)
                current = material
            f.write("f %s\n" % " ".join(str(i) for i in ids))
    with open(os.path.join(args.out, "room.mtl"), "w", newline="\n") as f:
        f.write("# Diffuse reflectances (Kd = rho, linear RGB) of the Fig 7.6 room.\n")
        f.write("newmtl floor\nKd 0.5 0.42 0.34\n\n")
        f.write("newmtl wall\nKd 0.8 0.78 0.74\n\n")
        f.write("newmtl ceiling\nKd 0.85 0.85 0.85\n")


if __name__ == "__main__":
    main()
