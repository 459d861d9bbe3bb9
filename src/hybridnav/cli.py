"""The ``hybridnav`` command line: ``run``, ``check``, ``list``, ``reproduce``, ``campaign``,
``sim``.

Exit statuses (INTERFACE.md): 0 every run reached the target without collision; 1 the
scenario ran and some run did not; 2 the input or the call was invalid, with a one-line
message ``hybridnav: error: <file>: <key>: <rule>`` on standard error and no traceback.
Only invalid input (:class:`~hybridnav.errors.HybridnavError`, unreadable files) is
turned into status 2; any other exception is a bug and propagates.

With ``--json`` standard output holds exactly one JSON object; progress bars, logs and
the list of written files go to standard error.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from hybridnav import __version__
from hybridnav.errors import HybridnavError, ParameterError, ScenarioError

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario

__all__ = ["main"]

PROG = "hybridnav"
EXIT_OK = 0
EXIT_FAILED_RUN = 1
EXIT_INVALID = 2

_log = logging.getLogger("hybridnav.cli")


# --------------------------------------------------------------------------------------
# Output helpers.
# --------------------------------------------------------------------------------------


def _jsonable(obj: Any) -> Any:
    """Plain JSON values: numpy scalars and arrays, tuples, paths; NaN and ±inf -> null.

    JSON has no NaN or Infinity (``json.loads`` of other tools refuses them), so a
    non-finite number — e.g. the clearance of a world without obstacles — becomes null.
    """
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, bool) or obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    tolist = getattr(obj, "tolist", None)
    if callable(tolist):  # numpy scalar or array
        return _jsonable(tolist())
    return str(obj)


def _dump_json(obj: Any, out: IO[str]) -> None:
    out.write(json.dumps(_jsonable(obj), indent=2, allow_nan=False, ensure_ascii=False))
    out.write("\n")


def _silence_stdout() -> None:
    """After a broken pipe (``hybridnav ... | head``): send the rest to /dev/null.

    Python's recommended handling: without it the interpreter reports the pipe again
    when it flushes standard output at exit.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout has no file descriptor (e.g. captured)
        pass


def _fmt(v: Any, digits: int = 4) -> str:
    """A number for a table: compact, '-' for missing, 'inf' for infinities."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "-"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.{digits}g}"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_fmt(x, digits) for x in v) + ")"
    return str(v)


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], right: Sequence[bool]) -> str:
    """A plain-text table with aligned columns."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(
            c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right, strict=True)
        ).rstrip()

    out = [line(headers), line(["-" * w for w in widths])]
    out.extend(line(r) for r in rows)
    return "\n".join(out)


# --------------------------------------------------------------------------------------
# Progress.
# --------------------------------------------------------------------------------------


class _Progress:
    """A tqdm bar on standard error fed by the runner's ``progress(done, total)`` calls.

    ``delay=1.0``: runs shorter than a second show no bar at all.
    """

    def __init__(self, enabled: bool, desc: str) -> None:
        self._bar: Any = None
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(
                total=None,
                desc=desc,
                delay=1.0,
                file=sys.stderr,
                leave=False,
                dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total_fmt} runs "
                "[{elapsed}<{remaining}]",
            )

    def __call__(self, done: float, total: float) -> None:
        bar = self._bar
        if bar is None:
            return
        if bar.total != total:
            bar.total = total
        step = done - bar.n
        if step >= 0:
            bar.update(step)
        else:  # the runner restarted its count: follow it
            bar.n = done
            bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


# --------------------------------------------------------------------------------------
# Commands.
# --------------------------------------------------------------------------------------


def _load(arg: str) -> Scenario:
    from hybridnav.scenario import load_scenario

    return load_scenario(arg)


def _runs_table(runs: Sequence[Mapping[str, Any]], count: str, path_header: str) -> str:
    """One row per start: start, status, time, ``count`` (a key of each run), min
    clearance and path length."""
    headers = ["#", "start", "status", "time [s]", count, "min clearance [m]", path_header]
    rows = [
        [
            str(i),
            _fmt(r.get("start"), 4),
            str(r.get("status")),
            _fmt(r.get("time"), 5),
            _fmt(r.get(count)),
            _fmt(r.get("min_clearance"), 4),
            _fmt(r.get("path_length"), 5),
        ]
        for i, r in enumerate(runs)
    ]
    return _table(headers, rows, [True, False, False, True, True, True, True])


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
    try:
        if args.json:
            _dump_json(result_json, sys.stdout)
        else:
            print(_summary(result_json), flush=True)
    except BrokenPipeError:  # the reader went away; the figures and the status still count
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
    return status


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


def _write_figures(scenario: Scenario, result: Any, out_dir: Path, log: IO[str]) -> None:
    from hybridnav.viz import write_run_figures

    written = write_run_figures(scenario, result, out_dir)
    for p in written:
        print(f"wrote {p}", file=log)


def _as_scenario_error(e: ParameterError, label: str) -> ScenarioError:
    from hybridnav.scenario import parameter_error_to_scenario_error

    return parameter_error_to_scenario_error(e, label)


def _check_report(scenario: Scenario) -> dict[str, Any]:
    """What the scenario's controller derives from it (r̄, r̄s, ranges, values)."""
    from hybridnav.assembly import controller_overrides
    from hybridnav.control.registry import family

    fam = family(scenario.controller_type)
    return fam.check_report(
        scenario.world,
        scenario.radius,
        scenario.safety_margin,
        controller_overrides(scenario),
        scenario.starts_centered,
    )


def _scenario_summary(scenario: Scenario) -> dict[str, Any]:
    return {
        "scenario": scenario.name,
        "description": scenario.description,
        "file": str(scenario.source) if scenario.source is not None else None,
        "dimension": scenario.dimension,
        "target": list(scenario.target),
        "robot": {
            "radius": scenario.radius,
            "model": scenario.model,
            "max_speed": scenario.max_speed,
            "starts": [list(s) for s in scenario.starts],
        },
        "obstacles": len(scenario.world.obstacles),
        "bounded_workspace": scenario.world.workspace is not None,
        "controller": {
            "type": scenario.controller_type,
            "safety_margin": scenario.safety_margin,
            **dict(scenario.controller_params),
        },
        "sensing": {"type": scenario.sensing.type},
        "simulation": {
            "t_max": scenario.simulation.t_max,
            "dt": scenario.simulation.dt,
            "control_rate": scenario.simulation.control_rate,
            "goal_tolerance": scenario.simulation.goal_tolerance,
        },
    }


def _print_report(summary: Mapping[str, Any], report: Mapping[str, Any], out: IO[str]) -> None:
    print(f"{summary['scenario']}: valid", file=out)
    if summary.get("description"):
        print(f"  {summary['description']}", file=out)
    robot = summary["robot"]
    print(
        f"  dimension {summary['dimension']}, target {_fmt(summary['target'])}, "
        f"{summary['obstacles']} obstacles, "
        f"{'bounded' if summary['bounded_workspace'] else 'unbounded'} workspace",
        file=out,
    )
    print(
        f"  robot radius {_fmt(robot['radius'])}, model {robot['model']}, "
        f"{len(robot['starts'])} start{'s' if len(robot['starts']) != 1 else ''}",
        file=out,
    )
    print(f"  controller {summary['controller']['type']}", file=out)
    print("derived:", file=out)
    _print_mapping(report, out, indent=2)


def _print_mapping(m: Mapping[str, Any], out: IO[str], indent: int) -> None:
    pad = " " * indent
    for k, v in m.items():
        if isinstance(v, Mapping):
            print(f"{pad}{k}:", file=out)
            _print_mapping(v, out, indent + 2)
        elif (
            isinstance(v, (list, tuple))
            and len(v) == 2
            and k in ("safety_margin", "gamma", "gamma_s", "gamma_a", "kappa")
            and indent > 2
        ):
            print(f"{pad}{k}: ({_fmt(v[0])}, {_fmt(v[1])})", file=out)
        elif isinstance(v, (list, tuple)) and v and isinstance(v[0], (list, tuple)):
            print(f"{pad}{k}:", file=out)
            for i, item in enumerate(v):
                print(f"{pad}  [{i}] {_fmt(item)}", file=out)
        else:
            print(f"{pad}{k}: {_fmt(v)}", file=out)


def _cmd_check(args: argparse.Namespace) -> int:
    scenario = _load(args.scenario)
    label = args.scenario
    try:
        report = _check_report(scenario)
    except ParameterError as e:
        raise _as_scenario_error(e, label) from None
    summary = _scenario_summary(scenario)
    if args.json:
        _dump_json({**summary, "valid": True, "derived": report}, sys.stdout)
    else:
        _print_report(summary, report, sys.stdout)
    return EXIT_OK


def _cmd_list(args: argparse.Namespace) -> int:
    from hybridnav.scenario import list_scenarios

    items = list_scenarios()
    if args.json:
        _dump_json([{"name": n, "description": d} for n, d in items], sys.stdout)
        return EXIT_OK
    width = max((len(n) for n, _ in items), default=0)
    for name, desc in items:
        print(f"{name.ljust(width)}  {desc}".rstrip())
    return EXIT_OK


def _info(name: str | None) -> dict[str, Any]:
    """What ``hybridnav info [CONTROLLER]`` says, from the families' declarations."""
    from hybridnav.control.keys import info_row
    from hybridnav.control.registry import family, family_names

    if name is None:
        return {
            "controllers": [
                {
                    "type": n,
                    "dimension": family(n).dimension,
                    "unicycle": family(n).unicycle,
                    "summary": family(n).summary,
                }
                for n in sorted(family_names())
            ]
        }
    if name not in family_names():
        import difflib

        near = difflib.get_close_matches(name, sorted(family_names()), n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise HybridnavError(
            f"unknown controller type {name!r}{hint} (known: {', '.join(sorted(family_names()))})"
        )
    fam = family(name)
    return {
        "type": name,
        "dimension": fam.dimension,
        "unicycle": fam.unicycle,
        "summary": fam.summary,
        "keys": [info_row(k) for k in fam.keys],
    }


def _cmd_info(args: argparse.Namespace) -> int:
    info = _info(args.controller)
    if args.json:
        _dump_json(info, sys.stdout)
        return EXIT_OK
    if args.controller is None:
        rows = [
            [c["type"], f"{c['dimension']}D", "yes" if c["unicycle"] else "", c["summary"]]
            for c in info["controllers"]
        ]
        print(_table(["type", "dim", "unicycle", "what"], rows, [False, False, False, False]))
        print("\n`hybridnav info TYPE` lists a type's keys.")
        return EXIT_OK
    print(f"{info['type']} ({info['dimension']}D): {info['summary']}")
    for k in info["keys"]:
        head = f"{k['key']} ({k['type']}{', ' + k['unit'] if k['unit'] else ''})"
        what = " — ".join(x for x in (k["thesis"], k["meaning"]) if x)
        print(f"\n{head}: {what}" if what else f"\n{head}")
        print(f"    default: {k['default']}")
        print(f"    rule:    {k['rule']}")
    return EXIT_OK


def _cmd_schema(args: argparse.Namespace) -> int:
    from hybridnav.schema import scenario_schema

    _dump_json(scenario_schema(), sys.stdout)
    return EXIT_OK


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


def _cmd_campaign(args: argparse.Namespace) -> int:
    from hybridnav.campaign.command import campaign_command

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


# --------------------------------------------------------------------------------------
# Parser and entry point.
# --------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``hybridnav`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Hybrid feedback robot navigation (the controllers of the thesis "
        "'Hybrid feedback for autonomous navigation').",
        epilog="Exit status: 0 every run reached the target without collision; 1 it ran "
        "and some run did not; 2 the input or the call was invalid.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="log more (on standard error)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    scen_help = "a scenario file (YAML) or the name of a shipped scenario (see: hybridnav list)"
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
    p_run.set_defaults(func=_cmd_run)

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

    p_check = sub.add_parser(
        "check",
        help="validate a scenario and print what it derives, without running it",
        description="Validate a scenario and print what its controller derives from it "
        "(r̄, r̄s, the admissible parameter ranges, the chosen values), without running it.",
    )
    p_check.add_argument("scenario", metavar="SCENARIO", help=scen_help)
    p_check.add_argument("--json", action="store_true", help="print one JSON object")
    p_check.set_defaults(func=_cmd_check)

    p_list = sub.add_parser(
        "list",
        help="list the shipped scenarios",
        description="List the scenarios shipped with hybridnav, with their descriptions.",
    )
    p_list.add_argument("--json", action="store_true", help="print one JSON array")
    p_list.set_defaults(func=_cmd_list)

    p_info = sub.add_parser(
        "info",
        help="the controller types, or one type's keys",
        description="List the controller types (built in and plugged in); with a type, "
        "each of its keys with its thesis symbol, default rule and range.",
    )
    p_info.add_argument("controller", metavar="CONTROLLER", nargs="?", help="a controller type")
    p_info.add_argument("--json", action="store_true", help="print one JSON object")
    p_info.set_defaults(func=_cmd_info)

    p_schema = sub.add_parser(
        "schema",
        help="print the JSON Schema of the scenario file",
        description="Print the JSON Schema (draft 2020-12) of the scenario file, generated "
        "from the loader's own models: editors can validate and complete scenario files "
        "with it. The rules between keys (dimensions, admissible ranges derived from the "
        "world) are checked by `hybridnav check`.",
    )
    p_schema.set_defaults(func=_cmd_schema)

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
    p_camp.add_argument("--json", action="store_true", help="print the summary as JSON")
    p_camp.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no log")
    p_camp.set_defaults(func=_cmd_campaign)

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
    return parser


def _error(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return EXIT_INVALID


def main(argv: list[str] | None = None) -> int:
    """Run ``hybridnav`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a usage error (argparse printed it)
        code = e.code
        return code if isinstance(code, int) else (EXIT_OK if code is None else EXIT_INVALID)
    if args.verbose:
        logging.basicConfig(
            level=logging.DEBUG if args.verbose > 1 else logging.INFO,
            stream=sys.stderr,
            format="%(name)s: %(message)s",
        )
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return EXIT_INVALID
    try:
        return func(args)
    except BrokenPipeError:  # check/list output cut short by the reader (| head)
        _silence_stdout()
        return EXIT_OK
    except HybridnavError as e:
        return _error(str(e))
    except OSError as e:  # e.g. --out into a place that cannot be written
        where = f"{e.filename}: " if e.filename else ""
        return _error(f"{where}{e.strerror or e}")
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
