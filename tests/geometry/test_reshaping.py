"""Obstacle reshaping M(O_W, α) (4.4) and the admissibility of α (§4.3, SPEC §2).

The reshaping (:mod:`hybridnav.geometry.reshaping`) takes shapes; the admissibility
checks (:mod:`hybridnav.control.admissibility`, rules of the chapter-4 controller) take
a world.  They are tested together because they share their worlds.

The closing's properties (extensive, idempotent, convex obstacles kept, gaps filled
exactly when the mathematics says so), bounded and unbounded worlds, fusion with the
wall, Assumption 4.1, Lemma 4.3 and Assumption 4.2 with their reasons, the α scan, ε_h,
and the accuracy of the reshaped distances against an independent reference built from
the exact offset curves of the true obstacles.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from hybridnav.control.admissibility import (
    admissibility,
    assumption_4_1,
    check_assumption_4_2,
    delta_bound,
    epsilon_h,
    largest_admissible_alpha,
    path_components,
)
from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace
from hybridnav.geometry import reshaping as reshaping_module
from hybridnav.geometry.reshaping import ReshapedWorld, reshape
from hybridnav.world import World

F = NDArray[np.float64]
ALPHA = 1.0
THRESHOLD_CORNERS = 2.0 * (math.sqrt(2.0) - 1.0)  # gap/α below which two corners fuse


def _scale(world: World) -> float:
    xmin, ymin, xmax, ymax = world.bounds(0.0)
    return max(1.0, xmax - xmin, ymax - ymin)


def _reshape(world: World, alpha: float, quad_segs: int = 64) -> ReshapedWorld:
    """M(O_W, α) of a world's shapes."""
    return reshape(world.obstacles, world.workspace, alpha, quad_segs)


def _poly(g: shapely.Polygon) -> Polygon:
    return Polygon(np.asarray(g.exterior.coords)[:-1])


def _corners(gap: float, at: tuple[float, float] = (6.0, 6.0)) -> World:
    """Two 3×3 squares whose right-angle corners face each other on a diagonal, ``gap``
    apart (corner (0, 0) of the first, (s, s) of the second, s = gap/√2)."""
    s = gap / math.sqrt(2.0)
    return World((Box((-3, -3), (0, 0)), Box((s, s), (s + 3, s + 3)))).translated(at)


def _parallel(gap: float) -> World:
    """Two 2×4 boxes with parallel faces ``gap`` apart."""
    return World((Box((3, 2), (5, 6)), Box((5 + gap, 2), (7 + gap, 6))))


def _hook(gap: float) -> World:
    """One polygon whose two right-angle corners face each other diagonally ``gap``
    apart, joined by an arm around a large enclosed pocket."""
    s = gap / math.sqrt(2.0)
    g = shapely.union_all(
        [
            shapely.box(0, 0, 3, 3),
            shapely.box(3 + s, 3 + s, 6 + s, 6 + s),
            shapely.box(-1, -1, 0, 12),
            shapely.box(-1, 11, 6 + s, 12),
            shapely.box(5 + s, 6, 6 + s, 12),
        ]
    )
    return World((_poly(g).translated((5, 5)),))


def _modified_distance(rw: ReshapedWorld, pts: F) -> F:
    """d(x, O^M) from the packed scene (O^M_0 included)."""
    d = np.asarray(rw.scene.observe_many(pts)["d"], dtype=np.float64)
    if rw.workspace is not None:
        dw = np.array([rw.scene.workspace_distance(float(x), float(y)) for x, y in pts])
        d = np.minimum(d, dw)
    return d


# ----------------------------------------------------------------------------------
# the closing's properties
# ----------------------------------------------------------------------------------


def _mixed_world(bounded: bool) -> World:
    star = [
        (r * math.cos(t), r * math.sin(t))
        for k, t in enumerate(np.linspace(0, 2 * math.pi, 14, endpoint=False))
        for r in [1.6 if k % 2 == 0 else 0.7]
    ]
    U = shapely.box(0, 0, 3, 3).difference(shapely.box(0.8, 0.7, 2.2, 4))  # slot 1.4 < 2α
    L = shapely.union_all([shapely.box(0, 0, 4, 0.8), shapely.box(0, 0, 0.8, 4)])
    obs = (
        Polygon(star).translated((-5, 4)),
        _poly(U).translated((2, 3)),
        _poly(L).translated((-6, -6)),
        Disk((5, -4), 1.2),
        Ellipse((6.4, -1.6), (1.5, 0.5), 0.4),  # fuses with the disk
        Box((-1, -6.5), (1, -4.5)),
    )
    ws = Workspace(Box((-9, -9), (9, 9))) if bounded else None
    return World(obs, ws)


@pytest.mark.parametrize("bounded", [False, True])
def test_closing_is_extensive(bounded: bool) -> None:
    world = _mixed_world(bounded)
    rw = _reshape(world, ALPHA)
    # GEOS chips convex corners (more for sharp ones, like the star's tips)
    tol = max(1e-5 * _scale(world), 3e-4 * ALPHA)
    for o in world.obstacles:
        pts = o.boundary_points(600)
        d = _modified_distance(rw, pts)
        assert d.max() <= tol, f"{o} sticks out of O^M by {d.max():.2e}"
        g = o.to_shapely(64)
        assert g.difference(rw.closed.buffer(tol)).area == 0.0


@pytest.mark.parametrize("bounded", [False, True])
def test_closing_is_idempotent(bounded: bool) -> None:
    world = _mixed_world(bounded)
    rw = _reshape(world, ALPHA)
    rw2 = reshape(rw.obstacles, rw.workspace, ALPHA)  # the modified shapes, reshaped again
    assert len(rw2.obstacles) == len(rw.obstacles)
    assert all(len(m) == 1 for m in rw2.members)
    tol = max(1e-5 * _scale(world), 5e-4 * ALPHA)
    if bounded:
        assert rw.free.hausdorff_distance(rw2.free) <= tol
        assert rw2.workspace_members == ()
    else:
        assert rw.closed.hausdorff_distance(rw2.closed) <= tol


def test_convex_obstacles_farther_than_2alpha_are_unchanged() -> None:
    obs = (
        Disk((3, 3), 1.0),
        Ellipse((-4, 3), (1.5, 0.5), 0.3),
        Box((-1, -6), (2, -4)),
        Polygon([(5, -5), (7, -5), (6, -3)]),
    )
    world = World(obs)
    assert world.r_bar > 2 * ALPHA
    rw = _reshape(world, ALPHA)
    assert len(rw.obstacles) == len(obs)
    assert sorted(rw.members) == [(0,), (1,), (2,), (3,)]
    tol = max(1e-5 * _scale(world), 3e-4 * ALPHA)
    for mod, (i,) in zip(rw.obstacles, rw.members, strict=True):
        orig = obs[i]
        # both ways: the modified boundary is on the original one and vice versa
        assert max(orig.distance(p) for p in mod.boundary_points(800)) <= tol
        assert max(mod.distance(p) for p in orig.boundary_points(800)) <= tol
        assert abs(shapely.Polygon(mod.vertex_array).area - orig.to_shapely(256).area) < 1e-3


@pytest.mark.parametrize("ratio", [0.3, 1.0, 1.8, 1.98])
def test_gap_between_parallel_faces_narrower_than_2alpha_is_filled(ratio: float) -> None:
    gap = ratio * ALPHA
    rw = _reshape(_parallel(gap), ALPHA)
    assert len(rw.obstacles) == 1 and rw.members == ((0, 1),)
    mid = (5 + gap / 2, 4.0)
    assert rw.distance(*mid) == 0.0
    # the bridge's end is the arc of the α-ball resting on the two corners: it dips
    # α − √(α² − (gap/2)²) below the faces' ends
    dip = ALPHA - math.sqrt(ALPHA**2 - (gap / 2) ** 2)
    assert rw.distance(5 + gap / 2, 6.0 + 0.1) == pytest.approx(0.1 + dip, abs=5e-4)
    assert rw.distance(5 + gap / 2, 6.0 - dip - 2e-3) == 0.0


@pytest.mark.parametrize("ratio", [2.02, 2.5, 4.0])
def test_gap_between_parallel_faces_wider_than_2alpha_is_not_filled(ratio: float) -> None:
    gap = ratio * ALPHA
    world = _parallel(gap)
    rw = _reshape(world, ALPHA)
    assert len(rw.obstacles) == 2
    mid = (5 + gap / 2, 4.0)
    assert rw.distance(*mid) == pytest.approx(gap / 2, abs=1e-6)
    assert check_assumption_4_2(rw).ok


@pytest.mark.parametrize(
    ("ratio", "fused"),
    [
        (0.5, True),
        (THRESHOLD_CORNERS * 0.97, True),
        (THRESHOLD_CORNERS * 1.03, False),
        (1.2, False),
        (1.9, False),
    ],
)
def test_two_right_angle_corners_fuse_only_below_2alpha_sqrt2_minus_1(
    ratio: float, fused: bool
) -> None:
    gap = ratio * ALPHA
    world = _corners(gap)
    rw = _reshape(world, ALPHA)
    s = gap / math.sqrt(2.0)
    mid = (6 + s / 2, 6 + s / 2)
    assert (len(rw.obstacles) == 1) == fused
    assert (rw.distance(*mid) == 0.0) == fused


# ----------------------------------------------------------------------------------
# bounded and unbounded worlds
# ----------------------------------------------------------------------------------


def test_unbounded_world_fields() -> None:
    world = _corners(0.5)
    rw = _reshape(world, ALPHA)
    assert rw.workspace is None and rw.free.is_empty
    assert rw.alpha == ALPHA and rw.quad_segs == 64 and rw.free_components == 1
    assert rw.workspace_members == ()
    assert rw.scene.n_obstacles == 1
    assert rw.closed.area == pytest.approx(shapely.Polygon(rw.obstacles[0].vertex_array).area)
    assert rw.target_distance == pytest.approx(world.target_distance, abs=3e-4 * ALPHA)


def test_empty_worlds() -> None:
    rw = _reshape(World(()), ALPHA)
    assert rw.obstacles == () and rw.closed.is_empty and math.isinf(rw.target_distance)
    rep = admissibility(World(()), ALPHA, 0.3)
    assert rep.ok and math.isinf(rep.eps_h) and math.isinf(rep.delta_max)


def test_bounded_world_rounds_the_workspace_corners() -> None:
    world = World((), Workspace(Box((-5, -4), (5, 4))))
    rw = _reshape(world, ALPHA)
    assert rw.obstacles == () and rw.workspace is not None
    # O^M_0 ∩ W is the four corners cut off by quarter circles of radius α
    assert rw.closed.area == pytest.approx((4.0 - math.pi) * ALPHA**2, rel=1e-3)
    c = np.array([5 - ALPHA, 4 - ALPHA])  # centre of the top-right fillet
    for t in np.linspace(0.1, 1.4, 5):
        p = c + 0.6 * ALPHA * np.array([math.cos(t), math.sin(t)])
        assert rw.distance(*p) == pytest.approx(0.4 * ALPHA, abs=2e-4)
    assert rw.distance(5 - 0.01, 4 - 0.01) == 0.0  # inside the fillet
    assert rw.distance(0, 0) == pytest.approx(4.0)


def test_obstacle_fusing_with_the_wall_joins_the_modified_workspace() -> None:
    ws = Workspace(Box((-6, -6), (6, 6)))
    near = Box((-2, 6 - 0.5 * ALPHA - 1.5), (2, 6 - 0.5 * ALPHA))  # 0.5α below the top wall
    far = Box((-1, -3), (1, -1))
    world = World((near, far), ws)
    rw = _reshape(world, ALPHA)
    assert rw.workspace_members == (0,)
    assert rw.members == ((1,),)
    assert rw.workspace is not None and not rw.workspace.is_convex
    assert rw.distance(0.0, 6 - 0.25 * ALPHA) == 0.0  # the gap is part of O^M_0
    assert rw.distance(0.0, 6 - 0.5 * ALPHA - 1.5 - 0.3) == pytest.approx(0.3, abs=1e-6)
    assert admissibility(world, ALPHA, 0.3).ok


def test_free_pocket_enclosed_by_an_obstacle_is_filled() -> None:
    ring = shapely.box(0, 0, 8, 8).difference(shapely.box(1, 1, 7, 7))
    ring = ring.difference(shapely.box(3.8, -1, 4.2, 2))  # a 0.4 slit: filled
    world = World((_poly(ring).translated((4, 4)),))
    rw = _reshape(world, ALPHA)
    assert len(rw.obstacles) == 1 and rw.free_components == 2
    assert rw.distance(8.0, 8.0) == 0.0
    rep = admissibility(world, ALPHA, 0.3)
    assert not rep.ok and not rep.w_alpha_connected and rep.w_alpha_components == 2
    bounded = World(world.obstacles, Workspace(Box((-2, -2), (16, 16))))
    rwb = _reshape(bounded, ALPHA)
    assert rwb.free_components == 2 and len(rwb.obstacles) == 1
    assert rwb.distance(8.0, 8.0) == 0.0 and rwb.closed.contains(shapely.Point(8, 8))
    assert rwb.free.covers(shapely.Point(0, 0))


def test_reshape_refuses_bad_input() -> None:
    world = _corners(0.5)
    for a in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match="alpha"):
            _reshape(world, a)
    with pytest.raises(ValueError, match="quad_segs"):
        _reshape(world, 1.0, quad_segs=0)
    with pytest.raises(ValueError, match="empty"):
        _reshape(World((), Workspace(Box((-1, -1), (1, 1)))), 1.5)
    from hybridnav.geometry import Box3D, Sphere, Workspace3D

    with pytest.raises(ValueError, match="2D shapes: obstacle 1 is a Sphere"):
        reshape((Box((1, 1), (2, 2)), Sphere((0, 0, 5), 1.0)), None, 1.0)
    with pytest.raises(ValueError, match="2D shapes: the workspace is a Workspace3D"):
        reshape((), Workspace3D(Box3D((-5, -5, -5), (5, 5, 5))), 1.0)
    with pytest.raises(TypeError, match="not iterable"):
        reshape(world, None, 1.0)  # type: ignore[arg-type]  # a World is not its shapes


def test_reshape_takes_shapes_and_reexports_nothing_of_chapter_4() -> None:
    """The geometry layer takes the obstacles and the workspace, not a World; the
    admissibility of α lives with the chapter-4 controller."""
    world = _mixed_world(True)
    rw = reshape(list(world.obstacles), world.workspace, ALPHA)
    assert rw.obstacles == _reshape(world, ALPHA).obstacles
    for name in ("admissibility", "largest_admissible_alpha", "to_world"):
        assert not hasattr(reshaping_module, name) and not hasattr(rw, name)


# ----------------------------------------------------------------------------------
# Assumption 4.1, Lemma 4.3, Assumption 4.2
# ----------------------------------------------------------------------------------


def test_assumption_4_1() -> None:
    ws = Workspace(Box((-6, -4), (6, 4)))
    wall = Box((1, -4.5), (2, 4 - 0.5))  # leaves a 0.5 gap at the top: < 2ra for ra = 0.3
    ok, n, d0, reasons = assumption_4_1(World((wall,), ws), 0.3)
    assert not ok and n == 2
    assert "not path-connected: it has 2 components" in reasons[0]
    ok, n, _, _ = assumption_4_1(World((wall,), ws), 0.2)
    assert ok and n == 1
    near = World((Box((0.25, -1), (2, 1)),))
    ok, _, d0, reasons = assumption_4_1(near, 0.3)
    assert not ok and d0 == pytest.approx(0.25)
    assert "target is not in the interior of W_ra" in reasons[0]


def test_lemma_4_3_w_alpha_connected() -> None:
    ws = Workspace(Box((-6, -4), (6, 4)))
    wall = Box((1, -4.5), (2, 4 - 1.5))  # a 1.5 gap: W_ra connected, W_α (α = 1) not
    rep = admissibility(World((wall,), ws), ALPHA, 0.3)
    assert rep.assumption_4_1 and not rep.w_alpha_connected and rep.w_alpha_components == 2
    assert not rep.ok
    assert any("W_α is not path-connected for α = 1: it has 2 components" in r for r in rep.reasons)
    assert admissibility(World((wall,), ws), 0.7, 0.3).ok


def test_lemma_4_3_target_condition() -> None:
    # the target near the inner corner of an L: d(0, W_α) = √2(α − 0.35) > α − ra
    L = shapely.union_all([shapely.box(0, 0, 4, 1), shapely.box(0, 0, 1, 4)])
    world = World((_poly(L).translated((-1.35, -1.35)),))
    rep = admissibility(world, ALPHA, 0.3)
    assert rep.assumption_4_1 and rep.w_alpha_connected and rep.assumption_4_2
    assert not rep.target_condition
    assert rep.target_distance_w_alpha == pytest.approx(math.sqrt(2) * 0.65, rel=1e-4)
    assert any("(Lemma 4.3, condition 2)" in r for r in rep.reasons)
    # Lemma 4.4 fails with it: the target is within ra of the fillet
    assert rep.target_distance_modified == pytest.approx(1 - math.sqrt(2) * 0.65, abs=1e-4)
    assert any("not in the interior of V_ra" in r for r in rep.reasons)
    assert math.isnan(rep.eps_h) and math.isnan(rep.delta_max)


def test_alpha_must_exceed_ra() -> None:
    rep = admissibility(_parallel(3.0), 0.3, 0.4)
    assert not rep.ok and not rep.alpha_above_ra
    assert any("must be greater than ra" in r for r in rep.reasons)


@pytest.mark.parametrize("ratio", [THRESHOLD_CORNERS * 1.05, 1.2, 1.6, 1.95])
def test_assumption_4_2_fails_for_two_unfused_corners_closer_than_2alpha(ratio: float) -> None:
    gap = ratio * ALPHA
    world = _corners(gap)
    rep = admissibility(world, ALPHA, 0.3)
    assert rep.assumption_4_1 and rep.w_alpha_connected and rep.target_condition
    assert not rep.ok and rep.assumption_4_2 is False
    rb = rep.rolling_ball
    assert rb is not None and rb.point is not None and rb.between is not None
    assert rb.between[0] != rb.between[1]
    s = gap / math.sqrt(2.0)
    assert math.dist(rb.point, (6 + s / 2, 6 + s / 2)) < 0.05 * ALPHA
    assert rb.distance < ALPHA
    assert any(r.startswith("Assumption 4.2 fails for α = 1") for r in rep.reasons)


@pytest.mark.parametrize("ratio", [0.5, 2.05, 3.0])
def test_assumption_4_2_holds_for_fused_or_far_corners(ratio: float) -> None:
    rw = _reshape(_corners(ratio * ALPHA), ALPHA)
    assert check_assumption_4_2(rw).ok


def test_assumption_4_2_fails_on_one_connected_modified_obstacle() -> None:
    world = _hook(1.2 * ALPHA)
    rw = _reshape(world, ALPHA)
    assert len(rw.obstacles) == 1
    rb = check_assumption_4_2(rw)
    assert not rb.ok and rb.between == (0, 0)
    s = 1.2 / math.sqrt(2.0)
    assert rb.point is not None and math.dist(rb.point, (8 + s / 2, 8 + s / 2)) < 0.05
    why = rb.reason(rw)
    assert why is not None and "two distinct closest points on O^M_1 (from O_1)" in why
    # the same shape with the corners 0.5 apart fuses there: no failure
    assert check_assumption_4_2(_reshape(_hook(0.5), ALPHA)).ok


def _projection_jumps(rw: ReshapedWorld, step: float, box: tuple[float, ...]) -> float:
    """Brute force: the largest jump of Π(x, O^M) between grid neighbours x with
    0 < d(x, O^M) < 0.7α; the projection is (α/(α − d))-Lipschitz where it is unique
    (≤ 3.4 here), so a jump far above 4·step means two closest points in between."""
    x0, y0, x1, y1 = box
    gx, gy = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    o = rw.scene.observe_many(pts)
    d = np.asarray(o["d"]).reshape(gx.shape)
    cx = np.asarray(o["cx"]).reshape(gx.shape)
    cy = np.asarray(o["cy"]).reshape(gx.shape)
    near = (d > 0) & (d < 0.7 * rw.alpha)
    worst = 0.0
    for a, b in (((slice(None), slice(1, None)), (slice(None), slice(None, -1))),
                 ((slice(1, None), slice(None)), (slice(None, -1), slice(None)))):  # fmt: skip
        jump = np.hypot(cx[a] - cx[b], cy[a] - cy[b])
        worst = max(worst, float(np.max(np.where(near[a] & near[b], jump, 0.0))))
    return worst


def test_assumption_4_2_check_agrees_with_brute_force_projection() -> None:
    step = 0.04
    cases = [(_mixed_world(False), True), (_corners(1.4), False), (_hook(1.2), False)]
    for world, expect_ok in cases:
        rw = _reshape(world, ALPHA)
        jump = _projection_jumps(rw, step, world.bounds(ALPHA))
        # polygonised arcs: jumps up to a chord (π/128·α) on the bisectors of chords
        brute_ok = jump < 4 * step + math.pi / 128 * ALPHA + 1e-9
        assert brute_ok == expect_ok, jump
        assert check_assumption_4_2(rw).ok == expect_ok


def test_path_components_counts_touching_parts_once() -> None:
    a = shapely.box(0, 0, 1, 1)
    b = shapely.box(1, 1, 2, 2)  # touches a at a point
    mp = shapely.MultiPolygon([a, b])
    assert path_components(mp, touch_tol=1e-9) == 1
    assert path_components(mp, touch_tol=-1.0) == 2
    assert path_components(shapely.MultiPolygon([a, shapely.box(3, 3, 4, 4)]), 1e-9) == 2
    assert path_components(shapely.Polygon(), 1e-9) == 0


# ----------------------------------------------------------------------------------
# the α scan, ε_h and δ
# ----------------------------------------------------------------------------------


def test_largest_admissible_alpha_is_not_fooled_by_non_monotonicity() -> None:
    """Corners 1 apart: admissible for α < 0.5 (unfused, ≥ 2α apart), not for
    α ∈ (0.5, 1/(2(√2 − 1)) ≈ 1.207) (unfused, closer than 2α: Assumption 4.2 fails,
    though W_α stays connected), admissible again above (fused)."""
    world = _corners(1.0)
    assert admissibility(world, 0.8, 0.1).w_alpha_connected  # connectivity alone passes
    assert not admissibility(world, 0.8, 0.1).ok
    scan = largest_admissible_alpha(world, 0.1, alpha_max=2.0)
    assert scan.alpha is not None and scan.best is not None and scan.best.ok
    assert 0.5 - 2 * scan.resolution <= scan.alpha < 0.5
    assert scan.first_failure is not None and scan.first_failure.alpha >= 0.5
    assert scan.first_failure.alpha - scan.alpha <= 1.01 * scan.resolution + 1e-12
    assert all(ok for a, ok in scan.tested if a <= scan.alpha)
    anywhere = largest_admissible_alpha(world, 0.1, alpha_max=2.0, interval=False)
    assert anywhere.alpha is not None and 1.207 <= anywhere.alpha <= 2.0


def test_largest_admissible_alpha_bounded_default_range() -> None:
    ws = Workspace(Box((-6, -6), (6, 6)))
    world = World((Box((1, 1), (3, 3)),), ws)  # 3 from the walls: fuses at α ≥ 1.5
    scan = largest_admissible_alpha(world, 0.3)
    g = np.linspace(-6, 6, 241)
    inradius = max(world.clearance((x, y)) for x in g for y in g)
    assert scan.alpha_max == pytest.approx(inradius, abs=0.06)  # the free space's inradius
    assert scan.alpha is not None and scan.alpha > 0.3
    for a, ok in scan.tested:
        assert ok == admissibility(world, a, 0.3).ok
    bad = largest_admissible_alpha(World((Box((0.1, -1), (2, 1)),)), 0.3)
    assert bad.alpha is None and "Assumption 4.1" in bad.reasons[0]


def test_epsilon_h_hand_computed() -> None:
    # d(0, O^M) = 1, ra = 0.6: √(1 − 0.36) − 0.4 = 0.8 − 0.4
    assert epsilon_h(1.0, 0.6) == pytest.approx(0.4)
    assert delta_bound(1.0, 0.6) == pytest.approx(0.4)
    assert math.isnan(epsilon_h(0.5, 0.6)) and math.isnan(delta_bound(0.6, 0.6))
    assert math.isinf(epsilon_h(math.inf, 0.6))  # no obstacle: no bound
    from hybridnav.control import nonconvex2d

    assert nonconvex2d.epsilon_h is epsilon_h  # one definition, the controller's defaults use it
    world = World((Box((1.0, -2), (3, 2)), Box((-4, -4), (-2, -2))))
    rep = admissibility(world, 0.9, 0.6)
    assert rep.ok, rep.reasons
    assert rep.target_distance_modified == pytest.approx(1.0, abs=1e-9)
    assert rep.eps_h == pytest.approx(0.4, abs=1e-9)
    assert rep.delta_max == pytest.approx(0.4, abs=1e-9)
    assert "admissible" in rep.summary() and "ε_h = 0.4" in rep.summary()


def test_admissibility_reuses_the_reshaped_world() -> None:
    world = _mixed_world(True)
    rw = _reshape(world, 0.8)
    rep = admissibility(world, 0.8, 0.3, reshaped=rw)
    assert rep.ok, rep.reasons
    assert rep.reshaped is rw
    with pytest.raises(ValueError, match="built with"):
        admissibility(world, 0.9, 0.3, reshaped=rw)
    scan = largest_admissible_alpha(world, 0.3, ratio=1.2, levels=0)
    assert scan.best is not None and scan.alpha == scan.tested[-2][0]
    assert scan.first_failure is not None and scan.first_failure.alpha == scan.tested[-1][0]


# ----------------------------------------------------------------------------------
# accuracy of the reshaped distances against an independent reference
# ----------------------------------------------------------------------------------


def _true_clearance(world: World, pts: F) -> F:
    """d(x, O_W ∪ O_0) from shapely on the true polygons (independent of the closing):
    the nearest edge from an STR-tree, 0 inside an obstacle or outside W."""
    loops = [o.vertex_array for o in world.obstacles]
    if world.workspace is not None:
        loops.append(world.workspace.vertex_array)
    edges = shapely.linestrings(
        np.concatenate([np.stack([v, np.roll(v, -1, axis=0)], axis=1) for v in loops])
    )
    tree = shapely.STRtree(edges)
    _, d = tree.query_nearest(shapely.points(pts), return_distance=True, all_matches=False)
    d = np.asarray(d, dtype=np.float64)
    if world.obstacles:
        u = shapely.union_all([shapely.Polygon(v) for v in loops[: len(world.obstacles)]])
        shapely.prepare(u)
        d[shapely.contains_xy(u, pts[:, 0], pts[:, 1])] = 0.0
    if world.workspace is not None:
        w = shapely.Polygon(world.workspace.vertex_array)
        shapely.prepare(w)
        d[~shapely.contains_xy(w, pts[:, 0], pts[:, 1])] = 0.0
    return d


def _w_alpha_boundary(world: World, a: float, s: float) -> F:
    """Points of ∂W_α, W_α = {x : d(x, O_W ∪ O_0) ≥ α}, from the exact offset curves.

    ∂W_α lies on the offsets by α of the true boundary: each edge moved by α along its
    normal, and circles of radius α about the vertices.  Sample them (spacing s), add
    their pairwise intersections (the corners of W_α, exactly), keep the points whose
    exact clearance is α.
    """
    loops = [(o.vertex_array, 1.0) for o in world.obstacles]
    if world.workspace is not None:
        loops.append((world.workspace.vertex_array, -1.0))
    segs, centres, cand = [], [], []
    for v, sign in loops:
        e = np.roll(v, -1, axis=0) - v
        t = e / np.hypot(e[:, 0], e[:, 1])[:, None]
        n = sign * np.column_stack([t[:, 1], -t[:, 0]])  # outward of the obstacle
        segs.append(np.hstack([v + a * n, np.roll(v, -1, axis=0) + a * n]))
        centres.append(v)
        # at vertex k the offset arc turns from the normal of edge k−1 to that of edge k
        # (convex vertices; elsewhere it is closer than α to an edge and filtered out)
        n_in = np.roll(n, 1, axis=0)
        a0 = np.arctan2(n_in[:, 1], n_in[:, 0])
        turn = (np.arctan2(n[:, 1], n[:, 0]) - a0 + math.pi) % (2 * math.pi) - math.pi
        for k in np.flatnonzero(sign * turn > 0):
            th = a0[k] + np.linspace(0.0, turn[k], max(2, math.ceil(abs(turn[k]) * a / s) + 1))
            cand.append(v[k] + a * np.column_stack([np.cos(th), np.sin(th)]))
    S = np.vstack(segs)
    C = np.vstack(centres)
    P, D = S[:, :2], S[:, 2:] - S[:, :2]
    for p, d in zip(P, D, strict=True):
        m = max(2, math.ceil(math.hypot(*d) / s) + 1)
        cand.append(p + np.linspace(0, 1, m)[:, None] * d)
    # circle–circle
    dd = C[None, :, :] - C[:, None, :]
    L = np.hypot(dd[..., 0], dd[..., 1])
    i, j = np.nonzero((L > 0) & (L < 2 * a))
    if len(i):
        mid = 0.5 * (C[i] + C[j])
        h = np.sqrt(a * a - (L[i, j] / 2) ** 2)[:, None]
        u = dd[i, j] / L[i, j][:, None]
        perp = np.column_stack([-u[:, 1], u[:, 0]])
        cand += [mid + h * perp, mid - h * perp]
    # segment–circle
    A = np.einsum("ij,ij->i", D, D)
    for c in C:
        f = P - c
        B = 2 * np.einsum("ij,ij->i", f, D)
        disc = B * B - 4 * A * (np.einsum("ij,ij->i", f, f) - a * a)
        ok = disc >= 0
        for sg in (1.0, -1.0):
            t = (-B[ok] + sg * np.sqrt(disc[ok])) / (2 * A[ok])
            k = (t >= 0) & (t <= 1)
            cand.append(P[ok][k] + t[k][:, None] * D[ok][k])
    # segment–segment
    cross = D[:, None, 0] * D[None, :, 1] - D[:, None, 1] * D[None, :, 0]
    w = P[None, :, :] - P[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * D[None, :, 1] - w[..., 1] * D[None, :, 0]) / cross
        u2 = (w[..., 0] * D[:, None, 1] - w[..., 1] * D[:, None, 0]) / cross
    ii, jj = np.nonzero(np.isfinite(t) & (t >= 0) & (t <= 1) & (u2 >= 0) & (u2 <= 1))
    cand.append(P[ii] + t[ii, jj][:, None] * D[ii])
    pts = np.vstack(cand)
    return pts[_true_clearance(world, pts) >= a * (1 - 1e-9)]


def _as_polygon(o: Polygon | Box | Disk | Ellipse) -> Polygon | Box:
    """A disk or an ellipse as an inscribed 40-gon (the reference needs polygons)."""
    if isinstance(o, Polygon | Box):
        return o
    t = np.linspace(0, 2 * math.pi, 40, endpoint=False)
    if isinstance(o, Ellipse):
        return Polygon(o.point_at(t))
    return Polygon(np.asarray(o.center) + o.radius * np.column_stack([np.cos(t), np.sin(t)]))


def _polygon_world(bounded: bool) -> World:
    """The mixed world with its disk and ellipse replaced by polygons."""
    world = _mixed_world(bounded)
    return World(tuple(_as_polygon(o) for o in world.obstacles), world.workspace)


@pytest.mark.parametrize("bounded", [False, True])
def test_reshaped_distance_matches_independent_reference(
    bounded: bool, capsys: pytest.CaptureFixture[str]
) -> None:
    """d(x, O^M) = α − d(x, W_α) for x ∈ V_0 within α of O^M (under Assumption 4.2,
    Remark 4.2: V_0 is the union of the α-balls centred in W_α, each tangent to O^M)."""
    a = 0.8
    world = _polygon_world(bounded)
    rw = _reshape(world, a)
    assert admissibility(world, a, 0.3, reshaped=rw).ok
    rng = np.random.default_rng(7)
    x0, y0, x1, y1 = world.bounds(a)
    pts = rng.uniform((x0, y0), (x1, y1), (12000, 2))
    d_lib = _modified_distance(rw, pts)
    clear = _true_clearance(world, pts)
    band = (d_lib > 0) & (d_lib < 0.95 * a) & (clear < a)
    assert band.sum() > 1500
    tree = cKDTree(_w_alpha_boundary(world, a, 0.003 * a))
    d_ref = a - tree.query(pts[band])[0]
    err = np.abs(d_lib[band] - d_ref)
    with capsys.disabled():
        print(f"\nreshaping accuracy ({'bounded' if bounded else 'unbounded'}, α = {a}): "
              f"max |d_lib − d_ref| = {err.max():.2e} = {err.max() / a:.1e}·α over "
              f"{band.sum()} points")  # fmt: skip
    assert err.max() < 1e-3 * a  # γ ∈ (0, α − ra) is ~0.1–0.5·α: well under it
    # membership: points of W_α are in V_0 at least α from O^M; points outside W_α
    # farther than α from it are in O^M
    in_w_alpha = clear >= a * 1.001
    assert np.all(d_lib[in_w_alpha] >= a * 0.999)
    outside = (clear > 0) & (clear < a)
    d_w = tree.query(pts[outside])[0]
    assert np.all(d_lib[outside][d_w > a * 1.001] == 0.0)
