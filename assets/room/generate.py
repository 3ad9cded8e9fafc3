#!/usr/bin/env python3
"""Writes the Nishita-style office (OBJ + MTL, glTF + BIN, two scene files).

The room is a closed shell: x in [0, 5] (window wall at x = 0 with a
0.25 m deep recess and a night-dark pane), y in [0, 2.8] (floor, ceiling),
z in [0, 6] (back wall at z = 0; the camera stands near z = 6). Furniture:
a table with four legs under a suspended tube, two chairs, a tall cabinet by
the right wall. Lights: the tube (linear source), a ceiling panel (area
source) and two downlights (glTF-style spots). See README.md.

Every object is built on a grid of breakpoints per axis, so faces that meet
share their vertices (conforming, no T-junctions); quads are split into two
triangles along the same diagonal in both files, so OBJ and glTF hold the
same faces. Faces are counter-clockwise seen from outside each object, seen
from inside for the room shell. Bottom faces resting on the floor and faces
hidden in contacts (leg tops, backrest bottoms) are left out.

Usage: python3 generate.py [--subdiv N] [--out DIR]
  --subdiv N  split every face into N x N pieces (default 1); for the
              polygon-count scaling table.
  --out DIR   where to write (default: this script's folder).
Standard library only; the output is deterministic.
"""

import argparse
import json
import math
import os
import struct

# ------------------------------------------------------------------ layout
W, H, D = 5.0, 2.8, 6.0  # room, metres
WIN_Z = (1.5, 4.5)  # window opening on the x = 0 wall
WIN_Y = (0.9, 2.2)
RECESS = 0.25  # depth of the window recess (x = -0.25 is the pane)

# Reflectances: multiples of 1/64, exact in the glTF's f32, so both files
# give the same ρ to the last bit.
MATERIALS = [
    ("floor", (0.375, 0.3125, 0.25)),
    ("wall", (0.75, 0.734375, 0.703125)),
    ("ceiling", (0.875, 0.875, 0.875)),
    ("glass", (0.0625, 0.078125, 0.09375)),
    ("wood", (0.5625, 0.40625, 0.25)),
    ("metal", (0.4375, 0.4375, 0.453125)),
    ("fabric", (0.25, 0.34375, 0.5625)),
    ("cabinet", (0.6875, 0.65625, 0.59375)),
]

# Lights (metres, cd, cd/m, cd/m²).
TUBE = {"from": (1.9, 2.7, 3.0), "to": (3.1, 2.7, 3.0), "intensity": 250.0}
PANEL_Y = 2.79
PANEL = {"x": (3.3, 3.9), "z": (1.7, 2.3), "luminance": 3000.0}
# Downlights: positions exact in f32 (they travel through the glTF).
DOWNLIGHTS = [("downlight 1", (1.25, 2.75, 0.5)), ("downlight 2", (3.75, 2.75, 0.5))]
DOWNLIGHT_CD = 500.0
SPOT_INNER_DEG, SPOT_OUTER_DEG = 30.0, 45.0

CAMERA = {
    "eye": (2.6, 1.7, 5.8),
    "look_at": (2.4, 1.0, 1.0),
    "up": (0.0, 1.0, 0.0),
    "fov_y_deg": 64.0,
    "width": 640,
    "height": 480,
}
AMBIENT_LUX = 20.0
INDIRECT_TOLERANCE = 0.4


def f32(x):
    """x rounded to the nearest IEEE single (what glTF stores)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def fmt(v):
    """Shortest decimal that round-trips (deterministic since Python 3.1)."""
    return repr(float(v))


def refine(breaks, n):
    """Breakpoints with every interval split into n equal parts."""
    out = [breaks[0]]
    for a, b in zip(breaks, breaks[1:]):
        out.extend(a + (b - a) * k / n for k in range(1, n))
        out.append(b)
    return out


class Part:
    """Faces of one object on a grid of breakpoints (X, Y, Z), refined n times.

    A face is a rectangle of the grid lying in a plane axis = breakpoint,
    given by breakpoint index ranges on the two other axes, and the sign of
    its normal. Vertices are keyed by grid indices, so neighbours share them.
    """

    def __init__(self, name, xs, ys, zs, n):
        self.name = name
        self.n = n
        self.axes = [refine(list(a), n) for a in (xs, ys, zs)]
        self.vertices = []  # (x, y, z)
        self.index = {}
        self.faces = []  # (material, (i, j, k) vertex ids)

    def vid(self, g):
        if g not in self.index:
            self.index[g] = len(self.vertices)
            self.vertices.append(tuple(self.axes[a][g[a]] for a in range(3)))
        return self.index[g]

    def rect(self, material, axis, at, urange, vrange, sign):
        """Breakpoint indices: plane `axis` = breakpoint `at`; (u, v) the two
        other axes in cyclic order (u x v = +axis); ranges [lo, hi)."""
        n = self.n
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for j in range(vrange[0] * n, vrange[1] * n):
            for i in range(urange[0] * n, urange[1] * n):
                def g(a, b):
                    c = [0, 0, 0]
                    c[axis], c[u], c[v] = at * n, a, b
                    return self.vid(tuple(c))

                quad = [g(i, j), g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)]
                if sign < 0:
                    quad = [quad[0], quad[3], quad[2], quad[1]]
                self.faces.append((material, (quad[0], quad[1], quad[2])))
                self.faces.append((material, (quad[0], quad[2], quad[3])))


# Face sides of a box: (axis, breakpoint index, sign of the outward normal).
SIDES = {"-x": (0, 0, -1), "+x": (0, 1, 1), "-y": (1, 0, -1), "+y": (1, 1, 1),
         "-z": (2, 0, -1), "+z": (2, 1, 1)}


def box(name, material, lo, hi, n, omit=()):
    p = Part(name, (lo[0], hi[0]), (lo[1], hi[1]), (lo[2], hi[2]), n)
    for side in ("-x", "+x", "-y", "+y", "-z", "+z"):
        if side in omit:
            continue
        axis, at, sign = SIDES[side]
        p.rect(material, axis, at, (0, 1), (0, 1), sign)
    return p


def shell(n):
    """The room, faces wound to face inward, with the window recess."""
    xs = (-RECESS, 0.0, W)
    ys = (0.0, WIN_Y[0], WIN_Y[1], H)
    zs = (0.0, WIN_Z[0], WIN_Z[1], D)
    p = Part("room", xs, ys, zs, n)
    # rect(material, axis, at, u-range, v-range, sign); u, v cyclic after axis:
    # axis x: (y, z); axis y: (z, x); axis z: (x, y).
    p.rect("floor", 1, 0, (0, 3), (1, 2), +1)
    p.rect("ceiling", 1, 3, (0, 3), (1, 2), -1)
    p.rect("wall", 2, 0, (1, 2), (0, 3), +1)  # back
    p.rect("wall", 2, 3, (1, 2), (0, 3), -1)  # front
    p.rect("wall", 0, 2, (0, 3), (0, 3), -1)  # right
    for jy in range(3):  # left (window) wall without the opening
        for kz in range(3):
            if (jy, kz) != (1, 1):
                p.rect("wall", 0, 1, (jy, jy + 1), (kz, kz + 1), +1)
    p.rect("wall", 1, 1, (1, 2), (0, 1), +1)  # sill
    p.rect("wall", 1, 2, (1, 2), (0, 1), -1)  # head
    p.rect("wall", 2, 1, (0, 1), (1, 2), +1)  # jamb at z = 1.5
    p.rect("wall", 2, 2, (0, 1), (1, 2), -1)  # jamb at z = 4.5
    p.rect("glass", 0, 0, (1, 2), (1, 2), +1)  # pane, facing the room
    return p


def chair(name, x0, z0, back_side, n):
    """Seat 0.44 (x) by 0.42 (z) m at 0.43-0.47 m, four legs, a backrest on
    `back_side` ('-z' or '+x'). Not square, so the seat's triangle diagonals
    miss the corners of the legs and backrest touching it."""
    sx, sz = 0.44, 0.42
    parts = [box(name + "_seat", "fabric", (x0, 0.43, z0), (x0 + sx, 0.47, z0 + sz), n)]
    parts_legs = []
    for dx, dz in ((0.02, 0.02), (sx - 0.06, 0.02), (0.02, sz - 0.06), (sx - 0.06, sz - 0.06)):
        parts_legs.append(box(name + "_leg", "metal", (x0 + dx, 0.0, z0 + dz),
                              (x0 + dx + 0.04, 0.43, z0 + dz + 0.04), n, omit=("-y", "+y")))
    if back_side == "-z":
        lo, hi = (x0 + 0.01, 0.47, z0 + 0.01), (x0 + sx - 0.01, 0.9, z0 + 0.04)
    else:
        lo, hi = (x0 + sx - 0.04, 0.47, z0 + 0.01), (x0 + sx - 0.01, 0.9, z0 + sz - 0.01)
    parts.append(box(name + "_back", "fabric", lo, hi, n, omit=("-y",)))
    return parts, parts_legs


def objects(n):
    """(object name, [parts]) in file order."""
    out = [("room", [shell(n)])]
    table = [box("table_top", "wood", (1.7, 0.72, 2.6), (3.3, 0.75, 3.4), n)]
    legs = []
    for x, z in ((1.75, 2.65), (3.2, 2.65), (1.75, 3.3), (3.2, 3.3)):
        legs.append(box("table_leg", "metal", (x, 0.0, z), (x + 0.05, 0.72, z + 0.05), n,
                        omit=("-y", "+y")))
    out.append(("table", table))
    out.append(("table_legs", legs))
    for name, x0, z0, side in (("chair_1", 2.28, 1.95, "-z"), ("chair_2", 3.5, 2.79, "+x")):
        seat_back, chair_legs = chair(name, x0, z0, side, n)
        out.append((name, seat_back))
        out.append((name + "_legs", chair_legs))
    out.append(("cabinet", [box("cabinet", "cabinet", (4.5, 0.0, 0.8), (4.98, 1.9, 1.8), n,
                                omit=("-y",))]))
    return out


def groups(n):
    """(object name, material, vertices, triangles) per object x material,
    vertices shared within the group, in a fixed order."""
    out = []
    for name, parts in objects(n):
        for mat, _ in MATERIALS:
            verts, index, tris = [], {}, []
            for p in parts:
                for m, tri in p.faces:
                    if m != mat:
                        continue
                    ids = []
                    for t in tri:
                        key = (id(p), t)
                        if key not in index:
                            index[key] = len(verts)
                            verts.append(p.vertices[t])
                        ids.append(index[key])
                    tris.append(tuple(ids))
            if tris:
                out.append((name, mat, verts, tris))
    return out


# ----------------------------------------------------------------- writers
def write_obj(gs):
    lines = ["# Nishita-style office, metres, y up. Written by generate.py; do not edit.",
             "mtllib room.mtl"]
    base = 1
    current = None
    for name, mat, verts, tris in gs:
        if name != current:
            lines.append("o " + name)
            current = name
        lines.append("usemtl " + mat)
        for v in verts:
            lines.append("v " + " ".join(fmt(c) for c in v))
        for t in tris:
            lines.append("f " + " ".join(str(base + i) for i in t))
        base += len(verts)
    return "\n".join(lines) + "\n"


def write_mtl():
    lines = ["# Diffuse reflectances (Kd = rho, linear RGB). Written by generate.py."]
    for name, rho in MATERIALS:
        lines += ["", "newmtl " + name, "Kd " + " ".join(fmt(c) for c in rho)]
    return "\n".join(lines) + "\n"


def spot_angles_rad():
    """The cone angles as the glTF stores them (f32 radians)."""
    return f32(math.radians(SPOT_INNER_DEG)), f32(math.radians(SPOT_OUTER_DEG))


def write_gltf(gs):
    binary = bytearray()
    views, accessors, meshes, nodes = [], [], [], []
    mat_index = {m: i for i, (m, _) in enumerate(MATERIALS)}
    by_object = {}
    for name, mat, verts, tris in gs:
        by_object.setdefault(name, []).append((mat, verts, tris))
    for name, prims in by_object.items():
        primitives = []
        for mat, verts, tris in prims:
            pos = [tuple(f32(c) for c in v) for v in verts]
            off = len(binary)
            for v in pos:
                binary += struct.pack("<3f", *v)
            views.append({"buffer": 0, "byteOffset": off, "byteLength": 12 * len(pos),
                          "target": 34962})
            accessors.append({
                "bufferView": len(views) - 1, "componentType": 5126, "count": len(pos),
                "type": "VEC3",
                "min": [min(v[a] for v in pos) for a in range(3)],
                "max": [max(v[a] for v in pos) for a in range(3)],
            })
            pos_acc = len(accessors) - 1
            off = len(binary)
            for t in tris:
                binary += struct.pack("<3I", *t)
            views.append({"buffer": 0, "byteOffset": off, "byteLength": 12 * len(tris),
                          "target": 34963})
            accessors.append({"bufferView": len(views) - 1, "componentType": 5125,
                              "count": 3 * len(tris), "type": "SCALAR"})
            primitives.append({"attributes": {"POSITION": pos_acc},
                               "indices": len(accessors) - 1,
                               "material": mat_index[mat], "mode": 4})
        meshes.append({"name": name, "primitives": primitives})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
    inner, outer = spot_angles_rad()
    lights = []
    for k, (lname, pos) in enumerate(DOWNLIGHTS):
        lights.append({"name": lname, "type": "spot", "color": [1.0, 1.0, 1.0],
                       "intensity": DOWNLIGHT_CD,
                       "spot": {"innerConeAngle": inner, "outerConeAngle": outer}})
        # Column-major matrix: x -> x, y -> -z, z -> y, so the node's -Z
        # (the spot's axis) points straight down; exact, unlike a quaternion.
        nodes.append({"name": lname,
                      "matrix": [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0,
                                 0.0, 1.0, 0.0, 0.0, pos[0], pos[1], pos[2], 1.0],
                      "extensions": {"KHR_lights_punctual": {"light": k}}})
    doc = {
        "asset": {"version": "2.0", "generator": "assets/room/generate.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": lights}},
        "scene": 0,
        "scenes": [{"name": "office", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": [{"name": m, "pbrMetallicRoughness": {
            "baseColorFactor": [rho[0], rho[1], rho[2], 1.0],
            "metallicFactor": 0.0, "roughnessFactor": 1.0}} for m, rho in MATERIALS],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"uri": "room.bin", "byteLength": len(binary)}],
    }
    return json.dumps(doc, indent=1) + "\n", bytes(binary)


def vec(v):
    return "[" + ", ".join(fmt(c) for c in v) + "]"


def write_scene(gltf, subdiv):
    x0, x1 = PANEL["x"]
    z0, z1 = PANEL["z"]
    # Counter-clockwise seen from below (the lit side).
    panel = [(x0, PANEL_Y, z0), (x1, PANEL_Y, z0), (x1, PANEL_Y, z1), (x0, PANEL_Y, z1)]
    c = CAMERA
    out = [
        "# Nishita-style office (%s version); written by generate.py, do not edit."
        % ("glTF" if gltf else "OBJ"),
        "# Metres, cd, cd/m, cd/m², lux; y up. See README.md.",
        "",
        "[scene]",
        'geometry = "%s"' % ("room.gltf" if gltf else "room.obj"),
        "scale = 1.0",
        "",
        "[camera]",
        "eye = " + vec(c["eye"]),
        "look_at = " + vec(c["look_at"]),
        "up = " + vec(c["up"]),
        "fov_y_deg = " + fmt(c["fov_y_deg"]),
        "width = %d" % c["width"],
        "height = %d" % c["height"],
        "",
        "[render]",
        'shading = "gouraud"',
        "tolerance = 0.01",
        'exposure = "auto"',
        "# Added to direct-only runs (--interreflection off); the bounced light",
        "# replaces it.",
        "ambient = " + fmt(AMBIENT_LUX),
    ]
    if subdiv == 1:
        out += [
            "# Diffuse interreflection; tolerance 0.4 is within 1 % rms of a solve at",
            "# 0.025 (scanlux bench --interreflection on; README.md, Interreflection).",
            "interreflection = true",
            "indirect_tolerance = " + fmt(INDIRECT_TOLERANCE),
        ]
    else:
        out += [
            "# Split for the polygon-count scaling table: direct light only (the",
            "# interreflection solve takes at most 1000 faces).",
            "interreflection = false",
        ]
    out += [
        "",
        "[[light]]",
        'name = "tube"',
        'kind = "linear"',
        "from = " + vec(TUBE["from"]),
        "to = " + vec(TUBE["to"]),
        "intensity = " + fmt(TUBE["intensity"]) + "   # cd per metre",
        "",
        "[[light]]",
        'name = "panel"',
        'kind = "area"',
        "vertices = [" + ", ".join(vec(v) for v in panel) + "]",
        "luminance = " + fmt(PANEL["luminance"]) + "   # cd/m²",
    ]
    if gltf:
        out += ["", "# The two downlights are KHR_lights_punctual spots in room.gltf."]
    else:
        inner, outer = spot_angles_rad()
        for lname, pos in DOWNLIGHTS:
            out += [
                "",
                "# The cone angles are the glTF file's f32 radians in degrees,",
                "# so both versions hold the same spot.",
                "[[light]]",
                'name = "%s"' % lname,
                'kind = "point"',
                "position = " + vec(pos),
                "axis = [0.0, -1.0, 0.0]",
                "intensity = " + fmt(DOWNLIGHT_CD) + "   # cd inside the inner cone",
                "distribution = { spot = { inner_deg = %s, outer_deg = %s } }"
                % (fmt(math.degrees(inner)), fmt(math.degrees(outer))),
            ]
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subdiv", type=int, default=1)
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    args = ap.parse_args()
    if args.subdiv < 1:
        raise SystemExit("--subdiv must be at least 1")
    os.makedirs(args.out, exist_ok=True)
    gs = groups(args.subdiv)
    gltf_text, binary = write_gltf(gs)
    files = {
        "room.obj": write_obj(gs).encode(),
        "room.mtl": write_mtl().encode(),
        "room.gltf": gltf_text.encode(),
        "room.bin": binary,
        "scene.toml": write_scene(False, args.subdiv).encode(),
        "scene_gltf.toml": write_scene(True, args.subdiv).encode(),
    }
    for name, data in files.items():
        with open(os.path.join(args.out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
