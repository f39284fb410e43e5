#!/usr/bin/env python3
"""Writes the example meshes in scenes/meshes/: an icosphere with vertex
normals (smooth shading), the bare icosahedron without normals (flat
shading), and an octahedron in PLY with a colour at each vertex."""
import math
import os
import sys


def icosahedron():
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0),
         (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
         (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
         (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
         (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return [unit(p) for p in v], f


def unit(p):
    n = math.sqrt(sum(c * c for c in p))
    return tuple(c / n for c in p)


def subdivide(v, f):
    v = list(v)
    mid = {}

    def m(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            v.append(unit(tuple((v[a][k] + v[b][k]) / 2 for k in range(3))))
            mid[key] = len(v) - 1
        return mid[key]
    out = []
    for a, b, c in f:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    return v, out


def fmt(x):
    if abs(x) < 5e-7:
        return "0"
    return ("%.6f" % x).rstrip("0").rstrip(".")


def write_obj(path, v, f, normals):
    with open(path, "w") as out:
        out.write("# written by tools/make_icosphere.py\n")
        for p in v:
            out.write("v %s\n" % " ".join(fmt(c) for c in p))
        if normals:
            for p in v:
                out.write("vn %s\n" % " ".join(fmt(c) for c in p))
        for a, b, c in f:
            if normals:
                out.write("f %d//%d %d//%d %d//%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1))
            else:
                out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def write_ply(path):
    v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    col = [(255, 40, 40), (40, 255, 40), (40, 40, 255), (255, 255, 40), (255, 40, 255), (40, 255, 255)]
    f = [(4, 0, 2), (4, 2, 1), (4, 1, 3), (4, 3, 0), (5, 2, 0), (5, 1, 2), (5, 3, 1), (5, 0, 3)]
    with open(path, "w") as out:
        out.write("ply\nformat ascii 1.0\ncomment written by tools/make_icosphere.py\n")
        out.write("element vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % len(v))
        out.write("property uchar red\nproperty uchar green\nproperty uchar blue\n")
        out.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(f))
        for p, c in zip(v, col):
            out.write("%s %d %d %d\n" % (" ".join(fmt(x) for x in p), *c))
        for t in f:
            out.write("3 %d %d %d\n" % t)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "scenes/meshes"
    os.makedirs(folder, exist_ok=True)
    v, f = icosahedron()
    write_obj(os.path.join(folder, "icosahedron.obj"), v, f, normals=False)
    for _ in range(3):
        v, f = subdivide(v, f)
    write_obj(os.path.join(folder, "icosphere.obj"), v, f, normals=True)
    write_ply(os.path.join(folder, "octahedron.ply"))


main()
