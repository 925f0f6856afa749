"""Speed against accuracy of the per-pixel water solve (wgsl/ray_surface.wgsl).

Speed: one full-screen triangle whose fragment solves its pixel's view ray (wgsl/ray_timing.wgsl)
into an rgba32float target, timed with timestamp queries (and the CPU, submit to done), beside
the bench's flat full-screen pass (:class:`bench.FlatFloor`) in the same run; the configurations
and the flat pass take turns every frame, so they see the same machine load.

Accuracy: the GPU's hits (readback.RayReadback, the same WGSL with the same constants) against
the float64 first crossings (reference.first_crossing) for the view rays of a pixel lattice, in
pixels as reference.pixel_error defines them (the bench's geometric error), over the lattice and
over the rows just below the horizon, where rays graze the waves for thousands of units.

``python -m wgpu_ocean.solver_bench --out bench/results/sweep_solver.md`` writes the table.
"""

from __future__ import annotations

import argparse
import copy
import math
import os
import sys
import time

import numpy as np
import wgpu

from .bench import FRAME_DT, FlatFloor, geometric_error, lattice_pixels, time_frames, wait_for_gpu
from .camera import Camera
from .cli import EXIT_USAGE, OneLineParser, at_least, one_line
from .frame import frame_uniforms, water_uniforms, wave_count
from .gpu import AdapterError
from .io import check_output, write_text
from .params import apply_overrides, default_scene
from .readback import RayReadback
from .reference import SurfaceReference, first_crossing, pixel_angle, pixel_error, pixel_rays
from .shaders import load_wgsl, struct_dtype
from .timing import PassTimer
from .waves import displacement_bound

TARGET_FORMAT = wgpu.TextureFormat.rgba32float
# Other views the defaults are timed in: more water on screen, the eye inside the slab or under it.
POSES = {
    "eye inside the slab (y 0.3)": ["camera.position=0,0.3,70"],
    "just above the slab (y 1.5)": ["camera.position=0,1.5,70"],
    "all water (y 20, pitch -20)": ["camera.position=0,20,70", "camera.pitch=-20"],
    "under the water (y -2, pitch 10)": ["camera.position=0,-2,70", "camera.pitch=10"],
}
LATTICE = 48  # sampled pixels per side of the accuracy lattice
HORIZON_ROWS = (1, 2, 4, 8, 16, 32)  # pixel rows below the horizon of the horizon band
HORIZON_COLUMNS = 32
# The configurations swept: pipeline constants of ray_surface.wgsl, each against its defaults.
SWEEP = [
    {},
    {"ray_march_steps": 12},
    {"ray_march_steps": 24},
    {"ray_march_steps": 48},
    {"ray_march_steps": 192},
    {"ray_slope": 0.05},
    {"ray_slope": 0.2},
    {"ray_slope": 0.4},
    {"ray_refine_steps": 2},
    {"ray_refine_steps": 8},
    {"ray_tolerance": 1e-4},
    {"ray_tolerance": 3e-3},
    {"ray_tolerance": 1e-2},
]


class SolverTiming:
    """The solve over every pixel of a ``width`` x ``height`` target, per set of pipeline constants."""

    def __init__(self, renderer, width: int, height: int):
        self.renderer, self.width, self.height = renderer, width, height
        device = self.device = renderer.device
        self.module = device.create_shader_module(code=load_wgsl("ray_timing.wgsl"))
        self.frame_buffer = device.create_buffer(size=struct_dtype("Frame").itemsize,
                                                 usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.water_buffer = device.create_buffer(size=struct_dtype("Water").itemsize,
                                                 usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.target = device.create_texture(size=(width, height, 1), format=TARGET_FORMAT,
                                            usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
        self.view = self.target.create_view()
        self.timer = PassTimer(renderer.ctx)
        fragment = wgpu.ShaderStage.FRAGMENT
        layout = device.create_bind_group_layout(entries=[
            {"binding": 0, "visibility": fragment, "buffer": {"type": "uniform"}},
            {"binding": 1, "visibility": fragment, "buffer": {"type": "uniform"}},
            {"binding": 2, "visibility": fragment, "sampler": {"type": "filtering"}},
            {"binding": 3, "visibility": fragment, "texture": {"sample_type": "float"}},
        ])
        self.layout = device.create_pipeline_layout(bind_group_layouts=[layout])
        water = renderer.water
        self.group = device.create_bind_group(layout=layout, entries=[
            {"binding": 0, "resource": {"buffer": self.frame_buffer}},
            {"binding": 1, "resource": {"buffer": self.water_buffer}},
            {"binding": 2, "resource": water.bump_sampler},
            {"binding": 3, "resource": water.heightmap},
        ])
        self.pipelines = {}

    def pipeline(self, constants: dict, entry: str):
        key = (entry, *sorted(constants.items()))
        if key not in self.pipelines:
            self.pipelines[key] = self.device.create_render_pipeline(
                layout=self.layout, vertex={"module": self.module, "entry_point": "vs_main"},
                fragment={"module": self.module, "entry_point": entry, "constants": constants,
                          "targets": [{"format": TARGET_FORMAT}]},
                primitive={"topology": "triangle-list"})
        return self.pipelines[key]

    def frame_ms(self, scene, constants: dict, scissor: bool = True, entry: str = "fs_solve") -> tuple[float | None, float]:
        """One solve of ``scene``'s view: (GPU ms from timestamps or None, CPU ms submit to done).
        ``scissor``: only the rows whose rays can meet the surface's slab run the solve (as a
        renderer should draw it: lavapipe pays the solve's first probe even where it returns at once).
        ``entry``: fs_solve, or fs_rays for the same pass without the solve."""
        camera = Camera.from_params(scene.camera, self.width / self.height)
        queue = self.device.queue
        queue.write_buffer(self.frame_buffer, 0, frame_uniforms(scene, camera, self.width, self.height).tobytes())
        queue.write_buffer(self.water_buffer, 0, water_uniforms(scene, camera, None, scene.water.grid).tobytes())
        pipeline = self.pipeline({"wave_count": wave_count(scene), **constants}, entry)
        start = time.perf_counter()
        self.timer.begin()
        encoder = self.device.create_command_encoder()
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": self.view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}],
            timestamp_writes=self.timer.writes("solve"))
        rpass.set_pipeline(pipeline)
        rpass.set_bind_group(0, self.group)
        if scissor:
            first, end = camera.rows_meeting_slab(self.height, displacement_bound(scene))
            rpass.set_scissor_rect(0, first, self.width, end - first)
        rpass.draw(3)
        rpass.end()
        self.timer.resolve(encoder)
        queue.submit([encoder.finish()])
        wait_for_gpu(self.device, self.target)
        cpu = (time.perf_counter() - start) * 1000.0
        return self.timer.read().get("solve"), cpu

    def read(self) -> np.ndarray:
        """The last solve: (height, width, 4) float32 of (t, rest x, rest z, hit)."""
        data = self.device.queue.read_texture({"texture": self.target},
                                              {"bytes_per_row": self.width * 16, "rows_per_image": self.height},
                                              (self.width, self.height, 1))
        return np.frombuffer(data, dtype=np.float32).reshape(self.height, self.width, 4).copy()


def time_configs(renderer, scene, configs: list[dict], frames: int, warmup: int, size=(1024, 1024)) -> dict:
    """Median ms of the solve for each configuration (GPU timestamps, CPU submit to done), of the
    same pass without the solve ("rays"), of the defaults over the whole screen ("whole screen")
    and of the flat pass (CPU), all taking turns every frame."""
    width, height = size
    timing = SolverTiming(renderer, width, height)
    floor = FlatFloor(renderer.device, width, height)
    runs = [(constants, True, "fs_solve") for constants in configs] + [({}, True, "fs_rays"), ({}, False, "fs_solve")]
    scene = copy.deepcopy(scene)
    start = scene.time
    gpu, cpu = [[] for _ in runs], [[] for _ in runs]
    flat = []
    for i in range(warmup + frames):
        scene.time = start + i * FRAME_DT
        for k, (constants, scissor, entry) in enumerate(runs):
            g, c = timing.frame_ms(scene, constants, scissor, entry)
            if i >= warmup:
                cpu[k].append(c)
                if g is not None:
                    gpu[k].append(g)
        f = floor.frame_ms()
        if i >= warmup:
            flat.append(f)
    median = lambda v: float(np.median(v)) if v else math.nan  # noqa: E731
    n = len(configs)
    return {"gpu_ms": [median(v) for v in gpu[:n]], "cpu_ms": [median(v) for v in cpu[:n]],
            "rays_gpu_ms": median(gpu[n]), "rays_cpu_ms": median(cpu[n]),
            "whole_screen_gpu_ms": median(gpu[n + 1]), "whole_screen_cpu_ms": median(cpu[n + 1]), "flat_ms": median(flat)}


def sample_pixels(camera, width: int, height: int, lattice: int = LATTICE,
                  horizon_rows=HORIZON_ROWS) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Integer pixels (x, y) where the accuracy is measured: a ``lattice`` x ``lattice`` lattice over
    the screen (as the bench's geometric error, denser), and the horizon band: HORIZON_COLUMNS
    pixels in each of the ``horizon_rows`` rows below the horizon."""
    below = int(np.floor(camera.horizon_row(height))) + np.array(horizon_rows) - 1
    keep = (below >= 0) & (below < height)
    bx = np.tile(np.linspace(0, width - 1, HORIZON_COLUMNS).astype(int), int(keep.sum()))
    return {"lattice": lattice_pixels(width, height, lattice), "horizon": (bx, np.repeat(below[keep], HORIZON_COLUMNS))}


class Accuracy:
    """The float64 first crossings of the view rays through some pixels, computed once, to score
    any configuration of the solver."""

    def __init__(self, renderer, scene, camera, pixels, width: int, height: int):
        self.scene, self.camera, self.height = scene, camera, height
        self.reference = SurfaceReference(scene, camera, renderer.bump_heights)
        self.eye = camera.local_position
        px, py = pixels
        dirs = pixel_rays(camera, width, height, px + 0.5, py + 0.5)
        t_near = camera.near / (dirs @ camera.forward)
        t, _ = first_crossing(self.reference, self.eye, dirs, t_near)
        self.water = np.isfinite(t)
        self.dirs, self.t_near, self.exact = dirs[self.water], t_near[self.water], t[self.water]
        self.readback = RayReadback(renderer)

    def pixels(self, constants: dict) -> np.ndarray:
        """Pixel errors (bench.geometric_error's measure) of the GPU's hits on the rays that meet the water."""
        hit, t, _, _ = self.readback.hits(self.scene, self.camera, self.eye, self.dirs, self.t_near, constants)
        t = np.where(hit, t, np.inf)
        return pixel_error(self.reference, self.eye, self.dirs, self.exact, t, pixel_angle(self.camera, self.height))


def stats(errors: np.ndarray) -> dict:
    return {"median": float(np.median(errors)), "p90": float(np.percentile(errors, 90)), "max": float(np.max(errors))}


def sweep_solver(renderer, scene=None, configs: list[dict] | None = None, frames: int = 10, warmup: int = 2,
                 lattice: int = LATTICE, horizon_rows=HORIZON_ROWS, poses: dict | None = None) -> dict:
    """The solve at the renderer's size for each configuration: ``rows``, each with its constants,
    ms (GPU, CPU, ratio to the flat pass) and pixel errors (median, p90, max) over the lattice and
    the horizon band of ``scene``'s view (sample_pixels); the baselines (``rays``, ``whole_screen``, ``flat`` ms);
    ``grid``: the same errors of the projected grid the renderer draws (scene.water.grid); and
    ``poses``: the defaults' ms in other views (``poses``, POSES unless given); ``frame_passes``:
    the renderer's own frame, GPU ms per pass, timed in the same run."""
    scene = scene or default_scene()
    configs = SWEEP if configs is None else configs
    width, height = renderer.width, renderer.height
    camera = Camera.from_params(scene.camera, width / height)
    samples = sample_pixels(camera, width, height, lattice, horizon_rows)
    accuracy = {name: Accuracy(renderer, scene, camera, pixels, width, height) for name, pixels in samples.items()}
    timing = time_configs(renderer, scene, configs, frames, warmup, (width, height))
    rows = []
    for k, constants in enumerate(configs):
        row = {"constants": constants, "gpu_ms": timing["gpu_ms"][k], "cpu_ms": timing["cpu_ms"][k],
               "flat_ratio": timing["cpu_ms"][k] / timing["flat_ms"]}
        row.update({name: {**stats(a.pixels(constants)), "rays": int(a.water.sum())} for name, a in accuracy.items()})
        rows.append(row)
    # The grid's water alone: terrain pixels hold the terrain's depth.
    water_only = apply_overrides(scene, ["terrain.enabled=false"])
    renderer.render(water_only)
    grid = {name: geometric_error(renderer, water_only, pixels=pixels)["pixels"] for name, pixels in samples.items()}
    # The renderer's own frame (the projected grid) in the same run, pass by pass.
    passes = {name: v["median"] for name, v in time_frames(renderer, scene, frames, warmup, "frame")["passes"].items()}
    views = {}
    for name, overrides in (POSES if poses is None else poses).items():
        t = time_configs(renderer, apply_overrides(scene, overrides), [{}], frames, warmup, (width, height))
        views[name] = {"gpu_ms": t["gpu_ms"][0], "rays_gpu_ms": t["rays_gpu_ms"], "flat_ratio": t["cpu_ms"][0] / t["flat_ms"]}
    return {"rows": rows, "grid": grid, "grid_n": scene.water.grid, "lattice": lattice, "horizon_rows": list(horizon_rows),
            "poses": views, "frame_passes": passes,
            **{k: v for k, v in timing.items() if not isinstance(v, list)}}


def solver_markdown(sweep: dict, context: str) -> str:
    head = ("| constants (else the defaults) | solve ms GPU | CPU | CPU / flat pass | lattice px median / p90 / max "
            "| horizon band px median / p90 / max |")
    lines = [f"### sweep: per-pixel solve ({context})", "", head, "|" + " --- |" * (head.count("|") - 1)]
    for r in sweep["rows"]:
        name = ", ".join(f"{k}={v}" for k, v in r["constants"].items()) or "defaults"
        la, ho = r["lattice"], r["horizon"]
        lines.append(f"| {name} | {r['gpu_ms']:.1f} | {r['cpu_ms']:.1f} | {r['flat_ratio']:.1f}x | "
                     f"{la['median']:.4f} / {la['p90']:.3f} / {la['max']:.2f} | "
                     f"{ho['median']:.3f} / {ho['p90']:.2f} / {ho['max']:.1f} |")
    la, ho = sweep["grid"]["lattice"], sweep["grid"]["horizon"]
    lines.append(f"| projected grid {sweep['grid_n']} (the renderer's depth) | | | | "
                 f"{la['median']:.4f} / {la['p90']:.3f} / {la['max']:.2f} | {ho['median']:.3f} / {ho['p90']:.2f} / {ho['max']:.1f} |")
    rows = sweep["rows"]
    lines += ["", f"Same pass without the solve (view rays and the rgba32float write only): {sweep['rays_gpu_ms']:.1f} ms GPU. "
              f"The defaults over the whole screen (no scissor to the rows that can see the water): "
              f"{sweep['whole_screen_gpu_ms']:.1f} ms GPU. Flat full-screen pass: {sweep['flat_ms']:.2f} ms (CPU, submit to done). "
              f"Rays: {rows[0]['lattice']['rays']} of the {sweep['lattice']}x{sweep['lattice']} lattice meet the water; the horizon "
              f"band is {rows[0]['horizon']['rays']} rays in the rows {', '.join(map(str, sweep['horizon_rows']))} px below the horizon."]
    if sweep["frame_passes"]:
        lines += ["", "The renderer's frame in the same run (GPU ms, median): " + ", ".join(
            f"{name} {ms:.1f}" for name, ms in sweep["frame_passes"].items()) + f" (water.grid {sweep['grid_n']})."]
    if sweep["poses"]:
        lines += ["", "The defaults in other views (the same scissor; ms GPU):", "",
                  "| view | solve ms GPU | the pass without the solve | CPU / flat pass |", "| --- | --- | --- | --- |"]
        lines += [f"| {name} | {v['gpu_ms']:.1f} | {v['rays_gpu_ms']:.1f} | {v['flat_ratio']:.1f}x |" for name, v in sweep["poses"].items()]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    from .renderer import Renderer

    parser = OneLineParser(prog="python -m wgpu_ocean.solver_bench", description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="write the table here (a .md file)")
    parser.add_argument("--frames", type=at_least(1), default=10, help="timed frames per configuration (default 10)")
    parser.add_argument("--warmup", type=at_least(0), default=2, help="untimed frames first (default 2)")
    args = parser.parse_args(argv)
    try:
        if args.out:
            check_output(args.out, "--out", ".md")
        renderer = Renderer(1024, 1024)
    except (AdapterError, ValueError) as error:
        print(f"{parser.prog}: error: {one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    sweep = sweep_solver(renderer, frames=args.frames, warmup=args.warmup)
    load = f", load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores" if hasattr(os, "getloadavg") else ""
    table = solver_markdown(sweep, f"{renderer.ctx.description}, 1024x1024, {args.frames} frames{load}")
    print(table)
    if args.out:
        print(f"wrote {write_text(args.out, table, '--out', '.md')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
