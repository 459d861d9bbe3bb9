"""Lidar3D: the beam grid, exact noiseless returns on the surfaces, noise, dropout,
seeding, validation, and the PointCloud conventions (REP 117)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Scene3D, Sphere, Workspace3D
from hybridnav.sensors.lidar3d import Lidar3D, PointCloud


def scene() -> Scene3D:
    rng = np.random.default_rng(11)
    p = rng.normal(size=(16, 3))
    return Scene3D(
        [
            Sphere((3, 0, 0), 1.0),
            Box3D((-4, -1, -1), (-2.5, 1, 2)),
            Ellipsoid((0, 3.5, 0.5), (1.5, 0.6, 0.8)),
            Polytope((0, -3.5, 0) + p / np.linalg.norm(p, axis=1, keepdims=True)),
            Sphere((0, 0, 30), 1.0),  # beyond the range: culled
        ],
        Workspace3D(Box3D((-6, -6, -2.5), (6, 6, 3))),
    )


def test_grid_directions() -> None:
    lid = Lidar3D(10.0, 1.0, 180 / 63)
    assert lid.n_azimuth == 360 and lid.n_elevation == 64 and lid.n_beams == 64 * 360
    d = lid.directions
    assert d.shape == (lid.n_beams, 3) and not d.flags.writeable
    assert d is lid.directions  # cached
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-15)
    el = np.arcsin(np.clip(d[:, 2], -1, 1)).reshape(64, 360)
    np.testing.assert_allclose(
        el, np.repeat(np.deg2rad(np.linspace(-90, 90, 64))[:, None], 360, 1), atol=1e-7
    )
    ring = d.reshape(64, 360, 3)[32]  # a ring away from the poles
    az = np.mod(np.arctan2(ring[:, 1], ring[:, 0]), 2 * math.pi)
    np.testing.assert_allclose(az, np.deg2rad(np.arange(360.0)), atol=1e-12)
    np.testing.assert_allclose(lid.elevations, np.deg2rad(np.linspace(-90, 90, 64)))
    small = Lidar3D(5.0, 30.0, 10.0, elevation_min_deg=-15, elevation_max_deg=15)
    assert small.n_azimuth == 12 and small.n_elevation == 4
    np.testing.assert_allclose(np.rad2deg(small.elevations), [-15, -5, 5, 15])
    flat = Lidar3D(5.0, 1.0, 1.0, elevation_min_deg=0, elevation_max_deg=0)
    assert flat.n_elevation == 1 and np.allclose(flat.directions[:, 2], 0.0)
    assert Lidar3D(5.0, 1.0, 2.0) == Lidar3D(5.0, 1.0, 2.0)
    assert hash(Lidar3D(5.0, 1.0, 2.0)) == hash(Lidar3D(5, 1, 2))


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(range=0.0, azimuth_resolution_deg=1, elevation_resolution_deg=1),
        dict(range=math.inf, azimuth_resolution_deg=1, elevation_resolution_deg=1),
        dict(range=5, azimuth_resolution_deg=0, elevation_resolution_deg=1),
        dict(range=5, azimuth_resolution_deg=400, elevation_resolution_deg=1),
        dict(range=5, azimuth_resolution_deg=1, elevation_resolution_deg=-1),
        dict(range=5, azimuth_resolution_deg=1, elevation_resolution_deg=1, elevation_min_deg=-91),
        dict(
            range=5,
            azimuth_resolution_deg=1,
            elevation_resolution_deg=1,
            elevation_min_deg=10,
            elevation_max_deg=5,
        ),
        dict(range=5, azimuth_resolution_deg=1, elevation_resolution_deg=1, noise_std=-0.1),
        dict(range=5, azimuth_resolution_deg=1, elevation_resolution_deg=1, dropout=1.5),
        dict(range="x", azimuth_resolution_deg=1, elevation_resolution_deg=1),
    ],
)
def test_invalid_lidar(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        Lidar3D(**kwargs)


def test_noiseless_points_lie_on_the_surfaces() -> None:
    sc = scene()
    lid = Lidar3D(8.0, 3.0, 6.0)
    x = np.array([0.2, 0.1, 0.3])
    pc = lid.scan(sc, x)
    assert isinstance(pc, PointCloud) and len(pc) == lid.n_beams
    assert pc.range_max == 8.0 and np.array_equal(pc.origin, x)
    assert not np.isnan(pc.ranges).any()
    pts = pc.points
    v = pc.valid
    assert v.sum() > 0.5 * len(pc)
    for q, u, r in zip(pts[v], pc.directions[v], pc.ranges[v], strict=True):
        assert sc.clearance(*q) <= 1e-9  # on ∂O_W ∪ ∂W
        back = q - 1e-6 * u
        assert sc.clearance(*back) > 0.0  # free space just before the hit
        assert r == pytest.approx(float(np.linalg.norm(q - x)), abs=1e-12)
    assert np.isnan(pts[~v]).all()
    np.testing.assert_array_equal(pc.hit_points, pts[v])
    # beams without a return: every surface is farther than the range
    for u in pc.directions[~v][:50]:
        t = [o.ray_distance(x, u) for o in sc.obstacles] + [sc.workspace.ray_distance(x, u)]
        assert min(t) > lid.range
    assert np.isposinf(pc.ranges[~v]).all()
    # the far sphere (index 4) is never seen
    assert all(sc.obstacles[4].distance(q) > 1 for q in pc.hit_points)


def test_scan_equals_general_ray_cast() -> None:
    sc = scene()
    lid = Lidar3D(6.0, 2.0, 4.0)
    for x in ([0.0, 0.0, 0.0], [1.9, 0.1, -0.5], [-1.0, 2.2, 1.0]):
        pc = lid.scan(sc, x)
        ref = sc.ray_cast(*x, lid.directions, lid.range)
        np.testing.assert_allclose(pc.ranges, ref, rtol=1e-12)


def test_noise_statistics_and_clipping() -> None:
    sc = Scene3D([], Workspace3D(Sphere((0, 0, 0), 2.0)))  # every beam returns 2.0
    lid = Lidar3D(3.0, 2.0, 2.0, noise_std=0.05)
    pc = lid.scan(sc, np.zeros(3), rng=np.random.default_rng(1))
    err = pc.ranges - 2.0
    n = len(err)
    assert abs(err.mean()) < 4 * 0.05 / math.sqrt(n)
    assert err.std() == pytest.approx(0.05, rel=0.05)
    assert np.all(pc.valid)
    big = Lidar3D(2.1, 2.0, 2.0, noise_std=1.0)
    r = big.scan(sc, np.zeros(3), rng=np.random.default_rng(2)).ranges
    assert r.min() == 0.0 and r.max() == 2.1  # clipped to [0, range]
    assert np.all((r >= 0.0) & (r <= 2.1))
    # beams without a return stay +inf under noise
    far = Lidar3D(1.0, 5.0, 5.0, noise_std=0.1).scan(sc, np.zeros(3), rng=np.random.default_rng(3))
    assert np.isposinf(far.ranges).all() and not far.valid.any()


def test_dropout_and_seeding() -> None:
    sc = scene()
    lid = Lidar3D(8.0, 2.0, 3.0, noise_std=0.01, dropout=0.2)
    x = np.zeros(3)
    a = lid.scan(sc, x, rng=np.random.default_rng(42))
    b = lid.scan(sc, x, rng=np.random.default_rng(42))
    c = lid.scan(sc, x, rng=np.random.default_rng(43))
    np.testing.assert_array_equal(a.ranges, b.ranges)
    assert not np.array_equal(a.ranges, c.ranges, equal_nan=True)
    frac = np.isnan(a.ranges).mean()
    n = len(a)
    assert abs(frac - 0.2) < 4 * math.sqrt(0.2 * 0.8 / n)
    assert not a.valid[np.isnan(a.ranges)].any()
    with pytest.raises(ValueError):
        lid.scan(sc, x)  # randomness needs an rng
    with pytest.raises(ValueError):
        Lidar3D(8.0, 2.0, 3.0, dropout=0.1).scan(sc, x, rng=None)
    clean = Lidar3D(8.0, 2.0, 3.0)
    np.testing.assert_array_equal(
        clean.scan(sc, x).ranges, clean.scan(sc, x, np.random.default_rng(0)).ranges
    )
    with pytest.raises(ValueError):
        clean.scan(sc, (0, 0))
    with pytest.raises(ValueError):
        clean.scan("scene", x)  # type: ignore[arg-type]


def test_point_cloud_validation_and_read_only() -> None:
    pc = PointCloud(np.zeros(3), np.eye(3), [1.0, np.inf, np.nan], 5.0)
    np.testing.assert_array_equal(pc.valid, [True, False, False])
    assert np.isnan(pc.points[1:]).all() and np.array_equal(pc.points[0], [1, 0, 0])
    with pytest.raises(ValueError):
        pc.ranges[0] = 2.0
    with pytest.raises(ValueError):
        PointCloud(np.zeros(3), np.eye(3), [1.0, 2.0], 5.0)
    with pytest.raises(ValueError):
        PointCloud(np.zeros(2), np.eye(3), [1.0, 2.0, 3.0], 5.0)
    with pytest.raises(ValueError):
        PointCloud(np.zeros(3), np.eye(3), [1.0, 2.0, 3.0], math.inf)
