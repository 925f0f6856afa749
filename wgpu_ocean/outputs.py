"""Where many rendered frames go: a PNG sequence (resumable) or an H.264 mp4 (all or nothing).

Frames travel as PNG bytes (``io.png_bytes``, the encoder ``render`` writes its PNG with, so a frame
file equals ``render``'s file byte for byte). A sequence is named by a printf pattern
(``frames/%05d.png``); each frame is written to a temporary file beside it and renamed, so a frame
file is either complete or absent, and a rerun skips the frames that are there (``is_complete``).
A video goes to a temporary file in the target's folder and replaces the target only when every
frame is in, ffmpeg has exited cleanly and the file, opened again, holds every frame at the frame
rate asked for; an interrupted or failed encode (a disk that fills while the trailer is written)
leaves the target as it was, and says why in one line.
"""

from __future__ import annotations

import contextlib
import os
import re
import struct
import subprocess
import tempfile
from fractions import Fraction
from pathlib import Path

import numpy as np

from .extras import require
from .io import OutputError, move_into_place, temporary_beside, write_atomic

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"  # the IEND chunk: empty, and its CRC
FRAME_NUMBER = re.compile(r"%0?\d*d")
HASHES = re.compile(r"#+")  # frame_####.png, as render tools write it: %04d
H264_CRF = 18  # x264's constant-quality scale, 0 lossless .. 51; 18 is visually lossless
VIDEO_PIXELS = "yuv420p"  # what players expect of H.264; it needs even sizes (chroma is halved)


def is_complete(path: Path, width: int, height: int) -> bool:
    """Whether ``path`` is a whole PNG of the given size: signature, IHDR size and the closing IEND."""
    try:
        with open(path, "rb") as f:
            head = f.read(24)
            f.seek(0, os.SEEK_END)
            if f.tell() < len(head) + len(PNG_END):
                return False
            f.seek(-len(PNG_END), os.SEEK_END)
            tail = f.read()
    except OSError:
        return False
    return (head[:8] == PNG_SIGNATURE and head[12:16] == b"IHDR"
            and struct.unpack(">II", head[16:24]) == (width, height) and tail == PNG_END)


def frame_pattern(text: str) -> str:
    """A printf pattern from ``frames/%05d.png`` (as it is) or ``frames/#####.png`` (one run of #, as many
    digits as it has #)."""
    if "%" in text or len(HASHES.findall(text)) != 1:
        return text
    return HASHES.sub(lambda run: f"%0{len(run.group())}d", text)


class PngSequence:
    """Frames ``pattern % index``; ``pattern`` holds exactly one frame-number field (``%05d``, or
    ``#####``: frame_pattern). The caller checks that the folder exists (io.check_output on ``path(0)``)."""

    def __init__(self, pattern: str, option: str, width: int, height: int):
        pattern = frame_pattern(pattern)
        fields = FRAME_NUMBER.findall(pattern.replace("%%", ""))
        if len(fields) != 1 or pattern.replace("%%", "").count("%") != 1:
            raise OutputError(f"{option} {pattern} is not allowed: a PNG sequence needs one frame-number "
                              "field, e.g. frames/%05d.png or frames/#####.png")
        self.pattern, self.width, self.height = pattern, width, height

    def path(self, index: int) -> Path:
        return Path(self.pattern % index).resolve()

    def done(self, index: int) -> bool:
        return is_complete(self.path(index), self.width, self.height)

    def write(self, index: int, png: bytes) -> None:
        path = self.path(index)
        try:
            write_atomic(path, png)
        except OSError as error:
            raise OutputError(f"--out: cannot write {path}: {error.strerror or error}") from None


def check_video_size(option: str, width: int, height: int) -> None:
    if width % 2 or height % 2:
        raise OutputError(f"{option}: {width}x{height} is not allowed for an mp4 ({VIDEO_PIXELS} halves the "
                          "colour resolution): allowed even widths and heights, or a PNG sequence")


class Mp4Writer:
    """An H.264 mp4 at ``path``, fed frames in order; in place only after ``close(complete=True)``."""

    def __init__(self, path: Path, width: int, height: int, fps: float):
        imageio_ffmpeg = require("video", "imageio_ffmpeg")
        self.path, self.size, self.fps, self.frames = path, (width, height), Fraction(fps).limit_denominator(), 0
        fd, name = temporary_beside(path)
        os.close(fd)
        self.temporary = Path(name)
        self.log = tempfile.TemporaryFile()  # ffmpeg's errors: kept for the one line, never on the terminal
        command = [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-v", "error", "-f", "rawvideo", "-vcodec", "rawvideo",
                   "-s", f"{width}x{height}", "-pix_fmt", "rgb24", "-r", str(self.fps), "-i", "-", "-an",
                   "-vcodec", "libx264", "-pix_fmt", VIDEO_PIXELS, "-crf", str(H264_CRF), "-f", "mp4",
                   str(self.temporary)]
        # Its own session: a Ctrl-C reaches this process, which stops ffmpeg itself.
        self.encoder = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.log,
                                        start_new_session=True)

    def add(self, image: np.ndarray) -> None:
        try:
            self.encoder.stdin.write(np.ascontiguousarray(image[..., :3]).tobytes())
        except OSError:
            self.encoder.wait()
            raise OutputError(f"--out: cannot write {self.path}: {self._ffmpeg_error()}") from None
        self.frames += 1

    def _ffmpeg_error(self) -> str:
        self.log.seek(0)
        # Its lines start with the reporting component, "[out#0/mp4 @ 0x55d0...] ": no help to a reader.
        lines = [re.sub(r"^\[[^]]*\]\s*", "", line.strip())
                 for line in self.log.read().decode("utf-8", "replace").splitlines() if line.strip()]
        return f"ffmpeg exited with status {self.encoder.returncode}" + (f": {lines[-1]}" if lines else "")

    def _check(self) -> None:
        """An OutputError unless ffmpeg succeeded and the file holds every frame at self.fps."""
        import imageio_ffmpeg

        if self.encoder.returncode != 0:
            raise OutputError(f"--out: cannot write {self.path}: {self._ffmpeg_error()}")
        try:
            frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(self.temporary))
        except (OSError, RuntimeError) as error:
            # ffmpeg's message is its banner and configuration, then the reason, last.
            reason = [line.strip() for line in str(error).splitlines() if line.strip()][-1:] or [type(error).__name__]
            raise OutputError(f"--out: cannot write {self.path}: the encoded video does not open ({reason[0]})") from None
        # ffmpeg reports the length to 10 ms; a frame's time either way is the container's rounding.
        if frames != self.frames or abs(seconds - self.frames / self.fps) > 1.5 / self.fps + 0.02:
            raise OutputError(f"--out: cannot write {self.path}: the encoded video holds {frames} frames in "
                              f"{seconds:g} s, not {self.frames} at {float(self.fps):g} fps")

    def close(self, complete: bool) -> None:
        """Finish the file, check it and move it into place, or (``complete=False``) throw it away."""
        try:
            if complete:
                with contextlib.suppress(OSError):  # ffmpeg has gone: its status says why
                    self.encoder.stdin.close()
                self.encoder.wait()
                self._check()
                try:
                    with open(self.temporary, "rb") as f:
                        os.fsync(f.fileno())  # on the disk before it replaces anything
                    move_into_place(self.temporary, self.path)
                except OSError as error:
                    raise OutputError(f"--out: cannot write {self.path}: {error.strerror or error}") from None
        finally:
            if self.encoder.poll() is None:
                self.encoder.kill()
                self.encoder.wait()
            with contextlib.suppress(OSError):
                self.encoder.stdin.close()
            self.log.close()
            self.temporary.unlink(missing_ok=True)
