"""The shared library, loaded once, and the errors it reports."""
import os

import cffi

from . import _cdef

ffi = cffi.FFI()
ffi.cdef(_cdef.TYPES)
ffi.cdef(_cdef.FUNCTIONS)

SONAME = "libsewerrt.so.0"


def _candidates():
    """Where the library is looked for, in order, as (path, why) pairs."""
    env = os.environ.get("SEWERRT_LIBRARY")
    if env:
        # asked for by name: no fallback, so a wrong path is an error
        return [(env, "SEWERRT_LIBRARY")]
    here = os.path.dirname(os.path.abspath(__file__))
    found = []
    # run from the repository: python/sewerrt/ beside build/
    repo_build = os.path.join(here, os.pardir, os.pardir, "build", SONAME)
    if os.path.exists(repo_build):
        found.append((os.path.normpath(repo_build), "the repository's build tree"))
    # installed by make install: PREFIX/lib/python3.X/dist-packages/sewerrt/ (or /usr/lib/python3/dist-packages)
    # beside PREFIX/lib/libsewerrt.so.0, whatever PREFIX was
    prefix_lib = os.path.join(here, os.pardir, os.pardir, os.pardir, SONAME)
    if os.path.exists(prefix_lib):
        found.append((os.path.normpath(prefix_lib), "the installation's lib folder"))
    found.append((SONAME, "the system's library path"))
    return found


def _load():
    tried = []
    for path, why in _candidates():
        try:
            return ffi.dlopen(path), path
        except OSError as e:
            tried.append("%s (%s): %s" % (path, why, e))
    raise ImportError("sewerrt: cannot load the shared library; tried " + "; ".join(tried) +
                      ". Build it (make) and set SEWERRT_LIBRARY to build/" + SONAME +
                      ", or install it (make install).")


lib, library_path = _load()


def text(p):
    """A C string as str ('' for NULL)."""
    return ffi.string(p).decode("utf-8", "replace") if p != ffi.NULL else ""


class Error(Exception):
    """A failure the library reported, with its message and the place it names.

    Attributes (each as struct srt_error holds it; '' or 0 where the
    library does not know it):

    - ``message``: the whole message, "file:line:col: path: what is wrong"
    - ``code``: the status's name from srt_status_name ("parse error",
      "invalid value", "i/o error", "out of memory", "invalid state")
    - ``detail``: the message without the place ("must be in [0, 360], got 400")
    - ``file``, ``line``, ``column``: where in a scene file (1-based)
    - ``path``: the JSON path ("camera.intrinsics.fx")
    - ``field``: the parameter or field at fault ("fov", "fx")
    """

    def __init__(self, message, code="invalid value", detail=None, file="", line=0, column=0,
                 path="", field=""):
        super().__init__(message)
        self.message = message
        self.code = code
        self.detail = message if detail is None else detail
        self.file = file
        self.line = line
        self.column = column
        self.path = path
        self.field = field

    @classmethod
    def _from_c(cls, err):
        return cls(text(err.message), code=text(lib.srt_status_name(err.code)),
                   detail=text(lib.srt_error_detail(err)), file=text(err.file),
                   line=err.line, column=err.column, path=text(err.path),
                   field=text(err.field))


class Cancelled(Error):
    """The render (or dataset) was stopped: the progress callable returned
    False, or the user interrupted it."""


class Owned:
    """A C object held in ``_ptr`` (made with ``ffi.gc``): released by
    ``close()``, at the end of a ``with`` block, or when collected. A
    subclass names itself in ``_closed`` and may check, in ``_release``,
    that it can go."""

    _closed = "the object is closed"
    _ptr = None

    def _handle(self):
        if self._ptr is None:
            raise ValueError(self._closed)
        return self._ptr

    def _release(self):
        pass

    def close(self):
        """Releases the C object now (it is released when collected too)."""
        if self._ptr is not None:
            self._release()
            ffi.release(self._ptr)
            self._ptr = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def new_error():
    return ffi.new("struct srt_error *")


def fail(err):
    """Raises the library's error err."""
    raise Error._from_c(err)
