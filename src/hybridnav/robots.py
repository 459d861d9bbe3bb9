"""Plants: the robot models the controllers drive."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class SingleIntegrator:
    """ẋ = u (3.3), with an optional bound ‖u‖ ≤ max_speed (saturation keeps direction)."""

    max_speed: float | None = None

    def __post_init__(self) -> None:
        if self.max_speed is not None and not (
            self.max_speed > 0.0 and math.isfinite(self.max_speed)
        ):
            raise ValueError(f"max_speed must be a finite number > 0, got {self.max_speed!r}")

    def velocity(self, u: tuple[float, ...]) -> NDArray[np.float64]:
        """The velocity the robot actually takes for the input u (2D or 3D)."""
        v = np.array(u, dtype=float)
        if self.max_speed is not None:
            n = math.sqrt(float(v @ v))
            if n > self.max_speed:
                v *= self.max_speed / n
        return v
