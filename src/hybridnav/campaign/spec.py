"""The campaign file format: YAML in, a checked :class:`Campaign` out.

A campaign runs controllers × worlds × starts.  Like a scenario file
(:mod:`hybridnav.scenario`), a campaign file is validated once, at the edge, and the first
rule broken is raised as a :class:`CampaignError` naming the file, the dotted key
(``worlds[1].params.size``, ``controllers[0].type``) and the rule:

1. YAML syntax and duplicate keys;
2. the schema (pydantic, unknown keys refused with a suggestion, strict types);
3. each world group's ``params`` against its kind's schema (:mod:`~hybridnav.campaign.kinds`);
4. names: unique group and controller names, known world kinds and controller types,
   ``controllers[].worlds`` naming existing groups of the controller's dimension;
5. each controller's keys against its type's schema, then a trial on the first world
   and start it runs on, so a parameter the controller refuses is reported at its key
   before any run starts.

See docs/campaign-format.md for the format.  Shipped campaigns live in the package
(``hybridnav/campaigns/*.yaml``) and are loaded by name: ``load_campaign("convex2d-small")``.
"""

from __future__ import annotations

import difflib
import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from hybridnav.campaign.kinds import KindParams, world_kind, world_kind_names
from hybridnav.errors import ParameterError, ScenarioError
from hybridnav.scenario import (
    FrozenMapping,
    _line_of,
    _read_yaml,
    _schema_error,
    dotted,
    sensing_key_rules,
    shipped_yaml_files,
)

__all__ = [
    "Campaign",
    "CampaignError",
    "ControllerEntry",
    "StartsRule",
    "WorldGroup",
    "list_campaigns",
    "load_campaign",
    "parse_campaign",
]

GROUP_SEED_STRIDE = 1_000_000
"""Default seed of world group i: i × GROUP_SEED_STRIDE (so groups draw different worlds)."""


class CampaignError(ScenarioError):
    """A campaign file is invalid: ``file: key: rule (line N)``, as for scenarios."""


# --------------------------------------------------------------------------------------
# The schema.
# --------------------------------------------------------------------------------------

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.+-]+$")]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class RobotModel(_Model):
    """``robot``: the body radius r every run uses, an optional speed bound, and the
    kinematic model (as in a scenario file; a unicycle's heading per start)."""

    radius: NonNegative
    max_speed: Positive | None = None
    model: Literal["single_integrator", "unicycle"] = "single_integrator"
    heading_deg: Annotated[float, Field(allow_inf_nan=False)] | Literal["random"] | None = None
    """unicycle only: θ(0) in degrees for every start, or ``random`` (the default): drawn
    per start, uniform in [−180, 180), from ``default_rng([seed + j, 2, k])``."""
    max_turn_rate: Positive | None = None
    kappa_nu: Positive | None = None
    kappa_omega: Positive | None = None
    n: Annotated[int, Field(ge=1)] | None = None


UNICYCLE_ROBOT_KEYS = ("heading_deg", "max_turn_rate", "kappa_nu", "kappa_omega", "n")
"""The robot keys that apply to ``model: unicycle`` only."""


MAX_BEAMS = 36_000
"""The most beams a 2D scan (or azimuths of a 3D scan) may have: resolution ≥ 0.01°."""


class SensingModel(_Model):
    """``sensing``: how every run of the campaign perceives the world (as in a scenario
    file, plus ``dropout``); ``seed`` is the campaign's noise seed, from which each run's
    own seed is derived (:func:`run_seed`)."""

    type: Literal["map", "lidar"] = "map"
    range: Positive | None = None
    resolution_deg: Annotated[float, Field(ge=360.0 / MAX_BEAMS, le=180.0)] | None = None
    elevation_resolution_deg: Annotated[float, Field(ge=0.1, le=90.0)] | None = None
    noise_std: NonNegative = 0.0
    dropout: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.0
    """The fraction of beams dropped (NaN), each independently (Lidar2D/Lidar3D.dropout)."""
    smoothing_beams: Annotated[int, Field(ge=1)] | None = None
    seed: Annotated[int, Field(ge=0)] = 0


class SimulationModel(_Model):
    """``simulation``: horizon, step, time model, goal tolerance and stall test of every
    run (the keys of a scenario file's ``simulation``)."""

    t_max: Positive = 200.0
    dt: Positive = 0.01
    goal_tolerance: Positive = 0.05
    control_rate: Positive | None = None
    """Hz: the sampled-data time model (sensor and control at this rate); None: continuous."""
    stall_window: Positive | None = 10.0
    stall_distance: Positive = 0.01


class StartsModel(_Model):
    """``worlds[].starts``: ``per_world`` random starts, or a ``grid`` of starts."""

    per_world: Annotated[int, Field(ge=1)] | None = None
    grid: Annotated[int, Field(ge=2)] | None = None
    clearance: NonNegative = 0.5
    """Least distance from a start to any obstacle and ∂W, beyond the robot radius."""
    min_distance: NonNegative = 1.0
    """Least distance from a start to the target."""
    extent: Positive | None = None
    """Half-width of the cube starts are drawn from (default: the kind's extent)."""
    blocked_within: NonNegative | None = None
    """Keep only starts whose straight path to the target passes within this distance of
    an obstacle (so a run has to avoid it); None: any start."""


class WorldGroupModel(_Model):
    """One item of ``worlds``: ``count`` worlds of one kind, seeded."""

    kind: str
    name: Name | None = None
    count: Annotated[int, Field(ge=1)] = 1
    seed: Annotated[int, Field(ge=0)] | None = None
    role: Literal["sample", "map"] = "sample"
    params: dict[str, Any] = Field(default_factory=dict)
    starts: StartsModel = Field(default_factory=StartsModel)


class ControllerModel(_Model):
    """One item of ``controllers``: a registered controller type and its keys."""

    type: str
    name: Name | None = None
    safety_margin: Positive | None = None
    params: dict[str, Any] = Field(default_factory=dict)
    worlds: Annotated[list[str], Field(min_length=1)] | None = None
    expect_reached: bool = False
    expect_verdicts: bool = False


class CampaignFile(_Model):
    """The whole document."""

    name: Name | None = None
    description: str | None = None
    robot: RobotModel
    sensing: SensingModel = Field(default_factory=SensingModel)
    simulation: SimulationModel = Field(default_factory=SimulationModel)
    worlds: Annotated[list[WorldGroupModel], Field(min_length=1)]
    controllers: Annotated[list[ControllerModel], Field(min_length=1)]


TOP_LEVEL_KEYS = tuple(CampaignFile.model_fields)

_ADDED_DEFAULTS: dict[str, Any] = {"sensing": SensingModel().model_dump()}
_ADDED_SIMULATION_DEFAULTS: dict[str, Any] = {
    k: v
    for k, v in SimulationModel().model_dump().items()
    if k in ("control_rate", "stall_window", "stall_distance")
}
_ADDED_ROBOT_DEFAULTS: dict[str, Any] = {"model": "single_integrator"} | {
    k: None for k in UNICYCLE_ROBOT_KEYS
}

# --------------------------------------------------------------------------------------
# The checked result.
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StartsRule:
    """How the starts of each world of a group are drawn (see :mod:`.kinds`)."""

    per_world: int | None
    grid: int | None
    clearance: float
    """Least distance to obstacles and ∂W, robot radius included (radius + the file's)."""
    min_distance: float
    extent: float
    blocked_within: float | None = None
    """Only starts x with min_i d(Ls(x, 0), O_i) ≤ this (None: any)."""


@dataclass(frozen=True)
class WorldGroup:
    """``count`` worlds of one kind; world j is drawn with seed ``seed + j``."""

    name: str
    kind: str
    dimension: int
    count: int
    seed: int
    role: str
    params: KindParams
    starts: StartsRule

    def world_seed(self, j: int) -> int:
        """The seed of the group's world j."""
        return self.seed + j


@dataclass(frozen=True)
class ControllerEntry:
    """One controller of the campaign: a registered family with its keys."""

    name: str
    type: str
    dimension: int
    safety_margin: float | None
    params: Mapping[str, Any] = field(hash=False)
    worlds: tuple[str, ...]
    """The groups it runs on."""
    expect_reached: bool
    expect_verdicts: bool = False
    """The campaign exits with status 1 unless every verdict of every run of this
    controller holds (a run it rejects does not count)."""


@dataclass(frozen=True)
class CampaignSensing:
    """``sensing`` checked: the perception of every run.  A run's own noise seed is
    :func:`run_seed` of ``seed`` and its key."""

    type: str = "map"
    range: float | None = None
    resolution_deg: float | None = None
    elevation_resolution_deg: float | None = None
    noise_std: float = 0.0
    dropout: float = 0.0
    smoothing_beams: int | None = None
    seed: int = 0


def run_seed(sensing_seed: int, world_seed: int, start_index: int) -> int:
    """The noise seed of one run: a 32-bit number drawn by ``numpy.random.SeedSequence``
    from (the campaign's ``sensing.seed``, the world's seed, the start's index).

    It depends on the run's world and start only, not on its place in the plan, so a
    grown or reordered campaign keeps it; the controllers run on one world and start
    see the same noise.  The run's scenario file (``violations/*.yaml``) carries it as
    its ``sensing.seed``: its one start draws the same scans.
    """
    seq = np.random.SeedSequence([int(sensing_seed), int(world_seed), int(start_index)])
    return int(seq.generate_state(1, dtype=np.uint32)[0])


@dataclass(frozen=True)
class Campaign:
    """A validated campaign: what to run, and the fingerprint of what defines its rows."""

    name: str
    description: str
    radius: float
    max_speed: float | None
    t_max: float
    dt: float
    goal_tolerance: float
    groups: tuple[WorldGroup, ...]
    controllers: tuple[ControllerEntry, ...]
    normalized: Mapping[str, Any] = field(hash=False, repr=False)
    """The file with every default filled in (JSON-ready)."""
    source: Path | None = None
    sensing: CampaignSensing = field(default_factory=CampaignSensing)
    control_rate: float | None = None
    """Hz of the sampled-data time model; None: the continuous model."""
    stall_window: float | None = 10.0
    stall_distance: float = 0.01
    model: str = "single_integrator"
    heading_deg: float | str | None = None
    """model: unicycle: θ(0) in degrees, or ``"random"`` (per start); None otherwise."""
    unicycle: Any = None
    """model: unicycle: the :class:`~hybridnav.control.unicycle.UnicycleParams`."""

    def group(self, name: str) -> WorldGroup:
        for g in self.groups:
            if g.name == name:
                return g
        raise KeyError(name)

    @property
    def fingerprint(self) -> str:
        """A hash of what decides the rows' values.

        Leaves out ``name``, ``description``, ``worlds[].count``, ``starts.per_world``,
        ``expect_reached`` and ``expect_verdicts``: growing a campaign keeps its earlier
        rows (world j's seed and the first k starts of a world do not depend on the
        counts).  The keys added after the first campaigns (``sensing``, the unicycle's
        robot keys, ``control_rate`` and the stall keys) count only when they differ
        from their defaults, so the campaigns written before them keep their
        fingerprint.
        """
        spec = json.loads(json.dumps(self.normalized))
        # keys added after the first campaigns ran: at their defaults they are left out,
        # so the rows of a campaign written before them keep their fingerprint
        for key, default in _ADDED_DEFAULTS.items():
            if spec.get(key) == default:
                spec.pop(key)
        for key, default in _ADDED_SIMULATION_DEFAULTS.items():
            if spec["simulation"].get(key) == default:
                spec["simulation"].pop(key)
        for key, default in _ADDED_ROBOT_DEFAULTS.items():
            if spec["robot"].get(key) == default:
                spec["robot"].pop(key)
        spec.pop("name", None)
        spec.pop("description", None)
        for g in spec["worlds"]:
            g.pop("count", None)
            g["starts"].pop("per_world", None)
            if g["starts"].get("blocked_within") is None:  # added later: default left out
                g["starts"].pop("blocked_within", None)
        for c in spec["controllers"]:
            c.pop("expect_reached", None)
            c.pop("expect_verdicts", None)
        blob = json.dumps(spec, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    @property
    def runs_planned(self) -> int:
        """Rows the campaign has when complete (grid groups: counted from their worlds,
        which needs the worlds; see :func:`hybridnav.campaign.runner.plan_tasks`)."""
        from hybridnav.campaign.runner import plan_tasks

        return len(plan_tasks(self))


# --------------------------------------------------------------------------------------
# Validation.
# --------------------------------------------------------------------------------------


class _Checker:
    def __init__(self, file: str, node: yaml.Node | None) -> None:
        self.file = file
        self.node = node

    def error(self, loc: tuple[str | int, ...], rule: str) -> CampaignError:
        return CampaignError(self.file, dotted(loc), rule, line=_line_of(self.node, loc))


def _as_campaign_error(e: ScenarioError) -> CampaignError:
    return CampaignError(e.file, e.key, e.rule, line=e.line)


def _unknown(what: str, value: str, known: tuple[str, ...] | list[str]) -> str:
    near = difflib.get_close_matches(value, list(known), n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    return f"unknown {what} {value!r}{hint} (known: {', '.join(known) or 'none'})"


def _plain(v: Any) -> Any:
    """A controller value as the controllers take it: lists as tuples."""
    if isinstance(v, list):
        return tuple(_plain(x) for x in v)
    return v


def _groups(doc: CampaignFile, radius: float, chk: _Checker) -> tuple[WorldGroup, ...]:
    out: list[WorldGroup] = []
    seen: dict[str, int] = {}
    known = world_kind_names()
    for i, g in enumerate(doc.worlds):
        if g.kind not in known:
            raise chk.error(("worlds", i, "kind"), _unknown("world kind", g.kind, known))
        kind = world_kind(g.kind)
        try:
            params = kind.params_model.model_validate(g.params)
        except ValidationError as e:
            raise _as_campaign_error(
                _schema_error(e, kind.params_model, chk.file, chk.node, ("worlds", i, "params"))
            ) from None
        name = g.name if g.name is not None else g.kind
        if name in seen:
            key = "name" if g.name is not None else "kind"
            raise chk.error(
                ("worlds", i, key),
                f"world group name {name!r} is already used by worlds[{seen[name]}]; "
                "give each group a distinct name",
            )
        seen[name] = i
        s = g.starts
        if s.per_world is not None and s.grid is not None:
            raise chk.error(("worlds", i, "starts"), "give per_world or grid, not both")
        per_world = s.per_world if s.per_world is not None or s.grid is not None else 10
        out.append(
            WorldGroup(
                name=name,
                kind=g.kind,
                dimension=kind.dimension,
                count=g.count,
                seed=g.seed if g.seed is not None else i * GROUP_SEED_STRIDE,
                role=g.role,
                params=params,
                starts=StartsRule(
                    per_world=per_world,
                    grid=s.grid,
                    clearance=radius + s.clearance,
                    min_distance=s.min_distance,
                    extent=s.extent if s.extent is not None else kind.extent(params),
                    blocked_within=s.blocked_within,
                ),
            )
        )
    return tuple(out)


def _controllers(
    doc: CampaignFile, groups: tuple[WorldGroup, ...], chk: _Checker
) -> tuple[ControllerEntry, ...]:
    from hybridnav.control.registry import family, family_names
    from hybridnav.scenario import controller_key_model

    available = tuple(sorted(family_names()))
    out: list[ControllerEntry] = []
    seen: dict[str, int] = {}
    for i, c in enumerate(doc.controllers):
        loc: tuple[str | int, ...] = ("controllers", i)
        if c.type not in family_names():
            raise chk.error((*loc, "type"), _unknown("controller type", c.type, available))
        fam = family(c.type)
        name = c.name if c.name is not None else c.type
        if name in seen:
            key = "name" if c.name is not None else "type"
            raise chk.error(
                (*loc, key),
                f"controller name {name!r} is already used by controllers[{seen[name]}]; "
                "give each a distinct name",
            )
        seen[name] = i
        keys_model = controller_key_model(c.type)
        if keys_model is not None:
            try:
                keys_model.model_validate(c.params)
            except ValidationError as e:
                raise _as_campaign_error(
                    _schema_error(e, keys_model, chk.file, chk.node, (*loc, "params"))
                ) from None
        if c.worlds is not None:
            names = [g.name for g in groups]
            for j, w in enumerate(c.worlds):
                if w not in names:
                    raise chk.error((*loc, "worlds", j), _unknown("world group", w, names))
                g = groups[names.index(w)]
                if g.dimension != fam.dimension:
                    raise chk.error(
                        (*loc, "worlds", j),
                        f"{c.type} is a {fam.dimension}D controller; group {w!r} "
                        f"({g.kind}) is {g.dimension}D",
                    )
            worlds = tuple(dict.fromkeys(c.worlds))
        else:
            worlds = tuple(g.name for g in groups if g.dimension == fam.dimension)
            if not worlds:
                raise chk.error(
                    (*loc, "type"),
                    f"{c.type} is a {fam.dimension}D controller and the campaign has no "
                    f"{fam.dimension}D world group",
                )
        out.append(
            ControllerEntry(
                name=name,
                type=c.type,
                dimension=fam.dimension,
                safety_margin=c.safety_margin,
                params=FrozenMapping({k: _plain(v) for k, v in c.params.items()}),
                worlds=worlds,
                expect_reached=c.expect_reached,
                expect_verdicts=c.expect_verdicts,
            )
        )
    return tuple(out)


def _sensing(
    doc: CampaignFile, controllers: tuple[ControllerEntry, ...], chk: _Checker
) -> CampaignSensing:
    """``sensing`` against the rules of a scenario file's (a LiDAR needs its range; the
    LiDAR keys apply to a LiDAR only; smoothing is 2D only, elevation 3D only)."""
    s = doc.sensing
    sensing_key_rules(s, chk)
    if s.type == "lidar":
        dims = {c.dimension for c in controllers}
        if s.smoothing_beams is not None and 3 in dims:
            raise chk.error(
                ("sensing", "smoothing_beams"),
                "applies to 2D lidar only (the 3D scan perception does not smooth ranges); "
                "the campaign has a 3D controller",
            )
        if s.elevation_resolution_deg is not None and 2 in dims:
            raise chk.error(
                ("sensing", "elevation_resolution_deg"),
                "applies to a 3D range sensor only; the campaign has a 2D controller",
            )
    return CampaignSensing(
        type=s.type,
        range=s.range,
        resolution_deg=s.resolution_deg,
        elevation_resolution_deg=s.elevation_resolution_deg,
        noise_std=s.noise_std,
        dropout=s.dropout,
        smoothing_beams=s.smoothing_beams,
        seed=s.seed,
    )


def _robot_model(
    doc: CampaignFile, controllers: tuple[ControllerEntry, ...], chk: _Checker
) -> tuple[float | str | None, Any]:
    """The unicycle's heading rule and :class:`UnicycleParams` (None for the single
    integrator), with the robot keys checked against the model."""
    from hybridnav.control.registry import family
    from hybridnav.scenario import unicycle_controllers

    robot = doc.robot
    if robot.model != "unicycle":
        for key in UNICYCLE_ROBOT_KEYS:
            if getattr(robot, key) is not None:
                raise chk.error(
                    ("robot", key), f"applies to model: unicycle only (model is {robot.model})"
                )
        return None, None
    for i, c in enumerate(controllers):
        if not family(c.type).unicycle:
            raise chk.error(
                ("controllers", i, "type"),
                f"model: unicycle runs with {' or '.join(unicycle_controllers())} "
                f"(the 2D hybrid controllers, §4.7.1), not {c.type}",
            )
    from hybridnav.control.unicycle import UnicycleParams

    given = {
        k: getattr(robot, k)
        for k in ("max_speed", "max_turn_rate", "kappa_nu", "kappa_omega", "n")
        if getattr(robot, k) is not None
    }
    try:
        unicycle = UnicycleParams(**given)
    except ParameterError as e:
        raise chk.error(("robot", e.key), e.rule) from None
    heading = robot.heading_deg if robot.heading_deg is not None else "random"
    return heading, unicycle


def _simulation_rules(doc: CampaignFile, chk: _Checker) -> None:
    s = doc.simulation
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


def _campaign_loc(key: str, i: int, given: ControllerModel) -> tuple[str | int, ...] | None:
    """Where a scenario key the loader refused lives in the campaign file (None: not a
    key of the file, e.g. the start: those runs end ``rejected``)."""
    head, _, rest = key.partition(".")
    if head in ("sensing", "simulation") and rest:
        return (head, rest)
    if head == "robot" and rest and not rest.startswith("start"):
        return ("robot", rest)
    if head == "controller" and rest:
        if rest in given.params:
            return ("controllers", i, "params", rest)
        if rest == "safety_margin" and given.safety_margin is not None:
            return ("controllers", i, "safety_margin")
    return None


def _trial(campaign: Campaign, doc: CampaignFile, chk: _Checker) -> None:
    """Each controller's parameters on the first world and start it runs on: a key
    the controller refuses there is reported at that key (a start it refuses is not an
    error of the file: such runs end as ``rejected``)."""
    from hybridnav.campaign.runner import world_and_starts
    from hybridnav.campaign.scenarios import loader_check, run_scenario_of
    from hybridnav.control.registry import family

    for i, c in enumerate(campaign.controllers):
        g = campaign.group(c.worlds[0])
        try:
            world, starts = world_and_starts(g, 0)
        except RuntimeError as e:  # no free start found
            gi = [x.name for x in campaign.groups].index(g.name)
            raise chk.error(("worlds", gi, "starts"), str(e)) from None
        if len(starts) == 0:
            gi = [x.name for x in campaign.groups].index(g.name)
            raise chk.error(("worlds", gi, "starts"), "the grid has no free start")
        fam = family(c.type)
        overrides = fam.overrides_for(c.params, campaign.sensing.type, campaign.sensing.noise_std)
        given = doc.controllers[i]
        try:
            fam.params_for_start(world, campaign.radius, c.safety_margin, overrides, starts[0])
        except ParameterError as e:
            if e.key in given.params:
                raise chk.error(("controllers", i, "params", e.key), e.rule) from None
            if e.key == "safety_margin" and given.safety_margin is not None:
                raise chk.error(("controllers", i, "safety_margin"), e.rule) from None
            if e.rule.startswith("unknown key"):
                raise chk.error(("controllers", i, "params", e.key), e.rule) from None
            continue
        # the rules the scenario loader adds (sampled-data period, noise, sensing radius,
        # unicycle band): a key of the file they refuse is reported at that key
        scenario = run_scenario_of(campaign, g, c, world, starts[0], 0, 0)
        try:
            loader_check(scenario)
        except ScenarioError as e:
            loc = _campaign_loc(e.key, i, given)
            if loc is not None:
                raise chk.error(loc, e.rule) from None


def parse_campaign(
    text: str,
    file: str = "<campaign>",
    *,
    name: str | None = None,
    source: Path | None = None,
    trial: bool = True,
) -> Campaign:
    """Validate the YAML text of a campaign; ``file`` labels the messages.

    ``trial`` (default) also tries each controller's parameters on its first world and
    start.  Raises :class:`CampaignError` on the first rule broken.
    """
    try:
        data, node = _read_yaml(text, file)
    except ScenarioError as e:
        raise _as_campaign_error(e) from None
    if data is None:
        raise CampaignError(
            file, "(top level)", "the file is empty; a campaign needs robot, worlds and controllers"
        )
    if not isinstance(data, Mapping):
        raise CampaignError(
            file, "(top level)", f"must be a mapping of keys ({', '.join(TOP_LEVEL_KEYS)})"
        )
    try:
        doc = CampaignFile.model_validate(data)
    except ValidationError as e:
        raise _as_campaign_error(_schema_error(e, CampaignFile, file, node)) from None
    chk = _Checker(file, node)
    _simulation_rules(doc, chk)
    groups = _groups(doc, doc.robot.radius, chk)
    controllers = _controllers(doc, groups, chk)
    sensing = _sensing(doc, controllers, chk)
    heading, unicycle = _robot_model(doc, controllers, chk)
    robot = doc.robot.model_dump()
    if unicycle is not None:
        robot["heading_deg"] = heading
    normalized: dict[str, Any] = {
        "name": doc.name if doc.name is not None else (name or Path(file).stem or "campaign"),
        "description": " ".join((doc.description or "").split()),
        "robot": robot,
        "sensing": doc.sensing.model_dump(),
        "simulation": doc.simulation.model_dump(),
        "worlds": [
            {
                "name": g.name,
                "kind": g.kind,
                "count": g.count,
                "seed": g.seed,
                "role": g.role,
                "params": g.params.model_dump(),
                "starts": {
                    "per_world": g.starts.per_world,
                    "grid": g.starts.grid,
                    "clearance": doc.worlds[i].starts.clearance,
                    "min_distance": g.starts.min_distance,
                    "extent": g.starts.extent,
                    "blocked_within": g.starts.blocked_within,
                },
            }
            for i, g in enumerate(groups)
        ],
        "controllers": [
            {
                "name": c.name,
                "type": c.type,
                "safety_margin": c.safety_margin,
                "params": doc.controllers[i].params,
                "worlds": list(c.worlds),
                "expect_reached": c.expect_reached,
                "expect_verdicts": c.expect_verdicts,
            }
            for i, c in enumerate(controllers)
        ],
    }
    campaign = Campaign(
        name=normalized["name"],
        description=normalized["description"],
        radius=doc.robot.radius,
        max_speed=doc.robot.max_speed,
        t_max=doc.simulation.t_max,
        dt=doc.simulation.dt,
        goal_tolerance=doc.simulation.goal_tolerance,
        groups=groups,
        controllers=controllers,
        normalized=normalized,
        source=source,
        sensing=sensing,
        control_rate=doc.simulation.control_rate,
        stall_window=doc.simulation.stall_window,
        stall_distance=doc.simulation.stall_distance,
        model=doc.robot.model,
        heading_deg=heading,
        unicycle=unicycle,
    )
    if trial:
        _trial(campaign, doc, chk)
    return campaign


def _shipped() -> dict[str, Traversable]:
    """Shipped campaign files by name (the file stem)."""
    return shipped_yaml_files("campaigns")


def load_campaign(path_or_name: str | Path, *, trial: bool = True) -> Campaign:
    """Load and validate a campaign file, or a shipped campaign by name.

    As for scenarios: a Path, a string ending in ``.yaml``/``.yml``, containing a path
    separator or naming an existing file is read as a file; any other string is looked
    up among the shipped campaigns (:func:`list_campaigns`).  A directory of the same
    name (e.g. a campaign's output written with ``--out NAME``) does not hide a shipped
    campaign.
    """
    label = str(path_or_name)
    path = Path(path_or_name)
    as_file = (
        isinstance(path_or_name, Path)
        or path.suffix in (".yaml", ".yml")
        or "/" in label
        or "\\" in label
        or path.is_file()
    )
    if as_file:
        if not path.is_file():
            rule = "is a directory, not a campaign file" if path.is_dir() else "no such file"
            raise CampaignError(label, "file", rule)
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise CampaignError(label, "file", "is not UTF-8 text") from None
        except OSError as e:
            raise CampaignError(label, "file", f"cannot be read: {e.strerror or e}") from None
        return parse_campaign(text, label, name=path.stem, source=path, trial=trial)
    shipped = _shipped().get(label)
    if shipped is None and path.is_dir():
        raise CampaignError(label, "file", "is a directory, not a campaign file")
    if shipped is None:
        names = ", ".join(sorted(_shipped())) or "none"
        raise CampaignError(
            label, "file", f"no such file, and no shipped campaign of that name (shipped: {names})"
        )
    src = Path(str(shipped)) if isinstance(shipped, Path) else None
    return parse_campaign(
        shipped.read_text(encoding="utf-8"), label, name=label, source=src, trial=trial
    )


def list_campaigns() -> list[tuple[str, str]]:
    """The shipped campaigns as (name, description), sorted by name."""
    out = []
    for name, f in sorted(_shipped().items()):
        try:
            data = yaml.safe_load(f.read_text(encoding="utf-8"))
        except yaml.YAMLError:
            data = None
        desc = data.get("description") if isinstance(data, Mapping) else None
        out.append((name, " ".join(str(desc).split()) if desc else ""))
    return out
