"""The package's hand-written declarations (python/sewerrt/_cdef.py) against
the real header: a C program compiled against include/sewerrt/sewerrt.h
prints each declared struct's size, alignment and field offsets, each
declared enumerator and #define; they must be what cffi makes of _cdef.py.
The declared functions are compiled after the header, where C refuses a
prototype that differs from the header's."""
import os
import re
import subprocess

import pytest

from sewerrt import _cdef
from sewerrt._lib import ffi, lib


def declared():
    structs = re.findall(r"^struct (\w+) \{", _cdef.TYPES, re.M)
    enums = re.findall(r"^enum (\w+) \{", _cdef.TYPES, re.M)
    defines = re.findall(r"^#define (\w+) ", _cdef.TYPES, re.M)
    return structs, enums, defines


def expected():
    """name -> value, as cffi laid out _cdef.py."""
    structs, enums, defines = declared()
    want = {}
    for s in structs:
        t = ffi.typeof("struct " + s)
        want["sizeof " + s] = ffi.sizeof(t)
        want["alignof " + s] = ffi.alignof(t)
        for name, field in t.fields:
            want["offsetof %s.%s" % (s, name)] = field.offset
            want["sizeof %s.%s" % (s, name)] = ffi.sizeof(field.type)
    for e in enums:
        t = ffi.typeof("enum " + e)
        want["sizeof enum " + e] = ffi.sizeof(t)
        for name, value in t.relements.items():
            want["enum " + name] = value
    for d in defines:
        want["define " + d] = getattr(lib, d)
    return want


def c_program():
    structs, enums, defines = declared()
    lines = ["#include <stdio.h>", "#include <stddef.h>", "#include <sewerrt/sewerrt.h>",
             _cdef.FUNCTIONS, "int main(void)", "{"]
    for s in structs:
        lines.append('printf("sizeof %s %%zu\\n", sizeof(struct %s));' % (s, s))
        lines.append('printf("alignof %s %%zu\\n", _Alignof(struct %s));' % (s, s))
        for name, _ in ffi.typeof("struct " + s).fields:
            lines.append('printf("offsetof %s.%s %%zu\\n", offsetof(struct %s, %s));'
                         % (s, name, s, name))
            lines.append('printf("sizeof %s.%s %%zu\\n", sizeof(((struct %s *)0)->%s));'
                         % (s, name, s, name))
    for e in enums:
        lines.append('printf("sizeof enum %s %%zu\\n", sizeof(enum %s));' % (e, e))
        for name in ffi.typeof("enum " + e).relements:
            lines.append('printf("enum %s %%lld\\n", (long long)%s);' % (name, name))
    for d in defines:
        lines.append('printf("define %s %%lld\\n", (long long)(%s));' % (d, d))
    lines.append('printf("work_limit %.17g\\n", (double)SRT_WORK_LIMIT);')
    lines += ["return 0;", "}"]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def header_values(tmp_path_factory, root):
    d = tmp_path_factory.mktemp("cdef")
    src, exe = d / "layout.c", d / "layout"
    src.write_text(c_program())
    # -Werror: a prototype of _cdef.FUNCTIONS that is not the header's
    # ("conflicting types") or an implicit conversion must fail the test
    cc = subprocess.run([os.environ.get("CC", "cc"), "-std=c11", "-Wall", "-Werror",
                         "-I" + os.path.join(str(root), "include"), str(src), "-o", str(exe)],
                        capture_output=True, text=True)
    assert cc.returncode == 0, cc.stderr
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    values = {}
    for line in out.splitlines():
        key, _, value = line.rpartition(" ")
        values[key] = float(value) if key == "work_limit" else int(value)
    return values


def test_every_declared_struct_has_the_header_s_size_alignment_and_offsets(header_values):
    want = expected()
    structs, _, _ = declared()
    # the structs the package passes to the library, at least
    for s in ("srt_error", "srt_vec3", "srt_color", "srt_pose", "srt_camera_desc",
              "srt_camera_param", "srt_render_settings", "srt_progress", "srt_output",
              "srt_render_stats", "srt_work_estimate", "srt_dataset_settings",
              "srt_dataset_progress", "srt_dataset_stats"):
        assert s in structs
    layout = {k: v for k, v in want.items() if not k.startswith(("enum ", "define "))}
    assert len(layout) > 200
    wrong = {k: (v, header_values[k]) for k, v in layout.items() if header_values[k] != v}
    assert wrong == {}


def test_every_declared_enumerator_and_define_has_the_header_s_value(header_values):
    want = expected()
    values = {k: v for k, v in want.items() if k.startswith(("enum ", "define "))}
    assert values["enum SRT_ERR_STATE"] == 5 and values["define SRT_AOV_ALL"] == 31
    wrong = {k: (v, header_values[k]) for k, v in values.items() if header_values[k] != v}
    assert wrong == {}
    assert header_values["work_limit"] == _cdef.SRT_WORK_LIMIT


def test_every_declared_function_is_exported_by_the_library():
    names = re.findall(r"\b(srt_\w+)\(", _cdef.FUNCTIONS)
    assert len(names) > 60
    missing = []
    for name in names:
        try:
            getattr(lib, name)
        except AttributeError:
            missing.append(name)
    assert missing == []
