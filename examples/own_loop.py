"""Step a scenario in your own loop: the world, the robot and its LiDAR, one tick a call.

Run: ``python examples/own_loop.py [OUT_DIR]``.  The scenario is Fig. 4.19 (chapter 4,
a 360° LiDAR, the hit-point controller); every change of mode is printed as it happens,
and the path so far is drawn halfway and at the end.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from hybridnav.simulation import Simulation
from hybridnav.viz import MODE_LABELS


def main(out_dir: Path) -> None:
    sim = Simulation.from_scenario("fig4-19")
    print(f"{sim.scenario.name}: start {sim.position.round(3)}, one step = {sim.period} s")
    out_dir.mkdir(parents=True, exist_ok=True)

    # Your loop.  It is bounded by the ticks to t_max (the simulation also ends there).
    max_steps = math.ceil(sim.scenario.simulation.t_max / sim.period)
    mode = sim.mode
    halfway_drawn = False
    for _ in range(max_steps):
        if sim.done:
            break
        sim.step()
        obs = sim.observation  # what the controller read this tick (a LiDAR scan's answer)
        if sim.mode != mode:
            mode = sim.mode
            print(f"t = {sim.t:6.2f} s  x = {sim.position.round(3)}  now {MODE_LABELS[mode]}  "
                  f"(nearest obstacle {obs.d:.3f} m away)")
        if not halfway_drawn and sim.t >= 7.0:
            path = out_dir / "own-loop-halfway.png"
            sim.figure().savefig(path, dpi=100)
            print(f"wrote {path}")
            halfway_drawn = True

    result = sim.result()  # the fields of the `hybridnav run --json` entry
    print(f"{sim.status} at t = {sim.t:.2f} s after {sim.ticks} steps and {sim.j} jumps, "
          f"min clearance {result.min_clearance:.3f} m, path {result.path_length:.2f} m")
    path = out_dir / "own-loop.png"
    sim.figure().savefig(path, dpi=120)
    print(f"wrote {path}")

    # reset() starts over identically: the same seeds, the same path.
    end = sim.position.copy()
    sim.reset()
    sim.run()
    print(f"after reset() and run(): {sim.status}, same end point: "
          f"{bool((sim.position == end).all())}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("hybridnav-out"))
