"""Keyframes: TOML spellings and round trip, the one-line errors, and each motion's curve."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from wgpu_ocean import params as P
from wgpu_ocean.keyframes import Animation, Track
from wgpu_ocean.params.fields import leaves

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

KEYED = """
[[keyframes]]
t = 0
sky.time_of_day = 7
camera.position = [0, 4, 70]
camera.yaw = 170

[[keyframes]]
t = 2.5
"camera.position" = [6, 8, 60]

[[keyframes]]
t = 5
sky = { time_of_day = 17 }
camera.position = [10, 5, 50]
camera.yaw = -170
waves.1.direction = [0, 1]
"""


def keyed_scene() -> P.Scene:
    return P.scene_from_dict(tomllib.loads(KEYED))


def test_every_toml_spelling_flattens_to_dotted_keys():
    frames = keyed_scene().keyframes
    assert [k.t for k in frames] == [0.0, 2.5, 5.0]
    assert frames[0].values == {"sky.time_of_day": 7.0, "camera.position": (0.0, 4.0, 70.0), "camera.yaw": 170.0}
    assert frames[1].values == {"camera.position": (6.0, 8.0, 60.0)}
    assert frames[2].values["sky.time_of_day"] == 17.0 and frames[2].values["waves.1.direction"] == (0.0, 1.0)


def test_keyframes_survive_a_toml_round_trip(tmp_path):
    scene = keyed_scene()
    path = tmp_path / "keyed.toml"
    path.write_text(P.scene_to_toml(scene))
    assert P.load_scene(path) == scene
    assert P.scene_to_toml(P.default_scene()).count("keyframes") == 1  # an empty array, nothing more


@pytest.mark.parametrize("toml, names", [
    ("[[keyframes]]\nt = 1\n[[keyframes]]\nt = 1", "keyframes.1.t = 1 is not after keyframes.0.t = 1"),
    ("[[keyframes]]\nt = 2\n[[keyframes]]\nt = 1", "increasing order"),
    ("[[keyframes]]\nt = 1\nsky.time_of_dya = 3", "unknown key 'sky.time_of_dya'"),
    ("[[keyframes]]\nt = 1\nsky.time_of_day = 30", "sky.time_of_day = 30 is out of range: allowed 0..24"),
    ("[[keyframes]]\nt = 1\nfog.color = [1, 1, 1]", "is not a 4-vector"),
    ("[[keyframes]]\nt = 1\nwater.grid = 129", "water.grid is an integer and cannot be keyframed"),
    ("[[keyframes]]\nt = 1\nterrain.enabled = false", "terrain.enabled is a boolean and cannot be keyframed"),
    ("[[keyframes]]\nt = 1\ntime = 4", "time cannot be keyframed"),
    ("[[keyframes]]\nt = 1\nwaves.4.amplitude = 0.1", "bad index '4'"),
    ("[[keyframes]]\nt = 1\ncamera = 3", "unknown key 'camera' (use camera.KEY"),
    ("[[keyframes]]\nsky.time_of_day = 3", "keyframes.0.t is missing"),
    ("[[keyframes]]\nt = -1", "keyframes.0.t = -1 is out of range"),
    ("[[keyframes]]\nt = 'noon'", "is not a number"),
    ("[[keyframes]]\nt = 1\ncamera.fov = 50\n\"camera.fov\" = 60", "camera.fov is given twice"),
    ("keyframes = 5", "is not an array"),
])
def test_bad_keyframes_name_what_and_where(toml, names):
    with pytest.raises(P.ParamError) as error:
        P.scene_from_dict(tomllib.loads(toml))
    assert names in str(error.value) and "\n" not in str(error.value)


def test_every_parameter_moves_in_a_known_way():
    for key, owner, f in leaves(P.default_scene()):
        assert f.metadata["motion"] in P.MOTIONS, key


def test_a_set_key_that_keyframes_animate_is_refused():
    with pytest.raises(P.ParamError, match="--set camera.yaw: the scene's keyframes animate camera.yaw"):
        Animation(keyed_scene()).refuse(["time", "camera.yaw"], "--set")
    Animation(keyed_scene()).refuse(["time", "camera.fov"], "--set")


def test_values_hold_outside_the_keys_and_hit_them_at_their_times():
    animation = Animation(keyed_scene())
    assert animation.scene_at(0.0).sky.time_of_day == 7.0
    assert animation.scene_at(99.0).sky.time_of_day == 17.0
    at_key = animation.scene_at(2.5)
    assert at_key.camera.position == (6.0, 8.0, 60.0) and at_key.time == 2.5
    assert animation.scene_at(1.0).keyframes == []
    # waves.1.direction has one key (at t = 5): it holds that value at every time.
    assert animation.scene_at(1.0).waves[1].direction == (0.0, 1.0)


def sample(track: Track, t0: float, t1: float, n: int = 2001) -> np.ndarray:
    return np.array([track(t) for t in np.linspace(t0, t1, n)], dtype=np.float64)


def test_smooth_tracks_never_overshoot_and_have_no_kinks():
    rng = np.random.default_rng(3)
    for _ in range(20):
        times = list(np.cumsum(rng.uniform(0.2, 2.0, size=6)))
        values = list(rng.uniform(0.0, 1.0, size=6))
        values[3] = values[2]  # a flat stretch must stay flat
        track = Track("sky.overcast", "smooth", times, values)
        for k in range(5):
            piece = sample(track, times[k], times[k + 1], 200)
            lo, hi = sorted((values[k], values[k + 1]))
            assert piece.min() >= lo - 1e-12 and piece.max() <= hi + 1e-12
            assert np.all(np.diff(piece) * np.sign(values[k + 1] - values[k]) >= -1e-12), "monotone between keys"
        for k in range(1, 5):  # equal slopes either side of each inner key
            eps = 1e-6
            left = (track(times[k]) - track(times[k] - eps)) / eps
            right = (track(times[k] + eps) - track(times[k])) / eps
            assert abs(left - right) < 1e-3 * max(1.0, abs(left))
    two = Track("sky.overcast", "smooth", [0.0, 2.0], [0.2, 0.6])
    assert two(0.5) == pytest.approx(0.3) and two(1.5) == pytest.approx(0.5), "two keys: a constant rate"


def test_angles_go_the_short_way_round_and_stay_in_range():
    yaw = Track("camera.yaw", "angle", [0.0, 1.0], [170.0, -170.0])
    middle = yaw(0.5)
    assert math.cos(math.radians(middle)) == pytest.approx(-1.0), "through 180, not through 0"
    many = Track("camera.yaw", "angle", [0.0, 1.0, 2.0, 3.0, 4.0, 5.0], [0.0, 120.0, 240.0, 0.0, 120.0, 240.0])
    path = sample(many, 0.0, 5.0)
    assert path.min() >= -360.0 and path.max() <= 360.0
    unwrapped = np.degrees(np.unwrap(np.radians(path)))
    assert np.all(np.diff(unwrapped) >= -1e-9), "keeps turning one way through two full turns"
    assert unwrapped[-1] - unwrapped[0] == pytest.approx(600.0)


def test_headings_turn_by_angle_keeping_their_length():
    heading = Track("waves.0.direction", "heading", [0.0, 1.0], [(1.0, 0.0), (0.0, 2.0)])
    x, z = heading(0.5)
    assert math.degrees(math.atan2(z, x)) == pytest.approx(45.0)
    assert math.hypot(x, z) == pytest.approx(1.5)
    back = Track("waves.0.direction", "heading", [0.0, 1.0], [(1.0, -0.1), (1.0, 0.1)])
    assert back(0.5)[0] == pytest.approx(1.005, abs=1e-3), "across the +x axis, not the long way round"


def test_paths_pass_through_their_keys_smoothly():
    times = [0.0, 1.0, 3.0, 4.0]
    points = [(0.0, 4.0, 70.0), (10.0, 6.0, 60.0), (10.0, 6.0, 60.0), (0.0, 20.0, 0.0)]
    path = Track("camera.position", "path", times, points)
    for t, p in zip(times, points):
        assert path(t) == p
    assert path(2.0) == (10.0, 6.0, 60.0), "a repeated key holds still between its two times"
    curve = np.array([path(t) for t in np.linspace(0.0, 4.0, 4001)])
    assert np.isfinite(curve).all()
    assert np.max(np.linalg.norm(np.diff(curve, axis=0), axis=1)) < 0.1, "no jumps"
    line = Track("camera.position", "path", [0.0, 2.0], [(0.0, 0.0, 0.0), (4.0, 2.0, 0.0)])
    assert line(0.5) == pytest.approx((1.0, 0.5, 0.0)), "two keys: a straight line at a constant rate"


UNEVEN_CAMERA = """
[[keyframes]]
t = 0
camera.position = [0, 4, 70]
camera.pitch = -5
camera.yaw = -90
[[keyframes]]
t = 0.3
camera.position = [30, 4, 55]
camera.pitch = -20
[[keyframes]]
t = 0.4
camera.position = [31, 4, 54.5]
camera.pitch = -21
camera.yaw = -80
[[keyframes]]
t = 5
camera.position = [100, 4, 20]
camera.pitch = 10
camera.yaw = 60
"""


def crossing_segments(points: np.ndarray) -> bool:
    """Whether any two non-adjacent pieces of the polyline ``points`` (n, 2) cross."""
    a, b = points[:-1, None], points[1:, None]
    c, d = points[None, :-1], points[None, 1:]

    def side(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    cross = (side(a, b, c) * side(a, b, d) < 0) & (side(c, d, a) * side(c, d, b) < 0)
    return bool(np.any(np.triu(cross, 2)))


def test_a_camera_through_unevenly_spaced_keys_stays_between_them():
    """Keys 0.1 s and 1 m apart between others seconds and tens of metres apart: on a straight
    path the camera stays on the line between the two keys around it and never turns back, and
    its pitch and yaw stay between their keys' values (a uniform Catmull-Rom, or slopes that
    forget the keys' spacing, overshoot by metres and degrees there)."""
    scene = P.scene_from_dict(tomllib.loads(UNEVEN_CAMERA))
    keys, animation = scene.keyframes, Animation(scene)
    times = [k.t for k in keys]
    start, end = np.array([0.0, 4.0, 70.0]), np.array([100.0, 4.0, 20.0])
    along = (end - start) / np.dot(end - start, end - start)
    key_s = [float(np.dot(np.array(k.values["camera.position"]) - start, along)) for k in keys]
    pitches = [k.values["camera.pitch"] for k in keys]
    for k in range(len(times) - 1):
        cameras = [animation.scene_at(t).camera for t in np.linspace(times[k], times[k + 1], 120)]
        position = np.array([c.position for c in cameras])
        s = (position - start) @ along
        off_line = position - start - s[:, None] * (end - start)
        assert np.abs(off_line).max() < 1e-9, "a straight path leaves its line"
        assert s.min() >= key_s[k] - 1e-12 and s.max() <= key_s[k + 1] + 1e-12, (k, s.min(), s.max())
        assert np.all(np.diff(s) >= -1e-12), f"the camera turns back between keys {k} and {k + 1}"
        pitch = np.array([c.pitch for c in cameras])
        lo, hi = sorted(pitches[k:k + 2])
        assert pitch.min() >= lo - 1e-12 and pitch.max() <= hi + 1e-12, (k, pitch.min(), pitch.max())
    for (t0, lo), (t1, hi) in [((0.0, -90.0), (0.4, -80.0)), ((0.4, -80.0), (5.0, 60.0))]:  # yaw's keys
        yaw = np.array([animation.scene_at(t).camera.yaw for t in np.linspace(t0, t1, 120)])
        assert yaw.min() >= lo - 1e-12 and yaw.max() <= hi + 1e-12, (t0, yaw.min(), yaw.max())


def test_a_path_through_a_short_sharp_turn_makes_no_loop():
    """Between keys 0.2 m apart that turn sharply between keys 1 m and 10 m away, the camera's
    path does not cross itself (centripetal Catmull-Rom: Yuksel, Schaefer and Keyser 2011, "Parameterization
    and applications of Catmull-Rom curves", no cusps or self-intersections within a segment)."""
    points = [(0.0, 4.0, 0.0), (0.0, 4.0, 1.0), (0.2, 4.0, 1.05), (10.0, 4.0, 0.0)]
    path = Track("camera.position", "path", [0.0, 1.0, 2.0, 3.0], points)
    for k in range(3):
        piece = sample(path, float(k), float(k + 1), 400)[:, [0, 2]]
        assert not crossing_segments(piece), f"a loop between keys {k} and {k + 1}"


def test_a_cross_field_rule_broken_between_keys_is_one_error():
    scene = P.scene_from_dict(tomllib.loads(
        "[[keyframes]]\nt = 0\nfog.near = 0\nfog.far = 1\n[[keyframes]]\nt = 1\nfog.near = 0.9\nfog.far = 0.2"))
    with pytest.raises(P.ParamError, match="keyframes at t = 1: fog.near = 0.9 is greater than fog.far"):
        Animation(scene).scene_at(1.0)


def test_the_example_clip_is_valid_at_every_frame():
    from pathlib import Path

    from wgpu_ocean.animate import frame_times

    animation = Animation(P.load_scene(Path(__file__).resolve().parents[1] / "scenes" / "bay_day.toml"))
    assert {"sky.time_of_day", "camera.position", "camera.yaw"} <= {track.key for track in animation.tracks}
    scenes = [animation.scene_at(t) for t in frame_times(0.0, 30, 300)]
    assert scenes[0].sky.time_of_day == 7.0 and scenes[-1].sky.time_of_day == pytest.approx(18.0, abs=0.1)
