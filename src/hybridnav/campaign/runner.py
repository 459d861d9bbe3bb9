"""Running a campaign: the plan of runs, chunks of runs in workers, rows streamed to disk.

Every run is identified by its key (world group, world index, start index, controller)
and depends on nothing but the campaign and that key (:mod:`.plan`): world j of a group
is drawn from ``numpy.random.default_rng(seed + j)``, its starts from
``default_rng([seed + j, 1])``.  So the rows are the same whichever executor runs them,
in whichever order, and a campaign that stopped half-way resumes by running only the
keys not yet on disk.

Work travels in chunks of several runs (the per-task overhead of a process pool or a
Dask cluster is paid once per chunk); a worker keeps the last few worlds it built, and
the numba kernels it loads are compiled once (``cache=True``: once per machine).
"""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hybridnav.campaign.model import Campaign
from hybridnav.campaign.plan import RunTask, plan_tasks, task_key, world_and_starts
from hybridnav.campaign.store import (
    KEY_COLUMNS,
    RunStore,
    Table,
    n_rows,
    read_rows,
    row_key,
    select,
)
from hybridnav.errors import ParameterError

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "CampaignRun",
    "RunTask",
    "campaign_rows",
    "chunked",
    "plan_tasks",
    "run_campaign",
    "run_chunk",
    "run_one",
    "task_key",
    "world_and_starts",
    "write_report",
]

DEFAULT_CHUNK_SIZE = 16
"""Runs per task: at ~0.05–0.5 s a run, a chunk costs far more than a task's overhead."""


def _error_text(e: BaseException) -> str:
    frames = traceback.extract_tb(e.__traceback__)
    where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    return f"{type(e).__name__}: {e}{where}"


def _no_start_row(campaign: Campaign, task: RunTask, why: str) -> dict[str, Any]:
    """The ``error`` row of a run whose world has too few starts under the group's rules."""
    from hybridnav.campaign.store import COLUMNS
    from hybridnav.campaign.verdicts import VERDICT_NAMES

    g = campaign.groups[task.group]
    c = campaign.controllers[task.controller]
    row: dict[str, Any] = {
        name: (math.nan if tp is float else 0 if tp is int else False if tp is bool else "")
        for name, tp in COLUMNS
    }
    row.update(dict.fromkeys(VERDICT_NAMES))
    row.update(
        world_group=g.name,
        world_kind=g.kind,
        world_index=task.world,
        world_seed=g.world_seed(task.world),
        start_index=task.start,
        controller=c.name,
        controller_type=c.type,
        status="error",
        message=f"no start: {why}",
    )
    return row


def run_one(campaign: Campaign, task: RunTask) -> dict[str, Any]:
    """The row of one run.

    The run is the scenario of its start (:func:`~hybridnav.campaign.scenarios.run_scenario_of`)
    run as ``hybridnav run`` runs it.  A start the loader's rules refuse
    (:func:`~hybridnav.campaign.scenarios.loader_check`: the controller's parameters for
    the start, the sampled-data, noise, sensing-radius and unicycle rules) gives status
    ``rejected``; an exception while simulating gives status ``error``; the message says
    why.  Metrics of runs that did not simulate are NaN, their verdicts null.
    """
    from hybridnav.campaign.scenarios import (
        loader_check,
        run_as_scenario,
        run_scenario_of,
        start_heading_deg,
    )
    from hybridnav.campaign.verdicts import VERDICT_NAMES, RunFacts, verdicts
    from hybridnav.errors import ScenarioError

    g = campaign.groups[task.group]
    c = campaign.controllers[task.controller]
    try:
        world, starts = world_and_starts(g, task.world)
    except RuntimeError as e:  # the start rules found too few starts in this world
        return _no_start_row(campaign, task, str(e))
    x0 = starts[task.start]
    heading = start_heading_deg(campaign, g, task.world, task.start)
    scenario = run_scenario_of(campaign, g, c, world, x0, task.world, task.start)
    row: dict[str, Any] = {
        "world_group": g.name,
        "world_kind": g.kind,
        "world_index": task.world,
        "world_seed": g.world_seed(task.world),
        "n_obstacles": len(world.obstacles),
        "start_index": task.start,
        "start_x": float(x0[0]),
        "start_y": float(x0[1]),
        "start_z": float(x0[2]) if len(x0) > 2 else math.nan,
        "controller": c.name,
        "controller_type": c.type,
        "status": "",
        "reached": False,
        "collided": False,
        "final_distance": math.nan,
        "min_clearance": math.nan,
        "time": math.nan,
        "path_length": math.nan,
        "straight_distance": float(np.linalg.norm(x0)),
        "jumps": 0,
        "steps": 0,
        "wall_time_s": math.nan,
        "message": "",
        "cpu_time_s": math.nan,
        "run_seed": int(scenario.sensing.seed),
        "start_heading_deg": heading if heading is not None else math.nan,
        **dict.fromkeys(VERDICT_NAMES),
    }
    wall0 = time.perf_counter()
    cpu0 = time.process_time()

    def spent() -> dict[str, float]:
        return {
            "wall_time_s": time.perf_counter() - wall0,
            "cpu_time_s": time.process_time() - cpu0,
        }

    try:
        kept = loader_check(scenario)
    except (ScenarioError, ParameterError) as e:
        row.update(status="rejected", message=str(e), **spent())
        return row
    try:
        # as the loader does: rs, the keys it chose and the parameters its rules derived
        res = run_as_scenario(kept)
        facts = RunFacts(
            status=res.status,
            controller_type=c.type,
            sensing=campaign.sensing.type,
            sampled=campaign.control_rate is not None,
            model=campaign.model,
        )
        verdict = verdicts(res.arc, res.params, world, facts)
    except Exception as e:  # one run's failure is a row, not the end of the campaign
        row.update(status="error", message=_error_text(e), **spent())
        return row
    row.update(
        status=res.status,
        reached=res.reached,
        collided=res.collided,
        final_distance=float(res.final_distance),
        min_clearance=float(res.min_clearance),
        time=float(res.time),
        path_length=float(res.path_length),
        jumps=int(res.jumps),
        steps=int(res.steps),
        **spent(),
        **verdict,
    )
    return row


def run_chunk(
    campaign: Campaign, tasks: Sequence[tuple[int, int, int, int]]
) -> list[dict[str, Any]]:
    """The rows of a chunk of runs (what a worker executes: module-level, picklable)."""
    return [run_one(campaign, RunTask(*t)) for t in tasks]


def chunked(tasks: Sequence[RunTask], size: int) -> Iterator[tuple[tuple[int, int, int, int], ...]]:
    """Consecutive runs in chunks of ``size`` (as plain tuples: cheap to pickle)."""
    if size < 1:
        raise ValueError(f"chunk size must be ≥ 1, got {size}")
    for i in range(0, len(tasks), size):
        yield tuple((t.group, t.world, t.start, t.controller) for t in tasks[i : i + size])


@dataclass(frozen=True)
class CampaignRun:
    """What :func:`run_campaign` did."""

    out_dir: Path
    rows_path: Path
    planned: int
    skipped: int
    """Rows already on disk (a resumed campaign)."""
    ran: int
    wall_time_s: float
    executor: str


def run_campaign(
    campaign: Campaign,
    out_dir: Path,
    *,
    executor: Any = None,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    fmt: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> CampaignRun:
    """Run every run of the campaign whose row ``out_dir`` does not hold yet.

    ``executor`` is one of :mod:`hybridnav.campaign.executors` (default: in-process).
    Rows go to ``out_dir`` one file per finished chunk as they arrive (nothing
    accumulates in memory), then are merged into ``runs.parquet`` (``runs.csv`` without
    pyarrow, or with ``fmt="csv"``).  ``progress(done, total)`` counts rows, those
    already on disk included.  Rows with status ``error`` are run again on resume.
    """
    from hybridnav.campaign.executors import InProcessExecutor

    ex = executor if executor is not None else InProcessExecutor()
    store = RunStore.open(out_dir, campaign, fmt)
    tasks = plan_tasks(campaign)
    done = store.done_keys()
    todo = [t for t in tasks if task_key(campaign, t) not in done]
    planned = len(tasks)
    finished = planned - len(todo)
    wall0 = time.perf_counter()
    if progress is not None:
        progress(finished, planned)
    ran = 0
    for rows in ex.map_unordered(run_chunk, campaign, chunked(todo, chunk_size)):
        store.append(rows)
        ran += len(rows)
        if progress is not None:
            progress(finished + ran, planned)
    rows_path = store.compact()
    return CampaignRun(
        out_dir=Path(out_dir),
        rows_path=rows_path,
        planned=planned,
        skipped=planned - len(todo),
        ran=ran,
        wall_time_s=time.perf_counter() - wall0,
        executor=ex.describe(),
    )


def campaign_rows(campaign: Campaign, out_dir: Path) -> Table:
    """The rows on disk in ``out_dir`` that belong to the campaign's plan (a directory
    grown and shrunk again keeps the rows of the larger plan; they are left out)."""
    t = read_rows(Path(out_dir))
    wanted = {task_key(campaign, task) for task in plan_tasks(campaign)}
    mask = np.fromiter(
        (row_key({c: t[c][i] for c in KEY_COLUMNS}) in wanted for i in range(n_rows(t))),
        dtype=bool,
        count=n_rows(t),
    )
    return select(t, mask)


def write_report(
    campaign: Campaign, out_dir: Path, *, plots: bool = True
) -> tuple[dict[str, Any], list[Path]]:
    """The summary of the campaign's rows in ``out_dir``, written as summary.md and
    summary.json, and (``plots``) its figures; returns the summary and the files."""
    from hybridnav.campaign.summary import summarize, write_summary
    from hybridnav.campaign.violations import write_violations

    t = campaign_rows(campaign, out_dir)
    summary = summarize(t, campaign)
    violation_files = write_violations(campaign, t, Path(out_dir))
    summary["violation_files"] = [str(p.relative_to(Path(out_dir))) for p in violation_files]
    written = write_summary(summary, Path(out_dir))
    if plots:
        from hybridnav.campaign.plots import write_plots

        written += write_plots(t, summary, campaign, Path(out_dir))
    return summary, written
