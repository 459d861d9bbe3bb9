"""The MuJoCo LiDAR against the project's exact ray caster (sensors/lidar2d.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.world import World

pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")

from hybridnav.sim.run import PhysicsSim

WORLD = World(
    (
        Polygon([(0.5, 0.3), (1.2, 0.3), (1.2, 0.5), (0.7, 0.5), (0.7, 0.9), (0.5, 0.9)]),
        Disk((-0.6, 0.4), 0.2),
        Ellipse((0.2, -0.7), (0.3, 0.12), 0.5),
        Box((-0.9, -0.9), (-0.6, -0.5)),
    ),
    Workspace(
        Polygon([(-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (0.2, 1.5), (0.2, 1.2), (-1.5, 1.2)])
    ),
)
ELLIPSE_GAP = 0.3 * (1.0 / math.cos(math.pi / 64) - 1.0)
"""How far the 64-gon of the ellipse stands off it (m): the only modelling error."""

POSES = [(0.1, 0.05, 0.3), (-0.2, 0.6, -2.0), (0.9, -0.6, 1.2), (-1.1, -1.2, 3.0), (0.3, 1.0, 0.0)]


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("rs", [1.0, 3.0])
def test_noiseless_ranges_match_the_exact_caster(
    pose: tuple[float, float, float], rs: float
) -> None:
    spec = Lidar2D(range=rs, resolution_deg=1.0)
    sim = PhysicsSim(WORLD, pose, spec)
    scan = sim.scan()
    assert isinstance(scan, LaserScan)
    exact = spec.scan(WORLD.scene, pose[:2], pose[2])
    assert len(scan) == len(exact) == 360
    assert scan.angle_min == exact.angle_min
    assert scan.angle_increment == exact.angle_increment
    assert scan.range_max == exact.range_max
    # the same beams see something, up to grazing beams at exactly Rs
    hit, ref = np.isfinite(scan.ranges), np.isfinite(exact.ranges)
    differ = hit != ref
    assert np.all(np.abs(np.where(ref, exact.ranges, scan.ranges)[differ] - rs) < 2e-3)
    both = hit & ref
    assert both.sum() > 30
    err = np.abs(scan.ranges[both] - exact.ranges[both])
    # float32 meshes: ~1e-6; the ellipse's 64-gon: < 0.4 mm (beam-angle dependent)
    assert err.max() < ELLIPSE_GAP / math.cos(math.radians(80)) + 1e-5
    assert np.median(err) < 1e-5


def test_noisy_ranges_are_the_exact_ones_plus_gaussian_noise() -> None:
    sigma = 0.01
    spec = Lidar2D(range=1.5, resolution_deg=1.0, noise_std=sigma)
    pose = (0.1, 0.05, 0.3)
    sim = PhysicsSim(WORLD, pose, spec)
    exact = Lidar2D(range=1.5, resolution_deg=1.0).scan(WORLD.scene, pose[:2], pose[2]).ranges
    res = []
    for k in range(20):
        r = sim.scan(np.random.default_rng(k)).ranges
        ok = np.isfinite(exact) & (exact < 1.45)
        res.append(r[ok] - exact[ok])
    d = np.concatenate(res)
    assert abs(float(d.mean())) < 3.0 * sigma / math.sqrt(d.size) + 2e-4
    assert 0.95 * sigma < float(d.std()) < 1.05 * sigma
    # the same generator draws as the exact sensor: identical scans up to the geometry
    a = sim.scan(np.random.default_rng(7)).ranges
    b = spec.scan(WORLD.scene, pose[:2], pose[2], rng=np.random.default_rng(7)).ranges
    ok = np.isfinite(a) & np.isfinite(b)
    assert np.max(np.abs(a[ok] - b[ok])) < 1e-3


def test_the_robot_does_not_see_itself() -> None:
    spec = Lidar2D(range=1.0, resolution_deg=1.0)
    sim = PhysicsSim(World(()), (0.0, 0.0, 0.0), spec)
    assert np.all(np.isinf(sim.scan().ranges))


def test_noise_needs_a_generator() -> None:
    sim = PhysicsSim(World(()), (0.0, 0.0, 0.0), Lidar2D(1.0, 1.0, noise_std=0.01))
    with pytest.raises(ValueError, match="rng"):
        sim.scan()
