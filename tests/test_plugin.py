"""Controller plug-ins: a package of its own (tests/plugin, installed with
``pip install -e tests/plugin``) adds the family ``braked_gradient_2d`` through the
entry-point group ``hybridnav.controllers``, as any third-party package would; its
scenario runs through ``hybridnav run``, ``check``, ``info``, a campaign and the schema,
and a bad key of it is refused with the key named.

The plug-in must be installed: ``.ci/run`` installs it and sets
``HYBRIDNAV_REQUIRE_PLUGIN=1``, which turns a missing plug-in into a failure; elsewhere
these tests are skipped with the command that installs it.
"""

from __future__ import annotations

import importlib.util
import json
import os
from pathlib import Path

import jsonschema
import pytest
import yaml

from hybridnav import cli
from hybridnav.control.registry import (
    BUILT_IN,
    ENTRY_POINT_GROUP,
    PluginError,
    _checked,
    family,
    family_names,
    found_through_entry_points,
)
from hybridnav.errors import ScenarioError
from hybridnav.scenario import parse_scenario
from hybridnav.schema import scenario_schema

PLUGIN = Path(__file__).resolve().parent / "plugin"
SCENARIO = PLUGIN / "braked.yaml"
NAME = "braked_gradient_2d"

if importlib.util.find_spec("hybridnav_test_plugin") is None:
    if os.environ.get("HYBRIDNAV_REQUIRE_PLUGIN"):
        raise RuntimeError(f"the test plug-in is not installed: pip install -e {PLUGIN}")
    pytest.skip(f"the test plug-in is not installed (pip install -e {PLUGIN})",
                allow_module_level=True)


def test_the_plugin_and_the_built_ins_come_through_the_entry_points() -> None:
    found = found_through_entry_points()
    assert NAME in found and set(BUILT_IN) <= found, (ENTRY_POINT_GROUP, sorted(found))
    assert NAME in family_names()
    fam = family(NAME)
    assert fam.name == NAME and fam.dimension == 2
    assert fam.make_controller.__module__ == "hybridnav_test_plugin"


def test_run(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert cli.main(["run", str(SCENARIO), "--json", "--out", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    (run,) = out["runs"]
    assert run["status"] == "reached" and run["jumps"] == 0
    # the brake acted: the path passes 0.2 m from the disk, inside ra + β
    assert 0.0 < run["min_clearance"] < 0.1 + 0.4
    assert (tmp_path / "braked-trajectory.png").exists()


def test_check_and_info(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["check", str(SCENARIO), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["derived"]["values"] == {"safety_margin": 0.1, "ra": pytest.approx(0.3),
                                           "gain": 0.5, "brake": 0.4}
    assert cli.main(["info", "--json"]) == 0
    types = [c["type"] for c in json.loads(capsys.readouterr().out)["controllers"]]
    assert NAME in types
    assert cli.main(["info", NAME, "--json"]) == 0
    keys = [k["key"] for k in json.loads(capsys.readouterr().out)["keys"]]
    assert keys == ["safety_margin", "gain", "brake"]


def test_a_bad_key_is_refused_with_its_name() -> None:
    doc = yaml.safe_load(SCENARIO.read_text(encoding="utf-8"))
    doc["controller"]["brakes"] = 0.4
    with pytest.raises(ScenarioError) as info:
        parse_scenario(yaml.safe_dump(doc), "bad.yaml")
    assert info.value.key == "controller.brakes" and "brake" in info.value.rule
    doc["controller"].pop("brakes")
    doc["controller"]["brake"] = -1.0
    with pytest.raises(ScenarioError) as info:
        parse_scenario(yaml.safe_dump(doc), "bad.yaml")
    assert info.value.key == "controller.brake"


def test_schema() -> None:
    schema = scenario_schema()
    doc = yaml.safe_load(SCENARIO.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator(schema).validate(doc)
    doc["controller"]["brakes"] = 0.4
    assert list(jsonschema.Draft202012Validator(schema).iter_errors(doc))


def test_campaign(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "c"
    code = cli.main(
        ["campaign", str(PLUGIN / "braked-campaign.yaml"), "--out", str(out), "--quiet",
         "--no-plots", "--workers", "1"]
    )
    assert code in (0, 1)
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert f"| `{NAME}` | 6 |" in summary, summary


def test_a_broken_family_is_refused_by_name() -> None:
    with pytest.raises(PluginError, match=r"not a hybridnav\.control\.registry\.ControllerFamily"):
        _checked("x", lambda: 42, "x:y")
    with pytest.raises(PluginError, match="entry point's name"):
        _checked("other_name", family(NAME), "x:y")
