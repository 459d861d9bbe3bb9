"""The ``comparison`` chapter of ``hybridnav reproduce``: the baselines against the hybrid
controller, as in the thesis's Figs. 1.1, 1.3, 1.5, 3.10 and 3.11.

Each job of :data:`hybridnav.reproduce.CHAPTERS` ``["comparison"]`` names a shipped
baseline scenario and the scenarios compared with it — the same world, target, robot and
starts (checked), another controller — runs them all, optionally from a grid of starts
too (:mod:`hybridnav.comparison`), and draws one figure with a writer of
:mod:`hybridnav.viz.comparison`: ``DIR/<scenario>/<scenario>-comparison.png``.  Its entry
of ``index.json`` has the runs of every scenario and, for a grid, the count of each
status per controller; its ``all_reached`` says whether the hybrid controller reached
the target from every start (the grid's included) — the baselines' outcomes are in
``baselines_all_reached`` and ``compared``, since a baseline that stalls is the figure's
point — and ``any_collision`` covers every run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hybridnav.comparison import OutcomeGrid, grid_starts, outcome_grid, same_world
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import Scenario, load_scenario

if TYPE_CHECKING:
    from hybridnav.reproduce.jobs import FigureJob

__all__ = ["WRITERS", "comparison_job"]

Pairs = Sequence[tuple[Scenario, ScenarioResult]]
Writer = Callable[[Pairs, Mapping[str, OutcomeGrid], Path, str], Path]


def _potential_field(
    pairs: Pairs, grids: Mapping[str, OutcomeGrid], path: Path, figure: str
) -> Path:
    from hybridnav.viz.comparison import potential_field_figure

    title = f"Fig. {figure}: a potential field reaching the target and stalling in a U-shaped trap"
    return potential_field_figure(pairs[0], pairs[1] if len(pairs) > 1 else None, path, title)


def _navigation_function(
    pairs: Pairs, grids: Mapping[str, OutcomeGrid], path: Path, figure: str
) -> Path:
    from hybridnav.viz.comparison import navigation_function_figure

    title = f"Fig. {figure}: a navigation function's spurious equilibria and failure set"
    return navigation_function_figure(pairs, grids, path, title)


def _hyperplane(pairs: Pairs, grids: Mapping[str, OutcomeGrid], path: Path, figure: str) -> Path:
    from hybridnav.viz.comparison import hyperplane_figure

    title = (
        f"Fig. {figure}: separating hyperplanes and the hybrid controller, same LiDAR, same starts"
    )
    return hyperplane_figure(pairs[0], pairs[1], path, title)


WRITERS: dict[str, Writer] = {
    "potential_field": _potential_field,
    "navigation_function": _navigation_function,
    "hyperplane": _hyperplane,
}
"""The comparison figures by name (``FigureJob.writer``)."""


def _runs(result: ScenarioResult) -> list[dict[str, Any]]:
    return [
        {
            "start": list(r.start),
            "status": r.status,
            "jumps": r.jumps,
            "min_clearance": r.min_clearance,
            "final_distance": r.final_distance,
            "time": r.time,
        }
        for r in result.runs
    ]


def _is_hybrid(scenario: Scenario) -> bool:
    """Whether the scenario runs one of the thesis's hybrid controllers (not a baseline)."""
    return scenario.controller_type.startswith("hybrid_")


def comparison_job(job: FigureJob, folder: Path, log: Callable[[str], None]) -> dict[str, Any]:
    """Run a comparison job and write its figure; its entry of ``index.json``."""
    if job.writer not in WRITERS:
        raise ValueError(f"no comparison figure {job.writer!r} (known: {', '.join(WRITERS)})")
    scenarios = [load_scenario(n) for n in (job.scenario, *job.compare)]
    first = scenarios[0]
    for sc in scenarios[1:]:
        if not same_world(first, sc):
            raise ValueError(
                f"{sc.name} does not share the world, target, robot radius and starts of "
                f"{first.name}: the comparison of Fig. {job.figure} would be meaningless"
            )
    pairs: list[tuple[Scenario, ScenarioResult]] = []
    for sc in scenarios:
        log(f"Fig. {job.figure}: running {sc.name} ({len(sc.starts)} starts, {sc.controller_type})")
        pairs.append((sc, run_scenario(sc)))
    grids: dict[str, OutcomeGrid] = {}
    if job.grid > 0:
        starts = grid_starts(scenarios, job.grid)
        for sc in scenarios:
            log(f"Fig. {job.figure}: running {sc.name} from a grid of {len(starts)} starts")
            grids[sc.name] = outcome_grid(sc, starts)
    folder.mkdir(parents=True, exist_ok=True)
    path = WRITERS[job.writer](pairs, grids, folder / f"{job.scenario}-comparison.png", job.figure)
    log(f"  wrote {path}")
    results = [res for _, res in pairs]
    hybrid = [res for sc, res in pairs if _is_hybrid(sc)]
    hybrid_grids = [g for sc in scenarios if _is_hybrid(sc) and (g := grids.get(sc.name))]
    entry: dict[str, Any] = {
        "figure": job.figure,
        "scenario": job.scenario,
        "what": job.what,
        "files": [str(path)],
        # the figure's claim: the hybrid controller arrives (from the grid too); a
        # baseline that stalls is what the figure shows, not a failure of the command
        "all_reached": all(r.all_reached for r in hybrid)
        and all(g.failure_fraction == 0.0 for g in hybrid_grids),
        "any_collision": any(r.any_collision for r in results)
        or any(g.result.any_collision for g in grids.values()),
        "baselines_all_reached": all(res.all_reached for sc, res in pairs if not _is_hybrid(sc)),
        "runs": _runs(results[0]),
        "compared": [
            {
                "scenario": sc.name,
                "controller": sc.controller_type,
                "all_reached": res.all_reached,
                "any_collision": res.any_collision,
                "runs": _runs(res),
            }
            for sc, res in pairs
        ],
    }
    if grids:
        entry["grid"] = {
            name: {
                "controller": g.controller,
                "starts": len(g.starts),
                "counts": g.counts,
                "failure_fraction": g.failure_fraction,
            }
            for name, g in grids.items()
        }
    return entry
