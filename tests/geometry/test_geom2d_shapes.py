"""Polygons, boxes and disks against shapely (exact for polygons) and closed forms."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.ops import nearest_points

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace

SETTINGS = settings(max_examples=150, deadline=None)

# rounded: GEOS mis-measures segments of denormal length (e.g. 4e-170), our kernels do not
coord = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False).map(lambda x: round(x, 9))
point = st.tuples(coord, coord)


@st.composite
def star_polygons(draw: st.DrawFn, convex: bool = False) -> Polygon:
    """A random star-shaped polygon (simple by construction); convex if asked."""
    n = draw(st.integers(3, 20))
    cx = draw(st.floats(-20, 20))
    cy = draw(st.floats(-20, 20))
    scale = draw(st.floats(0.2, 15.0))
    gaps = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    ang = np.cumsum(gaps) / gaps.sum() * 2.0 * math.pi + draw(st.floats(0, 6.3))
    if convex:
        rad = np.ones(n)
    else:
        rad = np.array(draw(st.lists(st.floats(0.25, 1.0), min_size=n, max_size=n)))
    v = np.column_stack([cx + scale * rad * np.cos(ang), cy + scale * rad * np.sin(ang)])
    if draw(st.booleans()):
        v = v[::-1]  # clockwise input must be accepted too
    return Polygon(v)


@st.composite
def boxes(draw: st.DrawFn) -> Box:
    x0 = draw(st.floats(-30, 30))
    y0 = draw(st.floats(-30, 30))
    return Box((x0, y0), (x0 + draw(st.floats(0.1, 20)), y0 + draw(st.floats(0.1, 20))))


polygons = st.one_of(star_polygons(), star_polygons(convex=True))
poly_like = st.one_of(polygons, boxes())


def _tol(shape: Polygon | Box, *pts: tuple[float, float]) -> float:
    s = max([1.0, shape.size, *(math.hypot(*p) for p in pts)])
    return 1e-11 * s


# ---------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "make",
    [
        lambda: Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]),  # bow tie
        lambda: Polygon([(0, 0), (1, 0)]),
        lambda: Polygon([(0, 0), (1, 0), (0, 0), (1, 0)]),  # < 3 distinct
        lambda: Polygon([(0, 0), (1, 0), (2, 0)]),  # zero area
        lambda: Polygon([(0, 0), (1, 0), (math.nan, 1)]),
        lambda: Polygon(np.zeros((4, 3))),
        lambda: Disk((0, 0), 0.0),
        lambda: Disk((0, 0), -1.0),
        lambda: Disk((0, math.inf), 1.0),
        lambda: Ellipse((0, 0), (1.0, -0.5), 0.0),
        lambda: Ellipse((0, 0), (0.0, 1.0), 0.0),
        lambda: Ellipse((0, 0), (1.0, 2.0, 3.0), 0.0),
        lambda: Box((0, 0), (0, 1)),
        lambda: Box((0, 0), (1, -1)),
        lambda: Box((1, 1), (0, 0)),
        lambda: Workspace(Disk((0, 0), 1.0)),  # type: ignore[arg-type]
    ],
)
def test_bad_inputs_raise_value_error(make: object) -> None:
    with pytest.raises(ValueError):
        make()  # type: ignore[operator]


def test_polygon_normalisation() -> None:
    cw = [(0, 0), (0, 2), (2, 2), (2, 0), (0, 0)]  # clockwise, closed
    p = Polygon(cw)
    assert len(p.vertices) == 4
    v = p.vertex_array
    x, y = v[:, 0], v[:, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(4.0)
    assert p.is_convex
    assert not p.vertex_array.flags.writeable
    assert Polygon([(0, 0), (1, 0), (1, 0), (0, 1)]).vertices == ((0, 0), (1, 0), (0, 1))


def test_immutable_hashable_picklable() -> None:
    shapes = [
        Polygon([(0, 0), (1, 0), (0, 1)]),
        Disk((1, 2), 3),
        Ellipse((0, 0), (2, 1), 0.3),
        Box((0, 0), (1, 1)),
        Workspace(Box((-5, -5), (5, 5))),
    ]
    for s in shapes:
        assert hash(s) == hash(pickle.loads(pickle.dumps(s)))
        assert s == pickle.loads(pickle.dumps(s))
        with pytest.raises(AttributeError):
            s.center = (0, 0)  # type: ignore[misc,union-attr]
    assert len(set(shapes)) == len(shapes)
    assert Disk((1, 2), 3) == Disk(np.array([1.0, 2.0]), 3)


def test_convexity_flags() -> None:
    u = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
    assert not u.is_convex
    assert Polygon([(0, 0), (1, 0), (2, 0), (2, 1), (0, 1)]).is_convex  # collinear vertex
    assert Workspace(u).is_convex is False
    assert Workspace(Box((0, 0), (1, 1))).is_convex


# ---------------------------------------------------------------- polygons vs shapely


@SETTINGS
@given(poly_like, point)
def test_polygon_distance_and_contains_match_shapely(shape: Polygon | Box, p: tuple) -> None:
    ref = shape.to_shapely()
    d = shape.distance(p)
    assert d == pytest.approx(ref.distance(shapely.Point(p)), abs=_tol(shape, p))
    if ref.exterior.distance(shapely.Point(p)) > 1e-9:
        assert shape.contains(p) == ref.covers(shapely.Point(p))
        assert (d == 0.0) == shape.contains(p)


@SETTINGS
@given(poly_like, st.data())
def test_polygon_inside_points(shape: Polygon | Box, data: st.DataObject) -> None:
    ref = shape.to_shapely()
    xmin, ymin, xmax, ymax = shape.bounds
    u = data.draw(st.floats(0, 1))
    w = data.draw(st.floats(0, 1))
    p = (xmin + u * (xmax - xmin), ymin + w * (ymax - ymin))
    assume(ref.exterior.distance(shapely.Point(p)) > 1e-9)
    inside = ref.contains(shapely.Point(p))
    assert shape.contains(p) == inside
    q, cnt = shape.closest_point(p)
    if inside:
        assert shape.distance(p) == 0.0
        assert tuple(q) == p and cnt == 1
        assert shape.segment_distance(p, (p[0] + 100.0, p[1])) == 0.0


@SETTINGS
@given(poly_like, point)
def test_polygon_closest_point(shape: Polygon | Box, p: tuple) -> None:
    ref = shape.to_shapely()
    q, cnt = shape.closest_point(p)
    d = shape.distance(p)
    assert cnt >= 1
    if d > 0:
        assert math.hypot(p[0] - q[0], p[1] - q[1]) == pytest.approx(d, abs=_tol(shape, p))
        assert ref.exterior.distance(shapely.Point(q)) <= _tol(shape, p)
        a, _ = nearest_points(ref, shapely.Point(p))
        assert math.hypot(p[0] - a.x, p[1] - a.y) == pytest.approx(d, abs=_tol(shape, p))
        if shape.is_convex:
            assert cnt == 1
            # Π is found by comparing squared distances, which resolve the point only to
            # about d·√eps (two feet whose d² round to the same double are a tie)
            tol_q = 1e-9 * max(1, shape.size) + 4.0 * d * math.sqrt(np.finfo(float).eps)
            assert q == pytest.approx(np.array([a.x, a.y]), abs=tol_q)


@SETTINGS
@given(poly_like, point, point)
def test_polygon_segment_distance_matches_shapely(shape: Polygon | Box, a: tuple, b: tuple) -> None:
    ref = shape.to_shapely()
    seg = shapely.LineString([a, b]) if a != b else shapely.Point(a)
    expect = ref.distance(seg)
    got = shape.segment_distance(a, b)
    assert got == pytest.approx(expect, abs=_tol(shape, a, b))
    assert shape.segment_distance(b, a) == pytest.approx(got, abs=_tol(shape, a, b))
    assert got <= min(shape.distance(a), shape.distance(b)) + _tol(shape, a, b)


@SETTINGS
@given(star_polygons(), st.floats(0.0, 1.0), st.floats(0.02, 3.0))
def test_segment_through_polygon_is_zero(shape: Polygon, t: float, ext: float) -> None:
    """A segment through an interior point, with both ends outside, meets the polygon."""
    c = np.array(shape.to_shapely().representative_point().coords[0])
    ang = 2 * math.pi * t
    u = np.array([math.cos(ang), math.sin(ang)])
    far = shape.size * (1 + ext) + 1.0
    a, b = c - far * u, c + far * u
    assert shape.distance(a) > 0 and shape.distance(b) > 0
    assert shape.segment_distance(a, b) == 0.0


# ---------------------------------------------------------------- disks: closed forms


@SETTINGS
@given(point, st.floats(0.01, 20), point, point)
def test_disk_exact(c: tuple, r: float, p: tuple, q: tuple) -> None:
    disk = Disk(c, r)
    cp = np.array(c)
    dp = np.hypot(*(np.array(p) - cp))
    tol = 1e-12 * max(1.0, dp, r, math.hypot(*p))
    assert disk.distance(p) == pytest.approx(max(0.0, dp - r), abs=tol)
    eps = 1e-12 * max(1.0, math.hypot(*p), 2 * r)  # the documented boundary tolerance
    if abs(dp - r) > 2 * eps:
        assert disk.contains(p) == (dp <= r)
    proj, cnt = disk.closest_point(p)
    assert cnt == 1
    if dp > r:
        assert proj == pytest.approx(cp + r * (np.array(p) - cp) / dp, abs=tol)
    # segment: distance from the centre to the segment, minus r
    ab = np.array(q) - np.array(p)
    t = 0.0 if not ab.any() else float(np.clip((cp - p) @ ab / (ab @ ab), 0, 1))
    dseg = np.hypot(*(np.array(p) + t * ab - cp))
    assert disk.segment_distance(p, q) == pytest.approx(max(0.0, dseg - r), abs=tol * 10)


# ---------------------------------------------------------------- uniqueness counts


U_SHAPE = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])


def test_count_slot_centre_is_two() -> None:
    _, cnt = U_SHAPE.closest_point((1.5, 2.0))
    assert cnt == 2
    assert U_SHAPE.distance((1.5, 2.0)) == pytest.approx(0.5)
    # nearer the slot bottom than the walls: the bottom edge only
    assert U_SHAPE.closest_point((1.5, 1.2))[1] == 1
    # off the medial axis
    assert U_SHAPE.closest_point((1.5 + 1e-6, 2.0))[1] == 1
    # the slot's bottom corners are equidistant from (1.5, 1.5) with the walls & bottom:
    # walls at 0.5 and bottom at 0.5 -> three pieces
    assert U_SHAPE.closest_point((1.5, 1.5))[1] == 3


def test_count_convex_vertex_is_one() -> None:
    sq = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    for p in [(1.5, 1.5), (1.0 + 1e-12, 1.3), (2.0, 1.0 + 1e-10), (-0.3, -1e-11)]:
        q, cnt = sq.closest_point(p)
        assert cnt == 1
    # near a convex vertex of a NON-convex polygon: edge and vertex are one piece
    q, cnt = U_SHAPE.closest_point((3.0 - 1e-6, 4.0))
    assert cnt == 1
    q, cnt = U_SHAPE.closest_point((3.5, 3.5))
    assert cnt == 1 and q == pytest.approx([3, 3])


def test_count_notch_bisector_is_two() -> None:
    # a square with a V notch cut into its top edge; apex of the notch at (0, 0)
    notch = Polygon([(-2, -2), (2, -2), (2, 1), (1, 1), (0, 0), (-1, 1), (-2, 1)])
    for y in [0.3, 0.5, 0.7]:
        _, cnt = notch.closest_point((0.0, y))
        assert cnt == 2, y
        assert notch.distance((0.0, y)) == pytest.approx(y / math.sqrt(2))
    assert notch.closest_point((0.05, 0.5))[1] == 1
    # far above the notch the closest points are the two notch corners
    _, cnt = notch.closest_point((0.0, 3.0))
    assert cnt == 2


def test_count_shared_vertex_once() -> None:
    # p projects exactly onto a reflex-free vertex shared by two edges
    tri = Polygon([(0, 0), (2, 0), (1, 2), (1, 0.5)])  # non-convex arrowhead
    assert not tri.is_convex
    q, cnt = tri.closest_point((1.0, 3.0))
    assert cnt == 1 and q == pytest.approx([1, 2])


@SETTINGS
@given(st.integers(2, 8), st.data())
def test_count_mirror_symmetric(n: int, data: st.DataObject) -> None:
    """Mirror-symmetric polygon, point on the axis: an off-axis Π implies >= 2 points."""
    ang = np.sort(
        np.array(
            data.draw(
                st.lists(st.floats(0.15, math.pi - 0.15), min_size=n, max_size=n, unique=True)
            )
        )
    )
    assume(np.all(np.diff(ang) > 0.05))
    rad = np.array(data.draw(st.lists(st.floats(0.3, 2.0), min_size=n, max_size=n)))
    upper = np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    r0 = data.draw(st.floats(0.3, 2.0))
    r1 = data.draw(st.floats(0.3, 2.0))
    lower = upper[::-1] * np.array([1.0, -1.0])  # mirror images, in CCW order
    v = np.vstack([[r0, 0.0], upper, [-r1, 0.0], lower])
    poly = Polygon(v)
    x = data.draw(st.floats(-4, 4))
    p = (x, 0.0)
    assume(not poly.contains(p))
    q, cnt = poly.closest_point(p)
    if abs(q[1]) > 1e-6:
        assert cnt >= 2
        # the mirror image is a closest point too
        assert math.hypot(p[0] - q[0], q[1]) == pytest.approx(poly.distance(p), abs=1e-12)


# ---------------------------------------------------------------- misc API


@SETTINGS
@given(poly_like, point, point)
def test_translation(shape: Polygon | Box, v: tuple, p: tuple) -> None:
    moved = shape.translated(v)
    assert type(moved) is type(shape)
    q = (p[0] + v[0], p[1] + v[1])
    assert moved.distance(q) == pytest.approx(shape.distance(p), abs=1e-9 * max(1, shape.size))
    b0, b1 = shape.bounds, moved.bounds
    assert b1 == pytest.approx((b0[0] + v[0], b0[1] + v[1], b0[2] + v[0], b0[3] + v[1]))


def test_bounds_dilation_boundary_points() -> None:
    p = Polygon([(0, 0), (4, 0), (4, 1), (0, 3)])
    assert p.bounds == (0, 0, 4, 3)
    assert p.dilated(0.5).area == pytest.approx(p.to_shapely().buffer(0.5, quad_segs=64).area)
    assert p.dilated(0.0).equals(p.to_shapely())
    with pytest.raises(ValueError):
        p.dilated(-1.0)
    pts = p.boundary_points(100)
    assert pts.shape == (100, 2)
    assert max(p.to_shapely().exterior.distance(shapely.Point(q)) for q in pts) < 1e-12
    d = Disk((1, 1), 2)
    assert d.bounds == (-1, -1, 3, 3)
    assert d.dilated(1.0).area == pytest.approx(math.pi * 9, rel=1e-3)
    assert len(d.to_shapely().exterior.coords) - 1 >= 256
    b = Box((0, 0), (2, 1))
    assert b.to_polygon().distance((3, 3)) == b.distance((3, 3))
    assert b.dilated(1.0).area == pytest.approx(2 + 2 * 3 + math.pi, rel=1e-3)


def test_workspace() -> None:
    ws = Workspace(Box((-5, -4), (5, 4)))
    assert ws.distance((0, 0)) == 4.0
    assert ws.distance((4.5, 0)) == pytest.approx(0.5)
    assert ws.distance((6, 0)) == 0.0
    assert ws.contains((5, 0)) and not ws.contains((5.1, 0))
    q, cnt = ws.closest_point((4, 3.5))
    assert cnt == 1 and q == pytest.approx([4, 4])
    q, cnt = ws.closest_point((0, 0))
    assert cnt == 2  # top and bottom walls
    q, cnt = Workspace(Box((-1, -1), (1, 1))).closest_point((0, 0))
    assert cnt == 4
    assert ws.segment_distance((0, 0), (1, 1)) == pytest.approx(3.0)
    assert ws.segment_distance((0, 0), (6, 0)) == 0.0
    assert ws.segment_distance((7, 0), (6, 0)) == 0.0
    inner = ws.inner(1.0)
    assert inner.area == pytest.approx(8 * 6)
    assert ws.translated((1, 1)).distance((1, 1)) == 4.0


@SETTINGS
@given(star_polygons(), point, point)
def test_workspace_nonconvex_matches_shapely(shape: Polygon, p: tuple, q: tuple) -> None:
    ws = Workspace(shape)
    ref = shape.to_shapely()
    tol = _tol(shape, p, q)
    P = shapely.Point(p)
    if ref.exterior.distance(P) > 1e-9:
        inside = ref.contains(P)
        expect = ref.exterior.distance(P) if inside else 0.0
        assert ws.distance(p) == pytest.approx(expect, abs=tol)
    seg = shapely.LineString([p, q]) if p != q else P
    if ref.contains(seg):
        expect = ref.exterior.distance(seg)
    else:
        expect = 0.0
    if abs(ref.exterior.distance(seg)) > 1e-9:
        assert ws.segment_distance(p, q) == pytest.approx(expect, abs=tol)
