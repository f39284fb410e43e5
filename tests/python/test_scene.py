"""Scenes: loading, their settings and camera, and located errors."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import sewerrt


def thesis_file(root):
    return os.path.join(root, "scenes", "thesis.json")


def test_a_scene_file_s_settings_and_camera_are_read(root):
    with open(thesis_file(root)) as f:
        doc = json.load(f)
    with sewerrt.Scene.load(thesis_file(root)) as scene:
        s = scene.settings
        assert (s.width, s.height, s.depth) == (doc["render"]["width"], doc["render"]["height"],
                                                doc["render"]["max_depth"])
        assert s.background == tuple(doc["render"]["background"])
        assert scene.object_count == len(doc["objects"]) and scene.light_count == 4
        cam = scene.camera()
        assert (cam.model, cam.width, cam.height) == ("pinhole", 800, 600)
        assert cam.params["fov"] == doc["camera"]["fov"]
        # the pinhole sits pinhole_distance ahead of position, towards look_at
        d = 1 / np.tan(np.radians(48 / 2))  # real_width 2: half width 1
        pos, look = np.array(doc["camera"]["position"]), np.array(doc["camera"]["look_at"])
        assert np.allclose(cam.center, pos + d * (look - pos) / np.linalg.norm(look - pos))


def test_the_default_scene_is_the_thesis_s(root):
    with sewerrt.Scene.default() as a, sewerrt.Scene.load(thesis_file(root)) as b:
        assert a.settings.as_dict() == b.settings.as_dict()
        assert (a.object_count, a.light_count) == (b.object_count, b.light_count)
        assert np.allclose(a.camera().pose, b.camera().pose)


def test_from_json_takes_text_and_labels_its_messages():
    scene = sewerrt.Scene.from_json('{"render": {"width": 32, "height": 16}}')
    assert (scene.settings.width, scene.settings.height) == (32, 16)
    assert scene.object_count == 0
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Scene.from_json('{"objects": [{"type": "sphere", "radius": -1}]}',
                                name="inline")
    assert (e.value.file, e.value.line, e.value.column) == ("inline", 1, 43)
    assert (e.value.path, e.value.field) == ("objects[0].radius", "radius")
    assert e.value.detail == "must be a finite number > 0, got -1"
    assert str(e.value) == "inline:1:43: objects[0].radius: must be a finite number > 0, got -1"


def test_a_malformed_scene_file_raises_with_its_file_line_column_path_and_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{\n  "version": 1,\n  "camera": {\n    "type": "pinhole",\n'
                   '    "fov": 400\n  }\n}\n')
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Scene.load(bad)
    err = e.value
    assert (err.code, err.file, err.line, err.column) == ("invalid value", str(bad), 5, 12)
    assert (err.path, err.field) == ("camera.fov", "fov")
    assert err.message == "%s:5:12: camera.fov: must be in [0, 180), got 400" % bad
    syntax = tmp_path / "syntax.json"
    syntax.write_text('{\n  "camera": {\n    "type": "pinhole"\n    "fov": 40\n  }\n}\n')
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Scene.load(syntax)
    assert (e.value.code, e.value.line, e.value.column) == ("parse error", 4, 5)
    assert "not valid JSON" in e.value.message
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Scene.load(tmp_path / "none.json")
    assert e.value.code == "i/o error" and "none.json" in str(e.value)
    assert isinstance(e.value, Exception) and not isinstance(e.value, sewerrt.Cancelled)


def test_settings_are_read_and_written_through_to_the_scene(thesis):
    thesis.settings.samples = 4
    thesis.settings.update(filter="tent", background=(0, 0.5, 1), seed=7)
    s = thesis.settings
    assert (s.samples, s.filter, s.background, s.seed) == (4, "tent", (0, 0.5, 1), 7)
    thesis.settings = {"depth": 2, "accel": "linear"}
    assert (thesis.settings.depth, thesis.settings.accel, thesis.settings.samples) == \
        (2, "linear", 4)
    with pytest.raises(AttributeError, match="width, height"):
        thesis.settings.widht = 10
    with pytest.raises(ValueError, match="box, tent"):
        thesis.settings.filter = "gauss"
    with pytest.raises(TypeError):
        thesis.settings.width = 10.5
    # all or none: a bad value leaves the others unchanged
    with pytest.raises(ValueError):
        thesis.settings.update(samples=9, filter="gauss")
    assert thesis.settings.samples == 4


def test_out_of_range_settings_are_refused_by_the_library_when_rendering(thesis):
    thesis.settings.depth = 65
    with pytest.raises(sewerrt.Error) as e:
        thesis.render()
    assert "max_depth" in str(e.value) and e.value.code == "invalid value"


def test_set_camera_makes_a_camera_the_scene_s_own_with_its_size(thesis):
    cam = sewerrt.Camera("fisheye", 40, 30, position=(0, 1, 8), look_at=(0, 1, 0),
                         law="equidistant", fov=200)
    thesis.set_camera(cam)
    own = thesis.camera()
    assert (own.model, own.width, own.height) == ("fisheye", 40, 30)
    assert own.params == cam.params and np.allclose(own.pose, cam.pose)
    assert (thesis.settings.width, thesis.settings.height) == (40, 30)
    assert thesis.camera(20, 10).width == 20


def where_loaded(package_dir, env):
    """library_path of the package copied to package_dir, run as env says."""
    out = subprocess.run([sys.executable, "-c", "import sewerrt; print(sewerrt.library_path)"],
                         env=dict(env, PYTHONPATH=str(package_dir.parent)),
                         capture_output=True, text=True)
    return out.returncode, out.stdout.strip(), out.stderr


def test_the_library_is_found_by_sewerrt_library_then_beside_the_package(root, tmp_path):
    import shutil
    built = os.path.realpath(sewerrt.library_path)
    env = {k: v for k, v in os.environ.items() if k != "SEWERRT_LIBRARY"}
    # run from a repository: python/sewerrt beside build/libsewerrt.so.0
    repo = tmp_path / "repo"
    shutil.copytree(os.path.join(root, "python", "sewerrt"), repo / "python" / "sewerrt")
    (repo / "build").mkdir()
    os.symlink(built, repo / "build" / "libsewerrt.so.0")
    assert where_loaded(repo / "python" / "sewerrt", env)[1] == \
        str(repo / "build" / "libsewerrt.so.0")
    # installed: PREFIX/lib/python3/dist-packages/sewerrt beside PREFIX/lib
    lib = tmp_path / "prefix" / "lib"
    shutil.copytree(os.path.join(root, "python", "sewerrt"),
                    lib / "python3" / "dist-packages" / "sewerrt")
    os.symlink(built, lib / "libsewerrt.so.0")
    assert where_loaded(lib / "python3" / "dist-packages" / "sewerrt", env)[1] == \
        str(lib / "libsewerrt.so.0")
    # SEWERRT_LIBRARY first; naming a missing file is an error naming it
    other = tmp_path / "elsewhere.so"
    os.symlink(built, other)
    assert where_loaded(repo / "python" / "sewerrt", dict(env, SEWERRT_LIBRARY=str(other)))[1] \
        == str(other)
    missing = str(tmp_path / "libnothing.so")
    rc, _, err = where_loaded(repo / "python" / "sewerrt", dict(env, SEWERRT_LIBRARY=missing))
    assert rc != 0 and "cannot load the shared library" in err and missing in err
