"""Chapter 4 as a library: a U-shaped trap, obstacle reshaping, the hit-point controller.

Run: ``python examples/nonconvex_quickstart.py [OUT_DIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from hybridnav.control import nonconvex2d
from hybridnav.control.nonconvex2d import HybridNonconvex2D
from hybridnav.control.registry import family
from hybridnav.geometry import Polygon
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.runner import run_family_start
from hybridnav.world import World


def main(out_dir: Path) -> None:
    # A U open away from the target (the origin): a potential field stalls inside it.
    u_trap = Polygon([(-7, -2), (-3, -2), (-3, 2), (-7, 2), (-7, 1.2), (-4, 1.2),
                      (-4, -1.2), (-7, -1.2)])
    world = World((u_trap,))
    start = (-5.5, 0.0)  # inside the U
    # α is the user's choice (Lemma 4.3); ε, γ, γs, δ follow from the thesis's rules.
    params = nonconvex2d.params_for_start(world, radius=0.2, safety_margin=0.1,
                                          overrides={"alpha": 0.8}, start=start)
    print(f"ra = {params.ra:.2f}, α = {params.alpha}, γ = {params.gamma:.3f}, "
          f"γs = {params.gamma_s:.3f}, ε = {params.epsilon:.3f}")
    assert params.reshaped is not None  # M(O_W, α): here the U itself, its gap is > 2α

    run = run_family_start(family("hybrid_nonconvex_2d"), world, params, start, t_max=300.0)
    print(f"{run.status} after {run.time:.1f} s, {run.jumps} jumps, "
          f"min clearance {run.min_clearance:.3f} m, path {run.path_length:.1f} m")

    # One step at a time, as a robot calls it: (x, h, m) with perception of O^M_W.
    controller = HybridNonconvex2D(params)
    perception = ReshapedMapPerception(params.reshaped)
    x = np.array(start, dtype=float)
    q = controller.initial_state(x)
    for _ in range(3):
        u, q = controller.step(x, q, perception)
        x = x + 0.1 * np.array(u)
    print(f"three control steps of 0.1 s: x = {x.round(3)}, mode m = {q.m}")

    from hybridnav.viz import new_figure
    from hybridnav.viz.nonconvex import plot_trajectories_nonconvex

    fig = new_figure(7, 5)
    ax = fig.add_subplot()
    plot_trajectories_nonconvex(ax, world, [run], params)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "nonconvex-quickstart.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("hybridnav-out"))
