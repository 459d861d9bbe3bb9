"""A controller family from outside hybridnav: the target's gradient law with a brake.

u = −k·x·min(1, ρ/β), ρ = d(x, O_W) − ra: far from the obstacles the robot moves
straight to the target at speed k‖x‖, and within β of D_ra it slows down in proportion
to ρ, so in continuous time it never reaches D_ra.  It has one mode and no jump; behind
an obstacle it stops (status ``stalled``), which is what a controller without the
thesis's hybrid feedback does.

Everything hybridnav needs of the family is declared here, in the package's own module:
its keys (:mod:`hybridnav.control.keys`), the parameter rules, the controller and the
solver settings.  The entry point ``braked_gradient_2d`` in pyproject.toml makes it a
``controller.type``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.baselines import SingleModeController
from hybridnav.control.keys import Key, key_names
from hybridnav.control.registry import ControllerFamily
from hybridnav.errors import ParameterError
from hybridnav.hybrid.solver import SolverConfig

NAME = "braked_gradient_2d"

KEYS = (
    Key(
        "safety_margin",
        "rs",
        "positive",
        default="0.1",
        rule="> 0",
        meaning="the margin kept beyond the robot's radius: ra = r + rs",
        unit="m",
    ),
    Key(
        "gain",
        "k",
        "positive",
        default="0.5",
        rule="> 0",
        meaning="the gain of u = −k·x",
        unit="1/s",
    ),
    Key(
        "brake",
        "β",
        "positive",
        default="0.5",
        rule="> 0",
        meaning="the distance beyond ra within which the robot slows down",
        unit="m",
    ),
)


@dataclass(frozen=True)
class BrakedParams:
    r: float
    rs: float
    gain: float
    brake: float

    @property
    def ra(self) -> float:
        return self.r + self.rs


class BrakedGradient(SingleModeController):
    """u = −k·x·min(1, ρ/β)."""

    def __init__(self, params: BrakedParams) -> None:
        self.params = params

    def flow(self, x: NDArray[np.float64], q: Any, obs: Any) -> tuple[float, float]:
        p = self.params
        rho = obs.d - p.ra
        brake = 1.0 if not math.isfinite(rho) else min(1.0, max(0.0, rho / p.brake))
        return (-p.gain * brake * float(x[0]), -p.gain * brake * float(x[1]))


def _positive(key: str, overrides: Mapping[str, Any], default: float) -> float:
    v = float(overrides.get(key, default))
    if not (math.isfinite(v) and v > 0.0):
        raise ParameterError(key, f"must be a finite number > 0, got {v!r}")
    return v


def params_for_start(
    world: Any,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> BrakedParams:
    unknown = set(overrides) - key_names(KEYS)
    if unknown:
        key = sorted(unknown)[0]
        raise ParameterError(
            key, f"unknown key for {NAME}; known: {', '.join(sorted(key_names(KEYS)))}"
        )
    rs = 0.1 if safety_margin is None else safety_margin
    p = BrakedParams(
        radius, rs, _positive("gain", overrides, 0.5), _positive("brake", overrides, 0.5)
    )
    d = world.scene.clearance(float(start[0]), float(start[1]))
    if not d > p.ra:
        raise ParameterError(
            "robot.start", f"the start is {d:.6g} from an obstacle, closer than ra = {p.ra:.6g}"
        )
    return p


def check_report(
    world: Any,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    p = params_for_start(world, radius, safety_margin, overrides, starts[0])
    return {
        "controller": NAME,
        "values": {"safety_margin": p.rs, "ra": p.ra, "gain": p.gain, "brake": p.brake},
    }


def solver_config(params: BrakedParams, t_max: float, dt: float) -> SolverConfig:
    return SolverConfig(t_max=t_max, dt=dt)


def sampled_data_check(
    params: BrakedParams,
    world: Any,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """A held u moves the robot at most k·max‖x(0)‖·T per period: below rs."""
    v = params.gain * max(math.hypot(s[0], s[1]) for s in starts)
    if max_speed is not None:
        v = min(v, max_speed)
    if not v / control_rate < params.rs:
        raise ParameterError(
            "simulation.control_rate",
            f"the robot can move {v / control_rate:.3g} m per period, "
            f"not below rs = {params.rs:.3g}",
        )


def family() -> ControllerFamily:
    """The family the entry point ``braked_gradient_2d`` names."""
    return ControllerFamily(
        name=NAME,
        dimension=2,
        params_for_start=params_for_start,
        check_report=check_report,
        make_controller=BrakedGradient,
        solver_config=solver_config,
        sampled_data_check=sampled_data_check,
        keys=KEYS,
        summary="a plug-in: the target's gradient law with a brake near obstacles",
    )
