"""wgpu-ocean bench: the JSON report's schema, the floor ratio, a sweep row with its errors, the soak."""

import json

import numpy as np
import pytest

from wgpu_ocean import bench, cli
from wgpu_ocean.bench import CreationCounter, harness, memory
from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer


def test_bench_json_report(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "--size", "64x48", "--frames", "3", "--warmup", "1", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["size"] == [64, 48] and report["frames"] == 3 and report["adapter"]
    frame = report["frame_ms"]
    assert 0 < frame["p10"] <= frame["median"] <= frame["p90"]
    assert report["timing"] == "cpu" or set(report["passes"]) == {"cone", "composite"}  # drawn every frame
    assert report["kept"] == ["sky_cubemap", "reflection", "refraction", "main"]
    # The camera turning: everything that depends on the view is drawn every frame, the sky kept.
    turning = report["camera_turning"]
    assert turning["kept"] == ["sky_cubemap"]
    assert report["timing"] == "cpu" or {"reflection", "refraction", "main", "composite"} <= set(turning["passes"])
    assert all(p["median"] > 0 for p in report["passes"].values())
    assert report["floor_ratio"] > 0 and report["created_per_frame"] == 0
    assert "frame / floor" in capsys.readouterr().out


def test_bench_savings_time_the_frame_and_the_composite_on_and_off(tmp_path, capsys):
    out = tmp_path / "savings.json"
    assert cli.main(["bench", "--size", "32x32", "--frames", "1", "--warmup", "0", "--savings", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    savings, timed = report["savings"], report["timing"] != "cpu"
    assert list(savings) == list(bench.SAVINGS)
    for s in savings.values():
        assert s["on_ms"] > 0 and s["off_ms"] > 0
        assert not timed or (s["composite_on_ms"] > 0 and s["composite_off_ms"] > 0)
    assert "| on: composite ms | off: composite ms |" in capsys.readouterr().out


def test_bench_sweep_rows_have_errors(tmp_path):
    out = tmp_path / "sweep.json"
    assert cli.main(["bench", "--size", "48x48", "--frames", "1", "--warmup", "0", "--sweep", "local_scale",
                     "--results", str(tmp_path), "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["sweeps"]["local_scale"]
    assert [r["value"] for r in rows] == sorted(r["value"] for r in rows)
    reference = rows[-1]
    assert reference["rmse"] == 0.0, "the highest setting is the reference"
    assert all(r["rmse"] > 0 for r in rows[:-1]), "a coarser local target changes the image"
    assert all(r["frame_ms"] > 0 for r in rows)
    assert (tmp_path / "sweep_local_scale.md").exists()


def test_bench_geometry_sweep_and_grid_comparison(tmp_path, capsys, monkeypatch):
    """--sweep geometry: each grid size and probe count with its frame time, image error against
    the most probes and geometric error in pixels, a table and a plot; --compare-grid: the same
    scene with the projected grid, pass by pass. (Fewer settings than the real sweep: a 1025 grid
    costs its triangles at any size.)"""
    from wgpu_ocean.bench import sweeps

    key, values = sweeps.SWEEPS["geometry"]
    assert values[-1] == "pixel 128" and {"grid 513", "pixel 64"} <= set(values)
    monkeypatch.setitem(sweeps.SWEEPS, "geometry", (key, ["grid 65", "grid 129", "pixel 8", "pixel 32", "pixel 64"]))
    out = tmp_path / "sweep.json"
    assert cli.main(["bench", "--size", "48x48", "--frames", "1", "--warmup", "0", "--sweep", "geometry",
                     "--compare-grid", "--results", str(tmp_path), "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    rows = report["sweeps"]["geometry"]
    assert [r["value"].split()[0] for r in rows] == ["grid"] * 2 + ["pixel"] * 3
    assert rows[-1]["rmse"] == 0.0 and all(r["rmse"] > 0 for r in rows[:2])
    assert all(r["frame_ms"] > 0 and r["geo_px_max"] >= r["geo_px_p90"] >= r["geo_px_median"] >= 0 for r in rows)
    assert all(r["geo_px_p90"] < 1.0 for r in rows)  # at 48 pixels every setting is within a pixel
    assert (tmp_path / "sweep_geometry.md").exists() and (tmp_path / "sweep_geometry.png").exists()
    printed = capsys.readouterr().out
    assert "| depth_prepass | - |" in printed and "frame / grid frame" in printed
    compared = report["compare_grid"]
    assert "depth_prepass" not in compared["pixel"]["passes"] and "depth_prepass" in compared["grid"]["passes"] \
        or report["timing"] == "cpu"


def test_faithful_preset_draws_the_grid_and_the_sky_every_frame(tmp_path):
    """--preset faithful: the original's way, whatever the new defaults: the projected grid (with its
    depth pre-pass) and the 2048 sky cube rendered every frame."""
    assert bench.FAITHFUL[:3] == ["sky.cubemap_size=2048", "water.geometry=grid", "water.grid=513"]
    out = tmp_path / "faithful.json"
    assert cli.main(["bench", "--size", "32x32", "--frames", "2", "--warmup", "0", "--preset", "faithful",
                     "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["timing"] == "cpu" or {"sky_cubemap", "depth_prepass", "main", "composite"} <= set(report["passes"])


def test_bench_layers_times_the_composite_without_each_layer(gpu, capsys):
    """--layers: one row per water layer left out, each a program of its own; the pass keeps its
    layers afterwards."""
    from wgpu_ocean.bench.layers import ALL, layer_costs, print_layer_costs

    renderer = Renderer(32, 32, ctx=gpu)
    composite = renderer.pass_named("composite")
    full = composite.layers
    costs = layer_costs(renderer, default_scene(), frames=1, warmup=1)
    assert list(costs) == [ALL, *(f"without {layer.name}" for layer in full)] and all(v > 0 for v in costs.values())
    assert composite.layers == full and len(composite._programs) == len(full) + 1
    print_layer_costs(costs)
    assert "| without fresnel |" in capsys.readouterr().out


def test_bench_bad_size_is_one_line(capsys):
    try:
        code = cli.main(["bench", "--size", "64by64"])
    except SystemExit as exit:
        code = exit.code
    assert code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


SOAK_FRAMES = 200
# Resident memory moves by a few MB as allocators map and unmap; a leak of 0.4 MB a frame (what
# lavapipe's per-draw shader recompiles cost, see wgsl/surface.wgsl) would add 60 MB over these frames.
SOAK_GROWTH_MB = 15.0


def test_soak_holds_resident_memory_flat(gpu):
    """Animated frames keep RSS flat and create no device objects (a few hundred frames)."""
    renderer = Renderer(64, 64, ctx=gpu)
    scene = apply_overrides(default_scene(), ["water.grid=17", "terrain.resolution=17"])
    counter = CreationCounter(renderer.device)
    result = bench.soak(renderer, scene, SOAK_FRAMES, 20, counter)
    rss = [mb for _, mb in result["rss_mb"]]
    fifth = len(rss) // 5
    growth = float(np.median(rss[-fifth:]) - np.median(rss[:fifth]))
    assert growth < SOAK_GROWTH_MB, f"RSS grew {growth:.1f} MB over {SOAK_FRAMES} frames: {result['rss_mb']}"
    assert result["created_per_frame"] == 0


def test_bench_soak_reports_rss_per_interval(tmp_path, capsys):
    out = tmp_path / "soak.json"
    assert cli.main(["bench", "--soak", "20", "--warmup", "2", "--size", "32x32", "--set", "water.grid=9",
                     "--set", "terrain.resolution=17", "--json", str(out)]) == 0
    soak = json.loads(out.read_text())["soak"]
    assert soak["frames"] == 20 and [n for n, _ in soak["rss_mb"]] == list(range(0, 21, 2))
    assert all(mb > 0 for _, mb in soak["rss_mb"]) and "mb_per_1000_frames" in soak
    assert "RSS growth after 2 warm-up frames" in capsys.readouterr().out


@pytest.mark.parametrize("argv, named", [
    (["--frames", "0"], "--frames"), (["--frames", "-1"], "--frames"), (["--warmup", "-1"], "--warmup"),
    (["--soak", "1"], "--soak"), (["--plot", "p.png"], "--plot needs --sweep"),
    (["--json", "/dev/full"], "must end in .json"), (["--json", "{folder}"], "is a folder"),
    (["--soak", "5", "--savings"], "--soak runs alone"),
])
def test_bad_bench_arguments_are_one_line_before_any_frame(tmp_path, capsys, monkeypatch, argv, named):
    folder = tmp_path / "out.json"
    folder.mkdir()
    for module in (harness, memory):  # every frame the bench renders goes through render_frame
        monkeypatch.setattr(module, "render_frame", lambda *a: pytest.fail("a frame ran first"))
    try:
        code = cli.main(["bench", "--size", "16x16", *(a.format(folder=folder) for a in argv)])
    except SystemExit as exit:
        code = exit.code
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and named in err, err


def test_obj_load_bench_reports_the_file_and_its_times(tmp_path, capsys):
    from wgpu_ocean.bench import obj_load

    out = tmp_path / "obj.json"
    assert obj_load.main(["--side", "20", "--repeats", "3", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["triangles"] == 2 * 19 ** 2 and report["repeats"] == 3 and report["bytes"] > 0
    load = report["load_s"]
    assert 0 < load["p10"] <= load["median"] <= load["p90"]
    assert "722 triangles" in capsys.readouterr().out
    assert obj_load.main(["--side", "20", "--json", str(tmp_path / "obj.txt")]) == 2
    assert "must end in .json" in capsys.readouterr().err


def test_sweep_plots_are_redrawn_from_a_json_report(tmp_path):
    """Rows in any order (noisy frame times), a geometric sweep on its own axis: one PNG each, and all together."""
    import imageio.v3 as iio

    from wgpu_ocean.bench import plots

    rows = [{"value": v, "frame_ms": ms, "rmse": e, "geo_px_p90": g} for v, ms, e, g in
            [(513, 150.0, 0.002, 0.2), (129, 110.0, 0.01, 2.0), (257, 120.0, 0.005, 0.8)]]
    report = {"adapter": "llvmpipe (test)", "size": [64, 64], "frames": 3,
              "sweeps": {"grid": rows, "cubemap": [dict(r, value=v) for r, v in zip(rows, (64, 128, 256))]}}
    path = tmp_path / "report.json"
    path.write_text(json.dumps(report))
    assert plots.main([str(path), "--results", str(tmp_path), "--plot", str(tmp_path / "all.png")]) == 0
    assert iio.imread(tmp_path / "sweep_grid.png").ndim == 3 and (tmp_path / "sweep_cubemap.png").exists()
    assert iio.imread(tmp_path / "all.png").shape[1] > iio.imread(tmp_path / "sweep_grid.png").shape[1]
    assert plots.json_context(report) == "llvmpipe (test), 64x64, 3 frames, CPU frame times"
