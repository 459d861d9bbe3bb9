"""MapPerception3D: the chapter-5 controller's questions answered from exact 3D geometry."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hybridnav.perception.base import Observation3D

if TYPE_CHECKING:
    from hybridnav.world import World

_INF = float("inf")
_new = tuple.__new__  # builds the NamedTuple without its keyword-parsing __new__ (hot path)


class MapPerception3D:
    """Answers :class:`Observation3D` queries from a known 3D map (the world's shapes).

    One :meth:`Scene3D.observe` call (nearest obstacle, its distance, closest point and
    multiplicity, d(Ls(x, 0), O_k)) and one :meth:`Scene3D.workspace_distance` call
    (d(x, O_0); skipped for an unbounded workspace).
    """

    def __init__(self, world: World) -> None:
        if world.dimension != 3:
            raise ValueError(f"MapPerception3D needs a 3D world, got {world.dimension}D")
        self.world = world
        scene = world.scene
        self._observe = scene.observe
        self._workspace_distance = scene.workspace_distance
        self._bounded = world.workspace is not None

    def observe(self, x: NDArray[np.float64]) -> Observation3D:
        """d(x, O_W), Π(x, O_k), its multiplicity, d(Ls(x, 0), O_k) and d(x, O_0)."""
        x1, x2, x3 = x.tolist()
        k, d, cx, cy, cz, count, seg_d = self._observe(x1, x2, x3)
        d0 = self._workspace_distance(x1, x2, x3) if self._bounded else _INF
        return _new(Observation3D, (d, k, cx, cy, cz, count, seg_d, d0))
