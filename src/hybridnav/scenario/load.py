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
from collections.abc import Mapping, Sequence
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
) -> tuple[float, tuple[Any, ...]]:
    """The rules between the keys, the world and the starts, once everything is built:
    the controller's parameter rules for every start (for the sampled-data model the
    control-period rule of SPEC §5, the noise, sensing, LiDAR and unicycle rules), the
    beam spacing (:func:`beam_gap_check`).  Returns the rs used and the parameters of
    every start."""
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
            err.line = line_of(chk.node, key_loc(err.key))
            raise err from None
        rs = p.rs
        derived.append(p)
    assert rs is not None
    gap = beam_gap_check(sensing, dim, radius + rs)
    if gap is not None:
        raise chk.error(("sensing", beam_gap_key(sensing, dim)), gap)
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
        [("robot", "start")]
        if len(scenario.starts) == 1
        else [("robot", "starts", i) for i in range(len(scenario.starts))],
        Checker(f"{scenario.name}.yaml", None),
        scenario.sensing,
        scenario.simulation,
        scenario.max_speed,
        scenario.unicycle,
    )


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
