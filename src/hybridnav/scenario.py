"""The scenario file format of INTERFACE.md: YAML in, a checked :class:`Scenario` out.

A scenario file is validated here, once, at the edge: everything past
:func:`load_scenario` works with plain, already-checked values.  Validation runs in
stages, and the first violation found is raised as a
:class:`~hybridnav.errors.ScenarioError` naming the file, the dotted key
(``obstacles[2].disk.radius``, ``robot.starts[1]``, ``controller.gamma``) and the rule:

1. YAML syntax (with line and column) and duplicate keys, read as YAML 1.2 reads
   numbers (``1e-3`` is a number, ``1:30`` is not), the file's size, nesting depth and
   number of values bounded (:data:`MAX_FILE_CHARS`, :data:`MAX_DEPTH`,
   :data:`MAX_NODES`);
2. the schema (pydantic models with ``extra="forbid"`` and strict types — a string where
   a number belongs is refused, so is ``.inf``);
3. rules between keys: the dimension and the length of every coordinate vector, one
   shape key per obstacle, ``start`` xor ``starts``, keys that only apply to another
   model, sensor or controller, what this version does not implement yet;
4. bounds on magnitudes and work (:func:`_magnitudes`, :func:`_work`): every number at
   most 10⁶, every length at least 10⁻⁶ of the world's extent, the integration steps,
   gains against dt, LiDAR beams and rays, the chapter-4 boundary samples;
5. the geometry: each shape is built (a polygon's degeneracy and self-crossings are
   reported in our words, with its vertices' indices), the world is translated so the
   target is the origin, and no start and no target may lie inside an obstacle or
   outside the workspace;
6. the controller's own rules, for every start (``params_for_start`` of the controller
   module: Assumption 3.1, the admissible ranges of rs, γ, γs, γa, starts in W_ra), then
   the LiDAR's beam spacing against ra = r + rs (:func:`beam_gap_check`).

Every input ends in a :class:`Scenario` or a :class:`~hybridnav.errors.ScenarioError`:
no other exception, and no load that does not end (``tests/test_scenario_fuzz.py``).

Shipped scenarios live in the package (``hybridnav/scenarios/*.yaml``) and are loaded by
name: ``load_scenario("fig3-7")``.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import re
import types
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Protocol, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model, model_validator

from hybridnav.control.keys import SAFETY_MARGIN, Key, Unit, keys_with_unit
from hybridnav.control.registry import family, family_names
from hybridnav.errors import ParameterError, ScenarioError

if TYPE_CHECKING:  # the world (and geometry, numba) is imported only when a file is built
    from hybridnav.world import World

__all__ = [
    "FrozenMapping",
    "Scenario",
    "SensingSpec",
    "SimulationSpec",
    "list_scenarios",
    "load_scenario",
    "parse_scenario",
    "shipped_scenario_path",
]

# --------------------------------------------------------------------------------------
# What this version implements.  Every key of INTERFACE.md parses; these decide which
# values are refused as "not available yet".
# --------------------------------------------------------------------------------------

AVAILABLE_SENSING = frozenset({"map", "lidar"})
"""The sensing types this version can run."""

AVAILABLE_MODELS = frozenset({"single_integrator", "unicycle"})
"""The robot models this version can run."""

SAMPLED_DATA_AVAILABLE = True
"""Whether this version runs the sampled-data time model (``simulation.control_rate``)."""

SHAPES_2D = ("polygon", "disk", "ellipse", "box")
SHAPES_3D = ("sphere", "ellipsoid", "polytope", "box")
OBSTACLE_SHAPES = ("polygon", "disk", "ellipse", "box", "sphere", "ellipsoid", "polytope")
WORKSPACE_SHAPES = ("box", "polygon", "sphere")

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "dimension",
    "target",
    "robot",
    "workspace",
    "obstacles",
    "controller",
    "sensing",
    "simulation",
)

_FILE_KEY = "file"
"""The key of errors about the file as a whole (missing, unreadable)."""
_TOP_KEY = "(top level)"
"""The key of errors about the document as a whole (empty, not a mapping)."""

# --------------------------------------------------------------------------------------
# The schema.
# --------------------------------------------------------------------------------------

Number = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Vector = list[Number]
Points = Annotated[list[Vector], Field(min_length=3)]


class _Model(BaseModel):
    """Base of the schema: unknown keys refused, no type coercion, immutable."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class _OneOf(_Model):
    """A mapping that must hold exactly one of its (optional) keys: a shape choice."""

    @model_validator(mode="after")
    def _exactly_one(self) -> _OneOf:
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


class BoxModel(_Model):
    """``box: {min: [...], max: [...]}``: axis-aligned, 2D or 3D."""

    min: Vector
    max: Vector


class DiskModel(_Model):
    """``disk: {center: [x, y], radius: R}``."""

    center: Vector
    radius: Positive


class EllipseModel(_Model):
    """``ellipse: {center: [x, y], semi_axes: [a, b], angle_deg: θ}``."""

    center: Vector
    semi_axes: list[Positive]
    angle_deg: Number = 0.0


class SphereModel(_Model):
    """``sphere: {center: [x, y, z], radius: R}`` (3D)."""

    center: Vector
    radius: Positive


class EllipsoidModel(_Model):
    """``ellipsoid: {center: [x, y, z], semi_axes: [a, b, c]}`` (3D)."""

    center: Vector
    semi_axes: list[Positive]


class PolytopeModel(_Model):
    """``polytope: {vertices: [[x, y, z], ...]}``: the convex hull of the points (3D)."""

    vertices: Annotated[list[Vector], Field(min_length=4)]


class ObstacleModel(_OneOf):
    """One item of ``obstacles``: exactly one shape key."""

    polygon: Points | None = None
    disk: DiskModel | None = None
    ellipse: EllipseModel | None = None
    box: BoxModel | None = None
    sphere: SphereModel | None = None
    ellipsoid: EllipsoidModel | None = None
    polytope: PolytopeModel | None = None


class WorkspaceModel(_OneOf):
    """``workspace``: a bounded region, exactly one shape key."""

    box: BoxModel | None = None
    polygon: Points | None = None
    sphere: SphereModel | None = None


class RobotModel(_Model):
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


class ControllerModel(_Model):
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


def _keys_model(ctype: str, keys: Sequence[Key]) -> type[_Model]:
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
    model: type[_Model] = create_model(
        "".join(w.capitalize() for w in ctype.split("_")) + "Keys",
        __base__=_Model,
        __doc__=f"The keys ``type: {ctype}`` takes besides ``type`` and ``safety_margin``.",
        **fields,
    )
    return model


@functools.cache
def controller_types() -> Mapping[str, int]:
    """Every controller type this version runs, with its dimension (from its family)."""
    return types.MappingProxyType({n: family(n).dimension for n in sorted(family_names())})


@functools.cache
def controller_key_model(ctype: str) -> type[_Model]:
    """The schema of a controller type's own keys, generated from its family's KEYS."""
    return _keys_model(ctype, family(ctype).keys)


def controller_keys(ctype: str) -> tuple[Key, ...]:
    """The declared keys of a controller type (``safety_margin`` included)."""
    return family(ctype).keys


def unicycle_controllers() -> tuple[str, ...]:
    """The controller types a ``model: unicycle`` robot can run (§4.7.1)."""
    return tuple(n for n in sorted(family_names()) if family(n).unicycle)


def _point_keys(ctype: str) -> frozenset[str]:
    """Controller keys holding a point of the world ({center, radius}): given in the
    user's frame, stored in ``Scenario.controller_params`` in the target frame."""
    return frozenset(k.name for k in controller_keys(ctype) if k.kind == "disk")



class SensingModel(_Model):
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


class SimulationModel(_Model):
    """``simulation``: horizon, step, time model, goal tolerance."""

    t_max: Positive = 600.0
    dt: Positive = 0.01
    control_rate: Positive | None = None
    goal_tolerance: Positive = 0.05
    stall_window: Positive | None = 10.0
    stall_distance: Positive = 0.01
    max_wall_time: Positive = 600.0
    """An addition: the wall-clock seconds one run may take before it is stopped."""


class ScenarioFile(_Model):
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


# --------------------------------------------------------------------------------------
# The checked result.
# --------------------------------------------------------------------------------------


class FrozenMapping(Mapping[str, Any]):
    """A read-only, picklable mapping (``types.MappingProxyType`` cannot be pickled,
    and a Scenario must travel to worker processes)."""

    __slots__ = ("_data",)
    _data: dict[str, Any]

    def __init__(self, items: Mapping[str, Any] | Iterable[tuple[str, Any]] = ()) -> None:
        object.__setattr__(self, "_data", dict(items))

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("FrozenMapping is read-only")

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenMapping, (self._data,))

    def __repr__(self) -> str:
        return f"FrozenMapping({self._data!r})"


@dataclass(frozen=True)
class SimulationSpec:
    """``simulation``: t_max and dt in seconds, control_rate in Hz (None: continuous)."""

    t_max: float = 600.0
    dt: float = 0.01
    control_rate: float | None = None
    goal_tolerance: float = 0.05
    stall_window: float | None = 10.0
    """A run that stays within ``stall_distance`` of one point this long, away from the
    target, ends ``stalled`` (SPEC §5); None: never."""
    stall_distance: float = 0.01
    max_wall_time: float = 600.0
    """Wall-clock seconds one run may take (an addition): a run still going after this
    long is stopped."""


@dataclass(frozen=True)
class SensingSpec:
    """``sensing``: ``map`` (exact geometry) or ``lidar`` (range Rs, beam spacing, noise)."""

    type: str = "map"
    range: float | None = None
    resolution_deg: float | None = None
    noise_std: float = 0.0
    seed: int = 0
    elevation_resolution_deg: float | None = None
    smoothing_beams: int | None = None
    """Beams averaged into each range before the perception's minimum (None: 5 with
    noise, 1 without)."""
    dropout: float = 0.0
    """Probability in [0, 1) that a beam is dropped: its range is NaN (an addition)."""


@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    ``world`` is in the target frame (translated by −target, so the target is the
    origin); ``target`` and ``starts`` are in the user's frame.  ``safety_margin`` is rs
    as given, or the controller's default when the file leaves it out.
    ``controller_params`` holds the thesis-named keys the file gave (not the defaults),
    with vectors as tuples.
    """

    name: str
    dimension: int
    target: tuple[float, ...]
    world: World
    """The obstacles and workspace, translated so the target is the origin."""
    radius: float
    starts: tuple[tuple[float, ...], ...]
    model: str
    max_speed: float | None
    controller_type: str
    safety_margin: float
    controller_params: Mapping[str, Any] = field(hash=False)
    sensing: SensingSpec = field(default_factory=SensingSpec)
    simulation: SimulationSpec = field(default_factory=SimulationSpec)
    source: Path | None = None
    description: str = ""
    heading: float = 0.0
    """model: unicycle: the initial heading θ(0) in radians (from ``heading_deg``)."""
    unicycle: Any = None
    """model: unicycle: the :class:`~hybridnav.control.unicycle.UnicycleParams`
    (ν_max = ``max_speed``, ω_max = ``max_turn_rate``, κν, κω, n); None otherwise."""
    start_params: tuple[Any, ...] = field(default=(), hash=False, compare=False, repr=False)
    """The controller family's parameters of every start, as the loader derived and
    checked them (empty for a scenario built in code: :mod:`hybridnav.assembly` derives
    them then)."""
    start_params_key: tuple[Any, ...] = field(default=(), hash=False, compare=False, repr=False)
    """:meth:`params_key` when ``start_params`` were derived: a copy made with other
    starts, keys or world (``dataclasses.replace``) has another key, and its parameters
    are derived again."""

    def params_key(self) -> tuple[Any, ...]:
        """What the parameters of the starts depend on."""
        return (
            self.controller_type,
            self.starts,
            self.target,
            self.radius,
            self.safety_margin,
            tuple(sorted(self.controller_params.items())),
            id(self.world),
            self.sensing.type,
            self.sensing.noise_std,
        )

    @property
    def starts_centered(self) -> tuple[tuple[float, ...], ...]:
        """The starts in the target frame: each start minus the target."""
        return tuple(tuple(a - b for a, b in zip(s, self.target, strict=True)) for s in self.starts)


# --------------------------------------------------------------------------------------
# YAML with duplicate-key detection and line lookup.
# --------------------------------------------------------------------------------------

MAX_FILE_CHARS = 1_000_000
"""A scenario file is at most this many characters (1 MB)."""

MAX_DEPTH = 64
"""Mappings and lists nest at most this deep (a scenario needs 5 levels)."""

MAX_NODES = 100_000
"""The document holds at most this many values (numbers, strings, lists, mappings),
every alias expanded (``&a``/``*a`` repeat a value without copying it: a few lines can
stand for 10⁹ values).  100,000 values load in about a second."""

_INT_12 = re.compile(r"(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)\Z")
_FLOAT_12 = re.compile(
    r"(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))\Z"
)
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_SEXAGESIMAL = re.compile(r"[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?")
_MAX_DIGITS = 400
"""An integer literal longer than this is refused (a float overflows at 309 digits)."""


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping, nesting deeper than
    :data:`MAX_DEPTH`, and reads numbers as YAML 1.2 does.

    PyYAML resolves numbers by YAML 1.1: ``1e-3`` (no dot) is a string there, ``1:30`` is
    the base-60 number 90, ``017`` is octal 15 and ``1_000`` is 1000.  Here a plain
    scalar is an integer when it matches ``[-+]?[0-9]+`` (decimal), ``0o17`` or ``0x1F``,
    and a float when it matches the YAML 1.2 core schema (``1e-3``, ``1E-3``, ``.5``,
    ``5.``, ``-2.5e+3``, ``.inf``, ``.nan``); anything else — ``1:30``, ``1_000`` — stays a
    string and the schema refuses it where a number belongs.
    """

    yaml_implicit_resolvers = {  # noqa: RUF012 - PyYAML's class attribute, replaced
        first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None,
                    None,
                    f"mappings and lists nest more than {MAX_DEPTH} levels deep "
                    "(a scenario needs 5)",
                    event.start_mark,
                )
            node: yaml.Node | None = super().compose_node(parent, index)
            return node
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":  # <<: *defaults (merged below)
                continue
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    "a key must be a plain name, not a list or a mapping",
                    key_node.start_mark,
                )
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"key {key!r} given twice in one mapping (first at line {seen[key]})",
                    key_node.start_mark,
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        text = str(self.construct_scalar(node)).strip()
        digits = text.lstrip("+-")
        if len(digits) > _MAX_DIGITS:
            raise yaml.constructor.ConstructorError(
                None, None, f"an integer of {len(digits)} digits is too large", node.start_mark
            )
        try:
            if digits[:2] in ("0o", "0x"):
                sign = -1 if text.startswith("-") else 1
                return sign * int(digits[2:], 8 if digits[1] == "o" else 16)
            return int(text, 10)
        except ValueError:
            raise yaml.constructor.ConstructorError(
                None, None, f"{text!r} is not an integer", node.start_mark
            ) from None

    def construct_yaml_float(self, node: yaml.ScalarNode) -> float:
        text = str(self.construct_scalar(node)).strip()
        low = text.lower()
        if low in (".inf", "+.inf", "-.inf", ".nan"):
            value = math.nan if low == ".nan" else math.inf
            return -value if low.startswith("-") else value
        if len(text) > _MAX_DIGITS or not _FLOAT_12.fullmatch(text):
            raise yaml.constructor.ConstructorError(
                None, None, f"{text[:40]!r} is not a number", node.start_mark
            )
        return float(text)

    def construct_yaml_timestamp(self, node: yaml.ScalarNode) -> Any:
        try:
            return super().construct_yaml_timestamp(node)
        except ValueError as e:
            raise yaml.constructor.ConstructorError(
                None, None, f"{node.value!r} is not a valid date ({e})", node.start_mark
            ) from None


_StrictLoader.add_implicit_resolver(_INT_TAG, _INT_12, list("-+0123456789"))
_StrictLoader.add_implicit_resolver(_FLOAT_TAG, _FLOAT_12, list("-+.0123456789"))
_StrictLoader.add_constructor(_INT_TAG, _StrictLoader.construct_yaml_int)
_StrictLoader.add_constructor(_FLOAT_TAG, _StrictLoader.construct_yaml_float)
_StrictLoader.add_constructor("tag:yaml.org,2002:timestamp", _StrictLoader.construct_yaml_timestamp)


def _expanded_size(root: yaml.Node) -> int | None:
    """The number of values of the document with every alias expanded, counted up to
    ``MAX_NODES + 1``; None when an alias refers to a value that contains it (a cycle)."""
    size: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if done:
            on_path.discard(key)
            size[key] = min(MAX_NODES + 1, 1 + sum(size[id(c)] for c in children))
            continue
        if key in size:
            continue
        if key in on_path:
            return None
        on_path.add(key)
        stack.append((node, True))
        for c in children:
            if id(c) in on_path:
                return None
            if id(c) not in size:
                stack.append((c, False))
    return size[id(root)]


_CParser: Any
try:  # libyaml's parser and composer, several times faster than PyYAML's own
    import yaml._yaml as _libyaml

    _CParser = _libyaml.CParser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    _CParser = None


if _CParser is not None:

    class _CStrictLoader(_CParser, _StrictLoader):
        """:class:`_StrictLoader` on libyaml's parser (its resolver and constructor)."""

        def __init__(self, stream: str) -> None:
            _CParser.__init__(self, stream)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
            self._depth = 0


def _prescan(text: str, file: str) -> None:
    """Nesting depth and number of values from libyaml's event stream (iterative),
    before libyaml's composer (recursive in C) builds the node tree."""
    assert _CParser is not None
    parser = _CParser(text)
    depth = events = 0
    try:
        while True:
            ev = parser.get_event()
            events += 1
            if isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                depth += 1
                if depth > MAX_DEPTH:
                    mark = ev.start_mark
                    raise ScenarioError(
                        file,
                        f"line {mark.line + 1}, column {mark.column + 1}" if mark else _TOP_KEY,
                        f"invalid YAML: mappings and lists nest more than {MAX_DEPTH} levels "
                        "deep (a scenario needs 5)",
                    )
            elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                depth -= 1
            elif isinstance(ev, yaml.StreamEndEvent):
                return
            if events > 2 * MAX_NODES:  # a value is 1 event, a list or mapping 2
                raise ScenarioError(file, _TOP_KEY, _too_many_values())
    finally:
        parser.dispose()


def _too_many_values() -> str:
    return (
        f"the document holds more than {MAX_NODES:,} values (numbers, strings, lists, "
        "mappings; aliases *name expanded)"
    )


def _read_yaml(text: str, file: str) -> tuple[Any, yaml.Node | None]:
    """The document's data and its node tree (for line numbers)."""
    if len(text) > MAX_FILE_CHARS:
        raise ScenarioError(
            file,
            _FILE_KEY,
            f"is {len(text):,} characters long; a scenario file has at most {MAX_FILE_CHARS:,}",
        )
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        line = text.count("\n", 0, e.start) + 1
        raise ScenarioError(
            file,
            f"line {line}, column {e.start - (text.rfind(chr(10), 0, e.start) + 1) + 1}",
            f"the text holds U+{ord(text[e.start]):04X}, a lone surrogate, which is not a "
            "character: a scenario file is UTF-8 text",
        ) from None
    loader: Any = None
    try:
        if _CParser is not None:
            _prescan(text, file)
            loader = _CStrictLoader(text)
        else:  # pragma: no cover - PyYAML built without libyaml
            loader = _StrictLoader(text)
        node = loader.get_single_node()
        if node is not None:
            n = _expanded_size(node)
            if n is None:
                raise ScenarioError(
                    file,
                    _TOP_KEY,
                    "invalid YAML: an alias (*name) refers to a value that contains it",
                )
            if n > MAX_NODES:
                raise ScenarioError(file, _TOP_KEY, _too_many_values())
        data = loader.construct_document(node) if node is not None else None
    except yaml.reader.ReaderError as e:
        position = max(0, min(int(e.position), len(text)))
        line = text.count("\n", 0, position) + 1
        column = position - (text.rfind("\n", 0, position) + 1) + 1
        char = e.character if isinstance(e.character, int) else ord(str(e.character)[:1] or "?")
        raise ScenarioError(
            file,
            f"line {line}, column {column}",
            f"the file contains the control character U+{char:04X}; a scenario file is "
            "plain text (tabs and line breaks only)",
        ) from None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else _TOP_KEY
        what = e.problem or e.context or "invalid YAML"
        if "maximum nesting depth" in what:  # libyaml's own limit (1000), met first
            what = f"mappings and lists nest more than {MAX_DEPTH} levels deep (a scenario needs 5)"
        raise ScenarioError(file, where, f"invalid YAML: {what}") from None
    except yaml.YAMLError as e:
        raise ScenarioError(file, _TOP_KEY, f"invalid YAML: {e}") from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, node


def _line_of(node: yaml.Node | None, loc: Sequence[str | int]) -> int | None:
    """The line (1-based) of the deepest node of ``loc`` the document has.

    None when the document lacks even the first key of ``loc`` (a missing top-level key).
    """
    if node is None:
        return None
    line: int | None = None
    cur: yaml.Node = node
    for part in loc:
        if isinstance(cur, yaml.MappingNode) and isinstance(part, str):
            for k, v in cur.value:
                if isinstance(k, yaml.ScalarNode) and k.value == part:
                    line, cur = k.start_mark.line + 1, v
                    break
            else:
                return line
        elif isinstance(cur, yaml.SequenceNode) and isinstance(part, int):
            if not 0 <= part < len(cur.value):
                return line
            cur = cur.value[part]
            line = cur.start_mark.line + 1
        else:
            return line
    return line


# --------------------------------------------------------------------------------------
# Translating pydantic's errors into keys and rules.
# --------------------------------------------------------------------------------------


def dotted(loc: Sequence[str | int]) -> str:
    """``("obstacles", 2, "disk", "radius")`` -> ``"obstacles[2].disk.radius"``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or _TOP_KEY


def _unwrap(tp: Any) -> Any:
    """Strip Annotated and Optional from an annotation."""
    while True:
        origin = get_origin(tp)
        if origin is Annotated:
            tp = get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            if len(args) != 1:
                return tp
            tp = args[0]
        else:
            return tp


def _model_at(root: type[BaseModel], loc: Sequence[str | int]) -> type[BaseModel] | None:
    """The schema model that validates the mapping at ``loc`` (None if not a model)."""
    tp: Any = root
    for part in loc:
        tp = _unwrap(tp)
        if isinstance(part, int):
            if get_origin(tp) is not list:
                return None
            tp = get_args(tp)[0]
        else:
            if not (isinstance(tp, type) and issubclass(tp, BaseModel)):
                return None
            f = tp.model_fields.get(part)
            if f is None:
                return None
            tp = f.annotation
    tp = _unwrap(tp)
    return tp if isinstance(tp, type) and issubclass(tp, BaseModel) else None


def _describe(value: Any) -> str:
    """A short description of a YAML value for messages."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, int) and len(str(abs(value))) > 30:
        return f"an integer of {len(str(abs(value)))} digits"
    if isinstance(value, (int, float)):
        return repr(value)
    return f"a {type(value).__name__}"


def _sexagesimal_hint(text: str) -> str:
    """For ``1:30``: YAML 1.1's base-60 reading (90), which this loader does not make."""
    if not _SEXAGESIMAL.fullmatch(text.strip()):
        return ""
    return (
        " (base-60 numbers such as 1:30 are not read as numbers: write the value in "
        "plain decimal, e.g. 90 for 1:30)"
    )


def _unknown_key_rule(key: str, allowed: Sequence[str], what: str, where: str = "") -> str:
    near = difflib.get_close_matches(key, allowed, n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    return f"unknown {what} {key!r}{where}{hint} (expected one of: {', '.join(allowed)})"


def _num(v: Any) -> str:
    """A bound for a message: 0.0 -> 0."""
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return repr(v)


def _rule(err: Mapping[str, Any], root: type[BaseModel], loc: Sequence[str | int]) -> str:
    """A readable rule for one pydantic error."""
    kind = err["type"]
    ctx = err.get("ctx") or {}
    value = err.get("input")
    if kind == "missing":
        return "required key is missing"
    if kind == "extra_forbidden":
        parent = _model_at(root, loc[:-1])
        allowed = list(parent.model_fields) if parent is not None else []
        what = "shape key" if parent in (ObstacleModel, WorkspaceModel) else "key"
        return _unknown_key_rule(str(loc[-1]), allowed, what)
    if kind in ("float_type", "float_parsing", "int_type") and isinstance(value, str):
        sexagesimal = _sexagesimal_hint(value)
        if sexagesimal:
            return f"must be a number, got {_describe(value)}{sexagesimal}"
    if kind in ("float_type", "float_parsing"):
        if isinstance(value, int) and not isinstance(value, bool):  # beyond the float range
            return f"must be at most 10⁶ in magnitude, got {_describe(value)}"
        return f"must be a number, got {_describe(value)}"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        return f"must be an integer, got {_describe(value)}"
    if kind == "string_type":
        return f"must be a string, got {_describe(value)}"
    if kind == "finite_number":
        return f"must be a finite number, got {value!r}"
    if kind == "greater_than":
        return f"must be greater than {_num(ctx.get('gt'))}, got {_describe(value)}"
    if kind == "less_than":
        return f"must be less than {_num(ctx.get('lt'))}, got {_describe(value)}"
    if kind == "greater_than_equal":
        return f"must be at least {_num(ctx.get('ge'))}, got {_describe(value)}"
    if kind == "too_short":
        n = ctx.get("min_length")
        if loc and loc[-1] == "name":
            return "must not be empty"
        return f"must have at least {n} items, got {ctx.get('actual_length')}"
    if kind == "string_too_short":
        return "must not be empty"
    if kind == "too_long":
        return f"must have at most {ctx.get('max_length')} items"
    if kind == "list_type":
        return f"must be a list, got {_describe(value)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"must be a mapping (key: value), got {_describe(value)}"
    if kind == "literal_error":
        return f"must be {ctx.get('expected')}, got {_describe(value)}"
    if kind == "value_error":
        return str(ctx.get("error", err.get("msg", "invalid value")))
    return str(err.get("msg", "invalid value"))


def _schema_error(
    e: ValidationError,
    root: type[BaseModel],
    file: str,
    node: yaml.Node | None,
    prefix: tuple[str | int, ...] = (),
) -> ScenarioError:
    """The first error of a ValidationError as a ScenarioError."""
    errs = e.errors()
    err = errs[0]
    loc = tuple(err["loc"])
    rule = _rule(err, root, loc)
    if len(errs) > 1:
        rule += f" (and {len(errs) - 1} more problem{'s' if len(errs) > 2 else ''})"
    full = prefix + loc
    return ScenarioError(file, dotted(full), rule, line=_line_of(node, full))


# --------------------------------------------------------------------------------------
# From the validated file to a Scenario.
# --------------------------------------------------------------------------------------


class _Checker:
    """Raises ScenarioErrors that point at a key of one file."""

    def __init__(self, file: str, node: yaml.Node | None) -> None:
        self.file = file
        self.node = node

    def error(self, loc: tuple[str | int, ...], rule: str) -> ScenarioError:
        return ScenarioError(self.file, dotted(loc), rule, line=_line_of(self.node, loc))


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


def _dimension(doc: ScenarioFile, chk: _Checker) -> int:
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


def _controller(doc: ScenarioFile, dim: int, chk: _Checker) -> dict[str, Any]:
    """The controller's type-specific keys, checked against its type."""
    ctype = doc.controller.type
    known = family_names()
    if ctype not in known:
        raise chk.error(
            ("controller", "type"),
            _unknown_key_rule(ctype, sorted(known), "controller type"),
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
        err = e.errors()[0]
        loc = tuple(err["loc"])
        if err["type"] == "extra_forbidden":
            allowed = ["type", "safety_margin", *keys_model.model_fields]
            rule = _unknown_key_rule(str(loc[-1]), allowed, "key", f" for {ctype}")
            raise chk.error(("controller", *loc), rule) from None
        raise _schema_error(e, keys_model, chk.file, chk.node, ("controller",)) from None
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


def _points_to_target_frame(
    ctype: str, params: Mapping[str, Any], target: tuple[float, ...]
) -> dict[str, Any]:
    """The point keys of the controller (kind ``disk``) moved by −target, like the world."""
    out = dict(params)
    for key in _point_keys(ctype) & set(out):
        v = out[key]
        center = tuple(a - b for a, b in zip(v["center"], target, strict=True))
        out[key] = FrozenMapping({**v, "center": center})
    return out


def _robot(doc: ScenarioFile, chk: _Checker) -> tuple[tuple[float, ...], ...]:
    """The starts, with the robot's keys checked against its model."""
    robot = doc.robot
    if robot.start is not None and robot.starts is not None:
        raise chk.error(("robot",), "give either start (one start) or starts (a list), not both")
    if robot.start is None and robot.starts is None:
        raise chk.error(("robot",), "needs start: [x, y] (one start) or starts: [[x, y], ...]")
    if robot.starts is not None and not robot.starts:
        raise chk.error(("robot", "starts"), "must hold at least one start")
    if robot.model not in AVAILABLE_MODELS:
        raise chk.error(
            ("robot", "model"),
            f"{robot.model!r} is not available yet in this version "
            f"(available: {', '.join(sorted(AVAILABLE_MODELS))})",
        )
    if robot.model != "unicycle":
        for key in UNICYCLE_KEYS:
            if getattr(robot, key) is not None:
                raise chk.error(
                    ("robot", key), f"applies to model: unicycle only (model is {robot.model})"
                )
    starts = [robot.start] if robot.start is not None else list(robot.starts or [])
    return tuple(tuple(float(c) for c in s) for s in starts)


class ErrorAt(Protocol):
    """What turns a key and a rule into the file's error (a scenario's or a campaign's)."""

    def error(self, loc: tuple[str | int, ...], rule: str) -> Exception: ...


def sensing_key_rules(s: Any, chk: ErrorAt) -> None:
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


def _sensing(doc: ScenarioFile, chk: _Checker) -> SensingSpec:
    s = doc.sensing if doc.sensing is not None else SensingModel()
    sensing_key_rules(s, chk)
    if s.type not in AVAILABLE_SENSING:
        raise chk.error(
            ("sensing", "type"),
            f"{s.type!r} is not available yet in this version "
            f"(available: {', '.join(sorted(AVAILABLE_SENSING))})",
        )
    return SensingSpec(
        type=s.type,
        range=s.range,
        resolution_deg=s.resolution_deg,
        noise_std=s.noise_std,
        seed=s.seed,
        elevation_resolution_deg=s.elevation_resolution_deg,
        smoothing_beams=s.smoothing_beams,
        dropout=s.dropout,
    )


def _simulation(doc: ScenarioFile, chk: _Checker) -> SimulationSpec:
    s = doc.simulation if doc.simulation is not None else SimulationModel()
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
    if s.control_rate is not None and not SAMPLED_DATA_AVAILABLE:
        raise chk.error(
            ("simulation", "control_rate"),
            "the sampled-data time model is not available yet in this version "
            "(leave control_rate out, or null, for the continuous model)",
        )
    return SimulationSpec(
        t_max=s.t_max,
        dt=s.dt,
        control_rate=s.control_rate,
        goal_tolerance=s.goal_tolerance,
        stall_window=s.stall_window,
        stall_distance=s.stall_distance,
        max_wall_time=s.max_wall_time,
    )


# --------------------------------------------------------------------------------------
# Bounds on magnitudes and on work: every number is finite and of a size this version can
# compute with, and what a file asks for (integration steps, beams, boundary samples) is
# bounded before anything is built.  Each bound is refused with the key and the numbers.
# --------------------------------------------------------------------------------------

MAX_MAGNITUDE = 1e6
"""Every coordinate, length, time, speed, gain and angle of a file is at most this in
magnitude (metres, seconds, degrees, 1/s): 1000 km, 11 days."""

MIN_RELATIVE_LENGTH = 1e-6
"""Every positive length (a radius, a semi-axis, a box side, a polygon edge, rs, γ, α,
Rs, ...) is at least this fraction of the world's extent L (the side of the box round
every point of the file, at least 1 m): double precision resolves it in every
computation on that world."""

MAX_STEPS = 10_000_000
"""``simulation.t_max / simulation.dt``: the integration steps of one run."""

MAX_BEAMS = 100_000
"""Beams in one LiDAR scan (2D: 360°/resolution; 3D: azimuths × elevations)."""

MAX_RAYS = 100_000_000
"""Rays one LiDAR run casts: beams per scan × scans (t_max·control_rate, or t_max/dt in
the continuous model, where every integration step scans) — about a minute of ray
casting."""

MAX_BOUNDARY_SAMPLES = 10_000
"""``hybrid_nonconvex_2d``: points at which the admissibility of α samples the
boundaries (every α/8 along the obstacles and the workspace, Assumption 4.2)."""

MAX_OBSTACLES = 1_000
"""Obstacles in one file (the rules between obstacles look at every pair)."""

MAX_VERTICES = 10_000
"""Vertices of one polygon or polytope."""

MAX_STARTS = 1_000
"""Starts in one file (one run each)."""

MIN_TURN_RATE = 0.5
"""``model: unicycle``: κω·ωmax in rad/s (the landing analysis simulates the turn for
4π/(κω·ωmax) + 1 seconds)."""

MAX_UNICYCLE_GAIN = 1_000.0
"""``model: unicycle``: κν and κω (dimensionless) and the exponent n."""

MAX_JUMPS = 1_000_000_000
"""``controller.max_jumps``."""

MAX_SEED = 2**63 - 1
"""``sensing.seed``."""

def _keys_of_unit(ctype: str, unit: Unit) -> frozenset[str]:
    """The controller keys of ``ctype`` in ``unit``: lengths (metres) are held to the
    world's scale, gains of a velocity law u = −κx (1/s) to κ·dt ≤ 1."""
    return keys_with_unit(controller_keys(ctype), unit)


def _shape_box(kind: str, spec: Any) -> list[list[float]]:
    """Points whose bounding box holds the shape."""
    if kind == "polygon":
        return [list(p) for p in spec]
    if kind == "polytope":
        return [list(p) for p in spec.vertices]
    if kind == "box":
        return [list(spec.min), list(spec.max)]
    size = spec.radius if hasattr(spec, "radius") else max(spec.semi_axes, default=0.0)
    return [[c - size for c in spec.center], [c + size for c in spec.center]]


def _extent(doc: ScenarioFile) -> tuple[float, str]:
    """L: the largest side of the box round every point of the file (target, starts,
    obstacles, workspace), at least 1 m, and which keys span it.  Called once every
    number is known finite and at most :data:`MAX_MAGNITUDE`."""
    points: list[tuple[tuple[str | int, ...], list[float]]] = []
    if doc.target is not None:
        points.append((("target",), list(doc.target)))
    if doc.robot.start is not None:
        points.append((("robot", "start"), list(doc.robot.start)))
    points.extend((("robot", "starts", i), list(s)) for i, s in enumerate(doc.robot.starts or []))
    shapes: list[tuple[tuple[str | int, ...], tuple[str, Any]]] = [
        (("obstacles", i), item.choice()) for i, item in enumerate(doc.obstacles or [])
    ]
    if doc.workspace is not None:
        shapes.append((("workspace",), doc.workspace.choice()))
    for loc, (kind, spec) in shapes:
        points.extend(((*loc, kind), p) for p in _shape_box(kind, spec))
    extent, span = 1.0, ""
    dim = max((len(p) for _, p in points), default=0)
    for c in range(dim):
        values = [(p[c], loc) for loc, p in points if len(p) > c]
        if values:
            lo, hi = min(values), max(values)
            if hi[0] - lo[0] > extent:
                extent, span = hi[0] - lo[0], f"from {dotted(lo[1])} to {dotted(hi[1])}"
    return extent, span


def _numbers(value: Any, loc: tuple[str | int, ...]) -> Iterator[tuple[tuple[str | int, ...], Any]]:
    """Every number in a validated model (or list), with its key, depth first."""
    if isinstance(value, BaseModel):
        for name in type(value).model_fields:
            yield from _numbers(getattr(value, name), (*loc, name))
        for name, v in (value.model_extra or {}).items():
            yield from _numbers(v, (*loc, name))
    elif isinstance(value, Mapping):
        for name, v in value.items():
            yield from _numbers(v, (*loc, str(name)))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            yield from _numbers(v, (*loc, i))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield loc, value


def _magnitudes(doc: ScenarioFile, params: Mapping[str, Any], chk: _Checker) -> float:
    """Every number of the file finite and at most :data:`MAX_MAGNITUDE`; the counts and
    integers bounded; every positive length at least ``MIN_RELATIVE_LENGTH·L``.
    Returns L (:func:`_extent`)."""
    obstacles = doc.obstacles or []
    if len(obstacles) > MAX_OBSTACLES:
        raise chk.error(
            ("obstacles",), f"has {len(obstacles)} obstacles; at most {MAX_OBSTACLES:,} per file"
        )
    starts = doc.robot.starts or []
    if len(starts) > MAX_STARTS:
        raise chk.error(
            ("robot", "starts"), f"has {len(starts)} starts; at most {MAX_STARTS:,} per file"
        )
    shapes: list[tuple[tuple[str | int, ...], _OneOf]] = [
        (("obstacles", i), item) for i, item in enumerate(obstacles)
    ]
    if doc.workspace is not None:
        shapes.append((("workspace",), doc.workspace))
    for loc, item in shapes:
        kind, spec = item.choice()
        points = spec if kind == "polygon" else getattr(spec, "vertices", [])
        if len(points) > MAX_VERTICES:
            where = (*loc, kind) if kind == "polygon" else (*loc, kind, "vertices")
            raise chk.error(
                where, f"has {len(points):,} vertices; at most {MAX_VERTICES:,} per shape"
            )
    integers: dict[tuple[str | int, ...], int] = {
        ("controller", "max_jumps"): MAX_JUMPS,
        ("sensing", "seed"): MAX_SEED,
        ("robot", "n"): int(MAX_UNICYCLE_GAIN),
        ("sensing", "smoothing_beams"): MAX_BEAMS,
    }
    for loc, v in _numbers(doc, ()):
        if loc in integers:
            if v > integers[loc]:
                raise chk.error(loc, f"must be at most {integers[loc]:,}, got {_describe(v)}")
            continue
        if isinstance(v, int) and abs(v) > 2**53:
            raise chk.error(loc, f"must be at most 10⁶ in magnitude, got {v:.3e}")
        if not math.isfinite(v):  # the schema refuses them; a controller key may be Any
            raise chk.error(loc, f"must be a finite number, got {v!r}")
        if abs(v) > MAX_MAGNITUDE:
            raise chk.error(
                loc,
                f"must be at most 10⁶ in magnitude (metres, seconds, degrees, 1/s), got {v!r}",
            )
    extent, span = _extent(doc)
    floor = MIN_RELATIVE_LENGTH * extent
    world = f"L = {extent:.6g} m, the side of the box round every point of the file" + (
        f", {span}" if span else ""
    )
    lengths: list[tuple[tuple[str | int, ...], float]] = []
    for loc, item in shapes:
        kind, spec = item.choice()
        at = (*loc, kind)
        if kind in ("disk", "sphere"):
            lengths.append(((*at, "radius"), spec.radius))
        elif kind in ("ellipse", "ellipsoid"):
            lengths.extend(((*at, "semi_axes", j), a) for j, a in enumerate(spec.semi_axes))
        elif kind == "box":
            sides = [hi - lo for lo, hi in zip(spec.min, spec.max, strict=False)]
            lengths.extend(((*at, "max"), d) for d in sides if d > 0.0)
        elif kind == "polygon":
            n = len(spec)
            for j in range(n):
                d = math.dist(spec[j], spec[(j + 1) % n])
                if 0.0 < d < floor:
                    raise chk.error(
                        (*at, (j + 1) % n),
                        f"lies {d:.3g} m from vertex {j}: vertices closer than "
                        f"10⁻⁶·L = {floor:.3g} m ({world}) cannot be told apart; "
                        "merge them",
                    )
    if doc.robot.radius > 0.0:
        lengths.append((("robot", "radius"), doc.robot.radius))
    if doc.controller.safety_margin is not None:
        lengths.append((("controller", "safety_margin"), doc.controller.safety_margin))
    length_keys = _keys_of_unit(doc.controller.type, "m")
    for key, v in params.items():
        if key in length_keys and isinstance(v, float):
            lengths.append((("controller", key), v))
        if key == "workspace_disk":
            lengths.append((("controller", key, "radius"), float(v["radius"])))
    if doc.sensing is not None:
        for key in ("range", "noise_std"):
            v = getattr(doc.sensing, key)
            if v:
                lengths.append((("sensing", key), v))
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    lengths.append((("simulation", "goal_tolerance"), sim.goal_tolerance))
    lengths.append((("simulation", "stall_distance"), sim.stall_distance))
    for loc, d in lengths:
        if d < floor:
            raise chk.error(
                loc,
                f"{d:.3g} m is below 10⁻⁶·L = {floor:.3g} m: every length must be at least "
                f"10⁻⁶ of the world's extent ({world})",
            )
    s = params.get("s")
    if s is not None and math.hypot(*s) < MIN_RELATIVE_LENGTH:
        raise chk.error(
            ("controller", "s"),
            f"must be a direction of norm at least {MIN_RELATIVE_LENGTH:g}, got "
            f"norm {math.hypot(*s):.3g}",
        )
    return extent


def _work(
    doc: ScenarioFile, params: Mapping[str, Any], extent: float, dim: int, chk: _Checker
) -> None:
    """The work a file asks for, bounded: steps, gains against dt, speeds, beams, the
    unicycle's turn, the boundary samples of the chapter-4 admissibility check."""
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    steps = sim.t_max / sim.dt
    if steps > MAX_STEPS:
        raise chk.error(
            ("simulation", "dt"),
            f"t_max/dt = {sim.t_max:g}/{sim.dt:g} = {steps:.3g} integration steps, more than "
            f"{MAX_STEPS:,} per run: raise dt to at least {sim.t_max / MAX_STEPS:.3g} or "
            "lower t_max",
        )
    for key in sorted(_keys_of_unit(doc.controller.type, "1/s") & set(params)):
        v = params[key]
        if isinstance(v, float) and v * sim.dt > 1.0:
            raise chk.error(
                ("controller", key),
                f"{key} = {v:g} /s with dt = {sim.dt:g} s: a gain's time constant 1/{key} "
                f"must be at least one integration step (κ·dt ≤ 1): at most {1.0 / sim.dt:g}, "
                "or lower simulation.dt",
            )
    if doc.controller.type == "navigation_function" and "kappa" in params:
        kappa = float(params["kappa"])
        # φ = ‖x‖²/(‖x‖^{2κ} + β)^{1/κ} (1.1): ‖x‖^{2κ} and β^κ must stay finite
        reach = 2.0 * max(extent, 1.0)
        digits = 2.0 * kappa * math.log10(reach)
        if digits > 200.0:
            raise chk.error(
                ("controller", "kappa"),
                f"κ = {kappa:g} makes ‖x‖^(2κ) of (1.1) reach 10^{digits:.0f} in this world "
                f"(distances up to {reach:.4g} m); κ must keep it below 10^200: at most "
                f"{100.0 / math.log10(reach):.4g}",
            )
    robot = doc.robot
    speed = robot.max_speed
    if speed is not None:
        gain = robot.kappa_nu if robot.kappa_nu is not None else 1.0
        if speed * gain * sim.dt > extent:
            raise chk.error(
                ("robot", "max_speed"),
                f"{speed * gain:g} m/s crosses more than the world's extent L = {extent:.6g} m "
                f"in one integration step dt = {sim.dt:g} s: at most {extent / sim.dt:.4g} m/s",
            )
    if robot.model == "unicycle":
        for key in ("kappa_nu", "kappa_omega"):
            v = getattr(robot, key)
            if v is not None and v > MAX_UNICYCLE_GAIN:
                raise chk.error(("robot", key), f"must be at most {MAX_UNICYCLE_GAIN:g}, got {v:g}")
        omega = robot.max_turn_rate if robot.max_turn_rate is not None else _DEFAULT_TURN_RATE
        k_omega = robot.kappa_omega if robot.kappa_omega is not None else 1.0
        if k_omega * omega < MIN_TURN_RATE:
            key = "max_turn_rate" if robot.max_turn_rate is not None else "kappa_omega"
            raise chk.error(
                ("robot", key),
                f"κω·ωmax = {k_omega:g} × {omega:g} = {k_omega * omega:.3g} rad/s: the robot "
                f"must turn at least {MIN_TURN_RATE:g} rad/s (a half turn in "
                f"{math.pi / MIN_TURN_RATE:.0f} s) for the landing analysis of the band",
            )
    _beams(doc, dim, chk)
    if doc.controller.type == "hybrid_nonconvex_2d" and "alpha" in params:
        _boundary_samples(doc, float(params["alpha"]), chk)


_DEFAULT_TURN_RATE = 2.84
"""ωmax of a unicycle without ``max_turn_rate`` (the Turtlebot3 Burger's, UnicycleParams)."""


def _beam_counts(sensing: SensingModel | SensingSpec, dim: int) -> tuple[float, float, float]:
    """(beams per scan, azimuth spacing, elevation spacing in degrees) of a LiDAR."""
    az = sensing.resolution_deg or (_DEFAULT_RES_2D if dim == 2 else _DEFAULT_RES_3D)
    n = 360.0 / az
    if dim == 2:
        return n, az, 0.0
    el = sensing.elevation_resolution_deg or _DEFAULT_RES_3D
    return n * (180.0 / el + 1.0), az, el


_DEFAULT_RES_2D = 1.0
_DEFAULT_RES_3D = 2.0


def _beams(doc: ScenarioFile, dim: int, chk: _Checker) -> None:
    """At most :data:`MAX_BEAMS` beams per scan, at least 2 per axis."""
    s = doc.sensing
    if s is None or s.type != "lidar":
        return
    n, az, el = _beam_counts(s, dim)
    if az > 180.0:
        raise chk.error(
            ("sensing", "resolution_deg"),
            f"{az:g}° gives fewer than 2 beams per turn; it must be at most 180° "
            "(and fine enough for the robot: see sensing.range)",
        )
    if el > 90.0:
        raise chk.error(
            ("sensing", "elevation_resolution_deg"),
            f"{el:g}° gives fewer than 3 elevations from −90° to 90°; at most 90°",
        )
    if n > MAX_BEAMS:
        if dim == 3 and s.elevation_resolution_deg is not None and el < az:
            key = "elevation_resolution_deg"
        else:
            key = "resolution_deg"
        raise chk.error(
            ("sensing", key),
            f"{n:.4g} beams per scan, more than {MAX_BEAMS:,}: coarsen the resolution "
            f"(2D: at least {360.0 / MAX_BEAMS:g}°)",
        )
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    rate = sim.control_rate
    scans = sim.t_max * rate if rate is not None else sim.t_max / sim.dt
    if n * scans > MAX_RAYS:
        how = (
            f"t_max × control_rate = {sim.t_max:g} s × {rate:g} Hz"
            if rate is not None
            else f"t_max/dt = {sim.t_max:g}/{sim.dt:g} (no control_rate: every step scans)"
        )
        raise chk.error(
            ("sensing", "resolution_deg"),
            f"{n:.4g} beams per scan and {scans:.4g} scans per run ({how}) cast {n * scans:.3g} "
            f"rays, more than {MAX_RAYS:.0e}: coarsen the resolution, set or lower "
            "simulation.control_rate, or lower t_max",
        )
    if s.smoothing_beams is not None and s.smoothing_beams > n:
        raise chk.error(
            ("sensing", "smoothing_beams"),
            f"averages {s.smoothing_beams} beams, more than the {n:.0f} of a scan",
        )


def beam_gap_check(sensing: SensingSpec, dim: int, ra: float) -> str | None:
    """The rule between the beam spacing, the range and the robot: adjacent beams are at
    most ra = r + rs apart at the sensing range, 2·Rs·sin(Δθ/2) ≤ ra, so no obstacle
    wider than the robot's dilated disk B(x, ra) lies between two beams unseen.  Returns
    the reason it fails (None: it holds)."""
    if sensing.type != "lidar" or sensing.range is None:
        return None
    worst = max(
        sensing.resolution_deg or (_DEFAULT_RES_2D if dim == 2 else _DEFAULT_RES_3D),
        (sensing.elevation_resolution_deg or _DEFAULT_RES_3D) if dim == 3 else 0.0,
    )
    gap = 2.0 * sensing.range * math.sin(math.radians(worst) / 2.0)
    if gap <= ra:
        return None
    best = math.degrees(2.0 * math.asin(min(1.0, ra / (2.0 * sensing.range))))
    longest = ra / (2.0 * math.sin(math.radians(worst) / 2.0))
    return (
        f"adjacent beams {worst:g}° apart are {gap:.4g} m apart at the range Rs = "
        f"{sensing.range:g} m, more than ra = r + rs = {ra:.4g} m (an obstacle narrower "
        f"than that could lie between two beams unseen): a resolution of at most "
        f"{best:.4g}° or a range of at most {longest:.4g} m"
    )


GAP_PROBABILITY_PER_SCAN = 1e-6
"""The dropout rule's bound on the chance that one scan holds a run of dropped beams
wider than the beam-spacing rule allows (:func:`dropout_gap_check`)."""

MEASURED_DROPOUT = 0.10
"""The largest dropped-beam fraction the sensor-based controllers were measured at
(docs/sensor-safety.md, "The envelope"): above it the loader refuses the file."""


def _widest_likely_gap(n: float, p: float) -> int:
    """k: the fewest consecutive dropped beams whose chance somewhere in a scan of n beams,
    at most n·p^k, is below GAP_PROBABILITY_PER_SCAN (0 when p = 0)."""
    if p <= 0.0:
        return 0
    k = math.ceil(math.log(GAP_PROBABILITY_PER_SCAN / n) / math.log(p))
    return max(1, min(k, int(n)))


def dropout_gap_check(
    sensing: SensingSpec, dim: int, ra: float, gamma: float
) -> tuple[str, str] | None:
    """The dropped-beam rule: (key, reason) when it fails, None when it holds.

    A LiDAR that drops each beam with probability p leaves runs of missing beams; a run
    of k has probability at most n·p^k somewhere in a scan of n beams.  With k the
    shortest run whose probability is below :data:`GAP_PROBABILITY_PER_SCAN`, the widest
    gap to be expected between valid beams is (k + 1)·Δθ.  The beam-spacing rule of
    :func:`beam_gap_check` must then hold for that gap at the distance ra + γ where the
    controller enters the band, 2·(ra + γ)·sin((k + 1)Δθ/2) ≤ ra, so no obstacle wider than
    B(x, ra) hides in a gap of dropped beams where the controller decides.  Beyond the
    measured envelope (p > :data:`MEASURED_DROPOUT`) the file is refused whatever the
    geometry: the guarantee is measured, not proved (docs/sensor-safety.md).
    """
    p = sensing.dropout
    if sensing.type != "lidar" or p <= 0.0:
        return None
    if p > MEASURED_DROPOUT:
        return "dropout", (
            f"{p:g} of the beams dropped is outside the envelope the sensor-based "
            f"controllers were measured in (at most {MEASURED_DROPOUT:g}, "
            "docs/sensor-safety.md): at most that"
        )
    n, az, el = _beam_counts(sensing, dim)
    worst = max(az, el)
    k = _widest_likely_gap(n, p)
    reach = ra + gamma
    chord = 2.0 * reach * math.sin(math.radians((k + 1) * worst) / 2.0)
    if chord <= ra:
        return None
    k_max = math.floor(2.0 * math.degrees(math.asin(min(1.0, ra / (2.0 * reach)))) / worst) - 1
    if k_max >= 1:
        p_max = (GAP_PROBABILITY_PER_SCAN / n) ** (1.0 / k_max)
        nearest = f"a dropout of at most {p_max:.3g}, or finer beams"
    else:
        nearest = "finer beams (at this spacing one dropped beam is already too wide a gap)"
    return "dropout", (
        f"with {p:g} of the beams dropped, runs of {k} dropped beams ({k + 1} × {worst:g}° "
        f"between valid beams) are likelier than {GAP_PROBABILITY_PER_SCAN:g} per scan of "
        f"{n:.0f} beams; at the band's edge ra + γ = {reach:.4g} m they are {chord:.4g} m "
        f"apart, more than ra = {ra:.4g} m (an obstacle could hide there where the "
        f"controller decides): {nearest}"
    )


def _perimeter(kind: str, spec: Any) -> float:
    """The length of a 2D shape's boundary (Ramanujan's bound for an ellipse)."""
    if kind == "polygon":
        n = len(spec)
        return sum(math.dist(spec[j], spec[(j + 1) % n]) for j in range(n))
    if kind == "box":
        return 2.0 * sum(hi - lo for lo, hi in zip(spec.min, spec.max, strict=False))
    if kind == "disk":
        return 2.0 * math.pi * spec.radius
    if kind == "ellipse":
        a, b = [*spec.semi_axes, 0.0, 0.0][:2]
        return math.pi * (3.0 * (a + b) - math.sqrt(max(0.0, (3.0 * a + b) * (a + 3.0 * b))))
    return 0.0


def _boundary_samples(doc: ScenarioFile, alpha: float, chk: _Checker) -> None:
    """Chapter 4: the admissibility of α samples ∂O^M every α/8 (Assumption 4.2); the
    boundaries of the file (obstacles and workspace, an upper bound of the reshaped
    ones) must need at most :data:`MAX_BOUNDARY_SAMPLES` samples."""
    shapes = [item.choice() for item in doc.obstacles or []]
    if doc.workspace is not None:
        shapes.append(doc.workspace.choice())
    length = sum(_perimeter(kind, spec) for kind, spec in shapes)
    n = 8.0 * length / alpha
    if n > MAX_BOUNDARY_SAMPLES:
        raise chk.error(
            ("controller", "alpha"),
            f"the boundaries of the obstacles and the workspace are {length:.4g} m long; the "
            f"admissibility check samples them every α/8 = {alpha / 8:.3g} m: {n:.3g} "
            f"samples, more than the {MAX_BOUNDARY_SAMPLES:,} this version checks (the "
            f"world is too large or too detailed for α = {alpha:g}: at most "
            f"{MAX_BOUNDARY_SAMPLES * alpha / 8:.4g} m of boundary, or α at least "
            f"{8.0 * length / MAX_BOUNDARY_SAMPLES:.3g})",
        )


def _check_polygon(
    vertices: Sequence[Sequence[float]], loc: tuple[str | int, ...], chk: _Checker
) -> None:
    """A polygon's vertices: at least 3 distinct, not all on one line, a simple boundary
    (no edge crossing or touching another).  Refused in our words with the vertices'
    indices in the file's list."""
    import numpy as np
    import shapely

    v = np.array(vertices, dtype=np.float64)
    keep = np.any(v != np.roll(v, 1, axis=0), axis=1)
    if not np.any(keep):
        keep[0] = True
    distinct = v[keep]
    if len(distinct) < 3:
        raise chk.error(loc, f"a polygon needs at least 3 distinct vertices, got {len(distinct)}")
    d = distinct - distinct[0]
    far = int(np.argmax(np.hypot(d[:, 0], d[:, 1])))
    span = float(np.hypot(*d[far]))
    cross = d[:, 0] * d[far, 1] - d[:, 1] * d[far, 0]
    if span == 0.0 or float(np.max(np.abs(cross))) <= 1e-12 * span * span:
        raise chk.error(
            loc,
            f"collinear/degenerate polygon: its {len(distinct)} vertices lie on one line, "
            "so it has no area; give at least 3 vertices not on one line",
        )
    ring = shapely.Polygon(distinct)
    if ring.is_valid and ring.exterior.is_simple:
        return
    raise chk.error(loc, _crossing_rule(v))


def _crossing_rule(v: Any) -> str:
    """Where a polygon's boundary crosses or touches itself, in words: the first pair of
    non-adjacent edges that meet (edge k runs from vertex k to vertex k + 1)."""
    import numpy as np

    n = len(v)
    nxt = np.roll(v, -1, axis=0)
    edges = np.flatnonzero(np.any(v != nxt, axis=1))
    m = len(edges)
    p, r = v[edges], nxt[edges] - v[edges]
    for x in range(m - 2):
        ys = np.arange(x + 2, m - 1 if x == 0 else m)  # not adjacent round the ring
        if len(ys) == 0:
            continue
        q, s = p[ys], r[ys]
        qp = q - p[x]
        den = r[x, 0] * s[:, 1] - r[x, 1] * s[:, 0]
        cross_qp = qp[:, 0] * r[x, 1] - qp[:, 1] * r[x, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / den
            u = cross_qp / den
            rr = float(r[x] @ r[x])
            t0, t1 = (qp @ r[x]) / rr, ((qp + s) @ r[x]) / rr
        crossing = (den != 0.0) & (t >= 0.0) & (t <= 1.0) & (u >= 0.0) & (u <= 1.0)
        overlap = (den == 0.0) & (cross_qp == 0.0) & (np.maximum(t0, t1) >= 0.0)
        overlap &= np.minimum(t0, t1) <= 1.0
        hit = np.flatnonzero(crossing | overlap)
        if len(hit):
            i, k = int(edges[x]), int(edges[ys[hit[0]]])
            return (
                f"the boundary crosses or touches itself: edge {i} (vertex {i} to vertex "
                f"{(i + 1) % n}) meets edge {k} (vertex {k} to vertex {(k + 1) % n}); a "
                "polygon must be simple: list its vertices in order round its boundary, "
                "with no edge meeting another"
            )
    return (
        "the boundary crosses or touches itself (a polygon must be simple: list its "
        "vertices in order round its boundary, with no edge meeting another)"
    )


def _build_shape(kind: str, spec: Any, loc: tuple[str | int, ...], chk: _Checker) -> Any:
    """One 2D geometry object; its constructor's ValueError is reported at ``loc``."""
    from hybridnav import geometry

    try:
        if kind == "polygon":
            _check_polygon(spec, loc, chk)
            return geometry.Polygon(tuple(tuple(p) for p in spec))
        if kind == "disk":
            return geometry.Disk(tuple(spec.center), spec.radius)
        if kind == "ellipse":
            return geometry.Ellipse(
                tuple(spec.center), tuple(spec.semi_axes), math.radians(spec.angle_deg)
            )
        if kind == "box":
            for c, (lo, hi) in enumerate(zip(spec.min, spec.max, strict=True)):
                if not lo < hi:
                    raise chk.error(
                        (*loc, "max"),
                        f"must exceed min in every coordinate: coordinate {c} has "
                        f"min = {lo!r}, max = {hi!r}",
                    )
            if len(spec.min) == 3:
                return geometry.Box3D(tuple(spec.min), tuple(spec.max))
            return geometry.Box(tuple(spec.min), tuple(spec.max))
        if kind == "sphere":
            return geometry.Sphere(tuple(spec.center), spec.radius)
        if kind == "ellipsoid":
            return geometry.Ellipsoid(tuple(spec.center), tuple(spec.semi_axes))
        if kind == "polytope":
            return geometry.Polytope(tuple(tuple(v) for v in spec.vertices))
    except ValueError as e:
        raise chk.error(loc, str(e)) from None
    raise chk.error(loc, f"{kind} is not available yet in this version")


def _world(doc: ScenarioFile, target: tuple[float, ...], chk: _Checker) -> Any:
    """The World, translated so the target is the origin."""
    from hybridnav import geometry
    from hybridnav.world import World

    obstacles = []
    for i, item in enumerate(doc.obstacles or []):
        kind, spec = item.choice()
        obstacles.append(_build_shape(kind, spec, ("obstacles", i, kind), chk))
    workspace: Any = None
    if doc.workspace is not None:
        kind, spec = doc.workspace.choice()
        shape = _build_shape(kind, spec, ("workspace", kind), chk)
        try:
            if isinstance(shape, geometry.Sphere | geometry.Box3D):
                workspace = geometry.Workspace3D(shape)
            else:
                workspace = geometry.Workspace(shape)
        except ValueError as e:
            raise chk.error(("workspace", kind), str(e)) from None
    try:
        world = World(tuple(obstacles), workspace)
    except ValueError as e:
        raise chk.error(("obstacles",), str(e)) from None
    return world.translated(tuple(-c for c in target))


def _check_points(
    world: Any,
    radius: float,
    target: tuple[float, ...],
    starts: tuple[tuple[float, ...], ...],
    start_keys: Sequence[tuple[str | int, ...]],
    chk: _Checker,
) -> None:
    """No start overlaps an obstacle or leaves the workspace; the target is free.

    Controller-independent; the controller adds its own margins (W_ra) afterwards.
    """
    points: list[tuple[tuple[str | int, ...], tuple[float, ...], str]] = [
        (("target",), (0.0,) * len(target), "the target")
    ]
    for loc, s in zip(start_keys, starts, strict=True):
        points.append((loc, tuple(a - b for a, b in zip(s, target, strict=True)), "the start"))
    for loc, p, what in points:
        for i, o in enumerate(world.obstacles):
            if o.contains(p):
                raise chk.error(loc, f"{what} lies inside obstacles[{i}] (O_{i + 1})")
            if what == "the start" and o.distance(p) < radius:
                raise chk.error(
                    loc,
                    f"the robot's body overlaps obstacles[{i}] (O_{i + 1}) at the start: "
                    f"distance {o.distance(p):.6g} < radius {radius:.6g}",
                )
        if world.workspace is not None and not world.workspace.contains(p):
            raise chk.error(loc, f"{what} lies outside the workspace")


_OBSTACLE_LABEL = re.compile(r"\bO_([1-9][0-9]*)\b")


def parameter_error_to_scenario_error(
    e: ParameterError, file: str, start_key: str = "robot.starts", line: int | None = None
) -> ScenarioError:
    """A controller's ParameterError as a ScenarioError pointing at the file's key.

    Keys of the controller's own parameters get the prefix ``controller.``; ``robot.start``
    becomes ``start_key`` (the start concerned); keys that already name a top-level
    section (``target``, ``obstacles``, ``obstacles[2]``, ``workspace``, ``robot.radius``)
    are kept.  Thesis labels O_i in the rule get the file's index: ``O_3 (obstacles[2])``.
    """
    key = e.key
    head = re.match(r"[A-Za-z_]*", key)
    if key in ("robot.start", "robot.starts"):
        key = start_key
    elif head is None or head.group(0) not in TOP_LEVEL_KEYS:
        key = f"controller.{key}"

    def label(m: re.Match[str]) -> str:
        index = f"obstacles[{int(m.group(1)) - 1}]"
        return m.group(0) if key.startswith(index) else f"{m.group(0)} ({index})"

    return ScenarioError(file, key, _OBSTACLE_LABEL.sub(label, e.rule), line=line)


def _controller_check(
    ctype: str,
    dim: int,
    world: Any,
    radius: float,
    safety_margin: float | None,
    params: Mapping[str, Any],
    centered: Sequence[tuple[float, ...]],
    start_keys: Sequence[tuple[str | int, ...]],
    chk: _Checker,
    sensing: SensingSpec,
    simulation: SimulationSpec,
    max_speed: float | None,
    unicycle: Any = None,
) -> tuple[float, tuple[Any, ...]]:
    """The rules between the keys, the world and the starts, once everything is built:
    the controller's parameter rules for every start (for the sampled-data model the
    control-period rule of SPEC §5, the noise, sensing, LiDAR and unicycle rules), the
    beam spacing (:func:`beam_gap_check`).  Returns the rs used and the parameters of
    every start."""
    from hybridnav.control.registry import family

    fam = family(ctype)
    overrides = fam.overrides_for(params, sensing.type, sensing.noise_std)
    rs = safety_margin
    derived: list[Any] = []
    for x0, loc in zip(centered, start_keys, strict=True):
        try:
            p = fam.params_for_start(world, radius, safety_margin, overrides, x0)
            if simulation.control_rate is not None:
                fam.sampled_data_check(p, world, centered, simulation.control_rate, max_speed)
            if fam.noise_check is not None:
                fam.noise_check(p, sensing.noise_std)
            gamma = getattr(p, "gamma", None)  # the baselines have no γ-band
            rg = sensing.range
            if rg is not None and gamma is not None and not rg > p.ra + gamma:
                raise chk.error(
                    ("sensing", "range"),
                    f"the sensing radius Rs = {rg:g} must exceed ra + γ = "
                    f"{p.ra + gamma:.6g} so the γ-band of an obstacle is seen whole (§3.5)",
                )
            if sensing.range is not None and fam.sensing_check is not None:
                fam.sensing_check(p, sensing.range)
            if sensing.type == "lidar" and fam.lidar_check is not None:
                fam.lidar_check(p, world, centered, simulation.control_rate, max_speed, sensing)
            if gamma is not None:
                bad = dropout_gap_check(sensing, len(x0), p.ra, gamma)
                if bad is not None:
                    raise chk.error(("sensing", bad[0]), bad[1])
            if unicycle is not None:
                from hybridnav.control.unicycle import unicycle_check

                unicycle_check(p, unicycle, simulation.control_rate)
        except ParameterError as e:
            err = parameter_error_to_scenario_error(e, chk.file, dotted(loc))
            err.line = _line_of(chk.node, _key_loc(err.key))
            raise err from None
        rs = p.rs
        derived.append(p)
    assert rs is not None
    gap = beam_gap_check(sensing, dim, radius + rs)
    if gap is not None:
        key = "resolution_deg"
        if dim == 3 and (sensing.elevation_resolution_deg or _DEFAULT_RES_3D) > (
            sensing.resolution_deg or _DEFAULT_RES_3D
        ):
            key = "elevation_resolution_deg"
        raise chk.error(("sensing", key), gap)
    return float(rs), tuple(derived)


def check_scenario(scenario: Scenario) -> tuple[float, tuple[Any, ...]]:
    """The loader's rules between keys, world and starts, on a scenario built in code (a
    campaign's run): raises :class:`~hybridnav.errors.ScenarioError` naming the scenario
    key, as the loader does; returns rs and the parameters of every start.  The rules on
    the file's text and magnitudes are the loader's alone."""
    given = None if math.isnan(scenario.safety_margin) else scenario.safety_margin
    return _controller_check(
        scenario.controller_type,
        scenario.dimension,
        scenario.world,
        scenario.radius,
        given,
        scenario.controller_params,
        scenario.starts_centered,
        [("robot", "start")] if len(scenario.starts) == 1 else
        [("robot", "starts", i) for i in range(len(scenario.starts))],
        _Checker(f"{scenario.name}.yaml", None),
        scenario.sensing,
        scenario.simulation,
        scenario.max_speed,
        scenario.unicycle,
    )


def _key_loc(key: str) -> tuple[str | int, ...]:
    """``"obstacles[2].disk"`` -> ``("obstacles", 2, "disk")`` (inverse of :func:`dotted`)."""
    out: list[str | int] = []
    for name, index in re.findall(r"([A-Za-z_][A-Za-z_0-9]*)|\[(\d+)\]", key):
        out.append(name if name else int(index))
    return tuple(out)


def _scenario(
    doc: ScenarioFile, file: str, stem: str, source: Path | None, chk: _Checker
) -> Scenario:
    dim = _dimension(doc, chk)
    controller_params = _controller(doc, dim, chk)
    starts = _robot(doc, chk)
    sensing = _sensing(doc, chk)
    simulation = _simulation(doc, chk)
    extent = _magnitudes(doc, controller_params, chk)
    _work(doc, controller_params, extent, dim, chk)
    # -- 3D lidar (chapter 5, §5.6; perception/scan3d.py) --------------------------------
    # resolution_deg is the azimuth spacing, elevation_resolution_deg the ring spacing
    # (both 2° by default, set in runner.perception_for); Rs > ra + γ is checked with the
    # controller's parameters in _controller_check, as for 2D.
    if dim == 3 and sensing.type == "lidar":
        if getattr(sensing, "smoothing_beams", None) is not None:
            raise chk.error(
                ("sensing", "smoothing_beams"),
                "applies to 2D lidar only (the 3D scan perception does not smooth ranges)",
            )
    elif dim == 3 and sensing.type != "map":
        raise chk.error(
            ("sensing", "type"),
            f"{sensing.type!r} sensing is not available yet for 3D scenarios (use map or lidar)",
        )
    # -- end 3D lidar ---------------------------------------------------------------------
    target = tuple(float(c) for c in doc.target) if doc.target is not None else (0.0,) * dim
    world = _world(doc, target, chk)
    controller_params = _points_to_target_frame(doc.controller.type, controller_params, target)
    if doc.robot.start is not None:
        start_keys: list[tuple[str | int, ...]] = [("robot", "start")]
    else:
        start_keys = [("robot", "starts", i) for i in range(len(starts))]
    radius = float(doc.robot.radius)
    unicycle = _unicycle(doc, chk)
    max_speed = unicycle.max_speed if unicycle is not None else doc.robot.max_speed
    _check_points(world, radius, target, starts, start_keys, chk)
    centered = [tuple(a - b for a, b in zip(s, target, strict=True)) for s in starts]
    rs, start_params = _controller_check(
        doc.controller.type,
        dim,
        world,
        radius,
        doc.controller.safety_margin,
        controller_params,
        centered,
        start_keys,
        chk,
        sensing,
        simulation,
        max_speed,
        unicycle,
    )
    scenario = Scenario(
        name=doc.name if doc.name is not None else stem,
        dimension=dim,
        target=target,
        world=world,
        radius=radius,
        starts=starts,
        model=doc.robot.model,
        max_speed=max_speed,
        controller_type=doc.controller.type,
        safety_margin=rs,
        controller_params=FrozenMapping(controller_params),
        sensing=sensing,
        simulation=simulation,
        source=source,
        description=(doc.description or "").strip(),
        heading=math.radians(doc.robot.heading_deg or 0.0),
        unicycle=unicycle,
    )
    return dataclasses.replace(
        scenario, start_params=start_params, start_params_key=scenario.params_key()
    )


def _unicycle(doc: ScenarioFile, chk: _Checker) -> Any:
    """The UnicycleParams of a ``model: unicycle`` robot (Turtlebot3 Burger defaults),
    or None; refuses a controller that cannot drive one."""
    robot = doc.robot
    if robot.model != "unicycle":
        return None
    if not family(doc.controller.type).unicycle:  # every family is loaded only to say why
        raise chk.error(
            ("robot", "model"),
            f"model: unicycle runs with controller.type {' or '.join(unicycle_controllers())} "
            f"(the 2D hybrid controllers, §4.7.1), not {doc.controller.type}",
        )
    from hybridnav.control.unicycle import UnicycleParams

    given: dict[str, Any] = {
        k: v
        for k, v in (
            ("max_speed", robot.max_speed),
            ("max_turn_rate", robot.max_turn_rate),
            ("kappa_nu", robot.kappa_nu),
            ("kappa_omega", robot.kappa_omega),
            ("n", robot.n),
        )
        if v is not None
    }
    try:
        return UnicycleParams(**given)
    except ParameterError as e:  # pragma: no cover - the schema checks the same rules
        raise chk.error(("robot", e.key), e.rule) from None


# --------------------------------------------------------------------------------------
# Public entry points.
# --------------------------------------------------------------------------------------


def parse_scenario(
    text: str, file: str = "<scenario>", *, name: str | None = None, source: Path | None = None
) -> Scenario:
    """Validate the YAML text of a scenario; ``file`` labels the messages.

    ``name`` is the default of the ``name`` key (load_scenario passes the file's stem).
    Raises :class:`~hybridnav.errors.ScenarioError` on the first rule broken.
    """
    data, node = _read_yaml(text, file)
    if data is None:
        raise ScenarioError(
            file, _TOP_KEY, "the file is empty; a scenario needs robot and controller"
        )
    if not isinstance(data, Mapping):
        raise ScenarioError(
            file,
            _TOP_KEY,
            f"must be a mapping of keys ({', '.join(TOP_LEVEL_KEYS)}), got {_describe(data)}",
        )
    try:
        doc = ScenarioFile.model_validate(data)
    except ValidationError as e:
        raise _schema_error(e, ScenarioFile, file, node) from None
    stem = name if name is not None else (Path(file).stem or "scenario")
    return _scenario(doc, file, stem, source, _Checker(file, node))


def shipped_yaml_files(folder: str) -> dict[str, Traversable]:
    """The YAML files shipped in the package folder ``folder``, by name (the file stem)."""
    d = resources.files("hybridnav").joinpath(folder)
    if not d.is_dir():
        return {}
    return {
        f.name.rsplit(".", 1)[0]: f
        for f in d.iterdir()
        if f.is_file() and f.name.endswith((".yaml", ".yml"))
    }


def _shipped() -> dict[str, Traversable]:
    """Shipped scenario files by name (the file stem)."""
    return shipped_yaml_files("scenarios")


def shipped_scenario_path(name: str) -> Traversable | None:
    """The shipped scenario file of that name, or None."""
    return _shipped().get(name)


def load_scenario(path_or_name: str | Path) -> Scenario:
    """Load and validate a scenario from a YAML file, or a shipped scenario by name.

    A :class:`~pathlib.Path`, a string ending in ``.yaml``/``.yml``, a string with a path
    separator or a string naming an existing file is read as a file; any other string is
    looked up among the shipped scenarios (``hybridnav list``).
    """
    label = str(path_or_name)
    path = Path(path_or_name)
    as_file = (
        isinstance(path_or_name, Path)
        or path.suffix in (".yaml", ".yml")
        or "/" in label
        or "\\" in label
        or path.exists()
    )
    if as_file:
        if not path.is_file():
            rule = "is a directory, not a scenario file" if path.is_dir() else "no such file"
            raise ScenarioError(label, _FILE_KEY, rule)
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ScenarioError(label, _FILE_KEY, "is not UTF-8 text") from None
        except OSError as e:
            raise ScenarioError(label, _FILE_KEY, f"cannot be read: {e.strerror or e}") from None
        return parse_scenario(text, label, name=path.stem, source=path)
    shipped = shipped_scenario_path(label)
    if shipped is None:
        names = ", ".join(sorted(_shipped())) or "none"
        raise ScenarioError(
            label,
            _FILE_KEY,
            f"no such file, and no shipped scenario of that name (shipped: {names})",
        )
    source = Path(str(shipped)) if isinstance(shipped, Path) else None
    return parse_scenario(shipped.read_text(encoding="utf-8"), label, name=label, source=source)


def list_scenarios() -> list[tuple[str, str]]:
    """The shipped scenarios as (name, description), sorted by name."""
    out = []
    for name, f in sorted(_shipped().items()):
        try:
            data = yaml.safe_load(f.read_text(encoding="utf-8"))
        except yaml.YAMLError:
            data = None
        desc = data.get("description") if isinstance(data, Mapping) else None
        out.append((name, " ".join(str(desc).split()) if desc else ""))
    return out
