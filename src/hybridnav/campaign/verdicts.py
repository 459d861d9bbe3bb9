"""Per-run verdicts: one boolean per claim of the thesis's theorems, read off the run's
hybrid arc (:class:`~hybridnav.hybrid.arc.HybridArc`) and the controller's parameters.

Each verdict is a pure function ``f(arc, params, world, run) -> bool | None``: True
when the run keeps the claim, False when it breaks it, None when the claim is not one
the thesis makes for that controller, sensing or time model (a baseline has no hit
points; Proposition 3.1 is about the map-based continuous-time law).  ``run`` is a
:class:`RunFacts`: what the arc does not hold (status, controller type, sensing, time
and robot model).  :func:`verdicts` evaluates them all; :data:`VERDICTS` names them in
the order of the campaign's row columns.

Tolerances (metres unless stated), documented constants:

* :data:`CLEARANCE_TOL` = 1 mm: clearance ≥ rs − tol (SPEC §0: a tangent exit leaves
  exactly rs);
* :data:`HIT_TOL` = 1 mm on the hit-point decrease;
* :data:`PLANE_TOL` = 1 mm on the distance from the plane P(h, a);
* :data:`NORM_TOL` = 1 mm on a rise of ‖x‖;
* :data:`HALF_LINE_TOL` = 1 mm: the half-line of Lemma 3.3 starts that far from the
  target (a run ends within the goal tolerance of it);
* :data:`U_JUMP_REL_TOL` = 1e-3 and :data:`U_JUMP_ABS_TOL` = 1e-6 m/s on the jump of u
  across a switch: ‖u⁺ − u⁻‖ ≤ rel·max(‖u⁻‖, ‖u⁺‖) + abs (the solver locates a switch
  to ~1e-6·γa, so u jumps by far less there when the law is continuous).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybridnav.hybrid.arc import HybridArc
from hybridnav.world import World

__all__ = [
    "CLEARANCE_TOL",
    "HALF_LINE_TOL",
    "HIT_TOL",
    "NORM_TOL",
    "PLANE_TOL",
    "U_JUMP_ABS_TOL",
    "U_JUMP_REL_TOL",
    "VERDICTS",
    "VERDICT_NAMES",
    "RunFacts",
    "hit_points",
    "ok_arrival",
    "ok_clearance",
    "ok_finite_jumps",
    "ok_hit_decrease",
    "ok_no_half_line_return",
    "ok_norm_nonincreasing",
    "ok_plane",
    "ok_u_continuity",
    "verdicts",
]

CLEARANCE_TOL = 1e-3
HIT_TOL = 1e-3
PLANE_TOL = 1e-3
NORM_TOL = 1e-3
HALF_LINE_TOL = 1e-3
U_JUMP_REL_TOL = 1e-3
U_JUMP_ABS_TOL = 1e-6

HYBRID_TYPES = frozenset(
    {"hybrid_convex_2d", "hybrid_nonconvex_2d", "hybrid_convex_3d", "hybrid_sphere_3d"}
)
"""The thesis's hybrid controllers (the baselines have no jumps to count)."""


@dataclass(frozen=True)
class RunFacts:
    """What a verdict needs besides the arc: how the run ended and how it was run."""

    status: str
    controller_type: str
    sensing: str = "map"
    """``map`` or ``lidar``."""
    sampled: bool = False
    """The sampled-data time model (``control_rate`` set)."""
    model: str = "single_integrator"


def _mode(q: Any) -> int | None:
    m = getattr(q, "m", None)
    return None if m is None else int(m)


def ok_clearance(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """min_t d(x(t), O_W) − r ≥ rs − :data:`CLEARANCE_TOL` on the true obstacles: the
    forward invariance of the obstacle-free set (Lemma 3.2 / Theorem 3.1 i, Theorem 4.1
    i, Theorems 5.1–5.2 i) with the safety margin rs.  ``arc.clearance`` is what the
    runner's monitor records, d(x, O_W) − r (the body's gap).  None for a controller
    without rs."""
    rs = getattr(params, "rs", None)
    if rs is None or len(arc) == 0:
        return None
    return bool(float(np.min(arc.clearance)) >= float(rs) - CLEARANCE_TOL)


def ok_arrival(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """The run reached the target (status ``reached``): convergence to the target,
    Theorem 3.1 ii–iii (almost every start), Theorem 4.1 ii, Theorems 5.1–5.2 ii.  Asked of
    every controller (for a baseline it is the comparison's question, not a theorem)."""
    return run.status == "reached"


def ok_finite_jumps(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """Finitely many jumps: the run did not end ``zeno`` and made fewer jumps than the
    controller's bound ``max_jumps`` (Theorem 4.1 iii, Theorem 5.2 iii; for chapter 3,
    Theorem 3.1 iii: no Zeno behaviour outside the measure-zero set Z0).  None for a
    baseline."""
    if run.controller_type not in HYBRID_TYPES:
        return None
    bound = getattr(params, "max_jumps", None)
    below = bound is None or len(arc.jumps) < int(bound)
    return bool(run.status != "zeno" and below)


def hit_points(arc: HybridArc) -> list[np.ndarray]:
    """The hit points h of the run in order: h of the discrete state after each jump
    from move-to-target (m = 0) to avoidance (m ≠ 0), the jump map (4.27)."""
    out: list[np.ndarray] = []
    for e in arc.jumps:
        if _mode(e.q_before) == 0 and _mode(e.q_after) not in (0, None):
            h = getattr(e.q_after, "hit_point", None)
            if h is not None:
                out.append(np.asarray(h, dtype=float))
    return out


def ok_hit_decrease(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """Each hit point at least ε closer to the target than the one before:
    ‖h_{i+1}‖ ≤ ‖h_i‖ − ε + :data:`HIT_TOL` (the decrease behind Theorem 4.1 ii–iii: an
    avoidance phase ends in ER^h = {‖h‖ − ‖x‖ ≥ ε} (4.22), and ‖x‖ decreases in
    move-to-target).  True with fewer than two hit points (nothing to compare).  Chapter
    4 only (``hybrid_nonconvex_2d``, either robot model and sensing)."""
    if run.controller_type != "hybrid_nonconvex_2d":
        return None
    eps = float(params.epsilon)
    norms = [float(np.linalg.norm(h)) for h in hit_points(arc)]
    return all(b <= a - eps + HIT_TOL for a, b in itertools.pairwise(norms))


def ok_u_continuity(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """u continuous across every jump (Proposition 3.1, Remark 3.3): at a switch into
    avoidance σ = 1 (ϱ = γs), at a switch back v = −x‖x‖/‖x‖ (the gate) or σ = 1 (the band's
    edge), so u = −κx on both sides.  Compares u in the arc's rows just before and just
    after each jump: ‖u⁺ − u⁻‖ ≤ :data:`U_JUMP_REL_TOL`·max(‖u⁻‖, ‖u⁺‖) +
    :data:`U_JUMP_ABS_TOL`.

    Applies to the chapter-3 law (``hybrid_convex_2d``) on the exact map, the continuous
    time model and the single integrator only: the proposition is about (3.4b) with the
    map's Π; a sampled-data run holds u between ticks, a LiDAR run's Π and on-line γs
    come from a scan, a unicycle's u is (ν, ω).  None elsewhere."""
    if (
        run.controller_type != "hybrid_convex_2d"
        or run.sensing != "map"
        or run.sampled
        or run.model != "single_integrator"
    ):
        return None
    n = len(arc)
    for e in arc.jumps:
        i = int(e.index)
        if i + 1 >= n:
            continue
        before = arc.u[i]
        after = arc.u[i + 1]
        scale = max(float(np.linalg.norm(before)), float(np.linalg.norm(after)))
        if float(np.linalg.norm(after - before)) > U_JUMP_REL_TOL * scale + U_JUMP_ABS_TOL:
            return False
    return True


def _nu(z: int, p: Sequence[float]) -> np.ndarray:
    """ν_z(p) = [[0, z], [−z, 0]] p (§0)."""
    return np.array([z * float(p[1]), -z * float(p[0])])


def ok_no_half_line_return(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """Lemma 3.3: once the robot is in move-to-target (m = 0) off the half-line
    L>(0, ν−1(s)), it never reaches that half-line again, in either mode.

    What the lemma states is about the fixed half-line from the target along ν−1(s) (with
    the default s, the half-line behind the target as seen from x(0)), not about the
    obstacle last left: the switching rule (3.23) always turns the robot away from it,
    so it cannot circle the target.  Checked on the sampled path: from the first row in
    m = 0 off the half-line, no segment between consecutive rows meets
    {λ ν−1(s) : λ > :data:`HALF_LINE_TOL`}.  Chapter 3 (``hybrid_convex_2d``), single
    integrator, either sensing and time model (Algorithm 1 keeps the rule (3.23));
    None elsewhere."""
    if run.controller_type != "hybrid_convex_2d" or run.model != "single_integrator":
        return None
    w = _nu(-1, params.s)
    w = w / float(np.linalg.norm(w))
    x = np.asarray(arc.x, dtype=float)
    if len(x) == 0:
        return True
    c = w[0] * x[:, 1] - w[1] * x[:, 0]  # w × x: the side of the line R·w
    a = x @ w  # the coordinate along w
    on = (c == 0.0) & (a > HALF_LINE_TOL)
    off_in_mode0 = np.flatnonzero((np.asarray(arc.m) == 0) & ~on)
    if off_in_mode0.size == 0:
        return True
    i0 = int(off_in_mode0[0])
    if bool(np.any(on[i0:])):
        return False
    c0, c1 = c[i0:-1], c[i0 + 1 :]
    cross = np.flatnonzero(c0 * c1 < 0.0)
    if cross.size == 0:
        return True
    t = c0[cross] / (c0[cross] - c1[cross])
    a0, a1 = a[i0:-1][cross], a[i0 + 1 :][cross]
    return not bool(np.any(a0 + t * (a1 - a0) > HALF_LINE_TOL))


def ok_plane(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """In obstacle avoidance the robot moves in the plane P(h, a) = {q : aᵀq = 0}
    through the target, the hit point h and normal to a = A(h) (5.22), so it stays there
    (Lemma 5.1's argument, Theorem 5.1; (5.5a) with P(a)): |aᵀx| ≤ :data:`PLANE_TOL` at
    every row in m = 1.  Chapter 5 (``hybrid_convex_3d``, ``hybrid_sphere_3d``), any
    sensing and time model; None elsewhere."""
    if run.controller_type not in ("hybrid_convex_3d", "hybrid_sphere_3d"):
        return None
    for i, q in enumerate(arc.q):
        if _mode(q) != 1:
            continue
        a = np.asarray(q.a, dtype=float)
        if abs(float(a @ arc.x[i])) > PLANE_TOL * float(np.linalg.norm(a)):
            return False
    return True


def _is_sphere_world(world: World) -> bool:
    from hybridnav.geometry import Sphere

    return all(isinstance(o, Sphere) for o in world.obstacles) and (
        world.workspace is None or isinstance(world.workspace.shape, Sphere)
    )


def ok_norm_nonincreasing(arc: HybridArc, params: Any, world: World, run: RunFacts) -> bool | None:
    """‖x(t, j)‖ ≤ ‖x(t0, j0)‖ for all (t, j) ⪰ (t0, j0) (Theorem 5.2 iv): on the rows,
    no ‖x‖ exceeds an earlier one by more than :data:`NORM_TOL`.  The sphere-world
    controller (``hybrid_sphere_3d``, (5.27)) in a sphere world only (the general law of
    chapter 5 lets ‖x‖ rebound); None elsewhere."""
    if run.controller_type != "hybrid_sphere_3d" or not _is_sphere_world(world):
        return None
    if len(arc) == 0:
        return True
    norms = np.linalg.norm(np.asarray(arc.x, dtype=float), axis=1)
    rise = norms - np.minimum.accumulate(norms)
    return bool(float(np.max(rise)) <= NORM_TOL)


Verdict = Callable[[HybridArc, Any, World, RunFacts], "bool | None"]

VERDICTS: tuple[tuple[str, Verdict], ...] = (
    ("ok_clearance", ok_clearance),
    ("ok_arrival", ok_arrival),
    ("ok_finite_jumps", ok_finite_jumps),
    ("ok_hit_decrease", ok_hit_decrease),
    ("ok_u_continuity", ok_u_continuity),
    ("ok_no_half_line_return", ok_no_half_line_return),
    ("ok_plane", ok_plane),
    ("ok_norm_nonincreasing", ok_norm_nonincreasing),
)
"""Every verdict, by its row column name, in column order."""

VERDICT_NAMES = tuple(name for name, _ in VERDICTS)


def verdicts(arc: HybridArc, params: Any, world: World, run: RunFacts) -> dict[str, bool | None]:
    """Every verdict of one run (None where the claim does not apply)."""
    return {name: f(arc, params, world, run) for name, f in VERDICTS}
