"""The rules between a scenario file's keys (stage 3 of :mod:`hybridnav.scenario`).

The dimension and the length of every coordinate vector, one shape kind per dimension,
``start`` xor ``starts``, keys that only apply to another robot model or sensor, the
controller's own keys against its type.  The rules a campaign file shares with a
scenario file (:func:`sensing_key_rules`, :func:`simulation_key_rules`,
:func:`unicycle_key_rules`, :func:`unicycle_params`) take the file's checker, so each
file's errors name its own keys.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from pydantic import ValidationError

from hybridnav.control.registry import family, family_names
from hybridnav.errors import ParameterError
from hybridnav.scenario.messages import (
    Checker,
    dotted,
    ordered_errors,
    schema_error,
    unknown_key_rule,
)
from hybridnav.scenario.model import (
    SHAPES_2D,
    SHAPES_3D,
    UNICYCLE_KEYS,
    ScenarioFile,
    SensingModel,
    SimulationModel,
    controller_key_model,
    controller_keys,
    point_keys,
    unicycle_controllers,
)
from hybridnav.scenario.spec import FrozenMapping, SensingSpec, SimulationSpec, spec_from_model

__all__ = [
    "controller_params_of",
    "dimension_of",
    "points_to_target_frame",
    "sensing_key_rules",
    "sensing_of",
    "simulation_key_rules",
    "simulation_of",
    "starts_of",
    "unicycle_key_rules",
    "unicycle_params",
    "unicycle_refusal",
]


def _vectors(doc: ScenarioFile) -> Iterator[tuple[tuple[str | int, ...], list[float]]]:
    """Every coordinate vector of the document with its key, in document order."""
    if doc.target is not None:
        yield ("target",), doc.target
    if doc.robot.start is not None:
        yield ("robot", "start"), doc.robot.start
    for i, s in enumerate(doc.robot.starts or []):
        yield ("robot", "starts", i), s
    if doc.workspace is not None:
        kind, spec = doc.workspace.choice()
        yield from _shape_vectors(("workspace", kind), kind, spec)
    for i, item in enumerate(doc.obstacles or []):
        kind, spec = item.choice()
        yield from _shape_vectors(("obstacles", i, kind), kind, spec)


def _shape_vectors(
    loc: tuple[str | int, ...], kind: str, spec: Any
) -> Iterator[tuple[tuple[str | int, ...], list[float]]]:
    if kind == "polygon":
        for j, p in enumerate(spec):
            yield (*loc, j), p
    elif kind == "polytope":
        for j, p in enumerate(spec.vertices):
            yield (*loc, "vertices", j), p
    elif kind == "box":
        yield (*loc, "min"), spec.min
        yield (*loc, "max"), spec.max
    else:
        yield (*loc, "center"), spec.center
        if kind in ("ellipse", "ellipsoid"):
            yield (*loc, "semi_axes"), spec.semi_axes


def dimension_of(doc: ScenarioFile, chk: Checker) -> int:
    """The scenario's dimension, given or inferred, with every vector checked against it.

    Without a ``dimension`` key it is the length of the (first) start.
    """
    first_loc: tuple[str | int, ...]
    first: Sequence[float]
    if doc.robot.start is not None:
        first_loc, first = ("robot", "start"), doc.robot.start
    elif doc.robot.starts:
        first_loc, first = ("robot", "starts", 0), doc.robot.starts[0]
    else:
        first_loc, first = next(iter(_vectors(doc)), (("robot",), [0.0, 0.0]))
    dim: int
    if doc.dimension is not None:
        dim, source = doc.dimension, "dimension"
    else:
        dim, source = len(first), f"inferred from {dotted(first_loc)}"
        if dim not in (2, 3):
            raise chk.error(
                first_loc,
                f"must have 2 or 3 coordinates, got {dim} "
                "(the dimension is inferred from it; or set dimension: 2 or 3)",
            )
    shapes = SHAPES_2D if dim == 2 else SHAPES_3D
    for i, item in enumerate(doc.obstacles or []):
        kind, _ = item.choice()
        if kind not in shapes:
            raise chk.error(
                ("obstacles", i, kind),
                f"{kind} is a {5 - dim}D shape but the scenario is {dim}D ({source}); "
                f"{dim}D obstacles are: {', '.join(shapes)}",
            )
    if doc.workspace is not None:
        kind, _ = doc.workspace.choice()
        ok = ("box", "polygon") if dim == 2 else ("box", "sphere")
        if kind not in ok:
            raise chk.error(
                ("workspace", kind),
                f"a {kind} workspace does not fit a {dim}D scenario ({source}); "
                f"use one of: {', '.join(ok)}",
            )
    for loc, v in _vectors(doc):
        if len(v) != dim:
            raise chk.error(
                loc, f"must have {dim} coordinates (dimension {dim}, {source}), got {len(v)}"
            )
    return dim


def controller_params_of(doc: ScenarioFile, dim: int, chk: Checker) -> dict[str, Any]:
    """The controller's type-specific keys, checked against its type."""
    ctype = doc.controller.type
    known = family_names()
    if ctype not in known:
        raise chk.error(
            ("controller", "type"),
            unknown_key_rule(ctype, sorted(known), "controller type"),
        )
    cdim = family(ctype).dimension
    if cdim != dim:
        raise chk.error(
            ("controller", "type"), f"{ctype} is a {cdim}D controller but the scenario is {dim}D"
        )
    extra = dict(doc.controller.model_extra or {})
    keys_model = controller_key_model(ctype)
    try:
        keys = keys_model.model_validate(extra)
    except ValidationError as e:
        err = ordered_errors(e)[0]
        loc = tuple(err["loc"])
        if err["type"] == "extra_forbidden":
            allowed = ["type", "safety_margin", *keys_model.model_fields]
            rule = unknown_key_rule(str(loc[-1]), allowed, "key", f" for {ctype}")
            raise chk.error(("controller", *loc), rule) from None
        raise schema_error(e, keys_model, chk.file, chk.node, ("controller",)) from None
    params = {k: getattr(keys, k) for k in keys.model_fields_set if getattr(keys, k) is not None}
    kinds = {k.name: k.kind for k in controller_keys(ctype)}
    for key in sorted(params):
        if kinds[key] == "vector":
            v = params[key]
            if len(v) != dim:
                raise chk.error(("controller", key), f"must have {dim} coordinates, got {len(v)}")
            if key == "s" and not any(c != 0.0 for c in v):
                raise chk.error(
                    ("controller", "s"), "must not be the zero vector: s ∈ R²∖{0} (3.23)"
                )
            params[key] = tuple(float(c) for c in v)
        elif kinds[key] == "disk":
            disk = params[key]
            if len(disk.center) != dim:
                raise chk.error(
                    ("controller", key, "center"),
                    f"must have {dim} coordinates, got {len(disk.center)}",
                )
            params[key] = FrozenMapping(
                {"center": tuple(float(c) for c in disk.center), "radius": float(disk.radius)}
            )
    return params


def points_to_target_frame(
    ctype: str, params: Mapping[str, Any], target: tuple[float, ...]
) -> dict[str, Any]:
    """The point keys of the controller (kind ``disk``) moved by −target, like the world."""
    out = dict(params)
    for key in point_keys(ctype) & set(out):
        v = out[key]
        center = tuple(a - b for a, b in zip(v["center"], target, strict=True))
        out[key] = FrozenMapping({**v, "center": center})
    return out


def starts_of(doc: ScenarioFile, chk: Checker) -> tuple[tuple[float, ...], ...]:
    """The starts, with the robot's keys checked against its model."""
    robot = doc.robot
    if robot.start is not None and robot.starts is not None:
        raise chk.error(("robot",), "give either start (one start) or starts (a list), not both")
    if robot.start is None and robot.starts is None:
        raise chk.error(("robot",), "needs start: [x, y] (one start) or starts: [[x, y], ...]")
    if robot.starts is not None and not robot.starts:
        raise chk.error(("robot", "starts"), "must hold at least one start")
    unicycle_key_rules(robot, chk)
    starts = [robot.start] if robot.start is not None else list(robot.starts or [])
    return tuple(tuple(float(c) for c in s) for s in starts)


def unicycle_key_rules(robot: Any, chk: Checker) -> None:
    """The robot keys of a unicycle (:data:`~.model.UNICYCLE_KEYS`) apply to
    ``model: unicycle`` only: the rule a scenario file and a campaign file share."""
    if robot.model == "unicycle":
        return
    for key in UNICYCLE_KEYS:
        if getattr(robot, key) is not None:
            raise chk.error(
                ("robot", key), f"applies to model: unicycle only (model is {robot.model})"
            )


def unicycle_params(robot: Any, chk: Checker) -> Any:
    """The :class:`~hybridnav.control.unicycle.UnicycleParams` of a unicycle robot's
    keys (Turtlebot3 Burger defaults for those not given)."""
    from hybridnav.control.unicycle import UnicycleParams

    given: dict[str, Any] = {
        k: getattr(robot, k)
        for k in ("max_speed", "max_turn_rate", "kappa_nu", "kappa_omega", "n")
        if getattr(robot, k) is not None
    }
    try:
        return UnicycleParams(**given)
    except ParameterError as e:  # pragma: no cover - the schema checks the same rules
        raise chk.error(("robot", e.key), e.rule) from None


def unicycle_refusal(ctype: str) -> str | None:
    """Why a ``model: unicycle`` robot cannot run controller ``ctype`` (None: it can)."""
    if family(ctype).unicycle:
        return None
    return (
        f"model: unicycle runs with controller.type {' or '.join(unicycle_controllers())} "
        f"(the 2D hybrid controllers, §4.7.1), not {ctype}"
    )


def sensing_key_rules(s: Any, chk: Checker) -> None:
    """The ``sensing`` rules a scenario file and a campaign file share: a LiDAR needs its
    range and an odd smoothing; the LiDAR keys apply to a LiDAR only."""
    if s.type == "lidar":
        if s.range is None:
            raise chk.error(
                ("sensing", "range"), "required when sensing.type is lidar (the sensing radius Rs)"
            )
        if s.smoothing_beams is not None and s.smoothing_beams % 2 == 0:
            raise chk.error(
                ("sensing", "smoothing_beams"),
                f"must be an odd number of beams (centred on each beam), got {s.smoothing_beams}",
            )
        return
    for key in ("range", "resolution_deg", "elevation_resolution_deg", "smoothing_beams"):
        if getattr(s, key) is not None:
            raise chk.error(
                ("sensing", key), f"applies to sensing.type: lidar only (type is {s.type})"
            )
    for key in ("noise_std", "dropout"):
        if getattr(s, key) != 0.0:
            raise chk.error(
                ("sensing", key),
                f"applies to sensing.type: lidar only (type is {s.type}); remove it or set 0",
            )


def sensing_of(doc: ScenarioFile, chk: Checker) -> SensingSpec:
    """``sensing`` checked (:func:`sensing_key_rules`); the exact map when left out."""
    s = doc.sensing if doc.sensing is not None else SensingModel()
    sensing_key_rules(s, chk)
    return spec_from_model(SensingSpec, s)


def simulation_key_rules(s: Any, chk: Checker) -> None:
    """The ``simulation`` rules a scenario file and a campaign file share: dt below
    t_max, the control period 1/control_rate at least one integration step."""
    if s.dt >= s.t_max:
        raise chk.error(
            ("simulation", "dt"), f"must be smaller than t_max = {s.t_max!r}, got {s.dt!r}"
        )
    if s.control_rate is not None and 1.0 / s.control_rate < s.dt:
        raise chk.error(
            ("simulation", "control_rate"),
            f"the control period 1/control_rate = {1.0 / s.control_rate:.6g} s is shorter "
            f"than the integration step dt = {s.dt!r} s",
        )


def simulation_of(doc: ScenarioFile, chk: Checker) -> SimulationSpec:
    """``simulation`` checked (:func:`simulation_key_rules`); the defaults when left out."""
    s = doc.simulation if doc.simulation is not None else SimulationModel()
    simulation_key_rules(s, chk)
    return spec_from_model(SimulationSpec, s)
