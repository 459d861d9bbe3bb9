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
from hybridnav.control.convex2d import ConvexState, HybridConvex2D, params_for_start
from hybridnav.control.registry import family
from hybridnav.geometry import Box, Polygon
from hybridnav.perception.base import Observation
from hybridnav.perception.map2d import MapPerception
from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception, normal_tilt
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

FIG_3_8 = {"gamma": 0.35, "gamma_s": 0.2, "gamma_a": 0.11, "kappa": 0.2}
R, RS, SIGMA, DROPOUT, RATE, MAX_SPEED = 0.3, 0.1, 0.05, 0.01, 20.0, 1.0
CLEARANCE_TOL = 1e-3
"""The stated tolerance: every run keeps min clearance ≥ rs − 1 mm."""


def noisy_run(
    world: World, start: np.ndarray, seed: int, t_max: float = 150.0, tilt: bool = True
) -> RunResult:
    """One run as ``hybridnav run`` makes it (``tilt=False``: a perception that does not
    know the sensor's σ, so every observation claims an exact normal)."""
    fam = family("hybrid_convex_2d")
    overrides = fam.overrides_for(FIG_3_8, "lidar", SIGMA)
    params = params_for_start(world, R, RS, overrides, start)
    lidar = Lidar2D(range=1.5, resolution_deg=0.5, noise_std=SIGMA, dropout=DROPOUT)
    scan = ScanPerception(
        params.r, params.rs, params.gamma, smoothing_beams=5, noise_std=SIGMA if tilt else 0.0
    )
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


# An obstacle straddling the line xᵀs = 0 through the start: a false back-region exit
# near either gate re-lands with the other direction M(x), and the robot went back and
# forth between the two gates until t_max (75 jumps).
STRADDLED = World((
    Box((2.696414391770655, -7.0650999413133695), (3.3225227551508647, -6.5180634480250434)),
    Polygon(((0.7744872692025357, -1.8080425592710285), (1.3777778377883152, -3.1140156418743556),
             (3.164011301240113, -2.9453809181662525), (3.5526597408994025, -2.075462998450369),
             (1.6928147100479798, -0.8704107426541783))),
))
STRADDLED_START = np.array((3.559874637711482, -8.266032456008054))


@pytest.mark.parametrize("seed", range(8))
def test_no_back_and_forth_between_two_gates(seed: int) -> None:
    run = noisy_run(STRADDLED, STRADDLED_START, seed, t_max=80.0)
    assert run.status == "reached", (seed, run.status, run.jumps)
    assert run.jumps <= 8, (seed, run.jumps)
    assert run.min_clearance >= RS - CLEARANCE_TOL


def test_the_normal_tilt_bound() -> None:
    assert normal_tilt(0.05, 5, 0.5) == pytest.approx(np.sin(np.sqrt(6 * 0.05 / np.sqrt(5) / 0.5)))
    assert normal_tilt(0.05, 5, 1.0) < normal_tilt(0.05, 5, 0.5)  # farther: flatter argmin
    assert normal_tilt(0.05, 11, 0.5) < normal_tilt(0.05, 5, 0.5)  # more smoothing
    assert normal_tilt(1.0, 1, 0.01) == 1.0  # capped at 90°
    assert normal_tilt(0.05, 5, float("inf")) == 1.0 and normal_tilt(0.05, 5, 0.0) == 1.0


def test_avoidance_leaves_through_the_back_region_only_past_the_tilt() -> None:
    """From a map (tilt 0) the exit is R_b of (3.9); with a tilt bound sin φ the exit
    waits until xᵀ(x − Π) ≤ −sin φ·‖x‖‖x − Π‖, and F_m holds until then."""
    world = World((Box((-5.0, -1.0), (-3.0, 1.0)),))
    params = params_for_start(world, R, RS, FIG_3_8, (-8.0, 0.0))
    ctrl = HybridConvex2D(params)
    exact = MapPerception(world)
    rng = np.random.default_rng(0)
    seen = {"certain": 0, "within": 0, "front": 0}
    for _ in range(3000):
        x = rng.uniform((-6.0, -2.0), (-2.0, 2.0))
        obs0 = exact.observe(x)
        if not 0.0 <= obs0.d - params.ra <= params.gamma:
            continue
        n = x - np.array((obs0.px, obs0.py))
        cos = float(x @ n) / (np.linalg.norm(x) * np.linalg.norm(n))
        for tilt in (0.0, 0.4):
            obs = obs0._replace(tilt=tilt)
            assert isinstance(obs, Observation)
            certain = bool(cos <= -tilt) if tilt else bool(cos <= 0.0)
            assert ctrl.back_region_certain(x, obs) is certain
            for m in (1, -1):
                q = ConvexState(m, obs.k)
                if certain:
                    assert ctrl.in_jump_set(x, q, obs) and not ctrl.in_flow_set(x, q, obs)
                elif cos <= 0.0:  # within the tilt of the gate: keep avoiding
                    assert ctrl.in_flow_set(x, q, obs)
            if tilt:
                seen["certain" if certain else "within" if cos <= 0.0 else "front"] += 1
    assert min(seen.values()) > 5, seen
