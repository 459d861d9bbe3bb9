"""Every obstacle's distance and closest point at x: what the SPEC §4 baselines ask.

The chapter-3 :class:`~hybridnav.perception.Observation` answers for the nearest obstacle
only.  A potential field sums a repulsion over every obstacle within its influence
distance, and the separating-hyperplane planner intersects one half-plane per sensed
obstacle, so both need the distance d(x, O_i) and the closest point Π(x, O_i) of each
obstacle: an :class:`ObstacleObservation`.

- :class:`MapObstacles` answers from the exact map: one entry per obstacle O_1..O_b, and
  O_0 (the complement of a bounded workspace) last.
- :class:`ScanObstacles` answers from one range scan: the scan is cut into its angular
  segments as in §3.5 (3.39) — consecutive returns whose points are at most
  ``segment_gap`` apart are one obstacle — and each segment gives one entry, its nearest
  return: d_i = min rg over the segment (3.35) and Π_i = λ(x, θ_i*) (3.36)–(3.37).  The
  workspace boundary is seen like any obstacle.  :class:`SimulatedScanObstacles` scans the
  true world at x and answers from that scan alone.

Coordinates are in the target frame (the target is the origin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hybridnav.perception.scan2d import ScanPerception, ScanSegmentation
from hybridnav.sensors.scan import LaserScan

if TYPE_CHECKING:
    from hybridnav.world import World

__all__ = [
    "MapObstacles",
    "ObstacleObservation",
    "ScanObstacles",
]


class ObstacleObservation(NamedTuple):
    """Every obstacle's distance and closest point at x (one entry per obstacle)."""

    d: NDArray[np.float64]
    """d(x, O_i) for each obstacle (map: then d(x, O_0) if the workspace is bounded)."""
    px: NDArray[np.float64]
    """First coordinates of Π(x, O_i)."""
    py: NDArray[np.float64]
    """Second coordinates of Π(x, O_i)."""
    sensing_range: float = math.inf
    """How far the perception sees (a scan's Rs; inf for the map): an obstacle farther
    than this is not in the observation."""


class MapObstacles:
    """A perception from the exact map: :class:`ObstacleObservation` at x (2D)."""

    def __init__(self, world: World) -> None:
        if world.dimension != 2:
            raise ValueError("MapObstacles is for 2D worlds")
        self.world = world
        self._scene = world.scene
        self._n = int(self._scene.n_obstacles)
        self._ws = world.workspace

    @property
    def size(self) -> int:
        """Entries per observation: the obstacles, plus O_0 for a bounded workspace."""
        return self._n + (1 if self._ws is not None else 0)

    def observe(self, x: NDArray[np.float64]) -> ObstacleObservation:
        """Distances and closest points of every obstacle (and O_0) at x."""
        x1 = float(x[0])
        x2 = float(x[1])
        m = self.size
        d = np.empty(m)
        px = np.empty(m)
        py = np.empty(m)
        if self._n:
            d[: self._n] = self._scene.distances(x1, x2)
            closest = self._scene.closest
            for i in range(self._n):
                cx, cy, _ = closest(i, x1, x2)
                px[i] = cx
                py[i] = cy
        if self._ws is not None:
            d[-1] = self._ws.distance((x1, x2))
            c, _ = self._ws.closest_point((x1, x2))
            px[-1] = c[0]
            py[-1] = c[1]
        return ObstacleObservation(d, px, py)


_EMPTY = np.empty(0)
_EMPTY.setflags(write=False)


@dataclass(frozen=True)
class ScanObstacles:
    """:class:`ObstacleObservation` from one scan: one entry per scan segment.

    ``segment_gap``: consecutive returns farther apart than this start a new segment
    (3.39), with the conventions of :meth:`ScanPerception.segment` (a beam without a
    return splits, a dropped beam does not, the seam of a 360° scan joins).  The
    baselines use 2·ra: the robot cannot pass between two obstacles closer than its
    diameter, so treating them as one loses nothing, and a grazing view that splits one
    obstacle only adds entries (more half-planes or repulsions, never fewer).
    ``smoothing_beams``: as in :class:`ScanPerception` (an odd number of beams averaged
    into each range, against range noise).
    """

    segment_gap: float
    smoothing_beams: int = 1
    _scan: ScanPerception = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        gap = float(self.segment_gap)
        if not (gap > 0.0 and math.isfinite(gap)):
            raise ValueError(f"segment_gap must be a finite number > 0, got {self.segment_gap!r}")
        # ScanPerception cuts the scan; with segment_gap given, its r, rs and γ play no
        # part (they only set the default gap), so any admissible values do
        scan = ScanPerception(
            0.0, gap, gap, segment_gap=gap, smoothing_beams=self.smoothing_beams
        )
        object.__setattr__(self, "_scan", scan)

    def observe_scan(
        self, scan: LaserScan, x: NDArray[np.float64], heading: float = 0.0
    ) -> ObstacleObservation:
        """The nearest return of each segment of ``scan`` taken at x (target frame)."""
        seg = self._scan.segment(scan, x, heading)
        if seg.n_segments == 0:
            return ObstacleObservation(_EMPTY, _EMPTY, _EMPTY, scan.range_max)
        ranges = self._scan.smoothed(scan)
        labels = seg.labels
        idx = np.flatnonzero(labels >= 0)
        # per segment, the beam of least (smoothed) range: sort by (label, range)
        order = idx[np.lexsort((ranges[idx], labels[idx]))]
        first = np.ones(order.shape[0], dtype=bool)
        first[1:] = labels[order[1:]] != labels[order[:-1]]
        best = order[first]
        d = np.asarray(ranges[best], dtype=np.float64)
        theta = scan.angles[best] + heading
        px = float(x[0]) + d * np.cos(theta)
        py = float(x[1]) + d * np.sin(theta)
        return ObstacleObservation(d, px, py, scan.range_max)

    def segment(self, scan: LaserScan, x: ArrayLike, heading: float = 0.0) -> ScanSegmentation:
        """The scan's segments (3.39), as :meth:`ScanPerception.segment` cuts them."""
        return self._scan.segment(scan, x, heading)
