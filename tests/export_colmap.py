"""COLMAP reads sewerrt's COLMAP export back, and its model projects as
sewerrt does (tests/test_export.c runs it).

Usage: /usr/bin/python3 tests/export_colmap.py ROOT

1. `colmap model_converter --input_path ROOT/colmap/sparse/0 --output_path
   OUT --output_type TXT` (COLMAP's own reader and writer) reads the text
   model and writes it again. Each file must come back unchanged: its
   comment lines the same, in order, and its records (a camera's line; an
   image's line with its points line) the same byte for byte — COLMAP 3.8
   writes the records in its hash maps' order, not sorted by id, so records
   are compared as a set. Where a record differs, the differing lines are
   printed and their numbers compared to 1e-12 relative; the last line
   says "byte for byte" only when every record is identical.
2. Each point of ROOT/points.txt is projected by COLMAP's camera model
   (PINHOLE, OPENCV, FULL_OPENCV, OPENCV_FISHEYE, FOV, as COLMAP's
   camera_models.h defines them: through the plane Z = 1), with the values
   of cameras.txt and the camera_from_world pose of images.txt, and must
   land within 1e-3 px of sewerrt's pixel (COLMAP's pixel coordinates are
   sewerrt's: no half-pixel shift)."""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import export_common as ec


def records(path):
    """(comment lines, {record key: record text}) of a COLMAP text file;
    images.txt's records are two lines."""
    with open(path, "rb") as f:
        lines = f.read().split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    comments, recs, k = [], {}, 0
    two = os.path.basename(path) == "images.txt"
    while k < len(lines):
        if lines[k].startswith(b"#"):
            comments.append(lines[k])
            k += 1
            continue
        rec = lines[k:k + 2] if two else lines[k:k + 1]
        recs[rec[0].split(b" ")[0]] = b"\n".join(rec)
        k += len(rec)
    return comments, recs


def numbers_close(a, b):
    wa, wb = a.split(), b.split()
    if len(wa) != len(wb):
        return False
    for x, y in zip(wa, wb):
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            if x != y:
                return False
            continue
        if not abs(fx - fy) <= 1e-12 * max(1.0, abs(fx)):
            return False
    return True


def round_trip(model, report):
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    with tempfile.TemporaryDirectory(prefix="sewerrt-colmap-") as out:
        run = subprocess.run(["colmap", "model_converter", "--input_path", model,
                              "--output_path", out, "--output_type", "TXT"],
                             env=env, capture_output=True, text=True)
        if run.returncode != 0:
            report.fail("colmap model_converter failed (%d): %s" % (run.returncode,
                                                                    run.stderr[-2000:]))
            return False
        exact, counts = True, []
        for name in ("cameras.txt", "images.txt", "points3D.txt"):
            c1, r1 = records(os.path.join(model, name))
            c2, r2 = records(os.path.join(out, name))
            counts.append(len(r1))
            if c1 != c2:
                report.fail("%s: the comment lines differ:\n  ours   %s\n  colmap %s"
                            % (name, c1, c2))
            if set(r1) != set(r2):
                report.fail("%s: records %s came back as %s" % (name, sorted(r1), sorted(r2)))
                continue
            for key in sorted(r1):
                if r1[key] == r2[key]:
                    continue
                exact = False
                print("colmap: %s record %s differs:\n  ours   %s\n  colmap %s"
                      % (name, key.decode(), r1[key].decode(), r2[key].decode()))
                if not numbers_close(r1[key].decode(), r2[key].decode()):
                    report.fail("%s record %s: the values differ beyond 1e-12" % (name, key))
        print("colmap: model_converter wrote %d cameras, %d images and %d points back%s"
              % (counts[0], counts[1], counts[2],
                 " byte for byte" if exact else " (values within 1e-12, not byte for byte)"))
        return True


def project(model, params, p):
    """COLMAP's camera model `model` (camera_models.h) of camera-frame point
    p: the pixel, or None behind the camera."""
    fx, fy, cx, cy = params[:4]
    x = ec.pinhole(p)
    if x is None:
        return None
    u, v = x
    if model == "PINHOLE":
        pass
    elif model == "OPENCV":
        k1, k2, p1, p2 = params[4:8]
        u, v = ec.radtan(u, v, k1, k2, p1, p2)
    elif model == "FULL_OPENCV":
        k1, k2, p1, p2, k3, k4, k5, k6 = params[4:12]
        u, v = ec.radtan(u, v, k1, k2, p1, p2, k3, k4, k5, k6)
    elif model == "OPENCV_FISHEYE":
        u, v = ec.kb4(p, params[4:8], plane=True)
    elif model == "FOV":
        omega = params[4]
        r = math.hypot(u, v)
        factor = math.atan(2 * r * math.tan(omega / 2)) / (r * omega) if r > 0 else \
            2 * math.tan(omega / 2) / omega
        u, v = u * factor, v * factor
    else:
        return None
    return np.array([fx * u + cx, fy * v + cy])


def main(root):
    report = ec.Report("colmap")
    model = os.path.join(root, "colmap", "sparse", "0")
    round_trip(model, report)
    cameras, images = {}, {}
    with open(os.path.join(model, "cameras.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            w = line.split()
            cameras[w[0]] = (w[1], [float(x) for x in w[4:]])
    with open(os.path.join(model, "images.txt")) as f:
        lines = [l for l in f.read().split("\n") if not l.startswith("#")]
    for k in range(0, len(lines) - 1, 2):
        w = lines[k].split()
        if not w:
            continue
        q = [float(x) for x in w[1:5]]
        images[w[9]] = (ec.pose([float(x) for x in w[5:8]], q[1:] + q[:1]), w[8])
    bodies, points = ec.read_points(root)
    for frame, cam, image, X, want in points:
        if image not in images:
            report.fail("no image %s in images.txt" % image)
            continue
        camera_from_world, cid = images[image]
        p = (camera_from_world @ np.append(X, 1))[:3]
        report.pixel(project(*cameras[cid], p), want, "%s %s" % (image, X))
    report.done()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
