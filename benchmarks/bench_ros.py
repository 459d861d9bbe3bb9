"""The ROS 2 node and MCAP logs: per-scan callback time, an end-to-end run, MCAP throughput,
and the ROS soak.

Run: ``python benchmarks/bench_ros.py [callback] [mcap] [e2e] [soak]`` (the first three by
default).  Needs the ``ros`` and ``log`` extras; prints why and exits 0 without them.
ROS 2 discovery stays on loopback (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``).

``soak``: the simulator node and the hybridnav node in lock step, with the malformed
classes of :data:`hybridnav.ros.faults.SOAK_FAULTS` (``SOAK_PHANTOMS=1``: all of
:data:`~hybridnav.ros.faults.FAULTS`, phantom −inf obstacles included) injected at
random into ``SOAK_RATE`` of the scans, over ``SOAK_RUNS`` runs (random starts in two
worlds, 60 s of simulated time each) and at most ``SOAK_WALL`` seconds of wall time
(environment variables; defaults 200 runs, 0.3, 900 s).  It prints the messages, the
injections and refusals by class, the minimum true clearance and the arrivals (an
unreached run is run again without faults and with the refused classes only), and exits
1 if the clearance ever fell below rs − 1 mm or a refusal count differs from what the
injected classes must give.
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


SOAK_WORLDS = {
    "wall": (WALL,),
    "two_walls": (WALL, Polygon([(0.3, -0.8), (0.5, -0.8), (0.5, -0.3), (0.3, -0.3)])),
}


def _soak_start(world: World, rng: np.random.Generator, radius: float) -> tuple[float, ...]:
    """A start 1.2–1.8 m from the target, at least 0.3 m clear of the obstacles (bounded:
    1000 draws)."""
    for _ in range(1000):
        rho = rng.uniform(1.2, 1.8)
        phi = rng.uniform(-math.pi, math.pi)
        x, y = rho * math.cos(phi), rho * math.sin(phi)
        if float(world.scene.clearance(x, y)) - radius >= 0.3:
            return (x, y, rng.uniform(-math.pi, math.pi))
    raise RuntimeError("no start found")


def _soak_run(world: World, start: tuple[float, ...], scan_filter, rs: float,
              t_max: float = 60.0):
    """One lock-step run of the simulator and the node: (SimRun, the node's refusals)."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from hybridnav.ros.node import HybridnavNode
    from hybridnav.ros.sim_node import SimulatorNode

    x, y, th = start
    robot = KinematicUnicycle(world, Lidar2D(range=1.0, resolution_deg=1.0),
                              radius=0.105, x=x, y=y, theta=th)
    node = HybridnavNode(parameter_overrides=[
        Parameter("use_sim_time", value=True), Parameter("epsilon", value=0.1),
        Parameter("kappa_r", value=0.15), Parameter("control_rate", value=10.0),
        Parameter("rs", value=rs)])
    sim = SimulatorNode(robot, scan_rate=10.0)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(sim)
    try:
        run = sim.run(ex, t_max=t_max, scan_filter=scan_filter)
    finally:
        rej = dict(node.navigator.rejected)
        node.close()
        sim.destroy_node()
        ex.shutdown()
    return run, rej


def soak() -> int:
    import rclpy
    import rclpy.logging

    from hybridnav.ros.faults import FAULTS, SOAK_FAULTS, ScanFaults

    classes = FAULTS if os.environ.get("SOAK_PHANTOMS", "0") == "1" else SOAK_FAULTS
    runs = int(os.environ.get("SOAK_RUNS", "200"))
    rate = float(os.environ.get("SOAK_RATE", "0.3"))
    wall_budget = float(os.environ.get("SOAK_WALL", "900"))
    rs = 0.03
    rng = np.random.default_rng(2026)
    rclpy.init()
    # one line per refusal would flood the output: the counts are the report
    rclpy.logging.set_logger_level("hybridnav", rclpy.logging.LoggingSeverity.ERROR)
    t0 = time.perf_counter()
    injected: dict[str, int] = {}
    refused: dict[str, int] = {}
    scans = arrived = done = bad_counts = 0
    min_clear = math.inf
    worst = None
    unsafe: list[str] = []
    unreached: list[tuple[int, str, tuple[float, ...], float]] = []
    try:
        for k in range(runs):
            if time.perf_counter() - t0 > wall_budget:
                break
            name = list(SOAK_WORLDS)[k % len(SOAK_WORLDS)]
            world = World(SOAK_WORLDS[name])
            start = _soak_start(world, rng, 0.105)
            faults = ScanFaults(rate=rate, seed=1000 + k, faults=classes)
            run, rej = _soak_run(world, start, faults, rs)
            done += 1
            scans += run.scans
            arrived += run.reached
            for c, v in faults.injected.items():
                injected[c] = injected.get(c, 0) + v
            for c, v in rej.items():
                refused[c] = refused.get(c, 0) + v
            if rej != faults.expected_refusals():
                bad_counts += 1
                print(f"  run {k}: refusals {rej} != expected {faults.expected_refusals()}")
            where = f"run {k} ({name}, start " + ", ".join(f"{v:.3f}" for v in start) + ")"
            if run.min_clearance < min_clear:
                min_clear = run.min_clearance
                worst = where
            if run.min_clearance < rs - 1e-3:
                unsafe.append(f"{where}: clearance {run.min_clearance:.4f}")
            if not run.reached:
                unreached.append((k, name, start, run.final_distance))
        # an unreached run again, without faults and with the refused classes only (the
        # same seed): is it the controller, the refusals, or the degraded scans it acts on?
        refused_only = [f for f in classes if f.expect is not None]
        for k, name, start, dist in unreached:
            if time.perf_counter() - t0 > 1.5 * wall_budget:
                break
            verdicts = []
            for label, flt in (
                ("without faults", None),
                ("refused classes only", ScanFaults(rate=rate, seed=1000 + k,
                                                    faults=refused_only)),
            ):
                again, _ = _soak_run(World(SOAK_WORLDS[name]), start, flt, rs)
                verdicts.append(f"{label}: " + (
                    f"reached in {again.time:.1f} s" if again.reached else
                    f"not reached (final distance {again.final_distance:.3f})"
                ) + f", min clearance {again.min_clearance:.4f}")
            print(f"  run {k} ({name}, start {', '.join(f'{v:.3f}' for v in start)}): not "
                  f"reached in 60 s (final distance {dist:.3f}); " + "; ".join(verdicts))
    finally:
        rclpy.try_shutdown()
    wall = time.perf_counter() - t0
    print(f"ROS soak: {done} runs, {scans} scan messages ({sum(injected.values())} malformed, "
          f"rate {rate}), wall {wall:.0f} s")
    print("  injected by class: " + ", ".join(f"{f.name} {injected.get(f.name, 0)}"
                                               for f in classes))
    print("  refused by reason: " + ", ".join(f"{c} {v}" for c, v in sorted(refused.items())))
    print(f"  min true clearance {min_clear:.4f} m (rs = {rs}; {worst})")
    print(f"  arrived {arrived}/{done}; runs with unexpected refusal counts: {bad_counts}")
    for u in unsafe:
        print("  UNSAFE " + u)
    return 1 if unsafe or bad_counts else 0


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
                 angle_max=scan.angle_max,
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
    status = 0
    if "callback" in what:
        callback_only()
    if "mcap" in what:
        mcap_throughput()
    if "e2e" in what:
        e2e()
    if "soak" in what:
        status = soak()
    sys.exit(status)
