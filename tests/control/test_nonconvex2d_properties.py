"""Theorem 4.1 as properties on generated non-convex worlds (chapter 4).

The worlds are built for the theorem's claims to be tested: two non-convex obstacles
(U, C, L, star, notched) placed *across* the straight path from the start to the target,
at about a third and two thirds of the way, so that the robot lands on the far one,
goes round it until it is ε closer than the hit point, and lands again on the near one —
most runs have at least two hit points, so the decrease ‖h_{k+1}‖ ≤ ‖h_k‖ − ε is checked,
not vacuous.  Half of the worlds are bounded (the wall is an obstacle O_0 too).  Each
world is checked admissible for α (Assumptions 4.1–4.2, Lemma 4.3) and the start lies in
V_ra outside the γ-band.

Theorem 4.1 from move-to-target mode: the run reaches the target, its true clearance
stays ≥ rs − :data:`CLEARANCE_TOL` (the chapter's promise; not merely ≥ 0), it makes
finitely many jumps, and each hit point is at least ε closer to the target than the one
before.  Map-based, the avoidance flow must also stay in the γ-band of the modified
obstacle (SPEC §2: RK4 with a displacement cap).  The same claims are checked from a
simulated LiDAR (Rs = 3 m, 1°), noiseless and with σ = 10 mm, and — in the sampled-data
model at 10 Hz, near the largest speed the control-period rule accepts — with σ = 10 mm
and 1 % of the beams dropped.  ``benchmarks/safety_ch4.py`` runs the last one on 1,000
worlds.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import pytest
import shapely
import shapely.affinity

from hybridnav.campaign.worlds_nonconvex import NONCONVEX_SHAPES, random_nonconvex_shape
from hybridnav.control.admissibility import admissibility
from hybridnav.control.nonconvex2d import Nonconvex2DParams, reshaped_world
from hybridnav.control.registry import family
from hybridnav.geometry import Box, Polygon, Workspace
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.scan2d import SimulatedScanPerception
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

ALPHA = 0.8
R = 0.2
RS = 0.1
RA = R + RS
N_WORLDS = 60
N_LIDAR = 24
N_DROPOUT = 16
T_MAX = 300.0
FAM = family("hybrid_nonconvex_2d")
LANDING_TOL = 1e-6
"""The solver locates the jump by bisection: a hit point may lie this far inside the
exit condition's boundary."""
CLEARANCE_TOL = 1e-3
"""The stated tolerance of the clearance promise: ≥ rs − 1 mm."""
EXTENT = 16.0


@dataclass(frozen=True)
class Case:
    seed: int
    world: World
    start: tuple[float, float]


def _across_the_path(rng: np.random.Generator) -> Case | None:
    """Two obstacles across the straight path from a start 11–14 m out (None: a draw
    that breaks a rule)."""
    phi = float(rng.uniform(0.0, 2.0 * math.pi))
    e = np.array([math.cos(phi), math.sin(phi)])
    length = float(rng.uniform(11.0, 14.0))
    start = length * e
    placed: list[shapely.Polygon] = []
    far = 2.0 * ALPHA * 1.15
    for frac in (float(rng.uniform(0.28, 0.34)), float(rng.uniform(0.64, 0.7))):
        kind = str(rng.choice(list(NONCONVEX_SHAPES)))
        g = random_nonconvex_shape(rng, kind, float(rng.uniform(0.8, 1.2)), ALPHA)
        if g is None:
            return None
        c = frac * start + float(rng.normal(0.0, 0.25)) * np.array([-e[1], e[0]])
        g = shapely.affinity.translate(g, float(c[0]), float(c[1]))
        if g.distance(shapely.Point(0.0, 0.0)) < 2.0 * ALPHA:
            return None
        if g.distance(shapely.Point(*start)) < RA + 2.0 * ALPHA:
            return None
        if any(g.distance(p) <= far for p in placed):
            return None
        placed.append(g)
    workspace = Workspace(Box((-EXTENT, -EXTENT), (EXTENT, EXTENT))) if rng.random() < 0.5 else None
    try:
        world = World(tuple(Polygon(np.asarray(p.exterior.coords)[:-1]) for p in placed), workspace)
        if not admissibility(world, ALPHA, RA).ok:
            return None
    except ValueError:
        return None
    rw = reshaped_world(world, ALPHA)
    if rw.distance(float(start[0]), float(start[1])) < RA + ALPHA:
        return None
    return Case(0, world, (float(start[0]), float(start[1])))


def make_case(seed: int) -> Case:
    rng = np.random.default_rng([seed, 41])
    for _ in range(200):
        c = _across_the_path(rng)
        if c is not None:
            return Case(seed, c.world, c.start)
    raise RuntimeError(f"no admissible world for seed {seed}")  # pragma: no cover


@pytest.fixture(scope="module")
def cases() -> list[Case]:
    return [make_case(seed) for seed in range(N_WORLDS)]


def _params(case: Case, sensing: str, sigma: float = 0.0) -> Nonconvex2DParams:
    overrides = FAM.overrides_for({"alpha": ALPHA, "epsilon": 0.1}, sensing, sigma)
    p: Nonconvex2DParams = FAM.params_for_start(case.world, R, RS, overrides, case.start)
    return p


def _hit_points(res: RunResult) -> list[tuple[float, float]]:
    return [e.q_after.hit_point for e in res.arc.jumps if e.q_before.m == 0]


def _check_theorem_4_1(case: Case, res: RunResult, p: Nonconvex2DParams) -> None:
    where = f"seed {case.seed}, start {case.start}"
    assert res.status == "reached", f"{where}: {res.status}"
    assert res.min_clearance >= p.rs - CLEARANCE_TOL, (
        f"{where}: clearance {res.min_clearance:.4g} < rs − {CLEARANCE_TOL:g}"
    )
    assert res.jumps < p.max_jumps, where
    norms = [math.hypot(*h) for h in _hit_points(res)]
    for n0, n1 in itertools.pairwise(norms):
        assert n1 <= n0 - p.epsilon + LANDING_TOL, f"{where}: hit points {norms}"


def _lidar_run(
    case: Case, sigma: float, dropout: float = 0.0, rate: float | None = None
) -> tuple[RunResult, Nonconvex2DParams]:
    p = _params(case, "lidar", sigma)
    lidar = Lidar2D(range=3.0, resolution_deg=1.0, noise_std=sigma, dropout=dropout)
    per = SimulatedScanPerception(
        case.world,
        lidar,
        FAM.scan_perception(p, 5 if sigma > 0 else 1),  # type: ignore[misc]
        np.random.default_rng([case.seed, 1]),
    )
    speed = None
    if rate is not None:
        # 0.95 × the largest speed the control-period rule accepts, min(γs, γ − γs)·rate
        speed = 0.95 * min(p.gamma_s, p.gamma - p.gamma_s) * rate
        FAM.sampled_data_check(p, case.world, [case.start], rate, speed)
    res = run_family_start(
        FAM,
        case.world,
        p,
        case.start,
        t_max=T_MAX,
        perception=per,
        control_rate=rate,
        max_speed=speed,
    )
    return res, p


def test_generated_worlds_put_obstacles_across_the_path(cases: list[Case]) -> None:
    """Both obstacles cut the straight path, and the reshaping fuses or walls some."""
    assert len(cases) >= N_WORLDS
    blocked = 0
    for c in cases:
        per = ReshapedMapPerception(reshaped_world(c.world, ALPHA))
        blocked += per.observe(np.asarray(c.start)).seg_d < RA
    assert blocked >= 0.9 * len(cases), blocked
    assert sum(c.world.workspace is not None for c in cases) >= len(cases) // 4


def test_map_based_runs_satisfy_theorem_4_1(cases: list[Case]) -> None:
    band_excess = 0.0
    two_hits = 0
    for c in cases:
        p = _params(c, "map")
        res = run_family_start(FAM, c.world, p, c.start, t_max=T_MAX)
        _check_theorem_4_1(c, res, p)
        two_hits += len(_hit_points(res)) >= 2
        assert p.reshaped is not None
        per = ReshapedMapPerception(p.reshaped)
        for x, m in zip(res.arc.x, res.arc.m, strict=True):
            if m == 0:
                continue
            o = per.observe(np.asarray(x, dtype=float))
            # in avoidance the robot flows in N_γ(D_ra(O^M)), the band of (4.21)/(4.24)
            band_excess = max(band_excess, p.ra - o.d, o.d - (p.ra + p.gamma))
    # the decrease is tested, not vacuous: most runs land at least twice
    assert two_hits >= 0.6 * len(cases), two_hits
    assert band_excess < 0.05 * p.gamma_s, band_excess


@pytest.mark.slow
@pytest.mark.parametrize("sigma", [0.0, 0.01])
def test_lidar_runs_satisfy_theorem_4_1(cases: list[Case], sigma: float) -> None:
    for c in cases[:N_LIDAR]:
        res, p = _lidar_run(c, sigma)
        _check_theorem_4_1(c, res, p)


def test_noisy_lidar_with_dropped_beams_in_sampled_data(cases: list[Case]) -> None:
    """σ = 10 mm, 1 % of the beams dropped, u held for 0.1 s at 0.95 × the largest speed
    the control-period rule accepts: the claims hold, with a restoring band keeping and
    Algorithm 4's exit instead of the pure tangent and (4.21)'s."""
    two_hits = 0
    for c in cases[-N_DROPOUT:]:
        res, p = _lidar_run(c, 0.01, dropout=0.01, rate=10.0)
        _check_theorem_4_1(c, res, p)
        two_hits += len(_hit_points(res)) >= 2
    assert two_hits >= N_DROPOUT // 2, two_hits
