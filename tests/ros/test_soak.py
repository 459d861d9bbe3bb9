"""The ROS soak, short version: the simulator node and the hybridnav node on loopback,
with the malformed scans of issue 11 injected at random into the scan stream.

The simulated robot's true clearance (from the simulator's own pose and world) must stay
≥ rs − 1 mm, every injected class must be refused with its reason (and seen on
``~/state``), and the robot must still arrive.  The long version is
``python benchmarks/bench_ros.py soak`` (docs/ros2.md).
"""

from __future__ import annotations

import math
import os

import pytest

try:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
except ImportError as e:  # the extra is absent, or its native libraries are
    pytest.skip(
        f"the 'ros' extra is not installed (pip install 'hybridnav[ros]'): {e}",
        allow_module_level=True,
    )

from hybridnav.geometry.shapes2d import Polygon
from hybridnav.ros.faults import SOAK_FAULTS, ScanFaults
from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.ros.node import HybridnavNode
from hybridnav.ros.sim_node import SimulatorNode
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"

WALL = Polygon([(-0.9, -0.3), (-0.7, -0.3), (-0.7, 0.35), (-0.9, 0.35)])
GOAL = (1.0, 2.0)
RS = 0.03


@pytest.fixture(scope="module")
def ros():
    rclpy.init()
    yield
    rclpy.try_shutdown()


def _run(scan_filter, t_max=60.0, **run_kw):
    robot = KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                              radius=0.105, x=-1.4, y=0.05, theta=0.0)
    node = HybridnavNode(parameter_overrides=[
        Parameter("use_sim_time", value=True),
        Parameter("epsilon", value=0.1),
        Parameter("kappa_r", value=0.15),
        Parameter("goal_x", value=GOAL[0]),
        Parameter("goal_y", value=GOAL[1]),
        Parameter("control_rate", value=10.0),
        Parameter("rs", value=RS),
    ])
    sim = SimulatorNode(robot, offset=GOAL, scan_rate=10.0)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(sim)
    try:
        run = sim.run(ex, t_max=t_max, scan_filter=scan_filter, **run_kw)
    finally:
        rejected = dict(node.navigator.rejected)
        node.close()
        sim.destroy_node()
        ex.shutdown()
    return run, rejected


def test_a_short_soak_with_every_malformed_class_never_comes_closer_than_rs(ros):
    faults = ScanFaults(rate=0.3, seed=11, faults=SOAK_FAULTS)
    run, rejected = _run(faults)
    assert run.reached, run
    assert run.min_clearance >= RS - 1e-3, run.min_clearance
    assert set(faults.injected) == {f.name for f in SOAK_FAULTS}, faults.injected
    assert rejected == faults.expected_refusals()
    # each refusal stopped the robot with its reason, reported on ~/state
    assert set(faults.expected_refusals()) <= set(run.stop_reasons)
    assert run.last_state["rejected"] == rejected


def test_a_scan_stamped_an_hour_ahead_does_not_hold_up_the_next_ones(ros):
    """One scan an hour ahead at t = 1 s: refused, and the robot drives on the next scan
    (before the fix every later scan was refused as out of order for an hour)."""
    seen = {"future": False}

    def one_future(t, msg):
        if not seen["future"] and t >= 1.0:
            seen["future"] = True
            msg.header.stamp.sec += 3600
        return msg

    run, rejected = _run(one_future)
    assert rejected == {"future_stamp": 1}
    assert run.reached and run.min_clearance >= RS - 1e-3
    moving_after = [p for p in run.poses if 1.0 < p[0] <= 1.0 + 0.5]  # within scan_timeout
    assert len({(p[1], p[2]) for p in moving_after}) > 1  # it moved again at once
    assert math.hypot(run.poses[-1][1] - GOAL[0], run.poses[-1][2] - GOAL[1]) < 0.1
