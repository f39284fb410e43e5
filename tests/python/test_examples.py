"""python/examples/overlay.py, run as a user runs it: its markers must sit
where cam.project puts the scene's points, and nothing else may change."""
import importlib.util
import os
import subprocess
import sys

import cv2
import numpy as np


def load_example(root):
    path = os.path.join(root, "python", "examples", "overlay.py")
    spec = importlib.util.spec_from_file_location("overlay", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return path, module


def test_overlay_draws_each_projected_point_where_cam_project_puts_it(root, tmp_path):
    path, overlay = load_example(root)
    out = tmp_path / "overlay.png"
    run = subprocess.run([sys.executable, path, str(out)], capture_output=True, text=True,
                         cwd=str(tmp_path))
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "%s: 13 of 13 points in view" % out
    drawn = cv2.imread(str(out))[..., ::-1]

    import sewerrt
    with sewerrt.Scene.load(overlay.SCENE) as scene, overlay.camera() as cam:
        plain = scene.render(cam).picture
        names, xyz = zip(*overlay.points())
        pixels, seen = cam.project(np.array(xyz, dtype=float))
    assert seen.all() and drawn.shape == plain.shape
    jj, ii = np.mgrid[0:drawn.shape[0], 0:drawn.shape[1]]
    near_any = np.zeros(drawn.shape[:2], bool)
    for name, (x, y) in zip(names, pixels):
        # OpenCV's pixel (i, j) is sewerrt's image point (i + 0.5, j + 0.5)
        cx, cy = x - 0.5, y - 0.5
        colour = overlay.CORNER if name == "corner" else overlay.CENTRE
        marked = np.all(drawn == colour, axis=-1)
        if name == "corner":  # a square of half side 5, 2 pixels wide
            window = np.maximum(abs(ii - cx), abs(jj - cy)) <= 7
        else:  # a circle of radius 8, 2 pixels wide
            window = np.hypot(ii - cx, jj - cy) <= 10
        ring = marked & window
        assert ring.sum() > 30, name
        assert abs(ii[ring].mean() - cx) < 0.5 and abs(jj[ring].mean() - cy) < 0.5, name
        if name != "corner":
            assert np.hypot(ii[ring] - cx, jj[ring] - cy).min() > 6, name
        near_any |= np.hypot(ii - cx, jj - cy) <= 30  # the marker and its label
    # away from the markers the picture is the render's
    assert np.array_equal(drawn[~near_any], plain[~near_any])
    assert not np.array_equal(drawn, plain)
