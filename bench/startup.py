"""Start-up, step by step, in fresh processes: python bench/startup.py [--size 64x64] [--runs 5]
[--target LABEL=PYTHON[:SOURCE] ...] [--json bench/results/startup_64.json]

Each run starts one process per target that times, with the default scene: the interpreter's start,
the imports (wgpu_ocean.cli and the renderer), the device (adapter and device, wgpu-native's load and
its C types), the renderer's making, the first frame (encode, submit, read back), the PNG and the
process's exit; then, again per target, the whole ``wgpu-ocean render --size S`` command's wall time
(which also times a second frame). Targets run interleaved, run after run, so a machine's load falls
on each alike; medians are printed. A target is an interpreter (a venv's python, a wheel's venv)
and, optionally, a source folder put first on its path (a baseline checkout, as ``git worktree add``
makes one; each process runs in a scratch folder, so the current one is not on its path). The default target is this interpreter with this checkout. The asset cache, Mesa's
shader cache and the type list are whatever the processes find: run once first for a warm cache.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STEPS = ("python", "imports", "device", "renderer", "first frame", "PNG", "exit")

# Runs in the timed process; prints each step's end on the monotonic clock (one clock for all processes).
CHILD = """
import json, sys, time
marks = {"python": time.monotonic()}
import wgpu_ocean.cli
from wgpu_ocean import gpu
from wgpu_ocean.gpu import create_context
from wgpu_ocean.io import write_png
from wgpu_ocean.params import default_scene
from wgpu_ocean.renderer import Renderer
marks["imports"] = time.monotonic()
width, height = map(int, sys.argv[1].split("x"))
if hasattr(gpu, "own_the_instance"):  # as the command line does (a checkout from before it has none)
    gpu.own_the_instance()
ctx = create_context()
marks["device"] = time.monotonic()
renderer = Renderer(width, height, ctx=ctx)
marks["renderer"] = time.monotonic()
image = renderer.render(default_scene())
marks["first frame"] = time.monotonic()
write_png(sys.argv[2], image[..., :3], "--out")
marks["PNG"] = time.monotonic()
print(json.dumps({"marks": marks, "module": wgpu_ocean.cli.__file__}), flush=True)
"""


def parse_target(text: str) -> tuple[str, str, str | None]:
    label, sep, rest = text.partition("=")
    if not sep or not label or not rest:
        raise argparse.ArgumentTypeError(f"--target {text!r}: expected LABEL=PYTHON or LABEL=PYTHON:SOURCE")
    python, _, source = rest.partition(":")
    # The processes run in a scratch folder: paths are taken from here (a bare name is looked up on PATH).
    python = str(Path(python).absolute()) if os.sep in python else python
    return label, python, str(Path(source).resolve()) if source else None


def environment(source: str | None) -> dict:
    env = dict(os.environ)
    if source:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [source, env.get("PYTHONPATH")]))
    return env


def time_steps(python: str, source: str | None, size: str, out: Path) -> tuple[dict, str]:
    """Each step's seconds in one fresh process, and the wgpu_ocean it imported."""
    started = time.monotonic()
    done = subprocess.run([python, "-c", CHILD, size, str(out)], env=environment(source), cwd=out.parent,
                          capture_output=True, text=True, check=False)
    ended = time.monotonic()
    if done.returncode != 0:
        raise SystemExit(f"startup: {python} failed: {done.stderr.strip().splitlines()[-1:]}")
    report = json.loads(done.stdout.strip().splitlines()[-1])
    marks = {"start": started, **report["marks"], "exit": ended}
    names = list(marks)
    return {b: marks[b] - marks[a] for a, b in zip(names, names[1:])}, report["module"]


def time_command(python: str, source: str | None, size: str, out: Path) -> float:
    """The wall seconds of ``wgpu-ocean render --size size`` in a fresh process."""
    started = time.monotonic()
    subprocess.run([python, "-m", "wgpu_ocean.cli", "render", "--size", size, "--out", str(out)],
                   env=environment(source), cwd=out.parent, capture_output=True, check=True)
    return time.monotonic() - started


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", default="64x64", help="WxH of the frame (default 64x64)")
    parser.add_argument("--runs", type=int, default=5, help="processes per target and measure (default 5)")
    parser.add_argument("--target", action="append", type=parse_target, metavar="LABEL=PYTHON[:SOURCE]",
                        help="an interpreter (and a source folder first on its path) to time; repeatable")
    parser.add_argument("--json", type=Path, help="write the runs and medians here")
    args = parser.parse_args(argv)
    targets = args.target or [("this checkout", sys.executable, str(ROOT))]
    runs = {label: {"steps": [], "command_s": []} for label, _, _ in targets}
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch) / "startup.png"
        for run in range(args.runs):
            for label, python, source in targets:
                steps, module = time_steps(python, source, args.size, out)
                runs[label]["steps"].append(steps)
                runs[label]["module"] = module
            for label, python, source in targets:
                runs[label]["command_s"].append(time_command(python, source, args.size, out))
            print(f"run {run + 1}/{args.runs} done", file=sys.stderr)
    medians = {label: {**{step: statistics.median(s[step] for s in r["steps"]) for step in STEPS},
                       "to the PNG": statistics.median(sum(s[k] for k in STEPS[:-1]) for s in r["steps"]),
                       "render command": statistics.median(r["command_s"])}
               for label, r in runs.items()}
    print(f"start-up at {args.size}, median of {args.runs} fresh processes a target (seconds)")
    print("| step | " + " | ".join(medians) + " |")
    print("| --- |" + " --- |" * len(medians))
    for step in [*STEPS, "to the PNG", "render command"]:
        print(f"| {step} | " + " | ".join(f"{m[step]:.2f}" for m in medians.values()) + " |")
    for label, r in runs.items():
        print(f"{label}: {r['module']}")
    if args.json:
        args.json.write_text(json.dumps({"size": args.size, "runs": runs, "medians": medians}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
