"""Plots of the sweeps: frame time against image (and geometric) error, one panel a sweep."""

from __future__ import annotations

import io
from pathlib import Path

from ..io import write_bytes
from .sweeps import GEOMETRIC, SWEEPS


def plot_sweeps(results: dict[str, list[dict]], path: Path, option: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(5 * len(results), 4), squeeze=False)
    for ax, (name, all_rows) in zip(axes[0], results.items()):
        # The geometry sweep's two families (grid sizes, probe counts) are two curves.
        families = {}
        for r in all_rows:
            families.setdefault(str(r["value"]).split()[0] if name == "geometry" else "", []).append(r)
        for family, rows in families.items():
            ms = [r["frame_ms"] for r in rows]
            err = [max(r["rmse"] * 255, 1e-3) for r in rows]
            ax.plot(ms, err, "o-", label=f"{family} image RMSE x 255 (linear)".strip())
            if name in GEOMETRIC:
                ax.plot(ms, [max(r["geo_px_p90"], 1e-3) for r in rows], "s--", label=f"{family} geometric p90 (px)".strip())
            for r, x, y in zip(rows, ms, err):
                ax.annotate(str(r["value"]), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, median (ms)")
        ax.set_title(f"{SWEEPS[name][0]}")
        ax.legend(fontsize=8)
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=110)
    plt.close(fig)
    write_bytes(path, png.getvalue(), option, ".png")
