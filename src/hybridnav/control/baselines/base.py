"""What every baseline shares (SPEC §4): the single-mode hybrid interface, its trivial
discrete state, the map perception's answer and the solver settings.  The baselines
(:mod:`.apf`, :mod:`.navigation_function`, :mod:`.separating_hyperplane`) import this
module; :mod:`hybridnav.control.baselines` re-exports it with them.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, PointLike
from hybridnav.hybrid.solver import SolverConfig
from hybridnav.perception.obstacles2d import MapObstacles, ObstacleObservation

__all__ = [
    "BaselineParams",
    "BaselineState",
    "MapObservation",
    "MapQueries",
    "SingleModeController",
    "solver_config",
    "unit_normal",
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


class SingleModeController(HybridController[BaselineState, Any]):
    """Flow everywhere, never jump: the hybrid interface of a classical feedback law."""

    def initial_state(self, x0: PointLike) -> BaselineState:
        return BaselineState()

    def mode(self, q: Any) -> int:
        return 0

    def mode_state(
        self, m: int, *, k: int = -1, hit_point: PointLike | None = None
    ) -> BaselineState:
        return BaselineState()

    @abstractmethod
    def flow(self, x: NDArray[np.float64], q: Any, obs: Any) -> tuple[float, float]:
        """u = the baseline's feedback law at x (each baseline defines it)."""

    def in_flow_set(self, x: NDArray[np.float64], q: Any, obs: Any) -> bool:
        return True

    def in_jump_set(self, x: NDArray[np.float64], q: Any, obs: Any) -> bool:
        return False

    def jump(self, x: NDArray[np.float64], q: Any, obs: Any) -> BaselineState:
        return BaselineState()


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
