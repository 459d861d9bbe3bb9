"""The chapter-5 guarantees as properties on generated 3D worlds, map-based.

Theorem 5.1 (safety, convergence, finitely many jumps) and Lemma D.1 (each avoidance
phase stays in the plane P(h, a) and in the γ-band of one obstacle, and ends in ER^h) on
mixed worlds of polytopes, boxes, spheres and ellipsoids; Theorem 5.2 (iv) (‖x‖ never
increases) for the sphere variant on sphere worlds; and a sphere world where the general
law's ‖x‖ does rebound, so that (iv) is a property of the variant only.

Each seed draws a world satisfying Assumption 5.1 by construction, with obstacles put on
the straight path from a far start to the target (so runs must avoid them), a robot
radius and γ; every other parameter is derived by ``params_for_start``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from hybridnav.campaign.worlds3d import (
    random_convex_world_3d,
    random_free_points_3d,
    random_sphere_world_3d,
)
from hybridnav.control.convex3d import Convex3DParams, HybridConvex3D
from hybridnav.control.registry import family
from hybridnav.geometry import Sphere
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.runner import RunResult, run_family_start
from hybridnav.world import World

N_WORLDS = 200
N_SPHERE_WORLDS = 100
EXTENT = 6.0
T_MAX = 200.0
DT = 0.05
CLEARANCE_TOL = 1e-5
"""min clearance ≥ rs − CLEARANCE_TOL: the landing margin τ (1e-6·(ra + γ)) plus
integration error (SPEC §0: a tangent exit leaves exactly rs)."""
PLANE_TOL = 1e-9
"""|aᵀx| ≤ PLANE_TOL·(1 + ‖x‖) in avoidance: u ∈ P(h, a) exactly, so only rounding."""
BAND_TOL = 1e-6
"""ϱ ∈ [−BAND_TOL, γ + BAND_TOL] in avoidance (Lemma D.1, claim 1)."""
LEVEL_TOL = 0.1
"""|ϱ − ϱ*| may grow by at most LEVEL_TOL·δ² in a step of length δ (+1e-12): RK4's local
error where Π(x, O) moves from one face or edge of a polytope or box to the next (the
field is only Lipschitz there, so RK4 is second order; seen: ≤ 0.05·δ²)."""
NORM_TOL = 1e-9
"""‖x‖ may grow by at most NORM_TOL·(1 + ‖x‖) per step for the sphere variant."""


def draw_convex(seed: int) -> tuple[World, float, float, np.ndarray]:
    """A mixed world, r, γ and a start in W_ra.

    Starts: far out behind the blocking obstacles; for every 10th seed anywhere in W_ra;
    for every 7th seed inside the landing layer J_0 of obstacle 1 (the hit point is then
    the start itself, at any depth ϱ(h) ∈ (0, γs)).
    """
    rng = np.random.default_rng(seed)
    r = float(rng.choice([0.0, 0.1, 0.2, 0.3]))
    rs = 0.1
    gamma = float(rng.uniform(0.2, 0.5))
    sep = 2.0 * (r + rs + gamma) + 0.3
    aim = _far_point(rng)
    world = random_convex_world_3d(
        rng,
        n_obstacles=int(rng.integers(3, 10)),
        extent=EXTENT,
        size=(0.4, 1.8),
        min_separation=sep,
        target_clearance=r + rs + gamma + 0.3,
        blocking=aim,
        n_blocking=int(rng.integers(2, 4)),
        workspace="box" if seed % 3 == 0 else None,
    )
    start = aim if world.clearance(aim) >= r + rs + 1e-3 else None
    if seed % 7 == 3:
        start = _in_landing_layer(world, rng, r + rs, 0.5 * gamma)
    if start is None or seed % 10 == 0:
        start = random_free_points_3d(rng, world, 1, EXTENT * 0.95, r + rs)[0]
    return world, r, gamma, start


def _in_landing_layer(
    world: World, rng: np.random.Generator, ra: float, gamma_s: float
) -> np.ndarray | None:
    """A point behind obstacle 1 on the ray from the target through its centre, at
    ϱ ∈ (0, γs): Ls(x, 0) passes through the obstacle, so x ∈ J_0."""
    o = world.obstacles[0]
    c = np.array(o.bounding_sphere[0])
    if not o.contains(c):
        return None
    u = c / np.linalg.norm(c)
    level = ra + gamma_s * rng.uniform(0.02, 0.98)
    lo, hi = 0.0, 10.0 * float(o.bounding_sphere[1]) + 10.0 * ra
    for _ in range(80):  # d(c + tu, O) is increasing in t once c + tu leaves O
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if o.distance(c + mid * u) < level else (lo, mid)
    x = c + hi * u
    return x if world.clearance(x) >= ra + 1e-9 else None


def draw_sphere(seed: int) -> tuple[World, float, float, np.ndarray]:
    """A sphere world (§5.5), bounded by a ball for every other seed."""
    rng = np.random.default_rng(10_000 + seed)
    r = float(rng.choice([0.0, 0.1, 0.2]))
    rs = 0.1
    gamma = float(rng.uniform(0.2, 0.5))
    sep = 2.0 * (r + rs + gamma) + 0.3
    aim = _far_point(rng) * 0.9
    world = random_sphere_world_3d(
        rng,
        n_obstacles=int(rng.integers(2, 8)),
        extent=EXTENT,
        size=(0.4, 1.8),
        min_separation=sep,
        target_clearance=r + rs + gamma + 0.3,
        blocking=aim,
        n_blocking=int(rng.integers(2, 4)),
        bounded=seed % 2 == 0,
    )
    start = aim if world.clearance(aim) >= r + rs + 1e-3 else None
    if seed % 7 == 3:
        start = _in_landing_layer(world, rng, r + rs, 0.5 * gamma)
    if start is None or seed % 10 == 0:
        start = random_free_points_3d(rng, world, 1, EXTENT * 0.55, r + rs)[0]
    return world, r, gamma, start


def _far_point(rng: np.random.Generator) -> np.ndarray:
    u = rng.normal(size=3)
    return EXTENT * rng.uniform(0.7, 0.85) * u / np.linalg.norm(u)


def run(
    name: str, world: World, r: float, gamma: float, start: np.ndarray, seed: int = 0
) -> RunResult:
    """One map-based run; odd seeds draw the gains, every fourth seed a smaller ε."""
    fam = family(name)
    overrides: dict[str, float] = {"gamma": gamma}
    rng = np.random.default_rng([seed, 1])
    if seed % 2:
        overrides["kappa_s"] = float(rng.uniform(0.2, 2.0))
        overrides["kappa_r"] = float(rng.uniform(0.2, 2.0))
    if seed % 4 == 1:
        overrides["epsilon"] = float(rng.uniform(0.05, 1.0)) * 0.25 * gamma  # ≤ γs/2
    params = fam.params_for_start(world, r, 0.1, overrides, start)
    return run_family_start(
        fam, world, params, start, t_max=T_MAX, dt=DT, perception=MapPerception3D(world)
    )


def avoidance_phases(res: RunResult) -> list[tuple[int, int]]:
    """(first row, last row) of every flow in m = 1 (rows between its two jumps)."""
    arc = res.arc
    out = []
    for i, e in enumerate(arc.jumps):
        if e.q_after.m != 1:
            continue
        first = e.index + 1
        last = arc.jumps[i + 1].index if i + 1 < len(arc.jumps) else len(arc) - 1
        out.append((first, last))
    return out


def check_common(res: RunResult, world: World, label: Any) -> Convex3DParams:
    """Theorem 5.1 / 5.2 (i)–(iii) and Lemma D.1 on one run."""
    p: Convex3DParams = res.params
    ctrl = HybridConvex3D(p)
    per = MapPerception3D(world)
    arc = res.arc
    # Theorem 5.1 (ii)–(iii): convergence, finitely many jumps
    assert res.status == "reached", (label, res.status, res.final_distance)
    assert res.jumps < 60, label
    assert res.neither_events == 0, label
    # Lemma 5.3 / Theorem 5.1 (i): W_ra forward invariant, on the true geometry
    assert res.min_clearance >= p.rs - CLEARANCE_TOL, (label, res.min_clearance)
    # modes alternate 0 → 1 → 0 …, each hit point in J_0, each exit in ER^h
    for i, e in enumerate(arc.jumps):
        assert e.q_after.m == (1 if i % 2 == 0 else 0), label
        obs = per.observe(e.x)
        if e.q_after.m == 1:
            assert ctrl.jump_set_0(e.x, obs), label
        else:
            assert ctrl.exit_with_progress(e.x, e.q_before.h, obs), (label, "exit")
    # Lemma D.1 (1): in avoidance, x ∈ N_γ(D_ra(O_i)) ∩ P(h, a), for one obstacle i
    for first, last in avoidance_phases(res):
        q = arc.q[first]
        a = np.array(q.a)
        xs = arc.x[first : last + 1]
        off_plane = np.abs(xs @ a)
        assert np.all(off_plane <= PLANE_TOL * (1.0 + np.linalg.norm(xs, axis=1))), label
        obs = [per.observe(x) for x in xs]
        assert len({o.k for o in obs}) == 1, label
        rho = np.array([o.d for o in obs]) - p.ra
        assert rho.min() >= -BAND_TOL and rho.max() <= p.gamma + BAND_TOL, (label, rho)
    return p


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(N_WORLDS))
def test_convex_worlds_reach_the_target_safely(seed: int) -> None:
    world, r, gamma, start = draw_convex(seed)
    res = run("hybrid_convex_3d", world, r, gamma, start, seed)
    p = check_common(res, world, seed)
    # (5.8): ϱ̇ = κr η ‖P(a)xπ‖²/‖xπ‖ with η > 0 below ϱ* = (γa + γs)/2 and < 0 above, so
    # |ϱ − ϱ*| never increases in avoidance (a flipped η would livelock)
    per = MapPerception3D(world)
    star = 0.5 * (p.gamma_a + p.gamma_s)
    for first, last in avoidance_phases(res):
        xs = res.arc.x[first : last + 1]
        rho = np.array([per.observe(x).d for x in xs]) - p.ra
        step2 = np.sum(np.diff(xs, axis=0) ** 2, axis=1)
        assert np.all(np.diff(np.abs(rho - star)) <= LEVEL_TOL * step2 + 1e-12), seed


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(N_SPHERE_WORLDS))
def test_sphere_worlds_never_increase_the_distance_to_the_target(seed: int) -> None:
    world, r, gamma, start = draw_sphere(seed)
    res = run("hybrid_sphere_3d", world, r, gamma, start, seed)
    check_common(res, world, seed)
    # Theorem 5.2 (iv): ‖x(t, j)‖ ≤ ‖x(t0, j0)‖ — over flows and jumps alike
    n = np.linalg.norm(res.arc.x, axis=1)
    assert np.all(np.diff(n) <= NORM_TOL * (1.0 + n[1:])), (seed, float(np.max(np.diff(n))))
    # (D.20): the robot keeps the level ϱ(h) of its hit point
    per = MapPerception3D(world)
    for first, last in avoidance_phases(res):
        d = np.array([per.observe(x).d for x in res.arc.x[first : last + 1]])
        assert np.ptp(d) <= BAND_TOL, seed


def test_the_generated_worlds_are_varied_and_satisfy_assumption_5_1() -> None:
    kinds: set[str] = set()
    for seed in range(30):
        world, r, gamma, start = draw_convex(seed)
        kinds.update(type(o).__name__ for o in world.obstacles)
        p = family("hybrid_convex_3d").params_for_start(world, r, 0.1, {"gamma": gamma}, start)
        assert world.r_bar > 2.0 * (p.ra + p.gamma)  # the bands are disjoint (Remark 5.3)
        assert len(world.obstacles) >= 2
    assert kinds == {"Sphere", "Ellipsoid", "Box3D", "Polytope"}
    for seed in range(10):
        world, *_ = draw_sphere(seed)
        assert all(isinstance(o, Sphere) for o in world.obstacles)


def test_blocking_obstacles_make_runs_avoid() -> None:
    """Most generated runs really meet an obstacle (or the properties prove little)."""
    avoided = 0
    for seed in range(1, 16):
        if seed % 5 == 0:
            continue
        res = run("hybrid_convex_3d", *draw_convex(seed))
        avoided += res.jumps > 0
    assert avoided >= 10


def test_the_general_law_does_not_promise_a_monotone_distance() -> None:
    """Behind a ball, deep in the landing layer, η = 1 pushes the robot radially out:
    HybridConvex3D's ‖x‖ rebounds; HybridSphere3D's never increases from the same start."""
    world = World((Sphere((-5.0, 0.0, 0.0), 1.0),))
    u = np.array((-1.0, 0.05, 0.02))
    start = np.array((-5.0, 0.0, 0.0)) + (1.0 + 0.4 + 0.02) * u / np.linalg.norm(u)
    general = run("hybrid_convex_3d", world, 0.3, 0.4, start)
    sphere = run("hybrid_sphere_3d", world, 0.3, 0.4, start)
    assert general.status == sphere.status == "reached"
    n = np.linalg.norm(general.arc.x, axis=1)
    assert n.max() - n[0] > 0.05  # the rebound: out to the level ϱ* = 0.15
    assert np.max(np.diff(n)) > 0.0
    ns = np.linalg.norm(sphere.arc.x, axis=1)
    assert np.all(np.diff(ns) <= NORM_TOL * (1.0 + ns[1:]))
    assert math.isclose(ns.max(), ns[0])
