"""The scenario file's schema: pydantic models of INTERFACE.md's keys.

Stage 2 of the loader (:mod:`hybridnav.scenario`): models with ``extra="forbid"`` and
strict types (a string where a number belongs is refused, so is ``.inf``), exactly one
shape key per obstacle and workspace (:class:`OneOf`).  The ``controller`` mapping is
checked per type against a model generated from the family's declared keys
(:func:`controller_key_model`, from :mod:`hybridnav.control.keys`): no key is typed
twice.
"""

from __future__ import annotations

import functools
import types
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, create_model, model_validator

from hybridnav.control.keys import SAFETY_MARGIN, Key
from hybridnav.control.registry import family, family_names

__all__ = [
    "SHAPES_2D",
    "SHAPES_3D",
    "TOP_LEVEL_KEYS",
    "UNICYCLE_KEYS",
    "BoxModel",
    "ControllerModel",
    "DiskModel",
    "EllipseModel",
    "EllipsoidModel",
    "ObstacleModel",
    "OneOf",
    "PolytopeModel",
    "RobotModel",
    "ScenarioFile",
    "SensingModel",
    "SimulationModel",
    "SphereModel",
    "StrictModel",
    "WorkspaceModel",
    "controller_key_model",
    "controller_keys",
    "controller_types",
    "point_keys",
    "unicycle_controllers",
]

SHAPES_2D = ("polygon", "disk", "ellipse", "box")
SHAPES_3D = ("sphere", "ellipsoid", "polytope", "box")

Number = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Vector = list[Number]
Points = Annotated[list[Vector], Field(min_length=3)]


class StrictModel(BaseModel):
    """Base of the schema: unknown keys refused, no type coercion, immutable."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class OneOf(StrictModel):
    """A mapping that must hold exactly one of its (optional) keys: a shape choice."""

    @model_validator(mode="after")
    def _exactly_one(self) -> OneOf:
        given = [k for k in type(self).model_fields if k in self.model_fields_set]
        empty = [k for k in given if getattr(self, k) is None]
        if empty:
            raise ValueError(f"{empty[0]!r} is empty")
        names = ", ".join(type(self).model_fields)
        if not given:
            raise ValueError(f"needs exactly one shape key: one of {names}")
        if len(given) > 1:
            raise ValueError(
                f"has {len(given)} shape keys ({', '.join(given)}); give exactly one per item"
                " (one list item per shape)"
            )
        return self

    def choice(self) -> tuple[str, Any]:
        """The one shape key given and its value."""
        for k in type(self).model_fields:
            v = getattr(self, k)
            if v is not None:
                return k, v
        raise AssertionError("validated to hold one shape")  # pragma: no cover


class BoxModel(StrictModel):
    """``box: {min: [...], max: [...]}``: axis-aligned, 2D or 3D."""

    min: Vector
    max: Vector


class DiskModel(StrictModel):
    """``disk: {center: [x, y], radius: R}``."""

    center: Vector
    radius: Positive


class EllipseModel(StrictModel):
    """``ellipse: {center: [x, y], semi_axes: [a, b], angle_deg: θ}``."""

    center: Vector
    semi_axes: list[Positive]
    angle_deg: Number = 0.0


class SphereModel(StrictModel):
    """``sphere: {center: [x, y, z], radius: R}`` (3D)."""

    center: Vector
    radius: Positive


class EllipsoidModel(StrictModel):
    """``ellipsoid: {center: [x, y, z], semi_axes: [a, b, c]}`` (3D)."""

    center: Vector
    semi_axes: list[Positive]


class PolytopeModel(StrictModel):
    """``polytope: {vertices: [[x, y, z], ...]}``: the convex hull of the points (3D)."""

    vertices: Annotated[list[Vector], Field(min_length=4)]


class ObstacleModel(OneOf):
    """One item of ``obstacles``: exactly one shape key."""

    polygon: Points | None = None
    disk: DiskModel | None = None
    ellipse: EllipseModel | None = None
    box: BoxModel | None = None
    sphere: SphereModel | None = None
    ellipsoid: EllipsoidModel | None = None
    polytope: PolytopeModel | None = None


class WorkspaceModel(OneOf):
    """``workspace``: a bounded region, exactly one shape key."""

    box: BoxModel | None = None
    polygon: Points | None = None
    sphere: SphereModel | None = None


class RobotModel(StrictModel):
    """``robot``: body radius, start(s), kinematic model."""

    radius: NonNegative
    start: Vector | None = None
    starts: list[Vector] | None = None
    model: Literal["single_integrator", "unicycle"] = "single_integrator"
    heading_deg: Number | None = None
    max_speed: Positive | None = None
    max_turn_rate: Positive | None = None
    kappa_nu: Positive | None = None
    """unicycle only (an addition): κν of (4.47)."""
    kappa_omega: Positive | None = None
    """unicycle only (an addition): κω of (4.48)."""
    n: Annotated[int, Field(ge=1)] | None = None
    """unicycle only (an addition): the exponent n of cos^{2n}((θ − θd)/2) in (4.47)."""


UNICYCLE_KEYS = ("heading_deg", "max_turn_rate", "kappa_nu", "kappa_omega", "n")
"""The robot keys that apply to ``model: unicycle`` only."""


class ControllerModel(StrictModel):
    """``controller``: its type, rs, and type-specific keys (checked per type)."""

    model_config = ConfigDict(extra="allow", strict=True, frozen=True)

    type: str
    safety_margin: Positive | None = None


# -- what the controller families declare (hybridnav.control.registry, control/keys.py) --

_KIND_TYPES: Mapping[str, Any] = types.MappingProxyType(
    {
        "positive": Positive,
        "nonnegative": NonNegative,
        "count": Annotated[int, Field(ge=1)],
        "flag": bool,
        "vector": Vector,
        "disk": DiskModel,
    }
)
"""The value type of each key kind (``choice`` keys take a ``Literal`` of their choices)."""


def _key_type(key: Key) -> Any:
    if key.kind == "choice":
        return Literal[key.choices]
    return _KIND_TYPES[key.kind]


def _keys_model(ctype: str, keys: Sequence[Key]) -> type[StrictModel]:
    """The pydantic model of a type's own keys (all but ``safety_margin``), from its
    declaration: each optional, typed by its kind, described by its meaning."""
    fields: dict[str, Any] = {
        k.name: (
            _key_type(k) | None,
            Field(default=None, description=f"{k.symbol}: {k.meaning}" if k.meaning else k.symbol),
        )
        for k in keys
        if k.name != SAFETY_MARGIN
    }
    model: type[StrictModel] = create_model(
        "".join(w.capitalize() for w in ctype.split("_")) + "Keys",
        __base__=StrictModel,
        __doc__=f"The keys ``type: {ctype}`` takes besides ``type`` and ``safety_margin``.",
        **fields,
    )
    return model


@functools.cache
def controller_types() -> Mapping[str, int]:
    """Every controller type this version runs, with its dimension (from its family)."""
    return types.MappingProxyType({n: family(n).dimension for n in sorted(family_names())})


@functools.cache
def controller_key_model(ctype: str) -> type[StrictModel]:
    """The schema of a controller type's own keys, generated from its family's KEYS."""
    return _keys_model(ctype, family(ctype).keys)


def controller_keys(ctype: str) -> tuple[Key, ...]:
    """The declared keys of a controller type (``safety_margin`` included)."""
    return family(ctype).keys


def unicycle_controllers() -> tuple[str, ...]:
    """The controller types a ``model: unicycle`` robot can run (§4.7.1)."""
    return tuple(n for n in sorted(family_names()) if family(n).unicycle)


def point_keys(ctype: str) -> frozenset[str]:
    """Controller keys holding a point of the world ({center, radius}): given in the
    user's frame, stored in ``Scenario.controller_params`` in the target frame."""
    return frozenset(k.name for k in controller_keys(ctype) if k.kind == "disk")


class SensingModel(StrictModel):
    """``sensing``: exact map or a LiDAR model."""

    type: Literal["map", "lidar"] = "map"
    range: Positive | None = None
    resolution_deg: Positive | None = None
    elevation_resolution_deg: Positive | None = None
    noise_std: NonNegative = 0.0
    seed: Annotated[int, Field(ge=0)] = 0
    smoothing_beams: Annotated[int, Field(ge=1)] | None = None
    dropout: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] = 0.0
    """lidar only (an addition): the probability that a beam is dropped (NaN range)."""


class SimulationModel(StrictModel):
    """``simulation``: horizon, step, time model, goal tolerance."""

    t_max: Positive = 600.0
    dt: Positive = 0.01
    control_rate: Positive | None = None
    goal_tolerance: Positive = 0.05
    stall_window: Positive | None = 10.0
    stall_distance: Positive = 0.01
    max_wall_time: Positive = 600.0
    """An addition: the wall-clock seconds one run may take before it is stopped."""


class ScenarioFile(StrictModel):
    """The whole document, key for key as INTERFACE.md (plus ``description``)."""

    name: Annotated[str, Field(min_length=1)] | None = None
    description: str | None = None
    dimension: Literal[2, 3] | None = None
    target: Vector | None = None
    robot: RobotModel
    workspace: WorkspaceModel | None = None
    obstacles: list[ObstacleModel] | None = None
    controller: ControllerModel
    sensing: SensingModel | None = None
    simulation: SimulationModel | None = None


TOP_LEVEL_KEYS = tuple(ScenarioFile.model_fields)
"""The keys of a scenario file's top level, in the order of INTERFACE.md."""
