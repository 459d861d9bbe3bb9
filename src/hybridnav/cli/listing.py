"""``hybridnav list``: the shipped scenarios, one table row each.

The table needs five things of each file (its name, controller, sensing, number of
starts, description), so the files are read as plain YAML here, not loaded as
scenarios: importing and validating every scenario (pydantic, the controller
families, the geometry) would take seconds; this takes a tenth of one.  The package
:mod:`hybridnav.scenario` is not imported either (its ``__init__`` loads the loader).
"""

from __future__ import annotations

import argparse
import shlex
import sys
import textwrap
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

from hybridnav.cli._common import EXIT_OK, PROG, _dump_json, _table

SCENARIOS_FOLDER = "scenarios"
"""The package folder of the shipped scenarios (as :mod:`hybridnav.scenario.load`)."""


@dataclass(frozen=True)
class ListedScenario:
    """What ``hybridnav list`` shows of one shipped scenario."""

    name: str
    controller: str
    sensing: str
    starts: int | None
    description: str

    @property
    def command(self) -> str:
        """The command that runs it."""
        return f"{PROG} run {shlex.quote(self.name)}"


def _section(data: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = data.get(key)
    return value if isinstance(value, Mapping) else {}


def listed_scenario(name: str, data: Any) -> ListedScenario:
    """The row of a shipped file from its parsed YAML (``-`` for what it lacks; the
    loader, not the listing, says what is wrong with a file)."""
    doc: Mapping[str, Any] = data if isinstance(data, Mapping) else {}
    robot = _section(doc, "robot")
    starts = robot.get("starts")
    count = len(starts) if isinstance(starts, list) else None
    if count is None and robot.get("start") is not None:
        count = 1
    sensing = _section(doc, "sensing").get("type", "map" if doc else "-")
    desc = doc.get("description")
    return ListedScenario(
        name=name,
        controller=str(_section(doc, "controller").get("type", "-")),
        sensing=str(sensing),
        starts=count,
        description=" ".join(str(desc).split()) if desc else "",
    )


def shipped_rows() -> list[ListedScenario]:
    """Every shipped scenario's row, sorted by name."""
    import yaml

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    folder = resources.files("hybridnav").joinpath(SCENARIOS_FOLDER)
    files = sorted(
        (f for f in folder.iterdir() if f.is_file() and f.name.endswith((".yaml", ".yml"))),
        key=lambda f: f.name,
    )
    rows = []
    for f in files:
        try:
            data = yaml.load(f.read_text(encoding="utf-8"), Loader=loader)
        except yaml.YAMLError:
            data = None
        rows.append(listed_scenario(f.name.rsplit(".", 1)[0], data))
    return rows


def list_table(rows: list[ListedScenario], long: bool = False, width: int = 100) -> str:
    """The table: name, controller, sensing, starts, command; with ``long`` each row is
    followed by its description, wrapped to ``width`` columns."""
    headers = ["name", "controller", "sensing", "starts", "command"]
    cells = [
        [r.name, r.controller, r.sensing, "-" if r.starts is None else str(r.starts), r.command]
        for r in rows
    ]
    text = _table(headers, cells, [False, False, False, True, False])
    if not long:
        return text
    lines = text.split("\n")
    out = lines[:2]
    for line, r in zip(lines[2:], rows, strict=True):
        out.append(line)
        if r.description:
            pad = " " * 4
            out.extend(
                textwrap.wrap(r.description, width, initial_indent=pad, subsequent_indent=pad)
            )
    return "\n".join(out)


def _cmd_list(args: argparse.Namespace) -> int:
    rows = shipped_rows()
    if args.json:
        _dump_json(
            [
                {
                    "name": r.name,
                    "controller": r.controller,
                    "sensing": r.sensing,
                    "starts": r.starts,
                    "command": r.command,
                    "description": r.description,
                }
                for r in rows
            ],
            sys.stdout,
        )
        return EXIT_OK
    print(list_table(rows, long=args.long))
    if not args.long:
        print(f"({len(rows)} scenarios; descriptions: {PROG} list --long)")
    return EXIT_OK


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_list = sub.add_parser(
        "list",
        help="list the shipped scenarios",
        description="List the scenarios shipped with hybridnav: one row each with its "
        "controller, sensing, number of starts and the command that runs it.",
    )
    p_list.add_argument(
        "-l", "--long", action="store_true", help="also print each scenario's description"
    )
    p_list.add_argument("--json", action="store_true", help="print one JSON array")
    p_list.set_defaults(func=_cmd_list)
