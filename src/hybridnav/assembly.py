"""One assembler: from a loaded scenario and one of its starts to what the run needs.

A run needs the controller family's parameters for the start, the controller, the
perception the scenario's ``sensing`` asks for (the exact map, the family's map such as
chapter 4's reshaped one, or a simulated LiDAR read through the family's scan
perception), and the solver settings.  This module is the one place that builds them:
``hybridnav run`` (:func:`hybridnav.runner.run_scenario`), campaigns (which run the
scenario of each of their runs), ``hybridnav sim``, the figures of ``reproduce`` and the
comparisons call it, so that what a scenario means is decided once.

The parameters of every start are derived once, when the scenario is loaded
(:attr:`hybridnav.scenario.Scenario.start_params`); a scenario built in code without them
has them derived here, by the same rule.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.control.registry import ControllerFamily, family

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from hybridnav.closed_loop import ClosedLoop
    from hybridnav.hybrid.compiled import CompiledLaw
    from hybridnav.hybrid.solver import SolverConfig
    from hybridnav.perception.base import Perception
    from hybridnav.scenario import Scenario, SensingSpec
    from hybridnav.sensors.lidar2d import Lidar2D
    from hybridnav.world import World

__all__ = [
    "RunSetup",
    "assemble",
    "compiled_law",
    "controller_overrides",
    "exact_map",
    "lidar_2d",
    "map_perception",
    "perception_for",
    "scan_perception_2d",
    "smoothing_beams",
    "start_params",
]


def controller_overrides(scenario: Scenario) -> dict[str, Any]:
    """The controller keys of the scenario with its sensing's implied defaults added."""
    fam = family(scenario.controller_type)
    return fam.overrides_for(
        scenario.controller_params, scenario.sensing.type, scenario.sensing.noise_std
    )


def start_params(scenario: Scenario, index: int) -> Any:
    """The family's parameters for start ``index`` (target frame): the ones the loader
    derived, or derived now by the same rule for a scenario built in code."""
    kept = scenario.start_params
    if kept and scenario.start_params_key == scenario.params_key():
        return kept[index]
    fam = family(scenario.controller_type)
    return fam.params_for_start(
        scenario.world,
        scenario.radius,
        scenario.safety_margin,
        controller_overrides(scenario),
        scenario.starts_centered[index],
    )


def smoothing_beams(smoothing: int | None, noise_std: float) -> int:
    """The scan smoothing asked for: ``smoothing`` if given, else 5 beams with range
    noise and none without (see ScanPerception.smoothing_beams)."""
    if smoothing is not None:
        return int(smoothing)
    return 5 if noise_std > 0.0 else 1


def scan_perception_2d(
    fam: ControllerFamily, params: Any, smoothing: int | None, noise_std: float
) -> Any:
    """What the family's controller reads from one 2D scan: its own scan perception
    (chapter 4's virtual ring, the baselines' obstacle list), else chapter 3's
    :class:`~hybridnav.perception.scan2d.ScanPerception`."""
    beams = smoothing_beams(smoothing, noise_std)
    if fam.scan_perception is not None:
        return fam.scan_perception(params, beams)
    from hybridnav.perception.scan2d import ScanPerception

    return ScanPerception(
        params.r, params.rs, params.gamma, smoothing_beams=beams, noise_std=noise_std
    )


def lidar_2d(sensing: SensingSpec) -> Lidar2D:
    """The simulated 2D LiDAR of a ``sensing: lidar`` section."""
    from hybridnav.sensors.lidar2d import Lidar2D

    assert sensing.range is not None
    return Lidar2D(
        range=sensing.range,
        resolution_deg=sensing.resolution_deg if sensing.resolution_deg is not None else 1.0,
        noise_std=sensing.noise_std,
        dropout=sensing.dropout,
    )


def perception_for(scenario: Scenario, params: Any, index: int) -> Perception | None:
    """The perception a scenario's ``sensing`` asks for, for the run of start ``index``.

    ``map``: None (the run reads :func:`map_perception`: the family's map, else the
    exact map).
    ``lidar``: a simulated 2D LiDAR on the true world, scan by scan, with its own random
    stream seeded by (seed, index), so every start is reproducible on its own and runs do
    not share noise; in 3D a simulated 3D range sensor
    (:class:`~hybridnav.sensors.lidar3d.Lidar3D`) and
    :class:`~hybridnav.perception.scan3d.ScanPerception3D`, the same way.
    """
    sens = scenario.sensing
    if sens.type == "map":
        return None
    if sens.type == "lidar" and scenario.dimension == 2:
        from hybridnav.perception.scan2d import SimulatedScanPerception

        rng = np.random.default_rng([sens.seed, index])
        fam = family(scenario.controller_type)
        processing = scan_perception_2d(fam, params, sens.smoothing_beams, sens.noise_std)
        return SimulatedScanPerception(scenario.world, lidar_2d(sens), processing, rng)
    if sens.type == "lidar" and scenario.dimension == 3:  # chapter 5, Algorithm 5
        from hybridnav.perception.scan3d import (
            DEFAULT_AZIMUTH_RESOLUTION_DEG,
            DEFAULT_ELEVATION_RESOLUTION_DEG,
            ScanPerception3D,
            SimulatedScanPerception3D,
        )
        from hybridnav.sensors.lidar3d import Lidar3D

        assert sens.range is not None
        lidar3d = Lidar3D(
            range=sens.range,
            azimuth_resolution_deg=(
                sens.resolution_deg
                if sens.resolution_deg is not None
                else DEFAULT_AZIMUTH_RESOLUTION_DEG
            ),
            elevation_resolution_deg=(
                sens.elevation_resolution_deg
                if sens.elevation_resolution_deg is not None
                else DEFAULT_ELEVATION_RESOLUTION_DEG
            ),
            noise_std=sens.noise_std,
            dropout=sens.dropout,
        )
        rng = np.random.default_rng([sens.seed, index])
        cloud_perception = ScanPerception3D(params.r, params.rs, params.gamma)
        return SimulatedScanPerception3D(scenario.world, lidar3d, cloud_perception, rng)
    raise ValueError(f"no perception for sensing {sens.type!r} in {scenario.dimension}D")


def exact_map(world: World) -> Perception:
    """The exact map of a world: the perception of a ``sensing: map`` run whose family
    reads the world itself (chapters 3 and 5)."""
    if world.dimension == 3:
        from hybridnav.perception.map3d import MapPerception3D

        return MapPerception3D(world)
    from hybridnav.perception.map2d import MapPerception

    return MapPerception(world)


def map_perception(fam: ControllerFamily, world: World, params: Any) -> Perception:
    """What the family's controller reads from a map: its own map perception (chapter
    4's reshaped map M(O_W, α), the baselines' obstacle list), else the exact map."""
    if fam.map_perception is not None:
        return fam.map_perception(world, params)
    return exact_map(world)


@dataclass(frozen=True)
class RunSetup:
    """Everything one run of a scenario needs, assembled once (target frame)."""

    family: ControllerFamily
    params: Any
    """The family's parameters for the start (derived and checked when loading)."""
    controller: Any
    """The family's :class:`~hybridnav.control.base.HybridController`, or for a
    ``model: unicycle`` robot the :class:`~hybridnav.control.unicycle.UnicycleController`
    driving it."""
    perception: Perception
    """What the controller reads: the family's map, or a simulated sensor on the world."""
    plant: Any
    """:class:`~hybridnav.robots.SingleIntegrator` or :class:`~hybridnav.robots.Unicycle`."""
    solver: SolverConfig
    """The family's solver settings with the scenario's time model and run bounds."""
    initial_state: NDArray[np.float64]
    """The simulated state at t = 0: the start x(0), or the pose (x(0), θ(0))."""
    goal_tolerance: float
    compiled: CompiledLaw | None = None
    """The family's compiled law for this run (:mod:`hybridnav.hybrid.compiled`), None:
    the Python reference solver runs it."""

    @property
    def start(self) -> tuple[float, ...]:
        """x(0), in the target frame."""
        return tuple(float(v) for v in self.initial_state[: self.family.dimension])

    def closed_loop(self) -> ClosedLoop:
        """The hybrid system the solver integrates: plant, controller and perception."""
        from hybridnav.closed_loop import ClosedLoop, UnicycleClosedLoop
        from hybridnav.control.unicycle import UnicycleController

        if isinstance(self.controller, UnicycleController):
            return UnicycleClosedLoop(self.controller, self.perception, self.plant)
        return ClosedLoop(self.controller, self.perception, self.plant)


def assemble(scenario: Scenario, index: int) -> RunSetup:
    """The :class:`RunSetup` of start ``index`` of ``scenario``."""
    from hybridnav.robots import SingleIntegrator, Unicycle

    fam = family(scenario.controller_type)
    params = start_params(scenario, index)
    sim = scenario.simulation
    controller: Any = fam.make_controller(params)
    x0 = [float(v) for v in scenario.starts_centered[index]]
    plant: Any
    if scenario.model == "unicycle":
        from hybridnav.control.unicycle import UnicycleController, UnicycleParams

        up = scenario.unicycle if scenario.unicycle is not None else UnicycleParams()
        controller = UnicycleController(controller, up)
        plant = Unicycle(up.max_speed, up.max_turn_rate)
        s0 = np.array([*x0, float(scenario.heading)])
    else:
        plant = SingleIntegrator(scenario.max_speed)
        s0 = np.array(x0)
    sensed = perception_for(scenario, params, index)
    perception = sensed if sensed is not None else map_perception(fam, scenario.world, params)
    return RunSetup(
        family=fam,
        params=params,
        controller=controller,
        perception=perception,
        plant=plant,
        solver=fam.solver_config(params, sim.t_max, sim.dt).for_run(
            goal_tolerance=sim.goal_tolerance,
            stall_window=sim.stall_window,
            stall_distance=sim.stall_distance,
            max_wall_time=sim.max_wall_time,
            control_period=None if sim.control_rate is None else 1.0 / sim.control_rate,
        ),
        initial_state=s0,
        goal_tolerance=sim.goal_tolerance,
        compiled=(
            compiled_law(fam, params, scenario.world, perception)
            if scenario.model == "single_integrator" and sim.control_rate is None
            else None
        ),
    )


def compiled_law(
    fam: ControllerFamily, params: Any, world: World, perception: Perception
) -> CompiledLaw | None:
    """The family's compiled law for a continuous-time single-integrator run reading
    ``perception``, None where it has none (or ``HYBRIDNAV_ENGINE=python``)."""
    from hybridnav.hybrid.compiled import engine

    if fam.compiled_law is None or engine() == "python":
        return None
    from hybridnav.control.registry import load_reference

    law: CompiledLaw | None = load_reference(fam.compiled_law)(params, world, perception)
    return law
