"""``hybridnav list``: the shipped scenarios."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from hybridnav.cli._common import EXIT_OK, _dump_json


def _cmd_list(args: argparse.Namespace) -> int:
    from hybridnav.scenario import list_scenarios

    items = list_scenarios()
    if args.json:
        _dump_json([{"name": n, "description": d} for n, d in items], sys.stdout)
        return EXIT_OK
    width = max((len(n) for n, _ in items), default=0)
    for name, desc in items:
        print(f"{name.ljust(width)}  {desc}".rstrip())
    return EXIT_OK


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_list = sub.add_parser(
        "list",
        help="list the shipped scenarios",
        description="List the scenarios shipped with hybridnav, with their descriptions.",
    )
    p_list.add_argument("--json", action="store_true", help="print one JSON array")
    p_list.set_defaults(func=_cmd_list)
