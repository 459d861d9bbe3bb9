"""Speed of the sensor-based chapter-5 step: a 3D scan, its perception, one control step.

Run:  python benchmarks/bench_scan3d.py [--reps N] [--batches B]

A generated convex 3D world (worlds3d, 8 obstacles, bounded box workspace) and robot
positions in the γ-band of its obstacles.  For a 64 × 360 grid (a 64-ring spinning
LiDAR, 1° azimuth, 180/63° elevation) and for the property tests' 4° × 4° grid, with
Rs = 1 m (the thesis) and Rs = 4 m (more returns) — and, the perception's worst case,
a small room where every beam returns — the figures are, in µs per call:

- ``scan``: ``Lidar3D.scan`` (the compiled grid ray cast and the PointCloud);
- ``perception``: ``ScanPerception3D.observe_cloud`` on that cloud (one kernel:
  clustering, minimum, segment distances, tie count);
- ``control step``: ``HybridConvex3D.step`` through ``SimulatedScanPerception3D``
  (scan + perception + the controller's sets and flow), what a robot runs per tick;
- ``map step``: the same step on ``MapPerception3D``, for the ratio.

Every path is warmed up first (numba compilation is outside the measured path); the
figures are the median over B batches of N calls.  Target: perception ≤ ~1 ms on
64 × 360.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from hybridnav.campaign.worlds3d import random_convex_world_3d
from hybridnav.control.convex3d import HybridConvex3D, State3D, params_for_start
from hybridnav.geometry import Box3D, Sphere, Workspace3D
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.perception.scan3d import ScanPerception3D, SimulatedScanPerception3D
from hybridnav.sensors.lidar3d import Lidar3D
from hybridnav.world import World

R, RS, GAMMA = 0.15, 0.1, 0.4


def band_points(world: World, n: int, seed: int) -> list[np.ndarray]:
    """n positions in the γ-band of some obstacle (ra ≤ d ≤ ra + γ)."""
    rng = np.random.default_rng(seed)
    per = MapPerception3D(world)
    ra = R + RS
    out: list[np.ndarray] = []
    while len(out) < n:
        x = rng.uniform(-7.0, 7.0, 3)
        o = per.observe(x)
        if ra <= o.d <= ra + GAMMA and o.d0 > ra:
            out.append(x)
    return out


def timed(fn: Callable[[], object], reps: int, batches: int) -> float:
    """Median µs per call over ``batches`` batches of ``reps`` calls."""
    for _ in range(3):
        fn()
    samples = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        samples.append((time.perf_counter() - t0) / reps * 1e6)
    return statistics.median(samples)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=50)
    ap.add_argument("--batches", type=int, default=7)
    args = ap.parse_args()

    rng = np.random.default_rng(3)
    world = random_convex_world_3d(
        rng,
        n_obstacles=8,
        extent=8.0,
        min_separation=2.0 * (R + RS + GAMMA) + 0.1,
        workspace="box",
    )
    points = band_points(world, 16, 4)
    start = points[0].tolist()
    params = params_for_start(world, R, RS, {"gamma": GAMMA}, start)
    ctrl = HybridConvex3D(params)
    q = ctrl.initial_state(start)
    perception = ScanPerception3D(R, RS, GAMMA)
    map_per = MapPerception3D(world)
    print(f"world: {len(world.obstacles)} obstacles + box workspace; {len(points)} band points")
    print(
        f"{'grid':>10} {'Rs':>4} {'beams':>6} {'returns':>8} {'scan':>9} {'perception':>11} "
        f"{'control step':>13} {'map step':>9} {'step/map':>9}"
    )
    for az, el in ((1.0, 180.0 / 63.0), (4.0, 4.0)):
        for rs_range in (1.0, 4.0):
            lidar = Lidar3D(rs_range, az, el)
            sim = SimulatedScanPerception3D(world, lidar, perception, np.random.default_rng(0))
            row(lidar, sim, ctrl, q, map_per, points, args.reps, args.batches)
    # the worst case for the perception: every beam returns (a 3 m room, Rs = 4 m)
    room = World((Sphere((0.8, 0.0, 0.0), 0.15),), Workspace3D(Box3D((-1.5,) * 3, (1.5,) * 3)))
    x_room = [np.array((0.2, 0.1 * i, 0.05 * i)) for i in range(-3, 4)]
    p_room = params_for_start(room, 0.05, 0.05, {"gamma": 0.1}, x_room[0].tolist())
    c_room = HybridConvex3D(p_room)
    lidar = Lidar3D(4.0, 1.0, 180.0 / 63.0)
    sim = SimulatedScanPerception3D(
        room, lidar, ScanPerception3D(0.05, 0.05, 0.1), np.random.default_rng(0)
    )
    print("a 3 m room, every beam returns:")
    row(
        lidar,
        sim,
        c_room,
        c_room.initial_state(x_room[0].tolist()),
        MapPerception3D(room),
        x_room,
        args.reps,
        args.batches,
    )


def row(
    lidar: Lidar3D,
    sim: SimulatedScanPerception3D,
    ctrl: HybridConvex3D,
    q: State3D,
    map_per: MapPerception3D,
    points: list[np.ndarray],
    reps: int,
    batches: int,
) -> None:
    """One line of the table: the four timings for one sensor."""
    scene = sim.world.scene
    perception = sim.perception
    clouds = [lidar.scan(scene, x) for x in points]
    it = iter(range(10**9))

    def scan() -> object:
        return lidar.scan(scene, points[next(it) % len(points)])

    def perceive() -> object:
        i = next(it) % len(points)
        return perception.observe_cloud(clouds[i], points[i])

    def step() -> object:
        return ctrl.step(points[next(it) % len(points)], q, sim)

    def map_step() -> object:
        return ctrl.step(points[next(it) % len(points)], q, map_per)

    t_scan = timed(scan, reps, batches)
    t_per = timed(perceive, reps, batches)
    t_step = timed(step, reps, batches)
    t_map = timed(map_step, reps, batches)
    returns = int(np.mean([int(c.valid.sum()) for c in clouds]))
    grid = f"{lidar.n_elevation}x{lidar.n_azimuth}"
    print(
        f"{grid:>10} {lidar.range:4.1f} {lidar.n_beams:6d} {returns:8d} {t_scan:7.1f}µs "
        f"{t_per:9.1f}µs {t_step:11.1f}µs {t_map:7.1f}µs {t_step / t_map:8.0f}x"
    )


if __name__ == "__main__":
    main()
