"""Running scenarios: one hybrid simulation per start, and the INTERFACE.md result."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.closed_loop import ClosedLoop, UnicycleClosedLoop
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
from hybridnav.robots import SingleIntegrator
from hybridnav.world import World

if TYPE_CHECKING:
    from hybridnav.hybrid.compiled import CompiledLaw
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
    from hybridnav.assembly import exact_map

    wall0 = time.perf_counter()
    ctrl = controller if controller is not None else HybridConvex2D(params)
    cfg = config if config is not None else solver_config(params, t_max, dt)
    x0 = np.asarray(start, dtype=float)
    return simulate_run(
        ClosedLoop(
            ctrl,
            perception if perception is not None else exact_map(world),
            SingleIntegrator(max_speed),
        ),
        world,
        params,
        x0,
        ctrl.initial_state(x0),
        cfg.for_run(
            goal_tolerance=goal_tolerance,
            stall_window=stall_window,
            stall_distance=stall_distance,
            max_wall_time=max_wall_time,
        ),
        goal_tolerance=goal_tolerance,
        offset=offset,
        progress=progress,
        wall0=wall0,
    )


def simulate_run(
    system: ClosedLoop,
    world: World,
    params: Any,
    s0: np.ndarray,
    q0: Any,
    cfg: SolverConfig,
    *,
    goal_tolerance: float,
    offset: Sequence[float] | None = None,
    progress: Callable[[float], None] | None = None,
    wall0: float | None = None,
    compiled: CompiledLaw | None = None,
) -> RunResult:
    """Simulate one closed loop from state s0 with settings ``cfg`` and report the run.

    The monitor judges clearance on the true world at the position of each state (its
    first ``world.dimension`` coordinates); the run reaches the target within
    ``goal_tolerance``.  A unicycle's arc of poses is reported over positions, with the
    heading in ``arc.heading`` and u = (ν, ω) (:func:`_unicycle_arc`).  With
    ``compiled`` (the family's compiled law for this run) the episode runs in compiled
    code (:func:`~hybridnav.hybrid.compiled.simulate_compiled`), the same arc.
    """
    wall0 = time.perf_counter() if wall0 is None else wall0
    dim = world.dimension
    clearance_at = world.scene.clearance
    r = params.r

    def monitor(s: np.ndarray) -> tuple[float, str | None]:
        x = [float(v) for v in s[:dim]]
        c = clearance_at(*x) - r
        if c < 0.0:
            return c, "collision"
        if math.hypot(*x) <= goal_tolerance:
            return c, "reached"
        return c, None

    if compiled is not None:
        from hybridnav.hybrid.compiled import simulate_compiled

        sol = simulate_compiled(
            compiled,
            s0,
            q0,
            cfg,
            goal_tolerance=goal_tolerance,
            radius=r,
            max_speed=system.plant.max_speed,
            progress=progress,
        )
    else:
        sol = simulate(system, s0, q0, cfg, monitor, progress)
    arc = sol.arc
    if isinstance(system, UnicycleClosedLoop):
        arc = _unicycle_arc(arc, sampled=cfg.control_period is not None)
    x0 = s0[:dim]
    off = np.zeros(dim) if offset is None else np.asarray(offset, dtype=float)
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
    from hybridnav.assembly import map_perception

    config = fam.solver_config(params, t_max, dt)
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
        perception=perception if perception is not None else map_perception(fam, world, params),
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
    from hybridnav.assembly import map_perception
    from hybridnav.control.unicycle import UnicycleController, UnicycleParams
    from hybridnav.robots import Unicycle

    wall0 = time.perf_counter()
    up = unicycle if unicycle is not None else UnicycleParams()
    ctrl = UnicycleController(fam.make_controller(params), up)
    p0 = np.array([float(start[0]), float(start[1]), float(heading)])
    cfg = fam.solver_config(params, t_max, dt).for_run(
        goal_tolerance=goal_tolerance,
        stall_window=stall_window,
        stall_distance=stall_distance,
        max_wall_time=max_wall_time,
        control_period=None if control_rate is None else 1.0 / control_rate,
    )
    return simulate_run(
        UnicycleClosedLoop(
            ctrl,
            perception if perception is not None else map_perception(fam, world, params),
            Unicycle(up.max_speed, up.max_turn_rate),
        ),
        world,
        params,
        p0,
        ctrl.initial_state(p0),
        cfg,
        goal_tolerance=goal_tolerance,
        offset=offset,
        progress=progress,
        wall0=wall0,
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
    """Run every start of a scenario; ``progress(done, total)`` counts runs (fractional).

    Each start is what :func:`hybridnav.assembly.assemble` makes of it."""
    from hybridnav.assembly import assemble

    n = len(scenario.starts)
    t_max = scenario.simulation.t_max
    runs: list[RunResult] = []
    for i in range(n):
        wall0 = time.perf_counter()
        setup = assemble(scenario, i)

        def report(t: float, i: int = i) -> None:
            if progress is not None:
                progress(i + min(t / t_max, 1.0), float(n))

        runs.append(
            simulate_run(
                setup.closed_loop(),
                scenario.world,
                setup.params,
                setup.initial_state,
                setup.controller.initial_state(setup.initial_state),
                setup.solver,
                goal_tolerance=setup.goal_tolerance,
                offset=scenario.target,
                progress=report,
                wall0=wall0,
                compiled=setup.compiled,
            )
        )
        if progress is not None:
            progress(float(i + 1), float(n))
    return ScenarioResult(scenario.name, tuple(runs))
