"""Where many rendered frames go: a PNG sequence (resumable) or an H.264 mp4 (all or nothing).

Frames travel as PNG bytes (``io.png_bytes``, the encoder ``render`` writes its PNG with, so a frame
file equals ``render``'s file byte for byte). A sequence is named by a printf pattern
(``frames/%05d.png``); each frame is written to a temporary file beside it and renamed, so a frame
file is either complete or absent, and a rerun skips the frames that are there (``is_complete``).
A video goes to a temporary file in the target's folder and replaces the target only when every
frame is in; an interrupted or failed encode leaves the target as it was.
"""

from __future__ import annotations

import os
import re
import struct
import tempfile
from fractions import Fraction
from pathlib import Path

import numpy as np

from .io import OutputError, move_into_place, write_atomic

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"  # the IEND chunk: empty, and its CRC
FRAME_NUMBER = re.compile(r"%0?\d*d")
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


class PngSequence:
    """Frames ``pattern % index``; ``pattern`` holds exactly one printf integer field (``%05d``).
    The caller checks that the folder exists (io.check_output on ``path(0)``)."""

    def __init__(self, pattern: str, option: str, width: int, height: int):
        fields = FRAME_NUMBER.findall(pattern.replace("%%", ""))
        if len(fields) != 1 or pattern.replace("%%", "").count("%") != 1:
            raise OutputError(f"{option} {pattern} is not allowed: a PNG sequence needs one frame-number "
                              "field, e.g. frames/%05d.png")
        self.pattern, self.width, self.height = pattern, width, height

    def path(self, index: int) -> Path:
        return Path(self.pattern % index).resolve()

    def done(self, index: int) -> bool:
        return is_complete(self.path(index), self.width, self.height)

    def write(self, index: int, png: bytes) -> None:
        write_atomic(self.path(index), png)


def check_video_size(option: str, width: int, height: int) -> None:
    if width % 2 or height % 2:
        raise OutputError(f"{option}: {width}x{height} is not allowed for an mp4 ({VIDEO_PIXELS} halves the "
                          "colour resolution): allowed even widths and heights, or a PNG sequence")


class Mp4Writer:
    """An H.264 mp4 at ``path``, fed frames in order; in place only after ``close(complete=True)``."""

    def __init__(self, path: Path, width: int, height: int, fps: float):
        import imageio_ffmpeg

        self.path, self.size = path, (width, height)
        fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".mp4")
        os.close(fd)
        self.temporary = Path(name)
        # macro_block_size=1: imageio-ffmpeg would otherwise rescale sizes that are not multiples of 16.
        self.encoder = imageio_ffmpeg.write_frames(
            str(self.temporary), self.size, fps=Fraction(fps).limit_denominator(), codec="libx264",
            pix_fmt_in="rgb24", pix_fmt_out=VIDEO_PIXELS, quality=None, macro_block_size=1,
            ffmpeg_log_level="error", output_params=["-crf", str(H264_CRF)],
        )
        self.encoder.send(None)

    def add(self, image: np.ndarray) -> None:
        self.encoder.send(np.ascontiguousarray(image[..., :3]))

    def close(self, complete: bool) -> None:
        """Finish the file and move it into place, or (``complete=False``) throw it away."""
        try:
            self.encoder.close()
            if complete:
                move_into_place(self.temporary, self.path)
        finally:
            self.temporary.unlink(missing_ok=True)
