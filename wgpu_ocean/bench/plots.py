"""Plots of the sweeps: frame time against image (and geometric) error, one panel a sweep, the
machine, the size and the frame count named over them.

The sweeps of a ``bench --json`` file are drawn again without running them:
``python -m wgpu_ocean.bench.plots bench/results/sweeps_1024.json [--results DIR] [--plot ALL.png]``.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
import textwrap
from pathlib import Path

from ..io import write_bytes
from .sweeps import GEOMETRIC, SWEEPS

IMAGE_LABEL = "image error: RMSE x 255 (8-bit levels, linear RGB)"
GEOMETRIC_LABEL = "geometric error: p90 (pixels)"


def plot_sweeps(results: dict[str, list[dict]], path: Path, option: str, context: str) -> None:
    """``context``: the machine, size and frames the times are of (the figure's title)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(5.5 * len(results), 4.4), squeeze=False)
    for ax, (name, all_rows) in zip(axes[0], results.items()):
        # The geometry sweep's two families (grid sizes, probe counts) are two curves.
        families = {}
        for r in all_rows:
            families.setdefault(str(r["value"]).split()[0] if name == "geometry" else "", []).append(r)
        # The geometric error in pixels on an axis of its own: the image error is in 8-bit levels.
        geo_ax = ax.twinx() if name in GEOMETRIC else None
        for family, rows in families.items():
            # In frame-time order, the x axis: in parameter order noisy times drew zigzags.
            rows = sorted(rows, key=lambda r: r["frame_ms"])
            ms = [r["frame_ms"] for r in rows]
            err = [max(r["rmse"] * 255, 1e-3) for r in rows]
            line, = ax.plot(ms, err, "o-", label=f"{family} image".strip())
            if geo_ax is not None:  # dashed, in its image curve's colour
                geo_ax.plot(ms, [max(r["geo_px_p90"], 1e-3) for r in rows], "s--", color=line.get_color(),
                            label=f"{family} geometric".strip())
            for r, x, y in zip(rows, ms, err):
                ax.annotate(str(r["value"]), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, median (ms)")
        ax.set_ylabel(IMAGE_LABEL)
        ax.set_title(f"{SWEEPS[name][0]}")
        handles, labels = ax.get_legend_handles_labels()
        if geo_ax is not None:
            geo_ax.set_yscale("log")
            geo_ax.set_ylabel(GEOMETRIC_LABEL)
            more = geo_ax.get_legend_handles_labels()
            handles, labels = handles + more[0], labels + more[1]
        ax.legend(handles, labels, fontsize=8)
    fig.suptitle(textwrap.fill(context, 45 * len(results)), fontsize=9)
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=110)
    plt.close(fig)
    write_bytes(path, png.getvalue(), option, ".png")


def json_context(report: dict) -> str:
    """The title of a bench --json report's plots: its adapter, size and timed frames."""
    width, height = report["size"]
    return f"{report['adapter']}, {width}x{height}, {report['frames']} frames, CPU frame times"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m wgpu_ocean.bench.plots", description=__doc__.split("\n")[0])
    parser.add_argument("reports", nargs="+", type=Path, help="bench --json files holding sweeps")
    parser.add_argument("--results", type=Path, default=Path("bench/results"), help="folder of the sweep_NAME.png")
    parser.add_argument("--plot", type=Path, help="also one PNG of each file's sweeps together")
    args = parser.parse_args(argv)
    for path in args.reports:
        report = json.loads(path.read_text())
        for name, rows in report["sweeps"].items():
            plot_sweeps({name: rows}, args.results / f"sweep_{name}.png", "--results", json_context(report))
            print(f"wrote {args.results / f'sweep_{name}.png'}")
        if args.plot:
            plot_sweeps(report["sweeps"], args.plot, "--plot", json_context(report))
            print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
