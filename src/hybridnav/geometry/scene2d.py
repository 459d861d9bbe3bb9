"""Scene2D: every obstacle of a 2D world packed for the per-step hot path.

A controller asks, at each step and at the robot's position p (target frame, the target
is the origin), the questions of the thesis's regions: the nearest obstacle O_k, d(p, O_k),
the projection Π(p, O_k) and whether it is unique, and d(Ls(p, 0), O_k), the distance
from the straight path to the target to that obstacle.  :meth:`Scene2D.observe` answers
all of them in one compiled call on one packed float64 array.
"""

from __future__ import annotations

import math

import numpy as np
from numba import types
from numpy.typing import ArrayLike, NDArray

import hybridnav.geometry._kernels2d as _k
import hybridnav.geometry._raycast2d as _rc
from hybridnav._numba import LazyEntry
from hybridnav.geometry._scene import PackedScene, observe_many_arrays, points_array
from hybridnav.geometry.shapes2d import Box, Disk, Ellipse, Polygon, Shape2D, Workspace

__all__ = ["Scene2D"]


_RO1 = types.Array(types.float64, 1, "C", readonly=True)
_F1 = types.Array(types.float64, 1, "C")
_F = types.float64
_I = types.int64


class Scene2D(PackedScene[Shape2D, Workspace]):
    """The obstacles O_1..O_b (and optionally a workspace W) of a 2D world.

    Obstacles are indexed 0..b−1 in the order given.  All query methods take plain
    Python floats (anything ``float()`` accepts is converted; None raises TypeError)
    and return Python scalars or tuples (no small arrays, which are slow); they are
    exact (no polygonisation of disks or ellipses).  Construction raises ValueError
    unless every obstacle is a Polygon, Box, Disk or Ellipse and the workspace a
    :class:`Workspace` or None.
    """

    __slots__ = ()
    _OBSTACLE_TYPES = (Polygon, Box, Disk, Ellipse)
    # the hot-path kernels, compiled at their first use (hybridnav._numba.LazyEntry)
    _observe = LazyEntry(_k.scene_observe, types.Tuple((_I, _F, _F, _F, _I, _F))(_RO1, _F, _F))
    _clearance = LazyEntry(_k.scene_clearance, _F(_RO1, _F, _F))
    _workspace_distance = LazyEntry(_k.scene_workspace_distance, _F(_RO1, _F, _F))
    _closest = LazyEntry(_k.scene_closest, types.Tuple((_F, _F, _I))(_RO1, _I, _F, _F))
    _segment_distance = LazyEntry(_k.scene_segment_distance, _F(_RO1, _I, _F, _F, _F, _F))
    _ray_cast = LazyEntry(_rc.scene_ray_cast, types.void(_RO1, _F, _F, _F, _F, _F, _F1))
    _WORKSPACE_TYPE = Workspace
    _ORIGIN = (0.0, 0.0)

    def observe(self, px: float, py: float) -> tuple[int, float, float, float, int, float]:
        """(k, d, cx, cy, count, seg_d) at p = (px, py), over the obstacles only (not O_0).

        k is the index of the nearest obstacle (lowest index on exact ties),
        d = d(p, O_k), (cx, cy) = Π(p, O_k), count the number of distinct closest
        points on O_k (1: unique), seg_d = d(Ls(p, 0), O_k) for the segment from p to
        the origin.  Inside O_k: d = 0, Π = p, count = 1, seg_d = 0.  Without
        obstacles: (−1, inf, nan, nan, 0, inf).  One compiled call.
        """
        return self._observe(self._data, px, py)

    def clearance(self, px: float, py: float) -> float:
        """min(d(p, O_W), d(p, O_0)): the true clearance, for collision checks."""
        return self._clearance(self._data, px, py)

    def workspace_distance(self, px: float, py: float) -> float:
        """d(p, O_0); inf when the scene has no workspace."""
        return self._workspace_distance(self._data, px, py)

    def distances(self, px: float, py: float) -> NDArray[np.float64]:
        """The array of d(p, O_i), one entry per obstacle."""
        out = np.empty(self.n_obstacles)
        _k.scene_distances(self._data, px, py, out)
        return out

    def closest(self, i: int, px: float, py: float) -> tuple[float, float, int]:
        """(cx, cy, count): Π(p, O_i) and its number of distinct closest points."""
        self._check_index(i)
        return self._closest(self._data, i, px, py)

    def segment_distance(self, i: int, ax: float, ay: float, bx: float, by: float) -> float:
        """d(Ls(a, b), O_i)."""
        self._check_index(i)
        return self._segment_distance(self._data, i, ax, ay, bx, by)

    def observe_many(self, points: ArrayLike) -> dict[str, NDArray[np.generic]]:
        """:meth:`observe` at every row of an (N, 2) array, in one compiled call.

        Returns arrays keyed ``k``, ``d``, ``cx``, ``cy``, ``count``, ``seg_d``.
        """
        pts = points_array(points, 2)
        out = observe_many_arrays(pts.shape[0], 2)
        _k.scene_observe_many(
            self._data, pts, out["k"], out["d"], out["cx"], out["cy"], out["count"], out["seg_d"]
        )
        return out

    def ray_cast(
        self,
        px: float,
        py: float,
        angle_min: float,
        angle_increment: float,
        n: int,
        max_range: float,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """The range scan of a sensor at p: the thesis's rg(p, θ) (3.33) for n bearings.

        Beam i has the world-frame bearing θ_i = angle_min + i·angle_increment; entry i
        is the distance from p along θ_i to the first point of ∂O_W — every obstacle
        and, when the scene has a workspace, the boundary ∂W of O_0 — or +inf when there
        is none within max_range (the sensing radius Rs; REP 117's "no return", so
        rg = min(Rs, value)).  The detected points are λ(p, θ_i) = p + out[i]·(cos θ_i,
        sin θ_i) (3.34).  Exact against polygons, boxes, disks and ellipses (a ray
        tangent to a disk or an ellipse within a relative 1e-12 counts as a hit).  From a
        point in an obstacle (boundary included) or outside W every beam is 0.

        One compiled call (an angular raster, see :mod:`._raycast2d`).  ``out``, a
        C-contiguous writable float64 array of shape (n,), receives the ranges and is
        returned; otherwise a new array is allocated.  angle_increment must be finite
        and > 0, max_range > 0 (inf allowed).
        """
        if out is None:
            out = np.empty(n)
        elif (
            out.shape != (n,)
            or out.dtype != np.float64
            or not out.flags.c_contiguous
            or not out.flags.writeable
        ):
            # (the compiled entry would write a strided view as if it were contiguous)
            raise ValueError(
                f"out must be a writable C-contiguous float64 array of shape ({n},), got "
                f"{out.dtype} {out.shape} (contiguous: {out.flags.c_contiguous})"
            )
        if not (angle_increment > 0.0 and angle_increment < math.inf):
            raise ValueError(f"angle_increment must be finite and > 0, got {angle_increment!r}")
        if not max_range > 0.0:
            raise ValueError(f"max_range must be > 0, got {max_range!r}")
        if not math.isfinite(angle_min):
            raise ValueError(f"angle_min must be finite, got {angle_min!r}")
        self._ray_cast(self._data, px, py, angle_min, angle_increment, max_range, out)
        return out

    def ray_cast_many(
        self,
        origins: ArrayLike,
        angle_min: ArrayLike,
        angle_increment: float,
        n: int,
        max_range: float,
    ) -> NDArray[np.float64]:
        """:meth:`ray_cast` from every row of an (M, 2) array of origins, in one call.

        ``angle_min`` is one bearing for all scans or one per origin (shape (M,), e.g.
        heading + the sensor's first bearing).  Returns an (M, n) array.
        """
        pts = np.array(origins, dtype=np.float64, order="C")
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"origins must have shape (M, 2), got {pts.shape}")
        m = pts.shape[0]
        amins = np.array(np.broadcast_to(np.asarray(angle_min, dtype=np.float64), (m,)))
        if not np.all(np.isfinite(amins)) or not np.all(np.isfinite(pts)):
            raise ValueError("origins and angle_min must be finite")
        if not (angle_increment > 0.0 and angle_increment < math.inf):
            raise ValueError(f"angle_increment must be finite and > 0, got {angle_increment!r}")
        if not max_range > 0.0:
            raise ValueError(f"max_range must be > 0, got {max_range!r}")
        if int(n) < 0:
            raise ValueError(f"n must be >= 0, got {n!r}")
        out = np.empty((m, int(n)))
        pts.setflags(write=False)
        amins.setflags(write=False)
        _rc.scene_ray_cast_many(
            self._data, pts, amins, float(angle_increment), float(max_range), out
        )
        return out
