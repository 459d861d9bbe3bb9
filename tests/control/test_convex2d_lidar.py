"""Chapter 3 from a LiDAR (§3.5, Algorithms 1–2): the same controller on scan perception.

Runs use the sampled-data model, as a robot does: a scan and a control update per tick,
u held in between.  The worlds come from the same generator as the map-based property
tests; the sensor is the thesis's (Rs = 1.5 m, 0.5°).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.convex2d import (
    Convex2DParams,
    noise_check,
    params_for_start,
    sampled_data_check,
)
from hybridnav.control.registry import family
from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

EXTENT = 9.0
RATE = 50.0
MAX_SPEED = 1.0
CLEARANCE_TOL = 1e-6


def draw_world(
    seed: int, gamma_range: tuple[float, float]
) -> tuple[World, np.ndarray, float, float]:
    rng = np.random.default_rng(10_000 + seed)
    r = float(rng.choice([0.0, 0.1, 0.2, 0.3]))
    gamma = float(rng.uniform(*gamma_range))
    sep = 2.0 * (r + 0.1 + gamma) + 0.3
    a0 = rng.uniform(0, 2 * math.pi)
    aim = EXTENT * rng.uniform(0.7, 0.95) * np.array((math.cos(a0), math.sin(a0)))
    world = random_convex_world_2d(
        rng,
        n_obstacles=int(rng.integers(3, 11)),
        extent=EXTENT,
        size=(0.4, 2.2),
        min_separation=sep,
        target_clearance=r + 0.1 + gamma + 0.3,
        blocking=aim,
        n_blocking=int(rng.integers(1, 4)),
    )
    start = aim if world.clearance(aim) >= r + 0.1 else None
    if start is None:
        start = random_free_points(rng, world, 1, EXTENT, r + 0.1)[0]
    return world, start, r, gamma


def lidar_run(
    world: World,
    start: np.ndarray,
    params: Convex2DParams,
    lidar: Lidar2D,
    seed: int,
    smoothing_beams: int = 1,
) -> RunResult:
    scan_perception = ScanPerception(
        params.r, params.rs, params.gamma, smoothing_beams=smoothing_beams
    )
    perception = SimulatedScanPerception(world, lidar, scan_perception, np.random.default_rng(seed))
    return run_family_start(
        family("hybrid_convex_2d"),
        world,
        params,
        start,
        t_max=300.0,
        dt=0.01,
        max_speed=MAX_SPEED,
        perception=perception,
        control_rate=RATE,
    )


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(200))
def test_noiseless_lidar_reaches_the_target_safely(seed: int) -> None:
    world, start, r, gamma = draw_world(seed, (0.2, 0.5))
    params = params_for_start(world, r, 0.1, {"gamma": gamma, "online_gammas": True}, start)
    sampled_data_check(params, world, [start], RATE, MAX_SPEED)
    run = lidar_run(world, start, params, Lidar2D(range=1.5, resolution_deg=0.5), seed)
    assert run.status == "reached", (seed, run.status, run.final_distance)
    assert run.min_clearance >= 0.0
    assert run.min_clearance >= params.rs - 0.5 * params.gamma, (seed, run.min_clearance)
    assert run.jumps < 60


NOISY_WORLDS = 100


def noisy_runs(smoothing_beams: int = 5) -> list[RunResult]:
    """σ = 50 mm range noise on the thesis's sensor, with γ-layers wider than the noise
    (§3.6: γa > δ and γ − γs > δ, δ = 2σ, checked by noise_check), and the default scan
    smoothing for noisy sensing (5 beams, ``hybridnav.runner.smoothing_beams``)."""
    runs = []
    for seed in range(NOISY_WORLDS):
        world, start, r, gamma = draw_world(seed, (0.45, 0.6))
        params = params_for_start(world, r, 0.1, {"gamma": gamma}, start)
        noise_check(params, 0.05)
        lidar = Lidar2D(range=1.5, resolution_deg=0.5, noise_std=0.05)
        runs.append(lidar_run(world, start, params, lidar, seed, smoothing_beams))
    return runs


@pytest.fixture(scope="module")
def noisy() -> list[RunResult]:
    return noisy_runs()


@pytest.mark.slow
def test_noisy_lidar_success_rate(noisy: list[RunResult]) -> None:
    """The success rate with σ = 50 mm, printed (run with -s to see it)."""
    reached = sum(r.status == "reached" for r in noisy)
    collided = sum(r.collided for r in noisy)
    worst = min(r.min_clearance for r in noisy)
    print(
        f"\nσ = 50 mm LiDAR: {reached}/{NOISY_WORLDS} reached the target, {collided} "
        f"collided, smallest clearance {worst:.4f} m"
    )
    assert reached >= 0.95 * NOISY_WORLDS


@pytest.mark.slow
def test_noisy_lidar_never_collides(noisy: list[RunResult]) -> None:
    assert not any(r.collided for r in noisy), [
        (i, r.min_clearance) for i, r in enumerate(noisy) if r.collided
    ]


@pytest.mark.slow
def test_raw_noisy_minimum_is_what_smoothing_fixes() -> None:
    """Without smoothing, the raw minimum of a noisy scan sits ≈ 2σ below the true
    distance: the reason the default smooths (one world, one scan per position)."""
    world, _start, r, gamma = draw_world(0, (0.45, 0.6))
    from hybridnav.perception.map2d import MapPerception

    truth = MapPerception(world)
    lidar = Lidar2D(range=1.5, resolution_deg=0.5, noise_std=0.05)
    rng = np.random.default_rng(0)
    raw = ScanPerception(r, 0.1, gamma)
    smooth = ScanPerception(r, 0.1, gamma, smoothing_beams=5)
    pts = random_free_points(rng, world, 200, EXTENT, r + 0.1)
    err_raw, err_smooth = [], []
    for p in pts:
        d = truth.observe(p).d
        if not d < 1.0:
            continue
        scan = lidar.scan(world.scene, p, rng=rng)
        err_raw.append(raw.observe_scan(scan, p).d - d)
        err_smooth.append(smooth.observe_scan(scan, p).d - d)
    assert len(err_raw) > 20
    assert np.mean(err_raw) < -1.5 * 0.05
    assert abs(np.mean(err_smooth)) < abs(np.mean(err_raw)) / 2


@pytest.mark.parametrize("seed", range(12))
def test_map_and_noiseless_lidar_agree(seed: int) -> None:
    """The same world from the map and from a fine noiseless scan: the same sequence of
    modes and trajectories within a stated tolerance (fixed layers, no on-line choice)."""
    world, start, r, gamma = draw_world(seed, (0.3, 0.5))
    params = params_for_start(world, r, 0.1, {"gamma": gamma}, start)
    fam = family("hybrid_convex_2d")
    common = dict(t_max=300.0, dt=0.01, max_speed=MAX_SPEED, control_rate=RATE)
    by_map = run_family_start(fam, world, params, start, **common)  # type: ignore[arg-type]
    by_scan = lidar_run(world, start, params, Lidar2D(range=3.0, resolution_deg=0.1), seed)
    assert by_map.status == by_scan.status == "reached"
    assert [e.q_after.m for e in by_map.arc.jumps] == [e.q_after.m for e in by_scan.arc.jumps]
    n = min(len(by_map.arc), len(by_scan.arc))
    gap = np.max(np.linalg.norm(by_map.arc.x[:n] - by_scan.arc.x[:n], axis=1))
    assert gap <= AGREEMENT_TOL, (seed, gap)


AGREEMENT_TOL = 0.03
"""Largest distance between the map and scan trajectories at equal times (metres): a
switch detected one tick apart shifts the path by up to max_speed/RATE = 0.02 m; the
0.1° scan adds millimetres (measured: ≤ 0.0101 m over these 12 worlds)."""
