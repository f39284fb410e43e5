"""Renders to NumPy arrays: against the program's PNG, the ground truth
against the cameras, progress and cancellation, outputs, and memory."""
import gc
import json
import os
import signal
import subprocess

import cv2
import numpy as np
import pytest

import sewerrt

ALL = ("rgb", "distance", "depth", "normal", "id", "position", "mask")


def program_png(program, root, tmp_path, *args):
    """The PNG the program writes for scenes/thesis.json at 64 x 48 with args,
    as RGB."""
    out = tmp_path / "program.png"
    subprocess.run([program, os.path.join(root, "scenes", "thesis.json"), "--width", "64",
                    "--height", "48", "--quiet", "-o", str(out)] + list(args), check=True)
    return cv2.imread(str(out), cv2.IMREAD_COLOR)[..., ::-1]


def test_the_picture_is_the_program_s_png(program, root, tmp_path, thesis):
    r = thesis.render()
    assert r.picture.dtype == np.uint8 and r.picture.shape == (48, 64, 3)
    assert np.array_equal(r.picture, program_png(program, root, tmp_path))
    assert r.picture.std() > 10  # a picture, not a blank


@pytest.mark.parametrize("args,camera", [
    (["--camera", "fisheye", "--law", "equidistant", "--fov", "200", "--position", "0,1,8",
      "--look-at", "0,1,0"],
     dict(model="fisheye", law="equidistant", fov=200, position=(0, 1, 8), look_at=(0, 1, 0))),
    (["--camera", "kannala-brandt", "--fov", "200", "--distortion", "0.05,-0.01,0,0",
      "--center", "0,2,7", "--look-at", "0,0,0", "--samples", "4"],
     dict(model="kb4", fov=200, distortion=(0.05, -0.01, 0, 0), center=(0, 2, 7),
          look_at=(0, 0, 0))),
    (["--camera", "pinhole", "--intrinsics", "40,40,30,25", "--distortion", "-0.1,0.01,0,0",
      "--center", "1,3,9", "--look-at", "0,1,0", "--depth", "2"],
     dict(model="pinhole", intrinsics=(40, 40, 30, 25), distortion=(-0.1, 0.01, 0, 0),
          center=(1, 3, 9), look_at=(0, 1, 0))),
])
def test_a_camera_made_in_python_renders_the_program_s_png(program, root, tmp_path, thesis,
                                                            args, camera):
    model = camera.pop("model")
    cam = sewerrt.Camera(model, 64, 48, **camera)
    samples = int(args[args.index("--samples") + 1]) if "--samples" in args else None
    depth = int(args[args.index("--depth") + 1]) if "--depth" in args else None
    r = thesis.render(cam, samples=samples, depth=depth, threads=2)
    assert np.array_equal(r.picture, program_png(program, root, tmp_path, *args))


def test_rgb_is_the_linear_colour_the_picture_encodes(thesis):
    rgb = thesis.render().rgb
    assert rgb.dtype == np.float64 and rgb.shape == (48, 64, 3)
    c = np.clip(rgb, 0, 1)
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    level = np.floor(srgb * 255 + 0.5)
    picture = thesis.render().picture.astype(float)
    assert np.abs(level - picture).max() <= 1
    assert (level == picture).mean() > 0.99


def test_every_pass_has_its_shape_type_and_no_ray_no_hit_values(thesis):
    cam = sewerrt.Camera("fisheye", 64, 48, position=(0, 1, 8), look_at=(0, 1, 0), fov=220,
                         law="equisolid")
    r = thesis.render(cam, passes=ALL)
    assert set(r.keys()) == set(ALL) and r.passes[:2] == ("rgb", "mask")
    assert (r.rgb.shape, r.distance.shape, r.depth.shape, r.normal.shape, r.position.shape,
            r.id.shape, r.mask.shape) == ((48, 64, 3), (48, 64), (48, 64), (48, 64, 3),
                                          (48, 64, 3), (48, 64), (48, 64))
    assert r.id.dtype == np.int32 and r.mask.dtype == bool and r["depth"] is r.depth
    # the mask is where the camera gives a ray through a pixel's centre
    assert np.array_equal(r.mask, cam.rays(cam.pixel_centers()).mask)
    assert 0 < r.mask.sum() < r.mask.size
    none = ~r.mask
    assert np.isnan(r.distance[none]).all() and np.isnan(r.position[none]).all()
    assert (r.id[none] == -1).all()
    miss = r.mask & np.isinf(r.distance)  # rays into the sky
    assert miss.any() and (r.id[miss] == -1).all() and np.isinf(r.position[miss]).all()
    hit = r.mask & np.isfinite(r.distance)
    assert set(np.unique(r.id[hit])) <= set(range(thesis.object_count))
    assert np.allclose(np.linalg.norm(r.normal[hit], axis=-1), 1)
    # normals face the ray
    dirs = cam.rays(cam.pixel_centers()).directions
    assert (np.sum(r.normal[hit] * dirs[hit], axis=-1) <= 1e-12).all()


def test_a_pass_not_asked_for_is_not_there(thesis):
    r = thesis.render(passes=("depth",))
    with pytest.raises(KeyError, match="passes="):
        r["normal"]
    with pytest.raises(KeyError):
        r.position
    with pytest.raises(ValueError, match="passes"):
        thesis.render(passes=("colour",))


@pytest.mark.parametrize("model,params", [
    ("pinhole", {}), ("pinhole", {"intrinsics": (50, 50, 30, 25),
                                  "distortion": (-0.2, 0.03, 0.001, 0.001)}),
    ("fisheye", {"law": "equidistant", "fov": 200}), ("fisheye", {}),
    ("kannala_brandt", {"fov": 210, "distortion": (0.05, -0.01, 0.002, 0)}),
    ("equirectangular", {}), ("cylindrical", {"fov": 270}), ("double_sphere", {}),
    ("ucm", {}), ("eucm", {"beta": 1.2}), ("mei", {"distortion": (-0.1, 0.01, 0, 0)}),
    ("scaramuzza", {}), ("pinhole_fov", {}), ("fisheye360", {}), ("plain", {})])
def test_ground_truth_positions_project_back_onto_their_pixel_centres(thesis, model, params):
    cam = sewerrt.Camera(model, 64, 48, center=(0.5, 2.5, 7), look_at=(0, 0.5, 0), **params)
    r = thesis.render(cam, passes=("position", "distance", "depth"))
    hit = r.mask & np.isfinite(r.distance)
    assert hit.sum() > 150
    centres = cam.pixel_centers()
    px, seen = cam.project(r.position[hit])
    assert seen.all()
    assert np.abs(px - centres[hit]).max() < 1e-6
    # and the distance along each centre ray gives the position back
    back = cam.unproject(centres, r.distance)
    assert np.abs(back[hit] - r.position[hit]).max() < 1e-9 * (1 + np.abs(r.position[hit]).max())


def test_the_pinhole_s_depth_is_z_in_the_camera_frame(thesis):
    cam = sewerrt.Camera("pinhole", 64, 48, center=(0.5, 2.5, 7), look_at=(0, 0.5, 0),
                         intrinsics=(40, 40, 32, 24))
    r = thesis.render(cam, passes=("position", "depth", "distance"))
    hit = r.mask & np.isfinite(r.depth)
    inv = np.linalg.inv(cam.pose)
    z = r.position[hit] @ inv[2, :3] + inv[2, 3]
    assert np.allclose(r.depth[hit], z, rtol=1e-12, atol=1e-12)
    assert (r.distance[hit] >= r.depth[hit]).all()


def test_the_id_under_each_sphere_s_projected_centre_is_that_sphere_s(root, thesis):
    with open(os.path.join(root, "scenes", "thesis.json")) as f:
        objects = json.load(f)["objects"]
    cam = sewerrt.Camera("pinhole", 64, 48, center=(0, 9, 10), look_at=(0, 0, 0), fov=60)
    r = thesis.render(cam, passes=("id",))
    for i, o in enumerate(objects):
        if o["type"] == "sphere":
            (x, y), seen = cam.project(o["center"])
            assert seen and r.id[int(y), int(x)] == i


def test_progress_reports_every_tile_in_order(thesis):
    calls = []
    r = thesis.render(thesis.camera(200, 100), threads=2,
                      progress=lambda share, rays, seconds: calls.append((share, rays, seconds)))
    tiles = 4 * 2  # 64 x 64 tiles over 200 x 100
    assert len(calls) == tiles
    assert [c[0] for c in calls] == [(k + 1) / tiles for k in range(tiles)]
    assert all(a[1] <= b[1] and a[2] <= b[2] for a, b in zip(calls, calls[1:]))
    s = r.stats
    assert calls[-1][1] == s.primary_rays + s.secondary_rays + s.shadow_rays
    assert s.primary_rays == 200 * 100 and s.pixels_with_ray == 200 * 100
    assert 0 < s.seconds < 10


def test_a_progress_callable_returning_false_cancels_the_render(thesis):
    calls = []

    def stop(share, rays, seconds):
        calls.append(share)
        return False

    with pytest.raises(sewerrt.Cancelled) as e:
        thesis.render(thesis.camera(256, 256), threads=1, progress=stop)
    assert calls == [1 / 16]  # one thread: no tile after the first
    assert isinstance(e.value, sewerrt.Error) and e.value.code == "invalid state"
    assert "cancelled" in str(e.value)
    # a callable returning None goes on
    assert thesis.render(progress=lambda *a: None).rgb.shape == (48, 64, 3)


def test_an_exception_in_progress_stops_the_render_and_is_raised(thesis):
    def broken(share, rays, seconds):
        return 1 / 0

    with pytest.raises(ZeroDivisionError):
        thesis.render(thesis.camera(256, 256), progress=broken)


def interrupting_progress():
    """A progress callback that sends SIGINT at its first call, and the
    list of the calls it saw."""
    calls = []

    def interrupt(share, rays, seconds):
        calls.append(share)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)

    return calls, interrupt


def test_ctrl_c_stops_a_render_at_its_next_tile(thesis):
    calls, interrupt = interrupting_progress()

    with pytest.raises(KeyboardInterrupt):
        thesis.render(thesis.camera(512, 256), threads=1, progress=interrupt)
    assert 1 <= len(calls) < 32
    # the scene renders again afterwards
    assert thesis.render().mask.all()


def test_ctrl_c_early_still_waits_for_the_render(thesis, monkeypatch):
    # SIGINT while the main thread is still starting the render's thread
    # (made certain by a start that lingers): the render stops at its next
    # tile and is waited for, never left running with its progress handle
    # collected under it (which aborted the interpreter)
    import threading
    import time
    start = threading.Thread.start

    def lingering_start(self):
        start(self)
        time.sleep(0.3)

    monkeypatch.setattr(threading.Thread, "start", lingering_start)
    calls, interrupt = interrupting_progress()

    with pytest.raises(KeyboardInterrupt):
        thesis.render(thesis.camera(512, 256), threads=1, progress=interrupt)
    assert not [t for t in threading.enumerate() if t.name == "sewerrt render"]
    assert 1 <= len(calls) < 32
    monkeypatch.undo()
    assert thesis.render().mask.all()


def test_a_render_beyond_the_work_bound_is_refused_unless_allowed(thesis):
    cam = thesis.camera(16384, 16384)
    with pytest.raises(sewerrt.Error, match="allow_long"):
        thesis.render(cam, samples=4096)
    e = thesis.estimate(cam, samples=4096)
    assert e["primary_rays"] == 16384 * 16384 * 4096 and e["ray_tests"] > 1e12


def test_outputs_are_written_as_the_program_writes_them(program, root, tmp_path, thesis):
    r = thesis.render(passes=("depth", "id"))
    r.write(rgb=[tmp_path / "a.png", tmp_path / "a.exr"], depth=tmp_path / "d.pfm",
            mask=tmp_path / "m.png", camera=tmp_path / "cam.json", depth16=tmp_path / "d16.png",
            depth_scale=1000)
    assert np.array_equal(cv2.imread(str(tmp_path / "a.png"))[..., ::-1],
                          program_png(program, root, tmp_path))
    pfm = cv2.imread(str(tmp_path / "d.pfm"), cv2.IMREAD_UNCHANGED)
    assert np.array_equal(pfm, r.depth.astype(np.float32), equal_nan=True)
    assert np.array_equal(cv2.imread(str(tmp_path / "m.png"), cv2.IMREAD_UNCHANGED),
                          np.where(r.mask, 255, 0).astype(np.uint8))
    d16 = cv2.imread(str(tmp_path / "d16.png"), cv2.IMREAD_UNCHANGED)
    want = np.where(np.isfinite(r.depth) & (r.depth * 1000 <= 65535),
                    np.floor(np.nan_to_num(r.depth, posinf=0) * 1000 + 0.5), 0)
    assert d16.dtype == np.uint16 and np.array_equal(d16, want)
    with open(tmp_path / "cam.json") as f:
        assert json.load(f)["model"] == "pinhole"
    assert (tmp_path / "a.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"  # OpenEXR's magic
    # all or nothing: a second output that cannot be written leaves no first
    with pytest.raises(sewerrt.Error) as e:
        r.write(rgb=tmp_path / "b.png", normal=tmp_path / "n.pfm")
    assert "normal" in str(e.value) and not (tmp_path / "b.png").exists()
    with pytest.raises(TypeError, match="depth16"):
        r.write(colour=tmp_path / "c.png")


def test_a_closed_render_keeps_its_arrays_but_cannot_write(tmp_path, thesis):
    with thesis.render() as r:
        pass
    assert r.rgb.shape == (48, 64, 3)
    with pytest.raises(ValueError, match="closed"):
        r.write(rgb=tmp_path / "x.png")


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_repeated_renders_do_not_leak(thesis):
    # each render holds about 2.6 MB in C (160 x 120, every pass) and as
    # many in arrays; 50 leaked would be 130 MB or more
    def run(k):
        cam = sewerrt.Camera("fisheye", 160, 120, position=(0, 1, 8), look_at=(0, 1, 0))
        r = thesis.render(cam, passes=ALL, progress=lambda *a: True)
        if k % 2:  # half released explicitly, half by the collector
            r.close()
            cam.close()
        return float(r.rgb.sum())

    for k in range(10):
        run(k)
    gc.collect()
    before = rss_bytes()
    sums = {run(k) for k in range(50)}
    gc.collect()
    grown = rss_bytes() - before
    assert len(sums) == 1  # the same image every time
    assert grown < 8 << 20, "RSS grew by %.1f MB over 50 renders" % (grown / 2 ** 20)


def test_renders_of_one_scene_may_run_from_several_threads_at_once(thesis):
    import threading
    cams = [sewerrt.Camera(m, 64, 48, center=(0, 2, 7), look_at=(0, 1, 0))
            for m in ("pinhole", "fisheye", "equirectangular", "mei")]
    alone = [thesis.render(c, passes=("depth",)) for c in cams]
    together = [None] * len(cams)

    def run(k):
        together[k] = thesis.render(cams[k], passes=("depth",), threads=1)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(cams))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth, b.depth, equal_nan=True)


def test_a_scene_cannot_change_while_it_renders(thesis):
    refused = []

    def change(*progress):  # runs while the render does
        try:
            thesis.settings.samples = 2
        except sewerrt.Error as e:
            refused.append(str(e))

    thesis.render(progress=change)
    assert refused and refused[0] == "scene: cannot change a scene while it renders"
    assert thesis.settings.samples == 0
    thesis.settings.samples = 2  # and can afterwards
    assert thesis.settings.samples == 2


def test_a_mistyped_setting_is_refused_naming_the_settings(thesis):
    with pytest.raises(TypeError, match="'sample'.*samples"):
        thesis.render(sample=4)
