"""Chapter-4 figures: modified obstacles and numbered hit points, the region map of
Figs. 4.8/4.11 classified by the controller, the reshaping illustrations of Figs. 4.5/4.7
and the trap comparison — on the shipped scenarios' real runs."""

from __future__ import annotations

import itertools
import struct
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import shapely
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import NDArray

from hybridnav.control.nonconvex2d import HybridNonconvex2D
from hybridnav.control.registry import family
from hybridnav.geometry import Disk
from hybridnav.geometry.reshaping import reshape
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import Scenario, load_scenario
from hybridnav.viz import write_run_figures
from hybridnav.viz.nonconvex import (
    hit_points,
    modified_distance,
    plot_distance_nonconvex,
    plot_trajectories_nonconvex,
)
from hybridnav.viz.regions_nonconvex import (
    REGION_CODES,
    NonconvexRegionGrid,
    auto_resolution,
    nonconvex_region_grid,
    obstacle_label,
    plot_nonconvex_region_map,
    region_focus,
    region_window,
)
from hybridnav.viz.reshaping import (
    plot_reshaping_comparison,
    plot_virtual_ring,
    reshaping_areas,
    ring_positions,
    write_reshaping_figure,
    write_virtual_ring_figure,
)
from hybridnav.viz.trap_comparison import outcome, write_trap_comparison
from hybridnav.world import World

KINDS = ("trajectory", "distance", "norm", "regions")
UGrid = tuple[Scenario, Any, NonconvexRegionGrid, NDArray[np.float64]]


@cache
def _run(name: str) -> tuple[Scenario, ScenarioResult]:
    scenario = load_scenario(name)
    return scenario, run_scenario(scenario)


def _axes() -> tuple[Figure, object]:
    fig = Figure(figsize=(6, 4))
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _png(path: Path) -> tuple[int, int]:
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    w, h = struct.unpack(">II", data[16:24])
    return w, h


# -- hit points and paths ----------------------------------------------------------------


def test_hit_points_are_numbered_and_each_is_closer_to_the_target() -> None:
    _scenario, result = _run("fig4-16-map")
    (run,) = result.runs
    hits = hit_points(run)
    assert 4 <= len(hits) <= 6
    assert [h.number for h in hits] == list(range(1, len(hits) + 1))
    assert all(h.m == 1 for h in hits)  # direction +1 kept (Remark 4.5)
    # the hit point is x at the jump (4.27)
    for h in hits:
        np.testing.assert_allclose(h.h, run.arc.x[h.row], atol=1e-12)
    # Theorem 4.1's mechanism: every hit point is ε closer than the one before
    norms = [float(np.hypot(*h.h)) for h in hits]
    eps = run.params.epsilon
    assert all(b <= a - eps for a, b in itertools.pairwise(norms)), norms


def test_trajectory_labels_every_hit_point_once_in_order() -> None:
    scenario, result = _run("fig4-16-map")
    _fig, ax = _axes()
    params = result.runs[0].params
    art = plot_trajectories_nonconvex(ax, scenario.world, result.runs, params, scenario.target)
    hits = hit_points(result.runs[0])
    labels = [t for t in ax.texts if str(t.get_gid()).startswith("hit-label-")]
    assert len(labels) == len(art.hit_labels) == len(hits)
    assert [t.get_text() for t in labels] == [f"$h_{{{k}}}$" for k in range(1, len(hits) + 1)]
    # the labels sit at their hit points, which are marked too
    for t, h in zip(labels, hits, strict=True):
        np.testing.assert_allclose(t.xy, np.asarray(h.h) + scenario.target)
    (marker,) = art.hit_markers
    assert len(marker.get_xdata()) == len(hits)
    # the modified obstacles are drawn (O1 and O2 fused: 2 of them) with both layers
    rw = params.reshaped
    assert len(rw.obstacles) == 2
    assert len(art.modified.fills) == 2
    assert {k: len(v) for k, v in art.modified.layers.items()} == {"ra": 2, "ra+gamma": 2}
    # ... and no outline of the true obstacles' dilations
    assert not any(art.paths.layers.values())


def test_many_runs_mark_hit_points_without_labels() -> None:
    scenario, result = _run("fig4-8-map")
    _fig, ax = _axes()
    art = plot_trajectories_nonconvex(
        ax, scenario.world, result.runs, result.runs[0].params, scenario.target
    )
    assert art.hit_labels == []
    assert len(art.hit_markers) == sum(1 for r in result.runs if hit_points(r))
    _fig2, ax2 = _axes()
    art2 = plot_trajectories_nonconvex(
        ax2,
        scenario.world,
        result.runs,
        result.runs[0].params,
        scenario.target,
        label_hit_points=True,
    )
    assert len(art2.hit_labels) == sum(len(hit_points(r)) for r in result.runs)


def test_distance_plot_is_of_the_true_obstacles_with_the_modified_one_beside() -> None:
    _scenario, result = _run("fig4-16-map")
    (run,) = result.runs
    params = run.params
    perception = ReshapedMapPerception(params.reshaped)
    _fig, ax = _axes()
    out = plot_distance_nonconvex(ax, result.runs, params, perception=perception)
    assert set(out.levels) == {"ra", "ra+gamma"}
    assert out.levels["ra"].get_ydata()[0] == pytest.approx(params.ra)
    assert out.levels["ra+gamma"].get_ydata()[0] == pytest.approx(params.ra + params.gamma)
    rows, d_mod, arc = modified_distance(run, perception)
    d_true = arc.clearance[rows] + params.r
    # the closing is extensive: never nearer the true obstacles than the modified ones
    # (up to its polygonal arcs, SPEC §2)
    assert np.all(d_true >= d_mod - 1e-3 * params.alpha)
    # in avoidance the controller keeps d(x, O^M) at ra + γs; where the reshaping filled
    # a concavity the true distance is larger
    avoiding = np.asarray(arc.m)[rows] != 0
    np.testing.assert_allclose(d_mod[avoiding], params.ra + params.gamma_s, atol=2e-3)
    assert float(np.max(d_true[avoiding] - d_mod[avoiding])) > 0.05
    (line,) = [ln for ln in ax.lines if ln.get_gid() == "modified-distance-0"]
    y = np.asarray(line.get_ydata(), dtype=float)
    assert np.all(np.isnan(y) | (np.abs(y - (params.ra + params.gamma_s)) < 2e-3))


# -- the region map (Figs. 4.8 and 4.11) ----------------------------------------------------


@pytest.fixture(scope="module")
def u_grid() -> UGrid:
    scenario, result = _run("fig4-8-map")
    params = result.runs[0].params
    rw = params.reshaped
    perception = ReshapedMapPerception(rw)
    k, h = region_focus(result.runs, perception)
    grid = nonconvex_region_grid(rw, params, k, h, resolution=160, target=scenario.target)
    return scenario, params, grid, h


@pytest.mark.parametrize(
    ("point", "label"),
    [
        ((-4.4, 0.0), "landing"),  # the back wall seen from inside the U
        ((-6.0, 3.0), "landing"),  # the top face, the straight path blocked
        ((-6.0, 0.9), "exit_-1"),  # the upper arm's inner face: x × (x − Π) > 0
        ((-6.0, -0.9), "exit_1"),  # the lower arm's inner face
        ((-2.0, 0.0), "always_exit"),  # facing the target
        ((-2.0, 3.0), "always_exit"),  # the top-right corner: the path passes ≥ ra
        ((-8.4, 0.0), "outside"),  # beyond ra + γ
        ((-3.0, 0.0), "blocked"),  # inside the obstacle
        ((-4.05, 0.0), "blocked"),  # within ra of the back wall
    ],
)
def test_region_map_classifies_hand_picked_points(
    u_grid: UGrid, point: tuple[float, float], label: str
) -> None:
    _scenario, params, grid, _ = u_grid
    assert grid.region_at(point) == label
    if label != "blocked":  # the grid shows what the controller says at that point
        ctrl = HybridNonconvex2D(params)
        x = np.asarray(point, dtype=float)
        obs = ReshapedMapPerception(params.reshaped).observe(x)
        assert ctrl.region(x, obs) == label


def test_region_map_flow_and_jump_sets_depend_on_the_hit_point(u_grid: UGrid) -> None:
    _scenario, _params, grid, h = u_grid
    assert grid.obstacle_index == 0
    np.testing.assert_allclose(grid.hit_point, h)  # the target is the origin
    assert float(np.hypot(*h)) > 4.0  # the first start lands on the back wall
    # J_0 (4.19): the landing layer N_γs ∩ R_l; outside it F_0
    at = grid.cell
    assert grid.jump[0][at((-4.4, 0.0))] and not grid.flow[0][at((-4.4, 0.0))]
    assert grid.flow[0][at((-4.75, 0.0))] and not grid.jump[0][at((-4.75, 0.0))]
    assert grid.flow[0][at((-8.4, 0.0))]
    for m in (1, -1):
        # ER^h_m ⊂ J_m: the always-exit region closer than ‖h‖ − ε
        assert grid.jump[m][at((-2.0, 0.0))] and not grid.flow[m][at((-2.0, 0.0))]
        # the band elsewhere: F_m; beyond ra + γ: J_m
        assert grid.flow[m][at((-4.4, 0.0))] and not grid.jump[m][at((-4.4, 0.0))]
        assert grid.jump[m][at((-8.4, 0.0))]
    # R_1 is an exit of m = 1 only where it is ε closer than h: not on the lower arm
    assert grid.flow[1][at((-6.0, -0.9))]
    # F_m ∪ J_m covers V_ra (4.24)
    for m in (0, 1, -1):
        assert np.all((grid.flow[m] | grid.jump[m])[grid.free])
    # every code the map uses is one of REGIONS (or "not in V_ra")
    assert set(np.unique(grid.region)) <= set(REGION_CODES.values())


def test_region_map_panels_and_labels(u_grid: UGrid) -> None:
    scenario, params, grid, h = u_grid
    fig = Figure(figsize=(10, 9), layout="constrained")
    FigureCanvasAgg(fig)
    axs = list(fig.subplots(2, 2).flat)
    g = plot_nonconvex_region_map(
        axs, scenario.world, params.reshaped, params, 0, h, grid=grid, legend="figure"
    )
    assert g is grid
    assert [im.get_gid() for ax in axs for im in ax.images] == [
        "region-image",
        "sets-image-0",
        "sets-image-1",
        "sets-image--1",
    ]
    # the hysteresis circle ‖x‖ = ‖h‖ − ε on the two avoidance panels
    circles = [p for ax in axs for p in ax.patches if p.get_gid() == "hysteresis-circle"]
    assert len(circles) == 2
    assert circles[0].get_radius() == pytest.approx(np.hypot(*h) - params.epsilon)
    assert len(fig.legends) == 2
    assert obstacle_label(params.reshaped, 0) == r"$\mathcal{M}(\mathcal{O}_{1}, \alpha)$"
    with pytest.raises(ValueError, match="1 or 4 axes"):
        plot_nonconvex_region_map(axs[:2], scenario.world, params.reshaped, params, 0, h)


def test_fused_obstacles_are_named_by_their_members() -> None:
    _scenario, result = _run("fig4-16-map")
    rw = result.runs[0].params.reshaped
    names = {obstacle_label(rw, k) for k in range(len(rw.obstacles))}
    assert r"$\mathcal{M}(\mathcal{O}_{1} \cup \mathcal{O}_{2}, \alpha)$" in names
    # the grid is fine enough for the band γ to span a few cells (up to a cap)
    w = region_window(rw, result.runs[0].params, 0)
    size = max(w[2] - w[0], w[3] - w[1])
    for gamma in (0.05, 0.2, 5.0):
        n = auto_resolution(w, gamma)
        assert 240 <= n <= 720
        assert n >= min(6 * size / gamma, 720)


# -- the standard figure set ---------------------------------------------------------------


def test_write_run_figures_dispatches_to_chapter_4(tmp_path: Path) -> None:
    scenario, result = _run("fig4-7-map")
    assert family(scenario.controller_type).figures == (
        "hybridnav.viz.nonconvex:write_run_figures_nonconvex"
    )
    paths = write_run_figures(scenario, result, tmp_path, resolution=80)
    assert [p.name for p in paths] == [f"fig4-7-map-{k}.png" for k in KINDS]
    for p in paths:
        assert p.stat().st_size > 10_000, p
        w, h = _png(p)
        assert 450 <= w <= 2600 and 450 <= h <= 2600, (p.name, w, h)


# -- reshaping illustrations (Figs. 4.5 and 4.7) --------------------------------------------


def test_reshaping_adds_less_than_the_convex_hulls() -> None:
    scenario = load_scenario("fig4-16-map")
    a = reshaping_areas(scenario.world, 0.8)
    assert 0.0 < a.added_by_reshaping < a.added_by_hull
    # a convex obstacle is left as it is (Remark 4.3); its hull too
    disk = World((Disk((3.0, 1.0), 1.0),))
    d = reshaping_areas(disk, 0.8)
    assert abs(d.added_by_reshaping) < 1e-3 * d.original
    assert abs(d.added_by_hull) < 1e-9 * d.original
    fig = Figure(figsize=(9, 3))
    FigureCanvasAgg(fig)
    axs = list(fig.subplots(1, 3))
    one = plot_reshaping_comparison(axs, scenario.world, 0.8, obstacle=2)  # the slotted block
    assert one.added_by_reshaping > 0.9  # the 0.8 m × 1.2 m slot is filled
    assert "+" in axs[1].get_title() and "conv" in axs[2].get_title()


def test_virtual_ring_traces_the_modified_boundary(tmp_path: Path) -> None:
    world = load_scenario("fig4-7-map").world
    alpha = 0.8
    positions = ring_positions(world, alpha, n_single=8)
    multi = [p for p in positions if p.multiple]
    # the inward corners of ∂D_α: where O1 meets O2 on top and below, O2 meets O3
    assert len(multi) >= 3
    rw = reshape(world.obstacles, world.workspace, alpha)
    (modified,) = rw.obstacles
    boundary = modified.to_shapely().exterior
    union = shapely.union_all([o.to_shapely() for o in world.obstacles])
    for p in positions:
        # the ring touches the obstacles without entering them ...
        c = shapely.Point(p.center)
        assert union.distance(c) == pytest.approx(alpha, rel=2e-3)
        # ... at points of ∂O^M (4.9)
        for q in p.contacts:
            assert boundary.distance(shapely.Point(q)) < 2e-3 * alpha
    _fig, ax = _axes()
    art = plot_virtual_ring(ax, world, alpha, n_single=8)
    assert len(art.arcs) == len(multi) and len(art.rings) == len(positions)
    assert art.arc_error < 2e-3 * alpha  # Y(c) lies on the library's ∂O^M
    a = write_virtual_ring_figure(world, alpha, tmp_path / "ring.png")
    b = write_reshaping_figure(world, alpha, tmp_path / "reshape.png")
    for p in (a, b):
        assert p.stat().st_size > 10_000
    # a convex obstacle: every ring has one contact
    assert not any(p.multiple for p in ring_positions(World((Disk((0, 3), 1.0),)), 0.5))


# -- the trap comparison ----------------------------------------------------------------------


def test_trap_comparison_figure(tmp_path: Path) -> None:
    from hybridnav.reproduce.chapter4 import apf_runs

    scenario, result = _run("u-trap")
    runs, _apf = apf_runs(scenario, result.runs[0].params)
    assert [r.status for r in runs] == ["stalled"] * len(scenario.starts)
    assert outcome(runs) == f"0/{len(runs)} reached, {len(runs)} stalled"
    assert outcome(result.runs) == f"{len(runs)}/{len(runs)} reached"
    path = write_trap_comparison(scenario, result.runs, runs, tmp_path / "cmp.png")
    assert path.stat().st_size > 20_000
    w, h = _png(path)
    assert w > 1.5 * h  # two panels side by side
