"""How long a large OBJ file takes to load: ``python -m wgpu_ocean.bench.obj_load [--side 318]
[--repeats 5] [--json FILE.json]``.

The file is a side x side vertex grid over a wavy surface, 2 (side - 1)^2 triangles (200,978 at the
default side), loaded ``--repeats`` times through ``meshes.load_obj`` as a scene's object is: the read,
trimesh's parse, the checks obj.py adds and the vertex normals. The wall time's median, p10 and p90
are the figure. A shared machine's load moves such a time by several times, so it is measured here
and not held to a limit in a unit test; tests/test_obj.py checks what the same file loads into.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ..arguments import EXIT_USAGE, OneLineParser, at_least
from ..io import OutputError, check_output, write_text
from .harness import percentiles

DEFAULT_SIDE = 318  # 200,978 triangles: the size the project promises to load


def grid_obj(side: int) -> bytes:
    """A side x side vertex grid over a wavy surface: 2 (side - 1)^2 triangles, counter-clockwise from +Y."""
    x, z = np.meshgrid(np.linspace(0, 1, side), np.linspace(0, 1, side))
    y = 0.1 * np.sin(6 * x) * np.cos(5 * z)
    i = np.arange(side * side).reshape(side, side) + 1
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    faces = np.stack([a, c, b, b, c, d], axis=1).reshape(-1, 3)
    text = "".join("v %.6f %.6f %.6f\n" % p for p in zip(x.ravel(), y.ravel(), z.ravel()))
    return (text + "".join("f %d %d %d\n" % tuple(f) for f in faces)).encode()


def time_loads(side: int, repeats: int) -> dict:
    """The grid file's size and its load times (s) over ``repeats`` loads."""
    from ..meshes import load_obj

    with tempfile.TemporaryDirectory(prefix="wgpu-ocean-obj-") as folder:
        path = Path(folder) / "grid.obj"
        path.write_bytes(grid_obj(side))
        seconds = []
        for _ in range(repeats):
            start = time.perf_counter()
            geometry = load_obj(str(path))
            seconds.append(time.perf_counter() - start)
        return {"side": side, "triangles": len(geometry.indices) // 3, "bytes": path.stat().st_size,
                "repeats": repeats, "load_s": percentiles(seconds)}


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="python -m wgpu_ocean.bench.obj_load", description="time loading a large OBJ file")
    parser.add_argument("--side", type=at_least(2, "vertices"), default=DEFAULT_SIDE,
                        help=f"vertices per side of the grid (default {DEFAULT_SIDE}: 200,978 triangles)")
    parser.add_argument("--repeats", type=at_least(1, "loads"), default=5, help="loads timed (default 5)")
    parser.add_argument("--json", type=Path, metavar="FILE.json", help="write the figure as JSON here")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        out = check_output(args.json, "--json", ".json") if args.json else None
        report = time_loads(args.side, args.repeats)
        load = report["load_s"]
        print(f"{report['triangles']:,} triangles ({report['bytes'] / 2**20:.1f} MiB): load median {load['median']:.2f} s "
              f"(p10 {load['p10']:.2f}, p90 {load['p90']:.2f}) over {args.repeats}")
        if out:
            print(f"wrote {write_text(out, json.dumps(report, indent=2) + chr(10), '--json', '.json')}")
    except (OutputError, ValueError) as error:
        print(f"wgpu-ocean: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":
    sys.exit(main())
