"""Writes the height field and the mesh of scenes/bumpmap.xml (committed; rerun only to change them):

    python3 scenes/make_bumps.py

- textures/bumps.png: a 64 × 48 8-bit grey height field that tiles (a grid of smooth round bumps
  and a diagonal ripple), read by `bumpmap` with `raw` set. Non-square, so that the gradient's
  per-axis resolution scaling is exercised.
- meshes/bump_wall.obj: the back wall of the box as two triangles with texture coordinates turned
  by 30 degrees (∂p/∂u and ∂p/∂v then come from the mesh's UVs, not from the shape's axes).
"""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png_grey(path, w, h, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(tag, data):
        c = tag + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def bumps(path, w=64, h=48):
    rows = []
    for j in range(h):
        row = []
        for i in range(w):
            x, y = (i + 0.5) / w, (j + 0.5) / h
            # Four by three round bumps (cos² profile), tiling, plus a diagonal ripple.
            bx = math.cos(math.pi * 4 * x) ** 2
            by = math.cos(math.pi * 3 * y) ** 2
            ripple = math.sin(2 * math.pi * (2 * x + y))
            v = 0.15 + 0.55 * bx * by + 0.2 * (0.5 + 0.5 * ripple)
            row.append(max(0, min(255, round(255 * v))))
        rows.append(row)
    png_grey(path, w, h, rows)


def wall(path):
    # The back wall z = -1, x in [-1, 1], y in [0, 2], facing +z; uv turned by 30 degrees and scaled.
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    verts = [(-1, 0), (1, 0), (1, 2), (-1, 2)]
    with open(path, "w") as f:
        f.write("# scenes/make_bumps.py: the back wall of scenes/bumpmap.xml\n")
        for x, y in verts:
            f.write(f"v {x} {y} -1\n")
        for x, y in verts:
            u = 0.8 * (c * x - s * y) + 0.5
            v = 0.8 * (s * x + c * y) + 0.1
            f.write(f"vt {u:.6f} {v:.6f}\n")
        f.write("f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")


if __name__ == "__main__":
    bumps(os.path.join(HERE, "textures", "bumps.png"))
    wall(os.path.join(HERE, "meshes", "bump_wall.obj"))
