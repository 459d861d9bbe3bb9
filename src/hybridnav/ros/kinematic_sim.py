"""A kinematic unicycle in a 2D world with a simulated LiDAR: the plant behind the test
simulator node (:mod:`hybridnav.ros.sim_node`).  No ROS here.

The pose follows (4.43) exactly for inputs held over a step (an arc of a circle, or a
segment when ω = 0), with ν ∈ [0, νmax] and |ω| ≤ ωmax as the robot's bounds; scans come
from :class:`~hybridnav.sensors.lidar2d.Lidar2D` on the true world at the current pose.
Coordinates are the world's (the caller chooses the frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hybridnav.ros.pose_history import wrap_angle
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.world import World

__all__ = ["KinematicUnicycle"]


@dataclass
class KinematicUnicycle:
    """The simulated robot: pose (x, y, θ), time t, the world, the LiDAR, its noise."""

    world: World
    lidar: Lidar2D
    radius: float
    x: float
    y: float
    theta: float
    max_speed: float = 0.15
    max_turn_rate: float = 2.84
    seed: int = 0
    t: float = 0.0
    nu: float = 0.0
    omega: float = 0.0
    min_clearance: float = math.inf
    """min over the steps of d(x, O_W) − r (negative: a collision)."""
    path_length: float = 0.0
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self.min_clearance = self.clearance

    @property
    def pose(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.theta)

    @property
    def clearance(self) -> float:
        """d(x, O_W) − r at the current position."""
        return float(self.world.scene.clearance(self.x, self.y)) - self.radius

    def command(self, nu: float, omega: float) -> None:
        """Hold (ν, ω) from now on, saturated to the robot's bounds (NaN: stop)."""
        if not (math.isfinite(nu) and math.isfinite(omega)):
            nu = omega = 0.0
        self.nu = min(max(float(nu), 0.0), self.max_speed)
        self.omega = min(max(float(omega), -self.max_turn_rate), self.max_turn_rate)

    def step(self, dt: float) -> None:
        """Advance by dt with the held command, exactly along (4.43)."""
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        nu, w, th = self.nu, self.omega, self.theta
        if abs(w) < 1e-9:
            dx, dy = nu * dt * math.cos(th), nu * dt * math.sin(th)
        else:
            r = nu / w
            dx = r * (math.sin(th + w * dt) - math.sin(th))
            dy = -r * (math.cos(th + w * dt) - math.cos(th))
        self.x += dx
        self.y += dy
        self.theta = wrap_angle(th + w * dt)
        self.t += dt
        self.path_length += nu * dt
        self.min_clearance = min(self.min_clearance, self.clearance)

    def scan(self) -> LaserScan:
        """One scan at the current pose."""
        rng = self.rng if (self.lidar.noise_std > 0.0 or self.lidar.dropout > 0.0) else None
        return self.lidar.scan(self.world.scene, (self.x, self.y), heading=self.theta, rng=rng)
