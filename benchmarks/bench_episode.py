"""Benchmark: whole episodes, compiled (hybridnav.hybrid.compiled) against the Python solver.

Run: ``python benchmarks/bench_episode.py [NAME ...]``.  For each map-based shipped
scenario (default: one per compiled family) it runs every start on the Python reference
(``HYBRIDNAV_ENGINE=python``) and on the compiled episode, checks that they agree
(statuses, steps, jumps), and prints the CPU time per integration step of each and their
ratio.  The compiled one is timed after a warm-up run, so compilation (once per
installation, cached) is not in it.
"""

from __future__ import annotations

import os
import sys
import time

from hybridnav.hybrid.compiled import ENGINE_ENV
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import load_scenario

DEFAULT = ("fig3-7", "fig1-3-hybrid", "fig4-16-map", "u-trap", "fig5-4", "fig5-6")


def _timed(name: str, engine: str, repeats: int) -> tuple[ScenarioResult, float]:
    os.environ[ENGINE_ENV] = engine
    sc = load_scenario(name)
    result = run_scenario(sc)  # warm-up: compile / load the kernels
    best = float("inf")
    for _ in range(repeats):
        t0 = time.process_time()
        result = run_scenario(sc)
        best = min(best, time.process_time() - t0)
    return result, best


def main(names: list[str]) -> None:
    head = ("scenario", "steps", "python µs/step", "compiled µs/step", "ratio")
    print(f"{head[0]:<16} {head[1]:>8} {head[2]:>15} {head[3]:>17} {head[4]:>7}")
    for name in names or DEFAULT:
        ref, t_ref = _timed(name, "python", 2)
        com, t_com = _timed(name, "compiled", 3)
        for a, b in zip(ref.runs, com.runs, strict=True):
            if (a.status, a.steps, a.jumps) != (b.status, b.steps, b.jumps):
                raise SystemExit(f"{name}: compiled and reference runs differ: {a} / {b}")
        steps = sum(r.steps for r in ref.runs)
        print(
            f"{name:<16} {steps:>8} {t_ref / steps * 1e6:>15.2f} {t_com / steps * 1e6:>17.2f} "
            f"{t_ref / t_com:>6.1f}×"
        )
    os.environ.pop(ENGINE_ENV, None)


if __name__ == "__main__":
    main(sys.argv[1:])
