"""The disk cache of built assets: ``.npy`` files in ``$WGPU_OCEAN_CACHE`` (else
``~/.cache/wgpu-ocean``), keyed by the asset's name, arguments and ASSET_VERSION, kept to
CACHE_LIMIT_BYTES by least recent use."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Callable

import numpy as np

# Bump whenever a builder's output changes for the same arguments: it is part of every
# cache key, so stale files are simply never looked up again (and age out, see trim_cache).
ASSET_VERSION = 2
# The disk cache keeps its most recently used files up to this total: the default scene's
# assets take about 9 MB, each further sky.seed about 7.4 MB, each terrain seed 0.25 MB.
CACHE_LIMIT_BYTES = 256 * 2**20


def cache_dir() -> Path:
    """``$WGPU_OCEAN_CACHE`` if set (and not empty), else ``~/.cache/wgpu-ocean``."""
    env = os.environ.get("WGPU_OCEAN_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "wgpu-ocean"


def cache_path(name: str, args: dict) -> Path:
    """Where ``cached(name, args, ...)`` keeps its file: name + a hash of args and version."""
    key = json.dumps({"args": args, "version": ASSET_VERSION}, sort_keys=True)
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:16]
    return cache_dir() / f"{name}-{digest}.npy"


def cached(name: str, args: dict, build: Callable[[], np.ndarray]) -> np.ndarray:
    """Return ``build()``, memoised on disk as ``<cache_dir>/<name>-<hash>.npy``.

    ``args`` must be JSON-serialisable; together with ASSET_VERSION it forms the key. The
    file is written to a temporary name in the same folder and then moved into place with
    os.replace, so a reader never sees a half-written file. An unreadable (corrupt) file is
    rebuilt; a missing or read-only cache folder just means building every time. A file's
    modification time marks its last use, and after each new file the folder is trimmed to
    CACHE_LIMIT_BYTES (see :func:`trim_cache`).
    """
    path = cache_path(name, args)
    try:
        array = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError):
        pass  # missing, unreadable or truncated: build it
    else:
        with contextlib.suppress(OSError):
            os.utime(path)  # used now: the last to go when the cache is trimmed
        return array
    array = build()
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{name}-", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as f:
            np.save(f, array, allow_pickle=False)
        os.replace(tmp, path)
        tmp = None
        trim_cache(path.parent, keep=path)
    except OSError:
        pass  # cannot write the cache: the built array is still good
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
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
