"""Theorem 4.1 as properties on generated non-convex worlds (chapter 4).

100 seeded worlds of 5 non-convex polygons (L, U, C, star, notched; some pairs and some
obstacles and walls closer than 2α, so the closing fuses them), half of them bounded,
each checked admissible for α by the generator (Assumptions 4.1–4.2, Lemma 4.3), one
start each drawn in V_ra at least 4 m from the target.  From move-to-target mode every
run must reach the target, never come closer than r to a true obstacle, make finitely
many jumps, and each hit point must be at least ε closer to the target than the one
before (the exit condition ‖x‖ ≤ ‖h‖ − ε of ER^h_m, then a move-to-target flow that does
not increase ‖x‖).  Map-based, the avoidance flow must also stay in the γ-band of the
modified obstacle (SPEC §2: RK4 with a displacement cap).  The same runs from a simulated
LiDAR (Rs = 3 m, 1°), noiseless and with σ = 10 mm range noise, reach without collision.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import pytest

from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d, random_start_points
from hybridnav.control.nonconvex2d import Nonconvex2DParams
from hybridnav.control.registry import family
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.scan2d import SimulatedScanPerception
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

ALPHA = 0.8
R = 0.2
RS = 0.1
RA = R + RS
N_WORLDS = 100
T_MAX = 300.0
FAM = family("hybrid_nonconvex_2d")
LANDING_TOL = 1e-6
"""The solver locates the jump by bisection: a hit point may lie this far inside the
exit condition's boundary."""


@dataclass(frozen=True)
class Case:
    seed: int
    world: World
    start: tuple[float, float]


@pytest.fixture(scope="module")
def cases() -> list[Case]:
    out = []
    for seed in range(N_WORLDS):
        rng = np.random.default_rng(seed)
        w = random_nonconvex_world_2d(
            rng, ALPHA, RA, n_obstacles=5, extent=6.0, bounded=bool(seed % 2)
        )
        s = random_start_points(rng, w, 1, ALPHA, RA, min_target_distance=4.0)[0]
        out.append(Case(seed, w, (float(s[0]), float(s[1]))))
    return out


def _params(case: Case, sensing: str, sigma: float = 0.0) -> Nonconvex2DParams:
    overrides = FAM.overrides_for({"alpha": ALPHA}, sensing, sigma)
    p: Nonconvex2DParams = FAM.params_for_start(case.world, R, RS, overrides, case.start)
    return p


def _hit_points(res: RunResult) -> list[tuple[float, float]]:
    return [e.q_after.hit_point for e in res.arc.jumps if e.q_before.m == 0]


def _check_theorem_4_1(case: Case, res: RunResult, p: Nonconvex2DParams) -> None:
    where = f"seed {case.seed}, start {case.start}"
    assert res.status == "reached", f"{where}: {res.status}"
    assert res.min_clearance >= 0.0, f"{where}: collision ({res.min_clearance:.4g})"
    assert res.jumps < p.max_jumps, where
    norms = [math.hypot(*h) for h in _hit_points(res)]
    for n0, n1 in itertools.pairwise(norms):
        assert n1 <= n0 - p.epsilon + LANDING_TOL, f"{where}: hit points {norms}"


def test_generated_worlds_are_varied(cases: list[Case]) -> None:
    """The worlds exercise what chapter 4 is about: fused obstacles, fused walls."""
    assert len(cases) >= 100
    fused = 0
    walls = 0
    for c in cases[:20]:
        rw = _params(c, "map").reshaped
        assert rw is not None
        fused += any(len(m) > 1 for m in rw.members)
        walls += bool(rw.workspace_members)
    assert fused >= 3 and walls >= 1, (fused, walls)


def test_map_based_runs_satisfy_theorem_4_1(cases: list[Case]) -> None:
    band_excess = 0.0
    avoided = 0
    for c in cases:
        p = _params(c, "map")
        res = run_family_start(FAM, c.world, p, c.start, t_max=T_MAX)
        _check_theorem_4_1(c, res, p)
        avoided += bool(_hit_points(res))
        assert p.reshaped is not None
        per = ReshapedMapPerception(p.reshaped)
        for x, m in zip(res.arc.x, res.arc.m, strict=True):
            if m == 0:
                continue
            o = per.observe(np.asarray(x, dtype=float))
            # in avoidance the robot flows in N_γ(D_ra(O^M)), the band of (4.21)/(4.24)
            band_excess = max(band_excess, p.ra - o.d, o.d - (p.ra + p.gamma))
    assert avoided >= N_WORLDS // 3, avoided  # avoidance is exercised, not skipped
    assert band_excess < 0.05 * p.gamma_s, band_excess


@pytest.mark.parametrize("sigma", [0.0, 0.01])
def test_lidar_runs_reach_without_collision(cases: list[Case], sigma: float) -> None:
    for c in cases:
        p = _params(c, "lidar", sigma)
        lidar = Lidar2D(range=3.0, resolution_deg=1.0, noise_std=sigma)
        per = SimulatedScanPerception(
            c.world,
            lidar,
            FAM.scan_perception(p, 5 if sigma > 0 else 1),  # type: ignore[misc]
            np.random.default_rng([c.seed, 1]),
        )
        res = run_family_start(FAM, c.world, p, c.start, t_max=T_MAX, perception=per)
        _check_theorem_4_1(c, res, p)
