"""Values checked against their fields: coercion to the stored type, ranges, the cross-field rules
and the keyframes. Every failure is a ParamError whose str is one line.
"""

import math
import numbers
from dataclasses import fields
from typing import Any

from .fields import (ParamError, field_kind, is_param, leaves, list_item_class, locate, named_field, shown, surface_of,
                     type_hints)
from ..constants import GRAVITY, MAX_WAVES
from .schema import MIN_PATCH_LENGTH, Keyframe, Scene, SpectrumParams

# Below this length a wave direction cannot be normalised reliably (float32 on the GPU).
_MIN_DIRECTION_LENGTH = 1e-6
# The steepest a wave of water can stand, height over length, before its crest breaks: Michell
# (1893), H/L = 0.142, about 1/7, in deep water (Miche 1944 extends it to finite depth with a tanh(kd)
# factor). Steeper, the FFT sea folds over itself into noise (pixel geometry) or a grey sheet (grid).
MAX_WAVE_STEEPNESS = 1.0 / 7.0


def number_text(x: float) -> str:
    return f"{x:g}"


def range_text(lo, hi) -> str:
    if lo is not None and hi is not None:
        return f"{number_text(lo)}..{number_text(hi)}"
    if lo is not None:
        return f">= {number_text(lo)}"
    if hi is not None:
        return f"<= {number_text(hi)}"
    return "finite"


def choices_text(choices) -> str:
    return ", ".join(choices[:-1]) + f" or {choices[-1]}" if len(choices) > 1 else choices[0]


def _allowed(typ: type, length: int | None, lo, hi, choices=None) -> str:
    if typ is bool:
        return "true or false"
    if choices:
        return choices_text(choices)
    if typ is str:
        return "a non-empty string"
    if length is not None:
        return f"{length} numbers, each {range_text(lo, hi)}"
    if typ is int:
        return f"an integer {range_text(lo, hi)}"
    return range_text(lo, hi)


def coerce(key: str, value: Any, cls: type, f) -> Any:
    """``value`` checked against field ``f`` of ``cls`` and converted to its stored type.

    Ints are accepted for floats and integral floats for ints (TOML writes 18 and 18.0
    alike for a user), but bools are never numbers and numbers never bools.
    """
    typ, length = field_kind(cls, f)
    lo, hi = f.metadata["range"]
    choices = f.metadata.get("choices")

    def bad(why: str) -> ParamError:
        return ParamError(f"{key} = {shown(value)} {why}: allowed {_allowed(typ, length, lo, hi, choices)}")

    if typ is bool:
        if not isinstance(value, bool):
            raise bad("is not a boolean")
        return value
    if choices:
        if value not in choices or not isinstance(value, str):
            raise bad("is not one of the choices")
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
        value, hint = getattr(scene, f.name), type_hints(Scene)[f.name]
        item_cls = list_item_class(hint)
        if item_cls is not None:
            if not isinstance(value, list) or not all(isinstance(v, item_cls) for v in value):
                raise ParamError(f"{f.name} = {shown(value)} is not a list: allowed a list of {item_cls.__name__}")
        elif not is_param(f) and not isinstance(value, hint):
            raise ParamError(f"{f.name} = {shown(value)} is not a {hint.__name__}")
    if len(scene.waves) > MAX_WAVES:
        raise ParamError(f"waves has {len(scene.waves)} entries: allowed at most {MAX_WAVES}")
    for key, owner, f in leaves(scene):
        value = getattr(owner, f.name)
        coerce(key, value, type(owner), f)
        # Lists would break Scene equality (and so the TOML round trip); store tuples.
        if field_kind(type(owner), f)[0] is tuple and not isinstance(value, tuple):
            raise ParamError(f"{key} = {shown(value)} is not a tuple: allowed a tuple of numbers")
    validate_rules(scene)
    check_keyframes(scene)


def validate_rules(scene: Scene) -> None:
    """The cross-field rules alone, for a scene whose every value is already checked in range
    (keys.set_in_place: an animation's frames, where only the keyframed values change)."""
    if scene.fog.near > scene.fog.far:
        raise ParamError(
            f"fog.near = {shown(scene.fog.near)} is greater than fog.far = {shown(scene.fog.far)}: allowed fog.near <= fog.far"
        )
    validate_spectrum(scene.spectrum)
    for i, wave in enumerate(scene.waves):
        if math.hypot(*wave.direction) < _MIN_DIRECTION_LENGTH:
            raise ParamError(
                f"waves.{i}.direction = {shown(wave.direction)} has zero length: allowed any finite non-zero xz vector"
            )


def validate_spectrum(spectrum: SpectrumParams) -> None:
    # The swell's peak wavelength from the deep-water dispersion omega^2 = g k: L = g T^2 / (2 pi).
    length = GRAVITY * spectrum.swell_period ** 2 / (2.0 * math.pi)
    if spectrum.swell_height > MAX_WAVE_STEEPNESS * length:
        raise ParamError(
            f"spectrum.swell_height = {shown(spectrum.swell_height)} at spectrum.swell_period = "
            f"{shown(spectrum.swell_period)} is steeper than water can stand: a {spectrum.swell_period:g} s swell is "
            f"{length:.3g} m long (deep water) and breaks above H/L = 1/7: allowed swell_height <= "
            f"{MAX_WAVE_STEEPNESS * length:.3g} m, or swell_period >= "
            f"{math.sqrt(spectrum.swell_height * 2.0 * math.pi / (MAX_WAVE_STEEPNESS * GRAVITY)):.3g} s")
    n = spectrum.resolution
    if n & (n - 1):
        raise ParamError(f"spectrum.resolution = {n!r} is not a power of two: allowed 64, 128, 256 or 512")
    used = spectrum.patch_lengths[: spectrum.cascades]
    if not any(used):
        return  # from the spectrum
    if min(used) < MIN_PATCH_LENGTH:
        raise ParamError(f"spectrum.patch_lengths = {spectrum.patch_lengths!r} has a patch under {MIN_PATCH_LENGTH} m "
                         f"in the first {spectrum.cascades} (spectrum.cascades): allowed all of them 0 (from the "
                         f"spectrum) or each at least {MIN_PATCH_LENGTH}")
    if any(b >= a for a, b in zip(used, used[1:])):
        raise ParamError(f"spectrum.patch_lengths = {spectrum.patch_lengths!r} do not decrease over the first "
                         f"{spectrum.cascades} (spectrum.cascades): allowed each patch shorter than the one before")


def check_surface_keys(scene: Scene, keys, where: str = "") -> None:
    """A ParamError for the first of ``keys`` that does nothing on the scene's surface model (a
    spectrum setting on the Gerstner waves, a wave on the spectrum sea), naming the model it acts on."""
    for key in keys:
        model = surface_of(key)
        if model is not None and model != scene.water.surface:
            raise ParamError(f"{where}{key} has no effect on this scene's {scene.water.surface} surface: it acts on "
                             f"the {model} surface only (set water.surface={model} as well to use it)")


# --- keyframes -----------------------------------------------------------------------


def keyframe_field(scene: Scene, key: str) -> tuple[type, Any]:
    """(owner class, field) of a parameter that keyframes may animate, or a ParamError saying why not."""
    owner, cls, f = locate(scene, key, grow=False)
    if not is_param(f):
        raise ParamError(f"unknown key {shown(key)} ({key} is a section, not a parameter)")
    if cls is Scene and f.name == "time":
        raise ParamError("time cannot be keyframed: it is the clock keyframes follow (set the start with time)")
    typ = field_kind(cls, f)[0]
    if typ in (bool, int, str):
        what = {bool: "a boolean", int: "an integer", str: "a choice" if f.metadata.get("choices") else "a file path"}[typ]
        raise ParamError(f"{key} is {what} and cannot be keyframed: allowed float parameters and vectors "
                         f"(set {key} in the scene instead)")
    return cls, f


def keyframe_motion(scene: Scene, key: str) -> str:
    """How parameter ``key`` moves between keyframes: one of MOTIONS."""
    return keyframe_field(scene, key)[1].metadata["motion"]


def keyframe_values(scene: Scene, index: int, keyframe: Keyframe) -> dict[str, Any]:
    """The keyframe's values checked against the parameters they name, converted to their types."""
    try:
        values = {}
        for key, value in keyframe.values.items():
            cls, f = keyframe_field(scene, key)
            values[key] = coerce(key, value, cls, f)
        return values
    except ParamError as e:
        raise ParamError(f"keyframes.{index} (t = {number_text(keyframe.t)}): {e}") from None


def keyframe_time(index: int, t: Any) -> float:
    """A keyframe's time, checked like the ``time`` parameter it refers to."""
    return coerce(f"keyframes.{index}.t", t, Scene, named_field(Scene, "time", "time", ""))


def check_keyframes(scene: Scene) -> None:
    previous = None
    for i, keyframe in enumerate(scene.keyframes):
        t = keyframe_time(i, keyframe.t)
        if previous is not None and t <= previous:
            raise ParamError(f"keyframes.{i}.t = {number_text(t)} is not after keyframes.{i - 1}.t = {number_text(previous)}: "
                             "allowed keyframe times in increasing order")
        previous = t
        values = keyframe_values(scene, i, keyframe)
        for key, value in keyframe.values.items():
            if isinstance(values[key], tuple) and not isinstance(value, tuple):
                raise ParamError(f"keyframes.{i}: {key} = {shown(value)} is not a tuple: allowed a tuple of numbers")
