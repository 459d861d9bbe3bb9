"""Scene2D: the packed hot path agrees with the shapes and with a brute-force min."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Shape2D, Workspace

SETTINGS = settings(max_examples=100, deadline=None)


@st.composite
def shapes(draw: st.DrawFn) -> Shape2D:
    kind = draw(st.sampled_from(["disk", "ellipse", "box", "star", "convex"]))
    c = np.array([draw(st.floats(-30, 30)), draw(st.floats(-30, 30))])
    s = draw(st.floats(0.3, 6.0))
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


scenes = st.lists(shapes(), min_size=1, max_size=16)
# rounded: GEOS mis-measures segments of denormal length (e.g. 2e-300), our kernels do not
_c = st.floats(-45, 45).map(lambda x: round(x, 9))
pts = st.tuples(_c, _c)


def _tol(*xs: float) -> float:
    return 1e-9 * max(1.0, *xs)


@SETTINGS
@given(scenes, st.lists(pts, min_size=1, max_size=8))
def test_observe_matches_shapes_and_brute_force(obs: list[Shape2D], ps: list) -> None:
    scene = Scene2D(obs)
    assert scene.n_obstacles == len(obs)
    for p in ps:
        k, d, cx, cy, cnt, sd = scene.observe(*p)
        assert all(isinstance(v, int) for v in (k, cnt))
        assert all(isinstance(v, float) for v in (d, cx, cy, sd))
        ds = np.array([o.distance(p) for o in obs])
        assert np.allclose(scene.distances(*p), ds, rtol=0, atol=1e-12 * max(1, *ds))
        tol = _tol(math.hypot(*p), *(o.size for o in obs))
        assert d == pytest.approx(ds.min(), abs=tol)  # brute-force min
        assert ds[k] == pytest.approx(ds.min(), abs=tol)
        if np.sum(ds <= ds.min() + tol) == 1:
            assert k == int(np.argmin(ds))
        q, c_ref = obs[k].closest_point(p)
        assert (cx, cy) == pytest.approx(tuple(q), abs=tol)
        assert cnt == c_ref
        assert sd == pytest.approx(obs[k].segment_distance(p, (0.0, 0.0)), abs=tol)
        assert scene.closest(k, *p) == pytest.approx((cx, cy, cnt), abs=tol)
        assert scene.segment_distance(k, *p, 0.0, 0.0) == pytest.approx(sd, abs=tol)
        assert scene.clearance(*p) == pytest.approx(d, abs=tol)
        assert scene.workspace_distance(*p) == math.inf


@SETTINGS
@given(scenes, st.lists(pts, min_size=1, max_size=8))
def test_observe_against_shapely(obs: list[Shape2D], ps: list) -> None:
    """Independent oracle: shapely on the exact polygons, closed forms for disks,
    fine inscribed polygons for ellipses (error below the sagitta)."""
    refs = []
    for o in obs:
        if isinstance(o, Ellipse):
            a, b = o.semi_axes
            n = 8192
            sag = max(a, b) ** 2 / min(a, b) * (2 * math.pi / n) ** 2
            refs.append(
                (shapely.Polygon(o.point_at(np.linspace(0, 2 * math.pi, n, endpoint=False))), sag)
            )
        elif isinstance(o, Disk):
            refs.append((None, 0.0))
        else:
            refs.append((o.to_shapely(), 0.0))
    scene = Scene2D(obs)
    for p in ps:
        P = shapely.Point(p)
        seg = shapely.LineString([p, (0, 0)]) if p != (0.0, 0.0) else P
        ds, sds, errs = [], [], []
        for o, (g, err) in zip(obs, refs, strict=True):
            if g is None:
                assert isinstance(o, Disk)
                ds.append(max(0.0, math.hypot(p[0] - o.center[0], p[1] - o.center[1]) - o.radius))
                sds.append(max(0.0, seg.distance(shapely.Point(o.center)) - o.radius))
            else:
                ds.append(g.distance(P))
                sds.append(g.distance(seg))
            errs.append(err)
        k, d, _, _, _, sd = scene.observe(*p)
        tol = _tol(math.hypot(*p), *(o.size for o in obs)) + max(errs)
        assert d == pytest.approx(min(ds), abs=tol)
        assert sd == pytest.approx(sds[k], abs=tol + errs[k])


def test_no_obstacles_and_workspace() -> None:
    s = Scene2D([])
    k, d, cx, cy, cnt, sd = s.observe(1.0, 2.0)
    assert (k, d, cnt, sd) == (-1, math.inf, 0, math.inf)
    assert math.isnan(cx) and math.isnan(cy)
    assert s.clearance(1.0, 2.0) == math.inf
    assert s.distances(1.0, 2.0).shape == (0,)
    ws = Workspace(Box((-10, -5), (10, 5)))
    s = Scene2D([], ws)
    assert s.workspace_distance(1.0, 2.0) == 3.0
    assert s.clearance(1.0, 2.0) == 3.0
    assert s.observe(1.0, 2.0)[0] == -1
    s = Scene2D([Disk((3, 0), 1.0)], ws)
    assert s.clearance(0.0, 0.0) == 2.0
    assert s.clearance(0.0, 4.5) == pytest.approx(0.5)
    assert s.clearance(0.0, 6.0) == 0.0
    assert s.observe(0.0, 4.5)[1] == pytest.approx(math.hypot(3, 4.5) - 1)  # not O_0
    assert s.workspace is ws and s.obstacles[0] == Disk((3, 0), 1.0)


@SETTINGS
@given(scenes, st.lists(pts, min_size=1, max_size=5))
def test_clearance_with_nonconvex_workspace(obs: list[Shape2D], ps: list) -> None:
    ws = Workspace(Polygon([(-40, -40), (40, -40), (40, 40), (0, 5), (-40, 40)]))
    scene = Scene2D(obs, ws)
    for p in ps:
        expect = min(min(o.distance(p) for o in obs), ws.distance(p))
        assert scene.clearance(*p) == pytest.approx(expect, abs=1e-12 * 60)
        assert scene.workspace_distance(*p) == ws.distance(p)


@SETTINGS
@given(scenes, st.lists(pts, min_size=1, max_size=20))
def test_observe_many_matches_observe(obs: list[Shape2D], ps: list) -> None:
    scene = Scene2D(obs)
    out = scene.observe_many(np.array(ps))
    assert set(out) == {"k", "d", "cx", "cy", "count", "seg_d"}
    for j, p in enumerate(ps):
        row = scene.observe(*p)
        got = tuple(out[key][j] for key in ("k", "d", "cx", "cy", "count", "seg_d"))
        assert got == row


def test_inside_and_uniqueness_through_scene() -> None:
    u = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
    scene = Scene2D([Disk((10, 10), 1.0), u.translated((-1.5, 2.0)), Ellipse((-8, 0), (2, 1))])
    k, d, cx, cy, cnt, sd = scene.observe(0.0, 4.0)  # slot centre of the shifted U
    assert (k, cnt) == (1, 2) and d == pytest.approx(0.5)
    k, d, cx, cy, cnt, sd = scene.observe(10.2, 10.1)  # inside the disk
    assert (k, d, cx, cy, cnt, sd) == (0, 0.0, 10.2, 10.1, 1, 0.0)
    k, d, cx, cy, cnt, sd = scene.observe(-8.0, 3.0)
    assert k == 2 and d == pytest.approx(2.0) and (cx, cy) == pytest.approx((-8.0, 1.0))
    assert sd == pytest.approx(scene.obstacles[2].segment_distance((-8, 3), (0, 0)))
    assert scene.observe(3, 4)[0] == scene.observe(3.0, 4.0)[0]  # ints are accepted
    with pytest.raises(IndexError):
        scene.closest(3, 0.0, 0.0)
    with pytest.raises(ValueError):
        scene.observe_many(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        Scene2D([u.to_shapely()])  # type: ignore[list-item]


def test_pruning_when_the_bounding_centre_is_outside_the_obstacle() -> None:
    """A C-shaped obstacle whose bounding-circle centre lies in its hollow: the pruning
    bounds must not discard a small disk inside the hollow."""
    t = np.linspace(0.3, 2 * math.pi - 0.3, 40)
    outer = np.column_stack([4 * np.cos(t), 4 * np.sin(t)])
    inner = np.column_stack([3 * np.cos(t), 3 * np.sin(t)])[::-1]
    c_shape = Polygon(np.vstack([outer, inner]))
    disk = Disk((1.5, 0.0), 0.5)
    for obs in ([c_shape, disk], [disk, c_shape]):
        scene = Scene2D(obs)
        k, d, *_ = scene.observe(0.0, 0.0)
        assert obs[k] is disk and d == pytest.approx(1.0)
        assert scene.clearance(0.0, 0.0) == pytest.approx(1.0)
    scene = Scene2D([c_shape])
    assert scene.observe(0.0, 0.0)[1] == pytest.approx(c_shape.distance((0.0, 0.0)))


def test_scalar_types_and_pickling() -> None:
    import pickle

    scene = Scene2D(
        [Disk((3, 0), 1.0), Ellipse((0, 5), (2, 1), 0.3)], Workspace(Box((-9, -9), (9, 9)))
    )
    ref = scene.observe(1.0, 2.0)
    assert scene.observe(np.float64(1.0), np.float32(2.0)) == ref  # type: ignore[arg-type]
    assert scene.observe(1, 2) == ref
    with pytest.raises(TypeError):
        scene.observe(None, 2.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        scene.observe(np.array([1.0, 2.0]), 2.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        scene.clearance(None, 2.0)  # type: ignore[arg-type]
    again = pickle.loads(pickle.dumps(scene))
    assert again.observe(1.0, 2.0) == ref
    assert again.clearance(0.0, 8.5) == scene.clearance(0.0, 8.5) == pytest.approx(0.5)
