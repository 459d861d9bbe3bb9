"""``hybridnav campaign SPEC``: controllers × generated worlds × starts."""

from __future__ import annotations

import argparse
from typing import Any


def _cmd_campaign(args: argparse.Namespace) -> int:
    from hybridnav.campaign.command import campaign_command, row_command

    if args.row is not None:
        return row_command(args.spec, out=args.out, rid=args.row)
    return campaign_command(
        args.spec,
        out=args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        chunk_size=args.chunk_size,
        fmt=args.format,
        quiet=args.quiet,
        as_json=args.json,
        plots=not args.no_plots,
    )


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_camp = sub.add_parser(
        "campaign",
        help="run controllers × random worlds × starts, resumably, and summarise",
        description="Run every controller of a campaign file on its generated worlds and "
        "starts (see docs/campaign-format.md), one row per run in DIR/runs.parquet (CSV "
        "without pyarrow); re-running skips the rows already written.  Writes "
        "DIR/summary.md, DIR/summary.json and the figures.  Exit status 1: some run "
        "ended in error, or a controller with expect_reached did not always arrive.",
    )
    p_camp.add_argument(
        "spec", metavar="SPEC", help="a campaign file (YAML) or a shipped campaign's name"
    )
    p_camp.add_argument("--out", metavar="DIR", help="output directory (default: ./campaign-NAME)")
    p_camp.add_argument(
        "--workers", type=int, metavar="N", help="worker processes (default: every core)"
    )
    p_camp.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster at ADDRESS (tcp://host:8786), or 'local' for a "
        "LocalCluster of --workers processes on 127.0.0.1 (needs the dask extra)",
    )
    p_camp.add_argument("--chunk-size", type=int, metavar="K", help="runs per task (default: 16)")
    p_camp.add_argument(
        "--format",
        choices=("parquet", "csv"),
        help="row file format (default: parquet when pyarrow is installed, else csv; a "
        "resumed campaign keeps its format)",
    )
    p_camp.add_argument("--no-plots", action="store_true", help="write no figures")
    p_camp.add_argument(
        "--row",
        metavar="ID",
        help="print the scenario file of one row of the rows in --out (its id "
        "<group>-w<world>-s<start>-<controller>, as in the violations/ files) instead of "
        "running; `hybridnav run FILE --out DIR` reruns and draws it",
    )
    p_camp.add_argument("--json", action="store_true", help="print the summary as JSON")
    p_camp.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no log")
    p_camp.set_defaults(func=_cmd_campaign)
