"""The closed loop of a plant, a hybrid controller and a perception, as a hybrid system.

:class:`ClosedLoop` is the single integrator ẋ = u (3.3): the state is x.  The unicycle
(4.43) is the same loop with the pose (x1, x2, θ) as state (:class:`UnicycleClosedLoop`):
the controller's sets and jump map are decided at the position x = pose[:2] and only the
input and the plant's right-hand side differ.  Both ask the perception once per state:
the solver asks for the flow map, the jump set and the flow set at the same state, and
each would otherwise query the perception again.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.base import HybridController
from hybridnav.control.unicycle import UnicycleController, observe_at
from hybridnav.perception.base import Perception
from hybridnav.robots import Unicycle

Vec = NDArray[np.float64]


class ClosedLoop:
    """ẋ = plant(u(x, q)) with u, C and D from the controller and x observed by perception."""

    def __init__(
        self,
        controller: HybridController[Any, Any],
        perception: Perception,
        plant: Any,
    ) -> None:
        self.controller = controller
        self.perception = perception
        self.plant = plant
        """A :class:`~hybridnav.robots.SingleIntegrator` (a
        :class:`~hybridnav.robots.Unicycle` in :class:`UnicycleClosedLoop`)."""
        self._hybrid: HybridController[Any, Any] = controller
        """The controller whose sets and jump map the loop uses."""
        self._key: tuple[float, ...] | None = None
        self._obs: Any = None

    def new_scan(self) -> None:
        """Forget the cached observation: the next one is a new measurement even at the
        same state (the sampled-data model calls this at each tick, so a robot standing
        still scans again, with new noise, as a real one does)."""
        self._obs = None

    def position(self, s: Vec) -> Vec:
        """The robot's centre x of a state."""
        return s

    def _measure(self, s: Vec) -> Any:
        return self.perception.observe(s)

    def observe(self, s: Vec) -> Any:
        """The perception's observation at the state (cached for the last state)."""
        key = tuple(s.tolist())
        if key != self._key or self._obs is None:
            self._obs = self._measure(s)
            self._key = key
        return self._obs

    def control(self, s: Vec, q: Any) -> Vec:
        """The plant's input at a tick of the sampled-data model: u, saturated by the
        plant's speed bound."""
        return self.plant.velocity(self.controller.flow(s, q, self.observe(s)))

    def plant_rhs(self, s: Vec, u: Vec) -> Vec:
        """ẋ = u for the single integrator (3.3)."""
        return u

    def flow_map(self, s: Vec, q: Any) -> Vec:
        """The closed loop's flow: the plant under the controller's input."""
        return self.plant_rhs(s, self.control(s, q))

    def in_flow_set(self, s: Vec, q: Any) -> bool:
        return bool(self._hybrid.in_flow_set(self.position(s), q, self.observe(s)))

    def in_jump_set(self, s: Vec, q: Any) -> bool:
        return bool(self._hybrid.in_jump_set(self.position(s), q, self.observe(s)))

    def jump_map(self, s: Vec, q: Any) -> Any:
        return self._hybrid.jump(self.position(s), q, self.observe(s))

    def mode(self, q: Any) -> int:
        return int(self._hybrid.mode(q))


class UnicycleClosedLoop(ClosedLoop):
    """The closed loop of a unicycle (4.43), a 2D hybrid controller and a perception.

    The state is the pose (x1, x2, θ); the flow map is (4.43) with (ν, ω) from
    :class:`~hybridnav.control.unicycle.UnicycleController` (u_mod and (4.47)–(4.48)),
    saturated by the plant.  A perception whose ``observe`` takes a ``heading`` (the
    simulated LiDAR) is asked with the robot's heading, so the beams turn with it.
    """

    def __init__(
        self, controller: UnicycleController, perception: Perception, plant: Unicycle
    ) -> None:
        super().__init__(controller.controller, perception, plant)
        self.unicycle = controller
        """The velocity mapping (4.47)–(4.48) around the 2D controller."""

    def position(self, s: Vec) -> Vec:
        return s[:2]

    def _measure(self, s: Vec) -> Any:
        return observe_at(self.perception, s)  # type: ignore[arg-type]

    def control(self, s: Vec, q: Any) -> Vec:
        """(ν, ω) at a tick (saturated by the plant)."""
        return self.plant.saturate(self.unicycle.command(s, q, self.observe(s)))

    def plant_rhs(self, s: Vec, u: Vec) -> Vec:
        """(4.43) for held inputs u = (ν, ω)."""
        return self.plant.rhs(s, u)
