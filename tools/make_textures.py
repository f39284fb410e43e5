#!/usr/bin/python3
"""Draws the example scenes' textures (scenes/textures/), so that they are
made here and can be made again: python3 tools/make_textures.py.

- sky.hdr: a 1024 x 512 equirectangular environment in linear radiance
  (Radiance RGBE): a sky darkening towards the zenith, a sun, a ground
  with a grid of lines, and the four directions marked on the horizon
  (red north = -z, the image's centre; green east = +x; blue south;
  yellow west), so that a panorama or a fisheye of it shows which way is
  which.
- grid.png: a 512 x 512 sRGB test grid, 8 x 8 cells of distinct colours,
  each labelled with its column and row (u from the left, v from the
  bottom), a common chart for seeing how a camera maps a surface.
Needs numpy and OpenCV's Python module (Debian python3-opencv)."""
import math
import os
import sys

import cv2
import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "textures")


def sky(w=1024, h=512):
    # the direction of each pixel centre, as sewerrt's environment maps it
    # (docs/scene-format.md): u = 0.5 + atan2(x, -z) / 2pi, v = 0.5 + lat / pi
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    lon = (u - 0.5) * 2 * math.pi
    lat = (v - 0.5) * math.pi
    lon, lat = np.meshgrid(lon, lat)
    d = np.stack([np.cos(lat) * np.sin(lon), np.sin(lat), -np.cos(lat) * np.cos(lon)], -1)
    img = np.zeros((h, w, 3))
    up = np.clip(np.sin(lat), 0, 1)[..., None]
    horizon = np.array([0.85, 0.9, 1.0])
    zenith = np.array([0.15, 0.3, 0.75])
    img[:] = horizon * (1 - up) ** 3 + zenith * (1 - (1 - up) ** 3)
    ground = lat < 0
    # the ground: a warm grey with lines every 15 degrees of longitude and
    # at 10, 30 and 60 degrees below the horizon
    g = np.array([0.35, 0.3, 0.25])
    lines = (np.abs(((np.degrees(lon) + 7.5) % 15) - 7.5) < 0.6) | \
            np.any([np.abs(np.degrees(lat) + a) < 0.6 for a in (10, 30, 60)], axis=0)
    img[ground] = g
    img[ground & lines] = [0.08, 0.08, 0.08]
    # the four directions: a coloured bar just above the horizon
    marks = {0: [1, 0.1, 0.1], 90: [0.1, 1, 0.1], 180: [0.1, 0.2, 1], -90: [1, 0.9, 0.1]}
    for deg, col in marks.items():
        dl = (np.degrees(lon) - deg + 180) % 360 - 180
        bar = (np.abs(dl) < 1.5) & (lat > 0) & (np.degrees(lat) < 3)
        img[bar] = col
    # the sun, 40 degrees up to the south-east, 2 degrees wide, bright
    s = np.array([math.cos(math.radians(40)) * math.sin(math.radians(135)),
                  math.sin(math.radians(40)),
                  -math.cos(math.radians(40)) * math.cos(math.radians(135))])
    cosang = d @ s
    img[cosang > math.cos(math.radians(2))] = [60, 55, 45]
    glow = np.clip((cosang - math.cos(math.radians(12))) / (1 - math.cos(math.radians(12))), 0, 1)
    img += (glow ** 4)[..., None] * np.array([2.0, 1.8, 1.4])
    # OpenCV writes BGR
    cv2.imwrite(os.path.join(OUT, "sky.hdr"), img[..., ::-1].astype(np.float32))


def grid(n=512, cells=8):
    img = np.zeros((n, n, 3), np.uint8)
    c = n // cells
    for j in range(cells):          # rows from the top; v counts from the bottom
        for i in range(cells):
            hue = int(180 * ((i * 3 + j * 5) % cells) / cells)
            sat = 120 + 100 * ((i + j) % 2)
            hsv = np.uint8([[[hue, sat, 230]]])
            col = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0, 0]
            img[j * c:(j + 1) * c, i * c:(i + 1) * c] = col
            label = "%d,%d" % (i, cells - 1 - j)
            cv2.putText(img, label, (i * c + 8, j * c + c // 2 + 8), cv2.FONT_HERSHEY_SIMPLEX,
                        0.8, (20, 20, 20), 2, cv2.LINE_AA)
    img[::c, :] = 0
    img[:, ::c] = 0
    img[-1, :] = 0
    img[:, -1] = 0
    cv2.imwrite(os.path.join(OUT, "grid.png"), img[..., ::-1], [cv2.IMWRITE_PNG_COMPRESSION, 9])


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    sky()
    grid()
    sys.exit(0)
