"""Benchmark: one chapter-3 control step (jump-set check + u) and whole scenario runs.

Run: ``python benchmarks/bench_control.py``.  Prints µs per step for a map of 10 mixed
obstacles, in the three situations that cost differently (far from obstacles, in the
move-to-target band, in avoidance), the share of it spent in the geometry query, and
the control step from one 360-beam LiDAR scan (Algorithm 2), and the wall time of every
start of the Fig. 3.7 scenario.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.convex2d import ConvexState, HybridConvex2D, params_for_start
from hybridnav.perception.map2d import MapPerception
from hybridnav.perception.scan2d import ScanPerception
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.sensors.lidar2d import Lidar2D


def per_call_us(fn: Callable[[], object], n: int = 20_000, batches: int = 7) -> float:
    """Median over batches of the mean time per call, in µs."""
    fn()
    out = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        out.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(out)


def main() -> None:
    rng = np.random.default_rng(7)
    world = random_convex_world_2d(
        rng, n_obstacles=10, extent=12.0, size=(0.5, 2.0), min_separation=1.6
    )
    assert len(world.obstacles) == 10
    kinds = sorted({type(o).__name__ for o in world.obstacles})
    per = MapPerception(world)
    start = random_free_points(rng, world, 1, 12.0, 0.4)[0]
    params = params_for_start(world, 0.3, 0.1, {"gamma": 0.35}, start)
    ctrl = HybridConvex2D(params)

    # a point far from everything, one in the band of obstacle 0 in mode 0, one avoiding
    o0 = world.obstacles[0]
    far = random_free_points(rng, world, 1, 12.0, 1.5)[0]
    bx = np.array(o0.bounds)
    band = None
    for _ in range(100_000):
        p = rng.uniform(bx[:2] - 1.0, bx[2:] + 1.0)
        obs = per.observe(p)
        if obs.k == 0 and params.ra < obs.d < params.ra + params.gamma_s:
            band = p
            break
    assert band is not None
    print(f"map: {len(world.obstacles)} obstacles ({', '.join(kinds)})")
    geo = per_call_us(lambda: per.observe(band))
    print(f"  geometry query (MapPerception.observe):        {geo:6.2f} µs")
    for label, x, q in (
        ("far, move-to-target", far, ConvexState(0, -1)),
        ("in the band, move-to-target", band, ConvexState(0, -1)),
        ("in the band, avoidance (m = 1)", band, ConvexState(1, 0)),
    ):
        def step(x: np.ndarray = x, q: ConvexState = q) -> object:
            return ctrl.step(x, q, per)

        us = per_call_us(step)
        print(f"  control step, {label:31s} {us:6.2f} µs  (geometry {geo / us:4.0%})")

    # the sensor-based step (Algorithm 2): one 360-beam scan in hand, then J check + u
    lidar = Lidar2D(range=1.5, resolution_deg=1.0)
    scan = lidar.scan(world.scene, band)
    scan_perception = ScanPerception(params.r, params.rs, params.gamma)
    scan_us = per_call_us(lambda: lidar.scan(world.scene, band))
    obs_us = per_call_us(lambda: scan_perception.observe_scan(scan, band))

    def sensor_step() -> object:
        obs = scan_perception.observe_scan(scan, band)
        q = ConvexState(0, -1)
        if ctrl.in_jump_set(band, q, obs):
            q = ctrl.jump(band, q, obs)
        return ctrl.flow(band, q, obs)

    step_us = per_call_us(sensor_step)
    print(f"sensor-based (360 beams, Rs = 1.5 m): scan {scan_us:6.2f} µs, "
          f"ScanPerception.observe_scan {obs_us:6.2f} µs, control step from the scan "
          f"{step_us:6.2f} µs")

    sc = load_scenario("fig3-7")
    t0 = time.perf_counter()
    res = run_scenario(sc)
    total = time.perf_counter() - t0
    steps = sum(r.steps for r in res.runs)
    print(f"fig3-7: {len(res.runs)} runs, {steps} steps, {total:.2f} s "
          f"({total / steps * 1e6:.1f} µs per integration step incl. 4 RK4 stages)")
    for r in res.runs:
        print(f"  start {r.start}: {r.status}, {r.steps} steps, {r.wall_time_s * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
