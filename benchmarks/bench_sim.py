"""Benchmark: the physics simulation (the ``sim`` extra) — physics steps per second, one
360-beam MuJoCo LiDAR scan against the exact caster, and the Fig. 4.20 run (simulated
seconds per wall-clock second).

Run: ``python benchmarks/bench_sim.py``.  Prints a note and exits 0 when MuJoCo is not
installed.  Numbers are for this process on one core; the first (compiling) calls are
left out.
"""

from __future__ import annotations

import time
from typing import Any

from hybridnav.sim import mujoco_available


def main() -> None:
    if not mujoco_available():
        print("bench_sim: MuJoCo (the 'sim' extra) is not installed; nothing measured")
        return
    from hybridnav.scenario import load_scenario
    from hybridnav.sensors.lidar2d import Lidar2D
    from hybridnav.sim.run import PhysicsSim
    from hybridnav.sim.runner import run_physics_scenario

    scenario = load_scenario("fig4-20")
    x0 = scenario.starts_centered[0]
    spec = Lidar2D(range=1.0, resolution_deg=1.0)
    sim = PhysicsSim(scenario.world, (x0[0], x0[1], 0.0), spec)
    print(f"model: {sim.model.ngeom} geoms, {sim.model.nbody} bodies, timestep 5 ms")
    sim.command(0.1, 0.5)
    sim.step(10)
    n = 4000
    t = time.perf_counter()
    sim.step(n)
    dt = time.perf_counter() - t
    print(f"physics: {n / dt:,.0f} steps/s ({1e6 * dt / n:.1f} µs per 5 ms step)")
    sim.scan()
    reps = 500
    t = time.perf_counter()
    for _ in range(reps):
        sim.scan()
    t_mj = (time.perf_counter() - t) / reps
    pose = sim.odometry()
    spec.scan(scenario.world.scene, pose[:2], pose[2])
    t = time.perf_counter()
    for _ in range(reps):
        spec.scan(scenario.world.scene, pose[:2], pose[2])
    t_ex = (time.perf_counter() - t) / reps
    print(f"LiDAR scan, 360 beams: MuJoCo {1e6 * t_mj:.0f} µs, exact caster {1e6 * t_ex:.0f} µs")
    run_physics_scenario(scenario, keep_records=False)  # warm-up (numba, perception)
    t = time.perf_counter()
    result = run_physics_scenario(scenario, keep_records=False)
    wall = time.perf_counter() - t
    run = result.runs[0]
    print(
        f"fig4-20: {run.status} in {run.time:.1f} s simulated, {run.contacts} contacts, "
        f"{wall:.2f} s wall ({run.time / wall:.0f}× real time, "
        f"{run.steps / wall:,.0f} physics steps/s with the loop)"
    )
    # the controller's share: time UnicycleController.step inside the same run
    from hybridnav.control.unicycle import UnicycleController

    plain = UnicycleController.step
    spent: list[float] = []

    def timed(self: UnicycleController, *args: Any) -> Any:
        t0 = time.perf_counter()
        out = plain(self, *args)
        spent.append(time.perf_counter() - t0)
        return out

    setattr(UnicycleController, "step", timed)  # noqa: B010 - time the real method
    try:
        run_physics_scenario(scenario, keep_records=False)
    finally:
        setattr(UnicycleController, "step", plain)  # noqa: B010
    spent.sort()
    print(
        f"controller step in the loop (observe the scan + jump test + (4.44)-(4.48)): "
        f"median {1e6 * spent[len(spent) // 2]:.0f} µs, max {1e6 * spent[-1]:.0f} µs "
        f"over {len(spent)} updates"
    )


if __name__ == "__main__":
    main()
