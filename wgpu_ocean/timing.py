"""Per-pass GPU times from timestamp queries, or the CPU time of the whole frame without them.

Each render (or compute) pass asks ``writes(name)`` for its ``timestamp_writes``: a begin and an
end stamp. The timer is sized for the frame's passes (the renderer sums what each declares), and a
frame that asks for more is an error, never a silently untimed pass.
After the frame is submitted, ``read()`` waits for the GPU (a small buffer read-back) and sums
end - begin per name (the sky cube's six faces add up to one entry). The stamps are nanoseconds
(WebGPU's unit; on lavapipe the tick period is 1 ns, checked against a CPU clock by
tests/test_local_effects.py). The query set and buffers are made once; a frame creates nothing.
A pass that is several compute passes with copies between them (record_compute_passes) is one
span: its first pass's begin stamp to its last's end.
"""

from __future__ import annotations

import numpy as np
import wgpu

TICK_NS = 1.0


class PassTimer:
    def __init__(self, ctx, capacity: int):
        """``capacity``: the most GPU passes one frame begins."""
        self.enabled = ctx.has("timestamp-query")
        self.device = ctx.device
        self.capacity = capacity
        self.names: list[str] = []
        if self.enabled:
            self.query_set = self.device.create_query_set(type=wgpu.QueryType.timestamp, count=2 * capacity)
            self.resolve_buffer = self.device.create_buffer(
                size=16 * capacity, usage=wgpu.BufferUsage.QUERY_RESOLVE | wgpu.BufferUsage.COPY_SRC)

    @property
    def kind(self) -> str:
        return "gpu-timestamps" if self.enabled else "cpu"

    def begin(self) -> None:
        self.names = []

    def writes(self, name: str) -> dict | None:
        """``timestamp_writes`` for one render pass; passes of the same name add up."""
        if not self.enabled:
            return None
        if len(self.names) == self.capacity:
            raise RuntimeError(f"pass {name!r} is past the {self.capacity} GPU passes the timer was sized for "
                               "(a pass's render_passes is too small)")
        i = len(self.names)
        self.names.append(name)
        return {"query_set": self.query_set, "beginning_of_pass_write_index": 2 * i,
                "end_of_pass_write_index": 2 * i + 1}

    def resolve(self, encoder) -> None:
        if self.enabled and self.names:
            encoder.resolve_query_set(self.query_set, 0, 2 * len(self.names), self.resolve_buffer, 0)

    def read(self) -> dict[str, float]:
        """Milliseconds per pass name of the last submitted frame (waits for the GPU)."""
        if not self.enabled or not self.names:
            return {}
        stamps = np.frombuffer(self.device.queue.read_buffer(self.resolve_buffer, 0, 16 * len(self.names)),
                               dtype=np.uint64).reshape(-1, 2)
        ms: dict[str, float] = {}
        for name, (begin, end) in zip(self.names, stamps):
            ms[name] = ms.get(name, 0.0) + (int(end) - int(begin)) * TICK_NS / 1e6
        return ms


def record_compute_passes(encoder, label: str, steps: list, writes: dict | None) -> None:
    """``steps`` (each: a function recording its dispatches into a compute pass, and the
    copy_buffer_to_texture arguments of the copies after it) as compute passes labelled ``label``,
    one ending at each step with copies (a copy cannot be recorded inside a pass), timed as one
    pass: ``writes`` (a PassTimer's, or None) stamps the first pass's start and the last's end."""
    passes, dispatches = [], []  # (the dispatches of a compute pass, the copies after it)
    for record, copies in steps:
        dispatches.append(record)
        if copies:
            passes.append((dispatches, copies))
            dispatches = []
    if dispatches:
        passes.append((dispatches, ()))
    for i, (dispatches, copies) in enumerate(passes):
        ends = {"beginning_of_pass_write_index": i == 0, "end_of_pass_write_index": i == len(passes) - 1}
        stamps = None if writes is None or not any(ends.values()) else {
            key: value for key, value in writes.items() if ends.get(key, True)}
        cpass = encoder.begin_compute_pass(label=label, timestamp_writes=stamps)
        for record in dispatches:
            record(cpass)
        cpass.end()
        for copy in copies:
            encoder.copy_buffer_to_texture(*copy)
