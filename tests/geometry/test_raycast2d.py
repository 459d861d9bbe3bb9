"""Scene2D.ray_cast: rg(x, θ) (3.33) against independent per-beam references.

References, computed here without the package's kernels: shapely
``LineString(...).intersection(shape)`` for polygons, boxes and the workspace boundary,
the closed-form quadratic for disks, and a dense sign-change search refined by bisection
(plus a ternary search for the minimum of the convex quadratic form, to catch near-tangent
chords shorter than the sampling step) for ellipses.

A beam that grazes a shape is a discontinuity of rg: its direction is only known to a few
ulps, so the comparison accepts the reference at θ or θ ± 1e-9 rad where those differ.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Shape2D, Workspace
from hybridnav.geometry import _raycast2d as rc

SETTINGS = settings(max_examples=60, deadline=None)
EPS_ANGLE = 1e-9


# ----------------------------------------------------------------------------------
# independent references
# ----------------------------------------------------------------------------------


def _ref_polygon(geom: shapely.Geometry, p: np.ndarray, th: np.ndarray, far: float) -> np.ndarray:
    """Distance from p along each bearing to the first point of the closed geometry."""
    ends = p + far * np.column_stack([np.cos(th), np.sin(th)])
    lines = shapely.linestrings(
        np.stack([np.broadcast_to(p, ends.shape), ends], axis=1)  # (n, 2, 2)
    )
    inter = shapely.intersection(lines, geom)
    d = shapely.distance(shapely.Point(p), inter)
    return np.where(shapely.is_empty(inter), np.inf, d)


def _ref_disk(c: tuple[float, float], r: float, p: np.ndarray, th: np.ndarray) -> np.ndarray:
    dx, dy = np.cos(th), np.sin(th)
    fx, fy = p[0] - c[0], p[1] - c[1]
    if fx * fx + fy * fy <= r * r:
        return np.zeros_like(th)
    b = fx * dx + fy * dy
    disc = b * b - (fx * fx + fy * fy - r * r)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0) & (t >= 0), t, np.inf)


def _ref_ellipse(e: Ellipse, p: np.ndarray, th: np.ndarray, far: float) -> np.ndarray:
    a, b = e.semi_axes
    c, s = math.cos(e.angle), math.sin(e.angle)

    def f(t: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
        x = p[0] + t * dx - e.center[0]
        y = p[1] + t * dy - e.center[1]
        u = c * x + s * y
        w = -s * x + c * y
        return (u / a) ** 2 + (w / b) ** 2 - 1.0

    dx, dy = np.cos(th)[:, None], np.sin(th)[:, None]
    if f(np.zeros(1), dx[:1], dy[:1])[0] <= 0.0:
        return np.zeros_like(th)
    ts = np.linspace(0.0, far, 4001)[None, :]
    vals = f(ts, dx, dy)
    neg = vals <= 0.0
    has = neg.any(axis=1)
    first = np.argmax(neg, axis=1)
    lo = np.where(has, ts[0, np.maximum(first - 1, 0)], 0.0)
    hi = np.where(has, ts[0, first], 0.0)
    # no sampled point inside: the chord (if any) is shorter than the step; the convex
    # quadratic's minimum on the ray decides, found by ternary search near the best sample
    miss = ~has
    if miss.any():
        k = np.argmin(vals, axis=1)
        l2 = ts[0, np.maximum(k - 1, 0)]
        h2 = ts[0, np.minimum(k + 1, ts.shape[1] - 1)]
        for _ in range(200):
            m1 = l2 + (h2 - l2) / 3
            m2 = h2 - (h2 - l2) / 3
            left = f(m1[:, None], dx, dy)[:, 0] < f(m2[:, None], dx, dy)[:, 0]
            h2 = np.where(left, m2, h2)
            l2 = np.where(left, l2, m1)
        tmin = 0.5 * (l2 + h2)
        inside = f(tmin[:, None], dx, dy)[:, 0] <= 0.0
        newly = miss & inside
        lo = np.where(newly, np.maximum(tmin - far / 4000, 0.0), lo)
        hi = np.where(newly, tmin, hi)
        has = has | newly
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        inside = f(mid[:, None], dx, dy)[:, 0] <= 0.0
        hi = np.where(inside, mid, hi)
        lo = np.where(inside, lo, mid)
    return np.where(has, hi, np.inf)


def reference_scan(
    obs: list[Shape2D],
    ws: Workspace | None,
    p: np.ndarray,
    th: np.ndarray,
    max_range: float,
) -> np.ndarray:
    """rg(p, θ) by brute force per beam and per shape (inf beyond max_range)."""
    far = max_range * 1.01 + 1.0
    best = np.full(th.shape, np.inf)
    # closed obstacles, with the package's boundary tolerance 1e-12·max(1, |p|, size):
    # from a point within it every range is 0
    if any(o.contains(p) for o in obs):
        return np.zeros_like(th)
    for o in obs:
        if isinstance(o, Disk):
            r = _ref_disk(o.center, o.radius, p, th)
        elif isinstance(o, Ellipse):
            r = _ref_ellipse(o, p, th, far)
        else:
            r = _ref_polygon(o.to_shapely(), p, th, far)
        best = np.minimum(best, r)
    if ws is not None:
        w = ws.to_shapely()
        eps = 1e-12 * max(1.0, float(np.hypot(*p)), ws.shape.size)
        if w.contains(shapely.Point(p)) and w.exterior.distance(shapely.Point(p)) > eps:
            best = np.minimum(best, _ref_polygon(w.exterior, p, th, far))
        else:
            best[:] = 0.0
    return np.where(best > max_range, np.inf, best)


def assert_scan_matches(
    scene: Scene2D,
    p: np.ndarray,
    amin: float,
    inc: float,
    n: int,
    max_range: float,
    got: np.ndarray,
) -> None:
    th = amin + inc * np.arange(n)
    obs, ws = list(scene.obstacles), scene.workspace
    ref = reference_scan(obs, ws, p, th, max_range)
    scale = max(1.0, float(np.hypot(*p)), max_range if math.isfinite(max_range) else 1.0)
    tol = 1e-9 * scale

    def close(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        both_inf = np.isinf(a) & np.isinf(b)
        with np.errstate(invalid="ignore"):
            return both_inf | (np.abs(a - b) <= tol)

    ok = close(got, ref)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        lo = reference_scan(obs, ws, p, th[bad] - EPS_ANGLE, max_range)
        hi = reference_scan(obs, ws, p, th[bad] + EPS_ANGLE, max_range)
        # the grazing beams: got agrees with a reference a hair to one side
        near = close(got[bad], lo) | close(got[bad], hi)
        # a hit at a grazing vertex: the range lies between the two sides
        span = (got[bad] >= np.minimum(lo, hi) - tol) & (got[bad] <= np.maximum(lo, hi) + tol)
        with np.errstate(invalid="ignore"):
            fine = near | (span & ~(np.abs(lo - hi) <= tol))
        assert fine.all(), (
            f"beams {bad[~fine][:8]}: got {got[bad][~fine][:8]}, ref {ref[bad][~fine][:8]}"
        )
        assert (~fine).sum() == 0
        # grazing beams are rare
        assert len(bad) <= max(2, n // 50), f"{len(bad)} grazing beams of {n}"


# ----------------------------------------------------------------------------------
# strategies
# ----------------------------------------------------------------------------------


_c12 = st.floats(-12, 12).map(lambda x: round(x, 9))


@st.composite
def shapes(draw: st.DrawFn) -> Shape2D:
    kind = draw(st.sampled_from(["disk", "ellipse", "box", "star", "convex"]))
    # rounded: GEOS (the reference) mis-measures denormal coordinates such as 5e-324
    c = np.array([draw(_c12), draw(_c12)])
    s = draw(st.floats(0.3, 4.0))
    if kind == "disk":
        return Disk(c, s)
    if kind == "ellipse":
        return Ellipse(
            c, (s, s * draw(st.sampled_from([0.1, 0.4, 1.0, 2.5]))), draw(st.floats(-3.2, 3.2))
        )
    if kind == "box":
        return Box(c, c + np.array([s, s * draw(st.floats(0.2, 3.0))]))
    n = draw(st.integers(3, 20))
    gaps = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    ang = np.cumsum(gaps) / gaps.sum() * 2 * math.pi
    if kind == "convex":
        rad = np.ones(n)
    else:
        rad = np.array(draw(st.lists(st.floats(0.25, 1.0), min_size=n, max_size=n)))
    return Polygon(c + s * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]))


@st.composite
def grids(draw: st.DrawFn) -> tuple[float, float, int]:
    """(angle_min, angle_increment, n): full circles, partial fields of view, grids that
    wrap past 2π (a duplicated ±π beam) and coarse grids (the direct cast)."""
    kind = draw(st.sampled_from(["full", "full", "partial", "wrap", "coarse"]))
    amin = draw(
        st.one_of(st.sampled_from([-math.pi, 0.0, math.pi, -math.pi / 2]), st.floats(-7, 7))
    )
    n = draw(st.sampled_from([90, 360, 361, 720]))
    if kind == "full":
        return amin, 2 * math.pi / n, n
    if kind == "partial":
        fov = draw(st.floats(0.3, 6.2))
        return amin, fov / (n - 1), n
    if kind == "wrap":
        return amin, 2 * math.pi / (n - 1) * draw(st.sampled_from([1.0, 0.75, 0.5])), n
    m = draw(st.integers(1, 12))
    return amin, 2 * math.pi / m, m


scenes = st.lists(shapes(), min_size=1, max_size=10)
_c = st.floats(-14, 14).map(lambda x: round(x, 9))
points = st.tuples(_c, _c).map(np.array)


# ----------------------------------------------------------------------------------
# property tests
# ----------------------------------------------------------------------------------


@SETTINGS
@given(scenes, points, grids(), st.sampled_from([4.0, 12.0, 40.0, math.inf]))
def test_ray_cast_matches_reference(
    obs: list[Shape2D], p: np.ndarray, grid: tuple[float, float, int], rmax: float
) -> None:
    scene = Scene2D(obs)
    amin, inc, n = grid
    got = scene.ray_cast(p[0], p[1], amin, inc, n, rmax)
    assert got.shape == (n,) and got.dtype == np.float64
    assert_scan_matches(scene, p, amin, inc, n, 1e3 if rmax == math.inf else rmax, got)
    assert np.all((got == 0) | (got == np.inf) | ((got > 0) & (got <= rmax)))


@SETTINGS
@given(scenes, points, grids())
def test_ray_cast_in_a_bounded_nonconvex_workspace(
    obs: list[Shape2D], p: np.ndarray, grid: tuple[float, float, int]
) -> None:
    ws = Workspace(Polygon([(-16, -16), (16, -16), (16, 16), (0, 5), (-16, 16)]))
    scene = Scene2D(obs, ws)
    amin, inc, n = grid
    got = scene.ray_cast(p[0], p[1], amin, inc, n, 60.0)
    assert_scan_matches(scene, p, amin, inc, n, 60.0, got)
    if scene.clearance(p[0], p[1]) > 1e-9:  # (not within the boundary tolerance)
        assert np.all(np.isfinite(got)) and np.all(got > 0)  # walls all around


@SETTINGS
@given(scenes, grids(), st.integers(0, 1000), st.floats(-12, -1), st.sampled_from([0, 1]))
def test_ray_cast_near_vertices(
    obs: list[Shape2D], grid: tuple[float, float, int], seed: int, log_r: float, side: int
) -> None:
    """Robot a hair away from a polygon vertex (outside), and rays through vertices."""
    polys = [o for o in obs if isinstance(o, Polygon | Box)]
    assume(polys)
    rng = np.random.default_rng(seed)
    poly = polys[rng.integers(len(polys))]
    v = poly.vertex_array
    i = rng.integers(len(v))
    if side == 0:
        # p near vertex i, along the outward bisector direction (outside the polygon)
        a, b = v[i - 1] - v[i], v[(i + 1) % len(v)] - v[i]
        bis = -(a / np.linalg.norm(a) + b / np.linalg.norm(b))
        if np.linalg.norm(bis) < 1e-9:
            bis = np.array([-a[1], a[0]])
        if poly.contains(v[i] + 1e-3 * bis / np.linalg.norm(bis)):
            bis = -bis
        p = v[i] + 10.0**log_r * bis / np.linalg.norm(bis)
    else:
        # p on the horizontal through vertex i: the beam at bearing 0 or π (exact
        # directions (±1, 0) when angle_min is 0 or π) passes exactly through it
        p = v[i] - np.array([rng.uniform(0.5, 8.0) * rng.choice([-1.0, 1.0]), 0.0])
    scene = Scene2D(obs)
    assume(scene.clearance(*p) > 0.0)
    amin, inc, n = grid
    got = scene.ray_cast(p[0], p[1], amin, inc, n, 50.0)
    assert_scan_matches(scene, p, amin, inc, n, 50.0, got)
    got0 = scene.ray_cast(p[0], p[1], 0.0, 2 * math.pi / 360, 360, 50.0)
    assert_scan_matches(scene, p, 0.0, 2 * math.pi / 360, 360, 50.0, got0)


@settings(max_examples=300, deadline=None)
@given(scenes, points, grids(), st.booleans())
def test_raster_agrees_with_the_direct_cast(
    obs: list[Shape2D], p: np.ndarray, grid: tuple[float, float, int], bounded: bool
) -> None:
    """The angular raster against the plain per-beam loop (both compiled: many cases)."""
    ws = Workspace(Box((-15, -15), (15, 15))) if bounded else None
    scene = Scene2D(obs, ws)
    amin, inc, n = grid
    got = scene.ray_cast(p[0], p[1], amin, inc, n, 25.0)
    ref = np.empty(n)
    rc.scene_ray_cast_direct(scene._data, p[0], p[1], amin, inc, 25.0, ref)
    with np.errstate(invalid="ignore"):  # inf − inf
        mism = ~((got == ref) | (np.abs(got - ref) <= 1e-9 * 25))
    if mism.any():  # only grazing beams may differ: check those against the reference
        assert mism.sum() <= max(2, n // 50)
        assert_scan_matches(scene, p, amin, inc, n, 25.0, got)


# ----------------------------------------------------------------------------------
# specific cases
# ----------------------------------------------------------------------------------

N360 = 2 * math.pi / 360


def test_robot_in_a_bounded_workspace_sees_only_the_walls() -> None:
    scene = Scene2D([], Workspace(Box((-4.0, -2.0), (6.0, 3.0))))
    p = np.array([1.0, 0.5])
    r = scene.ray_cast(1.0, 0.5, -math.pi, N360, 360, 100.0)
    th = -math.pi + N360 * np.arange(360)
    c, s = np.cos(th), np.sin(th)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (6.0 - p[0]) / c, np.where(c < 0, (-4.0 - p[0]) / c, np.inf))
        ty = np.where(s > 0, (3.0 - p[1]) / s, np.where(s < 0, (-2.0 - p[1]) / s, np.inf))
    np.testing.assert_allclose(r, np.minimum(tx, ty), rtol=1e-12)
    # beams exactly through the corners (the first vertex of W among them) from the
    # centre: every beam meets a wall
    square = Scene2D([], Workspace(Box((-15.0, -15.0), (15.0, 15.0))))
    for amin in (-math.pi / 2, -math.pi, 0.0, math.pi / 4, -3 * math.pi / 4):
        for n in (8, 360, 720, 1440):
            r = square.ray_cast(0.0, 0.0, amin, 2 * math.pi / n, n, 25.0)
            th = amin + 2 * math.pi / n * np.arange(n)
            exact = 15.0 / np.maximum(np.abs(np.cos(th)), np.abs(np.sin(th)))
            np.testing.assert_allclose(r, exact, rtol=1e-12, err_msg=f"{amin} {n}")
    # the walls beyond range are not seen
    r = scene.ray_cast(1.0, 0.5, -math.pi, N360, 360, 3.0)
    assert np.all(np.isinf(r[np.minimum(tx, ty) > 3.0]))
    assert np.all(np.isfinite(r[np.minimum(tx, ty) <= 3.0 - 1e-9]))


def test_beams_that_hit_nothing_are_inf() -> None:
    assert np.all(np.isinf(Scene2D([]).ray_cast(0.0, 0.0, -math.pi, N360, 360, 10.0)))
    scene = Scene2D([Disk((20.0, 0.0), 1.0), Box((-2, 5), (2, 6))])
    r = scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 10.0)
    assert np.all(np.isinf(r[:180]))  # the lower half-plane is empty
    assert np.isinf(r[180])  # the disk at 19 is beyond range
    assert r[270] == pytest.approx(5.0, abs=1e-12)  # bearing π/2
    r = scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 19.5)
    assert r[180] == pytest.approx(19.0, abs=1e-12)
    assert scene.ray_cast(0.0, 0.0, 0.0, N360, 0, 10.0).shape == (0,)


def test_ray_from_inside_or_on_a_boundary_is_zero() -> None:
    ws = Workspace(Box((-10, -10), (10, 10)))
    scene = Scene2D([Disk((3, 0), 1.0), Box((-5, -5), (-3, -3)), Ellipse((0, 6), (2, 1), 0.4)], ws)
    for p in [(3.2, 0.1), (2.0, 0.0), (-4, -4), (-3, -4), (-3, -3), (0, 6), (12, 0), (10, 0)]:
        r = scene.ray_cast(float(p[0]), float(p[1]), -math.pi, N360, 360, 5.0)
        assert np.all(r == 0.0), p
    assert np.all(scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 50.0) > 0)


def test_nonconvex_polygon_beam_enters_the_concavity() -> None:
    # a U open to the left: x in [2, 6], slot y in (-1, 1) from x = 2 to x = 4
    u = Polygon([(2, -3), (6, -3), (6, 3), (2, 3), (2, 1), (4, 1), (4, -1), (2, -1)])
    scene = Scene2D([u])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)  # beam 0 along +x
    assert r[0] == pytest.approx(4.0, abs=1e-12)  # through the opening to the slot bottom
    assert r[10] == pytest.approx(4.0 / math.cos(math.radians(10)), abs=1e-12)
    # bearing 30°: y = x tan 30 reaches 1 at x ≈ 1.73 < 2, so it hits the front face x = 2
    assert r[30] == pytest.approx(2.0 / math.cos(math.radians(30)), abs=1e-12)
    # at 20°: y(2) = 0.73 < 1 enters the slot, y(x) = 1 at x = 2.75 < 4: the slot's roof
    assert r[20] == pytest.approx(1.0 / math.sin(math.radians(20)), abs=1e-12)
    assert_scan_matches(scene, np.zeros(2), 0.0, N360, 360, 20.0, r)


def test_tangent_ray_on_a_disk() -> None:
    scene = Scene2D([Disk((5.0, 1.0), 1.0)])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)  # beam 0 = (1, 0) exactly
    assert r[0] == pytest.approx(5.0, abs=1e-9)  # the tangent point (5, 0)
    assert np.isinf(r[-1])  # bearing −1° passes below
    # the same ray from a grid whose beam 180 has the bearing 0 up to rounding
    r = scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 20.0)
    assert r[180] == pytest.approx(5.0, abs=1e-5)
    # tangent to an ellipse: the top of (x/2)² + y² = 1 translated to (6, -1)
    scene = Scene2D([Ellipse((6.0, -1.0), (2.0, 1.0))])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(6.0, abs=1e-5)
    assert np.isinf(r[1])


def test_tangent_rays_in_every_direction() -> None:
    """Beam 0 (direction (cos angle_min, sin angle_min) exactly) tangent to a disk or an
    ellipse at distance t, for many directions and both sides: always a hit at ≈ t."""
    rng = np.random.default_rng(4)
    for _ in range(300):
        amin = float(rng.uniform(-7, 7))
        d = np.array([math.cos(amin), math.sin(amin)])
        nrm = np.array([-d[1], d[0]]) * rng.choice([-1.0, 1.0])
        t = float(rng.uniform(0.5, 20.0))
        p = rng.uniform(-5, 5, 2)
        if rng.random() < 0.5:
            r = float(rng.uniform(0.1, 3.0))
            shape: Shape2D = Disk(p + t * d + r * nrm, r)
        else:
            # a point q of the ellipse whose tangent is d: p = q − t·d
            a, b, ang = float(rng.uniform(0.3, 3)), float(rng.uniform(0.3, 3)), rng.uniform(0, 6)
            c, s = math.cos(ang), math.sin(ang)
            dl = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])  # d in the frame
            # the tangent at (a cos u, b sin u) is (−a sin u, b cos u) ∥ dl
            u = math.atan2(-dl[0] / a, dl[1] / b) + rng.choice([0.0, math.pi])
            q_loc = np.array([a * math.cos(u), b * math.sin(u)])
            q = np.array([c * q_loc[0] - s * q_loc[1], s * q_loc[0] + c * q_loc[1]])
            shape = Ellipse(p + t * d - q, (a, b), ang)  # centre so that q lands at p + t·d
        for n in (360, 1000):
            got = Scene2D([shape]).ray_cast(p[0], p[1], amin, 2 * math.pi / n, n, 50.0)
            assert got[0] == pytest.approx(t, abs=1e-5 * t), (shape, p, amin)


def test_a_small_obstacle_just_in_front_of_a_large_one() -> None:
    """The occlusion culling must not drop a shape that is nearer than the hits so far
    (here a disk 0.2 in front of a wall cast before it)."""
    for order in (1, -1):
        wall: Shape2D = Box((5.0, -10.0), (6.0, 10.0))
        obs: list[Shape2D] = [wall, Disk((4.8, 0.0), 0.1)][::order]
        r = Scene2D(obs).ray_cast(0.0, 0.0, -math.pi, N360, 360, 20.0)
        assert r[180] == pytest.approx(4.7, abs=1e-12)
        assert r[175] == pytest.approx(5.0 / math.cos(math.radians(5)), abs=1e-12)


def test_seam_at_plus_minus_pi_and_edges_along_bearings_0_and_pi() -> None:
    box = Box((-5.0, -1.0), (-3.0, 1.0))  # straddles the bearing ±π
    scene = Scene2D([box])
    r = scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 20.0)
    th = -math.pi + N360 * np.arange(360)
    # the silhouette corners are (-3, ±1): a beam hits the face x = -3 iff 3|tan θ| <= 1
    front = np.cos(th) < 0
    hit = front & (3 * np.abs(np.tan(th)) < 1 - 1e-9)
    miss = ~front | (3 * np.abs(np.tan(th)) > 1 + 1e-9)
    assert hit[0] and hit[-1] and hit.sum() == 37
    np.testing.assert_allclose(r[hit], 3.0 / np.abs(np.cos(th[hit])), rtol=1e-12)
    assert np.all(np.isinf(r[miss]))
    assert_scan_matches(scene, np.zeros(2), -math.pi, N360, 360, 20.0, r)
    # an edge on the ray of bearing 0 (beam 0 = (1, 0) exactly): it touches at the corner
    scene = Scene2D([Box((1.0, 0.0), (2.0, 1.0))])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(1.0, abs=1e-12)
    assert np.isinf(r[-1]) and r[1] == pytest.approx(1 / math.cos(N360), abs=1e-12)
    scene = Scene2D([Box((1.0, -1.0), (2.0, 0.0))])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(1.0, abs=1e-12) and np.isinf(r[1])
    # an edge on the ray of bearing π: the float direction (cos π, sin π) dips below y=0
    scene = Scene2D([Box((-2.0, -1.0), (-1.0, 0.0))])
    r = scene.ray_cast(0.0, 0.0, -math.pi, N360, 360, 20.0)
    assert r[0] == pytest.approx(1.0, abs=1e-12)
    # a vertex exactly at bearing 0, on the front (a diamond pointing at the robot)
    scene = Scene2D([Polygon([(2, 0), (3, -1), (4, 0), (3, 1)])])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(2.0, abs=1e-12)
    assert r[1] == pytest.approx(r[-1], abs=1e-12)
    # a silhouette vertex exactly at bearing 0 where a back edge turns into a front edge:
    # the ray touches the closed obstacle there
    scene = Scene2D([Polygon([(1, -1), (3, -1), (2, 0)])])
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(2.0, abs=1e-12) and np.isinf(r[1])
    scene = Scene2D([Polygon([(1, 1), (2, 0), (3, 1)])])  # the mirror image
    r = scene.ray_cast(0.0, 0.0, 0.0, N360, 360, 20.0)
    assert r[0] == pytest.approx(2.0, abs=1e-12) and np.isinf(r[-1])


def test_ellipse_at_any_angle_and_out_parameter() -> None:
    e = Ellipse((4.0, 3.0), (3.0, 0.5), 0.7)
    scene = Scene2D([e])
    out = np.full(720, 7.0)
    r = scene.ray_cast(0.0, 0.0, -1.0, math.pi / 360, 720, 30.0, out=out)
    assert r is out
    assert_scan_matches(scene, np.zeros(2), -1.0, math.pi / 360, 720, 30.0, r)
    with pytest.raises(ValueError, match="out"):
        scene.ray_cast(0.0, 0.0, 0.0, 0.01, 10, 5.0, out=np.empty(9))
    for bad_out in (
        np.empty(10, dtype=np.float32),
        np.empty(20)[::2],  # a strided view must not be written as if contiguous
        np.empty(10, dtype=np.int64),
    ):
        with pytest.raises(ValueError, match="out"):
            scene.ray_cast(0.0, 0.0, 0.0, 0.01, 10, 5.0, out=bad_out)
    ro = np.empty(10)
    ro.setflags(write=False)
    with pytest.raises(ValueError, match="out"):
        scene.ray_cast(0.0, 0.0, 0.0, 0.01, 10, 5.0, out=ro)
    for bad in (0.0, -0.1, math.inf, math.nan):
        with pytest.raises(ValueError, match="angle_increment"):
            scene.ray_cast(0.0, 0.0, 0.0, bad, 10, 5.0)
    with pytest.raises(ValueError, match="max_range"):
        scene.ray_cast(0.0, 0.0, 0.0, 0.01, 10, 0.0)
    with pytest.raises(ValueError, match="angle_min"):
        scene.ray_cast(0.0, 0.0, math.nan, 0.01, 10, 5.0)


def test_ray_cast_many_matches_single_casts() -> None:
    scene = Scene2D(
        [Disk((3, 0), 1.0), Polygon([(0, 4), (2, 5), (-1, 7)]), Ellipse((-5, 0), (2, 1), 1.0)],
        Workspace(Box((-10, -10), (10, 10))),
    )
    pts = np.array([[0.0, 0.0], [1.0, -3.0], [-8.0, 8.5], [3.0, 0.5]])
    heads = np.array([0.0, 1.0, -2.0, 3.0])
    many = scene.ray_cast_many(pts, heads - math.pi, N360, 360, 8.0)
    assert many.shape == (4, 360)
    for j in range(4):
        one = scene.ray_cast(pts[j, 0], pts[j, 1], heads[j] - math.pi, N360, 360, 8.0)
        np.testing.assert_array_equal(many[j], one)
    assert np.all(many[3] == 0.0)  # inside the disk
    same = scene.ray_cast_many(pts, -math.pi, N360, 360, 8.0)
    np.testing.assert_array_equal(same[0], many[0])
    with pytest.raises(ValueError):
        scene.ray_cast_many(np.zeros((3, 3)), 0.0, N360, 360, 8.0)
