"""The virtual ring (§4.6, (4.40)–(4.42)): the locally reshaped observation from a scan."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from hybridnav.geometry import Box, Polygon, Scene2D
from hybridnav.geometry.reshaping import reshape
from hybridnav.perception.base import Observation
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.ring2d import (
    RingScanPerception,
    _exhaustive,
    _ring_center_kernel,
    corner_allowance,
    ring_center,
)
from hybridnav.perception.scan2d import ScanPerception
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

LIDAR = Lidar2D(range=3.0, resolution_deg=1.0)
# an L-shaped obstacle whose free side is the quadrant x > 0, y > 0 near the origin corner
L_SHAPE = Polygon([(-3, -3), (3, -3), (3, 0), (0, 0), (0, 3), (-3, 3)])
PER = RingScanPerception(0.3, 0.1, 0.3)  # ra = 0.4, γ = 0.3: vr = 0.7


def test_ring_radius_defaults_to_ra_plus_gamma() -> None:
    assert PER.vr == pytest.approx(0.7)
    assert RingScanPerception(0.3, 0.1, 0.3, ring_radius=0.6).vr == 0.6


def test_single_contact_is_the_raw_scan_answer() -> None:
    """On a straight wall the ring touches once: c is (4.42) and nothing changes."""
    scene = Scene2D([L_SHAPE])
    x = np.array((1.8, 0.5))
    scan = LIDAR.scan(scene, x)
    c, contacts, status = ring_center(scan, x, PER.vr)
    assert status == 1 and contacts == 1
    assert c == pytest.approx((1.8, 0.7), abs=1e-9)
    raw = ScanPerception(0.3, 0.1, 0.3).observe_scan(scan, x)
    assert_raw_answer(PER.observe_scan(scan, x), raw)


def assert_raw_answer(obs: Observation, raw: Observation) -> None:
    """obs is the raw scan's answer, but for seg_d lowered by at most the resolution
    allowance ℓ at ra + γ = 0.7 m (ring2d, "Decision (resolution)")."""
    assert obs._replace(seg_d=raw.seg_d) == raw
    allowance = corner_allowance(0.7, LIDAR.angle_increment, PER.corner_angle)
    assert raw.seg_d - allowance <= obs.seg_d <= raw.seg_d


def test_wedged_ring_in_a_corner() -> None:
    """In the corner the ring sits against both walls, c* = (vr, vr); Π is on its arc Y."""
    scene = Scene2D([L_SHAPE])
    rng = np.random.default_rng(0)
    worst = 0.0
    n = 0
    for x in rng.uniform(0.1, 0.65, (200, 2)):
        if math.hypot(x[0] - 0.7, x[1] - 0.7) > 0.65:
            continue  # deeper in the corner no ring of radius vr holds x (status 3)
        n += 1
        scan = LIDAR.scan(scene, x)
        c, contacts, status = ring_center(scan, x, PER.vr)
        assert status == 2 and contacts == 2
        worst = max(worst, float(np.hypot(*(c - 0.7))))
        o = PER.observe_scan(scan, x)
        t = math.hypot(x[0] - 0.7, x[1] - 0.7)
        assert o.d == pytest.approx(0.7 - t, abs=0.01)
        # Π lies on the ring, between the two contacts (the cone of (4.41))
        assert math.hypot(o.px - c[0], o.py - c[1]) == pytest.approx(0.7, abs=1e-9)
        assert o.px <= c[0] + 1e-9 and o.py <= c[1] + 1e-9
        # the closing is extensive: d(x, O^M) ≤ d(x, O), up to the 5 mm tolerance
        assert o.d <= min(x) + 5e-3
    assert n > 50
    assert worst < 0.01


def test_ring_matches_the_map_reshaping_with_alpha_vr() -> None:
    """Locally, the ring reshapes like M(O_W, vr): distances agree to a centimetre."""
    u = Polygon([(-5, -2.5), (-1.5, -2.5), (-1.5, 2.5), (-5, 2.5), (-5, 1.8), (-2.2, 1.8),
                 (-2.2, -1.8), (-5, -1.8)])
    notch = Polygon([(1.0, -3.0), (4.0, -3.0), (4.0, -1.0), (2.8, -1.0), (2.8, -2.0),
                     (2.2, -2.0), (2.2, -1.0), (1.0, -1.0)])  # a 0.6 m notch < 2vr
    world = World((u, notch))
    scene = world.scene
    ref = ReshapedMapPerception(reshape(world.obstacles, world.workspace, 0.7))
    rng = np.random.default_rng(1)
    worst = 0.0
    n = 0
    for x in rng.uniform((-6.0, -4.0), (5.0, 3.5), (3000, 2)):
        o_ref = ref.observe(x)
        if not (0.05 < o_ref.d < 0.65) or scene.clearance(*x) < 0.05:
            continue
        o = PER.observe_scan(LIDAR.scan(scene, x), x)
        worst = max(worst, abs(o.d - o_ref.d))
        n += 1
    assert n > 150
    assert worst < 0.012


def test_fast_search_agrees_with_enumeration() -> None:
    """The bounded search of the kernel finds Π(x, C) as full enumeration does."""
    rng = np.random.default_rng(2)
    vr = 0.7
    tol = 5e-3
    checked = 0
    for _ in range(30):
        k = int(rng.integers(5, 12))
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        rad = rng.uniform(0.6, 2.0, k)
        try:
            star = Polygon(np.c_[rad * np.cos(ang), rad * np.sin(ang)])
        except ValueError:  # two nearly equal angles: a degenerate star
            continue
        scene = Scene2D([star, Box((2.3, -1.0), (3.0, 1.0))])
        for x in rng.uniform(-3, 3, (30, 2)):
            if not 0.05 < scene.clearance(*x) < vr:
                continue
            scan = LIDAR.scan(scene, x)
            r = np.ascontiguousarray(scan.ranges)
            cx, cy, _, st = _ring_center_kernel(
                r, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max,
                float(x[0]), float(x[1]), 0.0, vr, tol,
            )
            th = scan.angle_min + np.arange(len(r)) * scan.angle_increment
            ok = np.isfinite(r) & (r < 2 * vr)
            qx = x[0] + r[ok] * np.cos(th[ok])
            qy = x[1] + r[ok] * np.sin(th[ok])
            ex, ey, _, est = _exhaustive(
                qx, qy, r[ok], len(qx), float(x[0]), float(x[1]), vr, (vr - tol) ** 2,
                float(r[ok].min()),
            )
            assert (st == 3) == (est == 3)
            if st == 2:
                checked += 1
                t_roll = math.hypot(cx - x[0], cy - x[1])
                t_best = math.hypot(ex - x[0], ey - x[1])
                assert abs(t_roll - t_best) <= 0.01
    assert checked > 20


def test_gap_narrower_than_the_ring_gives_the_raw_answer() -> None:
    """No ring of radius vr fits in a 1 m slot: inside it the raw scan is reported."""
    scene = Scene2D([Box((-3, 0.5), (3, 2)), Box((-3, -2), (3, -0.5))])
    x = np.array((0.0, 0.0))
    scan = LIDAR.scan(scene, x)
    _, _, status = ring_center(scan, x, 0.7)
    assert status == 3
    raw = ScanPerception(0.3, 0.1, 0.3).observe_scan(scan, x)
    assert_raw_answer(PER.observe_scan(scan, x), raw)


def _reference_center(
    qx: NDArray[np.float64], qy: NDArray[np.float64], x: NDArray[np.float64], vr: float,
    tol: float,
) -> tuple[float, NDArray[np.float64] | None]:
    """Π(x, C) by plain enumeration, in numpy: every radial point λ_j + vr (x − λ_j)/r_j
    and both crossings of every pair of circles ∂B_vr(λ_i), ∂B_vr(λ_j); the nearest one
    at distance ≥ vr − tol from every return (inf, None when none is nearer than vr)."""
    lam = np.c_[qx, qy]
    r = np.hypot(qx - x[0], qy - x[1])
    cand = [lam + vr * (x - lam) / r[:, None]]
    i, j = np.triu_indices(len(qx), 1)
    d = lam[j] - lam[i]
    dd = np.einsum("ij,ij->i", d, d)
    ok = (dd > 0.0) & (dd < 4.0 * vr * vr)
    i, j, d, dd = i[ok], j[ok], d[ok], dd[ok]
    mid = 0.5 * (lam[i] + lam[j])
    perp = np.c_[-d[:, 1], d[:, 0]] * (np.sqrt(vr * vr - 0.25 * dd) / np.sqrt(dd))[:, None]
    cand += [mid + perp, mid - perp]
    c = np.concatenate(cand)
    t = np.hypot(c[:, 0] - x[0], c[:, 1] - x[1])
    keep = t < vr
    c, t = c[keep], t[keep]
    order = np.argsort(t)
    lim2 = (vr - tol) ** 2
    for s in range(0, len(order), 256):  # nearest first, in chunks
        idx = order[s : s + 256]
        gap2 = ((c[idx, None, :] - lam[None, :, :]) ** 2).sum(axis=2).min(axis=1)
        good = np.flatnonzero(gap2 >= lim2)
        if len(good):
            return float(t[idx[good[0]]]), c[idx[good[0]]]
    return math.inf, None


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(
    beta=st.floats(0.5, 3.0),
    psi=st.floats(-math.pi, math.pi),
    reach=st.floats(0.05, 1.1),
    w=st.floats(-1.3, 1.3),
    vr=st.floats(0.3, 0.8),
    tol=st.sampled_from([1e-3, 5e-3]),
    res=st.sampled_from([1.0, 2.0]),
    box=st.none() | st.tuples(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(0.05, 0.5)),
    heading=st.floats(-math.pi, math.pi),
)
def test_kernel_matches_plain_enumeration_in_corners(
    beta: float, psi: float, reach: float, w: float, vr: float, tol: float, res: float,
    box: tuple[float, float, float] | None, heading: float,
) -> None:
    """In a concave corner of any opening β (and with a box near it, for a third
    contact), the kernel's c* is admissible and as near x as the nearest admissible
    radial point or crossing, found by enumerating them all."""
    ang = np.linspace(0.0, beta - 2.0 * math.pi, 12)  # the obstacle outside the wedge
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    pts = np.r_[[[0.0, 0.0]], 5.0 * np.c_[np.cos(ang), np.sin(ang)]] @ rot.T
    shapes: list[Polygon | Box] = [Polygon(pts)]
    if box is not None:
        shapes.append(Box((box[0], box[1]), (box[0] + box[2], box[1] + box[2])))
    scene = Scene2D(shapes)
    # x at reach·vr from where a ring of radius vr sits wedged in the bare corner, towards it
    bis = psi + 0.5 * beta
    c0 = vr / math.sin(0.5 * beta) * np.array((math.cos(bis), math.sin(bis)))
    x = c0 + reach * vr * np.array((math.cos(bis + math.pi + w), math.sin(bis + math.pi + w)))
    assume(0.01 < scene.clearance(*x) < vr)
    scan = Lidar2D(range=3.0, resolution_deg=res).scan(scene, x, heading)
    rr = np.ascontiguousarray(scan.ranges)
    cx, cy, contacts, status = _ring_center_kernel(
        rr, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max,
        float(x[0]), float(x[1]), heading, vr, tol,
    )
    th = heading + scan.angle_min + np.arange(len(rr)) * scan.angle_increment
    ok = np.isfinite(rr) & (rr >= scan.range_min) & (rr <= scan.range_max) & (rr < 2 * vr)
    qx = x[0] + rr[ok] * np.cos(th[ok])
    qy = x[1] + rr[ok] * np.sin(th[ok])
    t_ref, _ = _reference_center(qx, qy, x, vr, tol)
    event(f"status {status}")
    if status == 1:
        assert contacts == 1
        # (4.42): the radial point of the nearest return, admissible, hence optimal (a
        # point at vr − tol from every return is at least vr − tol − d(x, O_W) from x)
        t_442 = vr - rr[ok].min()
        assert math.hypot(cx - x[0], cy - x[1]) == pytest.approx(t_442, abs=1e-9)
        assert t_442 - tol - 1e-9 <= t_ref <= t_442 + 1e-9
        return
    assert status in (2, 3)
    assert (status == 3) == (t_ref == math.inf)
    if status == 2:
        assert contacts == 2
        gap = np.hypot(qx - cx, qy - cy).min()
        assert gap >= vr - tol - 1e-9
        assert abs(math.hypot(cx - x[0], cy - x[1]) - t_ref) <= 0.01
