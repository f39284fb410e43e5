"""Camera models from the library's registry, and cameras made from them."""
import collections
import numbers

import numpy as np

from ._lib import Error, Owned, ffi, lib, new_error, text

_TYPES = {0: "number", 1: "choice", 2: "list"}


class Param(collections.namedtuple(
        "Param", "key group type default default_doc min max min_open max_open zero_default "
        "choices max_count optional doc")):
    """One parameter of a camera model, as the registry describes it.

    - ``key``: the keyword that sets it (``fx``, ``law``, ``distortion``'s ``k1``)
    - ``group``: the keyword setting it with its group's other members in
      table order (``intrinsics=(fx, fy, cx, cy)``), or None
    - ``type``: "number", "choice" (a name of ``choices``) or "list" (up
      to ``max_count`` numbers)
    - ``default``: a fresh camera's value (a choice's name; a list's: ());
      ``default_doc`` says what it means ("0: from fov")
    - ``min``, ``max``, ``min_open``, ``max_open``: the values allowed
      (each element of a list)
    - ``zero_default``: 0 stands for a default the model derives, so 0
      may not be given: leave the key out instead
    - ``optional``: may be left off the end of its group's list
    - ``doc``: one line, with the unit
    """

    @property
    def range(self):
        """(min, max) of the values allowed."""
        return (self.min, self.max)


class Model(collections.namedtuple("Model", "kind name title doc aliases params exclusive")):
    """A camera model: its ``name`` (the canonical one, "kannala_brandt"),
    ``title``, one-line ``doc``, other names (``aliases``), its ``params``
    (a tuple of Param) and the pairs of keys it does not take together
    (``exclusive``, e.g. the pinhole's ("fov", "intrinsics"))."""

    def __repr__(self):
        return "sewerrt.Model(%r: %s)" % (self.name, ", ".join(self.keywords) or "no parameters")

    def param(self, key):
        """The Param of key (a member key or "group.key"), or None."""
        p = lib.srt_camera_model_find_param(self.kind, key.encode())
        return _param(p) if p != ffi.NULL else None

    @property
    def keywords(self):
        """The keywords Camera() takes for this model: groups by their
        group name, the others by key, in table order."""
        seen = []
        for p in self.params:
            name = p.group or p.key
            if name not in seen:
                seen.append(name)
        return tuple(seen)


def _strings(p):
    """A NULL-terminated array of C strings as a tuple."""
    out = []
    while p != ffi.NULL and p[len(out)] != ffi.NULL:
        out.append(text(p[len(out)]))
    return tuple(out)


def _param(p):
    kind = _TYPES[p.type]
    choices = tuple(text(p.choices[i]) for i in range(p.nchoices)) if kind == "choice" else ()
    default = getattr(p, "def")
    if kind == "choice":
        default = choices[int(default)]
    elif kind == "list":
        default = ()
    return Param(key=text(p.key), group=text(p.group) or None, type=kind, default=default,
                 default_doc=text(p.def_doc), min=p.min, max=p.max, min_open=bool(p.min_open),
                 max_open=bool(p.max_open), zero_default=bool(p.zero_default),
                 choices=choices, max_count=p.max_count, optional=bool(p.optional),
                 doc=text(p.doc))


def _model(kind):
    params = tuple(_param(lib.srt_camera_model_param(kind, i))
                   for i in range(lib.srt_camera_model_param_count(kind)))
    exclusive = []
    a, b = ffi.new("const char **"), ffi.new("const char **")
    while lib.srt_camera_model_exclusive(kind, len(exclusive), a, b):
        exclusive.append((text(a[0]), text(b[0])))
    return Model(kind=kind, name=text(lib.srt_camera_model_name(kind)),
                 title=text(lib.srt_camera_model_title(kind)),
                 doc=text(lib.srt_camera_model_doc(kind)),
                 aliases=_strings(lib.srt_camera_model_aliases(kind)), params=params,
                 exclusive=tuple(exclusive))


def _read_models():
    out, kind = [], 0
    while lib.srt_camera_model_name(kind) != ffi.NULL:
        out.append(_model(kind))
        kind += 1
    return tuple(out)


_MODELS = _read_models()


def models():
    """Every camera model of the library's registry, in its order (a list
    of Model): names, titles, docs and parameters with their keys, groups,
    defaults and ranges.

    >>> [m.name for m in sewerrt.models()][:3]
    ['plain', 'pinhole', 'fisheye']
    """
    return list(_MODELS)


def model(name):
    """The Model a name or alias means ("kb4", "fisheye180"; '-' and '_'
    alike); Error naming the known models when none does."""
    return _lookup(name)


def _lookup(name):
    if isinstance(name, Model):
        return name
    kind = ffi.new("enum srt_camera_kind *")
    if not isinstance(name, str) or not lib.srt_camera_model_find(name.encode(), kind):
        raise Error("camera: unknown camera model %r (the models: %s)"
                    % (name, ", ".join(m.name for m in _MODELS)), field="type")
    return _MODELS[kind[0]]


Projection = collections.namedtuple("Projection", "pixels mask")
Projection.__doc__ = """What Camera.project returns: ``pixels`` (..., 2) in
sewerrt's image coordinates, NaN where the camera does not see the point,
and ``mask`` (...) bool, True where it does."""

Rays = collections.namedtuple("Rays", "origins directions mask")
Rays.__doc__ = """What Camera.rays returns: ``origins`` and unit
``directions`` (..., 3) in the world, NaN where the camera gives no ray, and
``mask`` (...) bool, True where it gives one."""


def _vec3(v, what):
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError("%s: a 3-vector, got %r" % (what, v))
    return {"x": float(a[0]), "y": float(a[1]), "z": float(a[2])}


def _pose_struct(matrix):
    """A 4 x 4 world_from_camera as struct srt_pose (checked by the library)."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise ValueError("pose: a 4 x 4 matrix, got shape %s" % (m.shape,))
    rows = ffi.new("double[16]", [float(x) for x in m.ravel()])
    pose, err = ffi.new("struct srt_pose *"), new_error()
    if not lib.srt_pose_from_matrix(rows, pose, err):
        raise Error._from_c(err)
    return pose[0]


def _pose_matrix(pose):
    m = ffi.new("double[4][4]")
    lib.srt_pose_matrix(pose, m)
    return np.array([[m[i][j] for j in range(4)] for i in range(4)])


def _fail_key(model_, key, err=None):
    listed = []
    for name in model_.keywords:
        members = [p.key for p in model_.params if p.group == name]
        listed.append("%s (%s)" % (name, ", ".join(members)) if members else name)
    message = ("camera: %s: is not a parameter of the %s camera" % (key, model_.name)
               if err is None else text(err.message))
    raise Error("%s (its parameters: %s)" % (message, ", ".join(listed) or "none"),
                field=key, detail="is not a parameter of the %s camera" % model_.name)


def _numbers(value, key):
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise Error("camera: %s: takes numbers, got %r" % (key, value), field=key) from None
    if a.ndim != 1:
        raise Error("camera: %s: takes a list of numbers, got %r" % (key, value), field=key)
    return [float(x) for x in a]


def _set(desc, model_, p, value, given):
    """Sets one parameter p of desc to value (a number, a choice's name or
    a list); adds its key to given unless it asks for the default."""
    err = new_error()
    key = p.key.encode()
    if p.type == "choice" and isinstance(value, str):
        ok = lib.srt_camera_desc_set_choice(desc, key, value.encode(), err)
    elif p.type == "list":
        v = _numbers(value, p.key)
        ok = lib.srt_camera_desc_set(desc, key, ffi.new("double[]", v or [0.0]), len(v), err)
    else:
        if not isinstance(value, numbers.Real) and not (
                isinstance(value, np.ndarray) and value.shape == ()):
            raise Error("camera: %s: takes %s, got %r"
                        % (p.key, "a number" if p.type == "number"
                           else "one of " + ", ".join(p.choices), value), field=p.key)
        v = ffi.new("double *", float(value))
        cp = lib.srt_camera_model_find_param(model_.kind, key)
        ok = (lib.srt_camera_param_check_explicit(cp, v[0], err) and
              lib.srt_camera_desc_set(desc, key, v, 1, err))
    if not ok:
        raise Error._from_c(err)
    given.append(p.key)


def _apply(desc, model_, params, reset_partners):
    """Sets the keyword parameters on desc: a group by its name (a list in
    table order, optional members may be left off the end, or a dict by
    member key) or any parameter by its key. reset_partners: a key given
    puts the other of an exclusive pair back to its default (replace())."""
    given = []
    for name, value in params.items():
        if value is None:  # not given: the default
            continue
        members = [p for p in model_.params if p.group == name]
        if members:
            if isinstance(value, dict):
                for k, v in value.items():
                    p = next((m for m in members if m.key == k), None)
                    if p is None:
                        _fail_key(model_, "%s.%s" % (name, k))
                    _set(desc, model_, p, v, given)
                continue
            v = _numbers(value, name)
            required = sum(not m.optional for m in members)
            if not required <= len(v) <= len(members):
                raise Error("camera: %s: takes %s numbers (%s), got %d"
                            % (name, required if required == len(members)
                               else "%d to %d" % (required, len(members)),
                               ", ".join(m.key for m in members), len(v)), field=name)
            for m, x in zip(members, v):
                # as in a scene file's group, 0 asks for a derived
                # default (intrinsics=(0, 0, cx, cy))
                if m.zero_default and x == 0:
                    _set_raw(desc, m, 0.0)
                else:
                    _set(desc, model_, m, x, given)
            for m in members[len(v):]:
                _set_raw(desc, m, 0.0)
            continue
        p = model_.param(name)
        if p is None:
            _fail_key(model_, name)
        _set(desc, model_, p, value, given)
    keys = [ffi.new("char[]", k.encode()) for k in given]
    err = new_error()
    if not lib.srt_camera_check_given(model_.kind, ffi.new("const char *[]", keys) if keys
                                      else ffi.NULL, len(keys), err):
        raise Error._from_c(err)
    if reset_partners:
        fresh = ffi.new("struct srt_camera_desc *", desc[0])
        lib.srt_camera_desc_reset(fresh, model_.kind)
        for a, b in model_.exclusive:
            for mine, other in ((a, b), (b, a)):
                if any(_stands_for(model_, k, mine) for k in given) and not any(
                        _stands_for(model_, k, other) for k in given):
                    for p in model_.params:
                        if _stands_for(model_, p.key, other):
                            _copy_param(fresh, desc, p)


def _stands_for(model_, key, name):
    """Whether key is name, or a member of the group name."""
    p = model_.param(key)
    return key == name or (p is not None and p.group == name)


def _set_raw(desc, p, x):
    lib.srt_camera_desc_set(desc, p.key.encode(), ffi.new("double *", x), 1, ffi.NULL)


def _copy_param(src, dst, p):
    v = ffi.new("double[64]")
    n = lib.srt_camera_desc_get(src, p.key.encode(), v, 64)
    lib.srt_camera_desc_set(dst, p.key.encode(), v, n, ffi.NULL)


def _place(desc, position, center, look_at, direction, up, pose):
    """Puts the placement keywords on desc; returns whether any was given."""
    if pose is not None:
        if any(v is not None for v in (position, center, look_at, direction, up)):
            raise ValueError("give pose, or position/center with look_at/direction and up, "
                             "not both")
        if not lib.srt_camera_desc_place(desc, _pose_struct(pose)):
            raise Error("camera: pose: not finite, or its rotation is zero", field="pose")
        return True
    if position is not None and center is not None:
        raise ValueError("give position or center, not both")
    if look_at is not None and direction is not None:
        raise ValueError("give look_at or direction, not both")
    if position is not None:
        desc.position = _vec3(position, "position")
        desc.anchor = lib.SRT_ANCHOR_RECTANGLE
    if center is not None:
        desc.position = _vec3(center, "center")
        desc.anchor = lib.SRT_ANCHOR_CENTER
    if look_at is not None:
        desc.look_at = _vec3(look_at, "look_at")
    if up is not None:
        desc.up = _vec3(up, "up")
    if direction is not None:
        d = _vec3(direction, "direction")
        if not lib.srt_camera_set_direction(desc, d):
            raise Error("camera: direction: must be a finite, non-zero vector",
                        field="direction")
    return any(v is not None for v in (position, center, look_at, direction, up))


class Camera(Owned):
    """A camera of any model of the registry, made for a width x height image.

    ``Camera(model, width, height, position=..., look_at=..., up=..., **params)``

    - ``model``: a name or alias of :func:`models` ("pinhole", "fisheye",
      "kb4", ...).
    - placement, either ``pose``: a 4 x 4 world_from_camera, the camera
      frame OpenCV's (x right, y down, z forward) placed at the centre of
      projection; or as a scene file places it: ``position`` (the thesis's
      P_k; a pinhole's projection rectangle, its pinhole
      ``pinhole_distance`` ahead) or ``center`` (the centre of
      projection), ``look_at`` or ``direction``, and ``up``, with the scene
      file's defaults (position (0, 0, 10), look_at the origin, up
      (0, 1, 0)). With none of them the pose is the identity: the camera
      at the origin looking along +z, y down, as OpenCV's.
    - ``**params``: the model's parameters by their registry keys: numbers
      (``fov=90``), choices by name (``law="equidistant"``), lists
      (``poly=[...]``), and groups by the group's name in table order or as
      a dict (``intrinsics=(fx, fy, cx, cy)``, ``distortion=(k1, k2, p1,
      p2)``, ``intrinsics={"fx": 500}``) or member by member (``fx=500``).
      An unknown key raises Error naming it, the model and its keys; 0 for
      a parameter whose 0 means a derived default is refused (leave it
      out), as in a scene file; one given as None is left at its default.

    Image coordinates are sewerrt's: continuous, (0, 0) the top-left
    corner of the image, x right, y down; pixel (i, j) covers [i, i+1) x
    [j, j+1), its centre at (i + 0.5, j + 0.5). OpenCV puts pixel centres
    at integers: opencv = sewerrt - 0.5 (and its cx = sewerrt's cx - 0.5).

    The camera holds a C object: ``close()`` it, or use ``with``; it is
    also released when collected.
    """

    _closed = "the camera is closed"

    def __init__(self, model, width, height, *, position=None, center=None, look_at=None,
                 direction=None, up=None, pose=None, **params):
        m = _lookup(model)
        desc = ffi.new("struct srt_camera_desc *")
        desc.kind = m.kind
        desc.position = {"x": 0, "y": 0, "z": 10}
        desc.up = {"x": 0, "y": 1, "z": 0}
        lib.srt_camera_desc_reset(desc, m.kind)
        if not _place(desc, position, center, look_at, direction, up, pose):
            lib.srt_camera_desc_place(desc, lib.srt_pose_identity())
        _apply(desc, m, params, reset_partners=False)
        self._make(desc, width, height)

    @classmethod
    def _from_desc(cls, desc, width, height):
        cam = cls.__new__(cls)
        cam._make(ffi.new("struct srt_camera_desc *", desc), width, height)
        return cam

    def _make(self, desc, width, height):
        for name, v in (("width", width), ("height", height)):
            if not isinstance(v, numbers.Integral) or isinstance(v, bool):
                raise TypeError("%s: an integer, got %r" % (name, v))
        err = new_error()
        ptr = lib.srt_camera_create(desc, int(width), int(height), err)
        if ptr == ffi.NULL:
            raise Error._from_c(err)
        self._desc = desc
        self._ptr = ffi.gc(ptr, lib.srt_camera_destroy)
        self._model = _MODELS[desc.kind]

    @property
    def model(self):
        """The model's canonical name ("kannala_brandt")."""
        return self._model.name

    @property
    def width(self):
        return lib.srt_camera_width(self._handle())

    @property
    def height(self):
        return lib.srt_camera_height(self._handle())

    @property
    def params(self):
        """The model's parameters as set, by key: numbers, choices by name,
        lists as tuples. 0 where it stands for a derived default (fx 0:
        from the field of view); the camera file (write_json) holds the
        derived values."""
        out = {}
        v = ffi.new("double[64]")
        for p in self._model.params:
            n = lib.srt_camera_desc_get(self._desc, p.key.encode(), v, 64)
            if p.type == "list":
                out[p.key] = tuple(v[i] for i in range(min(n, 64)))
            elif p.type == "choice":
                out[p.key] = p.choices[int(v[0])]
            else:
                out[p.key] = v[0]
        return out

    @property
    def pose(self):
        """world_from_camera, 4 x 4 (NumPy): the camera frame (x right, y
        down, z forward, OpenCV's) at the centre of projection, in the world
        (srt_camera_pose; the plain camera's: the centre of its
        rectangle)."""
        return _pose_matrix(lib.srt_camera_pose(self._handle()))

    @property
    def center(self):
        """The centre of projection in the world: pose[:3, 3]."""
        return self.pose[:3, 3]

    def replace(self, *, model=None, width=None, height=None, position=None, center=None,
                look_at=None, direction=None, up=None, pose=None, **params):
        """A new camera like this one with the given changes: another size,
        placement (as Camera() takes it, pose or position/center, look_at
        or direction, up), model (its parameters start from their defaults,
        the placement stays) or parameters. A parameter given replaces the
        other of a pair the model does not take together (fov for the
        pinhole's intrinsics)."""
        desc = ffi.new("struct srt_camera_desc *", self._desc[0])
        m = self._model
        if model is not None:
            m = _lookup(model)
            if m.kind != desc.kind:
                lib.srt_camera_desc_reset(desc, m.kind)
        _place(desc, position, center, look_at, direction, up, pose)
        _apply(desc, m, params, reset_partners=True)
        cam = Camera.__new__(Camera)
        cam._make(desc, self.width if width is None else width,
                  self.height if height is None else height)
        return cam

    def __repr__(self):
        if self._ptr is None:
            return "<sewerrt.Camera %s, closed>" % self.model
        fresh = {p.key: p.default for p in self._model.params}
        changed = ", ".join("%s=%r" % (k, v) for k, v in self.params.items()
                            if v != fresh.get(k))
        return "sewerrt.Camera(%r, %d, %d%s)" % (self.model, self.width, self.height,
                                                 ", " + changed if changed else "")

    def project(self, points):
        """Where world points appear: points (..., 3) -> Projection(pixels
        (..., 2), mask (...)), in one call to srt_camera_project_points.

        A point the camera does not see (behind it, outside its valid field
        or its image [0, W] x [0, H]) has mask False and NaN pixels. A thin
        lens projects through its centre.
        """
        pts = _array(points, 3, "points")
        shape = pts.shape[:-1]
        pixels = np.empty(shape + (2,))
        mask = np.empty(shape, dtype=np.uint8)
        n = mask.size
        if n:
            lib.srt_camera_project_points(self._handle(), n, _in(pts), _out(pixels),
                                          _out(mask, "uint8_t[]"))
        return Projection(pixels, mask.astype(bool))

    def rays(self, pixels):
        """The ray through each image point: pixels (..., 2) in sewerrt's
        image coordinates -> Rays(origins (..., 3), directions (..., 3) of
        unit length, mask (...)), in one call to srt_camera_rays. Where the
        model gives no ray (outside a fisheye's image circle) mask is False
        and origins and directions are NaN. A thin lens gives the ray
        through its centre."""
        px = _array(pixels, 2, "pixels")
        shape = px.shape[:-1]
        origins = np.empty(shape + (3,))
        directions = np.empty(shape + (3,))
        mask = np.empty(shape, dtype=np.uint8)
        n = mask.size
        if n:
            lib.srt_camera_rays(self._handle(), n, _in(px), _out(origins), _out(directions),
                                _out(mask, "uint8_t[]"))
        return Rays(origins, directions, mask.astype(bool))

    def unproject(self, pixels, distance):
        """The world points at distance along the ray through each pixel:
        origin + distance * direction, (..., 3), NaN where there is no ray.
        distance broadcasts against pixels[..., 0]; a render's "distance"
        pass at the pixel centres gives back its "position" pass."""
        r = self.rays(pixels)
        d = np.asarray(distance, dtype=np.float64)[..., None]
        return r.origins + d * r.directions

    def pixel_centers(self):
        """The centre of every pixel, (height, width, 2): [j, i] is
        (i + 0.5, j + 0.5)."""
        x = np.arange(self.width) + 0.5
        y = np.arange(self.height) + 0.5
        return np.stack(np.meshgrid(x, y), axis=-1)

    def write_json(self, path):
        """Writes the camera file (srt_camera_write_json): every intrinsic
        and extrinsic in the conventions of its model's origin (OpenCV's for
        its models; docs/cameras.md)."""
        err = new_error()
        if not lib.srt_camera_write_json(self._handle(), _path(path), err):
            raise Error._from_c(err)


def _array(a, last, what):
    out = np.ascontiguousarray(a, dtype=np.float64)
    if out.ndim < 1 or out.shape[-1] != last:
        raise ValueError("%s: an array of shape (..., %d), got shape %s"
                         % (what, last, out.shape))
    return out


def _in(a):
    return ffi.from_buffer("double[]", a)


def _out(a, ctype="double[]"):
    return ffi.from_buffer(ctype, a, require_writable=True)


def _path(path):
    import os
    return os.fsencode(path)
