"""A solver for hybrid systems H = (C, F, D, G) in the sense of §2.4 (Goebel et al.).

The state flows by the flow map while it is in the flow set and jumps by the jump map
when it is in the jump set; where both hold, jumps have priority by default (the thesis's
choice), or flows (``priority="flow"``: jump only once the flow set is left).  A dwell
time τ forbids a jump sooner than τ after the previous one — unless the state has left
the flow set, where it could not flow anyway (SPEC §5).

Continuous time model: fixed-step RK4 with the displacement per step capped, the mode
held during a step, and the entry into the jump set located by bisection on the set
predicate to within ``event_tolerance`` (in displacement), as event location does.

Sampled-data time model (``control_period`` set): what a robot does.  At every tick
t_k = kT the controller observes once (a scan per tick), jumps while the state is in the
jump set (Algorithm 1 checks J_0 and then J_m in one tick), computes u and holds it for
T (zero-order hold); the plant integrates in between in steps of at most dt, and the
monitor watches every step.  Jumps happen only at ticks.

Termination, like HyEQ's: ``reached``/``collision`` from the monitor, ``timeout`` at
``t_max`` (or, as a guard, after ``max_steps`` integration steps or ``max_wall_time``
seconds of wall clock: :attr:`Solution.termination` says which), ``zeno`` when more
than ``max_consecutive_jumps`` jumps happen without flowing in between or more than
``max_jumps`` in all, and ``stalled`` (SPEC §5: stuck at a non-target equilibrium) when
``stall_window`` is set and the state has stayed within ``stall_distance`` of one point
for ``stall_window`` seconds while farther than ``stall_radius`` from the target (the
origin) — see :class:`StallDetector`.

Every loop is bounded: the sampled-data model keeps time as counts (tick k, sub-step i:
t = kT + i·h, never a running float sum, which can stall just short of t_max), the
continuous model counts its steps against ``max_steps`` and ends at t_max to within
1e-12·t_max, bisection halves a bracket at most 64 times, and consecutive jumps are
bounded by ``max_consecutive_jumps``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any, Generic, Literal, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from hybridnav.hybrid.arc import HybridArc, JumpEvent

Q = TypeVar("Q")
Vec = NDArray[np.float64]


class HybridSystem(Protocol[Q]):
    """What the solver needs: flow map and set, jump map and set, a mode for the record."""

    def flow_map(self, x: Vec, q: Q) -> Vec:
        """ẋ = f(x, q)."""
        ...

    def in_flow_set(self, x: Vec, q: Q) -> bool:
        """(x, q) ∈ C."""
        ...

    def in_jump_set(self, x: Vec, q: Q) -> bool:
        """(x, q) ∈ D."""
        ...

    def jump_map(self, x: Vec, q: Q) -> Q:
        """q⁺ = g(x, q) (x is not changed by a jump in these controllers)."""
        ...

    def mode(self, q: Q) -> int:
        """The mode indicator recorded in the arc."""
        ...


class SampledSystem(HybridSystem[Q], Protocol[Q]):
    """A hybrid system split into a controller output u and a plant ẋ = f(x, u)."""

    def control(self, x: Vec, q: Q) -> Vec:
        """The input u the controller computes at a tick (held until the next)."""
        ...

    def plant_rhs(self, x: Vec, u: Vec) -> Vec:
        """ẋ = f(x, u)."""
        ...


DEFAULT_STALL_WINDOW = 10.0
"""T_w (s): how long a standstill must last to end a run as ``stalled``."""
DEFAULT_STALL_DISTANCE = 0.01
"""δ (m): the robot stands still when it stays within δ of one point."""
DEFAULT_MAX_WALL_TIME = 600.0
"""Wall-clock seconds after which a run ends ``timeout`` whatever its simulated time."""
STEP_BUDGET_FACTOR = 20
"""The default ``max_steps`` is this many times t_max/dt (plus 10,000): a displacement
cap or event location may shorten steps, but not on average by more than this."""
_WALL_CHECK_EVERY = 256
"""Integration steps between two reads of the wall clock."""


@dataclass(frozen=True)
class SolverConfig:
    """Settings of the simulation (SPEC §5)."""

    t_max: float = 600.0
    dt: float = 0.01
    max_displacement: float | None = None
    """Upper bound on ‖ẋ‖·h per step (None: only dt bounds the step)."""
    priority: Literal["jump", "flow"] = "jump"
    dwell_time: float = 0.0
    max_consecutive_jumps: int = 8
    max_jumps: int = 10_000
    event_tolerance: float = 1e-7
    """Displacement within which the entry into the jump set is located."""
    control_period: float | None = None
    """T of the sampled-data model (1/control_rate); None: the continuous model."""
    stall_window: float | None = None
    """T_w of the stall test (:class:`StallDetector`); None: no stall test."""
    stall_distance: float = DEFAULT_STALL_DISTANCE
    """δ of the stall test: a run is stalled once x stays within δ of one point for T_w."""
    stall_radius: float = 0.0
    """The stall test applies only where ‖x‖ > stall_radius (the target is the origin)."""
    max_wall_time: float = DEFAULT_MAX_WALL_TIME
    """Seconds of wall clock after which the run ends ``timeout`` (termination
    ``max_wall_time``)."""
    max_steps: int | None = None
    """Integration steps after which the run ends ``timeout`` (termination ``max_steps``);
    None: ``STEP_BUDGET_FACTOR``·⌈t_max/dt⌉ + 10,000."""

    def for_run(
        self,
        *,
        goal_tolerance: float,
        stall_window: float | None = DEFAULT_STALL_WINDOW,
        stall_distance: float = DEFAULT_STALL_DISTANCE,
        max_wall_time: float = DEFAULT_MAX_WALL_TIME,
        control_period: float | None = None,
    ) -> SolverConfig:
        """These settings with a run's bounds: the stall test (applied farther than
        max(goal_tolerance, 2δ) from the target), the wall-time bound and, when given,
        the sampled-data period."""
        return replace(
            self,
            control_period=self.control_period if control_period is None else control_period,
            stall_window=stall_window,
            stall_distance=stall_distance,
            stall_radius=max(goal_tolerance, 2.0 * stall_distance),
            max_wall_time=max_wall_time,
        )

    @property
    def step_budget(self) -> int:
        """The bound on integration steps (``max_steps`` or its default)."""
        if self.max_steps is not None:
            return self.max_steps
        return STEP_BUDGET_FACTOR * math.ceil(self.t_max / self.dt) + 10_000

    def __post_init__(self) -> None:
        if not (self.t_max > 0.0 and math.isfinite(self.t_max)):
            raise ValueError(f"t_max must be a finite number > 0, got {self.t_max!r}")
        if not (self.dt > 0.0 and math.isfinite(self.dt)):
            raise ValueError(f"dt must be a finite number > 0, got {self.dt!r}")
        if self.max_displacement is not None and not self.max_displacement > 0.0:
            raise ValueError("max_displacement must be > 0")
        if self.priority not in ("jump", "flow"):
            raise ValueError(f"priority must be 'jump' or 'flow', got {self.priority!r}")
        if not self.dwell_time >= 0.0:
            raise ValueError("dwell_time must be ≥ 0")
        if self.max_consecutive_jumps < 1 or self.max_jumps < 1:
            raise ValueError("max_consecutive_jumps and max_jumps must be ≥ 1")
        if not self.event_tolerance > 0.0:
            raise ValueError("event_tolerance must be > 0")
        if self.control_period is not None and not (
            self.control_period > 0.0 and math.isfinite(self.control_period)
        ):
            raise ValueError(f"control_period must be > 0, got {self.control_period!r}")
        if self.stall_window is not None and not (
            self.stall_window > 0.0 and math.isfinite(self.stall_window)
        ):
            raise ValueError(f"stall_window must be > 0 or None, got {self.stall_window!r}")
        if not (self.stall_distance > 0.0 and math.isfinite(self.stall_distance)):
            raise ValueError(f"stall_distance must be > 0, got {self.stall_distance!r}")
        if not self.stall_radius >= 0.0:
            raise ValueError(f"stall_radius must be ≥ 0, got {self.stall_radius!r}")
        if not (self.max_wall_time > 0.0 and math.isfinite(self.max_wall_time)):
            raise ValueError(
                f"max_wall_time must be a finite number > 0, got {self.max_wall_time!r}"
            )
        if self.max_steps is not None and self.max_steps < 1:
            raise ValueError(f"max_steps must be ≥ 1, got {self.max_steps!r}")


Monitor = Callable[[Vec], tuple[float, str | None]]
"""Called at every sample: returns (clearance, status to stop with, or None)."""


@dataclass(frozen=True)
class Solution(Generic[Q]):
    """A hybrid arc and how the simulation ended."""

    arc: HybridArc
    status: str
    steps: int
    neither_events: int
    """Samples at which the state was in neither the flow set nor the jump set."""
    wall_time_s: float
    termination: str = ""
    """Why the run ended: the status for reached/collision/zeno/stalled; for
    ``timeout`` one of ``t_max``, ``max_steps``, ``max_wall_time``."""


class ArcRecorder:
    """The rows of a hybrid arc as they are recorded, then the :class:`HybridArc` (the
    solvers and :class:`hybridnav.simulation.Simulation` record through it)."""

    def __init__(self) -> None:
        self.t: list[float] = []
        self.j: list[int] = []
        self.x: list[Vec] = []
        self.u: list[Vec] = []
        self.m: list[int] = []
        self.q: list[Any] = []
        self.c: list[float] = []
        self.jumps: list[JumpEvent] = []

    def add(self, t: float, j: int, x: Vec, u: Vec, m: int, q: Any, clearance: float) -> None:
        self.t.append(t)
        self.j.append(j)
        self.x.append(x.copy())
        self.u.append(u.copy())
        self.m.append(m)
        self.q.append(q)
        self.c.append(clearance)

    def jump(self, t: float, j: int, x: Vec, q_before: Any, q_after: Any) -> None:
        """A jump from the last recorded row."""
        self.jumps.append(JumpEvent(len(self.t) - 1, t, j, x.copy(), q_before, q_after))

    def arc(self) -> HybridArc:
        return HybridArc(
            t=np.asarray(self.t, dtype=float),
            j=np.asarray(self.j, dtype=np.int64),
            x=np.asarray(self.x, dtype=float),
            u=np.asarray(self.u, dtype=float),
            m=np.asarray(self.m, dtype=np.int64),
            q=tuple(self.q),
            clearance=np.asarray(self.c, dtype=float),
            jumps=tuple(self.jumps),
        )


class StallDetector:
    """The ``stalled`` status of SPEC §5: stuck at a non-target equilibrium.

    Speed ≈ 0 far from the target, read off the path rather than off u (a sampled-data
    robot can chatter round an equilibrium with a non-zero u at every tick): an anchor
    point a is kept and moved to x whenever ‖x − a‖ > δ; the run is stalled when x has
    stayed within δ of a for T_w seconds and ‖x‖ > stall_radius.  One comparison per
    step.  A law converging at rate κ (‖x(t)‖ = ‖x(0)‖e^{−κt}) moves ‖x‖(1 − e^{−κT_w})
    in a window, so it is never stalled where ‖x‖ > δ/(1 − e^{−κT_w}) (with the defaults
    T_w = 10 s, δ = 0.01 m and κ = 0.2: ‖x‖ > 0.012 m, inside the goal tolerance); a
    slower law needs a longer window or a smaller δ.
    """

    def __init__(self, window: float, distance: float, radius: float, t0: float, x0: Vec) -> None:
        self.window = window
        self.distance = distance
        self.radius = radius
        self._t = t0
        self._a = np.array(x0, dtype=float)

    def update(self, t: float, x: Vec) -> bool:
        """Record x at time t; True once the run is stalled."""
        d = x - self._a
        if math.sqrt(float(d @ d)) > self.distance:
            self._a = np.array(x, dtype=float)
            self._t = t
            return False
        return t - self._t >= self.window and math.sqrt(float(x @ x)) > self.radius


def _stall_detector(cfg: SolverConfig, x0: Vec) -> StallDetector | None:
    if cfg.stall_window is None:
        return None
    return StallDetector(cfg.stall_window, cfg.stall_distance, cfg.stall_radius, 0.0, x0)


def _rk4(system: HybridSystem[Q], x: Vec, q: Q, h: float, k1: Vec) -> Vec:
    k2 = system.flow_map(x + (0.5 * h) * k1, q)
    k3 = system.flow_map(x + (0.5 * h) * k2, q)
    k4 = system.flow_map(x + h * k3, q)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def simulate(
    system: HybridSystem[Q],
    x0: Vec,
    q0: Q,
    config: SolverConfig,
    monitor: Monitor,
    progress: Callable[[float], None] | None = None,
) -> Solution[Q]:
    """Solve the hybrid system from (x0, q0); the arc is recorded at every step and jump.

    With ``config.control_period`` set, ``system`` must also be a :class:`SampledSystem`
    and the sampled-data model runs (:func:`simulate_sampled`).
    """
    if config.control_period is not None:
        return simulate_sampled(system, x0, q0, config, monitor, progress)  # type: ignore[arg-type]
    wall0 = time.perf_counter()
    cfg = config
    x = np.array(x0, dtype=float)
    q = q0
    t = 0.0
    j = 0
    rows = ArcRecorder()
    last_jump_t = -math.inf
    consecutive = 0
    neither = 0
    steps = 0
    status = "timeout"
    termination = "t_max"
    next_report = 0.0
    budget = cfg.step_budget
    t_end = cfg.t_max * (1.0 - 1e-12)
    wall_deadline = wall0 + cfg.max_wall_time

    f = system.flow_map(x, q)
    clearance, stop = monitor(x)
    stall = _stall_detector(cfg, x)

    def record() -> None:
        rows.add(t, j, x, f, system.mode(q), q, clearance)

    record()
    # each pass flows one step or jumps once; jumps between two flows are bounded by
    # max_consecutive_jumps, so budget·(max_consecutive_jumps + 1) passes bound the loop
    for _ in range(budget * (cfg.max_consecutive_jumps + 1) + 1):
        if stop is not None:
            status = stop
            termination = stop
            break
        if t >= t_end:
            break
        if steps >= budget:
            termination = "max_steps"
            break
        if steps % _WALL_CHECK_EVERY == 0 and time.perf_counter() > wall_deadline:
            termination = "max_wall_time"
            break
        in_jump = system.in_jump_set(x, q)
        in_flow = True
        blocked_by_dwell = False
        if in_jump:
            in_flow = system.in_flow_set(x, q)
            if cfg.priority == "jump":
                allowed = (t - last_jump_t >= cfg.dwell_time) or not in_flow
                blocked_by_dwell = not allowed
            else:
                allowed = not in_flow
            if allowed:
                q_after = system.jump_map(x, q)
                rows.jump(t, j, x, q, q_after)
                q = q_after
                j += 1
                consecutive += 1
                last_jump_t = t
                f = system.flow_map(x, q)
                record()
                if consecutive > cfg.max_consecutive_jumps or len(rows.jumps) > cfg.max_jumps:
                    status = "zeno"
                    termination = "zeno"
                    break
                continue
        elif not system.in_flow_set(x, q):
            neither += 1

        # -- flow for one step ----------------------------------------------------------
        h = min(cfg.dt, cfg.t_max - t)
        speed = float(math.sqrt(float(f @ f)))
        if cfg.max_displacement is not None and speed * h > cfg.max_displacement:
            h = cfg.max_displacement / speed
        if blocked_by_dwell:
            # stop exactly when the dwell time runs out, so the jump happens on time
            h = min(h, max(last_jump_t + cfg.dwell_time - t, 1e-12))
        x_new = _rk4(system, x, q, h, f)
        if not in_jump and system.in_jump_set(x_new, q):
            lo, hi = 0.0, h
            for _halving in range(64):
                if not ((hi - lo) * speed > cfg.event_tolerance and hi - lo > 1e-15):
                    break
                mid = 0.5 * (lo + hi)
                x_mid = _rk4(system, x, q, mid, f)
                if system.in_jump_set(x_mid, q):
                    hi = mid
                    x_new = x_mid
                else:
                    lo = mid
            h = hi
        x = x_new
        t += h
        steps += 1
        consecutive = 0
        f = system.flow_map(x, q)
        clearance, stop = monitor(x)
        if stop is None and stall is not None and stall.update(t, x):
            stop = "stalled"
        record()
        if progress is not None and t >= next_report:
            progress(t)
            next_report = t + 0.01 * cfg.t_max
    else:
        termination = "max_steps"
    if stop is not None and status != stop:
        # the monitor stopped on the very last pass
        status = stop
        termination = stop

    arc = rows.arc()
    return Solution(arc, status, steps, neither, time.perf_counter() - wall0, termination)


def tick_substeps(
    tick: int, n_ticks: int, period: float, cfg: SolverConfig
) -> tuple[float, float, int, float]:
    """(start, end, number of RK4 sub-steps, their length h ≤ dt) of tick ``tick`` of the
    sampled-data model: tick k holds u on [kT, (k + 1)T], the last one ends at t_max."""
    t_start = tick * period
    t_stop = cfg.t_max if tick == n_ticks - 1 else (tick + 1) * period
    n_sub = max(1, math.ceil((t_stop - t_start) / cfg.dt - 1e-9))
    return t_start, t_stop, n_sub, (t_stop - t_start) / n_sub


def rk4_held(rhs: Callable[[Vec, Vec], Vec], x: Vec, u: Vec, h: float) -> Vec:
    """One RK4 step of ẋ = rhs(x, u) with the input u held."""
    k1 = rhs(x, u)
    k2 = rhs(x + (0.5 * h) * k1, u)
    k3 = rhs(x + (0.5 * h) * k2, u)
    k4 = rhs(x + h * k3, u)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def simulate_sampled(
    system: SampledSystem[Q],
    x0: Vec,
    q0: Q,
    config: SolverConfig,
    monitor: Monitor,
    progress: Callable[[float], None] | None = None,
) -> Solution[Q]:
    """The sampled-data model: observe, jump and compute u at each tick, hold u for T."""
    if config.control_period is None:
        raise ValueError("simulate_sampled needs config.control_period")
    wall0 = time.perf_counter()
    cfg = config
    period = cfg.control_period
    assert period is not None
    x = np.array(x0, dtype=float)
    q = q0
    t = 0.0
    j = 0
    rows = ArcRecorder()
    last_jump_t = -math.inf
    neither = 0
    steps = 0
    status = "timeout"
    termination = "t_max"
    next_report = 0.0
    u = system.control(x, q)
    new_scan = getattr(system, "new_scan", None)
    clearance, stop = monitor(x)
    stall = _stall_detector(cfg, x)
    wall_deadline = wall0 + cfg.max_wall_time
    budget = cfg.step_budget
    # time as counts: tick k starts at kT; the last tick ends at t_max exactly
    n_ticks = max(1, math.ceil(cfg.t_max / period - 1e-9))

    def record() -> None:
        rows.add(t, j, x, u, system.mode(q), q, clearance)

    record()
    for tick in range(n_ticks):
        if stop is not None:
            break
        if steps >= budget:
            termination = "max_steps"
            break
        if time.perf_counter() > wall_deadline:
            termination = "max_wall_time"
            break
        # -- the tick: jump while in the jump set, then compute and hold u -------------
        if tick > 0 and new_scan is not None:
            new_scan()  # a robot that stood still scans again: new noise, new dropouts
        consecutive = 0
        zeno = False
        while system.in_jump_set(x, q):
            in_flow = system.in_flow_set(x, q)
            if cfg.priority == "jump":
                allowed = (t - last_jump_t >= cfg.dwell_time) or not in_flow
            else:
                allowed = not in_flow
            if not allowed:
                break
            q_after = system.jump_map(x, q)
            rows.jump(t, j, x, q, q_after)
            q = q_after
            j += 1
            consecutive += 1
            last_jump_t = t
            u = system.control(x, q)
            record()
            if consecutive > cfg.max_consecutive_jumps or len(rows.jumps) > cfg.max_jumps:
                zeno = True
                break
        if zeno:
            status = "zeno"
            termination = "zeno"
            break
        if not system.in_flow_set(x, q) and not system.in_jump_set(x, q):
            neither += 1
        u = system.control(x, q)
        # -- hold u until the next tick, integrating the plant -------------------------
        t_start, t_stop, n_sub, h = tick_substeps(tick, n_ticks, period, cfg)
        for i in range(1, n_sub + 1):
            x = rk4_held(system.plant_rhs, x, u, h)
            t = t_stop if i == n_sub else t_start + i * h
            steps += 1
            clearance, stop = monitor(x)
            if stop is None and stall is not None and stall.update(t, x):
                stop = "stalled"
            record()
            if stop is not None:
                break
        if progress is not None and t >= next_report:
            progress(t)
            next_report = t + 0.01 * cfg.t_max
    if stop is not None:
        status = stop
        termination = stop
    arc = rows.arc()
    return Solution(arc, status, steps, neither, time.perf_counter() - wall0, termination)
