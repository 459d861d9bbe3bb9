"""Scenarios and generated worlds in the physics simulation, with the real unicycle
controller (control/unicycle.py) in the loop."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import shapely

from hybridnav.errors import HybridnavError, ParameterError
from hybridnav.scenario import load_scenario, parse_scenario
from hybridnav.sensors.lidar2d import Lidar2D

pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")

from hybridnav.sim.run import PhysicsConfig
from hybridnav.sim.runner import (
    check_runnable,
    physics_config,
    run_in_world,
    run_physics_scenario,
    run_physics_start,
)

LIDAR = Lidar2D(range=1.0, resolution_deg=1.0, noise_std=0.01)
"""§4.7.1: 1 m, 1°, σ = 0.01 m (5 Hz: PhysicsConfig's default scan rate)."""


def test_fig4_20_reaches_the_target_without_contact() -> None:
    scenario = load_scenario("fig4-20")
    assert scenario.model == "unicycle" and scenario.sensing.type == "lidar"
    cfg = physics_config(scenario)
    assert cfg.scan_rate == 5.0 and cfg.timestep == 0.005
    result = run_physics_scenario(scenario)
    (run,) = result.runs
    assert run.status == "reached", run
    assert run.contacts == 0 and run.contact_steps == 0
    assert run.min_clearance > 0.0
    assert result.all_ok
    # it went through obstacle avoidance, and the ring was wedged in the pocket
    modes = [r.mode for r in run.records]
    assert 1 in modes and modes[-1] == 0
    assert any(r.mode != 0 and r.obs.n_closest >= 2 for r in run.records)
    # the robot's body was inside the U's convex hull without a contact: the pocket is
    # open in the physics model (a mesh collides through its hull; the U is cut into
    # convex prisms)
    hull = scenario.world.obstacles[0].to_shapely().convex_hull
    assert any(
        hull.contains(shapely.Point(r.pose[:2]).buffer(scenario.radius)) for r in run.records
    )
    # the controller's parameters are those of the file (rs = 0.03, α = 0.3)
    assert math.isclose(run.params.rs, 0.03) and math.isclose(run.params.alpha, 0.3)
    assert run.to_json_dict()["contacts"] == 0


def test_fig4_20_holds_for_other_noise_and_headings() -> None:
    """Not a lucky draw: other noise streams and start headings also arrive, no contact
    (measured over 12 seeds × 3 headings: min clearance 0.044–0.062 m)."""
    from dataclasses import replace

    scenario = load_scenario("fig4-20")
    for seed, heading in [(1, 1.5), (2, -2.5), (3, 0.0), (4, 2.8), (5, -1.0)]:
        sc = replace(scenario, sensing=replace(scenario.sensing, seed=seed), heading=heading)
        run = run_physics_start(sc, 0, keep_records=False)
        assert run.ok and run.min_clearance > 0.02, (seed, heading, run)
        assert run.jumps >= 2


@pytest.mark.parametrize("kind", ["convex", "nonconvex"])
def test_generated_worlds_reached_without_contact(kind: str, sim_worlds: Any) -> None:
    """12 convex and 12 non-convex Turtlebot-sized worlds (24 ≥ 20), random headings."""
    gen = sim_worlds.convex_world if kind == "convex" else sim_worlds.nonconvex_world
    cfg = PhysicsConfig(t_max=120.0)
    outcomes = []
    for seed in range(12):
        world, rng = gen(seed)
        assert len(world.obstacles) >= 2
        if kind == "nonconvex":
            assert any(not o.is_convex for o in world.obstacles)
        start, heading = sim_worlds.start_for(world, rng)
        run = run_in_world(
            world,
            start,
            heading,
            controller_type="hybrid_nonconvex_2d",
            overrides=sim_worlds.OVERRIDES,
            safety_margin=sim_worlds.RS,
            lidar=LIDAR,
            rng=np.random.default_rng([0, seed]),
            config=cfg,
            keep_records=False,
        )
        outcomes.append((seed, run.status, run.contacts, run.min_clearance, run.jumps))
    bad = [o for o in outcomes if o[1] != "reached" or o[2] != 0]
    assert not bad, bad
    # most runs had to go round an obstacle
    assert sum(1 for o in outcomes if o[4] > 0) >= 6, outcomes


def test_scenarios_the_simulation_cannot_run_are_refused() -> None:
    point = load_scenario("fig4-19")
    with pytest.raises(HybridnavError, match="unicycle"):
        check_runnable(point)
    text = (
        "robot: {radius: 0.105, start: [-1.0, 0.1], model: unicycle}\n"
        "obstacles:\n  - disk: {center: [-0.5, 0.0], radius: 0.1}\n"
        "controller: {type: hybrid_nonconvex_2d, safety_margin: 0.03, alpha: 0.3,\n"
        "             gamma: 0.14, gamma_s: 0.09, kappa_r: 0.15}\n"
        "sensing: {type: map}\n"
    )
    with pytest.raises(HybridnavError, match="lidar"):
        check_runnable(parse_scenario(text, "inline"))


def test_parameters_are_checked_as_for_hybridnav_run(sim_worlds: Any) -> None:
    world, rng = sim_worlds.convex_world(0)
    start, heading = sim_worlds.start_for(world, rng)
    with pytest.raises(ParameterError, match="gamma_s"):
        run_in_world(
            world,
            start,
            heading,
            controller_type="hybrid_nonconvex_2d",
            overrides={**sim_worlds.OVERRIDES, "gamma_s": 0.02, "kappa_r": 1.0},
            safety_margin=sim_worlds.RS,
            lidar=LIDAR,
            rng=np.random.default_rng(0),
        )
