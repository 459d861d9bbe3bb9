"""MapPerception: the controller's questions answered from exact geometry (chapters 3–4)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hybridnav.perception.base import Observation

if TYPE_CHECKING:
    from hybridnav.world import World


class MapPerception:
    """Answers :class:`Observation` queries from a known map (the world's exact shapes)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._observe = world.scene.observe

    def observe(self, x: NDArray[np.float64]) -> Observation:
        """d(x, O_W), Π(x, O_k), its multiplicity and d(Ls(x, 0), O_k), in one query."""
        k, d, cx, cy, count, seg_d = self._observe(float(x[0]), float(x[1]))
        return Observation(d, k, cx, cy, count, seg_d)
