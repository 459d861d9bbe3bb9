"""``hybridnav check SCENARIO``: validate a scenario and print what it derives."""

from __future__ import annotations

import argparse
import sys
import textwrap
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


def _plural(n: int, word: str) -> str:
    """``1 obstacle``, ``3 obstacles``."""
    return f"{n} {word}{'' if n == 1 else 's'}"


_SHOWN_ABOVE = frozenset({"controller", "obstacles", "bounded_workspace", "r"})
"""Report keys the summary lines already say (left out of "derived:")."""

_LABELS: Mapping[str, str] = {
    "r_bar": "r̄ (Assumptions 3.1, 5.1)",
    "rs_bar": "r̄s, the largest admissible rs ((3.1), (5.2))",
    "target_clearance": "d(0, O_W), from the target to the obstacles and the workspace boundary",
    "target_distance_modified": "distance from the target to the modified obstacles",
    "epsilon_h": "ε_h, the largest admissible ε",
    "modified_obstacles": "modified obstacles of M(O_W, α) (4.4)",
    "admissibility": "admissibility of α",
    "assumption_4_1": "Assumption 4.1 holds",
    "w_ra_components": "connected components of W_ra",
    "lemma_4_3_w_alpha_connected": "Lemma 4.3: W_α is connected",
    "w_alpha_components": "connected components of W_α",
    "lemma_4_3_target_condition": "Lemma 4.3: the target condition holds",
    "d(0, W_alpha)": "distance from the target to W_α",
    "alpha - ra": "α − ra",
    "assumption_4_2": "Assumption 4.2 holds",
    "largest_admissible_alpha": "largest admissible α",
    "largest_admissible_alpha_resolution": "largest admissible α found to within",
    "ranges": "admissible ranges",
    "values": "values used",
    "landing_margin": "τ, the landing margin (open landing set)",
}
"""Report keys in the thesis's words for the human output (``--json`` keeps the keys)."""

_PER_START = frozenset({"epsilon", "s", "k_rep", "gain"})
"""Top-level report keys that hold one value per start."""


def _derived_lines(report: Mapping[str, Any]) -> list[tuple[str, Any]]:
    """The report's entries for "derived:", with the reshaping's bookkeeping (which file
    obstacles each modified obstacle is made of) said in words."""
    out: list[tuple[str, Any]] = []
    for k, v in report.items():
        if k in _SHOWN_ABOVE:
            continue
        if k == "closest_pair":
            text = "-" if not v else f"{v[0]} and {v[1]}, {_fmt(v[2])} apart"
            out.append(("closest pair of obstacles", text))
        elif k == "modified_members":
            made_of = {
                f"modified obstacle {n + 1}": ", ".join(f"obstacles[{i}]" for i in members)
                for n, members in enumerate(v)
            }
            out.append(("modified obstacles made of", made_of))
        elif k == "fused_with_wall":
            fused = ", ".join(f"obstacles[{i}]" for i in v) if v else "none"
            out.append(("obstacles fused with the workspace boundary", fused))
        elif k in _PER_START:
            out.append((f"{k}, per start", v))
        else:
            out.append((k, v))
    return out


def _print_report(summary: Mapping[str, Any], report: Mapping[str, Any], out: IO[str]) -> None:
    print(f"{summary['scenario']}: valid", file=out)
    if summary.get("description"):
        for line in textwrap.wrap(summary["description"], 98):
            print(f"  {line}", file=out)
    robot = summary["robot"]
    print(
        f"  dimension {summary['dimension']}, target {_fmt(summary['target'])}, "
        f"{_plural(summary['obstacles'], 'obstacle')}, "
        f"{'bounded' if summary['bounded_workspace'] else 'unbounded'} workspace",
        file=out,
    )
    print(
        f"  robot radius {_fmt(robot['radius'])}, model {robot['model']}, "
        f"{_plural(len(robot['starts']), 'start')}",
        file=out,
    )
    print(f"  controller {summary['controller']['type']}", file=out)
    print("derived:", file=out)
    _print_mapping(dict(_derived_lines(report)), out, indent=2)


def _print_mapping(m: Mapping[str, Any], out: IO[str], indent: int) -> None:
    pad = " " * indent
    for k, v in m.items():
        label = _LABELS.get(k, k)
        if isinstance(v, Mapping):
            print(f"{pad}{label}:", file=out)
            _print_mapping(v, out, indent + 2)
        elif (
            isinstance(v, (list, tuple))
            and len(v) == 2
            and k in ("safety_margin", "gamma", "gamma_s", "gamma_a", "kappa")
            and indent > 2
        ):
            print(f"{pad}{label}: ({_fmt(v[0])}, {_fmt(v[1])})", file=out)
        elif isinstance(v, (list, tuple)) and v and isinstance(v[0], (list, tuple)):
            print(f"{pad}{label}:", file=out)
            for i, item in enumerate(v):
                print(f"{pad}  [{i}] {_fmt(item)}", file=out)
        else:
            print(f"{pad}{label}: {_fmt(v)}", file=out)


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
