"""ScanPerception: Algorithm 2's answers from one scan, checked against hand-built scans,
against the exact map (MapPerception) and against the literal rectangle test (3.41)–(3.42).

Scans are exact (noiseless ``Lidar2D`` / ``Scene2D.ray_cast``), edited by hand where a
test needs a dropped or empty beam.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray
from shapely import LineString
from shapely.ops import nearest_points

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Workspace
from hybridnav.perception import (
    MapPerception,
    ScanPerception,
    SimulatedScanPerception,
    distance_to_path,
    rectangle_hit,
)
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.world import World

# -- scans -----------------------------------------------------------------------------------


def make_lidar(range_max: float, n_beams: int) -> Lidar2D:
    """A noiseless 360° LiDAR with n_beams beams from −π."""
    return Lidar2D(range=range_max, resolution_deg=360.0 / n_beams)


def scan_of(
    obstacles: list[Disk | Ellipse | Polygon | Box],
    x: tuple[float, float],
    n: int = 720,
    range_max: float = 20.0,
    workspace: Workspace | None = None,
    angle_min: float = -math.pi,
) -> LaserScan:
    """An exact 360° scan (heading 0) whose first beam has bearing ``angle_min``."""
    inc = 2.0 * math.pi / n
    ranges = Scene2D(obstacles, workspace).ray_cast(x[0], x[1], angle_min, inc, n, range_max)
    return LaserScan(angle_min, inc, ranges, range_max)


P = ScanPerception(0.1, 0.05, 0.05)  # ra = 0.15, gap = 2(ra + γ) = 0.4

# -- segmentation (3.39) ---------------------------------------------------------------------


def test_defaults() -> None:
    p = ScanPerception(0.3, 0.1, 0.2)
    assert p.gap == pytest.approx(2 * (0.3 + 0.1 + 0.2))
    assert p.tie == 5e-3
    q = ScanPerception(0.3, 0.1, 0.2, segment_gap=0.25, tie_tolerance=0.0)
    assert (q.gap, q.tie) == (0.25, 0.0)
    with pytest.raises(ValueError):
        ScanPerception(0.3, 0.0, 0.2)
    with pytest.raises(ValueError):
        ScanPerception(0.3, 0.1, 0.2, segment_gap=-1.0)


def test_two_close_obstacles_give_two_segments() -> None:
    # two disks 0.5 apart (> 2r = 0.2 and > the gap 0.4), the far one partly behind
    a = Disk((2.0, 0.0), 0.5)
    b = Disk((2.0, 1.5), 0.5)  # d(a, b) = 0.5
    x = (0.0, -2.0)  # from here b's lower part shows just behind a's shadow edge
    scan = scan_of([a, b], x)
    seg = P.segment(scan, np.array(x))
    assert seg.n_segments == 2
    on_a = np.abs(np.hypot(*(seg.points - a.center).T) - 0.5) < 1e-9
    on_b = np.abs(np.hypot(*(seg.points - b.center).T) - 0.5) < 1e-9
    assert set(seg.labels[on_a]) == {seg.nearest} and len(set(seg.labels[on_b])) == 1
    assert set(seg.labels[on_a]).isdisjoint(seg.labels[on_b])
    # the two angular intervals are adjacent (no empty beam between): the shadow edge of
    # a meets b, and only the distance of the points tells them apart
    lab = seg.labels
    assert np.any((lab[:-1] >= 0) & (lab[1:] >= 0) & (lab[:-1] != lab[1:]))
    # a gap larger than their separation (violating Assumption 3.1's bound) merges them
    wide = ScanPerception(0.1, 0.05, 0.05, segment_gap=1.0)
    assert wide.segment(scan, np.array(x)).n_segments == 1


def test_obstacle_across_the_seam_is_one_segment() -> None:
    disk = Disk((-3.0, 0.0), 1.0)  # straddles the bearing ±π
    x = (0.0, 0.0)
    scan = scan_of([disk], x)
    assert np.isfinite(scan.ranges[0]) and np.isfinite(scan.ranges[-1])
    seg = P.segment(scan, np.array(x))
    assert seg.n_segments == 1 and seg.nearest == 0
    pts = seg.boundary(0)
    assert len(pts) == int(np.sum(np.isfinite(scan.ranges)))
    # in beam order across the seam: the bearings of the points rise one increment a step
    bearings = np.unwrap(np.arctan2(pts[:, 1], pts[:, 0]))
    assert np.allclose(np.diff(bearings), scan.angle_increment)
    # θ* is the beam at ±π, Π = (−2, 0)
    obs = P.observe_scan(scan, np.array(x))
    assert obs.d == pytest.approx(2.0, abs=1e-9) and obs.k == 0
    assert (obs.px, obs.py) == pytest.approx((-2.0, 0.0), abs=1e-9)
    # a scan whose FOV stops short of the seam does not join: two segments
    n = len(scan)
    part = LaserScan(scan.angle_min, scan.angle_increment, scan.ranges[: n - 2], 20.0)
    assert P.segment(part, np.array(x)).n_segments == 2
    # the same scene with the seam elsewhere: same answers
    obs2 = P.observe_scan(scan_of([disk], x, angle_min=0.0), np.array(x))
    assert obs2.d == pytest.approx(obs.d) and obs2.seg_d == pytest.approx(obs.seg_d)


def test_an_empty_beam_splits_and_dropped_beams_do_not() -> None:
    disk = Disk((3.0, 0.0), 1.0)
    x = np.array((0.0, 0.0))
    scan = scan_of([disk], (0.0, 0.0))
    hits = np.flatnonzero(np.isfinite(scan.ranges))
    mid = hits[len(hits) // 2]
    assert P.segment(scan, x).n_segments == 1

    r = scan.ranges.copy()
    r[mid] = np.inf  # nothing there: a split
    seg = P.segment(LaserScan(scan.angle_min, scan.angle_increment, r, 20.0), x)
    assert seg.n_segments == 2 and seg.labels[mid] == -1

    for dropped in ([mid], [mid - 1, mid, mid + 1]):  # single and short NaN runs
        r = scan.ranges.copy()
        r[dropped] = np.nan
        s2 = LaserScan(scan.angle_min, scan.angle_increment, r, 20.0)
        seg = P.segment(s2, x)
        assert seg.n_segments == 1 and np.all(seg.labels[dropped] == -1)
        assert P.observe_scan(s2, x).d == pytest.approx(2.0, abs=1e-3)

    # a long NaN run whose two sides are farther apart than the gap does split
    r = scan.ranges.copy()
    r[mid - 10 : mid + 10] = np.nan  # 20 beams of 0.5° at ~2 m: ≈ 0.35 m < 0.4, joined
    r2 = scan.ranges.copy()
    r2[mid - 20 : mid + 20] = np.nan  # ≈ 0.7 m > 0.4
    assert P.segment(LaserScan(scan.angle_min, scan.angle_increment, r, 20.0), x).n_segments == 1
    assert P.segment(LaserScan(scan.angle_min, scan.angle_increment, r2, 20.0), x).n_segments == 2
    # −inf (too close, REP 117) and readings below range_min are dropped beams too
    r = scan.ranges.copy()
    r[mid] = -np.inf
    r[mid + 1] = 0.01
    s3 = LaserScan(scan.angle_min, scan.angle_increment, r, 20.0, range_min=0.05)
    seg = P.segment(s3, x)
    assert seg.n_segments == 1 and seg.labels[mid] == seg.labels[mid + 1] == -1


def test_workspace_walls_only() -> None:
    room = Workspace(Box((-3.0, -3.0), (3.0, 3.0)))
    x = np.array((0.0, 0.0))
    # every wall within range: one segment all around (the seam joined)
    seg = P.segment(scan_of([], (0.0, 0.0), range_max=10.0, workspace=room), x)
    assert seg.n_segments == 1 and np.all(seg.labels == 0)
    assert len(seg.boundary(0)) == 720
    # corners beyond range: four wall segments; the centre is equidistant from the four
    scan = scan_of([], (0.0, 0.0), range_max=4.0, workspace=room)
    seg = P.segment(scan, x)
    assert seg.n_segments == 4
    obs = P.observe_scan(scan, x)
    assert obs.d == pytest.approx(3.0) and obs.n_closest == 4 and obs.k == seg.nearest
    # off centre: one nearest wall, unique
    obs = P.observe_scan(
        scan_of([], (1.0, 0.5), range_max=4.0, workspace=room), np.array((1.0, 0.5))
    )
    assert obs.d == pytest.approx(2.0) and obs.n_closest == 1 and obs.px == pytest.approx(3.0)
    # a convex workspace's wall never blocks the straight path: seg_d ≥ ra
    assert obs.seg_d >= P.ra


@pytest.mark.parametrize("value", [np.inf, np.nan])
def test_empty_scan(value: float) -> None:
    scan = LaserScan(-math.pi, math.pi / 180, np.full(360, value), 5.0)
    x = np.array((1.0, 2.0))
    obs = P.observe_scan(scan, x)
    assert obs.d == math.inf and obs.k == -1 and obs.n_closest == 0 and obs.seg_d == math.inf
    assert math.isnan(obs.px) and math.isnan(obs.py)
    seg = P.segment(scan, x)
    assert (seg.n_segments, seg.theta_star, seg.nearest) == (0, -1, -1)
    assert np.all(seg.labels == -1) and np.all(np.isnan(seg.points))
    with pytest.raises(IndexError):
        seg.boundary(0)


def test_heading_rotates_bearings_into_the_world_frame() -> None:
    obstacles: list[Disk | Ellipse | Polygon | Box] = [
        Box((1.0, -0.5), (2.0, 0.5)),
        Ellipse((-1.0, 2.5), (1.0, 0.4), 0.3),
    ]
    x = np.array((-0.5, 0.2))
    scene = Scene2D(obstacles)
    want = MapPerception(World(tuple(obstacles))).observe(x)
    for heading in (0.0, 0.7, -2.9):
        scan = make_lidar(20.0, 3600).scan(scene, x, heading=heading)
        obs = P.observe_scan(scan, x, heading)
        assert obs.d == pytest.approx(want.d, abs=5e-3)
        assert math.hypot(obs.px - want.px, obs.py - want.py) < 1e-2
    # the wrong heading gives a wrong Π (the test can fail)
    scan = make_lidar(20.0, 3600).scan(scene, x, heading=0.7)
    obs = P.observe_scan(scan, x, 0.0)
    assert math.hypot(obs.px - want.px, obs.py - want.py) > 0.1


def test_segmentation_and_observation_agree() -> None:
    rng = np.random.default_rng(3)
    world = random_convex_world_2d(rng, n_obstacles=8, extent=8.0)
    sensor = make_lidar(6.0, 360)
    per = ScanPerception(0.3, 0.1, 0.2)
    for x in random_free_points(rng, world, 30, 8.0, per.ra):
        scan = sensor.scan(world.scene, x)
        obs = per.observe_scan(scan, x)
        seg = per.segment(scan, x)
        if obs.k < 0:
            assert seg.nearest == -1
            continue
        assert seg.nearest == obs.k
        assert tuple(seg.points[seg.theta_star]) == pytest.approx((obs.px, obs.py), abs=1e-12)
        assert obs.seg_d == pytest.approx(distance_to_path(seg.boundary(obs.k), x), abs=1e-9)
        # labels 0..n−1 all used; unlabelled beams are exactly those without a return
        assert set(seg.labels[seg.labels >= 0]) == set(range(seg.n_segments))
        assert np.array_equal(seg.labels >= 0, scan.valid)


def test_noise_and_dropouts_do_not_change_the_segmentation() -> None:
    """σ = 50 mm range noise (Fig. 3.8) and 10 % dropped beams: the same segments as the
    noiseless scan, and one minimiser (the scatter near Π is one cluster)."""
    sp = ScanPerception(0.3, 0.1, 0.2)
    clean = Lidar2D(range=6.0, resolution_deg=0.5)
    noisy = Lidar2D(range=6.0, resolution_deg=0.5, noise_std=0.05, dropout=0.1)
    n_seen = 0
    for seed in range(5):
        rng = np.random.default_rng(seed)
        world = random_convex_world_2d(rng, n_obstacles=8, extent=8.0)
        for x in random_free_points(rng, world, 20, 8.0, sp.ra):
            want = sp.segment(clean.scan(world.scene, x), x)
            scan = noisy.scan(world.scene, x, rng=rng)
            assert sp.segment(scan, x).n_segments == want.n_segments
            obs = sp.observe_scan(scan, x)
            assert obs.n_closest == (1 if want.n_segments else 0)
            n_seen += want.n_segments
    assert n_seen > 50


# -- agreement with the exact map ------------------------------------------------------------

RES_DEG = 0.1
R, RS, GAMMA = 0.3, 0.1, 0.2  # ra = 0.4; 2(ra + γ) = 1.2 < min_separation 1.5


def _min_vertex_angle(world: World) -> float:
    """The smallest interior angle of the world's polygons and boxes (π if none)."""
    best = math.pi
    for o in world.obstacles:
        if isinstance(o, Polygon | Box):
            v = o.vertex_array
            a = np.roll(v, 1, axis=0) - v
            b = np.roll(v, -1, axis=0) - v
            cos = np.sum(a * b, axis=1) / (np.hypot(*a.T) * np.hypot(*b.T))
            best = min(best, float(np.min(np.arccos(np.clip(cos, -1.0, 1.0)))))
    return best


def _angular_bound(d: float, dtheta: float, vertex_angle: float) -> float:
    """The stated error bound of the scan's d (3.35): d·Δθ·max(1, cot(α/2)).

    Some beam lies within Δθ/2 of the direction of Π.  On a face of curvature radius ρ_c
    its range exceeds d by ≈ d(d + ρ_c)Δθ²/(8ρ_c): second order, below dΔθ unless
    ρ_c < dΔθ/8.  When Π is a vertex of interior angle α, the edge that makes the larger
    angle δ ≥ α/2 with the line of sight is hit by a beam at most Δθ off it, at range
    d·sin δ / sin(δ − Δθ) ≈ d(1 + Δθ·cot δ): first order, ≤ dΔθ·cot(α/2) (for Δθ ≪ α).
    """
    return d * dtheta * max(1.0, 1.05 / math.tan(0.5 * vertex_angle))


def _path_margin(
    obstacle: Disk | Ellipse | Polygon | Box, x: NDArray[np.float64], scan: LaserScan
) -> float:
    """The stated bound on seg_d(scan) − d(Ls(x, 0), O_k): |p − q*| + 1e-4.

    q* is the closest point of O_k to the path Ls(x, 0).  It is visible from x (its
    outward normal points at the path, hence towards x), so it lies between two
    consecutive beams; p is the nearer of their scan points that hit (one may miss when
    q* is a silhouette point, as it often is: a corner the path grazes).  d(·, Ls) is
    1-Lipschitz, so seg_d(scan) ≤ d(p, Ls) ≤ d(q*, Ls) + |p − q*|.  To first order
    |p − q*| ≤ ρΔθ/cos α (ρ = |x − q*|, α the angle of incidence).  q* is located on a
    polygonised copy of O_k (exact for polygons, ~1e-5·R off for disks and ellipses,
    hence the 1e-4).
    """
    q = nearest_points(obstacle.to_shapely(256).boundary, LineString([x, (0.0, 0.0)]))[0]
    th = math.atan2(q.y - x[1], q.x - x[0])
    j = math.floor((th - scan.angle_min) / scan.angle_increment)
    pts = scan.points(x)[[j % len(scan), (j + 1) % len(scan)]]
    dist = np.hypot(pts[:, 0] - q.x, pts[:, 1] - q.y)
    return float(np.nanmin(dist)) + 1e-4 if np.isfinite(dist).any() else math.inf


def _projection_bound(d_scan: float, d: float) -> float:
    """|λ(x, θ*) − Π| ≤ √(d_scan² − d²): λ(x, θ*) lies in O, hence in the supporting
    half-plane at Π, and within d_scan of x; that cap of the half-plane has radius
    √(d_scan² − d²) around Π."""
    return math.sqrt(max(d_scan * d_scan - d * d, 0.0))


@pytest.mark.parametrize("seed", range(12))
def test_agrees_with_map_perception(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    world = random_convex_world_2d(rng, n_obstacles=6, extent=8.0, min_separation=1.5)
    assert world.r_bar > 2 * (R + RS + GAMMA)
    mp = MapPerception(world)
    sp = ScanPerception(R, RS, GAMMA)
    ra = sp.ra
    sensor = Lidar2D(range=40.0, resolution_deg=RES_DEG)
    dtheta = math.radians(RES_DEG)
    alpha = _min_vertex_angle(world)
    assert dtheta < 0.1 * alpha

    # free points anywhere, and points inside the γ-band where the decisions matter
    free = random_free_points(rng, world, 40, 8.0, ra)
    cand = rng.uniform(-8.0, 8.0, (4000, 2))
    dd = world.scene.observe_many(cand)["d"]
    band = cand[(dd >= ra) & (dd <= ra + GAMMA)][:80]
    n_decisions = n_agree = 0
    for x in np.concatenate([free, band]):
        want = mp.observe(x)
        scan = sensor.scan(world.scene, x)
        obs = sp.observe_scan(scan, x)
        # (3.35): every range is at least the true distance; the minimum is within
        # d·Δθ·max(1, cot(α/2))
        assert want.d - 1e-9 <= obs.d <= want.d + _angular_bound(want.d, dtheta, alpha)
        # (3.36): Π = λ(x, θ*), within √(d_scan² − d²) ≤ √(2d²Δθ + d²Δθ²)
        err = math.hypot(obs.px - want.px, obs.py - want.py)
        assert err <= _projection_bound(obs.d, want.d) + 1e-7
        # one minimiser, unless a second obstacle is as near to within the tie tolerance
        # (then both are reported, as they should be)
        second = (
            np.partition(world.scene.distances(*x), 1)[1] if len(world.obstacles) > 1 else np.inf
        )
        if second > want.d + sp.tie + _angular_bound(want.d, dtheta, alpha):
            assert obs.n_closest == 1
        if want.d > ra + GAMMA:
            continue
        # in the band: the straight-path test (3.42) from the scan.  ðO_k ⊂ ∂O_k, so
        # the scan's seg_d never undercuts the map's, and it exceeds it by at most the
        # stated margin (see _path_margin).  Away from that margin the decisions agree.
        n_decisions += 1
        assert obs.seg_d >= want.seg_d - 1e-9
        if want.seg_d == 0.0:  # the path crosses O_k: the beam along it sees the entry
            assert obs.seg_d < min(2 * want.d * dtheta, ra)
            n_agree += 1
            continue
        margin = _path_margin(world.obstacles[want.k], x, scan)
        assert obs.seg_d <= want.seg_d + margin
        if abs(want.seg_d - ra) > margin:
            assert (obs.seg_d < ra) == (want.seg_d < ra)
            n_agree += 1
    assert n_decisions >= 30 and n_agree >= 0.9 * n_decisions


# -- the literal rectangle (3.41)–(3.42) ----------------------------------------------------

coord = st.floats(-6.0, 6.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(
    x=st.tuples(coord, coord),
    ra=st.floats(0.05, 1.0),
    pts=st.lists(st.tuples(coord, coord), min_size=1, max_size=30),
)
def test_rectangle_agrees_with_the_capsule_outside_the_caps(
    x: tuple[float, float], ra: float, pts: list[tuple[float, float]]
) -> None:
    xv = np.array(x)
    p = np.array(pts)
    # the hypotheses of the equivalence: no point in the end caps B(x, ra), B(0, ra)
    p = p[(np.hypot(*(p - xv).T) >= ra) & (np.hypot(*p.T) > ra)]
    if len(p) == 0:
        return
    # points on the rectangle's long sides (|qᵀe| = ra) are in the closed rectangle but
    # not in the open capsule; keep away from that measure-zero boundary
    nx = math.hypot(*x)
    if nx > 0:
        e = np.array((-x[1], x[0])) / nx
        p = p[np.abs(np.abs(p @ e) - ra) > 1e-9]
    if len(p) == 0:
        return
    assert rectangle_hit(p, xv, ra) == (distance_to_path(p, xv) < ra)


def test_rectangle_vertices_and_caps() -> None:
    x = np.array((4.0, 0.0))
    ra = 0.5
    # □(x) = [0, 4] × [−0.5, 0.5]: corners in, just outside out
    assert rectangle_hit([(0.0, 0.5), (4.0, -0.5)], x, ra)
    assert not rectangle_hit([(4.01, 0.0), (-0.01, 0.0), (2.0, 0.51), (np.nan, np.nan)], x, ra)
    # a cap point: inside the capsule (seg_d < ra), outside the rectangle
    cap = np.array([(4.3, 0.0)])
    assert distance_to_path(cap, x) < ra and not rectangle_hit(cap, x, ra)


def test_rectangle_agrees_with_seg_d_on_scans() -> None:
    rng = np.random.default_rng(7)
    sp = ScanPerception(R, RS, GAMMA)
    sensor = make_lidar(10.0, 1440)
    both = 0
    for _ in range(4):
        world = random_convex_world_2d(rng, n_obstacles=8, extent=8.0, min_separation=1.5)
        assert world.target_clearance > sp.ra
        for x in random_free_points(rng, world, 60, 8.0, sp.ra):
            scan = sensor.scan(world.scene, x)
            obs = sp.observe_scan(scan, x)
            if obs.k < 0:
                continue
            seg = sp.segment(scan, x)
            hit = rectangle_hit(seg.boundary(obs.k), x, sp.ra)
            assert hit == (obs.seg_d < sp.ra)
            both += hit
    assert both > 10


# -- the simulated perception ----------------------------------------------------------------


def test_simulated_scan_perception() -> None:
    rng = np.random.default_rng(11)
    world = random_convex_world_2d(rng, n_obstacles=5, extent=6.0)
    sp = ScanPerception(R, RS, GAMMA)
    sim = SimulatedScanPerception(world, make_lidar(30.0, 3600), sp, np.random.default_rng(0))
    assert sim.last_scan is None and sim.last_segmentation is None
    mp = MapPerception(world)
    x = random_free_points(rng, world, 1, 6.0, sp.ra)[0]
    obs = sim.observe(x)
    want = mp.observe(x)
    assert obs.d == pytest.approx(want.d, abs=want.d * math.radians(0.1))
    assert sim.last_scan is not None and len(sim.last_scan) == 3600
    seg = sim.last_segmentation
    assert seg is not None and seg.nearest == obs.k
    assert sim.last_segmentation is seg  # computed once per scan


def test_closed_loop_from_scans_follows_the_map_run() -> None:
    """The chapter-3 controller driven by scans (Algorithm 2) reaches the target, with the
    same jumps and the same clearance as with the exact map."""
    from hybridnav.control.convex2d import params_for_start
    from hybridnav.runner import run_start

    start = (-9.0, 0.5)
    world = random_convex_world_2d(
        np.random.default_rng(1), n_obstacles=6, extent=9.0, blocking=start, n_blocking=2
    )
    p = params_for_start(world, 0.3, None, {}, start)
    by_map = run_start(world, p, start, t_max=300.0, dt=0.02)
    sim = SimulatedScanPerception(
        world, make_lidar(3.0, 360), ScanPerception(p.r, p.rs, p.gamma), np.random.default_rng(0)
    )
    by_scan = run_start(world, p, start, t_max=300.0, dt=0.02, perception=sim)
    assert by_map.status == by_scan.status == "reached"
    assert by_scan.jumps == by_map.jumps >= 2
    assert by_scan.min_clearance >= p.rs - 1e-6
    assert by_scan.path_length == pytest.approx(by_map.path_length, rel=1e-2)


def _smoothed_reference(
    r: NDArray[np.float64], w: int, full: bool, rmax: float, gap: float
) -> NDArray[np.float64]:
    """Beam-by-beam average of the valid neighbours within ``gap``, written plainly."""
    n = len(r)
    out = r.copy()
    for i in range(n):
        if not (math.isfinite(r[i]) and 0.0 <= r[i] <= rmax):
            continue
        vals = []
        for k in range(i - w // 2, i + w // 2 + 1):
            if not 0 <= k < n:
                if not full:
                    continue
                k %= n
            if math.isfinite(r[k]) and 0.0 <= r[k] <= rmax and abs(r[k] - r[i]) <= gap:
                vals.append(r[k])
        out[i] = sum(vals) / len(vals)
    return out


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.sampled_from([3, 5, 7]),
    st.booleans(),
)
def test_smoothing_matches_a_plain_reference(seed: int, w: int, full: bool) -> None:
    """The smoothing kernel averages only returns of the same obstacle, across the 360°
    seam only for a full scan, and leaves beams without a return alone."""
    rng = np.random.default_rng(seed)
    n = 360 if full else 200
    inc = 2.0 * math.pi / 360
    r = rng.uniform(0.5, 3.0, n)
    r[rng.random(n) < 0.1] = np.nan
    r[rng.random(n) < 0.05] = 5.0  # beyond range_max: no return
    scan = LaserScan(-math.pi, inc, r, 4.0)
    p = ScanPerception(0.1, 0.05, 0.05, smoothing_beams=w)
    got = p.smoothed(scan)
    want = _smoothed_reference(r, w, full, 4.0, p.gap)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12, equal_nan=True)
