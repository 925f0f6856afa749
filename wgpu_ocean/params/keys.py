"""Keyed access to a scene: get and set by dotted key, ``--set`` overrides, and the specs the
viewer's panel and the README table are made from."""

import copy
from dataclasses import dataclass, fields
from typing import Any

from ..io import InputError, parse_toml
from .fields import ParamError, field_kind, is_param, leaves, locate, shown
from .schema import ObjectParams, Scene, default_scene
from .values import check_surface_keys, choices_text, coerce, number_text, range_text, validate, validate_rules


def get_param(scene: Scene, key: str) -> Any:
    """The value at ``key``, e.g. ``get_param(scene, "waves.0.amplitude")``."""
    owner, _, f = locate(scene, key, grow=False)
    if not is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    return getattr(owner, f.name)


def _set_in_place(scene: Scene, key: str, value: Any) -> None:
    owner, cls, f = locate(scene, key, grow=True)
    if not is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    if field_kind(cls, f)[0] is str and not f.metadata.get("choices"):
        raise ParamError(f"{key} = {shown(value)} cannot be set: allowed only in the scene file")
    setattr(owner, f.name, coerce(key, value, cls, f))


def set_params(scene: Scene, values: dict[str, Any], acting_only: bool = False) -> Scene:
    """A validated copy of ``scene`` with each key set to its value. ``acting_only``: a ParamError for
    a key that does nothing on the scene's surface model (check_surface_keys: what a user sets, in
    the viewer or on the command line; a tool such as the spectrum bench may set them on purpose)."""
    new = copy.deepcopy(scene)
    for key, value in values.items():
        _set_in_place(new, key, value)
    validate(new)
    if acting_only:
        check_surface_keys(new, values)
    return new


def set_in_place(scene: Scene, values: dict[str, Any]) -> None:
    """Set each key of a valid ``scene`` (changed in place): each value checked against its field,
    then the cross-field rules; what :func:`set_params` checks, without copying or re-checking the
    values that did not change (an hour's clip checks 108,000 frames' scenes before it starts)."""
    for key, value in values.items():
        _set_in_place(scene, key, value)
    validate_rules(scene)


def set_param(scene: Scene, key: str, value: Any, acting_only: bool = False) -> Scene:
    """A validated copy of ``scene`` with ``key`` set to ``value`` (``acting_only``: as set_params)."""
    return set_params(scene, {key: value}, acting_only)


def _parse_value(key: str, text: str) -> Any:
    """One TOML value (``18``, ``true``, ``[0, 10, 50]``), else comma-separated numbers as a
    list, else the raw text (which then fails type checking with a message naming it). Nothing
    settable is a string, so a ``#`` or a line break is never part of a value: a comment or a
    second line of TOML is refused rather than quietly dropped or applied."""
    if "#" in text or "\n" in text or "\r" in text:
        raise ParamError(f"{key} = {shown(text)} is not allowed: one value, without comments or more lines")
    try:
        return parse_toml(f"v = {text}")["v"]
    except InputError:
        pass
    if "," in text:
        try:
            return [float(part) for part in text.split(",")]
        except ValueError:
            pass
    return text


def parse_value_list(key: str, text: str) -> list:
    """The values of a comma list for ``key``, each written as for --set: ``6,9,12``, ``true,false``,
    ``[0,4,70],[0,10,50]`` (vectors in brackets)."""
    values = _parse_value(key, f"[{text}]")
    if not isinstance(values, list) or not values:
        raise ParamError(f"{shown(text)} is not a list of values: allowed a comma list, e.g. 6,9,12 or [0,4,70],[0,10,50]")
    return values


def override_keys(overrides: list[str]) -> list[str]:
    """The keys that ``KEY=VALUE`` overrides set (malformed items are apply_overrides' to report)."""
    return [item.partition("=")[0].strip() for item in overrides]


def apply_overrides(scene: Scene, overrides: list[str], acting_only: bool = False) -> Scene:
    """A validated copy of ``scene`` with each ``dotted.key=value`` applied in order.

    Cross-field rules (fog.near <= fog.far) are checked after all items, so their order
    does not matter. ``acting_only``: as set_params (the command line's --set passes True).
    """
    new = copy.deepcopy(scene)
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ParamError(f"malformed override {shown(item)}: allowed KEY=VALUE, e.g. sky.time_of_day=18")
        _set_in_place(new, key.strip(), _parse_value(key.strip(), text.strip()))
    validate(new)
    if acting_only:
        # After every item, so that water.surface=spectrum may come before or after the spectrum's keys.
        check_surface_keys(new, override_keys(overrides))
    return new


def changed_keys(scene: Scene) -> list[str]:
    """The keys whose values differ from the default scene's; the waves (which a scene replaces as a
    list) as the one key ``waves``; objects, which the default scene has none of, left out."""
    defaults = default_scene()
    changed = ["waves"] if scene.waves != defaults.waves else []
    for key, owner, f in leaves(scene):
        if not key.startswith(("waves.", "objects.")) and getattr(owner, f.name) != get_param(defaults, key):
            changed.append(key)
    return changed


# --- specs for the panel and the README ------------------------------------------------


@dataclass(frozen=True)
class ParamSpec:
    key: str  # e.g. "sky.time_of_day", "waves.0.amplitude"
    type: type  # float, int, bool or tuple (a vector of floats)
    default: Any  # the value in default_scene(), else the field default
    lo: float | None  # bounds of the value, or of each vector component
    hi: float | None
    doc: str
    length: int | None  # vector length, None for scalars
    choices: tuple[str, ...] | None = None  # the values of a choice (a string parameter)


def _spec(key: str, cls: type, f, default: Any) -> ParamSpec:
    typ, length = field_kind(cls, f)
    lo, hi = f.metadata["range"]
    return ParamSpec(key, typ, default, lo, hi, f.metadata["doc"], length, f.metadata.get("choices"))


def _editable(cls: type, f) -> bool:
    """Every parameter but a file path (a string without choices), which only a scene file sets."""
    return field_kind(cls, f)[0] is not str or bool(f.metadata.get("choices"))


def param_specs(scene: Scene) -> list[ParamSpec]:
    """Every editable parameter of ``scene`` (waves and objects expanded), in declaration order.

    Object paths are left out: they are not editable.
    """
    defaults = default_scene()
    specs = []
    for key, owner, f in leaves(scene):
        if not _editable(type(owner), f):
            continue
        try:
            default = get_param(defaults, key)
        except ParamError:  # e.g. objects.N: the default scene has none
            default = f.default
        specs.append(_spec(key, type(owner), f, default))
    return specs


def object_specs() -> list[ParamSpec]:
    """The editable parameters of one ``[[objects]]`` entry, keyed ``objects.N.NAME`` (the README's
    table: the default scene has no objects)."""
    return [_spec(f"objects.N.{f.name}", ObjectParams, f, f.default) for f in fields(ObjectParams)
            if _editable(ObjectParams, f)]


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, tuple):
        return "(" + ", ".join(_format_value(v) for v in value) + ")"
    if isinstance(value, float):
        return number_text(value)
    return str(value)


def params_markdown() -> str:
    """A Markdown table (key | default | range | doc) of the default scene's parameters."""
    lines = ["| key | default | range | doc |", "| --- | --- | --- | --- |"]
    for s in param_specs(default_scene()) + object_specs():
        if s.type is bool:
            allowed = "true / false"
        elif s.choices:
            allowed = " / ".join(s.choices)
        elif s.length is not None:
            allowed = f"each {range_text(s.lo, s.hi)}"
        else:
            allowed = range_text(s.lo, s.hi)
        lines.append(f"| `{s.key}` | {_format_value(s.default)} | {allowed} | {s.doc} |")
    return "\n".join(lines) + "\n"
