"""``wgpu-ocean animate``: a clip of the scene, to an mp4 or a PNG sequence, here or on a Dask cluster.

Frame k shows the scene at time ``time + k / fps`` (``time`` is the scene's, 0 unless set), with
its keyframes resolved there (keyframes.py): fixed steps, so every frame is reproducible and equals
``render --set time=...`` at that time byte for byte. All frames' scenes are built and validated
before anything renders. A PNG sequence renders only the frames not already there (resume by
rerunning the same command); an mp4 appears only when complete. On Ctrl-C (or SIGTERM) the frames
written so far stay, and the command says how many and exits with status 130.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .arguments import EXIT_INTERRUPTED, Terminated, UsageError, add_size_argument, ending
from .extras import require
from .farm import Farm, in_order
from .io import check_output, png_image
from .outputs import Mp4Writer, PngSequence, check_video_size

DEFAULT_FPS = 30.0
MP4 = ".mp4"
# Frame rates: below 0.01 a frame is minutes of scene time apart (and mp4 time bases stop holding
# it), above 240 no display shows the frames apart.
MIN_FPS, MAX_FPS = 0.01, 240.0
# A clip's length: a day of film at 24 fps is 2 073 600 frames; the client holds a time for each
# and a resume looks at each frame's file, so a count beyond that is a typo, not a clip.
MAX_FRAMES = 2_073_600


def number_in(least: float, most: float):
    """An argparse type: a number in least..most (``least`` itself excluded when it is 0)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not (least < value if least == 0.0 else least <= value) or not value <= most:
            allowed = f"a number above 0, at most {most:g}" if least == 0.0 else f"{least:g}..{most:g}"
            raise argparse.ArgumentTypeError(f"{text} is not allowed: {allowed}")
        return value

    return parse


def count_in(most: int):
    """An argparse type: a whole number 1..most, written as digits (1e3 is not a count)."""
    def parse(text: str) -> int:
        digits = text.strip()
        if not digits.isdigit() or len(digits) > len(str(most)) or not 1 <= int(digits) <= most:
            shown = digits if len(digits) <= 24 else digits[:21] + "..."
            raise argparse.ArgumentTypeError(f"{shown} is not allowed: a whole number 1..{most}")
        return int(digits)

    return parse


WORKER_MEMORY_BYTES = 512 * 2**20  # a worker rendering a 1024^2 default frame peaked at 236 MB RSS; Dask's own on top


def cpu_cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def max_workers() -> tuple[int, str]:
    """(most local workers this machine can run, why): one a core, each with WORKER_MEMORY_BYTES free."""
    psutil = require("distributed", "psutil")  # Dask's own dependency: workers need the extra anyway
    cores, free = cpu_cores(), psutil.virtual_memory().available
    most = max(1, min(cores, free // WORKER_MEMORY_BYTES))
    return most, (f"{cores} core{'s' if cores > 1 else ''}, {free / 2**30:.1f} GiB free at "
                  f"{WORKER_MEMORY_BYTES // 2**20} MiB a worker")


def worker_count(text: str) -> int:
    """--workers N: 1 up to max_workers()."""
    most, why = max_workers()
    try:
        return count_in(most)(text)
    except argparse.ArgumentTypeError as e:
        raise argparse.ArgumentTypeError(f"{e} on this machine ({why})") from None


_SCHEDULER = re.compile(r"^(tcp|tls)://([A-Za-z0-9_.-]+|\[[0-9A-Fa-f:.]+\]):(\d{1,5})$")


def scheduler_address(text: str) -> str:
    match = _SCHEDULER.match(text)
    if not match or not 1 <= int(match.group(3)) <= 65535:
        raise argparse.ArgumentTypeError(f"{text[:80]!r} is not allowed: a Dask scheduler address "
                                         "tcp://HOST:PORT (or tls://), port 1..65535")
    return text


def add_farm_arguments(parser: argparse.ArgumentParser) -> None:
    """--workers / --scheduler, shared by animate and sweep."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=worker_count, metavar="N",
                       help="render on a local Dask cluster of N worker processes, at most one a core "
                            "(without it: in this process)")
    where.add_argument("--scheduler", type=scheduler_address, metavar="tcp://HOST:PORT",
                       help="render on the workers of a running Dask scheduler")


def frame_range(text: str) -> range:
    """FIRST-LAST (both included) as a range of frame indices."""
    first, sep, last = text.partition("-")
    if not (sep and first.isdigit() and last.isdigit()) or int(first) > int(last):
        raise argparse.ArgumentTypeError(f"{text[:80]!r} is not a frame range: allowed FIRST-LAST, e.g. 0-99 (FIRST <= LAST)")
    return range(int(first), int(last) + 1)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    length = parser.add_mutually_exclusive_group(required=True)
    length.add_argument("--duration", type=number_in(0.0, MAX_FRAMES / MIN_FPS), metavar="SECONDS",
                        help="clip length in seconds")
    length.add_argument("--frames", type=count_in(MAX_FRAMES), metavar="N", help="number of frames")
    parser.add_argument("--fps", type=number_in(MIN_FPS, MAX_FPS), default=DEFAULT_FPS,
                        help=f"frames per second, {MIN_FPS:g}..{MAX_FPS:g}")
    add_size_argument(parser)
    parser.add_argument("--range", type=frame_range, metavar="FIRST-LAST",
                        help="render only these frames of the clip (0 is the first; both included): a PNG "
                             "sequence keeps the clip's frame numbers, an mp4 holds just these")
    parser.add_argument("--out", required=True, metavar="clip.mp4|frames/%05d.png|frames/#####.png",
                        help="an H.264 mp4 (even sizes) or a PNG sequence pattern (resumable)")
    add_farm_arguments(parser)


def frame_count(args) -> int:
    count = args.frames if args.frames is not None else round(args.duration * args.fps)
    if count < 1:
        raise UsageError(f"--duration {args.duration:g} at --fps {args.fps:g} is no frame: allowed at least 1 / fps")
    if count > MAX_FRAMES:
        raise UsageError(f"--duration {args.duration:g} at --fps {args.fps:g} is {count} frames: allowed up to "
                         f"{MAX_FRAMES} ({MAX_FRAMES / args.fps:g} s at this fps)")
    return count


def frame_times(start: float, fps: float, count: int) -> list[float]:
    """Frame k at ``start + k / fps``: each time from its index, so no rounding accumulates."""
    return [start + k / fps for k in range(count)]


class FrameScenes(Sequence):
    """The scene of each frame, made when asked for (a long clip need not hold them all)."""

    def __init__(self, animation, times: list[float]):
        self.animation, self.times = animation, times

    def __len__(self) -> int:
        return len(self.times)

    def __getitem__(self, k: int):
        return self.animation.scene_at(self.times[k])

    def check(self, frames: range) -> None:
        """A ParamError for the first of ``frames`` whose scene is not valid, before anything renders."""
        self.animation.check([self.times[k] for k in frames])


def open_output(text: str, width: int, height: int, count: int):
    """A PngSequence of ``count`` frames, or the checked mp4 path; before anything renders."""
    if Path(text).suffix.lower() == MP4:
        require("video", "imageio_ffmpeg")
        check_video_size("--out", width, height)
        return check_output(text, "--out", MP4)
    if "%" not in text and "#" not in text:
        raise UsageError(f"--out {text} is not allowed: a .mp4 file or a PNG sequence pattern like frames/%05d.png "
                         "or frames/#####.png")
    sequence = PngSequence(text, "--out", width, height)
    check_output(sequence.path(0), "--out", ".png")
    check_output(sequence.path(count - 1), "--out", ".png")  # an unpadded number's longest name
    return sequence


def progress_bar(total: int, label: str):
    """A progress bar on stderr counting frames (tqdm, of the video extra)."""
    return require("video", "tqdm").tqdm(total=total, desc=label, unit="frame", file=sys.stderr)


def render_sequence(farm: Farm, scenes, sequence: PngSequence, args, label: str, frames: range | None = None) -> int:
    """Render the ``frames`` of ``scenes`` (all by default) that ``sequence`` lacks; returns how many it wrote."""
    frames = range(len(scenes)) if frames is None else frames
    todo = [k for k in frames if not sequence.done(k)]
    if len(todo) < len(frames):
        print(f"{len(frames) - len(todo)} of {len(frames)} frames already there: rendering the other {len(todo)}")
    with progress_bar(len(todo), label) as bar:
        for index, png in farm.render(((k, scenes[k]) for k in todo), *args.size, args.adapter):
            sequence.write(index, png)
            bar.update()
    return len(todo)


def render_video(farm: Farm, scenes, path: Path, args, frames: range) -> int:
    writer = Mp4Writer(path, *args.size, args.fps)
    complete = False
    try:
        with progress_bar(len(frames), "animate") as bar:
            jobs = ((k, scenes[k]) for k in frames)
            for _, png in in_order(farm.render(jobs, *args.size, args.adapter), first=frames.start):
                writer.add(png_image(png))
                bar.update()
        complete = True
    finally:
        writer.close(complete)
    return len(frames)


def sequence_state(sequence: PngSequence, frames: range) -> str:
    done = sum(sequence.done(k) for k in frames)
    return f"{done} of {len(frames)} frames are written; rerun the same command to render the rest"


def run_farm(args, work, what: str, left_behind, frames: int) -> int:
    """Run ``work(farm)`` on the farm the arguments name (no more workers than ``frames``). A Ctrl-C
    or SIGTERM ends it with status 130 and one line: ``left_behind()`` says what the interrupted run leaves."""
    require("video", "tqdm")
    if args.workers or args.scheduler:
        require("distributed", "distributed")
    start = time.perf_counter()
    try:
        with Farm(args.workers and min(args.workers, frames), args.scheduler) as farm:
            print(f"rendering {what} {farm.description}")
            if farm.dashboard:
                print(f"Dask dashboard: {farm.dashboard}")
            written = work(farm)
    except (KeyboardInterrupt, Terminated):
        ending()
        print(f"wgpu-ocean: interrupted: {left_behind()}", file=sys.stderr)
        return EXIT_INTERRUPTED
    seconds = time.perf_counter() - start
    print(f"rendered {written} frames in {seconds:.1f} s ({written / seconds:.2f} frames/s)")
    return 0


def run(args, animation) -> int:
    """``animation``: keyframes.Animation of the scene (the CLI has refused --set of keyframed keys)."""
    count = frame_count(args)
    output = open_output(args.out, *args.size, count)
    frames = args.range or range(count)
    if frames.stop > count:
        raise UsageError(f"--range {frames.start}-{frames.stop - 1} is not allowed: the clip has {count} frames, "
                         f"allowed within 0-{count - 1}")
    scenes = FrameScenes(animation, frame_times(animation.scene.time, args.fps, count))
    scenes.check(frames)
    what = f"{count} frames ({count / args.fps:g} s at {args.fps:g} fps, {args.size[0]}x{args.size[1]}) to {args.out}"
    if args.range:
        what = f"frames {frames.start}-{frames.stop - 1} of {what}"
    if isinstance(output, PngSequence):
        return run_farm(args, lambda farm: render_sequence(farm, scenes, output, args, "animate", frames), what,
                        lambda: sequence_state(output, frames), len(frames))
    return run_farm(args, lambda farm: render_video(farm, scenes, output, args, frames), what,
                    lambda: f"no video written ({output} is as it was)", len(frames))
