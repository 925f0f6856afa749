"""Reading input files and writing result files (PNG, JSON, TOML), each checked before any work.

Inputs (scene files, viewer scripts) are read by :func:`read_text`: a regular file (not a device
such as ``/dev/zero``, which would be read until memory runs out), at most MAX_INPUT_BYTES, UTF-8
with or without a byte-order mark. TOML goes through :func:`parse_toml` (text: a ``--set`` value)
or :func:`read_toml` (a file), the one place TOML is parsed.

Every file the CLI, the viewer and the bench write goes through here:

* :func:`check_output` runs before any rendering: the name has the right suffix, its folder exists
  and is writable, and the name is not a folder or a device (``/dev/full``), so a bad ``--out`` is
  found before minutes of work, not after.
* :func:`write_bytes` and the helpers on top of it write to a temporary file in the same folder and
  move it over the target with ``os.replace``: a failed write (a full disk, an interrupt) leaves no
  half-written file and an existing one untouched. The new file gets the mode any other tool
  would give it: an existing file's mode when overwriting, else 0666 less the umask (a temporary
  file alone would be 0600).

Failures are :class:`InputError` and :class:`OutputError`, whose str is one line naming the file
and the reason.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

NEW_FILE_MODE = 0o666  # before the umask, as open(..., "w") creates files
MAX_INPUT_BYTES = 16 * 2**20  # a scene or script file; the default scene is 3 KB


class InputError(ValueError):
    """An input file that cannot be read; its str is one line (read_text's without the file's name,
    read_toml's with it)."""


class OutputError(ValueError):
    """A result file that cannot be written; its str is one line."""


def read_text(path: str | os.PathLike, limit: int = MAX_INPUT_BYTES) -> str:
    """The UTF-8 text of a small input file (a byte-order mark is dropped)."""
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise InputError("not a regular file")
        if info.st_size > limit:
            raise InputError(f"{info.st_size:,} bytes is too large: allowed up to {limit:,}")
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as error:
        raise InputError(error.strerror or str(error)) from error
    if len(data) > limit:
        raise InputError(f"more than {limit:,} bytes: too large")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise InputError(f"not UTF-8 text (byte 0x{data[error.start]:02x} at offset {error.start})") from None


def parse_toml(text: str) -> dict:
    """``tomllib.loads``, its failures (a syntax error, arrays nested thousands deep) as InputError."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"invalid TOML: {e}") from e
    except RecursionError:
        raise InputError("invalid TOML: nested too deeply") from None


def read_toml(path: str | os.PathLike, what: str, error: type[Exception] = InputError) -> dict:
    """The parsed TOML file ``path`` (a ``what``: "scene file", "script"), as :func:`read_text` reads
    it. A failure is ``error``, the one-line error type of the caller: the file's name, then why."""
    try:
        text = read_text(path)
    except InputError as e:
        raise error(f"{path}: cannot read {what}: {e}") from e
    try:
        return parse_toml(text)
    except InputError as e:
        raise error(f"{path}: {e}") from e


def check_output(path: str | os.PathLike, option: str, suffix: str) -> Path:
    """``path`` made absolute, if a ``suffix`` file can be written there (checked before any work)."""
    path = Path(os.path.abspath(path))
    if path.suffix.lower() != suffix:
        raise OutputError(f"{option} {path} is not allowed: the file name must end in {suffix}")
    if path.is_dir():
        raise OutputError(f"{option} {path} is a folder: name a {suffix} file to write")
    if path.exists() and not path.is_file():
        raise OutputError(f"{option} {path} is not a regular file: name a {suffix} file to write")
    if not path.parent.is_dir():
        raise OutputError(f"{option} {path}: folder {path.parent} does not exist")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {path}: folder {path.parent} is not writable")
    return path


def _current_umask() -> int:
    mask = os.umask(0o022)  # reading the umask means setting it; put it straight back
    os.umask(mask)
    return mask


def _mode_for(path: Path) -> int:
    try:
        return stat.S_IMODE(path.stat().st_mode)
    except FileNotFoundError:
        return NEW_FILE_MODE & ~_current_umask()


def move_into_place(temporary: str | os.PathLike, path: Path) -> None:
    """Rename a finished temporary file (made 0600 by tempfile) onto ``path``, with the mode
    ``path`` has, or a new file's under the umask."""
    os.chmod(temporary, _mode_for(path))
    os.replace(temporary, path)


def write_atomic(path: Path, data: bytes) -> None:
    """``data`` at ``path``: either all of it or, if writing fails (OSError), the file as it was."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())  # a full disk may only show here
        move_into_place(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_bytes(path: str | os.PathLike, data: bytes, option: str, suffix: str) -> Path:
    """Check ``path`` (as :func:`check_output`) and write ``data`` there atomically; returns the path."""
    path = check_output(path, option, suffix)
    try:
        write_atomic(path, data)
    except OSError as error:
        raise OutputError(f"{option}: cannot write {path}: {error.strerror or error}") from error
    return path


def write_text(path: str | os.PathLike, text: str, option: str, suffix: str) -> Path:
    return write_bytes(path, text.encode("utf-8"), option, suffix)


def png_bytes(image) -> bytes:
    """An (h, w, 3 or 4) uint8 image encoded as PNG: the one encoder every PNG goes through, so
    an animation frame equals render's file byte for byte."""
    import imageio.v3 as iio

    return iio.imwrite("<bytes>", image, extension=".png")


def png_image(data: bytes):
    """The image of PNG bytes (as png_bytes made them)."""
    import imageio.v3 as iio

    return iio.imread(data, extension=".png")


def write_png(path: str | os.PathLike, image, option: str) -> Path:
    """An image as a PNG file, atomically."""
    return write_bytes(path, png_bytes(image), option, ".png")
