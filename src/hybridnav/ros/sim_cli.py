"""``hybridnav-ros-sim SCENARIO``: the kinematic simulator node as a command.

The world of a scenario (a file or a shipped name, as ``hybridnav run`` takes them), its
LiDAR and a kinematic unicycle (:class:`~hybridnav.ros.kinematic_sim.KinematicUnicycle`:
exact arcs of (4.43)) at one of its starts, published on ROS 2 as a robot would be:
``scan`` (sensor_msgs/LaserScan), ``odom`` (nav_msgs/Odometry) and ``/clock``, with the
commands of ``cmd_vel`` (geometry_msgs/Twist) applied.  Start ``hybridnav-ros-node``
beside it and the robot drives (docs/ros2.md).

Odometry is in the scenario's own frame, so the node's goal is the scenario's target
(``goal_x``/``goal_y``, the origin unless the file sets ``target``).  Stamps are the
wall-clock time at start plus the simulated time: at ``--speed 1`` they read as "now" to
a node on the system clock, and ``/clock`` carries the same time for a node with
``use_sim_time:=true`` (which any other ``--speed`` needs).  ``--node-params FILE``
writes a parameters file for the node with the scenario's controller values, keyed
``/**:`` so that it applies in any namespace.

This module imports no rclpy until the run starts: arguments and the scenario are
checked first, and a missing ``ros`` extra is one line naming it.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybridnav.errors import HybridnavError, ParameterError

__all__ = ["PROG", "SimSetup", "build_parser", "main", "node_parameter_values", "setup"]

PROG = "hybridnav-ros-sim"
DEFAULT_LIDAR_RANGE = 3.5
"""The LiDAR range (m) for a scenario with ``sensing: map`` (the Turtlebot3's LDS-01)."""


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return v


def _index(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be ≥ 0, got {v}")
    return v


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "A kinematic unicycle with a simulated LiDAR in a scenario's world, on ROS 2: "
            "publishes scan, odom and /clock, applies cmd_vel. Start hybridnav-ros-node "
            "beside it to see the robot drive (docs/ros2.md)."
        ),
        epilog=(
            "ROS arguments follow --ros-args, e.g. --ros-args -r __ns:=/robot1. Keep "
            "discovery on this machine with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. "
            "Exit status: 0 reached (or stopped by Ctrl-C), 1 --duration elapsed "
            "without arriving, 2 bad arguments or scenario."
        ),
    )
    p.add_argument("scenario", help="a scenario file, or a shipped name (hybridnav list)")
    p.add_argument("--start", type=_index, default=0,
                   help="which of the scenario's starts (0-based; default 0)")
    p.add_argument("--speed", type=_positive, default=1.0,
                   help="simulated seconds per wall second (default 1; other values "
                        "need use_sim_time:=true on the node)")
    p.add_argument("--duration", type=_positive, default=None,
                   help="simulated seconds to run (default: the scenario's t_max)")
    p.add_argument("--exit-at-goal", action="store_true",
                   help="exit once the robot is within the goal tolerance of the target")
    p.add_argument("--scan-rate", type=_positive, default=None,
                   help="LiDAR rate in Hz (default: the scenario's control_rate, else 5)")
    p.add_argument("--node-params", metavar="FILE", default=None,
                   help="write a parameters file for hybridnav-ros-node with the "
                        "scenario's values (keyed /**:) before starting")
    p.add_argument("--wait", type=float, default=60.0, metavar="SECONDS",
                   help="wait up to this long (wall time) for a publisher on cmd_vel "
                        "before the simulated clock starts (default 60; 0: start at once)")
    p.add_argument("--quiet", action="store_true", help="no status line every second")
    return p


def _split_ros_args(argv: Sequence[str]) -> tuple[list[str], list[str]]:
    """(own arguments, ROS arguments from ``--ros-args`` on)."""
    args = list(argv)
    if "--ros-args" in args:
        i = args.index("--ros-args")
        return args[:i], args[i:]
    return args, []


@dataclass(frozen=True)
class SimSetup:
    """What the simulator runs: the robot (in the target frame), the offset of the
    odometry frame (the target), the rates and the node parameters of the scenario."""

    robot: Any
    offset: tuple[float, float]
    scan_rate: float
    goal_tolerance: float
    duration: float
    node_params: dict[str, Any]
    name: str


def node_parameter_values(scenario: Any, index: int, scan_rate: float) -> dict[str, Any]:
    """hybridnav-ros-node's parameters for this scenario's start: the goal, the robot,
    the unicycle, the rate, and — for a ``hybrid_nonconvex_2d`` scenario — the
    controller's values as the loader derived them; checked by the node's own rules."""
    from hybridnav.assembly import smoothing_beams, start_params
    from hybridnav.ros.parameters import CONTROLLER_TYPE, NavigatorSettings, node_parameters

    names = {p.name for p in node_parameters()}
    values: dict[str, Any] = {
        "goal_x": float(scenario.target[0]),
        "goal_y": float(scenario.target[1]),
        "r": float(scenario.radius),
        "control_rate": float(scan_rate),
        "smoothing_beams": smoothing_beams(
            scenario.sensing.smoothing_beams, scenario.sensing.noise_std
        ),
        "goal_tolerance": float(scenario.simulation.goal_tolerance),
    }
    if scenario.controller_type == CONTROLLER_TYPE:
        params = start_params(scenario, index)
        for name in ("rs", "alpha", "gamma", "gamma_s", "epsilon", "delta", "kappa_s",
                     "kappa_r", "direction"):
            values[name] = getattr(params, name)
    if scenario.unicycle is not None:
        u = scenario.unicycle
        for name in ("max_speed", "max_turn_rate", "kappa_nu", "kappa_omega", "n"):
            values[name] = getattr(u, name)
    values = {k: v for k, v in values.items() if k in names}
    try:
        NavigatorSettings.from_mapping(values)
    except ParameterError as e:
        raise HybridnavError(
            f"--node-params: the scenario's values are not admissible for the node: {e}"
        ) from None
    return values


def params_file_text(values: dict[str, Any]) -> str:
    """A ROS 2 parameters file for the node, keyed ``/**:`` (every node name in every
    namespace: a file keyed ``hybridnav:`` is silently ignored by a namespaced node)."""
    import yaml

    return "# hybridnav-ros-node --ros-args --params-file THIS_FILE\n" + yaml.safe_dump(
        {"/**": {"ros__parameters": values}}, sort_keys=False
    )


def setup(args: argparse.Namespace) -> SimSetup:
    """The run of ``args`` (HybridnavError with the reason for a scenario it cannot
    simulate)."""
    from hybridnav.assembly import lidar_2d
    from hybridnav.ros.kinematic_sim import KinematicUnicycle
    from hybridnav.scenario import load_scenario
    from hybridnav.sensors.lidar2d import Lidar2D

    scenario = load_scenario(args.scenario)
    if scenario.dimension != 2:
        raise HybridnavError(
            f"{args.scenario}: a {scenario.dimension}D scenario; the simulator is a planar "
            "unicycle (2D scenarios only)"
        )
    if args.start >= len(scenario.starts):
        raise HybridnavError(
            f"--start {args.start}: {scenario.name} has {len(scenario.starts)} start(s), "
            f"0 to {len(scenario.starts) - 1}"
        )
    sensing = scenario.sensing
    if sensing.type == "lidar":
        lidar = lidar_2d(sensing)
    else:
        lidar = Lidar2D(range=DEFAULT_LIDAR_RANGE, resolution_deg=1.0)
    rate = args.scan_rate
    if rate is None:
        rate = scenario.simulation.control_rate or 5.0
    u = scenario.unicycle
    start = scenario.starts[args.start]
    tx, ty = float(scenario.target[0]), float(scenario.target[1])
    robot = KinematicUnicycle(
        scenario.world,
        lidar,
        radius=scenario.radius,
        x=float(start[0]) - tx,
        y=float(start[1]) - ty,
        theta=scenario.heading,
        max_speed=u.max_speed if u is not None else 0.15,
        max_turn_rate=u.max_turn_rate if u is not None else 2.84,
        seed=sensing.seed + args.start,
    )
    if robot.clearance <= 0.0:
        raise HybridnavError(f"start {args.start} of {scenario.name} touches an obstacle")
    robot.scan()  # compiles the ray caster now (a cold cache), not at the first step
    return SimSetup(
        robot=robot,
        offset=(tx, ty),
        scan_rate=float(rate),
        goal_tolerance=scenario.simulation.goal_tolerance,
        duration=args.duration if args.duration is not None else scenario.simulation.t_max,
        node_params=node_parameter_values(scenario, args.start, float(rate))
        if args.node_params is not None else {},
        name=scenario.name,
    )


def _status_line(run: Any) -> str:
    x, y, th = run.poses[-1][1:] if run.poses else (math.nan, math.nan, math.nan)
    mode = run.modes[-1] if run.modes else "-"
    state = run.last_state.get("status", "no command yet")
    reason = run.last_state.get("reason")
    return (
        f"t {run.time:6.1f} s  x {x:+.2f} y {y:+.2f} θ {math.degrees(th):+4.0f}°  "
        f"distance {run.final_distance:.2f} m  clearance {run.min_clearance:.3f} m  "
        f"mode {mode}  node: {state}{f' ({reason})' if reason else ''}  "
        f"commands {run.commands}"
        + ("  REACHED" if run.reached else "")
    )


def summary(run: Any) -> dict[str, Any]:
    """The run's outcome as the closing JSON line (the simulator's own measures)."""
    return {
        "reached": run.reached,
        "time": round(run.time, 3),
        "final_distance": round(run.final_distance, 4),
        "min_clearance": round(run.min_clearance, 4),
        "path_length": round(run.path_length, 4),
        "scans": run.scans,
        "commands": run.commands,
        "modes": run.modes,
        "wall_s": round(run.wall_s, 2),
    }


def main(argv: Sequence[str] | None = None) -> int:
    """The ``hybridnav-ros-sim`` command (module docstring)."""
    own, ros_args = _split_ros_args(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(own)  # exits 2 with usage on a bad argument
    if not (math.isfinite(args.wait) and args.wait >= 0.0):
        parser.error(f"argument --wait: must be a finite number ≥ 0, got {args.wait:g}")
    try:
        s = setup(args)
    except (HybridnavError, ValueError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    if args.node_params is not None:
        path = Path(args.node_params)
        try:
            path.write_text(params_file_text(s.node_params), encoding="utf-8")
        except OSError as e:
            print(f"{PROG}: error: --node-params: {e}", file=sys.stderr)
            return 2
        print(f"wrote {path}: hybridnav-ros-node --ros-args --params-file {path}",
              file=sys.stderr, flush=True)
    try:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        from hybridnav.ros.sim_node import SimulatorNode
    except ImportError as e:
        from hybridnav.ros._extra import INSTALL_HINT

        print(f"{PROG}: error: the simulator node needs the 'ros' extra: {INSTALL_HINT} ({e})",
              file=sys.stderr)
        return 2
    rclpy.init(args=[PROG, *ros_args], signal_handler_options=SignalHandlerOptions.NO)
    done = threading.Event()

    def on_signal(signum: int, frame: Any) -> None:
        done.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    # the node's ~/mode and ~/state, relative: in the simulator's namespace (-r __ns:=...)
    node = SimulatorNode(s.robot, offset=s.offset, scan_rate=s.scan_rate,
                         controller_ns="hybridnav")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    goal = s.offset
    node.get_logger().info(
        f"{s.name}: start ({s.robot.x + goal[0]:g}, {s.robot.y + goal[1]:g}), goal "
        f"({goal[0]:g}, {goal[1]:g}) in 'odom', LiDAR {s.robot.lidar.range:g} m at "
        f"{s.scan_rate:g} Hz, speed ×{args.speed:g}"
    )
    if args.wait > 0.0:
        node.get_logger().info(
            f"waiting up to {args.wait:g} s for a publisher on cmd_vel (hybridnav-ros-node)"
        )
        deadline = time.monotonic() + args.wait
        while (node.count_publishers(node.cmd_vel_topic) == 0 and not done.is_set()
               and time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.05)
        if node.count_publishers(node.cmd_vel_topic) == 0 and not done.is_set():
            node.get_logger().warning("no publisher on cmd_vel yet: starting the clock anyway")
    node.clock_offset = time.time()
    announced = [False]

    def on_status(run: Any) -> None:
        if run.reached and not announced[0]:
            announced[0] = True
            node.get_logger().info(f"reached the goal at t = {run.time:.1f} s")
        if not args.quiet:
            print(_status_line(run), file=sys.stderr, flush=True)

    try:
        run = node.run_real_time(
            executor, duration=s.duration, speed=args.speed,
            goal_tolerance=s.goal_tolerance, stop_when_reached=args.exit_at_goal,
            should_stop=done.is_set, on_status=on_status,
        )
    finally:
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
    print(json.dumps(summary(run)), flush=True)
    return 0 if run.reached or done.is_set() else 1
