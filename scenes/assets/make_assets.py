#!/usr/bin/env python3
"""Writes the small model assets of the default hallway (run from this directory).

bench.obj/.mtl + bench.png   a slatted bench, three closed boxes, uv-mapped wood texture
poster.obj/.mtl + poster.png a wall poster (closed thin box), the image on its front face
bin.ply                      a closed octagonal waste bin (material given by the scene)
Models are z-up, metres, origin on the floor under the model's centre.
The PNGs are generated with ImageMagick (`convert`) from fixed seeds.
"""
import math
import subprocess

FACES = [  # (axis, sign): outward normal of each box face
    (0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)]


def box_faces(lo, hi):
    """Quads (4 corners, counter-clockwise seen from outside) of an axis-aligned box."""
    quads = []
    for axis, sign in FACES:
        u, v = (axis + 1) % 3, (axis + 2) % 3  # e_u x e_v = e_axis
        if sign < 0:
            u, v = v, u  # keep the quad counter-clockwise seen from outside
        c = [0.0] * 3
        c[axis] = hi[axis] if sign > 0 else lo[axis]
        corners = []
        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p = list(c)
            p[u] = (lo[u], hi[u])[du]
            p[v] = (lo[v], hi[v])[dv]
            corners.append(tuple(p))
        quads.append((axis, sign, corners))
    return quads


def write_obj(name, boxes, uv_of, material):
    lines = [f"# {name}: written by make_assets.py", f"mtllib {name}.mtl"]
    nv = 0
    for bi, (lo, hi) in enumerate(boxes):
        lines.append(f"o part{bi}")
        lines.append(f"usemtl {material}")
        for axis, sign, corners in box_faces(lo, hi):
            for p in corners:
                lines.append("v %.4f %.4f %.4f" % p)
            for p in corners:
                lines.append("vt %.4f %.4f" % uv_of(axis, sign, p, lo, hi))
            i = [nv + k + 1 for k in range(4)]
            lines.append(f"f {i[0]}/{i[0]} {i[1]}/{i[1]} {i[2]}/{i[2]}")
            lines.append(f"f {i[0]}/{i[0]} {i[2]}/{i[2]} {i[3]}/{i[3]}")
            nv += 4
    open(f"{name}.obj", "w").write("\n".join(lines) + "\n")
    open(f"{name}.mtl", "w").write(
        f"newmtl {material}\nKd 0.8 0.8 0.8\nmap_Kd {name}.png\n")


def planar_uv(repeat_m):
    def uv(axis, sign, p, lo, hi):
        a, b = [k for k in range(3) if k != axis]
        return (p[a] / repeat_m, p[b] / repeat_m)
    return uv


def bench():
    seat = ((-0.6, -0.2, 0.42), (0.6, 0.2, 0.47))
    legs = [((x - 0.025, -0.18, 0.0), (x + 0.025, 0.18, 0.42)) for x in (-0.5, 0.5)]
    write_obj("bench", [seat] + legs, planar_uv(0.5), "bench_wood")
    subprocess.run(["convert", "-seed", "11", "-size", "256x256", "plasma:burlywood-sienna",
                    "-motion-blur", "0x12+0", "-modulate", "100,70", "bench.png"], check=True)


def poster():
    lo, hi = (-0.3, -0.01, 0.0), (0.3, 0.01, 0.8)

    def uv(axis, sign, p, lo_, hi_):
        if axis == 1 and sign < 0:  # the front face (looking along +y at it) shows the image
            return ((p[0] - lo[0]) / (hi[0] - lo[0]), (p[2] - lo[2]) / (hi[2] - lo[2]))
        return (0.02, 0.02)  # edges and back: the image's border colour
    write_obj("poster", [(lo, hi)], uv, "poster")
    subprocess.run(["convert", "-seed", "5", "-size", "240x320", "plasma:gold-navy",
                    "-fill", "white", "-draw", "rectangle 20,20 220,70",
                    "-fill", "crimson", "-draw", "circle 120,200 120,250",
                    "-bordercolor", "white", "-border", "8", "poster.png"], check=True)


def bin_ply():
    n, r_bottom, r_top, h = 8, 0.15, 0.18, 0.5
    verts = []
    for z, r in ((0.0, r_bottom), (h, r_top)):
        for k in range(n):
            a = 2 * math.pi * k / n
            verts.append((r * math.cos(a), r * math.sin(a), z))
    faces = [tuple(range(n - 1, -1, -1)), tuple(range(n, 2 * n))]
    faces += [(k, (k + 1) % n, n + (k + 1) % n, n + k) for k in range(n)]
    lines = ["ply", "format ascii 1.0", "comment bin: written by make_assets.py",
             f"element vertex {len(verts)}", "property float x", "property float y",
             "property float z", f"element face {len(faces)}",
             "property list uchar int vertex_indices", "end_header"]
    lines += ["%.4f %.4f %.4f" % v for v in verts]
    lines += [f"{len(f)} " + " ".join(map(str, f)) for f in faces]
    open("bin.ply", "w").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    bench()
    poster()
    bin_ply()
