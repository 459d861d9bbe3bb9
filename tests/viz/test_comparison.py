"""The comparison figures drawn from real (short) runs: Fig. 1.3's navigation-function
panels with an outcome grid, and the dotted outer circle on the hybrid controller's."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
from PIL import Image

from hybridnav.comparison import outcome_grid, with_starts
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.viz.comparison import navigation_function_figure


def test_navigation_function_figure_with_a_grid(tmp_path: Path) -> None:
    starts = [(0.0, 8.0), (-6.0, 5.0)]  # on O_1's saddle line, and off it
    nf = with_starts(load_scenario("fig1-3-nf"), starts)
    hybrid = with_starts(load_scenario("fig1-3-hybrid"), starts)
    pairs = [(nf, run_scenario(nf)), (hybrid, run_scenario(hybrid))]
    assert [r.status for r in pairs[0][1].runs] == ["stalled", "reached"]
    assert [r.status for r in pairs[1][1].runs] == ["reached", "reached"]
    grid_starts = [(0.0, 7.0), (5.0, -1.0)]
    grids = {sc.name: outcome_grid(sc, grid_starts) for sc, _ in pairs}
    assert grids["fig1-3-nf"].statuses == ("stalled", "reached")
    assert grids["fig1-3-nf"].failure_fraction == 0.5
    assert grids["fig1-3-hybrid"].failure_fraction == 0.0

    n_before = len(plt.get_fignums())
    path = navigation_function_figure(pairs, grids, tmp_path / "nf.png")
    assert path == tmp_path / "nf.png" and path.stat().st_size > 50_000
    assert len(plt.get_fignums()) == n_before  # closed
    with Image.open(path) as im:
        w, h = im.size
    assert w > h > 800  # two panels wide, two rows (paths, outcome grid)
