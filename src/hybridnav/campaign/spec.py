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
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from hybridnav.campaign.kinds import world_kind, world_kind_names
from hybridnav.campaign.model import (
    TOP_LEVEL_KEYS,
    Campaign,
    CampaignError,
    CampaignFile,
    CampaignSensing,
    ControllerEntry,
    ControllerModel,
    StartsRule,
    WorldGroup,
    run_seed,
)
from hybridnav.control.registry import family, family_names
from hybridnav.errors import ParameterError, ScenarioError
from hybridnav.scenario import FrozenMapping, controller_key_model, sensing_key_rules
from hybridnav.scenario.files import read_named_file, shipped_descriptions
from hybridnav.scenario.messages import Checker, schema_error
from hybridnav.scenario.rules import (
    simulation_key_rules,
    unicycle_key_rules,
    unicycle_params,
    unicycle_refusal,
)
from hybridnav.scenario.spec import spec_from_model
from hybridnav.scenario.yaml_io import TOP_KEY, read_yaml

__all__ = [
    "Campaign",
    "CampaignError",
    "ControllerEntry",
    "StartsRule",
    "WorldGroup",
    "list_campaigns",
    "load_campaign",
    "parse_campaign",
    "run_seed",
]

CAMPAIGNS_FOLDER = "campaigns"
"""The package folder of the shipped campaigns (package data: ``hybridnav/campaigns``)."""

GROUP_SEED_STRIDE = 1_000_000
"""Default seed of world group i: i × GROUP_SEED_STRIDE (so groups draw different worlds)."""


# --------------------------------------------------------------------------------------
# Validation.
# --------------------------------------------------------------------------------------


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


def _groups(doc: CampaignFile, radius: float, chk: Checker) -> tuple[WorldGroup, ...]:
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
                schema_error(e, kind.params_model, chk.file, chk.node, ("worlds", i, "params"))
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
    doc: CampaignFile, groups: tuple[WorldGroup, ...], chk: Checker
) -> tuple[ControllerEntry, ...]:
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
                    schema_error(e, keys_model, chk.file, chk.node, (*loc, "params"))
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
    doc: CampaignFile, controllers: tuple[ControllerEntry, ...], chk: Checker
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
    return spec_from_model(CampaignSensing, s)


def _robot_model(
    doc: CampaignFile, controllers: tuple[ControllerEntry, ...], chk: Checker
) -> tuple[float | str | None, Any]:
    """The unicycle's heading rule and :class:`UnicycleParams` (None for the single
    integrator), with the robot keys checked against the model (as in a scenario file)."""
    robot = doc.robot
    unicycle_key_rules(robot, chk)
    if robot.model != "unicycle":
        return None, None
    for i, c in enumerate(controllers):
        refusal = unicycle_refusal(c.type)
        if refusal is not None:
            raise chk.error(("controllers", i, "type"), refusal)
    heading = robot.heading_deg if robot.heading_deg is not None else "random"
    return heading, unicycle_params(robot, chk)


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


def _trial(campaign: Campaign, doc: CampaignFile, chk: Checker) -> None:
    """Each controller's parameters on the first world and start it runs on: a key
    the controller refuses there is reported at that key (a start it refuses is not an
    error of the file: such runs end as ``rejected``)."""
    from hybridnav.campaign.plan import world_and_starts
    from hybridnav.campaign.scenarios import loader_check, run_scenario_of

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
        data, node = read_yaml(text, file)
    except ScenarioError as e:
        raise _as_campaign_error(e) from None
    if data is None:
        raise CampaignError(
            file, TOP_KEY, "the file is empty; a campaign needs robot, worlds and controllers"
        )
    if not isinstance(data, Mapping):
        raise CampaignError(
            file, TOP_KEY, f"must be a mapping of keys ({', '.join(TOP_LEVEL_KEYS)})"
        )
    try:
        doc = CampaignFile.model_validate(data)
    except ValidationError as e:
        raise _as_campaign_error(schema_error(e, CampaignFile, file, node)) from None
    chk = Checker(file, node, CampaignError)
    simulation_key_rules(doc.simulation, chk)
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


def load_campaign(path_or_name: str | Path, *, trial: bool = True) -> Campaign:
    """Load and validate a campaign file, or a shipped campaign by name.

    As for scenarios: a Path, a string ending in ``.yaml``/``.yml``, containing a path
    separator or naming an existing file is read as a file; any other string is looked
    up among the shipped campaigns (:func:`list_campaigns`).  A directory of the same
    name (e.g. a campaign's output written with ``--out NAME``) does not hide a shipped
    campaign.
    """
    text, name, source = read_named_file(
        path_or_name, CAMPAIGNS_FOLDER, "campaign", CampaignError, directory_hides_shipped=False
    )
    return parse_campaign(text, str(path_or_name), name=name, source=source, trial=trial)


def list_campaigns() -> list[tuple[str, str]]:
    """The shipped campaigns as (name, description), sorted by name."""
    return shipped_descriptions(CAMPAIGNS_FOLDER)
