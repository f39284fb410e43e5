#!/usr/bin/python3
"""Projected 3-D points over a render: the thesis scene's sphere centres
and board corners, projected through a fisheye camera with cam.project,
drawn with OpenCV over the rendered picture.

Usage: python/examples/overlay.py [OUT.png]   (default: overlay.png)

Run it from the repository after `make` (it finds build/libsewerrt.so.0),
or with SEWERRT_LIBRARY naming the library, or after `make install`.
"""
import json
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, os.pardir))  # python/, for sewerrt
import sewerrt  # noqa: E402

SCENE = os.path.join(HERE, os.pardir, os.pardir, "scenes", "thesis.json")
SHIFT = 4  # OpenCV's drawing in 1/16 pixels, for sub-pixel centres
CENTRE, CORNER = (0, 255, 255), (255, 0, 255)  # RGB: cyan circles, magenta squares


def camera(width=640, height=480):
    """An equidistant fisheye, 170 degrees across the image's width."""
    return sewerrt.Camera("fisheye", width, height, law="equidistant", fov=170,
                          circle="fill_width", center=(0, 4.5, 6.5), look_at=(0, 0, 0))


def points():
    """The scene's points of interest, from the scene file: (name, xyz)."""
    with open(SCENE) as f:
        doc = json.load(f)
    out = []
    for i, o in enumerate(doc["objects"]):
        if o["type"] == "sphere":
            out.append(("sphere %d" % i, o["center"]))
        elif o["type"] == "board":  # a board lies in y = 0, centred on 0
            hw, hd = o["width"] / 2, o["depth"] / 2
            out += [("corner", (x, 0, z)) for x in (-hw, hw) for z in (-hd, hd)]
    return out


def opencv_point(px):
    """sewerrt's image point (top-left corner at 0) as OpenCV's fixed-point
    drawing coordinates (pixel centres at integers)."""
    return tuple(int(round((v - 0.5) * (1 << SHIFT))) for v in px)


def main(out="overlay.png"):
    with sewerrt.Scene.load(SCENE) as scene, camera() as cam:
        picture = scene.render(cam).picture  # (H, W, 3) sRGB, RGB order
        names, xyz = zip(*points())
        pixels, seen = cam.project(np.array(xyz, dtype=float))
        canvas = np.ascontiguousarray(picture[..., ::-1])  # OpenCV draws BGR
        for name, px, ok in zip(names, pixels, seen):
            if not ok:
                continue  # behind the camera or outside its image
            c = opencv_point(px)
            if name == "corner":
                d = 5 << SHIFT
                cv2.rectangle(canvas, (c[0] - d, c[1] - d), (c[0] + d, c[1] + d),
                              CORNER[::-1], 2, cv2.LINE_8, SHIFT)
            else:
                cv2.circle(canvas, c, 8 << SHIFT, CENTRE[::-1], 2, cv2.LINE_8, SHIFT)
                cv2.putText(canvas, name.split()[1], (int(px[0]) + 10, int(px[1]) - 10),
                            cv2.FONT_HERSHEY_SIMPLEX, 0.4, CENTRE[::-1], 1, cv2.LINE_8)
        if not cv2.imwrite(out, canvas):
            raise SystemExit("overlay: cannot write %s" % out)
        print("%s: %d of %d points in view" % (out, seen.sum(), len(seen)))
        return list(zip(names, pixels, seen))


if __name__ == "__main__":
    main(*sys.argv[1:2])
