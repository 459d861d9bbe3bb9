"""Benchmark: one unicycle (Turtlebot3) control step, from the reshaped map and from a scan.

Run: ``python benchmarks/bench_unicycle.py``.  Prints µs per
:meth:`UnicycleController.step` (observation, jump-set test, u_mod with the band-keeping
field (4.44), the mapping (4.47)–(4.48)) on the world of the shipped
``fig4-20-kinematic`` scenario (Turtlebot3 Burger, rs = 0.03, α = 0.3):

- map-based: :class:`ReshapedMapPerception` on M(O_W, α), in move-to-target mode and in
  avoidance;
- sensor-based: a 360-beam, 1° scan of Rs = 1 m handed to :class:`RingScanPerception`
  (cast once outside the timing, then also timed alone), on a straight face and where
  the ring spans the gap between the two fused obstacles;

the bare mapping (4.47)–(4.48), and the wall time of the whole scenario run.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from hybridnav.control.nonconvex2d import HybridNonconvex2D, NonconvexState, params_for_start
from hybridnav.control.unicycle import UnicycleController, UnicycleParams, velocity_mapping
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.ring2d import RingScanPerception
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.sensors.lidar2d import Lidar2D


def per_call_us(fn: Callable[[], object], n: int = 5_000, batches: int = 5) -> float:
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
    sc = load_scenario("fig4-20-kinematic")
    world = sc.world
    start = sc.starts_centered[0]
    over = dict(sc.controller_params)
    params = params_for_start(world, sc.radius, sc.safety_margin, over, start)
    assert params.reshaped is not None
    uc = UnicycleController(HybridNonconvex2D(params), UnicycleParams())
    per = ReshapedMapPerception(params.reshaped)
    q0 = NonconvexState(0, (float(start[0]), float(start[1])))
    q1 = NonconvexState(1, (float(start[0]), float(start[1])))
    ra = params.ra
    face = np.array((-1.8 - ra - 0.08, 0.3, 1.6))  # left face of O1, in the band
    gap = np.array((-1.8 - ra - 0.08, 1.07, 1.6))  # beside the 0.35 m gap O1–O2
    points = {
        "move-to-target, m = 0": (np.array((-3.2, 0.5, 0.0)), q0),
        "avoiding, m = 1": (face, q1),
    }
    print("unicycle control step (observe + jump test + u_mod + (4.47)-(4.48)), µs per call")
    for label, (pose, q) in points.items():

        def step(pose: np.ndarray = pose, q: NonconvexState = q) -> object:
            return uc.step(pose, q, per)

        print(f"  map,  {label:<27} {per_call_us(step):8.2f}")

    lidar = Lidar2D(range=1.0, resolution_deg=1.0)
    ring = RingScanPerception(params.r, params.rs, params.gamma)
    scene = world.scene
    for label, pose in (("straight face, m = 1", face), ("ring across the gap, m = 1", gap)):
        scan = lidar.scan(scene, pose[:2], heading=float(pose[2]))

        class Fixed:
            def observe(self, x: np.ndarray, scan: object = scan, th: float = pose[2]) -> object:
                return ring.observe_scan(scan, x, th)  # type: ignore[arg-type]

        fixed = Fixed()

        def scan_step(pose: np.ndarray = pose, fixed: Fixed = fixed) -> object:
            return uc.step(pose, q1, fixed)  # type: ignore[arg-type]

        def cast(pose: np.ndarray = pose) -> object:
            return lidar.scan(scene, pose[:2], heading=float(pose[2]))

        print(
            f"  scan, {label:<27} {per_call_us(scan_step, n=1000):8.2f}"
            f"   (+ ray casting the scan: {per_call_us(cast, n=1000):.2f})"
        )

    p = UnicycleParams()

    def mapping() -> object:
        return velocity_mapping(0.4, (0.3, -0.2), p)

    print(f"  velocity mapping (4.47)-(4.48) alone    {per_call_us(mapping, n=20_000):8.2f}")

    t0 = time.perf_counter()
    res = run_scenario(sc)
    wall = time.perf_counter() - t0
    steps = sum(r.steps for r in res.runs)
    print(
        f"scenario fig4-20-kinematic (LiDAR, 5 Hz): {steps} integration steps, "
        f"{res.runs[0].time:.1f} s simulated in {wall:.2f} s, all reached: {res.all_reached}"
    )


if __name__ == "__main__":
    main()
