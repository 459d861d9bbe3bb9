"""Benchmark: one chapter-4 control step, from the reshaped map and from a LiDAR scan.

Run: ``python benchmarks/bench_nonconvex.py``.  Prints µs per control step (observation,
jump-set test, flow map) of :class:`HybridNonconvex2D` on the Fig. 4.16-like world
``fig4-16-map`` (or, if that scenario is missing, a U-trap world):

- map-based: :class:`ReshapedMapPerception` on M(O_W, α), far from obstacles, in the
  band in move-to-target mode, and in avoidance;
- sensor-based: the 360-beam, 1° scan handed to :class:`RingScanPerception` (the scan
  itself is cast once outside the timing), on a straight face (one ring contact) and in
  a concave corner (the ring wedged against two faces);

and the wall time of the whole ``u-trap`` run from the map and from the LiDAR.  The two
scan steps are timed as the minimum over batches (the machine may be shared) and their
ratio printed: issue 13 asks the wedged-corner step for at most 3× the straight face.

``python benchmarks/bench_nonconvex.py --check N`` instead compares the wedged-ring search
with the plain enumeration ``_exhaustive`` on the first N generated scans of
``tests/perception/test_ring2d_search.py`` (the test runs 120 of them).
"""

from __future__ import annotations

import importlib.util
import math
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from hybridnav.control.nonconvex2d import HybridNonconvex2D, NonconvexState, params_for_start
from hybridnav.geometry import Polygon
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.ring2d import RingScanPerception
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World


def per_call_us(
    fn: Callable[[], object], n: int = 5_000, batches: int = 5, best: bool = False
) -> float:
    """Median (or, with ``best``, minimum) over batches of the mean time per call, in µs."""
    fn()
    out = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        out.append((time.perf_counter() - t0) / n * 1e6)
    return min(out) if best else statistics.median(out)


def check_against_enumeration(n: int) -> None:
    """The wedged-ring search against ``_exhaustive`` on n generated scans."""
    from hybridnav.perception.ring2d import _exhaustive, _ring_center_kernel

    path = Path(__file__).resolve().parents[1] / "tests" / "perception" / "test_ring2d_search.py"
    spec = importlib.util.spec_from_file_location("test_ring2d_search", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    counts: dict[int, int] = {}
    over = 0.0
    under = 0.0
    bad = 0
    only_search = 0
    for seed in range(n):
        case, _kind = mod.generated_scan(seed)
        cx, cy, _, status = _ring_center_kernel(*case)
        counts[status] = counts.get(status, 0) + 1
        if status not in (2, 3):
            continue
        x1, x2, vr, tol = case[5], case[6], case[8], case[9]
        qx, qy, qr = mod.returns(case)
        ex, ey, _, est = _exhaustive(qx, qy, qr, len(qx), x1, x2, vr, (vr - tol) ** 2,
                                     float(qr.min()))
        if status == 3:
            bad += est != 3
            continue
        gap = min(math.hypot(a - cx, b - cy) for a, b in zip(qx, qy, strict=True))
        t = math.hypot(cx - x1, cy - x2)
        if gap < vr - tol - 1e-12 or not t < vr:
            bad += 1
        elif est == 3:
            only_search += 1  # an arc end the enumeration does not try
        else:
            te = math.hypot(ex - x1, ey - x2)
            over = max(over, t - te)
            under = max(under, te - t)
    print(f"{n} generated scans, statuses {dict(sorted(counts.items()))}: failures "
          f"(status 3 where the enumeration finds a centre, or c* not admissible) {bad}; "
          f"a wedged centre the enumeration does not find {only_search}; wedged c* farther "
          f"than the enumeration's by at most {over:.3g} m, nearer by at most {under:.3g} m")


U = Polygon(
    [(-5, -2.5), (-1.5, -2.5), (-1.5, 2.5), (-5, 2.5), (-5, 1.8), (-2.2, 1.8),
     (-2.2, -1.8), (-5, -1.8)]
)


def main() -> None:
    world = World((U,))
    params = params_for_start(world, 0.3, 0.1, {"alpha": 0.8, "epsilon": 0.1}, (-8.0, 0.0))
    assert params.reshaped is not None
    ctrl = HybridNonconvex2D(params)
    per = ReshapedMapPerception(params.reshaped)
    q0 = NonconvexState(0, (-8.0, 0.0))
    q1 = NonconvexState(1, (-8.0, 0.0))
    points = {
        "far from obstacles": (np.array((-8.0, 0.0)), q0),
        "in the band, m = 0": (np.array((-2.65, 0.3)), q0),
        "avoiding, m = 1": (np.array((-2.7, 1.2)), q1),
    }
    print("chapter-4 control step (observe + jump-set test + flow), µs per call")
    for label, (x, q) in points.items():

        def step(x: np.ndarray = x, q: NonconvexState = q) -> object:
            return ctrl.step(x, q, per)

        print(f"  map,  {label:<22} {per_call_us(step):8.2f}")

    lidar = Lidar2D(range=3.0, resolution_deg=1.0)
    ring = RingScanPerception(0.3, 0.1, params.gamma)
    scene = world.scene
    scan_us: list[float] = []
    for label, x, q in (
        ("straight face, m = 1", np.array((-2.7, 0.0)), q1),
        ("concave corner, m = 1", np.array((-2.65, 1.3)), q1),
    ):
        scan = lidar.scan(scene, x)

        class Fixed:
            def observe(self, x: np.ndarray, scan: object = scan) -> object:
                return ring.observe_scan(scan, x)  # type: ignore[arg-type]

        fixed = Fixed()

        def scan_step(x: np.ndarray = x, q: NonconvexState = q, fixed: Fixed = fixed) -> object:
            return ctrl.step(x, q, fixed)  # type: ignore[arg-type]

        def cast(x: np.ndarray = x) -> object:
            return lidar.scan(scene, x)

        us = per_call_us(scan_step, n=300, batches=30, best=True)
        scan_us.append(us)
        print(f"  scan, {label:<22} {us:8.2f}"
              f"   (+ ray casting the scan: {per_call_us(cast, n=1000):.2f})")
    print(f"  wedged corner / straight face: {scan_us[1] / scan_us[0]:.2f}x (issue 13: <= 3x)")

    from hybridnav.runner import run_scenario
    from hybridnav.scenario import load_scenario

    for name in ("u-trap", "fig4-16-map"):
        try:
            sc = load_scenario(name)
        except Exception as e:  # a scenario not shipped in this version
            print(f"  ({name}: {e})")
            continue
        t0 = time.perf_counter()
        res = run_scenario(sc)
        wall = time.perf_counter() - t0
        steps = sum(r.steps for r in res.runs)
        print(f"scenario {name}: {len(res.runs)} runs, {steps} steps in {wall:.2f} s "
              f"({wall / max(steps, 1) * 1e6:.1f} µs per step), all reached: {res.all_reached}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        check_against_enumeration(int(sys.argv[2]))
    else:
        main()
