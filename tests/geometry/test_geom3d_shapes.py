"""3D shapes: validation, value semantics, bounds, meshes, support points, workspaces."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Sphere, Workspace3D

ROT = Rotation.from_euler("zyx", [0.7, -0.4, 1.9]).as_matrix()


def cube_points(lo: float = 0.0, hi: float = 1.0) -> np.ndarray:
    return (
        np.array([[(i & 1), (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], float) * (hi - lo) + lo
    )


def all_shapes() -> list:
    rng = np.random.default_rng(3)
    return [
        Sphere((1, 2, 3), 0.5),
        Box3D((0, 0, 0), (1, 2, 3)),
        Ellipsoid((0, 1, 0), (3, 1, 0.5), ROT),
        Polytope(rng.normal(size=(25, 3))),
        Polytope(cube_points() @ ROT.T),
    ]


# ---------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "make",
    [
        lambda: Sphere((0, 0, 0), 0.0),
        lambda: Sphere((0, 0, 0), -1.0),
        lambda: Sphere((0, 0, math.nan), 1.0),
        lambda: Sphere((0, 0), 1.0),
        lambda: Sphere((0, 0, 0), "x"),
        lambda: Box3D((0, 0, 0), (1, 0, 1)),
        lambda: Box3D((0, 0, 0), (1, 1, -1)),
        lambda: Box3D((0, 0, 0), (1, 1, math.inf)),
        lambda: Ellipsoid((0, 0, 0), (1, 1, 0)),
        lambda: Ellipsoid((0, 0, 0), (1, 1)),
        lambda: Ellipsoid((0, 0, 0), (1, 2, 3), np.eye(3) * 1.001),  # not orthonormal
        lambda: Ellipsoid((0, 0, 0), (1, 2, 3), np.diag([1.0, 1.0, -1.0])),  # reflection
        lambda: Ellipsoid((0, 0, 0), (1, 2, 3), np.eye(2)),
        lambda: Ellipsoid((0, 0, 0), (1, 2, 3), [[1, 0, 0], [0, 1, 0], [0, 0, math.nan]]),
        lambda: Ellipsoid((0, 0, 0), (1, 2, 3), [[1, 1e-6, 0], [0, 1, 0], [0, 0, 1]]),
        lambda: Polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0]]),  # < 4 points
        lambda: Polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0]]),  # planar
        lambda: Polytope([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]]),  # collinear
        lambda: Polytope(np.zeros((6, 3))),  # one point
        lambda: Polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, math.nan]]),
        lambda: Polytope(np.zeros((5, 2))),
        lambda: Workspace3D(Ellipsoid((0, 0, 0), (1, 2, 3))),
    ],
)
def test_invalid_shapes_raise_value_error(make) -> None:
    with pytest.raises(ValueError):
        make()


def test_rotation_within_tolerance_is_accepted() -> None:
    r = ROT + 1e-12
    e = Ellipsoid((0, 0, 0), (1, 2, 3), r)
    assert e.rotation_matrix.shape == (3, 3)
    assert Ellipsoid((0, 0, 0), (1, 2, 3)).rotation == ((1, 0, 0), (0, 1, 0), (0, 0, 1))


# ---------------------------------------------------------------- value semantics


def test_frozen_hashable_equal() -> None:
    a = Sphere((0, 0, 0), 1)
    assert a == Sphere([0.0, 0.0, 0.0], 1.0) and hash(a) == hash(Sphere((0, 0, 0), 1))
    with pytest.raises(AttributeError):
        a.radius = 2.0  # type: ignore[misc]
    assert Box3D((0, 0, 0), (1, 1, 1)) == Box3D((0, 0, 0), (1, 1, 1))
    p = Polytope(cube_points())
    q = Polytope(np.vstack([cube_points(), [[0.5, 0.5, 0.5]]]))  # interior point dropped
    assert p.vertices == q.vertices and hash(p) == hash(q)
    assert len(p.vertices) == 8
    assert {Sphere((0, 0, 0), 1), Sphere((0, 0, 0), 1)} == {a}


def test_polytope_structure() -> None:
    p = Polytope(cube_points() @ ROT.T)
    assert p.n_faces == 6  # coplanar hull triangles merged
    assert p.triangles.shape == (12, 3)
    assert p.edges.shape == (12, 2, 3)  # the face diagonals are not edges
    a, b = p.halfspaces
    np.testing.assert_allclose(np.linalg.norm(a, axis=1), 1.0, atol=1e-14)
    assert np.all(p.vertex_array @ a.T <= b + 1e-12)
    # every edge has length 1
    np.testing.assert_allclose(np.linalg.norm(p.edges[:, 0] - p.edges[:, 1], axis=1), 1.0)
    rng = np.random.default_rng(0)
    t = Polytope(rng.normal(size=(30, 3)))
    v, f, e = len(t.vertices), t.n_faces, len(t.edges)
    assert v - e + f == 2  # Euler's formula for a convex polyhedron


# ---------------------------------------------------------------- bounds, translation


@pytest.mark.parametrize("shape", all_shapes(), ids=lambda s: type(s).__name__)
def test_bounds_are_tight(shape) -> None:
    b = np.array(shape.bounds)
    lo, hi = b[:3], b[3:]
    for i in range(3):
        e = np.zeros(3)
        e[i] = 1.0
        assert shape.support(e)[i] == pytest.approx(hi[i], abs=1e-12)
        assert shape.support(-e)[i] == pytest.approx(lo[i], abs=1e-12)
    v, _ = shape.mesh(24)
    assert np.all(v >= lo - 1e-12) and np.all(v <= hi + 1e-12)


@pytest.mark.parametrize("shape", all_shapes(), ids=lambda s: type(s).__name__)
def test_translated(shape) -> None:
    v = np.array([0.5, -2.0, 3.0])
    t = shape.translated(v)
    assert type(t) is type(shape)
    np.testing.assert_allclose(
        np.array(t.bounds), np.array(shape.bounds) + np.tile(v, 2), atol=1e-12
    )
    rng = np.random.default_rng(1)
    for p in rng.normal(size=(20, 3)) * 4:
        assert t.distance(p + v) == pytest.approx(shape.distance(p), abs=1e-12)
        assert t.segment_distance(p + v, v) == pytest.approx(
            shape.segment_distance(p, 0 * v), abs=1e-11
        )
    with pytest.raises(ValueError):
        shape.translated((1, 2))


@pytest.mark.parametrize("shape", all_shapes(), ids=lambda s: type(s).__name__)
def test_support_maximises(shape) -> None:
    rng = np.random.default_rng(2)
    v, _ = shape.mesh(48)
    for u in rng.normal(size=(20, 3)):
        s = shape.support(u)
        assert shape.distance(s) <= 1e-12 * max(1.0, shape.size)
        assert float(u @ s) >= float(np.max(v @ u)) - 1e-12
    with pytest.raises(ValueError):
        shape.support((0, 0, 0))


# ---------------------------------------------------------------- meshes


@pytest.mark.parametrize("shape", all_shapes(), ids=lambda s: type(s).__name__)
def test_mesh_closed_outward_on_surface(shape) -> None:
    v, t = shape.mesh(12)
    assert v.ndim == 2 and v.shape[1] == 3 and t.ndim == 2 and t.shape[1] == 3
    assert t.dtype.kind == "i" and t.min() >= 0 and t.max() < len(v)
    # every vertex lies on ∂O: in O and with free space next to it
    scale = max(1.0, shape.size)
    for q in v:
        assert shape.distance(q) <= 1e-12 * scale
    # closed 2-manifold: every directed edge appears once, with its reverse once
    edges = {}
    for a, b, c in t:
        for e in ((a, b), (b, c), (c, a)):
            edges[e] = edges.get(e, 0) + 1
    assert all(n == 1 for n in edges.values())
    assert all((b, a) in edges for a, b in edges)
    # outward: the signed volume is positive (and close to the true volume for exact meshes)
    vol = float(np.sum(np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])))) / 6
    assert vol > 0
    if isinstance(shape, Box3D):
        assert vol == pytest.approx(float(np.prod(np.array(shape.max) - np.array(shape.min))))
    if isinstance(shape, Sphere):
        v2, t2 = shape.mesh(64)
        vol2 = (
            float(np.sum(np.einsum("ij,ij->i", v2[t2[:, 0]], np.cross(v2[t2[:, 1]], v2[t2[:, 2]]))))
            / 6
        )
        assert vol2 == pytest.approx(4 / 3 * math.pi * shape.radius**3, rel=2e-3)
    with pytest.raises(ValueError):
        shape.mesh(2)


# ---------------------------------------------------------------- contains


@pytest.mark.parametrize("shape", all_shapes(), ids=lambda s: type(s).__name__)
def test_contains_matches_distance(shape) -> None:
    rng = np.random.default_rng(4)
    lo, hi = np.array(shape.bounds[:3]), np.array(shape.bounds[3:])
    for p in rng.uniform(lo - 1, hi + 1, size=(200, 3)):
        assert shape.contains(p) == (shape.distance(p) == 0.0) or shape.distance(p) < 1e-11
    v, _ = shape.mesh(8)
    assert all(shape.contains(q) for q in v)
    assert shape.is_convex


# ---------------------------------------------------------------- workspace


def test_box_workspace() -> None:
    w = Workspace3D(Box3D((-2, -3, -4), (2, 3, 4)))
    assert w.distance((0, 0, 0)) == 2.0
    assert w.distance((1.5, 0, 0)) == 0.5
    assert w.distance((5, 0, 0)) == 0.0
    q, n = w.closest_point((1.5, 0, 0))
    np.testing.assert_array_equal(q, [2, 0, 0])
    assert n == 1
    assert w.closest_point((0, 0, 0))[1] == 2  # x = ±2 tie
    assert Workspace3D(Box3D((-1, -1, -1), (1, 1, 1))).closest_point((0, 0, 0))[1] == 6
    assert w.segment_distance((0, 0, 0), (1.5, 0, 0)) == 0.5
    assert w.segment_distance((0, 0, 0), (5, 0, 0)) == 0.0
    assert w.ray_distance((0, 0, 0), (1, 0, 0)) == 2.0
    assert w.ray_distance((0, 0, 0), (0, 0, -1)) == 4.0
    assert w.ray_distance((0, 0, 0), (1, 1, 0)) == pytest.approx(2 * math.sqrt(2))
    assert w.ray_distance((9, 0, 0), (1, 0, 0)) == 0.0
    assert w.contains((2, 3, 4)) and not w.contains((2.1, 0, 0))
    assert w.bounds == (-2, -3, -4, 2, 3, 4)
    assert w.translated((1, 1, 1)).distance((1, 1, 1)) == 2.0
    assert w.is_convex


def test_sphere_workspace() -> None:
    w = Workspace3D(Sphere((1, 0, 0), 5))
    assert w.distance((1, 0, 0)) == 5.0
    assert w.distance((4, 0, 0)) == pytest.approx(2.0)
    assert w.distance((7, 0, 0)) == 0.0
    assert w.closest_point((1, 0, 0))[1] == Workspace3D.COUNT_CONTINUUM
    q, n = w.closest_point((4, 0, 0))
    np.testing.assert_allclose(q, [6, 0, 0])
    assert n == 1
    rng = np.random.default_rng(5)
    for _ in range(50):
        o = rng.uniform(-2, 2, 3)
        d = rng.normal(size=3)
        t = w.ray_distance(o, d)
        exit_point = o + t * d / np.linalg.norm(d)
        assert np.linalg.norm(exit_point - np.array([1, 0, 0])) == pytest.approx(5.0, abs=1e-12)
    _, t = w.mesh(8)
    assert len(t) > 0
