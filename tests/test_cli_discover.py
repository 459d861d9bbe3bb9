"""A new user's command line (issue 14, item 4): did-you-mean for keys and scenario
names, the hint after a run without --out, ``list`` as a table, whole-run progress
counts, ``check`` in words, ``python -m hybridnav``."""

from __future__ import annotations

import json
import resource
import subprocess
import sys
from pathlib import Path

import pytest

from hybridnav.cli import main
from hybridnav.cli._common import _Progress
from hybridnav.cli.listing import listed_scenario
from hybridnav.cli.reproduce import closing_summary
from hybridnav.errors import ScenarioError
from hybridnav.scenario import parse_scenario

ROBOT = "robot: {radius: 0.2, start: [-5, 0]}\n"
CONTROLLER = "controller: {type: hybrid_convex_2d}\n"


def refusal(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "t.yaml")
    return info.value


# ------------------------------------------------------------------- did you mean


@pytest.mark.parametrize(
    ("text", "key", "meant"),
    [
        ("robot: {raduis: 0.2, start: [-5, 0]}\n" + CONTROLLER, "robot.raduis", "radius"),
        (ROBOT + "controler: {type: hybrid_convex_2d}\n", "controler", "controller"),
        (ROBOT + "controller: {tpye: hybrid_convex_2d}\n", "controller.tpye", "type"),
        (
            ROBOT + CONTROLLER + "obstacles: [{disk: {centre: [1, 1], radius: 0.3}}]\n",
            "obstacles[0].disk.centre",
            "center",
        ),
        (ROBOT + CONTROLLER + "sensing: {type: lidar, rnge: 2}\n", "sensing.rnge", "range"),
        (ROBOT + CONTROLLER + "simulation: {tmax: 3}\n", "simulation.tmax", "t_max"),
        (
            ROBOT + "controller: {type: hybrid_nonconvex_2d, alpah: 0.8}\n",
            "controller.alpah",
            "alpha",
        ),
    ],
)
def test_a_misspelt_key_is_named_before_the_key_it_leaves_missing(
    text: str, key: str, meant: str
) -> None:
    err = refusal(text)
    assert err.key == key, err
    assert f"did you mean {meant!r}?" in err.rule
    assert "required key is missing" not in err.rule
    assert "more problem" not in err.rule  # the missing key is the same problem


def test_unknown_keys_come_before_other_problems() -> None:
    """A wrong value before an unknown key in the file: the unknown key is still first,
    and the other problem is counted."""
    err = refusal(
        "robot: {radius: -1, start: [-5, 0], modle: unicycle}\n" + CONTROLLER
    )
    assert err.key == "robot.modle" and "did you mean 'model'?" in err.rule
    assert err.rule.endswith("(and 1 more problem)")


def test_a_misspelt_scenario_name_is_suggested_not_all_names(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", "fig3-77"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'fig3-7'?" in err
    assert "fig5-6-lidar" not in err and "`hybridnav list` lists them" in err
    assert len(err.splitlines()) == 1


# ------------------------------------------------------------------ run without --out


def test_run_without_out_hints_at_figures_on_stderr_only(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", "single-obstacle"]) == 0
    out, err = capsys.readouterr()
    assert "hint:" not in out
    (hint,) = [line for line in err.splitlines() if line.startswith("hint:")]
    assert "--out DIR" in hint and "hybridnav run single-obstacle --out DIR" in hint
    for quiet in (["--json"], ["-q"]):
        assert main(["run", "single-obstacle", *quiet]) == 0
        assert "hint:" not in capsys.readouterr().err


# ---------------------------------------------------------------------------- list


def test_list_is_a_table_with_the_command_of_each_scenario(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["name", "controller", "sensing", "starts", "command"]
    assert max(len(line) for line in lines) <= 100
    (row,) = [line for line in lines if line.startswith("fig3-7 ")]
    assert row.split() == ["fig3-7", "hybrid_convex_2d", "map", "14", "hybridnav", "run", "fig3-7"]
    assert main(["list", "--long"]) == 0
    long_lines = capsys.readouterr().out.splitlines()
    assert any("U-shaped trap" in line for line in long_lines)
    assert max(len(line) for line in long_lines) <= 104
    assert main(["list", "--json"]) == 0
    items = {i["name"]: i for i in json.loads(capsys.readouterr().out)}
    assert items["fig4-18"]["sensing"] == "lidar" and items["fig4-18"]["starts"] == 10
    assert items["fig5-6"]["controller"] == "hybrid_sphere_3d"


def test_a_row_of_a_file_without_sections() -> None:
    row = listed_scenario("x", {"robot": {"starts": [[0, 1], [2, 3]]}})
    assert (row.controller, row.sensing, row.starts, row.command) == (
        "-", "map", 2, "hybridnav run x"
    )
    assert listed_scenario("y", None).starts is None


def test_list_reads_yaml_only_and_is_fast() -> None:
    """Neither the loader (pydantic) nor the controllers are imported; under 0.5 s CPU
    for the whole process, interpreter start-up included."""
    code = (
        "import sys; from hybridnav.cli import main; main(['list']); "
        "print(sorted(m for m in ('pydantic', 'hybridnav.scenario', 'hybridnav.control', "
        "'shapely', 'numpy') if m in sys.modules), file=sys.stderr)"
    )
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert proc.stderr.strip() == "[]"
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert cpu < 0.5, cpu


# ------------------------------------------------------------------------ progress


def test_the_bar_counts_whole_runs() -> None:
    bar = _Progress(True, "fig3-7")
    try:
        bar(1.5, 14.0)
        text = bar.text()
    finally:
        bar.close()
    assert "1/14 runs" in text and "1.5" not in text and "14.0" not in text


def test_reproduce_closing_summary() -> None:
    index = {
        "chapter": "chapter3",
        "figures": [
            {"scenario": "a", "files": ["1", "2"], "all_reached": True, "any_collision": False},
            {"scenario": "b", "files": ["3"], "all_reached": False, "any_collision": False},
        ],
    }
    text = closing_summary(index, Path("out"), 75.2)
    assert text.startswith("reproduce chapter3: 2 figure jobs done, 4 files written under out")
    assert "in 1 min 15 s" in text and text.endswith("did not reach the target: b")


# --------------------------------------------------------------------------- check


def test_check_says_one_obstacle_and_no_internals(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "single-obstacle"]) == 0
    out = capsys.readouterr().out
    assert "1 obstacle," in out and "1 obstacles" not in out and "1 start\n" in out
    assert main(["check", "fig4-16"]) == 0
    out = capsys.readouterr().out
    for internal in ("modified_members", "fused_with_wall", "_resolution", "lemma_4_3_"):
        assert internal not in out
    assert "modified obstacle 2: obstacles[0], obstacles[1]" in out
    assert max(len(line) for line in out.splitlines()) <= 100
    assert main(["check", "fig4-16", "--json"]) == 0
    derived = json.loads(capsys.readouterr().out)["derived"]
    assert derived["modified_members"] == [[2], [0, 1]]  # --json keeps the keys


# ---------------------------------------------------------------- python -m hybridnav


def test_python_dash_m_hybridnav_is_the_command() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "hybridnav", "check", "fig3-77"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith("hybridnav: error: fig3-77: file: ")
