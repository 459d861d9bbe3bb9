"""One campaign run as a scenario: the :class:`~hybridnav.scenario.Scenario` it is, the
load-time rules ``hybridnav run`` would apply to it, and its scenario file.

A campaign run is the scenario of one start on one generated world (target frame, the
target at the origin), with the campaign's robot, sensing and simulation and the
controller's keys.  The campaign runs it the way ``hybridnav run`` runs a scenario
(:func:`hybridnav.runner.run_scenario`, whose perception is
:func:`hybridnav.assembly.perception_for`), after the loader's rules
(:func:`loader_check`): a run the loader would refuse is ``rejected``, not run.  Its
scenario file (:func:`scenario_document`) holds the world, the start, the controller
keys and the sensing with the run's own noise seed; ``hybridnav run FILE`` reruns it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.campaign.model import Campaign, ControllerEntry, WorldGroup, run_seed
from hybridnav.scenario import FrozenMapping, Scenario, SensingSpec, SimulationSpec
from hybridnav.scenario.spec import spec_from_model
from hybridnav.world import World

if TYPE_CHECKING:
    from hybridnav.runner import RunResult

__all__ = [
    "exact_degrees",
    "loader_check",
    "row_id",
    "run_as_scenario",
    "run_scenario_of",
    "scenario_document",
    "start_heading_deg",
    "world_document",
]


def row_id(group: str, world_index: int, start_index: int, controller: str) -> str:
    """A file-name-safe id of a row's key: ``<group>-w<j>-s<k>-<controller>``."""
    raw = f"{group}-w{world_index}-s{start_index}-{controller}"
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", raw)


def start_heading_deg(campaign: Campaign, group: WorldGroup, j: int, k: int) -> float | None:
    """θ(0) in degrees of start k of world j for a unicycle campaign (None otherwise):
    the fixed ``robot.heading_deg``, or for ``random`` a draw uniform in [−180, 180)
    from ``default_rng([seed + j, 2, k])`` (in degrees, so the scenario file's
    ``heading_deg`` gives the same θ(0) to the last bit)."""
    if campaign.model != "unicycle":
        return None
    if campaign.heading_deg == "random" or campaign.heading_deg is None:
        rng = np.random.default_rng([group.world_seed(j), 2, k])
        return float(rng.uniform(-180.0, 180.0))
    return float(campaign.heading_deg)


def _sensing_spec(campaign: Campaign, seed: int) -> SensingSpec:
    return replace(spec_from_model(SensingSpec, campaign.sensing), seed=seed)


def run_scenario_of(
    campaign: Campaign,
    group: WorldGroup,
    controller: ControllerEntry,
    world: World,
    x0: np.ndarray,
    j: int,
    k: int,
) -> Scenario:
    """The scenario of one run: start k of world j of ``group`` with ``controller``.

    ``safety_margin`` is the controller's rs as given (NaN when it takes its family's
    default; :func:`loader_check` returns the scenario with the rs it derives).
    """
    heading = start_heading_deg(campaign, group, j, k)
    unicycle = campaign.unicycle
    return Scenario(
        name=row_id(group.name, j, k, controller.name),
        dimension=world.dimension,
        target=(0.0,) * world.dimension,
        world=world,
        radius=campaign.radius,
        starts=(tuple(float(v) for v in x0),),
        model=campaign.model,
        max_speed=unicycle.max_speed if unicycle is not None else campaign.max_speed,
        controller_type=controller.type,
        safety_margin=(
            controller.safety_margin if controller.safety_margin is not None else math.nan
        ),
        controller_params=FrozenMapping(controller.params),
        sensing=_sensing_spec(campaign, run_seed(campaign.sensing.seed, group.world_seed(j), k)),
        simulation=SimulationSpec(
            t_max=campaign.t_max,
            dt=campaign.dt,
            control_rate=campaign.control_rate,
            goal_tolerance=campaign.goal_tolerance,
            stall_window=campaign.stall_window,
            stall_distance=campaign.stall_distance,
        ),
        description=f"campaign {campaign.name}",
        heading=math.radians(heading) if heading is not None else 0.0,
        unicycle=unicycle,
    )


def loader_check(scenario: Scenario) -> Scenario:
    """The controller rules ``hybridnav run`` applies to a scenario when it loads it (the
    parameters for the start, the sampled-data period rule, the noise rule, the sensing
    radius, the LiDAR rules of the family, the unicycle band rule, the beam spacing): the
    loader's own :func:`hybridnav.scenario.checked_scenario`.  Returns the scenario as the
    loader keeps it (the rs it derived, the keys it chose, every start's parameters), the
    one the run then runs.  Raises :class:`~hybridnav.errors.ScenarioError` naming the
    scenario key, as the loader does; the rules on the file's text and magnitudes are
    checked on each violating run's file when it is written
    (:func:`hybridnav.campaign.violations.write_violations`).
    """
    from hybridnav.scenario import checked_scenario

    return checked_scenario(scenario)


def run_as_scenario(scenario: Scenario) -> RunResult:
    """Run the scenario's one start as ``hybridnav run`` does
    (:func:`hybridnav.runner.run_scenario`: the perception of
    :func:`~hybridnav.assembly.perception_for`, the scenario's robot and simulation)."""
    from hybridnav.runner import run_scenario

    return run_scenario(scenario).runs[0]


# -- the scenario file ----------------------------------------------------------------------


def exact_degrees(angle: float) -> float:
    """Degrees d with ``math.radians(d)`` as close to ``angle`` as a float d can give:
    equal to it for most angles (a few ulps from degrees(angle) at most), one ulp off
    for the few that no d reaches, so a scenario file's ``angle_deg`` rebuilds the shape
    to the last bit or the next one."""
    d0 = math.degrees(angle)
    best, best_err = d0, abs(math.radians(d0) - angle)
    for direction in (math.inf, -math.inf):
        d = d0
        for _ in range(16):
            d = math.nextafter(d, direction)
            err = abs(math.radians(d) - angle)
            if err < best_err:
                best, best_err = d, err
            if best_err == 0.0:
                return best
    return best


def _floats(v: Any) -> list[Any]:
    return [_floats(x) if isinstance(x, (tuple, list, np.ndarray)) else float(x) for x in v]


def _shape_document(shape: Any) -> dict[str, Any]:
    from hybridnav import geometry as g

    if isinstance(shape, g.Polygon):
        return {"polygon": _floats(shape.vertices)}
    if isinstance(shape, g.Disk):
        return {"disk": {"center": _floats(shape.center), "radius": float(shape.radius)}}
    if isinstance(shape, g.Ellipse):
        return {
            "ellipse": {
                "center": _floats(shape.center),
                "semi_axes": _floats(shape.semi_axes),
                "angle_deg": exact_degrees(float(shape.angle)),
            }
        }
    if isinstance(shape, g.Box | g.Box3D):
        return {"box": {"min": _floats(shape.min), "max": _floats(shape.max)}}
    if isinstance(shape, g.Sphere):
        return {"sphere": {"center": _floats(shape.center), "radius": float(shape.radius)}}
    if isinstance(shape, g.Ellipsoid):
        if not np.array_equal(np.asarray(shape.rotation, dtype=float), np.eye(3)):
            raise ValueError(
                "a rotated ellipsoid has no scenario-file form (ellipsoid takes center and "
                "semi_axes only)"
            )
        return {
            "ellipsoid": {"center": _floats(shape.center), "semi_axes": _floats(shape.semi_axes)}
        }
    if isinstance(shape, g.Polytope):
        return {"polytope": {"vertices": _floats(shape.vertices)}}
    raise ValueError(f"no scenario-file form for {type(shape).__name__}")


def world_document(world: World) -> dict[str, Any]:
    """The ``workspace`` and ``obstacles`` keys of a scenario file holding ``world``.

    Raises ValueError for a shape the scenario format cannot hold (a rotated ellipsoid).
    """
    out: dict[str, Any] = {}
    if world.workspace is not None:
        out["workspace"] = _shape_document(world.workspace.shape)
    out["obstacles"] = [_shape_document(o) for o in world.obstacles]
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (tuple, list)):
        return [_plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def scenario_document(
    scenario: Scenario, heading_deg: float | None, dropout: float, description: str = ""
) -> dict[str, Any]:
    """The scenario file of a campaign run (a mapping to dump as YAML): ``hybridnav run``
    accepts it and reruns the run (same world, start, keys, sensing and noise seed).

    ``heading_deg`` is the unicycle's θ(0) in degrees (:func:`start_heading_deg`);
    ``dropout`` the LiDAR's dropped-beam fraction (written when > 0).
    """
    robot: dict[str, Any] = {
        "radius": float(scenario.radius),
        "start": _floats(scenario.starts[0]),
    }
    if scenario.model == "unicycle":
        u = scenario.unicycle
        robot.update(
            model="unicycle",
            heading_deg=float(heading_deg if heading_deg is not None else 0.0),
            max_speed=float(u.max_speed),
            max_turn_rate=float(u.max_turn_rate),
            kappa_nu=float(u.kappa_nu),
            kappa_omega=float(u.kappa_omega),
            n=int(u.n),
        )
    elif scenario.max_speed is not None:
        robot["max_speed"] = float(scenario.max_speed)
    controller: dict[str, Any] = {"type": scenario.controller_type}
    rs = None if math.isnan(scenario.safety_margin) else scenario.safety_margin
    if rs is not None:
        controller["safety_margin"] = float(rs)
    controller.update(_plain(dict(scenario.controller_params)))
    s = scenario.sensing
    sensing: dict[str, Any] = {"type": s.type}
    if s.type == "lidar":
        sensing["range"] = s.range
        for key in ("resolution_deg", "elevation_resolution_deg", "smoothing_beams"):
            if getattr(s, key) is not None:
                sensing[key] = getattr(s, key)
        sensing["noise_std"] = float(s.noise_std)
        if dropout > 0.0:
            sensing["dropout"] = float(dropout)
    sensing["seed"] = int(s.seed)
    sim = scenario.simulation
    simulation: dict[str, Any] = {
        "t_max": float(sim.t_max),
        "dt": float(sim.dt),
        "control_rate": sim.control_rate,
        "goal_tolerance": float(sim.goal_tolerance),
        "stall_window": sim.stall_window,
        "stall_distance": float(sim.stall_distance),
    }
    doc: dict[str, Any] = {"name": scenario.name}
    if description:
        doc["description"] = description
    doc["dimension"] = int(scenario.dimension)
    doc["robot"] = robot
    doc.update(world_document(scenario.world))
    doc["controller"] = controller
    doc["sensing"] = sensing
    doc["simulation"] = simulation
    return doc
