"""Chapter 3 from a noisy LiDAR: clearance and arrival measured on generated worlds.

The Fig. 3.8 settings (§3.6: r 0.3, rs 0.1, γ 0.35, γs 0.2, γa 0.11, κ 0.2; LiDAR 1.5 m at
0.5°, σ 50 mm, 5-beam smoothing; 20 Hz, robot.max_speed 1 m/s) with a fraction of beams
dropped, on worlds of 8 convex obstacles in [−10, 10]² (the generator of the campaigns,
``random_convex_world_2d``: obstacles 1.5 m apart, 1 m from the target).  Starts are
random free points at least 0.8 m from every obstacle (``--starts random``) or put
behind one to three obstacles on the way to the target (``--starts blocked``).  Each run
has its own noise stream, seeded by (seed, world, start).

Per run: status, min clearance − rs (true world), jumps.  Prints the counts of
collisions and of runs below rs − 1 mm, and the worst margin::

    nice -n 10 python benchmarks/safety_ch3.py --worlds 300 --per-world 10
    nice -n 10 python benchmarks/safety_ch3.py --starts blocked --worlds 1000 --per-world 1

Without arguments it runs a few worlds, as a smoke test.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points
from hybridnav.control.registry import family
from hybridnav.errors import ParameterError
from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception
from hybridnav.runner import run_family_start
from hybridnav.sensors.lidar2d import Lidar2D

FIG_3_8 = {"gamma": 0.35, "gamma_s": 0.2, "gamma_a": 0.11, "kappa": 0.2}
R, RS = 0.3, 0.1
TOL = 1e-3


def world_and_starts(
    seed: int, w: int, per_world: int, mode: str
) -> tuple[object, np.ndarray]:
    rng = np.random.default_rng([seed, w])
    if mode == "blocked":
        a = rng.uniform(0.0, 2.0 * math.pi)
        aim = 9.0 * np.array((math.cos(a), math.sin(a)))
        world = random_convex_world_2d(
            rng, n_obstacles=8, extent=10.0, size=(0.5, 2.0), min_separation=1.5,
            target_clearance=1.0, blocking=aim, n_blocking=int(rng.integers(1, 4)),
        )
        if world.clearance(aim) >= 0.8:
            return world, aim.reshape(1, 2)
        return world, random_free_points(rng, world, 1, 10.0, 0.8)
    world = random_convex_world_2d(
        rng, n_obstacles=8, extent=10.0, size=(0.5, 2.0), min_separation=1.5,
        target_clearance=1.0,
    )
    return world, random_free_points(rng, world, per_world, 10.0, 0.8)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worlds", type=int, default=3)
    ap.add_argument("--per-world", type=int, default=2)
    ap.add_argument("--starts", choices=("random", "blocked"), default="random")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--noise", type=float, default=0.05)
    ap.add_argument("--dropout", type=float, default=0.01)
    ap.add_argument("--rate", type=float, default=20.0)
    ap.add_argument("--max-speed", type=float, default=1.0)
    ap.add_argument("--t-max", type=float, default=150.0)
    ap.add_argument("--json", help="write every run's row here")
    a = ap.parse_args()

    fam = family("hybrid_convex_2d")
    overrides = fam.overrides_for(FIG_3_8, "lidar", a.noise)
    smoothing = 5 if a.noise > 0.0 else 1
    rows: list[dict[str, object]] = []
    refused = 0
    t0 = time.process_time()
    for w in range(a.worlds):
        world, starts = world_and_starts(a.seed, w, a.per_world, a.starts)
        for i, x0 in enumerate(starts):
            try:
                params = fam.params_for_start(world, R, RS, overrides, x0)
            except ParameterError:
                refused += 1
                continue
            lidar = Lidar2D(range=1.5, resolution_deg=0.5, noise_std=a.noise, dropout=a.dropout)
            scan = ScanPerception(
                params.r, params.rs, params.gamma, smoothing_beams=smoothing, noise_std=a.noise
            )
            rng = np.random.default_rng([a.seed, w, i])
            res = run_family_start(
                fam, world, params, x0, t_max=a.t_max, dt=0.01, max_speed=a.max_speed,
                perception=SimulatedScanPerception(world, lidar, scan, rng),
                control_rate=a.rate,
            )
            row = {"world": w, "start": i, "x0": [float(v) for v in x0], "status": res.status,
                   "margin": res.min_clearance - params.rs, "jumps": res.jumps}
            rows.append(row)
            if res.min_clearance - params.rs < -TOL:
                print("below rs - 1 mm:", row, flush=True)
    cpu = time.process_time() - t0
    margins = [float(r["margin"]) for r in rows]  # type: ignore[arg-type]
    n = len(rows)
    print(
        f"runs {n} (refused by the parameter rules: {refused}); "
        f"collisions {sum(r['status'] == 'collision' for r in rows)}; "
        f"below rs - 1 mm {sum(m < -TOL for m in margins)}; "
        f"worst clearance - rs {min(margins, default=math.nan):.4f} m; "
        f"reached {sum(r['status'] == 'reached' for r in rows)}; "
        f"CPU {cpu:.0f} s ({cpu / max(n, 1):.2f} s a run)"
    )
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f)


if __name__ == "__main__":
    main()
