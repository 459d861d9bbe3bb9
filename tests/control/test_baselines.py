"""The SPEC §4 baselines as single-mode controllers: their known behaviours."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from hybridnav.control.baselines import (
    BaselineParams,
    BaselineState,
    MapQueries,
    solver_config,
)
from hybridnav.control.baselines.apf import ArtificialPotentialField
from hybridnav.control.baselines.navigation_function import NavigationFunction
from hybridnav.control.baselines.separating_hyperplane import (
    SeparatingHyperplane,
    project_origin,
)
from hybridnav.errors import ParameterError
from hybridnav.geometry import Box, Disk, Workspace
from hybridnav.runner import RunResult, run_start
from hybridnav.world import World

PARAMS = BaselineParams(r=0.2)

# a U-shaped trap (three convex boxes) open away from the target
U_TRAP = World(
    (
        Box((-1.5, 1.5), (1.5, 1.8)),
        Box((-1.8, 1.85), (-1.5, 3.5)),
        Box((1.5, 1.85), (1.8, 3.5)),
    )
)
OPEN = World((Disk((2.0, 2.0), 0.5),))
FLAT_WALL = World((Box((-5.0, 1.0), (5.0, 1.2)),))
# a sphere world (disk workspace B(0, 3)) where κ = 1 has a spurious minimum near (0.13, 1.97)
SPHERES = World((Disk((-1.21, 0.55), 0.31), Disk((1.16, 0.43), 0.27)))
SPHERES_WS = ((0.0, 0.0), 3.0)


def run(world: World, controller: object, start: tuple[float, float], t_max: float) -> RunResult:
    return run_start(
        world,
        PARAMS,
        start,
        controller=controller,
        perception=MapQueries(world),
        config=solver_config(t_max, 0.02, max_displacement=0.05),
    )


def stalled(res: RunResult, speed_tol: float = 1e-3, far: float = 0.5) -> bool:
    """A stall: the run ends with status ``stalled``, and the arc agrees (speed ≈ 0 at the
    end while far from the target)."""
    return (
        res.status == "stalled"
        and float(np.linalg.norm(res.arc.u[-1])) < speed_tol
        and float(np.linalg.norm(res.arc.x[-1])) > far
    )


# -- interface ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "ctrl",
    [
        ArtificialPotentialField(1.0, 0.5, 1.0, 0.3),
        NavigationFunction(2.0, 1.0, SPHERES, 0.25, SPHERES_WS),
        SeparatingHyperplane(1.0, 2.0, 0.2),
    ],
)
def test_single_mode_interface(ctrl: object) -> None:
    c = ctrl
    x = np.array([0.5, 2.4])
    perception = MapQueries(SPHERES)
    obs = perception.observe(x)
    q = c.initial_state(x)  # type: ignore[attr-defined]
    assert q == BaselineState()
    assert c.mode(q) == 0  # type: ignore[attr-defined]
    assert c.in_flow_set(x, q, obs) and not c.in_jump_set(x, q, obs)  # type: ignore[attr-defined]
    assert c.jump(x, q, obs) == q  # type: ignore[attr-defined]
    u, q2 = c.step(x, q, perception)  # type: ignore[attr-defined]
    assert q2 == q and u == c.flow(x, q, obs)  # type: ignore[attr-defined]
    assert all(np.isfinite(u))


def test_map_queries_every_obstacle_and_workspace() -> None:
    w = World(
        (Disk((3.0, 0.0), 1.0), Box((-1.0, 2.0), (1.0, 3.0))), Workspace(Box((-5, -5), (5, 5)))
    )
    obs = MapQueries(w).observe(np.array([0.0, 0.0]))
    np.testing.assert_allclose(obs.d, [2.0, 2.0, 5.0])
    np.testing.assert_allclose(obs.px[:2], [2.0, 0.0])
    np.testing.assert_allclose(obs.py[:2], [0.0, 2.0])
    assert obs.d[2] == pytest.approx(np.hypot(obs.px[2], obs.py[2]))


# -- artificial potential field -------------------------------------------------------------


def test_apf_flow_is_minus_gradient_of_potential() -> None:
    apf = ArtificialPotentialField(1.0, 0.5, 1.0, 0.3)
    perception = MapQueries(U_TRAP)
    x = np.array([0.4, 2.6])
    u = apf.flow(x, apf.initial_state(x), perception.observe(x))
    e = 1e-6
    fd = [
        -(
            apf.potential(x + e * v, perception.observe(x + e * v))
            - apf.potential(x - e * v, perception.observe(x - e * v))
        )
        / (2 * e)
        for v in np.eye(2)
    ]
    np.testing.assert_allclose(u, fd, rtol=1e-5, atol=1e-8)


def test_apf_reaches_target_in_open_world() -> None:
    res = run(OPEN, ArtificialPotentialField(1.0, 0.5, 1.0, 0.3), (4.0, 3.0), 60.0)
    assert res.status == "reached"
    assert res.min_clearance > 0.0


@pytest.mark.parametrize("start", [(0.3, 3.0), (-0.4, 2.6), (1.0, 3.2)])
def test_apf_stalls_in_u_trap(start: tuple[float, float]) -> None:
    res = run(U_TRAP, ArtificialPotentialField(1.0, 0.5, 1.0, 0.3), start, 60.0)
    assert stalled(res), (res.status, res.arc.x[-1], res.arc.u[-1])
    assert res.min_clearance > 0.0
    # stuck inside the U, above its bottom
    x1, x2 = res.arc.x[-1]
    assert -1.5 < x1 < 1.5 and 1.8 < x2 < 3.5


# -- navigation function --------------------------------------------------------------------


def test_nf_gradient_matches_finite_differences() -> None:
    nf = NavigationFunction(3.0, 1.0, SPHERES, 0.25, SPHERES_WS)
    for x in (np.array([0.7, 1.3]), np.array([-0.2, -2.1]), np.array([2.0, 0.9])):
        e = 1e-6
        fd = [(nf.phi(x + e * v) - nf.phi(x - e * v)) / (2 * e) for v in np.eye(2)]
        np.testing.assert_allclose(nf.gradient(x), fd, rtol=1e-5, atol=1e-10)
    assert nf.phi(np.zeros(2)) == 0.0


@pytest.mark.parametrize("start", [(0.3, 2.3), (-0.5, 2.5), (0.0, -2.0)])
def test_nf_converges_for_large_kappa(start: tuple[float, float]) -> None:
    # κ = 10 makes φ very flat away from the target: the gain compensates
    nf = NavigationFunction(10.0, 1e4, SPHERES, 0.25, SPHERES_WS)
    res = run(SPHERES, nf, start, 100.0)
    assert res.status == "reached"
    assert res.min_clearance > 0.0


@pytest.mark.parametrize("start", [(0.3, 2.3), (-0.5, 2.5)])
def test_nf_stuck_at_local_minimum_for_small_kappa(start: tuple[float, float]) -> None:
    nf = NavigationFunction(1.0, 100.0, SPHERES, 0.25, SPHERES_WS)
    res = run(SPHERES, nf, start, 100.0)
    assert stalled(res)
    np.testing.assert_allclose(res.arc.x[-1], [0.126, 1.973], atol=0.01)


def test_nf_refuses_non_sphere_worlds() -> None:
    with pytest.raises(ParameterError) as e:
        NavigationFunction(2.0, 1.0, U_TRAP)
    assert e.value.key == "obstacles[0]"
    with pytest.raises(ParameterError):
        NavigationFunction(2.0, 1.0, World((), Workspace(Box((-3, -3), (3, 3)))))
    with pytest.raises(ParameterError):  # dilated disks overlap
        NavigationFunction(2.0, 1.0, World((Disk((2, 0), 0.5), Disk((3.1, 0), 0.5))), ra=0.1)
    with pytest.raises(ParameterError):  # obstacle outside the disk workspace
        NavigationFunction(2.0, 1.0, SPHERES, 0.25, ((0.0, 0.0), 1.5))


# -- separating hyperplanes -----------------------------------------------------------------


def _slsqp_projection(
    x: np.ndarray, radius: float, lines: list[tuple[float, float, float]]
) -> np.ndarray:
    cons = [{"type": "ineq", "fun": lambda q: radius**2 - float((q - x) @ (q - x))}]
    cons += [
        {"type": "ineq", "fun": lambda q, a=a: a[0] * q[0] + a[1] * q[1] - a[2]} for a in lines
    ]
    sol = minimize(
        lambda q: float(q @ q),
        x,
        constraints=cons,
        method="SLSQP",
        options={"ftol": 1e-14, "maxiter": 500},
    )
    return np.asarray(sol.x)


@settings(max_examples=60, deadline=None)
@given(
    x=st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
    radius=st.floats(0.1, 2.0),
    angles=st.lists(st.floats(0, 2 * np.pi), max_size=4),
    offsets=st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4),
)
def test_projection_matches_slsqp(
    x: tuple[float, float], radius: float, angles: list[float], offsets: list[float]
) -> None:
    xv = np.array(x)
    # half-planes n·q ≥ n·x − offset: x is always feasible, like LF(x)
    lines = [
        (np.cos(a), np.sin(a), np.cos(a) * x[0] + np.sin(a) * x[1] - o)
        for a, o in zip(angles, offsets, strict=False)
    ]
    p = np.array(project_origin(x[0], x[1], radius, lines))
    assert np.linalg.norm(p - xv) <= radius + 1e-7
    for a1, a2, b in lines:
        assert a1 * p[0] + a2 * p[1] >= b - 1e-7
    ref = _slsqp_projection(xv, radius, lines)
    assert np.linalg.norm(p) <= np.linalg.norm(ref) + 1e-6


def _assert_norm_monotone(res: RunResult) -> None:
    n = np.linalg.norm(res.arc.x, axis=1)
    assert np.max(np.diff(n)) <= 1e-9


def test_sh_reaches_target_in_open_world_and_decreases_norm() -> None:
    res = run(OPEN, SeparatingHyperplane(1.0, 2.0, 0.2), (4.0, 3.0), 60.0)
    assert res.status == "reached"
    assert res.min_clearance > 0.0
    _assert_norm_monotone(res)


@pytest.mark.parametrize("start", [(1.0, 4.0), (-2.5, 3.0), (0.0, 2.0)])
def test_sh_stalls_in_front_of_long_flat_wall(start: tuple[float, float]) -> None:
    res = run(FLAT_WALL, SeparatingHyperplane(1.0, 2.0, 0.2), start, 60.0)
    assert res.status != "collision"
    assert stalled(res)
    _assert_norm_monotone(res)
    # stuck against the wall at its point nearest the target
    np.testing.assert_allclose(res.arc.x[-1], [0.0, 1.4], atol=1e-3)


def test_sh_refuses_range_below_radius() -> None:
    with pytest.raises(ParameterError):
        SeparatingHyperplane(1.0, 0.1, 0.2)


# -- the hybrid controller where the baselines stall ------------------------------------------


def _hybrid_run(world: World, start: tuple[float, float], t_max: float) -> RunResult:
    """The chapter-3 hybrid controller (map-based, registry defaults, r = 0.2)."""
    from hybridnav.control.registry import family
    from hybridnav.runner import run_family_start

    fam = family("hybrid_convex_2d")
    params = fam.params_for_start(world, PARAMS.r, None, fam.overrides_for({}, "map"), start)
    return run_family_start(fam, world, params, start, t_max=t_max, dt=0.01)


@pytest.mark.parametrize(
    ("world", "start"),
    [
        # where the separating hyperplanes stall against the flat wall
        (FLAT_WALL, (1.0, 4.0)),
        (FLAT_WALL, (-2.5, 3.0)),
        (FLAT_WALL, (0.0, 2.0)),
        # where the navigation function with a small κ stalls at its spurious minimum
        # (the hybrid controller needs no outer boundary: the plane outside the disks)
        (SPHERES, (0.3, 2.3)),
        (SPHERES, (-0.5, 2.5)),
    ],
)
def test_hybrid_reaches_the_target_where_a_baseline_stalls(
    world: World, start: tuple[float, float]
) -> None:
    res = _hybrid_run(world, start, 100.0)
    assert res.status == "reached", (res.status, res.arc.x[-1])
    assert not res.collided and res.min_clearance > 0.0


def test_hybrid_refuses_the_touching_u_trap_of_the_apf_test() -> None:
    # the U_TRAP's three boxes are 0.05 m apart: not a chapter-3 world (Assumption 3.1);
    # the chapter-3 U of Fig. 1.1 (separated bars) is in tests/test_reproduce/comparison.py
    from hybridnav.control.registry import family

    fam = family("hybrid_convex_2d")
    with pytest.raises(ParameterError):
        fam.params_for_start(U_TRAP, PARAMS.r, None, fam.overrides_for({}, "map"), (0.3, 3.0))
