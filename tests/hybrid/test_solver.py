"""The hybrid solver on small systems whose solutions are known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.hybrid.solver import SolverConfig, simulate


class Line:
    """ẋ = (1, 0) in mode 0; jump set x1 ≥ a; the jump goes to mode 1, whose flow is 0."""

    def __init__(self, a: float, flow_set_overlap: bool = False) -> None:
        self.a = a
        self.overlap = flow_set_overlap

    def flow_map(self, x: np.ndarray, q: int) -> np.ndarray:
        return np.array((1.0, 0.0)) if q == 0 else np.array((0.0, 0.0))

    def in_flow_set(self, x: np.ndarray, q: int) -> bool:
        return q == 1 or x[0] <= self.a or self.overlap

    def in_jump_set(self, x: np.ndarray, q: int) -> bool:
        return q == 0 and x[0] >= self.a

    def jump_map(self, x: np.ndarray, q: int) -> int:
        return 1

    def mode(self, q: int) -> int:
        return q


class AlwaysJump:
    """Every state is in the jump set and the flow set: jump priority chatters forever."""

    def flow_map(self, x: np.ndarray, q: int) -> np.ndarray:
        return np.array((0.1, 0.0))

    def in_flow_set(self, x: np.ndarray, q: int) -> bool:
        return True

    def in_jump_set(self, x: np.ndarray, q: int) -> bool:
        return True

    def jump_map(self, x: np.ndarray, q: int) -> int:
        return 1 - q

    def mode(self, q: int) -> int:
        return q


class NeverFlow(AlwaysJump):
    """Jump set everywhere, flow set nowhere: even a dwell time cannot stop the jumps."""

    def in_flow_set(self, x: np.ndarray, q: int) -> bool:
        return False


def no_stop(x: np.ndarray) -> tuple[float, str | None]:
    return math.inf, None


def test_entry_into_the_jump_set_is_located_by_bisection() -> None:
    cfg = SolverConfig(t_max=2.0, dt=0.3, event_tolerance=1e-9)
    sol = simulate(Line(0.5), np.zeros(2), 0, cfg, no_stop)
    (jump,) = sol.arc.jumps
    assert jump.x[0] == pytest.approx(0.5, abs=2e-9)
    assert jump.x[0] >= 0.5
    assert jump.t == pytest.approx(0.5, abs=2e-9)
    # hybrid time domain: the jump appears as two rows with equal t and consecutive j
    i = jump.index
    assert sol.arc.t[i] == sol.arc.t[i + 1]
    assert sol.arc.j[i + 1] == sol.arc.j[i] + 1
    assert sol.arc.m[i] == 0 and sol.arc.m[i + 1] == 1
    assert sol.status == "timeout"
    assert sol.arc.t[-1] == pytest.approx(2.0)


def test_displacement_cap_bounds_every_step() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.5, max_displacement=0.01)
    sol = simulate(Line(10.0), np.zeros(2), 0, cfg, no_stop)
    steps = np.linalg.norm(np.diff(sol.arc.x, axis=0), axis=1)
    assert steps.max() <= 0.01 + 1e-12
    assert sol.steps >= 100


def test_jump_priority_chatter_ends_as_zeno() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.1, max_consecutive_jumps=5)
    sol = simulate(AlwaysJump(), np.zeros(2), 0, cfg, no_stop)
    assert sol.status == "zeno"
    assert len(sol.arc.jumps) == 6
    assert sol.arc.t[-1] == 0.0


def test_dwell_time_separates_jumps() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.01, dwell_time=0.1)
    sol = simulate(AlwaysJump(), np.zeros(2), 0, cfg, no_stop)
    assert sol.status == "timeout"
    times = np.array([e.t for e in sol.arc.jumps])
    assert len(times) == 10
    assert np.all(np.diff(times) >= 0.1 - 1e-12)
    # the dwell time is not overshot: jumps happen as soon as it runs out
    assert np.allclose(np.diff(times), 0.1, atol=1e-9)


def test_dwell_time_never_blocks_a_jump_outside_the_flow_set() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.01, dwell_time=0.5, max_consecutive_jumps=4)
    sol = simulate(NeverFlow(), np.zeros(2), 0, cfg, no_stop)
    assert sol.status == "zeno"


def test_flow_priority_flows_while_in_the_flow_set() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.01, priority="flow")
    sol = simulate(Line(0.5, flow_set_overlap=True), np.zeros(2), 0, cfg, no_stop)
    assert sol.arc.jumps == ()
    assert sol.arc.x[-1, 0] == pytest.approx(1.0)


def test_monitor_stops_the_run() -> None:
    def stop_at(x: np.ndarray) -> tuple[float, str | None]:
        return 0.0, ("reached" if x[0] >= 0.3 else None)

    sol = simulate(Line(10.0), np.zeros(2), 0, SolverConfig(t_max=5.0, dt=0.01), stop_at)
    assert sol.status == "reached"
    assert sol.arc.x[-1, 0] == pytest.approx(0.3, abs=0.011)


def test_rk4_is_fourth_order_on_a_rotation() -> None:
    class Rotation(Line):
        def flow_map(self, x: np.ndarray, q: int) -> np.ndarray:
            return np.array((-x[1], x[0]))

    errors = []
    for dt in (0.1, 0.05):
        sol = simulate(Rotation(1e9), np.array((1.0, 0.0)), 0, SolverConfig(1.0, dt), no_stop)
        errors.append(abs(sol.arc.x[-1, 0] - math.cos(1.0)))
    assert errors[0] / errors[1] > 12.0  # 2**4 = 16 for a fourth-order method


@pytest.mark.parametrize(
    "kwargs",
    [
        {"t_max": 0.0},
        {"dt": -1.0},
        {"dt": math.nan},
        {"priority": "sideways"},
        {"dwell_time": -0.1},
        {"max_jumps": 0},
        {"max_displacement": 0.0},
    ],
)
def test_bad_config_is_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(ValueError):
        SolverConfig(**kwargs)  # type: ignore[arg-type]


class SampledLine(Line):
    """Line with the split the sampled-data model needs: u from the controller, ẋ = u."""

    def control(self, x: np.ndarray, q: int) -> np.ndarray:
        return self.flow_map(x, q)

    def plant_rhs(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        return u


class SampledDecay(SampledLine):
    """u = −x held for a period: x_{k+1} = (1 − T) x_k exactly (zero-order hold)."""

    def control(self, x: np.ndarray, q: int) -> np.ndarray:
        return -x


def test_sampled_data_jumps_only_at_ticks() -> None:
    cfg = SolverConfig(t_max=2.0, dt=0.05, control_period=0.3)
    sol = simulate(SampledLine(0.5), np.zeros(2), 0, cfg, no_stop)
    (jump,) = sol.arc.jumps
    assert jump.t == pytest.approx(0.6)  # the first tick after x1 = 0.5 is crossed
    assert jump.x[0] == pytest.approx(0.6)
    assert sol.arc.t[-1] == pytest.approx(2.0)
    # integration steps never exceed dt and land on every tick
    assert np.diff(sol.arc.t).max() <= 0.05 + 1e-12
    assert np.any(np.isclose(sol.arc.t, 0.9))


def test_zero_order_hold_between_ticks() -> None:
    cfg = SolverConfig(t_max=1.0, dt=0.01, control_period=0.25)
    sol = simulate(SampledDecay(1e9), np.array((1.0, 0.0)), 0, cfg, no_stop)
    ticks = [np.argmin(abs(sol.arc.t - k * 0.25)) for k in range(5)]
    assert sol.arc.x[ticks, 0] == pytest.approx(0.75 ** np.arange(5))
    # the input is constant between ticks
    u = sol.arc.u[(sol.arc.t > 0.26) & (sol.arc.t < 0.49), 0]
    assert np.all(u == u[0])


def test_sampled_data_zeno_guard() -> None:
    class SampledChatter(AlwaysJump):
        def control(self, x: np.ndarray, q: int) -> np.ndarray:
            return np.zeros(2)

        def plant_rhs(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
            return u

    cfg = SolverConfig(t_max=1.0, dt=0.01, control_period=0.1, max_consecutive_jumps=3)
    sol = simulate(SampledChatter(), np.zeros(2), 0, cfg, no_stop)
    assert sol.status == "zeno"


class SampledStill(SampledLine):
    """u = 0 for ever: a run that never arrives, only t_max ends it."""

    def control(self, x: np.ndarray, q: int) -> np.ndarray:
        return np.zeros(2)


@pytest.mark.parametrize(("t_max", "period", "dt"), [(600.0, 0.1, 0.01), (599.9, 0.07, 0.013)])
def test_sampled_run_that_never_arrives_ends_at_t_max(
    t_max: float, period: float, dt: float
) -> None:
    # an accumulated t stopped at 599.9999999999993 and the tick loop spun for ever;
    # with time kept as counts the run ends exactly at t_max
    cfg = SolverConfig(t_max=t_max, dt=dt, control_period=period)
    sol = simulate(SampledStill(1e9), np.ones(2), 0, cfg, no_stop)
    assert sol.status == "timeout"
    assert sol.termination == "t_max"
    assert sol.arc.t[-1] == t_max
    assert np.all(np.diff(sol.arc.t) > 0.0)
    assert sol.steps == pytest.approx(t_max / min(dt, period), rel=0.5)


def test_continuous_run_ends_within_the_step_budget() -> None:
    cfg = SolverConfig(t_max=10.0, dt=0.01, max_steps=25)
    sol = simulate(Line(1e9), np.zeros(2), 0, cfg, no_stop)
    assert (sol.status, sol.termination, sol.steps) == ("timeout", "max_steps", 25)


def test_sampled_run_ends_within_the_step_budget() -> None:
    cfg = SolverConfig(t_max=10.0, dt=0.01, control_period=0.1, max_steps=25)
    sol = simulate(SampledStill(1e9), np.zeros(2), 0, cfg, no_stop)
    assert (sol.status, sol.termination) == ("timeout", "max_steps")
    assert sol.steps <= 25 + 10  # checked at ticks: at most one period over


@pytest.mark.parametrize("period", [None, 0.1])
def test_wall_clock_bound_ends_the_run(period: float | None) -> None:
    cfg = SolverConfig(t_max=1e6, dt=0.01, control_period=period, max_wall_time=1e-9)
    system = SampledStill(1e9) if period else Line(1e9)
    sol = simulate(system, np.zeros(2), 0, cfg, no_stop)
    assert (sol.status, sol.termination) == ("timeout", "max_wall_time")
    assert sol.arc.t[-1] < 1.0


def test_default_step_budget_scales_with_t_max_over_dt() -> None:
    assert SolverConfig(t_max=10.0, dt=0.01).step_budget == 20 * 1000 + 10_000


@pytest.mark.parametrize("kwargs", [{"max_wall_time": math.inf}, {"max_wall_time": 0.0},
                                    {"max_steps": 0}])
def test_bad_termination_bounds_are_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(ValueError):
        SolverConfig(**kwargs)  # type: ignore[arg-type]


def test_a_robot_standing_still_scans_again_at_every_tick() -> None:
    """The sampled-data model takes a new measurement at every tick even where the robot
    has not moved (a still robot's LiDAR keeps scanning, with new noise): the closed
    loop's observation cache is per tick, not per position."""
    from typing import Any

    from hybridnav.closed_loop import ClosedLoop
    from hybridnav.control.baselines import BaselineState, SingleModeController
    from hybridnav.geometry import Disk
    from hybridnav.perception.map2d import MapPerception
    from hybridnav.robots import SingleIntegrator
    from hybridnav.world import World

    class Still(SingleModeController):
        def flow(self, x: Any, q: Any, obs: Any) -> tuple[float, float]:
            return (0.0, 0.0)

    class Counted:
        def __init__(self, inner: MapPerception) -> None:
            self.inner, self.scans = inner, 0

        def observe(self, x: Any) -> Any:
            self.scans += 1
            return self.inner.observe(x)

    perception = Counted(MapPerception(World((Disk((3.0, 0.0), 1.0),))))
    system = ClosedLoop(Still(), perception, SingleIntegrator(None))  # type: ignore[arg-type]
    cfg = SolverConfig(t_max=1.0, dt=0.01, control_period=0.1, stall_window=None)
    sol = simulate(system, np.array([1.0, 1.0]), BaselineState(), cfg, lambda x: (1.0, None))
    assert np.all(sol.arc.x == [1.0, 1.0])
    assert perception.scans == 10  # the first tick's scan, then one per later tick
