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
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm

from .arguments import UsageError, positive_size
from .farm import Farm, in_order
from .io import check_output, png_image
from .outputs import Mp4Writer, PngSequence, check_video_size

EXIT_INTERRUPTED = 130
DEFAULT_FPS = 30.0
MP4 = ".mp4"


def positive_number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"{text} is not allowed: a number above 0")
    return value


def add_farm_arguments(parser: argparse.ArgumentParser) -> None:
    """--workers / --scheduler, shared by animate and sweep."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_count, metavar="N",
                       help="render on a local Dask cluster of N worker processes (default: in this process)")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="render on the workers of a running Dask scheduler")


def positive_count(text: str) -> int:
    value = positive_number(text)
    if not value.is_integer():
        raise argparse.ArgumentTypeError(f"{text} is not allowed: a whole number, at least 1")
    return int(value)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    length = parser.add_mutually_exclusive_group(required=True)
    length.add_argument("--duration", type=positive_number, metavar="SECONDS", help="clip length in seconds")
    length.add_argument("--frames", type=positive_count, metavar="N", help="number of frames")
    parser.add_argument("--fps", type=positive_number, default=DEFAULT_FPS, help=f"frames per second (default {DEFAULT_FPS:g})")
    parser.add_argument("--width", type=positive_size, default=1024)
    parser.add_argument("--height", type=positive_size, default=1024)
    parser.add_argument("--out", required=True, metavar="clip.mp4|frames/%05d.png",
                        help="an H.264 mp4 (even sizes) or a PNG sequence pattern (resumable)")
    add_farm_arguments(parser)


def frame_count(args) -> int:
    count = args.frames if args.frames is not None else round(args.duration * args.fps)
    if count < 1:
        raise UsageError(f"--duration {args.duration:g} at --fps {args.fps:g} is no frame: allowed at least 1 / fps")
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

    def check(self) -> None:
        """A ParamError for the first frame whose scene is not valid, before anything renders."""
        for k in range(len(self)):
            self[k]


def open_output(text: str, width: int, height: int):
    """A PngSequence, or the checked mp4 path; before anything renders."""
    if Path(text).suffix.lower() == MP4:
        check_video_size("--out", width, height)
        return check_output(text, "--out", MP4)
    if "%" not in text:
        raise UsageError(f"--out {text} is not allowed: a .mp4 file or a PNG sequence pattern like frames/%05d.png")
    sequence = PngSequence(text, "--out", width, height)
    check_output(sequence.path(0), "--out", ".png")
    return sequence


class _Interrupted(Exception):
    pass


def _stop_on_sigterm(signum, frame):
    raise _Interrupted


def render_sequence(farm: Farm, scenes, sequence: PngSequence, args, label: str) -> int:
    """Render the frames of ``scenes`` that ``sequence`` lacks; returns how many it wrote."""
    todo = [k for k in range(len(scenes)) if not sequence.done(k)]
    if len(todo) < len(scenes):
        print(f"{len(scenes) - len(todo)} of {len(scenes)} frames already there: rendering the other {len(todo)}")
    with tqdm(total=len(todo), desc=label, unit="frame", file=sys.stderr) as bar:
        for index, png in farm.render(((k, scenes[k]) for k in todo), args.width, args.height, args.adapter):
            sequence.write(index, png)
            bar.update()
    return len(todo)


def render_video(farm: Farm, scenes, path: Path, args) -> int:
    writer = Mp4Writer(path, args.width, args.height, args.fps)
    complete = False
    try:
        with tqdm(total=len(scenes), desc="animate", unit="frame", file=sys.stderr) as bar:
            for _, png in in_order(farm.render(enumerate(scenes), args.width, args.height, args.adapter)):
                writer.add(png_image(png))
                bar.update()
        complete = True
    finally:
        writer.close(complete)
    return len(scenes)


def sequence_state(sequence: PngSequence, count: int) -> str:
    done = sum(sequence.done(k) for k in range(count))
    return f"{done} of {count} frames are written; rerun the same command to render the rest"


def run_farm(args, work, what: str, left_behind) -> int:
    """Run ``work(farm)`` on the farm the arguments name. A Ctrl-C or SIGTERM ends it with status 130
    and one line: ``left_behind()`` says what the interrupted run leaves."""
    previous = signal.signal(signal.SIGTERM, _stop_on_sigterm)
    start = time.perf_counter()
    try:
        with Farm(args.workers, args.scheduler) as farm:
            print(f"rendering {what} {farm.description}")
            written = work(farm)
    except (KeyboardInterrupt, _Interrupted):
        print(f"wgpu-ocean: interrupted: {left_behind()}", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGTERM, previous)
    seconds = time.perf_counter() - start
    print(f"rendered {written} frames in {seconds:.1f} s ({written / seconds:.2f} frames/s)")
    return 0


def run(args, animation) -> int:
    """``animation``: keyframes.Animation of the scene (the CLI has refused --set of keyframed keys)."""
    output = open_output(args.out, args.width, args.height)
    count = frame_count(args)
    scenes = FrameScenes(animation, frame_times(animation.scene.time, args.fps, count))
    scenes.check()
    what = f"{count} frames ({count / args.fps:g} s at {args.fps:g} fps, {args.width}x{args.height}) to {args.out}"
    if isinstance(output, PngSequence):
        return run_farm(args, lambda farm: render_sequence(farm, scenes, output, args, "animate"), what,
                        lambda: sequence_state(output, count))
    return run_farm(args, lambda farm: render_video(farm, scenes, output, args), what,
                    lambda: f"no video written ({output} is as it was)")
