"""``hybridnav schema``: the scenario file's JSON Schema."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from hybridnav.cli._common import EXIT_OK, _dump_json


def _cmd_schema(args: argparse.Namespace) -> int:
    from hybridnav.schema import scenario_schema

    _dump_json(scenario_schema(), sys.stdout)
    return EXIT_OK


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_schema = sub.add_parser(
        "schema",
        help="print the JSON Schema of the scenario file",
        description="Print the JSON Schema (draft 2020-12) of the scenario file, generated "
        "from the loader's own models: editors can validate and complete scenario files "
        "with it. The rules between keys (dimensions, admissible ranges derived from the "
        "world) are checked by `hybridnav check`.",
    )
    p_schema.set_defaults(func=_cmd_schema)
