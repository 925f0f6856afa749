"""Rendering many independent frames: in this process, or on the workers of a Dask cluster.

A job is a resolved scene (no keyframes left: keyframes.Animation.scene_at); its result is the
frame as PNG bytes (io.png_bytes), small enough to send back to the client, which writes or
encodes them; so workers need no shared file system. Each process keeps one Renderer per adapter
choice (``renderer.shared_renderer``) and resizes it, so a worker creates its device, pipelines and assets once
for all its frames. A frame is a pure function of its scene, so any worker, in any order, gives
the bytes a serial render gives (on the same adapter and driver).

Lost workers are handled by the scheduler, which reruns their frames elsewhere; a frame whose
task raised is retried RETRIES times. The client keeps at most IN_FLIGHT_PER_THREAD frames per
worker thread submitted, so a long clip does not pile its results up on the workers.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import signal
import uuid
from collections.abc import Iterable, Iterator

from .arguments import Terminated
from .extras import require
from .io import png_bytes
from .params import Scene

RETRIES = 2
IN_FLIGHT_PER_THREAD = 3
CONNECT_TIMEOUT_S = 10

def render_png(scene: Scene, width: int, height: int, adapter: str | None) -> bytes:
    """One frame as PNG bytes, on this process's Renderer (renderer.shared_renderer)."""
    from .renderer import shared_renderer

    return png_bytes(shared_renderer(width, height, adapter).render(scene)[..., :3])


class FarmError(ValueError):
    """No cluster to render on (cannot start or reach one); one line."""


class Farm:
    """Where frames are rendered: this process (``workers`` and ``scheduler`` None), a LocalCluster
    of ``workers`` processes, or the running scheduler at ``scheduler`` (``tcp://host:port``)."""

    def __init__(self, workers: int | None = None, scheduler: str | None = None, client=None):
        self.workers, self.scheduler = workers, scheduler
        self.client = client
        self._stack = contextlib.ExitStack()

    @property
    def description(self) -> str:
        """Where frames render: "in this process", "on ..."."""
        if self.scheduler:
            return f"on the Dask scheduler at {self.scheduler}"
        if self.workers:
            return f"on a local Dask cluster of {self.workers} worker process{'es' if self.workers > 1 else ''}"
        return "in this process" if self.client is None else "on the given Dask client"

    def __enter__(self) -> Farm:
        if self.client is None and (self.workers or self.scheduler):
            distributed = require("distributed", "distributed")
            try:
                if self.scheduler:
                    self.client = self._stack.enter_context(distributed.Client(self.scheduler, timeout=CONNECT_TIMEOUT_S))
                else:
                    # The workers start with SIGINT ignored (a process keeps that through exec): a
                    # Ctrl-C at the terminal reaches the whole process group, and each worker would
                    # print its traceback; this process alone stops and closes the cluster.
                    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
                    try:
                        # One thread a worker: a Renderer is used by one frame at a time. The dashboard on
                        # a free port (":0"): Dask's own 8787 may be taken, and it would warn so on stderr.
                        cluster = self._stack.enter_context(distributed.LocalCluster(
                            n_workers=self.workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                            silence_logs=logging.ERROR))
                    finally:
                        signal.signal(signal.SIGINT, previous)
                    self.client = self._stack.enter_context(distributed.Client(cluster))
            except (OSError, TimeoutError) as e:
                self._stack.close()
                raise FarmError(f"cannot render {self.description}: {e}") from None
        return self

    @property
    def dashboard(self) -> str | None:
        """The Dask dashboard's address, when frames render on a cluster that has one."""
        return getattr(self.client, "dashboard_link", None) if self.client is not None else None

    def __exit__(self, kind, error, trace) -> None:
        if kind is not None and issubclass(kind, (KeyboardInterrupt, Terminated)):
            # Interrupted (Ctrl-C, SIGTERM): the cluster is closed with frames still running, and its loggers
            # would report each stopped task; the one line about the interruption says it all.
            logging.getLogger("distributed").setLevel(logging.CRITICAL)
        self._stack.close()

    def render(self, jobs: Iterable[tuple[int, Scene]], width: int, height: int,
               adapter: str | None) -> Iterator[tuple[int, bytes]]:
        """(index, PNG bytes) for each (index, scene) job, in the order frames finish."""
        if self.client is None:
            for index, scene in jobs:
                yield index, render_png(scene, width, height, adapter)
            return
        from distributed import as_completed

        jobs = iter(jobs)
        window = IN_FLIGHT_PER_THREAD * max(1, sum(self.client.nthreads().values()))
        run = uuid.uuid4().hex[:8]  # task keys must be new for every run
        index_of = {}

        def submit(index, scene):
            future = self.client.submit(render_png, scene, width, height, adapter, pure=False, retries=RETRIES,
                                        key=f"wgpu-ocean-frame-{index}-{run}")
            index_of[future.key] = index
            return future

        running = as_completed([submit(*job) for job in itertools.islice(jobs, window)])
        for future in running:
            yield index_of.pop(future.key), future.result()
            future.release()
            job = next(jobs, None)
            if job is not None:
                running.add(submit(*job))


def in_order(results: Iterable[tuple[int, bytes]], first: int = 0) -> Iterator[tuple[int, bytes]]:
    """The same results, in index order from ``first`` (those that arrive early wait here)."""
    waiting = {}
    expected = first
    for index, data in results:
        waiting[index] = data
        while expected in waiting:
            yield expected, waiting.pop(expected)
            expected += 1
