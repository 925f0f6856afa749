"""How dotted keys name the dataclass fields of schema.py, and the one error type of the package.

A key is a dotted path: ``sky.time_of_day``, ``waves.0.amplitude``, ``objects.1.scale``, ``time``.
"""

import functools
import reprlib
from dataclasses import fields
from typing import Any, get_args, get_origin, get_type_hints

from ..constants import MAX_WAVES
from .schema import KEYFRAMES, SURFACE_SECTIONS, Scene


class ParamError(ValueError):
    """A bad parameter. Its str is one line naming the key, the bad value and what is allowed."""


# Values in messages are shortened: a 12-million-element vector must not become a 60 MB line.
_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxlist, _SHORT.maxtuple, _SHORT.maxdict = 3, 6, 6, 6
_SHORT.maxstring = _SHORT.maxother = 80


def shown(value: Any) -> str:
    """``repr(value)``, cut to a readable length."""
    return _SHORT.repr(value)


@functools.cache
def type_hints(cls: type) -> dict[str, Any]:
    # get_type_hints rather than Field.type, so string annotations would also work.
    return get_type_hints(cls)


def field_kind(cls: type, f) -> tuple[type, int | None]:
    """(float | int | bool | str | tuple, vector length or None) of a parameter field."""
    hint = type_hints(cls)[f.name]
    if get_origin(hint) is tuple:
        return tuple, len(get_args(hint))
    return hint, None


def is_param(f) -> bool:
    return "doc" in f.metadata


def list_item_class(hint) -> type | None:
    return get_args(hint)[0] if get_origin(hint) is list else None


def leaves(scene: Scene):
    """(key, owner, field) for every parameter field of the scene, in declaration order."""
    for f in fields(Scene):
        value = getattr(scene, f.name)
        if f.name == KEYFRAMES:
            continue
        if is_param(f):
            yield f.name, scene, f
        elif isinstance(value, list):
            for i, item in enumerate(value):
                for g in fields(item):
                    yield f"{f.name}.{i}.{g.name}", item, g
        else:
            for g in fields(value):
                yield f"{f.name}.{g.name}", value, g


def surface_of(key: str) -> str | None:
    """The surface model (water.surface) that the parameter ``key`` acts on alone; None if it acts on
    every model. ``key`` may name a whole section (``waves``)."""
    parts = key.split(".")
    if parts[0] in SURFACE_SECTIONS:
        return SURFACE_SECTIONS[parts[0]]
    f = named_field(Scene, parts[0], key, "")
    if len(parts) != 2 or is_param(f):
        return None
    return named_field(type_hints(Scene)[f.name], parts[1], key, f.name).metadata.get("surface")


def named_field(cls: type, name: str, key: str, where: str):
    """The parameter or section field ``name`` of ``cls``, or a ParamError for ``key``."""
    for f in fields(cls):
        if f.name == name:
            return f
    known = ", ".join(f.name for f in fields(cls))
    place = f" in {where}" if where else ""
    raise ParamError(f"unknown key {shown(key)} (known keys{place}: {known})")


def locate(scene: Scene, key: str, grow: bool) -> tuple[Any, type, Any]:
    """(owner object, its class, field) that ``key`` names in ``scene``.

    With ``grow``, ``waves.N`` past the end pads the list with inactive waves up to N,
    so ``--set waves.3.amplitude=0.1`` works on a one-wave scene.
    """
    parts = key.split(".")
    f = named_field(Scene, parts[0], key, "")
    if is_param(f):
        if len(parts) == 1:
            return scene, Scene, f
        raise ParamError(f"unknown key {shown(key)} ({parts[0]} has no sub-keys)")
    hint = type_hints(Scene)[f.name]
    item_cls = list_item_class(hint)
    if item_cls is None:
        if len(parts) != 2:
            known = ", ".join(g.name for g in fields(hint))
            raise ParamError(f"unknown key {shown(key)} (use {f.name}.KEY, known keys in {f.name}: {known})")
        return getattr(scene, f.name), hint, named_field(hint, parts[1], key, f.name)
    if len(parts) != 3:
        raise ParamError(f"unknown key {shown(key)} (use {f.name}.N.KEY)")
    items = getattr(scene, f.name)
    # Only waves can grow: a new object would have no mesh path.
    limit = MAX_WAVES if grow and f.name == "waves" else len(items)
    index = parts[1]
    if not (index.isascii() and index.isdigit()) or int(index) >= limit:
        allowed = f"0..{limit - 1}" if limit else f"none, the scene has no {f.name}"
        raise ParamError(f"bad index {shown(index)} in {shown(key)}: allowed {allowed}")
    i = int(index)
    while len(items) <= i:
        items.append(item_cls())
    return items[i], item_cls, named_field(item_cls, parts[2], key, f"{f.name}.{i}")
