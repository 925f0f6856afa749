"""The spectrum sea's FFT update: its cost, and what a coarser setting costs in height error.

``python -m wgpu_ocean.bench.spectrum [--scene FILE] [--set spectrum.KEY=VALUE ...] [--updates 30]
[--sweep] [--json FILE.json]`` (to be hooked into ``wgpu-ocean bench``):

- the update (``SpectrumFFT.record`` to a new time) timed over ``--updates`` frames after a warm-up:
  its compute passes' GPU time from timestamp queries (the first's start to the last's end), and
  the CPU time from submit until the GPU is done (the submit and the wait included); median, p10,
  p90;
- a still frame (the same time again): the updates it records (0) and so its GPU time (0);
- with ``--pass``: the renderer's ``spectrum_fft`` pass alone as a frame of the scene records it
  (its foam and the cascades its camera shows at ``--size``), over ``--updates`` animated frames:
  the pass's GPU time and the process's CPU time from submit to done (all of lavapipe's threads;
  it moves less with other work on the machine than the GPU time does), medians;
- the process's resident memory before and after the timed updates (lavapipe leaks a compiled
  shader at every dispatch whose control flow reads a uniform: a growth here would show it);
- with ``--sweep``: each N (64..512) and cascade count (1..4) with the update's median time and
  three height errors in metres, all of the height the water samples (spectrum_surface.wgsl read
  back at fixed rest positions):
  - against the finest setting (RMS and max). Where a coarser N moves a band of waves from one
    cascade to the next, that band is drawn afresh (each cascade has its own Gaussian numbers), so
    this error also holds a different, equally likely sea;
  - sampling: against the exact Fourier sum of the same setting's sea (the textures' resolution);
  - missing: sqrt of the variance the finest setting holds and this one does not.
- with ``--image-sweep``: the same settings drawn by the renderer (the scene's camera,
  ``--width`` x ``--height``, every cascade drawn: the visibility rule is what it tests): the
  frame's time (the sum of its passes' GPU times, and the FFT pass's, medians over animated frames)
  and the image's error against the finest setting's at the same time (mean absolute difference in
  8-bit levels, share of pixels off by more than IMAGE_VISIBLE_LEVELS), beside the cascade count
  the visibility rule (spectrum/visibility.py) picks for that camera.

On lavapipe a compute pass's end stamp is written only once a later pass begins, so each timed
update is followed by an empty compute pass.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

from ..arguments import EXIT_USAGE, OneLineParser, UsageError, add_scene_arguments, add_size_argument, positive_size, scene_from_args
from ..io import OutputError, check_output, write_text
from ..gpu import AdapterError, create_context
from ..params import ParamError
from ..spectrum.cascades import patch_lengths
from ..surface.spectrum_fft import SpectrumFFT
from ..surface.spectrum_readback import SpectrumReadback
from ..timing import PassTimer
from .harness import FRAME_DT, percentiles
from .memory import resident_mb

SWEEP_RESOLUTIONS = (64, 128, 256, 512)
SWEEP_CASCADES = (1, 2, 3, 4)
SWEEP_POINTS = 4096  # rest positions the sweep compares heights at
EXACT_POINTS = 512  # of those, the first ones also summed exactly (points x modes complex exponentials)
SWEEP_SEED = 3
IMAGE_SIZE = (320, 200)
IMAGE_VISIBLE_LEVELS = 8  # an 8-bit difference a viewer notices


def wait_for_gpu(fft: SpectrumFFT) -> None:
    """Block until the queue is idle: a one-texel read-back (on_submitted_work_done is broken in wgpu-py 0.32)."""
    smallest = fft.resolution.bit_length() - 1
    fft.device.queue.read_texture({"texture": fft.displacement, "mip_level": smallest},
                                  {"bytes_per_row": 256}, (1, 1, 1))


def timed_update(fft: SpectrumFFT, timer: PassTimer, params, t: float) -> tuple[float, float | None, int]:
    """(CPU submit-to-done ms, GPU ms of the update or None, 1 if it recorded one else 0) of one update to ``t``."""
    device = fft.device
    timer.begin()
    encoder = device.create_command_encoder()
    recorded = fft.record(encoder, params, t, timer)
    encoder.begin_compute_pass().end()  # lets lavapipe write the end stamp (module docstring)
    timer.resolve(encoder)
    start = time.perf_counter()
    device.queue.submit([encoder.finish()])
    gpu = timer.read().get(fft.name)  # waits for the GPU when there are timestamps
    if not timer.enabled:
        wait_for_gpu(fft)
    return (time.perf_counter() - start) * 1000.0, gpu, int(recorded)


def time_updates(ctx, params, updates: int = 30, warmup: int = 3, fft: SpectrumFFT | None = None) -> dict:
    """The update's cost over ``updates`` animated frames, and a still frame's."""
    fft = fft or SpectrumFFT(ctx.device)
    timer = PassTimer(ctx, capacity=1)  # the update's passes are timed as one (timing.record_compute_passes)
    fft.update(params)
    for i in range(warmup):
        timed_update(fft, timer, params, i * FRAME_DT)
    memory_before = resident_mb()
    cpu, gpu = [], []
    for i in range(updates):
        ms, pass_ms, _ = timed_update(fft, timer, params, (warmup + i) * FRAME_DT)
        cpu.append(ms)
        if pass_ms is not None:
            gpu.append(pass_ms)
    memory_after = resident_mb()
    still_cpu, still_gpu, still_passes = timed_update(fft, timer, params, (warmup + updates - 1) * FRAME_DT)
    return {
        "resolution": params.resolution, "cascades": params.cascades, "updates": updates,
        "timing": timer.kind,
        "gpu_ms": percentiles(gpu) if gpu else None,
        "cpu_ms": percentiles(cpu),
        "still_frame": {"compute_passes": still_passes, "gpu_ms": still_gpu or 0.0, "cpu_ms": still_cpu},
        "resident_mb": {"before": memory_before, "after": memory_after},
    }


def time_pass(ctx, scene, size, updates: int = 30, warmup: int = 3) -> dict:
    """The renderer's spectrum_fft pass as a frame of ``scene`` records it (module docstring)."""
    from ..renderer import Renderer
    from ..targets import FrameTargets

    renderer = Renderer(*size, ctx=ctx)
    spectrum_pass = renderer.pass_named(SpectrumFFT.name)
    timer = PassTimer(ctx, capacity=1)
    gpu, cpu = [], []
    for i in range(warmup + updates):
        frame = renderer.frame(dataclasses.replace(scene, time=scene.time + i * FRAME_DT))
        renderer.targets.update(renderer.width, renderer.height, renderer.local_scale, frame)
        frame.surface_model.upload(frame.surface)
        timer.begin()
        encoder = ctx.device.create_command_encoder()
        spectrum_pass.record(encoder, frame, FrameTargets(renderer.targets, renderer.writers), timer)
        encoder.begin_compute_pass().end()  # lets lavapipe write the end stamp (module docstring)
        timer.resolve(encoder)
        start = time.process_time()
        ctx.device.queue.submit([encoder.finish()])
        pass_ms = timer.read().get(SpectrumFFT.name)
        if not timer.enabled:
            wait_for_gpu(frame.surface_model.fft)
        if i >= warmup:
            cpu.append((time.process_time() - start) * 1000.0)
            gpu.append(pass_ms)
    return {"size": list(size), "updates": updates, "timing": timer.kind, "cpu_ms": percentiles(cpu),
            "gpu_ms": percentiles(gpu) if timer.enabled else None}


def sample_heights(fft: SpectrumFFT, readback: SpectrumReadback, params, points: np.ndarray, t: float) -> np.ndarray:
    """Heights the water would sample at rest ``points``."""
    encoder = fft.device.create_command_encoder()
    fft.record(encoder, params, t)
    fft.device.queue.submit([encoder.finish()])
    return readback.sample(points, 0.0)["displacement"][:, 1]


def sweep(ctx, params, resolutions=SWEEP_RESOLUTIONS, cascade_counts=SWEEP_CASCADES, updates: int = 10) -> list[dict]:
    """Each (N, cascades): the update's time and the sampled height's errors (module docstring)."""
    rng = np.random.default_rng(SWEEP_SEED)
    points = rng.uniform(0.0, patch_lengths(params)[0], (SWEEP_POINTS, 2))
    t = 10.0
    fft = SpectrumFFT(ctx.device)
    readback = SpectrumReadback(fft)
    finest = dataclasses.replace(params, resolution=max(resolutions), cascades=max(cascade_counts))
    reference = sample_heights(fft, readback, finest, points, t)
    finest_variance = fft.model.band_variance()
    rows = []
    for n in resolutions:
        for cascades in cascade_counts:
            setting = dataclasses.replace(params, resolution=n, cascades=cascades)
            heights = sample_heights(fft, readback, setting, points, t)
            error = heights - reference
            exact = fft.model.displacement_at(points[:EXACT_POINTS], t)[:, 1]
            timing = time_updates(ctx, setting, updates=updates, warmup=2, fft=fft)
            row = {"resolution": n, "cascades": cascades,
                   "height_rms_m": float(np.sqrt(np.mean(error**2))), "height_max_m": float(np.abs(error).max()),
                   "sampling_rms_m": float(np.sqrt(np.mean((heights[:EXACT_POINTS] - exact) ** 2))),
                   "missing_rms_m": float(np.sqrt(max(0.0, finest_variance - fft.model.band_variance()))),
                   "gpu_ms": (timing["gpu_ms"] or {}).get("median"), "cpu_ms": timing["cpu_ms"]["median"]}
            rows.append(row)
            print(f"N={n:4d} cascades={cascades}: vs finest rms {row['height_rms_m']:.2e} m (max {row['height_max_m']:.2e}), "
                  f"sampling {row['sampling_rms_m']:.2e} m, missing {row['missing_rms_m']:.2e} m; update "
                  f"{row['gpu_ms'] or float('nan'):.2f} ms GPU, {row['cpu_ms']:.2f} ms CPU", file=sys.stderr)
    return rows


def image_sweep(ctx, scene, size=IMAGE_SIZE, resolutions=SWEEP_RESOLUTIONS, cascade_counts=SWEEP_CASCADES,
                frames: int = 6) -> list[dict]:
    """Each (N, cascades) drawn: frame and FFT pass times, image error against the finest (module docstring)."""
    from ..renderer import Renderer
    from ..surface.sum import surface_part

    renderer = Renderer(*size, ctx=ctx)
    model = renderer.shared.surfaces["spectrum"]  # the spectrum component's own model, whatever is added on it
    last = scene.time + (frames - 1) * FRAME_DT

    def setting(n: int, cascades: int):
        spectrum = dataclasses.replace(scene.spectrum, resolution=n, cascades=cascades)
        return dataclasses.replace(scene, water=dataclasses.replace(scene.water, surface="spectrum"), spectrum=spectrum)

    model.skip_invisible = True
    picked = {n: surface_part(renderer.frame(setting(n, max(cascade_counts))), "spectrum")[1].cascade_count
              for n in resolutions}
    model.skip_invisible = False
    reference = renderer.render(dataclasses.replace(setting(max(resolutions), max(cascade_counts)), time=last))
    rows = []
    for n in resolutions:
        for cascades in cascade_counts:
            frame_ms, fft_ms = [], []
            for i in range(frames):
                image = renderer.render(dataclasses.replace(setting(n, cascades), time=scene.time + i * FRAME_DT))
                passes = renderer.stats.pass_ms
                frame_ms.append(sum(passes.values()))
                fft_ms.append(passes.get("spectrum_fft", 0.0))
            difference = np.abs(image[..., :3].astype(int) - reference[..., :3].astype(int))
            row = {"resolution": n, "cascades": cascades, "visible_cascades": picked[n],
                   "image_mean_levels": float(difference.mean()),
                   "image_visible_share": float(np.mean(difference.max(axis=-1) > IMAGE_VISIBLE_LEVELS)),
                   "frame_ms": float(np.median(frame_ms)), "fft_ms": float(np.median(fft_ms)),
                   "timing": renderer.stats.timing}
            rows.append(row)
            print(f"N={n:4d} cascades={cascades} (the rule picks {picked[n]}): image off by {row['image_mean_levels']:.2f} "
                  f"levels on average, {100 * row['image_visible_share']:.2f} % of pixels by more than "
                  f"{IMAGE_VISIBLE_LEVELS}; frame {row['frame_ms']:.1f} ms, FFT {row['fft_ms']:.1f} ms", file=sys.stderr)
    model.skip_invisible = True
    return rows


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="python -m wgpu_ocean.bench.spectrum",
                           description="time the spectrum sea's FFT update; sweep N and the cascade count")
    add_scene_arguments(parser)
    parser.add_argument("--updates", type=positive_size, default=30, help="timed updates")
    parser.add_argument("--warmup", type=positive_size, default=3, help="untimed updates first")
    parser.add_argument("--sweep", action="store_true", help="also sweep N 64..512 and 1..4 cascades")
    parser.add_argument("--sweep-updates", type=positive_size, default=10, help="timed updates per sweep row")
    parser.add_argument("--pass", dest="renderer_pass", action="store_true",
                        help="also time the renderer's spectrum_fft pass as a frame of the scene records it (at --size)")
    parser.add_argument("--image-sweep", action="store_true",
                        help="also render the scene at each N and cascade count: image error and frame time")
    add_size_argument(parser, f"{IMAGE_SIZE[0]}x{IMAGE_SIZE[1]}", "image sweep size in pixels")
    parser.add_argument("--json", type=Path, metavar="FILE.json", help="write the results as JSON here")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        # The spectrum section is what this bench times, whatever surface the scene draws.
        scene = scene_from_args(args, acting_only=False)
        params = copy.deepcopy(scene.spectrum)
        out = check_output(args.json, "--json", ".json") if args.json else None
        ctx = create_context(args.adapter)
        print(f"adapter: {ctx.description}", file=sys.stderr)
        report = {"adapter": ctx.description, "update": time_updates(ctx, params, args.updates, args.warmup)}
        u = report["update"]
        gpu = u["gpu_ms"]
        print(f"update N={params.resolution} x {params.cascades} cascades: "
              + (f"GPU median {gpu['median']:.2f} ms (p10 {gpu['p10']:.2f}, p90 {gpu['p90']:.2f}), " if gpu else "")
              + f"CPU submit-to-done median {u['cpu_ms']['median']:.2f} ms; still frame: "
              f"{u['still_frame']['compute_passes']} passes, {u['still_frame']['gpu_ms']:.2f} ms GPU")
        if args.renderer_pass:
            timed = report["pass"] = time_pass(ctx, scene, args.size, args.updates, args.warmup)
            print(f"renderer's pass at {args.size[0]}x{args.size[1]}: CPU submit-to-done median "
                  f"{timed['cpu_ms']['median']:.2f} ms" + (f", GPU median {timed['gpu_ms']['median']:.2f} ms"
                                                           if timed["gpu_ms"] else ""))
        if args.sweep:
            report["sweep"] = sweep(ctx, params, updates=args.sweep_updates)
        if args.image_sweep:
            report["image_sweep"] = image_sweep(ctx, scene, args.size)
        if out:
            print(f"wrote {write_text(out, json.dumps(report, indent=2) + chr(10), '--json', '.json')}")
    except (ParamError, AdapterError, UsageError, OutputError, ValueError) as error:
        print(f"wgpu-ocean: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    return 0


if __name__ == "__main__":
    sys.exit(main())
