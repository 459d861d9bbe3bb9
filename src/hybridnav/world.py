"""The world: a workspace and its obstacles, with the thesis's feasibility quantities.

One class for 2D and 3D: the dimension follows from the shapes (2D: polygon, disk,
ellipse, box; 3D: sphere, 3D box, ellipsoid, polytope), and the packed scene and the
shape distances are picked by it.  Coordinates are those the controller uses: the
target is the origin (a scenario with a user-facing target p* translates the world by
−p* before building one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from hybridnav.geometry import (
    Box,
    Disk,
    Ellipse,
    Polygon,
    Scene2D,
    Workspace,
    shape_distance,
    workspace_distance_to,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

Obstacle2D = Polygon | Disk | Ellipse | Box


def _dimension_of(shape: Any) -> int:
    return 2 if isinstance(shape, Polygon | Disk | Ellipse | Box | Workspace) else 3


@dataclass(frozen=True)
class World:
    """Workspace W and obstacles O_1..O_b.  O_0 is the complement of a bounded W.

    ``dimension`` is 2 or 3, from the shapes (an empty unbounded world is 2D unless
    ``dimension=3`` is given).
    """

    obstacles: tuple[Any, ...]
    workspace: Any = None
    dimension: int = 0

    def __post_init__(self) -> None:
        obs = tuple(self.obstacles)
        object.__setattr__(self, "obstacles", obs)
        dims = {_dimension_of(o) for o in obs}
        if self.workspace is not None:
            dims.add(_dimension_of(self.workspace))
        if self.dimension:
            dims.add(self.dimension)
        if len(dims) > 1:
            raise ValueError("a world cannot mix 2D and 3D shapes")
        object.__setattr__(self, "dimension", dims.pop() if dims else 2)

    @cached_property
    def scene(self) -> Any:
        """The packed, fast-query form of this world (Scene2D or Scene3D)."""
        if self.dimension == 2:
            return Scene2D(self.obstacles, self.workspace)
        from hybridnav.geometry import Scene3D

        return Scene3D(self.obstacles, self.workspace)

    def _shape_distance(self, a: Any, b: Any) -> float:
        if self.dimension == 2:
            return shape_distance(a, b)
        from hybridnav.geometry import shape_distance_3d

        return float(shape_distance_3d(a, b))

    def _workspace_distance_to(self, o: Any) -> float:
        if self.dimension == 2:
            return workspace_distance_to(self.workspace, o)
        from hybridnav.geometry import workspace_distance_to_3d

        return float(workspace_distance_to_3d(self.workspace, o))

    def translated(self, v: ArrayLike) -> World:
        """This world moved by the vector v."""
        vv = np.asarray(v, dtype=float)
        ws = self.workspace.translated(vv) if self.workspace is not None else None
        return World(tuple(o.translated(vv) for o in self.obstacles), ws, self.dimension)

    def clearance(self, x: ArrayLike) -> float:
        """d(x, O_W ∪ O_0) on the true geometry."""
        p = np.asarray(x, dtype=float)
        return float(self.scene.clearance(*(float(v) for v in p)))

    # -- feasibility quantities ---------------------------------------------------------

    @cached_property
    def separations(self) -> np.ndarray:
        """Matrix of pairwise distances d(O_i, O_j) (obstacles only; inf on the diagonal)."""
        b = len(self.obstacles)
        out = np.full((b, b), np.inf)
        for i in range(b):
            for j in range(i + 1, b):
                out[i, j] = out[j, i] = self._shape_distance(self.obstacles[i], self.obstacles[j])
        return out

    @cached_property
    def workspace_separations(self) -> np.ndarray:
        """d(O_0, O_i) for each obstacle (inf without a bounded workspace)."""
        if self.workspace is None:
            return np.full(len(self.obstacles), np.inf)
        return np.array([self._workspace_distance_to(o) for o in self.obstacles])

    @property
    def r_bar(self) -> float:
        """r̄ = min_{i≠j} d(O_i, O_j), O_0 included when W is bounded (Assumption 3.1)."""
        vals = [math.inf]
        if len(self.obstacles) > 1:
            vals.append(float(self.separations.min()))
        if len(self.obstacles) > 0:
            vals.append(float(self.workspace_separations.min()))
        return min(vals)

    def closest_pair(self) -> tuple[int, int, float]:
        """The two closest obstacles (−1 stands for O_0) and their distance."""
        best = (-1, -1, math.inf)
        b = len(self.obstacles)
        for i in range(b):
            if self.workspace_separations[i] < best[2]:
                best = (-1, i, float(self.workspace_separations[i]))
            for j in range(i + 1, b):
                if self.separations[i, j] < best[2]:
                    best = (i, j, float(self.separations[i, j]))
        return best

    @property
    def target_distance(self) -> float:
        """d(0, O_W) over the obstacles (inf if none)."""
        return float(self.scene.observe(*([0.0] * self.dimension))[1])

    @property
    def target_clearance(self) -> float:
        """d(0, O_W ∪ O_0): how far the target is from everything unsafe."""
        return self.clearance((0.0,) * self.dimension)

    def rs_bar(self, r: float) -> float:
        """r̄s = min(r̄/2 − r, d(0, O_W) − r), (3.1); O_0 counts in both terms."""
        return min(self.r_bar / 2.0 - r, self.target_clearance - r)

    def bounds(self, margin: float = 0.0) -> tuple[float, ...]:
        """A box (min..., max...) holding the workspace (if bounded) or every obstacle and
        the target."""
        n = self.dimension
        if self.workspace is not None:
            b = tuple(self.workspace.bounds)
        else:
            bs = [tuple(o.bounds) for o in self.obstacles] + [(0.0,) * (2 * n)]
            b = tuple(min(v[i] for v in bs) for i in range(n)) + tuple(
                max(v[n + i] for v in bs) for i in range(n)
            )
        return tuple(b[i] - margin for i in range(n)) + tuple(b[n + i] + margin for i in range(n))


def obstacle_label(i: int) -> str:
    """Thesis-style name of obstacle index i (0-based): O_1, O_2, ...; −1 is O_0."""
    return "O_0 (workspace boundary)" if i < 0 else f"O_{i + 1}"


def describe_obstacles(world: World, indices: Sequence[int]) -> str:
    """Comma-separated thesis names of obstacles."""
    return ", ".join(obstacle_label(i) for i in indices)
