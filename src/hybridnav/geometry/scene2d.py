"""Scene2D: every obstacle of a 2D world packed for the per-step hot path.

A controller asks, at each step and at the robot's position p (target frame, the target
is the origin), the questions of the thesis's regions: the nearest obstacle O_k, d(p, O_k),
the projection Π(p, O_k) and whether it is unique, and d(Ls(p, 0), O_k), the distance
from the straight path to the target to that obstacle.  :meth:`Scene2D.observe` answers
all of them in one compiled call on one packed float64 array.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hybridnav.geometry import _kernels2d as _k
from hybridnav.geometry.shapes2d import Box, Disk, Ellipse, Polygon, Shape2D, Workspace

__all__ = ["Scene2D"]


def _entry(fn: Any) -> Callable[..., Any]:
    """The compiled CPython wrapper of a numba kernel with one explicit signature.

    Calling it skips the dispatcher's argument typing (~0.15 µs of a ~0.5 µs call).
    That is safe here because the only array argument is the scene's own float64
    buffer; the scalar arguments are still converted (or refused with TypeError) by
    the wrapper.  Falls back to the dispatcher if numba's internals differ.
    """
    try:
        (sig,) = fn.signatures
        ep = fn.overloads[sig].entry_point
    except (AttributeError, KeyError, TypeError, ValueError):
        return fn
    return ep if callable(ep) else fn


_observe = _entry(_k.scene_observe)
_clearance = _entry(_k.scene_clearance)
_workspace_distance = _entry(_k.scene_workspace_distance)
_closest = _entry(_k.scene_closest)
_segment_distance = _entry(_k.scene_segment_distance)


def _pack(obstacles: Sequence[Shape2D], workspace: Workspace | None) -> NDArray[np.float64]:
    """The scene layout of :mod:`._kernels2d`: header, offsets, then the records."""
    n = len(obstacles)
    recs = [o._rec for o in obstacles]
    if workspace is not None:
        recs.append(workspace._rec)
    head = np.empty(2 + 2 * n)
    head[0] = n
    off = len(head)
    for i, r in enumerate(recs[:n]):
        head[2 + i] = off
        off += len(r)
    head[1] = off if workspace is not None else -1.0
    head[2 + n :] = [o.distance((0.0, 0.0)) for o in obstacles]  # d(0, O_i)
    data = np.concatenate([head, *recs]) if recs else head
    data = np.ascontiguousarray(data, dtype=np.float64)
    data.setflags(write=False)
    return data


class Scene2D:
    """The obstacles O_1..O_b (and optionally a workspace W) of a 2D world.

    Obstacles are indexed 0..b−1 in the order given.  All query methods take plain
    Python floats (anything ``float()`` accepts is converted; None raises TypeError)
    and return Python scalars or tuples (no small arrays, which are slow); they are
    exact (no polygonisation of disks or ellipses).
    """

    __slots__ = ("_data", "_obstacles", "_workspace")

    def __init__(self, obstacles: Sequence[Shape2D], workspace: Workspace | None = None) -> None:
        obs = tuple(obstacles)
        for i, o in enumerate(obs):
            if not isinstance(o, Polygon | Box | Disk | Ellipse):
                raise ValueError(
                    f"obstacle {i} must be a Polygon, Box, Disk or Ellipse, got {type(o)}"
                )
        if workspace is not None and not isinstance(workspace, Workspace):
            raise ValueError(f"workspace must be a Workspace or None, got {type(workspace)}")
        self._obstacles = obs
        self._workspace = workspace
        self._data = _pack(obs, workspace)

    @property
    def obstacles(self) -> tuple[Shape2D, ...]:
        """The obstacle shapes, in index order."""
        return self._obstacles

    @property
    def workspace(self) -> Workspace | None:
        """The bounded workspace W, or None for the unbounded plane."""
        return self._workspace

    @property
    def n_obstacles(self) -> int:
        """The number b of obstacles (O_0 not counted)."""
        return len(self._obstacles)

    def observe(self, px: float, py: float) -> tuple[int, float, float, float, int, float]:
        """(k, d, cx, cy, count, seg_d) at p = (px, py), over the obstacles only (not O_0).

        k is the index of the nearest obstacle (lowest index on exact ties),
        d = d(p, O_k), (cx, cy) = Π(p, O_k), count the number of distinct closest
        points on O_k (1: unique), seg_d = d(Ls(p, 0), O_k) for the segment from p to
        the origin.  Inside O_k: d = 0, Π = p, count = 1, seg_d = 0.  Without
        obstacles: (−1, inf, nan, nan, 0, inf).  One compiled call.
        """
        return _observe(self._data, px, py)

    def clearance(self, px: float, py: float) -> float:
        """min(d(p, O_W), d(p, O_0)): the true clearance, for collision checks."""
        return _clearance(self._data, px, py)

    def workspace_distance(self, px: float, py: float) -> float:
        """d(p, O_0); inf when the scene has no workspace."""
        return _workspace_distance(self._data, px, py)

    def distances(self, px: float, py: float) -> NDArray[np.float64]:
        """The array of d(p, O_i), one entry per obstacle."""
        out = np.empty(self.n_obstacles)
        _k.scene_distances(self._data, px, py, out)
        return out

    def closest(self, i: int, px: float, py: float) -> tuple[float, float, int]:
        """(cx, cy, count): Π(p, O_i) and its number of distinct closest points."""
        self._check_index(i)
        return _closest(self._data, i, px, py)

    def segment_distance(self, i: int, ax: float, ay: float, bx: float, by: float) -> float:
        """d(Ls(a, b), O_i)."""
        self._check_index(i)
        return _segment_distance(self._data, i, ax, ay, bx, by)

    def observe_many(self, points: ArrayLike) -> dict[str, NDArray[np.generic]]:
        """:meth:`observe` at every row of an (N, 2) array, in one compiled call.

        Returns arrays keyed ``k``, ``d``, ``cx``, ``cy``, ``count``, ``seg_d``.
        """
        pts = np.array(points, dtype=np.float64, order="C")
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"points must have shape (N, 2), got {pts.shape}")
        n = pts.shape[0]
        out: dict[str, NDArray[np.generic]] = {
            "k": np.empty(n, dtype=np.int64),
            "d": np.empty(n),
            "cx": np.empty(n),
            "cy": np.empty(n),
            "count": np.empty(n, dtype=np.int64),
            "seg_d": np.empty(n),
        }
        _k.scene_observe_many(
            self._data, pts, out["k"], out["d"], out["cx"], out["cy"], out["count"], out["seg_d"]
        )
        return out

    def _check_index(self, i: int) -> None:
        if not 0 <= i < len(self._obstacles):
            raise IndexError(f"obstacle index {i} out of range 0..{len(self._obstacles) - 1}")

    def __repr__(self) -> str:
        ws = "" if self._workspace is None else f", workspace={self._workspace!r}"
        return f"Scene2D({len(self._obstacles)} obstacles{ws})"
