"""Violating rows give runnable scenario files that ``hybridnav run`` reruns to the same
result; the summary counts violations per verdict."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from hybridnav.campaign.runner import run_campaign, write_report
from hybridnav.campaign.scenarios import row_id
from hybridnav.campaign.spec import Campaign, load_campaign
from hybridnav.campaign.store import Table, n_rows, read_rows
from hybridnav.campaign.violations import VIOLATIONS_DIR, violating_rows, violation_scenario
from hybridnav.cli import main

# separating hyperplanes on ellipse-and-box worlds: start 3 of world 0 never arrives
# (status timeout at t_max = 30 s), the others do
STALL_SPEC: dict[str, Any] = {
    "name": "stall",
    "robot": {"radius": 0.2},
    "simulation": {"t_max": 30.0},
    "worlds": [
        {
            "name": "ellipses",
            "kind": "convex_2d",
            "count": 1,
            "seed": 11,
            "params": {
                "n_obstacles": 6,
                "extent": 5.0,
                "size": [0.5, 1.5],
                "shapes": ["ellipse", "box"],
                "min_separation": 0.6,
            },
            "starts": {"per_world": 4, "min_distance": 2.0},
        }
    ],
    "controllers": [{"type": "separating_hyperplane", "expect_verdicts": True}],
}

LIDAR_SPEC: dict[str, Any] = {
    "name": "lidar",
    "robot": {"radius": 0.2, "max_speed": 1.0},
    "sensing": {"type": "lidar", "range": 1.5, "resolution_deg": 2.0, "noise_std": 0.01, "seed": 5},
    "simulation": {"t_max": 60.0, "control_rate": 20.0},
    "worlds": [
        {
            "name": "mixed",
            "kind": "convex_2d",
            "count": 1,
            "seed": 7,
            "params": {"n_obstacles": 4, "extent": 5.0, "size": [0.5, 1.5]},
            "starts": {"per_world": 2, "min_distance": 2.0},
        }
    ],
    "controllers": [{"type": "hybrid_convex_2d", "safety_margin": 0.1}],
}


def rid_of(t: Table, i: int) -> str:
    return row_id(
        str(t["world_group"][i]),
        int(t["world_index"][i]),
        int(t["start_index"][i]),
        str(t["controller"][i]),
    )


def _run_json(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, dict[str, Any]]:
    capsys.readouterr()
    status = main(["run", str(path), "--json", "--quiet"])
    return status, json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def stall_out(tmp_path_factory: pytest.TempPathFactory) -> tuple[Campaign, Path]:
    tmp = tmp_path_factory.mktemp("stall")
    spec = tmp / "stall.yaml"
    spec.write_text(yaml.safe_dump(STALL_SPEC), encoding="utf-8")
    campaign = load_campaign(spec)
    run_campaign(campaign, tmp / "out")
    write_report(campaign, tmp / "out", plots=False)
    return campaign, tmp / "out"


def test_a_run_that_does_not_arrive_is_a_violation_with_its_scenario(
    stall_out: tuple[Campaign, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    _, out = stall_out
    t = read_rows(out)
    bad = violating_rows(t)
    assert bad, "the stall campaign must have a run that does not arrive"
    i = bad[0]
    assert t["ok_arrival"][i] is False and t["status"][i] != "reached"
    path = out / VIOLATIONS_DIR / f"{rid_of(t, i)}.yaml"
    assert path.is_file()
    written = sorted(p.name for p in (out / VIOLATIONS_DIR).iterdir())
    # one file per violating row, each accepted by the scenario loader (no .refused.txt)
    assert written == sorted(f"{rid_of(t, k)}.yaml" for k in bad)
    status, result = _run_json(path, capsys)
    assert status == 1  # ran, and the run did not arrive
    (run,) = result["runs"]
    assert run["status"] == t["status"][i]
    assert run["min_clearance"] == t["min_clearance"][i]
    assert run["steps"] == t["steps"][i]
    assert run["jumps"] == t["jumps"][i]


def test_the_summary_counts_violations_per_verdict(stall_out: tuple[Campaign, Path]) -> None:
    _, out = stall_out
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    (ctrl,) = summary["by_controller"]
    t = read_rows(out)
    arrival = ctrl["verdicts"]["ok_arrival"]
    assert arrival["checked"] == n_rows(t)
    assert arrival["violations"] == sum(1 for v in t["ok_arrival"] if v is False) >= 1
    assert ctrl["verdicts"]["ok_hit_decrease"] == {"checked": 0, "violations": 0}
    assert ctrl["violating_runs"] == len(violating_rows(t))
    assert len(summary["violation_files"]) == len(violating_rows(t))
    md = (out / "summary.md").read_text(encoding="utf-8")
    assert "## Verdicts" in md and "scenario file(s) of violating runs" in md
    (exp,) = summary["expectations"]
    assert exp["expect_verdicts"] and not exp["met"]
    assert exp["failures"] == ctrl["violating_runs"]


def test_expect_verdicts_sets_the_exit_status(stall_out: tuple[Campaign, Path]) -> None:
    from hybridnav.campaign.command import campaign_command

    _, out = stall_out
    lines: list[str] = []
    spec = out.parent / "stall.yaml"
    status = campaign_command(str(spec), out=str(out), quiet=True, plots=False, log=lines.append)
    assert status == 1
    assert any("expectations not met by separating_hyperplane" in x for x in lines)


def test_a_noisy_lidar_row_reruns_bit_for_bit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The run's own noise seed in the file's sensing.seed reproduces its scans."""
    spec = tmp_path / "lidar.yaml"
    spec.write_text(yaml.safe_dump(LIDAR_SPEC), encoding="utf-8")
    campaign = load_campaign(spec)
    run_campaign(campaign, tmp_path / "out")
    t = read_rows(tmp_path / "out")
    for i in range(n_rows(t)):
        doc = violation_scenario(campaign, t, i)
        assert doc["sensing"]["seed"] == int(t["run_seed"][i])
        path = tmp_path / f"row{i}.yaml"
        path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
        _, result = _run_json(path, capsys)
        (run,) = result["runs"]
        assert run["status"] == t["status"][i]
        assert run["min_clearance"] == t["min_clearance"][i]
        assert run["steps"] == t["steps"][i]
        assert run["path_length"] == t["path_length"][i]


def test_a_row_with_dropped_beams_reruns_bit_for_bit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    d = json.loads(json.dumps(LIDAR_SPEC))
    d["sensing"]["dropout"] = 0.05
    spec = tmp_path / "drops.yaml"
    spec.write_text(yaml.safe_dump(d), encoding="utf-8")
    campaign = load_campaign(spec)
    run_campaign(campaign, tmp_path / "out")
    t = read_rows(tmp_path / "out")
    doc = violation_scenario(campaign, t, 0)
    assert doc["sensing"]["dropout"] == 0.05
    path = tmp_path / "row0.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    _, result = _run_json(path, capsys)
    (run,) = result["runs"]
    assert (run["status"], run["min_clearance"], run["steps"]) == (
        t["status"][0],
        t["min_clearance"][0],
        t["steps"][0],
    )


def test_any_row_as_a_scenario_file_reruns_the_row(
    tiny_dir: Path, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """`hybridnav campaign SPEC --out DIR --row ID` prints a file that `hybridnav run`
    takes and that reruns the row: the same status, jumps and clearance."""
    from hybridnav.campaign.violations import row_ids
    from hybridnav.runner import run_scenario
    from hybridnav.scenario import parse_scenario

    spec = tiny_dir.parent / "tiny.yaml"
    t = read_rows(tiny_dir)
    ids = row_ids(t)
    assert len(ids) == n_rows(t) == len(set(ids))
    for i in (0, n_rows(t) - 1):
        assert main(["campaign", str(spec), "--out", str(tiny_dir), "--row", ids[i]]) == 0
        text = capsys.readouterr().out
        run = run_scenario(parse_scenario(text, f"{ids[i]}.yaml")).runs[0]
        assert run.status == t["status"][i] and run.jumps == int(t["jumps"][i])
        assert run.min_clearance == pytest.approx(float(t["min_clearance"][i]), abs=1e-9)
    assert main(["campaign", str(spec), "--out", str(tiny_dir), "--row", ids[0] + "x"]) == 2
    err = capsys.readouterr().err
    assert "no row" in err and "did you mean" in err and ids[0] in err
    assert main(["campaign", str(spec), "--out", str(tmp_path / "none"), "--row", ids[0]]) == 2
    assert "no campaign rows here" in capsys.readouterr().err
