"""The compiled episode (hybridnav.hybrid.compiled) against the Python reference solver.

Same statuses, termination causes, step and jump counts, discrete states at every jump,
jump times within the event tolerance and arcs within 1e-9, on every shipped scenario
the compiled engine takes (chapters 3 and 4 from a map) and on generated chapter-3
worlds.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybridnav.assembly import assemble
from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.convex2d import FAMILY, params_for_start
from hybridnav.hybrid.compiled import ENGINE_ENV
from hybridnav.perception.map2d import MapPerception
from hybridnav.runner import RunResult, run_family_start, run_scenario
from hybridnav.scenario import list_scenarios, load_scenario

SHIPPED = [name for name, _ in list_scenarios()]


def _compiled_names() -> list[str]:
    return [n for n in SHIPPED if assemble(load_scenario(n), 0).compiled is not None]


def assert_same_run(ref: RunResult, com: RunResult, event_tolerance: float) -> None:
    assert (com.status, com.termination) == (ref.status, ref.termination)
    assert (com.steps, com.jumps, com.neither_events) == (ref.steps, ref.jumps, ref.neither_events)
    assert len(com.arc.t) == len(ref.arc.t)
    for a, b in zip(ref.arc.jumps, com.arc.jumps, strict=True):
        assert (a.index, a.j, a.q_before, a.q_after) == (b.index, b.j, b.q_before, b.q_after)
        assert abs(a.t - b.t) <= max(event_tolerance, 1e-9)
    np.testing.assert_allclose(com.arc.x, ref.arc.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(com.arc.u, ref.arc.u, rtol=0, atol=1e-9)
    np.testing.assert_allclose(com.arc.clearance, ref.arc.clearance, rtol=0, atol=1e-9)
    assert com.arc.m.tolist() == ref.arc.m.tolist()
    assert com.arc.q == ref.arc.q


def test_some_shipped_scenarios_run_compiled() -> None:
    """The comparison below is not vacuous: map-based chapter-3 scenarios take the
    compiled engine, LiDAR ones do not."""
    names = _compiled_names()
    assert {"fig3-7", "fig1-1-hybrid", "fig4-16-map", "u-trap"} <= set(names), names
    assert "fig3-6" not in names and "fig4-16" not in names  # from a LiDAR


@pytest.mark.parametrize("name", ["fig3-7", "fig1-3-hybrid", "fig4-16-map", "u-trap"])
def test_shipped_scenario_compiled_equals_reference(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    sc = load_scenario(name)
    monkeypatch.setenv(ENGINE_ENV, "python")
    ref = run_scenario(sc)
    monkeypatch.setenv(ENGINE_ENV, "compiled")
    assert assemble(sc, 0).compiled is not None, f"{name} has no compiled law"
    com = run_scenario(sc)
    tol = assemble(sc, 0).solver.event_tolerance
    for a, b in zip(ref.runs, com.runs, strict=True):
        assert_same_run(a, b, tol)


@pytest.mark.slow
def test_every_compiled_shipped_scenario_equals_reference(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Every shipped scenario the compiled engine takes (the first start of each)."""
    for name in _compiled_names():
        sc = load_scenario(name)
        setup = assemble(sc, 0)
        monkeypatch.setenv(ENGINE_ENV, "python")
        ref = run_family_start(
            setup.family, sc.world, setup.params, setup.start, t_max=sc.simulation.t_max,
            dt=sc.simulation.dt, goal_tolerance=sc.simulation.goal_tolerance,
            max_speed=sc.max_speed,
        )
        monkeypatch.setenv(ENGINE_ENV, "compiled")
        com = run_scenario(sc).runs[0]
        assert_same_run(ref, com, setup.solver.event_tolerance)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1))
def test_generated_worlds_compiled_equals_reference(seed: int) -> None:
    """Random convex worlds with the obstacles across the straight path: avoidance,
    jumps and arrival, compiled and reference alike."""
    from hybridnav.hybrid.compiled import simulate_compiled
    from hybridnav.runner import simulate_run

    rng = np.random.default_rng(seed)
    start = rng.uniform(-8.0, 8.0, 2)
    start *= 8.0 / max(float(np.linalg.norm(start)), 1e-9)
    world = random_convex_world_2d(rng, 5, 9.0, blocking=start, n_blocking=2)
    if world.scene.clearance(*start) < 0.6:
        start = random_free_points(rng, world, 1, 9.0, 0.6)[0]
    params = params_for_start(world, 0.2, None, {}, start)
    ref = run_family_start(FAMILY, world, params, start, t_max=200.0, dt=0.05)
    from hybridnav.closed_loop import ClosedLoop
    from hybridnav.control._convex2d_law import compiled_law
    from hybridnav.robots import SingleIntegrator

    ctrl = FAMILY.make_controller(params)
    perception = MapPerception(world)
    law = compiled_law(params, world, perception)
    assert law is not None
    cfg = FAMILY.solver_config(params, 200.0, 0.05).for_run(goal_tolerance=0.05)
    x0 = np.asarray(start, dtype=float)
    com = simulate_run(
        ClosedLoop(ctrl, perception, SingleIntegrator()), world, params, x0,
        ctrl.initial_state(x0), cfg, goal_tolerance=0.05, compiled=law,
    )
    assert_same_run(ref, com, cfg.event_tolerance)
    # the chunked driver: a tiny chunk gives the same arc as one call
    small = simulate_compiled(
        law, x0, ctrl.initial_state(x0), cfg, goal_tolerance=0.05, radius=params.r,
        max_speed=None, chunk_rows=17,
    )
    assert small.status == com.status and small.steps == com.steps
    np.testing.assert_array_equal(small.arc.x, com.arc.x)
    assert [(e.index, e.t, e.q_after) for e in small.arc.jumps] == [
        (e.index, e.t, e.q_after) for e in com.arc.jumps
    ]
    assert small.arc.q == com.arc.q
