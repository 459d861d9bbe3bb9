"""The baselines the thesis compares against (SPEC §4), as single-mode controllers.

Each baseline has the interface of :class:`~hybridnav.control.convex2d.HybridConvex2D`
(``initial_state``, ``mode``, ``flow``, ``in_flow_set``, ``in_jump_set``, ``jump``,
``step``) with one mode: the flow set is everything, the jump set is empty and the
discrete state is the trivial :class:`BaselineState`.  They read the map through
:class:`MapQueries`, a perception that answers with every obstacle's distance and
closest point (the chapter-3 :class:`~hybridnav.perception.Observation` only has the
nearest one).

- :class:`~hybridnav.control.baselines.apf.ArtificialPotentialField` (Khatib 1986)
- :class:`~hybridnav.control.baselines.navigation_function.NavigationFunction`
  (Koditschek–Rimon 1990)
- :class:`~hybridnav.control.baselines.separating_hyperplane.SeparatingHyperplane`
  (Arslan–Koditschek 2019)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hybridnav.hybrid.solver import SolverConfig

if TYPE_CHECKING:
    from hybridnav.world import World

__all__ = [
    "ArtificialPotentialField",
    "BaselineParams",
    "BaselineState",
    "MapObservation",
    "MapQueries",
    "NavigationFunction",
    "SeparatingHyperplane",
    "SingleModeController",
    "solver_config",
]


class MapObservation(NamedTuple):
    """Every obstacle's distance and closest point at x, O_0 (a bounded workspace's
    complement) last when there is one."""

    d: NDArray[np.float64]
    """d(x, O_i) for each obstacle (then d(x, O_0) if the workspace is bounded)."""
    px: NDArray[np.float64]
    """First coordinates of Π(x, O_i)."""
    py: NDArray[np.float64]
    """Second coordinates of Π(x, O_i)."""


class MapQueries:
    """A perception from the exact map: :class:`MapObservation` at x (2D, target frame)."""

    def __init__(self, world: World) -> None:
        if world.dimension != 2:
            raise ValueError("MapQueries is for 2D worlds")
        self.world = world
        self._scene = world.scene
        self._n = int(self._scene.n_obstacles)
        self._ws = world.workspace

    @property
    def size(self) -> int:
        """Entries per observation: the obstacles, plus O_0 for a bounded workspace."""
        return self._n + (1 if self._ws is not None else 0)

    def observe(self, x: NDArray[np.float64]) -> MapObservation:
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
        return MapObservation(d, px, py)


@dataclass(frozen=True)
class BaselineState:
    """The (only) discrete state of a baseline controller."""


@dataclass(frozen=True)
class BaselineParams:
    """What :func:`hybridnav.runner.run_start` needs of a baseline's parameters: r, the
    robot radius its collision monitor uses."""

    r: float


class SingleModeController:
    """Flow everywhere, never jump: the hybrid interface of a classical feedback law."""

    def initial_state(self) -> BaselineState:
        return BaselineState()

    def mode(self, q: Any) -> int:
        return 0

    def flow(self, x: NDArray[np.float64], q: Any, obs: Any) -> tuple[float, float]:
        raise NotImplementedError

    def in_flow_set(self, x: NDArray[np.float64], q: Any, obs: Any) -> bool:
        return True

    def in_jump_set(self, x: NDArray[np.float64], q: Any, obs: Any) -> bool:
        return False

    def jump(self, x: NDArray[np.float64], q: Any, obs: Any) -> BaselineState:
        return BaselineState()

    def step(
        self, x: NDArray[np.float64], q: Any, perception: Any
    ) -> tuple[tuple[float, float], BaselineState]:
        """One control update: u at x (there is nothing to jump)."""
        return self.flow(x, q, perception.observe(x)), BaselineState()


def solver_config(t_max: float, dt: float, max_displacement: float | None = None) -> SolverConfig:
    """Solver settings for a baseline: one mode, so only the step matters.

    ``max_displacement`` caps ‖u‖·h per step (the repulsive terms grow without bound
    near an obstacle); None leaves the step at dt.
    """
    return SolverConfig(t_max=t_max, dt=dt, max_displacement=max_displacement)


def unit_normal(x1: float, x2: float, px: float, py: float) -> tuple[float, float, float]:
    """((x − Π)/‖x − Π‖, ‖x − Π‖); the zero vector when x = Π."""
    n1 = x1 - px
    n2 = x2 - py
    nn = math.hypot(n1, n2)
    if nn == 0.0 or not math.isfinite(nn):
        return (0.0, 0.0, nn)
    return (n1 / nn, n2 / nn, nn)


def __getattr__(name: str) -> Any:
    # the controllers live in submodules that import this module: re-export lazily
    if name == "ArtificialPotentialField":
        from hybridnav.control.baselines.apf import ArtificialPotentialField

        return ArtificialPotentialField
    if name == "NavigationFunction":
        from hybridnav.control.baselines.navigation_function import NavigationFunction

        return NavigationFunction
    if name == "SeparatingHyperplane":
        from hybridnav.control.baselines.separating_hyperplane import SeparatingHyperplane

        return SeparatingHyperplane
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
