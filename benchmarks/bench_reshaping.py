"""Speed of obstacle reshaping (4.4) and of the admissibility checks of α (§4.3).

Run:  python benchmarks/bench_reshaping.py [--reps N] [--obstacles B]

Builds seeded random worlds of B (default 10) non-convex polygons (L, U, C, star,
notched; some pairs fused, 10 obstacles checked admissible for α = 0.8, ra = 0.3 by the
generator), unbounded and in a bounded workspace, and reports the median wall time over
N repetitions of: ``reshape()``, ``admissibility()`` (Assumption 4.1, Lemma 4.3 and
Assumption 4.2, the reshaping included), ``check_assumption_4_2()`` alone, the scan
``largest_admissible_alpha()`` (once) and the generation of one world.  Scenario loading
runs reshape + admissibility once per (world, α).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d
from hybridnav.control.admissibility import (
    admissibility,
    check_assumption_4_2,
    largest_admissible_alpha,
)
from hybridnav.geometry.reshaping import reshape

ALPHA = 0.8
RA = 0.3


def median_ms(fn: Callable[[], Any], reps: int) -> float:
    """Median wall time of fn() over reps calls, in ms."""
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--obstacles", type=int, default=10)
    args = ap.parse_args()
    print(f"reshaping and admissibility, α = {ALPHA}, ra = {RA}, median of {args.reps}")
    print(
        f"  {'world':<22}{'vertices':>9}{'O^M':>5}{'reshape':>10}{'admiss.':>10}"
        f"{'4.2 only':>10}{'scan':>9}{'ᾱ':>8}{'generate':>10}"
    )
    for bounded in (False, True):
        t0 = time.perf_counter()
        world = random_nonconvex_world_2d(
            np.random.default_rng(2024),
            ALPHA,
            RA,
            n_obstacles=args.obstacles,
            extent=10.0,
            bounded=bounded,
        )
        t_gen = 1e3 * (time.perf_counter() - t0)
        rw = reshape(world.obstacles, world.workspace, ALPHA)
        rep = admissibility(world, ALPHA, RA)  # warm-up (numba, imports)
        assert rep.ok, rep.reasons
        t_reshape = median_ms(lambda w=world: reshape(w.obstacles, w.workspace, ALPHA), args.reps)
        t_adm = median_ms(lambda w=world: admissibility(w, ALPHA, RA), args.reps)
        t_42 = median_ms(lambda r=rw: check_assumption_4_2(r), args.reps)
        t0 = time.perf_counter()
        scan = largest_admissible_alpha(world, RA)
        t_scan = 1e3 * (time.perf_counter() - t0)
        verts = sum(len(o.vertex_array) for o in world.obstacles)
        name = f"{len(world.obstacles)} polygons, " + ("bounded" if bounded else "unbounded")
        abar = f"{scan.alpha:.3f}" if scan.alpha is not None else "none"
        print(
            f"  {name:<22}{verts:>9}{len(rw.obstacles):>5}{t_reshape:>8.1f}ms{t_adm:>8.1f}ms"
            f"{t_42:>8.1f}ms{t_scan:>7.0f}ms{abar:>8}{t_gen:>8.0f}ms"
        )
        print(
            f"    {len(scan.tested)} α tested by the scan (resolution {scan.resolution:.2g}); "
            f"Assumption 4.2 searched {rep.rolling_ball.samples if rep.rolling_ball else 0} "
            f"boundary samples; ε_h = {rep.eps_h:.3g}"
        )


if __name__ == "__main__":
    main()
