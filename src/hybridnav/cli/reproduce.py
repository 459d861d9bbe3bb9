"""``hybridnav reproduce CHAPTER --out DIR``: a chapter's figures."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hybridnav.cli._common import EXIT_FAILED_RUN, EXIT_OK, _dump_json
from hybridnav.errors import HybridnavError


def closing_summary(index: Mapping[str, Any], out_dir: Path, seconds: float) -> str:
    """The line that closes ``reproduce``: jobs done, files written, time, and which
    figures' runs did not all reach the target."""
    figures = list(index.get("figures", []))
    files = sum(len(f.get("files", [])) for f in figures) + 1  # + index.json
    failed = [
        str(f.get("scenario"))
        for f in figures
        if not f.get("all_reached") or f.get("any_collision")
    ]
    n = len(figures)
    text = (
        f"reproduce {index.get('chapter')}: {n} figure job{'s' * (n != 1)} done, {files} "
        f"files written under {out_dir} (index: {out_dir / 'index.json'}) in "
        f"{_duration(seconds)}"
    )
    if failed:
        return text + f"; some runs did not reach the target: {', '.join(failed)}"
    return text + "; every run reached the target"


def _duration(seconds: float) -> str:
    """``75.2`` -> ``1 min 15 s``; under a minute, ``12.3 s``."""
    if seconds < 60.0:
        return f"{seconds:.1f} s"
    minutes, rest = divmod(round(seconds), 60)
    return f"{minutes} min {rest} s"


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from hybridnav.reproduce import CHAPTERS, reproduce

    if args.chapter not in CHAPTERS:
        raise HybridnavError(
            f"chapter: unknown chapter {args.chapter!r} (available: {', '.join(sorted(CHAPTERS))})"
        )
    out_dir = Path(args.out)
    began = time.perf_counter()
    index = reproduce(  # progress, one line per job and per file, on standard error
        args.chapter,
        out_dir,
        animate=args.animate,
        only=args.only,
        log=lambda line: print(line, file=sys.stderr, flush=True),
    )
    summary = closing_summary(index, out_dir, time.perf_counter() - began)
    if args.json:
        _dump_json(index, sys.stdout)
        print(summary, file=sys.stderr, flush=True)
    else:
        print(summary, flush=True)
    ok = all(f["all_reached"] and not f["any_collision"] for f in index["figures"])
    return EXIT_OK if ok else EXIT_FAILED_RUN


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_rep = sub.add_parser(
        "reproduce",
        help="regenerate the figures of a thesis chapter",
        description="Run every shipped scenario of a thesis chapter and write its figures "
        "into DIR/<scenario>/, with DIR/index.json naming the thesis figure of each file.  "
        "Progress (a line per figure job and per file written) goes to standard error; "
        "a closing summary (jobs, files, time) to standard output (with --json, to "
        "standard error after the index).",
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
