"""The node's ROS parameters are declared once (hybridnav/ros/parameters.py): the
controller's from the families' keys, checked by the family's own rules, the node's own
settings as NavigatorSettings' fields; the table of docs/ros2.md is generated from them.
No rclpy needed.

The docs' table sits between ``<!-- parameters: hybridnav-ros-node -->`` and
``<!-- end parameters -->``; after a change to a declaration, regenerate it with

    python tests/ros/test_parameters.py --update
"""

from __future__ import annotations

import re
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from hybridnav.assembly import perception_for, start_params
from hybridnav.control import nonconvex2d, unicycle
from hybridnav.control.keys import SAFETY_MARGIN, Key
from hybridnav.errors import ParameterError
from hybridnav.ros.navigator import Navigator
from hybridnav.ros.parameters import (
    CONTROLLER_PARAMETERS,
    KEYS_NOT_TAKEN,
    NavigatorSettings,
    from_key,
    markdown_table,
    node_parameters,
)
from hybridnav.scenario import load_scenario

DOC = Path(__file__).resolve().parents[2] / "docs" / "ros2.md"
BLOCK = re.compile(r"<!-- parameters: hybridnav-ros-node -->\n(.*?)\n<!-- end parameters -->", re.S)

PUBLIC_NAMES = (
    "r", "rs", "alpha", "gamma", "gamma_s", "epsilon", "delta", "kappa_s", "kappa_r",
    "direction", "smoothing_beams", "kappa_nu", "kappa_omega", "n", "max_speed",
    "max_turn_rate", "control_rate", "goal_x", "goal_y", "goal_tolerance", "scan_timeout",
    "odom_timeout", "max_invalid_fraction", "max_future_stamp", "below_range_min", "history",
    "watchdog_rate", "odom_frame", "scan_frame", "base_frame", "cmd_vel_stamped", "mcap_file",
)
"""The node's parameter names as docs/ros2.md and INTERFACE.md fix them (never renamed)."""


def test_every_public_name_is_declared_once():
    names = [p.name for p in node_parameters()]
    assert len(names) == len(set(names))
    assert set(PUBLIC_NAMES) <= set(names)


def test_every_chapter4_key_is_a_parameter_or_says_why_not():
    taken = {p.key for p in CONTROLLER_PARAMETERS if p.key}
    keys = {k.name for k in nonconvex2d.KEYS}
    assert not taken & set(KEYS_NOT_TAKEN)
    assert keys == (taken - {k.name for k in unicycle.KEYS}) | set(KEYS_NOT_TAKEN)
    assert {k.name for k in unicycle.KEYS} <= taken


def test_the_controller_parameters_take_type_and_text_from_the_keys():
    declared = {k.name: k for k in (*nonconvex2d.KEYS, *unicycle.KEYS)}
    for p in CONTROLLER_PARAMETERS:
        if not p.key:
            continue
        k = declared[p.key]
        assert p.description.startswith(k.symbol) and k.rule in p.description, p.name
        want = {"positive": float, "count": int, "choice": int}[k.kind]
        assert type(p.default) is want, p.name
    rs = next(p for p in CONTROLLER_PARAMETERS if p.name == "rs")
    assert rs.key == SAFETY_MARGIN
    gamma = next(p for p in CONTROLLER_PARAMETERS if p.name == "gamma")
    assert "0: (α − ra)/2" in gamma.description


def test_a_default_of_another_type_than_the_key_is_refused():
    with pytest.raises(ValueError, match="float"):
        from_key(nonconvex2d.KEYS, "alpha", 1)
    with pytest.raises(ValueError, match="no key"):
        from_key(nonconvex2d.KEYS, "alfa", 0.3)
    vector = Key("v", "v", "vector", default="0", rule="any")
    with pytest.raises(ValueError, match="no ROS parameter"):
        from_key((vector,), "v", 0.0)


def test_the_node_settings_are_the_declarations_defaults():
    s = NavigatorSettings()
    assert s.as_dict() == {p.name: p.default for p in node_parameters()}
    assert NavigatorSettings.from_mapping(s.as_dict()) == s


def test_zero_stands_for_the_familys_default_rule():
    p = NavigatorSettings.from_mapping({"gamma": 0.0, "gamma_s": 0.0}).controller_params()
    assert p.gamma == pytest.approx(0.5 * (p.alpha - p.ra))
    assert p.gamma_s == pytest.approx(0.5 * p.gamma)


@pytest.mark.parametrize(("name", "value"), [("rs", 0.0), ("r", -0.1), ("delta", 0.0)])
def test_the_familys_refusals_name_the_nodes_parameter(name, value):
    with pytest.raises(ParameterError) as e:
        NavigatorSettings.from_mapping({name: value}).controller_params()
    assert e.value.key == name


def test_the_node_derives_what_the_scenario_loader_derives_from_the_same_keys():
    """Given fig4-20's controller keys, the node's map-free rules give the loader's
    parameters, but for what only the map decides (δ's default, φ_min, M(O_W, α))."""
    sc = load_scenario("fig4-20")
    loaded = start_params(sc, 0)
    c = sc.controller_params
    settings = NavigatorSettings.from_mapping(
        {**{k: c[k] for k in ("alpha", "gamma", "gamma_s", "epsilon", "kappa_s", "kappa_r")},
         "r": sc.radius, "rs": sc.safety_margin, "delta": loaded.delta, "smoothing_beams": 5}
    )
    node = settings.controller_params()
    assert node == replace(loaded, reshaped=None, corner_angle=node.corner_angle)
    # the node's perception is the assembler's, as for the scenario's LiDAR runs
    nav = Navigator(settings)
    run = perception_for(sc, replace(loaded, corner_angle=node.corner_angle), 0)
    assert nav.perception == run.perception


def test_the_docs_table_is_generated_from_the_declarations():
    found = BLOCK.findall(DOC.read_text(encoding="utf-8"))
    assert found == [markdown_table()], (
        f"the parameter table of {DOC.name} is not the declarations'; run "
        "python tests/ros/test_parameters.py --update"
    )


def _update() -> None:
    text = DOC.read_text(encoding="utf-8")
    block = f"<!-- parameters: hybridnav-ros-node -->\n{markdown_table()}\n<!-- end parameters -->"
    new, n = BLOCK.subn(lambda m: block, text)
    if n != 1:
        sys.exit(f"{DOC}: no parameter table between the markers")
    DOC.write_text(new, encoding="utf-8")
    print(f"wrote the parameter table of {DOC}")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        sys.exit("usage: python tests/ros/test_parameters.py --update")
    _update()
