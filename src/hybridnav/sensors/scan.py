"""Range scans shaped like ``sensor_msgs/LaserScan``, so a real driver's data drops in."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True, eq=False)
class LaserScan:
    """One 2D range scan: beam i has bearing angle_min + i·angle_increment (robot frame).

    ``ranges`` follows REP 117: a finite value in [range_min, range_max] is a return;
    ``+inf`` means nothing was detected within range_max; ``NaN`` is a dropped or
    erroneous beam.  The thesis's rg(x, θ) (3.33) is ``min(Rs, range)`` with Rs =
    range_max.  The array is stored read-only.
    """

    angle_min: float
    angle_increment: float
    ranges: NDArray[np.float64]
    range_max: float
    range_min: float = 0.0

    def __init__(
        self,
        angle_min: float,
        angle_increment: float,
        ranges: ArrayLike,
        range_max: float,
        range_min: float = 0.0,
    ) -> None:
        arr = np.array(ranges, dtype=np.float64).reshape(-1)
        arr.setflags(write=False)
        if not (math.isfinite(angle_min) and math.isfinite(angle_increment)):
            raise ValueError("angle_min and angle_increment must be finite")
        if angle_increment <= 0.0:
            raise ValueError(f"angle_increment must be > 0, got {angle_increment!r}")
        if not (range_max > 0.0 and math.isfinite(range_max)):
            raise ValueError(f"range_max must be a finite number > 0, got {range_max!r}")
        if not 0.0 <= range_min < range_max:
            raise ValueError(f"range_min must lie in [0, range_max), got {range_min!r}")
        object.__setattr__(self, "angle_min", float(angle_min))
        object.__setattr__(self, "angle_increment", float(angle_increment))
        object.__setattr__(self, "ranges", arr)
        object.__setattr__(self, "range_max", float(range_max))
        object.__setattr__(self, "range_min", float(range_min))

    def __len__(self) -> int:
        return int(self.ranges.shape[0])

    @property
    def angle_max(self) -> float:
        """Bearing of the last beam."""
        return self.angle_min + (len(self) - 1) * self.angle_increment

    @property
    def angles(self) -> NDArray[np.float64]:
        """Bearing of every beam (robot frame)."""
        steps = np.arange(len(self), dtype=np.float64)
        return np.asarray(self.angle_min + self.angle_increment * steps, dtype=np.float64)

    @property
    def valid(self) -> NDArray[np.bool_]:
        """Beams with a return: finite and within [range_min, range_max]."""
        r = self.ranges
        with np.errstate(invalid="ignore"):
            return np.isfinite(r) & (r >= self.range_min) & (r <= self.range_max)

    def points(self, x: ArrayLike, heading: float = 0.0) -> NDArray[np.float64]:
        """λ(x, θ) = x + rg(x, θ)(cos θ, sin θ) (3.34) in the world frame; NaN rows where
        the beam has no return."""
        p = np.asarray(x, dtype=float)
        th = self.angles + heading
        r = np.where(self.valid, self.ranges, np.nan)
        return np.stack([p[0] + r * np.cos(th), p[1] + r * np.sin(th)], axis=1)
