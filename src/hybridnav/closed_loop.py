"""The closed loop of a plant, a hybrid controller and a perception, as a hybrid system."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from hybridnav.perception.base import Perception
from hybridnav.robots import SingleIntegrator

Vec = NDArray[np.float64]


class Controller(Protocol):
    """A thesis controller: flow map u, flow and jump sets, jump map, over observations.

    ``obs`` is whatever the paired perception returns (an :class:`Observation` in 2D).
    """

    def flow(self, x: Vec, q: Any, obs: Any) -> tuple[float, ...]: ...
    def in_flow_set(self, x: Vec, q: Any, obs: Any) -> bool: ...
    def in_jump_set(self, x: Vec, q: Any, obs: Any) -> bool: ...
    def jump(self, x: Vec, q: Any, obs: Any) -> Any: ...
    def mode(self, q: Any) -> int: ...


class ClosedLoop:
    """ẋ = plant(u(x, q)) with u, C and D from the controller and x observed by perception.

    The last observation is cached: the solver asks for the flow map, the jump set and the
    flow set at the same x, and each of them would otherwise query the perception again.
    """

    def __init__(
        self, controller: Controller, perception: Perception, plant: SingleIntegrator
    ) -> None:
        self.controller = controller
        self.perception = perception
        self.plant = plant
        self._key: tuple[float, ...] | None = None
        self._obs: Any = None

    def observe(self, x: Vec) -> Any:
        """The perception's observation at x (cached for the last x)."""
        key = tuple(x.tolist())
        if key != self._key or self._obs is None:
            self._obs = self.perception.observe(x)
            self._key = key
        return self._obs

    def flow_map(self, x: Vec, q: Any) -> Vec:
        return self.plant.velocity(self.controller.flow(x, q, self.observe(x)))

    def control(self, x: Vec, q: Any) -> Vec:
        """u at a tick of the sampled-data model (saturated by the plant's speed bound)."""
        return self.plant.velocity(self.controller.flow(x, q, self.observe(x)))

    def plant_rhs(self, x: Vec, u: Vec) -> Vec:
        """ẋ = u for the single integrator (3.3)."""
        return u

    def in_flow_set(self, x: Vec, q: Any) -> bool:
        return self.controller.in_flow_set(x, q, self.observe(x))

    def in_jump_set(self, x: Vec, q: Any) -> bool:
        return self.controller.in_jump_set(x, q, self.observe(x))

    def jump_map(self, x: Vec, q: Any) -> Any:
        return self.controller.jump(x, q, self.observe(x))

    def mode(self, q: Any) -> int:
        return self.controller.mode(q)
