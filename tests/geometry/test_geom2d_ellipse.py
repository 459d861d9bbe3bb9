"""Ellipses: foot-point optimality, dense-sampling references, hard cases, segments."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from hybridnav.geometry import Ellipse

SETTINGS = settings(max_examples=200, deadline=None)


@st.composite
def ellipses(draw: st.DrawFn) -> Ellipse:
    a = draw(st.floats(0.05, 20.0))
    ratio = draw(st.sampled_from([1.0, 1.001, 1.5, 3.0, 10.0, 0.1, 0.5]))
    c = (draw(st.floats(-20, 20)), draw(st.floats(-20, 20)))
    return Ellipse(c, (a, a * ratio), draw(st.floats(-7.0, 7.0)))


def local(e: Ellipse, p: np.ndarray) -> np.ndarray:
    c, s = math.cos(e.angle), math.sin(e.angle)
    d = np.asarray(p, dtype=float) - np.array(e.center)
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def normal_at(e: Ellipse, q: np.ndarray) -> np.ndarray:
    """Unit outward normal of ∂E at the boundary point q."""
    a, b = e.semi_axes
    u, w = local(e, q)
    n = np.array([u / a**2, w / b**2])
    c, s = math.cos(e.angle), math.sin(e.angle)
    n = np.array([c * n[0] - s * n[1], s * n[0] + c * n[1]])
    return n / np.linalg.norm(n)


def on_curve_residual(e: Ellipse, q: np.ndarray) -> float:
    a, b = e.semi_axes
    u, w = local(e, q)
    return abs((u / a) ** 2 + (w / b) ** 2 - 1.0)


def check_foot(e: Ellipse, p: np.ndarray, q: np.ndarray, outside: bool) -> None:
    """Π is on the curve (1e-12) and p − Π is parallel to the normal (1e-9 relative)."""
    assert on_curve_residual(e, q) <= 1e-12
    n = normal_at(e, q)
    r = np.asarray(p) - q
    scale = max(1.0, float(np.linalg.norm(p)), max(e.semi_axes))
    assert abs(r[0] * n[1] - r[1] * n[0]) <= 1e-9 * scale
    if outside:
        assert r @ n >= -1e-12 * scale


def dense_reference(e: Ellipse, p: np.ndarray, n: int = 100_000) -> tuple[float, float]:
    """(distance to ∂E by n-point sampling refined by Brent, raw sampled distance)."""
    theta = np.linspace(0, 2 * math.pi, n, endpoint=False)
    pts = e.point_at(theta)
    d = np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])
    i = int(np.argmin(d))
    h = 2 * math.pi / n

    def f(dt: float) -> float:  # offset from theta[i]: Brent's relative tolerance stays tiny
        x, y = e.point_at(theta[i] + dt)
        return math.hypot(x - p[0], y - p[1])

    res = minimize_scalar(f, bounds=(-h, h), method="bounded", options={"xatol": 1e-15})
    return min(float(res.fun), float(d[i])), float(d[i])


# ---------------------------------------------------------------- outside points


@SETTINGS
@given(ellipses(), st.floats(0, 2 * math.pi), st.floats(1e-9, 50.0))
def test_foot_point_outside_optimal(e: Ellipse, phi: float, gap: float) -> None:
    p = e.support_point(phi) + gap * np.array([math.cos(phi), math.sin(phi)])
    q, cnt = e.closest_point(p)
    assert cnt == 1
    check_foot(e, p, q, outside=True)
    assert e.distance(p) == pytest.approx(gap, rel=1e-9, abs=1e-12 * max(1, np.hypot(*p)))
    assert q == pytest.approx(e.support_point(phi), abs=1e-9 * max(1.0, *e.semi_axes))


@settings(max_examples=25, deadline=None)
@given(ellipses(), st.floats(0, 2 * math.pi), st.floats(1e-3, 30.0))
def test_distance_against_dense_sampling(e: Ellipse, phi: float, gap: float) -> None:
    rng = np.random.default_rng(abs(hash((phi, gap))) % 2**32)
    p = e.support_point(phi) + gap * np.array([math.cos(phi), math.sin(phi)])
    p = p + rng.normal(scale=0.1 * gap, size=2)
    d = e.distance(p)
    if d == 0.0:
        return
    ref, raw = dense_reference(e, p)
    assert d <= raw + 1e-12  # the exact distance is a lower bound of any sample
    sampling_err = max(e.semi_axes) * 2 * math.pi / 100_000
    assert raw - d <= sampling_err
    assert d == pytest.approx(ref, abs=1e-9 * max(1.0, d))


@pytest.mark.parametrize("angle", [0.0, 0.4, 2.9])
@pytest.mark.parametrize("axes", [(10.0, 1.0), (1.0, 10.0), (5.0, 5.0), (3.0, 2.999999)])
def test_hard_cases_on_axes_and_near_centre(angle: float, axes: tuple[float, float]) -> None:
    e = Ellipse((1.5, -2.0), axes, angle)
    a, b = e.semi_axes
    c, s = math.cos(angle), math.sin(angle)
    ex = np.array([c, s])
    ey = np.array([-s, c])
    cen = np.array(e.center)
    cases = []
    for k in [0.0, 1e-14, 1e-9, 1e-5, 0.3, 0.999, 1.0, 1.001, 100.0]:
        for t in [0.0, 1e-12, 1e-7, 0.5]:
            cases.append(cen + k * a * ex + t * b * ey)
            cases.append(cen + t * a * ex + k * b * ey)
            cases.append(cen - k * a * ex - t * b * ey)
    for p in cases:
        inside = on_curve_residual(e, p) <= 1.0 and (
            (local(e, p)[0] / a) ** 2 + (local(e, p)[1] / b) ** 2 <= 1.0
        )
        q, _ = e.boundary_closest_point(p)
        assert on_curve_residual(e, q) <= 1e-12
        if not np.allclose(p, cen, atol=0.0) or a != b:
            n = normal_at(e, q)
            r = p - q
            assert abs(r[0] * n[1] - r[1] * n[0]) <= 1e-9 * max(1, np.hypot(*p), a, b)
        ref, _ = dense_reference(e, p)
        assert np.hypot(*(p - q)) == pytest.approx(ref, abs=1e-9 * max(1.0, a, b))
        if inside:
            assert e.distance(p) == 0.0 and e.contains(p)
            qq, c1 = e.closest_point(p)
            assert c1 == 1 and qq == pytest.approx(p)
        else:
            assert e.distance(p) == pytest.approx(ref, abs=1e-9 * max(1.0, a, b))


def test_medial_axis_and_circle_centre() -> None:
    e = Ellipse((0, 0), (4.0, 1.0), 0.0)
    q, cnt = e.boundary_closest_point((1.0, 0.0))  # on the medial axis |x| < 15/4
    assert cnt == 2
    # x0 = a² y0 / (a² − b²), x1 = ±b sqrt(1 − (x0/a)²)
    assert q[0] == pytest.approx(16 / 15)
    assert abs(q[1]) == pytest.approx(math.sqrt(1 - (4 / 15) ** 2))
    q, cnt = e.boundary_closest_point((3.9, 0.0))  # beyond the evolute's cusp
    assert cnt == 1 and q == pytest.approx([4, 0])
    q, cnt = e.boundary_closest_point((0.0, 0.0))
    assert cnt == 2
    assert abs(q[0]) < 1e-12 and abs(q[1]) == pytest.approx(1.0)
    q, cnt = Ellipse((0, 0), (2.0, 2.0), 0.0).boundary_closest_point((0.0, 0.0))
    assert cnt >= 2


# ---------------------------------------------------------------- segments


def segment_reference(e: Ellipse, a: np.ndarray, b: np.ndarray) -> float:
    """min over t of d(a + t(b − a), E): golden-section search on the convex function."""

    def f(t: float) -> float:
        return e.distance(a + t * (b - a))

    lo, hi = 0.0, 1.0
    g = (math.sqrt(5) - 1) / 2
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    fc, fd = f(c), f(d)
    for _ in range(90):
        if fc < fd:
            hi, d, fd = d, c, fc
            c = hi - g * (hi - lo)
            fc = f(c)
        else:
            lo, c, fc = c, d, fd
            d = lo + g * (hi - lo)
            fd = f(d)
    return min(fc, fd, f(0.0), f(1.0))


# rounded: GEOS mis-measures segments of denormal length (e.g. 1e-243), our kernels do not
_c = st.floats(-40, 40).map(lambda x: round(x, 9))
pt = st.tuples(_c, _c)


@SETTINGS
@given(ellipses(), pt, pt)
def test_segment_distance(e: Ellipse, a: tuple, b: tuple) -> None:
    pa, pb = np.array(a), np.array(b)
    got = e.segment_distance(pa, pb)
    scale = max(1.0, *e.semi_axes, np.hypot(*pa), np.hypot(*pb))
    assert got == pytest.approx(segment_reference(e, pa, pb), abs=1e-9 * scale)
    assert e.segment_distance(pb, pa) == pytest.approx(got, abs=1e-12 * scale)
    # against a fine polygon (inscribed: its distance over-estimates by <= sagitta)
    poly = shapely.Polygon(e.point_at(np.linspace(0, 2 * math.pi, 20000, endpoint=False)))
    seg = shapely.LineString([a, b]) if a != b else shapely.Point(a)
    sag = max(e.semi_axes) ** 2 / min(e.semi_axes) * (2 * math.pi / 20000) ** 2
    ref = poly.distance(seg)
    assert ref - sag - 1e-9 * scale <= got <= ref + 1e-9 * scale


@SETTINGS
@given(
    ellipses(),
    st.floats(0, 2 * math.pi),
    st.floats(0.0, 10.0),
    st.floats(-30, 30),
    st.floats(-30, 30),
)
def test_segment_tangent_family(e: Ellipse, phi: float, gap: float, s0: float, s1: float) -> None:
    """Segments parallel to the tangent at the support point e(φ), offset by gap."""
    n = np.array([math.cos(phi), math.sin(phi)])
    t = np.array([-n[1], n[0]])
    base = e.support_point(phi) + gap * n
    a, b = base + s0 * t, base + s1 * t
    got = e.segment_distance(a, b)
    scale = max(1.0, *e.semi_axes, np.hypot(*a), np.hypot(*b))
    if min(s0, s1) <= 0.0 <= max(s0, s1):
        assert got == pytest.approx(gap, abs=1e-9 * scale)
    else:
        assert got == pytest.approx(min(e.distance(a), e.distance(b)), abs=1e-9 * scale)


def test_segment_through_centre_and_contained() -> None:
    e = Ellipse((1, 1), (5.0, 0.5), 0.7)
    c = np.array(e.center)
    u = np.array([math.cos(2.0), math.sin(2.0)])
    assert e.segment_distance(c - 20 * u, c + 20 * u) == 0.0
    assert e.segment_distance(c, c + 0.1 * u) == 0.0
    assert e.segment_distance(c + 20 * u, c + 20 * u) == pytest.approx(e.distance(c + 20 * u))


# ---------------------------------------------------------------- misc


@settings(max_examples=50, deadline=None)
@given(ellipses())
def test_bounds_dilation_and_polygons(e: Ellipse) -> None:
    pts = e.point_at(np.linspace(0, 2 * math.pi, 100_000))
    b = e.bounds
    assert pts[:, 0].min() >= b[0] - 1e-12 * max(1, abs(b[0]))
    assert pts[:, 0].min() == pytest.approx(b[0], abs=1e-6 * max(e.semi_axes))
    assert pts[:, 1].max() == pytest.approx(b[3], abs=1e-6 * max(e.semi_axes))
    poly = e.to_shapely()
    assert len(poly.exterior.coords) - 1 >= 256
    assert poly.is_valid
    r = 0.37 * max(e.semi_axes)
    dil = e.dilated(r)
    assert dil.is_valid
    for q in np.asarray(dil.exterior.coords)[::37]:
        assert e.distance(q) == pytest.approx(r, abs=1e-9 * max(1, r, np.hypot(*q)))
    assert e.contains(e.center)
    assert not e.contains(np.array(e.center) + 1.01 * max(e.semi_axes))
    moved = e.translated((1.0, -2.0))
    assert moved.distance(np.add(e.center, (1.0, -2.0))) == 0.0
    assert e.boundary_points(64).shape == (64, 2)
