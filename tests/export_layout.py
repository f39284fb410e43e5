"""The exports without a reader on this machine — Kalibr's camchain,
basalt's calibration JSON, nerfstudio's transforms.json — against their
documented layout and their own projection formulas (tests/test_export.c
runs it).

Usage: /usr/bin/python3 tests/export_layout.py FORMAT ROOT
FORMAT: kalibr, basalt or nerfstudio.

1. The shape: sewerrt's file has the same keys, nesting, types (an integer
   where the sample has one, a float where it has one) and array lengths as
   the sample written from the format's documentation (tests/data/
   kalibr-camchain.yaml, basalt-calibration.json, nerfstudio-transforms.json
   and nerfstudio-transforms-rig.json); where a length follows the camera's
   model (Kalibr's intrinsics and distortion_coeffs, basalt's intrinsics'
   keys) it is checked against the format's table of models instead, and
   lists with one entry a camera or frame against the sample's first entry.
2. The transforms: Kalibr's T_cam_imu and T_cn_cnm1 agree (T_cn_cnm1 =
   T_cam_imu(n) T_cam_imu(n - 1)^-1, to 1e-9).
3. Each point of ROOT/points.txt (export_common.py) projected by the
   format's own formula for the camera's model (export_common.py: Double
   Sphere, EUCM / UCM, Kannala-Brandt, FOV, Mei, radial-tangential), with
   the file's values and the body pose of its frame, lands within 1e-3 px of
   sewerrt's pixel (Kalibr and basalt put pixel centres at integers: their
   pixel + 1/2; nerfstudio's are sewerrt's).
Exits non-zero on any failure; prints the count and the worst error."""
import json
import math
import os
import sys

import numpy as np

import export_common as ec

HERE = os.path.dirname(os.path.abspath(__file__))


def kind(v):
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int):
        return "int"
    if isinstance(v, float):
        return "float"
    if isinstance(v, str):
        return "str"
    if isinstance(v, list):
        return "list"
    if isinstance(v, dict):
        return "dict"
    return type(v).__name__


def same_shape(sample, ours, path, report, free=(), per_item=(), skip=()):
    """ours has sample's keys, types, nesting and lengths. free: keys whose
    list of numbers has a length that follows the model (checked
    elsewhere); per_item: keys whose list has one entry a camera or frame,
    each shaped as the sample's first; skip: keys checked elsewhere."""
    if kind(sample) != kind(ours):
        report.fail("%s: %s where the format has %s" % (path, kind(ours), kind(sample)))
        return
    if isinstance(sample, dict):
        want = {k for k in sample if k != "_comment"}
        if set(ours) != want:
            report.fail("%s: keys %s missing, %s not in the format"
                        % (path, sorted(want - set(ours)), sorted(set(ours) - want)))
        for k in sorted(want & set(ours)):
            if k in skip:
                continue
            if k in free:
                if not isinstance(ours[k], list) or any(kind(x) not in ("int", "float")
                                                        for x in ours[k]):
                    report.fail("%s.%s: not a list of numbers" % (path, k))
                continue
            if k in per_item:
                if not isinstance(ours[k], list) or not ours[k] or not sample[k]:
                    report.fail("%s.%s: not a non-empty list" % (path, k))
                    continue
                for n, item in enumerate(ours[k]):
                    same_shape(sample[k][0], item, "%s.%s[%d]" % (path, k, n), report, free,
                               per_item, skip)
                continue
            same_shape(sample[k], ours[k], "%s.%s" % (path, k), report, free, per_item, skip)
    elif isinstance(sample, list):
        if len(sample) != len(ours):
            report.fail("%s: %d entries where the format has %d" % (path, len(ours), len(sample)))
            return
        for n, (a, b) in enumerate(zip(sample, ours)):
            same_shape(a, b, "%s[%d]" % (path, n), report, free, per_item, skip)


def matrix(rows):
    return np.array(rows, dtype=float)


# ---- Kalibr -------------------------------------------------------------------

# Kalibr's wiki, "Supported models": the intrinsics of each camera model
# and the coefficients of each distortion model.
KALIBR_INTRINSICS = {"pinhole": 4, "omni": 5, "ds": 6, "eucm": 6}
KALIBR_DISTORTION = {"radtan": 4, "equidistant": 4, "fov": 1, "none": 0}


def kalibr_project(cam, p):
    """Kalibr's projection of camera-frame point p (its cameras'
    euclideanToKeypoint): the pixel in Kalibr's convention, or None."""
    model, dist = cam["camera_model"], cam["distortion_model"]
    i, d = cam["intrinsics"], cam["distortion_coeffs"]
    if model == "pinhole":
        fu, fv, pu, pv = i
        if dist == "radtan":
            m = ec.pinhole(p)
            m = m and ec.radtan(m[0], m[1], d[0], d[1], d[2], d[3])
        elif dist == "equidistant":
            m = ec.kb4(p, d, plane=True)
        elif dist == "fov":
            m = ec.fov(p, d[0], plane=True)
        else:
            m = ec.pinhole(p)
    elif model == "omni":
        xi, fu, fv, pu, pv = i
        k = d if dist == "radtan" else [0, 0, 0, 0]
        m = ec.mei(p, xi, *k)
    elif model == "ds":
        xi, alpha, fu, fv, pu, pv = i
        m = ec.double_sphere(p, xi, alpha)
    elif model == "eucm":
        alpha, beta, fu, fv, pu, pv = i
        m = ec.eucm(p, alpha, beta)
    else:
        return None
    return None if m is None else np.array([fu * m[0] + pu, fv * m[1] + pv])


def check_kalibr(root, report):
    import yaml
    with open(os.path.join(HERE, "data", "kalibr-camchain.yaml")) as f:
        sample = yaml.safe_load(f)
    with open(os.path.join(root, "calibration", "kalibr", "camchain.yaml")) as f:
        chain = yaml.safe_load(f)
    names = sorted(chain, key=lambda k: int(k[3:]) if k.startswith("cam") and k[3:].isdigit() else -1)
    if [n for n in names] != ["cam%d" % k for k in range(len(chain))]:
        report.fail("the cameras are not cam0 .. cam%d: %s" % (len(chain) - 1, names))
        return {}
    cams = {}
    for n, name in enumerate(names):
        cam = chain[name]
        same_shape(sample["cam0" if n == 0 else "cam1"], cam, name, report,
                   free=("intrinsics", "distortion_coeffs", "cam_overlaps"))
        if len(cam.get("intrinsics", [])) != KALIBR_INTRINSICS.get(cam.get("camera_model")) or \
                len(cam.get("distortion_coeffs", [])) != KALIBR_DISTORTION.get(cam.get("distortion_model")):
            report.fail("%s: %s intrinsics for %s, %s coefficients for %s" % (
                name, len(cam.get("intrinsics", [])), cam.get("camera_model"),
                len(cam.get("distortion_coeffs", [])), cam.get("distortion_model")))
        if n > 0:
            chained = matrix(cam["T_cam_imu"]) @ ec.inverse(matrix(chain[names[n - 1]]["T_cam_imu"]))
            if not np.allclose(chained, matrix(cam["T_cn_cnm1"]), rtol=0, atol=1e-9):
                report.fail("%s: T_cn_cnm1 is not T_cam_imu(%s) T_cam_imu(%s)^-1"
                            % (name, name, names[n - 1]))
        cams[cam["rostopic"].split("/")[1]] = (matrix(cam["T_cam_imu"]),
                                               lambda p, c=cam: kalibr_project(c, p), 0.5)
    return cams


# ---- basalt -------------------------------------------------------------------

# basalt's serialization of each camera type (headers_serialization.h).
BASALT_INTRINSICS = {
    "pinhole": ["fx", "fy", "cx", "cy"],
    "pinhole-radtan8": ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6",
                        "rpmax"],
    "kb4": ["fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4"],
    "ds": ["fx", "fy", "cx", "cy", "xi", "alpha"],
    "ucm": ["fx", "fy", "cx", "cy", "alpha"],
    "eucm": ["fx", "fy", "cx", "cy", "alpha", "beta"],
    "fov": ["fx", "fy", "cx", "cy", "w"],
}


def basalt_project(cam, p):
    """basalt's projection (basalt-headers' camera models) of camera-frame
    point p: the pixel in basalt's convention, or None."""
    t, i = cam["camera_type"], cam["intrinsics"]
    if t in ("pinhole", "pinhole-radtan8"):
        m = ec.pinhole(p)
        if m is not None and t == "pinhole-radtan8":
            if i["rpmax"] and not math.hypot(*m) <= i["rpmax"]:
                return None
            m = ec.radtan(m[0], m[1], i["k1"], i["k2"], i["p1"], i["p2"], i["k3"], i["k4"],
                          i["k5"], i["k6"])
    elif t == "kb4":
        m = ec.kb4(p, [i["k1"], i["k2"], i["k3"], i["k4"]], plane=False)
    elif t == "ds":
        m = ec.double_sphere(p, i["xi"], i["alpha"])
    elif t == "ucm":
        m = ec.eucm(p, i["alpha"], 1.0)
    elif t == "eucm":
        m = ec.eucm(p, i["alpha"], i["beta"])
    elif t == "fov":
        m = ec.fov(p, i["w"], plane=False)
    else:
        return None
    return None if m is None else np.array([i["fx"] * m[0] + i["cx"], i["fy"] * m[1] + i["cy"]])


def check_basalt(root, report, names):
    with open(os.path.join(HERE, "data", "basalt-calibration.json")) as f:
        sample = json.load(f)
    with open(os.path.join(root, "calibration", "basalt", "calibration.json")) as f:
        calib = json.load(f)
    v, sv = calib.get("value0", {}), sample["value0"]
    # the intrinsics' own keys follow the camera type: checked below
    same_shape({k: x for k, x in sample.items() if k != "value0"},
               {k: x for k, x in calib.items() if k != "value0"}, "", report)
    same_shape(sv, v, "value0", report, per_item=("T_imu_cam", "resolution"),
               skip=("intrinsics",))
    n = len(v.get("T_imu_cam", []))
    if n != len(names) or len(v.get("intrinsics", [])) != n or len(v.get("resolution", [])) != n:
        report.fail("value0: %d cameras in T_imu_cam, %d in intrinsics, %d in resolution, "
                    "%d in the rig" % (n, len(v.get("intrinsics", [])), len(v.get("resolution", [])),
                                       len(names)))
        return {}
    cams = {}
    for k, (pose, cam) in enumerate(zip(v["T_imu_cam"], v["intrinsics"])):
        if set(cam) != {"camera_type", "intrinsics"} or \
                list(cam["intrinsics"]) != BASALT_INTRINSICS.get(cam["camera_type"]) or \
                any(kind(x) != "float" for x in cam["intrinsics"].values()):
            report.fail("value0.intrinsics[%d]: %s is not basalt's %s" % (k, cam, cam.get("camera_type")))
            continue
        imu_from_cam = ec.pose([pose["px"], pose["py"], pose["pz"]],
                               [pose["qx"], pose["qy"], pose["qz"], pose["qw"]])
        cams[names[k]] = (ec.inverse(imu_from_cam), lambda p, c=cam: basalt_project(c, p), 0.5)
    return cams


# ---- nerfstudio ---------------------------------------------------------------

INTRINSIC_KEYS = ("w", "h", "fl_x", "fl_y", "cx", "cy", "k1", "k2", "k3", "k4", "p1", "p2")


def nerfstudio_project(model, i, p):
    """nerfstudio's camera (cameras.py, camera_utils.py) of camera-frame
    point p (OpenCV's axes): the pixel, or None. OPENCV: radial-tangential on
    Z = 1 with 1 + k1 r^2 + k2 r^4 + k3 r^6 + k4 r^8; OPENCV_FISHEYE: the ray
    at theta = |undistorted| from the axis, Kannala-Brandt's polynomial;
    EQUIRECTANGULAR: longitude pi (x - cx) / fl_x, the angle from up
    pi (1/2 + (y - cy) / fl_y)."""
    fx, fy, cx, cy = i["fl_x"], i["fl_y"], i["cx"], i["cy"]
    if model == "OPENCV":
        m = ec.pinhole(p)
        m = m and ec.radtan(m[0], m[1], i["k1"], i["k2"], i["p1"], i["p2"], i["k3"], k8=i["k4"])
    elif model == "OPENCV_FISHEYE":
        if i["p1"] or i["p2"]:
            return None
        m = ec.kb4(p, [i["k1"], i["k2"], i["k3"], i["k4"]], plane=False)
    elif model == "EQUIRECTANGULAR":
        # OpenGL axes: up is -y of OpenCV's, back is -z
        d = np.asarray(p) / np.linalg.norm(p)
        gl = (d[0], -d[1], -d[2])
        phi = math.acos(max(-1.0, min(1.0, gl[1])))
        theta = math.atan2(-gl[0], -gl[2])
        return np.array([cx - fx * theta / math.pi, cy + fy * (phi / math.pi - 0.5)])
    else:
        return None
    return None if m is None else np.array([fx * m[0] + cx, fy * m[1] + cy])


def check_nerfstudio(root, report, points):
    with open(os.path.join(root, "transforms.json")) as f:
        meta = json.load(f)
    # one camera: its intrinsics once at the top; a rig: in each frame
    rig = len({p[1] for p in points}) > 1
    sample_name = "nerfstudio-transforms-rig.json" if rig else "nerfstudio-transforms.json"
    with open(os.path.join(HERE, "data", sample_name)) as f:
        sample = json.load(f)
    same_shape(sample, meta, "", report, per_item=("frames",))
    model = meta.get("camera_model")
    frames = {fr["file_path"]: fr for fr in meta.get("frames", [])}
    if len(frames) != len({p[2] for p in points}):
        report.fail("%d frames for %d images" % (len(frames), len({p[2] for p in points})))
    cams = {}
    for frame, cam, image, X, want in points:
        fr = frames.get(image)
        if fr is None:
            report.fail("no frame has file_path %s" % image)
            continue
        c2w = matrix(fr["transform_matrix"])
        # OpenGL camera axes x, y up, z back -> OpenCV's x, y down, z forward
        gl = (ec.inverse(c2w) @ np.append(X, 1))[:3]
        p = np.array([gl[0], -gl[1], -gl[2]])
        intr = fr if rig else meta
        report.pixel(nerfstudio_project(model, {k: intr[k] for k in INTRINSIC_KEYS}, p), want,
                     "%s %s" % (image, X))
    return cams


def main(fmt, root):
    report = ec.Report(fmt)
    bodies, points = ec.read_points(root)
    names = []
    for p in points:
        if p[1] not in names:
            names.append(p[1])
    if fmt == "nerfstudio":
        check_nerfstudio(root, report, points)
        report.done()
    cams = check_kalibr(root, report) if fmt == "kalibr" else check_basalt(root, report, names)
    for frame, cam, image, X, want in points:
        if cam not in cams:
            report.fail("no camera %s in the file" % cam)
            continue
        camera_from_body, project, shift = cams[cam]
        p = (camera_from_body @ ec.inverse(bodies[frame]) @ np.append(X, 1))[:3]
        px = project(p)
        report.pixel(None if px is None else px + shift, want, "%s frame %d %s" % (cam, frame, X))
    report.done()


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("kalibr", "basalt", "nerfstudio"):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
