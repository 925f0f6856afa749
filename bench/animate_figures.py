"""The README's animation figures: python bench/animate_figures.py WORKDIR [--json bench/results/animate_512.json]

1. The 10 s, 30 fps, 512x512 clip of scenes/bay_day.toml to mp4 (wall time; frame count and
   duration read back with imageio) and to a PNG sequence.
2. All 300 PNG frames against single renders at the same times (``render --set time=...``, run
   in this process through the CLI's main; the first few also as separate processes).
3. The first 60 frames with --workers 1 and --workers 2 (wall times, speed-up), and a 2-worker
   run in which one worker is killed after 10 frames (every frame again, compared byte for byte).
4. The README's contact sheet (--sheet): six frames of the clip, two seconds apart, a quarter size, in a row.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "bay_day.toml"
SIZE = ["--width", "512", "--height", "512"]
FPS, SECONDS, SHORT = 30, 10, 60
SEPARATE_PROCESSES = 5
SHEET_FRAMES, SHEET_SCALE = (0, 60, 120, 180, 240, 299), 4


def wgpu_ocean(*args) -> float:
    """Run the CLI as a user would; its wall time in seconds."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wgpu_ocean.cli", *map(str, args)], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    import imageio.v3 as iio
    import imageio_ffmpeg

    from wgpu_ocean import cli
    from wgpu_ocean.animate import frame_times
    from wgpu_ocean.farm import Farm

    parser = argparse.ArgumentParser()
    parser.add_argument("workdir", type=Path)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--sheet", type=Path, help="PNG contact sheet to write")
    args = parser.parse_args()
    work = args.workdir.resolve()
    (work / "frames").mkdir(parents=True, exist_ok=True)
    report = {"scene": str(SCENE.relative_to(ROOT)), "size": [512, 512], "fps": FPS}

    clip = work / "bay.mp4"
    report["mp4_wall_s"] = wgpu_ocean("animate", "--scene", SCENE, *SIZE, "--duration", SECONDS, "--fps", FPS, "--out", clip)
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(clip))
    meta = iio.immeta(clip, plugin="FFMPEG")
    report["mp4"] = {"frames": frames, "duration_s": seconds, "imageio_duration_s": meta["duration"],
                     "imageio_fps": meta["fps"], "decoded_frames": len(iio.imread(clip, plugin="FFMPEG", index=None))}
    pattern = work / "frames" / "%03d.png"
    report["png_wall_s"] = wgpu_ocean("animate", "--scene", SCENE, *SIZE, "--duration", SECONDS, "--fps", FPS,
                                      "--out", pattern)
    if args.sheet:
        contact_sheet(pattern, args.sheet)

    times = frame_times(0.0, FPS, FPS * SECONDS)
    single = work / "single.png"
    identical = 0
    for k, t in enumerate(times):
        if k < SEPARATE_PROCESSES:
            wgpu_ocean("render", "--scene", SCENE, *SIZE, "--set", f"time={t!r}", "--out", single)
        else:
            assert cli.main(["render", "--scene", str(SCENE), *SIZE, "--set", f"time={t!r}", "--out", str(single)]) == 0
        identical += single.read_bytes() == Path(str(pattern) % k).read_bytes()
    report["png_frames_identical_to_render"] = f"{identical}/{len(times)}"

    walls = {}
    for workers in (1, 2):
        out = work / f"workers{workers}"
        out.mkdir(exist_ok=True)
        walls[workers] = wgpu_ocean("animate", "--scene", SCENE, *SIZE, "--frames", SHORT, "--fps", FPS,
                                    "--out", out / "%03d.png", "--workers", workers)
        same = sum((out / f"{k:03d}.png").read_bytes() == Path(str(pattern) % k).read_bytes() for k in range(SHORT))
        report[f"workers_{workers}"] = {"wall_s": walls[workers], "frames_identical_to_serial": f"{same}/{SHORT}"}
    report["speed_up_2_over_1"] = walls[1] / walls[2]
    report["killed_worker"] = killed_worker_run(Farm, pattern, times[:SHORT])
    print(json.dumps(report, indent=2))
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


def contact_sheet(pattern: Path, path: Path) -> None:
    """SHEET_FRAMES side by side, each shrunk by SHEET_SCALE (a box filter)."""
    import imageio.v3 as iio
    import numpy as np

    n = SHEET_SCALE
    tiles = []
    for k in SHEET_FRAMES:
        image = iio.imread(str(pattern) % k).astype(np.float64)
        tiles.append(image.reshape(image.shape[0] // n, n, image.shape[1] // n, n, 3).mean(axis=(1, 3)))
    iio.imwrite(path, np.round(np.concatenate(tiles, axis=1)).astype(np.uint8))


def killed_worker_run(Farm, pattern: Path, times) -> dict:
    from distributed import Client, LocalCluster

    from wgpu_ocean.keyframes import Animation
    from wgpu_ocean.params import load_scene

    animation = Animation(load_scene(SCENE))
    jobs = [(k, animation.scene_at(t)) for k, t in enumerate(times)]
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None, silence_logs=logging.CRITICAL) as cluster, \
            Client(cluster) as client:
        pids = client.run(os.getpid)
        results, killed = {}, None
        start = time.perf_counter()
        for index, png in Farm(client=client).render(jobs, 512, 512, None):
            results[index] = png
            if len(results) == 10 and killed is None:
                busy = {w: len(keys) for w, keys in client.processing().items()}
                killed = max(busy, key=busy.get)
                os.kill(pids[killed], signal.SIGKILL)
        wall = time.perf_counter() - start
    same = sum(results.get(k) == Path(str(pattern) % k).read_bytes() for k in range(len(times)))
    return {"frames": len(results), "identical_to_serial": f"{same}/{len(times)}", "render_wall_s": wall}


if __name__ == "__main__":
    main()
