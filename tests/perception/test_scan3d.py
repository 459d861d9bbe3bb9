"""ScanPerception3D (Algorithm 5) against the exact map, and its clustering (5.31).

What is exact and what is a bound:

- every return is a boundary point, so d_scan ≥ d(x, O_W ∪ O_0) and Π_scan ∈ ∂O_k;
- O_k lies in its supporting half-space at Π, so |Π_scan − Π| ≤ √(d_scan² − d²);
- ∂O_c ⊂ O_k when the clustering never joins two obstacles, so
  seg_d_scan ≥ d(Ls(x, 0), O_k): the scan never lands where the map does not;
- the sampling errors (d_scan − d, and how much seg_d_scan exceeds the map's) depend on
  the grid and on the shape: the bounds below are stated with their reason and were
  checked against the generated worlds with room to spare.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from hybridnav.campaign.worlds3d import random_convex_world_3d
from hybridnav.control.convex3d import Convex3DParams, HybridConvex3D, State3D
from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Sphere, Workspace3D
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.perception.scan3d import (
    DEFAULT_FEATURE_ANGLE_DEG,
    MAX_CLOSEST_COUNT,
    ScanPerception3D,
    SimulatedScanPerception3D,
    grid_shape,
    grid_spacing,
    landing_bound,
)
from hybridnav.sensors.lidar3d import Lidar3D, PointCloud
from hybridnav.world import World

R, RS, GAMMA = 0.15, 0.1, 0.4
RA = R + RS


def half_diagonal(lidar: Lidar3D) -> float:
    """δ_c: every direction lies within this angle of a beam (half a cell's diagonal)."""
    return 0.5 * math.radians(math.hypot(360.0 / lidar.n_azimuth, 180.0 / (lidar.n_elevation - 1)))


D_FACTOR = 3.0
"""d_scan − d ≤ D_FACTOR·d·tan δ_c.  The beam nearest to the direction of Π passes within
d·tan δ_c of Π; on a face (smooth or flat) the range excess is second order (dδ²/2), but
at an edge or vertex that beam lands on a face inclined at β to it and reads about
d·tan δ_c·tan β too long.  No bound holds for every convex shape (a needle's tip can slip
between beams); D_FACTOR = 3 covers faces up to 71.6° from the beam (measured on these
worlds: ≤ 2.1 at 1°, 2.2 at 2°, 2.5 at 4°)."""

LANDING_FACTOR = 2.0
"""The landing decision seg_d < ra agrees with the map's unless the map's seg_d lies in
[ra − m, ra), m = LANDING_FACTOR·(ra + γ)·tan δ_c: the sampled ∂O_c reaches the capsule
D_ra(Ls(x, 0)) only up to the beam spacing at the range of its deepest point (measured:
m ≤ 0.016 m at 2° and 4°, against 0.032 and 0.064 m allowed)."""

NEAR_WHOLE = 1.2
"""Every return of O_k nearer than NEAR_WHOLE·d lies in ∂O_c (measured ≥ 1.28: the
pieces of O_k cut off from i*'s cluster are single grazing beams at the silhouette)."""


def band_world(seed: int, workspace: str | None) -> World:
    rng = np.random.default_rng(seed)
    return random_convex_world_3d(
        rng,
        n_obstacles=8,
        extent=6.0,
        size=(0.4, 1.8),
        min_separation=2.0 * (RA + GAMMA) + 0.05,
        target_clearance=RA + GAMMA + 0.3,
        workspace=workspace,
    )


def band_points(world: World, n: int, seed: int) -> list[np.ndarray]:
    """n positions in the γ-band of an obstacle, outside the band of the workspace."""
    rng = np.random.default_rng([seed, 7])
    per = MapPerception3D(world)
    out: list[np.ndarray] = []
    while len(out) < n:
        x = rng.uniform(-6.0, 6.0, 3)
        o = per.observe(x)
        if RA <= o.d <= RA + GAMMA and o.d0 > RA + GAMMA:
            out.append(x)
    return out


def owners(world: World, cloud: PointCloud) -> np.ndarray:
    """The obstacle each return lies on (−1: the workspace boundary, −2: no return)."""
    out = np.full(len(cloud), -2, dtype=np.int64)
    for i in np.flatnonzero(cloud.valid):
        p = cloud.points[i]
        ds = [o.distance(p) for o in world.obstacles]
        j = int(np.argmin(ds)) if ds else -1
        out[i] = j if ds and ds[j] < 1e-6 else -1
    return out


@pytest.mark.parametrize("resolution", [2.0, 4.0])
@pytest.mark.parametrize("seed", range(6))
def test_the_scan_answers_as_the_map_within_the_resolution(seed: int, resolution: float) -> None:
    world = band_world(seed, "box" if seed % 2 else None)
    assert len(world.obstacles) >= 4
    lidar = Lidar3D(4.0, resolution, resolution)
    tan_dc = math.tan(half_diagonal(lidar))
    per = ScanPerception3D(R, RS, GAMMA, conservative=False)
    bounded = ScanPerception3D(R, RS, GAMMA)
    exact = MapPerception3D(world)
    margin = LANDING_FACTOR * (RA + GAMMA) * tan_dc
    for x in band_points(world, 25, seed):
        m = exact.observe(x)
        cloud = lidar.scan(world.scene, x)
        o = per.observe_cloud(cloud, x)
        # the landing bound: below the map's seg_d where the path comes nearer O_k than
        # x (tests/perception/test_scan3d_bound.py), the raw minimum minus at most e(Rs)
        low, raw = bounded.segment_distances(cloud, x)
        assert raw == o.seg_d and low <= raw
        if m.seg_d < m.d - 1e-9:
            assert low <= m.seg_d + 1e-9, (low, m.seg_d)
        assert low >= raw - landing_bound(4.0, *grid_spacing(lidar.directions), 0.0) - 1e-12
        assert o.k >= 0 and o.n_closest == 1 and o.d0 == math.inf
        # d: exact from below, the resolution bound from above
        assert o.d >= m.d - 1e-9
        assert o.d - m.d <= D_FACTOR * m.d * tan_dc, (o.d, m.d)
        # Π: a point of O_k, within √(d_scan² − d²) of the true Π (supporting half-space)
        pi = np.array((o.px, o.py, o.pz))
        assert world.obstacles[m.k].distance(pi) <= 1e-6
        assert np.linalg.norm(pi - (m.px, m.py, m.pz)) <= math.sqrt(o.d**2 - m.d**2) + 1e-6
        # seg_d: ∂O_c ⊂ O_k, so never below the map's; the landing test agrees outside
        # the margin
        assert o.seg_d >= m.seg_d - 1e-9
        if m.seg_d >= RA:
            assert o.seg_d >= RA
        if m.seg_d < RA - margin:
            assert o.seg_d < RA, (m.seg_d, o.seg_d, margin)
        # the clusters: none mixes two obstacles; ∂O_c holds O_k's near returns
        labels, nearest = per.clusters(cloud, x)
        own = owners(world, cloud)
        for lab in np.unique(labels[labels >= 0]):
            assert len(np.unique(own[labels == lab])) == 1
        assert np.all(own[labels == nearest] == m.k)
        near_k = (own == m.k) & (cloud.ranges <= NEAR_WHOLE * m.d)
        assert np.all(labels[near_k] == nearest)


def test_clusters_and_points_are_consistent_with_the_observation() -> None:
    world = band_world(1, "box")
    x = band_points(world, 1, 1)[0]
    lidar = Lidar3D(4.0, 2.0, 2.0)
    cloud = lidar.scan(world.scene, x)
    per = ScanPerception3D(R, RS, GAMMA)
    o = per.observe_cloud(cloud, x)
    labels, nearest = per.clusters(cloud, x)
    assert nearest == o.k
    assert not labels.flags.writeable
    assert np.all((labels >= 0) == cloud.valid)
    # labels number the clusters in the order of their first beam
    firsts = [int(np.flatnonzero(labels == lab)[0]) for lab in range(labels.max() + 1)]
    assert firsts == sorted(firsts)
    pts = per.closest_obstacle_points(cloud, x)
    np.testing.assert_allclose(pts, cloud.points[labels == nearest])
    # seg_d and d from those points, in plain numpy
    xx = float(x @ x)
    t = np.clip(-((pts - x) @ x) / xx, 0.0, 1.0)
    foot = (1.0 - t)[:, None] * x[None, :]
    seg_i = np.linalg.norm(pts - foot, axis=1)
    low, raw = per.segment_distances(cloud, x)
    assert raw == pytest.approx(float(np.min(seg_i)), abs=1e-12)
    # the landing bound (no dropped beams, σ = 0): e_i = r_i·2 sin(D_i/2)/sin θ_min with
    # D_i the cell diagonal at beam i's ring
    d_az, d_el = grid_spacing(lidar.directions)
    u = cloud.directions[labels == nearest]
    r = cloud.ranges[labels == nearest]
    diag = np.hypot(d_az * np.hypot(u[:, 0], u[:, 1]), d_el)
    e = r * 2.0 * np.sin(diag / 2.0) / math.sin(math.radians(DEFAULT_FEATURE_ANGLE_DEG))
    assert o.seg_d == low == pytest.approx(max(float(np.min(seg_i - e)), 0.0), abs=1e-12)
    assert o.d == pytest.approx(float(np.nanmin(cloud.ranges)), abs=0.0)


# -- clustering: two close obstacles, one obstacle whole, dropped and empty beams ---------


def two_balls(gap_between: float) -> World:
    c = 1.0 + 0.5 * gap_between
    return World((Sphere((-c, 0.0, 3.0), 1.0), Sphere((c, 0.0, 3.0), 1.0)), dimension=3)


def test_two_obstacles_barely_more_than_2r_apart_are_two_clusters() -> None:
    """Assumption 5.1 lets two obstacles come as close as 2r + (a little); the default gap
    2(ra + γ) stays below their distance for every admissible rs and γ (γ < r̄s − rs)."""
    r = 0.3
    dist = 2.0 * r + 0.05
    world = two_balls(dist)
    from hybridnav.control.convex3d import params_for_start

    rs_bar = world.rs_bar(r)
    rs = 0.5 * rs_bar
    gamma = 0.999 * (rs_bar - rs)  # the largest admissible γ: the largest default gap
    p = params_for_start(world, r, rs, {"gamma": gamma}, (0.0, 0.9, 13.0))
    per = ScanPerception3D(r, p.rs, p.gamma)
    assert per.gap < dist
    lidar = Lidar3D(6.0, 1.0, 1.0)
    # from between them (beams through the gap see nothing), and from where one ball
    # peeks out behind the other's silhouette (neighbouring beams hit both)
    for x, straddle in (((0.0, 0.9, 3.0), False), ((-3.5, 1.2, 3.0), True)):
        xv = np.array(x)
        cloud = lidar.scan(world.scene, xv)
        labels, _ = per.clusters(cloud, xv)
        own = owners(world, cloud)
        assert set(np.unique(own)) == {-2, 0, 1}
        for k in (0, 1):
            assert len(np.unique(labels[own == k])) == 1
        assert labels[own == 0][0] != labels[own == 1][0]
        if straddle:  # a gap wider than the balls' spacing merges them: the test can fail
            wide = ScanPerception3D(r, p.rs, p.gamma, cluster_gap=5.0)
            merged, _ = wide.clusters(cloud, xv)
            assert len(np.unique(merged[cloud.valid])) == 1


def test_equidistant_obstacles_give_two_closest_points() -> None:
    world = two_balls(1.4)
    x = np.array((0.0, 0.0, 3.0))
    per = ScanPerception3D(R, RS, GAMMA)
    o = per.observe_cloud(Lidar3D(2.0, 1.0, 1.0).scan(world.scene, x), x)
    assert o.n_closest == 2
    assert o.d == pytest.approx(0.7, abs=2e-3)
    assert per.observe_cloud(Lidar3D(2.0, 1.0, 1.0).scan(world.scene, x + 0.05), x + 0.05)[5] == 1


@pytest.mark.parametrize(
    "shape",
    [
        Box3D((-1.5, -0.4, 1.0), (1.5, 0.4, 1.6)),
        Ellipsoid((0.0, 0.0, 1.6), (2.0, 0.6, 0.5)),
        Polytope(
            [(-1.5, -1.0, 1.0), (1.5, -1.0, 1.0), (0.0, 1.5, 1.0), (0.2, 0.0, 2.5), (0.0, 0.3, 0.9)]
        ),
    ],
    ids=["box", "ellipsoid", "polytope"],
)
@pytest.mark.parametrize("resolution", [2.0, 4.0])
def test_one_obstacle_stays_whole(shape: Any, resolution: float) -> None:
    """Seen from 0.5 m with Rs = 4 m, faces at grazing incidence included."""
    world = World((shape,), dimension=3)
    per = ScanPerception3D(R, RS, GAMMA)
    lidar = Lidar3D(4.0, resolution, resolution)
    for x in ([0.3, 0.1, 0.35], [1.9, 0.0, 1.0], [0.0, -1.0, 1.3]):
        xv = np.array(x)
        cloud = lidar.scan(world.scene, xv)
        assert cloud.valid.sum() > 50
        labels, nearest = per.clusters(cloud, xv)
        assert set(np.unique(labels)) == {-1, 0} and nearest == 0, x


def test_dropped_beams_are_skipped() -> None:
    world = two_balls(1.0)
    x = np.array((0.0, 1.0, 3.0))
    per = ScanPerception3D(R, RS, GAMMA)
    lidar = Lidar3D(3.0, 2.0, 2.0)
    clean = lidar.scan(world.scene, x)
    own = owners(world, clean)
    o_clean = per.observe_cloud(clean, x)
    # random dropouts (30 %): still one cluster per obstacle
    noisy = Lidar3D(3.0, 2.0, 2.0, dropout=0.3).scan(world.scene, x, np.random.default_rng(5))
    assert np.isnan(noisy.ranges).sum() > 0.2 * len(noisy)
    labels, _ = per.clusters(noisy, x)
    for k in (0, 1):
        assert len(np.unique(labels[(own == k) & noisy.valid])) == 1
    # a whole ring and a whole column of NaN through the middle of each ball: walked
    # past (without the skipping, each ball falls apart into four pieces)
    r = clean.ranges.copy().reshape(lidar.n_elevation, lidar.n_azimuth)
    for ball in world.obstacles:
        u = (np.array(ball.center) - x) / np.linalg.norm(np.array(ball.center) - x)
        e0, a0 = divmod(int(np.argmax(lidar.directions @ u)), lidar.n_azimuth)
        r[e0, :] = np.nan
        r[:, a0] = np.nan
    cut = PointCloud(clean.origin, clean.directions, r.ravel(), clean.range_max)
    labels, _ = per.clusters(cut, x)
    for k in (0, 1):
        assert len(np.unique(labels[(own == k) & cut.valid])) == 1
    # the minimum and the nearest cluster's seg_d ignore dropped beams; when the beam of
    # the minimum itself is dropped, the next closest return takes its place
    o_cut = per.observe_cloud(cut, x)
    assert o_cut.k >= 0 and o_cut.d >= o_clean.d
    drop_min = clean.ranges.copy()
    drop_min[int(np.argmin(clean.ranges))] = np.nan
    o_drop = per.observe_cloud(PointCloud(x, clean.directions, drop_min, 3.0), x)
    assert o_clean.d <= o_drop.d <= o_clean.d + 0.01


def test_beams_without_a_return_split_and_empty_clouds() -> None:
    lidar = Lidar3D(3.0, 4.0, 4.0)
    n = lidar.n_beams
    per = ScanPerception3D(R, RS, GAMMA)
    x = np.zeros(3)
    empty = (math.inf, -1, 0, math.inf, math.inf)
    for ranges in (np.full(n, np.inf), np.full(n, np.nan), np.full(n, 3.5)):
        o = per.observe_cloud(PointCloud(x, lidar.directions, ranges, 3.0), x)
        assert (o.d, o.k, o.n_closest, o.seg_d, o.d0) == empty
        assert math.isnan(o.px) and math.isnan(o.py) and math.isnan(o.pz)
        labels, nearest = per.clusters(PointCloud(x, lidar.directions, ranges, 3.0), x)
        assert nearest == -1 and np.all(labels == -1)
    # two returns on one ring, 0.05 m apart, with a +inf beam between them: not joined
    # (the +inf says the space between is empty); with a NaN between them: joined
    ring = lidar.n_elevation // 2
    base = ring * lidar.n_azimuth
    for between, joined in ((np.inf, False), (np.nan, True)):
        ranges = np.full(n, np.inf)
        ranges[base] = ranges[base + 2] = 0.5
        ranges[base + 1] = between
        labels, _ = per.clusters(PointCloud(x, lidar.directions, ranges, 3.0), x)
        assert (labels[base] == labels[base + 2]) == joined
    # an obstacle partly beyond the range: the part seen is one cluster
    world = World((Box3D((0.4, -3.0, -3.0), (0.8, 3.0, 3.0)),), dimension=3)
    cloud = Lidar3D(1.0, 2.0, 2.0).scan(world.scene, x)
    assert np.isinf(cloud.ranges).sum() > 0 and cloud.valid.sum() > 100
    labels, nearest = per.clusters(cloud, x)
    assert set(np.unique(labels)) == {-1, 0} and nearest == 0


def test_the_minimiser_count_is_capped() -> None:
    """At the centre of a ball-shaped room every beam is a closest point."""
    lidar = Lidar3D(3.0, 4.0, 4.0)
    x = np.zeros(3)
    ranges = np.full(lidar.n_beams, 1.0)
    per = ScanPerception3D(0.05, 0.05, 0.1)  # gap 0.4, the room's radius 1
    o = per.observe_cloud(PointCloud(x, lidar.directions, ranges, 3.0), x)
    assert 2 <= o.n_closest <= MAX_CLOSEST_COUNT


# -- the workspace boundary: d0 = inf, and what it means for J_0 and J_1 --------------------


def test_the_workspace_boundary_is_seen_as_an_obstacle_and_never_lands() -> None:
    """In a bounded W the scan sees O_0's points like an obstacle's (d0 is always inf):
    near the wall d ≈ d(x, O_0) and k ≥ 0, but seg_d ≥ ra (the distance to O_0 is concave
    along Ls(x, 0)), so J_0 never fires there, as with the map.  J_1's term
    N_γ(D_ra(O_0)) is then never decided through d0: a state in m = 1 in the wall's band
    flows instead of jumping (unless ER^h) — a state avoidance never reaches (Lemma D.1,
    Remark 5.3; checked along the runs in tests/control/test_convex3d_lidar.py)."""
    ws = Workspace3D(Box3D((-4.0, -4.0, -4.0), (4.0, 4.0, 4.0)))
    world = World((Sphere((-2.0, 2.0, 0.0), 0.5),), ws)
    params = Convex3DParams(R, RS, GAMMA, 0.2, 0.1, 0.05, 1.0, 1.0)
    ctrl = HybridConvex3D(params)
    per = ScanPerception3D(R, RS, GAMMA)
    exact = MapPerception3D(world)
    lidar = Lidar3D(1.0, 2.0, 2.0)
    rng = np.random.default_rng(0)
    hits = 0
    for _ in range(200):
        x = rng.uniform(-3.7, 3.7, 3)
        m = exact.observe(x)
        if not (RA <= m.d0 <= RA + GAMMA) or m.d < RA + GAMMA:
            continue
        hits += 1
        o = per.observe_cloud(lidar.scan(world.scene, x), x)
        assert o.k >= 0 and o.d0 == math.inf
        assert m.d0 - 1e-9 <= o.d <= m.d0 + D_FACTOR * m.d0 * math.tan(half_diagonal(lidar))
        assert o.seg_d >= RA
        # m = 0: outside J_0, inside F_0 — with the scan as with the map
        assert not ctrl.jump_set_0(x, o) and ctrl.flow_set_0(x, o)
        assert not ctrl.jump_set_0(x, m) and ctrl.flow_set_0(x, m)
        # m = 1 without progress (h = x): the map's J_1 holds through d0; the scan's does
        # not (the documented difference of d0 = inf)
        q = State3D(1, tuple(x), (0.0, 0.0, 1.0), 1.0)
        assert ctrl.in_jump_set(x, q, m)
        assert not ctrl.in_jump_set(x, q, o) and ctrl.in_flow_set(x, q, o)
    assert hits > 20


# -- the sensing radius: what Algorithm 5 cannot see ----------------------------------------


def test_a_landing_beyond_the_sensing_radius_is_missed() -> None:
    """A large ball whose capsule intersection lies farther than Rs: the map lands, a scan
    with Rs = 1 m (the thesis's) does not, one with Rs = 3 m does.  (Algorithm 5 decides
    on ∂O within Rs; the robot then lands later, closer to the obstacle.)"""
    big, depth, rho = 50.0, 0.15, 0.15  # radius, seg_d of the map, ϱ(x)
    dist = big + depth
    along = math.sqrt((big + RA + rho) ** 2 - dist**2)
    world = World((Sphere((8.0, -dist, 0.0), big),), dimension=3)
    x = np.array((8.0 + along, 0.0, 0.0))
    m = MapPerception3D(world).observe(x)
    assert m.seg_d == pytest.approx(depth) and m.d == pytest.approx(RA + rho)
    per = ScanPerception3D(R, RS, GAMMA)
    near = per.observe_cloud(Lidar3D(1.0, 2.0, 2.0).scan(world.scene, x), x)
    far = per.observe_cloud(Lidar3D(3.0, 2.0, 2.0).scan(world.scene, x), x)
    assert m.seg_d < RA and near.seg_d >= RA and far.seg_d < RA


# -- the simulated sensor, the grid, the arguments --------------------------------------------


def test_simulated_perception_scans_the_true_world() -> None:
    world = band_world(2, None)
    lidar = Lidar3D(1.0, 4.0, 4.0, noise_std=0.01)
    per = ScanPerception3D(R, RS, GAMMA)
    sim = SimulatedScanPerception3D(world, lidar, per, np.random.default_rng(3))
    assert sim.last_cloud is None
    x = band_points(world, 1, 2)[0]
    o = sim.observe(x)
    assert sim.last_cloud is not None and sim.last_position is not None
    assert o == per.observe_cloud(sim.last_cloud, x)
    np.testing.assert_array_equal(sim.last_position, x)
    again = SimulatedScanPerception3D(world, lidar, per, np.random.default_rng(3)).observe(x)
    assert again == o  # randomness only from the generator
    from hybridnav.geometry import Disk

    with pytest.raises(ValueError, match="3D"):
        SimulatedScanPerception3D(
            World((Disk((0.0, 3.0), 1.0),)), lidar, per, np.random.default_rng()
        )


def test_grid_shape() -> None:
    for lid in (
        Lidar3D(1.0, 1.0, 180 / 63),
        Lidar3D(1.0, 4.0, 4.0),
        Lidar3D(1.0, 10.0, 5.0, -15, 15),
    ):
        assert grid_shape(lid.directions) == (lid.n_elevation, lid.n_azimuth)
    single = Lidar3D(1.0, 2.0, 1.0, 0.0, 0.0)
    assert grid_shape(single.directions) == (1, 180)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(100, 3))
    with pytest.raises(ValueError, match="grid"):
        grid_shape(u / np.linalg.norm(u, axis=1, keepdims=True))
    with pytest.raises(ValueError, match="grid"):
        grid_shape(Lidar3D(1.0, 4.0, 4.0).directions[::-1])


def test_arguments_are_checked() -> None:
    for bad in (
        {"radius": -1.0},
        {"safety_margin": 0.0},
        {"gamma": math.nan},
        {"feature_angle_deg": 0.0},
        {"feature_angle_deg": 91.0},
        {"noise_sigmas": -1.0},
        {"noise_std": math.inf},
    ):
        kw: dict[str, Any] = {"radius": R, "safety_margin": RS, "gamma": GAMMA, **bad}
        with pytest.raises(ValueError):
            ScanPerception3D(**kw)
    with pytest.raises(ValueError, match="cluster_gap"):
        ScanPerception3D(R, RS, GAMMA, cluster_gap=0.0)
    per = ScanPerception3D(R, RS, GAMMA)
    assert per.gap == pytest.approx(2.0 * (RA + GAMMA)) and per.ra == pytest.approx(RA)
    assert "cluster_gap" in repr(per)
