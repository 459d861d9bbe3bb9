"""The ``hybridnav`` command line: exit statuses, messages, JSON, the shipped scenarios."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from hybridnav import __version__
from hybridnav.cli import main

BAD_DIR = Path(__file__).parent / "data" / "bad_scenarios"
BAD_FILES = sorted(BAD_DIR.glob("*.yaml"))

RUN_KEYS = {
    "start",
    "status",
    "reached",
    "collided",
    "final_distance",
    "min_clearance",
    "time",
    "jumps",
    "path_length",
    "steps",
    "wall_time_s",
}
RESULT_KEYS = {"scenario", "all_reached", "any_collision", "min_clearance", "runs"}


def expected_key(path: Path) -> str:
    return path.read_text(encoding="utf-8").splitlines()[0].removeprefix("# expect: ")


def console_script() -> str:
    """The installed ``hybridnav`` script (next to this interpreter, or on PATH)."""
    beside = Path(sys.executable).parent / "hybridnav"
    found = str(beside) if beside.exists() else shutil.which("hybridnav")
    assert found, "the hybridnav console script is not installed"
    return found


# ----------------------------------------------------------------- invalid input: 2


@pytest.mark.parametrize("command", ["run", "check"])
@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.stem)
def test_bad_scenario_exits_2_with_file_and_key(
    path: Path, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main([command, str(path)])
    out, err = capsys.readouterr()
    assert status == 2
    assert err.startswith(f"hybridnav: error: {path}: "), err
    assert expected_key(path) in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in out + err
    assert out == ""


def test_bad_scenario_with_json_keeps_stdout_empty(capsys: pytest.CaptureFixture[str]) -> None:
    path = BAD_DIR / "gamma-too-large.yaml"
    assert main(["run", str(path), "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "controller.gamma" in err


def test_bad_scenario_through_the_console_script() -> None:
    """The real installed script: exit status 2, one message, no traceback."""
    path = BAD_DIR / "negative-radius.yaml"
    for command in ("check", "run"):
        proc = subprocess.run(
            [console_script(), command, str(path)],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert proc.returncode == 2, proc.stderr
        assert "Traceback" not in proc.stderr + proc.stdout
        assert proc.stderr.startswith(f"hybridnav: error: {path}: obstacles[0].disk.radius: ")
        assert proc.stdout == ""


def test_missing_file_and_unknown_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nope.yaml"
    assert main(["check", str(missing)]) == 2
    assert main(["run", "no-such-scenario"]) == 2
    assert main(["run", str(tmp_path)]) == 2
    _, err = capsys.readouterr()
    assert f"{missing}: file: no such file" in err
    assert "no-such-scenario: file: " in err and "`hybridnav list` lists them" in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "argv",
    [[], ["frobnicate"], ["run"], ["run", "a.yaml", "--bogus"], ["check", "--out"], ["--nope"]],
)
def test_bad_calls_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert "usage" in err
    assert "Traceback" not in out + err


def test_version_and_help(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"hybridnav {__version__}"
    for argv in (["--help"], ["run", "--help"], ["check", "--help"], ["list", "--help"]):
        assert main(argv) == 0
        assert "usage: hybridnav" in capsys.readouterr().out


# -------------------------------------------------------------------- list, check


def test_list_shows_the_shipped_scenarios(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in ("fig3-6-map", "fig3-7", "single-obstacle"):
        assert name in out
    assert main(["list", "--json"]) == 0
    items = json.loads(capsys.readouterr().out)
    assert {i["name"] for i in items} >= {"fig3-6-map", "fig3-7", "single-obstacle"}
    assert all(i["description"] for i in items)


def test_check_prints_what_it_derived(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "fig3-6-map"]) == 0
    out = capsys.readouterr().out
    assert "fig3-6-map: valid" in out
    assert "r̄ (Assumptions 3.1, 5.1): " in out and "r̄s, the largest admissible rs" in out
    assert "gamma" in out


def test_check_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "fig3-7", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scenario"] == "fig3-7" and doc["valid"] is True
    assert doc["derived"]["r_bar"] >= 2.0
    assert len(doc["derived"]["s"]) == 14
    assert doc["controller"]["type"] == "hybrid_convex_2d"


# ---------------------------------------------------------------------- run (runner)


def test_run_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "single-obstacle", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "reached" in out and "min clearance" in out
    assert "single-obstacle: 1/1 reached" in out


def test_run_json_has_the_interface_keys(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "single-obstacle", "--json"]) == 0
    out, _ = capsys.readouterr()
    doc = json.loads(out)  # the whole of stdout is one JSON object
    assert set(doc) >= RESULT_KEYS
    assert doc["scenario"] == "single-obstacle"
    assert doc["all_reached"] is True and doc["any_collision"] is False
    assert len(doc["runs"]) == 1
    run = doc["runs"][0]
    assert set(run) >= RUN_KEYS
    assert run["start"] == [-10.0, 0.0]
    assert run["status"] == "reached"
    assert run["min_clearance"] >= 0.1 - 1e-6


def test_run_exits_1_on_timeout(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = {
        "robot": {"radius": 0.2, "starts": [[-10.0, 0.0], [0.0, 3.0]]},
        "obstacles": [{"disk": {"center": [-5.0, 0.0], "radius": 1.5}}],
        "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1},
        "simulation": {"t_max": 0.5, "dt": 0.01},
    }
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--quiet"]) == 1
    assert "timeout" in capsys.readouterr().out
    assert main(["run", str(path), "--json"]) == 1
    result = json.loads(capsys.readouterr().out)
    assert result["all_reached"] is False
    assert {r["status"] for r in result["runs"]} == {"timeout"}


def test_run_out_writes_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "figs"
    assert main(["run", "single-obstacle", "--json", "--out", str(out_dir)]) == 0
    out, err = capsys.readouterr()
    json.loads(out)  # the file list went to stderr, not stdout
    pngs = sorted(out_dir.glob("*.png"))
    assert pngs
    for p in pngs:
        assert str(p) in err


def test_run_with_a_target_elsewhere(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = {
        "target": [3.0, -2.0],
        "robot": {"radius": 0.2, "start": [-7.0, -2.0]},
        "obstacles": [{"disk": {"center": [-2.0, -2.0], "radius": 1.5}}],
        "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1, "gamma": 0.3},
    }
    path = tmp_path / "moved.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--json"]) == 0
    run = json.loads(capsys.readouterr().out)["runs"][0]
    assert run["start"] == [-7.0, -2.0]
    assert run["status"] == "reached"


def test_unusable_out_dir_fails_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory", encoding="utf-8")
    assert main(["run", "single-obstacle", "--out", str(blocker / "figs")]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("hybridnav: error: ") and "Traceback" not in err
