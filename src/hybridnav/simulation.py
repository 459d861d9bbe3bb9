"""A simulation to step in one's own loop: a scenario's world, robot and sensor, one
control update per :meth:`Simulation.step`.

``hybridnav run`` hands a whole run to the solver; a user who wants to drive, log or
interleave the robot with other code (as ir-sim's ``env.step()``) steps it instead::

    sim = Simulation.from_scenario("fig3-6")
    while not sim.done:
        sim.step()
    print(sim.status, sim.t, sim.position, sim.mode)

One step is one tick of the sampled-data time model (:func:`hybridnav.hybrid.solver.
simulate_sampled`, the same arithmetic): the perception observes once (a new scan for a
LiDAR), the controller jumps while ξ is in its jump set J (with the solver's priority,
dwell time and bound on consecutive jumps), computes u (a velocity, or (ν, ω) for a
unicycle, saturated by the plant) and holds it for one period T while the plant
(ẋ = u (3.3), or the unicycle (4.43)) is integrated by RK4 in sub-steps of at most dt.
T is 1/``simulation.control_rate`` when the scenario sets it — then the path is the one
``hybridnav run`` computes — and ``simulation.dt`` otherwise: the continuous-time model
of ``hybridnav run`` also locates the entry into the jump set within a step and caps the
displacement per step, so there the two paths agree to within about one step.

Everything is assembled by :func:`hybridnav.assembly.assemble` (parameters, controller,
perception, plant, solver settings), as for ``hybridnav run``.  The run ends as
``hybridnav run``'s does: ``reached`` (‖x‖ ≤ goal tolerance), ``collision`` (the body
overlaps a true obstacle), ``stalled``, ``zeno`` or ``timeout`` (t_max, or the solver's
step budget); the wall-clock bound of ``hybridnav run`` is not applied (the caller's loop
owns the clock).  Positions are reported in the user frame (the target added back, as
the JSON result's ``start`` is); the discrete state, the observation and :meth:`arc`
are in the target frame, where the controller works (the target is the origin).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.errors import HybridnavError
from hybridnav.hybrid.arc import HybridArc
from hybridnav.hybrid.solver import ArcRecorder, StallDetector, rk4_held, tick_substeps

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from hybridnav.assembly import RunSetup
    from hybridnav.closed_loop import ClosedLoop
    from hybridnav.runner import RunResult
    from hybridnav.scenario import Scenario

__all__ = ["RUNNING", "Simulation", "SimulationEnded"]

Vec = NDArray[np.float64]

RUNNING = "running"
"""The :attr:`Simulation.status` of a run that has not ended."""


class SimulationEnded(HybridnavError):
    """:meth:`Simulation.step` was called after the run ended (call ``reset()``)."""


class Simulation:
    """One start of a scenario, stepped one control update at a time (module docstring).

    Build it with :meth:`from_scenario`; it starts reset.  :meth:`reset` restarts it
    identically: the perception's random stream is re-seeded from the scenario's
    ``sensing.seed`` and the start's index, so the same calls give the same path.
    """

    def __init__(self, scenario: Scenario, start: int = 0) -> None:
        from hybridnav.scenario import Scenario

        if not isinstance(scenario, Scenario):
            raise TypeError(
                f"Simulation needs a loaded Scenario, got {type(scenario).__name__} "
                "(Simulation.from_scenario also takes a shipped name or a YAML path)"
            )
        n = len(scenario.starts)
        if isinstance(start, bool) or not isinstance(start, int | np.integer):
            raise HybridnavError(
                f"start: the index of one of the scenario's starts (an integer), "
                f"got {start!r}"
            )
        if not 0 <= int(start) < n:
            raise HybridnavError(
                f"start: {scenario.name} has {n} start{'s' if n != 1 else ''} "
                f"(0 to {n - 1}), got {int(start)}"
            )
        self.scenario = scenario
        self.start_index = int(start)
        self._target = np.asarray(scenario.target, dtype=float)
        self.reset()

    @classmethod
    def from_scenario(cls, scenario: Scenario | str | Path, start: int = 0) -> Simulation:
        """A simulation of start ``start`` (0-based, as ``hybridnav run`` numbers them) of
        ``scenario``: a loaded :class:`~hybridnav.scenario.Scenario`, the name of a
        shipped scenario (``"fig3-6"``) or a YAML file (validated as ``hybridnav run``
        does: a :class:`~hybridnav.errors.ScenarioError` names the key and the rule)."""
        from hybridnav.scenario import Scenario, load_scenario

        if isinstance(scenario, Scenario):
            return cls(scenario, start)
        if isinstance(scenario, str | Path):
            return cls(load_scenario(scenario), start)
        raise TypeError(
            "scenario must be a Scenario, a shipped scenario's name or a YAML path, "
            f"got {type(scenario).__name__}"
        )

    # -- the loop -------------------------------------------------------------------------

    def reset(self) -> None:
        """Back to t = 0 at the start: a fresh assembly (so a fresh, re-seeded sensor),
        the controller's initial discrete state, and the first observation and u."""
        from hybridnav.assembly import assemble

        setup = assemble(self.scenario, self.start_index)
        self._setup: RunSetup = setup
        self._system: ClosedLoop = setup.closed_loop()
        cfg = setup.solver
        self._cfg = cfg
        self._period = cfg.control_period if cfg.control_period is not None else cfg.dt
        # time as counts, as simulate_sampled: tick k starts at kT, the last ends at t_max
        self._n_ticks = max(1, math.ceil(cfg.t_max / self._period - 1e-9))
        self._unicycle = self.scenario.model == "unicycle"
        x = np.array(setup.initial_state, dtype=float)
        q = setup.controller.initial_state(x)
        self._x: Vec = x
        self._q: Any = q
        self._t = 0.0
        self._j = 0
        self._tick = 0
        self._steps = 0
        self._neither = 0
        self._last_jump_t = -math.inf
        self._wall = 0.0
        self._termination = ""
        self._rows = ArcRecorder()
        self._u: Vec = self._system.control(x, q)
        self._obs: Any = self._system.observe(x)  # the observation u was computed from
        self._clearance, stop = self._monitor(x)
        self._stall = (
            None
            if cfg.stall_window is None
            else StallDetector(cfg.stall_window, cfg.stall_distance, cfg.stall_radius, 0.0, x)
        )
        self._record()
        self._status = RUNNING if stop is None else stop
        if stop is not None:
            self._termination = stop

    def step(self) -> str:
        """One control update and the plant over one period; returns :attr:`status`.

        Raises :class:`SimulationEnded` once the run has ended (:attr:`done`)."""
        if self.done:
            raise SimulationEnded(
                f"the run has ended ({self._status} at t = {self._t:.6g} s); call reset()"
            )
        wall0 = time.perf_counter()
        try:
            self._tick_once()
        finally:
            self._wall += time.perf_counter() - wall0
        return self._status

    def run(self) -> RunResult:
        """Step until the run ends (at most the ticks left to t_max); the result."""
        for _ in range(self._n_ticks - self._tick + 1):
            if self.done:
                break
            self.step()
        return self.result()

    def _tick_once(self) -> None:
        """The body of one tick of :func:`~hybridnav.hybrid.solver.simulate_sampled`."""
        cfg = self._cfg
        system = self._system
        if self._steps >= cfg.step_budget:
            self._end("timeout", "max_steps")
            return
        x, q = self._x, self._q
        if self._tick > 0:
            system.new_scan()  # a robot that stood still scans again: new noise, dropouts
        consecutive = 0
        zeno = False
        for _ in range(cfg.max_consecutive_jumps + 1):
            if not system.in_jump_set(x, q):
                break
            in_flow = system.in_flow_set(x, q)
            if cfg.priority == "jump":
                allowed = (self._t - self._last_jump_t >= cfg.dwell_time) or not in_flow
            else:
                allowed = not in_flow
            if not allowed:
                break
            q_after = system.jump_map(x, q)
            self._rows.jump(self._t, self._j, x, q, q_after)
            q = q_after
            self._q = q
            self._j += 1
            consecutive += 1
            self._last_jump_t = self._t
            self._u = system.control(x, q)
            self._record()
            if consecutive > cfg.max_consecutive_jumps or len(self._rows.jumps) > cfg.max_jumps:
                zeno = True
                break
        if zeno:
            self._end("zeno", "zeno")
            return
        if not system.in_flow_set(x, q) and not system.in_jump_set(x, q):
            self._neither += 1
        u = system.control(x, q)
        self._u = u
        self._obs = system.observe(x)
        # -- hold u until the next tick, integrating the plant ----------------------------
        period = self._period
        tick = self._tick
        t_start, t_stop, n_sub, h = tick_substeps(tick, self._n_ticks, period, cfg)
        stop: str | None = None
        for i in range(1, n_sub + 1):
            x = rk4_held(system.plant_rhs, x, u, h)
            self._x = x
            self._t = t_stop if i == n_sub else t_start + i * h
            self._steps += 1
            self._clearance, stop = self._monitor(x)
            if stop is None and self._stall is not None and self._stall.update(self._t, x):
                stop = "stalled"
            self._record()
            if stop is not None:
                break
        self._tick += 1
        if stop is not None:
            self._end(stop, stop)
        elif self._tick >= self._n_ticks:
            self._end("timeout", "t_max")

    def _end(self, status: str, termination: str) -> None:
        self._status = status
        self._termination = termination

    def _monitor(self, s: Vec) -> tuple[float, str | None]:
        """As :func:`hybridnav.runner.simulate_run`'s: the true world's clearance of the
        body at the position, collision below 0, reached within the goal tolerance."""
        dim = self.scenario.dimension
        x = [float(v) for v in s[:dim]]
        c = self.scenario.world.scene.clearance(*x) - float(self._setup.params.r)
        if c < 0.0:
            return c, "collision"
        if math.hypot(*x) <= self._setup.goal_tolerance:
            return c, "reached"
        return c, None

    def _record(self) -> None:
        self._rows.add(
            self._t,
            self._j,
            self._x,
            np.array(self._u, dtype=float),
            self._system.mode(self._q),
            self._q,
            self._clearance,
        )

    # -- what the loop reads --------------------------------------------------------------

    @property
    def setup(self) -> RunSetup:
        """What :func:`~hybridnav.assembly.assemble` built for this start (target frame)."""
        return self._setup

    @property
    def params(self) -> Any:
        """The controller family's parameters for this start."""
        return self._setup.params

    @property
    def controller(self) -> Any:
        """The :class:`~hybridnav.control.base.HybridController` (or, for a unicycle, the
        :class:`~hybridnav.control.unicycle.UnicycleController` driving it)."""
        return self._setup.controller

    @property
    def perception(self) -> Any:
        """What the controller reads: the family's map or the simulated sensor."""
        return self._setup.perception

    @property
    def period(self) -> float:
        """T, the seconds one :meth:`step` covers: 1/control_rate, else dt."""
        return float(self._period)

    @property
    def state(self) -> Vec:
        """The robot's state, user frame: x, or for a unicycle the pose (x1, x2, θ) with
        θ wrapped to [−π, π)."""
        if self._unicycle:
            return np.array([*self.position, self._wrapped_heading()], dtype=float)
        return self.position

    @property
    def position(self) -> Vec:
        """The robot's centre x, user frame."""
        dim = self.scenario.dimension
        return np.asarray(self._x[:dim], dtype=float) + self._target

    @property
    def heading(self) -> float | None:
        """The unicycle's heading θ ∈ [−π, π); None for a single integrator."""
        return self._wrapped_heading() if self._unicycle else None

    @property
    def q(self) -> Any:
        """The controller's discrete state (target frame: e.g. the hit point h)."""
        return self._q

    @property
    def mode(self) -> int:
        """The mode indicator m (0: move-to-target)."""
        return int(self._system.mode(self._q))

    @property
    def observation(self) -> Any:
        """The observation the last control update read (target frame), at t = 0 the
        first one; a LiDAR is not scanned again to read it."""
        return self._obs

    @property
    def u(self) -> Vec:
        """The input held over the current period: the velocity, or (ν, ω)."""
        return np.array(self._u, dtype=float)

    @property
    def t(self) -> float:
        """Simulated seconds."""
        return float(self._t)

    @property
    def j(self) -> int:
        """Jumps so far (the hybrid time's j)."""
        return int(self._j)

    @property
    def ticks(self) -> int:
        """Control updates (:meth:`step` calls that ran) so far."""
        return int(self._tick)

    @property
    def steps(self) -> int:
        """Integration sub-steps so far."""
        return int(self._steps)

    @property
    def status(self) -> str:
        """``running``, or how the run ended: ``reached``, ``collision``, ``stalled``,
        ``zeno`` or ``timeout``."""
        return self._status

    @property
    def termination(self) -> str:
        """Why the run ended (``t_max`` or ``max_steps`` for a timeout); "" while it runs."""
        return self._termination

    @property
    def done(self) -> bool:
        """The run has ended."""
        return self._status != RUNNING

    @property
    def reached(self) -> bool:
        return self._status == "reached"

    @property
    def clearance(self) -> float:
        """The body's gap to the true obstacles now, d(x, O_W) − r (negative: overlap)."""
        return float(self._clearance)

    @property
    def min_clearance(self) -> float:
        """The smallest :attr:`clearance` so far."""
        return float(min(self._rows.c))

    @property
    def collided(self) -> bool:
        return self.min_clearance < 0.0

    def _wrapped_heading(self) -> float:
        return float(np.mod(self._x[2] + math.pi, 2.0 * math.pi) - math.pi)

    # -- the path so far -------------------------------------------------------------------

    def arc(self) -> HybridArc:
        """The hybrid arc so far, target frame, as ``hybridnav run`` records it: a row per
        integration step and at each jump (a unicycle's x is the position, θ in
        ``heading``, u = (ν, ω))."""
        arc = self._rows.arc()
        if self._unicycle:
            from hybridnav.runner import _unicycle_arc

            return _unicycle_arc(arc, sampled=True)
        return arc

    def result(self) -> RunResult:
        """The run so far as a :class:`~hybridnav.runner.RunResult` (the fields of the
        ``hybridnav run --json`` entry; status ``running`` until it ends)."""
        from hybridnav.metrics import final_distance, min_clearance
        from hybridnav.runner import RunResult

        arc = self.arc()
        start = np.asarray(self._setup.initial_state[: self.scenario.dimension]) + self._target
        return RunResult(
            start=tuple(float(v) for v in start),
            status=self._status,
            final_distance=final_distance(arc),
            min_clearance=min_clearance(arc),
            time=float(arc.t[-1]),
            jumps=len(arc.jumps),
            path_length=arc.path_length,
            steps=self._steps,
            wall_time_s=self._wall,
            arc=arc,
            params=self._setup.params,
            neither_events=self._neither,
            termination=self._termination,
        )

    def plot(self, ax: Axes, *, legend: str | None = "auto") -> Any:
        """Draw the world and the path so far on ``ax`` (a 3D axes for a 3D scenario)
        with the library's figure styles (:func:`hybridnav.viz.plot_trajectories`,
        :func:`hybridnav.viz.plot_trajectories_3d`); returns their artists.  A run that
        ended elsewhere than at the target is marked as in ``hybridnav run``'s figures."""
        from hybridnav.viz import plot_trajectories, plot_trajectories_3d

        run, params, layers = self._plot_inputs()
        target = tuple(float(v) for v in self._target)
        if self.scenario.dimension == 3:
            if not hasattr(ax, "get_zlim"):
                raise TypeError(
                    "a 3D scenario is drawn on a 3D axes: fig.add_subplot(projection='3d')"
                )
            return plot_trajectories_3d(
                ax,
                self.scenario.world,
                [run],
                params,
                target,
                legend=legend if legend != "auto" else "right",
            )
        return plot_trajectories(
            ax, self.scenario.world, [run], params, target, legend=legend, layers=layers
        )

    def figure(self) -> Figure:
        """A new figure (Agg canvas, no pyplot) with :meth:`plot` drawn and a title
        giving the time, the mode and the status; save it with ``fig.savefig(path)``."""
        from hybridnav.viz import new_figure
        from hybridnav.viz._figure import trajectory_size

        if self.scenario.dimension == 3:
            fig = new_figure(9.5, 6.8)
            ax = fig.add_subplot(projection="3d")
        else:
            run, params, _ = self._plot_inputs()
            w, h = trajectory_size(
                self.scenario.world, [run], params, tuple(float(v) for v in self._target)
            )
            fig = new_figure(w, h)
            ax = fig.add_subplot()
        self.plot(ax)
        ax.set_title(
            f"{self.scenario.name}: t = {self._t:.2f} s, m = {self.mode}, {self._status}",
            fontsize=11,
        )
        return fig

    def _plot_inputs(self) -> tuple[Any, Any, tuple[str, ...]]:
        """The run to draw (a bare arc while running: no end marker), the parameters
        giving r, ra and γ, and the layers to outline."""
        from hybridnav.viz._protocols import RaLayer

        run: Any = self.result() if self.done else self.arc()
        params = self._setup.params
        if all(hasattr(params, k) for k in ("r", "ra", "gamma")):
            return run, params, ("ra", "ra+gamma")
        r = float(self.scenario.radius)
        return run, RaLayer(r=r, ra=r + float(self.scenario.safety_margin)), ("ra",)

    def __repr__(self) -> str:
        return (
            f"Simulation({self.scenario.name!r}, start={self.start_index}, t={self._t:.6g}, "
            f"mode={self.mode}, status={self._status!r})"
        )
