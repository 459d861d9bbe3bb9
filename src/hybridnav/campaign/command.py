"""``hybridnav campaign SPEC``: run a campaign, resume it, summarise it, plot it.

Exit statuses, as for ``hybridnav run``: 0 the campaign is complete and as expected;
1 it is complete but some run ended in ``error`` or a controller marked
``expect_reached`` did not reach the target without collision from every start, or one
marked ``expect_verdicts`` broke a verdict on some run; 2 the
spec or the call was invalid (raised as :class:`~hybridnav.errors.HybridnavError`).
A baseline that stalls is a result, not a failure.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from hybridnav.errors import HybridnavError

__all__ = ["campaign_command", "default_out_dir", "row_command"]


def default_out_dir(name: str) -> Path:
    """Where a campaign writes without ``--out``: ``./campaign-<name>``."""
    return Path(f"campaign-{name}")


class _Bar:
    """A tqdm bar of rows on standard error (rows already on disk count as done)."""

    def __init__(self, enabled: bool, desc: str) -> None:
        self._bar: Any = None
        self._enabled = enabled
        self._desc = desc

    def __call__(self, done: int, total: int) -> None:
        if not self._enabled:
            return
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(
                total=total,
                initial=done,
                desc=self._desc,
                unit="run",
                file=sys.stderr,
                dynamic_ncols=True,
                smoothing=0.05,
            )
            return
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def campaign_command(
    spec: str,
    *,
    out: str | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    chunk_size: int | None = None,
    fmt: str | None = None,
    quiet: bool = False,
    as_json: bool = False,
    plots: bool = True,
    stdout: IO[str] | None = None,
    log: Callable[[str], None] | None = None,
) -> int:
    """Run (or resume) the campaign ``spec`` (a file or a shipped name) into ``out``."""
    from hybridnav.campaign.executors import make_executor
    from hybridnav.campaign.runner import DEFAULT_CHUNK_SIZE, run_campaign, write_report
    from hybridnav.campaign.spec import load_campaign
    from hybridnav.campaign.summary import summary_markdown

    stdout = stdout if stdout is not None else sys.stdout
    say = log if log is not None else (lambda line: print(line, file=sys.stderr, flush=True))
    if chunk_size is not None and chunk_size < 1:
        raise HybridnavError(f"--chunk-size: must be ≥ 1, got {chunk_size}")
    if workers is not None and workers < 1:
        raise HybridnavError(f"--workers: must be ≥ 1, got {workers}")
    campaign = load_campaign(spec)
    out_dir = Path(out) if out is not None else default_out_dir(campaign.name)
    bar = _Bar(not quiet, campaign.name)
    executor = make_executor(workers, scheduler)
    try:
        if not quiet:
            say(f"{campaign.name}: running on {executor.describe()} into {out_dir}")
        try:
            result = run_campaign(
                campaign,
                out_dir,
                executor=executor,
                chunk_size=chunk_size if chunk_size is not None else DEFAULT_CHUNK_SIZE,
                fmt=fmt,
                progress=bar,
            )
        finally:
            bar.close()
    finally:
        executor.close()
    summary, written = write_report(campaign, out_dir, plots=plots)
    summary["execution"] = {
        "executor": result.executor,
        "planned": result.planned,
        "skipped": result.skipped,
        "ran": result.ran,
        "wall_time_s": result.wall_time_s,
        "rows": str(result.rows_path),
    }
    if not quiet:
        say(
            f"{campaign.name}: {result.ran} runs in {result.wall_time_s:.1f} s "
            f"({result.skipped} of {result.planned} already done) -> {result.rows_path}"
        )
    if as_json:
        from hybridnav.campaign.summary import to_jsonable

        stdout.write(json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n")
    else:
        stdout.write(summary_markdown(summary))
    if not quiet:
        for p in written:
            say(f"wrote {p}")
    errors = sum(s["status_counts"].get("error", 0) for s in summary["by_group"])
    unmet = [e["controller"] for e in summary["expectations"] if not e["met"]]
    if errors:
        say(f"{campaign.name}: {errors} run(s) ended in error (see the message column)")
    if unmet:
        say(f"{campaign.name}: expectations not met by {', '.join(dict.fromkeys(unmet))}")
    return 1 if errors or unmet else 0


def row_command(
    spec: str, *, out: str | None, rid: str, stdout: IO[str] | None = None
) -> int:
    """``hybridnav campaign SPEC --row ID``: print the scenario file of one row of the
    campaign's rows in ``out`` (its default folder without ``--out``), so that
    ``hybridnav run`` reruns the row and ``--out`` draws it."""
    from hybridnav.campaign.spec import load_campaign
    from hybridnav.campaign.store import read_rows
    from hybridnav.campaign.violations import row_scenario_text

    stdout = stdout if stdout is not None else sys.stdout
    campaign = load_campaign(spec)
    folder = Path(out) if out is not None else default_out_dir(campaign.name)
    if not folder.is_dir():
        raise HybridnavError(
            f"{folder}: no campaign rows here; run `hybridnav campaign {spec} --out {folder}` "
            "first"
        )
    stdout.write(row_scenario_text(campaign, read_rows(folder), rid))
    return 0
