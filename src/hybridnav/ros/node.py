"""The hybridnav ROS 2 node (the ``ros`` extra: rclpy from PyPI's ``ros-rclpy`` wheels).

Subscribes ``scan`` (sensor_msgs/LaserScan) and ``odom`` (nav_msgs/Odometry), publishes
``cmd_vel`` (geometry_msgs/Twist, or TwistStamped with ``cmd_vel_stamped``); the goal is
the ``goal_x``/``goal_y`` parameters (settable at run time) or a geometry_msgs/PoseStamped
on ``goal_pose``.  For visualisation it publishes ``~/mode`` (std_msgs/Int8, the mode m),
``~/hit_point`` (geometry_msgs/PointStamped in the odometry frame, while h is set) and
``~/state`` (std_msgs/String, JSON: status, reason, mode, hit point, goal, the
rejected-message counts, the scan stamp and compute time of the last update, and for a
refused message its reason and detail).  A refused scan or odometry message stops the
robot: a zero command on ``cmd_vel`` with the refusal as its reason, a warning in the log
(throttled to one a second), and one more in the counts.  Parameters: the declarations
of :mod:`hybridnav.ros.parameters` (the controller's from the family's keys, with the
thesis's names; the node's own from :class:`~hybridnav.ros.parameters.NavigatorSettings`),
each with its ``ros2 param describe`` text; ``mcap_file`` also logs the run (the ``log``
extra).  The logic lives in
:class:`~hybridnav.ros.navigator.Navigator`; this module only adapts it to rclpy.

Run it with ``python -m hybridnav.ros.node --ros-args -p alpha:=0.3 ...`` (docs/ros2.md).
SIGINT and SIGTERM stop the node after it has published a zero Twist.  Set
``ROS_AUTOMATIC_DISCOVERY_RANGE`` (and ``ROS_DOMAIN_ID``) in the environment to keep
discovery where you want it (the tests use ``LOCALHOST``).
"""

from __future__ import annotations

import json
import logging
import math
import signal
import sys
import threading
from collections.abc import Sequence
from typing import Any

import rclpy
from geometry_msgs.msg import PointStamped, PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import LaserScan as LaserScanMsg
from std_msgs.msg import Int8, String

from hybridnav.errors import ParameterError
from hybridnav.ros.messages import BadMessage, goal_from_pose_stamped
from hybridnav.ros.navigator import Command, Navigator
from hybridnav.ros.parameters import NavigatorSettings, node_parameters
from hybridnav.ros.params_files import params_files, unapplied_files

__all__ = ["HybridnavNode", "main"]

_log = logging.getLogger(__name__)


def _coerce(default: Any, value: Any) -> Any:
    """A parameter value with its declaration's type (ROS gives 1 for 1.0)."""
    if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


class HybridnavNode(Node):
    """LaserScan + Odometry → Twist through :class:`Navigator` (module docstring)."""

    def __init__(
        self, node_name: str = "hybridnav", *, command_line: Sequence[str] = (), **kwargs: Any
    ) -> None:
        super().__init__(node_name, **kwargs)
        self.unapplied_params_files = self._unapplied_params_files(
            [*command_line, *(kwargs.get("cli_args") or ())]
        )
        """The ``--params-file`` files of ``command_line`` (the process's arguments, as
        main passes them) and ``cli_args`` none of whose values reached this node."""
        values: dict[str, Any] = {}
        for p in node_parameters():
            self.declare_parameter(
                p.name,
                p.default,
                ParameterDescriptor(
                    name=p.name, description=p.description, dynamic_typing=True
                ),
            )
            values[p.name] = _coerce(p.default, self.get_parameter(p.name).value)
        try:
            settings = NavigatorSettings.from_mapping(values)
            self.navigator = Navigator(settings)
        except ParameterError as e:
            raise ValueError(f"hybridnav node: parameter {e}") from None
        s = settings
        self.settings = settings
        self._cmd_pub = self.create_publisher(
            TwistStamped if s.cmd_vel_stamped else Twist, "cmd_vel", 10
        )
        self._mode_pub = self.create_publisher(Int8, "~/mode", 10)
        self._hit_pub = self.create_publisher(PointStamped, "~/hit_point", 10)
        self._state_pub = self.create_publisher(String, "~/state", 10)
        self.create_subscription(LaserScanMsg, "scan", self._on_scan, qos_profile_sensor_data)
        self.create_subscription(Odometry, "odom", self._on_odom, qos_profile_sensor_data)
        self.create_subscription(PoseStamped, "goal_pose", self._on_goal, 10)
        self.create_timer(1.0 / s.watchdog_rate, self._on_watchdog)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._mcap: Any = None
        if s.mcap_file:
            from hybridnav.log.mcap_log import McapLog

            try:
                self._mcap = McapLog(s.mcap_file, frame_id=s.odom_frame, metadata=s.as_dict())
            except (ImportError, OSError) as e:
                self.destroy_node()
                raise ValueError(f"hybridnav node: parameter mcap_file: {e}") from None
        self._stopped_reason: str | None = None
        self.commands_sent = 0
        params = self.navigator.params
        self.get_logger().info(
            f"hybridnav: chapter-4 controller, ra = {params.ra:g}, α = {params.alpha:g}, "
            f"goal ({s.goal_x:g}, {s.goal_y:g}) in {s.odom_frame!r}, scans in {s.scan_frame!r}"
        )

    def _unapplied_params_files(self, argv: Sequence[str]) -> list[str]:
        """Warn about each parameters file that set nothing on this node: its sections
        are keyed by names that do not match the node's full name (a namespaced node
        ignores ``hybridnav:``).  rclpy's own record of the values it handed the node
        (``_parameter_overrides``) is the truth; without it, no check."""
        applied = getattr(self, "_parameter_overrides", None)
        if not isinstance(applied, dict):
            return []
        bad = unapplied_files(params_files(argv), applied)
        for path, names in bad:
            shown = ", ".join(sorted(names)[:4]) + (", ..." if len(names) > 4 else "")
            self.get_logger().warning(
                f"the parameters file {path} sets {shown} but none of it reached this node "
                f"{self.get_fully_qualified_name()!r}: a section keyed by the plain node name "
                "applies only to a node in the root namespace; key it '/**:' (any node, any "
                f"namespace) or '{self.get_fully_qualified_name()}:' (docs/ros2.md)"
            )
        return [path for path, _ in bad]

    # -- clock -------------------------------------------------------------------------------

    def now_s(self) -> float:
        return float(self.get_clock().now().nanoseconds) * 1e-9

    # -- callbacks -----------------------------------------------------------------------------

    def _on_scan(self, msg: LaserScanMsg) -> None:
        now = self.now_s()
        try:
            cmd = self.navigator.on_scan(msg, now)
        except BadMessage as e:
            self._refused(e)
            return
        if self._mcap is not None and self.navigator.last_accepted is not None:
            t, scan = self.navigator.last_accepted
            self._mcap.scan(t, scan, frame_id=self.settings.scan_frame)
        if cmd is not None:
            self._publish(cmd)

    def _on_odom(self, msg: Odometry) -> None:
        now = self.now_s()
        try:
            cmd = self.navigator.on_odometry(msg, now)
        except BadMessage as e:
            self._refused(e)
            return
        if self._mcap is not None:
            p = self.navigator.history.newest
            assert p is not None
            tw = msg.twist.twist
            self._mcap.odometry(p.t, p.xytheta, tw.linear.x, tw.angular.z)
        if cmd is not None:
            self._publish(cmd)

    def _on_goal(self, msg: PoseStamped) -> None:
        try:
            gx, gy = goal_from_pose_stamped(msg, self.settings.odom_frame)
            self.navigator.set_goal(gx, gy)
        except BadMessage as e:
            self._rejected(e)
            return
        self.get_logger().info(f"new goal ({gx:g}, {gy:g})")

    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
        gx, gy = self.navigator.goal
        for p in params:
            if p.name in ("goal_x", "goal_y"):
                v = p.value
                if isinstance(v, bool) or not isinstance(v, int | float):
                    return SetParametersResult(
                        successful=False, reason=f"{p.name} must be a number, got {v!r}"
                    )
                if p.name == "goal_x":
                    gx = float(v)
                else:
                    gy = float(v)
            elif p.name != "use_sim_time":
                return SetParametersResult(
                    successful=False, reason=f"{p.name} is read at start-up only"
                )
        if (gx, gy) != self.navigator.goal:
            if not (math.isfinite(gx) and math.isfinite(gy)):
                return SetParametersResult(successful=False, reason="the goal must be finite")
            self.navigator.set_goal(gx, gy)
        return SetParametersResult(successful=True)

    def _on_watchdog(self) -> None:
        cmd = self.navigator.watchdog(self.now_s())
        if cmd is not None:
            if self._stopped_reason != cmd.reason:
                self.get_logger().warning(f"stopping the robot: {cmd.reason}")
            self._publish(cmd)

    def _rejected(self, e: BadMessage) -> None:
        """A refused goal: counted, logged, reported; the robot goes on to the old goal."""
        self.navigator.reject(e)
        self.get_logger().warning(f"refused a message: {e}", throttle_duration_sec=1.0)
        self._publish_state(self.navigator.last_command, rejected=e)

    def _refused(self, e: BadMessage) -> None:
        """A refused scan or odometry message: counted, logged, and the robot stopped."""
        cmd = self.navigator.refuse(e)
        self.get_logger().warning(
            f"refused a message, stopping the robot: {e}", throttle_duration_sec=1.0
        )
        self._publish(cmd, rejected=e)

    # -- outputs ---------------------------------------------------------------------------

    def _publish(self, cmd: Command, rejected: BadMessage | None = None) -> None:
        tw = Twist()
        tw.linear.x = cmd.nu
        tw.angular.z = cmd.omega
        if self.settings.cmd_vel_stamped:
            st = TwistStamped()
            st.header.stamp = self.get_clock().now().to_msg()
            st.header.frame_id = self.settings.base_frame
            st.twist = tw
            self._cmd_pub.publish(st)
        else:
            self._cmd_pub.publish(tw)
        self.commands_sent += 1
        self._stopped_reason = cmd.reason if cmd.status == "stopped" else None
        now = self.now_s()
        if cmd.mode is not None:
            self._mode_pub.publish(Int8(data=int(cmd.mode)))
        if cmd.hit_point is not None:
            pt = PointStamped()
            pt.header.stamp = self.get_clock().now().to_msg()
            pt.header.frame_id = self.settings.odom_frame
            pt.point.x, pt.point.y = cmd.hit_point
            self._hit_pub.publish(pt)
        self._publish_state(cmd, rejected)
        if self._mcap is not None:
            self._mcap.command(now, cmd.nu, cmd.omega)
            if cmd.mode is not None:
                self._mcap.state(now, cmd.mode, cmd.hit_point, self._state_doc(cmd))

    def _state_doc(
        self, cmd: Command | None, rejected: BadMessage | None = None
    ) -> dict[str, Any]:
        nav = self.navigator
        doc: dict[str, Any] = {
            "goal": list(nav.goal),
            "rejected": dict(nav.rejected),
            "updates": nav.updates,
        }
        if cmd is not None:
            doc.update(
                status=cmd.status,
                reason=cmd.reason,
                mode=cmd.mode,
                hit_point=list(cmd.hit_point) if cmd.hit_point else None,
                nu=cmd.nu,
                omega=cmd.omega,
                stamp=cmd.stamp if math.isfinite(cmd.stamp) else None,
                compute_s=cmd.compute_s if math.isfinite(cmd.compute_s) else None,
            )
            if cmd.detail:
                doc["detail"] = cmd.detail
        if rejected is not None:
            doc["last_rejected"] = rejected.reason
            doc["last_rejected_detail"] = rejected.detail
        return doc

    def _publish_state(self, cmd: Command | None, rejected: BadMessage | None = None) -> None:
        self._state_pub.publish(String(data=json.dumps(self._state_doc(cmd, rejected))))

    def stop_robot(self, reason: str = "shutdown") -> None:
        """Publish a zero Twist and wait (up to 1 s) until subscribers have it."""
        self._publish(self.navigator.stop(reason))
        self._cmd_pub.wait_for_all_acked(Duration(seconds=1.0))

    def close(self) -> None:
        """Stop the robot, finish the MCAP log, destroy the node."""
        try:
            self.stop_robot("shutdown")
        finally:
            if self._mcap is not None:
                self._mcap.close()
            self.destroy_node()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the node until SIGINT/SIGTERM, then stop the robot and exit."""
    rclpy.init(args=list(argv) if argv is not None else None,
               signal_handler_options=SignalHandlerOptions.NO)
    done = threading.Event()

    def on_signal(signum: int, frame: Any) -> None:
        done.set()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        node = HybridnavNode(command_line=list(argv) if argv is not None else sys.argv)
    except ValueError as e:
        print(e, file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 2
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while not done.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.05)
    finally:
        node.close()
        executor.shutdown()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
