"""End to end on ROS 2 (the ``ros`` extra), on this machine's loopback only.

tests/ros/conftest.py sets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a test-only
ROS_DOMAIN_ID before rclpy is imported here (tests/ros/test_loopback.py checks, by tracing
the node's system calls, that every packet it sends goes to 127.0.0.1).  The simulator
node (kinematic unicycle + Lidar2D) publishes /clock, odom and scan; the hybridnav node
closes the loop on cmd_vel.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

try:
    import rclpy
    from geometry_msgs.msg import PoseStamped, Twist
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from std_msgs.msg import String
except ImportError as e:  # the extra is absent, or its native libraries are
    pytest.skip(
        f"the 'ros' extra is not installed (pip install 'hybridnav[ros]'): {e}",
        allow_module_level=True,
    )

from hybridnav.geometry.shapes2d import Polygon
from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.ros.node import HybridnavNode
from hybridnav.ros.sim_node import SimulatorNode
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"

# a wall between the start and the target, in the target frame
WALL = Polygon([(-0.9, -0.3), (-0.7, -0.3), (-0.7, 0.35), (-0.9, 0.35)])
GOAL = (1.0, 2.0)  # the target in the odometry frame: the node translates


@pytest.fixture(scope="module")
def ros():
    rclpy.init()
    yield
    rclpy.try_shutdown()


def _robot(**kw):
    return KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                             radius=0.105, x=-1.4, y=0.05, theta=0.0, **kw)


def _pair(robot, *params, stamped=False):
    node = HybridnavNode(parameter_overrides=[
        Parameter("use_sim_time", value=True),
        Parameter("epsilon", value=0.1),
        Parameter("kappa_r", value=0.15),  # = νmax: a band wide enough at 10 Hz
        Parameter("goal_x", value=GOAL[0]),
        Parameter("goal_y", value=GOAL[1]),
        Parameter("control_rate", value=10.0),
        *params,
    ])
    sim = SimulatorNode(robot, offset=GOAL, scan_rate=10.0, stamped_cmd_vel=stamped)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(sim)
    return node, sim, ex


def _close(node, sim, ex):
    node.close()
    sim.destroy_node()
    ex.shutdown()


def test_the_test_domain_and_loopback_discovery_apply_to_rclpy(ros):
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    domain = rclpy.get_default_context().get_domain_id()
    assert domain == int(os.environ["ROS_DOMAIN_ID"]) and domain != 0


def test_the_robot_goes_round_the_wall_to_the_goal(ros):
    robot = _robot()
    node, sim, ex = _pair(robot)
    try:
        run = sim.run(ex, t_max=60.0)
    finally:
        _close(node, sim, ex)
    # arrival, from the simulator's own pose (not from what the node says)
    assert run.reached, run
    assert run.final_distance <= 0.05
    assert not run.collided and run.min_clearance > 0.0
    start_distance = math.hypot(-1.4, 0.05)
    assert run.path_length > start_distance + 0.1  # round the wall, not through it
    # the loop was closed by the node: its commands moved the robot, every scan answered
    assert run.commands >= run.scans
    assert len(run.compute_s) >= run.scans - 1
    assert run.modes[:3] == [0, 1, 0]  # move-to-target, obstacle avoidance, move-to-target
    assert run.last_state["rejected"] == {}
    assert run.last_state["hit_point"] is not None
    assert node.navigator.updates >= run.scans - 1


def test_a_stamped_cmd_vel_drives_a_robot_that_takes_twiststamped(ros):
    """Turtlebot3 from Jazzy on (enable_stamped_cmd_vel) and Nav2 take TwistStamped."""
    robot = _robot()
    node, sim, ex = _pair(robot, Parameter("cmd_vel_stamped", value=True), stamped=True)
    try:
        run = sim.run(ex, t_max=60.0)
    finally:
        _close(node, sim, ex)
    assert run.reached and not run.collided, run
    assert run.commands >= run.scans


def test_the_node_logs_its_run_to_mcap(ros, tmp_path: Path):
    why = "the 'log' extra is not installed (pip install 'hybridnav[log]')"
    pytest.importorskip("mcap_ros2.writer", reason=why, exc_type=ImportError)
    pytest.importorskip("rosbags", reason=why, exc_type=ImportError)
    from rosbags.highlevel import AnyReader

    log = tmp_path / "node.mcap"
    robot = _robot()
    node, sim, ex = _pair(robot, Parameter("mcap_file", value=str(log)))
    try:
        run = sim.run(ex, t_max=60.0)
    finally:
        _close(node, sim, ex)
    counts = dict(node._mcap.counts)  # the file is complete once the node is closed
    assert run.reached, run
    # the node's own log: every topic, read back by an independent reader
    modes = []
    with AnyReader([log]) as reader:
        topics = {c.topic: c.msgcount for c in reader.connections}
        for c, _, raw in reader.messages():
            msg = reader.deserialize(raw, c.msgtype)
            if c.topic == "/odom":
                last_odom = msg
            elif c.topic == "/hybridnav/mode" and (not modes or modes[-1] != msg.data):
                modes.append(msg.data)
            elif c.topic == "/scan":
                last_scan = msg
            elif c.topic == "/cmd_vel":
                last_cmd = msg
    assert set(topics) == {"/scan", "/odom", "/tf", "/cmd_vel", "/hybridnav/mode",
                           "/hybridnav/hit_point", "/hybridnav/state"}
    assert topics == counts
    assert topics["/scan"] >= run.scans - 1
    assert topics["/odom"] >= 4 * run.scans  # 50 Hz odometry, 10 Hz scans
    assert modes[:3] == [0, 1, 0]
    assert last_odom.header.frame_id == "odom"
    assert math.hypot(last_odom.pose.pose.position.x - GOAL[0],
                      last_odom.pose.pose.position.y - GOAL[1]) < 0.1
    assert last_scan.header.frame_id == "base_scan" and len(last_scan.ranges) == 360
    assert (last_cmd.linear.x, last_cmd.angular.z) == (0.0, 0.0)  # stopped at shutdown


def test_a_lidar_that_goes_silent_stops_the_robot(ros):
    robot = _robot()
    node, sim, ex = _pair(robot, Parameter("scan_timeout", value=0.5))
    silent_from = 2.0
    try:
        run = sim.run(ex, t_max=6.0, real_time_factor=5.0,
                      scan_filter=lambda t, msg: msg if t < silent_from else None)
    finally:
        _close(node, sim, ex)
    assert not run.reached
    assert run.path_length > 0.2  # it drove while the scans came (νmax for ~2 s)
    assert "stale_scan" in run.stop_reasons
    assert sim.last_cmd == (0.0, 0.0)
    assert robot.nu == 0.0 and robot.omega == 0.0
    last_scan_x = run.poses[-1][1] - GOAL[0]
    # it stopped within about the timeout at νmax after the last scan (the watchdog runs
    # at 10 Hz on simulated time; 1 s of slack for message delivery)
    assert robot.x - last_scan_x < 0.15 * (0.5 + 0.1 + 1.0)


def test_bad_scans_are_refused_and_the_robot_does_not_move(ros):
    robot = _robot()
    node, sim, ex = _pair(robot)
    bad_until = 1.45  # scans at 0, 0.1, ..., 1.4 are spoilt

    def spoil(t, msg):
        if t >= bad_until:
            return msg
        k = round(t * 10) % 3
        if k == 0:
            msg.ranges = [math.nan] * len(msg.ranges)
        elif k == 1:
            msg.ranges = []
        else:
            msg.header.frame_id = "laser_link"
        return msg

    try:
        run = sim.run(ex, t_max=3.0, scan_filter=spoil, wait_s=0.5, stop_when_reached=False)
    finally:
        _close(node, sim, ex)
    rejected = run.last_state["rejected"]
    assert set(rejected) == {"invalid_ranges", "empty_scan", "wrong_frame"}
    assert sum(rejected.values()) == 15  # every scan before bad_until, none after
    before = [p for p in run.poses if p[0] <= bad_until + 1e-9]
    assert {(p[1], p[2], p[3]) for p in before} == {before[0][1:]}  # it never moved
    assert run.path_length > 0.05  # good scans: it drives
    assert run.modes[0] == 0


def test_a_goal_on_the_goal_pose_topic_replaces_the_parameter(ros):
    node = HybridnavNode(parameter_overrides=[Parameter("goal_x", value=0.5)])
    pub_node = rclpy.create_node("goal_publisher")
    pub = pub_node.create_publisher(PoseStamped, "goal_pose", 10)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(pub_node)
    try:
        assert node.navigator.goal == (0.5, 0.0)
        bad = PoseStamped()
        bad.header.frame_id = "map"
        bad.pose.position.x = 9.0
        bad.pose.orientation.w = 1.0
        good = PoseStamped()
        good.header.frame_id = "odom"
        good.pose.position.x, good.pose.position.y = -2.0, 3.0
        good.pose.orientation.w = 1.0
        deadline = time.monotonic() + 10.0
        while node.navigator.goal == (0.5, 0.0) and time.monotonic() < deadline:
            pub.publish(bad)
            pub.publish(good)
            ex.spin_once(timeout_sec=0.05)
        assert node.navigator.goal == (-2.0, 3.0)
        assert node.navigator.rejected.get("wrong_frame", 0) >= 1
        # and the goal parameter can be changed at run time
        node.set_parameters([Parameter("goal_x", value=4.0), Parameter("goal_y", value=-1.0)])
        assert node.navigator.goal == (4.0, -1.0)
    finally:
        node.close()
        pub_node.destroy_node()
        ex.shutdown()


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_the_robot_before_the_node_exits(ros, signum):
    listener = rclpy.create_node("shutdown_listener")
    twists: list[tuple[float, float]] = []
    states: list[dict] = []
    listener.create_subscription(Twist, "cmd_vel",
                                 lambda m: twists.append((m.linear.x, m.angular.z)), 10)
    listener.create_subscription(String, "hybridnav/state",
                                 lambda m: states.append(json.loads(m.data)), 10)
    proc = subprocess.Popen(
        [sys.executable, "-m", "hybridnav.ros.node"],
        env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    try:
        deadline = time.monotonic() + 30.0
        while not states and time.monotonic() < deadline:  # the watchdog's first stop
            rclpy.spin_once(listener, timeout_sec=0.1)
        assert states, "the node never published its state"
        assert states[-1]["reason"] == "no_scan"
        proc.send_signal(signum)
        out, _ = proc.communicate(timeout=20.0)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            rclpy.spin_once(listener, timeout_sec=0.05)
    finally:
        if proc.poll() is None:
            proc.kill()
        listener.destroy_node()
    assert proc.returncode == 0, out
    assert any(s.get("reason") == "shutdown" for s in states), states[-3:]
    assert twists and twists[-1] == (0.0, 0.0)


def test_parameters_are_declared_with_the_thesis_names_and_defaults(ros):
    from hybridnav.ros.parameters import NavigatorSettings, node_parameters

    node = HybridnavNode(parameter_overrides=[Parameter("alpha", value=1)])  # int for float
    try:
        want = NavigatorSettings.from_mapping({"alpha": 1.0}).as_dict()
        for key, value in want.items():
            assert node.get_parameter(key).value == value, key
        described = {p.name: p.description for p in node_parameters()}
        for d in node.describe_parameters(list(want)):
            assert d.description == described[d.name], d.name
        assert node.navigator.params.alpha == 1.0
    finally:
        node.close()


def test_an_inadmissible_parameter_stops_the_node_at_start_up_with_the_reason():
    proc = subprocess.run(
        [sys.executable, "-m", "hybridnav.ros.node", "--ros-args", "-p", "epsilon:=0.15"],
        env=dict(os.environ), capture_output=True, text=True, timeout=60.0,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "epsilon" in proc.stderr and "ra" in proc.stderr
