"""The closed loop of a plant, a hybrid controller and a perception, as a hybrid system."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.unicycle import observe_at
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

    def new_scan(self) -> None:
        """Forget the cached observation: the next one is a new measurement even at the
        same x (the sampled-data model calls this at each tick, so a robot standing
        still scans again, with new noise, as a real one does)."""
        self._obs = None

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


class UnicycleClosedLoop:
    """The closed loop of a unicycle (4.43), a 2D hybrid controller and a perception.

    The state is the pose (x1, x2, θ).  The controller's sets and jump map are evaluated at
    the position x = pose[:2]; the flow map is (4.43) with (ν, ω) from
    :class:`~hybridnav.control.unicycle.UnicycleController` (u_mod and (4.47)–(4.48)),
    saturated by the plant.  A perception whose ``observe`` takes a ``heading`` (the
    simulated LiDAR) is asked with the robot's heading, so the beams turn with it.
    """

    def __init__(self, controller: Any, perception: Perception, plant: Any) -> None:
        self.controller = controller
        """A :class:`~hybridnav.control.unicycle.UnicycleController`."""
        self.perception = perception
        self.plant = plant
        """A :class:`~hybridnav.robots.Unicycle`."""
        self._inner = controller.controller
        self._key: tuple[float, ...] | None = None
        self._obs: Any = None

    def new_scan(self) -> None:
        """Forget the cached observation (see :meth:`ClosedLoop.new_scan`)."""
        self._obs = None

    def observe(self, pose: Vec) -> Any:
        """The perception's observation at pose[:2] (cached for the last pose)."""
        key = tuple(pose.tolist())
        if key != self._key or self._obs is None:
            self._obs = observe_at(self.perception, pose)  # type: ignore[arg-type]
            self._key = key
        return self._obs

    def control(self, pose: Vec, q: Any) -> Vec:
        """(ν, ω) at a tick (saturated by the plant)."""
        return self.plant.saturate(self.controller.command(pose, q, self.observe(pose)))

    def flow_map(self, pose: Vec, q: Any) -> Vec:
        """(ẋ1, ẋ2, θ̇) of (4.43) under the controller's (ν, ω)."""
        return self.plant.rhs(pose, self.control(pose, q))

    def plant_rhs(self, pose: Vec, u: Vec) -> Vec:
        """(4.43) for held inputs u = (ν, ω)."""
        return self.plant.rhs(pose, u)

    def in_flow_set(self, pose: Vec, q: Any) -> bool:
        return bool(self._inner.in_flow_set(pose[:2], q, self.observe(pose)))

    def in_jump_set(self, pose: Vec, q: Any) -> bool:
        return bool(self._inner.in_jump_set(pose[:2], q, self.observe(pose)))

    def jump_map(self, pose: Vec, q: Any) -> Any:
        return self._inner.jump(pose[:2], q, self.observe(pose))

    def mode(self, q: Any) -> int:
        return int(self._inner.mode(q))
