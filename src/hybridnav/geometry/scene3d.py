"""Scene3D: every obstacle of a 3D world packed for the per-step hot path.

The chapter-5 controller asks, at each step and at the robot's position p (target frame,
the target is the origin): the nearest obstacle O_k, d(p, O_k), the projection
Π(p, O_k), and d(Ls(p, 0), O_k), whether the straight path to the target passes within
ra of that obstacle (the landing region R_l (5.9)).  :meth:`Scene3D.observe` answers all
of them in one compiled call on one packed float64 array.  :meth:`Scene3D.ray_cast`
casts the beams of a 3D range sensor against ∂O_W ∪ ∂W in one compiled call.
"""

from __future__ import annotations

import numpy as np
from numba import types
from numpy.typing import ArrayLike, NDArray

import hybridnav.geometry._kernels3d as _k
from hybridnav._numba import LazyEntry
from hybridnav.geometry._scene import PackedScene, observe_many_arrays, points_array
from hybridnav.geometry.shapes3d import Box3D, Ellipsoid, Polytope, Shape3D, Sphere, Workspace3D

__all__ = ["Scene3D"]


_RO1 = types.Array(types.float64, 1, "C", readonly=True)
_F = types.float64
_I = types.int64


def _directions(directions: ArrayLike) -> NDArray[np.float64]:
    d = np.asarray(directions, dtype=np.float64)
    if d.ndim != 2 or d.shape[1] != 3:
        raise ValueError(f"directions must have shape (N, 3), got {d.shape}")
    return np.ascontiguousarray(d)


def _max_range(max_range: float) -> float:
    r = float(max_range)
    if not r > 0.0:  # also refuses NaN; inf is allowed (unlimited range)
        raise ValueError(f"max_range must be > 0, got {max_range!r}")
    return r


def _out(out: NDArray[np.float64] | None, n: int) -> NDArray[np.float64]:
    if out is None:
        return np.empty(n)
    if (
        not isinstance(out, np.ndarray)
        or out.dtype != np.float64
        or out.shape != (n,)
        or not out.flags.c_contiguous
        or not out.flags.writeable
    ):
        raise ValueError(f"out must be a writable contiguous float64 array of shape ({n},)")
    return out


class Scene3D(PackedScene[Shape3D, Workspace3D]):
    """The obstacles O_1..O_b (and optionally a workspace W) of a 3D world.

    Obstacles are indexed 0..b−1 in the order given.  Query methods take plain Python
    floats and return Python scalars or tuples; they are exact (spheres, boxes,
    polytopes) or solved to machine precision (ellipsoids), with no tessellation.
    Construction raises ValueError unless every obstacle is a Sphere, Box3D, Ellipsoid
    or Polytope and the workspace a :class:`Workspace3D` or None.
    """

    __slots__ = ()
    _OBSTACLE_TYPES = (Sphere, Box3D, Ellipsoid, Polytope)
    # the hot-path kernels, compiled at their first use (hybridnav._numba.LazyEntry)
    _observe = LazyEntry(
        _k.scene_observe, types.Tuple((_I, _F, _F, _F, _F, _I, _F))(_RO1, _F, _F, _F)
    )
    _clearance = LazyEntry(_k.scene_clearance, _F(_RO1, _F, _F, _F))
    _workspace_distance = LazyEntry(_k.scene_workspace_distance, _F(_RO1, _F, _F, _F))
    _closest = LazyEntry(_k.scene_closest, types.Tuple((_F, _F, _F, _I))(_RO1, _I, _F, _F, _F))
    _segment_distance = LazyEntry(
        _k.scene_segment_distance, _F(_RO1, _I, _F, _F, _F, _F, _F, _F)
    )
    _WORKSPACE_TYPE = Workspace3D
    _ORIGIN = (0.0, 0.0, 0.0)

    def observe(
        self, px: float, py: float, pz: float
    ) -> tuple[int, float, float, float, float, int, float]:
        """(k, d, cx, cy, cz, count, seg_d) at p, over the obstacles only (not O_0).

        k is the index of the nearest obstacle (lowest index on exact ties),
        d = d(p, O_k), (cx, cy, cz) = Π(p, O_k), count the number of distinct closest
        points (1: the obstacles are convex), seg_d = d(Ls(p, 0), O_k) for the segment
        from p to the origin.  Inside O_k: d = 0, Π = p, count = 1, seg_d = 0.  Without
        obstacles: (−1, inf, nan, nan, nan, 0, inf).  One compiled call.
        """
        return self._observe(self._data, px, py, pz)

    def clearance(self, px: float, py: float, pz: float) -> float:
        """min(d(p, O_W), d(p, O_0)): the true clearance, for collision checks."""
        return self._clearance(self._data, px, py, pz)

    def workspace_distance(self, px: float, py: float, pz: float) -> float:
        """d(p, O_0); inf when the scene has no workspace."""
        return self._workspace_distance(self._data, px, py, pz)

    def distances(self, px: float, py: float, pz: float) -> NDArray[np.float64]:
        """The array of d(p, O_i), one entry per obstacle."""
        out = np.empty(self.n_obstacles)
        _k.scene_distances(self._data, px, py, pz, out)
        return out

    def closest(self, i: int, px: float, py: float, pz: float) -> tuple[float, float, float, int]:
        """(cx, cy, cz, count): Π(p, O_i) and its number of distinct closest points (1)."""
        self._check_index(i)
        return self._closest(self._data, i, px, py, pz)

    def segment_distance(
        self, i: int, ax: float, ay: float, az: float, bx: float, by: float, bz: float
    ) -> float:
        """d(Ls(a, b), O_i)."""
        self._check_index(i)
        return self._segment_distance(self._data, i, ax, ay, az, bx, by, bz)

    def observe_many(self, points: ArrayLike) -> dict[str, NDArray[np.generic]]:
        """:meth:`observe` at every row of an (N, 3) array, in one compiled call.

        Returns arrays keyed ``k``, ``d``, ``cx``, ``cy``, ``cz``, ``count``, ``seg_d``.
        """
        pts = points_array(points, 3)
        out = observe_many_arrays(pts.shape[0], 3)
        _k.scene_observe_many(
            self._data,
            pts,
            out["k"],
            out["d"],
            out["cx"],
            out["cy"],
            out["cz"],
            out["count"],
            out["seg_d"],
        )
        return out

    def ray_cast(
        self,
        px: float,
        py: float,
        pz: float,
        directions: ArrayLike,
        max_range: float,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """Range along each direction from p to the first point of ∂O_W ∪ ∂W.

        ``directions`` is (N, 3), normalised inside the kernel (ranges are Euclidean
        distances); the result is +inf where nothing lies within ``max_range`` and 0
        along every ray when p is inside an obstacle or outside int W.  Shapes farther
        than max_range are culled, and each ray skips the shapes whose bounding sphere
        it misses.  One compiled call; ``out`` (a float64 (N,) array) is filled and
        returned if given.  Zero or non-finite directions raise ValueError.
        """
        d = _directions(directions)
        r = _max_range(max_range)
        res = _out(out, d.shape[0])
        bad = _k.scene_ray_cast(self._data, float(px), float(py), float(pz), d, r, res)
        if bad:
            raise ValueError(f"{bad} direction(s) are zero or not finite")
        return res

    def ray_cast_grid(
        self,
        px: float,
        py: float,
        pz: float,
        directions: NDArray[np.float64],
        azimuth_min: float,
        azimuth_step: float,
        n_azimuth: int,
        elevations: NDArray[np.float64],
        max_range: float,
        out: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """:meth:`ray_cast` for a spherical grid of unit directions (a 3D LiDAR scan).

        ``directions[i * n_azimuth + j]`` must be the unit vector at elevation
        ``elevations[i]`` (radians, ascending) and azimuth
        ``azimuth_min + j * azimuth_step``, both read-only float64 arrays (as
        :class:`~hybridnav.sensors.lidar3d.Lidar3D` caches them).  Each shape visits
        only the beams inside the angular window of its bounding sphere, so a
        64 × 360 scan costs a fraction of the general cast.  Same results as
        :meth:`ray_cast` on the same directions.
        """
        n_az = int(n_azimuth)
        el = np.asarray(elevations, dtype=np.float64)
        if directions.dtype != np.float64 or directions.shape != (el.shape[0] * n_az, 3):
            raise ValueError(
                f"directions must be a float64 ({el.shape[0] * n_az}, 3) array, got "
                f"{directions.dtype} {directions.shape}"
            )
        if not float(azimuth_step) > 0.0:
            raise ValueError(f"azimuth_step must be > 0, got {azimuth_step!r}")
        if el.ndim != 1 or np.any(np.diff(el) < 0.0):
            raise ValueError("elevations must be a 1-D ascending array")
        d = directions
        if d.flags.writeable or not d.flags.c_contiguous:
            d = np.array(d, order="C")
            d.setflags(write=False)
        if el.flags.writeable or not el.flags.c_contiguous:
            el = np.array(el, order="C")
            el.setflags(write=False)
        r = _max_range(max_range)
        res = _out(out, d.shape[0])
        _k.scene_ray_cast_grid(
            self._data,
            float(px),
            float(py),
            float(pz),
            d,
            float(azimuth_min),
            float(azimuth_step),
            n_az,
            el,
            r,
            res,
        )
        return res
