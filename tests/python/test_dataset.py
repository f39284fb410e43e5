"""Trajectories and datasets through the package (srt_dataset_write)."""
import json

import cv2
import numpy as np
import pytest

import sewerrt


def test_a_generated_line_has_its_ends_and_looks_along_it():
    t = sewerrt.Trajectory.line((0, 2, 8), (2, 2, 8), 3, fps=10)
    assert len(t) == 3
    assert np.allclose([p.seconds for p in t], [0, 0.1, 0.2])
    assert np.allclose(t[0].world_from_body[:3, 3], (0, 2, 8))
    assert np.allclose(t[-1].world_from_body[:3, 3], (2, 2, 8))
    assert np.allclose(t[1].world_from_body[:3, 2], (1, 0, 0))  # z forward, along b - a
    with pytest.raises(IndexError):
        t[3]


def test_a_malformed_trajectory_file_names_its_line(tmp_path):
    f = tmp_path / "poses.tum"
    f.write_text("# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n")
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Trajectory.load(f)
    assert e.value.line == 3 and str(f) in str(e.value)


def test_a_dataset_holds_the_renders_of_each_pose_and_resumes_after_a_cancel(tmp_path,
                                                                            thesis):
    t = sewerrt.Trajectory.line((0, 2, 8), (1, 2.5, 8), 2)
    calls = []

    def stop_after_the_first_image(share, rays, seconds):
        calls.append(share)
        return share <= 0.5  # the first image whole, then stop

    with pytest.raises(sewerrt.Cancelled):
        thesis.dataset(tmp_path / "ds", t, files=("png", "mask"), exports=("opencv", "tum"),
                       progress=stop_after_the_first_image)
    assert calls[-1] > 0.5  # stopped in the second image
    s = thesis.dataset(tmp_path / "ds", t, files=("png", "mask"), exports=("opencv", "tum"),
                       resume=True)
    assert (s.frames, s.cameras, s.images, s.images_kept, s.images_rendered) == (2, 1, 2, 1, 1)
    assert s.exports == ("opencv", "tum")
    with open(tmp_path / "ds" / "dataset.json") as f:
        doc = json.load(f)
    assert doc["format"] == "sewerrt dataset"
    # each image is the scene's camera at the trajectory's pose (a
    # one-camera rig: the camera frame is the body frame)
    for i in range(2):
        cam = thesis.camera().replace(pose=t[i].world_from_body)
        png = sorted((tmp_path / "ds" / "cam0" / "color").glob("%06d_*.png" % i))
        assert len(png) == 1
        assert np.array_equal(cv2.imread(str(png[0]))[..., ::-1], thesis.render(cam).picture)
    assert (tmp_path / "ds" / "calibration" / "opencv" / "cam0.yaml").exists()
    assert (tmp_path / "ds" / "poses" / "cam0.txt").exists()
    with pytest.raises(sewerrt.Error, match="unknown export 'matlab'"):
        thesis.dataset(tmp_path / "other", t, exports=("matlab",))
