"""sewerrt for Python: scenes, any camera model, renders to NumPy arrays.

A thin, pure-Python package over the shared library libsewerrt.so.0,
through Debian's python3-cffi in ABI mode (``ffi.dlopen``): the
declarations it uses are in _cdef.py, nothing is compiled when it is
installed, so it needs no C compiler, no Python headers and no build step
of its own, only the library that ``make`` builds and ``make install``
installs. The hot loops stay in C: projecting or unprojecting n points is
one call (srt_camera_project_points, srt_camera_rays) and a render plane
one copy (srt_image_copy), so ABI mode's per-call cost (microseconds)
never multiplies by the number of points or pixels.

The library is looked for, in order: the path in the environment variable
SEWERRT_LIBRARY; the build tree beside the package when it runs from the
repository (python/../build/libsewerrt.so.0); the lib folder of the prefix
it is installed under (PREFIX/lib/python3/dist-packages/sewerrt ->
PREFIX/lib/libsewerrt.so.0); the system's libsewerrt.so.0.
``sewerrt.library_path`` says which was loaded.

    import sewerrt
    scene = sewerrt.Scene.load("scenes/thesis.json")
    cam = sewerrt.Camera("fisheye", 320, 240, position=(0, 1, 8), look_at=(0, 1, 0),
                         law="equidistant", fov=200)
    r = scene.render(cam, passes=("rgb", "depth"))
    r.rgb, r.depth, r.mask, r.picture          # NumPy arrays
    pixels, seen = cam.project(points)          # (..., 3) -> (..., 2), (...)

docs/python.md shows the whole API.
"""
from ._lib import Cancelled, Error, library_path
from .camera import Camera, Model, Param, Projection, Rays, model, models
from .dataset import DatasetStats, Pose, Trajectory, export_names
from .scene import PASSES, Render, RenderSettings, RenderStats, Scene

__all__ = ["Cancelled", "Camera", "DatasetStats", "Error", "Model", "PASSES", "Param", "Pose",
           "Projection", "Rays", "Render", "RenderSettings", "RenderStats", "Scene",
           "Trajectory", "export_names", "library_path", "model", "models"]
