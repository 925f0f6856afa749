"""The one parameter model of a scene.

Every tunable number lives in ``schema.py`` exactly once, as a dataclass field declared with
``param(default, doc, lo, hi)``. The TOML loader, ``--set`` overrides, validation, the ImGui
panel (``param_specs``/``get_param``/``set_param``) and the README table (``params_markdown``,
printed by ``python -m wgpu_ocean.params``) are all derived from these declarations, so adding
a field there is the whole job of adding a parameter.

The rooms, each importing only those above it:

- ``schema.py``: the dataclasses (what a newcomer edits), ``default_scene``, MOTIONS.
- ``fields.py``: ParamError, and which field a dotted key names (``sky.time_of_day``,
  ``waves.0.amplitude``, ``objects.1.scale``, ``time``).
- ``values.py``: coercion to the stored types, ranges, the cross-field rules, the keyframes' checks.
- ``toml_io.py``: scenes from and to TOML files.
- ``keys.py``: get and set by key, ``--set`` overrides, the specs of the panel and the README table.

Functions here never mutate the scene they are given (``validate`` only reads it).
"""

from ..constants import MAX_WAVES
from .fields import ParamError, shown, surface_of
from .keys import (ParamSpec, apply_overrides, get_param, override_keys, param_specs, params_markdown,
                   parse_value_list, set_in_place, set_param, set_params)
from .schema import (ADDED_SURFACE_COMPONENTS, KEYFRAMES, MAX_CAMERA_COORDINATE, MOTIONS, SURFACE_COMPONENTS, SURFACE_MODELS, SURFACE_SECTIONS, CameraParams, FoamParams,
                     FogParams, Keyframe, ObjectParams, RipplesParams, Scene, SkyParams, SpectrumParams, TerrainParams, WaterParams,
                     WaveParams, default_scene)
from .toml_io import find_scene, load_scene, scene_description, scene_from_dict, scene_to_toml, shipped_scenes
from .values import check_surface_keys, keyframe_motion, validate

__all__ = [
    "ADDED_SURFACE_COMPONENTS", "KEYFRAMES", "MAX_CAMERA_COORDINATE", "MAX_WAVES", "MOTIONS", "SURFACE_COMPONENTS", "SURFACE_MODELS", "SURFACE_SECTIONS", "CameraParams", "FoamParams",
    "FogParams", "Keyframe",
    "ObjectParams", "ParamError", "ParamSpec", "RipplesParams", "Scene", "SkyParams", "SpectrumParams", "TerrainParams", "WaterParams",
    "WaveParams", "apply_overrides", "check_surface_keys", "default_scene", "find_scene", "get_param", "keyframe_motion", "load_scene", "override_keys",
    "param_specs", "params_markdown", "parse_value_list", "scene_description", "scene_from_dict", "scene_to_toml",
    "set_in_place", "set_param", "set_params", "shipped_scenes", "shown", "surface_of", "validate",
]
