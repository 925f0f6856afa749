"""Reading input files and writing result files (PNG, JSON, TOML), each checked before any work.

Inputs (scene files, viewer scripts) are read by :func:`read_text`: a regular file (not a device
such as ``/dev/zero``, which would be read until memory runs out), at most MAX_INPUT_BYTES, UTF-8
with or without a byte-order mark. TOML goes through :func:`parse_toml` (text: a ``--set`` value)
or :func:`read_toml` (a file), the one place TOML is parsed.

Every file the CLI, the viewer and the bench write goes through here:

* :func:`check_output` runs before any rendering: the name has the right suffix, its folder exists
  and is writable, and the name is not a folder or a device (``/dev/full``), so a bad ``--out`` is
  found before minutes of work, not after.
* :func:`write_bytes` and the helpers on top of it write to a temporary file in the same folder,
  read it back, and move it over the target with ``os.replace`` only if it holds what was meant:
  a failed write (a full disk, an interrupt) leaves no half-written file and an existing one
  untouched. The new file gets the mode any other tool would give it: an existing file's mode
  when overwriting, else 0666 less the umask (a temporary file alone would be 0600).
* Temporary files are named ``.<name>.<pid>.<random>.tmp`` (:func:`temporary_beside`): what a
  killed process (SIGKILL, a power cut) leaves is removed by the next one to write in that folder.
* Names are checked against the file system's own limit (``NAME_MAX``, less what the temporary
  name adds), so a too-long name fails in the check, not after the work.

Failures are :class:`InputError` and :class:`OutputError`, whose str is one line naming the file
and the reason.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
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
# What a temporary name adds to its target's: ".", ".", the pid (pid_max is at most 2^22, 7
# digits) and mkstemp's "." + 8 random characters + ".tmp".
TEMPORARY_SUFFIX = ".tmp"
TEMPORARY_EXTRA = len("..") + 7 + len(".abcdefgh") + len(TEMPORARY_SUFFIX)
_TEMPORARY = re.compile(r"^\..+\.(\d+)\.[a-z0-9_]{8}\.tmp$")
_SWEPT: set[str] = set()  # folders whose stale temporaries this process has removed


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
    except ValueError:  # Python's own limit on the digits of an int (4300 by default)
        limit = sys.get_int_max_str_digits()
        found = re.search(rf"\d{{{limit + 1},}}", text)
        where = ""
        if found:
            start = text.rfind("\n", 0, found.start()) + 1
            key = text[start:found.start()].partition("=")[0].strip()
            where = f" at line {text.count(chr(10), 0, found.start()) + 1}" + (f" ({key})" if key else "")
        raise InputError(f"invalid TOML{where}: a number of more than {limit} digits: allowed at most {limit}") from None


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
    check_name_length(path, option)
    if path.is_dir():
        raise OutputError(f"{option} {path} is a folder: name a {suffix} file to write")
    if path.exists() and not path.is_file():
        raise OutputError(f"{option} {path} is not a regular file: name a {suffix} file to write")
    if not path.parent.is_dir():
        raise OutputError(f"{option} {path}: folder {path.parent} does not exist")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {path}: folder {path.parent} is not writable")
    return path


def check_name_length(path: Path, option: str) -> None:
    """An OutputError if ``path``'s name (with its temporary's additions) is longer than its file system allows."""
    try:
        name_max = os.pathconf(path.parent, "PC_NAME_MAX")
        path_max = os.pathconf(path.parent, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096  # what POSIX systems have where they cannot say
    name, whole = len(os.fsencode(path.name)), len(os.fsencode(str(path)))
    if name + TEMPORARY_EXTRA > name_max:
        raise OutputError(f"{option} {path.name[:40]}...: the name is {name} bytes long: allowed up to "
                          f"{name_max - TEMPORARY_EXTRA} bytes here ({name_max} less {TEMPORARY_EXTRA} for its temporary file)")
    if whole + TEMPORARY_EXTRA > path_max:
        raise OutputError(f"{option}: the path is {whole} bytes long: allowed up to {path_max - TEMPORARY_EXTRA} bytes here")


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


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # another user's process: there, but not ours to signal
    return True


def remove_stale_temporaries(folder: Path) -> None:
    """Remove the temporary files of ``folder`` (as :func:`temporary_beside` names them) whose
    process no longer runs; once per folder and process (a PNG sequence writes thousands)."""
    key = os.path.abspath(folder)
    if key in _SWEPT:
        return
    _SWEPT.add(key)
    with contextlib.suppress(OSError), os.scandir(folder) as entries:
        for entry in entries:
            match = _TEMPORARY.match(entry.name)
            if match and int(match.group(1)) != os.getpid() and not _running(int(match.group(1))):
                with contextlib.suppress(OSError):
                    os.unlink(entry.path)


def temporary_beside(path: Path) -> tuple[int, str]:
    """(fd, name) of a new temporary file in ``path``'s folder, named after ``path`` and this process."""
    remove_stale_temporaries(path.parent)
    return tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=TEMPORARY_SUFFIX, dir=path.parent)


def read_back(name: str | os.PathLike, data: bytes) -> None:
    """An OSError unless the file ``name`` holds exactly ``data`` (a short or lost write shows here)."""
    with open(name, "rb") as f:
        if f.read(len(data) + 1) != data:
            raise OSError(errno.EIO, "the written file does not read back as written")


def write_atomic(path: Path, data: bytes) -> None:
    """``data`` at ``path``: either all of it or, if writing fails (OSError), the file as it was."""
    fd, tmp = temporary_beside(path)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())  # a full disk may only show here
        read_back(tmp, data)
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
