"""Convex pieces of obstacles for the physics engine (no MuJoCo needed)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from hybridnav.campaign.worlds_nonconvex import NONCONVEX_SHAPES, random_nonconvex_shape
from hybridnav.geometry import Box, Ellipse, Polygon, Workspace
from hybridnav.sim.decompose import (
    convex_pieces,
    ellipse_polygon,
    is_convex_polygon,
    workspace_frame,
)


def _check_partition(geom: shapely.Polygon, pieces: list[shapely.Polygon]) -> None:
    assert pieces
    for p in pieces:
        assert is_convex_polygon(p)
        assert p.area > 0.0
    union = shapely.union_all(pieces)
    assert union.symmetric_difference(geom).area <= 1e-9 * geom.area
    # a partition: the areas add up (no overlaps)
    assert math.isclose(sum(p.area for p in pieces), geom.area, rel_tol=1e-9)


def test_convex_polygon_is_one_piece() -> None:
    sq = shapely.box(0, 0, 1, 2)
    pieces = convex_pieces(sq)
    assert len(pieces) == 1
    _check_partition(sq, pieces)


def test_l_shape_gives_two_pieces() -> None:
    L = shapely.Polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
    pieces = convex_pieces(L)
    assert len(pieces) == 2
    _check_partition(L, pieces)


@pytest.mark.parametrize("kind", NONCONVEX_SHAPES)
@pytest.mark.parametrize("seed", range(4))
def test_generated_nonconvex_shapes_are_partitioned(kind: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    g = random_nonconvex_shape(rng, kind, 0.6, 0.3)
    if g is None:
        pytest.skip("the generator gave no shape for this draw")
    poly = Polygon(np.asarray(g.exterior.coords)[:-1]).to_shapely()
    pieces = convex_pieces(poly)
    _check_partition(poly, pieces)
    # merging keeps the count well below the triangle count n − 2
    assert len(pieces) <= len(poly.exterior.coords) - 3


def test_polygon_with_hole() -> None:
    ws = Workspace(Polygon([(0, 0), (3, 0), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2), (0, 2)]))
    frame = workspace_frame(ws, 0.1)
    assert len(frame.interiors) == 1
    pieces = convex_pieces(frame)
    _check_partition(frame, pieces)
    # no piece reaches into W
    w = ws.to_shapely()
    assert all(p.intersection(w).area <= 1e-12 for p in pieces)


def test_workspace_frame_of_box() -> None:
    ws = Workspace(Box((-1, -1), (1, 2)))
    frame = workspace_frame(ws, 0.05)
    assert math.isclose(frame.area, 2.1 * 3.1 - 2.0 * 3.0, rel_tol=1e-12)
    with pytest.raises(ValueError, match="thickness"):
        workspace_frame(ws, 0.0)


def test_empty_geometry_is_refused() -> None:
    with pytest.raises(ValueError, match="empty"):
        convex_pieces(shapely.Polygon())


@pytest.mark.parametrize("n", [8, 64])
def test_ellipse_polygon_circumscribes(n: int) -> None:
    e = Ellipse((0.3, -0.2), (0.5, 0.2), 0.7)
    v = ellipse_polygon(e, n)
    assert v.shape == (n, 2)
    poly = shapely.Polygon(v)
    assert poly.is_valid and is_convex_polygon(poly)
    # the ellipse is inside, and every edge touches it at its midpoint (on ∂E)
    c = np.array(e.center)
    inner = c + 0.999999 * (e.boundary_points(200) - c)
    assert all(poly.covers(shapely.Point(p)) for p in inner)
    mid = 0.5 * (v + np.roll(v, -1, axis=0)) - c
    ca, sa = math.cos(e.angle), math.sin(e.angle)
    u = ca * mid[:, 0] + sa * mid[:, 1]
    w = -sa * mid[:, 0] + ca * mid[:, 1]
    level = (u / e.semi_axes[0]) ** 2 + (w / e.semi_axes[1]) ** 2
    np.testing.assert_allclose(level, 1.0, atol=1e-12)
    # the gap is bounded by a(1/cos(π/n) − 1)
    gap = max(e.distance(p) for p in v)
    assert gap <= 0.5 * (1.0 / math.cos(math.pi / n) - 1.0) + 1e-12
    with pytest.raises(ValueError):
        ellipse_polygon(e, 2)
