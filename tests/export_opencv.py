"""OpenCV reads sewerrt's OpenCV export back and projects with it
(tests/test_export.c runs it).

Usage: /usr/bin/python3 tests/export_opencv.py ROOT

Each ROOT/calibration/opencv/CAMERA.yaml is read with cv2.FileStorage alone
(no parsing by hand); its model picks OpenCV's projection: pinhole
cv2.projectPoints, fisheye cv2.fisheye.projectPoints, omnidir
cv2.omnidir.projectPoints. Each point of ROOT/points.txt (export_common.py)
is projected with the file's camera_matrix, distortion_coefficients (and xi)
and the world -> camera transform made of the file's R_camera_from_body,
t_camera_from_body and the frame's body pose; that transform must equal the
inverse of the camera's pose in ROOT/poses/CAMERA.txt (TUM), and OpenCV's
pixel + 1/2 (OpenCV's pixel centres are at integers) sewerrt's, within
1e-3 px. Exits non-zero on any failure; prints the count and the worst
error."""
import glob
import os
import sys

import numpy as np

import export_common as ec


def main(root):
    import cv2
    bodies, points = ec.read_points(root)
    report = ec.Report("opencv")
    files = sorted(glob.glob(os.path.join(root, "calibration", "opencv", "*.yaml")))
    if not files:
        report.fail("no calibration/opencv/*.yaml")
    for path in files:
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
        if not fs.isOpened():
            report.fail("%s: cv2.FileStorage cannot open it" % path)
            continue
        name = fs.getNode("camera_name").string()
        model = fs.getNode("model").string()
        size = (int(fs.getNode("image_width").real()), int(fs.getNode("image_height").real()))
        K = fs.getNode("camera_matrix").mat()
        D = fs.getNode("distortion_coefficients").mat()
        R = fs.getNode("R_camera_from_body").mat()
        t = fs.getNode("t_camera_from_body").mat()
        xi = fs.getNode("xi").real() if model == "omnidir" else None
        fs.release()
        if os.path.basename(path) != name + ".yaml" or K is None or D is None or R is None \
                or t is None or K.shape != (3, 3) or R.shape != (3, 3) or t.shape != (3, 1):
            report.fail("%s: camera_name, camera_matrix, distortion_coefficients, "
                        "R_camera_from_body or t_camera_from_body missing or malformed" % path)
            continue
        want_d = {"pinhole": 5, "fisheye": 4, "omnidir": 4}.get(model)
        if want_d is None or D.size != want_d or size[0] <= 0 or size[1] <= 0:
            report.fail("%s: model %r with %d coefficients, size %s" % (path, model, D.size, size))
            continue
        camera_from_body = np.eye(4)
        camera_from_body[:3, :3] = R
        camera_from_body[:3, 3] = t.ravel()
        tum = ec.read_tum(os.path.join(root, "poses", name + ".txt"))
        frames = sorted({p[0] for p in points if p[1] == name})
        if not frames:
            report.fail("%s: no points for camera %s" % (path, name))
        for frame in frames:
            camera_from_world = camera_from_body @ ec.inverse(bodies[frame])
            if not np.allclose(camera_from_world, ec.inverse(tum[frame]), rtol=0, atol=1e-9):
                report.fail("%s: frame %d: the TUM pose is not the file's extrinsics and the "
                            "body pose" % (name, frame))
            pts = [p for p in points if p[0] == frame and p[1] == name]
            X = np.array([p[3] for p in pts], dtype=np.float64).reshape(-1, 1, 3)
            # (cv2.fisheye wants contiguous vectors; cv2.omnidir 1 x 3 ones)
            rvec, _ = cv2.Rodrigues(np.ascontiguousarray(camera_from_world[:3, :3]))
            rvec = np.ascontiguousarray(rvec.reshape(1, 3))
            tvec = np.ascontiguousarray(camera_from_world[:3, 3].reshape(1, 3))
            if model == "pinhole":
                uv, _ = cv2.projectPoints(X, rvec, tvec, K, D)
            elif model == "fisheye":
                uv, _ = cv2.fisheye.projectPoints(X, rvec, tvec, K, D)
            else:
                uv, _ = cv2.omnidir.projectPoints(X.reshape(1, -1, 3), rvec, tvec, K, xi, D)
            for p, u in zip(pts, uv.reshape(-1, 2)):
                report.pixel(u + 0.5, p[4], "%s frame %d %s" % (name, frame, p[3]))
    report.done()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
