"""A small ROS 2 simulator node: a kinematic unicycle and the project's 2D LiDAR.

It publishes ``/clock`` (rosgraph_msgs/Clock: run the other nodes with
``use_sim_time:=true``), ``odom`` (nav_msgs/Odometry) and ``scan``
(sensor_msgs/LaserScan) and applies what arrives on ``cmd_vel``
(geometry_msgs/Twist).  :meth:`~SimulatorNode.run` is **lock step**: time advances by
``dt`` per step, and after each scan the simulator spins until the controller has
answered that scan (a command for its stamp, or a refusal, reported on ``~/state``; at
most ``wait_s`` of wall time), so a run is as fast as the controller answers and does
not depend on the machine's load.  An odometry message is published at each scan's
stamp (before it), so the controller can always pair the scan with a pose.

:meth:`SimulatorNode.run` drives one run and returns a :class:`SimRun`;
``scan_filter`` lets a test replace or drop scans (bad messages, a LiDAR that stops).
:meth:`SimulatorNode.run_real_time` is the free-running loop of the
``hybridnav-ros-sim`` command (:mod:`hybridnav.ros.sim_cli`): simulated time at a fixed
multiple of the wall clock, waiting for no one, as a robot does.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.executors import Executor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan as LaserScanMsg
from std_msgs.msg import Int8, String

from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.sensors.scan import LaserScan

__all__ = ["SimRun", "SimulatorNode", "laser_scan_msg"]


def _time_msg(t: float) -> Any:
    from builtin_interfaces.msg import Time

    ns = round(t * 1e9)
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def laser_scan_msg(t: float, frame_id: str, scan: LaserScan) -> LaserScanMsg:
    """A sensor_msgs/LaserScan of a hybridnav scan."""
    msg = LaserScanMsg()
    msg.header.stamp = _time_msg(t)
    msg.header.frame_id = frame_id
    msg.angle_min = scan.angle_min
    msg.angle_max = scan.angle_max
    msg.angle_increment = scan.angle_increment
    msg.range_min = scan.range_min
    msg.range_max = scan.range_max
    msg.ranges = [float(r) for r in scan.ranges]
    return msg


@dataclass(frozen=True)
class SimRun:
    """The outcome of :meth:`SimulatorNode.run`."""

    reached: bool
    time: float
    final_distance: float
    min_clearance: float
    path_length: float
    steps: int
    scans: int
    commands: int
    wall_s: float
    modes: list[int] = field(default_factory=list)
    """The distinct modes the node reported on ``~/mode``, in order of first appearance."""
    compute_s: list[float] = field(default_factory=list)
    """The node's compute time of each update (from ``~/state``)."""
    stop_reasons: list[str] = field(default_factory=list)
    """The distinct reasons of the node's zero commands, in order."""
    last_state: dict[str, Any] = field(default_factory=dict)
    poses: list[tuple[float, float, float, float]] = field(default_factory=list)
    """(t, x, y, θ) at each scan."""

    @property
    def collided(self) -> bool:
        return self.min_clearance < 0.0


class SimulatorNode(Node):
    """The simulator (module docstring).  ``offset`` is added to the robot's coordinates
    in the messages (the robot simulates in the target frame, odometry is in the user's);
    ``stamped_cmd_vel``: take geometry_msgs/TwistStamped on ``cmd_vel`` (as a Turtlebot3
    with ``enable_stamped_cmd_vel``)."""

    def __init__(
        self,
        robot: KinematicUnicycle,
        *,
        offset: tuple[float, float] = (0.0, 0.0),
        dt: float = 0.02,
        scan_rate: float = 5.0,
        odom_rate: float = 50.0,
        odom_frame: str = "odom",
        base_frame: str = "base_link",
        scan_frame: str = "base_scan",
        controller_ns: str = "/hybridnav",
        node_name: str = "hybridnav_sim",
        stamped_cmd_vel: bool = False,
        clock_offset: float = 0.0,
    ) -> None:
        super().__init__(node_name)
        if not math.isfinite(clock_offset):
            raise ValueError(f"clock_offset must be finite, got {clock_offset!r}")
        for name, v in (("dt", dt), ("scan_rate", scan_rate), ("odom_rate", odom_rate)):
            if not (v > 0.0 and math.isfinite(v)):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        self.robot = robot
        self.offset = (float(offset[0]), float(offset[1]))
        self.dt = float(dt)
        self.scan_every = max(1, round(1.0 / (scan_rate * dt)))
        self.odom_every = max(1, round(1.0 / (odom_rate * dt)))
        self.odom_frame = odom_frame
        self.base_frame = base_frame
        self.scan_frame = scan_frame
        self.clock_offset = float(clock_offset)
        """Added to the robot's time t in every stamp and on ``/clock`` (the command
        passes the wall-clock time at start, so that stamps read as "now" to a node
        that does not use simulated time)."""
        self._clock_pub = self.create_publisher(Clock, "/clock", 10)
        self._odom_pub = self.create_publisher(Odometry, "odom", 10)
        self._scan_pub = self.create_publisher(LaserScanMsg, "scan", 10)
        self.cmd_vel_topic = self.resolve_topic_name("cmd_vel")
        if stamped_cmd_vel:
            self.create_subscription(
                TwistStamped, "cmd_vel", lambda m: self._on_cmd(m.twist), 10
            )
        else:
            self.create_subscription(Twist, "cmd_vel", self._on_cmd, 10)
        self.create_subscription(Int8, f"{controller_ns}/mode", self._on_mode, 10)
        self.create_subscription(String, f"{controller_ns}/state", self._on_state, 10)
        self.commands = 0
        self.states = 0
        self.last_cmd: tuple[float, float] = (0.0, 0.0)
        self.modes: list[int] = []
        self.compute_s: list[float] = []
        self.stop_reasons: list[str] = []
        self.last_state: dict[str, Any] = {}
        self.answered = -math.inf
        """The newest scan stamp the node's ``~/state`` reported a command for."""
        self.refused = 0
        """The node's count of refused messages, from its last ``~/state``."""

    # -- subscriptions ---------------------------------------------------------------------------

    def _on_cmd(self, msg: Twist) -> None:
        self.commands += 1
        self.last_cmd = (float(msg.linear.x), float(msg.angular.z))
        self.robot.command(*self.last_cmd)

    def _on_mode(self, msg: Int8) -> None:
        if not self.modes or self.modes[-1] != msg.data:
            self.modes.append(int(msg.data))

    def _on_state(self, msg: String) -> None:
        doc = json.loads(msg.data)
        self.states += 1
        self.last_state = doc
        if doc.get("stamp") is not None:
            self.answered = max(self.answered, float(doc["stamp"]))
        self.refused = max(self.refused, sum(int(v) for v in doc.get("rejected", {}).values()))
        if doc.get("status") == "moving" and doc.get("compute_s") is not None:
            self.compute_s.append(float(doc["compute_s"]))
        reason = doc.get("reason")
        if doc.get("status") == "stopped" and reason and (
            not self.stop_reasons or self.stop_reasons[-1] != reason
        ):
            self.stop_reasons.append(reason)

    @property
    def stamp(self) -> float:
        """The time of the messages: the robot's t plus ``clock_offset``."""
        return self.robot.t + self.clock_offset

    # -- publishing ------------------------------------------------------------------------------

    def publish_clock(self) -> None:
        self._clock_pub.publish(Clock(clock=_time_msg(self.stamp)))

    def publish_odometry(self) -> None:
        r = self.robot
        msg = Odometry()
        msg.header.stamp = _time_msg(self.stamp)
        msg.header.frame_id = self.odom_frame
        msg.child_frame_id = self.base_frame
        msg.pose.pose.position.x = r.x + self.offset[0]
        msg.pose.pose.position.y = r.y + self.offset[1]
        msg.pose.pose.orientation.z = math.sin(0.5 * r.theta)
        msg.pose.pose.orientation.w = math.cos(0.5 * r.theta)
        msg.twist.twist.linear.x = r.nu
        msg.twist.twist.angular.z = r.omega
        self._odom_pub.publish(msg)

    def scan_message(self) -> LaserScanMsg:
        """The scan at the robot's current pose, stamped now."""
        return laser_scan_msg(self.stamp, self.scan_frame, self.robot.scan())

    # -- the run -------------------------------------------------------------------------------

    def run(
        self,
        executor: Executor,
        *,
        t_max: float,
        goal_tolerance: float = 0.05,
        wait_s: float = 1.0,
        scan_filter: Callable[[float, LaserScanMsg], LaserScanMsg | None] | None = None,
        stop_when_reached: bool = True,
        real_time_factor: float = 20.0,
    ) -> SimRun:
        """Run until the robot is within ``goal_tolerance`` of the target (the origin of
        the simulation frame) or t ≥ t_max.

        After each scan the simulator spins until the controller answers it — a message
        on ``~/state`` reporting a command for that scan's stamp, or one more refused
        message — or ``wait_s`` of wall time pass.  Between scans simulated time runs at
        most ``real_time_factor`` times faster than the wall clock, so the node's
        watchdog (on simulated time) sees a clock that advances steadily.
        ``scan_filter(t, msg)`` may return another message to publish instead, or None
        to publish no scan at that step."""
        if not (real_time_factor > 0.0 and math.isfinite(real_time_factor)):
            raise ValueError(
                f"real_time_factor must be a finite number > 0, got {real_time_factor!r}"
            )
        wall0 = time.perf_counter()
        r = self.robot
        t_sim0 = r.t
        steps = scans = 0
        poses: list[tuple[float, float, float, float]] = []
        reached = False
        while r.t < t_max:
            self.publish_clock()
            scan_now = steps % self.scan_every == 0
            if scan_now or steps % self.odom_every == 0:
                self.publish_odometry()
            if scan_now:
                msg: LaserScanMsg | None = self.scan_message()
                if scan_filter is not None:
                    msg = scan_filter(r.t, msg)
                if msg is not None:
                    refused = self.refused
                    stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
                    self._scan_pub.publish(msg)
                    scans += 1
                    poses.append((r.t, r.x + self.offset[0], r.y + self.offset[1], r.theta))
                    deadline = time.perf_counter() + wait_s
                    while (
                        self.answered < stamp - 1e-6
                        and self.refused == refused
                        and time.perf_counter() < deadline
                    ):
                        executor.spin_once(timeout_sec=0.01)
            executor.spin_once(timeout_sec=0.0)
            while (ahead := (r.t - t_sim0) / real_time_factor - (time.perf_counter() - wall0)) > 0:
                executor.spin_once(timeout_sec=ahead)
            if stop_when_reached and math.hypot(r.x, r.y) <= goal_tolerance:
                reached = True
                break
            r.step(self.dt)
            steps += 1
        # let the last messages arrive
        end = time.perf_counter() + 0.05
        while time.perf_counter() < end:
            executor.spin_once(timeout_sec=0.01)
        return self._outcome(reached, steps, scans, wall0, poses)

    def _outcome(
        self,
        reached: bool,
        steps: int,
        scans: int,
        wall0: float,
        poses: list[tuple[float, float, float, float]],
    ) -> SimRun:
        """The run so far, as a :class:`SimRun`."""
        r = self.robot
        return SimRun(
            reached=reached,
            time=r.t,
            final_distance=math.hypot(r.x, r.y),
            min_clearance=r.min_clearance,
            path_length=r.path_length,
            steps=steps,
            scans=scans,
            commands=self.commands,
            wall_s=time.perf_counter() - wall0,
            modes=list(self.modes),
            compute_s=list(self.compute_s),
            stop_reasons=list(self.stop_reasons),
            last_state=dict(self.last_state),
            poses=poses,
        )

    def run_real_time(
        self,
        executor: Executor,
        *,
        duration: float,
        speed: float = 1.0,
        goal_tolerance: float = 0.05,
        stop_when_reached: bool = False,
        should_stop: Callable[[], bool] = lambda: False,
        on_status: Callable[[SimRun], None] | None = None,
        status_every: float = 1.0,
    ) -> SimRun:
        """Free running, as a robot does: simulated time runs at ``speed`` times the wall
        clock, and the simulator waits for no one (``hybridnav-ros-sim``).

        Ends after ``duration`` simulated seconds, when ``should_stop()`` (a signal), or
        — with ``stop_when_reached`` — once the robot is within ``goal_tolerance`` of
        the target.  ``on_status`` is called every ``status_every`` wall seconds with the
        run so far.  If the process falls behind (a loaded machine), simulated time
        catches up step by step without waiting, so stamps never run ahead of
        ``speed`` × the wall time."""
        for name, v in (("duration", duration), ("speed", speed),
                        ("status_every", status_every)):
            if not (v > 0.0 and math.isfinite(v)):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        wall0 = time.perf_counter()
        r = self.robot
        t_sim0 = r.t
        steps = scans = 0
        reached = False
        next_status = wall0 + status_every
        poses: list[tuple[float, float, float, float]] = []

        def outcome() -> SimRun:
            return self._outcome(reached, steps, scans, wall0, poses)

        max_steps = math.ceil(duration / self.dt)
        while steps < max_steps and not should_stop():
            self.publish_clock()
            scan_now = steps % self.scan_every == 0
            if scan_now or steps % self.odom_every == 0:
                self.publish_odometry()
            if scan_now:
                self._scan_pub.publish(self.scan_message())
                scans += 1
                poses.append((r.t, r.x + self.offset[0], r.y + self.offset[1], r.theta))
            executor.spin_once(timeout_sec=0.0)
            while (ahead := (r.t - t_sim0) / speed - (time.perf_counter() - wall0)) > 0:
                executor.spin_once(timeout_sec=min(ahead, 0.05))
                if should_stop():
                    break
            if not reached and math.hypot(r.x, r.y) <= goal_tolerance:
                reached = True
                if on_status is not None:
                    on_status(outcome())
                if stop_when_reached:
                    break
            now = time.perf_counter()
            if on_status is not None and now >= next_status:
                next_status = now + status_every
                on_status(outcome())
            r.step(self.dt)
            steps += 1
        return outcome()
