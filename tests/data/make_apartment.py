#!/usr/bin/env python3
"""Writes the small two-room apartment scene used by the habitat-like examples and tests.

    python3 make_apartment.py OUT_DIR     # writes apartment.obj, apartment.mtl, apartment.gltf

The apartment spans x in [-4, 4], z in [-3, 3] (metres, y up): outer walls 2.5 m high, an inner
wall at x = 0 with a 1 m doorway at z in [0.5, 1.5], a table in the east room and a sofa in the
west room. Every part is its own named mesh, so it gets its own segmentation id.
"""
import base64
import json
import os
import struct
import sys

H = 2.5  # wall height
T = 0.1  # wall thickness

# name, (min x, min y, min z), (max x, max y, max z), colour
PARTS = [
    ("floor", (-4.0, -0.02, -3.0), (4.0, 0.0, 3.0), (0.75, 0.65, 0.5)),
    ("wall_north", (-4.0, 0.0, 3.0 - T), (4.0, H, 3.0), (0.9, 0.9, 0.85)),
    ("wall_south", (-4.0, 0.0, -3.0), (4.0, H, -3.0 + T), (0.9, 0.9, 0.85)),
    ("wall_east", (4.0 - T, 0.0, -3.0), (4.0, H, 3.0), (0.85, 0.9, 0.9)),
    ("wall_west", (-4.0, 0.0, -3.0), (-4.0 + T, H, 3.0), (0.85, 0.9, 0.9)),
    ("wall_inner_a", (-T / 2, 0.0, -3.0), (T / 2, H, 0.5), (0.8, 0.8, 0.75)),
    ("wall_inner_b", (-T / 2, 0.0, 1.5), (T / 2, H, 3.0), (0.8, 0.8, 0.75)),
    ("table", (1.4, 0.0, -1.9), (2.6, 0.75, -1.1), (0.55, 0.35, 0.2)),
    ("sofa", (-3.4, 0.0, -2.6), (-1.6, 0.8, -1.8), (0.3, 0.4, 0.7)),
]


CELL = 0.25  # faces are tessellated into quads of at most this size, like scanned meshes


def box(lo, hi):
    """Vertices and triangles of an axis-aligned box, each face split into a grid of quads."""
    v, f = [], []
    for axis in range(3):
        a, b = [k for k in range(3) if k != axis]
        na = max(1, round((hi[a] - lo[a]) / CELL))
        nb = max(1, round((hi[b] - lo[b]) / CELL))
        for side in (lo[axis], hi[axis]):
            base = len(v)
            for i in range(na + 1):
                for j in range(nb + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = side
                    p[a] = lo[a] + (hi[a] - lo[a]) * i / na
                    p[b] = lo[b] + (hi[b] - lo[b]) * j / nb
                    v.append(tuple(p))
            for i in range(na):
                for j in range(nb):
                    q = base + i * (nb + 1) + j
                    f.append((q, q + nb + 1, q + nb + 2))
                    f.append((q, q + nb + 2, q + 1))
    return v, f


def write_obj(out):
    with open(os.path.join(out, "apartment.mtl"), "w") as m:
        for name, _, _, c in PARTS:
            m.write(f"newmtl {name}_mat\nKd {c[0]} {c[1]} {c[2]}\n\n")
    with open(os.path.join(out, "apartment.obj"), "w") as o:
        o.write("# two-room apartment, written by make_apartment.py\nmtllib apartment.mtl\n")
        base = 1
        for name, lo, hi, _ in PARTS:
            v, f = box(lo, hi)
            o.write(f"o {name}\nusemtl {name}_mat\n")
            for p in v:
                o.write("v {:.4f} {:.4f} {:.4f}\n".format(*p))
            for t in f:
                o.write("f {} {} {}\n".format(*(base + i for i in t)))
            base += len(v)


def write_gltf(out):
    blob = b""
    accessors, views, meshes, nodes, materials = [], [], [], [], []
    for k, (name, lo, hi, c) in enumerate(PARTS):
        v, f = box(lo, hi)
        pos = b"".join(struct.pack("<3f", *p) for p in v)
        idx = b"".join(struct.pack("<3H", *t) for t in f)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(pos), "target": 34962})
        blob += pos
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(idx), "target": 34963})
        blob += idx
        blob += b"\0" * ((4 - len(blob) % 4) % 4)
        accessors.append({"bufferView": 2 * k, "componentType": 5126, "count": len(v), "type": "VEC3",
                          "min": list(lo), "max": list(hi)})
        accessors.append({"bufferView": 2 * k + 1, "componentType": 5123, "count": 3 * len(f), "type": "SCALAR"})
        materials.append({"name": name + "_mat", "pbrMetallicRoughness": {"baseColorFactor": [*c, 1.0]}})
        meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": 2 * k}, "indices": 2 * k + 1,
                                                     "material": k}]})
        nodes.append({"name": name, "mesh": k})
    doc = {
        "asset": {"version": "2.0", "generator": "make_apartment.py"},
        "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
        "materials": materials, "accessors": accessors, "bufferViews": views,
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    }
    with open(os.path.join(out, "apartment.gltf"), "w") as g:
        json.dump(doc, g, indent=1)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out, exist_ok=True)
    write_obj(out)
    write_gltf(out)


if __name__ == "__main__":
    main()
