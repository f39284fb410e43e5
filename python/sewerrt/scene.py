"""Scenes, their render settings, and renders to NumPy arrays."""
import collections
import os
import signal
import threading

import numpy as np

from . import _cdef
from ._lib import Cancelled, Error, Owned, ffi, lib, new_error
from .camera import Camera

# name: (struct srt_render_settings field, how to read and write it)
_SETTINGS = {
    "width": ("width", "int"),
    "height": ("height", "int"),
    "depth": ("max_depth", "int"),
    "background": ("background", "color"),
    "ambient": ("ambient", "color"),
    "bounding_spheres": ("bounding_spheres", "bool"),
    "threads": ("threads", "int"),
    "min_weight": ("min_weight", "float"),
    "samples": ("samples", "int"),
    "filter": ("filter", ("box", "tent")),
    "seed": ("seed", "int"),
    "adaptive": ("adaptive", "float"),
    "accel": ("accel", ("bvh", "linear")),
}


def _get(st, name):
    field, how = _SETTINGS[name]
    v = getattr(st, field)
    if how == "color":
        return (v.r, v.g, v.b)
    if how == "bool":
        return bool(v)
    if isinstance(how, tuple):
        return how[v]
    return v


def _put(st, name, value):
    if name not in _SETTINGS:
        raise AttributeError("render settings have no %r (they have: %s)"
                             % (name, ", ".join(_SETTINGS)))
    field, how = _SETTINGS[name]
    if how == "color":
        c = [float(x) for x in value]
        if len(c) != 3:
            raise ValueError("%s: a colour (r, g, b), got %r" % (name, value))
        value = {"r": c[0], "g": c[1], "b": c[2]}
    elif isinstance(how, tuple):
        if value not in how:
            raise ValueError("%s: one of %s, got %r" % (name, ", ".join(how), value))
        value = how.index(value)
    elif how == "int":
        if isinstance(value, bool) or int(value) != value:
            raise TypeError("%s: an integer, got %r" % (name, value))
        value = int(value)
        if name == "seed" and value < 0:
            raise ValueError("seed: >= 0, got %d" % value)
    elif how == "float":
        value = float(value)
    else:
        value = bool(value)
    try:
        setattr(st, field, value)
    except OverflowError:
        raise ValueError("%s: out of range, got %r" % (name, value)) from None


class RenderSettings:
    """A scene's render settings, read and written through to the scene:
    ``scene.settings.width = 320`` changes the scene's. The library checks
    the values when rendering (an Error names the field).

    width, height (pixels), depth (recursion limit; 0: primary rays only),
    background and ambient (linear RGB), bounding_spheres, threads (0: one
    per core), min_weight, samples (a pixel; 0 or 1: the centre), filter
    ("box", "tent"), seed, adaptive (> 0: the thesis's adaptive
    subsampling with this threshold), accel ("bvh", "linear").
    docs/scene-format.md ("render") gives each.
    """

    __slots__ = ("_scene",)

    def __init__(self, scene):
        object.__setattr__(self, "_scene", scene)

    def __getattr__(self, name):
        if name not in _SETTINGS:
            raise AttributeError("render settings have no %r (they have: %s)"
                                 % (name, ", ".join(_SETTINGS)))
        return _get(lib.srt_scene_settings(self._scene._handle()), name)

    def __setattr__(self, name, value):
        self.update(**{name: value})

    def update(self, **values):
        """Sets several at once (all or none)."""
        scene = self._scene._handle()
        st = ffi.new("struct srt_render_settings *", lib.srt_scene_settings(scene))
        for name, value in values.items():
            _put(st, name, value)
        self._scene._check_idle()
        lib.srt_scene_set_settings(scene, st)

    def as_dict(self):
        st = lib.srt_scene_settings(self._scene._handle())
        return {name: _get(st, name) for name in _SETTINGS}

    def __dir__(self):
        return list(_SETTINGS) + ["update", "as_dict"]

    def __repr__(self):
        return "RenderSettings(%s)" % ", ".join("%s=%r" % kv for kv in self.as_dict().items())


# name: (output kind, AOV bit, channels)
_PASSES = {
    "rgb": ("SRT_OUTPUT_COLOR", 0),
    "mask": ("SRT_OUTPUT_MASK", 0),
    "distance": ("SRT_OUTPUT_DISTANCE", "SRT_AOV_DISTANCE"),
    "depth": ("SRT_OUTPUT_DEPTH", "SRT_AOV_DEPTH"),
    "normal": ("SRT_OUTPUT_NORMAL", "SRT_AOV_NORMAL"),
    "id": ("SRT_OUTPUT_OBJECT_ID", "SRT_AOV_OBJECT_ID"),
    "position": ("SRT_OUTPUT_POSITION", "SRT_AOV_POSITION"),
}
PASSES = tuple(_PASSES)

_OUTPUTS = dict({name: kind for name, (kind, _) in _PASSES.items()},
                camera="SRT_OUTPUT_CAMERA", depth16="SRT_OUTPUT_DEPTH16")

RenderStats = collections.namedtuple(
    "RenderStats", "primary_rays secondary_rays shadow_rays pixels_traced pixels_with_ray seconds")
RenderStats.__doc__ = """What a render traced: rays of each kind, the pixels
whose colour was traced (not interpolated by adaptive subsampling) and those
the camera gives a ray, and the wall time of srt_render in seconds."""


class Render(Owned):
    """A finished render: its planes as NumPy arrays, by attribute or key.

    - ``rgb``: (H, W, 3) float64, linear RGB
    - ``mask``: (H, W) bool, True where the camera gives a ray
    - ``distance``, ``depth``: (H, W) float64, along the ray and along the
      view axis to the first hit (+inf: no hit, NaN: no ray)
    - ``normal``, ``position``: (H, W, 3) float64, world space (no hit: 0
      and +inf, no ray: NaN)
    - ``id``: (H, W) int32, the object hit (-1: none)
    - ``picture``: (H, W, 3) uint8, the sRGB picture people see (the PNG's)

    Row 0 is the top of the image; [j, i] is the pixel whose centre is at
    image point (i + 0.5, j + 0.5). Only the passes asked for are there
    (rgb and mask always). It keeps the C image for ``write`` and
    ``preview``: ``close()`` it, or use ``with`` (the arrays stay usable).
    """

    _closed = "the render is closed (its arrays stay; write needs it open)"

    def __init__(self, img, camera, passes, stats):
        self._ptr = img
        self.camera = camera
        self.stats = stats
        w, h = lib.srt_image_width(img), lib.srt_image_height(img)
        self.width, self.height = w, h
        self._planes = {}
        err = new_error()
        for name in passes:
            kind = getattr(lib, _PASSES[name][0])
            ch = lib.srt_image_channels(kind)
            buf = np.empty((h, w, ch) if ch > 1 else (h, w))
            if not lib.srt_image_copy(img, kind, ffi.from_buffer("double[]", buf,
                                                                 require_writable=True),
                                      buf.size, err):
                raise Error._from_c(err)
            if name == "mask":
                buf = buf != 0
            elif name == "id":
                buf = buf.astype(np.int32)
            self._planes[name] = buf
        self.picture = self.preview("rgb")

    @property
    def passes(self):
        return tuple(self._planes)

    def __getitem__(self, name):
        try:
            return self._planes[name]
        except KeyError:
            raise KeyError("the render has no %r pass (it has %s; ask for it with "
                           "passes=(..., %r))" % (name, ", ".join(self._planes), name)) from None

    def __getattr__(self, name):
        if name in _PASSES:
            return self[name]
        raise AttributeError(name)

    def keys(self):
        return self._planes.keys()

    def __contains__(self, name):
        return name in self._planes

    def preview(self, name="rgb"):
        """The 8-bit RGB picture of a pass, (H, W, 3) uint8, as its PNG
        shows it (srt_image_picture): rgb sRGB-encoded, the ground truth as
        the PNG previews (docs/rendering.md, "Ground truth")."""
        kind = getattr(lib, _PASSES[name][0]) if name in _PASSES else None
        if kind is None:
            raise ValueError("preview: one of %s, got %r" % (", ".join(_PASSES), name))
        out = np.empty((self.height, self.width, 3), dtype=np.uint8)
        err = new_error()
        if not lib.srt_image_picture(self._handle(), kind,
                                     ffi.from_buffer("uint8_t[]", out, require_writable=True),
                                     out.size, err):
            raise Error._from_c(err)
        return out

    def write(self, *, half=False, depth_scale=None, force=False, **outputs):
        """Writes outputs all or nothing (srt_write_outputs): each keyword is
        a pass (rgb, mask, distance, depth, normal, id, position), "camera"
        (the camera file, .json) or "depth16" (TUM 16-bit depth PNG), its
        value a path or a list of paths; the format follows the extension
        (.png, .pfm, .exr). An .exr of rgb is the whole frame: colour, mask
        and every pass the render kept, the camera in its header.

        half: OpenEXR in 16-bit floats; depth_scale: depth16's units a
        scene unit (default 5000); force: replace read-only files.

        >>> r.write(rgb=["out.png", "out.exr"], depth="depth.pfm", camera="cam.json")
        """
        keep, structs = [], []
        for name, paths in outputs.items():
            if name not in _OUTPUTS:
                raise TypeError("write: no output %r (the outputs: %s)"
                                % (name, ", ".join(_OUTPUTS)))
            for path in [paths] if isinstance(paths, (str, bytes, os.PathLike)) else paths:
                p = ffi.new("char[]", os.fsencode(path))
                keep.append(p)
                exr = os.fsdecode(path).lower().endswith(".exr")
                structs.append({"kind": getattr(lib, _OUTPUTS[name]), "path": p,
                                "flags": lib.SRT_OUTPUT_HALF if half and exr else 0,
                                "depth_scale": (depth_scale or 0) if name == "depth16" else 0})
        if not structs:
            raise TypeError("write: no output given")
        arr = ffi.new("struct srt_output[]", structs)
        err = new_error()
        # the camera is needed for its file alone
        cam = self.camera._handle() if "camera" in outputs else ffi.NULL
        if not lib.srt_write_outputs_flags(self._handle(), cam, arr,
                                           len(structs), lib.SRT_WRITE_FORCE if force else 0,
                                           err):
            raise Error._from_c(err)

    def __repr__(self):
        return "<sewerrt.Render %dx%d %s, %.3f s>" % (self.width, self.height,
                                                    "+".join(self._planes), self.stats.seconds)


class _Progress:
    """What the progress callback sees of a render (through a handle)."""

    def __init__(self, report):
        self.report = report
        self.stop = False        # asked to stop: by report, an exception or Ctrl-C
        self.by_report = False
        self.exception = None

    def tile(self, share, rays, seconds):
        if self.stop:
            return False
        if self.report is None:
            return True
        try:
            go_on = self.report(share, rays, seconds)
        except BaseException as e:  # raised again by render
            self.exception = e
            self.stop = True
            return False
        if go_on is False:
            self.by_report = True
            self.stop = True
            return False
        return True


@ffi.callback("bool(void *, const struct srt_progress *)")
def _render_progress(ctx, p):
    state = ffi.from_handle(ctx)
    return state.tile(p.tiles_done / p.tiles if p.tiles else 1.0, p.rays, p.seconds)


@ffi.callback("bool(void *, const struct srt_dataset_progress *)")
def _dataset_progress(ctx, p):
    state = ffi.from_handle(ctx)
    share = (p.images_done + p.image_share) / p.images if p.images else 1.0
    return state.tile(share, p.rays, p.seconds)


def _run(call, state):
    """Runs call() (a C call reporting to state) so that Ctrl-C stops it:
    on the main thread the call runs on a helper thread while the main
    thread waits, and SIGINT only asks the render to stop at its next
    tile. The helper is always waited for: a KeyboardInterrupt raised
    while it still ran would let the render's Python objects (its progress
    handle) be collected under it. The interrupt is passed on once the
    call has returned: as KeyboardInterrupt (state.exception) under
    Python's own handler, else to the handler there was."""
    if threading.current_thread() is not threading.main_thread():
        return call()
    box, done = [], threading.Event()

    def work():
        try:
            box.append(call())
        finally:
            done.set()

    interrupts = []

    def on_sigint(signum, frame):
        interrupts.append((signum, frame))
        state.stop = True

    # SIGINT ignored, or handled outside Python: left as it is
    previous = signal.getsignal(signal.SIGINT)
    ours = previous not in (None, signal.SIG_IGN)
    if ours:
        signal.signal(signal.SIGINT, on_sigint)
    try:
        # an Event, not Thread.join: after a join interrupted by Ctrl-C,
        # CPython 3.11 reports the still-running thread as finished
        threading.Thread(target=work, daemon=True, name="sewerrt render").start()
        done.wait()
    finally:
        if ours:
            signal.signal(signal.SIGINT, previous)
    if interrupts:
        if previous is signal.default_int_handler:
            state.exception = KeyboardInterrupt()
        elif callable(previous):
            previous(*interrupts[0])
        elif previous == signal.SIG_DFL:
            os.kill(os.getpid(), signal.SIGINT)
    return box[0]


def _raise_stopped(state, err):
    if state.exception is not None:
        raise state.exception
    if state.by_report:
        raise Cancelled._from_c(err)


class Scene(Owned):
    """A scene: its objects, lights, camera and render settings.

    Make one with ``Scene.load(path)``, ``Scene.from_json(text)`` or
    ``Scene.default()`` (the thesis's comparison scene). ``settings``
    holds the render settings (read and written through), ``camera()``
    and ``set_camera()`` its own camera; ``render()`` commits it when it
    needs to. The scene holds a C object: ``close()`` it, or use ``with``;
    it is also released when collected.
    """

    _closed = "the scene is closed"

    def __init__(self, ptr):
        self._ptr = ffi.gc(ptr, lib.srt_scene_destroy)
        self._committed = False
        self._renders = 0
        self._lock = threading.Lock()

    @classmethod
    def load(cls, path):
        """Reads a JSON scene file (docs/scene-format.md); Error with its
        file, line, column, JSON path and field when it is malformed."""
        err = new_error()
        ptr = lib.srt_scene_load_file(os.fsencode(path), err)
        if ptr == ffi.NULL:
            raise Error._from_c(err)
        return cls(ptr)

    @classmethod
    def from_json(cls, text, name="<string>", base_dir=None):
        """A scene from JSON text (str or bytes); name labels its messages,
        base_dir resolves relative mesh paths (default: the current folder)."""
        data = text.encode() if isinstance(text, str) else bytes(text)
        err = new_error()
        ptr = lib.srt_scene_load_json(data, len(data), name.encode(),
                                      os.fsencode(base_dir) if base_dir is not None
                                      else ffi.NULL, err)
        if ptr == ffi.NULL:
            raise Error._from_c(err)
        return cls(ptr)

    @classmethod
    def default(cls):
        """The thesis's comparison scene (figure 5.1): a board, 9 spheres in a
        3 x 3 grid, red, green, blue and white lights; scenes/thesis.json."""
        err = new_error()
        ptr = lib.srt_scene_create_default(err)
        if ptr == ffi.NULL:
            raise Error._from_c(err)
        return cls(ptr)

    def _check_idle(self):
        # the library forbids changing a scene while a render of it runs
        if self._renders:
            raise Error("scene: cannot change a scene while it renders", code="invalid state")

    def _release(self):
        self._check_idle()

    @property
    def settings(self):
        """The render settings (RenderSettings), read and written through:
        ``scene.settings.samples = 4``, ``scene.settings.update(width=64,
        height=48)``, ``scene.settings = {"depth": 2}``."""
        return RenderSettings(self)

    @settings.setter
    def settings(self, values):
        RenderSettings(self).update(**(values.as_dict() if isinstance(values, RenderSettings)
                                       else dict(values)))

    @property
    def object_count(self):
        return lib.srt_scene_object_count(self._handle())

    @property
    def light_count(self):
        return lib.srt_scene_light_count(self._handle())

    def camera(self, width=None, height=None):
        """The scene's own camera (its file's, or the default) as a Camera
        for width x height (default: the settings' size)."""
        st = lib.srt_scene_settings(self._handle())
        return Camera._from_desc(lib.srt_scene_camera(self._handle()),
                                 st.width if width is None else width,
                                 st.height if height is None else height)

    def set_camera(self, camera):
        """Makes camera the scene's own: its model, parameters and pose, and
        its size as the settings' width and height."""
        self._check_idle()
        camera._handle()
        lib.srt_scene_set_camera(self._handle(), camera._desc)
        self.settings.update(width=camera.width, height=camera.height)

    def commit(self):
        """Builds the scene's bounds and BVH (render does it when needed)."""
        self._check_idle()
        err = new_error()
        if not lib.srt_scene_commit(self._handle(), err):
            raise Error._from_c(err)
        self._committed = True

    def _settings_with(self, settings):
        """The scene's settings with those given (None: the scene's)."""
        unknown = [k for k in settings if k not in _SETTINGS]
        if unknown:
            raise TypeError("unexpected keyword argument %r (the render settings: %s)"
                            % (unknown[0], ", ".join(_SETTINGS)))
        st = ffi.new("struct srt_render_settings *", lib.srt_scene_settings(self._handle()))
        for name, value in settings.items():
            if value is not None:
                _put(st, name, value)
        return st

    def _render_settings(self, camera, passes, settings):
        st = self._settings_with(settings)
        st.width, st.height = camera.width, camera.height
        unknown = [p for p in passes if p not in _PASSES]
        if unknown or isinstance(passes, str):
            raise ValueError("passes: a sequence of %s, got %r" % (", ".join(_PASSES), passes))
        for p in passes:
            aov = _PASSES[p][1]
            if aov:
                st.aovs |= getattr(lib, aov)
        return st

    def estimate(self, camera=None, *, passes=("rgb",), **settings):
        """An upper bound on a render's work (srt_render_estimate), from the
        settings and materials alone, in microseconds: a dict of
        primary_rays, rays_per_primary, depth, branching, ray_tests."""
        camera = self.camera() if camera is None else camera
        st = self._render_settings(camera, passes, settings)
        e, err = ffi.new("struct srt_work_estimate *"), new_error()
        if not lib.srt_render_estimate(self._handle(), st, e, err):
            raise Error._from_c(err)
        return {k: getattr(e, k) for k in ("primary_rays", "rays_per_primary", "depth",
                                             "branching", "ray_tests")}

    def render(self, camera=None, *, passes=("rgb",), samples=None, depth=None, threads=None,
               progress=None, allow_long=False, **settings):
        """Renders the scene through camera (default: the scene's own,
        ``scene.camera()``), returning a Render.

        - passes: which planes to keep beside rgb and mask: any of "rgb",
          "distance", "depth", "normal", "id", "position", "mask"
        - samples, depth, threads, and any other render setting by its
          RenderSettings name (seed=, adaptive=, filter=...): for this render
          only; the image size is the camera's
        - progress: called after each 64 x 64 tile with (share done 0..1,
          rays traced, seconds); returning False stops the render, which
          then raises Cancelled. An exception it raises stops the render
          and is raised again here. Ctrl-C stops the render too
          (KeyboardInterrupt).
        - allow_long: render past the work bound the program also keeps
          (10^12 ray tests, srt_render_estimate), which is refused otherwise

        The scene is committed first when it needs to be.
        """
        camera = self.camera() if camera is None else camera
        settings.update(samples=samples, depth=depth, threads=threads)
        st = self._render_settings(camera, passes, settings)
        if not allow_long:
            e, err = ffi.new("struct srt_work_estimate *"), new_error()
            if not lib.srt_render_estimate(self._handle(), st, e, err):
                raise Error._from_c(err)
            if e.ray_tests > _cdef.SRT_WORK_LIMIT:
                raise Error("render: this render may take up to %.3g ray tests (%.3g primary "
                            "rays, up to %.3g rays a ray tree, %d levels deep), beyond the "
                            "%.0e allowed without allow_long=True"
                            % (e.ray_tests, e.primary_rays, e.rays_per_primary, e.depth,
                               _cdef.SRT_WORK_LIMIT))
        if not self._committed:
            self.commit()
        state = _Progress(progress)
        handle = ffi.new_handle(state)
        st.progress = _render_progress
        st.progress_ctx = handle
        stats, err = ffi.new("struct srt_render_stats *"), new_error()
        scene, cam = self._handle(), camera._handle()
        with self._lock:
            self._renders += 1
        try:
            img = _run(lambda: lib.srt_render(scene, cam, st, stats, err), state)
        finally:
            with self._lock:
                self._renders -= 1
        if img == ffi.NULL:
            _raise_stopped(state, err)
            raise Error._from_c(err)
        img = ffi.gc(img, lib.srt_image_destroy)
        if state.exception is not None:
            ffi.release(img)
            raise state.exception
        keep = ["rgb", "mask"] + [p for p in passes if p not in ("rgb", "mask")]
        s = stats[0]
        return Render(img, camera, keep, RenderStats(
            s.primary_rays, s.secondary_rays, s.shadow_rays, s.pixels_traced,
            s.pixels_with_ray, s.seconds))

    def dataset(self, dirname, trajectory=None, *, files=("png", "exr", "depth16"),
                exports="auto", overwrite=False, resume=False, half=False, depth_scale=None,
                source=None, progress=None, samples=None, depth=None, threads=None,
                **settings):
        """Renders every frame of trajectory (a Trajectory; None: one frame,
        the body where the scene puts it) through every camera of the
        scene's rig (its camera, when it has no rig) into the folder
        dirname (srt_dataset_write; docs/datasets.md gives the layout).

        - files: what each image writes, any of "png", "exr", "depth16", "mask"
        - exports: "auto" (every format that expresses every camera), or
          names from sewerrt.dataset.export_names() ("opencv", "colmap", ...)
        - overwrite: replace the dataset the folder holds; resume: render the
          images it is missing; half: OpenEXR colour and normals as half
          floats; depth_scale: TUM depth units a scene unit (default 5000);
          source: what the caller made it from, kept in dataset.json
        - progress, samples, depth, threads, **settings: as render() takes them
          (progress's share runs over the whole dataset)

        Returns a DatasetStats; raises Cancelled when progress returned False
        (the images finished so far stay, each complete; resume=True goes on).
        """
        from . import dataset as _dataset
        settings.update(samples=samples, depth=depth, threads=threads)
        st = self._settings_with(settings)
        if not self._committed:
            self.commit()
        state = _Progress(progress)
        with self._lock:
            self._renders += 1
        try:
            ok, err, stats = _dataset.write(
                self._handle(), st, dirname, trajectory, files, exports, overwrite, resume,
                half, depth_scale, source, state, _dataset_progress,
                lambda call: _run(call, state))
        finally:
            with self._lock:
                self._renders -= 1
        if not ok:
            _raise_stopped(state, err)
            raise Error._from_c(err)
        if state.exception is not None:
            raise state.exception
        return stats
