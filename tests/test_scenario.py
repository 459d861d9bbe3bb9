"""The scenario file format: loading, defaults, the target frame, and every rule."""

from __future__ import annotations

import copy
import math
import pickle
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from pydantic import BaseModel

from hybridnav.errors import HybridnavError, ParameterError, ScenarioError
from hybridnav.scenario import (
    Scenario,
    SensingSpec,
    SimulationSpec,
    dotted,
    list_scenarios,
    load_scenario,
    parameter_error_to_scenario_error,
    parse_scenario,
    shipped_scenario_path,
)

BAD_DIR = Path(__file__).parent / "data" / "bad_scenarios"
SHIPPED = ("fig3-6-map", "fig3-7", "single-obstacle")

BASE: dict[str, Any] = {
    "robot": {"radius": 0.2, "start": [-10.0, 0.0]},
    "obstacles": [{"disk": {"center": [-5.0, 0.0], "radius": 1.5}}],
    "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1},
}


def write(tmp_path: Path, doc: Any, name: str = "scen.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return p


def with_change(path: str, value: Any) -> dict[str, Any]:
    """BASE with the dotted ``path`` set to ``value`` (``...`` deletes it)."""
    doc = copy.deepcopy(BASE)
    parts: list[str | int] = [
        int(i) if i else n for n, i in re.findall(r"([A-Za-z_]\w*)|\[(\d+)\]", path)
    ]
    cur: Any = doc
    for p in parts[:-1]:
        if isinstance(p, str) and p not in cur:
            cur[p] = {}
        cur = cur[p]
    if value is ...:
        del cur[parts[-1]]
    else:
        cur[parts[-1]] = value
    return doc


def errors_of(tmp_path: Path, doc: Any) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, doc))
    return info.value


# ----------------------------------------------------------------------------- errors


def test_error_strings() -> None:
    e = ParameterError("gamma", "must lie in (0, 1)")
    assert str(e) == "gamma: must lie in (0, 1)"
    assert (e.key, e.rule) == ("gamma", "must lie in (0, 1)")
    s = ScenarioError("a.yaml", "simulation.dt", "must be greater than 0")
    assert str(s) == "a.yaml: simulation.dt: must be greater than 0"
    assert (s.file, s.key, s.rule, s.line) == (
        "a.yaml",
        "simulation.dt",
        "must be greater than 0",
        None,
    )
    assert str(ScenarioError("a.yaml", "k", "r", line=3)) == "a.yaml: k: r (line 3)"
    assert isinstance(e, HybridnavError) and isinstance(s, HybridnavError)


@pytest.mark.parametrize(
    ("key", "start_key", "expected"),
    [
        ("gamma", "robot.starts[1]", "controller.gamma"),
        ("safety_margin", "robot.start", "controller.safety_margin"),
        ("s", "robot.start", "controller.s"),
        ("robot.start", "robot.starts[3]", "robot.starts[3]"),
        ("target", "robot.start", "target"),
        ("obstacles", "robot.start", "obstacles"),
        ("obstacles[2]", "robot.start", "obstacles[2]"),
        ("workspace", "robot.start", "workspace"),
        ("robot.radius", "robot.start", "robot.radius"),
    ],
)
def test_parameter_error_keys(key: str, start_key: str, expected: str) -> None:
    err = parameter_error_to_scenario_error(ParameterError(key, "rule"), "f.yaml", start_key)
    assert (err.file, err.key) == ("f.yaml", expected)


def test_parameter_error_names_obstacles_by_file_index() -> None:
    err = parameter_error_to_scenario_error(
        ParameterError("obstacles", "d(O_1, O_3) = 0.2 is not greater than 2r"), "f.yaml"
    )
    assert "obstacles[0]" in err.rule and "obstacles[2]" in err.rule and "O_W" not in err.rule


def test_dotted_keys() -> None:
    assert dotted(("obstacles", 2, "disk", "radius")) == "obstacles[2].disk.radius"
    assert dotted(("robot", "starts", 1)) == "robot.starts[1]"
    assert dotted(("controller", "gamma")) == "controller.gamma"


# --------------------------------------------------------------------------- shipped


def test_list_scenarios_has_the_shipped_ones_with_descriptions() -> None:
    items = dict(list_scenarios())
    for name in SHIPPED:
        assert name in items
        assert len(items[name]) > 20


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_round_trip(name: str, tmp_path: Path) -> None:
    """Loaded by name it matches the file's content; dumped and reloaded it is the same."""
    sc = load_scenario(name)
    shipped = shipped_scenario_path(name)
    assert shipped is not None
    raw = yaml.safe_load(shipped.read_text(encoding="utf-8"))
    assert sc.name == name == raw.get("name", name)
    assert sc.description and sc.description == " ".join(raw["description"].split())
    assert sc.dimension == 2
    assert len(sc.world.obstacles) == len(raw["obstacles"])
    robot = raw["robot"]
    starts = [robot["start"]] if "start" in robot else robot["starts"]
    assert sc.starts == tuple(tuple(float(c) for c in s) for s in starts)
    assert sc.radius == robot["radius"]
    ctrl = {k: v for k, v in raw["controller"].items() if k not in ("type", "safety_margin")}
    assert {
        k: list(v) if isinstance(v, tuple) else v for k, v in sc.controller_params.items()
    } == ctrl
    assert sc.safety_margin == raw["controller"]["safety_margin"]

    again = load_scenario(write(tmp_path, raw, f"{name}.yaml"))
    for f in (
        "name",
        "dimension",
        "target",
        "radius",
        "starts",
        "model",
        "max_speed",
        "controller_type",
        "safety_margin",
        "sensing",
        "simulation",
        "description",
    ):
        assert getattr(again, f) == getattr(sc, f), f
    assert dict(again.controller_params) == dict(sc.controller_params)
    for p in [(0.5, 0.5), (-3.0, 2.0), (7.0, -1.0)]:
        for a, b in zip(again.world.obstacles, sc.world.obstacles, strict=True):
            assert a.distance(p) == pytest.approx(b.distance(p))


def _segment_hits(obstacle: Any, a: Sequence[float], b: Sequence[float]) -> bool:
    n = 2000
    return any(
        obstacle.contains((a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n))
        for i in range(n + 1)
    )


def test_fig3_7_is_feasible_for_chapter_3() -> None:
    sc = load_scenario("fig3-7")
    assert sc.radius == 0.0 and len(sc.starts) == 14
    assert sc.safety_margin == 0.15
    assert sc.controller_params["gamma"] == 0.5 and sc.controller_params["kappa"] == 0.2
    assert "s" not in sc.controller_params
    kinds = {type(o).__name__ for o in sc.world.obstacles}
    assert {"Disk", "Ellipse", "Polygon", "Box"} <= kinds
    assert 7 <= len(sc.world.obstacles) <= 9
    assert sc.world.r_bar >= 2.0
    assert sc.world.target_clearance >= 1.5
    for s in sc.starts_centered:
        assert max(abs(c) for c in s) <= 12.5
        assert sc.world.clearance(s) >= 0.3
    blocked = [
        s
        for s in sc.starts_centered
        if any(_segment_hits(o, s, (0, 0)) for o in sc.world.obstacles)
    ]
    assert len(blocked) >= 7


def test_fig3_6_map_is_feasible_and_blocked() -> None:
    sc = load_scenario("fig3-6-map")
    assert sc.starts == ((-22.0, 0.0),) and sc.target == (0.0, 0.0)
    assert (sc.radius, sc.safety_margin) == (0.3, 0.1)
    assert sc.controller_params == {"gamma": 0.35, "kappa": 0.2, "s": (0.0, -1.0)}
    assert sc.sensing == SensingSpec(type="map")
    assert sc.world.workspace is not None
    assert len(sc.world.obstacles) == 6
    assert {"Disk", "Ellipse", "Polygon", "Box"} <= {type(o).__name__ for o in sc.world.obstacles}
    assert sc.world.r_bar >= 2.0
    assert sc.world.target_clearance >= 1.5
    across = [o for o in sc.world.obstacles if _segment_hits(o, (-22.0, 0.0), (0.0, 0.0))]
    assert len(across) >= 3


# -------------------------------------------------------------------- frame, defaults


def test_target_translation(tmp_path: Path) -> None:
    doc = {
        "target": [3.0, -2.0],
        "robot": {"radius": 0.2, "starts": [[-7.0, -2.0], [3.0, 8.0]]},
        "obstacles": [
            {"disk": {"center": [-2.0, -2.0], "radius": 1.5}},
            {"box": {"min": [6.0, 3.0], "max": [8.0, 5.0]}},
        ],
        "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1},
    }
    sc = load_scenario(write(tmp_path, doc))
    assert sc.target == (3.0, -2.0)
    assert sc.starts == ((-7.0, -2.0), (3.0, 8.0))  # user frame
    assert sc.starts_centered == ((-10.0, 0.0), (0.0, 10.0))
    untranslated = load_scenario(write(tmp_path, {**doc, "target": [0.0, 0.0]}, "b.yaml")).world
    moved = untranslated.translated((-3.0, 2.0))
    for p in [(0.0, 0.0), (-5.0, 0.0), (4.0, 5.0), (1.0, -1.0)]:
        for a, b in zip(sc.world.obstacles, moved.obstacles, strict=True):
            assert a.distance(p) == pytest.approx(b.distance(p))
    # the disk at (-2, -2) in the user frame is at (-5, 0) in the target frame
    assert sc.world.obstacles[0].contains((-5.0, 0.0))
    assert sc.world.obstacles[0].distance((0.0, 0.0)) == pytest.approx(3.5)


def test_defaults(tmp_path: Path) -> None:
    sc = load_scenario(write(tmp_path, BASE, "minimal.yaml"))
    assert isinstance(sc, Scenario)
    assert sc.name == "minimal"
    assert sc.dimension == 2
    assert sc.target == (0.0, 0.0)
    assert sc.model == "single_integrator"
    assert sc.max_speed is None
    assert sc.controller_type == "hybrid_convex_2d"
    assert dict(sc.controller_params) == {}
    assert sc.sensing == SensingSpec() == SensingSpec("map", None, None, 0.0, 0)
    assert sc.simulation == SimulationSpec() == SimulationSpec(600.0, 0.01, None, 0.05)
    assert sc.source == tmp_path / "minimal.yaml"
    assert sc.description == ""
    assert sc.world.workspace is None


def test_safety_margin_defaults_to_the_controllers_rule(tmp_path: Path) -> None:
    sc = load_scenario(write(tmp_path, with_change("controller.safety_margin", ...)))
    assert 0.0 < sc.safety_margin <= 0.1


def test_name_and_values_given(tmp_path: Path) -> None:
    doc = copy.deepcopy(BASE)
    doc.update(
        name="mine",
        description="  two\n  lines ",
        dimension=2,
        simulation={"t_max": 30, "dt": 0.02, "control_rate": None, "goal_tolerance": 0.1},
        sensing={"type": "map", "seed": 7},
    )
    doc["robot"]["max_speed"] = 1
    doc["controller"].update(gamma=0.3, s=[0, -1], max_jumps=50, dwell_time=0.0)
    sc = load_scenario(write(tmp_path, doc))
    assert sc.name == "mine" and sc.description == "two\n  lines"
    assert sc.simulation == SimulationSpec(30.0, 0.02, None, 0.1)
    assert sc.sensing.seed == 7
    assert sc.max_speed == 1.0
    assert dict(sc.controller_params) == {
        "gamma": 0.3,
        "s": (0.0, -1.0),
        "max_jumps": 50,
        "dwell_time": 0.0,
    }
    assert isinstance(sc.controller_params["s"], tuple)
    with pytest.raises(TypeError):
        sc.controller_params["gamma"] = 1.0  # type: ignore[index]


def test_scenario_pickles_and_params_are_read_only() -> None:
    sc = load_scenario("fig3-6-map")
    again = pickle.loads(pickle.dumps(sc))
    assert again.starts == sc.starts and dict(again.controller_params) == dict(sc.controller_params)
    assert again.controller_params == sc.controller_params
    with pytest.raises(TypeError):
        sc.controller_params["kappa"] = 1.0  # type: ignore[index]
    with pytest.raises(AttributeError):
        sc.controller_params._data = {}  # type: ignore[attr-defined]


def test_integers_are_numbers_and_null_sections_are_defaults(tmp_path: Path) -> None:
    doc = copy.deepcopy(BASE)
    doc["robot"]["start"] = [-10, 0]
    doc.update(sensing=None, simulation=None, workspace=None)
    sc = load_scenario(write(tmp_path, doc))
    assert sc.starts == ((-10.0, 0.0),) and all(isinstance(c, float) for c in sc.starts[0])
    assert sc.simulation == SimulationSpec()


def test_parse_scenario_from_text() -> None:
    sc = parse_scenario(yaml.safe_dump(BASE), "inline", name="inline")
    assert sc.name == "inline" and sc.source is None


def test_load_by_name_and_by_path_agree() -> None:
    by_name = load_scenario("single-obstacle")
    shipped = shipped_scenario_path("single-obstacle")
    assert shipped is not None
    by_path = load_scenario(Path(str(shipped)))
    assert (by_name.name, by_name.starts, by_name.safety_margin) == (
        by_path.name,
        by_path.starts,
        by_path.safety_margin,
    )


# ---------------------------------------------------------------------------- rules

RULES: list[tuple[str, Any, str, str]] = [
    # (dotted path to change, new value (... deletes), expected key, fragment of the rule)
    ("obstacles[0].disk.radius", -1.0, "obstacles[0].disk.radius", "greater than 0"),
    ("obstacles[0].disk.radius", 0.0, "obstacles[0].disk.radius", "greater than 0"),
    ("obstacles[0].disk.radius", "1.5", "obstacles[0].disk.radius", "must be a number"),
    ("obstacles[0].disk.radius", True, "obstacles[0].disk.radius", "must be a number"),
    ("obstacles[0].disk.center", [-5.0, math.inf], "obstacles[0].disk.center[1]", "finite"),
    ("obstacles[0].disk.center", [-5.0], "obstacles[0].disk.center", "2 coordinates"),
    ("obstacles[0].disk.colour", "red", "obstacles[0].disk.colour", "unknown key"),
    ("obstacles[0].cone", {"apex": [0, 0]}, "obstacles[0].cone", "unknown shape key"),
    ("obstacles[0].box", {"min": [1, 1], "max": [2, 2]}, "obstacles[0]", "2 shape keys"),
    ("obstacles[0]", {}, "obstacles[0]", "exactly one shape key"),
    ("obstacles[0]", {"polygon": None}, "obstacles[0]", "empty"),
    ("obstacles[0]", {"polygon": [[0, 3], [1, 3]]}, "obstacles[0].polygon", "at least 3"),
    (
        "obstacles[0]",
        {"ellipse": {"center": [-5, 0], "semi_axes": [1, 0]}},
        "obstacles[0].ellipse.semi_axes[1]",
        "greater than 0",
    ),
    (
        "obstacles[0]",
        {"sphere": {"center": [-5, 0, 0], "radius": 1}},
        "obstacles[0].sphere",
        "3D shape",
    ),
    ("obstacles[0]", {"box": {"min": [-4, 1], "max": [-6, 2]}}, "obstacles[0].box.max", "exceed"),
    ("obstacles", {"disk": {"center": [-5, 0], "radius": 1}}, "obstacles", "must be a list"),
    ("robot.radius", -0.1, "robot.radius", "at least 0"),
    ("robot.radius", ..., "robot.radius", "missing"),
    ("robot.starts", [[-10, 0]], "robot", "not both"),
    ("robot.start", ..., "robot", "start"),
    ("robot.kappa_nu", 1.0, "robot.kappa_nu", "unicycle only"),
    ("robot.model", "tank", "robot.model", "single_integrator"),
    ("robot.max_turn_rate", 2.0, "robot.max_turn_rate", "unicycle only"),
    ("robot.max_speed", 0.0, "robot.max_speed", "greater than 0"),
    ("robot.start", [-5.0, 0.5], "robot.start", "inside obstacles[0]"),
    ("robot.start", [-6.6, 0.0], "robot.start", "overlaps obstacles[0]"),
    ("robot.start", [-6.7, 0.0], "robot.start", "W_ra"),
    ("target", [-5.0, 0.0], "target", "inside obstacles[0]"),
    ("target", [1.0], "target", "2 coordinates"),
    ("dimension", 3, "obstacles[0].disk", "2D shape"),
    ("obstacles[0].disk", ..., "obstacles[0]", "exactly one shape key"),
    ("dimension", "2", "dimension", "must be 2 or 3"),
    ("workspace", {"box": {"min": [-8, -5], "max": [5, 5]}}, "robot.start", "outside"),
    ("workspace", {"sphere": {"center": [0, 0], "radius": 30}}, "workspace.sphere", "2D"),
    ("controller.type", "potential", "controller.type", "unknown controller type"),
    ("controller.type", ..., "controller.type", "missing"),
    ("controller.alpha", 0.3, "controller.alpha", "unknown key"),
    ("controller.gamma", "0.3", "controller.gamma", "must be a number"),
    ("controller.gamma", -0.3, "controller.gamma", "greater than 0"),
    ("controller.gamma", 50.0, "controller.gamma", "r̄s"),
    ("controller.gamma_a", 0.4, "controller.gamma_a", "γs"),
    ("controller.s", [0, 0], "controller.s", "zero vector"),
    ("controller.s", [1, 0, 0], "controller.s", "2 coordinates"),
    ("controller.max_jumps", 0, "controller.max_jumps", "at least 1"),
    ("controller.dwell_time", -1, "controller.dwell_time", "at least 0"),
    ("controller.safety_margin", 10.0, "controller.safety_margin", "r̄s"),
    ("simulation.t_max", 0, "simulation.t_max", "greater than 0"),
    ("simulation.dt", 0, "simulation.dt", "greater than 0"),
    ("simulation.dt", 1000.0, "simulation.dt", "smaller than t_max"),
    ("simulation.goal_tolerance", -1, "simulation.goal_tolerance", "greater than 0"),
    ("simulation.control_rate", 1000, "simulation.control_rate", "control period"),
    ("simulation.control_rate", 10, "simulation.control_rate", "per control period"),
    ("simulation.horizon", 5, "simulation.horizon", "unknown key"),
    ("sensing.type", "lidar", "sensing.range", "required"),
    ("sensing.type", "sonar", "sensing.type", "'map' or 'lidar'"),
    ("sensing.noise_std", 0.05, "sensing.noise_std", "lidar only"),
    ("sensing.seed", 1.5, "sensing.seed", "integer"),
    ("name", "", "name", "empty"),
    ("name", 12, "name", "string"),
    ("colour", "blue", "colour", "unknown key"),
]


@pytest.mark.parametrize(("path", "value", "key", "fragment"), RULES)
def test_rule(tmp_path: Path, path: str, value: Any, key: str, fragment: str) -> None:
    err = errors_of(tmp_path, with_change(path, value))
    assert err.key == key, str(err)
    assert fragment in err.rule, str(err)
    assert err.file == str(tmp_path / "scen.yaml")


def test_lidar_sensing_loads(tmp_path: Path) -> None:
    doc = with_change("sensing", {"type": "lidar", "range": 1.5, "resolution_deg": 0.5})
    path = tmp_path / "scen.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    sc = load_scenario(path)
    assert sc.sensing.type == "lidar" and sc.sensing.range == 1.5


def test_lidar_range_must_see_the_whole_band(tmp_path: Path) -> None:
    doc = with_change("sensing", {"type": "lidar", "range": 0.3, "resolution_deg": 0.5})
    err = errors_of(tmp_path, doc)
    assert err.key == "sensing.range" and "ra + γ" in err.rule


def test_3d_scenarios_load_and_are_checked(tmp_path: Path) -> None:
    doc: dict[str, Any] = {
        "dimension": 3,
        "robot": {"radius": 0.2, "start": [-10.0, 0.0, 0.0]},
        "workspace": {"sphere": {"center": [0, 0, 0], "radius": 30}},
        "obstacles": [
            {"sphere": {"center": [-5.0, 0.0, 0.0], "radius": 1.5}},
            {"ellipsoid": {"center": [5.0, 0.0, 0.0], "semi_axes": [1, 2, 3]}},
            {"polytope": {"vertices": [[0, 5, 0], [1, 5, 0], [0, 6, 0], [0, 5, 1]]}},
            {"box": {"min": [3, 3, 3], "max": [4, 4, 4]}},
        ],
        "controller": {"type": "hybrid_sphere_3d", "safety_margin": 0.1},
    }
    # the sphere-world law needs a sphere world: the ellipsoid is refused by name
    err = errors_of(tmp_path, doc)
    assert err.key == "obstacles[1]", str(err)
    doc["controller"]["type"] = "hybrid_convex_3d"
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    sc = load_scenario(path)
    assert sc.dimension == 3 and sc.world.dimension == 3 and len(sc.world.obstacles) == 4
    doc["controller"]["type"] = "hybrid_convex_2d"
    err = errors_of(tmp_path, doc)
    assert err.key == "controller.type" and "2D controller" in err.rule


def test_obstacles_too_close_names_both(tmp_path: Path) -> None:
    doc = copy.deepcopy(BASE)
    doc["obstacles"].append({"disk": {"center": [-5.0, 3.2], "radius": 1.5}})
    err = errors_of(tmp_path, doc)
    assert err.key == "obstacles"
    assert "obstacles[0]" in err.rule and "obstacles[1]" in err.rule and "0.2" in err.rule


def test_start_errors_name_the_start(tmp_path: Path) -> None:
    doc = with_change("robot.start", ...)
    doc["robot"]["starts"] = [[-10.0, 0.0], [0.0, 9.0], [-5.0, 1.0]]
    err = errors_of(tmp_path, doc)
    assert err.key == "robot.starts[2]"
    assert err.line is not None
    lines = (tmp_path / "scen.yaml").read_text(encoding="utf-8").splitlines()
    assert "-5.0" in lines[err.line - 1]


def test_nonconvex_polygon_is_refused_for_chapter_3(tmp_path: Path) -> None:
    poly = [[-6.0, -2.0], [-4.0, -2.0], [-5.0, 0.0], [-4.0, 2.0], [-6.0, 2.0]]
    err = errors_of(tmp_path, with_change("obstacles[0]", {"polygon": poly}))
    assert err.key == "obstacles[0]" and "convex" in err.rule


def test_yaml_syntax_error_has_line_and_column(tmp_path: Path) -> None:
    p = tmp_path / "broken.yaml"
    p.write_text("robot:\n  radius: 0.2\n  start: [-10, 0\ncontroller: {}\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(p)
    assert re.fullmatch(r"line \d+, column \d+", info.value.key)
    assert "invalid YAML" in info.value.rule


def test_duplicate_key_is_refused(tmp_path: Path) -> None:
    p = tmp_path / "dup.yaml"
    p.write_text(yaml.safe_dump(BASE) + "robot: {radius: 1}\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(p)
    assert "given twice" in info.value.rule


def test_error_lines_point_at_the_key(tmp_path: Path) -> None:
    text = (
        "robot:\n  radius: 0.2\n  start: [-10, 0]\n"
        "obstacles:\n  - disk: {center: [-5, 0], radius: 1.5}\n"
        "controller:\n  type: hybrid_convex_2d\n  gamma: -1\n"
    )
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "x.yaml")
    assert (info.value.key, info.value.line) == ("controller.gamma", 8)
    assert str(info.value).startswith("x.yaml: controller.gamma: ")


@pytest.mark.parametrize(
    ("text", "fragment"),
    [("", "empty"), ("- 1\n- 2\n", "mapping"), ("just a string\n", "mapping")],
)
def test_document_must_be_a_mapping(text: str, fragment: str) -> None:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "x.yaml")
    assert info.value.key == "(top level)" and fragment in info.value.rule


def test_missing_file_directory_and_unknown_name(tmp_path: Path) -> None:
    for arg in (tmp_path / "nope.yaml", str(tmp_path / "nope.yaml"), str(tmp_path), "no-such-name"):
        with pytest.raises(ScenarioError) as info:
            load_scenario(arg)
        assert info.value.file == str(arg) and info.value.key == "file"
    with pytest.raises(ScenarioError, match="shipped"):
        load_scenario("no-such-name")


# ---------------------------------------------------------------------- the corpus


def test_bad_corpus_is_documented() -> None:
    files = sorted(BAD_DIR.glob("*.yaml"))
    assert len(files) >= 20
    for f in files:
        first = f.read_text(encoding="utf-8").splitlines()[:1]
        assert first and first[0].startswith("# expect: "), f.name


@pytest.mark.parametrize("path", sorted(BAD_DIR.glob("*.yaml")), ids=lambda p: p.stem)
def test_bad_corpus_raises_scenario_error(path: Path) -> None:
    expected = path.read_text(encoding="utf-8").splitlines()[0].removeprefix("# expect: ")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert expected in str(info.value)


@given(
    st.lists(
        st.one_of(st.integers(0, 99), st.from_regex(r"[a-z_][a-z_0-9]{0,8}", fullmatch=True)),
        min_size=1,
        max_size=5,
    ).filter(lambda xs: isinstance(xs[0], str))
)
def test_dotted_round_trip(loc: list[str | int]) -> None:
    from hybridnav.scenario.messages import key_loc

    assert list(key_loc(dotted(loc))) == loc


def test_every_schema_key_is_documented() -> None:
    from hybridnav import scenario as mod
    from hybridnav.control.registry import BUILT_IN

    doc = (Path(__file__).parents[1] / "docs" / "scenario-format.md").read_text(encoding="utf-8")
    models: list[type[BaseModel]] = [
        mod.ScenarioFile,
        mod.RobotModel,
        mod.WorkspaceModel,
        mod.ObstacleModel,
        mod.BoxModel,
        mod.DiskModel,
        mod.EllipseModel,
        mod.SphereModel,
        mod.EllipsoidModel,
        mod.PolytopeModel,
        mod.ControllerModel,
        *(mod.controller_key_model(t) for t in BUILT_IN),  # a plug-in documents its own
        mod.SensingModel,
        mod.SimulationModel,
    ]
    for model in models:
        for key in model.model_fields:
            assert f"`{key}`" in doc or f"{key}:" in doc, f"{model.__name__}.{key}"
    for ctype in BUILT_IN:
        assert f"`{ctype}`" in doc


def test_every_shipped_scenario_is_listed_in_the_docs() -> None:
    from hybridnav.scenario import list_scenarios

    doc = (Path(__file__).parents[1] / "docs" / "scenario-format.md").read_text(encoding="utf-8")
    table = doc[doc.index("## Shipped scenarios") : doc.index("## Top level")]
    names = [name for name, _ in list_scenarios()]
    assert len(names) > 20
    for name in names:
        assert f"`{name}`" in table, name
