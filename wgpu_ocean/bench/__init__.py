"""``wgpu-ocean bench``: frame time per pass, the flat-pass floor, savings on/off, speed-versus-error
sweeps, and the soak.

The rooms: ``harness.py`` (timing animated frames, the floor, the creation counter), ``memory.py``
(resident memory over many frames), ``savings.py`` (each saving on and off), ``sweeps.py`` (settings
against image and geometric error, their Markdown tables), ``plots.py``. This module checks the
command line before the first frame and runs what it asks for.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..arguments import add_size_argument, at_least
from ..extras import require
from ..io import check_output, write_text
from ..params import apply_overrides
from .harness import CreationCounter, FlatFloor, print_times, time_alternating, time_frames
from .layers import layer_costs, print_layer_costs
from .plots import plot_sweeps
from .savings import SAVINGS, drawing_everything, saving_off
from .memory import print_soak, soak
from .sweeps import SWEEPS, run_sweep, sweep_markdown

# The original's cost choices; its sky was also re-rendered every frame (see run()).
FAITHFUL = ["sky.cubemap_size=2048", "water.geometry=grid", "water.grid=513", "water.vertex_normals=true",
            "terrain.through_water_error=0.5", "terrain.reflection_error=1"]
TURN = 0.1  # degrees of yaw a frame in the moving camera's timing (6 degrees a second at 60 Hz)
FAITHFUL_LABEL = ("sky every frame at 2048, 513 projected grid, finite-difference vertex normals, "
                  "the terrain as fine under the water as above")


def check_arguments(args) -> None:
    """Everything about the command line that can fail, checked before the first frame."""
    if args.plot and not args.sweep:
        raise ValueError("--plot needs --sweep: it plots the sweeps run")
    if args.soak and (args.sweep or args.savings or args.compare_faithful or args.compare_grid or args.layers):
        raise ValueError("--soak runs alone: leave out --sweep, --savings, --compare-faithful, --compare-grid and --layers")
    require("bench", "tqdm")
    if args.sweep or args.plot:
        require("bench", "matplotlib")  # the sweep plots; checked before minutes of sweeping
    if args.json:
        check_output(args.json, "--json", ".json")
    if args.plot:
        check_output(args.plot, "--plot", ".png")
    if args.sweep:
        try:
            Path(args.results).mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise ValueError(f"--results {args.results}: cannot make the folder: {error.strerror or error}") from None


def run(args, scene) -> int:
    from ..renderer import Renderer

    check_arguments(args)
    width, height = args.size
    renderer = Renderer(width, height, adapter=args.adapter)
    counter = CreationCounter(renderer.device)
    timing = renderer.stats.timing
    if args.soak:
        print(f"adapter: {renderer.ctx.description}; {width}x{height}; soak: {args.soak} frames after {args.warmup} warm-up")
        result = soak(renderer, scene, args.soak, args.warmup, counter)
        print_soak(result)
        if args.json:
            report = {"adapter": renderer.ctx.description, "size": [width, height], "soak": result}
            print(f"wrote {write_text(args.json, json.dumps(report, indent=2) + chr(10), '--json', '.json')}")
        return 0
    print(f"adapter: {renderer.ctx.description}; {width}x{height}; {args.frames} frames after {args.warmup} warm-up")
    if timing != "gpu-timestamps":
        print("per-pass GPU times: not available (no timestamp queries); frame times are CPU submit-to-done")
    if args.preset == "faithful":
        scene = apply_overrides(scene, FAITHFUL)
    floor = FlatFloor(renderer.device, width, height)
    for _ in range(3):
        floor.frame_ms()
    # The original drew every pass, its sky too, every frame.
    with drawing_everything(renderer, args.preset == "faithful"):
        main = time_frames(renderer, scene, args.frames, args.warmup, "frame", floor=floor, counter=counter)
    ratio = main["frame_ms"]["median"] / main["floor_ms"]["median"]
    report = {"adapter": renderer.ctx.description, "size": [width, height], "frames": args.frames, "timing": timing,
              "frame_ms": main["frame_ms"], "passes": main["passes"], "kept": main["kept"], "floor_ms": main["floor_ms"],
              "floor_ratio": ratio, "created_per_frame": main["created_per_frame"], "preset": args.preset}
    print_frame("frame", main)
    print(f"frame / floor: {ratio:.2f}x; objects created per steady frame: {main['created_per_frame']:.0f}")
    if main["kept"]:
        # The same frames while the camera turns: what depends on the view is drawn every frame.
        moving = time_frames(renderer, scene, args.frames, args.warmup, "camera turning", floor=floor, turn=TURN)
        moving["floor_ratio"] = moving["frame_ms"]["median"] / moving["floor_ms"]["median"]
        report["camera_turning"] = moving
        print_frame(f"frame, the camera turning {TURN} degrees a frame", moving)
        print(f"camera turning / floor: {moving['floor_ratio']:.2f}x")

    if args.savings:
        report["savings"] = time_savings(renderer, scene, args, counter)
    if args.compare_faithful and args.preset != "faithful":
        faithful = apply_overrides(scene, FAITHFUL)
        with drawing_everything(renderer):
            f = time_frames(renderer, faithful, args.frames, args.warmup, "preset faithful")
        report["faithful_frame_ms"] = f["frame_ms"]
        print_times(f"preset faithful ({FAITHFUL_LABEL})", f["frame_ms"])
    if args.layers:
        report["layers"] = layer_costs(renderer, scene, args.frames, args.warmup)
        print_layer_costs(report["layers"])
    if args.compare_grid:
        report["compare_grid"] = compare_grid(renderer, scene, args)
    if args.sweep:
        report["sweeps"] = sweep(renderer, scene, args)
    if args.json:
        print(f"wrote {write_text(args.json, json.dumps(report, indent=2, default=float), '--json', '.json')}")
    return 0


def time_savings(renderer, scene, args, counter) -> dict:
    """--savings: each saving (savings.SAVINGS) off and on, by name; prints the table."""
    savings = {}
    for name in SAVINGS:
        with saving_off(renderer, name, scene) as (on_scene, off_scene, hook):
            off = time_frames(renderer, off_scene, args.frames, args.warmup, f"off: {name}", per_frame=hook,
                              counter=counter)
        on = time_frames(renderer, on_scene, args.frames, args.warmup, f"on: {name}", counter=counter)
        savings[name] = {"on_ms": on["frame_ms"]["median"], "off_ms": off["frame_ms"]["median"],
                         "composite_on_ms": composite_ms(on), "composite_off_ms": composite_ms(off),
                         "created_on": on["created_per_frame"], "created_off": off["created_per_frame"]}
    print("| saving | on: frame ms | off: frame ms | on: composite ms | off: composite ms | objects/frame on | off |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, s in savings.items():
        print(f"| {name} | {s['on_ms']:.1f} | {s['off_ms']:.1f} | {s['composite_on_ms']:.1f} | {s['composite_off_ms']:.1f} "
              f"| {s['created_on']:.0f} | {s['created_off']:.0f} |")
    return savings


def composite_ms(timed: dict) -> float:
    """The composite's GPU median of time_frames' result (nan where no timestamps were taken)."""
    return timed["passes"].get("composite", {}).get("median", float("nan"))


def compare_grid(renderer, scene, args) -> dict:
    """--compare-grid: the scene's geometry against the projected grid, pass by pass; prints the table."""
    # One frame of each in turn: the load of a shared machine moves by 2x within a minute.
    geometry = scene.water.geometry
    both = time_alternating(renderer, {geometry: scene, "grid": apply_overrides(scene, ["water.geometry=grid"])},
                            args.frames, args.warmup, "--compare-grid")
    mine, grid = both[geometry], both["grid"]
    print(f"alternating frames: | pass | {geometry}: GPU ms (median) | grid: GPU ms (median) |")
    print("| --- | --- | --- |")
    for name in dict.fromkeys([*grid["passes"], *mine["passes"]]):
        shown = [f"{runs[name]['median']:.1f}" if name in runs else "-" for runs in (mine["passes"], grid["passes"])]
        print(f"| {name} | {shown[0]} | {shown[1]} |")
    print(f"| frame (CPU) | {mine['frame_ms']['median']:.1f} | {grid['frame_ms']['median']:.1f} |")
    print(f"frame / grid frame: {mine['frame_ms']['median'] / grid['frame_ms']['median']:.2f}")
    return both


def sweep(renderer, scene, args) -> dict:
    """--sweep: each sweep's rows by name, its table and plot written under --results (and --plot)."""
    results_dir = Path(args.results)
    sweeps = {}
    context = f"{renderer.ctx.description}, {renderer.width}x{renderer.height}, {args.frames} frames, CPU frame times, every pass drawn"
    for name in args.sweep:
        # Every pass drawn: frames of different settings in turn would otherwise keep a pass
        # or not by which setting came before.
        with drawing_everything(renderer):
            rows = run_sweep(renderer, scene, name, args.frames, args.warmup)
        sweeps[name] = rows
        table = sweep_markdown(name, rows, context)
        print(table)
        write_text(results_dir / f"sweep_{name}.md", table, "--results", ".md")
        plot_sweeps({name: rows}, results_dir / f"sweep_{name}.png", "--results", context)
    if args.plot:
        plot_sweeps(sweeps, Path(args.plot), "--plot", context)
    return sweeps


def print_frame(label: str, timed: dict) -> None:
    """A time_frames result: the frame, its passes, those kept, the floor."""
    print_times(label, timed["frame_ms"])
    for name, stats in timed["passes"].items():
        print_times(f"  pass {name}", stats)
    if timed["kept"]:
        print(f"  kept (their targets held the frame already): {', '.join(timed['kept'])}")
    print_times("flat full-screen floor", timed["floor_ms"])


def add_arguments(parser) -> None:
    add_size_argument(parser)
    parser.add_argument("--frames", type=at_least(1), default=30, help="timed frames per measurement")
    parser.add_argument("--warmup", type=at_least(0), default=5, help="untimed frames first")
    parser.add_argument("--soak", type=at_least(2), metavar="N",
                        help="instead of timing: N frames, reporting the resident memory every 1000 and its growth")
    parser.add_argument("--json", help="write the results as JSON here (a .json file)")
    parser.add_argument("--sweep", nargs="+", choices=list(SWEEPS), default=[], help="speed-versus-error sweeps")
    parser.add_argument("--plot", help="PNG of all the sweeps run")
    parser.add_argument("--results", default="bench/results", help="folder for sweep tables and plots")
    parser.add_argument("--preset", choices=["default", "faithful"], default="default",
                        help=f"faithful: the original's costs ({FAITHFUL_LABEL})")
    parser.add_argument("--savings", action="store_true", help="time each saving on and off")
    parser.add_argument("--compare-faithful", action="store_true", help="also time the faithful preset")
    parser.add_argument("--layers", action="store_true",
                        help="time the composite with each water layer left out, a frame of each in turn")
    parser.add_argument("--compare-grid", action="store_true",
                        help="also time the scene with water.geometry = grid (the projected grid), pass by pass")
