"""The parameter dataclasses: every tunable number of a scene, declared once, with its default,
range, doc and motion. This is the file to edit to add a parameter (see the package docstring).

Conventions:
- Vectors are tuples of floats; ``lo``/``hi`` bound each component.
- Every float must be finite, ranged or not.
- Colours are display (sRGB-encoded) values, as in the original.
- A string parameter with ``choices`` takes one of them (``water.surface``); one without is a file
  path, set only in the scene file.
- The dataclasses are mutable so the viewer can animate fields in place; whoever writes values
  it did not get from this package calls ``validate``.
- ``[[keyframes]]`` hold values of parameters at scene times; they are not parameters
  themselves. Each field says how it moves between keyframes (``motion``, see MOTIONS);
  keyframes.py interpolates. Only float parameters and float vectors can be keyframed.
"""

from dataclasses import MISSING, dataclass, field
from typing import Any


# Beyond this the eye's height (which reaches the GPU in float32) costs the sky and water their
# precision; x and z are camera-relative and would go further, but one range holds all three.
MAX_CAMERA_COORDINATE = 1e6
# Positions, scales and directions of everything else: the renderer squares them (lengths,
# distances, matrix products) in float32, whose 3.4e38 a 1e300 overflows into inf and NaN (the
# object vanished without a word); at 1e6 float32 still resolves 1/16 m and the squares are 1e12.
MAX_WORLD_COORDINATE = 1e6

# How a keyframed parameter moves between its keyframes (keyframes.py implements each).
MOTIONS = {
    "smooth": "monotone cubic per component: never overshoots its keys, so it stays in range",
    "angle": "degrees, the short way round (keys unwrapped to within 180 of the previous one)",
    "path": "a point on a centripetal Catmull-Rom spline through the keys",
    "heading": "an xz direction: its angle the short way round, its length smoothly",
}
KEYFRAMES = "keyframes"  # the Scene field that holds them


def param(default: Any, doc: str, lo: float | None = None, hi: float | None = None, motion: str = "smooth",
          choices: tuple[str, ...] | None = None, surface: str | None = None) -> Any:
    """A parameter field; ``default=MISSING`` makes it required. ``motion``: one of MOTIONS.
    ``choices``: the values a string parameter may take. ``surface``: the one surface model
    (SURFACE_MODELS) it acts on, if it does nothing under the other (see also SURFACE_SECTIONS)."""
    return field(default=default, metadata={"doc": doc, "range": (lo, hi), "motion": motion, "choices": choices,
                                            "surface": surface})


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
    time_of_day: float = param(9.0, "hours; the sun rises in the east (+X) at 6, stands overhead at 12 and sets "
                               "in the west (-X) at 18", 0.0, 24.0)
    cloud_proportion: float = param(0.6, "share of the sky that is cloud", 0.0, 1.0)
    overcast: float = param(0.0, "overcast strength: greys the sky towards the cloud intensity", 0.0, 1.0)
    sun_horizon_darkness: float = param(0.25, "how far the horizon colour is darkened towards black", 0.0, 1.0)
    sun_shininess: float = param(50.0, "Phong exponent of the sun disc and of its highlight on the water", 0.0, 200.0)
    sun_strength: float = param(1.0, "brightness of the sun disc and of its highlight on the water", 0.0, 1.0)
    animate: bool = param(False, "advance the time of day in the viewer")
    seconds_per_hour: float = param(1.0, "real seconds per simulated hour while animating", 0.0, 60.0)
    cubemap_size: int = param(256, "sky cubemap face size in texels (the original used 2048; 256 is where the error curve flattens, see docs/performance.md)", 64, 2048)
    seed: int = param(6, "seed of the procedural star and nebula cubemaps (6: its clouds veil the default view as the original's did)", 0)


@dataclass
class FogParams:
    color: tuple[float, float, float, float] = param(
        (1.0, 1.0, 1.0, 0.1), "fog colour at noon (RGBA, A = density); RGB fades with the sun height", 0.0, 1.0
    )
    near: float = param(0.0, "distance where fog starts, as a fraction of camera.far (<= fog.far)", 0.0, 1.0)
    far: float = param(1.0, "distance of full fog density, as a fraction of camera.far", 0.0, 1.0)


# The water's surface components (wgpu_ocean/surface/: their registry, COMPONENTS, checks it agrees
# with this) and their parameters: the sections whose every parameter acts on that one alone
# (single fields say so with param(surface=)). The original's Gerstner waves, the FFT spectrum sea.
SURFACE_COMPONENTS = {"gerstner": ("waves",), "spectrum": ("spectrum",)}
SURFACE_MODELS = tuple(SURFACE_COMPONENTS)
# Components added to whichever surface lies beneath, each switched on by its own section: the
# ripples that floating objects and the camera send out.
ADDED_SURFACE_COMPONENTS = {"ripples": ("ripples",)}
SURFACE_SECTIONS = {section: name for name, sections in SURFACE_COMPONENTS.items() for section in sections}


@dataclass
class WaterParams:
    surface: str = param("gerstner", "the water's shape: gerstner (the original's [[waves]], bumps and bounce) or "
                         "spectrum (the FFT sea of the spectrum section)", choices=SURFACE_MODELS)
    clarity: float = param(0.3, "how much of the refracted scene shows through the water", 0.0, 1.0)
    tint_depth: float = param(0.1, "depth difference over which the tint goes from shallow to deep", 0.0, 1.0)
    soft_edge_depth: float = param(0.05, "depth difference over which the water fades out at shores", 0.0, 1.0)
    bump_scale: float = param(0.02, "heightmap noise sample scale (bump roughness)", 0.0, 1.0, surface="gerstner")
    bump_height: float = param(1.0, "heightmap displacement scale (bump steepness)", 0.0, 10.0, surface="gerstner")
    bounce_amplitude: float = param(0.1, "height of the whole surface's vertical bounce", 0.0, 10.0, surface="gerstner")
    bounce_phase: float = param(0.0, "bounce phase in cycles: y += amplitude * sin(2 pi phase)", 0.0, 1.0, surface="gerstner")
    bounce_period: float = param(3.0, "seconds per bounce cycle; 0 stops the bounce advancing", 0.0, 60.0, surface="gerstner")
    geometry: str = param("pixel", "how the water's shape is found: pixel (each pixel's view ray solved against the "
                          "surface in the composite) or grid (the projected grid drawn as triangles, the original's way)",
                          choices=("pixel", "grid"))
    grid: int = param(513, "projected-grid vertices per side (water.geometry = grid)", 2, 2049)
    ray_steps: int = param(64, "probes per pixel of the per-pixel solve at most, marching and refining (water.geometry "
                           "= pixel; 64: see docs/performance.md)", 4, 256)
    animate: bool = param(True, "advance wave time and bounce in the viewer")
    local_scale: float = param(0.5, "resolution scale of the local reflection/refraction targets (0.5: under 1/255 RMSE, see docs/performance.md)", 0.25, 1.0)
    vertex_normals: bool = param(False, "the original's normals: finite differences of neighbouring grid vertices "
                                 "(false: exact per-pixel normals, independent of the grid)")
    subsurface: float = param(0.0, "strength of the sunlight through thin crests, seen towards the sun "
                              "(0 keeps the original's look)", 0.0, 4.0)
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
                                           -MAX_WORLD_COORDINATE, MAX_WORLD_COORDINATE, motion="heading")


MIN_PATCH_LENGTH = 0.25  # m, the smallest cascade patch side set by hand


@dataclass
class SpectrumParams:
    """The FFT spectrum sea (wgpu_ocean/spectrum/): wind sea, swell, depth and the cascades that sample it."""

    wind_speed: float = param(10.0, "U10, wind speed 10 m above the sea in m/s (0: no wind sea, only the swell)", 0.0, 40.0)
    wind_direction: float = param(90.0, "degrees; where the wind and its sea travel towards (0 = +X, 90 = +Z)", -360.0, 360.0)
    fetch: float = param(1e5, "m of open water the wind has blown over (JONSWAP growth laws; fully developed, "
                         "Pierson-Moskowitz, past about 2.3e4 U10^2 / g)", 100.0, 1e7)
    gamma: float = param(3.3, "peak enhancement of a young sea (3.3: the JONSWAP mean); it relaxes towards 1 "
                         "(Pierson-Moskowitz) as the sea develops", 1.0, 7.0)
    spread: float = param(1.0, "angular width of the wind sea relative to Donelan-Banner spreading "
                          "(below 1: longer crests)", 0.1, 4.0)
    swell_height: float = param(0.5, "significant height 4 sqrt(m0) of the swell in m (0: none)", 0.0, 10.0)
    swell_period: float = param(10.0, "peak period of the swell in s", 2.0, 30.0)
    swell_direction: float = param(60.0, "degrees; where the swell travels towards (0 = +X, 90 = +Z)", -360.0, 360.0)
    swell_spread: float = param(50.0, "swell spreading exponent s of cos^2s(theta / 2) (Goda: 25 young swell, "
                                "75 long-travelled)", 1.0, 200.0)
    depth: float = param(1000.0, "water depth in m: finite-depth dispersion and the TMA depth factor", 0.1, 1e4)
    choppiness: float = param(1.0, "lambda: horizontal displacement scale (0: heights only; crests fold past about 1)", 0.0, 3.0)
    bound_waves: float = param(1.0, "second-order bound waves (Tayfun 1980): 1 gives the crest-trough asymmetry "
                               "(skewness) of Fedele & Tayfun 2009 for the sea's steepness and bandwidth; 0 a linear "
                               "sea; the choppy displacement is its quadrature field, so choppiness 0 stays linear", 0.0, 2.0)
    cascades: int = param(4, "number of FFT cascades (patches), each band-limited to its own wavenumber annulus", 1, 4)
    patch_lengths: tuple[float, float, float, float] = param(
        (0.0, 0.0, 0.0, 0.0), "side in m of each cascade's square patch, the first `cascades` decreasing, each at "
        f"least {MIN_PATCH_LENGTH} (all 0: from the spectrum, the largest 8 peak wavelengths)", 0.0, 20000.0)
    resolution: int = param(256, "FFT size N: texels per patch side, a power of two", 64, 512)
    seed: int = param(1, "seed of the initial spectrum's Gaussian amplitudes", 0)
    loop_period: float = param(1000.0, "s after which the sea repeats exactly (frequencies are quantised to it)", 60.0, 1e5)


@dataclass
class FoamParams:
    """Foam on the spectrum sea's folding crests (whitecaps) and where the water is shallow over objects."""

    whitecaps: float = param(1.0, "opacity of the whitecap foam where the spectrum sea's crests break (0: none; "
                             "the Gerstner waves make none)", 0.0, 1.0, surface="spectrum")
    coverage: float = param(1.0, "whitecap cover relative to the observed W = 3.84e-6 U10^3.41 (Monahan & "
                            "O'Muircheartaigh 1980; 1 % at 10 m/s, 10 % at 20), trails included (0: no breaking)", 0.0, 10.0,
                            surface="spectrum")
    lifetime: float = param(2.0, "s a whitecap takes to fade after its crest has passed (the trail behind crests; "
                            "0: only where a crest breaks now)", 0.0, 6.0, surface="spectrum")
    shore: float = param(0.0, "opacity of the foam where the water is shallow over an object or the shore "
                         "(0 keeps the original's look)", 0.0, 1.0)
    shore_depth: float = param(0.03, "depth difference (fractions of camera.far, as water.tint_depth) over which "
                               "the shoreline foam fades out", 0.001, 1.0)
    color: tuple[float, float, float] = param((0.92, 0.95, 0.97), "foam colour in full sunlight (RGB display "
                                              "values), half-Lambert lit as the objects", 0.0, 1.0)


@dataclass
class RipplesParams:
    """Ring waves that floating objects and the camera send over the sea beneath (surface/ripples.py)."""

    strength: float = param(0.0, "m of ring height, at a source's edge, per m/s it moves up or down through the water "
                            "(0: no ripples)", 0.0, 1.0)
    wavelength: float = param(0.3, "m between the rings' crests: their frequency and speeds follow the "
                              "capillary-gravity dispersion omega^2 = g k + (tension / density) k^3", 0.005, 5.0)
    lifetime: float = param(8.0, "s a ring travels before it has faded out", 0.5, 60.0)
    viscosity: float = param(1e-6, "kinematic viscosity in m^2/s: rings die away as exp(-2 viscosity k^2 t) "
                             "(1e-6: clean water; more stands for a surface film)", 0.0, 0.01)
    surface_tension: float = param(0.074, "N/m, sea water's (0: pure gravity waves)", 0.0, 0.2)
    camera_radius: float = param(0.5, "m: the eye disturbs the water while the surface is within this distance "
                                 "of it (0: never)", 0.0, 10.0)


@dataclass
class TerrainParams:
    enabled: bool = param(True, "draw the procedural mountain terrain")
    seed: int = param(7, "seed of the terrain heightfield", 0)
    height: float = param(12.0, "peak height above the sea floor base", 0.0, 100.0)
    size: float = param(60.0, "side of the square heightfield in world units", 1.0, 1000.0)
    center: tuple[float, float] = param((0.0, 20.0), "xz centre of the heightfield", -MAX_WORLD_COORDINATE,
                                        MAX_WORLD_COORDINATE, motion="path")
    resolution: int = param(257, "heightfield vertices per side", 17, 1025)
    detail_error: float = param(1.0, "pixels of height error allowed where the terrain is seen directly: each tile "
                                "is drawn at the coarsest level within it (0: every vertex everywhere)", 0.0, 100.0)
    through_water_error: float = param(16.0, "pixels of height error allowed where the terrain is seen only through "
                                       "the water (the refraction, the seabed below the waves): coarser levels "
                                       "are drawn up to it (elsewhere terrain.detail_error)", 0.0, 1000.0)
    reflection_error: float = param(4.0, "pixels of height error allowed in the water's local reflection (pixels of "
                                    "its target, water.local_scale of the screen), which the waves distort and the "
                                    "Fresnel term dims: coarser levels are drawn up to it", 0.0, 1000.0)


@dataclass
class ObjectParams:
    """A mesh from an OBJ or glTF file. The loader stores ``path`` absolute (see ``scene_from_dict``)."""

    path: str = param(MISSING, "mesh file: OBJ, or glTF (.glb, .gltf); relative paths are resolved against the scene file's folder")
    position: tuple[float, float, float] = param((0.0, 0.0, 0.0), "world position", -MAX_WORLD_COORDINATE,
                                                 MAX_WORLD_COORDINATE, motion="path")
    scale: tuple[float, float, float] = param((1.0, 1.0, 1.0), "per-axis scale", -MAX_WORLD_COORDINATE, MAX_WORLD_COORDINATE)
    color: tuple[float, float, float] = param((0.6, 0.6, 0.6), "base colour (RGB)", 0.0, 1.0)
    mass: float = param(1000.0, "kg, for a floating object: with the water-plane area of its footprint it sets the "
                        "natural period of its heave, pitch and roll (0: it rides the surface exactly)", 0.0, 1e7)
    damping: float = param(0.5, "a floating object's damping ratio (1: critically damped; below 1 it overshoots "
                           "waves near its natural period)", 0.01, 4.0)
    # Declared last: below this line, ``float`` in an annotation would name this field, not the type.
    float: bool = param(False, "ride the water: heave, pitch and roll from the surface under the object's "
                        "footprint, smoothed by mass and damping (position y: its height above the mean surface)")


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
    foam: FoamParams = field(default_factory=FoamParams)
    ripples: RipplesParams = field(default_factory=RipplesParams)
    time: float = param(0.0, "wave animation time in seconds", 0.0, 1e9)
    objects: list[ObjectParams] = field(default_factory=list)
    keyframes: list[Keyframe] = field(default_factory=list)


def default_scene() -> Scene:
    """The original wave-tool scene."""
    return Scene()
