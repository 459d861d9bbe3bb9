"""The ROS 2 node and MCAP logs: per-scan callback time, an end-to-end run, MCAP throughput.

Run: ``python benchmarks/bench_ros.py [callback] [mcap] [e2e]`` (all three by default).
Needs the ``ros`` and ``log`` extras; prints why and exits 0 without them.  ROS 2
discovery stays on loopback (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``).
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "87")

import importlib.util

import numpy as np

from hybridnav.geometry.shapes2d import Polygon
from hybridnav.log.mcap_log import McapLog
from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

WALL = Polygon([(-0.9, -0.3), (-0.7, -0.3), (-0.7, 0.35), (-0.9, 0.35)])


def pct(xs, q):
    return float(np.percentile(np.asarray(xs), q))


def e2e(repeats: int = 2) -> None:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from hybridnav.ros.node import HybridnavNode
    from hybridnav.ros.sim_node import SimulatorNode

    rclpy.init()
    walls, computes = [], []
    for _ in range(repeats):
        robot = KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                                  radius=0.105, x=-1.4, y=0.05, theta=0.0)
        node = HybridnavNode(parameter_overrides=[
            Parameter("use_sim_time", value=True), Parameter("epsilon", value=0.1),
            Parameter("kappa_r", value=0.15), Parameter("control_rate", value=10.0)])
        sim = SimulatorNode(robot, scan_rate=10.0)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(sim)
        run = sim.run(ex, t_max=60.0)
        node.close()
        sim.destroy_node()
        ex.shutdown()
        assert run.reached and not run.collided, run
        walls.append(run.wall_s)
        computes += run.compute_s
        print(f"e2e run: reached in {run.time:.1f} s simulated, {run.scans} scans, "
              f"wall {run.wall_s:.2f} s")
    rclpy.try_shutdown()
    us = [c * 1e6 for c in computes]
    print(f"node update per scan (conversion+pairing+perception+step), n={len(us)}: "
          f"median {statistics.median(us):.0f} µs, p95 {pct(us, 95):.0f} µs, "
          f"max {max(us):.0f} µs")
    print(f"e2e wall: median {statistics.median(walls):.2f} s over {repeats} runs")


def callback_only(n: int = 300) -> None:
    """Navigator.on_scan on real-sized messages (360 beams), no ROS transport."""
    from types import SimpleNamespace as NS

    from hybridnav.ros.navigator import Navigator, NavigatorSettings

    nav = Navigator(NavigatorSettings())
    robot = KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                              radius=0.105, x=-1.1, y=0.05, theta=0.0)
    scan = robot.scan()

    def hdr(t, frame):
        ns = round(t * 1e9)
        return NS(stamp=NS(sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame)

    ts = []
    for k in range(n):
        t = 0.2 * k + 1.0
        q = NS(x=0.0, y=0.0, z=0.0, w=1.0)
        nav.on_odometry(NS(header=hdr(t, "odom"), pose=NS(pose=NS(
            position=NS(x=-1.1, y=0.05, z=0.0), orientation=q))), t)
        msg = NS(header=hdr(t, "base_scan"), angle_min=scan.angle_min,
                 angle_increment=scan.angle_increment, range_min=0.0, range_max=1.0,
                 ranges=list(map(float, scan.ranges)))
        t0 = time.perf_counter()
        nav.on_scan(msg, t)
        ts.append((time.perf_counter() - t0) * 1e6)
    ts = ts[5:]
    print(f"Navigator.on_scan, 360 beams, wall 0.2 m ahead, n={len(ts)}: "
          f"median {statistics.median(ts):.0f} µs, p95 {pct(ts, 95):.0f} µs")


def mcap_throughput(n: int = 2000) -> None:
    lidar = Lidar2D(range=1.0, resolution_deg=1.0)
    from hybridnav.sensors.scan import LaserScan

    scan = LaserScan(-math.pi, lidar.angle_increment if hasattr(lidar, "angle_increment")
                     else 2 * math.pi / 360, np.full(360, 0.8), range_max=1.0)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "bench.mcap"
        t0 = time.perf_counter()
        with McapLog(path) as log:
            for k in range(n):
                t = 0.2 * k
                log.scan(t, scan)
                log.odometry(t, (0.1 * k, 0.0, 0.0), 0.15, 0.0)
                log.command(t, 0.15, 0.0)
                log.state(t, 0, (1.0, 2.0), {"status": "moving"})
            msgs = sum(log.counts.values())
        dt = time.perf_counter() - t0
        size = path.stat().st_size
    print(f"MCAP write: {n} control steps = {msgs} messages, {size / 1e6:.2f} MB in "
          f"{dt:.2f} s: {msgs / dt:.0f} msg/s, {size / 1e6 / dt:.2f} MB/s, "
          f"{n / dt:.0f} steps/s")


if __name__ == "__main__":
    missing = [m for m in ("rclpy", "mcap", "rosbags") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"bench_ros: skipped, not installed: {', '.join(missing)} "
              "(pip install 'hybridnav[ros,log]')")
        sys.exit(0)
    what = sys.argv[1:] or ["callback", "mcap", "e2e"]
    if "callback" in what:
        callback_only()
    if "mcap" in what:
        mcap_throughput()
    if "e2e" in what:
        e2e()
