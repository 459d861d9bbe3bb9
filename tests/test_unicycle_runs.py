"""Closed-loop runs of a Turtlebot3-size unicycle (§4.7.1): generated worlds, the shipped
Fig. 4.20 scenario, and ``model: unicycle`` in scenario files."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from hybridnav.campaign.worlds import random_convex_world_2d
from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d, random_start_points
from hybridnav.cli import main
from hybridnav.control import nonconvex2d as nc
from hybridnav.control.registry import family
from hybridnav.control.unicycle import TURTLEBOT3_BURGER_RADIUS, UnicycleParams
from hybridnav.errors import ParameterError, ScenarioError
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.runner import RunResult, run_scenario, run_unicycle_start
from hybridnav.scenario import load_scenario, parse_scenario
from hybridnav.world import World

R = TURTLEBOT3_BURGER_RADIUS  # r = 0.105
RS = 0.03
ALPHA = 0.3
RA = R + RS
GAMMA, GAMMA_S = 0.16, 0.12  # the layers unicycle_check accepts at 5 Hz with gains 1
BURGER = UnicycleParams()
FAMILY = family("hybrid_nonconvex_2d")
N_WORLDS = 12  # per kind: 24 worlds in all


def turtlebot_params(world: World, start: np.ndarray) -> Any:
    """rs = 0.03, α = 0.3, gains 1, ε = min(0.15, ε_h) (Lemma 4.5: ε_h < ra here)."""
    over = {"alpha": ALPHA, "kappa_s": 1.0, "kappa_r": 1.0, "gamma": GAMMA, "gamma_s": GAMMA_S}
    p = nc.params_for_start(world, R, RS, over, start)
    return replace(p, epsilon=min(0.15, 2.0 * p.epsilon))  # the default ε is ε_h/2


def blocked_start(world: World, rng: np.random.Generator) -> np.ndarray | None:
    """A start of V_ra outside the γ-band whose straight path to the target is blocked."""
    per = ReshapedMapPerception(nc.reshaped_world(world, ALPHA))
    for s in random_start_points(rng, world, 60, ALPHA, RA, min_target_distance=2.0):
        obs = per.observe(s)
        if obs.d > RA + GAMMA + 0.1 and obs.seg_d < RA:
            return s
    return None


def generated(kind: str, seed: int) -> tuple[World, np.ndarray, Any]:
    """A random world of Turtlebot size (a few metres, obstacles of tens of centimetres)."""
    rng = np.random.default_rng([seed, 7 if kind == "convex" else 8])
    for _ in range(50):
        if kind == "convex":
            d = rng.normal(size=2)
            start = 3.0 * d / np.linalg.norm(d)
            world = random_convex_world_2d(
                rng,
                n_obstacles=5,
                extent=3.5,
                size=(0.15, 0.5),
                min_separation=0.7,
                target_clearance=1.0,
                blocking=start,
                n_blocking=2,
            )
            obs = ReshapedMapPerception(nc.reshaped_world(world, ALPHA)).observe(start)
            if not (obs.d > RA + GAMMA + 0.1 and obs.seg_d < RA):
                continue
        else:
            world = random_nonconvex_world_2d(
                rng, ALPHA, RA, n_obstacles=4, extent=3.0, size=(0.3, 0.7), target_clearance=1.0
            )
            found = blocked_start(world, rng)
            if found is None:
                continue
            start = found
        try:
            return world, start, turtlebot_params(world, start)
        except ParameterError:
            continue
    raise AssertionError(f"no admissible {kind} world for seed {seed}")


def assert_turtlebot_run(run: RunResult, avoided: bool = True) -> None:
    arc = run.arc
    assert run.status == "reached", (run.status, run.start)
    assert run.min_clearance > 0.0  # the body never touches an obstacle
    if avoided:
        assert len(arc.jumps) >= 1  # the straight path was blocked: it avoided something
    assert arc.x.shape[1] == 2 and arc.heading is not None and arc.heading.shape == arc.t.shape
    assert np.all(np.abs(arc.heading) <= math.pi)
    assert np.all(arc.u[:, 0] >= 0.0) and np.all(arc.u[:, 0] <= BURGER.max_speed + 1e-12)
    assert np.all(np.abs(arc.u[:, 1]) <= BURGER.max_turn_rate + 1e-12)
    # the path is the unicycle's: consecutive samples move along the heading
    step = np.diff(arc.x, axis=0)
    length = np.linalg.norm(step, axis=1)
    moving = length > 1e-4
    along = step[moving, 0] * np.cos(arc.heading[:-1][moving]) + step[moving, 1] * np.sin(
        arc.heading[:-1][moving]
    )
    assert np.all(along > 0.9 * length[moving])


@pytest.mark.parametrize("kind", ["convex", "nonconvex"])
def test_turtlebot_reaches_the_target_in_generated_worlds(kind: str) -> None:
    """≥ 20 worlds in all (12 per kind), half with each time model, random headings."""
    avoided = 0
    for seed in range(N_WORLDS):
        world, start, params = generated(kind, seed)
        heading = float(np.random.default_rng(seed).uniform(-math.pi, math.pi))
        run = run_unicycle_start(
            FAMILY,
            world,
            params,
            start,
            heading=heading,
            unicycle=BURGER,
            t_max=150.0,
            control_rate=5.0 if seed % 2 else None,
        )
        assert_turtlebot_run(run, avoided=False)  # a turn at the start may clear the path
        avoided += len(run.arc.jumps) >= 2  # landed and left again
    assert avoided >= 0.75 * N_WORLDS


def test_fig4_20_kinematic_scenario() -> None:
    sc = load_scenario("fig4-20-kinematic")
    assert sc.model == "unicycle" and sc.unicycle == BURGER and sc.heading == 0.0
    assert sc.sensing.type == "lidar" and sc.sensing.range == 1.0
    assert sc.simulation.control_rate == 5.0
    result = run_scenario(sc)
    assert result.all_ok
    (run,) = result.runs
    assert_turtlebot_run(run)
    modes = {int(m) for m in run.arc.m}
    assert modes == {0, 1}  # moved to the target, avoided clockwise, moved to the target


def test_cli_runs_fig4_20_kinematic(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["run", "fig4-20-kinematic", "--json", "--out", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["all_reached"] and not out["any_collision"]
    assert any(p.suffix == ".png" for p in tmp_path.iterdir())


# -- scenario files ------------------------------------------------------------------------------

BASE: dict[str, Any] = {
    "robot": {"radius": R, "start": [-2.5, 0.1], "model": "unicycle", "heading_deg": 90.0},
    "obstacles": [{"disk": {"center": [-1.2, 0.0], "radius": 0.3}}],
    "controller": {
        "type": "hybrid_nonconvex_2d",
        "safety_margin": RS,
        "alpha": ALPHA,
        "gamma": GAMMA,
        "gamma_s": GAMMA_S,
        "kappa_s": 1.0,
        "kappa_r": 1.0,
        "epsilon": 0.1,
    },
    "simulation": {"t_max": 80.0},
}


def doc(**changes: Any) -> str:
    d = json.loads(json.dumps(BASE))
    for path, value in changes.items():
        section, key = path.split("__")
        if value is None:
            d[section].pop(key, None)
        else:
            d[section][key] = value
    return yaml.safe_dump(d)


def test_unicycle_keys_parse_with_burger_defaults() -> None:
    sc = parse_scenario(doc())
    assert sc.unicycle == BURGER and sc.max_speed == 0.15
    assert sc.heading == pytest.approx(math.pi / 2)
    sc = parse_scenario(
        doc(robot__kappa_nu=0.5, robot__kappa_omega=2.0, robot__n=2, robot__max_turn_rate=1.5)
    )
    assert sc.unicycle == UnicycleParams(0.15, 1.5, 0.5, 2.0, 2)


@pytest.mark.parametrize("rate", [None, 10.0])
def test_unicycle_scenario_runs_in_both_time_models(rate: float | None) -> None:
    sc = parse_scenario(doc(simulation__control_rate=rate))
    (run,) = run_scenario(sc).runs
    assert_turtlebot_run(run)
    assert run.arc.heading is not None
    assert run.arc.heading[0] == pytest.approx(math.pi / 2)
    assert run.start == (-2.5, 0.1)


def test_unicycle_with_chapter_3() -> None:
    text = doc(
        controller__type="hybrid_convex_2d",
        controller__alpha=None,
        controller__gamma=None,
        controller__gamma_s=None,
        controller__kappa_s=None,
        controller__kappa_r=None,
        controller__epsilon=None,
    )
    d = yaml.safe_load(text)
    d["controller"].update({"gamma": 0.6, "gamma_s": 0.45, "gamma_a": 0.2, "kappa": 0.5})
    d["obstacles"] = [{"disk": {"center": [-2.0, 0.0], "radius": 0.4}}]
    d["robot"]["start"] = [-4.0, 0.1]
    (run,) = run_scenario(parse_scenario(yaml.safe_dump(d))).runs
    assert run.status == "reached" and run.min_clearance > 0.0 and len(run.arc.jumps) >= 1


@pytest.mark.parametrize(
    ("changes", "key", "fragment"),
    [
        ({"controller__type": "apf"}, "robot.model", "hybrid_nonconvex_2d"),
        ({"robot__model": "single_integrator"}, "robot.heading_deg", "unicycle only"),
        ({"robot__kappa_omega": 0.0}, "robot.kappa_omega", "greater than 0"),
        ({"robot__n": 0}, "robot.n", "at least 1"),
        ({"simulation__control_rate": 3.8}, "simulation.control_rate", "approach gate"),
    ],
)
def test_unicycle_refusals(changes: dict[str, Any], key: str, fragment: str) -> None:
    text = doc(**changes)
    if changes.get("controller__type") == "apf":
        d = yaml.safe_load(text)
        d["controller"] = {"type": "apf"}
        text = yaml.safe_dump(d)
    with pytest.raises(ScenarioError) as e:
        parse_scenario(text)
    assert e.value.key == key, str(e.value)
    assert fragment in e.value.rule, str(e.value)


def ch3_disk_start(rho0: float, heading_deg: float, rate: float | None) -> str:
    """Chapter 3 (γ 0.3, γs 0.2, γa 0.1, κ 1, rs 0.03) from the map, the Burger starting
    ``rho0`` outside D_ra of a disk between it and the target, at ``heading_deg``."""
    start = [-1.0 - 0.3 - RA - rho0, 0.0]
    d: dict[str, Any] = {
        "robot": {"radius": R, "start": start, "model": "unicycle", "heading_deg": heading_deg},
        "obstacles": [{"disk": {"center": [-1.0, 0.0], "radius": 0.3}}],
        "controller": {
            "type": "hybrid_convex_2d",
            "safety_margin": RS,
            "gamma": 0.3,
            "gamma_s": 0.2,
            "gamma_a": 0.1,
            "kappa": 1.0,
        },
        "simulation": {"t_max": 60.0, "control_rate": rate},
    }
    if rate is None:
        del d["simulation"]["control_rate"]
    return yaml.safe_dump(d)


@pytest.mark.parametrize("rate", [5.0, None])
@pytest.mark.parametrize(("rho0", "heading_deg"), [(0.001, 0.0), (0.02, -45.0), (0.05, -45.0)])
def test_chapter_3_start_in_the_band_facing_an_obstacle(
    rate: float | None, rho0: float, heading_deg: float
) -> None:
    """Accepted by the loader (the landing rule γs + rs > D holds); without the approach
    gate each of these collided (ϱ down to −31 mm); with it ϱ ≥ −1 mm and it arrives."""
    (run,) = run_scenario(parse_scenario(ch3_disk_start(rho0, heading_deg, rate))).runs
    assert run.status == "reached"
    assert run.min_clearance >= RS - 1e-3, run.min_clearance


def test_chapter_3_unicycle_needs_the_gate_rate() -> None:
    """The gate holds ν for one period: at most T_h/2 (4 Hz), as in chapter 4."""
    with pytest.raises(ScenarioError) as e:
        parse_scenario(ch3_disk_start(0.1, 0.0, 3.8))
    assert e.value.key == "simulation.control_rate", str(e.value)
    assert "approach gate" in e.value.rule, str(e.value)
    parse_scenario(ch3_disk_start(0.1, 0.0, 4.0))
