"""Region maps (Figs. 3.2, 3.3): points known by hand land in the right region and sets."""

from __future__ import annotations

import time

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from hybridnav.viz import REGION_COLORS, SET_COLORS, plot_region_map, region_grid, region_window
from hybridnav.viz.regions import MODES, REGION_CODES

# disk O_1 of radius 1 at (-4, 0); ra = 0.4, γ = 0.35, γs = 0.175, γa = 0.0875
HAND_POINTS = {
    "back": (-2.5, 0.0),  # d = 0.5, facing the target: xᵀ(x − Π) < 0
    "front": (-5.5, 0.0),  # d = 0.5, behind the disk: Ls(x, 0) crosses it
    "side_1": (-4.0, 1.6),  # d = 0.6, above: ψ(x, x − Π) ∈ [−π/2, 0], Ls misses D_ra
    "side_-1": (-4.0, -1.6),  # d = 0.6, below
    "outside": (-1.0, 2.0),  # far from both disks
    "blocked": (-4.0, 1.3),  # d = 0.3 < ra: not in W_ra
}

# (in F_m, in J_m) by hand from (3.14)–(3.19)
HAND_SETS = {
    "outside": {0: (True, False), 1: (False, True), -1: (False, True)},
    "back": {0: (True, False), 1: (False, True), -1: (False, True)},
    "front": {0: (False, True), 1: (True, False), -1: (True, False)},
    "side_1": {0: (True, False), 1: (True, False), -1: (False, True)},
}


def _fake(fk, world, params):
    return fk.OracleController(params), fk.DiskPerception(world)


def _shift(p, off):
    return (p[0] + off[0], p[1] + off[1])


def _pixel(ax_image, grid, point):
    row, col = grid.cell(point)
    return np.asarray(ax_image.get_array()[row, col], dtype=float)


@pytest.mark.parametrize("target", [(0.0, 0.0), (1.0, 2.0)])
def test_hand_points_get_their_region_and_colour(fk, disk_world, params, target):
    ctl, per = _fake(fk, disk_world, params)
    fig = Figure(figsize=(10, 8))
    axs = list(fig.subplots(2, 2).flat)
    g = plot_region_map(axs, disk_world, params, 0, ctl, per, resolution=120, target=target)
    image = axs[0].images[0]
    for name, p in HAND_POINTS.items():
        q = _shift(p, target)
        assert g.region_at(q) == name, (name, q)
        np.testing.assert_allclose(_pixel(image, g, q), to_rgba(REGION_COLORS[name]))
    # the back point is painted back, not front: the test that would catch a flipped map
    back = _pixel(image, g, _shift(HAND_POINTS["back"], target))
    assert not np.allclose(back, to_rgba(REGION_COLORS["front"]))


def test_flow_and_jump_panels_follow_the_sets(fk, disk_world, params):
    ctl, per = _fake(fk, disk_world, params)
    fig = Figure(figsize=(10, 8))
    axs = list(fig.subplots(2, 2).flat)
    g = plot_region_map(axs, disk_world, params, 0, ctl, per, resolution=120)
    key = {(True, False): "flow", (False, True): "jump", (True, True): "both"}
    for name, per_mode in HAND_SETS.items():
        p = HAND_POINTS[name]
        for m, (f, j) in per_mode.items():
            cell = g.cell(p)
            assert (bool(g.flow[m][cell]), bool(g.jump[m][cell])) == (f, j), (name, m)
            panel = axs[1 + MODES.index(m)]
            np.testing.assert_allclose(
                _pixel(panel.images[0], g, p), to_rgba(SET_COLORS[key[(f, j)]])
            )
    blocked = g.cell(HAND_POINTS["blocked"])
    assert not g.free[blocked]
    np.testing.assert_allclose(
        _pixel(axs[1].images[0], g, HAND_POINTS["blocked"]), to_rgba(SET_COLORS["blocked"])
    )


def test_window_contains_the_band_and_the_nearby_target(fk, disk_world, params):
    x0, y0, x1, y1 = region_window(disk_world, params, 0)
    r = 1.0 + params.ra + params.gamma
    assert x0 < -4.0 - r and x1 > -4.0 + r and y0 < -r and y1 > r
    assert x1 > 0.0  # the target is 1.8 m from the band: included
    far = fk.FakeWorld(obstacles=disk_world.obstacles[1:])  # the disk at (-3, 4)
    _, fy0, fx1, _ = region_window(far, params, 0)
    assert fy0 < 0.0 or fx1 > 0.0  # within one window size: included too
    # a far obstacle: the window stays around it and an arrow points to the target
    lone = fk.FakeWorld(obstacles=(type(disk_world.obstacles[0])((-20.0, 0.0), 1.0),))
    _, _, lx1, _ = region_window(lone, params, 0)
    assert lx1 < -15.0
    ctl, per = _fake(fk, lone, params)
    ax = Figure().add_subplot()
    plot_region_map([ax], lone, params, 0, ctl, per, resolution=40)
    assert any(t.get_text() == "to target" for t in ax.texts)


def test_states_passed_to_the_controller(fk, disk_world, params):
    seen: set[tuple[int, int]] = set()

    class Spy(fk.OracleController):
        def in_flow_set(self, x, q, obs):
            seen.add((q.m, q.k))
            return super().in_flow_set(x, q, obs)

    per = fk.DiskPerception(disk_world)
    # the states are the controller's own, mode_state(m, k=obstacle), for each of its modes
    region_grid(disk_world, params, 1, Spy(params), per, resolution=20)
    assert seen == {(0, 1), (1, 1), (-1, 1)}


def test_panel_count_and_arguments(fk, disk_world, params):
    ctl, per = _fake(fk, disk_world, params)
    fig = Figure()
    with pytest.raises(ValueError):
        plot_region_map(list(fig.subplots(1, 3)), disk_world, params, 0, ctl, per)
    with pytest.raises(IndexError):
        region_grid(disk_world, params, 5, ctl, per)
    ax = Figure().add_subplot()
    g = plot_region_map([ax], disk_world, params, 0, ctl, per, resolution=30)
    assert len(ax.images) == 1
    assert set(np.unique(g.region)) <= set(REGION_CODES.values())
    # a precomputed grid is redrawn without calling the controller
    ax2 = Figure().add_subplot()
    assert plot_region_map([ax2], disk_world, params, 0, None, None, grid=g) is g


def test_legend_in_the_figure(fk, disk_world, params):
    ctl, per = _fake(fk, disk_world, params)
    fig = Figure(layout="constrained")
    axs = list(fig.subplots(2, 2).flat)
    plot_region_map(axs, disk_world, params, 0, ctl, per, resolution=30, legend="figure")
    assert len(fig.legends) == 2
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("back" in s for s in labels) and any("front" in s for s in labels)


# -- with the real chapter-3 controller and map perception --------------------------------


def _real_stack():
    convex2d = pytest.importorskip("hybridnav.control.convex2d", exc_type=ImportError)
    geometry = pytest.importorskip("hybridnav.geometry", exc_type=ImportError)
    map2d = pytest.importorskip("hybridnav.perception.map2d", exc_type=ImportError)
    world_mod = pytest.importorskip("hybridnav.world", exc_type=ImportError)
    return convex2d, geometry, map2d, world_mod


def test_real_controller_paints_the_back_point_back():
    convex2d, geometry, map2d, world_mod = _real_stack()
    world = world_mod.World((geometry.Disk((-4.0, 0.0), 1.0),))
    params = convex2d.Convex2DParams(
        r=0.3, rs=0.1, gamma=0.35, gamma_s=0.175, gamma_a=0.0875, kappa=0.2, s=(0.0, -1.0)
    )
    ctl = convex2d.HybridConvex2D(params)
    per = map2d.MapPerception(world)
    fig = Figure(figsize=(10, 8))
    axs = list(fig.subplots(2, 2).flat)
    start = time.perf_counter()
    g = plot_region_map(axs, world, params, 0, ctl, per)  # default resolution
    FigureCanvasAgg(fig).draw()
    elapsed = time.perf_counter() - start
    image = axs[0].images[0]
    for name in HAND_POINTS:
        p = HAND_POINTS[name]
        assert g.region_at(p) == name, name
        np.testing.assert_allclose(_pixel(image, g, p), to_rgba(REGION_COLORS[name]))
    for name, per_mode in HAND_SETS.items():
        for m, fj in per_mode.items():
            cell = g.cell(HAND_POINTS[name])
            assert (bool(g.flow[m][cell]), bool(g.jump[m][cell])) == fj, (name, m)
    assert elapsed < 10.0  # ~1 s here; generous for loaded machines


def test_extended_front_is_classified_when_asked(fk, disk_world, params):
    ctl, per = _fake(fk, disk_world, params)
    g = region_grid(disk_world, params, 0, ctl, per, resolution=120)
    assert not g.extended_front.any()  # not asked: an empty mask
    g = region_grid(
        disk_world, params, 0, ctl, per, resolution=120, extended_front=ctl.extended_front
    )
    front = g.cell(HAND_POINTS["front"])
    side = g.cell(HAND_POINTS["side_1"])
    assert g.extended_front[front] and not g.extended_front[side]
    ax = Figure().add_subplot()
    plot_region_map([ax], disk_world, params, 0, None, None, grid=g)
    assert len(ax.collections) > 0 and any(
        "E\\mathcal{R}_f" in t.get_text() for t in ax.get_legend().get_texts()
    )
