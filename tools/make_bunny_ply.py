#!/usr/bin/env python3
"""Writes tests/data/mesh/bunny.ply, the Stanford bunny as shipped in npm's
`bunny` package (1839 vertices, 3674 triangles, closed), as a binary
little-endian PLY. Usage: make_bunny_ply.py path/to/bunny/index.js OUT.ply
(get index.js with `npm pack bunny` and unpack the tarball)."""
import json
import re
import struct
import sys


def arrays(js):
    out = {}
    for name in ("positions", "cells"):
        m = re.search(r"exports\.%s\s*=\s*(\[.*?\]\])" % name, js, re.S)
        out[name] = json.loads(m.group(1))
    return out["positions"], out["cells"]


def main():
    pos, cells = arrays(open(sys.argv[1]).read())
    head = ("ply\nformat binary_little_endian 1.0\n"
            "comment Stanford bunny (Stanford 3D Scanning Repository), as in npm package bunny 1.0.1\n"
            "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (len(pos), len(cells)))
    with open(sys.argv[2], "wb") as f:
        f.write(head.encode("ascii"))
        for p in pos:
            f.write(struct.pack("<3f", *p))
        for c in cells:
            f.write(struct.pack("<B3i", 3, *c))


if __name__ == "__main__":
    main()
