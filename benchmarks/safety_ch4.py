"""Chapter 4 from a noisy LiDAR: Theorem 4.1's claims measured on generated worlds.

Two families of runs, every one accepted by the scenario loader first (the YAML of the
run goes through :func:`hybridnav.scenario.parse_scenario`; a refused start is counted
as ``refused`` and not run), then simulated from a :class:`~hybridnav.sensors.lidar2d.
Lidar2D` with range noise σ and dropped beams (``dropout``), both seeded per run:

- ``unicycle``: the Fig. 4.20 settings (§4.7.1; Turtlebot3 Burger r = 0.105, rs = 0.03,
  α = 0.3, γ = 0.16, γs = 0.12, ε = 0.12, κs = κr = 1, LiDAR 1 m at 1°, 5 Hz) on
  generated non-convex worlds of about 4 m × 4 m, starts uniform in V_ra (a third of
  them inside the γ-band, where the start rule matters) at uniform headings;
- ``integrator``: the single integrator (r = 0.2, rs = 0.1, α = 0.8, the defaults of
  :func:`~hybridnav.control.nonconvex2d.params_for_start`, ε = 0.1) on the worlds of the
  Theorem 4.1 property test (12 m × 12 m, 5 obstacles), LiDAR 3 m at 1°, 10 Hz, the
  speed bound drawn in [0.5, 0.99] × the largest the control-period rule accepts.

Per run: collision (true world), min clearance − rs, hit-point decrease violations
(‖h_{k+1}‖ > ‖h_k‖ − ε + 1e-6), "left the band" exits (m ≠ 0 → 0 without ε progress
and outside B_δ(0)), zeno, arrival.  Usage (one worker process, niced)::

    nice -n 10 python benchmarks/safety_ch4.py unicycle --runs 1000
    nice -n 10 python benchmarks/safety_ch4.py integrator --runs 1000 --json out.json
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import yaml

KINDS = ("unicycle", "integrator")


@dataclass(frozen=True)
class Outcome:
    """What one run measured (``refused``: the loader refused it, with ``reason``)."""

    kind: str
    seed: int
    refused: bool
    reason: str = ""
    status: str = ""
    collided: bool = False
    clearance_minus_rs: float = math.inf
    decrease_violations: int = 0
    left_band: int = 0
    hit_points: int = 0
    jumps: int = 0
    wall_time_s: float = 0.0


def _world_yaml(world: Any) -> dict[str, Any]:
    doc: dict[str, Any] = {
        "obstacles": [
            {"polygon": [[float(a), float(b)] for a, b in o.vertices]} for o in world.obstacles
        ]
    }
    if world.workspace is not None:
        box = world.workspace.shape
        doc["workspace"] = {"box": {"min": list(box.min), "max": list(box.max)}}
    return doc


def _band_start(
    rng: np.random.Generator, world: Any, alpha: float, ra: float, gamma: float
) -> tuple[float, float] | None:
    """A start in V_ra within the γ-band of the modified obstacles (None if none drawn)."""
    from hybridnav.campaign.worlds_nonconvex import random_start_points
    from hybridnav.control.nonconvex2d import reshaped_world

    rw = reshaped_world(world, alpha)
    for _ in range(200):
        s = random_start_points(rng, world, 1, alpha, ra, min_target_distance=1.0)[0]
        if rw.distance(float(s[0]), float(s[1])) <= ra + gamma:
            return (float(s[0]), float(s[1]))
    return None


def case(kind: str, seed: int) -> tuple[dict[str, Any], Any]:
    """(scenario document, world) of run ``seed`` of ``kind``."""
    from hybridnav.campaign.worlds_nonconvex import (
        random_nonconvex_world_2d,
        random_start_points,
    )

    rng = np.random.default_rng([7, KINDS.index(kind), seed])
    if kind == "unicycle":
        alpha, r, rs, gamma = 0.3, 0.105, 0.03, 0.16
        ra = r + rs
        world = random_nonconvex_world_2d(
            rng, alpha, ra, n_obstacles=4, extent=2.0, size=(0.4, 0.9), bounded=bool(seed % 2)
        )
        start = _band_start(rng, world, alpha, ra, gamma) if rng.random() < 1 / 3 else None
        if start is None:
            s = random_start_points(rng, world, 1, alpha, ra, min_target_distance=1.0)[0]
            start = (float(s[0]), float(s[1]))
        doc: dict[str, Any] = {
            "name": f"safety-ch4-unicycle-{seed}",
            "robot": {
                "radius": r,
                "start": list(start),
                "model": "unicycle",
                "heading_deg": float(rng.uniform(-180.0, 180.0)),
                "max_speed": 0.15,
                "max_turn_rate": 2.84,
            },
            "controller": {
                "type": "hybrid_nonconvex_2d",
                "safety_margin": rs,
                "alpha": alpha,
                "gamma": gamma,
                "gamma_s": 0.12,
                "epsilon": 0.12,
                "kappa_s": 1.0,
                "kappa_r": 1.0,
            },
            "sensing": {"type": "lidar", "range": 1.0, "resolution_deg": 1.0, "seed": seed},
            "simulation": {"t_max": 300.0, "control_rate": 5.0},
        }
    else:
        alpha, r, rs = 0.8, 0.2, 0.1
        ra = r + rs
        world = random_nonconvex_world_2d(
            rng, alpha, ra, n_obstacles=5, extent=6.0, bounded=bool(seed % 2)
        )
        s = random_start_points(rng, world, 1, alpha, ra, min_target_distance=4.0)[0]
        gamma = 0.5 * (alpha - ra)
        limit = min(0.5 * gamma, 0.5 * gamma) * 10.0  # min(γs, γ − γs)·rate, γs = γ/2
        doc = {
            "name": f"safety-ch4-integrator-{seed}",
            "robot": {
                "radius": r,
                "start": [float(s[0]), float(s[1])],
                "max_speed": float(limit * rng.uniform(0.5, 0.99)),
            },
            "controller": {
                "type": "hybrid_nonconvex_2d",
                "safety_margin": rs,
                "alpha": alpha,
                "epsilon": 0.1,
            },
            "sensing": {"type": "lidar", "range": 3.0, "resolution_deg": 1.0, "seed": seed},
            "simulation": {"t_max": 300.0, "control_rate": 10.0},
        }
    doc.update(_world_yaml(world))
    return doc, world


def run_one(kind: str, seed: int, sigma: float, dropout: float) -> Outcome:
    """Load run ``seed`` of ``kind`` through the loader, then simulate it from the LiDAR."""
    from hybridnav.assembly import smoothing_beams
    from hybridnav.control.registry import family
    from hybridnav.errors import ScenarioError
    from hybridnav.perception.scan2d import SimulatedScanPerception
    from hybridnav.runner import run_family_start, run_unicycle_start
    from hybridnav.scenario import parse_scenario
    from hybridnav.sensors.lidar2d import Lidar2D

    t0 = time.perf_counter()
    doc, _ = case(kind, seed)
    doc["sensing"]["noise_std"] = sigma
    try:
        sc = parse_scenario(yaml.safe_dump(doc), f"{kind}-{seed}.yaml")
    except ScenarioError as e:
        return Outcome(kind, seed, True, f"{e.key}: {e.rule}"[:300])
    fam = family(sc.controller_type)
    x0 = sc.starts_centered[0]
    overrides = fam.overrides_for(sc.controller_params, "lidar", sigma)
    p = fam.params_for_start(sc.world, sc.radius, sc.safety_margin, overrides, x0)
    sens = sc.sensing
    assert sens.range is not None and sens.resolution_deg is not None
    lidar = Lidar2D(
        range=sens.range, resolution_deg=sens.resolution_deg, noise_std=sigma, dropout=dropout
    )
    scan = fam.scan_perception(p, smoothing_beams(sens.smoothing_beams, sens.noise_std))  # type: ignore[misc]
    per = SimulatedScanPerception(sc.world, lidar, scan, np.random.default_rng([seed, 1]))
    common: dict[str, Any] = {
        "t_max": sc.simulation.t_max,
        "dt": sc.simulation.dt,
        "goal_tolerance": sc.simulation.goal_tolerance,
        "perception": per,
        "control_rate": sc.simulation.control_rate,
    }
    if sc.model == "unicycle":
        res = run_unicycle_start(
            fam, sc.world, p, x0, heading=sc.heading, unicycle=sc.unicycle, **common
        )
    else:
        res = run_family_start(fam, sc.world, p, x0, max_speed=sc.max_speed, **common)
    hits = [e.q_after.hit_point for e in res.arc.jumps if e.q_before.m == 0]
    norms = [math.hypot(*h) for h in hits]
    violations = sum(n1 > n0 - p.epsilon + 1e-6 for n0, n1 in itertools.pairwise(norms))
    left = 0
    for e in res.arc.jumps:
        if e.q_before.m != 0 and e.q_after.m == 0:
            xn = math.hypot(float(e.x[0]), float(e.x[1]))
            if xn > math.hypot(*e.q_before.hit_point) - p.epsilon + 1e-6 and xn > p.delta:
                left += 1
    clr = res.min_clearance - p.rs
    return Outcome(
        kind,
        seed,
        False,
        status=res.status,
        collided=res.status == "collision" or res.min_clearance < 0.0,
        clearance_minus_rs=float(clr),
        decrease_violations=int(violations),
        left_band=left,
        hit_points=len(hits),
        jumps=res.jumps,
        wall_time_s=time.perf_counter() - t0,
    )


def _run(args: tuple[str, int, float, float]) -> Outcome:
    return run_one(*args)


def summarise(outcomes: list[Outcome], tol: float = 1e-3) -> dict[str, Any]:
    """Counts over the runs the loader accepted."""
    ran = [o for o in outcomes if not o.refused]
    worst = min((o.clearance_minus_rs for o in ran), default=math.inf)
    return {
        "runs": len(outcomes),
        "refused": len(outcomes) - len(ran),
        "ran": len(ran),
        "collisions": sum(o.collided for o in ran),
        "clearance_below_rs_minus_tol": sum(o.clearance_minus_rs < -tol for o in ran),
        "worst_clearance_minus_rs": worst,
        "worst_seed": min(ran, key=lambda o: o.clearance_minus_rs).seed if ran else None,
        "decrease_violations": sum(o.decrease_violations for o in ran),
        "runs_with_decrease_violation": sum(o.decrease_violations > 0 for o in ran),
        "left_band_exits": sum(o.left_band for o in ran),
        "zeno": sum(o.status == "zeno" for o in ran),
        "reached": sum(o.status == "reached" for o in ran),
        "statuses": {s: sum(o.status == s for o in ran) for s in sorted({o.status for o in ran})},
        "runs_with_2_hit_points": sum(o.hit_points >= 2 for o in ran),
        "cpu_s": sum(o.wall_time_s for o in ran),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kind", choices=KINDS)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--first", type=int, default=0, help="first seed")
    ap.add_argument("--sigma", type=float, default=0.01)
    ap.add_argument("--dropout", type=float, default=0.01)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", help="write every outcome and the summary here")
    a = ap.parse_args(argv)
    if not (0 < a.runs <= 100_000 and 1 <= a.workers <= 2):
        ap.error("--runs in (0, 100000], --workers 1 or 2")
    jobs = [(a.kind, s, a.sigma, a.dropout) for s in range(a.first, a.first + a.runs)]
    with ProcessPoolExecutor(max_workers=a.workers) as pool:
        outcomes = list(pool.map(_run, jobs, chunksize=8))
    summary = summarise(outcomes)
    bad = [asdict(o) for o in outcomes if o.collided or o.decrease_violations or o.left_band]
    print(json.dumps(summary, indent=1))
    for o in bad[:40]:
        print(json.dumps(o))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"summary": summary, "outcomes": [asdict(o) for o in outcomes]}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
