"""The scene at a time: keyframed parameters interpolated between their ``[[keyframes]]``.

A keyframe names a scene time ``t`` (the ``time`` parameter, in seconds) and values for some
parameters (params.Keyframe). Each parameter has its own track: the keyframes that name it. Before
its first key and after its last the value holds; between keys it moves as the parameter's
``motion`` says (params.MOTIONS):

    smooth   monotone cubic (PCHIP, Fritsch-Butland slopes) per component: the curve never leaves
             the range of the two keys around it, so a value in range stays in range; two keys
             give a constant rate
    angle    the same on keys unwrapped to within 180 degrees of the previous key (the short way
             round), folded back into -360..360
    path     a centripetal Catmull-Rom spline through the keys (no cusps or loops between close
             keys); the key times map linearly onto each segment's spline parameter
    heading  an xz direction: its angle as ``angle``, its length as ``smooth``

``Animation(scene).scene_at(t)`` is a pure function of the scene and ``t``: a frame of a clip at
time t is exactly ``render --set time=t`` of the same scene. The resolved scene has no keyframes.
"""

from __future__ import annotations

import bisect
import copy
import math

import numpy as np

from .params import KEYFRAMES, ParamError, Scene, keyframe_motion, set_in_place, set_params

CATMULL_ROM_ALPHA = 0.5  # centripetal: knot spacing grows with the square root of the distance
FULL_TURN = 360.0
ANGLE_LIMIT = 360.0  # camera.yaw's range is -360..360


def _pchip_slopes(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Slopes at the knots that keep each cubic Hermite piece within its two knot values."""
    h = np.diff(t)
    delta = np.diff(y) / h
    m = np.zeros_like(y)
    if len(y) <= 2:  # one key holds (no pieces); two give a straight line
        m[:] = delta[0] if len(y) == 2 else 0.0
        return m
    for k in range(1, len(y) - 1):
        if delta[k - 1] * delta[k] > 0.0:
            w1, w2 = 2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k])
    m[0] = _end_slope(h[0], h[1], delta[0], delta[1])
    m[-1] = _end_slope(h[-1], h[-2], delta[-1], delta[-2])
    return m


def _end_slope(h0: float, h1: float, d0: float, d1: float) -> float:
    """A one-sided three-point slope, limited so the end piece cannot overshoot either."""
    m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if np.sign(m) != np.sign(d0):
        return 0.0
    if np.sign(d0) != np.sign(d1) and abs(m) > abs(3.0 * d0):
        return 3.0 * d0
    return m


class _Monotone:
    """Monotone cubic interpolation of each column of ``values`` over the key times."""

    def __init__(self, times: np.ndarray, values: np.ndarray):
        self.t, self.y = times, values
        self.m = np.stack([_pchip_slopes(times, values[:, c]) for c in range(values.shape[1])], axis=1)

    def __call__(self, t: float, k: int) -> np.ndarray:
        """The value at ``t`` inside segment ``k`` (between keys k and k + 1)."""
        h = self.t[k + 1] - self.t[k]
        s = (t - self.t[k]) / h
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        return h00 * self.y[k] + h10 * h * self.m[k] + h01 * self.y[k + 1] + h11 * h * self.m[k + 1]


def _unwrap(degrees: np.ndarray) -> np.ndarray:
    """Each angle moved by whole turns to within half a turn of the one before it."""
    out = degrees.astype(np.float64).copy()
    for k in range(1, len(out)):
        out[k] -= FULL_TURN * round((out[k] - out[k - 1]) / FULL_TURN)
    return out


def _fold(degrees: float) -> float:
    """An unwrapped angle back into -360..360 (the same direction)."""
    return math.fmod(degrees, FULL_TURN) if abs(degrees) > ANGLE_LIMIT else degrees


class _CatmullRom:
    """A centripetal Catmull-Rom spline through ``points`` (n, d), with mirrored end points."""

    def __init__(self, times: np.ndarray, points: np.ndarray):
        self.t, self.p = times, points

    def _neighbour(self, k: int, step: int) -> np.ndarray:
        """Key ``k + step``; past an end (or where it coincides with key k) key k's mirror of its other neighbour."""
        j = k + step
        if 0 <= j < len(self.p) and np.any(self.p[j] != self.p[k]):
            return self.p[j]
        return 2.0 * self.p[k] - self.p[k - step]

    def __call__(self, t: float, k: int) -> np.ndarray:
        p1, p2 = self.p[k], self.p[k + 1]
        if np.all(p1 == p2):
            return p1.copy()
        p0, p3 = self._neighbour(k, -1), self._neighbour(k + 1, 1)
        s0 = 0.0
        s1 = s0 + np.linalg.norm(p1 - p0) ** CATMULL_ROM_ALPHA
        s2 = s1 + np.linalg.norm(p2 - p1) ** CATMULL_ROM_ALPHA
        s3 = s2 + np.linalg.norm(p3 - p2) ** CATMULL_ROM_ALPHA
        s = s1 + (t - self.t[k]) / (self.t[k + 1] - self.t[k]) * (s2 - s1)

        def lerp(a, b, sa, sb):
            return ((sb - s) * a + (s - sa) * b) / (sb - sa)

        # Barry and Goldman's pyramid: three linear blends, two, then one.
        a1, a2, a3 = lerp(p0, p1, s0, s1), lerp(p1, p2, s1, s2), lerp(p2, p3, s2, s3)
        b1, b2 = lerp(a1, a2, s0, s2), lerp(a2, a3, s1, s3)
        return lerp(b1, b2, s1, s2)


class Track:
    """One parameter's keys and how it moves between them."""

    def __init__(self, key: str, motion: str, times: list[float], values: list):
        self.key, self.motion = key, motion
        self.times = times
        self.keys = values  # as given: held exactly before the first and after the last time
        self.vector = isinstance(values[0], tuple)
        y = np.array([v if self.vector else (v,) for v in values], dtype=np.float64)
        t = np.array(times, dtype=np.float64)
        if motion == "path":
            self.curve = _CatmullRom(t, y)
        elif motion == "angle":
            self.curve = _Monotone(t, _unwrap(y[:, 0])[:, None])
        elif motion == "heading":
            polar = np.stack([_unwrap(np.degrees(np.arctan2(y[:, 1], y[:, 0]))), np.hypot(y[:, 0], y[:, 1])], axis=1)
            self.curve = _Monotone(t, polar)
        else:
            self.curve = _Monotone(t, y)

    def __call__(self, t: float):
        if t <= self.times[0]:
            return self.keys[0]
        if t >= self.times[-1]:
            return self.keys[-1]
        k = bisect.bisect_right(self.times, t) - 1
        if self.times[k] == t:
            return self.keys[k]
        value = self.curve(t, k)
        if self.motion == "angle":
            return _fold(float(value[0]))
        if self.motion == "heading":
            angle, length = math.radians(value[0]), value[1]
            return (length * math.cos(angle), length * math.sin(angle))
        return tuple(float(c) for c in value) if self.vector else float(value[0])


class Animation:
    """A scene with keyframes, resolvable at any time; ``scene`` is the scene without them."""

    def __init__(self, scene: Scene):
        self.scene = copy.deepcopy(scene)
        self.scene.keyframes = []
        keyed: dict[str, tuple[list[float], list]] = {}
        for keyframe in scene.keyframes:
            for key, value in keyframe.values.items():
                times, values = keyed.setdefault(key, ([], []))
                times.append(keyframe.t)
                values.append(value)
        self.tracks = [Track(key, keyframe_motion(scene, key), times, values) for key, (times, values) in keyed.items()]

    def refuse(self, keys, option: str) -> None:
        """A ParamError if a key the caller sets itself (``option``: --set, --vary) is keyframed:
        the keyframes would silently win over it."""
        animated = {track.key for track in self.tracks}
        for key in keys:
            if key in animated:
                raise ParamError(f"{option} {key}: the scene's keyframes animate {key}: allowed only keys "
                                 "no keyframe names (change the keyframes instead)")

    def _values_at(self, t: float, values: dict | None) -> dict:
        return {**{track.key: track(t) for track in self.tracks}, **(values or {}), "time": t}

    def _at(self, t: float, error: ParamError) -> ParamError:
        return ParamError(f"{KEYFRAMES} at t = {t:g}: {error}" if self.tracks else str(error))

    def scene_at(self, t: float, values: dict | None = None) -> Scene:
        """The scene at time ``t`` (its ``time`` set to t) with every keyframed parameter resolved and
        ``values`` (keys no keyframe names) set; validated."""
        try:
            return set_params(self.scene, self._values_at(t, values))
        except ParamError as e:
            raise self._at(t, e) from None

    def check(self, times) -> None:
        """The ParamError ``scene_at`` would raise at the first of ``times`` whose scene is not valid,
        found on one scratch scene: only what the keyframes change is checked again each time."""
        scratch = copy.deepcopy(self.scene)
        for t in times:
            try:
                set_in_place(scratch, self._values_at(t, None))
            except ParamError as e:
                raise self._at(t, e) from None
