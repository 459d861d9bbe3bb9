"""``hybridnav check SCENARIO``: validate a scenario and print what it derives."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from typing import IO, TYPE_CHECKING, Any

from hybridnav.errors import ParameterError

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario
from hybridnav.cli._common import EXIT_OK, _as_scenario_error, _dump_json, _fmt, _load


def _check_report(scenario: Scenario) -> dict[str, Any]:
    """What the scenario's controller derives from it (r̄, r̄s, ranges, values)."""
    from hybridnav.assembly import controller_overrides
    from hybridnav.control.registry import family

    fam = family(scenario.controller_type)
    return fam.check_report(
        scenario.world,
        scenario.radius,
        scenario.safety_margin,
        controller_overrides(scenario),
        scenario.starts_centered,
    )


def _scenario_summary(scenario: Scenario) -> dict[str, Any]:
    return {
        "scenario": scenario.name,
        "description": scenario.description,
        "file": str(scenario.source) if scenario.source is not None else None,
        "dimension": scenario.dimension,
        "target": list(scenario.target),
        "robot": {
            "radius": scenario.radius,
            "model": scenario.model,
            "max_speed": scenario.max_speed,
            "starts": [list(s) for s in scenario.starts],
        },
        "obstacles": len(scenario.world.obstacles),
        "bounded_workspace": scenario.world.workspace is not None,
        "controller": {
            "type": scenario.controller_type,
            "safety_margin": scenario.safety_margin,
            **dict(scenario.controller_params),
        },
        "sensing": {"type": scenario.sensing.type},
        "simulation": {
            "t_max": scenario.simulation.t_max,
            "dt": scenario.simulation.dt,
            "control_rate": scenario.simulation.control_rate,
            "goal_tolerance": scenario.simulation.goal_tolerance,
        },
    }


def _print_report(summary: Mapping[str, Any], report: Mapping[str, Any], out: IO[str]) -> None:
    print(f"{summary['scenario']}: valid", file=out)
    if summary.get("description"):
        print(f"  {summary['description']}", file=out)
    robot = summary["robot"]
    print(
        f"  dimension {summary['dimension']}, target {_fmt(summary['target'])}, "
        f"{summary['obstacles']} obstacles, "
        f"{'bounded' if summary['bounded_workspace'] else 'unbounded'} workspace",
        file=out,
    )
    print(
        f"  robot radius {_fmt(robot['radius'])}, model {robot['model']}, "
        f"{len(robot['starts'])} start{'s' if len(robot['starts']) != 1 else ''}",
        file=out,
    )
    print(f"  controller {summary['controller']['type']}", file=out)
    print("derived:", file=out)
    _print_mapping(report, out, indent=2)


def _print_mapping(m: Mapping[str, Any], out: IO[str], indent: int) -> None:
    pad = " " * indent
    for k, v in m.items():
        if isinstance(v, Mapping):
            print(f"{pad}{k}:", file=out)
            _print_mapping(v, out, indent + 2)
        elif (
            isinstance(v, (list, tuple))
            and len(v) == 2
            and k in ("safety_margin", "gamma", "gamma_s", "gamma_a", "kappa")
            and indent > 2
        ):
            print(f"{pad}{k}: ({_fmt(v[0])}, {_fmt(v[1])})", file=out)
        elif isinstance(v, (list, tuple)) and v and isinstance(v[0], (list, tuple)):
            print(f"{pad}{k}:", file=out)
            for i, item in enumerate(v):
                print(f"{pad}  [{i}] {_fmt(item)}", file=out)
        else:
            print(f"{pad}{k}: {_fmt(v)}", file=out)


def _cmd_check(args: argparse.Namespace) -> int:
    scenario = _load(args.scenario)
    label = args.scenario
    try:
        report = _check_report(scenario)
    except ParameterError as e:
        raise _as_scenario_error(e, label) from None
    summary = _scenario_summary(scenario)
    if args.json:
        _dump_json({**summary, "valid": True, "derived": report}, sys.stdout)
    else:
        _print_report(summary, report, sys.stdout)
    return EXIT_OK


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_check = sub.add_parser(
        "check",
        help="validate a scenario and print what it derives, without running it",
        description="Validate a scenario and print what its controller derives from it "
        "(r̄, r̄s, the admissible parameter ranges, the chosen values), without running it.",
    )
    p_check.add_argument("scenario", metavar="SCENARIO", help=scen_help)
    p_check.add_argument("--json", action="store_true", help="print one JSON object")
    p_check.set_defaults(func=_cmd_check)
