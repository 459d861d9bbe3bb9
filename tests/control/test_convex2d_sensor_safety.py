"""Chapter 3 from a noisy LiDAR keeps clearance ≥ rs (issue: never collide from a sensor).

The Fig. 3.8 settings (r 0.3, rs 0.1, γ 0.35, γs 0.2, γa 0.11, κ 0.2; LiDAR 1.5 m at 0.5°,
σ = 50 mm, 20 Hz, 1 m/s) with 1 % of the beams dropped.  Before band keeping below γa
(:func:`~hybridnav.control.convex2d.band_keeping_lambda`), a path grazing a box face made
the robot switch back and forth between move-to-target and avoidance next to the face:
each noisy exit through the back-region test let −κx push it inwards, and nothing in
(3.4a) pushed it out again, so ϱ ratcheted down to a collision.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.convex2d import params_for_start
from hybridnav.control.registry import family
from hybridnav.geometry import Box
from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

FIG_3_8 = {"gamma": 0.35, "gamma_s": 0.2, "gamma_a": 0.11, "kappa": 0.2}
R, RS, SIGMA, DROPOUT, RATE, MAX_SPEED = 0.3, 0.1, 0.05, 0.01, 20.0, 1.0
CLEARANCE_TOL = 1e-3
"""The stated tolerance: every run keeps min clearance ≥ rs − 1 mm."""


def noisy_run(world: World, start: np.ndarray, seed: int, t_max: float = 150.0) -> RunResult:
    fam = family("hybrid_convex_2d")
    overrides = fam.overrides_for(FIG_3_8, "lidar", SIGMA)
    params = params_for_start(world, R, RS, overrides, start)
    lidar = Lidar2D(range=1.5, resolution_deg=0.5, noise_std=SIGMA, dropout=DROPOUT)
    scan = ScanPerception(params.r, params.rs, params.gamma, smoothing_beams=5)
    perception = SimulatedScanPerception(world, lidar, scan, np.random.default_rng(seed))
    return run_family_start(
        fam, world, params, start, t_max=t_max, dt=0.01, max_speed=MAX_SPEED,
        perception=perception, control_rate=RATE,
    )


GRAZED_BOX = World((Box((2.3877600590435986, 0.20939080185208403),
                        (3.992215938866435, 1.6218225315044743)),))
GRAZING_START = np.array((6.476004335503276, 0.03070699732627702))


@pytest.mark.parametrize("seed", range(12))
def test_a_path_grazing_a_box_face_keeps_the_safety_margin(seed: int) -> None:
    run = noisy_run(GRAZED_BOX, GRAZING_START, seed, t_max=60.0)
    assert run.status == "reached", (seed, run.status)
    assert run.min_clearance >= RS - CLEARANCE_TOL, (seed, run.min_clearance)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(world_seed=st.integers(0, 2**31 - 1), noise_seed=st.integers(0, 2**31 - 1))
def test_noisy_lidar_with_dropout_keeps_clearance_and_arrives(
    world_seed: int, noise_seed: int
) -> None:
    """Theorem 3.1's claims from a LiDAR: no collision — clearance ≥ rs − 1 mm — and
    arrival, on generated worlds of 8 convex obstacles, from a start whose straight path
    is blocked by one to three of them."""
    rng = np.random.default_rng(world_seed)
    aim = 9.0 * np.array((np.cos(a := rng.uniform(0, 2 * np.pi)), np.sin(a)))
    world = random_convex_world_2d(
        rng, n_obstacles=8, extent=10.0, size=(0.5, 2.0), min_separation=1.5,
        target_clearance=1.0, blocking=aim, n_blocking=int(rng.integers(1, 4)),
    )
    start = aim if world.clearance(aim) >= 0.8 else random_free_points(rng, world, 1, 10.0, 0.8)[0]
    run = noisy_run(world, start, noise_seed)
    assert run.min_clearance >= RS - CLEARANCE_TOL, (world_seed, noise_seed, run.min_clearance)
    assert run.status == "reached", (world_seed, noise_seed, run.status)
