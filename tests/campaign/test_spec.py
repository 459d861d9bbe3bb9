"""The campaign file format: what parses, and the errors that name the key and the rule."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest
import yaml

from hybridnav.campaign.plan import runs_planned
from hybridnav.campaign.spec import (
    GROUP_SEED_STRIDE,
    CampaignError,
    list_campaigns,
    load_campaign,
    parse_campaign,
)
from hybridnav.control.registry import family_names


def parse(spec: dict[str, Any], **kw: Any) -> Any:
    return parse_campaign(yaml.safe_dump(spec, sort_keys=False), "c.yaml", **kw)


def base() -> dict[str, Any]:
    return {
        "robot": {"radius": 0.2},
        "worlds": [{"kind": "convex_2d", "count": 2, "params": {"n_obstacles": 4}}],
        "controllers": [{"type": "hybrid_convex_2d"}],
    }


def test_defaults_are_filled_in() -> None:
    c = parse(base())
    assert c.name == "c"
    assert c.t_max == 200.0 and c.dt == 0.01 and c.goal_tolerance == 0.05
    (g,) = c.groups
    assert (g.name, g.kind, g.dimension, g.count, g.seed, g.role) == (
        "convex_2d",
        "convex_2d",
        2,
        2,
        0,
        "sample",
    )
    assert g.world_seed(1) == 1
    assert g.starts.per_world == 10 and g.starts.grid is None
    assert g.starts.clearance == pytest.approx(0.2 + 0.5)  # robot radius + the file's
    assert g.starts.extent == 10.0  # the kind's extent
    (ctrl,) = c.controllers
    assert ctrl.name == "hybrid_convex_2d" and ctrl.worlds == ("convex_2d",)
    assert runs_planned(c) == 2 * 10


def test_group_seeds_differ_by_default() -> None:
    spec = base()
    spec["worlds"].append({"kind": "convex_2d", "name": "other"})
    c = parse(spec)
    assert [g.seed for g in c.groups] == [0, GROUP_SEED_STRIDE]


def _set(path: tuple[Any, ...], value: Any) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        cur: Any = d
        for p in path[:-1]:
            cur = cur[p]
        cur[path[-1]] = value

    return edit


def _del(key: str) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        del d[key]

    return edit


BAD: list[tuple[str, Callable[[dict[str, Any]], None], str, str]] = [
    ("missing robot", _del("robot"), "robot", "required key is missing"),
    ("typo at top", _set(("controler",), []), "controler", "did you mean 'controllers'"),
    ("no worlds", _set(("worlds",), []), "worlds", "at least 1"),
    (
        "unknown kind",
        _set(("worlds", 0, "kind"), "convx_2d"),
        "worlds[0].kind",
        "did you mean 'convex_2d'",
    ),
    (
        "unknown kind param",
        _set(("worlds", 0, "params", "n_obstacle"), 3),
        "worlds[0].params.n_obstacle",
        "did you mean 'n_obstacles'",
    ),
    (
        "kind param type",
        _set(("worlds", 0, "params", "extent"), "ten"),
        "worlds[0].params.extent",
        "must be a number",
    ),
    (
        "size order",
        _set(("worlds", 0, "params", "size"), [2.0, 1.0]),
        "worlds[0].params",
        "R_min ≤ R_max",
    ),
    (
        "unknown shape",
        _set(("worlds", 0, "params", "shapes"), ["disk", "star"]),
        "worlds[0].params.shapes[1]",
        "must be",
    ),
    ("zero count", _set(("worlds", 0, "count"), 0), "worlds[0].count", "at least 1"),
    ("negative seed", _set(("worlds", 0, "seed"), -1), "worlds[0].seed", "at least 0"),
    ("bad role", _set(("worlds", 0, "role"), "grid"), "worlds[0].role", "must be"),
    (
        "grid and per_world",
        _set(("worlds", 0, "starts"), {"grid": 5, "per_world": 3}),
        "worlds[0].starts",
        "not both",
    ),
    (
        "no free start",
        _set(("worlds", 0, "starts"), {"per_world": 3, "min_distance": 100.0}),
        "worlds[0].starts",
        "found only 0 of 3 starts",
    ),
    (
        "unknown controller",
        _set(("controllers", 0, "type"), "hybrid_convex2d"),
        "controllers[0].type",
        "did you mean 'hybrid_convex_2d'",
    ),
    (
        "controller key type",
        _set(("controllers", 0, "params"), {"gamma": -1.0}),
        "controllers[0].params.gamma",
        "greater than 0",
    ),
    (
        "controller key unknown",
        _set(("controllers", 0, "params"), {"gama": 0.1}),
        "controllers[0].params.gama",
        "did you mean 'gamma'",
    ),
    (
        "controller rule (trial)",
        _set(("controllers", 0, "params"), {"gamma": 50.0}),
        "controllers[0].params.gamma",
        "must lie in (0, r̄s − rs)",
    ),
    (
        "unknown group",
        _set(("controllers", 0, "worlds"), ["convex_2d", "mixed"]),
        "controllers[0].worlds[1]",
        "unknown world group 'mixed'",
    ),
    (
        "3D controller on a 2D group",
        _set(("controllers", 0), {"type": "hybrid_convex_3d", "worlds": ["convex_2d"]}),
        "controllers[0].worlds[0]",
        "3D controller",
    ),
    (
        "3D controller without a 3D group",
        _set(("controllers", 0), {"type": "hybrid_convex_3d"}),
        "controllers[0].type",
        "no 3D world group",
    ),
    (
        "duplicate controller",
        _set(("controllers", 1), {"type": "hybrid_convex_2d"}),
        "controllers[1].type",
        "already used by controllers[0]",
    ),
    (
        "bad name",
        _set(("controllers", 0, "name"), "my controller"),
        "controllers[0].name",
        "pattern",
    ),
]


@pytest.mark.parametrize(("what", "edit", "key", "rule"), BAD, ids=[b[0] for b in BAD])
def test_invalid_specs_name_the_key(
    what: str, edit: Callable[[dict[str, Any]], None], key: str, rule: str
) -> None:
    spec = base()
    spec["controllers"].append({"type": "hybrid_convex_2d", "name": "second"})
    edit(spec)
    with pytest.raises(CampaignError) as e:
        parse(spec)
    assert e.value.key == key, str(e.value)
    assert rule in e.value.rule, str(e.value)
    assert str(e.value).startswith(f"c.yaml: {key}: ")


def test_line_numbers_and_duplicate_keys() -> None:
    text = "robot: {radius: 0.2}\nworlds:\n  - kind: convex_2d\n    count: -3\ncontrollers: []\n"
    with pytest.raises(CampaignError) as e:
        parse_campaign(text, "c.yaml")
    assert e.value.key == "worlds[0].count" and e.value.line == 4
    with pytest.raises(CampaignError, match="given twice"):
        parse_campaign("robot: {radius: 0.2}\nrobot: {radius: 0.1}\n", "c.yaml")
    with pytest.raises(CampaignError, match="empty"):
        parse_campaign("", "c.yaml")


def test_missing_file_and_unknown_shipped_name(tmp_path: Any) -> None:
    with pytest.raises(CampaignError, match="no such file"):
        load_campaign(tmp_path / "nope.yaml")
    with pytest.raises(CampaignError, match="no shipped campaign of that name"):
        load_campaign("no-such-campaign")


def test_an_output_directory_does_not_hide_a_shipped_campaign(
    tmp_path: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    # `hybridnav campaign convex2d-small --out convex2d-small`, then the same command
    # again to resume it: the directory in the working directory is not the spec
    monkeypatch.chdir(tmp_path)
    (tmp_path / "convex2d-small").mkdir()
    assert load_campaign("convex2d-small").name == "convex2d-small"
    (tmp_path / "results").mkdir()
    with pytest.raises(CampaignError, match="is a directory"):
        load_campaign("results")


def test_fingerprint_ignores_what_only_grows_the_campaign() -> None:
    a = parse(base())
    grown = base()
    grown["worlds"][0]["count"] = 5
    grown["worlds"][0]["starts"] = {"per_world": 20}
    grown["name"] = "bigger"
    grown["controllers"][0]["expect_reached"] = True
    assert parse(grown).fingerprint == a.fingerprint
    other = base()
    other["worlds"][0]["seed"] = 3
    assert parse(other).fingerprint != a.fingerprint
    other = base()
    other["robot"]["radius"] = 0.3
    assert parse(other).fingerprint != a.fingerprint


def test_tiny_spec_of_the_tests_is_valid(tiny_spec: dict[str, Any]) -> None:
    c = parse(tiny_spec)
    assert [g.name for g in c.groups] == ["mixed", "disks"]
    assert c.group("disks").starts.grid == 3


def _types(name: str) -> set[str]:
    from hybridnav.scenario import shipped_yaml_files

    data = yaml.safe_load(shipped_yaml_files("campaigns")[name].read_text(encoding="utf-8"))
    return {c["type"] for c in data["controllers"]}


@pytest.mark.parametrize("name", [n for n, _ in list_campaigns()])
def test_shipped_campaigns_load(name: str) -> None:
    missing = _types(name) - family_names()
    if missing:
        pytest.skip(f"{name} uses controllers not registered yet: {', '.join(sorted(missing))}")
    c = load_campaign(name)
    assert c.description
    assert runs_planned(c) > 0


def test_the_1000_run_campaign_has_1000_runs_per_controller() -> None:
    from hybridnav.campaign.runner import plan_tasks

    missing = _types("convex2d-1000") - family_names()
    if missing:
        pytest.skip(f"controllers not registered yet: {', '.join(sorted(missing))}")
    c = load_campaign("convex2d-1000")
    sample = {i for i, g in enumerate(c.groups) if g.role == "sample" and g.kind == "convex_2d"}
    for ci, ctrl in enumerate(c.controllers):
        n = sum(1 for t in plan_tasks(c) if t.controller == ci and t.group in sample)
        assert n >= 1000, (ctrl.name, n)


def test_the_stall_map_campaign_draws_world_12_of_the_1000_run_campaign() -> None:
    # convex2d-1000-map's grid is over the world of convex2d-1000's `mixed` group where
    # the baselines failed most often: the same generator, parameters and seed
    from hybridnav.campaign.runner import world_and_starts

    big = load_campaign("convex2d-1000", trial=False)
    small = load_campaign("convex2d-1000-map", trial=False)
    (grid,) = small.groups
    assert grid.role == "map" and grid.starts.grid == 20
    w_big, _ = world_and_starts(big.group("mixed"), 12)
    w_map, starts = world_and_starts(grid, 0)
    assert repr(w_big) == repr(w_map)
    assert len(starts) > 300
    assert (big.radius, big.t_max, big.dt) == (small.radius, small.t_max, small.dt)
