"""Lidar2D: the beam grid, heading, noise, dropout, seeding and validation; detected
points λ(x, θ) (3.34) on the obstacle boundaries."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Shape2D, Workspace
from hybridnav.sensors import LaserScan, Lidar2D


def _scene() -> Scene2D:
    return Scene2D(
        [
            Disk((3.0, 1.0), 0.8),
            Ellipse((-3.0, 2.0), (1.5, 0.6), 0.9),
            Polygon([(0, -4), (3, -3), (1, -2.5), (0.5, -1.5), (-1, -3)]),  # non-convex
            Box((-5.0, -4.0), (-3.5, -2.0)),
        ],
        Workspace(Box((-8.0, -7.0), (8.0, 7.0))),
    )


def _rotate(obs: list[Shape2D], about: np.ndarray, ang: float) -> list[Shape2D]:
    """The shapes rotated by ang about a point (independent of the sensor code)."""
    c, s = math.cos(ang), math.sin(ang)
    rot = np.array([[c, -s], [s, c]])

    def f(q: np.ndarray) -> np.ndarray:
        return about + (np.asarray(q, float) - about) @ rot.T

    out: list[Shape2D] = []
    for o in obs:
        if isinstance(o, Disk):
            out.append(Disk(f(np.array(o.center)), o.radius))
        elif isinstance(o, Ellipse):
            out.append(Ellipse(f(np.array(o.center)), o.semi_axes, o.angle + ang))
        else:
            out.append(Polygon(f(o.vertex_array)))
    return out


# ----------------------------------------------------------------------------------
# the beam grid
# ----------------------------------------------------------------------------------


def test_360_degree_grid() -> None:
    lid = Lidar2D(range=5.0, resolution_deg=1.0)
    assert lid.n_beams == 360
    assert lid.angle_min == -math.pi
    assert lid.angle_increment == pytest.approx(math.radians(1.0), rel=1e-15)
    th = lid.angles
    assert th[0] == -math.pi and th[-1] == pytest.approx(math.pi - math.radians(1.0))
    assert th[-1] < math.pi  # [−π, π): +π is not duplicated
    scan = lid.scan(Scene2D([]), (0.0, 0.0))
    assert isinstance(scan, LaserScan) and len(scan) == 360
    assert scan.angle_min == lid.angle_min and scan.angle_increment == lid.angle_increment
    assert scan.range_max == 5.0 and np.all(np.isinf(scan.ranges))
    # a resolution that does not divide 360: round(360/res) beams, exactly 2π/n apart
    lid = Lidar2D(range=5.0, resolution_deg=0.7)
    assert lid.n_beams == 514
    assert lid.angle_increment * lid.n_beams == pytest.approx(2 * math.pi, rel=1e-15)


def test_270_degree_field_of_view() -> None:
    lid = Lidar2D(range=10.0, resolution_deg=0.25, fov_deg=270.0)
    assert lid.n_beams == 1081
    assert lid.angle_min == pytest.approx(-3 * math.pi / 4, rel=1e-15)
    assert lid.angles[-1] == pytest.approx(3 * math.pi / 4, rel=1e-14)
    assert lid.angle_increment == pytest.approx(math.radians(0.25), rel=1e-14)
    # a box ahead and a wall behind: beams reach ±135°, the wall is seen only at the
    # ends of the field of view
    scene = Scene2D([Box((-3.0, -5.0), (-2.0, 5.0)), Box((2.0, -0.5), (3.0, 0.5))])
    scan = lid.scan(scene, (0.0, 0.0))
    assert len(scan) == 1081
    assert scan.ranges[540] == pytest.approx(2.0, abs=1e-12)  # bearing 0
    assert scan.ranges[-1] == pytest.approx(2.0 / math.cos(math.pi / 4), abs=1e-9)  # 135°
    assert scan.ranges[0] == pytest.approx(2.0 / math.cos(math.pi / 4), abs=1e-9)  # −135°
    assert np.isinf(scan.ranges[540 + 4 * 60])  # 60°: between the two
    # rotated by a heading of π the wall is straight ahead
    scan = lid.scan(scene, (0.0, 0.0), heading=math.pi)
    assert scan.ranges[540] == pytest.approx(2.0, abs=1e-12)


def test_heading_rotates_the_scan() -> None:
    lid = Lidar2D(range=6.0, resolution_deg=1.0)
    scene = _scene()
    x = np.array([0.4, -0.3])
    s0 = lid.scan(scene, x, heading=0.0)
    for k in (1, 37, 90, 359):
        sk = lid.scan(scene, x, heading=k * lid.angle_increment)
        np.testing.assert_allclose(sk.ranges, np.roll(s0.ranges, -k), rtol=0, atol=1e-9)
    # any heading: the same as scanning the scene rotated by −heading at heading 0
    for h in (0.3, -2.0, 3.1):
        sh = lid.scan(scene, x, heading=h)
        assert scene.workspace is not None
        (wall,) = _rotate([scene.workspace.shape], x, -h)
        assert isinstance(wall, Polygon)
        ws = Workspace(wall)
        rotated = Scene2D(_rotate(list(scene.obstacles), x, -h), ws)
        np.testing.assert_allclose(
            sh.ranges, lid.scan(rotated, x, heading=0.0).ranges, rtol=0, atol=1e-9
        )
    # the detected points are world points: the same obstacle points from any heading
    p0 = s0.points(x, 0.0)
    p1 = lid.scan(scene, x, heading=90 * lid.angle_increment).points(x, 90 * lid.angle_increment)
    np.testing.assert_allclose(np.roll(p0, -90, axis=0), p1, atol=1e-9)


# ----------------------------------------------------------------------------------
# noise, dropout, seeding
# ----------------------------------------------------------------------------------


def _room(d: float = 4.0) -> Scene2D:
    return Scene2D([], Workspace(Box((-d, -d), (d, d))))


def test_noise_statistics() -> None:
    sigma = 0.05
    scene = _room()
    exact = Lidar2D(range=20.0, resolution_deg=0.1).scan(scene, (0.5, 0.2)).ranges
    lid = Lidar2D(range=20.0, resolution_deg=0.1, noise_std=sigma)
    rng = np.random.default_rng(1)
    err = np.concatenate([lid.scan(scene, (0.5, 0.2), rng=rng).ranges - exact for _ in range(5)])
    n = err.size  # 18000 returns
    assert abs(err.mean()) < 4 * sigma / math.sqrt(n)
    assert err.std() == pytest.approx(sigma, rel=0.03)
    # no noise means exactly the ray cast
    np.testing.assert_array_equal(
        Lidar2D(range=20.0, resolution_deg=0.1).scan(scene, (0.5, 0.2)).ranges, exact
    )


def test_noise_is_clipped_to_the_range_and_misses_stay_inf() -> None:
    # the wall is 3.9 away: a σ = 0.2 noise pushes many returns past Rs = 4
    lid = Lidar2D(range=4.0, resolution_deg=0.5, noise_std=0.2, range_min=0.2)
    scene = Scene2D([Box((3.9, -50.0), (5.0, 50.0))])  # a wall on the right only
    scan = lid.scan(scene, (0.0, 0.0), rng=np.random.default_rng(2))
    reach = np.cos(lid.angles) * 4.0
    hit = reach > 3.9 + 1e-9  # beams whose exact range is <= 4
    r = scan.ranges
    assert hit.sum() > 40
    assert np.all(np.isfinite(r[hit]))
    assert np.all((r[hit] >= 0.2) & (r[hit] <= 4.0))
    assert np.sum(r[hit] == 4.0) > 5  # clipped at Rs, still a return
    assert np.all(np.isinf(r[reach < 3.9 - 1e-9]))  # no return: +inf, noise or not
    assert np.all(scan.valid == np.isfinite(r))
    # near a wall, returns are clipped up to range_min
    lid = Lidar2D(range=4.0, resolution_deg=0.5, noise_std=0.05, range_min=0.2)
    scene = Scene2D([Box((0.05, -50.0), (5.0, 50.0))])
    scan = lid.scan(scene, (0.0, 0.0), rng=np.random.default_rng(3))
    front = np.isfinite(scan.ranges)
    assert front.sum() > 300 and np.all(scan.ranges[front] >= 0.2)
    assert np.any(scan.ranges[front] == 0.2)


def test_dropout_fraction() -> None:
    p = 0.2
    lid = Lidar2D(range=10.0, resolution_deg=0.1, dropout=p)
    rng = np.random.default_rng(5)
    drops = np.concatenate(
        [np.isnan(lid.scan(_room(), (0.0, 0.0), rng=rng).ranges) for _ in range(3)]
    )
    n = drops.size
    assert abs(drops.mean() - p) < 4 * math.sqrt(p * (1 - p) / n)
    scan = lid.scan(_room(), (0.0, 0.0), rng=rng)
    assert np.all(~scan.valid[np.isnan(scan.ranges)])
    assert np.all(
        np.isnan(
            Lidar2D(range=10.0, resolution_deg=1.0, dropout=1.0)
            .scan(_room(), (0.0, 0.0), rng=rng)
            .ranges
        )
    )


def test_same_seed_same_scan_and_different_seed_different_scan() -> None:
    lid = Lidar2D(range=6.0, resolution_deg=1.0, noise_std=0.01, dropout=0.1)
    scene = _scene()
    a = lid.scan(scene, (0.1, 0.2), 0.5, rng=np.random.default_rng(7)).ranges
    b = lid.scan(scene, (0.1, 0.2), 0.5, rng=np.random.default_rng(7)).ranges
    c = lid.scan(scene, (0.1, 0.2), 0.5, rng=np.random.default_rng(8)).ranges
    np.testing.assert_array_equal(a, b)  # NaNs in the same places
    assert not np.array_equal(a, c, equal_nan=True)
    # a stream: consecutive scans from one generator differ
    rng = np.random.default_rng(7)
    s1 = lid.scan(scene, (0.1, 0.2), 0.5, rng=rng).ranges
    s2 = lid.scan(scene, (0.1, 0.2), 0.5, rng=rng).ranges
    np.testing.assert_array_equal(s1, a)
    assert not np.array_equal(s1, s2, equal_nan=True)


def test_rng_is_required_for_randomness_only() -> None:
    scene = _scene()
    for kw in ({"noise_std": 0.01}, {"dropout": 0.1}):
        with pytest.raises(ValueError, match="rng"):
            Lidar2D(range=5.0, resolution_deg=1.0, **kw).scan(scene, (0.0, 0.0))
    with pytest.raises(TypeError, match="Generator"):
        Lidar2D(range=5.0, resolution_deg=1.0, noise_std=0.1).scan(
            scene,
            (0.0, 0.0),
            rng=np.random.RandomState(0),  # type: ignore[arg-type]
        )
    Lidar2D(range=5.0, resolution_deg=1.0).scan(scene, (0.0, 0.0))  # noiseless: no rng


# ----------------------------------------------------------------------------------
# validation
# ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"range": 0.0}, "range"),
        ({"range": -1.0}, "range"),
        ({"range": math.inf}, "range"),
        ({"range": "far"}, "range"),
        ({"resolution_deg": 0.0}, "resolution_deg"),
        ({"resolution_deg": math.nan}, "resolution_deg"),
        ({"resolution_deg": 270.0}, "resolution_deg"),
        ({"resolution_deg": 100.0, "fov_deg": 90.0}, "resolution_deg"),
        ({"fov_deg": 0.0}, "fov_deg"),
        ({"fov_deg": 361.0}, "fov_deg"),
        ({"noise_std": -0.1}, "noise_std"),
        ({"noise_std": math.inf}, "noise_std"),
        ({"dropout": -0.1}, "dropout"),
        ({"dropout": 1.5}, "dropout"),
        ({"range_min": -0.1}, "range_min"),
        ({"range_min": 5.0}, "range_min"),
        ({"range_min": True}, "range_min"),
    ],
)
def test_bad_fields_raise_value_error_naming_the_field(kwargs: dict, field: str) -> None:
    args = {"range": 5.0, "resolution_deg": 1.0, **kwargs}
    with pytest.raises(ValueError, match=field):
        Lidar2D(**args)


def test_frozen_from_spec_and_bad_scan_arguments() -> None:
    lid = Lidar2D.from_spec(range=2.5, resolution_deg=0.5, noise_std=0.05)
    assert lid == Lidar2D(2.5, 0.5, noise_std=0.05)
    assert (lid.range, lid.resolution_deg, lid.noise_std, lid.fov_deg) == (2.5, 0.5, 0.05, 360.0)
    assert lid.n_beams == 720 and hash(lid) == hash(Lidar2D(2.5, 0.5, noise_std=0.05))
    with pytest.raises(dataclasses.FrozenInstanceError):
        lid.range = 3.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="x"):
        Lidar2D(2.5, 1.0).scan(_scene(), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="heading"):
        Lidar2D(2.5, 1.0).scan(_scene(), (0.0, 0.0), heading=math.nan)


# ----------------------------------------------------------------------------------
# detected points on the boundaries
# ----------------------------------------------------------------------------------


def _boundary_distances(o: Shape2D | Workspace, q: np.ndarray) -> np.ndarray:
    """Distance from each row of q to the boundary curve of a shape (independent of
    Scene2D): closed form for a disk, a fine polyline (sagitta ~1e-9) for an ellipse,
    shapely's exact boundary for polygons and the workspace."""
    if isinstance(o, Disk):
        return np.abs(np.hypot(q[:, 0] - o.center[0], q[:, 1] - o.center[1]) - o.radius)
    if isinstance(o, Ellipse):
        curve = shapely.LinearRing(o.point_at(np.linspace(0, 2 * math.pi, 200000, endpoint=False)))
    else:
        curve = o.to_shapely().boundary
    return np.asarray(shapely.distance(curve, shapely.points(q)))


@pytest.mark.parametrize("x", [(0.0, 0.0), (1.9, 1.6), (-6.0, 5.5), (2.0, -2.2)])
def test_detected_points_lie_on_the_boundaries(x: tuple[float, float]) -> None:
    scene = _scene()
    lid = Lidar2D(range=9.0, resolution_deg=2.0)
    scan = lid.scan(scene, x, heading=0.7)
    pts = scan.points(x, 0.7)
    shapes: list[Shape2D | Workspace] = [*scene.obstacles]
    assert scene.workspace is not None
    shapes.append(scene.workspace)
    valid = scan.valid
    assert valid.sum() > 20
    d = np.min([_boundary_distances(o, pts[valid]) for o in shapes], axis=0)
    assert np.all(d < 1e-8), d.max()
    assert np.all(np.isnan(pts[~valid]))
    # and rg is the distance to those points
    np.testing.assert_allclose(
        np.hypot(pts[valid, 0] - x[0], pts[valid, 1] - x[1]), scan.ranges[valid], rtol=1e-12
    )
