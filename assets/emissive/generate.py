#!/usr/bin/env python3
"""Writes the emissive-panel example: room.gltf, a closed 4 x 2.8 x 5 m room
(floor, ceiling, four walls; normals facing in) whose ceiling holds a
0.6 m x 1.2 m panel of an emissive material ("panel", emissiveFactor
[1, 0.95, 0.85] x KHR_materials_emissive_strength 2) facing down; the rest
is grey paint. The buffer is a data URI, so the .gltf is the whole file.
scene.toml (hand-written) turns the panel into an area source with
[scene] emissive_luminance.
Standard library only; the output is deterministic."""
import base64
import json
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent
W, H, D = 4.0, 2.8, 5.0
# The panel: x 1.7..2.3, z 1.9..3.1, in the ceiling plane.
PX0, PX1, PZ0, PZ1 = 1.7, 2.3, 1.9, 3.1


def quad(a, b, c, d):
    """Two triangles a-b-c, a-c-d (counter-clockwise seen from the front)."""
    return [a, b, c, a, c, d]


def main():
    floor = quad((0, 0, 0), (0, 0, D), (W, 0, D), (W, 0, 0))          # up
    walls = (quad((0, 0, 0), (W, 0, 0), (W, H, 0), (0, H, 0))         # back, +z
             + quad((0, 0, D), (0, H, D), (W, H, D), (W, 0, D))       # front, -z
             + quad((0, 0, 0), (0, H, 0), (0, H, D), (0, 0, D))       # left, +x
             + quad((W, 0, 0), (W, 0, D), (W, H, D), (W, H, 0)))      # right, -x
    # The ceiling (down) around the panel: four strips, then the panel.
    def down(x0, x1, z0, z1):
        return quad((x0, H, z0), (x1, H, z0), (x1, H, z1), (x0, H, z1))
    ceiling = (down(0, W, 0, PZ0) + down(0, W, PZ1, D)
               + down(0, PX0, PZ0, PZ1) + down(PX1, W, PZ0, PZ1))
    panel = down(PX0, PX1, PZ0, PZ1)
    parts = [("room", floor + walls + ceiling, 0), ("panel", panel, 1)]
    buf = b""
    views, accessors, meshes, nodes = [], [], [], []
    for name, pts, material in parts:
        offset = len(buf)
        buf += b"".join(struct.pack("<3f", *p) for p in pts)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": 12 * len(pts)})
        accessors.append({
            "bufferView": len(views) - 1, "componentType": 5126, "count": len(pts),
            "type": "VEC3",
            "min": [min(p[k] for p in pts) for k in range(3)],
            "max": [max(p[k] for p in pts) for k in range(3)],
        })
        meshes.append({"name": name, "primitives": [
            {"attributes": {"POSITION": len(accessors) - 1}, "material": material}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
    gltf = {
        "asset": {"version": "2.0", "generator": "scanlux assets/emissive/generate.py"},
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": [
            {"name": "paint", "pbrMetallicRoughness":
                {"baseColorFactor": [0.7, 0.7, 0.68, 1], "metallicFactor": 0}},
            {"name": "panel", "emissiveFactor": [1, 0.95, 0.85],
             "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}},
             "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0}},
        ],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(buf),
                     "uri": "data:application/octet-stream;base64,"
                            + base64.b64encode(buf).decode("ascii")}],
    }
    (HERE / "room.gltf").write_text(json.dumps(gltf, indent=1) + "\n")


if __name__ == "__main__":
    main()
