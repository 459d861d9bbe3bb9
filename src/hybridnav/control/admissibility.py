"""Admissibility of the reshaping parameter α (chapter 4, §4.3; SPEC §2).

The rules of the chapter-4 controller on a world: they take a
:class:`~hybridnav.world.World` and build on the reshaping M(O_W, α) of
:mod:`hybridnav.geometry.reshaping`, which takes shapes only.

The chapter-4 controller needs, for the chosen α:

- Assumption 4.1 (independent of α): ``int W_ra`` path-connected and ``0 ∈ int W_ra``;
- Lemma 4.3: ``α > ra``, ``W_α`` path-connected and ``d(0, W_α) < α − ra`` — then
  Lemma 4.4 gives ``V_ra`` path-connected with the target inside;
- Assumption 4.2, checked numerically in its rolling-ball form (Lemma 4.1): every point
  less than α from O^M has a unique closest point on O^M.

:func:`admissibility` checks all of them for one α and returns an :class:`Admissibility`
report whose ``reasons`` are sentences a command line can print;
:func:`largest_admissible_alpha` scans α coarse to fine (admissibility is *not*
monotone in α, so no bisection); :func:`epsilon_h` is the bound (4.23) on ε̄ and
:func:`delta_bound` the bound d(0, O^M) − ra on δ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.spatial import Voronoi
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points, polylabel

from hybridnav.geometry.reshaping import (
    DEFAULT_QUAD_SEGS,
    ReshapedWorld,
    eroded_free_space,
    obstacle_union,
    reshape_with,
)
from hybridnav.world import World

__all__ = [
    "Admissibility",
    "AlphaScan",
    "RollingBallCheck",
    "admissibility",
    "assumption_4_1",
    "check_assumption_4_2",
    "delta_bound",
    "epsilon_h",
    "largest_admissible_alpha",
    "path_components",
]

FloatArray = NDArray[np.float64]

REL_TOL = 1e-3
"""Relative margin of the numerical tests: a witness of Assumption 4.2 must be closer than
α(1 − REL_TOL) to O^M (two modified obstacles closer than 2α(1 − REL_TOL)), so the chords
of the closing's polygonised arcs (sagitta ≈ 7.5e-5·α) never count as failures."""


# ----------------------------------------------------------------------------------
# the thesis's bounds
# ----------------------------------------------------------------------------------


def epsilon_h(target_distance: float, ra: float) -> float:
    """ε_h = sqrt(d(0, O^M)² − ra²) − (d(0, O^M) − ra), (4.23); ε̄ ∈ (0, ε_h] (Lemma 4.5).

    ``target_distance`` is d(0, O^M_W); NaN when it is not greater than ra (the target
    is then not in the interior of V_ra and no ε works).
    """
    d = float(target_distance)
    r = float(ra)
    if not d > r:
        return math.nan
    if math.isinf(d):
        return math.inf
    return math.sqrt(d * d - r * r) - (d - r)


def delta_bound(target_distance: float, ra: float) -> float:
    """The bound on δ ∈ (0, d(0, O^M) − ra) of the jump set J_m (4.21); NaN if ≤ 0."""
    b = float(target_distance) - float(ra)
    return b if b > 0.0 else math.nan


# ----------------------------------------------------------------------------------
# connectivity
# ----------------------------------------------------------------------------------


def _parts(geom: BaseGeometry, min_area: float) -> list[shapely.Polygon]:
    if geom.is_empty:
        return []
    if isinstance(geom, shapely.Polygon):
        polys = [geom]
    else:
        polys = []
        for g in getattr(geom, "geoms", []):
            polys.extend(_parts(g, 0.0))
    return [p for p in polys if p.area > min_area]


def path_components(geom: BaseGeometry, touch_tol: float = 0.0, min_area: float = 0.0) -> int:
    """The number of path-connected components of a closed polygonal set.

    Polygons closer than ``touch_tol`` count as one (a valid MultiPolygon's parts may
    touch at points, which joins them as closed sets); parts of area ≤ ``min_area``
    (numerical slivers) are ignored.  With ``touch_tol < 0`` parts are never joined:
    the count is then that of the components of the *interior*.
    """
    polys = _parts(geom, min_area)
    n = len(polys)
    if n <= 1 or touch_tol < 0.0:
        return n
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    bounds = [p.bounds for p in polys]
    for i in range(n):
        for j in range(i + 1, n):
            bi, bj = bounds[i], bounds[j]
            if (
                bi[0] - touch_tol > bj[2]
                or bj[0] - touch_tol > bi[2]
                or bi[1] - touch_tol > bj[3]
                or bj[1] - touch_tol > bi[3]
            ):
                continue
            if polys[i].distance(polys[j]) <= touch_tol:
                parent[find(i)] = find(j)
    return len({find(i) for i in range(n)})


def _scale(world: World) -> float:
    xmin, ymin, xmax, ymax = world.bounds(0.0)
    return max(1.0, xmax - xmin, ymax - ymin)


@dataclass(frozen=True)
class _Assumption41:
    ok: bool
    components: int
    target_clearance: float
    reasons: tuple[str, ...]


def assumption_4_1(
    world: World, ra: float, quad_segs: int = DEFAULT_QUAD_SEGS, union: BaseGeometry | None = None
) -> tuple[bool, int, float, tuple[str, ...]]:
    """Assumption 4.1: ``int W_ra`` is path-connected and ``0 ∈ int W_ra``.

    Returns (ok, number of components of int W_ra, d(0, O_W ∪ O_0), reasons).
    """
    r = _positive(ra, "ra")
    a = _assumption_4_1(world, r, quad_segs, union)
    return a.ok, a.components, a.target_clearance, a.reasons


def _assumption_4_1(
    world: World, ra: float, quad_segs: int, union: BaseGeometry | None
) -> _Assumption41:
    scale = _scale(world)
    w_ra = eroded_free_space(world.obstacles, world.workspace, ra, quad_segs, union)
    n = path_components(w_ra, touch_tol=-1.0, min_area=1e-18 * scale * scale)  # no OverflowError
    d0 = float(world.target_clearance)
    reasons: list[str] = []
    if n == 0:
        reasons.append(
            f"Assumption 4.1 fails: W_ra is empty for ra = {ra:g} (no point of the free "
            f"space is ra away from every obstacle)"
        )
    elif n > 1:
        reasons.append(
            f"Assumption 4.1 fails: the interior of W_ra (ra = {ra:g}) is not "
            f"path-connected: it has {n} components"
        )
    if not d0 > ra:
        reasons.append(
            f"Assumption 4.1 fails: the target is not in the interior of W_ra: "
            f"d(0, O_W) = {d0:.6g} ≤ ra = {ra:g}"
        )
    return _Assumption41(not reasons, n, d0, tuple(reasons))


# ----------------------------------------------------------------------------------
# Assumption 4.2 (rolling ball / unique closest point within α of O^M)
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class RollingBallCheck:
    """The numerical check of Assumption 4.2 (as Lemma 4.1: unique closest points).

    ``ok`` when no point less than α(1 − rel_tol) from O^M was found with two distinct
    closest points on it.  Otherwise ``point`` is such a point (a witness), ``distance``
    its distance to O^M, ``closest`` two of its closest points and ``between`` the
    modified obstacles they lie on (indices into ``ReshapedWorld.obstacles``, −1 for
    O^M_0; equal when both are on one connected modified obstacle).  ``samples`` is the
    number of boundary samples the search used.
    """

    ok: bool
    point: tuple[float, float] | None = None
    distance: float = math.nan
    closest: tuple[tuple[float, float], tuple[float, float]] | None = None
    between: tuple[int, int] | None = None
    samples: int = 0

    def reason(self, reshaped: ReshapedWorld) -> str | None:
        """The failure as a sentence (None when the check passed)."""
        if self.ok or self.point is None or self.closest is None or self.between is None:
            return None
        a = reshaped.alpha
        x, y = self.point
        (p1, p2) = self.closest
        i, j = self.between
        d = self.distance
        sep = math.dist(p1, p2)
        if i != j:
            return (
                f"Assumption 4.2 fails for α = {a:g}: {_modified_label(reshaped, i)} and "
                f"{_modified_label(reshaped, j)} are {sep:.4g} apart, less than "
                f"2α = {2 * a:g}, so the point ({x:.4g}, {y:.4g}) between them, {d:.4g} "
                f"from both, has two closest points"
            )
        return (
            f"Assumption 4.2 fails for α = {a:g}: the point ({x:.4g}, {y:.4g}), {d:.4g} "
            f"from O^M (less than α), has two distinct closest points on "
            f"{_modified_label(reshaped, i)}: ({p1[0]:.4g}, {p1[1]:.4g}) and "
            f"({p2[0]:.4g}, {p2[1]:.4g}), {sep:.4g} apart"
        )


def _modified_label(rw: ReshapedWorld, i: int) -> str:
    if i < 0:
        fused = rw.workspace_members
        tail = f" (fused with {_names(fused)})" if fused else ""
        return "O^M_0, the modified workspace boundary" + tail
    m = rw.members[i] if i < len(rw.members) else ()
    return f"O^M_{i + 1} (from {_names(m)})" if m else f"O^M_{i + 1}"


def _names(idx: tuple[int, ...]) -> str:
    return ", ".join(f"O_{k + 1}" for k in idx)


def _resample_ring(v: FloatArray, h: float, corner_turn: float) -> FloatArray:
    """Points along a closed polyline, spaced at most h, with every corner kept.

    A corner is a vertex where the polyline turns by more than ``corner_turn`` (the
    vertices of the closing's polygonised arcs turn by π/(2·quad_segs) and are dropped);
    between consecutive corners the points are evenly spaced by arc length.
    """
    n = len(v)
    e = np.roll(v, -1, axis=0) - v
    ein = v - np.roll(v, 1, axis=0)
    turn = np.abs(
        np.arctan2(
            ein[:, 0] * e[:, 1] - ein[:, 1] * e[:, 0], ein[:, 0] * e[:, 0] + ein[:, 1] * e[:, 1]
        )
    )
    corners = np.flatnonzero(turn > corner_turn)
    if len(corners) == 0:
        corners = np.array([0])
    seg = np.hypot(e[:, 0], e[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(seg)])  # arc length at vertex k (k = 0..n)
    closed = np.vstack([v, v[:1]])
    out: list[FloatArray] = []
    for a, b in zip(corners, np.roll(corners, -1), strict=True):
        s0 = cum[a]
        s1 = cum[b] if b > a else cum[b] + cum[n]
        m = max(1, math.ceil((s1 - s0) / h))
        s = s0 + (s1 - s0) * np.arange(m) / m
        s = np.where(s >= cum[n], s - cum[n], s)
        out.append(
            np.column_stack([np.interp(s, cum, closed[:, 0]), np.interp(s, cum, closed[:, 1])])
        )
    return np.vstack(out)


def _ring_loops(rw: ReshapedWorld) -> list[tuple[int, FloatArray]]:
    loops: list[tuple[int, FloatArray]] = [
        (i, np.asarray(o.vertex_array)) for i, o in enumerate(rw.obstacles)
    ]
    if rw.workspace is not None:
        loops.append((-1, np.asarray(rw.workspace.vertex_array)))
    return loops


def _pairwise(rw: ReshapedWorld, limit: float) -> RollingBallCheck | None:
    """Two distinct connected modified obstacles (O^M_0 included) closer than ``limit``.

    Any two disjoint closed sets less than 2α apart violate Assumption 4.2: the
    midpoint of a closest pair has one closest point on each (Lemma 4.2's contrapositive).
    """
    polys = [shapely.Polygon(o.vertex_array) for o in rw.obstacles]
    items: list[tuple[int, BaseGeometry]] = list(enumerate(polys))
    if rw.workspace is not None:
        items.append((-1, shapely.LinearRing(rw.workspace.vertex_array)))
    best: tuple[float, int, int] | None = None
    bounds = [g.bounds for _, g in items]
    for a in range(len(items)):
        for b in range(a + 1, len(items)):
            ia, ga = items[a]
            ib, gb = items[b]
            if ia >= 0 and ib >= 0:
                ba, bb = bounds[a], bounds[b]
                if (
                    ba[0] - limit > bb[2]
                    or bb[0] - limit > ba[2]
                    or ba[1] - limit > bb[3]
                    or bb[1] - limit > ba[3]
                ):
                    continue
            d = float(ga.distance(gb))
            if d < limit and (best is None or d < best[0]):
                best = (d, a, b)
    if best is None:
        return None
    d, a, b = best
    pa, pb = nearest_points(items[a][1], items[b][1])
    mid = (0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y))
    return RollingBallCheck(
        ok=False,
        point=mid,
        distance=0.5 * d,
        closest=((pa.x, pa.y), (pb.x, pb.y)),
        between=(items[a][0], items[b][0]),
    )


def check_assumption_4_2(
    reshaped: ReshapedWorld, spacing: float | None = None, rel_tol: float = REL_TOL
) -> RollingBallCheck:
    """Assumption 4.2 numerically, as Lemma 4.1: a unique closest point on O^M from every
    point less than α from O^M.

    Two searches.  (i) Distinct connected modified obstacles (O^M_0 included) closer
    than 2α(1 − rel_tol): the midpoint of their closest pair has two closest points.
    (ii) On each connected modified obstacle, the points with two closest points are its
    medial axis: ∂O^M is sampled (spacing ``spacing``, default α/8, every corner kept)
    and the Voronoi ridges between two samples of one ring are the points equidistant
    from them and closer to them than to any other sample.  A ridge point y in V_0 at
    distance d < α(1 − rel_tol) is a failure when its two samples are *distinct*
    closest points: when the boundary leaves the band d + η around y (η = 1 % of α) on
    both ways round the ring between them.  That is the tolerance the polygonised arcs
    need: a point on the bisector of two chords of an arc has two closest points a hair
    apart, joined by the arc through the band; two unfused corners less than 2α apart are
    not.  Lemma 4.2's consequence (distinct modified obstacles at least 2α apart) makes
    the searches complete: after (i) the nearest ring to a ridge point of (ii) is its own.
    """
    a = reshaped.alpha
    tol = float(rel_tol)
    if not 0.0 <= tol < 0.5:
        raise ValueError(f"rel_tol must be in [0, 0.5), got {rel_tol!r}")
    h = a / 8.0 if spacing is None else _positive(spacing, "spacing")
    pair = _pairwise(reshaped, 2.0 * a * (1.0 - tol))
    loops = _ring_loops(reshaped)
    corner_turn = 3.0 * math.pi / (2.0 * reshaped.quad_segs)
    samples = [_resample_ring(v, h, corner_turn) for _, v in loops]
    total = int(sum(len(s) for s in samples))
    if pair is not None:
        return RollingBallCheck(
            ok=False,
            point=pair.point,
            distance=pair.distance,
            closest=pair.closest,
            between=pair.between,
            samples=total,
        )
    if total == 0:
        return RollingBallCheck(ok=True, samples=0)
    witness = _medial_search(reshaped, loops, samples, h, tol)
    if witness is None:
        return RollingBallCheck(ok=True, samples=total)
    y, d, p1, p2, ring = witness
    return RollingBallCheck(
        ok=False, point=y, distance=d, closest=(p1, p2), between=(ring, ring), samples=total
    )


def _medial_search(
    rw: ReshapedWorld,
    loops: list[tuple[int, FloatArray]],
    samples: list[FloatArray],
    h: float,
    tol: float,
) -> tuple[tuple[float, float], float, tuple[float, float], tuple[float, float], int] | None:
    a = rw.alpha
    pts = np.vstack(samples)
    ring = np.concatenate([np.full(len(s), k) for k, s in enumerate(samples)])
    local = np.concatenate([np.arange(len(s)) for s in samples])
    sizes = np.array([len(s) for s in samples])
    lo = pts.min(axis=0)
    hi = pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    radius = 3.0 * max(float(np.hypot(*(hi - lo))), a) + a
    t = np.linspace(0.0, 2.0 * math.pi, 32, endpoint=False)
    frame = centre + radius * np.column_stack([np.cos(t), np.sin(t)])
    n_real = len(pts)
    vor = Voronoi(np.vstack([pts, frame]))
    rp = np.asarray(vor.ridge_points)
    rv = np.array([r if len(r) == 2 else (-1, -1) for r in vor.ridge_vertices], dtype=np.int64)
    i, j = rp[:, 0], rp[:, 1]
    real = (i < n_real) & (j < n_real)
    i, j, rv = i[real], j[real], rv[real]
    same = ring[i] == ring[j]
    i, j, rv = i[same], j[same], rv[same]
    n_r = sizes[ring[i]]
    gap = np.abs(local[i] - local[j])
    gap = np.minimum(gap, n_r - gap)
    keep = (gap > 1) & (rv[:, 0] >= 0) & (rv[:, 1] >= 0)
    i, j, rv = i[keep], j[keep], rv[keep]
    if len(i) == 0:
        return None
    pi, pj = pts[i], pts[j]
    mid = 0.5 * (pi + pj)
    half = 0.5 * np.hypot(*(pj - pi).T)
    u = np.column_stack([-(pj - pi)[:, 1], (pj - pi)[:, 0]])
    u /= np.maximum(np.hypot(u[:, 0], u[:, 1]), 1e-300)[:, None]
    va, vb = vor.vertices[rv[:, 0]], vor.vertices[rv[:, 1]]
    ta = np.einsum("ij,ij->i", va - mid, u)
    tb = np.einsum("ij,ij->i", vb - mid, u)
    ts = np.clip(0.0, np.minimum(ta, tb), np.maximum(ta, tb))
    y = mid + ts[:, None] * u
    d = np.hypot(half, ts)
    close = d < a * (1.0 - tol)
    i, j, y, d = i[close], j[close], y[close], d[close]
    if len(i) == 0:
        return None
    if rw.workspace is not None:
        inside = shapely.contains_xy(rw.free, y[:, 0], y[:, 1])
    else:
        inside = ~shapely.contains_xy(rw.closed, y[:, 0], y[:, 1])
    i, j, y, d = i[inside], j[inside], y[inside], d[inside]
    eta = 0.01 * a
    for k in np.argsort(d):
        r = int(ring[i[k]])
        s = samples[r]
        li, lj = sorted((int(local[i[k]]), int(local[j[k]])))
        ex = np.hypot(s[:, 0] - y[k, 0], s[:, 1] - y[k, 1]) - d[k]
        fwd = float(ex[li : lj + 1].max())
        bwd = float(max(ex[lj:].max(), ex[: li + 1].max()))
        if min(fwd, bwd) > eta:
            p1 = (float(pts[i[k], 0]), float(pts[i[k], 1]))
            p2 = (float(pts[j[k], 0]), float(pts[j[k], 1]))
            return (float(y[k, 0]), float(y[k, 1])), float(d[k]), p1, p2, loops[r][0]
    return None


# ----------------------------------------------------------------------------------
# the report
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Admissibility:
    """Whether α is admissible for the chapter-4 controller, and why not.

    ``ok`` is the conjunction of Assumption 4.1 (``assumption_4_1``: ``w_ra_components``
    == 1 and ``target_clearance`` = d(0, O_W ∪ O_0) > ra), α > ra (``alpha_above_ra``),
    Lemma 4.3's two conditions (``w_alpha_connected``: ``w_alpha_components`` == 1;
    ``target_condition``: ``target_distance_w_alpha`` = d(0, W_α) < α − ra),
    Assumption 4.2 (``assumption_4_2``, details in ``rolling_ball``; None when it was not
    checked: W_α empty, or skipped by the α scan once another condition failed) and the
    target in
    the interior of V_ra (``target_distance_modified`` = d(0, O^M) > ra, which Lemma 4.4
    promises; checked because ε_h needs it).  ``reasons`` has one sentence per failed
    condition.  ``eps_h`` is (4.23), ``delta_max`` the bound d(0, O^M) − ra on δ (both
    NaN when undefined).  ``reshaped`` is the reshaped world (None when W_α is empty).
    """

    alpha: float
    ra: float
    ok: bool
    reasons: tuple[str, ...]
    assumption_4_1: bool
    w_ra_components: int
    target_clearance: float
    alpha_above_ra: bool
    w_alpha_components: int
    w_alpha_connected: bool
    target_distance_w_alpha: float
    target_condition: bool
    assumption_4_2: bool | None
    rolling_ball: RollingBallCheck | None
    target_distance_modified: float
    eps_h: float
    delta_max: float
    reshaped: ReshapedWorld | None = field(default=None, repr=False, compare=False)

    def summary(self) -> str:
        """One line for a command line: the verdict, then the reasons."""
        head = f"α = {self.alpha:g} (ra = {self.ra:g}): " + (
            "admissible" if self.ok else "not admissible"
        )
        if self.ok:
            return f"{head}; ε_h = {self.eps_h:.4g}, δ < {self.delta_max:.4g}"
        return head + "\n" + "\n".join(f"  - {r}" for r in self.reasons)


def _positive(v: object, name: str) -> float:
    try:
        x = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {v!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {v!r}")
    return x


def admissibility(
    world: World,
    alpha: float,
    ra: float,
    *,
    quad_segs: int = DEFAULT_QUAD_SEGS,
    reshaped: ReshapedWorld | None = None,
    spacing: float | None = None,
    rel_tol: float = REL_TOL,
) -> Admissibility:
    """Check Assumption 4.1, Lemma 4.3 and Assumption 4.2 for one α (SPEC §2).

    ``reshaped`` reuses an already computed
    ``reshape(world.obstacles, world.workspace, alpha, quad_segs)``.  Every
    condition is evaluated (the report lists every failure), except that Assumption 4.2
    and the V_ra test need W_α ≠ ∅.  Raises ValueError for a 3D world or α, ra not
    finite and positive.
    """
    if world.dimension != 2:
        raise ValueError("admissibility of α (chapter 4) is for 2D worlds")
    a = _positive(alpha, "alpha")
    r = _positive(ra, "ra")
    if reshaped is not None and (reshaped.alpha != a or reshaped.quad_segs != quad_segs):
        raise ValueError(
            f"the reshaped world was built with α = {reshaped.alpha:g}, quad_segs = "
            f"{reshaped.quad_segs}, not α = {a:g}, quad_segs = {quad_segs}"
        )
    union = obstacle_union(world.obstacles, quad_segs)
    a41 = _assumption_4_1(world, r, quad_segs, union)
    w_alpha = reshaped.w_alpha if reshaped is not None else None
    if w_alpha is None:
        w_alpha = eroded_free_space(world.obstacles, world.workspace, a, quad_segs, union)
    return _admissibility(world, a, r, quad_segs, reshaped, spacing, rel_tol, a41, union, w_alpha)


def _admissibility(
    world: World,
    a: float,
    r: float,
    quad_segs: int,
    reshaped: ReshapedWorld | None,
    spacing: float | None,
    rel_tol: float,
    a41: _Assumption41,
    union: BaseGeometry,
    w_alpha: BaseGeometry,
    lazy: bool = False,
) -> Admissibility:
    reasons = list(a41.reasons)
    above = a > r
    if not above:
        reasons.append(f"α = {a:g} must be greater than ra = {r:g} (Lemma 4.3: α ∈ (ra, ᾱ])")
    scale = _scale(world)
    n_alpha = path_components(w_alpha, touch_tol=1e-9 * scale, min_area=1e-18 * scale * scale)
    d_w = float(shapely.Point(0.0, 0.0).distance(w_alpha)) if n_alpha else math.inf
    if n_alpha == 0:
        reasons.append(
            f"W_α is empty for α = {a:g}: no point of the free space is α away from every obstacle"
        )
    elif n_alpha > 1:
        reasons.append(
            f"W_α is not path-connected for α = {a:g}: it has {n_alpha} components "
            f"(Lemma 4.3, condition 1)"
        )
    target_ok = d_w < a - r
    if n_alpha and not target_ok:
        reasons.append(
            f"d(0, W_α) = {d_w:.4g} is not less than α − ra = {a - r:.4g} for α = {a:g} "
            f"(Lemma 4.3, condition 2)"
        )
    rb: RollingBallCheck | None = None
    d_m = math.nan
    rw: ReshapedWorld | None = None
    # a lazy check (the α scan) only needs to know that α fails
    if not (lazy and reasons):
        if n_alpha:
            rw = reshaped
            if rw is None:
                rw = reshape_with(world.obstacles, world.workspace, a, quad_segs, union, w_alpha)
            rb = check_assumption_4_2(rw, spacing, rel_tol)
            why = rb.reason(rw)
            if why is not None:
                reasons.append(why)
            d_m = rw.target_distance
            if not d_m > r:
                reasons.append(
                    f"the target is not in the interior of V_ra: d(0, O^M) = {d_m:.4g} ≤ "
                    f"ra = {r:g} for α = {a:g}"
                )
        else:
            reasons.append(
                f"Assumption 4.2 cannot be checked for α = {a:g}: W_α is empty, there is no "
                f"modified free space"
            )
    a42 = None if rb is None else rb.ok
    return Admissibility(
        alpha=a,
        ra=r,
        ok=not reasons,
        reasons=tuple(reasons),
        assumption_4_1=a41.ok,
        w_ra_components=a41.components,
        target_clearance=a41.target_clearance,
        alpha_above_ra=above,
        w_alpha_components=n_alpha,
        w_alpha_connected=n_alpha == 1,
        target_distance_w_alpha=d_w,
        target_condition=bool(n_alpha) and target_ok,
        assumption_4_2=a42,
        rolling_ball=rb,
        target_distance_modified=d_m,
        eps_h=epsilon_h(d_m, r),
        delta_max=delta_bound(d_m, r),
        reshaped=rw,
    )


# ----------------------------------------------------------------------------------
# the largest admissible α
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class AlphaScan:
    """The result of :func:`largest_admissible_alpha`.

    ``best`` is the report at the α found (None if none was admissible), ``tested``
    every (α, admissible) pair evaluated, in order, ``resolution`` the final grid step
    (the true bound lies within one step above ``alpha``), ``first_failure`` the
    smallest tested α above ``alpha`` that failed (None if none did) and ``reasons``
    sentences explaining a failure to find any α.
    """

    best: Admissibility | None
    tested: tuple[tuple[float, bool], ...]
    alpha_max: float
    resolution: float
    first_failure: Admissibility | None
    reasons: tuple[str, ...]

    @property
    def alpha(self) -> float | None:
        """The α found, or None."""
        return None if self.best is None else self.best.alpha


def _default_alpha_max(world: World, quad_segs: int, union: BaseGeometry) -> float:
    """The inradius of the free space (bounded W: W_α is empty beyond it), else the size
    of the box holding the obstacles and the target (larger α only shrinks V_ra)."""
    if world.workspace is not None:
        free = eroded_free_space(world.obstacles, world.workspace, 0.0, quad_segs, union)
        best = 0.0
        for p in _parts(free, 0.0):
            c = polylabel(p, tolerance=1e-4 * max(1.0, math.sqrt(p.area)))
            best = max(best, float(p.boundary.distance(c)))
        return best
    return _scale(world)


def _grid(lo: float, hi: float, ratio: float) -> list[float]:
    """lo·ratio, lo·ratio², ... below hi, then hi (geometric: the windows of α where two
    features are closer than 2α but not yet fused scale with α)."""
    out: list[float] = []
    a = lo * ratio
    while a < hi * (1.0 - 1e-12):
        out.append(a)
        a *= ratio
    out.append(hi)
    return out


def largest_admissible_alpha(
    world: World,
    ra: float,
    *,
    alpha_max: float | None = None,
    interval: bool = True,
    ratio: float = 1.1,
    refine: int = 6,
    levels: int = 2,
    quad_segs: int = DEFAULT_QUAD_SEGS,
    rel_tol: float = REL_TOL,
) -> AlphaScan:
    """The largest admissible α (Lemma 4.3's ᾱ), scanned coarse to fine (SPEC §2).

    Admissibility (:func:`admissibility`: Assumption 4.1, Lemma 4.3, Assumption 4.2) is
    not monotone in α, so there is no bisection: a geometric grid ra·ratio^k in
    (ra, alpha_max] is tested (ratio 1.1 resolves every window of failing α wider than
    10 % of α — e.g. two right-angle corners g apart fail for α ∈ (g/2, 1.207 g)), then
    the grid step where the answer changes is split into ``refine`` values, ``levels``
    times.  Each test checks all three conditions (cheap ones first: Assumption 4.2 only
    where Lemma 4.3 holds).

    With ``interval`` (default) the result is ᾱ as Lemma 4.3 states it: the end of the
    admissible interval (ra, ᾱ] — the grid is walked upwards from ra and stops at the
    first failure (every smaller tested α is admissible).  Without it, the largest
    admissible grid value anywhere in (ra, alpha_max], walked downwards; that α may be
    far above ᾱ, where the reshaping has swallowed most of the free space
    (Remark 4.6: a smaller α keeps more of W_ra).  ``alpha_max`` defaults to the
    inradius of the free space (bounded workspace) or the size of the box around the
    obstacles and the target (unbounded).
    """
    r = _positive(ra, "ra")
    if not (ratio > 1.0 and math.isfinite(ratio)) or refine < 1 or levels < 0:
        raise ValueError("need ratio > 1, refine >= 1 and levels >= 0")
    union = obstacle_union(world.obstacles, quad_segs)
    a41 = _assumption_4_1(world, r, quad_segs, union)
    top = _default_alpha_max(world, quad_segs, union) if alpha_max is None else alpha_max
    top = float(top)
    tested: list[tuple[float, bool]] = []
    if not a41.ok:
        return AlphaScan(None, (), top, math.nan, None, a41.reasons)
    if not top > r:
        why = f"no α can be admissible: alpha_max = {top:.4g} is not greater than ra = {r:g}"
        return AlphaScan(None, (), top, math.nan, None, (why,))

    def test(a: float) -> Admissibility:
        rep = _cheap_then_full(world, a, r, quad_segs, rel_tol, a41, union)
        tested.append((a, rep.ok))
        return rep

    grid = _grid(r, top, ratio)
    best: Admissibility | None = None
    fail: Admissibility | None = None
    step = grid[0] - r
    if interval:
        lo = r
        values = grid
        for level in range(levels + 1):
            for a in values:
                rep = test(a)
                if not rep.ok:
                    fail = rep  # the smallest failing α so far: refinements stay below
                    break
                best, lo = rep, a
            if fail is None or level == levels:
                break
            step = (fail.alpha - lo) / (refine + 1)
            values = [lo + step * k for k in range(1, refine + 1)]
        if fail is not None:
            step = fail.alpha - lo
        elif len(grid) > 1:
            step = grid[-1] - grid[-2]
    else:
        upper = top
        for k in range(len(grid) - 1, -1, -1):
            rep = test(grid[k])
            if rep.ok:
                best = rep
                upper = grid[k + 1] if k + 1 < len(grid) else grid[k]
                break
            fail = rep
        step = upper - best.alpha if best is not None else grid[0] - r
        for _ in range(levels if best is not None else 0):
            assert best is not None
            step = (upper - best.alpha) / (refine + 1)
            if step <= 0.0:
                break
            for k in range(refine, 0, -1):
                rep = test(best.alpha + step * k)
                if rep.ok:
                    upper = best.alpha + step * (k + 1)
                    best = rep
                    break
                fail = rep
            else:
                upper = best.alpha + step
    if best is None:
        why = (
            f"no admissible α found in (ra, alpha_max] = ({r:g}, {top:.4g}] at a "
            f"resolution of {step:.3g}"
        )
        extra = fail.reasons if fail is not None else ()
        return AlphaScan(None, tuple(tested), top, step, fail, (why, *extra))
    return AlphaScan(best, tuple(tested), top, step, fail, ())


def _cheap_then_full(
    world: World,
    a: float,
    ra: float,
    quad_segs: int,
    rel_tol: float,
    a41: _Assumption41,
    union: BaseGeometry,
) -> Admissibility:
    """The report at α; Assumption 4.2 is skipped when Lemma 4.3 already fails."""
    w_alpha = eroded_free_space(world.obstacles, world.workspace, a, quad_segs, union)
    return _admissibility(
        world, a, ra, quad_segs, None, None, rel_tol, a41, union, w_alpha, lazy=True
    )
