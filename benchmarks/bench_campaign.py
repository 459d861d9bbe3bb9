"""Benchmark: campaign throughput — episodes per second per core for each controller on
the same generated worlds, and the speed-up of the local process pool from 1 to 2
workers.

Run: ``python benchmarks/bench_campaign.py``.  The worlds are disk-only 2D convex worlds
(so the navigation function, which needs a sphere world, runs on them too) drawn by the
campaign machinery itself; every registered 2D controller of the list below that this
version has is measured on the same starts, in this process (1 core).  The speed-up runs
the hybrid controller's episodes on a warmed-up pool of 1 and then 2 worker processes
(spawn and numba loading excluded); with other jobs on the machine it is a lower bound.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import yaml

from hybridnav.campaign.executors import InProcessExecutor, LocalPoolExecutor, available_cores
from hybridnav.campaign.runner import run_campaign
from hybridnav.campaign.spec import Campaign, parse_campaign
from hybridnav.campaign.store import read_rows
from hybridnav.control.registry import family_names

EXTENT = 8.0
CONTROLLERS: list[dict[str, object]] = [
    {"type": "hybrid_convex_2d"},
    {"type": "apf"},
    {"type": "separating_hyperplane"},
    {
        "type": "navigation_function",
        "params": {"kappa": 8.0, "workspace_disk": {"center": [0.0, 0.0], "radius": 12.0}},
    },
]


def campaign(
    controllers: list[dict[str, object]], count: int, per_world: int, seed: int
) -> Campaign:
    spec = {
        "name": "bench",
        "robot": {"radius": 0.2},
        "simulation": {"t_max": 60.0, "dt": 0.01},
        "worlds": [
            {
                "name": "disks",
                "kind": "convex_2d",
                "count": count,
                "seed": seed,
                "params": {"n_obstacles": 6, "extent": EXTENT, "shapes": ["disk"]},
                "starts": {"per_world": per_world, "clearance": 0.5, "min_distance": 2.0},
            }
        ],
        "controllers": controllers,
    }
    return parse_campaign(yaml.safe_dump(spec, sort_keys=False), "bench.yaml")


def timed(c: Campaign, out: Path, executor: object, chunk_size: int) -> float:
    t0 = time.perf_counter()
    res = run_campaign(c, out, executor=executor, chunk_size=chunk_size)
    assert res.ran == res.planned
    return time.perf_counter() - t0


def main() -> None:
    ctrls = [c for c in CONTROLLERS if c["type"] in family_names()]
    missing = [str(c["type"]) for c in CONTROLLERS if c["type"] not in family_names()]
    print(f"cores available: {available_cores()}")
    if missing:
        print(f"not registered in this version (skipped): {', '.join(missing)}")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        # warm-up: numba kernels loaded, worlds cached
        timed(campaign(ctrls, 1, 1, 99), root / "warm", InProcessExecutor(), 1)
        print("episodes per second per core (same 4 worlds × 3 starts, in-process):")
        print(f"  {'controller':24s} {'episodes':>8s} {'wall [s]':>9s} {'ep/s':>7s}  outcomes")
        for c in ctrls:
            camp = campaign([c], 4, 3, 0)
            out = root / f"one-{c['type']}"
            wall = timed(camp, out, InProcessExecutor(), 2)
            t = read_rows(out)
            n = len(t["status"])
            outcomes = ", ".join(
                f"{s} {int((t['status'] == s).sum())}" for s in sorted(set(t["status"]))
            )
            print(f"  {c['type']!s:24s} {n:8d} {wall:9.2f} {n / wall:7.2f}  {outcomes}")

        # speed-up of the local pool, 1 -> 2 workers, on the hybrid controller's episodes
        hybrid: list[dict[str, object]] = [{"type": "hybrid_convex_2d"}]
        n_worlds, per_world = 12, 4
        big = campaign(hybrid, n_worlds, per_world, 500)
        walls = {}
        for n_workers in (1, 2):
            with LocalPoolExecutor(n_workers) as pool:
                # spawn the workers and load the kernels before timing
                timed(campaign(hybrid, 3 * n_workers, 1, 900), root / f"w{n_workers}", pool, 1)
                walls[n_workers] = timed(big, root / f"pool{n_workers}", pool, 2)
        n = n_worlds * per_world
        print(f"local pool, {n} hybrid episodes (chunks of 2):")
        for k, w in walls.items():
            print(f"  {k} worker{'s' if k > 1 else ' '}: {w:6.2f} s  {n / w:6.2f} ep/s")
        print(f"  speed-up 1 -> 2 workers: {walls[1] / walls[2]:.2f}x")


if __name__ == "__main__":
    main()
