"""The landing bound of ScanPerception3D: seg_d from a cloud as a lower bound of
d(Ls(x, 0), O_k), widened by the grid's spacing, dropped beams and the stated noise.

See the class docstring ("Landing bound") for the derivation; these tests pin down the
formula, its parts (cell diagonal per ring, dropped-beam widening, kσ from the cloud,
returns behind x left raw) and that it lies below the map's value on generated worlds of
boxes and polytopes at 4° × 4° without noise.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from hybridnav.campaign.worlds3d import random_convex_world_3d
from hybridnav.errors import ScenarioError
from hybridnav.geometry import Box3D, Sphere, Workspace3D
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.perception.scan3d import (
    DEFAULT_FEATURE_ANGLE_DEG,
    DEFAULT_NOISE_SIGMAS,
    ScanPerception3D,
    exit_margin_check,
    grid_spacing,
    landing_bound,
)
from hybridnav.scenario import parse_scenario
from hybridnav.sensors.lidar3d import Lidar3D, PointCloud
from hybridnav.world import World

R, RS, GAMMA = 0.15, 0.05, 0.2
RA = R + RS


def test_grid_spacing_and_the_bound_formula() -> None:
    lidar = Lidar3D(1.0, 4.0, 3.0)
    d_az, d_el = grid_spacing(lidar.directions)
    assert d_az == pytest.approx(math.radians(4.0)) and d_el == pytest.approx(math.radians(3.0))
    single = Lidar3D(1.0, 2.0, 1.0, elevation_min_deg=0.0, elevation_max_deg=0.0)
    assert grid_spacing(single.directions) == pytest.approx((math.radians(2.0),) * 2)
    diag = math.hypot(d_az, d_el)
    e = landing_bound(0.3, d_az, d_el, 0.01)
    assert e == pytest.approx(0.3 * 2 * math.sin(diag / 2) / math.sin(math.pi / 4) + 0.03)
    assert landing_bound(0.3, d_az, d_el, 0.01, dropped=1) == pytest.approx(
        0.3 * 2 * math.sin(diag) / math.sin(math.pi / 4) + 0.03
    )
    assert landing_bound(0.3, d_az, d_el, 0.0, feature_angle_deg=90.0) == pytest.approx(
        0.3 * 2 * math.sin(diag / 2)
    )
    # the campaign's settings: exits stay possible at the avoidance level ϱ* (docstring)
    d4 = math.radians(4.0)
    rho_star = 0.5 * (0.05 + 0.1)
    assert landing_bound(RA + rho_star, d4, d4, 0.01) < rho_star
    assert DEFAULT_FEATURE_ANGLE_DEG == 45.0 and DEFAULT_NOISE_SIGMAS == 3.0


def wedge_cloud() -> tuple[PointCloud, np.ndarray, World]:
    """A box ahead of a robot whose straight path passes beside its edge."""
    world = World((Box3D((2.0, 0.3, -1.0), (3.0, 1.3, 1.0)),), None, 3)
    x = np.array([3.4, 0.05, 0.01])
    return Lidar3D(1.0, 4.0, 4.0).scan(world.scene, x), x, world


def test_the_bound_lies_below_the_raw_minimum_by_at_most_e_at_rs() -> None:
    cloud, x, world = wedge_cloud()
    per = ScanPerception3D(R, RS, GAMMA)
    low, raw = per.segment_distances(cloud, x)
    exact = MapPerception3D(world).observe(x).seg_d
    assert raw >= exact - 1e-9 and low <= exact
    d_az, d_el = grid_spacing(cloud.directions)
    assert low >= raw - landing_bound(1.0, d_az, d_el, 0.0) - 1e-12
    assert per.observe_cloud(cloud, x).seg_d == low
    off = ScanPerception3D(R, RS, GAMMA, conservative=False)
    assert off.observe_cloud(cloud, x).seg_d == off.segment_distances(cloud, x)[0] == raw


def test_noise_comes_from_the_cloud_unless_given() -> None:
    cloud, x, _ = wedge_cloud()
    noisy = PointCloud(cloud.origin, cloud.directions, cloud.ranges, cloud.range_max, 0.01)
    per = ScanPerception3D(R, RS, GAMMA)
    low0 = per.segment_distances(cloud, x)[0]
    low1 = per.segment_distances(noisy, x)[0]
    assert low1 == pytest.approx(max(low0 - 3 * 0.01, 0.0), abs=1e-12)
    fixed = ScanPerception3D(R, RS, GAMMA, noise_std=0.02, noise_sigmas=2.0)
    assert fixed.segment_distances(noisy, x)[0] == pytest.approx(max(low0 - 0.04, 0.0))
    assert Lidar3D(1.0, 4.0, 4.0, noise_std=0.01).scan(
        World((Sphere((2.0, 0.0, 0.0), 0.5),), None, 3).scene, x, np.random.default_rng(0)
    ).noise_std == pytest.approx(0.01)
    with pytest.raises(ValueError, match="noise_std"):
        PointCloud(cloud.origin, cloud.directions, cloud.ranges, 1.0, -0.1)


def test_a_dropped_beam_next_to_the_deciding_return_widens_its_cell() -> None:
    cloud, x, _ = wedge_cloud()
    per = ScanPerception3D(R, RS, GAMMA)
    low, _ = per.segment_distances(cloud, x)
    # the return that decides the bound, and one of its ring neighbours dropped
    xx = float(x @ x)
    r = cloud.ranges
    best, arg = math.inf, -1
    d_az, d_el = grid_spacing(cloud.directions)
    for i in np.flatnonzero(cloud.valid):
        u = cloud.directions[i]
        t = min(max(-r[i] * float(u @ x) / xx, 0.0), 1.0)
        seg = float(np.linalg.norm(t * x + r[i] * u))
        diag = math.hypot(d_az * math.hypot(u[0], u[1]), d_el)
        val = seg - r[i] * 2 * math.sin(diag / 2) / math.sin(math.pi / 4)
        if val < best:
            best, arg = val, int(i)
    assert best == pytest.approx(low, abs=1e-12)
    n_az = 90
    e, a = divmod(arg, n_az)
    for j in (e * n_az + (a + 1) % n_az, e * n_az + (a - 1) % n_az):
        if not np.isfinite(r[j]):
            continue
        dropped = np.array(r)
        dropped[j] = np.nan
        cut = PointCloud(cloud.origin, cloud.directions, dropped, cloud.range_max)
        assert per.segment_distances(cut, x)[0] < low - 1e-3
        break
    else:
        pytest.fail("no ring neighbour with a return")


def test_returns_behind_the_robot_keep_their_raw_distance() -> None:
    """The path from x away from an obstacle (or from a convex workspace's wall) never
    comes nearer it than x: no widening, so no landing on what lies behind."""
    world = World((Box3D((2.0, -1.0, -1.0), (3.0, 1.0, 1.0)),), None, 3)
    x = np.array([1.77, 0.01, 0.02])  # the box behind, 0.23 m away: inside the band
    cloud = Lidar3D(1.0, 4.0, 4.0).scan(world.scene, x)
    low, raw = ScanPerception3D(R, RS, GAMMA).segment_distances(cloud, x)
    assert low == raw and raw >= RA
    # the same inside a ball workspace centred on the target, 0.22 m from its wall
    ball = World((), Workspace3D(Sphere((0.0, 0.0, 0.0), 3.0)), 3)
    y = np.array([0.0, 2.78, 0.0])
    c2 = Lidar3D(1.0, 4.0, 4.0).scan(ball.scene, y)
    low2, raw2 = ScanPerception3D(R, RS, GAMMA).segment_distances(c2, y)
    assert low2 == raw2 >= RA


@pytest.mark.parametrize("seed", range(3))
def test_the_bound_is_below_the_map_on_boxes_and_polytopes(seed: int) -> None:
    """Noise-free, 4° × 4°, Rs 1 m: band points of generated worlds.  Where the path
    comes nearer O_k than x is (q* ahead), seg_d ≤ d(Ls(x, 0), O_k); where it recedes,
    q* = Π and seg_d may exceed d(x, O_k) = d(Ls(x, 0), O_k) by the sampling error of d —
    harmless: that path never enters D_ra while x is outside it."""
    rng = np.random.default_rng(seed)
    world = random_convex_world_3d(
        rng, n_obstacles=8, extent=6.0, size=(0.5, 2.0), shapes=("box", "polytope")
    )
    lidar = Lidar3D(1.0, 4.0, 4.0)
    per = ScanPerception3D(R, RS, GAMMA)
    exact = MapPerception3D(world)
    n = ahead = 0
    for _ in range(20_000):
        o = world.obstacles[int(rng.integers(len(world.obstacles)))]
        b = np.asarray(o.bounds, dtype=float)
        x = rng.uniform(b[:3] - 0.35, b[3:] + 0.35)
        m = exact.observe(x)
        if not (RA <= m.d <= RA + 0.1 and m.seg_d > 0.1):
            continue
        n += 1
        low, raw = per.segment_distances(lidar.scan(world.scene, x), x)
        assert raw >= m.seg_d - 1e-9
        if m.seg_d < m.d - 1e-9:  # the path comes nearer O_k than x: the bound holds
            ahead += 1
            assert low <= m.seg_d + 1e-9, (x, low, m.seg_d)
        else:  # it recedes (q* = Π): only the returns ahead or beside x are widened
            assert low <= raw
        if ahead == 150:
            break
    assert ahead == 150, (n, ahead)


def test_exit_margin_rule_passes_the_campaign_and_refuses_with_values_that_pass() -> None:
    # cert-ch5-lidar: ra 0.2, γs 0.1, γa 0.05 (ϱ* 0.075), 4° × 4°, σ 0.01
    assert exit_margin_check(4.0, 4.0, 0.01, RA, 0.1, 0.05) is None
    bad = exit_margin_check(4.0, 4.0, 0.02, RA, 0.1, 0.05)
    assert bad is not None and bad[0] == "noise_std"
    sigma = float(re.search(r"noise_std at most ([0-9.e-]+) m", bad[1]).group(1))  # type: ignore[union-attr]
    res = float(re.search(r"at most ([0-9.]+)° \(with this noise\)", bad[1]).group(1))  # type: ignore[union-attr]
    assert exit_margin_check(4.0, 4.0, sigma, RA, 0.1, 0.05) is None
    assert exit_margin_check(res, res, 0.02, RA, 0.1, 0.05) is None
    assert exit_margin_check(4.0, 4.0, sigma * 1.02, RA, 0.1, 0.05) is not None
    coarse = exit_margin_check(9.0, 9.0, 0.0, RA, 0.1, 0.05)
    assert coarse is not None and coarse[0] in ("resolution_deg", "elevation_resolution_deg")
    # noise alone above ϱ*: no grid helps
    hopeless = exit_margin_check(1.0, 1.0, 0.03, RA, 0.1, 0.05)
    assert hopeless is not None and "resolution_deg and" not in hopeless[1]


SCENARIO = """
dimension: 3
robot: {radius: 0.15, start: [3.0, 0.4, 0.1], max_speed: 1.0}
obstacles:
- box: {min: [1.0, -0.5, -0.5], max: [2.0, 0.5, 0.5]}
controller: {type: hybrid_convex_3d, safety_margin: 0.05, gamma: 0.2, epsilon: 0.05}
sensing: {type: lidar, range: 1.0, resolution_deg: 4.0, elevation_resolution_deg: 4.0,
  noise_std: NOISE, dropout: 0.01}
simulation: {t_max: 60.0, dt: 0.01, control_rate: 25.0}
"""


def test_the_loader_applies_the_exit_margin_rule() -> None:
    parse_scenario(SCENARIO.replace("NOISE", "0.01"))
    with pytest.raises(ScenarioError, match="noise_std at most") as err:
        parse_scenario(SCENARIO.replace("NOISE", "0.02"))
    assert err.value.key == "sensing.noise_std"
