"""``wgpu-ocean sweep``: one image for every combination of parameter values, and a JSON index.

``--vary KEY=V1,V2,...`` (repeatable) lists the values of one parameter; the images are the cross
product, the last --vary changing fastest, numbered from 0 through the --out pattern. Image i is
``render`` of the scene with that combination set (``index.json``'s ``set`` lists the --set items
that reproduce it) and its keyframes resolved at its time. Every combination is validated before
anything renders; the images are a PNG sequence, so an interrupted sweep resumes like animate's.
The index is written last, beside the images unless --index says where.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
from pathlib import Path

from .animate import add_farm_arguments, open_output, render_sequence, run_farm, sequence_state
from .arguments import add_size_argument
from .io import check_output, write_text
from .outputs import PngSequence
from .params import ParamError, check_surface_keys, find_scene, parse_value_list, surface_of

INDEX_NAME = "index.json"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--vary", action="append", required=True, metavar="KEY=V1,V2,...",
                        help="values of one parameter, e.g. sky.time_of_day=6,9,12 or camera.position=[0,4,70],[0,10,50]")
    add_size_argument(parser)
    parser.add_argument("--out", required=True, metavar="DIR/%03d.png", help="PNG pattern of the images")
    parser.add_argument("--index", type=Path, metavar="FILE.json",
                        help=f"where the JSON index goes (default: {INDEX_NAME} beside the images)")
    add_farm_arguments(parser)


def parse_vary(items: list[str]) -> dict[str, list]:
    varied = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key or not text.strip():
            raise ParamError(f"--vary {item!r} is malformed: allowed KEY=V1,V2,..., e.g. sky.time_of_day=6,9,12")
        if key in varied:
            raise ParamError(f"--vary {key} is given twice: allowed once per key")
        try:
            varied[key] = parse_value_list(key, text.strip())
        except ParamError as e:
            raise ParamError(f"--vary {key}: {e}") from None
    return varied


def _set_text(value) -> str:
    """A value as --set writes it."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return ",".join(_set_text(v) for v in value)
    return repr(value)


def run(args, animation) -> int:
    varied = parse_vary(args.vary)
    animation.refuse(varied, "--vary")
    # What --set refuses, --vary does too: a key that acts on none of the surface models the images
    # have (the scene's, or those --vary water.surface gives).
    surfaces = varied.get("water.surface", [animation.scene.water.surface])
    for key in varied:
        if not any(surface_of(key) in (None, surface) for surface in surfaces):
            check_surface_keys(animation.scene, [key], "--vary ")
    sequence = open_output(args.out, *args.size, math.prod(len(v) for v in varied.values()))
    if not isinstance(sequence, PngSequence):
        raise ParamError(f"--out {args.out} is not allowed: sweep writes PNG images, e.g. sweep/%03d.png")
    index_path = check_output(args.index or sequence.path(0).parent / INDEX_NAME, "--index", ".json")
    combinations = [dict(zip(varied, values)) for values in itertools.product(*varied.values())]
    scenes = []
    for values in combinations:
        try:
            scenes.append(animation.scene_at(values.get("time", animation.scene.time), values))
        except ParamError as e:
            raise ParamError(f"--vary {', '.join(f'{k}={_set_text(v)}' for k, v in values.items())}: {e}") from None
    index = {
        "scene": str(find_scene(args.scene).resolve()) if args.scene else None, "set": args.overrides,
        "width": args.size[0], "height": args.size[1], "vary": varied,
        "images": [{"file": os.path.relpath(sequence.path(i), index_path.parent), "values": values,
                    "set": [f"{k}={_set_text(v)}" for k, v in values.items()]}
                   for i, values in enumerate(combinations)],
    }
    what = f"{len(scenes)} images ({' x '.join(str(len(v)) for v in varied.values())}, {args.size[0]}x{args.size[1]}) to {args.out}"
    code = run_farm(args, lambda farm: render_sequence(farm, scenes, sequence, args, "sweep"), what,
                    lambda: sequence_state(sequence, range(len(scenes))), len(scenes))
    if code == 0:
        write_text(index_path, json.dumps(index, indent=2) + "\n", "--index", ".json")
        print(f"wrote {index_path}")
    return code
