"""The disk cache of built assets: ``.npy`` files in ``$WGPU_OCEAN_CACHE`` (else the platform's user
cache folder, by platformdirs: ``$XDG_CACHE_HOME/wgpu-ocean`` or ``~/.cache/wgpu-ocean`` on Linux,
``~/Library/Caches/wgpu-ocean`` on macOS, ``%LOCALAPPDATA%\\wgpu-ocean\\Cache`` on Windows), keyed by
the asset's name, arguments and ASSET_VERSION, kept to CACHE_LIMIT_BYTES by least recent use.

Each file is the array's ``.npy`` bytes followed by one line, ``sha256:<hex digest of those
bytes>`` (numpy's own reader stops at the array's end, so ``np.load`` still reads the file). A
file whose bytes do not match the line (a disk error, a file zeroed or cut in place), or that is
not a regular file at all (a FIFO would block the reader for good), is rebuilt and replaced, with
one line on stderr saying so.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import stat
import sys
from pathlib import Path
from typing import Callable

import numpy as np
import platformdirs

from ..io import write_atomic

# Bump whenever a builder's output changes for the same arguments: it is part of every
# cache key, so stale files are simply never looked up again (and age out, see trim_cache).
ASSET_VERSION = 3  # 3: files end in their checksum line
# The disk cache keeps its most recently used files up to this total: the default scene's
# assets take about 9 MB, each further sky.seed about 7.4 MB, each terrain seed 0.25 MB.
CACHE_LIMIT_BYTES = 256 * 2**20
CHECKSUM_PREFIX = b"sha256:"
CHECKSUM_LINE = len(CHECKSUM_PREFIX) + 64 + 1  # the prefix, the hex digest, a newline


class DamagedEntry(Exception):
    """A cache file that is there but cannot be trusted; its str says why."""


def cache_dir() -> Path:
    """``$WGPU_OCEAN_CACHE`` if set (and not empty), else the platform's user cache folder for wgpu-ocean."""
    env = os.environ.get("WGPU_OCEAN_CACHE")
    return Path(env) if env else Path(platformdirs.user_cache_dir("wgpu-ocean", appauthor=False))


def cache_path(name: str, args: dict) -> Path:
    """Where ``cached(name, args, ...)`` keeps its file: name + a hash of args and version."""
    key = json.dumps({"args": args, "version": ASSET_VERSION}, sort_keys=True)
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:16]
    return cache_dir() / f"{name}-{digest}.npy"


def entry_bytes(array: np.ndarray) -> bytes:
    """What a cache file holds for ``array``: its .npy bytes and their checksum line."""
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    data = buffer.getvalue()
    return data + CHECKSUM_PREFIX + hashlib.sha256(data).hexdigest().encode("ascii") + b"\n"


def read_entry(path: Path) -> np.ndarray:
    """The array in cache file ``path``: FileNotFoundError if there is none, DamagedEntry if it is not
    a regular file or does not match its checksum."""
    # O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer that never comes.
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
            raise DamagedEntry("is not a regular file")
        data = f.read()
    body, line = data[:-CHECKSUM_LINE], data[-CHECKSUM_LINE:]
    if len(data) < CHECKSUM_LINE or not line.startswith(CHECKSUM_PREFIX):
        raise DamagedEntry("has no checksum line")
    if hashlib.sha256(body).hexdigest().encode("ascii") != line[len(CHECKSUM_PREFIX):-1]:
        raise DamagedEntry("does not match its checksum")
    try:
        return np.load(io.BytesIO(body), allow_pickle=False)
    except (ValueError, EOFError) as error:
        raise DamagedEntry(f"is not an array ({error})") from None


def cached(name: str, args: dict, build: Callable[[], np.ndarray]) -> np.ndarray:
    """Return ``build()``, memoised on disk as ``<cache_dir>/<name>-<hash>.npy``.

    ``args`` must be JSON-serialisable; together with ASSET_VERSION it forms the key. The file
    is written (io.write_atomic: synced, read back, then renamed into place), so a reader never
    sees a half-written file. A damaged file is rebuilt, with one line on stderr; a missing or
    read-only cache folder just means building every time. A file's modification time marks
    its last use, and after each new file the folder is trimmed to CACHE_LIMIT_BYTES (see
    :func:`trim_cache`).
    """
    path = cache_path(name, args)
    try:
        array = read_entry(path)
    except DamagedEntry as why:
        print(f"wgpu-ocean: asset cache: {path} {why}: rebuilding it", file=sys.stderr)
    except OSError:
        pass  # missing or unreadable: build it
    else:
        with contextlib.suppress(OSError):
            os.utime(path)  # used now: the last to go when the cache is trimmed
        return array
    array = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, entry_bytes(array))
        trim_cache(path.parent, keep=path)
    except OSError:
        pass  # cannot write the cache: the built array is still good
    return array


def trim_cache(folder: Path, keep: Path, limit: int | None = None) -> None:
    """Delete the least recently used ``.npy`` files of ``folder`` until they total ``limit`` bytes
    (CACHE_LIMIT_BYTES) or less; ``keep`` (the file just written) stays whatever its size."""
    limit = CACHE_LIMIT_BYTES if limit is None else limit
    files = []
    for entry in os.scandir(folder):
        if entry.name.endswith(".npy") and entry.is_file():
            info = entry.stat()
            files.append((info.st_mtime_ns, info.st_size, Path(entry.path)))
    total = sum(size for _, size, _ in files)
    for _, size, path in sorted(files):
        if total <= limit:
            break
        if path != keep:
            with contextlib.suppress(OSError):
                path.unlink()
                total -= size
