"""``hybridnav run SCENARIO --save-paths DIR``: one CSV per run (hybridnav.paths)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from hybridnav.cli import main
from hybridnav.hybrid.arc import HybridArc
from hybridnav.paths import path_columns, path_file_name, path_rows, write_paths
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import load_scenario


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def check_file_against_run(path: Path, arc: HybridArc, target: tuple[float, ...]) -> None:
    """The file holds the arc row for row: t, j, the user-frame position, m, θ."""
    header, data = read_csv(path)
    dim = arc.x.shape[1]
    expected = ["t", "j", *"xyz"[:dim], "mode"] + (["theta"] if arc.heading is not None else [])
    assert header == expected
    assert data.shape == (len(arc), len(expected))
    np.testing.assert_array_equal(data[:, 0], arc.t)
    np.testing.assert_array_equal(data[:, 1], arc.j)
    np.testing.assert_allclose(data[:, 2 : 2 + dim], arc.x + np.asarray(target), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(data[:, 2 + dim], arc.m)
    if arc.heading is not None:
        np.testing.assert_array_equal(data[:, -1], arc.heading)
    # a row at each jump: the two rows of jump k share t and have j = k, k + 1
    for k, e in enumerate(arc.jumps):
        assert data[e.index, 1] == k and data[e.index + 1, 1] == k + 1
        assert data[e.index, 0] == data[e.index + 1, 0] == e.t


@pytest.mark.parametrize(
    ("name", "columns"),
    [
        ("fig4-8-map", ["t", "j", "x", "y", "mode"]),  # 2D, two starts
        ("fig5-3", ["t", "j", "x", "y", "z", "mode"]),  # 3D
        ("fig4-20", ["t", "j", "x", "y", "mode", "theta"]),  # a unicycle
    ],
)
def test_save_paths_writes_one_file_per_run(
    name: str, columns: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "paths"
    status = main(["run", name, "--json", "-q", "--save-paths", str(out)])
    stdout, stderr = capsys.readouterr()
    result = json.loads(stdout)  # stdout is still exactly one JSON object
    assert status == (0 if result["all_reached"] and not result["any_collision"] else 1)
    scenario = load_scenario(name)
    files = [out / f"{name}-{i}.csv" for i in range(len(scenario.starts))]
    assert result["paths"] == [str(f) for f in files]
    assert sorted(out.iterdir()) == sorted(files)
    for f in files:
        assert f"wrote {f}" in stderr
    # the runs are deterministic: the same arcs as a run in the library
    ref = run_scenario(scenario)
    assert len(ref.runs) == len(files)
    for f, run, entry in zip(files, ref.runs, result["runs"], strict=True):
        assert read_csv(f)[0] == columns
        check_file_against_run(f, run.arc, scenario.target)
        assert entry["steps"] + entry["jumps"] + 1 == len(run.arc)


def test_paths_are_in_the_user_frame(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = {
        "name": "moved",
        "target": [3.0, -2.0],
        "robot": {"radius": 0.2, "start": [-7.0, -2.0]},
        "obstacles": [{"disk": {"center": [-2.0, -2.0], "radius": 1.5}}],
        "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1, "gamma": 0.3},
    }
    path = tmp_path / "moved.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--save-paths", str(tmp_path / "p")]) == 0
    out = capsys.readouterr().out
    f = tmp_path / "p" / "moved-0.csv"
    assert f"wrote {f}" in out  # the human summary lists the file
    _, data = read_csv(f)
    np.testing.assert_allclose(data[0, 2:4], [-7.0, -2.0])  # the start, as the JSON gives it
    assert np.hypot(data[-1, 2] - 3.0, data[-1, 3] + 2.0) <= 0.05  # ends at the target


def test_without_the_flag_nothing_changes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", "single-obstacle", "--json", "-q"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert "paths" not in plain
    assert list(tmp_path.iterdir()) == []  # no file written anywhere
    assert main(["run", "single-obstacle", "--json", "-q", "--save-paths", "p"]) == 0
    saved = json.loads(capsys.readouterr().out)
    assert saved.pop("paths") == [str(Path("p") / "single-obstacle-0.csv")]
    for run in (*plain["runs"], *saved["runs"]):
        run.pop("wall_time_s")
    assert saved == plain


def test_an_unusable_directory_fails_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory", encoding="utf-8")
    assert main(["run", "single-obstacle", "--save-paths", str(blocker / "p")]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("hybridnav: error: ") and "Traceback" not in err


def test_the_library_functions(tmp_path: Path) -> None:
    assert path_file_name("fig3-6", 0) == "fig3-6-0.csv"
    assert path_file_name("a/b\\c", 3) == "a_b_c-3.csv"
    assert path_file_name("  ", 1) == "scenario-1.csv"
    for bad in (-1, 1.0, True):
        with pytest.raises(ValueError, match="run index"):
            path_file_name("x", bad)  # type: ignore[arg-type]
    scenario = load_scenario("fig4-7-map")
    result = run_scenario(scenario)
    arc = result.runs[0].arc
    assert path_columns(arc) == ("t", "j", "x", "y", "mode")
    rows = path_rows(arc, (1.0, 2.0))
    assert len(rows) == len(arc) and rows[0][2:4] == (arc.x[0, 0] + 1.0, arc.x[0, 1] + 2.0)
    with pytest.raises(ValueError, match="offset must have 2"):
        path_rows(arc, (1.0, 2.0, 3.0))
    renamed = ScenarioResult("my/run", result.runs)
    (written,) = write_paths(renamed, tmp_path / "new" / "dir")  # the directory is made
    assert written == tmp_path / "new" / "dir" / "my_run-0.csv"
    check_file_against_run(written, arc, (0.0, 0.0))  # no target given: the target frame
