"""The controller protocol every chapter and baseline implements.

A hybrid controller in the thesis is a hybrid system (the form of HyEQ's ``HybridSystem``):
a state ξ = (x, q) with the robot's position x and a discrete state q (mode indicator m,
plus the chapter's memory: the obstacle k in chapter 3, the hit point h in chapters 4
and 5), a flow map u(ξ), a flow set F, a jump set J and a jump map ξ⁺ = L(ξ).  Every
controller here has those four pieces with one signature, each decided from one
observation ``obs`` of the nearest obstacle (a map or a sensor: the perception object,
never the controller, knows which):

    flow(x, q, obs) -> u          in_flow_set(x, q, obs) -> bool
    jump(x, q, obs) -> q⁺         in_jump_set(x, q, obs) -> bool

plus ``initial_state(x0)``, ``mode(q)``, ``mode_state(m, ...)`` (a state in mode m, for
region maps and tests), ``hit_point(q)``, the names of the regions its sets are built
from (``regions``, ``region(x, obs)``) and one shared :meth:`HybridController.step`, the
control update a robot runs.  Plots, the unicycle mapping and the simulators read a
controller only through this protocol.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

StateT = TypeVar("StateT")
ObsT = TypeVar("ObsT")
ObsT_co = TypeVar("ObsT_co", covariant=True)

Vector = tuple[float, ...]

PointLike = Sequence[float] | NDArray[np.float64]
"""A point: a sequence of floats or a 1D array."""


class LayeredParams(Protocol):
    """The parameters every layered controller has: r, rs, ra = r + rs and the band γ."""

    @property
    def r(self) -> float:
        """The robot's radius r."""
        ...

    @property
    def rs(self) -> float:
        """The safety margin rs."""
        ...

    @property
    def gamma(self) -> float:
        """The width γ of the band N_γ(D_ra(O)) where avoidance happens."""
        ...

    @property
    def ra(self) -> float:
        """ra = r + rs."""
        ...


class Observer(Protocol[ObsT_co]):
    """Anything with ``observe(x) -> obs``: a map or a sensor's perception."""

    def observe(self, x: NDArray[np.float64]) -> ObsT_co: ...


@dataclass(frozen=True)
class UnicycleTracking:
    """What a controller asks of the unicycle mapping (4.44)–(4.48), §4.7.1.

    ``band_speed``: in obstacle avoidance the unicycle tracks κr·v_d(x, m) (4.44) kept
    in the band of width ``band_gamma``; None: it tracks the controller's own u.
    ``progress_epsilon``: in move-to-target, the progress gate keeps ‖x‖ ≤ ‖h‖ − ε
    (Theorem 4.1's hit-point decrease); None: no gate.  ``decisive_turn``: the turn
    rate saturates whenever the heading is off (chapter 4's decision in
    :mod:`hybridnav.control.unicycle`).
    """

    band_speed: float | None = None
    band_gamma: float = 0.0
    progress_epsilon: float | None = None
    decisive_turn: bool = False


class HybridController(ABC, Generic[StateT, ObsT]):
    """A hybrid feedback controller ξ̇ = u(ξ) on F, ξ⁺ = L(ξ) on J (module docstring)."""

    params: Any
    """The controller's parameters, checked when they were made (a frozen dataclass)."""

    dimension: ClassVar[int] = 2
    """The dimension of x."""

    modes: ClassVar[tuple[int, ...]] = (0,)
    """The values of the mode indicator m (0 is move-to-target)."""

    regions: ClassVar[tuple[str, ...]] = ()
    """The names :meth:`region` returns, in the thesis's order (empty: no regions)."""

    max_consecutive_jumps: ClassVar[int] = 1
    """How many jumps :meth:`step` makes at most before it flows (chapter 5's Remark 5.2
    may chain two)."""

    # -- the hybrid system -------------------------------------------------------------------

    @abstractmethod
    def initial_state(self, x0: PointLike) -> StateT:
        """ξ(0, 0)'s discrete state for a start x0 (move-to-target)."""

    def mode(self, q: StateT) -> int:
        """The mode indicator m of a discrete state."""
        return int(q.m)  # type: ignore[attr-defined]

    @abstractmethod
    def flow(self, x: NDArray[np.float64], q: StateT, obs: ObsT) -> Vector:
        """The control input u(ξ)."""

    @abstractmethod
    def in_flow_set(self, x: NDArray[np.float64], q: StateT, obs: ObsT) -> bool:
        """ξ ∈ F."""

    @abstractmethod
    def in_jump_set(self, x: NDArray[np.float64], q: StateT, obs: ObsT) -> bool:
        """ξ ∈ J."""

    @abstractmethod
    def jump(self, x: NDArray[np.float64], q: StateT, obs: ObsT) -> StateT:
        """The discrete state after a jump, L(ξ)."""

    # -- what plots and adapters read -----------------------------------------------------

    @abstractmethod
    def mode_state(
        self, m: int, *, k: int = -1, hit_point: PointLike | None = None
    ) -> StateT:
        """A discrete state in mode m, avoiding obstacle k from hit point h where the
        chapter keeps them (region maps, tests)."""

    def hit_point(self, q: StateT) -> Vector | None:
        """The hit point h of a discrete state, None where the chapter keeps none."""
        return None

    def region(self, x: NDArray[np.float64], obs: ObsT) -> str:
        """The region of :attr:`regions` that x lies in."""
        raise NotImplementedError(f"{type(self).__name__} has no regions")

    def unicycle_tracking(self) -> UnicycleTracking | None:
        """How a unicycle drives this controller (§4.7.1); None: it cannot."""
        return None

    # -- the control update ----------------------------------------------------------------

    def step(
        self, x: NDArray[np.float64], q: StateT, perception: Observer[ObsT]
    ) -> tuple[Vector, StateT]:
        """One control update as a robot runs it: observe, jump while ξ ∈ J (jump
        priority, at most :attr:`max_consecutive_jumps` times), then u."""
        obs = perception.observe(x)
        for _ in range(self.max_consecutive_jumps):
            if not self.in_jump_set(x, q, obs):
                break
            q = self.jump(x, q, obs)
        return self.flow(x, q, obs), q
