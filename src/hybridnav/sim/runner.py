"""Scenario files in the physics simulation (``hybridnav sim``).

A scenario runs here when it is 2D, its robot is ``model: unicycle`` and its sensing is
``lidar``: the controller family's parameters are derived for each start exactly as
``hybridnav run`` derives them, the controller is wrapped in
:class:`~hybridnav.control.unicycle.UnicycleController` with the scenario's
:class:`~hybridnav.control.unicycle.UnicycleParams`, and the family's scan perception
(the virtual ring for chapter 4) reads the simulated LiDAR.  The robot is the
Turtlebot3 Burger (:class:`~hybridnav.sim.model.Turtlebot3Burger`) with the scenario's
radius and limits.  The LiDAR and the controller run at ``simulation.control_rate`` Hz
(5 Hz when the file leaves it out: the thesis's §4.7.1 rate); each start's noise comes
from its own stream seeded by (sensing.seed, start index), as in ``hybridnav run``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.control.registry import family
from hybridnav.control.unicycle import UnicycleParams, unicycle_check
from hybridnav.errors import HybridnavError
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sim.model import Turtlebot3Burger
from hybridnav.sim.run import PhysicsConfig, PhysicsRun, PhysicsSim
from hybridnav.world import World

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario

__all__ = [
    "DEFAULT_SCAN_RATE",
    "PhysicsResult",
    "physics_config",
    "run_in_world",
    "run_physics_scenario",
    "run_physics_start",
]

DEFAULT_SCAN_RATE = 5.0
"""Hz: the LiDAR and control rate when a scenario sets no ``control_rate`` (§4.7.1)."""


@dataclass(frozen=True)
class PhysicsResult:
    """All the physics runs of one scenario."""

    name: str
    runs: tuple[PhysicsRun, ...]

    @property
    def all_ok(self) -> bool:
        """Every run reached the target with no contact (exit status 0)."""
        return all(r.ok for r in self.runs)

    @property
    def min_clearance(self) -> float:
        return min((r.min_clearance for r in self.runs), default=math.nan)

    @property
    def contacts(self) -> int:
        return sum(r.contacts for r in self.runs)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "scenario": self.name,
            "all_reached": all(r.reached for r in self.runs),
            "any_collision": any(r.collided for r in self.runs),
            "contacts": self.contacts,
            "min_clearance": self.min_clearance,
            "runs": [r.to_json_dict() for r in self.runs],
        }


def check_runnable(scenario: Scenario, label: str | None = None) -> None:
    """Refuse (HybridnavError) a scenario the physics simulation cannot run; ``label``
    names it in the message (default: its file, else its name)."""
    where = label if label is not None else (scenario.source or scenario.name)
    if scenario.dimension != 2:
        raise HybridnavError(f"{where}: the physics simulation runs 2D scenarios only")
    if scenario.model != "unicycle" or scenario.unicycle is None:
        raise HybridnavError(
            f"{where}: robot.model: the physics simulation drives a unicycle (Turtlebot3); "
            f"set robot.model: unicycle (got {scenario.model})"
        )
    if scenario.sensing.type != "lidar":
        raise HybridnavError(
            f"{where}: sensing.type: the physics simulation senses with its LiDAR; set "
            f"sensing.type: lidar (got {scenario.sensing.type})"
        )
    fam = family(scenario.controller_type)
    if fam.dimension != 2:
        raise HybridnavError(f"{where}: controller.type: {scenario.controller_type} is not 2D")


def physics_config(scenario: Scenario, timestep: float = 0.005) -> PhysicsConfig:
    """The physics settings of a scenario: t_max, goal tolerance, stall test and the
    scan rate (``control_rate`` or 5 Hz) from its ``simulation`` block."""
    sim = scenario.simulation
    rate = sim.control_rate if sim.control_rate is not None else DEFAULT_SCAN_RATE
    return PhysicsConfig(
        timestep=timestep,
        scan_rate=float(rate),
        t_max=sim.t_max,
        goal_tolerance=sim.goal_tolerance,
        stall_window=sim.stall_window,
        stall_distance=sim.stall_distance,
    )


def robot_of(scenario: Scenario) -> Turtlebot3Burger:
    """The Burger with the scenario's radius and the unicycle's limits."""
    u = scenario.unicycle
    try:
        return Turtlebot3Burger(
            radius=scenario.radius, max_speed=u.max_speed, max_turn_rate=u.max_turn_rate
        )
    except ValueError as e:
        raise HybridnavError(f"robot: no Turtlebot3 model for this robot: {e}") from None


def run_physics_start(
    scenario: Scenario,
    index: int,
    config: PhysicsConfig | None = None,
    *,
    keep_records: bool = True,
    progress: Callable[[float], None] | None = None,
) -> PhysicsRun:
    """The physics run of start ``index`` of a scenario (see the module docstring)."""
    from hybridnav.assembly import lidar_2d, start_params

    check_runnable(scenario)
    sens = scenario.sensing
    return run_in_world(
        scenario.world,
        scenario.starts_centered[index],
        scenario.heading,
        controller_type=scenario.controller_type,
        overrides=scenario.controller_params,
        safety_margin=scenario.safety_margin,
        params=start_params(scenario, index),
        robot=robot_of(scenario),
        unicycle=scenario.unicycle,
        lidar=lidar_2d(sens),
        smoothing=sens.smoothing_beams,
        rng=np.random.default_rng([sens.seed, index]),
        config=config if config is not None else physics_config(scenario),
        offset=scenario.target,
        keep_records=keep_records,
        progress=progress,
    )


def run_in_world(
    world: World,
    start: Sequence[float],
    heading: float,
    *,
    controller_type: str,
    overrides: Mapping[str, Any],
    lidar: Lidar2D,
    rng: np.random.Generator,
    safety_margin: float | None = None,
    robot: Turtlebot3Burger | None = None,
    unicycle: UnicycleParams | None = None,
    smoothing: int | None = None,
    config: PhysicsConfig | None = None,
    offset: Sequence[float] = (0.0, 0.0),
    keep_records: bool = True,
    progress: Callable[[float], None] | None = None,
    params: Any = None,
) -> PhysicsRun:
    """One physics run in ``world`` (target frame) from ``start`` with ``heading``.

    ``params``: the family's parameters for the start when the caller has them (a
    loaded scenario keeps them, :mod:`hybridnav.assembly`); None derives them here.

    The controller family's parameters are derived for the start from ``overrides`` (the
    scenario's ``controller`` keys; the LiDAR's sensing defaults added) and the robot's
    radius, exactly as ``hybridnav run`` does (ParameterError when a rule fails); the
    unicycle's landing-layer rule (:func:`~hybridnav.control.unicycle.unicycle_check` at
    the scan rate) is checked as the scenario loader checks it; the 2D controller drives
    the robot through
    :class:`~hybridnav.control.unicycle.UnicycleController` (default limits: the
    robot's), reading the family's scan perception with ``smoothing`` beams (None: 5
    with noise, 1 without).
    """
    from hybridnav.assembly import scan_perception_2d
    from hybridnav.control.unicycle import UnicycleController

    rb = robot if robot is not None else Turtlebot3Burger()
    up = (
        unicycle
        if unicycle is not None
        else UnicycleParams(max_speed=rb.max_speed, max_turn_rate=rb.max_turn_rate)
    )
    fam = family(controller_type)
    if fam.dimension != 2:
        raise HybridnavError(f"controller.type: {controller_type} is not a 2D controller")
    given = dict(overrides)
    if params is None:
        fam_overrides = fam.overrides_for(given, "lidar", lidar.noise_std)
        params = fam.params_for_start(world, rb.radius, safety_margin, fam_overrides, start)
    cfg = config if config is not None else PhysicsConfig()
    unicycle_check(params, up, cfg.scan_rate)
    perception = scan_perception_2d(fam, params, smoothing, lidar.noise_std)
    controller = UnicycleController(fam.make_controller(params), up)
    sim = PhysicsSim(world, (float(start[0]), float(start[1]), float(heading)), lidar, rb, cfg)
    run = sim.run(
        controller,
        perception,
        rng,
        offset=offset,
        keep_records=keep_records,
        progress=progress,
    )
    return replace(run, params=params)


def run_physics_scenario(
    scenario: Scenario,
    config: PhysicsConfig | None = None,
    *,
    keep_records: bool = True,
    progress: Callable[[float, float], None] | None = None,
) -> PhysicsResult:
    """Every start of a scenario in the physics simulation; ``progress(done, total)``
    counts runs (fractional)."""
    check_runnable(scenario)
    cfg = config if config is not None else physics_config(scenario)
    n = len(scenario.starts)
    runs = []
    for i in range(n):

        def report(t: float, i: int = i) -> None:
            if progress is not None:
                progress(i + min(t / cfg.t_max, 1.0), float(n))

        runs.append(run_physics_start(scenario, i, cfg, keep_records=keep_records, progress=report))
        if progress is not None:
            progress(float(i + 1), float(n))
    return PhysicsResult(scenario.name, tuple(runs))
