"""``hybridnav campaign``: exit statuses, output, resuming from the command line."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from hybridnav.cli import main


@pytest.mark.slow
def test_campaign_command_runs_resumes_and_reports(
    tmp_path: Path, micro_spec: dict[str, Any], write_spec: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = write_spec(tmp_path, micro_spec)
    out = tmp_path / "out"
    argv = ["campaign", str(spec), "--out", str(out), "--workers", "1", "--chunk-size", "5"]
    assert main([*argv, "--quiet"]) == 0
    cap = capsys.readouterr()
    assert "| `hybrid_convex_2d` |" in cap.out and cap.err == ""
    assert {p.name for p in out.iterdir()} >= {
        "manifest.json",
        "summary.md",
        "summary.json",
        "success_rate.png",
        "stall_map.png",
    }
    assert main([*argv, "--json", "--no-plots"]) == 0  # resumed: nothing left to run
    cap = capsys.readouterr()
    summary = json.loads(cap.out)
    assert summary["execution"]["ran"] == 0
    assert summary["execution"]["skipped"] == summary["execution"]["planned"] == summary["runs"]
    assert "already done" in cap.err


def test_unmet_expectation_exits_1(
    tmp_path: Path, micro_spec: dict[str, Any], write_spec: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    micro_spec["simulation"]["t_max"] = 1.0  # too short to arrive from ≥ 2 m
    micro_spec["controllers"] = micro_spec["controllers"][:1]
    micro_spec["worlds"][0]["count"] = 1
    spec = write_spec(tmp_path, micro_spec)
    status = main(["campaign", str(spec), "--out", str(tmp_path / "o"), "--workers", "1", "-q"])
    assert status == 1
    assert "NOT met (3 of 3 runs)" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["campaign", "no-such-campaign"],
        ["campaign", "convex2d-small", "--workers", "0"],
        ["campaign", "convex2d-small", "--chunk-size", "0"],
    ],
)
def test_invalid_calls_exit_2(args: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("hybridnav: error: ") and len(err.strip().splitlines()) == 1


def test_invalid_spec_exits_2_naming_the_key(
    tmp_path: Path, micro_spec: dict[str, Any], write_spec: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    micro_spec["worlds"][0]["kind"] = "convex2d"
    spec = write_spec(tmp_path, micro_spec)
    assert main(["campaign", str(spec), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{spec}: worlds[0].kind: unknown world kind 'convex2d'" in err
    assert not (tmp_path / "o").exists()
