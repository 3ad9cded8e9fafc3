#!/usr/bin/env python3
"""Writes an open-plan office (OBJ + MTL + scene file) for scanlux.

Rows of desks on cylinder legs, each with a monitor and a swivel chair on a
five-star base; a low partition between the two desks of a facing pair;
shelving along the walls; a ceiling grid of luminaires cycling through
area panels, 1.2 m tubes (linear sources, 0.3 m below the ceiling), point
sources with the Nishita curve and tabulated downlights. See README.md.

The room is x in [0, W], y in [0, H] (floor, ceiling), z in [0, D], W and D
following from the desk grid; the back wall is z = 0 (shelving), the camera
stands in the front corner near x = 0, z = D. Metres, y up.

Every object is built from parts (boxes, vertical cylinders, the star base)
whose faces share their vertices within the part (conforming, no
T-junctions); everything is triangles, counter-clockwise seen from outside,
seen from inside for the room shell. Faces resting on the floor or hidden in
a contact (leg tops under the desk, column ends) are left out. Coordinates
are rounded to 0.1 mm before vertices are shared, so the OBJ stays short.

Usage: python3 generate.py [--desks CxR] [--segments N] [--lights CxR]
                           [--kinds K,K,...] [--shelves N] [--name NAME]
                           [--out DIR] [--preset small|medium|large|all]
  --desks CxR     C desks along x in R rows (rows pair up back to back).
  --segments N    sides of every cylinder (legs, columns, casters), 3-256.
  --lights CxR    ceiling grid of C x R luminaires.
  --kinds LIST    cycle of luminaire kinds over the grid, row by row:
                  area, tube, nishita, table (default all four in this order).
  --shelves N     shelving units along the back wall, then the right and
                  left walls.
  --name NAME     writes NAME.obj, NAME.mtl and NAME.toml.
  --preset P      the committed scenes (P = all writes the three); the other
                  parameters then must not be given.
  --out DIR       where to write (default: this script's folder).
Standard library only; the output is deterministic.
"""

import argparse
import math
import os

# --------------------------------------------------------------- constants
H = 2.8  # ceiling height, m
DESK_W, DESK_D = 1.6, 0.8  # desk top x by z, m
DESK_Y = (0.72, 0.75)  # desk top underside and top, m
DESK_PITCH_X = 1.8  # desk centres along x, m
PAIR_PITCH_Z = 3.4  # facing pairs of rows along z, m
PARTITION_GAP = 0.01  # desk edge to partition, m (no coplanar contact)
PARTITION_T, PARTITION_H = 0.03, 1.15  # thickness and height, m
MARGIN_X = 1.2  # room wall to the first desk, m
MARGIN_BACK, MARGIN_FRONT = 1.3, 2.0  # back wall (shelving) and front wall, m
LEG_R = 0.025  # desk leg radius, m
SHELF_W, SHELF_D, SHELF_H = 0.9, 0.4, 1.9  # shelving unit, m
SHELF_GAP = 0.1  # between shelving units and at the room corners, m

TUBE_LEN = 1.2  # m
TUBE_DROP = 0.3  # below the ceiling, m
PANEL = 0.6  # square area panel side, m
PANEL_DROP = 0.01  # below the ceiling, m
POINT_DROP = 0.05  # point sources below the ceiling, m
TUBE_CD_PER_M = 250.0
PANEL_CD_M2 = 3000.0
NISHITA_CD = 600.0
TABLE_CD = 1200.0
TABLE_STEP_DEG = 10.0
TABLE_RELATIVE = (1.0, 0.98, 0.92, 0.8, 0.6, 0.35, 0.12, 0.02, 0.0, 0.0)
AMBIENT_LUX = 20.0
CAMERA_PITCH_DEG = 26.0  # view direction below the horizontal
KINDS = ("area", "tube", "nishita", "table")

# Reflectances: multiples of 1/64 (short and exact in decimal).
MATERIALS = [
    ("floor", (0.375, 0.3125, 0.25)),
    ("wall", (0.75, 0.734375, 0.703125)),
    ("ceiling", (0.875, 0.875, 0.875)),
    ("desk", (0.5625, 0.40625, 0.25)),
    ("metal", (0.4375, 0.4375, 0.453125)),
    ("screen", (0.0625, 0.0625, 0.078125)),
    ("fabric", (0.25, 0.34375, 0.5625)),
    ("partition", (0.46875, 0.5625, 0.46875)),
    ("shelf", (0.6875, 0.65625, 0.59375)),
]

PRESETS = {
    "small": {"desks": (3, 2), "segments": 12, "lights": (3, 2), "shelves": 9},
    "medium": {"desks": (8, 6), "segments": 14, "lights": (6, 4), "shelves": 35},
    "large": {"desks": (14, 14), "segments": 16, "lights": (12, 6), "shelves": 74},
}


def q(x):
    """Rounded to 0.1 mm; + 0.0 turns -0.0 into 0.0."""
    return round(x, 4) + 0.0


def fmt(v):
    """Shortest decimal that round-trips (deterministic since Python 3.1);
    TOML needs the ".0" of a float."""
    return repr(float(v))


def short(v):
    """fmt without a trailing ".0", for the OBJ."""
    s = fmt(v)
    return s[:-2] if s.endswith(".0") else s


class Part:
    """Triangles of one solid; vertices shared by their rounded position."""

    def __init__(self, material):
        self.material = material
        self.vertices = []
        self.index = {}
        self.tris = []

    def vid(self, p):
        key = (q(p[0]), q(p[1]), q(p[2]))
        if key not in self.index:
            self.index[key] = len(self.vertices)
            self.vertices.append(key)
        return self.index[key]

    def poly(self, pts):
        """A convex polygon, CCW seen from outside, as a triangle fan."""
        ids = [self.vid(p) for p in pts]
        for k in range(1, len(ids) - 1):
            self.tris.append((ids[0], ids[k], ids[k + 1]))


def box(material, lo, hi, omit=()):
    """Axis-aligned box; omit: sides among -x +x -y +y -z +z."""
    p = Part(material)
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    sides = {
        "-x": [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],
        "+x": [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
        "-y": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
        "+y": [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],
        "-z": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],
        "+z": [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
    }
    for name in ("-x", "+x", "-y", "+y", "-z", "+z"):
        if name not in omit:
            p.poly(sides[name])
    return p


def cylinder(material, cx, cz, r, y0, y1, n, bottom=False, top=False):
    """Vertical n-sided prism around (cx, cz) from y0 to y1."""
    p = Part(material)
    ring = [(cx + r * math.cos(2 * math.pi * k / n), cz - r * math.sin(2 * math.pi * k / n))
            for k in range(n)]
    for k in range(n):
        (xa, za), (xb, zb) = ring[k], ring[(k + 1) % n]
        p.poly([(xa, y0, za), (xb, y0, zb), (xb, y1, zb), (xa, y1, za)])
    if top:
        p.poly([(x, y1, z) for x, z in ring])
    if bottom:
        p.poly([(x, y0, z) for x, z in reversed(ring)])
    return p


def star_base(cx, cz, y0, y1, turn):
    """Five-star chair base: a pentagon hub with an arm on each edge, as one
    extruded outline (top, bottom and sides). Returns the part and the arm
    tips (x, z) where the casters go."""
    arm_w, arm_l = 0.05, 0.3
    rc = arm_w / (2 * math.sin(math.pi / 5))  # pentagon circumradius
    hub = [(cx + rc * math.cos(turn + 2 * math.pi * k / 5),
            cz - rc * math.sin(turn + 2 * math.pi * k / 5)) for k in range(5)]
    outline, tips = [], []  # CCW seen from above (+y): angle grows toward -z
    for k in range(5):
        a, b = hub[k], hub[(k + 1) % 5]
        mx, mz = (a[0] + b[0]) / 2 - cx, (a[1] + b[1]) / 2 - cz
        m = math.hypot(mx, mz)
        ox, oz = arm_l * mx / m, arm_l * mz / m
        outline += [a, (a[0] + ox, a[1] + oz), (b[0] + ox, b[1] + oz)]
        tips.append((cx + mx + ox * 0.9, cz + mz + oz * 0.9))
    p = Part("metal")
    top = lambda pts: [(x, y1, z) for x, z in pts]
    bot = lambda pts: [(x, y0, z) for x, z in reversed(pts)]
    p.poly(top(hub))
    p.poly(bot(hub))
    for k in range(5):
        arm = [outline[3 * k], outline[(3 * k + 3) % 15], outline[3 * k + 2], outline[3 * k + 1]]
        # arm is CW seen from above (hub edge a -> b runs CCW, the arm turns back)
        p.poly(top(list(reversed(arm))))
        p.poly(bot(list(reversed(arm))))
    for k in range(15):
        (xa, za), (xb, zb) = outline[k], outline[(k + 1) % 15]
        p.poly([(xa, y0, za), (xb, y0, zb), (xb, y1, zb), (xa, y1, za)])
    return p, tips


def chair(cx, cz, facing, n, turn):
    """Swivel chair centred on (cx, cz), its user facing +z (facing = 1) or -z."""
    parts = []
    base, tips = star_base(cx, cz, 0.05, 0.08, turn)
    parts.append(base)
    for tx, tz in tips:
        parts.append(cylinder("metal", tx, tz, 0.022, 0.0, 0.05, n))
    parts.append(cylinder("metal", cx, cz, 0.025, 0.08, 0.45, n))
    sw, sd = 0.48, 0.46
    parts.append(box("fabric", (cx - sw / 2, 0.45, cz - sd / 2), (cx + sw / 2, 0.52, cz + sd / 2)))
    zb = cz - facing * sd / 2  # backrest on the side away from the desk
    z0, z1 = sorted((zb, zb + facing * 0.05))
    parts.append(box("fabric", (cx - 0.22, 0.52, z0), (cx + 0.22, 1.02, z1), omit=("-y",)))
    return parts


def workstation(x0, z0, facing, n, turn):
    """Desk with x in [x0, x0 + DESK_W], z in [z0, z0 + DESK_D]; its user sits
    on the -z side when facing = 1 (looking toward +z), else on the +z side.
    Returns {object name: [parts]}."""
    x1, z1 = x0 + DESK_W, z0 + DESK_D
    y0, y1 = DESK_Y
    out = {"desks": [box("desk", (x0, y0, z0), (x1, y1, z1))], "desk_legs": []}
    for lx, lz in ((x0 + 0.06, z0 + 0.06), (x1 - 0.06, z0 + 0.06),
                   (x0 + 0.06, z1 - 0.06), (x1 - 0.06, z1 - 0.06)):
        out["desk_legs"].append(cylinder("metal", lx, lz, LEG_R, 0.0, y0, n))
    cx = (x0 + x1) / 2
    back = z1 - 0.15 if facing > 0 else z0 + 0.15  # monitor near the partition
    mon = [box("metal", (cx - 0.1, y1, back - 0.075), (cx + 0.1, y1 + 0.01, back + 0.075),
               omit=("-y",)),
           cylinder("metal", cx, back, 0.015, y1 + 0.01, 0.9, n),
           box("screen", (cx - 0.28, 0.9, back - 0.01), (cx + 0.28, 1.23, back + 0.01))]
    out["monitors"] = mon
    cz = z0 - 0.35 if facing > 0 else z1 + 0.35
    out["chairs"] = chair(cx, cz, facing, n, turn)
    return out


def shell(w, d):
    p = Part("floor")
    p.poly([(0, 0, 0), (0, 0, d), (w, 0, d), (w, 0, 0)])
    c = Part("ceiling")
    c.poly([(0, H, 0), (w, H, 0), (w, H, d), (0, H, d)])
    walls = Part("wall")
    walls.poly([(0, 0, 0), (w, 0, 0), (w, H, 0), (0, H, 0)])  # back, normal +z
    walls.poly([(0, 0, d), (0, H, d), (w, H, d), (w, 0, d)])  # front, normal -z
    walls.poly([(0, 0, 0), (0, H, 0), (0, H, d), (0, 0, d)])  # left, normal +x
    walls.poly([(w, 0, 0), (w, 0, d), (w, H, d), (w, H, 0)])  # right, normal -x
    return [p, c, walls]


def shelving_unit(u0, wall, w, d):
    """Shelving unit starting at u0 along its wall ('back', 'right', 'left'),
    open toward the room: two sides, a back panel, five boards."""
    def place(a0, a1, b0, b1, y0, y1):
        # a along the wall, b away from it (0 = touching the wall).
        if wall == "back":
            return (a0, y0, b0), (a1, y1, b1)
        if wall == "left":
            return (b0, y0, a0), (b1, y1, a1)
        return (w - b1, y0, a0), (w - b0, y1, a1)

    t = 0.02
    along = {"back": ("-x", "+x"), "left": ("-z", "+z"), "right": ("-z", "+z")}[wall]
    parts = []
    for a0 in (u0, u0 + SHELF_W - t):
        parts.append(box("shelf", *place(a0, a0 + t, 0.0, SHELF_D, 0.0, SHELF_H), omit=("-y",)))
    lo, hi = place(u0 + t, u0 + SHELF_W - t, 0.0, t, 0.0, SHELF_H)
    parts.append(box("shelf", lo, hi, omit=("-y",) + along))
    for k in range(5):
        y = 0.05 + k * (SHELF_H - 0.1) / 4
        lo, hi = place(u0 + t, u0 + SHELF_W - t, t, SHELF_D, y, y + t)
        parts.append(box("shelf", lo, hi, omit=along))
    return parts


def layout(cols, rows, n, shelves):
    """Room size (w, d) and {object name: [parts]} in file order."""
    pairs = (rows + 1) // 2
    w = 2 * MARGIN_X + cols * DESK_PITCH_X - (DESK_PITCH_X - DESK_W)
    d = MARGIN_BACK + MARGIN_FRONT + pairs * PAIR_PITCH_Z - (PAIR_PITCH_Z - 2 * DESK_D
                                                              - 2 * PARTITION_GAP - PARTITION_T)
    objs = {"room": shell(w, d), "desks": [], "desk_legs": [], "monitors": [], "chairs": [],
            "partitions": [], "shelving": []}
    k = 0
    for r in range(rows):
        pair, side = divmod(r, 2)
        zp = MARGIN_BACK + pair * PAIR_PITCH_Z + DESK_D + PARTITION_GAP  # partition's -z face
        for c in range(cols):
            x0 = MARGIN_X + c * DESK_PITCH_X
            if side == 0:
                ws = workstation(x0, zp - PARTITION_GAP - DESK_D, 1, n, 0.3 * k)
            else:
                ws = workstation(x0, zp + PARTITION_T + PARTITION_GAP, -1, n, 0.3 * k)
            for name, parts in ws.items():
                objs[name] += parts
            if side == 0:
                objs["partitions"].append(box("partition", (x0, 0.0, zp),
                                              (x0 + DESK_W, PARTITION_H, zp + PARTITION_T),
                                              omit=("-y",)))
            k += 1
    for wall, length in (("back", w), ("right", d), ("left", d)):
        fit = int((length - SHELF_GAP - SHELF_D) // (SHELF_W + SHELF_GAP))
        start = SHELF_GAP + (SHELF_D if wall != "back" else 0.0)
        for i in range(min(fit, shelves)):
            objs["shelving"] += shelving_unit(start + i * (SHELF_W + SHELF_GAP), wall, w, d)
        shelves -= min(fit, shelves)
    if shelves:
        raise SystemExit("%d shelving units do not fit along the walls" % shelves)
    return w, d, objs


def lights(w, d, cols, rows, kinds):
    """Scene-file [[light]] blocks, grid cells row by row, kinds cycling."""
    out = []
    for j in range(rows):
        for i in range(cols):
            k = j * cols + i
            kind = kinds[k % len(kinds)]
            x, z = (i + 0.5) * w / cols, (j + 0.5) * d / rows
            name = "%s %d" % (kind, k + 1)
            out += ["", "[[light]]", 'name = "%s"' % name]
            if kind == "area":
                y, h = H - PANEL_DROP, PANEL / 2
                pts = [(x - h, y, z - h), (x + h, y, z - h), (x + h, y, z + h), (x - h, y, z + h)]
                out += ['kind = "area"',
                        "vertices = [" + ", ".join(vec(p) for p in pts) + "]",
                        "luminance = " + fmt(PANEL_CD_M2) + "   # cd/m², lit side down"]
            elif kind == "tube":
                y = H - TUBE_DROP
                out += ['kind = "linear"',
                        "from = " + vec((x - TUBE_LEN / 2, y, z)),
                        "to = " + vec((x + TUBE_LEN / 2, y, z)),
                        "intensity = " + fmt(TUBE_CD_PER_M) + "   # cd per metre"]
            elif kind == "nishita":
                out += ['kind = "point"', "position = " + vec((x, H - POINT_DROP, z)),
                        "axis = [0.0, -1.0, 0.0]",
                        "intensity = " + fmt(NISHITA_CD) + "   # cd on the axis",
                        'distribution = "nishita"']
            else:
                out += ['kind = "point"', "position = " + vec((x, H - POINT_DROP, z)),
                        "axis = [0.0, -1.0, 0.0]",
                        "intensity = " + fmt(TABLE_CD) + "   # cd on the axis",
                        "distribution = { step_deg = %s, relative = [%s] }"
                        % (fmt(TABLE_STEP_DEG), ", ".join(fmt(v) for v in TABLE_RELATIVE))]
    return out


def vec(v):
    return "[" + ", ".join(fmt(q(c)) for c in v) + "]"


def write_obj(name, objs):
    lines = ["# Open-plan office, metres, y up. Written by generate.py; do not edit.",
             "mtllib %s.mtl" % name]
    base = 1
    tris = 0
    for oname, parts in objs.items():
        if not parts:
            continue
        lines.append("o " + oname)
        for mat, _ in MATERIALS:
            mine = [p for p in parts if p.material == mat]
            if not mine:
                continue
            lines.append("usemtl " + mat)
            for p in mine:
                lines += ["v " + " ".join(short(c) for c in v) for v in p.vertices]
            for p in mine:
                lines += ["f %d %d %d" % (base + a, base + b, base + c) for a, b, c in p.tris]
                base += len(p.vertices)
                tris += len(p.tris)
    return "\n".join(lines) + "\n", tris


def write_mtl():
    lines = ["# Diffuse reflectances (Kd = rho, linear RGB). Written by generate.py."]
    for name, rho in MATERIALS:
        lines += ["", "newmtl " + name, "Kd " + " ".join(fmt(c) for c in rho)]
    return "\n".join(lines) + "\n"


def write_scene(name, w, d, tris, args):
    # From the front-left corner toward the middle of the room, looking
    # CAMERA_PITCH_DEG down whatever the room's size.
    eye = (0.08 * w, H - 0.4, d - 0.3)
    tx, tz = 0.55 * w - eye[0], 0.4 * d - eye[2]
    reach = (eye[1] - 0.2) / math.tan(math.radians(CAMERA_PITCH_DEG)) / math.hypot(tx, tz)
    look = (eye[0] + tx * reach, 0.2, eye[2] + tz * reach)
    out = [
        "# Open-plan office %r; written by generate.py, do not edit." % name,
        "# generate.py --desks %dx%d --segments %d --lights %dx%d --kinds %s --shelves %d"
        % (args["desks"] + (args["segments"],) + args["lights"]
           + (",".join(args["kinds"]), args["shelves"])),
        "# Room %s x %s x %s m, %d triangles, %d lights. Metres, cd, cd/m, cd/m², lux; y up."
        % (fmt(q(w)), fmt(H), fmt(q(d)), tris, args["lights"][0] * args["lights"][1]),
        "",
        "[scene]",
        'geometry = "%s.obj"' % name,
        "scale = 1.0",
        "",
        "[camera]",
        "eye = " + vec(eye),
        "look_at = " + vec(look),
        "up = [0.0, 1.0, 0.0]",
        "fov_y_deg = 60.0",
        "width = 640",
        "height = 480",
        "",
        "[render]",
        'shading = "gouraud"',
        "tolerance = 0.01",
        'exposure = "auto"',
        "ambient = " + fmt(AMBIENT_LUX),
        "# Direct light only: thousands of faces are beyond the interreflection",
        "# solve (no clusters yet: its root links grow with the square of the faces).",
        "interreflection = false",
    ]
    out += lights(w, d, args["lights"][0], args["lights"][1], args["kinds"])
    return "\n".join(out) + "\n"


def generate(name, args, out_dir):
    cols, rows = args["desks"]
    w, d, objs = layout(cols, rows, args["segments"], args["shelves"])
    obj, tris = write_obj(name, objs)
    files = {name + ".obj": obj, name + ".mtl": write_mtl(),
             name + ".toml": write_scene(name, w, d, tris, args)}
    for fname, text in files.items():
        with open(os.path.join(out_dir, fname), "wb") as f:
            f.write(text.encode())


def grid(s):
    try:
        a, b = s.lower().split("x")
        a, b = int(a), int(b)
    except ValueError:
        raise argparse.ArgumentTypeError("expected CxR, e.g. 3x2")
    if a < 1 or b < 1:
        raise argparse.ArgumentTypeError("grid sides must be at least 1")
    return a, b


def kinds(s):
    ks = tuple(s.split(","))
    for k in ks:
        if k not in KINDS:
            raise argparse.ArgumentTypeError("unknown kind %r (not one of %s)" % (k, KINDS))
    return ks


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", choices=sorted(PRESETS) + ["all"])
    ap.add_argument("--desks", type=grid)
    ap.add_argument("--segments", type=int)
    ap.add_argument("--lights", type=grid)
    ap.add_argument("--kinds", type=kinds)
    ap.add_argument("--shelves", type=int)
    ap.add_argument("--name")
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    custom = {k: getattr(a, k) for k in ("desks", "segments", "lights", "kinds", "shelves", "name")}
    if a.preset is None and all(v is None for v in custom.values()):
        a.preset = "all"
    if a.preset is not None:
        if any(v is not None for v in custom.values()):
            raise SystemExit("--preset takes no other parameters")
        names = sorted(PRESETS) if a.preset == "all" else [a.preset]
        for name in names:
            generate(name, dict(PRESETS[name], kinds=KINDS), a.out)
        return
    args = {"desks": a.desks or (3, 2), "segments": a.segments or 12,
            "lights": a.lights or (3, 2), "kinds": a.kinds or KINDS,
            "shelves": 0 if a.shelves is None else a.shelves}
    # 256 sides leave the thinnest cylinder (a 15 mm monitor stand) sides
    # of 0.37 mm, several times the 0.1 mm rounding, so no two corners of a
    # ring round to one vertex.
    if not 3 <= args["segments"] <= 256:
        raise SystemExit("--segments must be in 3..256")
    if args["shelves"] < 0:
        raise SystemExit("--shelves must be at least 0")
    generate(a.name or "office", args, a.out)


if __name__ == "__main__":
    main()
