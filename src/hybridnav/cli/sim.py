"""``hybridnav sim SCENARIO``: a scenario in the physics simulation."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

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
from hybridnav.cli.run import _mcap_target
from hybridnav.errors import HybridnavError, ParameterError


def _cmd_sim(args: argparse.Namespace) -> int:
    from hybridnav.sim import require_mujoco

    require_mujoco()  # refuse before loading anything when the sim extra is missing
    from hybridnav.sim.runner import check_runnable, physics_config, run_physics_scenario

    scenario = _load(args.scenario)
    check_runnable(scenario, args.scenario)
    mcap_path = _mcap_target(args.mcap, scenario) if args.mcap is not None else None
    if args.video and args.out is None:
        raise HybridnavError("--video: needs --out DIR to write the video into")
    if args.video:
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:  # refuse before the run, not after it
            raise HybridnavError(
                "--video: needs imageio-ffmpeg (pip install 'hybridnav[anim]')"
            ) from None
    out_dir = Path(args.out) if args.out is not None else None
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
    try:
        config = physics_config(scenario, timestep=args.timestep)
    except ValueError as e:
        raise HybridnavError(f"--timestep: {e}") from None
    show_bar = not args.quiet and not (args.json and not sys.stderr.isatty())
    progress = _Progress(show_bar, scenario.name)
    try:
        try:
            result = run_physics_scenario(scenario, config, progress=progress)
        finally:
            progress.close()
    except ParameterError as e:
        raise _as_scenario_error(e, args.scenario) from None
    result_json = result.to_json_dict()
    try:
        if args.json:
            _dump_json(result_json, sys.stdout)
        else:
            print(_sim_summary(result_json), flush=True)
    except BrokenPipeError:
        _silence_stdout()
    if out_dir is not None:
        from hybridnav.viz.sim_snapshots import write_physics_figures

        log = sys.stderr if args.json else sys.stdout
        for p in write_physics_figures(scenario, result, out_dir, video=args.video):
            print(f"wrote {p}", file=log)
    if mcap_path is not None:
        from hybridnav.log.from_run import write_physics_mcap

        write_physics_mcap(mcap_path, scenario, result)
        print(f"wrote {mcap_path}", file=sys.stderr if args.json else sys.stdout, flush=True)
    return EXIT_OK if result.all_ok else EXIT_FAILED_RUN


def _sim_summary(result_json: Mapping[str, Any]) -> str:
    """The table of ``hybridnav sim``: one row per start, then one line for all."""
    runs = list(result_json.get("runs", []))
    reached = sum(1 for r in runs if r.get("reached"))
    tail = (
        f"{result_json.get('scenario')} (physics): {reached}/{len(runs)} reached the target, "
        f"{result_json.get('contacts')} contacts, "
        f"min clearance {_fmt(result_json.get('min_clearance'), 4)} m"
    )
    return _runs_table(runs, "contacts", "path [m]") + "\n" + tail


def add_parser(sub: Any, scen_help: str) -> None:
    """Add the subcommand to ``sub``."""
    p_sim = sub.add_parser(
        "sim",
        help="run a scenario in the physics simulation (MuJoCo, the 'sim' extra)",
        description="Run every start of a 2D scenario (robot.model: unicycle, sensing.type: "
        "lidar) in the MuJoCo physics simulation with a Turtlebot3-Burger-like robot, the "
        "controller in the loop at the LiDAR rate (simulation.control_rate, default 5 Hz), "
        "and report the contacts the physics engine saw.  Exit status 1: some run did not "
        "reach the target or touched an obstacle.",
    )
    p_sim.add_argument("scenario", metavar="FILE", help=scen_help)
    p_sim.add_argument(
        "--out", metavar="DIR", help="write the trajectory figure and the snapshots (PNG) into DIR"
    )
    p_sim.add_argument(
        "--video", action="store_true", help="with --out: also write an MP4 of each run"
    )
    p_sim.add_argument(
        "--timestep", type=float, default=0.005, metavar="S", help="physics step (default 0.005)"
    )
    p_sim.add_argument(
        "--mcap",
        metavar="FILE",
        help="also write the runs to FILE as an MCAP log (the 'log' extra): the LaserScans "
        "the controller read, Odometry, TF, Twist and the controller's state, ROS 2 CDR, "
        "for Foxglove or rosbags",
    )
    p_sim.add_argument("--json", action="store_true", help="print one JSON object")
    p_sim.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p_sim.set_defaults(func=_cmd_sim)
