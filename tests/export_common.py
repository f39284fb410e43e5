"""What the export checkers share (tests/export_opencv.py, export_colmap.py,
export_layout.py, run by tests/test_export.c): the points file the C test
writes, rigid poses, the projection formulas of the vision models as their
papers and the formats' documentation define them, and the report.

The points file, ROOT/points.txt (written by tests/test_export.c):
    body F tx ty tz qx qy qz qw       world_from_body at frame F
    point F CAMERA IMAGE X Y Z PX PY  a world point CAMERA sees at frame F,
                                      and its pixel by srt_camera_project in
                                      sewerrt's continuous image coordinates
                                      (the top-left corner of the image at
                                      (0, 0); OpenCV's u is PX - 1/2)
Quaternions are Hamilton's, x y z w (TUM's order).

The formulas take a point (X, Y, Z) in the camera frame, x right, y down, z
forward (OpenCV's), and return the normalised image point (mx, my) that the
format's fx, fy, cx, cy turn into a pixel; None where the model has no image
for the point."""
import math
import os
import sys

import numpy as np

TOLERANCE_PX = 1e-3


def quat_matrix(q):
    """R(q) of a unit quaternion (x, y, z, w), Hamilton's convention."""
    x, y, z, w = q
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n
    return np.array([
        [1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)],
        [s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)],
        [s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)],
    ])


def pose(t, q):
    """The 4 x 4 [R(q) t; 0 0 0 1]."""
    m = np.eye(4)
    m[:3, :3] = quat_matrix(q)
    m[:3, 3] = t
    return m


def inverse(m):
    r = m[:3, :3]
    out = np.eye(4)
    out[:3, :3] = r.T
    out[:3, 3] = -r.T @ m[:3, 3]
    return out


def read_points(root):
    """(bodies {frame: world_from_body 4 x 4}, points [(frame, camera,
    image, world point, sewerrt pixel)])."""
    bodies, points = {}, []
    with open(os.path.join(root, "points.txt")) as f:
        for line in f:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "body":
                v = [float(x) for x in w[2:9]]
                bodies[int(w[1])] = pose(v[:3], v[3:])
            elif w[0] == "point":
                v = [float(x) for x in w[4:9]]
                points.append((int(w[1]), w[2], w[3], np.array(v[:3]), np.array(v[3:5])))
    return bodies, points


def read_tum(path):
    """world_from_camera of each line of a TUM trajectory, in order."""
    poses = []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            v = [float(x) for x in w[1:8]]
            poses.append(pose(v[:3], v[3:]))
    return poses


# ---- the models' projections ------------------------------------------------


def radtan(x, y, k1=0.0, k2=0.0, p1=0.0, p2=0.0, k3=0.0, k4=0.0, k5=0.0, k6=0.0, k8=0.0):
    """OpenCV's radial-tangential distortion of a normalised point (OpenCV's
    calib3d "pinhole camera model"): radial (1 + k1 r^2 + k2 r^4 + k3 r^6) /
    (1 + k4 r^2 + k5 r^4 + k6 r^6) (k8: nerfstudio's r^8 term), tangential
    2 p1 x y + p2 (r^2 + 2 x^2) and p1 (r^2 + 2 y^2) + 2 p2 x y."""
    r2 = x * x + y * y
    radial = (1 + r2 * (k1 + r2 * (k2 + r2 * (k3 + r2 * k8)))) / (1 + r2 * (k4 + r2 * (k5 + r2 * k6)))
    return (x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
            y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y)


def pinhole(p):
    """The point on the plane Z = 1."""
    if not p[2] > 0:
        return None
    return p[0] / p[2], p[1] / p[2]


def kb4(p, k, plane):
    """Kannala and Brandt (PAMI 2006): theta_d = theta (1 + k1 theta^2 +
    k2 theta^4 + k3 theta^6 + k4 theta^8) along the azimuth. plane: the
    angle as atan(r) of the point on Z = 1 (cv::fisheye, Kalibr's
    equidistant, COLMAP's OPENCV_FISHEYE), else atan2(r, z) (basalt,
    nerfstudio)."""
    rho = math.hypot(p[0], p[1])
    if plane:
        if not p[2] > 0:
            return None
        theta = math.atan(rho / p[2])
    else:
        theta = math.atan2(rho, p[2])
    t2 = theta * theta
    td = theta * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))))
    if rho == 0:
        return 0.0, 0.0
    return td * p[0] / rho, td * p[1] / rho


def double_sphere(p, xi, alpha):
    """Usenko, Demmel and Cremers, "The Double Sphere Camera Model" (3DV
    2018), eq. 40-45."""
    x, y, z = p
    d1 = math.sqrt(x * x + y * y + z * z)
    zz = xi * d1 + z
    d2 = math.sqrt(x * x + y * y + zz * zz)
    w1 = alpha / (1 - alpha) if alpha <= 0.5 else (1 - alpha) / alpha
    w2 = (w1 + xi) / math.sqrt(2 * w1 * xi + xi * xi + 1)
    if not z > -w2 * d1:
        return None
    den = alpha * d2 + (1 - alpha) * zz
    return x / den, y / den


def eucm(p, alpha, beta):
    """Khomutenko, Garcia and Martinet, "An Enhanced Unified Camera Model"
    (RA-L 2016), in Usenko et al.'s notation: d = sqrt(beta (x^2 + y^2) +
    z^2), m = (x, y) / (alpha d + (1 - alpha) z); beta = 1 is the UCM."""
    x, y, z = p
    d = math.sqrt(beta * (x * x + y * y) + z * z)
    w = alpha / (1 - alpha) if alpha <= 0.5 else (1 - alpha) / alpha
    if not z > -w * d:
        return None
    den = alpha * d + (1 - alpha) * z
    return x / den, y / den


def fov(p, w, plane):
    """Devernay and Faugeras, "Straight lines have to be straight" (MVA
    2001), eq. 13: r_d = atan(2 r_u tan(w/2)) / w of the point on Z = 1
    (plane: Kalibr, COLMAP), or atan2(2 tan(w/2) rho, z) / w (basalt)."""
    rho = math.hypot(p[0], p[1])
    if plane:
        if not p[2] > 0:
            return None
        rd = math.atan(2 * math.tan(w / 2) * rho / p[2]) / w
    else:
        rd = math.atan2(2 * math.tan(w / 2) * rho, p[2]) / w
    if rho == 0:
        return 0.0, 0.0
    return rd * p[0] / rho, rd * p[1] / rho


def mei(p, xi, k1, k2, p1, p2):
    """Mei and Rives, "Single View Point Omnidirectional Camera Calibration
    from Planar Grids" (ICRA 2007): onto the unit sphere, projected from xi
    behind its centre, then radial-tangential distortion (k1, k2, p1, p2)."""
    s = np.asarray(p) / np.linalg.norm(p)
    den = s[2] + xi
    if not den > 0:
        return None
    return radtan(s[0] / den, s[1] / den, k1, k2, p1, p2)


class Report:
    """Pixel errors per checker: the worst, and how many points."""

    def __init__(self, name):
        self.name, self.count, self.worst, self.bad = name, 0, 0.0, 0

    def pixel(self, got, want, what):
        if got is None:
            self.bad += 1
            print("%s: %s: the format's model has no image for the point (sewerrt: %s)"
                  % (self.name, what, want))
            return
        e = float(np.max(np.abs(np.asarray(got, dtype=float) - want)))
        self.count += 1
        self.worst = max(self.worst, e)
        if not e <= TOLERANCE_PX:
            self.bad += 1
            if self.bad <= 10:
                print("%s: %s: format %s, sewerrt %s, %.3g px apart" % (self.name, what, got, want, e))

    def fail(self, what):
        self.bad += 1
        print("%s: %s" % (self.name, what))

    def done(self):
        print("%s: checked %d points, worst %.3g px" % (self.name, self.count, self.worst))
        sys.exit(1 if self.bad or not self.count else 0)
