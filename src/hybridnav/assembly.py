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

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.control.registry import ControllerFamily, family

if TYPE_CHECKING:
    from hybridnav.perception.base import Perception
    from hybridnav.scenario import Scenario, SensingSpec
    from hybridnav.sensors.lidar2d import Lidar2D

__all__ = [
    "RunSetup",
    "assemble",
    "controller_overrides",
    "lidar_2d",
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

    ``map``: None (the runner uses the family's map perception, else the exact map).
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


@dataclass(frozen=True)
class RunSetup:
    """Everything one run of a scenario needs, assembled once (target frame)."""

    family: ControllerFamily
    params: Any
    start: tuple[float, ...]
    perception: Perception | None
    """None: the family's map perception (or the exact map), built by the runner."""
    run_options: Mapping[str, Any]
    """The simulation settings the runner's start functions take (t_max, dt, the goal
    tolerance, the time model, the stall test, the wall-time bound, the target offset)."""


def assemble(scenario: Scenario, index: int) -> RunSetup:
    """The :class:`RunSetup` of start ``index`` of ``scenario``."""
    fam = family(scenario.controller_type)
    params = start_params(scenario, index)
    sim = scenario.simulation
    options: dict[str, Any] = {
        "t_max": sim.t_max,
        "dt": sim.dt,
        "goal_tolerance": sim.goal_tolerance,
        "offset": scenario.target,
        "control_rate": sim.control_rate,
        "stall_window": sim.stall_window,
        "stall_distance": sim.stall_distance,
        "max_wall_time": sim.max_wall_time,
    }
    return RunSetup(
        family=fam,
        params=params,
        start=tuple(scenario.starts_centered[index]),
        perception=perception_for(scenario, params, index),
        run_options=options,
    )
