"""Trajectories and datasets: a thin layer over srt_trajectory_* and
srt_dataset_write (docs/datasets.md gives the folder it writes)."""
import collections
import os

from ._lib import Error, Owned, ffi, lib, new_error, text
from .camera import _pose_matrix, _vec3

Pose = collections.namedtuple("Pose", "seconds stamp world_from_body")
Pose.__doc__ = """One pose of a trajectory: its time in seconds, its
timestamp as the file wrote it, and world_from_body (4 x 4)."""

DatasetStats = collections.namedtuple(
    "DatasetStats", "frames cameras images images_rendered images_kept exports rays seconds "
    "render_seconds write_seconds")
DatasetStats.__doc__ = """What srt_dataset_write did: frames x cameras =
images, how many it rendered and how many a resume found complete, the
export formats written (names), rays traced and the times in seconds (the
whole run, inside srt_render, encoding and writing)."""

_FILES = {"png": "SRT_DATASET_PNG", "exr": "SRT_DATASET_EXR",
          "depth16": "SRT_DATASET_DEPTH16", "mask": "SRT_DATASET_MASK"}


class Trajectory(Owned):
    """A sequence of timed body poses (world_from_body): read from a TUM or
    EuRoC file with ``Trajectory.load``, or made by ``Trajectory.orbit`` or
    ``Trajectory.line``. ``len(t)`` poses; ``t[i]`` is a Pose."""

    _closed = "the trajectory is closed"

    def __init__(self, ptr):
        self._ptr = ffi.gc(ptr, lib.srt_trajectory_destroy)

    @staticmethod
    def _made(ptr, err):
        if ptr == ffi.NULL:
            raise Error._from_c(err)
        return Trajectory(ptr)

    @classmethod
    def load(cls, path, normalise=False):
        """Reads TUM ("timestamp tx ty tz qx qy qz qw") or EuRoC CSV poses;
        a malformed line raises Error with the file and line. normalise:
        quaternions off unit length by more than 1e-6 are normalised
        rather than refused."""
        err = new_error()
        return cls._made(lib.srt_trajectory_load(
            os.fsencode(path), lib.SRT_TRAJECTORY_NORMALISE if normalise else 0, err), err)

    @classmethod
    def orbit(cls, center, radius, height, n, fps=30.0, up=(0, 1, 0)):
        """n poses on a circle of radius about center, height above it
        along up, each looking at center, 1/fps seconds apart."""
        err = new_error()
        return cls._made(lib.srt_trajectory_orbit(_vec3(center, "center"), radius, height,
                                                  _vec3(up, "up"), n, fps, err), err)

    @classmethod
    def line(cls, a, b, n, fps=30.0, up=(0, 1, 0)):
        """n poses from a to b (both included), looking along b - a."""
        err = new_error()
        return cls._made(lib.srt_trajectory_line(_vec3(a, "a"), _vec3(b, "b"), _vec3(up, "up"),
                                                 n, fps, err), err)

    def __len__(self):
        return lib.srt_trajectory_count(self._handle())

    def __getitem__(self, i):
        if not isinstance(i, int):
            raise TypeError("trajectory index: an int")
        if i < 0:
            i += len(self)
        seconds, stamp = ffi.new("double *"), ffi.new("const char **")
        pose = ffi.new("struct srt_pose *")
        if not 0 <= i or not lib.srt_trajectory_pose(self._handle(), i, seconds, stamp, pose):
            raise IndexError("trajectory index out of range")
        return Pose(seconds[0], text(stamp[0]), _pose_matrix(pose[0]))


def export_names():
    """The calibration and pose formats a dataset can export."""
    out, k = [], 0
    while lib.srt_export_name(k) != ffi.NULL:
        out.append(text(lib.srt_export_name(k)))
        k += 1
    return out


def _exports(exports):
    if exports == "auto":
        return lib.SRT_DATASET_EXPORTS_AUTO
    mask = 0
    for name in exports or ():
        f = ffi.new("enum srt_export_format *")
        if not lib.srt_export_find(name.encode(), f):
            raise Error("dataset: unknown export %r (the formats: %s)"
                        % (name, ", ".join(export_names())), field="exports")
        mask |= 1 << f[0]
    return mask


def write(scene, st, dirname, trajectory, files, exports, overwrite, resume, half, depth_scale,
          source, state, progress_callback, run):
    """srt_dataset_write with the Python values (Scene.dataset calls it)."""
    flags = 0
    for name in files:
        if name not in _FILES:
            raise ValueError("files: any of %s, got %r" % (", ".join(_FILES), name))
        flags |= getattr(lib, _FILES[name])
    if not flags:
        raise ValueError("files: at least one of %s" % ", ".join(_FILES))
    keep = [ffi.new("char[]", os.fsencode(dirname))]
    if source is not None:
        keep.append(ffi.new("char[]", source.encode()))
    handle = ffi.new_handle(state)
    ds = ffi.new("struct srt_dataset_settings *", {
        "dir": keep[0], "files": flags, "exports": _exports(exports),
        "flags": (lib.SRT_DATASET_OVERWRITE if overwrite else 0) |
                 (lib.SRT_DATASET_RESUME if resume else 0) |
                 (lib.SRT_DATASET_HALF if half else 0),
        "depth_scale": depth_scale or 0, "source": keep[1] if source is not None else ffi.NULL,
        "progress": progress_callback, "progress_ctx": handle})
    stats, err = ffi.new("struct srt_dataset_stats *"), new_error()
    traj = trajectory._handle() if trajectory is not None else ffi.NULL
    ok = run(lambda: lib.srt_dataset_write(scene, traj, st, ds, stats, err))
    s = stats[0]
    names = [n for k, n in enumerate(export_names()) if s.exports & (1 << k)]
    return ok, err, DatasetStats(s.frames, s.cameras, s.images, s.images_rendered,
                                 s.images_kept, tuple(names), s.rays, s.seconds,
                                 s.render_seconds, s.write_seconds)
