"""plot_distance (Fig. 3.9) and plot_norm: values, levels, mode colours, jumps."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from hybridnav.viz import MODE_COLORS, plot_distance, plot_norm


def _ax():
    return Figure(figsize=(6, 3)).add_subplot()


def test_distance_is_clearance_plus_r_coloured_by_mode(fk, params, detour_arc):
    ax = _ax()
    art = plot_distance(ax, [fk.FakeRun(detour_arc, params)], params)
    assert len(art.curves) == 1
    lc = art.curves[0]
    pts = np.concatenate(lc.get_segments())
    # every drawn (t, d) is a row of the arc with d = clearance + r
    table = np.column_stack([detour_arc.t, detour_arc.clearance + params.r])
    for p in pts:
        assert np.any(np.all(np.isclose(table, p), axis=1)), p
    np.testing.assert_allclose(lc.get_colors(), [to_rgba(MODE_COLORS[m]) for m in (0, 1, 0)])
    assert "(s)" in ax.get_xlabel()
    assert len(art.jumps_enter) == 1 and len(art.jumps_leave) == 1
    # a jump marker sits at (t, d) of the jump
    ev = detour_arc.jumps[0]
    tx, ty = art.jumps_enter[0].get_data()
    assert tx[0] == pytest.approx(ev.t)
    assert ty[0] == pytest.approx(detour_arc.clearance[ev.index] + params.r)


def test_distance_levels_ra_and_ra_plus_gamma(params, detour_arc):
    ax = _ax()
    art = plot_distance(ax, [detour_arc], params)
    assert set(art.levels) == {"ra", "ra+gamma"}
    assert art.levels["ra"].get_ydata()[0] == pytest.approx(params.ra)
    assert art.levels["ra+gamma"].get_ydata()[0] == pytest.approx(params.ra + params.gamma)
    texts = [t.get_text() for t in ax.texts]
    assert any("r_a + \\gamma" in t for t in texts)
    assert any("r_a = r + r_s" in t for t in texts)
    labels = [t.get_text() for t in art.legend.get_texts()]
    assert any("0.75 m" in s for s in labels)  # ra + γ = 0.4 + 0.35
    assert ax.get_ylim()[0] == 0.0
    assert ax.get_ylim()[1] >= params.ra + params.gamma


def test_distance_skips_infinite_clearance_and_caps_y(fk, params):
    xs = np.column_stack([np.linspace(-5, -1, 10), np.zeros(10)])
    cl = np.linspace(3.0, 0.5, 10)
    cl[4] = math.inf
    arc = fk.make_arc(xs, [0] * 10, clearance=cl)
    ax = _ax()
    art = plot_distance(ax, [arc], fk.FakeParams(), ymax=1.0)
    pts = np.concatenate(art.curves[0].get_segments())
    assert np.all(np.isfinite(pts))
    assert len(art.curves[0].get_segments()) == 2  # split at the infinite sample
    assert ax.get_ylim()[1] == pytest.approx(1.05)


def test_norm_log_scale_and_jumps(fk, params, detour_arc):
    ax = _ax()
    art = plot_norm(ax, [fk.FakeRun(detour_arc, params), detour_arc])
    assert ax.get_yscale() == "log"
    assert len(art.curves) == 2
    pts = np.concatenate(art.curves[0].get_segments())
    table = np.column_stack([detour_arc.t, np.linalg.norm(detour_arc.x, axis=1)])
    for p in pts:
        assert np.any(np.all(np.isclose(table, p), axis=1)), p
    assert len(art.jumps_enter) == 2 and len(art.jumps_leave) == 2
    np.testing.assert_allclose(
        art.curves[0].get_colors(), [to_rgba(MODE_COLORS[m]) for m in (0, 1, 0)]
    )


def test_norm_linear_and_zero_norm(fk):
    xs = np.array([[2.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    arc = fk.make_arc(xs, [0, 0, 0])
    ax = _ax()
    plot_norm(ax, [arc], log=True, legend=None)  # ‖x‖ = 0 is not drawn on a log axis
    ax = _ax()
    art = plot_norm(ax, [arc], log=False, legend="right")
    assert ax.get_yscale() == "linear"
    assert len(np.concatenate(art.curves[0].get_segments())) == 3
