"""Writes the small meshes the example scenes use (committed; rerun only to change them):

    python3 scenes/make_meshes.py

- meshes/lens.obj: a biconvex lens (two spherical caps of radius R meeting at a rim of radius a),
  with per-vertex normals, as a closed surface (counter-clockwise = outside).
- meshes/gem.ply: a brilliant-cut-like gem (a crown, a girdle and a pavilion), flat-faced, ASCII PLY.
"""
import math
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes")


def lens(path, a=1.0, R=2.2, rings=10, segments=36):
    # Cap sagitta h = R - sqrt(R^2 - a^2); the lens spans z in [-h, h], rim at z = 0.
    h = R - math.sqrt(R * R - a * a)
    verts, norms, faces = [], [], []

    def cap(sign):
        # Sphere centre at z = -sign*(R - h); apex at z = sign*h.
        cz = -sign * (R - h)
        base = len(verts)
        theta_max = math.asin(a / R)
        verts.append((0.0, 0.0, sign * h))
        norms.append((0.0, 0.0, sign))
        for i in range(1, rings + 1):
            th = theta_max * i / rings
            for j in range(segments):
                ph = 2 * math.pi * j / segments
                n = (math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), sign * math.cos(th))
                verts.append((R * n[0], R * n[1], cz + R * n[2]))
                norms.append(n)
        for j in range(segments):
            j2 = (j + 1) % segments
            a0, a1 = base + 1 + j, base + 1 + j2
            faces.append((base, a0, a1) if sign > 0 else (base, a1, a0))
        for i in range(1, rings):
            r0 = base + 1 + (i - 1) * segments
            r1 = base + 1 + i * segments
            for j in range(segments):
                j2 = (j + 1) % segments
                q = (r0 + j, r1 + j, r1 + j2, r0 + j2)
                if sign > 0:
                    faces.append((q[0], q[1], q[2]))
                    faces.append((q[0], q[2], q[3]))
                else:
                    faces.append((q[0], q[2], q[1]))
                    faces.append((q[0], q[3], q[2]))

    cap(+1)
    cap(-1)
    with open(path, "w") as f:
        f.write(f"# biconvex lens: rim radius {a}, surface radius {R}, thickness {2*h:.4f}\n")
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for n in norms:
            f.write("vn %.6f %.6f %.6f\n" % n)
        for t in faces:
            f.write("f %d//%d %d//%d %d//%d\n" % (t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1))


def gem(path, n=8):
    # Table (top) at y = 0.6 radius 0.55, girdle at y = 0.35/0.3 radius 1, culet at y = -0.9.
    verts = [(0.0, 0.6, 0.0)]
    for k in range(n):
        ph = 2 * math.pi * (k + 0.5) / n
        verts.append((0.55 * math.cos(ph), 0.6, 0.55 * math.sin(ph)))
    for y in (0.35, 0.25):
        for k in range(n):
            ph = 2 * math.pi * k / n
            verts.append((math.cos(ph), y, math.sin(ph)))
    verts.append((0.0, -0.9, 0.0))
    T, G0, G1, C = 1, 1 + n, 1 + 2 * n, 1 + 3 * n
    faces = []
    for k in range(n):
        k2 = (k + 1) % n
        faces.append((0, T + k2, T + k))  # table (normal +y)
        faces.append((T + k, T + k2, G0 + k2))  # crown
        faces.append((T + k, G0 + k2, G0 + k))
        faces.append((G0 + k, G0 + k2, G1 + k2))  # girdle
        faces.append((G0 + k, G1 + k2, G1 + k))
        faces.append((G1 + k, G1 + k2, C))  # pavilion
    # Make every face counter-clockwise seen from outside (normal away from the centroid).
    cy = sum(v[1] for v in verts) / len(verts)
    fixed = []
    for a, b, c in faces:
        p, q, r = verts[a], verts[b], verts[c]
        u = [q[i] - p[i] for i in range(3)]
        w = [r[i] - p[i] for i in range(3)]
        nrm = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        cen = ((p[0] + q[0] + r[0]) / 3, (p[1] + q[1] + r[1]) / 3 - cy, (p[2] + q[2] + r[2]) / 3)
        fixed.append((a, b, c) if sum(nrm[i] * cen[i] for i in range(3)) > 0 else (a, c, b))
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment a simple brilliant-cut gem\n")
        f.write(f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n")
        f.write(f"element face {len(fixed)}\nproperty list uchar int vertex_indices\nend_header\n")
        for v in verts:
            f.write("%.6f %.6f %.6f\n" % v)
        for t in fixed:
            f.write("3 %d %d %d\n" % t)


if __name__ == "__main__":
    os.makedirs(HERE, exist_ok=True)
    lens(os.path.join(HERE, "lens.obj"))
    gem(os.path.join(HERE, "gem.ply"))
