"""The campaign file's ``sensing`` section, ``simulation.control_rate``, the unicycle
robot model, the ``nonconvex_2d`` world kind, per-run noise seeds, and the shipped
certification campaigns."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from hybridnav.campaign.runner import plan_tasks, run_one, world_and_starts
from hybridnav.campaign.scenarios import (
    exact_degrees,
    loader_check,
    run_as_scenario,
    run_scenario_of,
    start_heading_deg,
)
from hybridnav.campaign.spec import (
    Campaign,
    CampaignError,
    list_campaigns,
    load_campaign,
    parse_campaign,
    run_seed,
)

BASE: dict[str, Any] = {
    "name": "sensing",
    "robot": {"radius": 0.2, "max_speed": 1.0},
    "sensing": {
        "type": "lidar",
        "range": 1.5,
        "resolution_deg": 2.0,
        "noise_std": 0.01,
        "dropout": 0.01,
        "seed": 3,
    },
    "simulation": {"t_max": 40.0, "control_rate": 20.0},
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


def spec(**changes: Any) -> dict[str, Any]:
    """BASE with top-level sections replaced (a section's value None removes it)."""
    out = copy.deepcopy(BASE)
    for k, v in changes.items():
        if v is None:
            out.pop(k, None)
        else:
            out[k] = v
    return out


def parse(d: dict[str, Any]) -> Campaign:
    return parse_campaign(yaml.safe_dump(d, sort_keys=False), "c.yaml")


def refused(d: dict[str, Any]) -> str:
    with pytest.raises(CampaignError) as e:
        parse(d)
    return str(e.value)


def test_the_sensing_section_is_read() -> None:
    c = parse(spec())
    s = c.sensing
    assert (s.type, s.range, s.resolution_deg, s.noise_std, s.dropout, s.seed) == (
        "lidar",
        1.5,
        2.0,
        0.01,
        0.01,
        3,
    )
    assert c.control_rate == 20.0
    assert c.normalized["sensing"]["dropout"] == 0.01


@pytest.mark.parametrize(
    ("sensing", "key"),
    [
        ({"type": "lidar", "resolution_deg": 1.0}, "sensing.range: required"),
        ({"type": "map", "noise_std": 0.05}, "sensing.noise_std: applies to sensing.type: lidar"),
        ({"type": "map", "dropout": 0.01}, "sensing.dropout: applies to sensing.type: lidar"),
        ({"type": "map", "range": 1.0}, "sensing.range: applies to sensing.type: lidar"),
        ({"type": "lidar", "range": 1.5, "dropout": 1.0}, "sensing.dropout"),
        ({"type": "lidar", "range": 1.5, "dropout": -0.1}, "sensing.dropout"),
        ({"type": "lidar", "range": 1.5, "resolution_deg": 1e-7}, "sensing.resolution_deg"),
        ({"type": "lidar", "range": 1.5, "resolution_deg": 360.0}, "sensing.resolution_deg"),
        ({"type": "lidar", "range": 1.5, "smoothing_beams": 4}, "sensing.smoothing_beams"),
        ({"type": "lidar", "range": 1.5, "elevation_resolution_deg": 2.0}, "3D range sensor"),
        ({"type": "sonar"}, "sensing.type"),
        ({"type": "lidar", "range": 1.5, "nois_std": 0.1}, "sensing.nois_std"),
    ],
)
def test_bad_sensing_is_refused_at_its_key(sensing: dict[str, Any], key: str) -> None:
    assert key in refused(spec(sensing=sensing, simulation={"t_max": 40.0}))


def test_loader_rules_are_applied_at_the_campaign_key() -> None:
    # the period rule of the sampled-data model (SPEC §5), at simulation.control_rate
    slow = spec(simulation={"t_max": 40.0, "control_rate": 1.0}, robot={"radius": 0.2})
    assert "simulation.control_rate" in refused(slow)
    # the noise rule of §3.6 (γa > 2σ), at the controller key the file gives
    noisy = spec(
        sensing={"type": "lidar", "range": 1.5, "noise_std": 0.05},
        simulation={"t_max": 40.0},
        controllers=[
            {
                "type": "hybrid_convex_2d",
                "safety_margin": 0.1,
                "params": {"gamma": 0.35, "gamma_s": 0.2, "gamma_a": 0.05},
            }
        ],
    )
    assert "controllers[0].params.gamma_a" in refused(noisy)
    # Rs > ra + γ (§3.5)
    short = spec(sensing={"type": "lidar", "range": 0.2})
    assert "sensing.range" in refused(short)
    # dt below the control period
    assert "simulation.control_rate" in refused(
        spec(simulation={"t_max": 40.0, "dt": 0.1, "control_rate": 20.0})
    )


@pytest.mark.slow
def test_run_seeds_are_derived_from_the_seed_and_the_run() -> None:
    a = run_seed(3, 7, 0)
    assert a == run_seed(3, 7, 0)
    assert len({a, run_seed(3, 7, 1), run_seed(3, 8, 0), run_seed(4, 7, 0)}) == 4
    c = parse(spec())
    rows = [run_one(c, t) for t in plan_tasks(c)]
    g = c.groups[0]
    assert [r["run_seed"] for r in rows] == [run_seed(3, g.world_seed(0), k) for k in (0, 1)]


def test_a_lidar_run_drops_beams_and_is_reproducible() -> None:
    """The campaign's dropout reaches the simulated LiDAR of the run's perception (the
    one hybridnav run builds), and a run is the same every time."""

    from hybridnav.assembly import perception_for
    from hybridnav.control.registry import family

    def first_run(dropout: float) -> Any:
        d = spec()
        d["sensing"]["dropout"] = dropout
        c = parse(d)
        g, ctrl = c.groups[0], c.controllers[0]
        world, starts = world_and_starts(g, 0)
        scn = run_scenario_of(c, g, ctrl, world, starts[0], 0, 0)
        scn = loader_check(scn)
        fam = family(ctrl.type)
        params = fam.params_for_start(
            world,
            c.radius,
            ctrl.safety_margin,
            fam.overrides_for(ctrl.params, "lidar", 0.01),
            starts[0],
        )
        assert perception_for(scn, params, 0).lidar.dropout == dropout
        return run_as_scenario(scn)

    with_drops = first_run(0.1)
    assert np.array_equal(with_drops.arc.x, first_run(0.1).arc.x)
    assert not np.array_equal(with_drops.arc.x, first_run(0.0).arc.x)


def test_the_fingerprint_sees_the_sensing_and_keeps_old_campaigns() -> None:
    map_spec = spec(sensing=None, simulation={"t_max": 40.0})
    explicit = spec(sensing={"type": "map"}, simulation={"t_max": 40.0, "stall_window": 10.0})
    assert parse(map_spec).fingerprint == parse(explicit).fingerprint
    assert "sensing" not in _fingerprint_spec(parse(map_spec))
    assert parse(spec()).fingerprint != parse(map_spec).fingerprint
    other_seed = spec()
    other_seed["sensing"]["seed"] = 4
    assert parse(other_seed).fingerprint != parse(spec()).fingerprint


def _fingerprint_spec(c: Campaign) -> dict[str, Any]:
    """What the fingerprint hashes (for the test above): normalized minus the defaults of
    the keys added later."""
    import json

    from hybridnav.campaign import model

    d = json.loads(json.dumps(c.normalized))
    for key, default in model.ADDED_DEFAULTS.items():
        if d.get(key) == default:
            d.pop(key)
    return d


# -- the unicycle and chapter-4 worlds ------------------------------------------------------

UNICYCLE: dict[str, Any] = {
    "name": "uni",
    "robot": {
        "radius": 0.105,
        "model": "unicycle",
        "max_speed": 0.15,
        "max_turn_rate": 2.84,
    },
    "simulation": {"t_max": 60.0, "control_rate": 5.0},
    "worlds": [
        {
            "name": "nc",
            "kind": "nonconvex_2d",
            "count": 1,
            "seed": 1,
            "params": {
                "alpha": 0.3,
                "ra": 0.135,
                "n_obstacles": 3,
                "extent": 2.0,
                "size": [0.4, 0.8],
                "target_clearance": 1.0,
            },
            "starts": {"per_world": 2, "clearance": 0.4, "min_distance": 1.0},
        }
    ],
    "controllers": [
        {
            "type": "hybrid_nonconvex_2d",
            "safety_margin": 0.03,
            "params": {
                "alpha": 0.3,
                "gamma": 0.16,
                "gamma_s": 0.12,
                "epsilon": 0.12,
                "kappa_s": 1.0,
                "kappa_r": 1.0,
            },
        }
    ],
}


def test_a_unicycle_campaign_runs_with_a_heading_per_start() -> None:
    c = parse(UNICYCLE)
    assert c.model == "unicycle" and c.heading_deg == "random"
    assert c.unicycle.max_turn_rate == 2.84
    rows = [run_one(c, t) for t in plan_tasks(c)]
    headings = [r["start_heading_deg"] for r in rows]
    assert all(-180.0 <= h < 180.0 for h in headings) and headings[0] != headings[1]
    assert headings == [start_heading_deg(c, c.groups[0], 0, k) for k in (0, 1)]
    for r in rows:
        assert r["status"] not in ("error", ""), r["message"]
        if r["status"] != "rejected":
            assert r["ok_hit_decrease"] is not None and r["ok_u_continuity"] is None
    fixed = copy.deepcopy(UNICYCLE)
    fixed["robot"]["heading_deg"] = 90
    assert start_heading_deg(parse(fixed), c.groups[0], 0, 1) == 90.0


def test_unicycle_keys_and_controllers_are_checked() -> None:
    bad = spec()
    bad["robot"]["heading_deg"] = 10.0
    assert "robot.heading_deg: applies to model: unicycle only" in refused(bad)
    apf = copy.deepcopy(UNICYCLE)
    apf["controllers"] = [{"type": "apf"}]
    assert "controllers[0].type: model: unicycle runs with" in refused(apf)


def test_nonconvex_world_kind_params_are_checked() -> None:
    d = copy.deepcopy(UNICYCLE)
    d["worlds"][0]["params"]["ra"] = 0.5
    assert "worlds[0].params" in refused(d) and "ra" in refused(d)
    d["worlds"][0]["params"] = {"alpha": 0.3}
    assert "worlds[0].params.ra" in refused(d)


def test_exact_degrees_round_trip() -> None:
    import math

    rng = np.random.default_rng(0)
    exact = 0
    for a in rng.uniform(-math.pi, math.pi, 200):
        back = math.radians(exact_degrees(float(a)))
        assert abs(back - float(a)) <= math.ulp(float(a))
        exact += back == float(a)
    assert exact >= 150


# -- the shipped certification campaigns ------------------------------------------------------

CERT = (
    "cert-ch3-map",
    "cert-ch3-lidar",
    "cert-ch4-map",
    "cert-ch4-lidar",
    "cert-ch4-lidar-unicycle",
    "cert-ch5-map",
    "cert-sphere",
    "cert-ch5-lidar",
)


def _shipped_yaml(name: str) -> dict[str, Any]:
    import hybridnav

    path = Path(hybridnav.__file__).parent / "campaigns" / f"{name}.yaml"
    data: dict[str, Any] = yaml.safe_load(path.read_text(encoding="utf-8"))
    return data


@pytest.mark.parametrize("name", CERT)
def test_certification_campaigns_and_their_200_world_versions(name: str) -> None:
    names = {n for n, _ in list_campaigns()}
    assert {name, f"{name}-200"} <= names
    big, small = _shipped_yaml(name), _shipped_yaml(f"{name}-200")
    assert [g["count"] for g in big["worlds"]] == [10_000]
    assert [g["count"] for g in small["worlds"]] == [200]
    for d in (big, small):
        d.pop("name")
        d.pop("description")
        for g in d["worlds"]:
            g.pop("count")
    assert big == small  # the 200 rows are the first 200 of the full campaign
    c = load_campaign(f"{name}-200")
    assert c.fingerprint == load_campaign(name, trial=False).fingerprint


def test_blocked_starts_have_an_obstacle_on_their_way() -> None:
    from hybridnav.campaign.kinds import path_distance

    d = spec(sensing=None, simulation={"t_max": 40.0})
    d["worlds"][0]["starts"] = {"per_world": 6, "min_distance": 2.0, "blocked_within": 0.3}
    c = parse(d)
    world, starts = world_and_starts(c.groups[0], 0)
    assert len(starts) == 6
    assert all(path_distance(world, s) <= 0.3 for s in starts)
    # the rule drops starts, in draw order: the free draw has some that pass clear
    free = spec(sensing=None, simulation={"t_max": 40.0})
    free["worlds"][0]["starts"] = {"per_world": 6, "min_distance": 2.0}
    _, any_starts = world_and_starts(parse(free).groups[0], 0)
    assert any(path_distance(world, s) > 0.3 for s in any_starts)
    rows = [run_one(c, t) for t in plan_tasks(c)[:2]]
    assert all(r["jumps"] >= 2 for r in rows)  # each run lands and leaves at least once
