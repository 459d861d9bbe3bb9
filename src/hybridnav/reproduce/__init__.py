"""Regenerate the figures of a thesis chapter from the shipped scenarios.

``hybridnav reproduce chapter3 --out DIR`` (or ``chapter4``, ``chapter5``) runs every
scenario of the chapter and writes its figures under ``DIR/<scenario>/``, plus
``DIR/index.json`` that says which thesis figure each file stands for and how every run
ended.  A 3D scenario (chapter 5) writes its 3D figures and, with plotly, an interactive
HTML view; it has no animation.  Chapter 4 adds figures that are not runs (the
reshaping of Fig. 4.5, the virtual ring of Fig. 4.7, a potential field in a U-shaped
trap), see :mod:`hybridnav.reproduce.chapter4`.  ``comparison`` draws the thesis's
comparisons with the baselines (Figs. 1.1, 1.3, 1.5, 3.10, 3.11), see
:mod:`hybridnav.reproduce.comparison`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from hybridnav.assembly import smoothing_beams
from hybridnav.reproduce.jobs import CHAPTERS, FigureJob
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import Scenario, load_scenario

__all__ = ["CHAPTERS", "FigureJob", "reproduce"]


def _sensor_of(scenario: Scenario, result: ScenarioResult) -> tuple[Any, Any] | None:
    """The LiDAR and the scan perception of a LiDAR scenario (for snapshots and frames)."""
    if scenario.sensing.type != "lidar" or not result.runs:
        return None
    from hybridnav.assembly import lidar_2d
    from hybridnav.perception.scan2d import ScanPerception

    sens = scenario.sensing
    p = result.runs[0].params
    # the snapshots draw chapter 3's scan processing (the closest point of the scan)
    return lidar_2d(sens), ScanPerception(
        p.r, p.rs, p.gamma, smoothing_beams=smoothing_beams(sens.smoothing_beams, sens.noise_std),
        noise_std=sens.noise_std,
    )


def reproduce(
    chapter: str,
    out_dir: Path,
    *,
    animate: bool = False,
    only: Sequence[str] | None = None,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run a chapter's scenarios and write their figures; returns the index written.

    ``only`` restricts to the jobs whose scenario names are listed; ``animate`` also
    writes an MP4 (or a GIF when imageio-ffmpeg is missing) of every scenario.
    """
    from hybridnav.viz import write_run_figures
    from hybridnav.viz.animation import animate_run
    from hybridnav.viz.snapshot import write_snapshots
    from hybridnav.viz.trajectory3d import norm_rise

    jobs = CHAPTERS[chapter]
    if only:
        jobs = tuple(j for j in jobs if j.scenario in set(only))
    out_dir.mkdir(parents=True, exist_ok=True)
    index: dict[str, Any] = {"chapter": chapter, "figures": []}
    for i, job in enumerate(jobs, 1):
        tag = f"[{i}/{len(jobs)}]"
        began = time.perf_counter()
        if job.writer is not None:
            from hybridnav.reproduce.comparison import comparison_job

            log(f"{tag} Fig. {job.figure}: {job.scenario} and {len(job.compare)} compared")
            index["figures"].append(comparison_job(job, out_dir / job.scenario, log))
            log(_job_done(tag, job, index["figures"][-1], time.perf_counter() - began))
            continue
        scenario = load_scenario(job.scenario)
        n = len(scenario.starts)
        log(f"{tag} Fig. {job.figure}: running {job.scenario} ({n} start{'s' * (n != 1)})")
        result = run_scenario(scenario)
        folder = out_dir / job.scenario
        files = [str(p) for p in write_run_figures(scenario, result, folder)]
        sensor = _sensor_of(scenario, result)
        if job.snapshots and sensor is not None:
            lidar, perception = sensor
            files += [
                str(p) for p in write_snapshots(scenario, result.runs[0], lidar, perception, folder)
            ]
        if animate and scenario.dimension != 2:
            log(f"  no animation for {job.scenario}: animations draw 2D worlds only")
        elif animate:
            suffix = ".mp4" if _has_ffmpeg() else ".gif"
            lidar, perception = sensor if sensor is not None else (None, None)
            path = animate_run(
                scenario,
                result,
                folder / f"{scenario.name}{suffix}",
                lidar=lidar,
                perception=perception,
            )
            files.append(str(path))
        extra_info: dict[str, Any] = {}
        if job.extras:
            from hybridnav.reproduce.chapter4 import EXTRA_FIGURES

            for kind in job.extras:
                paths, info = EXTRA_FIGURES[kind](scenario, result, folder)
                files += [str(p) for p in paths]
                extra_info[kind] = info
        for f in files:
            log(f"  wrote {f}")
        index["figures"].append(
            {
                "figure": job.figure,
                "scenario": job.scenario,
                "what": job.what,
                "files": files,
                "all_reached": result.all_reached,
                "any_collision": result.any_collision,
                "runs": [
                    {
                        "start": list(r.start),
                        "status": r.status,
                        "jumps": r.jumps,
                        "min_clearance": r.min_clearance,
                    }
                    for r in result.runs
                ],
            }
        )
        if extra_info:
            index["figures"][-1]["extras"] = extra_info
        if scenario.dimension == 3:
            # how far ‖x‖ ever climbs above its earlier minimum (0: never increases)
            index["figures"][-1]["norm_rise"] = max(norm_rise(r) for r in result.runs)
        log(_job_done(tag, job, index["figures"][-1], time.perf_counter() - began))
    (out_dir / "index.json").write_text(json.dumps(index, indent=2) + "\n", encoding="utf-8")
    return index


def _job_done(tag: str, job: FigureJob, entry: dict[str, Any], seconds: float) -> str:
    """The progress line closing one job: its time, files and runs."""
    runs = entry.get("runs", [])
    reached = sum(1 for r in runs if r.get("status") == "reached")
    files = len(entry.get("files", []))
    return (
        f"{tag} Fig. {job.figure}: done in {seconds:.1f} s, {files} file{'s' * (files != 1)}, "
        f"{reached}/{len(runs)} run{'s' * (len(runs) != 1)} reached the target"
    )


def _has_ffmpeg() -> bool:
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True
