"""Cameras: the registry as the package shows it, every model made by its
keys, projection against hand-derived formulas and OpenCV, round trips."""
import json
import math
import os
import re

import numpy as np
import pytest

import sewerrt


def header_models(root):
    """The names of SRT_CAMERA_MODEL_LIST in the header, in order."""
    with open(os.path.join(root, "include", "sewerrt", "sewerrt.h")) as f:
        text = f.read()
    block = text[text.index("#define SRT_CAMERA_MODEL_LIST"):]
    block = block[:block.index("\n\n")]
    return re.findall(r"X\(\w+, (\w+)\)", block)


def rotation(axis, deg):
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.array([[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                     [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                     [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]])


def pose(r, t):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    return m


def to_camera(world_from_camera, points):
    """World points in the camera frame (OpenCV's)."""
    inv = np.linalg.inv(world_from_camera)
    return points @ inv[:3, :3].T + inv[:3, 3]


# ---- the registry ---------------------------------------------------------

def test_models_are_the_registry_s_in_the_header_s_order(root):
    names = [m.name for m in sewerrt.models()]
    assert names == header_models(root)
    assert len(names) == 13


def test_a_model_is_found_by_name_or_alias_with_dashes_or_underscores():
    assert sewerrt.model("kb4").name == "kannala_brandt"
    assert sewerrt.model("kannala-brandt").name == "kannala_brandt"
    assert sewerrt.model("fisheye180").name == "fisheye"
    assert sewerrt.model("latlong").name == "equirectangular"
    assert "omnidir" in sewerrt.model("mei").aliases
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.model("fishy")
    assert "fishy" in str(e.value) and "kannala_brandt" in str(e.value)


def test_a_model_s_params_carry_the_registry_s_keys_groups_defaults_and_ranges():
    pinhole = sewerrt.model("pinhole")
    assert pinhole.title == "pinhole camera"
    assert pinhole.keywords == ("real_width", "real_height", "fov", "pinhole_distance",
                                "intrinsics", "distortion", "aperture", "focus_distance")
    fov = pinhole.param("fov")
    assert (fov.type, fov.range, fov.min_open, fov.max_open, fov.zero_default) == \
        ("number", (0.0, 180.0), False, True, True)  # [0, 180), 0 not written out
    assert pinhole.param("real_width").default == 2.0
    assert [p.key for p in pinhole.params if p.group == "distortion"] == \
        ["k1", "k2", "p1", "p2", "k3"]
    assert pinhole.param("k3").optional and not pinhole.param("k1").optional
    assert pinhole.param("intrinsics.fx").key == "fx"
    assert ("fov", "fx") in pinhole.exclusive
    law = sewerrt.model("fisheye").param("law")
    assert law.type == "choice" and law.default == "orthographic"
    assert law.choices == ("orthographic", "equidistant", "equisolid", "stereographic")
    assert sewerrt.model("double_sphere").param("alpha").default == 0.6
    poly = sewerrt.model("scaramuzza").param("poly")
    assert (poly.type, poly.max_count, poly.default) == ("list", 8, ())
    assert sewerrt.model("plain").param("fx") is None


# ---- making cameras ---------------------------------------------------------

def test_the_default_pose_is_the_identity_in_opencv_s_frame():
    for m in sewerrt.models():
        cam = sewerrt.Camera(m.name, 64, 48)
        assert np.allclose(cam.pose, np.eye(4), atol=1e-15), m.name


def test_a_pose_places_the_camera_and_reads_back():
    m = pose(rotation((1, 2, 3), 40), (1, -2, 5))
    cam = sewerrt.Camera("kannala_brandt", 64, 48, pose=m)
    assert np.allclose(cam.pose, m, atol=1e-12)
    assert np.allclose(cam.center, (1, -2, 5))
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("pinhole", 64, 48, pose=np.diag([2.0, 1, 1, 1]))
    assert "rotation" in str(e.value)


def test_position_is_the_thesis_s_rectangle_and_center_the_centre_of_projection():
    # the pinhole's pinhole is pinhole_distance ahead of its position
    cam = sewerrt.Camera("pinhole", 64, 48, position=(0, 0, 10), look_at=(0, 0, 0),
                         pinhole_distance=2)
    assert np.allclose(cam.center, (0, 0, 8))
    cam = sewerrt.Camera("pinhole", 64, 48, center=(0, 0, 10), look_at=(0, 0, 0),
                         pinhole_distance=2)
    assert np.allclose(cam.center, (0, 0, 10))
    # looking down -z with y up: the camera's x is the world's x, its y -y
    assert np.allclose(cam.pose[:3, :3], np.diag([1, -1, -1]))
    d = sewerrt.Camera("fisheye", 64, 48, position=(1, 2, 3), direction=(0, 0, 5))
    assert np.allclose(d.pose[:3, 2], (0, 0, 1))


def test_parameters_are_set_by_key_group_dict_choice_and_list():
    cam = sewerrt.Camera("pinhole", 640, 480, intrinsics=(500, 400, 300, 200),
                         distortion=(0.1, -0.05, 0.001, 0.002))
    p = cam.params
    assert (p["fx"], p["fy"], p["cx"], p["cy"]) == (500, 400, 300, 200)
    assert (p["k1"], p["k2"], p["p1"], p["p2"], p["k3"]) == (0.1, -0.05, 0.001, 0.002, 0)
    cam = sewerrt.Camera("pinhole", 640, 480, intrinsics={"fx": 450}, k3=0.01)
    assert (cam.params["fx"], cam.params["fy"], cam.params["k3"]) == (450, 0, 0.01)
    fish = sewerrt.Camera("fisheye", 64, 48, law="equisolid", circle="diagonal", fov=250)
    assert (fish.params["law"], fish.params["circle"], fish.params["fov"]) == \
        ("equisolid", "diagonal", 250)
    scara = sewerrt.Camera("scaramuzza", 64, 48, poly=[-20, 0, 0.01])
    assert scara.params["poly"] == (-20, 0, 0.01)


def test_an_unknown_key_raises_naming_the_key_the_model_and_its_keys():
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("fisheye", 64, 48, xi=0.5)
    assert e.value.field == "xi"
    assert "xi: is not a parameter of the fisheye camera" in str(e.value)
    assert "intrinsics (fx, fy, cx, cy)" in str(e.value) and "law" in str(e.value)
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("pinhole", 64, 48, intrinsics={"fz": 1})
    assert e.value.field == "intrinsics.fz"


def test_bad_values_raise_the_library_s_message_with_the_field():
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("fisheye", 64, 48, law="spherical")
    assert e.value.field == "law" and "'spherical' is not one of orthographic" in str(e.value)
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("pinhole", 64, 48, fov=200)
    assert e.value.field == "fov" and e.value.code == "invalid value"
    assert "200" in e.value.detail
    with pytest.raises(sewerrt.Error) as e:  # 0 means "derived": leave it out
        sewerrt.Camera("pinhole", 64, 48, fx=0)
    assert e.value.field == "fx" and "leave fx out" in str(e.value)
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("pinhole", 64, 48, fov=50, intrinsics=(100, 100, 32, 24))
    assert "give either fov or fx" in str(e.value)
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("pinhole", 64, 48, distortion=(1, 2, 3))
    assert "4 to 5 numbers (k1, k2, p1, p2, k3), got 3" in str(e.value)
    with pytest.raises(sewerrt.Error) as e:
        sewerrt.Camera("scaramuzza", 64, 48, poly=list(range(-1, 9)))
    assert e.value.field == "poly" and "at most 8" in str(e.value)


def test_replace_changes_size_model_pose_and_parameters():
    cam = sewerrt.Camera("pinhole", 64, 48, fov=50)
    wide = cam.replace(width=128, height=96, intrinsics=(80, 80, 64, 48))
    assert (wide.width, wide.height, wide.params["fov"], wide.params["fx"]) == (128, 96, 0, 80)
    back = wide.replace(fov=70)  # fov replaces the intrinsics it may not be given with
    assert (back.params["fov"], back.params["fx"], back.params["cx"]) == (70, 0, 64)
    fish = cam.replace(model="kb4", distortion=(0.01, 0, 0, 0))
    assert fish.model == "kannala_brandt" and fish.params["fov"] == 0
    m = pose(rotation((0, 1, 0), 30), (1, 2, 3))
    assert np.allclose(cam.replace(pose=m).pose, m)
    assert np.allclose(cam.pose, np.eye(4))  # unchanged


def test_closing_a_camera_releases_it_and_later_use_says_so():
    with sewerrt.Camera("ucm", 32, 24) as cam:
        assert cam.width == 32
    with pytest.raises(ValueError, match="closed"):
        cam.project([0, 0, 1])
    cam.close()  # twice is fine


# ---- projection, hand-derived ----------------------------------------------

def test_pinhole_projection_is_cx_plus_fx_x_over_z():
    fx, fy, cx, cy = 500.0, 400.0, 300.0, 200.0
    cam = sewerrt.Camera("pinhole", 640, 480, intrinsics=(fx, fy, cx, cy))
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-2, 2, 100), rng.uniform(-2, 2, 100),
                           rng.uniform(5, 50, 100)])
    px, mask = cam.project(pts)
    want = np.column_stack([cx + fx * pts[:, 0] / pts[:, 2], cy + fy * pts[:, 1] / pts[:, 2]])
    assert mask.all()
    assert np.abs(px - want).max() < 1e-9
    # the same through a pose: world points into the camera frame first
    m = pose(rotation((1, -1, 0.5), 25), (3, -1, 2))
    placed = cam.replace(pose=m)
    world = (pts @ m[:3, :3].T) + m[:3, 3]
    px2, mask2 = placed.project(world)
    assert mask2.all() and np.abs(px2 - want).max() < 1e-8
    # behind the camera and outside the image: not seen, NaN
    px3, mask3 = cam.project([[0, 0, -1], [10, 0, 1], [0, 0, 1]])
    assert mask3.tolist() == [False, False, True]
    assert np.isnan(px3[:2]).all() and px3[2].tolist() == [cx, cy]


def test_fisheye_laws_put_a_direction_at_r_theta_along_its_azimuth():
    w, h, fov = 200, 100, 180.0
    R = min(w, h) / 2  # the inscribed image circle
    laws = {"equidistant": lambda t: t, "equisolid": lambda t: 2 * np.sin(t / 2),
            "stereographic": lambda t: 2 * np.tan(t / 2), "orthographic": np.sin}
    rng = np.random.default_rng(2)
    theta = rng.uniform(0, np.radians(89), 50)
    phi = rng.uniform(-np.pi, np.pi, 50)
    dirs = np.column_stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                            np.cos(theta)])
    for law, r in laws.items():
        cam = sewerrt.Camera("fisheye", w, h, law=law, fov=fov)
        f = R / r(np.radians(fov / 2))
        want = np.column_stack([w / 2 + f * r(theta) * np.cos(phi),
                                h / 2 + f * r(theta) * np.sin(phi)])
        px, mask = cam.project(7.5 * dirs)
        assert mask.all() and np.abs(px - want).max() < 1e-9, law


def test_equirectangular_maps_longitude_and_latitude_linearly():
    w, h = 360, 180
    cam = sewerrt.Camera("equirectangular", w, h)
    rng = np.random.default_rng(3)
    lon = rng.uniform(-np.pi * 0.99, np.pi * 0.99, 50)
    lat = rng.uniform(-np.pi / 2 * 0.99, np.pi / 2 * 0.99, 50)
    # OpenCV's frame: y down, so latitude up is -Y
    pts = 3 * np.column_stack([np.cos(lat) * np.sin(lon), -np.sin(lat),
                               np.cos(lat) * np.cos(lon)])
    px, mask = cam.project(pts)
    want = np.column_stack([w / 2 + lon * w / (2 * np.pi), h / 2 - lat * h / np.pi])
    assert mask.all() and np.abs(px - want).max() < 1e-9


def test_arrays_keep_their_leading_shape():
    cam = sewerrt.Camera("double_sphere", 64, 48)
    assert cam.project([0, 0, 1]).pixels.shape == (2,)
    assert cam.project(np.ones((4, 5, 3))).pixels.shape == (4, 5, 2)
    assert cam.project(np.ones((4, 5, 3))).mask.shape == (4, 5)
    assert cam.project(np.zeros((0, 3))).pixels.shape == (0, 2)
    r = cam.rays(cam.pixel_centers())
    assert r.origins.shape == (48, 64, 3) and r.mask.shape == (48, 64)
    assert cam.pixel_centers()[2, 5].tolist() == [5.5, 2.5]
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        cam.project(np.ones((4, 2)))
    # a Fortran-ordered or strided array is read as its values
    pts = np.asfortranarray(np.random.default_rng(4).uniform(-1, 1, (10, 3)) + [0, 0, 3])
    assert np.array_equal(cam.project(pts).pixels, cam.project(pts.copy(order="C")).pixels)


def test_rays_have_unit_directions_and_none_outside_a_fisheye_s_circle():
    cam = sewerrt.Camera("fisheye", 64, 48)  # the inscribed circle: radius 24
    r = cam.rays([[32, 24], [0.5, 0.5], [32, 1]])
    assert r.mask.tolist() == [True, False, True]
    assert np.allclose(r.directions[0], (0, 0, 1))
    assert np.isnan(r.directions[1]).all() and np.isnan(r.origins[1]).all()
    assert abs(np.linalg.norm(r.directions[2]) - 1) < 1e-15


# ---- round trips and OpenCV --------------------------------------------------

def variants():
    """Each model at its defaults, and with parameters off their defaults."""
    out = [(m.name, {}) for m in sewerrt.models()]
    out += [("pinhole", {"intrinsics": (60, 55, 30, 25), "distortion": (-0.2, 0.05, 0.001,
                                                                       -0.002, 0.01)}),
            ("fisheye", {"law": "stereographic", "fov": 300, "circle": "diagonal"}),
            ("kannala_brandt", {"fov": 220, "distortion": (0.05, -0.01, 0.002, -0.0005)}),
            ("double_sphere", {"xi": -0.2, "alpha": 0.59, "fov": 195}),
            ("eucm", {"alpha": 0.6, "beta": 1.1}),
            ("mei", {"xi": 1.4, "distortion": (-0.1, 0.02, 0.001, 0.001)}),
            ("scaramuzza", {"poly": [-20, 0, 0.015, -1e-4], "affine": (1.01, 0.005, -0.003)}),
            ("cylindrical", {"fov": 270, "vfov": 100}),
            ("pinhole_fov", {"distortion": (0.7,), "fov": 150})]
    return out


@pytest.mark.parametrize("name,params", variants(),
                         ids=["%s-%d" % (v[0], i) for i, v in enumerate(variants())])
def test_project_and_rays_are_inverses_on_seeded_random_points(name, params):
    w, h = 64, 48
    m = pose(rotation((0.3, 1, -0.2), 70), (0.5, -1, 2))
    cam = sewerrt.Camera(name, w, h, pose=m, **params)
    rng = np.random.default_rng(5)
    # pixel -> ray -> a point on it -> pixel
    px = np.column_stack([rng.uniform(0.5, w - 0.5, 500), rng.uniform(0.5, h - 0.5, 500)])
    r = cam.rays(px)
    assert r.mask.sum() >= 200, "most of the image has rays"
    pts = r.origins + rng.uniform(0.1, 100, (500, 1)) * r.directions
    back, seen = cam.project(pts[r.mask])
    assert seen.all()
    assert np.abs(back - px[r.mask]).max() < 1e-6
    # point -> pixel -> ray: the ray passes through the point (points
    # moved off the rays above, most still in view)
    world = pts[r.mask] + rng.normal(size=(r.mask.sum(), 3)) * 0.01 * np.linalg.norm(
        pts[r.mask] - m[:3, 3], axis=1, keepdims=True)
    p, seen = cam.project(world)
    assert seen.sum() >= 100
    ray = cam.rays(p[seen])
    assert ray.mask.all()
    to_point = world[seen] - ray.origins
    to_point /= np.linalg.norm(to_point, axis=1, keepdims=True)
    assert np.abs(to_point - ray.directions).max() < 1e-7


def opencv_pose(world_from_camera):
    """OpenCV's rvec, tvec (camera_from_world) of a world_from_camera."""
    import cv2
    r = world_from_camera[:3, :3].T
    t = -r @ world_from_camera[:3, 3]
    return cv2.Rodrigues(r)[0], t.reshape(3, 1)


def test_a_distorted_pinhole_projects_as_cv2_projectPoints():
    import cv2
    fx, fy, cx, cy = 420.0, 410.0, 330.0, 236.0
    k1, k2, p1, p2, k3 = -0.28, 0.07, 0.0012, -0.0009, 0.01
    m = pose(rotation((1, 0.5, -0.3), 35), (0.2, 0.1, -1))
    cam = sewerrt.Camera("pinhole", 640, 480, pose=m, intrinsics=(fx, fy, cx, cy),
                         distortion=(k1, k2, p1, p2, k3))
    rng = np.random.default_rng(6)
    cam_pts = np.column_stack([rng.uniform(-0.5, 0.5, 300), rng.uniform(-0.4, 0.4, 300),
                               np.ones(300)]) * rng.uniform(1, 30, (300, 1))
    world = cam_pts @ m[:3, :3].T + m[:3, 3]
    px, seen = cam.project(world)
    assert seen.all()
    rvec, tvec = opencv_pose(m)
    # OpenCV's pixel centres are at integers: its cx is sewerrt's - 0.5
    K = np.array([[fx, 0, cx - 0.5], [0, fy, cy - 0.5], [0, 0, 1]])
    cv, _ = cv2.projectPoints(world.reshape(-1, 1, 3), rvec, tvec, K,
                              np.array([k1, k2, p1, p2, k3]))
    assert np.abs(cv.reshape(-1, 2) + 0.5 - px).max() < 1e-6


def test_kannala_brandt_projects_as_cv2_fisheye_projectPoints():
    import cv2
    fx, fy, cx, cy = 210.0, 208.0, 322.0, 241.0
    d = (0.04, -0.012, 0.003, -0.0004)
    m = pose(rotation((-0.2, 1, 0.1), 120), (1, 0, 2))
    cam = sewerrt.Camera("kannala_brandt", 640, 480, pose=m, intrinsics=(fx, fy, cx, cy),
                         distortion=d)
    rng = np.random.default_rng(7)
    theta, phi = rng.uniform(0, np.radians(80), 300), rng.uniform(-np.pi, np.pi, 300)
    cam_pts = np.column_stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                               np.cos(theta)]) * rng.uniform(0.5, 40, (300, 1))
    world = cam_pts @ m[:3, :3].T + m[:3, 3]
    px, seen = cam.project(world)
    inside = (px[:, 0] >= 0) & (px[:, 0] <= 640) & (px[:, 1] >= 0) & (px[:, 1] <= 480)
    assert seen.sum() > 100 and np.array_equal(seen, inside)
    rvec, tvec = opencv_pose(m)
    K = np.array([[fx, 0, cx - 0.5], [0, fy, cy - 0.5], [0, 0, 1]])
    cv, _ = cv2.fisheye.projectPoints(world.reshape(-1, 1, 3), rvec, tvec, K, np.array(d))
    assert np.abs(cv.reshape(-1, 2)[seen] + 0.5 - px[seen]).max() < 1e-6


def test_the_camera_file_holds_the_intrinsics_in_opencv_s_convention(tmp_path):
    m = pose(rotation((0, 0, 1), 10), (1, 2, 3))
    cam = sewerrt.Camera("pinhole", 640, 480, pose=m, intrinsics=(500, 400, 300, 200),
                         distortion=(0.1, -0.05, 0.001, 0.002))
    cam.write_json(tmp_path / "cam.json")
    with open(tmp_path / "cam.json") as f:
        doc = json.load(f)
    assert doc["model"] == "pinhole" and (doc["image_width"], doc["image_height"]) == (640, 480)
    i = doc["intrinsics"]
    assert (i["fx"], i["fy"], i["cx"], i["cy"]) == (500, 400, 299.5, 199.5)
    assert doc["dist_coeffs"] == [0.1, -0.05, 0.001, 0.002, 0]
    assert np.allclose(doc["extrinsics"]["camera_center"], (1, 2, 3))
    assert np.allclose(doc["extrinsics"]["R"], m[:3, :3].T)
    with pytest.raises(sewerrt.Error) as e:
        cam.write_json(tmp_path / "missing" / "cam.json")
    assert e.value.code == "i/o error" and "missing" in str(e.value)


def test_the_pixel_convention_is_sewerrt_s_not_opencv_s():
    # the principal point (cx, cy) projects to itself, the centre of the
    # image, between pixels (W/2 - 1, H/2 - 1) and (W/2, H/2)
    cam = sewerrt.Camera("pinhole", 64, 48, intrinsics=(50, 50, 32, 24))
    assert cam.project([0, 0, 1]).pixels.tolist() == [32, 24]
    # the top-left pixel's centre is (0.5, 0.5): its ray points up-left by
    # half a pixel's angle from the corner
    d = cam.rays([0.5, 0.5]).directions
    assert math.isclose(d[0] / d[2], (0.5 - 32) / 50, rel_tol=1e-12)
