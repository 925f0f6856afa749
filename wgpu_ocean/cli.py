"""Command line: ``wgpu-ocean render`` (and the subcommands other modules add: view, bench, animate, sweep).

Every bad input (scene file, --set value, size, adapter) ends in one line on stderr naming what
was wrong and what is allowed, exit status 2, and no image written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from .arguments import (EXIT_USAGE, OneLineParser, UsageError, add_scene_arguments, at_least, positive_size,
                        scene_from_args, window_size)
from .gpu import AdapterError
from .io import check_output, write_png, write_text
from .keyframes import Animation
from .params import ParamError, override_keys

MAX_ERROR_CHARS = 400  # an error is one readable line, whatever value it quotes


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
    from .renderer import Renderer, check_modes

    wireframe = {part.strip() for part in args.wireframe.split(",") if part.strip()} if args.wireframe else set()
    check_modes(args.view, wireframe)
    renderer = Renderer(args.width, args.height, adapter=args.adapter)
    renderer.view_mode, renderer.wireframe = args.view, wireframe
    print(f"adapter: {renderer.ctx.description}")
    image = renderer.render(scene)
    # The first frame pays for one-off work (pipelines, assets, the sky cube); time a second one.
    start = time.perf_counter()
    image = renderer.render(scene)
    frame_ms = (time.perf_counter() - start) * 1000.0
    write_png(args.out, image[..., :3], "--out")
    stats = renderer.stats
    kept = f"; kept: {', '.join(stats.kept)}" if stats.kept else ""
    print(f"frame: {frame_ms:.1f} ms ({args.width}x{args.height}, passes: {', '.join(stats.passes)}{kept})")
    print(f"wrote {args.out}")
    if args.stats:
        # The timed frame is the second, a still one: the passes whose targets held it already
        # (the sky cube, and with nothing moving the objects' passes) drew only in the first.
        report = {"adapter": renderer.ctx.description, "width": args.width, "height": args.height,
                  "view": args.view, "passes": stats.passes, "kept": stats.kept, "timing": stats.timing,
                  "pass_ms": stats.pass_ms, "frame_cpu_ms": frame_ms}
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

    missing = viewer.missing_modules()
    if missing:
        raise UsageError(f"view needs {' and '.join(missing)}: pip install 'wgpu-ocean[viewer]'")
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


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="wgpu-ocean", description="Real-time ocean renderer on wgpu.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    render = sub.add_parser("render", help="render one frame to a PNG")
    add_scene_arguments(render)
    render.add_argument("--width", type=positive_size, default=1024)
    render.add_argument("--height", type=positive_size, default=1024)
    render.add_argument("--out", type=Path, default=Path("ocean.png"), help="PNG to write (default ocean.png)")
    render.add_argument("--view", default="final",
                        help="final (default), or a debug view: reflection, refraction (the local targets), "
                             "depth (the depth pre-pass), normals, fresnel, alpha (the water's soft edges), "
                             "foam (whitecaps and shoreline foam)")
    render.add_argument("--wireframe", default="", metavar="PARTS",
                        help="draw these as lines: a comma list of water, terrain, objects")
    render.add_argument("--stats", type=Path, metavar="FILE.json",
                        help="write the passes that ran and each pass's GPU time (or the CPU frame time)")
    render.set_defaults(run=cmd_render)
    view = sub.add_parser("view", help="open the interactive viewer window")
    add_scene_arguments(view)
    view.add_argument("--size", type=window_size, default=(1024, 1024), metavar="WxH",
                      help="window size in pixels (default 1024x1024)")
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
    return parser


def private_runtime_dir() -> None:
    """Give the process an XDG_RUNTIME_DIR where it has none that works: the Vulkan loader and
    lavapipe's window-system code print "XDG_RUNTIME_DIR is invalid" several times on every
    start otherwise, which breaks the promise of one line per error (scripts/setup.sh does the
    same for the tests)."""
    current = os.environ.get("XDG_RUNTIME_DIR")
    if current and os.path.isdir(current) and os.access(current, os.W_OK | os.X_OK):
        return
    folder = Path(tempfile.gettempdir()) / f"wgpu-ocean-runtime-{os.getuid() if hasattr(os, 'getuid') else 0}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
    except OSError:
        return  # nowhere to make one: the warnings are all that is lost
    os.environ["XDG_RUNTIME_DIR"] = str(folder)


def one_line(error: Exception) -> str:
    text = " ".join(str(error).split())
    return text if len(text) <= MAX_ERROR_CHARS else text[:MAX_ERROR_CHARS - 3] + "..."


def main(argv: list[str] | None = None) -> int:
    private_runtime_dir()
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ParamError, AdapterError, UsageError, ValueError) as error:
        print(f"wgpu-ocean: error: {one_line(error)}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
