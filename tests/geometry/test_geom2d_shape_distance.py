"""shape_distance for every pair of kinds, and workspace_distance_to."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from hybridnav.geometry import (
    Box,
    Disk,
    Ellipse,
    Polygon,
    Shape2D,
    Workspace,
    shape_distance,
    workspace_distance_to,
)

KINDS = ["disk", "ellipse", "box", "polygon"]


def make(kind: str, rng: np.random.Generator, spread: float) -> Shape2D:
    c = rng.uniform(-spread, spread, 2)
    s = rng.uniform(0.3, 3.0)
    if kind == "disk":
        return Disk(c, s)
    if kind == "ellipse":
        return Ellipse(c, (s, s * rng.choice([0.1, 0.5, 1.0, 2.0])), rng.uniform(-3, 3))
    if kind == "box":
        return Box(c, c + np.array([s, s * rng.uniform(0.2, 3)]))
    n = int(rng.integers(3, 15))
    gaps = rng.uniform(0.2, 1.0, n)  # angular gaps < π: star-shaped, hence simple
    ang = np.cumsum(gaps) / gaps.sum() * 2 * math.pi
    rad = rng.uniform(0.3, 1.0, n)
    return Polygon(c + s * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]))


def support(shape: Shape2D, phi: np.ndarray) -> np.ndarray:
    """h_S(n(φ)) = max over S of n·x, vectorised over the angles φ."""
    n = np.column_stack([np.cos(phi), np.sin(phi)])
    if isinstance(shape, Disk):
        return n @ np.array(shape.center) + shape.radius
    if isinstance(shape, Ellipse):
        return np.sum(shape.support_point(phi) * n, axis=1)
    v = shape.vertex_array
    return np.max(n @ v.T, axis=1)


def dual_distance(a: Shape2D, b: Shape2D) -> float:
    """d(A, B) = max over unit n of −h_B(−n) − h_A(n) (convex A, B; <= 0 if they meet)."""

    def g(phi: np.ndarray) -> np.ndarray:
        return -support(b, phi + math.pi) - support(a, phi)

    phi = np.linspace(0, 2 * math.pi, 200_000, endpoint=False)
    vals = g(phi)
    i = int(np.argmax(vals))
    lo, hi = phi[i] - 2 * math.pi / 200_000, phi[i] + 2 * math.pi / 200_000
    r = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        c, d = hi - r * (hi - lo), lo + r * (hi - lo)
        if g(np.array([c]))[0] > g(np.array([d]))[0]:
            hi = d
        else:
            lo = c
    return max(0.0, float(max(vals[i], g(np.array([0.5 * (lo + hi)]))[0])))


def reference(a: Shape2D, b: Shape2D) -> tuple[float, float]:
    """(reference distance, its error bound)."""
    if isinstance(a, Disk) and isinstance(b, Disk):
        d = math.hypot(a.center[0] - b.center[0], a.center[1] - b.center[1])
        return max(0.0, d - a.radius - b.radius), 1e-12
    exact = not isinstance(a, Ellipse | Disk) and not isinstance(b, Ellipse | Disk)
    if exact:
        return a.to_shapely().distance(b.to_shapely()), 1e-12
    if isinstance(a, Disk) and not isinstance(b, Ellipse):
        return max(0.0, b.to_shapely().distance(shapely.Point(a.center)) - a.radius), 1e-12
    if isinstance(b, Disk) and not isinstance(a, Ellipse):
        return reference(b, a)
    convex = all(s.is_convex for s in (a, b))
    if convex:
        return dual_distance(a, b), 1e-9
    # a non-convex polygon and an ellipse: shapely with a very fine inscribed polygon
    e, other = (a, b) if isinstance(a, Ellipse) else (b, a)
    assert isinstance(e, Ellipse)
    n = 100_000
    fine = shapely.Polygon(e.point_at(np.linspace(0, 2 * math.pi, n, endpoint=False)))
    g = other.to_shapely() if not isinstance(other, Disk) else shapely.Point(other.center)
    sag = max(e.semi_axes) ** 2 / min(e.semi_axes) * (2 * math.pi / n) ** 2
    return fine.distance(g), sag


@pytest.mark.parametrize("ka", KINDS)
@pytest.mark.parametrize("kb", KINDS)
def test_shape_distance_pairs(ka: str, kb: str) -> None:
    rng = np.random.default_rng(hash((ka, kb)) % 2**32)
    n_trials = 12 if "ellipse" in (ka, kb) else 40
    for trial in range(n_trials):
        a = make(ka, rng, 6.0 if trial % 3 else 1.0)  # some overlapping pairs
        b = make(kb, rng, 6.0 if trial % 3 else 1.0)
        d = shape_distance(a, b)
        ref, err = reference(a, b)
        assert d >= 0.0
        assert shape_distance(b, a) == pytest.approx(d, abs=1e-7 * max(1, d))
        rel = 1e-7 if "ellipse" in (ka, kb) else 1e-9
        # the sagitta bound of an inscribed polygon is one-sided (it is farther)
        assert ref - err - rel * max(1, ref) <= d <= ref + rel * max(1, ref), (a, b)


def test_shape_distance_contained_and_touching() -> None:
    big = Polygon([(-10, -10), (10, -10), (10, 10), (-10, 10)])
    assert shape_distance(big, Ellipse((0, 0), (1, 2), 0.3)) == 0.0
    assert shape_distance(Ellipse((0, 0), (1, 2), 0.3), big) == 0.0
    assert shape_distance(Ellipse((0, 0), (5, 4), 0.0), Ellipse((0, 0), (1, 2), 0.3)) == 0.0
    assert shape_distance(big, Box((-1, -1), (1, 1))) == 0.0
    assert shape_distance(Box((0, 0), (1, 1)), Box((1, 0), (2, 1))) == 0.0
    assert shape_distance(Box((0, 0), (1, 1)), Box((3, 0), (4, 1))) == 2.0
    assert shape_distance(Disk((0, 0), 1), Disk((3, 4), 1)) == pytest.approx(3.0)
    # two ellipses touching externally at (2, 0)
    e1 = Ellipse((0, 0), (2, 1), 0.0)
    e2 = Ellipse((3, 0), (1, 3), 0.0)
    assert shape_distance(e1, e2) == pytest.approx(0.0, abs=1e-9)
    e3 = Ellipse((3.5, 0), (1, 3), 0.0)
    assert shape_distance(e1, e3) == pytest.approx(0.5, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31), st.sampled_from(KINDS))
def test_workspace_distance_to(seed: int, kind: str) -> None:
    rng = np.random.default_rng(seed)
    ws = Workspace(Polygon([(-9, -9), (9, -9), (9, 9), (0, 2), (-9, 9)]))
    s = make(kind, rng, 9.0)
    d = workspace_distance_to(ws, s)
    w = ws.to_shapely()
    g = s.to_shapely(quad_segs=512) if not isinstance(s, Disk) else None
    if isinstance(s, Disk):
        P = shapely.Point(s.center)
        ref = 0.0 if not w.contains(P) else max(0.0, w.exterior.distance(P) - s.radius)
        err = 1e-12
    else:
        assert g is not None
        ref = 0.0 if not w.contains(g) else w.exterior.distance(g)
        err = 1e-12
        if isinstance(s, Ellipse):
            n = len(g.exterior.coords) - 1
            err = max(s.semi_axes) ** 2 / min(s.semi_axes) * (2 * math.pi / n) ** 2
    assert ref - err - 1e-9 <= d <= ref + 1e-9
    assert workspace_distance_to(ws, s.translated((100.0, 0.0))) == 0.0
