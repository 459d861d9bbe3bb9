"""Benchmark: one chapter-5 control step (jump-set check + u) and whole 3D runs.

Run: ``python benchmarks/bench_control3d.py``.  Prints µs per map-based step for a map of
10 convex polytopes, in the situations that cost differently (far from obstacles, in
the landing layer in move-to-target mode, in avoidance), the share of it spent in the
geometry query (MapPerception3D.observe), and the wall time of whole runs on a mixed
world and a sphere world.  Target: ≤ 15 µs per step with 10 polytopes.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from hybridnav.campaign.worlds3d import (
    random_convex_world_3d,
    random_free_points_3d,
    random_sphere_world_3d,
)
from hybridnav.control.convex3d import HybridConvex3D, State3D, params_for_start
from hybridnav.control.registry import family
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.runner import run_family_start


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
    world = random_convex_world_3d(
        rng,
        n_obstacles=10,
        extent=10.0,
        size=(0.5, 2.0),
        min_separation=1.6,
        shapes=("polytope",),
    )
    assert len(world.obstacles) == 10
    nverts = [len(o.vertices) for o in world.obstacles]
    per = MapPerception3D(world)
    start = random_free_points_3d(rng, world, 1, 10.0, 1.0)[0]
    params = params_for_start(world, 0.3, 0.1, {"gamma": 0.35}, start)
    ctrl = HybridConvex3D(params)

    far = random_free_points_3d(rng, world, 1, 10.0, 1.5)[0]
    # a point of J_0: behind obstacle 0 on the ray from the target through its centre
    o0 = world.obstacles[0]
    c = np.array(o0.bounding_sphere[0])
    u = c / np.linalg.norm(c)
    level = params.ra + 0.5 * params.gamma_s
    lo, hi = 0.0, 20.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if o0.distance(c + mid * u) < level else (lo, mid)
    band = c + hi * u
    q0 = State3D(0)
    assert ctrl.jump_set_0(band, per.observe(band))
    q1 = ctrl.jump(band, q0, per.observe(band))
    print(f"map: 10 polytopes ({min(nverts)}–{max(nverts)} vertices)")
    ref = per_call_us(lambda: None)
    print(f"  reference: an empty Python call              {ref:6.2f} µs (machine load)")
    geo = per_call_us(lambda: per.observe(band))
    print(f"  geometry query (MapPerception3D.observe):       {geo:6.2f} µs")
    for label, x, q in (
        ("far, move-to-target", far, q0),
        ("in J_0, move-to-target (jumps)", band, q0),
        ("in the band, avoidance (m = 1)", band, q1),
    ):

        def step(x: np.ndarray = x, q: State3D = q) -> object:
            return ctrl.step(x, q, per)

        us = per_call_us(step)
        print(
            f"  control step, {label:31s} {us:6.2f} µs  (geometry {geo / us:4.0%}, "
            f"{us / ref:3.0f}× the empty call)"
        )

    x0 = np.array((-7.0, 1.0, 0.5))
    for name, make in (
        ("hybrid_convex_3d", random_convex_world_3d),
        ("hybrid_sphere_3d", random_sphere_world_3d),
    ):
        fam = family(name)
        for seed in range(100):  # the first world whose blocking obstacles leave x0 free
            w = make(
                np.random.default_rng(seed),
                n_obstacles=8,
                extent=8.0,
                min_separation=1.6,
                blocking=x0,
                n_blocking=3,
            )
            if w.clearance(x0) > 0.5:
                break
        p = fam.params_for_start(w, 0.2, 0.1, {}, x0)
        perw = MapPerception3D(w)
        for dt in (0.05, 0.01):
            t0 = time.perf_counter()
            res = run_family_start(fam, w, p, x0, t_max=300.0, dt=dt, perception=perw)
            wall = time.perf_counter() - t0
            print(
                f"{name} ({len(w.obstacles)} obstacles, dt = {dt}): {res.status}, "
                f"{res.jumps} jumps, {res.steps} steps, {wall * 1e3:.0f} ms "
                f"({wall / res.steps * 1e6:.1f} µs per integration step incl. 4 RK4 stages)"
            )


if __name__ == "__main__":
    main()
