"""What the commands' command lines share: argparse types that say what is allowed, the scene
options (--scene, --set, --adapter), the one-line usage error and its exit status.

cli.py (render, view) and the commands it dispatches to (bench, animate, sweep, the spectrum
bench) import these from here, and this imports none of them: no command imports cli.py, so the
command modules form no import cycle.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .gpu import ADAPTER_CHOICES
from .params import apply_overrides, default_scene, load_scene

EXIT_USAGE = 2


class UsageError(Exception):
    """Bad input found after argument parsing; printed as one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit status 2)."""

    def error(self, message: str):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def at_least(least: int, unit: str = ""):
    """An argparse type: an integer >= ``least`` (of ``unit``, named in the error)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer{unit and ' number of ' + unit}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"{value} is not allowed: at least {least}{unit and ' ' + unit}")
        return value

    return parse


positive_size = at_least(1, "pixels")


def window_size(text: str) -> tuple[int, int]:
    width, sep, height = text.lower().partition("x")
    if not sep:
        raise argparse.ArgumentTypeError(f"{text!r} is not a size: allowed WxH, e.g. 1024x1024")
    return positive_size(width), positive_size(height)


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, help="TOML scene file (default: the original's scene)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override one parameter, e.g. sky.time_of_day=18 or waves.0.amplitude=0.2")
    parser.add_argument("--adapter", choices=ADAPTER_CHOICES, default=None,
                        help="force a GPU or the CPU (lavapipe) adapter; also WGPU_OCEAN_ADAPTER")


def scene_from_args(args):
    scene = load_scene(args.scene) if args.scene else default_scene()
    return apply_overrides(scene, args.overrides)
