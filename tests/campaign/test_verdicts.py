"""The per-run verdicts of hybridnav.campaign.verdicts: each one fails on a crafted arc
that breaks its claim and passes on one that keeps it; null where it does not apply."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from hybridnav.campaign.verdicts import (
    CLEARANCE_TOL,
    HIT_TOL,
    NORM_TOL,
    PLANE_TOL,
    VERDICT_NAMES,
    RunFacts,
    hit_points,
    ok_arrival,
    ok_clearance,
    ok_finite_jumps,
    ok_hit_decrease,
    ok_no_half_line_return,
    ok_norm_nonincreasing,
    ok_plane,
    ok_u_continuity,
    verdicts,
)
from hybridnav.control.convex2d import ConvexState
from hybridnav.control.convex3d import State3D
from hybridnav.control.nonconvex2d import NonconvexState
from hybridnav.geometry import Box3D, Disk, Sphere
from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.world import World

WORLD_2D = World((Disk((3.0, 0.0), 1.0),))
SPHERES = World((Sphere((3.0, 0.0, 0.0), 1.0),))
MIXED_3D = World((Sphere((3.0, 0.0, 0.0), 1.0), Box3D((-4.0, -1.0, -1.0), (-3.0, 1.0, 1.0))))


@dataclass(frozen=True)
class P:
    """The parameters a verdict reads (rs, ε, s, max_jumps)."""

    rs: float = 0.1
    epsilon: float = 0.2
    s: tuple[float, float] = (0.0, -1.0)
    max_jumps: int = 100


def arc_of(
    x: Sequence[Sequence[float]],
    q: Sequence[Any],
    *,
    u: Sequence[Sequence[float]] | None = None,
    clearance: Sequence[float] | None = None,
) -> HybridArc:
    """An arc through the rows x with discrete states q; a jump wherever q changes
    between consecutive rows with the same x (two rows, as the solver records them)."""
    xa = np.asarray(x, dtype=float)
    n = len(xa)
    ua = np.zeros_like(xa) if u is None else np.asarray(u, dtype=float)
    ja = np.zeros(n, dtype=np.int64)
    ta = np.zeros(n)
    jumps = []
    j = 0
    for i in range(1, n):
        if q[i] != q[i - 1] and np.array_equal(xa[i], xa[i - 1]):
            jumps.append(JumpEvent(i - 1, float(ta[i - 1]), j, xa[i - 1].copy(), q[i - 1], q[i]))
            j += 1
            ta[i] = ta[i - 1]
        else:
            ta[i] = ta[i - 1] + 0.01
        ja[i] = j
    c = np.full(n, 1.0) if clearance is None else np.asarray(clearance, dtype=float)
    m = np.array([int(getattr(s, "m", 0)) for s in q], dtype=np.int64)
    return HybridArc(ta, ja, xa, ua, m, tuple(q), c, tuple(jumps))


def facts(ctype: str, status: str = "reached", **kw: Any) -> RunFacts:
    return RunFacts(status=status, controller_type=ctype, **kw)


def test_every_verdict_is_a_row_column() -> None:
    arc = arc_of([[1.0, 0.0], [0.5, 0.0]], [ConvexState()] * 2)
    v = verdicts(arc, P(), WORLD_2D, facts("hybrid_convex_2d"))
    assert tuple(v) == VERDICT_NAMES


# -- clearance ----------------------------------------------------------------------------


def test_clearance_is_rs_minus_the_tolerance() -> None:
    run = facts("apf")
    ok = arc_of([[1.0, 0.0]] * 3, [None] * 3, clearance=[0.5, 0.1 - 0.5 * CLEARANCE_TOL, 0.3])
    bad = arc_of([[1.0, 0.0]] * 3, [None] * 3, clearance=[0.5, 0.1 - 2 * CLEARANCE_TOL, 0.3])
    assert ok_clearance(ok, P(rs=0.1), WORLD_2D, run) is True
    # a clearance of 0.098 is not a collision (it is > 0) but breaks the margin rs
    assert ok_clearance(bad, P(rs=0.1), WORLD_2D, run) is False
    assert ok_clearance(ok, object(), WORLD_2D, run) is None  # no rs


def test_arrival_is_the_status() -> None:
    arc = arc_of([[1.0, 0.0]], [None])
    assert ok_arrival(arc, P(), WORLD_2D, facts("apf", "reached")) is True
    assert ok_arrival(arc, P(), WORLD_2D, facts("apf", "stalled")) is False


def test_finite_jumps() -> None:
    arc = arc_of([[1.0, 0.0]] * 2, [ConvexState()] * 2)
    assert ok_finite_jumps(arc, P(), WORLD_2D, facts("hybrid_convex_2d")) is True
    assert ok_finite_jumps(arc, P(), WORLD_2D, facts("hybrid_convex_2d", "zeno")) is False
    many = arc_of([[1.0, 0.0]] * 5, [ConvexState(m=i % 2) for i in range(5)])
    assert len(many.jumps) == 4
    assert ok_finite_jumps(many, P(max_jumps=4), WORLD_2D, facts("hybrid_convex_2d")) is False
    assert ok_finite_jumps(many, P(max_jumps=5), WORLD_2D, facts("hybrid_convex_2d")) is True
    assert ok_finite_jumps(arc, P(), WORLD_2D, facts("apf")) is None


# -- chapter 4: hit points ----------------------------------------------------------------


def _two_avoidances(h2: tuple[float, float]) -> HybridArc:
    """Land at h1 = (5, 0), leave, land again at h2."""
    h1 = (5.0, 0.0)
    x = [[6.0, 0.0], list(h1), list(h1), [4.0, 1.0], [4.0, 1.0], list(h2), list(h2), [0.1, 0.0]]
    q = [
        NonconvexState(0, (6.0, 0.0)),
        NonconvexState(0, (6.0, 0.0)),
        NonconvexState(1, h1),
        NonconvexState(1, h1),
        NonconvexState(0, h1),
        NonconvexState(0, h1),
        NonconvexState(1, h2),
        NonconvexState(1, h2),
    ]
    return arc_of(x, q)


def test_hit_points_are_read_off_the_landings() -> None:
    arc = _two_avoidances((3.0, 0.0))
    assert [tuple(h) for h in hit_points(arc)] == [(5.0, 0.0), (3.0, 0.0)]


def test_hit_point_decrease_by_epsilon() -> None:
    run = facts("hybrid_nonconvex_2d")
    eps = 0.2
    good = _two_avoidances((5.0 - eps, 0.0))  # exactly ε closer: kept
    bad = _two_avoidances((5.0 - eps + 2 * HIT_TOL, 0.0))  # closer, but by less than ε
    worse = _two_avoidances((0.0, 6.0))  # farther (the issue's ‖h₂‖ > ‖h₁‖)
    assert ok_hit_decrease(good, P(epsilon=eps), WORLD_2D, run) is True
    assert ok_hit_decrease(bad, P(epsilon=eps), WORLD_2D, run) is False
    assert ok_hit_decrease(worse, P(epsilon=eps), WORLD_2D, run) is False
    assert ok_hit_decrease(good, P(epsilon=eps), WORLD_2D, facts("hybrid_convex_2d")) is None


# -- chapter 3: continuity and the half-line ---------------------------------------------


def _switch(u_before: Sequence[float], u_after: Sequence[float]) -> HybridArc:
    x = [[5.0, 1.0], [4.0, 1.0], [4.0, 1.0], [3.0, 1.5]]
    q = [ConvexState(0), ConvexState(0), ConvexState(1, 0), ConvexState(1, 0)]
    u = [[-1.0, -0.2], list(u_before), list(u_after), [-0.5, 0.5]]
    return arc_of(x, q, u=u)


def test_u_continuity_across_jumps() -> None:
    run = facts("hybrid_convex_2d")
    cont = _switch([-0.8, -0.2], [-0.8, -0.2 + 1e-7])
    jump = _switch([-0.8, -0.2], [-0.2, 0.8])
    assert ok_u_continuity(cont, P(), WORLD_2D, run) is True
    assert ok_u_continuity(jump, P(), WORLD_2D, run) is False
    # where Proposition 3.1 is not the claim: null
    for other in (
        facts("hybrid_convex_2d", sensing="lidar"),
        facts("hybrid_convex_2d", sampled=True),
        facts("hybrid_convex_2d", model="unicycle"),
        facts("hybrid_nonconvex_2d"),
    ):
        assert ok_u_continuity(jump, P(), WORLD_2D, other) is None


def test_no_return_to_the_half_line() -> None:
    """s = (0, −1): ν−1(s) = (1, 0), the half-line is the positive x1 axis."""
    run = facts("hybrid_convex_2d")
    q0 = ConvexState(0)
    qa = ConvexState(1, 0)
    # from (−5, 1): round an obstacle and on to the target without crossing x1 > 0, x2 = 0
    kept = arc_of([[-5.0, 1.0], [-2.0, 0.5], [-1.0, 0.2], [0.0, 0.01]], [q0, q0, qa, q0])
    # circling the target: from x2 > 0 over to x2 < 0 at x1 = 2 > 0
    circled = arc_of([[-5.0, 1.0], [1.0, 2.0], [2.0, 1.0], [2.0, -1.0]], [q0, qa, qa, qa])
    # landing exactly on the half-line counts too
    touched = arc_of([[-5.0, 1.0], [1.0, 2.0], [3.0, 0.0]], [q0, qa, qa])
    # crossing the opposite half-line (behind the start) is not the lemma's
    behind = arc_of([[-5.0, 1.0], [-5.0, -1.0]], [q0, q0])
    assert ok_no_half_line_return(kept, P(), WORLD_2D, run) is True
    assert ok_no_half_line_return(circled, P(), WORLD_2D, run) is False
    assert ok_no_half_line_return(touched, P(), WORLD_2D, run) is False
    assert ok_no_half_line_return(behind, P(), WORLD_2D, run) is True
    assert ok_no_half_line_return(circled, P(), WORLD_2D, facts("apf")) is None


def test_the_half_line_counts_from_the_first_row_off_it() -> None:
    """Lemma 3.3's premise: m = 0 off the half-line.  A start on it (a user's s) that moves
    off it may not come back."""
    run = facts("hybrid_convex_2d")
    q0 = ConvexState(0)
    leaves = arc_of([[4.0, 0.0], [4.0, 1.0], [3.0, 1.0]], [q0, q0, q0])
    returns = arc_of([[4.0, 0.0], [4.0, 1.0], [3.0, -1.0]], [q0, q0, q0])
    assert ok_no_half_line_return(leaves, P(), WORLD_2D, run) is True
    assert ok_no_half_line_return(returns, P(), WORLD_2D, run) is False


# -- chapter 5: the plane, and ‖x‖ in sphere worlds ---------------------------------------


def _avoid_3d(drift: float) -> HybridArc:
    """Land at h = (4, 0, 0) with a = (0, 0, 1): P(h, a) is the plane x3 = 0."""
    h = (4.0, 0.0, 0.0)
    a = (0.0, 0.0, 1.0)
    q0 = State3D(0)
    q1 = State3D(1, h, a, 1.0)
    x = [[6.0, 0.0, 0.0], list(h), list(h), [3.9, 0.5, drift], [3.5, 1.0, 0.0]]
    return arc_of(x, [q0, q0, q1, q1, q1])


def test_motion_in_the_plane() -> None:
    run = facts("hybrid_convex_3d")
    assert ok_plane(_avoid_3d(0.5 * PLANE_TOL), P(), MIXED_3D, run) is True
    assert ok_plane(_avoid_3d(5 * PLANE_TOL), P(), MIXED_3D, run) is False
    assert ok_plane(_avoid_3d(0.1), P(), MIXED_3D, facts("hybrid_sphere_3d")) is False
    assert ok_plane(_avoid_3d(0.1), P(), MIXED_3D, facts("hybrid_convex_2d")) is None


def test_norm_non_increasing_in_sphere_worlds() -> None:
    run = facts("hybrid_sphere_3d")
    q = [State3D(0)] * 4
    down = arc_of([[5.0, 0.0, 0.0], [4.0, 1.0, 0.0], [3.0, 1.0, 0.0], [1.0, 0.0, 0.0]], q)
    r = math.hypot(4.0, 1.0)
    up = arc_of([[5.0, 0.0, 0.0], [4.0, 1.0, 0.0], [3.0, 0.0, 0.0], [r + 2 * NORM_TOL, 0, 0]], q)
    assert ok_norm_nonincreasing(down, P(), SPHERES, run) is True
    # ‖x‖ = 3 then ≈ 4.125: above the earlier minimum, even if below ‖x(0)‖
    assert ok_norm_nonincreasing(up, P(), SPHERES, run) is False
    # Theorem 5.2 iv is for the sphere-world law in a sphere world only
    assert ok_norm_nonincreasing(up, P(), MIXED_3D, run) is None
    assert ok_norm_nonincreasing(up, P(), SPHERES, facts("hybrid_convex_3d")) is None


@pytest.mark.parametrize("ctype", ["apf", "navigation_function", "separating_hyperplane"])
def test_a_baseline_is_asked_clearance_and_arrival_only(ctype: str) -> None:
    arc = arc_of([[1.0, 0.0], [0.5, 0.0]], [None, None])
    v = verdicts(arc, P(), WORLD_2D, facts(ctype))
    assert {k for k, x in v.items() if x is not None} == {"ok_clearance", "ok_arrival"}
