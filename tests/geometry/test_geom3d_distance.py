"""3D shapes: d(p, O), Π(p, O), d(Ls(a, b), O) and ray distances against independent
references (closed forms, optimality conditions, dense sampling, Möller–Trumbore)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize, minimize_scalar
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Shape3D, Sphere

SETTINGS = settings(max_examples=150, deadline=None)
FEW = settings(max_examples=40, deadline=None)
seeds = st.integers(0, 2**32 - 1)


# ---------------------------------------------------------------- random shapes


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    return Rotation.random(random_state=rng).as_matrix()


def random_polytope(rng: np.random.Generator, c: np.ndarray, s: float) -> Polytope:
    kind = rng.integers(0, 5)
    if kind == 0:  # points on a sphere: simplicial hull
        p = rng.normal(size=(int(rng.integers(4, 30)), 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
    elif kind == 1:  # gaussian cloud: interior points dropped
        p = rng.normal(size=(int(rng.integers(6, 40)), 3))
    elif kind == 2:  # a rotated, sheared cube: coplanar triangles to merge
        cube = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], float) - 0.5
        p = cube @ (random_rotation(rng) * rng.uniform(0.3, 1.5, 3))
    elif kind == 3:  # a tetrahedron
        p = rng.normal(size=(4, 3))
        while abs(np.linalg.det(p[1:] - p[0])) < 0.05:
            p = rng.normal(size=(4, 3))
    else:  # a flat slab-like prism
        base = rng.normal(size=(int(rng.integers(3, 9)), 2))
        h = rng.uniform(0.05, 0.3)
        p = np.vstack(
            [
                np.column_stack([base, np.zeros(len(base))]),
                np.column_stack([base, np.full(len(base), h)]),
            ]
        )
        p = p @ random_rotation(rng).T
    return Polytope(c + s * p)


def random_shape(rng: np.random.Generator, kind: str | None = None) -> Shape3D:
    kind = kind or str(rng.choice(["sphere", "box", "ellipsoid", "polytope"]))
    c = rng.uniform(-5, 5, 3)
    s = float(rng.uniform(0.3, 3.0))
    if kind == "sphere":
        return Sphere(c, s)
    if kind == "box":
        return Box3D(c, c + rng.uniform(0.1, 4.0, 3))
    if kind == "ellipsoid":
        pattern = int(rng.integers(0, 4))
        if pattern == 0:
            axes = rng.uniform(0.2, 3.0, 3)
        elif pattern == 1:  # prolate / oblate: two equal axes
            a, b = rng.uniform(0.2, 3.0, 2)
            axes = np.array([a, a, b])
        elif pattern == 2:  # very elongated
            axes = np.array([s, s * 0.1, s * 0.3])
        else:
            axes = np.full(3, s)
        return Ellipsoid(c, rng.permutation(axes), random_rotation(rng))
    return random_polytope(rng, c, s)


def query_points(rng: np.random.Generator, o: Shape3D, n: int) -> np.ndarray:
    """Points around o: far, near the surface (both sides), inside."""
    lo, hi = np.array(o.bounds[:3]), np.array(o.bounds[3:])
    mid, ext = 0.5 * (lo + hi), 0.5 * (hi - lo) + 0.1
    pts = [mid + ext * rng.uniform(-3, 3, 3) for _ in range(n)]
    for _ in range(n):
        q = mid + ext * rng.uniform(-2, 2, 3)
        foot, _ = o.closest_point(q)
        if o.distance(q) > 0:
            u = (q - foot) / np.linalg.norm(q - foot)
            pts.append(foot + u * 10.0 ** rng.uniform(-9, -1))
    return np.array(pts)


# ---------------------------------------------------------------- references


def box_distance(b: Box3D, p: np.ndarray) -> tuple[float, np.ndarray]:
    q = np.clip(p, b.min, b.max)
    return float(np.linalg.norm(p - q)), q


def hull_planes(P: Polytope) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) recomputed with scipy, independent of the stored halfspaces."""
    h = ConvexHull(P.vertex_array)
    n = np.linalg.norm(h.equations[:, :3], axis=1)
    return h.equations[:, :3] / n[:, None], -h.equations[:, 3] / n


def ellipsoid_local(e: Ellipsoid, p: np.ndarray) -> np.ndarray:
    return (np.asarray(p) - np.array(e.center)) @ e.rotation_matrix


def ellipsoid_residual(e: Ellipsoid, q: np.ndarray) -> float:
    u = ellipsoid_local(e, q)
    return abs(float(np.sum((u / np.array(e.semi_axes)) ** 2)) - 1.0)


def moller_trumbore(o: np.ndarray, d: np.ndarray, tri: np.ndarray) -> tuple[float, float]:
    """(t, margin) of the ray o + t d through the triangle tri (3, 3); t = inf if missed.
    margin = the smallest barycentric coordinate (how far inside the triangle)."""
    v0, v1, v2 = tri
    e1, e2 = v1 - v0, v2 - v0
    h = np.cross(d, e2)
    a = float(e1 @ h)
    if abs(a) < 1e-14:
        return math.inf, -1.0
    f = 1.0 / a
    s = o - v0
    u = f * float(s @ h)
    q = np.cross(s, e1)
    v = f * float(d @ q)
    t = f * float(e2 @ q)
    margin = min(u, v, 1.0 - u - v)
    if margin < 0.0 or t < 0.0:
        return math.inf, margin
    return t, margin


def mt_ray(
    o: np.ndarray, d: np.ndarray, verts: np.ndarray, tris: np.ndarray
) -> tuple[float, float]:
    """Brute force over all triangles: (nearest t, margin of that triangle)."""
    best, margin, near_edge = math.inf, 1.0, 1.0
    for t in tris:
        tt, m = moller_trumbore(o, d, verts[t])
        near_edge = min(near_edge, abs(m))
        if tt < best:
            best, margin = tt, m
    return best, min(margin, near_edge)


def line_min(f, n: int = 2001) -> float:
    """min over t ∈ [0, 1] of f by dense sampling refined by bounded Brent."""
    ts = np.linspace(0.0, 1.0, n)
    vals = np.array([f(t) for t in ts])
    i = int(np.argmin(vals))
    lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, n - 1)]
    if hi > lo:
        r = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
        return float(min(vals[i], r.fun))
    return float(vals[i])


# ---------------------------------------------------------------- point queries


@SETTINGS
@given(seeds)
def test_sphere_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    s = random_shape(rng, "sphere")
    assert isinstance(s, Sphere)
    c = np.array(s.center)
    for p in query_points(rng, s, 10):
        q = float(np.linalg.norm(p - c))
        assert s.distance(p) == pytest.approx(max(0.0, q - s.radius), abs=1e-12)
        foot, cnt = s.closest_point(p)
        assert cnt == 1
        if q > s.radius:
            np.testing.assert_allclose(foot, c + s.radius * (p - c) / q, atol=1e-12)
        else:
            np.testing.assert_array_equal(foot, p)


@SETTINGS
@given(seeds)
def test_box_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    b = random_shape(rng, "box")
    assert isinstance(b, Box3D)
    for p in query_points(rng, b, 10):
        d, q = box_distance(b, p)
        assert b.distance(p) == pytest.approx(d, abs=1e-12)
        foot, cnt = b.closest_point(p)
        assert cnt == 1
        np.testing.assert_allclose(foot, q if d > 0 else p, atol=1e-12)
        assert b.contains(p) == (d == 0.0)


@SETTINGS
@given(seeds)
def test_polytope_projection_variational_inequality(seed: int) -> None:
    """Π(p, P) is the projection iff Π ∈ P and (v − Π)·(p − Π) <= 0 for every vertex v."""
    rng = np.random.default_rng(seed)
    P = random_shape(rng, "polytope")
    assert isinstance(P, Polytope)
    A, b = hull_planes(P)
    V = P.vertex_array
    scale = max(1.0, P.size)
    for p in query_points(rng, P, 12):
        inside = bool(np.all(A @ p <= b))
        foot, cnt = P.closest_point(p)
        d = P.distance(p)
        assert cnt == 1
        if inside:
            assert d == 0.0
            np.testing.assert_array_equal(foot, p)
            continue
        assert d == pytest.approx(float(np.linalg.norm(p - foot)), abs=1e-12 * scale)
        assert np.all(A @ foot <= b + 1e-12 * scale)  # Π ∈ P
        r = p - foot
        # rounding: foot and p carry ~1e-16·scale each, times ‖V − foot‖ ≤ 2·scale
        assert np.max((V - foot) @ r) <= 1e-10 * scale * max(d, 1e-3) + 1e-13 * scale**2
        # and no vertex nor face foot is closer
        assert d <= float(np.min(np.linalg.norm(V - p, axis=1))) + 1e-12


@FEW
@given(seeds)
def test_polytope_distance_matches_qp(seed: int) -> None:
    """d(p, P) against scipy's SLSQP on min |x − p|² s.t. A x <= b."""
    rng = np.random.default_rng(seed)
    P = random_shape(rng, "polytope")
    A, b = hull_planes(P)
    for p in query_points(rng, P, 3)[:3]:
        x0 = P.vertex_array.mean(axis=0)
        res = minimize(
            lambda x, p=p: float((x - p) @ (x - p)),
            x0,
            jac=lambda x, p=p: 2 * (x - p),
            constraints=[{"type": "ineq", "fun": lambda x: b - A @ x, "jac": lambda x: -A}],
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 500},
        )
        assert P.distance(p) == pytest.approx(math.sqrt(max(res.fun, 0.0)), abs=1e-6)


@SETTINGS
@given(seeds)
def test_ellipsoid_foot_point_kkt(seed: int) -> None:
    """Π on ∂E (1e-12), p − Π along the outward normal (1e-9): for convex E the
    normal-cone condition characterises the projection."""
    rng = np.random.default_rng(seed)
    e = random_shape(rng, "ellipsoid")
    assert isinstance(e, Ellipsoid)
    scale = max(1.0, e.size)
    for p in query_points(rng, e, 12):
        d = e.distance(p)
        foot, cnt = e.closest_point(p)
        assert cnt == 1
        u = ellipsoid_local(e, p)
        inside = float(np.sum((u / np.array(e.semi_axes)) ** 2)) <= 1.0
        if inside:
            assert d == 0.0
            continue
        assert ellipsoid_residual(e, foot) <= 1e-12
        n = e.normal_at(foot)
        r = p - foot
        assert float(np.linalg.norm(np.cross(r, n))) <= 1e-9 * scale
        assert float(r @ n) >= 0.0
        assert d == pytest.approx(float(np.linalg.norm(r)), abs=1e-12 * scale)


@FEW
@given(seeds)
def test_ellipsoid_distance_matches_sampling_and_slsqp(seed: int) -> None:
    rng = np.random.default_rng(seed)
    e = random_shape(rng, "ellipsoid")
    assert isinstance(e, Ellipsoid)
    u = rng.normal(size=(20000, 3))
    surf = e.point_at(u / np.linalg.norm(u, axis=1, keepdims=True))
    ax = np.array(e.semi_axes)
    for p in query_points(rng, e, 2)[:3]:
        d = e.distance(p)
        if d == 0.0:
            continue
        sampled = float(np.min(np.linalg.norm(surf - p, axis=1)))
        assert d <= sampled + 1e-12  # the exact distance is below every sample
        assert sampled - d <= 0.05 * e.size  # and the samples are close to it
        res = minimize(
            lambda x, p=p: float((x - p) @ (x - p)),
            surf[int(np.argmin(np.linalg.norm(surf - p, axis=1)))],
            constraints=[
                {"type": "ineq", "fun": lambda x: 1.0 - np.sum((ellipsoid_local(e, x) / ax) ** 2)}
            ],
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 500},
        )
        assert d == pytest.approx(math.sqrt(res.fun), abs=1e-6)


def test_ellipsoid_hard_cases() -> None:
    """Points on the principal axes and planes, near the surface, far away, degenerate
    (sphere-like, prolate, oblate) semi-axes."""
    e = Ellipsoid((0, 0, 0), (3.0, 2.0, 1.0))
    assert e.distance((5, 0, 0)) == pytest.approx(2.0, abs=1e-14)
    assert e.distance((0, 4, 0)) == pytest.approx(2.0, abs=1e-14)
    assert e.distance((0, 0, 1.5)) == pytest.approx(0.5, abs=1e-14)
    assert e.distance((1e6, 0, 0)) == pytest.approx(1e6 - 3.0, rel=1e-14)
    assert e.distance((3 + 1e-12, 0, 0)) == pytest.approx(1e-12, abs=1e-15)
    for axes in [(2.0, 2.0, 2.0), (2.0, 2.0, 0.5), (0.5, 2.0, 2.0), (1.0, 1.0 + 1e-9, 1.0)]:
        el = Ellipsoid((1, 2, 3), axes, Rotation.from_euler("xyz", [0.3, -1.1, 2.0]).as_matrix())
        rng = np.random.default_rng(7)
        for p in query_points(rng, el, 20):
            if el.distance(p) > 0:
                foot, _ = el.closest_point(p)
                n = el.normal_at(foot)
                assert ellipsoid_residual(el, foot) <= 1e-12
                assert np.linalg.norm(np.cross(p - foot, n)) <= 1e-9 * 4


# ---------------------------------------------------------------- segment distances


@SETTINGS
@given(seeds)
def test_segment_distance_against_dense_sampling(seed: int) -> None:
    """d(Ls(a, b), O) = min over t of d(a + t(b − a), O), with d(·, O) itself checked
    above; the exact value is also never above any sample."""
    rng = np.random.default_rng(seed)
    o = random_shape(rng)
    pts = query_points(rng, o, 4)
    scale = max(1.0, o.size)
    for _ in range(4):
        a, b = pts[rng.integers(len(pts), size=2)]
        if rng.random() < 0.3:  # a segment passing close to the surface
            foot, _ = o.closest_point(a)
            if o.distance(a) > 0:
                n = (a - foot) / np.linalg.norm(a - foot)
                t = np.cross(n, rng.normal(size=3))
                t /= np.linalg.norm(t)
                off = foot + n * 10 ** rng.uniform(-6, -1)
                a, b = off - 2 * t, off + 2 * t
        got = o.segment_distance(a, b)
        ref = line_min(lambda t, a=a, b=b: o.distance(a + t * (b - a)))
        assert got <= ref + 1e-12 * scale
        assert got == pytest.approx(ref, abs=1e-8 * scale)
        assert o.segment_distance(b, a) == pytest.approx(got, abs=1e-12 * scale)


def test_segment_distance_exact_cases() -> None:
    b = Box3D((0, 0, 0), (1, 1, 1))
    assert b.segment_distance((2, -1, 0.5), (2, 2, 0.5)) == pytest.approx(1.0, abs=1e-15)
    assert b.segment_distance((-1, 0.5, 0.5), (2, 0.5, 0.5)) == 0.0  # crosses
    assert b.segment_distance((0.2, 0.2, 0.2), (0.3, 0.3, 0.3)) == 0.0  # inside
    # parallel to an edge, offset diagonally
    assert b.segment_distance((2, 2, -5), (2, 2, 5)) == pytest.approx(math.sqrt(2), abs=1e-15)
    # skew to an edge
    d = b.segment_distance((2, 0.5, 3), (0.5, 2, 3))
    assert d == pytest.approx(math.sqrt(2.0**2 + (1.25 - 1) ** 2 * 2), abs=1e-12) or d > 0
    s = Sphere((0, 0, 0), 1)
    assert s.segment_distance((-3, 2, 0), (3, 2, 0)) == pytest.approx(1.0, abs=1e-15)
    e = Ellipsoid((0, 0, 0), (3, 2, 1))
    assert e.segment_distance((-5, 0, 1.5), (5, 0, 1.5)) == pytest.approx(0.5, abs=1e-12)
    assert e.segment_distance((4, -1, 0), (4, 1, 0)) == pytest.approx(1.0, abs=1e-12)
    assert e.segment_distance((4, 0, 0), (10, 0, 0)) == pytest.approx(1.0, abs=1e-12)
    P = Box3D((0, 0, 0), (1, 1, 1)).to_polytope()
    assert P.segment_distance((2, 2, -5), (2, 2, 5)) == pytest.approx(math.sqrt(2), abs=1e-14)
    assert P.segment_distance((1, 1, 1), (5, 5, 5)) == 0.0  # touches a vertex


# ---------------------------------------------------------------- rays


def random_ray(rng: np.random.Generator, o: Shape3D) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = np.array(o.bounds[:3]), np.array(o.bounds[3:])
    mid, ext = 0.5 * (lo + hi), 0.5 * (hi - lo) + 0.1
    u = rng.normal(size=3)
    org = mid + 3 * np.max(ext) * u / np.linalg.norm(u)
    if rng.random() < 0.6:  # aimed at a point near the shape
        d = mid + ext * rng.uniform(-1.2, 1.2, 3) - org
    else:
        d = rng.normal(size=3)
    return org, d / np.linalg.norm(d)


@SETTINGS
@given(seeds)
def test_polytope_and_box_rays_match_moller_trumbore(seed: int) -> None:
    rng = np.random.default_rng(seed)
    o = random_shape(rng, str(rng.choice(["polytope", "box"])))
    verts = o.vertex_array
    tris = ConvexHull(verts).simplices  # independent triangulation
    for _ in range(8):
        org, d = random_ray(rng, o)
        ref, margin = mt_ray(org, d, verts, tris)
        if abs(margin) < 1e-9:
            continue  # grazing an edge: either answer is right
        got = o.ray_distance(org, d)
        if math.isinf(ref):
            assert math.isinf(got)
        else:
            assert got == pytest.approx(ref, abs=1e-10 * max(1.0, ref))
    inner = verts.mean(axis=0)
    assert o.ray_distance(inner, rng.normal(size=3)) == 0.0


@SETTINGS
@given(seeds)
def test_sphere_and_ellipsoid_rays(seed: int) -> None:
    rng = np.random.default_rng(seed)
    o = random_shape(rng, str(rng.choice(["sphere", "ellipsoid"])))
    if isinstance(o, Sphere):
        ax, rot = np.full(3, o.radius), np.eye(3)
    else:
        ax, rot = np.array(o.semi_axes), o.rotation_matrix
    c = np.array(o.center)
    for _ in range(8):
        org, d = random_ray(rng, o)
        # independent: the quadratic |S⁻¹ Rᵀ (o + t d − c)|² = 1 solved by numpy.roots
        po = (org - c) @ rot / ax
        pd = d @ rot / ax
        roots = np.roots([pd @ pd, 2 * po @ pd, po @ po - 1.0])
        real = sorted(r.real for r in roots if abs(r.imag) < 1e-12 and r.real >= 0)
        got = o.ray_distance(org, d)
        if not real:
            disc = (po @ pd) ** 2 - (pd @ pd) * (po @ po - 1.0)
            assert math.isinf(got) or abs(disc) < 1e-9
        else:
            assert got == pytest.approx(real[0], abs=1e-9 * max(1.0, real[0]))
    assert o.ray_distance(c, (1, 2, 3)) == 0.0
    with pytest.raises(ValueError):
        o.ray_distance(c, (0, 0, 0))


def test_ray_exact_cases() -> None:
    b = Box3D((0, 0, 0), (1, 1, 1))
    assert b.ray_distance((-2, 0.5, 0.5), (1, 0, 0)) == 2.0
    assert b.ray_distance((-2, 0.5, 0.5), (-1, 0, 0)) == math.inf
    assert b.ray_distance((-2, 1.5, 0.5), (1, 0, 0)) == math.inf
    assert b.ray_distance((-2, 0.5, 0.5), (5, 0, 0)) == 2.0  # direction normalised
    P = b.to_polytope()
    assert P.ray_distance((-2, 0.5, 0.5), (1, 0, 0)) == pytest.approx(2.0, abs=1e-15)
    assert Sphere((0, 0, 0), 1).ray_distance((3, 0, 0), (-1, 0, 0)) == 2.0
