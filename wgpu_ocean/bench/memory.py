"""Soak (``--soak N``): N animated frames, the process's resident memory (RSS) sampled after each.

The report gives RSS every 1000 frames (every N/10 for shorter runs), the growth after the
warm-up frames, its least-squares slope per 1000 frames, and the device objects a steady frame
created. A steady frame should hold RSS flat: anything per frame that is kept (a cache that never
evicts, a driver compiling a shader per draw) shows as a slope.
"""

from __future__ import annotations

import os
import resource
import sys

import numpy as np

from .harness import CreationCounter, animated_frames, render_frame

SOAK_REPORTS = 10  # RSS lines of a soak shorter than 10,000 frames; longer ones report every 1000


def resident_mb() -> float:
    """This process's resident set size in MiB (Linux: now, from /proc; elsewhere: the peak so far)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return peak / 2**20 if sys.platform == "darwin" else peak / 1024  # bytes on macOS, KiB elsewhere


def soak(renderer, scene, frames: int, warmup: int, counter: CreationCounter | None = None) -> dict:
    """RSS over ``frames`` animated frames after ``warmup``: samples, growth, slope per 1000 frames."""
    rss, created = [], []
    for timed, frame_scene in animated_frames(scene, frames, warmup, "soak"):
        before = counter.count if counter else 0
        render_frame(renderer, frame_scene)
        if timed:
            rss.append(resident_mb())
            created.append((counter.count if counter else 0) - before)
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
