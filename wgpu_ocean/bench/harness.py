"""Timing frames: animated frames rendered offscreen, their CPU and per-pass GPU times, the flat-pass
floor, and a counter of the device objects a frame creates.

Frames are animated (scene time advances FRAME_DT a frame; the sky is static unless it animates)
and rendered offscreen. Whole-frame time is the CPU time from submit until the GPU is done (a
one-pixel read-back waits for it); per-pass times come from the renderer's timestamp queries
(``renderer.stats.pass_ms``) where the adapter has them, else only the CPU frame time exists and
the report says so. The floor is one clear plus one flat full-screen triangle at the same size
and format (rgba8unorm), timed the same way in the same run.
"""

from __future__ import annotations

import copy
import sys
import time

import numpy as np
import wgpu

from ..extras import require

FRAME_DT = 1.0 / 60.0
CREATE_METHODS = ("create_buffer", "create_buffer_with_data", "create_texture", "create_sampler", "create_bind_group",
                  "create_bind_group_layout", "create_pipeline_layout", "create_render_pipeline",
                  "create_compute_pipeline", "create_shader_module", "create_query_set")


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



def animated_frames(scene, frames: int, warmup: int, label: str, turn: float = 0.0):
    """Yield (timed, scene) for ``warmup`` then ``frames`` frames of a copy of ``scene``, its time
    advancing FRAME_DT a frame from the scene's own (and its camera's yaw ``turn`` degrees), with a
    progress bar; timed is False in the warm-up."""
    scene = copy.deepcopy(scene)
    start_time, start_yaw = scene.time, scene.camera.yaw
    with require("bench", "tqdm").tqdm(total=warmup + frames, desc=label, unit="frame", file=sys.stderr) as progress:
        for i in range(warmup + frames):
            scene.time = start_time + i * FRAME_DT
            scene.camera.yaw = start_yaw + i * turn
            yield i >= warmup, scene
            progress.update()


def time_frames(renderer, scene, frames: int, warmup: int, label: str, per_frame=None, floor: FlatFloor | None = None,
                counter: CreationCounter | None = None, turn: float = 0.0):
    """Median/p10/p90 of frame and pass times over ``frames`` animated frames (after ``warmup``), and
    the passes kept in any of them (not drawn again: their targets held the frame already).

    With ``floor`` the flat pass is timed in alternation with the frames, so both see the same load;
    with ``counter`` the device objects each frame creates are counted; ``turn``: the camera turns
    that many degrees a frame.
    """
    frame_ms, pass_ms, floor_ms, created, kept = [], {}, [], [], set()
    for timed, frame_scene in animated_frames(scene, frames, warmup, label, turn):
        if per_frame is not None:
            per_frame(renderer)
        before = counter.count if counter else 0
        ms, passes = render_frame(renderer, frame_scene)
        if timed:
            frame_ms.append(ms)
            created.append((counter.count if counter else 0) - before)
            for name, value in passes.items():
                pass_ms.setdefault(name, []).append(value)
            kept.update(renderer.stats.kept)
            if floor is not None:
                floor_ms.append(floor.frame_ms())
    result = {"frame_ms": percentiles(frame_ms), "passes": {k: percentiles(v) for k, v in pass_ms.items()},
              "kept": [p.name for p in renderer.passes if p.name in kept],
              "created_per_frame": float(np.median(created)) if created else 0.0}
    if floor is not None:
        result["floor_ms"] = percentiles(floor_ms)
    return result


def time_alternating(renderer, scenes: dict, frames: int, warmup: int, label: str) -> dict:
    """time_frames for several scenes at once, one frame of each in turn (at the same animated
    time), so a shared machine's changing load falls on all of them alike: {name: result}."""
    for name, scene in scenes.items():
        for _, frame_scene in animated_frames(scene, 0, warmup, f"{label}: warm-up {name}"):
            render_frame(renderer, frame_scene)
    frame_ms = {name: [] for name in scenes}
    pass_ms = {name: {} for name in scenes}
    runs = {name: animated_frames(scene, frames, 0, f"{label}: {name}") for name, scene in scenes.items()}
    for _ in range(frames):
        for name, run in runs.items():
            _, frame_scene = next(run)
            ms, passes = render_frame(renderer, frame_scene)
            frame_ms[name].append(ms)
            for pass_name, value in passes.items():
                pass_ms[name].setdefault(pass_name, []).append(value)
    return {name: {"frame_ms": percentiles(frame_ms[name]), "passes": {k: percentiles(v) for k, v in pass_ms[name].items()}}
            for name in scenes}


def print_times(label: str, stats: dict) -> None:
    print(f"{label:<52} median {stats['median']:8.2f} ms   p10 {stats['p10']:8.2f}   p90 {stats['p90']:8.2f}")
