"""The chapter-4 map perception: the controller's questions answered on O^M_W = M(O_W, α).

Chapter 4 moves around the *modified* obstacles (4.4), and the workspace's complement O_0
is an obstacle like any other (the robot follows walls too, I = {0, 1, ..., b}).  So the
observation is about the nearest connected modified obstacle O^M_k, O^M_0 included:
d(x, O^M_k), Π(x, O^M_k), its multiplicity and d(Ls(x, 0), O^M_k).  The index k counts
the modified obstacles of :attr:`ReshapedWorld.obstacles` (0-based); O^M_0 has index
``len(obstacles)``.  Collision is never judged here: the runner checks the true world.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hybridnav.geometry.reshaping import ReshapedWorld
from hybridnav.perception.base import Observation


class ReshapedMapPerception:
    """Answers :class:`Observation` queries from the modified map O^M_W (chapter 4)."""

    def __init__(self, reshaped: ReshapedWorld) -> None:
        self.reshaped = reshaped
        scene = reshaped.scene
        self._observe = scene.observe
        self._ws = reshaped.workspace
        self._ws_distance = scene.workspace_distance
        self._wall_index = len(reshaped.obstacles)

    @property
    def wall_index(self) -> int:
        """The index k that stands for O^M_0, the modified workspace complement."""
        return self._wall_index

    def observe(self, x: NDArray[np.float64]) -> Observation:
        """The nearest modified obstacle (O^M_0 included) at x, in one observation."""
        x1 = float(x[0])
        x2 = float(x[1])
        k, d, cx, cy, count, seg_d = self._observe(x1, x2)
        ws = self._ws
        if ws is not None:
            dw = self._ws_distance(x1, x2)
            if dw < d:
                c, n = ws.closest_point((x1, x2))
                return Observation(
                    dw,
                    self._wall_index,
                    float(c[0]),
                    float(c[1]),
                    n,
                    ws.segment_distance((x1, x2), (0.0, 0.0)),
                )
        return Observation(d, k, cx, cy, count, seg_d)
