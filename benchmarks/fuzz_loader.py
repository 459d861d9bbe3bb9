"""The scenario-loader fuzz at scale: N mutated shipped scenarios, each loaded in a worker
process with a time limit.

    nice -n 10 python benchmarks/fuzz_loader.py --count 100000 [--check] [--seed 0]

The mutations are those of ``tests/test_scenario_fuzz.py`` (driven here by
``random.Random(seed + i)`` for example i).  Each example must give a Scenario or a
``ScenarioError`` with a key (``hybridnav check``/``run`` exit 2); ``--check`` also
computes what ``hybridnav check`` prints for every file that loads (the controller's
report), where a ``ParameterError`` is also a refusal; ``--run T`` also runs every file
that loads, its horizon cut to T simulated seconds (``hybridnav run``: any status is
fine, an exception other than a ``HybridnavError`` is not).  A worker that takes longer than
``--limit`` seconds on one example is killed and the example counted as over the limit.
Prints the counts of outcomes, every uncaught exception (with the seed that reproduces
it), every example over the limit, and the total time; exit status 1 when there is any.
"""

from __future__ import annotations

import argparse
import importlib.util
import multiprocessing as mp
import random
import sys
import time
import traceback
from collections import Counter
from multiprocessing.connection import Connection
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


def _fuzz_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "scenario_fuzz", ROOT / "tests" / "test_scenario_fuzz.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _worker(conn: Connection, check: bool, run: float | None) -> None:
    """Load mutated scenarios for the seeds received; send back (outcome, seconds, detail)."""
    from hybridnav.errors import HybridnavError, ScenarioError
    from hybridnav.scenario import parse_scenario

    fuzz = _fuzz_module()
    texts = fuzz.TEXTS
    cli: Any = None
    if check:
        from hybridnav import cli
    while True:
        seed = conn.recv()
        if seed is None:
            return
        name, text = fuzz.mutated_scenario(texts, random.Random(seed))
        t0 = time.perf_counter()
        try:
            try:
                sc = parse_scenario(text, "fuzz.yaml")
            except ScenarioError as e:
                bad = not e.key or "Self-intersection" in e.rule or "GEOS" in e.rule
                outcome = "bad-message" if bad else "refused"
                conn.send((outcome, time.perf_counter() - t0, f"{name}: {e}"))
                continue
            if check:
                try:
                    cli._check_report(sc)
                except HybridnavError as e:
                    conn.send(("refused-by-check", time.perf_counter() - t0, f"{name}: {e}"))
                    continue
            if run is not None:
                import dataclasses

                from hybridnav.runner import run_scenario

                sim = dataclasses.replace(sc.simulation, t_max=min(sc.simulation.t_max, run))
                try:
                    run_scenario(dataclasses.replace(sc, simulation=sim))
                except HybridnavError as e:
                    conn.send(("refused-by-run", time.perf_counter() - t0, f"{name}: {e}"))
                    continue
            conn.send(("ok", time.perf_counter() - t0, name))
        except Exception as e:  # what the fuzz is looking for
            tb = traceback.format_exception(type(e), e, e.__traceback__)
            where = "".join(tb[-3:])[-600:]
            conn.send(("uncaught", time.perf_counter() - t0, f"{name}: {e!r}\n{where}"))


class _Pool:
    """One worker process, restarted after a kill."""

    def __init__(self, check: bool, run: float | None) -> None:
        self.check = check
        self.run_seconds = run
        self._start()

    def _start(self) -> None:
        self.conn, child = mp.Pipe()
        self.proc = mp.Process(
            target=_worker, args=(child, self.check, self.run_seconds), daemon=True
        )
        self.proc.start()

    def run(self, seed: int, limit: float) -> tuple[str, float, str]:
        t0 = time.perf_counter()
        self.conn.send(seed)
        if self.conn.poll(limit + 60.0 if seed < 0 else limit):
            try:
                out: tuple[str, float, str] = self.conn.recv()
                return out
            except EOFError:
                pass
        dead = not self.proc.is_alive()
        self.proc.kill()
        self.proc.join()
        self._start()
        kind = "crashed" if dead else "over-limit"
        return kind, time.perf_counter() - t0, f"worker {'died' if dead else 'killed'}"

    def close(self) -> None:
        self.conn.send(None)
        self.proc.join(5)
        if self.proc.is_alive():
            self.proc.kill()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0, help="example i uses seed + i")
    ap.add_argument("--limit", type=float, default=10.0, help="seconds per example")
    ap.add_argument("--check", action="store_true", help="also the report of hybridnav check")
    ap.add_argument(
        "--run",
        type=float,
        default=None,
        metavar="T",
        help="also run what loads, for T simulated seconds",
    )
    ap.add_argument("--progress", type=int, default=5000, help="print counts every N examples")
    args = ap.parse_args(argv)
    pool = _Pool(args.check, args.run)
    pool.run(-1, args.limit)  # warm up: imports and numba compilation, not timed
    counts: Counter[str] = Counter()
    problems: list[str] = []
    slowest = (0.0, 0)
    t0 = time.perf_counter()
    for i in range(args.count):
        seed = args.seed + i
        outcome, seconds, detail = pool.run(seed, args.limit)
        if outcome not in ("crashed", "over-limit") and seconds > args.limit:
            outcome = "over-limit"
        counts[outcome] += 1
        slowest = max(slowest, (seconds, seed))
        if outcome in ("uncaught", "crashed", "over-limit", "bad-message"):
            problems.append(f"seed {seed}: {outcome} after {seconds:.2f} s: {detail}")
            print(problems[-1], flush=True)
        if args.progress and (i + 1) % args.progress == 0:
            print(f"{i + 1} examples, {time.perf_counter() - t0:.0f} s: {dict(counts)}", flush=True)
    pool.close()
    total = time.perf_counter() - t0
    print(f"examples: {args.count} (seeds {args.seed}..{args.seed + args.count - 1})")
    for k in (
        "ok",
        "refused",
        "refused-by-check",
        "refused-by-run",
        "uncaught",
        "bad-message",
        "crashed",
        "over-limit",
    ):
        print(f"  {k}: {counts.get(k, 0)}")
    print(f"uncaught exceptions: {counts['uncaught'] + counts['crashed']}")
    print(f"inputs over {args.limit:g} s: {counts['over-limit']}")
    print(f"slowest example: {slowest[0]:.2f} s (seed {slowest[1]})")
    print(f"total time: {total:.0f} s ({1000 * total / max(1, args.count):.1f} ms per example)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
