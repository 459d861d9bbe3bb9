"""The chapter-3 guarantees as properties on generated worlds (Theorem 3.1, Lemma 3.3,
Proposition 3.1), map-based.

Each seed draws a world of 3–8 mixed convex obstacles (polygons, boxes, disks, ellipses)
satisfying Assumption 3.1 by construction, a robot radius, a start in W_ra and, for every
other seed, an explicit random s instead of the default.  Every parameter left unset is
derived from the world by the thesis's rules (``params_for_start``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.convex2d import Convex2DParams, nu, params_for_start
from hybridnav.runner import RunResult, run_start

N_WORLDS = 200
EXTENT = 9.0
CLEARANCE_TOL = 1e-6
"""Integration tolerance on the clearance: min clearance ≥ rs − CLEARANCE_TOL."""


def draw(seed: int) -> tuple[RunResult, Convex2DParams]:
    rng = np.random.default_rng(seed)
    r = float(rng.choice([0.0, 0.1, 0.2, 0.3]))
    rs = 0.1
    gamma = float(rng.uniform(0.2, 0.5))
    sep = 2.0 * (r + rs + gamma) + 0.3
    # a start far out, and obstacles placed on its straight path to the target first
    a0 = rng.uniform(0, 2 * math.pi)
    aim = EXTENT * rng.uniform(0.7, 0.95) * np.array((math.cos(a0), math.sin(a0)))
    world = random_convex_world_2d(
        rng,
        n_obstacles=int(rng.integers(3, 11)),
        extent=EXTENT,
        size=(0.4, 2.2),
        min_separation=sep,
        target_clearance=r + rs + gamma + 0.3,
        blocking=aim,
        n_blocking=int(rng.integers(1, 4)),
    )
    start = aim if world.clearance(aim) >= r + rs else None
    if start is None or seed % 5 == 0:
        start = random_free_points(rng, world, 1, EXTENT, r + rs)[0]
    overrides: dict[str, object] = {"gamma": gamma}
    if seed % 2:
        a = rng.uniform(0, 2 * math.pi)
        overrides["s"] = [math.cos(a), math.sin(a)]
    params = params_for_start(world, r, rs, overrides, start)
    return run_start(world, params, start, t_max=400.0, dt=0.01), params


def crossings_of_half_line(x: np.ndarray, w: np.ndarray) -> int:
    """How often the polyline x crosses the open half-line L>(0, w)."""
    side = x[:, 0] * w[1] - x[:, 1] * w[0]
    count = 0
    for i in range(len(x) - 1):
        a, b = side[i], side[i + 1]
        if a == 0.0 or a * b >= 0.0:
            continue
        t = a / (a - b)
        p = x[i] + t * (x[i + 1] - x[i])
        if p @ w > 1e-9:
            count += 1
    return count


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(N_WORLDS))
def test_reaches_the_target_safely_with_continuous_input(seed: int) -> None:
    run, p = draw(seed)
    arc = run.arc
    # Theorem 3.1 (ii)–(iii): convergence, finitely many jumps
    assert run.status == "reached", (seed, run.status, run.final_distance)
    assert run.jumps < 60
    # Lemma 3.2 / Theorem 3.1 (i): W_ra forward invariant — on the true geometry
    assert run.min_clearance >= p.rs - CLEARANCE_TOL, (seed, run.min_clearance)
    # Proposition 3.1: no step change in u at the jumps ... (a start inside the landing
    # layer D_{ra+γs} ∩ R_f jumps at t = 0, before any flow: u is continuous for t > 0)
    for e in arc.jumps:
        if e.t == 0.0:
            continue
        du = np.linalg.norm(arc.u[e.index + 1] - arc.u[e.index])
        assert du <= 1e-4 * p.kappa * (1.0 + np.linalg.norm(e.x)), (seed, e, du)
    # ... and along flows no change of u larger than the step explains
    dx = np.linalg.norm(np.diff(arc.x, axis=0), axis=1)
    du = np.linalg.norm(np.diff(arc.u, axis=0), axis=1)
    flows = dx > 0
    xn = np.linalg.norm(arc.x[1:], axis=1)
    lipschitz = p.kappa * (2.0 + 2.0 * xn * (1.0 / (p.gamma_s - p.gamma_a) + 1.0 / p.ra))
    assert np.all(du[flows] <= lipschitz[flows] * dx[flows] + 1e-9), seed
    # Lemma 3.3: starting off L>(0, ν_{−1}(s)) in m = 0, the robot never meets it
    w = np.array(nu(-1, *p.s))
    if abs(arc.x[0, 0] * w[1] - arc.x[0, 1] * w[0]) > 1e-9 or arc.x[0] @ w < 0:
        assert crossings_of_half_line(arc.x, w) == 0, seed


def test_the_generated_worlds_are_varied() -> None:
    """The generator's mix really contains every kind of shape (or the test proves less)."""
    kinds: set[str] = set()
    for seed in range(20):
        rng = np.random.default_rng(seed)
        world = random_convex_world_2d(rng, n_obstacles=6, extent=EXTENT)
        kinds.update(type(o).__name__ for o in world.obstacles)
    assert kinds == {"Disk", "Ellipse", "Polygon", "Box"}


def test_runs_start_in_move_to_target_mode_and_alternate_modes() -> None:
    run, _ = draw(3)
    modes = [e.q_after.m for e in run.arc.jumps]
    assert all(m != 0 for m in modes[0::2]) and all(m == 0 for m in modes[1::2])
    assert run.arc.m[0] == 0
