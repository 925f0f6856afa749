"""``wgpu-ocean bench``: frame time per pass, the flat-pass floor, savings on/off, speed-versus-error sweeps.

Frames are animated (scene time advances 1/60 s a frame; the sky is static unless it animates)
and rendered offscreen. Whole-frame time is the CPU time from submit until the GPU is done (a
one-pixel read-back waits for it); per-pass times come from the renderer's timestamp queries
(``renderer.stats.pass_ms``) where the adapter has them, else only the CPU frame time exists and
the report says so. The floor is one clear plus one flat full-screen triangle at the same size
and format (rgba8unorm), timed the same way in the same run.

Soak (``--soak N``): N animated frames, the process's resident memory (RSS) sampled after each;
the report gives RSS every 1000 frames (every N/10 for shorter runs), the growth after the
warm-up frames, its least-squares slope per 1000 frames, and the device objects a steady frame
created. A steady frame should hold RSS flat: anything per frame that is kept (a cache that never
evicts, a driver compiling a shader per draw) shows as a slope.

Sweeps (``--sweep grid cubemap local_scale waves``) render each setting, time it and compare its
image with the highest setting (RMSE in linear RGB and PSNR); the grid sweep also measures the
geometric error: the rendered depth along sampled view rays against a ray-march of the exact
float64 surface (reference.py), in world units and in pixels.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import resource
import sys
import time
from pathlib import Path

import numpy as np
import wgpu
from tqdm import tqdm

from .cli import at_least, window_size
from .colour import srgb_to_linear
from .io import check_output, write_bytes, write_text
from .params import apply_overrides
from .reference import SurfaceReference, first_crossing, pixel_angle, pixel_error, pixel_rays

FRAME_DT = 1.0 / 60.0
SWEEPS = {
    "grid": ("water.grid", [65, 129, 257, 513, 1025]),
    "cubemap": ("sky.cubemap_size", [64, 128, 256, 512, 1024, 2048]),
    "local_scale": ("water.local_scale", [0.25, 0.5, 0.75, 1.0]),
    "waves": ("active waves", [0, 1, 2, 3, 4]),
}
# A scene for the wave-count sweep: four waves, all active; fewer drops the smallest first.
FOUR_WAVES = [
    "waves.2.amplitude=0.04", "waves.2.frequency=0.8", "waves.2.speed=1.1", "waves.2.steepness=0.5",
    "waves.2.direction=-0.3,1", "waves.3.amplitude=0.02", "waves.3.frequency=1.0", "waves.3.speed=3.0",
    "waves.3.steepness=0.5", "waves.3.direction=0.6,-0.8",
]
# The original's cost choices; its sky was also re-rendered every frame (see run()).
FAITHFUL = ["sky.cubemap_size=2048", "water.grid=513", "water.vertex_normals=true"]
FAITHFUL_LABEL = "sky every frame at 2048, 513 grid, finite-difference vertex normals"
GEOMETRY_SAMPLES = 24  # sampled pixels per side for the geometric error
CREATE_METHODS = ("create_buffer", "create_buffer_with_data", "create_texture", "create_sampler", "create_bind_group",
                  "create_bind_group_layout", "create_pipeline_layout", "create_render_pipeline",
                  "create_compute_pipeline", "create_shader_module", "create_query_set")


SOAK_REPORTS = 10  # RSS lines of a soak shorter than 10,000 frames; longer ones report every 1000


def resident_mb() -> float:
    """This process's resident set size in MiB (Linux: now, from /proc; elsewhere: the peak so far)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return peak / 2**20 if sys.platform == "darwin" else peak / 1024  # bytes on macOS, KiB elsewhere


def percentiles(values) -> dict:
    v = np.asarray(values, dtype=np.float64)
    return {"median": float(np.median(v)), "p10": float(np.percentile(v, 10)), "p90": float(np.percentile(v, 90))}


class CreationCounter:
    """Counts device.create_* calls by wrapping them on the device instance."""

    def __init__(self, device):
        self.count = 0
        for name in CREATE_METHODS:
            original = getattr(device, name)

            def counted(*args, _original=original, **kwargs):
                self.count += 1
                return _original(*args, **kwargs)

            setattr(device, name, counted)


def wait_for_gpu(device, texture) -> None:
    """Block until the queue is idle: a one-pixel read-back (on_submitted_work_done is broken in wgpu-py 0.32)."""
    device.queue.read_texture({"texture": texture}, {"bytes_per_row": 4}, (1, 1, 1))


class FlatFloor:
    """Clear plus one flat full-screen triangle into an rgba8unorm target, as the frame's: the cheapest full frame."""

    SHADER = """
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fs() -> @location(0) vec4<f32> { return vec4<f32>(0.1, 0.3, 0.5, 1.0); }
"""

    def __init__(self, device, width: int, height: int):
        self.device = device
        module = device.create_shader_module(code=self.SHADER)
        fmt = wgpu.TextureFormat.rgba8unorm
        self.pipeline = device.create_render_pipeline(layout="auto", vertex={"module": module, "entry_point": "vs"},
                                                      fragment={"module": module, "entry_point": "fs", "targets": [{"format": fmt}]},
                                                      primitive={"topology": "triangle-list"})
        self.target = device.create_texture(size=(width, height, 1), format=fmt,
                                            usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
        self.view = self.target.create_view()

    def frame_ms(self) -> float:
        start = time.perf_counter()
        encoder = self.device.create_command_encoder()
        rpass = encoder.begin_render_pass(color_attachments=[{"view": self.view, "load_op": "clear", "store_op": "store",
                                                              "clear_value": (0, 0, 0, 1)}])
        rpass.set_pipeline(self.pipeline)
        rpass.draw(3)
        rpass.end()
        self.device.queue.submit([encoder.finish()])
        wait_for_gpu(self.device, self.target)
        return (time.perf_counter() - start) * 1000.0


def render_frame(renderer, scene) -> tuple[float, dict]:
    """One frame into the renderer's colour target: (CPU submit-to-done ms, per-pass GPU ms or {})."""
    start = time.perf_counter()
    renderer.device.queue.submit([renderer.encode(scene)])
    wait_for_gpu(renderer.device, renderer.color_target)
    ms = (time.perf_counter() - start) * 1000.0
    stats = renderer.collect_stats(ms)
    return ms, (dict(stats.pass_ms) if stats.timing == "gpu-timestamps" else {})


def read_image(renderer) -> np.ndarray:
    w, h = renderer.width, renderer.height
    data = renderer.device.queue.read_texture({"texture": renderer.color_target},
                                              {"bytes_per_row": w * 4, "rows_per_image": h}, (w, h, 1))
    return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4)[..., :3].copy()


def time_frames(renderer, scene, frames: int, warmup: int, label: str, per_frame=None, floor: FlatFloor | None = None,
                counter: CreationCounter | None = None):
    """Median/p10/p90 of frame and pass times over ``frames`` animated frames (after ``warmup``).

    With ``floor`` the flat pass is timed in alternation with the frames, so both see the same load;
    with ``counter`` the device objects each frame creates are counted.
    """
    scene = copy.deepcopy(scene)
    start_time = scene.time
    frame_ms, pass_ms, floor_ms, created = [], {}, [], []
    with tqdm(total=warmup + frames, desc=label, unit="frame", file=sys.stderr) as progress:
        for i in range(warmup + frames):
            scene.time = start_time + i * FRAME_DT
            if per_frame is not None:
                per_frame(renderer)
            before = counter.count if counter else 0
            ms, passes = render_frame(renderer, scene)
            if i >= warmup:
                frame_ms.append(ms)
                created.append((counter.count if counter else 0) - before)
                for name, value in passes.items():
                    pass_ms.setdefault(name, []).append(value)
                if floor is not None:
                    floor_ms.append(floor.frame_ms())
            progress.update()
    result = {"frame_ms": percentiles(frame_ms), "passes": {k: percentiles(v) for k, v in pass_ms.items()},
              "created_per_frame": float(np.median(created)) if created else 0.0}
    if floor is not None:
        result["floor_ms"] = percentiles(floor_ms)
    return result


def soak(renderer, scene, frames: int, warmup: int, counter: CreationCounter | None = None) -> dict:
    """RSS over ``frames`` animated frames after ``warmup``: samples, growth, slope per 1000 frames."""
    scene = copy.deepcopy(scene)
    start_time = scene.time
    rss, created = [], []
    with tqdm(total=warmup + frames, desc="soak", unit="frame", file=sys.stderr) as progress:
        for i in range(warmup + frames):
            scene.time = start_time + i * FRAME_DT
            before = counter.count if counter else 0
            render_frame(renderer, scene)
            if i >= warmup:
                rss.append(resident_mb())
                created.append((counter.count if counter else 0) - before)
            progress.update()
    every = 1000 if frames >= 10_000 else max(1, frames // SOAK_REPORTS)
    samples = [(0, rss[0])] + [(n, rss[n - 1]) for n in range(every, frames + 1, every)]
    slope = float(np.polyfit(np.arange(frames), rss, 1)[0]) * 1000.0 if frames > 1 else 0.0
    growth = rss[-1] - rss[0]
    return {"frames": frames, "warmup": warmup, "rss_mb": samples, "growth_mb": growth,
            "growth_percent": 100.0 * growth / rss[0], "mb_per_1000_frames": slope,
            "created_per_frame": float(np.max(created)) if created else 0.0}


def print_soak(result: dict) -> None:
    print("| frames after warm-up | RSS MB |")
    print("| --- | --- |")
    for n, mb in result["rss_mb"]:
        print(f"| {n} | {mb:.1f} |")
    print(f"RSS growth after {result['warmup']} warm-up frames: {result['growth_mb']:+.1f} MB "
          f"({result['growth_percent']:+.2f} %), slope {result['mb_per_1000_frames']:+.2f} MB per 1000 frames; "
          f"objects created per steady frame: {result['created_per_frame']:.0f} (most in any frame)")


# -- savings ---------------------------------------------------------------------------------


@contextlib.contextmanager
def saving_off(renderer, name: str, scene):
    """Yield (scene with the saving on, the same with it off, per-frame hook for off); restores the renderer."""
    if name == "sky cache":
        cube = renderer.sky_cubemap
        yield scene, scene, lambda r: cube.invalidate()
    elif name == "zero-amplitude waves skipped":
        # Tiny but non-zero amplitudes keep the idle waves in the shader's loop.
        idle = [f"waves.{i}.amplitude=1e-12" for i, w in enumerate(scene.waves) if w.amplitude == 0.0]
        idle += [f"waves.{i}.frequency=1" for i, w in enumerate(scene.waves) if w.amplitude == 0.0]
        yield scene, apply_overrides(scene, idle), None
    elif name == "no per-frame object creation":
        yield scene, scene, _rebind_every_frame
    elif name == "pass skipping":
        from .passes import depth_prepass, reflection, refraction

        saved = [(m, m.needed) for m in (reflection, refraction, depth_prepass)]
        for m, _ in saved:
            m.needed = lambda objects: True
        # Measured without scene objects: with them every pass is needed anyway.
        bare = apply_overrides(scene, ["terrain.enabled=false"])
        try:
            yield bare, bare, None
        finally:
            for m, needed in saved:
                m.needed = needed
    else:
        raise ValueError(name)


def _rebind_every_frame(renderer) -> None:
    """What a naive frame does: build its bind groups again."""
    renderer.composite.forget_targets()


SAVINGS = ("sky cache", "zero-amplitude waves skipped", "no per-frame object creation", "pass skipping")


# -- image and geometric error -----------------------------------------------------------------


def image_error(image: np.ndarray, reference: np.ndarray) -> dict:
    """RMSE of linear RGB (0..1) and PSNR in dB of two 8-bit sRGB images."""
    a, b = srgb_to_linear(image / 255.0), srgb_to_linear(reference / 255.0)
    rmse = float(np.sqrt(np.mean((a - b) ** 2)))
    return {"rmse": rmse, "psnr": float(20 * math.log10(1.0 / rmse)) if rmse > 0 else math.inf}


def lattice_pixels(width: int, height: int, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Integer pixel coordinates (x, y) of a ``samples`` x ``samples`` lattice spanning the screen."""
    gx, gy = np.meshgrid(np.linspace(0, width - 1, samples).astype(int), np.linspace(0, height - 1, samples).astype(int))
    return gx.ravel(), gy.ravel()


def geometric_error(renderer, scene, samples: int = GEOMETRY_SAMPLES, pixels=None) -> dict:
    """Rendered surface against the exact float64 surface along view rays, over a pixel lattice
    (or at the integer ``pixels`` (x, y) given).

    World error: |rendered distance - exact distance| along the ray (the exact one: the float64
    first crossing, reference.first_crossing). Pixel error: reference.pixel_error.
    """
    depth = renderer.read_depth()
    camera = renderer.camera(scene)
    h, w = depth.shape
    gx, gy = lattice_pixels(w, h, samples) if pixels is None else pixels
    z = depth[gy, gx].astype(np.float64)
    keep = z > 0.0
    gx, gy, z = gx[keep], gy[keep], z[keep]
    dirs = pixel_rays(camera, w, h, gx + 0.5, gy + 0.5)
    rendered = camera.near / z / (dirs @ camera.forward)
    reference = SurfaceReference(scene, camera, renderer.bump_heights)
    exact, _ = first_crossing(reference, camera.local_position, dirs, camera.near / (dirs @ camera.forward))
    ok = np.isfinite(exact)
    err = np.abs(rendered - exact)[ok]
    px = pixel_error(reference, camera.local_position, dirs[ok], exact[ok], rendered[ok], pixel_angle(camera, h))
    stat = lambda v: {"median": float(np.median(v)), "p90": float(np.percentile(v, 90)), "max": float(np.max(v))}  # noqa: E731
    return {"world": stat(err), "pixels": stat(px), "rays": int(ok.sum())}


def sweep_scene(name: str, scene, value):
    key, _ = SWEEPS[name]
    if name == "waves":
        scene = apply_overrides(scene, FOUR_WAVES)
        order = np.argsort([-w.amplitude for w in scene.waves])
        return apply_overrides(scene, [f"waves.{i}.amplitude=0" for i in order[value:]])
    return apply_overrides(scene, [f"{key}={value}"])


def run_sweep(renderer, scene, name: str, frames: int, warmup: int) -> list[dict]:
    key, values = SWEEPS[name]
    rows = []
    best = sweep_scene(name, scene, values[-1])
    render_frame(renderer, best)
    reference_image = read_image(renderer)
    for value in values:
        s = sweep_scene(name, scene, value)
        timing = time_frames(renderer, s, frames, warmup, f"{name} = {value}")
        # Error on one still frame at the scene's own time (time_frames advanced a copy).
        render_frame(renderer, s)
        row = {"value": value, "frame_ms": timing["frame_ms"]["median"], **image_error(read_image(renderer), reference_image)}
        if name == "grid":
            # Water only: terrain pixels hold the terrain's depth, not the surface's.
            water_only = apply_overrides(s, ["terrain.enabled=false"])
            render_frame(renderer, water_only)
            geo = geometric_error(renderer, water_only)
            row.update(geo_world_median=geo["world"]["median"], geo_world_p90=geo["world"]["p90"],
                       geo_px_median=geo["pixels"]["median"], geo_px_p90=geo["pixels"]["p90"], geo_px_max=geo["pixels"]["max"])
        rows.append(row)
    return rows


def sweep_markdown(name: str, rows: list[dict], context: str) -> str:
    key, _ = SWEEPS[name]
    geo = name == "grid"
    head = f"| {key} | frame ms (median) | RMSE linear | RMSE x 255 | PSNR dB |"
    head += " geo err world median / p90 | geo err px median / p90 / max |" if geo else ""
    lines = [f"### sweep: {name} ({context})", "", head, "|" + " --- |" * (head.count("|") - 1)]
    for r in rows:
        line = f"| {r['value']} | {r['frame_ms']:.1f} | {r['rmse']:.5f} | {r['rmse'] * 255:.2f} | {r['psnr']:.1f} |"
        if geo:
            line += (f" {r['geo_world_median']:.4f} / {r['geo_world_p90']:.4f} |"
                     f" {r['geo_px_median']:.3f} / {r['geo_px_p90']:.3f} / {r['geo_px_max']:.2f} |")
        lines.append(line)
    return "\n".join(lines) + "\n"


def plot_sweeps(results: dict[str, list[dict]], path: Path, option: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(5 * len(results), 4), squeeze=False)
    for ax, (name, rows) in zip(axes[0], results.items()):
        ms = [r["frame_ms"] for r in rows]
        err = [max(r["rmse"] * 255, 1e-3) for r in rows]
        ax.plot(ms, err, "o-", label="image RMSE x 255 (linear)")
        if name == "grid":
            ax.plot(ms, [max(r["geo_px_p90"], 1e-3) for r in rows], "s--", label="geometric error p90 (px)")
        for r, x, y in zip(rows, ms, err):
            ax.annotate(str(r["value"]), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, median (ms)")
        ax.set_title(f"{SWEEPS[name][0]}")
        ax.legend(fontsize=8)
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=110)
    plt.close(fig)
    write_bytes(path, png.getvalue(), option, ".png")


# -- the command -------------------------------------------------------------------------------


def check_arguments(args) -> None:
    """Everything about the command line that can fail, checked before the first frame."""
    if args.plot and not args.sweep:
        raise ValueError("--plot needs --sweep: it plots the sweeps run")
    if args.soak and (args.sweep or args.savings or args.compare_faithful):
        raise ValueError("--soak runs alone: leave out --sweep, --savings and --compare-faithful")
    if args.sweep or args.plot:
        try:
            import matplotlib  # noqa: F401  (the sweep plots; checked before minutes of sweeping)
        except ImportError:
            raise ValueError("--sweep and --plot need matplotlib: pip install 'wgpu-ocean[bench]'") from None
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
    from .renderer import Renderer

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
    cube = renderer.sky_cubemap
    # The original re-rendered the sky every frame.
    every_frame_sky = (lambda r: cube.invalidate()) if args.preset == "faithful" else None
    main = time_frames(renderer, scene, args.frames, args.warmup, "frame", per_frame=every_frame_sky, floor=floor,
                       counter=counter)
    ratio = main["frame_ms"]["median"] / main["floor_ms"]["median"]
    report = {"adapter": renderer.ctx.description, "size": [width, height], "frames": args.frames, "timing": timing,
              "frame_ms": main["frame_ms"], "passes": main["passes"], "floor_ms": main["floor_ms"],
              "floor_ratio": ratio, "created_per_frame": main["created_per_frame"], "preset": args.preset}
    print_times("frame", main["frame_ms"])
    for name, stats in main["passes"].items():
        print_times(f"  pass {name}", stats)
    print_times("flat full-screen floor", main["floor_ms"])
    print(f"frame / floor: {ratio:.2f}x; objects created per steady frame: {main['created_per_frame']:.0f}")

    if args.savings:
        report["savings"] = {}
        for name in SAVINGS:
            with saving_off(renderer, name, scene) as (on_scene, off_scene, hook):
                off = time_frames(renderer, off_scene, args.frames, args.warmup, f"off: {name}", per_frame=hook,
                                  counter=counter)
            on = time_frames(renderer, on_scene, args.frames, args.warmup, f"on: {name}", counter=counter)
            report["savings"][name] = {"on_ms": on["frame_ms"]["median"], "off_ms": off["frame_ms"]["median"],
                                       "created_on": on["created_per_frame"], "created_off": off["created_per_frame"]}
        print("| saving | on: frame ms | off: frame ms | objects/frame on | off |")
        print("| --- | --- | --- | --- | --- |")
        for name, s in report["savings"].items():
            print(f"| {name} | {s['on_ms']:.1f} | {s['off_ms']:.1f} | {s['created_on']:.0f} | {s['created_off']:.0f} |")
    if args.compare_faithful and args.preset != "faithful":
        faithful = apply_overrides(scene, FAITHFUL)
        f = time_frames(renderer, faithful, args.frames, args.warmup, "preset faithful",
                        per_frame=lambda r: cube.invalidate())
        report["faithful_frame_ms"] = f["frame_ms"]
        print_times(f"preset faithful ({FAITHFUL_LABEL})", f["frame_ms"])

    if args.sweep:
        results_dir = Path(args.results)
        sweeps = {}
        context = f"{renderer.ctx.description}, {width}x{height}, {args.frames} frames, CPU frame times"
        for name in args.sweep:
            rows = run_sweep(renderer, scene, name, args.frames, args.warmup)
            sweeps[name] = rows
            table = sweep_markdown(name, rows, context)
            print(table)
            write_text(results_dir / f"sweep_{name}.md", table, "--results", ".md")
            plot_sweeps({name: rows}, results_dir / f"sweep_{name}.png", "--results")
        report["sweeps"] = sweeps
        if args.plot:
            plot_sweeps(sweeps, Path(args.plot), "--plot")
    if args.json:
        print(f"wrote {write_text(args.json, json.dumps(report, indent=2, default=float), '--json', '.json')}")
    return 0


def print_times(label: str, stats: dict) -> None:
    print(f"{label:<52} median {stats['median']:8.2f} ms   p10 {stats['p10']:8.2f}   p90 {stats['p90']:8.2f}")


def add_arguments(parser) -> None:
    parser.add_argument("--size", type=window_size, default=(1024, 1024), help="WxH (default 1024x1024)")
    parser.add_argument("--frames", type=at_least(1), default=30, help="timed frames per measurement (default 30)")
    parser.add_argument("--warmup", type=at_least(0), default=5, help="untimed frames first (default 5)")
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
