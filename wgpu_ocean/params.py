"""The one parameter model of a scene.

Every tunable number lives here exactly once, as a dataclass field declared with
``param(default, doc, lo, hi)``. The TOML loader, ``--set`` overrides, validation,
the ImGui panel (``param_specs``/``get_param``/``set_param``) and the README table
(``params_markdown``) are all derived from these declarations, so adding a field
here is the whole job of adding a parameter.

Conventions:
- Vectors are tuples of floats; ``lo``/``hi`` bound each component.
- Every float must be finite, ranged or not.
- Colours are display (sRGB-encoded) values, as in the original.
- Keys are dotted paths: ``sky.time_of_day``, ``waves.0.amplitude``, ``objects.1.scale``,
  ``time``.
- Functions here never mutate the scene they are given; the dataclasses themselves are
  mutable so the viewer can animate fields in place, and must call ``validate`` if it
  writes values it did not get from here.
- ``[[keyframes]]`` hold values of parameters at scene times; they are not parameters
  themselves. Each field says how it moves between keyframes (``motion``, see MOTIONS);
  keyframes.py interpolates. Only float parameters and float vectors can be keyframed.
"""

import copy
import functools
import math
import numbers
import os
import reprlib
import sys
from dataclasses import MISSING, dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any, get_args, get_origin, get_type_hints

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

import tomli_w

from .io import InputError, read_text

MAX_WAVES = 4  # the water shader has room for 4 Gerstner waves, as in the original
# Beyond this the eye's height (which reaches the GPU in float32) costs the sky and water their
# precision; x and z are camera-relative and would go further, but one range holds all three.
MAX_CAMERA_COORDINATE = 1e6

# Below this length a wave direction cannot be normalised reliably (float32 on the GPU).
_MIN_DIRECTION_LENGTH = 1e-6

# How a keyframed parameter moves between its keyframes (keyframes.py implements each).
MOTIONS = {
    "smooth": "monotone cubic per component: never overshoots its keys, so it stays in range",
    "angle": "degrees, the short way round (keys unwrapped to within 180 of the previous one)",
    "path": "a point on a centripetal Catmull-Rom spline through the keys",
    "heading": "an xz direction: its angle the short way round, its length smoothly",
}
KEYFRAMES = "keyframes"  # the Scene field that holds them


class ParamError(ValueError):
    """A bad parameter. Its str is one line naming the key, the bad value and what is allowed."""


# Values in messages are shortened: a 12-million-element vector must not become a 60 MB line.
_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxlist, _SHORT.maxtuple, _SHORT.maxdict = 3, 6, 6, 6
_SHORT.maxstring = _SHORT.maxother = 80


def shown(value: Any) -> str:
    """``repr(value)``, cut to a readable length."""
    return _SHORT.repr(value)


def param(default: Any, doc: str, lo: float | None = None, hi: float | None = None, motion: str = "smooth") -> Any:
    """A parameter field; ``default=MISSING`` makes it required. ``motion``: one of MOTIONS."""
    return field(default=default, metadata={"doc": doc, "range": (lo, hi), "motion": motion})


@dataclass
class CameraParams:
    position: tuple[float, float, float] = param((0.0, 4.0, 70.0), "eye position in world units (+Y up, water at y = 0)",
                                                 -MAX_CAMERA_COORDINATE, MAX_CAMERA_COORDINATE, motion="path")
    yaw: float = param(-90.0, "heading in degrees about +Y; -90 looks down -Z", -360.0, 360.0, motion="angle")
    pitch: float = param(0.0, "elevation in degrees above the horizon", -89.0, 89.0)
    fov: float = param(72.0, "vertical field of view in degrees", 15.0, 105.0)
    near: float = param(0.1, "near clip plane distance", 1e-4, 10.0)
    far: float = param(100.0, "the original's far plane: fog near/far are fractions of it (the water still reaches the horizon)", 1.0, 1e5)


@dataclass
class SkyParams:
    time_of_day: float = param(9.0, "hours; the sun rises in the east (+X) at 6, stands overhead at 12 and sets in the west (-X) at 18", 0.0, 24.0)
    cloud_proportion: float = param(0.6, "share of the sky that is cloud", 0.0, 1.0)
    overcast: float = param(0.0, "overcast strength: greys the sky towards the cloud intensity", 0.0, 1.0)
    sun_horizon_darkness: float = param(0.25, "how far the horizon colour is darkened towards black", 0.0, 1.0)
    sun_shininess: float = param(50.0, "Phong exponent of the sun disc and of its highlight on the water", 0.0, 200.0)
    sun_strength: float = param(1.0, "brightness of the sun disc and of its highlight on the water", 0.0, 1.0)
    animate: bool = param(False, "advance the time of day in the viewer")
    seconds_per_hour: float = param(1.0, "real seconds per simulated hour while animating", 0.0, 60.0)
    cubemap_size: int = param(256, "sky cubemap face size in texels (the original used 2048; 256 is where the error curve flattens, see README)", 64, 2048)
    seed: int = param(6, "seed of the procedural star and nebula cubemaps (6: its clouds veil the default view as the original's did)", 0)


@dataclass
class FogParams:
    color: tuple[float, float, float, float] = param(
        (1.0, 1.0, 1.0, 0.1), "fog colour at noon (RGBA, A = density); RGB fades with the sun height", 0.0, 1.0
    )
    near: float = param(0.0, "distance where fog starts, as a fraction of camera.far (<= fog.far)", 0.0, 1.0)
    far: float = param(1.0, "distance of full fog density, as a fraction of camera.far", 0.0, 1.0)


@dataclass
class WaterParams:
    clarity: float = param(0.3, "how much of the refracted scene shows through the water", 0.0, 1.0)
    tint_depth: float = param(0.1, "depth difference over which the tint goes from shallow to deep", 0.0, 1.0)
    soft_edge_depth: float = param(0.05, "depth difference over which the water fades out at shores", 0.0, 1.0)
    bump_scale: float = param(0.02, "heightmap noise sample scale (bump roughness)", 0.0, 1.0)
    bump_height: float = param(1.0, "heightmap displacement scale (bump steepness)", 0.0, 10.0)
    bounce_amplitude: float = param(0.1, "height of the whole surface's vertical bounce", 0.0, 10.0)
    bounce_phase: float = param(0.0, "bounce phase in cycles: y += amplitude * sin(2 pi phase)", 0.0, 1.0)
    bounce_period: float = param(3.0, "seconds per bounce cycle; 0 stops the bounce advancing", 0.0, 60.0)
    grid: int = param(513, "projected-grid vertices per side", 2, 2049)
    animate: bool = param(True, "advance wave time and bounce in the viewer")
    local_scale: float = param(0.5, "resolution scale of the local reflection/refraction targets (0.5: under 1/255 RMSE, see README)", 0.25, 1.0)
    vertex_normals: bool = param(False, "the original's normals: finite differences of neighbouring grid vertices "
                                 "(false: exact per-pixel normals, independent of the grid)")
    visibility: float = param(0.2, "seen from under the water: the distance, as a fraction of camera.far, "
                              "over which light falls to 1/e", 0.001, 1.0)


@dataclass
class WaveParams:
    """One Gerstner wave. The defaults are an inactive wave (the padding for unused slots)."""

    amplitude: float = param(0.0, "amplitude A", 0.0, 1.0)
    frequency: float = param(0.0, "frequency w", 0.0, 1.0)
    speed: float = param(0.0, "phase constant phi: theta = w (D . xz) + phi t", 0.0, 10.0)
    steepness: float = param(0.0, "steepness Q: 0 gives sine waves, 1 sharp crests", 0.0, 1.0)
    direction: tuple[float, float] = param((1.0, 0.0), "xz travel direction D, any non-zero length (normalised by the renderer)",
                                           motion="heading")


@dataclass
class SpectrumParams:
    """The FFT spectrum sea (wgpu_ocean/spectrum/): wind sea, swell, depth and the cascades that sample it."""

    wind_speed: float = param(10.0, "U10, wind speed 10 m above the sea in m/s (0: no wind sea, only the swell)", 0.0, 40.0)
    wind_direction: float = param(90.0, "degrees; where the wind and its sea travel towards (0 = +X, 90 = +Z)", -360.0, 360.0)
    fetch: float = param(1e5, "m of open water the wind has blown over (JONSWAP fetch law; fully developed past "
                         "about 2.6e4 U10^2 / g)", 100.0, 1e7)
    gamma: float = param(3.3, "JONSWAP peak enhancement (1: Pierson-Moskowitz, 3.3: the JONSWAP mean)", 1.0, 7.0)
    spread: float = param(1.0, "angular width of the wind sea relative to Donelan-Banner spreading "
                          "(below 1: longer crests)", 0.1, 4.0)
    swell_height: float = param(0.5, "significant height 4 sqrt(m0) of the swell in m (0: none)", 0.0, 10.0)
    swell_period: float = param(10.0, "peak period of the swell in s", 2.0, 30.0)
    swell_direction: float = param(60.0, "degrees; where the swell travels towards (0 = +X, 90 = +Z)", -360.0, 360.0)
    swell_spread: float = param(50.0, "swell spreading exponent s of cos^2s(theta / 2) (Goda: 25 young swell, "
                                "75 long-travelled)", 1.0, 200.0)
    depth: float = param(1000.0, "water depth in m: finite-depth dispersion and the TMA depth factor", 0.1, 1e4)
    choppiness: float = param(1.0, "lambda: horizontal displacement scale (0: heights only; crests fold past about 1)", 0.0, 3.0)
    cascades: int = param(3, "number of FFT cascades (patches), each band-limited to its own wavenumber annulus", 1, 4)
    patch_lengths: tuple[float, float, float, float] = param(
        (250.0, 35.0, 5.0, 0.75), "side in m of each cascade's square patch; the first `cascades` must decrease",
        0.25, 5000.0)
    resolution: int = param(256, "FFT size N: texels per patch side, a power of two", 64, 512)
    seed: int = param(1, "seed of the initial spectrum's Gaussian amplitudes", 0)
    loop_period: float = param(1000.0, "s after which the sea repeats exactly (frequencies are quantised to it)", 60.0, 1e5)


@dataclass
class TerrainParams:
    enabled: bool = param(True, "draw the procedural mountain terrain")
    seed: int = param(7, "seed of the terrain heightfield", 0)
    height: float = param(12.0, "peak height above the sea floor base", 0.0, 100.0)
    size: float = param(60.0, "side of the square heightfield in world units", 1.0, 1000.0)
    center: tuple[float, float] = param((0.0, 20.0), "xz centre of the heightfield", motion="path")
    resolution: int = param(257, "heightfield vertices per side", 17, 1025)


@dataclass
class ObjectParams:
    """A mesh from an OBJ file. The loader stores ``path`` absolute (see ``scene_from_dict``)."""

    path: str = param(MISSING, "OBJ file; relative paths are resolved against the scene file's folder")
    position: tuple[float, float, float] = param((0.0, 0.0, 0.0), "world position", motion="path")
    scale: tuple[float, float, float] = param((1.0, 1.0, 1.0), "per-axis scale")
    color: tuple[float, float, float] = param((0.6, 0.6, 0.6), "base colour (RGB)", 0.0, 1.0)


def _default_waves() -> list[WaveParams]:
    return [
        WaveParams(amplitude=0.06, frequency=1.0, speed=2.0, steepness=1.0, direction=(1.0, 0.0)),
        WaveParams(amplitude=0.1, frequency=1.0, speed=0.2, steepness=0.0, direction=(0.70710678, 0.70710678)),
        WaveParams(),
        WaveParams(),
    ]


@dataclass
class Keyframe:
    """Values that parameters pass through at scene time ``t`` (seconds, the ``time`` parameter).

    ``values`` maps dotted keys (``camera.position``, ``waves.0.amplitude``) to values of the
    parameter's type, vectors as tuples. Not a parameter section: its keys are the scene's.
    """

    t: float
    values: dict[str, Any] = field(default_factory=dict)


@dataclass
class Scene:
    camera: CameraParams = field(default_factory=CameraParams)
    sky: SkyParams = field(default_factory=SkyParams)
    fog: FogParams = field(default_factory=FogParams)
    water: WaterParams = field(default_factory=WaterParams)
    terrain: TerrainParams = field(default_factory=TerrainParams)
    waves: list[WaveParams] = field(default_factory=_default_waves)
    spectrum: SpectrumParams = field(default_factory=SpectrumParams)
    time: float = param(0.0, "wave animation time in seconds", 0.0, 1e9)
    objects: list[ObjectParams] = field(default_factory=list)
    keyframes: list[Keyframe] = field(default_factory=list)


def default_scene() -> Scene:
    """The original wave-tool scene."""
    return Scene()


# --- field introspection -------------------------------------------------------------


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    # get_type_hints rather than Field.type, so string annotations would also work.
    return get_type_hints(cls)


def _kind(cls: type, f) -> tuple[type, int | None]:
    """(float | int | bool | str | tuple, vector length or None) of a parameter field."""
    hint = _hints(cls)[f.name]
    if get_origin(hint) is tuple:
        return tuple, len(get_args(hint))
    return hint, None


def _is_param(f) -> bool:
    return "doc" in f.metadata


def _list_item_class(hint) -> type | None:
    return get_args(hint)[0] if get_origin(hint) is list else None


def _leaves(scene: Scene):
    """(key, owner, field) for every parameter field of the scene, in declaration order."""
    for f in fields(Scene):
        value = getattr(scene, f.name)
        if f.name == KEYFRAMES:
            continue
        if _is_param(f):
            yield f.name, scene, f
        elif isinstance(value, list):
            for i, item in enumerate(value):
                for g in fields(item):
                    yield f"{f.name}.{i}.{g.name}", item, g
        else:
            for g in fields(value):
                yield f"{f.name}.{g.name}", value, g


def _field(cls: type, name: str, key: str, where: str):
    """The parameter or section field ``name`` of ``cls``, or a ParamError for ``key``."""
    for f in fields(cls):
        if f.name == name:
            return f
    known = ", ".join(f.name for f in fields(cls))
    place = f" in {where}" if where else ""
    raise ParamError(f"unknown key {shown(key)} (known keys{place}: {known})")


# --- value checking ------------------------------------------------------------------


def _num(x: float) -> str:
    return f"{x:g}"


def _range_text(lo, hi) -> str:
    if lo is not None and hi is not None:
        return f"{_num(lo)}..{_num(hi)}"
    if lo is not None:
        return f">= {_num(lo)}"
    if hi is not None:
        return f"<= {_num(hi)}"
    return "finite"


def _allowed(typ: type, length: int | None, lo, hi) -> str:
    if typ is bool:
        return "true or false"
    if typ is str:
        return "a non-empty string"
    if length is not None:
        return f"{length} numbers, each {_range_text(lo, hi)}"
    if typ is int:
        return f"an integer {_range_text(lo, hi)}"
    return _range_text(lo, hi)


def _coerce(key: str, value: Any, cls: type, f) -> Any:
    """``value`` checked against field ``f`` of ``cls`` and converted to its stored type.

    Ints are accepted for floats and integral floats for ints (TOML writes 18 and 18.0
    alike for a user), but bools are never numbers and numbers never bools.
    """
    typ, length = _kind(cls, f)
    lo, hi = f.metadata["range"]

    def bad(why: str) -> ParamError:
        return ParamError(f"{key} = {shown(value)} {why}: allowed {_allowed(typ, length, lo, hi)}")

    if typ is bool:
        if not isinstance(value, bool):
            raise bad("is not a boolean")
        return value
    if typ is str:
        if not isinstance(value, str) or not value:
            raise bad("is not a non-empty string")
        return value
    if length is None:
        components = [value]
    elif isinstance(value, (list, tuple)) and len(value) == length:
        components = value
    else:
        raise bad(f"is not a {length}-vector")
    out = []
    for c in components:
        if isinstance(c, bool) or not isinstance(c, numbers.Real):
            raise bad("is not a number")
        if typ is int and not isinstance(c, numbers.Integral):
            if not float(c).is_integer():
                raise bad("is not an integer")
        c = int(c) if typ is int else float(c)
        if not math.isfinite(c):
            raise bad("is not finite")
        if (lo is not None and c < lo) or (hi is not None and c > hi):
            raise bad("is out of range")
        out.append(c)
    return tuple(out) if length is not None else out[0]


def validate(scene: Scene) -> None:
    """Raise ParamError on the first problem: types, ranges and the cross-field rules."""
    if not isinstance(scene, Scene):
        raise ParamError(f"scene = {shown(scene)} is not a Scene")
    for f in fields(Scene):
        value, hint = getattr(scene, f.name), _hints(Scene)[f.name]
        item_cls = _list_item_class(hint)
        if item_cls is not None:
            if not isinstance(value, list) or not all(isinstance(v, item_cls) for v in value):
                raise ParamError(f"{f.name} = {shown(value)} is not a list: allowed a list of {item_cls.__name__}")
        elif not _is_param(f) and not isinstance(value, hint):
            raise ParamError(f"{f.name} = {shown(value)} is not a {hint.__name__}")
    if len(scene.waves) > MAX_WAVES:
        raise ParamError(f"waves has {len(scene.waves)} entries: allowed at most {MAX_WAVES}")
    for key, owner, f in _leaves(scene):
        value = getattr(owner, f.name)
        _coerce(key, value, type(owner), f)
        # Lists would break Scene equality (and so the TOML round trip); store tuples.
        if _kind(type(owner), f)[0] is tuple and not isinstance(value, tuple):
            raise ParamError(f"{key} = {shown(value)} is not a tuple: allowed a tuple of numbers")
    if scene.fog.near > scene.fog.far:
        raise ParamError(
            f"fog.near = {shown(scene.fog.near)} is greater than fog.far = {shown(scene.fog.far)}: allowed fog.near <= fog.far"
        )
    _validate_spectrum(scene.spectrum)
    for i, wave in enumerate(scene.waves):
        if math.hypot(*wave.direction) < _MIN_DIRECTION_LENGTH:
            raise ParamError(
                f"waves.{i}.direction = {shown(wave.direction)} has zero length: allowed any finite non-zero xz vector"
            )
    _check_keyframes(scene)


# --- keyframes -----------------------------------------------------------------------


def keyframe_field(scene: Scene, key: str) -> tuple[type, Any]:
    """(owner class, field) of a parameter that keyframes may animate, or a ParamError saying why not."""
    owner, cls, f = _locate(scene, key, grow=False)
    if not _is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    if cls is Scene and f.name == "time":
        raise ParamError("time cannot be keyframed: it is the clock keyframes follow (set the start with time)")
    typ = _kind(cls, f)[0]
    if typ in (bool, int, str):
        what = {bool: "a boolean", int: "an integer", str: "a file path"}[typ]
        raise ParamError(f"{key} is {what} and cannot be keyframed: allowed float parameters and vectors "
                         f"(set {key} in the scene instead)")
    return cls, f


def keyframe_motion(scene: Scene, key: str) -> str:
    """How parameter ``key`` moves between keyframes: one of MOTIONS."""
    return keyframe_field(scene, key)[1].metadata["motion"]


def _keyframe_values(scene: Scene, index: int, keyframe: Keyframe) -> dict[str, Any]:
    """The keyframe's values checked against the parameters they name, converted to their types."""
    try:
        values = {}
        for key, value in keyframe.values.items():
            cls, f = keyframe_field(scene, key)
            values[key] = _coerce(key, value, cls, f)
        return values
    except ParamError as e:
        raise ParamError(f"keyframes.{index} (t = {_num(keyframe.t)}): {e}") from None


def _keyframe_time(index: int, t: Any) -> float:
    """A keyframe's time, checked like the ``time`` parameter it refers to."""
    return _coerce(f"keyframes.{index}.t", t, Scene, _field(Scene, "time", "time", ""))


def _check_keyframes(scene: Scene) -> None:
    previous = None
    for i, keyframe in enumerate(scene.keyframes):
        t = _keyframe_time(i, keyframe.t)
        if previous is not None and t <= previous:
            raise ParamError(f"keyframes.{i}.t = {_num(t)} is not after keyframes.{i - 1}.t = {_num(previous)}: "
                             "allowed keyframe times in increasing order")
        previous = t
        values = _keyframe_values(scene, i, keyframe)
        for key, value in keyframe.values.items():
            if isinstance(values[key], tuple) and not isinstance(value, tuple):
                raise ParamError(f"keyframes.{i}: {key} = {shown(value)} is not a tuple: allowed a tuple of numbers")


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
        keyframes.append(Keyframe(t=_keyframe_time(i, table["t"]), values=values))
    return keyframes


def _validate_spectrum(spectrum: SpectrumParams) -> None:
    n = spectrum.resolution
    if n & (n - 1):
        raise ParamError(f"spectrum.resolution = {n!r} is not a power of two: allowed 64, 128, 256 or 512")
    used = spectrum.patch_lengths[: spectrum.cascades]
    if any(b >= a for a, b in zip(used, used[1:])):
        raise ParamError(f"spectrum.patch_lengths = {spectrum.patch_lengths!r} do not decrease over the first "
                         f"{spectrum.cascades} (spectrum.cascades): allowed each patch shorter than the one before")


# --- TOML ----------------------------------------------------------------------------


def _build(cls: type, data: Any, prefix: str):
    """An instance of the parameter dataclass ``cls`` from a TOML table."""
    if not isinstance(data, dict):
        known = ", ".join(f.name for f in fields(cls))
        raise ParamError(f"{prefix} = {shown(data)} is not a table: allowed a table of {known}")
    values = {}
    for name, value in data.items():
        f = _field(cls, name, f"{prefix}.{name}", prefix)
        values[name] = _coerce(f"{prefix}.{name}", value, cls, f)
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
        f = _field(Scene, name, name, "")
        hint = _hints(Scene)[name]
        item_cls = _list_item_class(hint)
        if name == KEYFRAMES:
            values[name] = _keyframes_from_toml(value)
        elif _is_param(f):
            values[name] = _coerce(name, value, Scene, f)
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
        keyframe.values = _keyframe_values(scene, i, keyframe)
    validate(scene)
    return scene


def parse_toml(text: str) -> dict:
    """``tomllib.loads``, its failures (a syntax error, arrays nested thousands deep) as ParamError."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ParamError(f"invalid TOML: {e}") from e
    except RecursionError:
        raise ParamError("invalid TOML: nested too deeply") from None


def load_scene(path: str | os.PathLike) -> Scene:
    """A validated Scene from a TOML file; every failure is a ParamError naming the file."""
    path = Path(path)
    try:
        data = parse_toml(read_text(path))
    except InputError as e:
        raise ParamError(f"{path}: cannot read scene file: {e}") from e
    except ParamError as e:
        raise ParamError(f"{path}: {e}") from e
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


# --- keyed access: overrides and the panel --------------------------------------------


def _locate(scene: Scene, key: str, grow: bool) -> tuple[Any, type, Any]:
    """(owner object, its class, field) that ``key`` names in ``scene``.

    With ``grow``, ``waves.N`` past the end pads the list with inactive waves up to N,
    so ``--set waves.3.amplitude=0.1`` works on a one-wave scene.
    """
    parts = key.split(".")
    f = _field(Scene, parts[0], key, "")
    if _is_param(f):
        if len(parts) == 1:
            return scene, Scene, f
        raise ParamError(f"unknown key {shown(key)} ({parts[0]} has no sub-keys)")
    hint = _hints(Scene)[f.name]
    item_cls = _list_item_class(hint)
    if item_cls is None:
        if len(parts) != 2:
            known = ", ".join(g.name for g in fields(hint))
            raise ParamError(f"unknown key {shown(key)} (use {f.name}.KEY, known keys in {f.name}: {known})")
        return getattr(scene, f.name), hint, _field(hint, parts[1], key, f.name)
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
    return items[i], item_cls, _field(item_cls, parts[2], key, f"{f.name}.{i}")


def get_param(scene: Scene, key: str) -> Any:
    """The value at ``key``, e.g. ``get_param(scene, "waves.0.amplitude")``."""
    owner, _, f = _locate(scene, key, grow=False)
    if not _is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    return getattr(owner, f.name)


def _set_in_place(scene: Scene, key: str, value: Any) -> None:
    owner, cls, f = _locate(scene, key, grow=True)
    if not _is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    if _kind(cls, f)[0] is str:
        raise ParamError(f"{key} = {shown(value)} cannot be set: allowed only in the scene file")
    setattr(owner, f.name, _coerce(key, value, cls, f))


def set_params(scene: Scene, values: dict[str, Any]) -> Scene:
    """A validated copy of ``scene`` with each key set to its value."""
    new = copy.deepcopy(scene)
    for key, value in values.items():
        _set_in_place(new, key, value)
    validate(new)
    return new


def set_param(scene: Scene, key: str, value: Any) -> Scene:
    """A validated copy of ``scene`` with ``key`` set to ``value``."""
    return set_params(scene, {key: value})


def _parse_value(key: str, text: str) -> Any:
    """One TOML value (``18``, ``true``, ``[0, 10, 50]``), else comma-separated numbers as a
    list, else the raw text (which then fails type checking with a message naming it). Nothing
    settable is a string, so a ``#`` or a line break is never part of a value: a comment or a
    second line of TOML is refused rather than quietly dropped or applied."""
    if "#" in text or "\n" in text or "\r" in text:
        raise ParamError(f"{key} = {shown(text)} is not allowed: one value, without comments or more lines")
    try:
        return parse_toml(f"v = {text}")["v"]
    except ParamError:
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


def apply_overrides(scene: Scene, overrides: list[str]) -> Scene:
    """A validated copy of ``scene`` with each ``dotted.key=value`` applied in order.

    Cross-field rules (fog.near <= fog.far) are checked after all items, so their order
    does not matter.
    """
    new = copy.deepcopy(scene)
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ParamError(f"malformed override {shown(item)}: allowed KEY=VALUE, e.g. sky.time_of_day=18")
        _set_in_place(new, key.strip(), _parse_value(key.strip(), text.strip()))
    validate(new)
    return new


# --- specs for the panel and docs -----------------------------------------------------


@dataclass(frozen=True)
class ParamSpec:
    key: str  # e.g. "sky.time_of_day", "waves.0.amplitude"
    type: type  # float, int, bool or tuple (a vector of floats)
    default: Any  # the value in default_scene(), else the field default
    lo: float | None  # bounds of the value, or of each vector component
    hi: float | None
    doc: str
    length: int | None  # vector length, None for scalars


def param_specs(scene: Scene) -> list[ParamSpec]:
    """Every editable parameter of ``scene`` (waves and objects expanded), in declaration order.

    Object paths are left out: they are not editable.
    """
    defaults = default_scene()
    specs = []
    for key, owner, f in _leaves(scene):
        typ, length = _kind(type(owner), f)
        if typ is str:
            continue
        try:
            default = get_param(defaults, key)
        except ParamError:  # e.g. objects.N: the default scene has none
            default = f.default
        lo, hi = f.metadata["range"]
        specs.append(ParamSpec(key, typ, default, lo, hi, f.metadata["doc"], length))
    return specs


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, tuple):
        return "(" + ", ".join(_format_value(v) for v in value) + ")"
    if isinstance(value, float):
        return _num(value)
    return str(value)


def params_markdown() -> str:
    """A Markdown table (key | default | range | doc) of the default scene's parameters."""
    lines = ["| key | default | range | doc |", "| --- | --- | --- | --- |"]
    for s in param_specs(default_scene()):
        if s.type is bool:
            allowed = "true / false"
        elif s.length is not None:
            allowed = f"each {_range_text(s.lo, s.hi)}"
        else:
            allowed = _range_text(s.lo, s.hi)
        lines.append(f"| `{s.key}` | {_format_value(s.default)} | {allowed} | {s.doc} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    # README's parameter table: python -m wgpu_ocean.params
    print(params_markdown())
