"""Loading a scenario: the stages of :mod:`hybridnav.scenario` in order, and the
controller's rules on the built world (stage 6).

:func:`parse_scenario` reads the YAML (:mod:`.yaml_io`), validates the schema
(:mod:`.model`), the rules between keys (:mod:`.rules`), the bounds on magnitudes and
work (:mod:`.limits`), builds the world (:mod:`.build`), then applies the controller's
own rules for every start (:func:`check_scenario`: ``params_for_start`` of its family,
Assumption 3.1, the admissible ranges of rs, γ, γs, γa, starts in W_ra; the sampled-data,
noise, sensing and unicycle rules) and the LiDAR's beam spacing against ra = r + rs.
The parameters derived for every start are kept in :attr:`Scenario.start_params`.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Mapping, Sequence
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from hybridnav.control.registry import family
from hybridnav.errors import ParameterError, ScenarioError
from hybridnav.scenario.build import build_world, check_points
from hybridnav.scenario.files import read_named_file, shipped_descriptions, shipped_yaml_files
from hybridnav.scenario.limits import (
    beam_gap_check,
    beam_gap_key,
    check_magnitudes,
    check_work,
    dropout_gap_check,
)
from hybridnav.scenario.messages import Checker, describe, dotted, key_loc, schema_error
from hybridnav.scenario.model import TOP_LEVEL_KEYS, ScenarioFile
from hybridnav.scenario.rules import (
    controller_params_of,
    dimension_of,
    points_to_target_frame,
    sensing_of,
    simulation_of,
    starts_of,
    unicycle_params,
    unicycle_refusal,
)
from hybridnav.scenario.spec import FrozenMapping, Scenario, SensingSpec, SimulationSpec
from hybridnav.scenario.yaml_io import TOP_KEY, line_of, read_yaml

__all__ = [
    "check_scenario",
    "list_scenarios",
    "load_scenario",
    "parameter_error_to_scenario_error",
    "parse_scenario",
    "shipped_scenario_path",
]

SCENARIOS_FOLDER = "scenarios"
"""The package folder of the shipped scenarios (package data: ``hybridnav/scenarios``)."""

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


LAYER_FRACTIONS = (
    (0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.95, 0.1),
    (0.7, 0.6, 0.5, 0.8, 0.9, 0.4, 0.3, 0.95, 0.2, 0.1),
)
"""The unicycle's default layers, when the family's defaults fail its rule: γ as these
fractions of γ's upper bound (wide first), γs as fractions of γ (the band's middle
first); 100 pairs at most, tried only for a file that sets neither γ nor γs."""


def unicycle_layers(
    error: ParameterError,
    overrides: Mapping[str, Any],
    unicycle: Any,
    x0: Sequence[float],
    rules: Callable[[Sequence[float], Mapping[str, Any]], Any],
    gamma_bound: Callable[[Sequence[float], Mapping[str, Any]], float],
) -> dict[str, float] | None:
    """The default γ and γs of a ``model: unicycle`` robot when the family's defaults fail
    the unicycle's layer rule (:func:`~hybridnav.control.unicycle.unicycle_check`): the
    first pair of :data:`LAYER_FRACTIONS` that passes every rule, None when the file sets
    γ or γs itself, the error is not about them, or no pair passes (the error stands).
    Where a rule decides a parameter and some value passes it, the default is such a
    value."""
    if unicycle is None or error.key not in ("gamma", "gamma_s"):
        return None
    if "gamma" in overrides or "gamma_s" in overrides:
        return None
    try:
        hi = float(gamma_bound(x0, overrides))
    except (ParameterError, KeyError, TypeError, IndexError):
        return None
    if not (math.isfinite(hi) and hi > 0.0):
        return None
    for fg in LAYER_FRACTIONS[0]:
        for fs in LAYER_FRACTIONS[1]:
            layers = {"gamma": fg * hi, "gamma_s": fs * fg * hi}
            try:
                rules(x0, {**overrides, **layers})
            except ParameterError:
                continue
            return layers
    return None


def _controller_check(
    ctype: str,
    dim: int,
    world: Any,
    radius: float,
    safety_margin: float | None,
    params: Mapping[str, Any],
    centered: Sequence[tuple[float, ...]],
    start_keys: Sequence[tuple[str | int, ...]],
    chk: Checker,
    sensing: SensingSpec,
    simulation: SimulationSpec,
    max_speed: float | None,
    unicycle: Any = None,
) -> tuple[float, tuple[Any, ...], dict[str, float]]:
    """The rules between the keys, the world and the starts, once everything is built:
    the controller's parameter rules for every start (for the sampled-data model the
    control-period rule of SPEC §5, the noise, sensing, LiDAR and unicycle rules), the
    beam spacing (:func:`beam_gap_check`).  Returns the rs used, the parameters of every
    start and the keys the loader chose where the file set none (a unicycle's γ and γs:
    :func:`unicycle_layers`; usually none)."""
    fam = family(ctype)
    overrides = fam.overrides_for(params, sensing.type, sensing.noise_std)

    def rules(x0: Sequence[float], keys: Mapping[str, Any]) -> Any:
        """The parameters of one start with ``keys``, through every rule (ParameterError)."""
        p = fam.params_for_start(world, radius, safety_margin, keys, x0)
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
        return p

    def gamma_upper(x0: Sequence[float], keys: Mapping[str, Any]) -> float:
        """γ's upper bound, as ``hybridnav check`` reports it."""
        report = fam.check_report(world, radius, safety_margin, keys, [x0])
        return float(report["ranges"]["gamma"][1])

    rs = safety_margin
    derived: list[Any] = []
    chosen: dict[str, float] = {}
    i = 0
    # each start is checked once, and once more after the unicycle's layers were chosen
    # at a later start (they apply to every start): at most 2·len(centered) passes
    for _ in range(2 * len(centered) + 1):
        if i >= len(centered):
            break
        x0, loc = centered[i], start_keys[i]
        try:
            try:
                p = rules(x0, overrides)
            except ParameterError as e:
                layers = unicycle_layers(e, overrides, unicycle, x0, rules, gamma_upper)
                if layers is None:
                    raise
                overrides = {**overrides, **layers}  # every start takes the same layers
                chosen = layers
                derived, i = [], 0
                continue
        except ParameterError as e:
            err = parameter_error_to_scenario_error(e, chk.file, dotted(loc))
            err.line = line_of(chk.node, key_loc(err.key))
            raise err from None
        rs = p.rs
        derived.append(p)
        i += 1
    assert rs is not None
    gap = beam_gap_check(sensing, dim, radius + rs)
    if gap is not None:
        raise chk.error(("sensing", beam_gap_key(sensing, dim)), gap)
    return float(rs), tuple(derived), chosen


def checked_scenario(scenario: Scenario) -> Scenario:
    """The loader's rules between keys, world and starts, on a scenario built in code (a
    campaign's run), and the scenario as the loader keeps it: its rs, the keys the loader
    chose (a unicycle's layers) and the parameters of every start.  Raises
    :class:`~hybridnav.errors.ScenarioError` naming the scenario key, as the loader does;
    the rules on the file's text and magnitudes are the loader's alone."""
    given = None if math.isnan(scenario.safety_margin) else scenario.safety_margin
    rs, params, chosen = _controller_check(
        scenario.controller_type,
        scenario.dimension,
        scenario.world,
        scenario.radius,
        given,
        scenario.controller_params,
        scenario.starts_centered,
        [("robot", "start")]
        if len(scenario.starts) == 1
        else [("robot", "starts", i) for i in range(len(scenario.starts))],
        Checker(f"{scenario.name}.yaml", None),
        scenario.sensing,
        scenario.simulation,
        scenario.max_speed,
        scenario.unicycle,
    )
    kept = dataclasses.replace(
        scenario,
        safety_margin=rs,
        controller_params=FrozenMapping({**scenario.controller_params, **chosen}),
    )
    return dataclasses.replace(kept, start_params=params, start_params_key=kept.params_key())


def check_scenario(scenario: Scenario) -> tuple[float, tuple[Any, ...]]:
    """:func:`checked_scenario`'s rs and parameters of every start."""
    kept = checked_scenario(scenario)
    return kept.safety_margin, kept.start_params


def _scenario(
    doc: ScenarioFile, file: str, stem: str, source: Path | None, chk: Checker
) -> Scenario:
    dim = dimension_of(doc, chk)
    controller_params = controller_params_of(doc, dim, chk)
    starts = starts_of(doc, chk)
    sensing = sensing_of(doc, chk)
    simulation = simulation_of(doc, chk)
    extent = check_magnitudes(doc, controller_params, chk)
    check_work(doc, controller_params, extent, dim, chk)
    # 3D lidar (chapter 5, §5.6; perception/scan3d.py): resolution_deg is the azimuth
    # spacing, elevation_resolution_deg the ring spacing (both 2° by default); Rs > ra + γ
    # is checked with the controller's parameters in _controller_check, as for 2D.
    if dim == 3 and sensing.type == "lidar" and sensing.smoothing_beams is not None:
        raise chk.error(
            ("sensing", "smoothing_beams"),
            "applies to 2D lidar only (the 3D scan perception does not smooth ranges)",
        )
    target = tuple(float(c) for c in doc.target) if doc.target is not None else (0.0,) * dim
    world = build_world(doc, target, chk)
    controller_params = points_to_target_frame(doc.controller.type, controller_params, target)
    if doc.robot.start is not None:
        start_keys: list[tuple[str | int, ...]] = [("robot", "start")]
    else:
        start_keys = [("robot", "starts", i) for i in range(len(starts))]
    radius = float(doc.robot.radius)
    unicycle = _unicycle(doc, chk)
    max_speed = unicycle.max_speed if unicycle is not None else doc.robot.max_speed
    check_points(world, radius, target, starts, start_keys, chk)
    centered = [tuple(a - b for a, b in zip(s, target, strict=True)) for s in starts]
    rs, start_params, chosen = _controller_check(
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
        controller_params=FrozenMapping({**controller_params, **chosen}),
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


def _unicycle(doc: ScenarioFile, chk: Checker) -> Any:
    """The UnicycleParams of a ``model: unicycle`` robot (Turtlebot3 Burger defaults),
    or None; refuses a controller that cannot drive one."""
    if doc.robot.model != "unicycle":
        return None
    refusal = unicycle_refusal(doc.controller.type)  # every family is loaded only to say why
    if refusal is not None:
        raise chk.error(("robot", "model"), refusal)
    return unicycle_params(doc.robot, chk)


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
    data, node = read_yaml(text, file)
    if data is None:
        raise ScenarioError(
            file, TOP_KEY, "the file is empty; a scenario needs robot and controller"
        )
    if not isinstance(data, Mapping):
        raise ScenarioError(
            file,
            TOP_KEY,
            f"must be a mapping of keys ({', '.join(TOP_LEVEL_KEYS)}), got {describe(data)}",
        )
    try:
        doc = ScenarioFile.model_validate(data)
    except ValidationError as e:
        raise schema_error(e, ScenarioFile, file, node) from None
    stem = name if name is not None else (Path(file).stem or "scenario")
    return _scenario(doc, file, stem, source, Checker(file, node))


def shipped_scenario_path(name: str) -> Traversable | None:
    """The shipped scenario file of that name, or None."""
    return shipped_yaml_files(SCENARIOS_FOLDER).get(name)


def load_scenario(path_or_name: str | Path) -> Scenario:
    """Load and validate a scenario from a YAML file, or a shipped scenario by name.

    A :class:`~pathlib.Path`, a string ending in ``.yaml``/``.yml``, a string with a path
    separator or a string naming an existing file is read as a file; any other string is
    looked up among the shipped scenarios (``hybridnav list``).
    """
    text, name, source = read_named_file(path_or_name, SCENARIOS_FOLDER, "scenario")
    return parse_scenario(text, str(path_or_name), name=name, source=source)


def list_scenarios() -> list[tuple[str, str]]:
    """The shipped scenarios as (name, description), sorted by name."""
    return shipped_descriptions(SCENARIOS_FOLDER)
