"""Chapter 5 from a 3D range sensor: move-to-target beside an edge that lies between beams.

Regression for the last chapter-5 violations of issue 11.  The campaign
``cert-ch5-lidar`` (1 m, 4° × 4°, σ 0.01 m, 1 % dropped beams, 25 Hz) had 9 of 10,000
runs ending 1.4–7.9 mm inside rs, all in the same way: the robot leaves avoidance (or
flows in move-to-target) where the true straight path Ls(x, 0) still passes up to 18 mm
inside D_ra of a polytope, because the nearest return to the path lies a beam spacing
away from the polytope's edge or vertex and reads a few σ long; the landing test
seg_d < ra misses for two or three ticks and the robot flows on into D_ra.

Each case here is a short reproduction of one campaign run: its one obstacle (a
polytope of the campaign world, vertices rounded to 1 µm) and a start in m = 0 in that
obstacle's band, taken from the run where it had just left avoidance, with the
campaign's controller settings and sensor.  With the raw minimum as seg_d
(``conservative=False``, the estimator before the fix) some noise seeds end more than
1 mm inside rs; with the landing bound (the default) none does.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridnav.control.registry import family
from hybridnav.geometry import Polytope
from hybridnav.perception.scan3d import ScanPerception3D, SimulatedScanPerception3D
from hybridnav.runner import RunResult, run_family_start
from hybridnav.sensors.lidar3d import Lidar3D
from hybridnav.world import World

TOL = 1e-3
"""The promise: clearance ≥ rs − TOL (docs/sensor-safety.md)."""

RADIUS, RS = 0.15, 0.05
SETTINGS = {"gamma": 0.2, "epsilon": 0.05, "kappa_s": 0.5, "kappa_r": 1.0}
"""cert-ch5-lidar's controller: r 0.15, rs 0.05, γ 0.2 (γs 0.1, γa 0.05), ε 0.05."""

SEEDS = range(32)
"""Noise seeds; with the raw minimum seeds 18 and 30 (w3907) and 13, 28, 29, 31 (w4769)
end more than 1 mm inside rs."""

CASES = {
    # cert-ch5-lidar world 3907 (7.9 mm inside rs): its obstacle 1, from x at tick 350
    "w3907": (
        [
            (-1.867661, 2.759485, 0.679913),
            (-3.90822, 3.304458, 1.785885),
            (-2.420172, 4.278726, -0.538262),
            (-3.953725, 3.626439, 0.801467),
            (-4.545424, 4.150189, 0.580107),
        ],
        (-2.4305, 4.4517, -0.7285),
    ),
    # cert-ch5-lidar world 4769 (5.4 mm inside rs): its obstacle 0, from x at tick 107
    "w4769": (
        [
            (5.933944, 0.678646, -1.705189),
            (4.407488, 1.793277, -1.676868),
            (4.522499, 0.139659, -0.145045),
            (6.172598, 0.820993, -1.604194),
            (4.51731, 1.751646, -0.585871),
        ],
        (4.4755, 2.0234, -1.8014),
    ),
}


def run(case: str, seed: int, *, conservative: bool) -> RunResult:
    vertices, start = CASES[case]
    world = World((Polytope(vertices),), None, 3)
    fam = family("hybrid_convex_3d")
    params = fam.params_for_start(world, RADIUS, RS, SETTINGS, start)
    lidar = Lidar3D(1.0, 4.0, 4.0, noise_std=0.01, dropout=0.01)
    perception = SimulatedScanPerception3D(
        world,
        lidar,
        ScanPerception3D(params.r, params.rs, params.gamma, conservative=conservative),
        np.random.default_rng(seed),
    )
    return run_family_start(
        fam,
        world,
        params,
        start,
        t_max=60.0,
        dt=0.01,
        max_speed=1.0,
        perception=perception,
        control_rate=25.0,
    )


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_landing_bound_keeps_rs_beside_an_edge_between_beams(case: str) -> None:
    for s in SEEDS:
        res = run(case, s, conservative=True)
        assert res.min_clearance >= RS - TOL, (case, s, res.min_clearance)
        assert res.status == "reached" and res.jumps <= 20, (case, s, res.status, res.jumps)


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_raw_minimum_does_not(case: str) -> None:
    """The reproduction is a real one: the estimator before the fix breaks rs − TOL."""
    assert any(run(case, s, conservative=False).min_clearance < RS - TOL for s in SEEDS), case
