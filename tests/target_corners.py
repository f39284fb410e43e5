"""OpenCV finds the corners sewerrt says a calibration target has.

Usage: /usr/bin/python3 tests/target_corners.py SEWERRT TMPDIR

Renders a 9 x 7 target (8 x 6 inner corners) through a pinhole and through
the equidistant fisheye with --corners, finds the corners in each PNG with
cv2.findChessboardCorners and cv2.cornerSubPix, and compares them with the
pixels the program wrote (its continuous coordinates less 0.5, OpenCV's
convention of pixel centres at integers). Prints the median and largest
error of each; exits non-zero when OpenCV finds no board, finds another
number of corners, or the median error passes its bound (pinhole 0.1 px,
fisheye 0.15 px: docs/scene-format.md, "Calibration targets", gives the
figures measured)."""
import json
import os
import subprocess
import sys

SCENE = {
    "render": {"width": 800, "height": 600, "samples": 4},
    "camera": {"type": "pinhole", "center": [0.25, 1.6, 1.2], "look_at": [0, 0, 0],
               "up": [0, 1, 0], "fov": 60},
    "lights": [{"position": [1, 6, 4], "intensity": 1}],
    "objects": [
        {"type": "board", "width": 20,
         "material": {"color": [0.45, 0.45, 0.45]}, "pivot": {"translate": [0, -0.01, 0]}},
        {"type": "target", "rows": 7, "cols": 9, "square": 0.12,
         "pivot": {"rotate": [0, 15, 0]}},
    ],
}

CAMERAS = {
    "pinhole": ({"type": "pinhole", "center": [0.25, 1.6, 1.2], "look_at": [0, 0, 0],
                 "up": [0, 1, 0], "fov": 60}, 0.1),
    "fisheye": ({"type": "fisheye", "law": "equidistant", "fov": 180,
                 "position": [0.15, 0.55, 0.45], "look_at": [0, 0, 0], "up": [0, 1, 0]}, 0.15),
}


def main(binary, tmp):
    try:
        import numpy as np
        import cv2
    except ImportError as e:
        sys.exit("target_corners.py: numpy and OpenCV are needed (Debian's python3-opencv): %s"
                 % e)
    failed = False
    for name, (camera, bound) in CAMERAS.items():
        scene = dict(SCENE)
        scene["camera"] = camera
        path = os.path.join(tmp, name + ".json")
        with open(path, "w") as f:
            json.dump(scene, f)
        png = os.path.join(tmp, name + ".png")
        corners = os.path.join(tmp, name + "-corners.json")
        subprocess.run([binary, path, "-o", png, "--corners", corners, "--quiet"], check=True)
        with open(corners) as f:
            written = json.load(f)["targets"][0]
        rows, cols = written["inner_rows"], written["inner_cols"]
        want = np.array([c["pixel"] for c in written["corners"]], dtype=np.float64) - 0.5
        grey = cv2.cvtColor(cv2.imread(png), cv2.COLOR_BGR2GRAY)
        found, got = cv2.findChessboardCorners(grey, (cols, rows))
        if not found or len(got) != rows * cols:
            print("%s: OpenCV found no %d x %d board" % (name, cols, rows))
            failed = True
            continue
        criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 100, 1e-4)
        got = cv2.cornerSubPix(grey, got, (5, 5), (-1, -1), criteria).reshape(-1, 2)
        # OpenCV's order may run either way: each detected corner to the
        # nearest written one, which must pair them one to one
        d = np.linalg.norm(got[:, None, :] - want[None, :, :], axis=2)
        nearest = d.argmin(axis=1)
        err = d[np.arange(len(got)), nearest]
        one_to_one = len(set(nearest.tolist())) == len(want)
        median, worst = float(np.median(err)), float(err.max())
        print("%s: %d corners, median error %.4f px, largest %.4f px (bound %.2f)"
              % (name, len(got), median, worst, bound))
        if not one_to_one or not median < bound:
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
