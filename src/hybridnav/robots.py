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


@dataclass(frozen=True)
class Unicycle:
    """The nonholonomic model (4.43): ẋ1 = ν cos θ, ẋ2 = ν sin θ, θ̇ = ω, with the inputs
    saturated to 0 ≤ ν ≤ max_speed and |ω| ≤ max_turn_rate (Turtlebot3 Burger defaults,
    §4.7.1).  The state is the pose (x1, x2, θ)."""

    max_speed: float = 0.15
    max_turn_rate: float = 2.84

    def __post_init__(self) -> None:
        for key in ("max_speed", "max_turn_rate"):
            v = getattr(self, key)
            if not (isinstance(v, int | float) and v > 0.0 and math.isfinite(v)):
                raise ValueError(f"{key} must be a finite number > 0, got {v!r}")

    def saturate(self, u: tuple[float, ...]) -> NDArray[np.float64]:
        """The inputs (ν, ω) the robot actually applies: ν ∈ [0, max_speed] (it does not
        reverse), ω ∈ [−max_turn_rate, max_turn_rate]."""
        nu = min(max(float(u[0]), 0.0), self.max_speed)
        w = min(max(float(u[1]), -self.max_turn_rate), self.max_turn_rate)
        return np.array((nu, w), dtype=float)

    def rhs(self, pose: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
        """(4.43) at the pose for the (saturated) inputs u = (ν, ω)."""
        th = float(pose[2])
        nu = float(u[0])
        return np.array((nu * math.cos(th), nu * math.sin(th), float(u[1])), dtype=float)
