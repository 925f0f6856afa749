"""wgpu-ocean bench: the JSON report's schema, the floor ratio, and a sweep row with its errors."""

import json

from wgpu_ocean import cli


def test_bench_json_report(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "--size", "64x48", "--frames", "3", "--warmup", "1", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["size"] == [64, 48] and report["frames"] == 3 and report["adapter"]
    frame = report["frame_ms"]
    assert 0 < frame["p10"] <= frame["median"] <= frame["p90"]
    assert {"main", "composite"} <= set(report["passes"]) or report["timing"] == "cpu"
    assert all(p["median"] > 0 for p in report["passes"].values())
    assert report["floor_ratio"] > 0 and report["created_per_frame"] == 0
    assert "frame / floor" in capsys.readouterr().out


def test_bench_sweep_rows_have_errors(tmp_path):
    out = tmp_path / "sweep.json"
    assert cli.main(["bench", "--size", "48x48", "--frames", "1", "--warmup", "0", "--sweep", "local_scale",
                     "--results", str(tmp_path), "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["sweeps"]["local_scale"]
    assert [r["value"] for r in rows] == sorted(r["value"] for r in rows)
    reference = rows[-1]
    assert reference["rmse"] == 0.0, "the highest setting is the reference"
    assert all(r["rmse"] >= 0 and r["frame_ms"] > 0 for r in rows)
    assert (tmp_path / "sweep_local_scale.md").exists()


def test_bench_bad_size_is_one_line(capsys):
    try:
        code = cli.main(["bench", "--size", "64by64"])
    except SystemExit as exit:
        code = exit.code
    assert code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
