"""d(A, B) between 3D obstacles (r̄ of Assumption 5.1) and d(O_0, A), for every pair of
kinds, against sampling, SLSQP and exact edge-based references."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from hybridnav.geometry import (
    Box3D,
    Ellipsoid,
    Polytope,
    Shape3D,
    Sphere,
    Workspace3D,
    shape_distance_3d,
    shape_distance_bounds_3d,
    workspace_distance_to_3d,
)

KINDS = ["sphere", "box", "ellipsoid", "polytope"]
PAIRS = list(itertools.combinations_with_replacement(KINDS, 2))


def make(rng: np.random.Generator, kind: str, c: np.ndarray) -> Shape3D:
    s = float(rng.uniform(0.4, 2.0))
    if kind == "sphere":
        return Sphere(c, s)
    if kind == "box":
        return Box3D(c - rng.uniform(0.2, 2.0, 3), c + rng.uniform(0.2, 2.0, 3))
    if kind == "ellipsoid":
        return Ellipsoid(c, rng.uniform(0.2, 2.0, 3), Rotation.random(random_state=rng).as_matrix())
    p = rng.normal(size=(int(rng.integers(4, 25)), 3))
    return Polytope(c + s * p / np.linalg.norm(p, axis=1, keepdims=True))


def surface_samples(o: Shape3D, n: int, rng: np.random.Generator) -> np.ndarray:
    """Points of O (its mesh vertices plus random boundary points along rays)."""
    v, _ = o.mesh(40)
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    inner = v.mean(axis=0)
    pts = [v]
    far = inner + 10 * o.size * u
    hits = np.array([o.ray_distance(f, inner - f) for f in far])
    dirs = (inner - far) / np.linalg.norm(inner - far, axis=1, keepdims=True)
    pts.append(far + hits[:, None] * dirs)
    return np.vstack(pts)


def constraints(o: Shape3D, sl: slice) -> dict:
    """x[sl] ∈ O as an SLSQP inequality (>= 0)."""
    if isinstance(o, Sphere):
        c, r = np.array(o.center), o.radius
        return {"type": "ineq", "fun": lambda x: r * r - np.sum((x[sl] - c) ** 2)}
    if isinstance(o, Ellipsoid):
        c, rot, ax = np.array(o.center), o.rotation_matrix, np.array(o.semi_axes)
        return {"type": "ineq", "fun": lambda x: 1.0 - np.sum((((x[sl] - c) @ rot) / ax) ** 2)}
    h = ConvexHull(o.vertex_array)
    a, b = h.equations[:, :3], h.equations[:, 3]
    return {"type": "ineq", "fun": lambda x: -(a @ x[sl] + b)}


def slsqp_distance(a: Shape3D, b: Shape3D, x0: np.ndarray) -> float:
    res = minimize(
        lambda x: float(np.sum((x[:3] - x[3:]) ** 2)),
        x0,
        jac=lambda x: np.concatenate([2 * (x[:3] - x[3:]), -2 * (x[:3] - x[3:])]),
        constraints=[constraints(a, slice(0, 3)), constraints(b, slice(3, 6))],
        method="SLSQP",
        options={"ftol": 1e-16, "maxiter": 1000},
    )
    return math.sqrt(max(res.fun, 0.0))


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(PAIRS), st.integers(0, 2**32 - 1), st.floats(-0.5, 4.0))
def test_shape_distance_all_pairs(pair: tuple[str, str], seed: int, gap: float) -> None:
    rng = np.random.default_rng(seed)
    a = make(rng, pair[0], np.zeros(3))
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    ra = a.bounding_sphere[1]
    b0 = make(rng, pair[1], np.zeros(3))
    b = b0.translated(u * (ra + b0.bounding_sphere[1] + gap))
    d = shape_distance_3d(a, b)
    assert d == pytest.approx(shape_distance_3d(b, a), abs=1e-9)
    lo, up = shape_distance_bounds_3d(a, b)
    assert 0.0 <= lo <= up and up - lo <= 1e-9
    # an upper bound from samples of both shapes (every sampled pair is at least d apart)
    sa, sb = surface_samples(a, 400, rng), surface_samples(b, 400, rng)
    pair_min = min(float(np.min(np.linalg.norm(sb - p, axis=1))) for p in sa)
    assert d <= pair_min + 1e-12
    # from the sampled point of A closest to B: d <= d(p, B) for every p of A
    assert d <= min(b.distance(p) for p in sa) + 1e-12
    if pair_min > 0.05:
        # SLSQP from the best sampled pair
        i = int(np.argmin([b.distance(p) for p in sa]))
        pa = sa[i]
        pb, _ = b.closest_point(pa)
        ref = slsqp_distance(a, b, np.concatenate([pa, pb]))
        assert d == pytest.approx(ref, abs=1e-6)
    else:
        assert d <= pair_min + 1e-12


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.01, 3.0))
def test_polytope_pairs_exact_by_edges(seed: int, gap: float) -> None:
    """Between disjoint polytopes the closest pair lies on edges: d = min over the edges
    e of A of d(e, B) and of B of d(e, A) (exact, through the segment queries)."""
    rng = np.random.default_rng(seed)
    a = make(rng, "polytope", np.zeros(3))
    b0 = make(rng, "polytope", np.zeros(3))
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    b = b0.translated(u * (a.bounding_sphere[1] + b0.bounding_sphere[1] + gap))
    assert isinstance(a, Polytope) and isinstance(b, Polytope)
    ref = min(
        min(b.segment_distance(p, q) for p, q in a.edges),
        min(a.segment_distance(p, q) for p, q in b.edges),
    )
    assert shape_distance_3d(a, b) == pytest.approx(ref, abs=1e-12 * max(1.0, ref))


def test_exact_pairs() -> None:
    s1, s2 = Sphere((0, 0, 0), 1), Sphere((5, 0, 0), 2)
    assert shape_distance_3d(s1, s2) == 2.0
    b1, b2 = Box3D((0, 0, 0), (1, 1, 1)), Box3D((2, 3, 1), (4, 4, 4))
    assert shape_distance_3d(b1, b2) == pytest.approx(math.sqrt(1 + 4))
    assert shape_distance_3d(b1, b2.translated((-1.5, -2.5, 0))) == 0.0  # overlapping
    e = Ellipsoid((0, 0, 0), (3, 2, 1))
    assert shape_distance_3d(e, e.translated((0, 0, 3))) == pytest.approx(1.0, abs=1e-9)
    assert shape_distance_3d(e, Ellipsoid((8, 0, 0), (1, 2, 3))) == pytest.approx(4.0, abs=1e-9)
    p = b1.to_polytope()
    assert shape_distance_3d(p, b2) == pytest.approx(math.sqrt(5), abs=1e-12)
    assert shape_distance_3d(p, p.translated((0.5, 0.5, 0.5))) == 0.0
    assert shape_distance_3d(p, e.translated((0, 0, 6))) == pytest.approx(4.0, abs=1e-9)
    with pytest.raises(ValueError):
        shape_distance_3d(p, "box")  # type: ignore[arg-type]


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(KINDS), st.sampled_from(["box", "sphere"]), st.integers(0, 2**32 - 1))
def test_workspace_distance_to(kind: str, wkind: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    o = make(rng, kind, rng.uniform(-2, 2, 3))
    ws = Workspace3D(Box3D((-5, -6, -4), (5, 6, 4)) if wkind == "box" else Sphere((0.5, 0, 0), 6))
    d = workspace_distance_to_3d(ws, o)
    samples = surface_samples(o, 2000, rng)
    ref = min(ws.distance(p) for p in samples)
    assert d <= ref + 1e-12
    assert d == pytest.approx(ref, abs=0.05 * o.size)
    if isinstance(o, Ellipsoid | Sphere) and wkind == "sphere" and d > 0:
        # the farthest point from the centre, by SLSQP from the best sample
        c = np.array(ws.shape.center)
        far = samples[int(np.argmax(np.linalg.norm(samples - c, axis=1)))]
        res = minimize(
            lambda x: -float(np.sum((x - c) ** 2)),
            far,
            constraints=[constraints(o, slice(0, 3))],
            method="SLSQP",
            options={"ftol": 1e-15, "maxiter": 500},
        )
        assert d == pytest.approx(6 - math.sqrt(-res.fun), abs=1e-6)
    if isinstance(o, Box3D | Polytope):
        # the extreme points are vertices, which are among the samples: exact
        assert d == pytest.approx(ref, abs=1e-12)


def test_workspace_distance_outside_or_crossing_is_zero() -> None:
    ws = Workspace3D(Box3D((-5, -5, -5), (5, 5, 5)))
    assert workspace_distance_to_3d(ws, Sphere((4.5, 0, 0), 1)) == 0.0
    assert workspace_distance_to_3d(ws, Sphere((20, 0, 0), 1)) == 0.0
    assert workspace_distance_to_3d(ws, Sphere((0, 0, 0), 1)) == 4.0
    wsph = Workspace3D(Sphere((0, 0, 0), 10))
    e = Ellipsoid((0, 0, 0), (3, 2, 1))
    assert workspace_distance_to_3d(wsph, e) == pytest.approx(7.0)
    # centre shifted along the short axis: max of x0² + (x2 + 1)² on the ellipse
    # x0²/9 + x2² = 1 is at x2 = 1/8, |q| = sqrt(10.125)
    shifted = e.translated((0, 0, 1))
    assert workspace_distance_to_3d(wsph, shifted) == pytest.approx(
        10 - math.sqrt(10.125), abs=1e-12
    )
    # an ellipsoid whose centre is on the long axis: the farthest point is the far vertex
    assert workspace_distance_to_3d(wsph, e.translated((1, 0, 0))) == pytest.approx(6.0, abs=1e-12)
