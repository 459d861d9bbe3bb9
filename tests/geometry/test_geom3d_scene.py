"""Scene3D: the packed hot path agrees with the per-shape methods and a brute-force min;
ray casting agrees with per-shape ray distances, the grid cast with the general one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from hybridnav.geometry import (
    Box3D,
    Ellipsoid,
    Polytope,
    Scene3D,
    Shape3D,
    Sphere,
    Workspace3D,
)

SETTINGS = settings(max_examples=40, deadline=None)
seeds = st.integers(0, 2**32 - 1)


def random_scene(rng: np.random.Generator, n: int, workspace: bool) -> Scene3D:
    obs: list[Shape3D] = []
    for i in range(n):
        c = np.array([(i % 3) * 6.0 - 6.0, (i // 3 % 3) * 6.0 - 6.0, (i // 9) * 6.0 - 3.0])
        c = c + rng.uniform(-1, 1, 3)
        s = float(rng.uniform(0.5, 2.0))
        kind = rng.integers(0, 4)
        if kind == 0:
            obs.append(Sphere(c, s))
        elif kind == 1:
            obs.append(Box3D(c - s * rng.uniform(0.3, 1, 3), c + s * rng.uniform(0.3, 1, 3)))
        elif kind == 2:
            rot = Rotation.random(random_state=rng).as_matrix()
            obs.append(Ellipsoid(c, s * rng.uniform(0.2, 1.0, 3), rot))
        else:
            p = rng.normal(size=(int(rng.integers(4, 30)), 3))
            obs.append(Polytope(c + s * p / np.linalg.norm(p, axis=1, keepdims=True)))
    ws = None
    if workspace:
        ws = Workspace3D(
            Box3D((-10, -10, -7), (10, 10, 9)) if rng.random() < 0.5 else Sphere((0, 0, 0), 13)
        )
    return Scene3D(obs, ws)


def points(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.uniform(-11, 11, size=(n, 3))


@SETTINGS
@given(seeds, st.integers(1, 14), st.booleans())
def test_observe_matches_shapes_and_brute_force(seed: int, n: int, ws: bool) -> None:
    rng = np.random.default_rng(seed)
    sc = random_scene(rng, n, ws)
    for p in points(rng, 15):
        k, d, cx, cy, cz, cnt, seg = sc.observe(*p)
        dists = np.array([o.distance(p) for o in sc.obstacles])
        np.testing.assert_allclose(sc.distances(*p), dists, atol=0, rtol=0)
        assert d == dists.min()
        assert k == int(np.argmin(dists))  # lowest index on ties
        o = sc.obstacles[k]
        foot, c1 = o.closest_point(p)
        np.testing.assert_array_equal([cx, cy, cz], foot)
        assert cnt == c1 == 1
        assert seg == pytest.approx(o.segment_distance(p, (0, 0, 0)), abs=1e-12)
        assert sc.closest(k, *p) == (cx, cy, cz, 1)
        assert sc.segment_distance(k, *p, 0, 0, 0) == pytest.approx(seg, abs=1e-12)
        w = sc.workspace.distance(p) if sc.workspace is not None else math.inf
        assert sc.workspace_distance(*p) == w
        assert sc.clearance(*p) == min(d, w)
        if d == 0.0:
            assert (cx, cy, cz) == tuple(p) and seg == 0.0


def test_observe_many_and_edge_cases() -> None:
    rng = np.random.default_rng(0)
    sc = random_scene(rng, 9, True)
    pts = points(rng, 50)
    many = sc.observe_many(pts)
    for i, p in enumerate(pts):
        k, d, cx, cy, cz, cnt, seg = sc.observe(*p)
        assert many["k"][i] == k and many["d"][i] == d and many["count"][i] == cnt
        assert (many["cx"][i], many["cy"][i], many["cz"][i]) == (cx, cy, cz)
        assert many["seg_d"][i] == seg
    with pytest.raises(ValueError):
        sc.observe_many(np.zeros((3, 2)))
    empty = Scene3D([])
    assert empty.observe(1, 2, 3)[:2] == (-1, math.inf)
    assert empty.observe(1, 2, 3)[5:] == (0, math.inf)
    assert empty.clearance(1, 2, 3) == math.inf and empty.workspace_distance(0, 0, 0) == math.inf
    assert empty.n_obstacles == 0 and empty.workspace is None
    inside = Scene3D([Sphere((0, 0, 5), 1)])
    assert inside.observe(0, 0, 5.5) == (0, 0.0, 0.0, 0.0, 5.5, 1, 0.0)
    # the straight path to the target crosses the sphere
    assert inside.observe(0, 0, 8)[6] == 0.0
    assert inside.observe(3, 0, 8)[6] > 0.0
    with pytest.raises(IndexError):
        inside.closest(1, 0, 0, 0)
    with pytest.raises(IndexError):
        inside.segment_distance(-1, 0, 0, 0, 1, 1, 1)
    with pytest.raises(ValueError):
        Scene3D([Sphere((0, 0, 0), 1), "x"])  # type: ignore[list-item]
    with pytest.raises(ValueError):
        Scene3D([], workspace=Box3D((0, 0, 0), (1, 1, 1)))  # type: ignore[arg-type]
    assert "2 obstacles" in repr(Scene3D([Sphere((0, 0, 0), 1)] * 2))


def test_ties_go_to_the_lowest_index() -> None:
    a = Sphere((3, 0, 0), 1)
    b = Box3D((-4, -1, -1), (-2, 1, 1))  # both at distance 2 from the origin
    for sc, k in ((Scene3D([a, b]), 0), (Scene3D([b, a]), 0)):
        assert sc.observe(0, 0, 0)[:2] == (k, 2.0)


def unit_rows(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@SETTINGS
@given(seeds, st.integers(0, 12), st.booleans(), st.floats(1.0, 30.0))
def test_ray_cast_matches_per_shape(seed: int, n: int, ws: bool, max_range: float) -> None:
    rng = np.random.default_rng(seed)
    sc = random_scene(rng, n, ws)
    p = points(rng, 1)[0]
    dirs = rng.normal(size=(64, 3)) * rng.uniform(0.1, 5.0, (64, 1))  # not normalised
    got = sc.ray_cast(*p, dirs, max_range)
    for j, d in enumerate(dirs):
        t = [o.ray_distance(p, d) for o in sc.obstacles]
        if sc.workspace is not None:
            t.append(sc.workspace.ray_distance(p, d))
        ref = min(t, default=math.inf)
        ref = ref if ref <= max_range else math.inf
        if math.isinf(ref):
            assert math.isinf(got[j])
        else:
            assert got[j] == pytest.approx(ref, abs=1e-12 * max(1.0, ref))


@settings(max_examples=120, deadline=None)
@given(seeds, st.integers(0, 12), st.booleans(), st.floats(0.5, 30.0))
def test_grid_cast_equals_general_cast(seed: int, n: int, ws: bool, max_range: float) -> None:
    rng = np.random.default_rng(seed)
    sc = random_scene(rng, n, ws)
    p = points(rng, 1)[0]
    n_el = int(rng.integers(1, 30))
    n_az = int(rng.integers(1, 90))
    lo = float(rng.uniform(-math.pi / 2, 0.3))
    hi = float(rng.uniform(lo, math.pi / 2))
    el = np.linspace(lo, hi, n_el)
    step = 2 * math.pi / n_az
    az = np.arange(n_az) * step
    ce = np.cos(el)[:, None]
    dirs = np.stack(
        [ce * np.cos(az), ce * np.sin(az), np.broadcast_to(np.sin(el)[:, None], (n_el, n_az))],
        axis=-1,
    ).reshape(-1, 3)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    ref = sc.ray_cast(*p, dirs, max_range)
    dirs.setflags(write=False)
    got = sc.ray_cast_grid(*p, dirs, 0.0, step, n_az, el, max_range)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)
    assert np.array_equal(np.isinf(got), np.isinf(ref))


@pytest.mark.parametrize("n_az", [360, 7, 1])
def test_grid_cast_windows_at_poles_and_wrap(n_az: int) -> None:
    """One small obstacle placed all around p (poles, azimuth ±π, 0): the per-shape
    angular window never drops a beam that the general cast hits."""
    el = np.linspace(-math.pi / 2, math.pi / 2, 33)
    step = 2 * math.pi / n_az
    az = np.arange(n_az) * step
    ce = np.cos(el)[:, None]
    dirs = np.stack(
        [ce * np.cos(az), ce * np.sin(az), np.broadcast_to(np.sin(el)[:, None], (33, n_az))],
        axis=-1,
    ).reshape(-1, 3)
    dirs.setflags(write=False)
    p = np.array([0.3, -0.2, 0.1])
    hits = 0
    for theta in [0.0, 1e-9, -1e-9, math.pi, -math.pi + 1e-9, 2.5, -0.01]:
        for phi in [-math.pi / 2, -1.4, -0.3, 0.0, 0.7, 1.5, math.pi / 2]:
            u = np.array(
                [math.cos(phi) * math.cos(theta), math.cos(phi) * math.sin(theta), math.sin(phi)]
            )
            for shape in (Sphere(p + 5 * u, 0.4), Box3D(p + 5 * u - 0.3, p + 5 * u + 0.3)):
                sc = Scene3D([shape])
                ref = sc.ray_cast(*p, dirs, 20.0)
                got = sc.ray_cast_grid(*p, dirs, 0.0, step, n_az, el, 20.0)
                np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0)
                hits += int(np.isfinite(ref).sum())
    assert hits > 0


def test_ray_cast_semantics() -> None:
    sc = Scene3D([Sphere((5, 0, 0), 1)], Workspace3D(Box3D((-10, -10, -10), (10, 10, 10))))
    dirs = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 0, 2]])
    np.testing.assert_allclose(sc.ray_cast(0, 0, 0, dirs, 20.0), [4.0, 10.0, 10.0])
    np.testing.assert_array_equal(sc.ray_cast(0, 0, 0, dirs, 5.0), [4.0, np.inf, np.inf])
    np.testing.assert_array_equal(sc.ray_cast(0, 0, 0, dirs, 4.0), [4.0, np.inf, np.inf])
    np.testing.assert_array_equal(sc.ray_cast(0, 0, 0, dirs, 3.9), [np.inf] * 3)
    np.testing.assert_array_equal(sc.ray_cast(5, 0, 0, dirs, 3.0), [0.0] * 3)  # inside
    np.testing.assert_array_equal(sc.ray_cast(50, 0, 0, dirs, 3.0), [0.0] * 3)  # outside W
    out = np.empty(3)
    assert sc.ray_cast(0, 0, 0, dirs, 20.0, out=out) is out
    with pytest.raises(ValueError):
        sc.ray_cast(0, 0, 0, np.array([[0.0, 0, 0]]), 5.0)
    with pytest.raises(ValueError):
        sc.ray_cast(0, 0, 0, np.array([[np.nan, 0, 0]]), 5.0)
    with pytest.raises(ValueError):
        sc.ray_cast(0, 0, 0, np.zeros((3, 2)), 5.0)
    with pytest.raises(ValueError):
        sc.ray_cast(0, 0, 0, dirs, 0.0)
    with pytest.raises(ValueError):
        sc.ray_cast(0, 0, 0, dirs, 5.0, out=np.empty(4))
    assert np.isinf(Scene3D([]).ray_cast(0, 0, 0, dirs, math.inf)).all()
