"""What the commands' command lines share: argparse types that say what is allowed, the scene
options (--scene, --set, --adapter), the one-line usage error and its exit status.

cli.py (render, view) and the commands it dispatches to (bench, animate, sweep, the spectrum
bench) import these from here, and this imports none of them: no command imports cli.py, so the
command modules form no import cycle.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from pathlib import Path

from .gpu import ADAPTER_CHOICES
from .params import apply_overrides, default_scene, load_scene

EXIT_USAGE = 2
EXIT_FAILURE = 1  # the machine failed the work (a disk filled, a folder went read-only)
EXIT_INTERRUPTED = 130  # as a shell reports a process a Ctrl-C ended
# An interrupt that landed in a finaliser is sent again this long after, once the finaliser is left.
REDELIVER_S = 0.05


class UsageError(Exception):
    """Bad input found after argument parsing; printed as one line, exit status 2."""


class DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """--help with each option's default, where it has one worth saying (not None, off or empty)."""

    def _get_help_string(self, action):
        if action.default in (None, False, [], "") or not action.help:
            return action.help
        return super()._get_help_string(action)
class Terminated(Exception):
    """SIGTERM, raised (by cli.main's handler) where the process is, so that it ends as a Ctrl-C does."""


def interrupts_leave_finalisers(previous_hook):
    """A sys.unraisablehook for a command's run: an interrupt (Ctrl-C, SIGTERM) whose exception was
    raised inside a finaliser (a wgpu object's ``__del__`` that the garbage collector ran where the
    signal landed) would be printed as "Exception ignored" with a traceback and then lost, the
    command running on to the end; it is sent to the process again instead, to land outside it
    (measured: about 1 in 50 Ctrl-Cs during an animation). Anything else goes to ``previous_hook``."""
    def hook(unraisable):
        kind = unraisable.exc_type
        if kind is not None and issubclass(kind, (KeyboardInterrupt, Terminated)):
            signum = signal.SIGINT if issubclass(kind, KeyboardInterrupt) else signal.SIGTERM
            threading.Timer(REDELIVER_S, os.kill, (os.getpid(), signum)).start()
            return
        previous_hook(unraisable)
    return hook


def ending() -> None:
    """The process is ending on an interrupt: a second Ctrl-C (or one still pending from C code)
    during the clean-up would otherwise escape as a traceback after the one line."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit status 2), and --help shows each
    option's default."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(*args, **kwargs)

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


class _SizeSide(argparse.Action):
    """--width N / --height N: the older spelling of one side of --size (``const``: 0 width, 1 height),
    kept so that existing command lines still work."""

    def __call__(self, parser, namespace, value, option_string=None):
        size = list(window_size(namespace.size) if isinstance(namespace.size, str) else namespace.size)
        size[self.const] = value
        namespace.size = tuple(size)


def add_size_argument(parser: argparse.ArgumentParser, default: str = "1024x1024",
                      what: str = "image size in pixels") -> None:
    """--size WxH (args.size, a (width, height) tuple), the one size option of every command."""
    # A string default goes through ``type`` (and --help shows it as written).
    parser.add_argument("--size", type=window_size, default=default, metavar="WxH", help=what)
    for side, name in enumerate(("width", "height")):
        parser.add_argument(f"--{name}", type=positive_size, dest="size", action=_SizeSide, const=side,
                            default=argparse.SUPPRESS, metavar="N", help=f"the {name} alone (older spelling of --size)")


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", metavar="NAME|FILE.toml",
                        help="a shipped scene by name (wgpu-ocean scenes lists them) or a TOML scene file "
                             "(without it: the original's scene)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override one parameter, e.g. sky.time_of_day=18 or waves.0.amplitude=0.2")
    parser.add_argument("--adapter", choices=ADAPTER_CHOICES, default=None,
                        help="force a GPU or the CPU (lavapipe) adapter; also WGPU_OCEAN_ADAPTER")


def scene_from_args(args, acting_only: bool = True):
    """The --scene with the --set items applied, its OBJ files checked: a bad path is found now, not
    after the adapter and the first frame's assets, seconds later. ``acting_only``: a --set that
    does nothing on the scene's surface model is refused (keys.apply_overrides)."""
    from .meshes import obj_key

    scene = apply_overrides(load_scene(args.scene) if args.scene else default_scene(), args.overrides, acting_only)
    for i, obj in enumerate(scene.objects):
        obj_key(obj.path, False, f"{args.scene}: objects.{i}.path")
    return scene
