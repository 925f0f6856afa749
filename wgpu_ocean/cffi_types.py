"""wgpu-py's C types parsed in one batch at start-up, from the list the last run used.

wgpu-py drives wgpu-native through cffi's in-line ABI mode: it builds every descriptor with
``ffi.new("WGPUTextureDescriptor *")``, and cffi parses a type string the first time a process
meets it. Each such parse runs pycparser over a declaration of every typedef name of wgpu.h (about
440) ahead of the one type, 30-50 ms here; a 64x64 render meets 77 types, about 3.5 of its 5.5 s.
Parsed as the parameters of one declaration they cost about one parse (75 types in 65 ms), and
each comes out as cffi's own parse makes it (the same calls on the same syntax tree node;
tests/test_startup.py compares every type across processes).

:func:`warm` reads the list from the asset cache folder (one file per wgpu and cffi version) and
fills cffi's table of parsed types; at exit the process writes the list again if it met types the
file lacked (a viewer meets a few a render does not). It is a cache: a missing, unreadable or stale file (a type this wgpu no longer has), or
a cffi whose internals differ, leaves cffi to parse each type on demand, as without it.
"""

from __future__ import annotations

import atexit
import contextlib
import json

import cffi
import wgpu

from .assets.cache import cache_dir
from .io import write_atomic

_loaded: set[str] = set()  # the types this process read from the file and parsed
_warmed = False


def types_file():
    return cache_dir() / f"cffi-types-wgpu{wgpu.__version__}-cffi{cffi.__version__}.json"


def _ffi():
    from wgpu.backends.wgpu_native._ffi import ffi

    return ffi


def parsed_types(ffi) -> list[str]:
    """The type strings cffi has parsed in this process (its table also holds a module's dunders)."""
    return sorted(name for name in getattr(ffi, "_parsed_types", ()) if not name.startswith("__"))


def parse_together(ffi, names) -> None:
    """Parse ``names`` (C type strings) as the parameters of one declaration and enter each in cffi's
    table as its ``FFI._typeof_locked`` would (a CDefError if one is not a type of wgpu.h)."""
    with ffi._lock:
        todo = [name for name in names if name not in ffi._parsed_types]
        if not todo:
            return
        parser = ffi._parser
        ast = parser._parse("void __dummy(\n%s\n);" % ",\n".join(todo))[0]
        params = ast.ext[-1].type.args.params
        if len(params) != len(todo):  # a string with a comma of its own: not one type
            raise ValueError("the type list does not parse as one type a string")
        for name, node in zip(todo, params):
            tp = parser._get_type_and_quals(node.type)[0]
            is_function = tp.is_raw_function
            if is_function:
                tp = tp.as_function_pointer()
            ffi._parsed_types[name] = (ffi._get_cached_btype(tp), is_function)


def read_types(path) -> list[str]:
    """The list in ``path``; empty where there is none, or it is not a list of strings."""
    try:
        names = json.loads(path.read_text())
    except (OSError, ValueError):
        return []
    return names if isinstance(names, list) and all(isinstance(name, str) for name in names) else []


def warm() -> None:
    """Parse the types the last run used, once per process, and have the list kept at exit."""
    global _warmed
    if _warmed:
        return
    _warmed = True
    try:
        ffi = _ffi()
    except ImportError:  # not the wgpu-native backend: nothing to warm
        return
    path = types_file()
    names = read_types(path)
    try:
        parse_together(ffi, names)
    except Exception:  # a type this wgpu lacks, or cffi internals of another shape: each parsed on demand
        pass
    else:
        _loaded.update(names)
    atexit.register(_remember, ffi, path)


def _remember(ffi, path) -> None:
    """Add the types this process met to the file, if it lacked some (those it held and parsed stay:
    another command meets others). A cache: a failed write is no error."""
    met = set(parsed_types(ffi))
    if met <= _loaded:
        return
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, (json.dumps(sorted(met | _loaded), indent=0) + "\n").encode("utf-8"))
