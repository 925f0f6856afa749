"""Scenes from and to TOML: the loader (defaults filled in, relative object paths made absolute,
keyframe tables flattened), the writer whose output loads back to an equal Scene, and the shipped
scenes (scenes/*.toml, package data in a wheel), found by name."""

import os
from dataclasses import MISSING, fields, is_dataclass
from pathlib import Path
from typing import Any

import tomli_w

from ..io import read_toml
from ..resources import data_dir
from .fields import ParamError, is_param, list_item_class, named_field, shown, type_hints
from .schema import KEYFRAMES, Keyframe, Scene
from .keys import changed_keys
from .values import check_surface_keys, coerce, keyframe_time, keyframe_values, validate


def _flatten(table: dict, prefix: str = ""):
    """(dotted key, value) for every leaf of nested TOML tables: ``camera.position = [..]``,
    ``[keyframes.camera]`` and ``"camera.position"`` all give ``camera.position``."""
    for name, value in table.items():
        if isinstance(value, dict):
            yield from _flatten(value, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", value


def _keyframes_from_toml(data: Any) -> list[Keyframe]:
    if not isinstance(data, list):
        raise ParamError(f"keyframes = {shown(data)} is not an array: allowed an array of tables [[keyframes]]")
    keyframes = []
    for i, table in enumerate(data):
        if not isinstance(table, dict):
            raise ParamError(f"keyframes.{i} = {shown(table)} is not a table: allowed t = SECONDS and parameter keys")
        if "t" not in table:
            raise ParamError(f"keyframes.{i}.t is missing: every keyframe needs its time t (seconds)")
        values = {}
        for key, value in _flatten({k: v for k, v in table.items() if k != "t"}):
            if key in values:
                raise ParamError(f"keyframes.{i}: {key} is given twice: allowed once per keyframe")
            values[key] = value
        keyframes.append(Keyframe(t=keyframe_time(i, table["t"]), values=values))
    return keyframes


def _build(cls: type, data: Any, prefix: str):
    """An instance of the parameter dataclass ``cls`` from a TOML table."""
    if not isinstance(data, dict):
        known = ", ".join(f.name for f in fields(cls))
        raise ParamError(f"{prefix} = {shown(data)} is not a table: allowed a table of {known}")
    values = {}
    for name, value in data.items():
        f = named_field(cls, name, f"{prefix}.{name}", prefix)
        values[name] = coerce(f"{prefix}.{name}", value, cls, f)
    for f in fields(cls):
        if f.default is MISSING and f.name not in values:
            raise ParamError(f"{prefix}.{f.name} is missing: it is required ({f.metadata['doc']})")
    return cls(**values)


def scene_from_dict(data: dict, base_dir: Path | None = None) -> Scene:
    """A validated Scene from parsed TOML; missing keys take their defaults.

    A given ``waves`` array replaces the default four waves entirely. Relative object
    paths are made absolute against ``base_dir`` (the scene file's folder; the current
    directory if None), so the stored path works from anywhere.
    """
    if not isinstance(data, dict):
        raise ParamError(f"scene = {shown(data)} is not a table")
    values = {}
    for name, value in data.items():
        f = named_field(Scene, name, name, "")
        hint = type_hints(Scene)[name]
        item_cls = list_item_class(hint)
        if name == KEYFRAMES:
            values[name] = _keyframes_from_toml(value)
        elif is_param(f):
            values[name] = coerce(name, value, Scene, f)
        elif item_cls is not None:
            if not isinstance(value, list):
                raise ParamError(f"{name} = {shown(value)} is not an array: allowed an array of tables [[{name}]]")
            values[name] = [_build(item_cls, item, f"{name}.{i}") for i, item in enumerate(value)]
        else:
            values[name] = _build(hint, value, name)
    scene = Scene(**values)
    base = Path.cwd() if base_dir is None else Path(base_dir)
    for obj in scene.objects:
        obj.path = os.path.abspath(base / obj.path)
    # The keys are checked against the whole scene (its waves and objects), so only now.
    for i, keyframe in enumerate(scene.keyframes):
        keyframe.values = keyframe_values(scene, i, keyframe)
    validate(scene)
    # What the file sets to no effect (a template may spell out every default, so only changed values count).
    check_surface_keys(scene, changed_keys(scene))
    for i, keyframe in enumerate(scene.keyframes):
        check_surface_keys(scene, keyframe.values, f"keyframes.{i}: ")
    return scene


def shipped_scenes() -> dict[str, Path]:
    """The shipped scenes by name (``storm`` for scenes/storm.toml), sorted."""
    return {path.stem: path for path in sorted(data_dir("scenes").glob("*.toml"))}


def scene_description(path: Path) -> str:
    """The first sentence of the comment a scene file opens with (its own description)."""
    words = []
    for line in path.read_text(encoding="utf-8").splitlines():
        # The opening comment; an indented comment line is an example command, where the description ends.
        if not line.startswith("#") or line.startswith("#  "):
            break
        words.append(line.lstrip("#").strip())
    text = " ".join(words)
    end = text.find(". ")
    return text if end < 0 else text[:end + 1]


def find_scene(name: str | os.PathLike) -> Path:
    """The scene file ``name`` names: a TOML file that exists, else a shipped scene by name (``storm``,
    ``storm.toml`` or ``scenes/storm.toml``, so the README's commands work from an installed wheel
    anywhere), else a ParamError naming the shipped scenes."""
    path = Path(name)
    if path.exists():
        return path
    shipped = shipped_scenes()
    if path.stem in shipped and path.suffix in ("", ".toml") and path.parent.name in ("", "scenes"):
        return shipped[path.stem]
    raise ParamError(f"{name}: no such scene file, and not a shipped scene: allowed a TOML file or one of "
                     f"{', '.join(shipped)} (wgpu-ocean scenes lists them)")


def load_scene(path: str | os.PathLike) -> Scene:
    """A validated Scene from a TOML file or a shipped scene's name (find_scene); every failure is a
    ParamError naming the file."""
    path = find_scene(path)
    data = read_toml(path, "scene file", ParamError)
    try:
        return scene_from_dict(data, base_dir=path.resolve().parent)
    except ParamError as e:
        raise ParamError(f"{path}: {e}") from e


def _plain(value: Any) -> Any:
    if isinstance(value, Keyframe):
        # Dotted keys, written quoted ("camera.position" = [...]): the loader flattens either spelling.
        return {"t": value.t, **{key: _plain(v) for key, v in value.values.items()}}
    if is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def scene_to_toml(scene: Scene) -> str:
    """TOML text that ``load_scene`` reads back to an equal Scene (the scene is validated first)."""
    validate(scene)
    return tomli_w.dumps(_plain(scene))
