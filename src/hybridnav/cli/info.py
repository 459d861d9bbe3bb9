"""``hybridnav info [CONTROLLER]``: the controller types and their declared keys."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from hybridnav.cli._common import EXIT_OK, _dump_json, _table
from hybridnav.errors import HybridnavError


def _info(name: str | None) -> dict[str, Any]:
    """What ``hybridnav info [CONTROLLER]`` says, from the families' declarations."""
    from hybridnav.control.keys import info_row
    from hybridnav.control.registry import family, family_names

    if name is None:
        return {
            "controllers": [
                {
                    "type": n,
                    "dimension": family(n).dimension,
                    "unicycle": family(n).unicycle,
                    "summary": family(n).summary,
                }
                for n in sorted(family_names())
            ]
        }
    if name not in family_names():
        import difflib

        near = difflib.get_close_matches(name, sorted(family_names()), n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise HybridnavError(
            f"unknown controller type {name!r}{hint} (known: {', '.join(sorted(family_names()))})"
        )
    fam = family(name)
    return {
        "type": name,
        "dimension": fam.dimension,
        "unicycle": fam.unicycle,
        "summary": fam.summary,
        "keys": [info_row(k) for k in fam.keys],
    }


def _cmd_info(args: argparse.Namespace) -> int:
    info = _info(args.controller)
    if args.json:
        _dump_json(info, sys.stdout)
        return EXIT_OK
    if args.controller is None:
        rows = [
            [c["type"], f"{c['dimension']}D", "yes" if c["unicycle"] else "", c["summary"]]
            for c in info["controllers"]
        ]
        print(_table(["type", "dim", "unicycle", "what"], rows, [False, False, False, False]))
        print("\n`hybridnav info TYPE` lists a type's keys.")
        return EXIT_OK
    print(f"{info['type']} ({info['dimension']}D): {info['summary']}")
    for k in info["keys"]:
        head = f"{k['key']} ({k['type']}{', ' + k['unit'] if k['unit'] else ''})"
        what = " — ".join(x for x in (k["thesis"], k["meaning"]) if x)
        print(f"\n{head}: {what}" if what else f"\n{head}")
        print(f"    default: {k['default']}")
        print(f"    rule:    {k['rule']}")
    return EXIT_OK


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_info = sub.add_parser(
        "info",
        help="the controller types, or one type's keys",
        description="List the controller types (built in and plugged in); with a type, "
        "each of its keys with its thesis symbol, default rule and range.",
    )
    p_info.add_argument("controller", metavar="CONTROLLER", nargs="?", help="a controller type")
    p_info.add_argument("--json", action="store_true", help="print one JSON object")
    p_info.set_defaults(func=_cmd_info)
