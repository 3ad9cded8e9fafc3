#!/usr/bin/env python3
"""Writes the textured-floor example: floor.gltf (a 4 m x 4 m floor, two
triangles, TEXCOORD_0 u = x / 4 m, v = z / 4 m), the same floor as
floor.obj + floor.mtl (map_Kd; OBJ's v runs up, so vt = (x / 4, 1 - z / 4)),
and checker.png (8 x 8 texels, two sRGB colours); the scene files are
hand-written.
Standard library only; the output is deterministic."""
import base64
import json
import struct
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
N = 8
A = (200, 90, 60)    # terracotta, sRGB
B = (235, 225, 200)  # cream, sRGB


def png(width, height, rows):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    raw = b"".join(b"\0" + bytes(r) for r in rows)
    return (b"\x89PNG\r\n\x1a\n"
            + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9))
            + chunk(b"IEND", b""))


def main():
    rows = [[c for i in range(N) for c in (A if (i + j) % 2 == 0 else B)] for j in range(N)]
    (HERE / "checker.png").write_bytes(png(N, N, rows))
    side = 4.0
    pos = [(0, 0, 0), (0, 0, side), (side, 0, side), (side, 0, 0)]
    uv = [(x / side, z / side) for x, _, z in pos]
    idx = [0, 1, 2, 0, 2, 3]
    buf = (b"".join(struct.pack("<3f", *p) for p in pos)
           + b"".join(struct.pack("<2f", *t) for t in uv)
           + struct.pack("<6H", *idx))
    gltf = {
        "asset": {"version": "2.0", "generator": "assets/textured/generate.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "floor", "mesh": 0}],
        "meshes": [{"name": "floor", "primitives": [{
            "attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"name": "tiles", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.9,
            "baseColorTexture": {"index": 0}}}],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"uri": "checker.png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [side, 0, side]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 32},
            {"buffer": 0, "byteOffset": 80, "byteLength": 12},
        ],
        "buffers": [{"byteLength": len(buf),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
    }
    (HERE / "floor.gltf").write_text(json.dumps(gltf, indent=1) + "\n")
    obj = ["# assets/textured/generate.py", "mtllib floor.mtl", "o floor"]
    obj += ["v %g %g %g" % p for p in pos]
    obj += ["vt %g %g" % (u, 1 - v) for u, v in uv]
    obj += ["usemtl tiles"]
    obj += ["f %d/%d %d/%d %d/%d" % tuple(k + 1 for i in idx[t:t + 3] for k in (i, i))
            for t in (0, 3)]
    (HERE / "floor.obj").write_text("\n".join(obj) + "\n")
    (HERE / "floor.mtl").write_text(
        "# assets/textured/generate.py\nnewmtl tiles\nKd 1 1 1\nmap_Kd checker.png\n")


if __name__ == "__main__":
    main()
