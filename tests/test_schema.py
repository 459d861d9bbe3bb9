"""``hybridnav schema``: the JSON Schema of the scenario file, generated from the loader's
models; every shipped scenario validates, and what the loader refuses key by key the
schema refuses too."""

from __future__ import annotations

import copy
import json
from typing import Any

import jsonschema
import pytest
import yaml

from hybridnav import cli
from hybridnav.errors import ScenarioError
from hybridnav.scenario import (
    controller_key_model,
    controller_types,
    list_scenarios,
    parse_scenario,
    shipped_scenario_path,
)
from hybridnav.schema import scenario_schema

SCHEMA = scenario_schema()
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def shipped(name: str) -> dict[str, Any]:
    path = shipped_scenario_path(name)
    assert path is not None
    doc: dict[str, Any] = yaml.safe_load(path.read_text(encoding="utf-8"))
    return doc


def test_the_schema_is_a_draft_2020_12_schema() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"


@pytest.mark.parametrize("name", [n for n, _ in list_scenarios()])
def test_every_shipped_scenario_validates(name: str) -> None:
    errors = [e.message for e in VALIDATOR.iter_errors(shipped(name))]
    assert not errors, errors


def _edited(name: str, path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    doc = copy.deepcopy(shipped(name))
    node: Any = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return doc


BAD = {
    "unknown shape": ("fig3-8", ("obstacles", 0), {"triangle": {"center": [0, 0]}}),
    "two shape keys": (
        "fig3-8",
        ("obstacles", 0),
        {"disk": {"center": [5, 5], "radius": 1.0}, "box": {"min": [0, 0], "max": [1, 1]}},
    ),
    "string radius": ("fig3-8", ("robot", "radius"), "0.3"),
    "negative radius": ("fig3-8", ("robot", "radius"), -0.3),
    "unknown controller type": ("fig3-8", ("controller", "type"), "hybrid_convex_4d"),
    "a key of another controller": ("fig3-8", ("controller", "alpha"), 0.5),
    "unknown top-level key": ("fig3-8", ("robots",), {}),
    "a sensing type not in the format": ("fig3-8", ("sensing", "type"), "sonar"),
    "dropout of 1": ("fig3-8", ("sensing", "dropout"), 1.0),
}


@pytest.mark.parametrize("what", sorted(BAD))
def test_the_schema_refuses_what_the_loader_refuses(what: str) -> None:
    name, path, value = BAD[what]
    doc = _edited(name, path, value)
    assert list(VALIDATOR.iter_errors(doc)), f"the schema accepts {what}"
    with pytest.raises(ScenarioError):
        parse_scenario(yaml.safe_dump(doc, sort_keys=False), "bad.yaml")


def test_one_controller_alternative_per_type() -> None:
    alts = SCHEMA["$defs"]["ControllerModel"]["oneOf"]
    assert sorted(a["properties"]["type"]["const"] for a in alts) == sorted(controller_types())
    convex = next(a for a in alts if a["properties"]["type"]["const"] == "hybrid_convex_2d")
    own = controller_key_model("hybrid_convex_2d").model_fields
    assert set(convex["properties"]) == {"type", "safety_margin", *own}


def test_the_command_prints_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(json.dumps(SCHEMA))
