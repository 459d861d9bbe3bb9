"""A 360° ray-cast LiDAR in the MuJoCo scene, producing the project's LaserScan.

The beam grid, the noise model and the output are those of
:class:`~hybridnav.sensors.lidar2d.Lidar2D` (the thesis's rg(x, θ) (3.33) on a grid of
beams): beam i has the robot-frame bearing ``angle_min + i·angle_increment``; the range
is the distance along the horizontal ray from the LiDAR's site to the first obstacle or
wall geom (geom group 0: the robot's own geoms and the floor are excluded), +inf when
nothing lies within Rs (REP 117); then the same additive Gaussian noise, clipping and
dropout as :class:`Lidar2D`, drawn from the caller's generator.  One
``mujoco.mj_multiRay`` call casts all the beams.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.geometry import _raycast2d as _rc
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.sim import require_mujoco
from hybridnav.sim.model import OBSTACLE_GROUP

__all__ = ["MujocoLidar"]

_EMPTY = np.empty(0)
_EMPTY.setflags(write=False)


class MujocoLidar:
    """Scans of a compiled MuJoCo model from its ``lidar`` site, with the beam grid and
    noise of ``spec`` (a :class:`Lidar2D`: range Rs, resolution, field of view, σ,
    dropout, range_min).  Holds reusable ray buffers; not thread-safe."""

    def __init__(self, model: Any, spec: Lidar2D, site: str = "lidar") -> None:
        mujoco = require_mujoco()
        self._mj = mujoco
        self.model = model
        self.spec = spec
        self._site = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site))
        if self._site < 0:
            raise ValueError(f"the model has no site named {site!r}")
        n = spec.n_beams
        self._angles = spec.angles
        self._vec = np.zeros(3 * n)
        self._geomid = np.zeros(n, dtype=np.int32)
        self._dist = np.zeros(n)
        group = np.zeros(6, dtype=np.uint8)
        group[OBSTACLE_GROUP] = 1
        self._group = group

    def scan(self, data: Any, rng: np.random.Generator | None = None) -> LaserScan:
        """One scan at the current state of ``data`` (``mj_forward`` or ``mj_step`` must
        have run, so the site's pose is current).  ``rng`` is required when the spec has
        noise or dropout (ValueError), exactly as :meth:`Lidar2D.scan`."""
        spec = self.spec
        noisy = spec.noise_std > 0.0
        drops = spec.dropout > 0.0
        if (noisy or drops) and rng is None:
            raise ValueError(
                "rng: a numpy.random.Generator is required when noise_std > 0 or dropout > 0"
            )
        ranges = self.exact_ranges(data)
        if noisy or drops or spec.range_min > 0.0:
            normal = uniform = _EMPTY
            if rng is not None:
                if noisy:
                    normal = rng.standard_normal(spec.n_beams)
                if drops:
                    uniform = rng.random(spec.n_beams)
            _rc.perturb_scan(
                ranges, normal, spec.noise_std, uniform, spec.dropout, spec.range_min, spec.range
            )
        return LaserScan(
            angle_min=spec.angle_min,
            angle_increment=spec.angle_increment,
            ranges=ranges,
            range_max=spec.range,
            range_min=spec.range_min,
        )

    def heading(self, data: Any) -> float:
        """The world angle of the scan's zero bearing: the site's x axis in the plane."""
        xmat = data.site_xmat[self._site]
        return math.atan2(float(xmat[3]), float(xmat[0]))

    def origin(self, data: Any) -> NDArray[np.float64]:
        """The LiDAR's position (x, y, z) in the world."""
        return np.array(data.site_xpos[self._site], dtype=np.float64)

    def exact_ranges(self, data: Any) -> NDArray[np.float64]:
        """The noiseless ranges: distance to the first obstacle/wall geom along each beam,
        +inf beyond Rs or without a hit."""
        spec = self.spec
        th = self.heading(data) + self._angles
        vec = self._vec.reshape(-1, 3)
        vec[:, 0] = np.cos(th)
        vec[:, 1] = np.sin(th)
        vec[:, 2] = 0.0
        pnt = self.origin(data)
        self._mj.mj_multiRay(
            self.model,
            data,
            pnt,
            self._vec,
            self._group,
            1,
            -1,
            self._geomid,
            self._dist,
            None,
            spec.n_beams,
            spec.range,
        )
        d = self._dist.copy()
        miss = (self._geomid < 0) | (d < 0.0) | (d > spec.range)
        d[miss] = math.inf
        return d
