"""Command line: ``wgpu-ocean render`` (and the subcommands other modules add: view, bench, animate, sweep).

Every bad input (scene file, --set value, size, adapter) ends in one line on stderr naming what
was wrong and what is allowed, exit status 2, and no image written.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
from pathlib import Path

from . import IMPORTED_AT, __version__
from .arguments import (EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_USAGE, OneLineParser, Terminated, UsageError,
                        add_scene_arguments, add_size_argument, at_least, ending, interrupts_leave_finalisers,
                        scene_from_args)
from .extras import MissingExtra
from .gpu import AdapterError, own_the_instance
from .io import check_output, write_png, write_text
from .keyframes import Animation
from .params import ParamError, override_keys, scene_description, shipped_scenes

MAX_ERROR_CHARS = 400  # an error is one readable line, whatever value it quotes
TRACEBACK_ENV = "WGPU_OCEAN_TRACEBACK"


def animation_from_args(args) -> Animation:
    """The scene and its keyframes; a --set of a key the keyframes animate is refused (they would win)."""
    animation = Animation(scene_from_args(args))
    animation.refuse(override_keys(args.overrides), "--set")
    return animation


def cmd_render(args) -> int:
    animation = animation_from_args(args)
    scene = animation.scene_at(animation.scene.time)  # keyframes resolved at the scene's time
    check_output(args.out, "--out", ".png")
    if args.stats:
        check_output(args.stats, "--stats", ".json")
    from .gpu import create_context
    from .renderer import Renderer, check_modes

    wireframe = {part.strip() for part in args.wireframe.split(",") if part.strip()} if args.wireframe else set()
    check_modes(args.view, wireframe)
    width, height = args.size
    clock = [time.perf_counter()]  # each step's end

    def step() -> float:
        clock.append(time.perf_counter())
        return clock[-1] - clock[-2]

    steps = {"imports and scene": args.imports_s + clock[0] - args.started}
    ctx = create_context(args.adapter)
    steps["device"] = step()
    renderer = Renderer(width, height, ctx=ctx)
    renderer.view_mode, renderer.wireframe = args.view, wireframe
    steps["renderer"] = step()
    print(f"adapter: {renderer.ctx.description}")
    image = renderer.render(scene)
    steps["first frame"] = step()
    write_png(args.out, image[..., :3], "--out")
    steps["PNG"] = step()
    print(f"start-up: {sum(steps.values()):.2f} s to the PNG ("
          + ", ".join(f"{name} {seconds:.2f}" for name, seconds in steps.items())
          + " s; the first frame's one-off work: pipelines, assets, the sky cube)")
    made = renderer.stats  # the frame written: every pass it needed drew in it
    # The first frame pays for one-off work (pipelines, assets, the sky cube); time a second one,
    # reported apart: a still frame again, whose passes mostly kept what the first drew.
    start = time.perf_counter()
    renderer.render(scene)
    frame_ms = (time.perf_counter() - start) * 1000.0
    timed = renderer.stats
    again = f"; kept: {', '.join(timed.kept)}" if timed.kept else ""
    print(f"frame: {frame_ms:.1f} ms ({width}x{height}, drawn: {', '.join(made.passes)}; "
          f"the timed frame again: {', '.join(timed.passes)}{again})")
    print(f"wrote {args.out}")
    if args.stats:
        report = {"adapter": renderer.ctx.description, "width": width, "height": height,
                  "view": args.view, "passes": made.passes, "kept": made.kept, "timing": made.timing,
                  "pass_ms": made.pass_ms, "frame_cpu_ms": made.cpu_ms,
                  "timed_frame": {"passes": timed.passes, "kept": timed.kept, "pass_ms": timed.pass_ms,
                                  "frame_cpu_ms": frame_ms}}
        write_text(args.stats, json.dumps(report, indent=2) + "\n", "--stats", ".json")
        print(f"wrote {args.stats}")
    return 0


def cmd_view(args) -> int:
    scene = scene_from_args(args)
    if args.screenshot is not None:
        if args.frames is None:
            raise UsageError("--screenshot needs --frames N: it saves the last of N frames")
        check_output(args.screenshot, "--screenshot", ".png")
    from . import viewer

    viewer.require_modules()
    no_window = viewer.window_system_error()
    if no_window:
        raise UsageError(f"view: {no_window}")
    script = viewer.load_script(args.script) if args.script else None
    shown = viewer.run(scene, args.size, adapter=args.adapter, panel=not args.no_panel, frames=args.frames,
                       screenshot=args.screenshot, script=script)
    print(f"adapter: {shown.renderer.ctx.description}")
    print(shown.summary())
    if args.screenshot is not None:
        print(f"wrote {args.screenshot}")
    return 0


def cmd_bench(args) -> int:
    from . import bench

    return bench.run(args, scene_from_args(args))


def cmd_animate(args) -> int:
    from . import animate

    return animate.run(args, animation_from_args(args))


def cmd_sweep(args) -> int:
    from . import sweep

    return sweep.run(args, animation_from_args(args))


def cmd_scenes(args) -> int:
    scenes = shipped_scenes()
    width = max(map(len, scenes))
    for name, path in scenes.items():
        print(f"{name:<{width}}  {scene_description(path)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="wgpu-ocean", description="Real-time ocean renderer on wgpu.")
    parser.add_argument("--version", action="version", version=f"wgpu-ocean {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    render = sub.add_parser("render", help="render one frame to a PNG")
    add_scene_arguments(render)
    add_size_argument(render)
    render.add_argument("--out", type=Path, default=Path("ocean.png"), help="PNG to write")
    render.add_argument("--view", default="final",
                        help="final, or a debug view: reflection, refraction (the local targets), "
                             "depth (the depth pre-pass), normals, fresnel, alpha (the water's soft edges), "
                             "foam (whitecaps and shoreline foam)")
    render.add_argument("--wireframe", default="", metavar="PARTS",
                        help="draw these as lines: a comma list of water, terrain, objects")
    render.add_argument("--stats", type=Path, metavar="FILE.json",
                        help="write the passes that ran and each pass's GPU time (or the CPU frame time)")
    render.set_defaults(run=cmd_render)
    view = sub.add_parser("view", help="open the interactive viewer window")
    add_scene_arguments(view)
    add_size_argument(view, what="window size in pixels")
    view.add_argument("--frames", type=at_least(1), metavar="N", help="draw N frames, then exit")
    view.add_argument("--screenshot", type=Path, metavar="PATH.png",
                      help="with --frames: save the last frame's 3-D image (no panel) as PNG")
    view.add_argument("--script", type=Path, metavar="FILE",
                      help="replay timed input events from a TOML file (format: wgpu_ocean/viewer/script.py)")
    view.add_argument("--no-panel", action="store_true", help="hide the ImGui parameter panel")
    view.set_defaults(run=cmd_view)
    bench_parser = sub.add_parser("bench", help="frame and per-pass times, the flat-pass floor, speed-versus-error sweeps")
    add_scene_arguments(bench_parser)
    from .bench import add_arguments as add_bench_arguments

    add_bench_arguments(bench_parser)
    bench_parser.set_defaults(run=cmd_bench)
    from . import animate, sweep

    animate_parser = sub.add_parser("animate", help="render a clip (mp4 or PNG sequence), optionally on a Dask cluster")
    add_scene_arguments(animate_parser)
    animate.add_arguments(animate_parser)
    animate_parser.set_defaults(run=cmd_animate)
    sweep_parser = sub.add_parser("sweep", help="render every combination of parameter values, with a JSON index")
    add_scene_arguments(sweep_parser)
    sweep.add_arguments(sweep_parser)
    sweep_parser.set_defaults(run=cmd_sweep)
    scenes_parser = sub.add_parser("scenes", help="list the shipped scenes (--scene NAME), one line each")
    scenes_parser.set_defaults(run=cmd_scenes)
    return parser


_imports_counted = False  # a process's imports go into the start-up of its first main() only


def _imports_before_main(started: float) -> float:
    """Seconds from the package's import to the first main() of this process (0 on later calls)."""
    global _imports_counted
    if _imports_counted:
        return 0.0
    _imports_counted = True
    return started - IMPORTED_AT


def one_line(error: Exception) -> str:
    text = " ".join(str(error).split())
    return text if len(text) <= MAX_ERROR_CHARS else text[:MAX_ERROR_CHARS - 3] + "..."


def _terminate(signum, frame):
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    """Run a command. Whatever goes wrong ends in one line on stderr, never a traceback: bad input or
    a result file that cannot be written (a disk that fills, a folder made read-only during the
    work: status 2), any other failure of the machine (1), a Ctrl-C or SIGTERM (130).
    WGPU_OCEAN_TRACEBACK=1 lets an unexpected error's traceback through, for a bug report."""
    started = time.perf_counter()
    parser = build_parser()
    args = parser.parse_args(argv)
    # What start-up counts before the command: the package's imports up to main(), once a process.
    args.started, args.imports_s = started, _imports_before_main(started)
    previous = {signum: signal.getsignal(signum) for signum in (signal.SIGINT, signal.SIGTERM)}
    signal.signal(signal.SIGTERM, _terminate)
    previous_hook = sys.unraisablehook
    sys.unraisablehook = interrupts_leave_finalisers(previous_hook)
    own_the_instance()  # the command line's process is the renderer's alone
    try:
        return args.run(args)
    except (ParamError, AdapterError, UsageError, ValueError, MissingExtra) as error:
        print(f"wgpu-ocean: error: {one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as error:
        print(f"wgpu-ocean: error: {one_line(error)}", file=sys.stderr)
        return EXIT_FAILURE
    except (KeyboardInterrupt, Terminated):
        ending()
        print("wgpu-ocean: interrupted: nothing written (any earlier file is as it was)", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as error:
        if os.environ.get(TRACEBACK_ENV):
            raise
        print(f"wgpu-ocean: internal error: {type(error).__name__}: {one_line(error)} "
              f"(set {TRACEBACK_ENV}=1 for the traceback)", file=sys.stderr)
        return EXIT_FAILURE
    finally:
        sys.unraisablehook = previous_hook
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def program(argv: list[str] | None = None) -> None:
    """``main`` as the program (the ``wgpu-ocean`` command, ``python -m wgpu_ocean``): exits with its
    status. An interrupted command ends the process at once with 130: CPython kills itself with
    SIGINT at exit (status -2, not 130) once an interrupt has passed out of any code it ran from C
    during the run, which makes the status depend on where the Ctrl-C landed (measured: 2 of 6
    Ctrl-Cs 0.1 s into an animation's first frame); what the command writes is closed by then."""
    status = main(argv)
    if status == EXIT_INTERRUPTED:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    sys.exit(status)


if __name__ == "__main__":
    program()
