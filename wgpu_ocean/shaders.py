"""WGSL loading: files from wgsl/, a light include step, and uniform layouts read from the WGSL.

A line ``#include "name.wgsl"`` is replaced by that file (once per module, recursively), so the
shared structs and helpers live in common.wgsl only; ``#include "name.wgsl" renaming old_ new_``
gives the names in that file's own text that begin ``old_`` the prefix ``new_`` instead (a sum of
surface components calls the surface beneath under its own names, surface/sum.py); ``{{KEY}}`` placeholders are filled from a
dict (generated binding blocks, layer lists, the constants of constants.py). The uniform structs are declared once, in
WGSL; :func:`struct_dtype` computes their host layout from the WGSL alignment rules, so the Python
side fills fields by name and cannot drift out of step with the shader.
"""

from __future__ import annotations

import functools
import re

import numpy as np

from . import constants
from .resources import data_file

_INCLUDE = re.compile(r'^\s*#include\s+"([\w./-]+)"(?:\s+renaming\s+(\w+)\s+(\w+))?\s*$', re.M)
_PLACEHOLDER = re.compile(r"\{\{(\w+)\}\}")


def load_wgsl(name: str, defines: dict[str, str] | None = None) -> str:
    """The source of wgsl/``name`` with ``{{KEY}}`` placeholders filled and includes expanded.

    Placeholders are filled in each file before its includes are read, so an include may name a
    placeholder (``#include "{{SURFACE_CHUNK}}"``: the surface model's chunk). ``SHARED_CONSTANTS``
    (in common.wgsl) is always filled, from constants.py.
    """
    values = {"SHARED_CONSTANTS": constants.wgsl(), **(defines or {})}
    seen: set[str] = set()

    def fill(text: str) -> str:
        return _PLACEHOLDER.sub(lambda m: values.get(m.group(1), m.group(0)), text)

    def expand(filename: str, old: str | None = None, new: str | None = None) -> str:
        if filename in seen:
            return ""
        seen.add(filename)
        text = fill(data_file("wgsl", filename).read_text())
        if old is not None:
            # Names only: a member (frame.surface_bounds) or a longer name holding old_ keeps its own.
            text = re.sub(rf"(?<![\w.]){old}(?=\w)", new, text)
        return _INCLUDE.sub(lambda m: expand(*m.groups()), text)

    source = expand(name)
    leftover = _PLACEHOLDER.search(source)
    if leftover:
        raise KeyError(f"{name}: placeholder {leftover.group(1)} has no value")
    return source


# (size, alignment) in bytes of the WGSL types the uniform structs use (WGSL spec, "Alignment and Size").
_TYPE_LAYOUT = {
    "f32": (4, 4, np.float32, ()),
    "u32": (4, 4, np.uint32, ()),
    "i32": (4, 4, np.int32, ()),
    "vec2<f32>": (8, 8, np.float32, (2,)),
    "vec3<f32>": (12, 16, np.float32, (3,)),
    "vec4<f32>": (16, 16, np.float32, (4,)),
    "vec4<u32>": (16, 16, np.uint32, (4,)),
    "mat4x4<f32>": (64, 16, np.float32, (4, 4)),
}
_ARRAY = re.compile(r"array<(vec4<f32>|mat4x4<f32>),\s*(\w+)>")


@functools.lru_cache(maxsize=None)
def struct_dtype(struct_name: str, filename: str = "common.wgsl") -> np.dtype:
    """A numpy dtype laid out exactly as the uniform-buffer struct ``struct_name`` in ``filename``."""
    source = data_file("wgsl", filename).read_text()
    match = re.search(r"struct\s+" + struct_name + r"\s*\{(.*?)\}", source, re.S)
    if match is None:
        raise KeyError(f"struct {struct_name} not found in {filename}")
    names, formats, offsets = [], [], []
    offset, struct_align = 0, 16
    for line in match.group(1).split("\n"):
        line = line.split("//")[0].strip().rstrip(",")
        if not line:
            continue
        name, wgsl_type = (part.strip() for part in line.split(":"))
        array = _ARRAY.fullmatch(wgsl_type)
        if array:
            size, align, base, shape = _TYPE_LAYOUT[array.group(1)]
            count = int(array.group(2)) if array.group(2).isdigit() else constants.WGSL[array.group(2)][1]
            size, shape = size * count, (count, *shape)
        else:
            size, align, base, shape = _TYPE_LAYOUT[wgsl_type]
        offset = -(-offset // align) * align
        names.append(name)
        formats.append((base, shape) if shape else base)
        offsets.append(offset)
        offset += size
        struct_align = max(struct_align, align)
    itemsize = -(-offset // struct_align) * struct_align
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": itemsize})
