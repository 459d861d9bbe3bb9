"""``hybridnav run SCENARIO``: every start of a scenario, the result, figures and logs."""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from hybridnav.errors import HybridnavError, ParameterError

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario
from hybridnav.cli._common import (
    EXIT_FAILED_RUN,
    EXIT_OK,
    _as_scenario_error,
    _dump_json,
    _fmt,
    _load,
    _Progress,
    _runs_table,
    _silence_stdout,
)


def _summary(result_json: Mapping[str, Any]) -> str:
    """The human summary of a run: one row per start, then one line for all."""
    runs = list(result_json.get("runs", []))
    reached = sum(1 for r in runs if r.get("reached"))
    collided = sum(1 for r in runs if r.get("collided"))
    tail = (
        f"{result_json.get('scenario')}: {reached}/{len(runs)} reached the target, "
        f"{collided} collision{'s' if collided != 1 else ''}, "
        f"min clearance {_fmt(result_json.get('min_clearance'), 4)} m"
    )
    return _runs_table(runs, "jumps", "path length [m]") + "\n" + tail


def _cmd_run(args: argparse.Namespace) -> int:
    from hybridnav.runner import run_scenario

    scenario = _load(args.scenario)
    label = args.scenario
    if args.animate and args.out is None:
        raise HybridnavError("--animate: needs --out DIR to write the animation into")
    out_dir = Path(args.out) if args.out is not None else None
    if out_dir is not None:  # fail before the runs, not after them
        out_dir.mkdir(parents=True, exist_ok=True)
    paths_dir = Path(args.save_paths) if args.save_paths is not None else None
    if paths_dir is not None:
        paths_dir.mkdir(parents=True, exist_ok=True)
    mcap_path = _mcap_target(args.mcap, scenario) if args.mcap is not None else None
    show_bar = not args.quiet and not (args.json and not sys.stderr.isatty())
    progress = _Progress(show_bar, scenario.name)
    try:
        try:
            result = run_scenario(scenario, progress=progress)
        finally:
            progress.close()
    except ParameterError as e:
        raise _as_scenario_error(e, label) from None
    status = EXIT_OK if result.all_ok else EXIT_FAILED_RUN
    result_json = result.to_json_dict()
    if paths_dir is not None:
        result_json["paths"] = _write_paths(scenario, result, paths_dir)
    try:
        if args.json:
            _dump_json(result_json, sys.stdout)
        else:
            print(_summary(result_json), flush=True)
    except BrokenPipeError:  # the reader went away; the figures and the status still count
        _silence_stdout()
    if paths_dir is not None:
        try:
            for p in result_json["paths"]:
                print(f"wrote {p}", file=sys.stderr if args.json else sys.stdout, flush=True)
        except BrokenPipeError:
            _silence_stdout()
    if out_dir is not None:
        log = sys.stderr if args.json else sys.stdout
        try:
            _write_figures(scenario, result, out_dir, log)
            if args.animate:
                _write_animation(scenario, result, out_dir, log)
        except BrokenPipeError:
            _silence_stdout()
    if mcap_path is not None:
        from hybridnav.log.from_run import write_scenario_mcap

        write_scenario_mcap(mcap_path, scenario, result)
        print(f"wrote {mcap_path}", file=sys.stderr if args.json else sys.stdout, flush=True)
    if out_dir is None and not args.json and not args.quiet:
        print(_NO_OUT_HINT.format(name=shlex.quote(args.scenario)), file=sys.stderr, flush=True)
    return status


_NO_OUT_HINT = (
    "hint: no figures were written; to get them: hybridnav run {name} --out DIR"
)
"""One line on standard error after a run without ``--out`` (not with --json or --quiet)."""


def _mcap_target(path: str, scenario: Scenario) -> Path:
    """``--mcap FILE``: checked before the runs (2D only, the ``log`` extra installed)."""
    if scenario.dimension != 2:
        raise HybridnavError(
            f"--mcap: MCAP logs are written for 2D scenarios, not {scenario.dimension}D"
        )
    from hybridnav.log.mcap_log import require_log_extra

    try:
        require_log_extra()
    except ImportError as e:
        raise HybridnavError(f"--mcap: {e}") from None
    target = Path(path)
    if not target.parent.is_dir():
        raise HybridnavError(
            f"--mcap: no directory {str(target.parent)!r} to write {target.name!r} into"
        )
    return target


def _write_animation(scenario: Scenario, result: Any, out_dir: Path, log: IO[str]) -> None:
    from hybridnav.reproduce import _has_ffmpeg, _sensor_of
    from hybridnav.viz.animation import animate_run

    if scenario.dimension != 2:
        print(f"--animate: no animation for a {scenario.dimension}D scenario yet", file=log)
        return
    sensor = _sensor_of(scenario, result)
    lidar, perception = sensor if sensor is not None else (None, None)
    suffix = ".mp4" if _has_ffmpeg() else ".gif"
    path = animate_run(
        scenario, result, out_dir / f"{scenario.name}{suffix}", lidar=lidar, perception=perception
    )
    print(f"wrote {path}", file=log)


def _write_paths(scenario: Scenario, result: Any, paths_dir: Path) -> list[str]:
    """``--save-paths DIR``: one CSV per run, user frame (:mod:`hybridnav.paths`); the
    files, for the JSON result's ``paths``."""
    from hybridnav.paths import write_paths

    return [str(p) for p in write_paths(result, paths_dir, scenario.target)]


def _write_figures(scenario: Scenario, result: Any, out_dir: Path, log: IO[str]) -> None:
    from hybridnav.viz import write_run_figures

    written = write_run_figures(scenario, result, out_dir)
    for p in written:
        print(f"wrote {p}", file=log)


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_run = sub.add_parser(
        "run",
        help="run every start of a scenario",
        description="Run every start of a scenario and summarise the runs.",
    )
    p_run.add_argument("scenario", metavar="SCENARIO", help=scen_help)
    p_run.add_argument("--out", metavar="DIR", help="write the figures (PNG) into DIR")
    p_run.add_argument(
        "--json",
        action="store_true",
        help="print exactly one JSON object on standard output (the INTERFACE.md result)",
    )
    p_run.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p_run.add_argument(
        "--animate",
        action="store_true",
        help="with --out: also write an animation of the runs (MP4 with imageio-ffmpeg, "
        "else GIF), with the LiDAR beams for a LiDAR scenario",
    )
    p_run.add_argument(
        "--mcap",
        metavar="FILE",
        help="also write the runs to FILE as an MCAP log (2D; the 'log' extra): LaserScan "
        "(synthesised from the world), Odometry, TF, Twist and the controller's state, "
        "ROS 2 CDR, for Foxglove or rosbags",
    )
    p_run.add_argument(
        "--save-paths",
        metavar="DIR",
        help="write each run's path to DIR/<scenario>-<i>.csv (columns t, j, x, y[, z], "
        "mode, plus theta for a unicycle; user frame; one row per step and per jump)",
    )
    p_run.set_defaults(func=_cmd_run)
