"""Running scenarios: one hybrid simulation per start, and the INTERFACE.md result."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.closed_loop import ClosedLoop
from hybridnav.control.convex2d import Convex2DParams, HybridConvex2D, solver_config
from hybridnav.control.registry import ControllerFamily
from hybridnav.hybrid.arc import HybridArc
from hybridnav.hybrid.solver import (
    DEFAULT_MAX_WALL_TIME,
    DEFAULT_STALL_DISTANCE,
    DEFAULT_STALL_WINDOW,
    SolverConfig,
    simulate,
)
from hybridnav.metrics import final_distance, min_clearance
from hybridnav.perception.base import Perception
from hybridnav.perception.map2d import MapPerception
from hybridnav.robots import SingleIntegrator
from hybridnav.world import World

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario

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
    params: Any
    """The controller's parameters for this start (e.g. :class:`Convex2DParams`)."""
    neither_events: int = 0
    termination: str = ""
    """Why the run ended (:attr:`~hybridnav.hybrid.solver.Solution.termination`): the
    status, or for ``timeout`` one of ``t_max``, ``max_steps``, ``max_wall_time``."""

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
            "termination": self.termination,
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
    offset: Sequence[float] | None = None,
    progress: Callable[[float], None] | None = None,
    controller: Any = None,
    config: SolverConfig | None = None,
    stall_window: float | None = DEFAULT_STALL_WINDOW,
    stall_distance: float = DEFAULT_STALL_DISTANCE,
    max_wall_time: float = DEFAULT_MAX_WALL_TIME,
) -> RunResult:
    """Simulate the closed loop from one start (target frame).

    By default the controller is the chapter-3 :class:`HybridConvex2D` with ``params``
    and the perception the exact map; pass ``controller``/``perception``/``config`` for
    another family.  ``offset`` is the user-frame target: it is added back to the
    reported start.  The true geometry of ``world`` decides clearance and collision,
    whatever the perception.

    A run that stays within ``stall_distance`` of one point for ``stall_window`` seconds
    farther than max(goal_tolerance, 2·stall_distance) from the target ends ``stalled``
    (SPEC §5; :class:`~hybridnav.hybrid.solver.StallDetector`); ``stall_window=None``
    turns the test off.  These override the stall settings of ``config``.
    """
    wall0 = time.perf_counter()
    ctrl = controller if controller is not None else HybridConvex2D(params)
    if perception is None:
        if world.dimension == 3:
            from hybridnav.perception.map3d import MapPerception3D

            perception = MapPerception3D(world)
        else:
            perception = MapPerception(world)
    system = ClosedLoop(ctrl, perception, SingleIntegrator(max_speed))
    clearance_at = world.scene.clearance
    r = params.r

    def monitor(x: np.ndarray) -> tuple[float, str | None]:
        c = clearance_at(*(float(v) for v in x)) - r
        if c < 0.0:
            return c, "collision"
        if math.sqrt(float(x @ x)) <= goal_tolerance:
            return c, "reached"
        return c, None

    x0 = np.asarray(start, dtype=float)
    cfg = config if config is not None else solver_config(params, t_max, dt)
    cfg = replace(
        cfg,
        stall_window=stall_window,
        stall_distance=stall_distance,
        stall_radius=max(goal_tolerance, 2.0 * stall_distance),
        max_wall_time=max_wall_time,
    )
    sol = simulate(system, x0, ctrl.initial_state(), cfg, monitor, progress)
    arc = sol.arc
    off = np.zeros_like(x0) if offset is None else np.asarray(offset, dtype=float)
    return RunResult(
        start=tuple(float(a + b) for a, b in zip(x0, off, strict=True)),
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
        termination=sol.termination,
    )


def run_family_start(
    fam: ControllerFamily,
    world: World,
    params: Any,
    start: Sequence[float],
    *,
    t_max: float = 600.0,
    dt: float = 0.01,
    goal_tolerance: float = 0.05,
    max_speed: float | None = None,
    perception: Perception | None = None,
    offset: Sequence[float] | None = None,
    progress: Callable[[float], None] | None = None,
    control_rate: float | None = None,
    stall_window: float | None = DEFAULT_STALL_WINDOW,
    stall_distance: float = DEFAULT_STALL_DISTANCE,
    max_wall_time: float = DEFAULT_MAX_WALL_TIME,
) -> RunResult:
    """:func:`run_start` for any controller family of :mod:`hybridnav.control.registry`.

    ``control_rate`` (Hz) selects the sampled-data time model; ``stall_window`` and
    ``stall_distance`` set the ``stalled`` test (:func:`run_start`).
    """
    config = fam.solver_config(params, t_max, dt)
    if perception is None and fam.map_perception is not None:
        perception = fam.map_perception(world, params)
    if control_rate is not None:
        config = replace(config, control_period=1.0 / control_rate)
    return run_start(
        world,
        params,
        start,
        t_max=t_max,
        dt=dt,
        goal_tolerance=goal_tolerance,
        max_speed=max_speed,
        perception=perception,
        offset=offset,
        progress=progress,
        controller=fam.make_controller(params),
        config=config,
        stall_window=stall_window,
        stall_distance=stall_distance,
        max_wall_time=max_wall_time,
    )


def run_unicycle_start(
    fam: ControllerFamily,
    world: World,
    params: Any,
    start: Sequence[float],
    *,
    heading: float = 0.0,
    unicycle: Any = None,
    t_max: float = 600.0,
    dt: float = 0.01,
    goal_tolerance: float = 0.05,
    perception: Perception | None = None,
    offset: Sequence[float] | None = None,
    progress: Callable[[float], None] | None = None,
    control_rate: float | None = None,
    stall_window: float | None = DEFAULT_STALL_WINDOW,
    stall_distance: float = DEFAULT_STALL_DISTANCE,
    max_wall_time: float = DEFAULT_MAX_WALL_TIME,
) -> RunResult:
    """:func:`run_family_start` for a unicycle (4.43) driven by a chapter-3 or chapter-4
    2D controller through :class:`~hybridnav.control.unicycle.UnicycleController`.

    The simulated state is the pose (x1, x2, θ) from (start, ``heading``) with either time
    model; ``unicycle`` is the :class:`~hybridnav.control.unicycle.UnicycleParams` (default:
    Turtlebot3 Burger).  The returned arc keeps x two-dimensional (the position, for
    every plot and metric); θ, wrapped to [−π, π), is in ``arc.heading`` and ``arc.u``
    holds the inputs (ν, ω).  Collision is judged on the true world at the position.
    """
    from hybridnav.closed_loop import UnicycleClosedLoop
    from hybridnav.control.unicycle import UnicycleController, UnicycleParams
    from hybridnav.robots import Unicycle

    wall0 = time.perf_counter()
    up = unicycle if unicycle is not None else UnicycleParams()
    ctrl = UnicycleController(fam.make_controller(params), up)
    if perception is None:
        perception = (
            fam.map_perception(world, params)
            if fam.map_perception is not None
            else MapPerception(world)
        )
    system = UnicycleClosedLoop(ctrl, perception, Unicycle(up.max_speed, up.max_turn_rate))
    clearance_at = world.scene.clearance
    r = params.r

    def monitor(pose: np.ndarray) -> tuple[float, str | None]:
        x1 = float(pose[0])
        x2 = float(pose[1])
        c = clearance_at(x1, x2) - r
        if c < 0.0:
            return c, "collision"
        if math.hypot(x1, x2) <= goal_tolerance:
            return c, "reached"
        return c, None

    p0 = np.array([float(start[0]), float(start[1]), float(heading)])
    cfg = fam.solver_config(params, t_max, dt)
    if control_rate is not None:
        cfg = replace(cfg, control_period=1.0 / control_rate)
    cfg = replace(
        cfg,
        stall_window=stall_window,
        stall_distance=stall_distance,
        stall_radius=max(goal_tolerance, 2.0 * stall_distance),
        max_wall_time=max_wall_time,
    )
    sol = simulate(system, p0, ctrl.initial_state(p0), cfg, monitor, progress)
    arc = _unicycle_arc(sol.arc, sampled=control_rate is not None)
    x0 = p0[:2]
    off = np.zeros(2) if offset is None else np.asarray(offset, dtype=float)
    return RunResult(
        start=tuple(float(a + b) for a, b in zip(x0, off, strict=True)),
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
        termination=sol.termination,
    )


def _unicycle_arc(arc: HybridArc, sampled: bool) -> HybridArc:
    """The solver's pose arc as a 2D arc: x the position, θ in ``heading``, u = (ν, ω)
    (the continuous model records the flow (ν cos θ, ν sin θ, ω); ν ≥ 0 is its speed)."""
    from hybridnav.hybrid.arc import JumpEvent

    pose = arc.x
    theta = np.mod(pose[:, 2] + math.pi, 2.0 * math.pi) - math.pi
    if sampled:
        u = arc.u
    else:
        u = np.column_stack((np.hypot(arc.u[:, 0], arc.u[:, 1]), arc.u[:, 2]))
    jumps = tuple(
        JumpEvent(e.index, e.t, e.j, np.asarray(e.x[:2]).copy(), e.q_before, e.q_after)
        for e in arc.jumps
    )
    return replace(
        arc, x=np.ascontiguousarray(pose[:, :2]), u=u, jumps=jumps, heading=theta
    )


def run_scenario(
    scenario: Scenario, progress: Callable[[float, float], None] | None = None
) -> ScenarioResult:
    """Run every start of a scenario; ``progress(done, total)`` counts runs (fractional)."""
    from hybridnav.assembly import assemble

    n = len(scenario.starts)
    sim = scenario.simulation
    runs: list[RunResult] = []
    for i in range(n):
        setup = assemble(scenario, i)

        def report(t: float, i: int = i) -> None:
            if progress is not None:
                progress(i + min(t / sim.t_max, 1.0), float(n))

        if scenario.model == "unicycle":
            start_fn: Callable[..., RunResult] = run_unicycle_start
            model = {"heading": scenario.heading, "unicycle": scenario.unicycle}
        else:
            start_fn = run_family_start
            model = {"max_speed": scenario.max_speed}
        run = start_fn(
            setup.family,
            scenario.world,
            setup.params,
            setup.start,
            perception=setup.perception,
            progress=report,
            **model,
            **setup.run_options,
        )
        runs.append(run)
        if progress is not None:
            progress(float(i + 1), float(n))
    return ScenarioResult(scenario.name, tuple(runs))
