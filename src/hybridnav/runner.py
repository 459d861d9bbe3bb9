"""Running scenarios: one hybrid simulation per start, and the INTERFACE.md result."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.closed_loop import ClosedLoop
from hybridnav.control.convex2d import Convex2DParams, HybridConvex2D, params_for_start
from hybridnav.hybrid.arc import HybridArc
from hybridnav.hybrid.solver import SolverConfig, simulate
from hybridnav.metrics import final_distance, min_clearance
from hybridnav.perception.base import Perception
from hybridnav.perception.map2d import MapPerception
from hybridnav.robots import SingleIntegrator
from hybridnav.world import World

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario

MAX_CONSECUTIVE_JUMPS = 8
"""Jumps in a row without flowing before a run ends as ``zeno``."""


@dataclass(frozen=True)
class RunResult:
    """One start of a scenario: the INTERFACE.md fields, the arc and the parameters used."""

    start: tuple[float, ...]
    status: str
    final_distance: float
    min_clearance: float
    time: float
    jumps: int
    path_length: float
    steps: int
    wall_time_s: float
    arc: HybridArc
    params: Convex2DParams
    neither_events: int = 0

    @property
    def reached(self) -> bool:
        return self.status == "reached"

    @property
    def collided(self) -> bool:
        return self.min_clearance < 0.0

    def to_json_dict(self) -> dict[str, Any]:
        """The run's entry of the `hybridnav run --json` result."""
        return {
            "start": [float(v) for v in self.start],
            "status": self.status,
            "reached": self.reached,
            "collided": self.collided,
            "final_distance": self.final_distance,
            "min_clearance": self.min_clearance,
            "time": self.time,
            "jumps": self.jumps,
            "path_length": self.path_length,
            "steps": self.steps,
            "wall_time_s": self.wall_time_s,
        }


@dataclass(frozen=True)
class ScenarioResult:
    """All the runs of one scenario."""

    name: str
    runs: tuple[RunResult, ...]

    @property
    def all_reached(self) -> bool:
        return all(r.reached for r in self.runs)

    @property
    def any_collision(self) -> bool:
        return any(r.collided for r in self.runs)

    @property
    def all_ok(self) -> bool:
        """Every run reached the target without collision (exit status 0)."""
        return self.all_reached and not self.any_collision

    @property
    def min_clearance(self) -> float:
        return min((r.min_clearance for r in self.runs), default=math.nan)

    def to_json_dict(self) -> dict[str, Any]:
        """The `hybridnav run --json` object of INTERFACE.md."""
        return {
            "scenario": self.name,
            "all_reached": self.all_reached,
            "any_collision": self.any_collision,
            "min_clearance": self.min_clearance,
            "runs": [r.to_json_dict() for r in self.runs],
        }


def solver_config(params: Convex2DParams, t_max: float, dt: float) -> SolverConfig:
    """Solver settings for the chapter-3 controller.

    The displacement per step is capped at γa/4, so an avoidance flow is integrated in
    steps well inside the innermost layer; the dwell time defaults to one step dt.
    """
    dwell = dt if params.dwell_time is None else params.dwell_time
    return SolverConfig(
        t_max=t_max,
        dt=dt,
        max_displacement=0.25 * params.gamma_a,
        dwell_time=dwell,
        max_consecutive_jumps=MAX_CONSECUTIVE_JUMPS,
        max_jumps=params.max_jumps,
        event_tolerance=1e-6 * params.gamma_a,
    )


def run_start(
    world: World,
    params: Convex2DParams,
    start: Sequence[float],
    *,
    t_max: float = 600.0,
    dt: float = 0.01,
    goal_tolerance: float = 0.05,
    max_speed: float | None = None,
    perception: Perception | None = None,
    offset: Sequence[float] = (0.0, 0.0),
    progress: Callable[[float], None] | None = None,
) -> RunResult:
    """Simulate the chapter-3 closed loop from one start (target frame).

    ``offset`` is the user-frame target: it is added back to the reported start.
    The true geometry of ``world`` decides clearance and collision whatever the perception.
    """
    wall0 = time.perf_counter()
    controller = HybridConvex2D(params)
    system = ClosedLoop(
        controller,
        perception if perception is not None else MapPerception(world),
        SingleIntegrator(max_speed),
    )
    clearance_at = world.scene.clearance
    r = params.r

    def monitor(x: np.ndarray) -> tuple[float, str | None]:
        c = clearance_at(float(x[0]), float(x[1])) - r
        if c < 0.0:
            return c, "collision"
        if math.hypot(float(x[0]), float(x[1])) <= goal_tolerance:
            return c, "reached"
        return c, None

    x0 = np.asarray(start, dtype=float)
    sol = simulate(
        system,
        x0,
        controller.initial_state(),
        solver_config(params, t_max, dt),
        monitor,
        progress,
    )
    arc = sol.arc
    return RunResult(
        start=tuple(float(a + b) for a, b in zip(x0, offset, strict=True)),
        status=sol.status,
        final_distance=final_distance(arc),
        min_clearance=min_clearance(arc),
        time=float(arc.t[-1]),
        jumps=len(arc.jumps),
        path_length=arc.path_length,
        steps=sol.steps,
        wall_time_s=time.perf_counter() - wall0,
        arc=arc,
        params=params,
        neither_events=sol.neither_events,
    )


def run_scenario(
    scenario: Scenario, progress: Callable[[float, float], None] | None = None
) -> ScenarioResult:
    """Run every start of a scenario; ``progress(done, total)`` counts runs (fractional)."""
    starts = scenario.starts_centered
    n = len(starts)
    sim = scenario.simulation
    runs: list[RunResult] = []
    for i, x0 in enumerate(starts):
        params = params_for_start(
            scenario.world,
            scenario.radius,
            scenario.safety_margin,
            scenario.controller_params,
            x0,
        )

        def report(t: float, i: int = i) -> None:
            if progress is not None:
                progress(i + min(t / sim.t_max, 1.0), float(n))

        runs.append(
            run_start(
                scenario.world,
                params,
                x0,
                t_max=sim.t_max,
                dt=sim.dt,
                goal_tolerance=sim.goal_tolerance,
                max_speed=scenario.max_speed,
                offset=scenario.target,
                progress=report,
            )
        )
        if progress is not None:
            progress(float(i + 1), float(n))
    return ScenarioResult(scenario.name, tuple(runs))
