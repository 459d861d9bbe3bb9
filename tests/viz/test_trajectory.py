"""plot_trajectories: the world's layers, mode colours, switching points, user frame."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from hybridnav.viz import MODE_COLORS, MODE_LABELS, plot_trajectories
from hybridnav.viz._draw import flow_pieces


def _ax():
    return Figure(figsize=(6, 4)).add_subplot()


def test_one_mode_coloured_collection_per_run_with_the_mode_colours(
    fk, disk_world, params, detour_arc
):
    ax = _ax()
    art = plot_trajectories(ax, disk_world, [fk.FakeRun(detour_arc, params)], params)
    assert len(art.paths) == 1
    lc = art.paths[0]
    segs = lc.get_segments()
    colors = lc.get_colors()
    # 0 → 1 → 0: three polylines, each in the colour of its mode
    assert len(segs) == 3
    expected = [to_rgba(MODE_COLORS[m]) for m in (0, 1, 0)]
    np.testing.assert_allclose(colors, expected)
    # the clockwise piece holds exactly the rows flown in mode 1
    rows_m1 = detour_arc.x[detour_arc.m == 1]
    np.testing.assert_allclose(segs[1], rows_m1)


def test_every_drawn_vertex_is_coloured_by_the_mode_that_flowed_from_it(fk, disk_world, params):
    """A pattern with both avoidance directions: wrong colour for any row fails."""
    rng = np.random.default_rng(3)
    xs = np.cumsum(rng.normal(size=(40, 2)), axis=0)
    modes = [0] * 8 + [-1] * 10 + [0] * 6 + [1] * 9 + [0] * 7
    arc = fk.make_arc(xs, modes)
    ax = _ax()
    lc = plot_trajectories(ax, disk_world, [arc], params).paths[0]
    rgba = {m: np.array(to_rgba(c)) for m, c in MODE_COLORS.items()}
    covered = 0
    for seg, col in zip(lc.get_segments(), lc.get_colors(), strict=True):
        mode = next(m for m, c in rgba.items() if np.allclose(c, col))
        for p in seg[:-1]:  # each vertex but the last starts a segment of that mode
            rows = np.flatnonzero(np.all(np.isclose(arc.x, p), axis=1))
            # the row a segment starts from is the one with the same j as the next row
            starts = [i for i in rows if i + 1 < len(arc) and arc.j[i + 1] == arc.j[i]]
            assert starts, p
            assert arc.m[starts[0]] == mode
            covered += 1
    n_flow = int(np.sum(arc.j[1:] == arc.j[:-1]))
    assert covered == n_flow


def test_jump_rows_are_not_joined(fk):
    xs = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    arc = fk.make_arc(xs, [0, 0, 1, 1])
    pieces, modes = flow_pieces(arc.x[:, 0], arc.x[:, 1], arc)
    assert list(modes) == [0, 1]
    # mode 0 flows from x0 to x2, where it jumps; mode 1 flows from x2 on
    np.testing.assert_allclose(pieces[0], xs[:3])
    np.testing.assert_allclose(pieces[1], xs[2:])


def test_layers_obstacles_and_legend(fk, disk_world, params, detour_arc):
    ax = _ax()
    art = plot_trajectories(ax, disk_world, [fk.FakeRun(detour_arc, params)], params)
    n = len(disk_world.obstacles)
    assert len(art.obstacles) == n
    assert len(art.layers["ra"]) == n
    assert len(art.layers["ra+gamma"]) == n
    # D_ra solid, D_{ra+γ} dashed
    assert art.layers["ra"][0].get_linestyle()[0][1] is None
    assert art.layers["ra+gamma"][0].get_linestyle()[0][1] is not None
    # the D_ra outline of the first disk has radius R + ra
    ring = art.layers["ra"][0].get_segments()[0]
    radii = np.linalg.norm(ring - np.array([-4.0, 0.0]), axis=1)
    np.testing.assert_allclose(radii, 1.0 + params.ra, rtol=1e-3)
    texts = [t.get_text() for t in art.legend.get_texts()]
    for m in (0, 1, -1):
        assert MODE_LABELS[m] in texts
    assert "target" in texts and "start" in texts
    assert ax.get_aspect() == 1.0


def test_switching_points_start_target_and_user_frame(fk, disk_world, params, detour_arc):
    target = (1.0, 2.0)
    ax = _ax()
    art = plot_trajectories(ax, disk_world, [fk.FakeRun(detour_arc, params)], params, target)
    off = np.array(target)
    assert art.target is not None
    np.testing.assert_allclose(np.column_stack(art.target.get_data()), [off])
    assert art.starts is not None
    np.testing.assert_allclose(np.column_stack(art.starts.get_data()), [detour_arc.x[0] + off])
    np.testing.assert_allclose(art.paths[0].get_segments()[0][0], detour_arc.x[0] + off)
    enter_jump, leave_jump = detour_arc.jumps
    assert len(art.jumps_enter) == 1 and len(art.jumps_leave) == 1
    np.testing.assert_allclose(np.column_stack(art.jumps_enter[0].get_data()), [enter_jump.x + off])
    np.testing.assert_allclose(np.column_stack(art.jumps_leave[0].get_data()), [leave_jump.x + off])
    assert art.jumps_enter[0].get_marker() != art.jumps_leave[0].get_marker()
    # obstacles are shifted too
    verts = art.obstacles[0].get_path().vertices
    np.testing.assert_allclose(verts.mean(axis=0), np.array([-4.0, 0.0]) + off, atol=0.05)
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x0 < -8.0 + off[0] and x1 > off[0]
    assert y0 < off[1] < y1


def test_robot_disks_only_for_a_disk_robot(fk, disk_world, detour_arc):
    runs = [fk.FakeRun(detour_arc, fk.FakeParams()), fk.FakeRun(detour_arc, fk.FakeParams())]
    art = plot_trajectories(_ax(), disk_world, runs, fk.FakeParams(r=0.3))
    assert len(art.robots) == 4
    assert all(c.get_radius() == pytest.approx(0.3) for c in art.robots)
    art0 = plot_trajectories(_ax(), disk_world, runs, fk.FakeParams(r=0.0, rs=0.15))
    assert art0.robots == []
    assert len(art0.paths) == 2


def test_workspace_and_failed_runs(fk, params, detour_arc):
    world = fk.FakeWorld(obstacles=(), workspace=fk.FakeBoxWorkspace((-10.0, -5.0), (3.0, 5.0)))
    ax = _ax()
    art = plot_trajectories(
        ax, world, [fk.FakeRun(detour_arc, params, status="collision")], params, legend="inside"
    )
    gids = {a.get_gid() for a in art.workspace}
    assert {"workspace", "workspace-outside", "workspace-inner-ra"} <= gids
    assert len(art.failures) == 1
    assert "run ended: collision" in [t.get_text() for t in art.legend.get_texts()]
    assert ax.get_xlim()[0] < -10.0 and ax.get_xlim()[1] > 3.0


def test_bare_arcs_and_empty_inputs(fk, disk_world, params, detour_arc):
    art = plot_trajectories(_ax(), disk_world, [detour_arc], params, legend=None)
    assert len(art.paths) == 1 and art.legend is None
    art = plot_trajectories(_ax(), fk.FakeWorld(obstacles=()), [], params)
    assert art.paths == [] and art.target is not None
