"""Use hybridnav as a library: a world, the chapter-3 controller, one run, one figure.

Run: ``python examples/library_quickstart.py [OUT_DIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from hybridnav.control.convex2d import ConvexState, HybridConvex2D, params_for_start
from hybridnav.geometry import Box, Disk, Ellipse, Polygon
from hybridnav.perception import MapPerception
from hybridnav.runner import run_start
from hybridnav.world import World


def main(out_dir: Path) -> None:
    # The target is the origin; obstacles are convex and more than 2r apart (Assumption 3.1).
    world = World(
        (
            Disk((-6.0, 0.3), 1.2),
            Ellipse((-11.0, -1.0), (1.5, 0.6), 0.4),
            Polygon([(-16.0, -1.0), (-14.5, -1.5), (-14.0, 1.0), (-15.5, 1.5)]),
            Box((-3.0, 2.0), (-1.5, 4.0)),
        )
    )
    start = (-20.0, 0.0)
    # Every parameter not given is derived from the world by the thesis's rules.
    params = params_for_start(world, radius=0.3, safety_margin=0.1,
                              overrides={"gamma": 0.35}, start=start)
    print(f"ra = {params.ra:.2f}, γ = {params.gamma}, γs = {params.gamma_s}, "
          f"γa = {params.gamma_a}, s = {params.s}")

    run = run_start(world, params, start, t_max=300.0)
    print(f"{run.status} after {run.time:.1f} s, {run.jumps} jumps, "
          f"min clearance {run.min_clearance:.3f} m, path {run.path_length:.1f} m")

    # The same controller, one step at a time, as a robot would call it.
    controller = HybridConvex2D(params)
    perception = MapPerception(world)
    x, q = np.array(start), ConvexState()
    for _ in range(3):
        u, q = controller.step(x, q, perception)
        x = x + 0.1 * np.array(u)
    print(f"three control steps of 0.1 s: x = {x.round(3)}, mode m = {q.m}")

    from hybridnav.viz import new_figure, plot_trajectories

    fig = new_figure(9, 4.5)
    ax = fig.add_subplot()
    plot_trajectories(ax, world, [run], params)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "library-quickstart.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("hybridnav-out"))
