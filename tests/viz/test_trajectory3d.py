"""3D paths (Figs. 5.3, 5.4, 5.6): obstacle surfaces, mode colours, hit points, planes,
user frame, occlusion and the 3D branch of write_run_figures.

Arcs are made by hand (no solver): a straight approach in m = 0, a detour in m = 1 whose
jump carries a State3D with h and a, and a straight run in m = 0 to the target.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg", force=False)

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from hybridnav.control.convex3d import Convex3DParams, State3D
from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Sphere
from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.viz import new_figure, style, write_run_figures
from hybridnav.viz.trajectory3d import (
    MODE_LABELS_3D,
    avoidance_phases,
    hidden_points,
    mode_pieces_3d,
    norm_rise,
    plane_patch,
    plot_trajectories_3d,
    view_direction,
)
from hybridnav.world import World

PARAMS = Convex3DParams(
    r=0.15, rs=0.1, gamma=0.4, gamma_s=0.2, gamma_a=0.1, epsilon=0.1, kappa_s=1.0, kappa_r=0.5
)
BLUE = to_rgba(style.MODE_COLORS[0])
ORANGE = to_rgba(style.MODE_COLORS[1])


def arc_3d(
    xs: np.ndarray, modes: list[int], axes: dict[int, tuple[float, float, float]]
) -> HybridArc:
    """An arc through xs with a mode per point; at a mode change i the row is duplicated
    (j + 1) and the jump into m = 1 carries h = xs[i] and a = axes[i]."""
    rows_x: list[np.ndarray] = []
    rows_m: list[int] = []
    rows_j: list[int] = []
    rows_t: list[float] = []
    qs: list[State3D] = []
    jumps: list[JumpEvent] = []
    q = State3D(0)
    j = 0
    for i, x in enumerate(xs):
        if i > 0 and modes[i] != modes[i - 1]:
            rows_x.append(x)
            rows_m.append(modes[i - 1])
            rows_j.append(j)
            rows_t.append(float(i))
            qs.append(q)
            if modes[i] == 1:
                h = (float(x[0]), float(x[1]), float(x[2]))
                new = State3D(1, h, axes[i], q.s + 1.0)
            else:
                new = State3D(0, q.h, q.a, q.s + 1.0)
            jumps.append(JumpEvent(len(rows_x) - 1, float(i), j, x.copy(), q, new))
            q = new
            j += 1
        rows_x.append(x)
        rows_m.append(modes[i])
        rows_j.append(j)
        rows_t.append(float(i))
        qs.append(q)
    n = len(rows_x)
    return HybridArc(
        t=np.asarray(rows_t),
        j=np.asarray(rows_j, dtype=np.int64),
        x=np.asarray(rows_x, dtype=float),
        u=np.zeros((n, 3)),
        m=np.asarray(rows_m, dtype=np.int64),
        q=tuple(qs),
        clearance=np.linspace(2.0, 0.3, n),
        jumps=tuple(jumps),
    )


def detour(z: float = 0.0) -> tuple[HybridArc, int, int]:
    """From (-8, 0, z) towards the origin, around the sphere of `SPHERE` in the plane
    z = const (a = e_z, through the target when z = 0), then in to the origin.
    Returns (arc, number of m = 0 points before, number of m = 1 points)."""
    a = np.linspace(-8.0, -5.6, 6)
    first = np.column_stack([a, np.zeros_like(a), np.full_like(a, z)])
    th = np.linspace(math.pi, math.pi / 2 - 0.3, 12)
    around = np.column_stack([-4.0 + 1.6 * np.cos(th), 1.6 * np.sin(th), np.full_like(th, z)])
    s = np.linspace(0.0, 1.0, 8)[1:]
    last = around[-1][None, :] * (1.0 - s[:, None])
    xs = np.vstack([first, around, last])
    modes = [0] * len(first) + [1] * len(around) + [0] * len(last)
    return arc_3d(xs, modes, {len(first): (0.0, 0.0, 1.0)}), len(first), len(around)


SPHERE = Sphere((-4.0, 0.0, 0.0), 1.0)


@dataclass
class Run:
    arc: HybridArc
    params: Any = PARAMS
    status: str = "reached"


def axes3d() -> Any:
    fig = new_figure(7.0, 5.0)
    return fig.add_subplot(projection="3d")


def test_one_translucent_surface_per_obstacle() -> None:
    poly = Polytope([[2, 2, 2], [3, 2, 2], [2, 3, 2], [2, 2, 3.5]])
    shapes = (
        SPHERE,
        Box3D((1.0, -3.0, -1.0), (2.0, -2.0, 0.5)),
        Ellipsoid((0.0, 3.0, 0.0), (0.5, 0.8, 0.3)),
        poly,
    )
    world = World(shapes)
    ax = axes3d()
    arc, _, _ = detour()
    out = plot_trajectories_3d(ax, world, [Run(arc)], PARAMS, resolution=10)
    assert len(out.obstacles) == len(shapes)
    for i, (pc, shape) in enumerate(zip(out.obstacles, shapes, strict=True)):
        assert isinstance(pc, Poly3DCollection)
        assert pc in ax.collections
        assert pc.get_gid() == f"obstacle-{i}"
        _, tris = shape.mesh(10)
        assert len(pc.get_facecolor()) == len(tris)
        assert np.all(pc.get_facecolor()[:, 3] < 0.6)  # translucent
    # the polyhedra also get their edges; the smooth shapes do not
    assert len(out.edges) == 2
    # the plane patches are Poly3DCollections too, but not counted as obstacles
    assert len(out.planes) == 1 and out.planes[0] not in out.obstacles


def test_segment_colours_follow_the_modes() -> None:
    arc, n0, n1 = detour()
    ax = axes3d()
    out = plot_trajectories_3d(
        ax, World((SPHERE,)), [Run(arc)], PARAMS, occlusion=False, legend=None
    )
    (lc,) = out.paths
    segs = lc._segments3d  # the polylines as given, (k, 3) each
    colors = lc.get_colors()
    assert len(segs) == 3 and len(colors) == 3
    assert list(out.path_modes[0]) == [0, 1, 0]
    # the first polyline is the approach (blue), the second the detour (orange)
    assert np.allclose(segs[0][0], arc.x[0])
    assert len(segs[0]) == n0 + 1  # the approach up to the hit point (the jump's row)
    assert len(segs[1]) == n1 + 1  # the detour up to the row before the jump out
    assert np.allclose(colors[0], BLUE)
    assert np.allclose(colors[1], ORANGE)
    assert np.allclose(colors[2], BLUE)
    # every avoidance point of the arc lies on the orange polyline
    m1 = arc.x[arc.m == 1]
    assert all(np.min(np.linalg.norm(np.asarray(segs[1]) - p, axis=1)) < 1e-12 for p in m1)


def test_hit_points_at_the_jump_positions_and_planes_through_the_target() -> None:
    target = (0.0, 0.0, 0.0)
    arc, n0, _ = detour()
    out = plot_trajectories_3d(
        axes3d(), World((SPHERE,)), [Run(arc)], PARAMS, target, occlusion=False
    )
    enter = [e for e in arc.jumps if e.q_after.m == 1]
    assert len(enter) == 1
    want = np.asarray([e.x for e in enter])
    assert out.hits is not None
    got = np.column_stack(out.hits.get_data_3d())
    assert np.allclose(got, want)
    assert np.allclose(out.hit_points, want)
    assert np.allclose(want[0], arc.x[n0])  # where the mode changed
    # the leave marker sits where the run jumped back to m = 0
    assert out.leaves is not None
    leave = [e for e in arc.jumps if e.q_after.m == 0]
    assert np.allclose(np.column_stack(out.leaves.get_data_3d()), [leave[0].x])
    # the plane patch lies in P(h, a): normal a = e_z through the target, holds h
    (patch,) = out.planes
    corners = np.asarray(patch._faces[0])
    assert np.allclose(corners[:, 2], 0.0)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    assert np.all(want[0][:2] > lo[:2]) and np.all(want[0][:2] < hi[:2])


def test_user_frame_offset() -> None:
    target = np.array([1.0, 2.0, 3.0])
    arc, _, _ = detour()
    world = World((SPHERE,))
    out = plot_trajectories_3d(
        axes3d(), world, [Run(arc)], PARAMS, tuple(target), occlusion=False, elev=20, azim=-60
    )
    segs = out.paths[0]._segments3d
    pts = np.vstack([np.asarray(s) for s in segs])
    assert np.allclose(pts.min(axis=0), arc.x.min(axis=0) + target)
    assert np.allclose(pts.max(axis=0), arc.x.max(axis=0) + target)
    assert out.target is not None
    assert np.allclose(np.column_stack(out.target.get_data_3d()), [target])
    assert out.starts is not None
    assert np.allclose(np.column_stack(out.starts.get_data_3d()), [arc.x[0] + target])
    assert np.allclose(out.hit_points, [arc.jumps[0].q_after.h + target])
    verts = np.asarray(out.obstacles[0]._faces).reshape(-1, 3)
    v, _ = SPHERE.mesh(24)
    assert np.allclose(verts.mean(axis=0), v.mean(axis=0) + target, atol=1e-9)
    (patch,) = out.planes
    assert np.allclose(np.asarray(patch._faces[0])[:, 2], target[2])  # z = 0 moved to z = 3
    lo, hi = out.limits  # type: ignore[misc]
    assert np.all(lo <= target) and np.all(hi >= target)


def test_equal_aspect_and_view() -> None:
    arc, _, _ = detour()
    ax = axes3d()
    out = plot_trajectories_3d(ax, World((SPHERE,)), [Run(arc)], PARAMS, elev=30, azim=-45)
    lo, hi = out.limits  # type: ignore[misc]
    ranges = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    span = ranges[:, 1] - ranges[:, 0]
    assert np.allclose(span, hi - lo)
    box = np.asarray(ax.get_box_aspect())
    assert np.allclose(box / box[0], span / span[0])  # one metre is one metre on each axis
    assert (ax.elev, ax.azim) == (30, -45) and out.view == (30.0, -45.0)
    # a flat scene keeps some depth: no side under a quarter of the largest
    assert span.min() >= 0.25 * span.max() - 1e-9


def test_legend_names_the_chapter5_modes() -> None:
    arc, _, _ = detour()
    out = plot_trajectories_3d(axes3d(), World((SPHERE,)), [Run(arc)], PARAMS)
    labels = [t.get_text() for t in out.legend.get_texts()]
    assert MODE_LABELS_3D[0] in labels and MODE_LABELS_3D[1] in labels
    assert not any("clockwise" in s for s in labels)


def test_occlusion_puts_hidden_parts_under_the_surfaces() -> None:
    # viewer far along +x (elev 0, azim 0); the sphere at x = -4 hides what lies behind
    # it at x < -5 near the x axis, and nothing at |y| > 1.5
    world = World((SPHERE,))
    ys = np.linspace(-3.0, 3.0, 61)
    pts = np.column_stack([np.full_like(ys, -6.0), ys, np.zeros_like(ys)])
    hid = hidden_points(world, pts, view_direction(0.0, 0.0))
    assert np.array_equal(hid, np.abs(ys) < 1.0 - 1e-9) or np.array_equal(hid, np.abs(ys) <= 1.0)
    modes = [0] * len(ys)
    arc = arc_3d(pts, modes, {})
    ax = axes3d()
    out = plot_trajectories_3d(ax, world, [Run(arc)], PARAMS, elev=0.0, azim=0.0)
    hidden = np.vstack([np.asarray(s) for s in out.hidden_paths[0]._segments3d])
    shown = np.vstack([np.asarray(s) for s in out.paths[0]._segments3d])
    assert np.all(np.abs(hidden[:, 1]) <= 1.2)
    assert np.any(np.abs(shown[:, 1]) > 2.0)
    assert out.hidden_paths[0].get_zorder() < out.obstacles[0].get_zorder()
    assert out.paths[0].get_zorder() > out.obstacles[0].get_zorder()
    assert np.allclose(out.hidden_paths[0].get_colors(), BLUE)


def test_mesh_fallback_agrees_with_the_exact_ray_test() -> None:
    @dataclass(frozen=True)
    class MeshOnly:
        inner: Any

        def mesh(self, resolution: int = 16) -> Any:
            return self.inner.mesh(resolution)

    @dataclass(frozen=True)
    class W:
        obstacles: tuple[Any, ...]
        workspace: Any = None

    box = Box3D((-1.0, -1.0, -1.0), (1.0, 2.0, 0.5))
    rng = np.random.default_rng(3)
    pts = rng.uniform(-4.0, 4.0, size=(400, 3))
    pts = pts[[box.distance(p) > 0.05 for p in pts]]
    d = view_direction(25.0, -70.0)
    exact = hidden_points(W((box,)), pts, d)
    mesh = hidden_points(W((MeshOnly(box),)), pts, d)
    assert exact.any() and not exact.all()
    assert np.array_equal(exact, mesh)


def test_auto_view_hides_less_than_the_worst_view() -> None:
    # a detour behind the sphere seen from -y would be hidden: the chosen view shows it
    arc, _, _ = detour()
    world = World((SPHERE,))
    out = plot_trajectories_3d(axes3d(), world, [Run(arc)], PARAMS)
    assert out.view is not None
    chosen = hidden_points(world, arc.x, view_direction(*out.view)).mean()
    worst = max(
        hidden_points(world, arc.x, view_direction(e, az)).mean()
        for e in (0.0, 24.0)
        for az in range(-180, 180, 30)
    )
    assert chosen <= worst
    assert chosen < 0.2


def test_pieces_split_where_the_visibility_changes() -> None:
    arc, _, _ = detour()
    hidden = np.zeros(len(arc) - 1, dtype=bool)
    hidden[2:4] = True
    pieces, modes, flags = mode_pieces_3d(np.asarray(arc.x), arc, hidden)
    assert list(flags[:3]) == [False, True, False]
    assert list(modes[:3]) == [0, 0, 0]
    # consecutive pieces share their end points: nothing of the path is lost
    assert np.allclose(pieces[0][-1], pieces[1][0])
    assert sum(len(p) - 1 for p in pieces) == int(np.sum(arc.j[1:] == arc.j[:-1]))


def test_avoidance_phases_and_plane_patch() -> None:
    arc, n0, _ = detour(z=0.0)
    (ph,) = avoidance_phases(arc)
    assert arc.m[ph.first] == 1 and arc.m[ph.last] == 1
    # the jump out follows: row last + 1 is its after-row (same t, j + 1, m = 0)
    assert arc.m[ph.last + 1] == 0 and arc.j[ph.last + 1] == arc.j[ph.last] + 1
    assert ph.first == n0 + 1  # just after the jump in (row n0 is its before-row)
    assert np.allclose(ph.a, (0.0, 0.0, 1.0))
    h = np.array([3.0, 0.0, 0.0])
    a = np.array([0.0, 0.6, 0.8])  # a ⟂ h
    pts = np.array([[3.0, 0.8, -0.6], [2.0, -0.8, 0.6]])
    c = plane_patch(h, a, pts, 0.5)
    assert np.allclose(c @ a, 0.0)  # in the plane through the origin with normal a


def test_norm_rise() -> None:
    arc, _, _ = detour()
    assert norm_rise(Run(arc)) == 0.0  # around the sphere, still closing in
    xs = np.array([[3.0, 0, 0], [2.0, 0, 0], [0.0, 2.5, 0.0], [1.0, 0, 0]])
    assert norm_rise(Run(arc_3d(xs, [0, 0, 1, 0], {2: (0.0, 0.0, 1.0)}))) == pytest.approx(0.5)


# -- write_run_figures on a 3D scenario -------------------------------------------------


@dataclass
class Scenario3D:
    name: str
    target: tuple[float, float, float]
    world: Any
    dimension: int = 3
    controller_type: str = "hybrid_convex_3d"


@dataclass
class Result:
    runs: list[Run] = field(default_factory=list)


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", data[16:24])


def test_write_run_figures_3d_writes_the_3d_set(tmp_path: Path, monkeypatch: Any) -> None:
    import hybridnav.viz.html3d as html3d

    monkeypatch.setattr(html3d, "plotly_available", lambda: False)  # PNGs only here
    arc, _, _ = detour()
    scen = Scenario3D("ball", (0.5, 0.0, -1.0), World((SPHERE,)))
    paths = write_run_figures(scen, Result([Run(arc)]), tmp_path / "out")
    assert [p.name for p in paths] == [
        "ball-trajectory.png",
        "ball-distance.png",
        "ball-norm.png",
    ]
    for p in paths:
        assert p.stat().st_size > 10_000
        w, h = _png_size(p)
        assert 450 <= w <= 2600 and 450 <= h <= 2600, (p.name, w, h)
    assert not (tmp_path / "out" / "ball-regions.png").exists()


def test_the_figures_are_chosen_by_the_family_not_guessed(tmp_path: Path) -> None:
    @dataclass
    class Bare:
        name: str
        target: tuple[float, float, float]
        world: Any

    arc, _, _ = detour()
    # a 3D world without a controller type: refused, not guessed from the world
    with pytest.raises(TypeError, match="controller_type"):
        write_run_figures(Bare("x", (0, 0, 0), World((SPHERE,))), Result([Run(arc)]), tmp_path)
    with pytest.raises(ValueError, match="no controller family 'no_such_type'"):
        write_run_figures(
            Scenario3D("x", (0, 0, 0), World((SPHERE,)), controller_type="no_such_type"),
            Result([Run(arc)]),
            tmp_path,
        )
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("status", ["timeout"])
def test_failed_run_is_marked(status: str) -> None:
    arc, _, _ = detour()
    out = plot_trajectories_3d(
        axes3d(), World((SPHERE,)), [Run(arc, status=status)], PARAMS, occlusion=False
    )
    (fail,) = out.failures
    assert np.allclose(np.column_stack(fail.get_data_3d()), [arc.x[-1]])
    assert f"run ended: {status}" in [t.get_text() for t in out.legend.get_texts()]
