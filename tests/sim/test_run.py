"""The physics loop: contacts from the engine, odometry, statuses, records."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from hybridnav.geometry import Box, Workspace
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")

from hybridnav.sim.run import PhysicsConfig, PhysicsSim, ScanObservation

ROOM = World((Box((0.6, -0.5), (0.9, 0.5)),), Workspace(Box((-1.0, -1.0), (1.5, 1.0))))


class ConstantDrive:
    """Drives straight at a fixed (ν, ω), whatever it sees: to push the robot into a
    wall.  Still observes every scan, as a controller's step does."""

    def __init__(self, nu: float, omega: float = 0.0) -> None:
        self.cmd = (nu, omega)
        self.seen: list[Any] = []

    def initial_state(self, pose: Any) -> int:
        return 0

    def mode(self, q: int) -> int:
        return q

    def step(self, pose: Any, q: int, perception: Any) -> tuple[tuple[float, float], int]:
        self.seen.append(perception.observe(np.asarray(pose)[:2]))
        return self.cmd, q


class MinRange:
    """A perception answering d = min range (enough for ConstantDrive's records)."""

    def observe_scan(self, scan: Any, x: Any, heading: float) -> Any:
        from hybridnav.perception.base import Observation

        r = scan.ranges[np.isfinite(scan.ranges)]
        d = float(r.min()) if r.size else math.inf
        return Observation(d, -1, math.nan, math.nan, 1, math.inf)


def _sim(pose: tuple[float, float, float], **cfg: Any) -> PhysicsSim:
    return PhysicsSim(ROOM, pose, Lidar2D(1.0, 1.0), config=PhysicsConfig(**cfg))


def test_driving_into_a_wall_is_a_contact() -> None:
    sim = _sim((-0.3, 0.3, 0.0), t_max=10.0, stall_window=None)
    drive = ConstantDrive(0.15)
    run = sim.run(drive, MinRange())
    assert run.status == "timeout"
    assert run.contacts >= 1
    assert run.contact_steps > 0.3 * run.steps  # pressed against the box from ~5.3 s on
    assert run.min_clearance < 0.0  # the true geometry agrees: the footprint touches
    # the robot stopped at the box face: x ≈ 0.6 − r
    assert abs(run.poses[-1, 0] - (0.6 - 0.105)) < 5e-3
    # the scans saw the box coming
    d = [o.d for o in drive.seen]
    assert d[0] > 0.45 and min(d) < 0.11  # the face is r = 0.105 from the centre


def test_no_contact_when_driving_parallel() -> None:
    sim = _sim((-0.5, 0.7, 0.0), t_max=6.0, stall_window=None)
    run = sim.run(ConstantDrive(0.15), MinRange())
    assert run.contacts == 0 and run.contact_steps == 0
    assert run.min_clearance > 0.0
    assert math.isclose(run.path_length, 0.15 * 6.0, rel_tol=0.05)


def test_reached_and_stalled() -> None:
    run = _sim((0.03, 0.0, 0.0)).run(ConstantDrive(0.0), MinRange())
    assert run.status == "reached" and run.time == 0.0 and run.ok
    run = _sim((-0.5, 0.0, 0.0), stall_window=2.0).run(ConstantDrive(0.0), MinRange())
    assert run.status == "stalled"
    assert 2.0 <= run.time <= 2.2 + 1e-9
    assert not run.ok


def test_records_pair_each_scan_with_its_pose() -> None:
    sim = _sim((-0.5, -0.3, 0.4), t_max=2.0, stall_window=None, scan_rate=5.0)
    run = sim.run(ConstantDrive(0.1, 0.5), MinRange(), np.random.default_rng(0))
    assert len(run.records) == 10  # 5 Hz over 2 s
    np.testing.assert_allclose([r.t for r in run.records], np.arange(10) * 0.2, atol=1e-12)
    for rec in run.records:
        exact = Lidar2D(1.0, 1.0).scan(ROOM.scene, rec.pose[:2], rec.pose[2]).ranges
        ok = np.isfinite(exact) & np.isfinite(rec.scan.ranges)
        assert np.max(np.abs(exact[ok] - rec.scan.ranges[ok])) < 1e-4
    assert run.poses.shape[1] == 3 and run.t[0] == 0.0
    assert run.records[-1].command == (0.1, 0.5)


def test_scan_observation_uses_the_scan_heading() -> None:
    sim = _sim((0.0, 0.0, 1.0))
    seen = ScanObservation(MinRange(), sim.scan(), 1.0)
    obs = seen.observe(np.zeros(2))
    assert seen.last is obs and obs.d > 0.45


def test_config_validation() -> None:
    with pytest.raises(ValueError, match="whole"):
        PhysicsConfig(timestep=0.003, scan_rate=5.0)
    with pytest.raises(ValueError, match="t_max"):
        PhysicsConfig(t_max=0.0)
    with pytest.raises(ValueError, match="pose"):
        PhysicsSim(ROOM, (0.0, 0.0), Lidar2D(1.0, 1.0))
