"""The baselines the thesis compares against (SPEC §4), as single-mode controllers.

Each baseline has the interface of :class:`~hybridnav.control.convex2d.HybridConvex2D`
(``initial_state``, ``mode``, ``flow``, ``in_flow_set``, ``in_jump_set``, ``jump``,
``step``) with one mode: the flow set is everything, the jump set is empty and the
discrete state is the trivial :class:`BaselineState`.  They read the world through a
perception that answers with every obstacle's distance and closest point
(:mod:`hybridnav.perception.obstacles2d`: :class:`MapQueries` from the map, or
:class:`~hybridnav.perception.obstacles2d.ScanObstacles` from a LiDAR scan); the
chapter-3 :class:`~hybridnav.perception.Observation` only has the nearest one.  Their
scenario families (parameter rules and defaults) are in
:mod:`hybridnav.control.baselines.families`.

- :class:`~hybridnav.control.baselines.apf.ArtificialPotentialField` (Khatib 1986)
- :class:`~hybridnav.control.baselines.navigation_function.NavigationFunction`
  (Koditschek–Rimon 1990)
- :class:`~hybridnav.control.baselines.separating_hyperplane.SeparatingHyperplane`
  (Arslan–Koditschek 2019)
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.hybrid.solver import SolverConfig
from hybridnav.perception.obstacles2d import MapObstacles, ObstacleObservation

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


MapObservation = ObstacleObservation
"""Every obstacle's distance and closest point at x (the perception's answer)."""

MapQueries = MapObstacles
"""The exact-map perception of the baselines (every obstacle, then O_0)."""


@dataclass(frozen=True)
class BaselineState:
    """The (only) discrete state of a baseline controller."""


@dataclass(frozen=True)
class BaselineParams:
    """What :func:`hybridnav.runner.run_start` needs of a baseline's parameters: r, the
    robot radius its collision monitor uses."""

    r: float


class SingleModeController(ABC):
    """Flow everywhere, never jump: the hybrid interface of a classical feedback law."""

    def initial_state(self) -> BaselineState:
        return BaselineState()

    def mode(self, q: Any) -> int:
        return 0

    @abstractmethod
    def flow(self, x: NDArray[np.float64], q: Any, obs: Any) -> tuple[float, float]:
        """u = the baseline's feedback law at x (each baseline defines it)."""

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
