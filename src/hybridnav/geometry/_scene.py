"""What the packed 2D and 3D scenes share: validated shapes and their packed array.

:class:`~hybridnav.geometry.scene2d.Scene2D` and
:class:`~hybridnav.geometry.scene3d.Scene3D` differ in their shapes and in their
compiled queries; both hold the obstacles O_1..O_b (indexed 0..b−1 in the order given),
an optional bounded workspace W, and the one read-only float64 array the kernels read
(:func:`hybridnav._numba.pack_scene`).  The queries read ``self._data`` (a slot).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from hybridnav._numba import pack_scene

__all__ = ["PackedScene", "observe_many_arrays", "points_array"]

ShapeT = TypeVar("ShapeT")
WorkspaceT = TypeVar("WorkspaceT")


def _one_of(types: tuple[type, ...]) -> str:
    """'A, B, C or D' from the class names."""
    names = [t.__name__ for t in types]
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def points_array(points: object, dimension: int, what: str = "points") -> NDArray[np.float64]:
    """``points`` as a C-contiguous float64 (N, dimension) array (ValueError otherwise)."""
    pts = np.array(points, dtype=np.float64, order="C")
    if pts.ndim != 2 or pts.shape[1] != dimension:
        raise ValueError(f"{what} must have shape (N, {dimension}), got {pts.shape}")
    return pts


def observe_many_arrays(n: int, dimension: int) -> dict[str, NDArray[np.generic]]:
    """The output arrays of ``observe_many`` for n points: ``k``, ``d``, the closest
    point's coordinates (``cx``, ``cy``[, ``cz``]), ``count`` and ``seg_d``."""
    out: dict[str, NDArray[np.generic]] = {"k": np.empty(n, dtype=np.int64), "d": np.empty(n)}
    for c in ("cx", "cy", "cz")[:dimension]:
        out[c] = np.empty(n)
    out["count"] = np.empty(n, dtype=np.int64)
    out["seg_d"] = np.empty(n)
    return out


class PackedScene(Generic[ShapeT, WorkspaceT]):
    """The obstacles and workspace of a scene, checked and packed once.

    A subclass names its obstacle types (``_OBSTACLE_TYPES``), its workspace type
    (``_WORKSPACE_TYPE``) and the origin the packed d(0, O_i) are taken from
    (``_ORIGIN``: the target), and declares ``__slots__ = ()``.
    """

    __slots__ = ("_data", "_obstacles", "_workspace")

    _OBSTACLE_TYPES: ClassVar[tuple[type, ...]]
    _WORKSPACE_TYPE: ClassVar[type]
    _ORIGIN: ClassVar[tuple[float, ...]]

    _data: NDArray[np.float64]
    _obstacles: tuple[ShapeT, ...]
    _workspace: WorkspaceT | None

    def __init__(self, obstacles: Sequence[ShapeT], workspace: WorkspaceT | None = None) -> None:
        obs = tuple(obstacles)
        for i, o in enumerate(obs):
            if not isinstance(o, self._OBSTACLE_TYPES):
                raise ValueError(
                    f"obstacle {i} must be a {_one_of(self._OBSTACLE_TYPES)}, got {type(o)}"
                )
        if workspace is not None and not isinstance(workspace, self._WORKSPACE_TYPE):
            raise ValueError(
                f"workspace must be a {self._WORKSPACE_TYPE.__name__} or None, "
                f"got {type(workspace)}"
            )
        self._obstacles = obs
        self._workspace = workspace
        self._data = pack_scene(obs, workspace, self._ORIGIN)

    @property
    def obstacles(self) -> tuple[ShapeT, ...]:
        """The obstacle shapes, in index order."""
        return self._obstacles

    @property
    def workspace(self) -> WorkspaceT | None:
        """The bounded workspace W, or None for an unbounded world."""
        return self._workspace

    @property
    def n_obstacles(self) -> int:
        """The number b of obstacles (O_0 not counted)."""
        return len(self._obstacles)

    def _check_index(self, i: int) -> None:
        if not 0 <= i < len(self._obstacles):
            raise IndexError(f"obstacle index {i} out of range 0..{len(self._obstacles) - 1}")

    def __repr__(self) -> str:
        ws = "" if self._workspace is None else f", workspace={self._workspace!r}"
        return f"{type(self).__name__}({len(self._obstacles)} obstacles{ws})"
