"""``hybridnav reproduce CHAPTER --out DIR``: a chapter's figures."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from hybridnav.cli._common import EXIT_FAILED_RUN, EXIT_OK, _dump_json
from hybridnav.errors import HybridnavError


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from hybridnav.reproduce import CHAPTERS, reproduce

    if args.chapter not in CHAPTERS:
        raise HybridnavError(
            f"chapter: unknown chapter {args.chapter!r} (available: {', '.join(sorted(CHAPTERS))})"
        )
    log_to = sys.stderr if args.json else sys.stdout
    index = reproduce(
        args.chapter,
        Path(args.out),
        animate=args.animate,
        only=args.only,
        log=lambda line: print(line, file=log_to, flush=True),
    )
    if args.json:
        _dump_json(index, sys.stdout)
    ok = all(f["all_reached"] and not f["any_collision"] for f in index["figures"])
    return EXIT_OK if ok else EXIT_FAILED_RUN


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_rep = sub.add_parser(
        "reproduce",
        help="regenerate the figures of a thesis chapter",
        description="Run every shipped scenario of a thesis chapter and write its figures "
        "into DIR/<scenario>/, with DIR/index.json naming the thesis figure of each file.",
    )
    p_rep.add_argument(
        "chapter", metavar="CHAPTER", help="chapter3, chapter4, chapter5 or comparison"
    )
    p_rep.add_argument("--out", metavar="DIR", required=True, help="where to write")
    p_rep.add_argument("--animate", action="store_true", help="also write animations")
    p_rep.add_argument(
        "--only", nargs="+", metavar="SCENARIO", help="only these scenarios of the chapter"
    )
    p_rep.add_argument("--json", action="store_true", help="print the index as JSON")
    p_rep.set_defaults(func=_cmd_reproduce)
