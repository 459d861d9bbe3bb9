"""The virtual ring of §4.6: chapter 4 from one range scan (Algorithms 3–4).

In an unknown world the modified obstacles M(O_W, α) cannot be computed in advance.  The
thesis rolls a virtual ring ∂B_vr(c) with the robot instead: its centre follows
``c = Π(x, O_W) + vr (x − Π)/‖x − Π‖`` (4.40), (4.42), and when the ring touches the
scanned boundary at several points, the robot uses its projection onto the arc
``Y = ∂B_vr(c) ∩ CH(c, PJ(c, O_W))`` (4.41) in place of Π(x, O_W) — a local
reshaping by the ring, as in Remark 4.4.

**What this module computes.**  With ring radius vr, the admissible ring centres are
``C = {c : d(c, O_W) ≥ vr}`` (no ring cuts into an obstacle), and ``V = C ⊕ B_vr`` is the
free space the rolling ring sweeps — the opening of Remark 4.2 with α = vr.  For x in V,
``d(x, M(O_W, vr)) = vr − d(x, C)``: the ring whose centre c* = Π(x, C) is nearest to x
is the one the thesis rolls along the boundary, and

- when c* has a single contact (the ring touches ∂O_W once), c* is exactly (4.42) and
  Π = Π(x, O_W) — nothing changes;
- when it touches several points (a concavity or a gap narrower than 2vr), c* is where
  the ring sits wedged against all of them (Fig. 4.15), and the projection of x onto
  ∂B_vr(c*) is its projection onto the arc Y between the contacts (x − c* lies in the
  cone CH(c*, PJ(c*)), the normal cone of C at c*).  The distance reported is
  vr − ‖x − c*‖, the distance to the locally reshaped boundary.

**Decision** (SPEC §2 gives (4.40)–(4.42) without saying where the ring goes once it is
wedged): (4.42) read literally puts the ring across the second wall whenever it has two
contacts; the ring is instead placed at c* = Π(x, C), computed exactly for the scanned
points (the boundary of the union of the disks B_vr(λ_j) around the returns: the radial
point of one disk or the crossing of two), so the reported Π and d are continuous and
the ring never cuts into what was seen.  Case B of Algorithm 4 (several projections on
entering the β-neighbourhood) is the same construction met in move-to-target mode: the
locally reshaped distance reaches β at the fillet, and the landing follows as in Case A.
vr = ra + γ, the band's outer radius, as (4.40) sets it; a robot inside a gap narrower
than 2vr (no ring holds it) gets the raw answer.

The segmentation is that of the chapter-3
:class:`~hybridnav.perception.scan2d.ScanPerception`.  The straight-path test (seg_d,
the rectangle (4.38)–(4.39)) is on the raw returns **and on the arc Y** of a wedged
ring: Algorithm 4 adds Y to the obstacle boundary, and a path that crosses it is
blocked.  (A test on the raw returns alone lets move-to-target carry the robot into a
gap the ring has filled, where its distance to the reshaped boundary falls below ra
before the landing region is met — measured: a landing at d = 0.22 < ra = 0.3 and a
grazing run at σ = 10 mm on a generated world.)

**Decision (conservative distances from a smoothed scan)**: averaging w beams
(``smoothing_beams``, 5 by default under noise) over-estimates ranges near a convex
corner — the corner beam is averaged with longer ones on both faces: measured +6 to
+7 mm on d and +9 mm on seg_d at 0.2–0.4 m, 1°, w = 5, without noise.  An over-estimated
seg_d let move-to-target carry the point robot past a corner its straight path cuts
(ϱ = −4.2 mm on a generated world at σ = 10 mm), and an over-estimated d let the
unicycle's approach gate admit a turn that ended 2.9 mm inside D_ra at a star's tip.
With smoothing, d and seg_d are therefore the smaller of the smoothed and the unsmoothed
scan's: the raw returns have no corner bias, and their noise lowers their minimum (an
extreme value, about −1σ to −2σ), so every test errs towards "closer": towards a
landing, which Theorem 4.1 tolerates (h ← x, and the next exit still needs ε progress),
and towards a band level a little farther out.  Π (the direction of f) stays smoothed.

**Decision (resolution)**: a convex corner that falls between two beams is closer to
everything than the returns say, and no processing of the returns recovers it (a tip of
angle φ pointing at the robot is missed by up to ρΔθ/(2 tan(φ/2)) in range).  In the
cert-ch4-lidar campaign (10,000 worlds) one run passed a star's 43° tip 2.1 mm inside rs
in move-to-target: the tip lay 0.28 of a beam past the last return on its face, seg_d
read 0.4023 against a true 0.3979 < ra, so the straight path counted as free and the
robot never landed.  seg_d is therefore lowered by a bound on what a corner between
beams can hide.  *Bound*: let c be a convex corner of interior angle φ between two valid
beams i, j whose bearings differ by Δ (Δθ, or a multiple across dropped beams), at range
ρ_c.  The sector between the beams is w ≤ 2ρ_c sin(Δ/2) wide at c, and the wedge of the
obstacle at c, of angle φ, meets one of the two beam lines within w/sin φ' of c,
φ' = min(φ, 90°) (the nearer crossing is farthest when one edge runs along a beam).
The beam that meets the wedge returns that point (the first obstacle point on it), so
min(‖c − q_i‖, ‖c − q_j‖) ≤ ℓ, and with ρ_c ≤ ρ + ℓ (which also covers the beams'
divergence between c and the crossing),

    ℓ = ρ a / (1 − a),  a = 2 sin(Δ/2) / sin φ'   (+∞ when a ≥ 1)

(:func:`corner_allowance`; ℓ ≈ ρΔθ for right angles, 2ρΔθ at 30°: 8.7 mm and 17 mm at
0.5 m, 1°).  Any distance d(·, S) is 1-Lipschitz, so d(c, Ls(x, 0)) ≥
min_i (d(q_i, Ls(x, 0)) − ℓ_i), ℓ_i for the wider of the two angular gaps from beam i to
its neighbouring beams that are not dropped; seg_d is the smaller of that and the
returns' own value.  (A brute-force check of this inequality — wedges of 15° to 170° at
random orientations between beams 0.5° to 2° apart, random straight paths, 480,000
cases — never found the path closer to c than the bound; the hypothesis test in
``tests/perception/test_ring2d_resolution.py`` checks the kernel the same way.)
*Assumption* (of the environment, not checkable from one scan): every convex corner has
an interior angle ≥ φ_min = ``corner_angle``, its two edges are longer than ℓ, and no
other part of an obstacle lies within ℓ of it.  The scenario
loader takes φ_min from the world (its smallest convex corner:
:func:`hybridnav.control.nonconvex2d.smallest_corner_angle`); without a world (the ROS
node) it is :data:`DEFAULT_CORNER_ANGLE`.  *Reach*: the allowance is applied to the
returns within ra + γ of x only (the plain seg_d covers the others, so far from corners
the reading is the returns' bit for bit).  That is enough for the landing it protects: a
straight path that passes a corner c less than ra away brings the robot from far to
‖x − c‖ < ra, at most one control step s per tick, and with s < γs − ℓ(ra + γs) some
tick has ra ≤ ‖x − c‖ ≤ ra + γs − ℓ, where d ≤ ra + γs (J_0's layer) and the corner's
returns lie within ra + γs ≤ ra + γ: seg_d < ra there, the path counts as blocked.
(That step condition is not a load-time rule yet: the loader's sensing check does not
see the beam spacing.  At the campaign settings, 5 cm per tick, γs = 0.1, φ = 28°,
1°: 5 cm < 6 cm; across a dropped beam at the tip the margin is gone for that tick.)
The allowance is geometric, for exact ranges; noise is the layer rules' (γs and
γ − γs > 2σ) and the raw minimum's (biased low).  Only seg_d changes, not d: from d the
robot only decides the layer it lands in and the band level, where γs ≫ ℓ.  Also read
by the unicycle (the same perception), for whom seg_d feeds the same sets.

**Certificate (vr)**.  SPEC §2 takes vr = ra + γ, and the loader keeps γ < α − ra, so
vr < α.  What that radius certifies: *under Assumption 4.2 the ring never cuts into an
obstacle*.  Assumption 4.2 (Lemma 4.1) says that every point less than α from O^M has
a unique closest point on O^M, i.e. O^M has reach ≥ α.  Let x be less than α from O^M,
Π = Π(x, O^M) and n = (x − Π)/‖x − Π‖.  For every t < α, Π is the unique closest point
of p_t = Π + t n (a point on the normal segment within the reach projects back to its
foot, Federer's reach theorem), so d(p_t, O^M) = t: the open disk B°_t(p_t) misses O^M,
and O_W ⊂ O^M (the closing is extensive).  With t = vr, the ring ∂B_vr(c),
c = Π + vr n (4.40), (4.42), encloses no obstacle point, and where the closing left the
boundary unchanged (Π(x, O_W) = Π(x, O^M)) this is the ring (4.42) that the kernel finds
with a single contact (status 1), up to the scan's discretisation.  The bound is sharp:
tangent to a fillet of the closing (radius α) a disk of radius vr > α reaches past the
fillet's centre into the walls of the corner it fills, by (vr − α)(1 − 1/√2) at a right
angle.  Both are checked on generated worlds
that pass the loader's Assumption-4.2 check
(:func:`hybridnav.control.admissibility.check_assumption_4_2`):
``tests/perception/test_ring2d_certificate.py``.  *From a LiDAR the assumption cannot
be checked* (the map is unknown, and the loader does not require it for a LiDAR
scenario: ``require_assumption_4_2: false``), and the controller does not rely on it:
the ring is placed at c* = Π(x, C), C = {c : every return ≥ vr − tol from c}, so it
keeps off every return by construction (wedged against several where the tangent ring
would cut one, status 2), and from the true obstacles by at least vr − tol − ℓ(2vr) (ℓ
the resolution allowance above); where no ring fits (a gap narrower than 2vr, status
3) the raw answer is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hybridnav.compile_notice import install as install_compile_notice
from hybridnav.perception.base import Observation
from hybridnav.perception.scan2d import ScanPerception, _segment_core, is_full_circle
from hybridnav.sensors.scan import LaserScan

install_compile_notice()

__all__ = ["DEFAULT_CORNER_ANGLE", "RingScanPerception", "corner_allowance", "ring_center"]

_TWO_PI = 2.0 * math.pi

DEFAULT_CORNER_ANGLE = 25.0
"""φ_min (degrees) when nothing else is declared: the smallest interior angle of a convex
obstacle corner the resolution allowance covers (the generated star worlds' tips are
≥ 28°; right-angled rooms need only 90°).  The scenario loader derives it from the world
(:func:`hybridnav.control.nonconvex2d.smallest_corner_angle`)."""


def corner_allowance(rho: float, gap_angle: float, corner_angle: float) -> float:
    """ℓ(ρ): how much closer than the returns an unseen convex corner can be.

    A corner c of interior angle φ that lies between two valid beams whose bearings
    differ by Δ (= Δθ, or a multiple across dropped beams), at range ρ_c, is within
    ``ℓ = w / sin φ'`` of the return of one of the two beams, with w = 2ρ_c sin(Δ/2) the
    width of the sector at c and φ' = min(φ, 90°) (module docstring, "Decision
    (resolution)"); with ρ_c ≤ ρ + ℓ for the beam's range ρ this is
    ``ℓ = ρ a / (1 − a)``, a = 2 sin(Δ/2)/sin φ', and +inf when a ≥ 1 (the scan cannot
    resolve such a corner).  Every distance d(q, S) is 1-Lipschitz in q, so
    d(c, S) ≥ min(d(q_i, S), d(q_j, S)) − ℓ.
    """
    phi = math.radians(min(float(corner_angle), 90.0))
    a = 2.0 * math.sin(0.5 * gap_angle) / math.sin(phi)
    if not a < 1.0:
        return math.inf
    return rho * a / (1.0 - a)


@njit(cache=True)
def _corner_segment_distance(
    ranges: NDArray[np.float64],
    angle_min: float,
    inc: float,
    rmin: float,
    rmax: float,
    x1: float,
    x2: float,
    heading: float,
    gap: float,
    full: bool,
    sin_phi: float,
    reach: float,
) -> float:
    """min over the returns q_i of the nearest scan segment of d(q_i, Ls(x, 0)) − ℓ_i: a
    lower bound on d(Ls(x, 0), O_k) that covers a convex corner between two beams
    (:func:`corner_allowance`; ℓ_i from the wider of the two angular gaps from beam i to
    the neighbouring beams that are not dropped), over the returns within ``reach`` of x
    (the plain seg_d covers the others).  inf without such returns."""
    n = ranges.shape[0]
    labels = np.empty(n, dtype=np.int64)
    starts = np.empty(n + 1, dtype=np.int64)
    _nseg, istar, _d = _segment_core(ranges, inc, rmin, rmax, gap, full, labels, starts)
    if istar < 0:
        return math.inf
    k = labels[istar]
    xx = x1 * x1 + x2 * x2
    best = math.inf
    for i in range(n):
        if labels[i] != k:
            continue
        r = ranges[i]
        if r > reach:
            continue  # the plain seg_d of the scan covers it
        th = heading + angle_min + i * inc
        qx = x1 + r * math.cos(th)
        qy = x2 + r * math.sin(th)
        t = 1.0
        if xx > 0.0:
            t = ((x1 - qx) * x1 + (x2 - qy) * x2) / xx
            t = min(max(t, 0.0), 1.0)
        dq = math.hypot(qx - (1.0 - t) * x1, qy - (1.0 - t) * x2)
        # the beam gap (in beams) to the nearest beam on each side that is not dropped
        # (a return or a beam that saw nothing; NaN and below range_min are dropped)
        wide = 1
        for side in (-1, 1):
            m = 1
            while m < n:
                j = i + side * m
                if j < 0 or j >= n:
                    if not full:
                        break
                    j %= n
                if ranges[j] >= rmin:
                    break
                m += 1
            wide = max(wide, m)
        a = 2.0 * math.sin(0.5 * min(wide * inc, math.pi)) / sin_phi
        if not a < 1.0:
            return -math.inf
        best = min(best, dq - r * a / (1.0 - a))
    return best


@njit(cache=True)
def _valid(
    cx: float, cy: float, qx: NDArray[np.float64], qy: NDArray[np.float64], n: int, lim2: float
) -> bool:
    """Every one of the first n points is at least √lim2 from (cx, cy)."""
    for k in range(n):
        dx = cx - qx[k]
        dy = cy - qy[k]
        if dx * dx + dy * dy < lim2:
            return False
    return True


_REFINE_RADIUS = 0.02
"""The exact search visits the circles passing within this of the best cheap candidate
(m); the candidates sample ∂C at the scan's spacing, far finer than this."""


@njit(cache=True, inline="always")
def _violator(
    cx: float,
    cy: float,
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    n: int,
    lim2: float,
    hint: int,
    start: int,
) -> int:
    """Index of a point closer than √lim2 to (cx, cy), −1 if none.  ``hint`` (the last
    violator found) is tried first, since neighbouring candidates share violators; then
    the points outwards from index ``start`` (the return the candidate was built from:
    consecutive returns are neighbours on the boundary, so a violator is usually near)."""
    if 0 <= hint < n:
        dx = cx - qx[hint]
        dy = cy - qy[hint]
        if dx * dx + dy * dy < lim2:
            return hint
    s0 = min(max(hint if hint >= 0 else start, 0), n - 1)
    for off in range(n):
        k = s0 + off
        if k < n:
            dx = cx - qx[k]
            dy = cy - qy[k]
            if dx * dx + dy * dy < lim2:
                return k
        k = s0 - off - 1
        if k >= 0:
            dx = cx - qx[k]
            dy = cy - qy[k]
            if dx * dx + dy * dy < lim2:
                return k
        if s0 + off >= n and s0 - off - 1 < 0:
            break
    return -1


@njit(cache=True, error_model="numpy")
def _row_crossings(
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    a: int,
    n: int,
    vr: float,
    x1: float,
    x2: float,
    dds: NDArray[np.float64],
    pxs: NDArray[np.float64],
    pys: NDArray[np.float64],
) -> None:
    """For every b in (a, n): ``dds[b]`` = ‖λ_b − λ_a‖² and (pxs[b], pys[b]) the crossing
    of ∂B_vr(λ_a) and ∂B_vr(λ_b) nearer (x1, x2) — meaningful only where
    0 < dds[b] < 4vr² (the circles cross).  Branch-free, so that it vectorises (hence
    numpy's error model: a coincident pair divides by zero into a NaN no one reads);
    per pair the arithmetic of the crossing of two circles, operation for operation:
    the midpoint m, h = √(vr² − ‖λ_b − λ_a‖²/4) along the unit normal of λ_a λ_b, and
    of m ± h·n the one nearer (x1, x2) (the first on a tie)."""
    ax = qx[a]
    ay = qy[a]
    vv = vr * vr
    for b in range(a + 1, n):
        dx = qx[b] - ax
        dy = qy[b] - ay
        dd = dx * dx + dy * dy
        dds[b] = dd
        dl = math.sqrt(dd)
        h = math.sqrt(max(vv - 0.25 * dd, 0.0))
        mx = ax + 0.5 * dx
        my = ay + 0.5 * dy
        nx = -dy / dl
        ny = dx / dl
        p1x = mx + h * nx
        p1y = my + h * ny
        p2x = mx - h * nx
        p2y = my - h * ny
        e1 = (p1x - x1) * (p1x - x1) + (p1y - x2) * (p1y - x2)
        e2 = (p2x - x1) * (p2x - x1) + (p2y - x2) * (p2y - x2)
        first = e1 <= e2
        pxs[b] = p1x if first else p2x
        pys[b] = p1y if first else p2y


_SQ_MARGIN = 1e-9
"""Relative margin under which a comparison of squared distances is left to math.hypot:
rounding moves either side by a few 1e-16, so a test decided outside it is exact."""

_ABS_SLACK = 1e-12
"""Absolute slack (m²) on the differences of squared distances in the bisector bounds."""

_WIN_SLACK = 1e-6
"""Slack on the cosines of :func:`_window_swallowed` (far above their rounding)."""

_FEATURE_COS = math.cos(math.radians(15.0))
"""A return where the scanned boundary turns by more than 15° (or ends) is a feature."""

_ARC_RESEED = 32
"""Beams between exact bearings in the contact screen of :func:`_arc_segment_distance`."""

_ROUNDS = 64
"""Bound on the rounds of the first stage of the search (each doubles its band of t; the
last takes every remaining candidate)."""


@njit(cache=True)
def _is_feature(
    k: int, qx: NDArray[np.float64], qy: NDArray[np.float64], qi: NDArray[np.int64], m: int
) -> bool:
    """λ_k ends a run of returns or the boundary turns sharply there."""
    if k == 0 or k + 1 >= m or qi[k] - qi[k - 1] != 1 or qi[k + 1] - qi[k] != 1:
        return True
    ax = qx[k] - qx[k - 1]
    ay = qy[k] - qy[k - 1]
    bx = qx[k + 1] - qx[k]
    by = qy[k + 1] - qy[k]
    la = math.hypot(ax, ay)
    lb = math.hypot(bx, by)
    if la == 0.0 or lb == 0.0:
        return True
    return (ax * bx + ay * by) < _FEATURE_COS * la * lb


@njit(cache=True, inline="always")
def _normal(
    k: int,
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    qi: NDArray[np.int64],
    m: int,
    x1: float,
    x2: float,
) -> tuple[bool, float, float]:
    """The unit normal of the scanned boundary at λ_k, towards the sensor, from the
    returns of the neighbouring beams (False for an isolated return)."""
    a = k - 1 if k > 0 and qi[k] - qi[k - 1] == 1 else k
    b = k + 1 if k + 1 < m and qi[k + 1] - qi[k] == 1 else k
    if a == b:
        return (False, 0.0, 0.0)
    tx = qx[b] - qx[a]
    ty = qy[b] - qy[a]
    tl = math.hypot(tx, ty)
    if tl == 0.0:
        return (False, 0.0, 0.0)
    nx = -ty / tl
    ny = tx / tl
    if nx * (x1 - qx[k]) + ny * (x2 - qy[k]) < 0.0:
        nx = -nx
        ny = -ny
    return (True, nx, ny)


@njit(cache=True)
def _nearest_uncovered(
    k: int,
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    m: int,
    x1: float,
    x2: float,
    vr: float,
    tol: float,
    lo_j: NDArray[np.float64],
    hi_j: NDArray[np.float64],
) -> tuple[bool, float, float]:
    """The point of ∂B_vr(λ_k) nearest x that no other disk B_{vr−tol}(λ_j) covers.
    ``lo_j`` and ``hi_j`` are work buffers of length ≥ m."""
    ax = x1 - qx[k]
    ay = x2 - qy[k]
    ra_ = math.hypot(ax, ay)
    phi = math.atan2(ay, ax) if ra_ > 0.0 else 0.0
    rc = vr - tol
    # disks farther than vr + rc (by a margin far above rounding) miss circle k: c ≥ 1
    far2 = (vr + rc) ** 2 * (1.0 + _SQ_MARGIN)
    n = 0
    for j in range(m):
        if j == k:
            continue
        dx = qx[j] - qx[k]
        dy = qy[j] - qy[k]
        dd = dx * dx + dy * dy
        if dd == 0.0 or (rc > 0.0 and dd > far2):
            continue
        dl = math.sqrt(dd)
        # circle k's points inside disk j: cos(θ − ψ) > (vr² + D² − rc²)/(2 vr D)
        c = (vr * vr + dd - rc * rc) / (2.0 * vr * dl)
        if c >= 1.0:
            continue
        if c <= -1.0:
            return (False, math.nan, math.nan)
        w = math.acos(c)
        # (dpsi + π) mod 2π − π, the branches giving the same bits as Python's % on
        # (−π, 3π): fmod is exact there and so are the subtractions (Sterbenz)
        v = math.atan2(dy, dx) - phi + math.pi
        if v < 0.0:
            v += _TWO_PI
        elif v >= _TWO_PI:
            v -= _TWO_PI
        dpsi = v - math.pi
        lo_j[n] = dpsi - w
        hi_j[n] = dpsi + w
        n += 1
    lo = 0.0
    hi = 0.0
    covered = False
    for j in range(n):
        if lo_j[j] < 0.0 < hi_j[j]:
            covered = True
            lo = min(lo, lo_j[j])
            hi = max(hi, hi_j[j])
    if not covered:
        return (True, qx[k] + vr * math.cos(phi), qy[k] + vr * math.sin(phi))
    changed = True
    while changed:
        changed = False
        if hi - lo >= _TWO_PI:
            return (False, math.nan, math.nan)
        for j in range(n):
            for shift in (-_TWO_PI, 0.0, _TWO_PI):
                a = lo_j[j] + shift
                b = hi_j[j] + shift
                if a < hi and b > lo and (a < lo or b > hi):
                    lo = min(lo, a)
                    hi = max(hi, b)
                    changed = True
    if hi - lo >= _TWO_PI:
        return (False, math.nan, math.nan)
    # the nearer end of the covered arc (the distance to x grows with |θ|)
    th = phi + (lo if -lo < hi else hi)
    return (True, qx[k] + vr * math.cos(th), qy[k] + vr * math.sin(th))


@njit(cache=True)
def _window_swallowed(
    k: int,
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    m: int,
    x1: float,
    x2: float,
    vr: float,
    tol: float,
    cwin: float,
    swin: float,
) -> bool:
    """Some disk B_{vr−tol}(λ_j) covers the whole arc |θ| ≤ acos(cwin) (sine ``swin``)
    of ∂B_vr(λ_k) around the direction to x, or all of the circle — decided with a
    slack, so True is certain.  Then the covered arc of :func:`_nearest_uncovered`
    contains that window and its nearer end lies outside it (or there is none)."""
    ax = x1 - qx[k]
    ay = x2 - qy[k]
    ra_ = math.sqrt(ax * ax + ay * ay)
    if ra_ == 0.0:
        return False
    rc = vr - tol
    far2 = (vr + rc) ** 2 * (1.0 + _SQ_MARGIN)
    for off in range(1, m):  # outwards from k: a neighbour's disk usually does it
        for j in (k + off, k - off):
            if j < 0 or j >= m:
                continue
            dx = qx[j] - qx[k]
            dy = qy[j] - qy[k]
            dd = dx * dx + dy * dy
            if dd == 0.0 or (rc > 0.0 and dd > far2):
                continue
            dl = math.sqrt(dd)
            c = (vr * vr + dd - rc * rc) / (2.0 * vr * dl)  # as in _nearest_uncovered
            if c <= -1.0:
                return True
            if c >= cwin - _WIN_SLACK:
                continue  # the arc of disk j is not wider than the window
            # the arc |θ − ψ_j| < acos(c) holds the window iff cos ψ_j > cos(acos(c) − θw)
            cpsi = (ax * dx + ay * dy) / (ra_ * dl)
            if cpsi > c * cwin + math.sqrt(max(0.0, 1.0 - c * c)) * swin + _WIN_SLACK:
                return True
        if k + off >= m and k - off < 0:
            break
    return False


@njit(cache=True)
def _exhaustive(
    qx: NDArray[np.float64],
    qy: NDArray[np.float64],
    qr: NDArray[np.float64],
    m: int,
    x1: float,
    x2: float,
    vr: float,
    lim2: float,
    dmin: float,
) -> tuple[float, float, int, int]:
    """Π(x, C) by enumeration: every radial point and every crossing of two circles
    (O(m³) at worst; the reference the rolling search is tested against)."""
    best = math.inf
    bx = math.nan
    by = math.nan
    for j in range(m):
        t = vr - qr[j]
        if t >= best or t < 0.0:
            continue
        px = x1 - t * (qx[j] - x1) / qr[j]
        py = x2 - t * (qy[j] - x2) / qr[j]
        if _valid(px, py, qx, qy, m, lim2):
            best = t
            bx = px
            by = py
    lower = vr - dmin
    for i in range(m):
        for j in range(i + 1, m):
            dx = qx[j] - qx[i]
            dy = qy[j] - qy[i]
            dd = dx * dx + dy * dy
            if dd >= 4.0 * vr * vr or dd == 0.0:
                continue
            dl = math.sqrt(dd)
            h = math.sqrt(vr * vr - 0.25 * dd)
            mx = qx[i] + 0.5 * dx
            my = qy[i] + 0.5 * dy
            for side in range(2):
                sgn = 1.0 - 2.0 * side
                px = mx - sgn * h * dy / dl
                py = my + sgn * h * dx / dl
                t = math.hypot(px - x1, py - x2)
                if t >= best or t < lower - 1e-12:
                    continue
                if _valid(px, py, qx, qy, m, lim2):
                    best = t
                    bx = px
                    by = py
    if not best < vr:
        return (math.nan, math.nan, 0, 3)
    return (bx, by, 0, 2)


@njit(cache=True)
def _ring_center_kernel(
    ranges: NDArray[np.float64],
    angle_min: float,
    inc: float,
    rmin: float,
    rmax: float,
    x1: float,
    x2: float,
    heading: float,
    vr: float,
    tol: float,
) -> tuple[float, float, int, int]:
    """(cx, cy, contacts, status): c* = Π(x, C) for the returns within 2vr of x.

    contacts is 1 for a single contact and 2 for several (a wedged ring).

    status 0: no return within vr (x ∈ C); 1: single contact, c* is (4.42); 2: several
    contacts (wedged ring); 3: no admissible centre within vr of x (a gap narrower
    than 2vr holds x).  A centre is admissible when every return is at least vr − tol
    from it.

    The wedged search (issue 13 made it faster without changing a bit of its answer:
    checked on the 1061 wedged rings of the shipped scenarios and on generated scans,
    ``tests/perception/test_ring2d_search.py``): the nearest admissible radial or
    offset point in rounds of increasing distance (not a sort of all 2m), the feature
    test on squares, and the crossings near the bound computed a row at a time by the
    branch-free :func:`_row_crossings`, their admissibility against the returns that can
    reach them only.  Today's costs (µs, a 1° scan, the concave corner of
    ``benchmarks/bench_nonconvex.py``): ~3 to place the returns, ~8 for the first stage,
    ~2 for the features, ~20 for the crossings (about 2,500 pairs of the ~70 circles
    through the bound's neighbourhood: with the tolerance tol most crossings near the
    bound lie within the band vr − tol … vr of a third return, so each one is computed).
    """
    n = ranges.shape[0]
    qx = np.empty(n)
    qy = np.empty(n)
    qr = np.empty(n)
    qi = np.empty(n, dtype=np.int64)
    m = 0
    jmin = -1
    dmin = math.inf
    for i in range(n):
        r = ranges[i]
        if not (r >= rmin and r <= rmax) or r >= 2.0 * vr:
            continue
        th = heading + angle_min + i * inc
        qx[m] = x1 + r * math.cos(th)
        qy[m] = x2 + r * math.sin(th)
        qr[m] = r
        qi[m] = i
        if r < dmin:
            dmin = r
            jmin = m
        m += 1
    if jmin < 0 or dmin >= vr:
        return (x1, x2, 0, 0)
    lim = vr - tol
    lim2 = lim * lim
    # the radial point of the nearest return's disk: (4.42); optimal whenever admissible,
    # since every centre of C is at least vr − d(x, O_W) from x
    ex = (qx[jmin] - x1) / dmin
    ey = (qy[jmin] - x2) / dmin
    cx = x1 + (dmin - vr) * ex
    cy = x2 + (dmin - vr) * ey
    if _valid(cx, cy, qx, qy, m, lim2):
        return (cx, cy, 1, 1)
    # wedged ring: c* lies on ∂C, i.e. on the part of some circle ∂B_vr(λ_k) that no
    # other disk covers.  1) An upper bound from points of ∂C found cheaply: the nearest
    # admissible one among the radial points of every circle and the offset points
    # λ_k + vr·n_k (n_k the normal of the scanned boundary at λ_k, from its neighbours).
    # A point nearer x than vr − tol − d(x, O_W) is within vr − tol of the nearest return:
    # those are dropped unchecked; the others are taken in rounds of increasing t
    # (t ≤ lo + 0.01vr, then a band twice as wide, ...), each sorted by t, so the first
    # admissible one is the nearest (the same point as sorting them all; the distance of an
    # offset point is first estimated with sqrt, far inside the 1e-9 margins of a round,
    # and computed exactly — math.hypot, as it is reported — inside its round).
    lo = lim - dmin - 1e-9
    ct = np.empty(2 * m)
    ck = np.empty(2 * m, dtype=np.int64)  # 2k: the radial point of λ_k, 2k + 1: its offset
    nc = 0
    for k in range(m):
        t = abs(vr - qr[k])
        if t >= lo:
            ct[nc] = t
            ck[nc] = 2 * k
            nc += 1
        ka = k - 1 if k > 0 and qi[k] - qi[k - 1] == 1 else k
        kb = k + 1 if k + 1 < m and qi[k + 1] - qi[k] == 1 else k
        if ka == kb:
            continue  # no normal (_normal)
        tx = qx[kb] - qx[ka]
        ty = qy[kb] - qy[ka]
        if tx == 0.0 and ty == 0.0:
            continue
        tl = math.sqrt(tx * tx + ty * ty)
        nx = -ty / tl
        ny = tx / tl
        side = nx * (x1 - qx[k]) + ny * (x2 - qy[k])
        if abs(side) <= 1e-9 * qr[k]:
            # the normal nearly across the line of sight: its orientation as _normal
            # decides it, and the distance exact
            _, nx, ny = _normal(k, qx, qy, qi, m, x1, x2)
            t = math.hypot(qx[k] + vr * nx - x1, qy[k] + vr * ny - x2)
        else:
            if side < 0.0:
                nx = -nx
                ny = -ny
            px = qx[k] + vr * nx - x1
            py = qy[k] + vr * ny - x2
            t = math.sqrt(px * px + py * py)
        if t >= lo:
            ct[nc] = t
            ck[nc] = 2 * k + 1
            nc += 1
    te = np.empty(nc)
    taken = np.zeros(nc, dtype=np.bool_)
    order = np.empty(nc, dtype=np.int64)
    best = math.inf
    bx = math.nan
    by = math.nan
    hint = 0
    t_lo = lo
    width = 0.01 * vr
    left = nc
    for rnd in range(_ROUNDS):
        if left == 0 or best < math.inf:
            break
        t_hi = t_lo + width if rnd + 1 < _ROUNDS else math.inf
        no = 0
        for c in range(nc):
            if taken[c] or ct[c] >= t_hi + 1e-9:
                continue
            k = ck[c] >> 1
            if ck[c] & 1:
                _, nx, ny = _normal(k, qx, qy, qi, m, x1, x2)
                te[c] = math.hypot(qx[k] + vr * nx - x1, qy[k] + vr * ny - x2)
            else:
                te[c] = ct[c]
            if te[c] >= t_hi:
                continue  # a later round's
            taken[c] = True
            left -= 1
            s = no  # insertion by t (at most nc steps)
            while s > 0 and te[order[s - 1]] > te[c]:
                order[s] = order[s - 1]
                s -= 1
            order[s] = c
            no += 1
        for s in range(no):
            c = order[s]
            k = ck[c] >> 1
            if ck[c] & 1:
                _, nx, ny = _normal(k, qx, qy, qi, m, x1, x2)
                px = qx[k] + vr * nx
                py = qy[k] + vr * ny
            else:
                px = qx[k] + vr * (x1 - qx[k]) / qr[k]
                py = qy[k] + vr * (x2 - qy[k]) / qr[k]
            hint = _violator(px, py, qx, qy, m, lim2, hint, k)
            if hint < 0:
                best = te[c]
                bx = px
                by = py
                hint = 0
                break
        t_lo = t_hi
        width *= 2.0
    # Only returns within best + vr of x can touch or cut a centre nearer than best:
    # keep those for the exact stages (in a corner, about half of them).
    if best < math.inf:
        reach = best + vr + tol
        keep = 0
        for k in range(m):
            if qr[k] < reach:
                qx[keep] = qx[k]
                qy[keep] = qy[k]
                qr[keep] = qr[k]
                qi[keep] = qi[k]
                keep += 1
        m = keep
    # 1b) Where the scanned boundary ends or turns sharply (a convex corner, the edge
    # of a gap) a circle keeps a long uncovered arc that the offset points miss: its
    # nearest uncovered point exactly.  (_is_feature, inline: its cosine test decided on
    # squares when clear by a relative margin, by _is_feature itself otherwise.)
    lo_buf = np.empty(m)
    hi_buf = np.empty(m)
    fc2 = _FEATURE_COS * _FEATURE_COS
    for k in range(m):
        if abs(vr - qr[k]) >= best:
            continue
        if not (k == 0 or k + 1 >= m or qi[k] - qi[k - 1] != 1 or qi[k + 1] - qi[k] != 1):
            ax = qx[k] - qx[k - 1]
            ay = qy[k] - qy[k - 1]
            bx_ = qx[k + 1] - qx[k]
            by_ = qy[k + 1] - qy[k]
            if not ((ax == 0.0 and ay == 0.0) or (bx_ == 0.0 and by_ == 0.0)):
                dot = ax * bx_ + ay * by_
                if dot > 0.0:
                    lhs = dot * dot
                    rhs = fc2 * (ax * ax + ay * ay) * (bx_ * bx_ + by_ * by_)
                    if lhs > rhs * (1.0 + _SQ_MARGIN):
                        continue
                    if not lhs < rhs * (1.0 - _SQ_MARGIN) and not _is_feature(k, qx, qy, qi, m):
                        continue
        # the points of the circle nearer x than best: |θ| < acos(cwin) (law of cosines,
        # widened by a slack); when one disk covers all of them, nothing here beats best
        if best < math.inf and qr[k] > 0.0:
            cwin = (qr[k] * qr[k] + vr * vr - best * best) / (2.0 * qr[k] * vr) - _WIN_SLACK
            if cwin > -1.0:
                cwin = min(cwin, 1.0)
                swin = math.sqrt(1.0 - cwin * cwin)
                if _window_swallowed(k, qx, qy, m, x1, x2, vr, tol, cwin, swin):
                    continue
        ok, px, py = _nearest_uncovered(k, qx, qy, m, x1, x2, vr, tol, lo_buf, hi_buf)
        if ok:
            t = math.hypot(px - x1, py - x2)
            if t < best:
                best = t
                bx = px
                by = py
    # 2) The exact nearest point of ∂C near that bound.  c* is the radial point of one
    # circle (all were tried above) or a vertex of ∂C, a crossing of two circles
    # through its neighbourhood: try the crossings of the circles passing within
    # _REFINE_RADIUS of the best point found.
    # The tests below decide on squared distances when they are clear by a relative
    # margin _SQ_MARGIN (far above rounding), and fall back to math.hypot (the exact
    # decision) only near the boundary: the same decisions, without a hypot per pair.
    if best < math.inf:
        near = np.empty(m, dtype=np.int64)
        ns = 0
        r_lo = (vr - _REFINE_RADIUS) ** 2 * (1.0 - _SQ_MARGIN) if vr > _REFINE_RADIUS else 0.0
        r_hi = (vr + _REFINE_RADIUS) ** 2 * (1.0 + _SQ_MARGIN)
        # the only returns that can cut a crossing within 2·_REFINE_RADIUS of the best
        # point: those within vr − tol + 2·_REFINE_RADIUS of it (with a margin far above
        # rounding); the admissibility tests below scan these
        kx = np.empty(m)
        ky = np.empty(m)
        nkeep = 0
        k_hi = (lim + 2.0 * _REFINE_RADIUS) ** 2 * (1.0 + 1e-6)
        for k in range(m):
            dx = qx[k] - bx
            dy = qy[k] - by
            dd = dx * dx + dy * dy
            if dd < k_hi:
                kx[nkeep] = qx[k]
                ky[nkeep] = qy[k]
                nkeep += 1
            if dd < r_lo or dd > r_hi:
                continue
            if abs(math.hypot(dx, dy) - vr) <= _REFINE_RADIUS:
                near[ns] = k
                ns += 1
        cbx = bx
        cby = by
        rr2 = (2.0 * _REFINE_RADIUS) ** 2
        rr2_lo = rr2 * (1.0 - _SQ_MARGIN)
        rr2_hi = rr2 * (1.0 + _SQ_MARGIN)
        b2_lo = best * best * (1.0 - _SQ_MARGIN)
        b2_hi = best * best * (1.0 + _SQ_MARGIN)
        # A crossing of circles i and j lies on the bisector of λ_i λ_j, and a point p0
        # is |ρ_j² − ρ_i²| / (2‖λ_j − λ_i‖) from that line (ρ = ‖λ − p0‖): a pair whose
        # bisector passes farther than 2·_REFINE_RADIUS from the best point (p0 = cb),
        # or farther than best from x (p0 = x, ρ = r), is skipped before its crossing
        # is computed (with a slack far above rounding, so no decision changes).
        rho2 = np.empty(ns)
        r2 = np.empty(ns)
        nqx = np.empty(ns)
        nqy = np.empty(ns)
        for a in range(ns):
            i = near[a]
            rho2[a] = (qx[i] - cbx) ** 2 + (qy[i] - cby) ** 2
            r2[a] = qr[i] * qr[i]
            nqx[a] = qx[i]
            nqy[a] = qy[i]
        g16 = 16.0 * _REFINE_RADIUS * _REFINE_RADIUS * (1.0 + _SQ_MARGIN)
        four = 4.0 * vr * vr
        hint = 0
        dds = np.empty(ns)
        pxs = np.empty(ns)
        pys = np.empty(ns)
        for a in range(ns):
            i = near[a]
            # every point of circle i is at least |vr − r_i| from x
            if abs(vr - qr[i]) > best * (1.0 + _SQ_MARGIN):
                continue
            # the crossings of circle i with the later ones, all at once (vectorised)
            _row_crossings(nqx, nqy, a, ns, vr, cbx, cby, dds, pxs, pys)
            for b2 in range(a + 1, ns):
                dd = dds[b2]
                dg = abs(rho2[b2] - rho2[a]) - _ABS_SLACK
                if dg > 0.0 and dg * dg > g16 * dd:
                    continue
                dt = abs(r2[b2] - r2[a]) - _ABS_SLACK
                if dt > 0.0 and dt * dt > 4.0 * b2_hi * dd:
                    continue
                if dd >= four or dd == 0.0:
                    continue  # the circles do not cross
                px = pxs[b2]
                py = pys[b2]
                ex_ = px - x1
                ey_ = py - x2
                t2 = ex_ * ex_ + ey_ * ey_
                if t2 > b2_hi:
                    continue  # t ≥ best
                gx = px - cbx
                gy = py - cby
                g2 = gx * gx + gy * gy
                if g2 > rr2_hi:
                    continue
                if g2 >= rr2_lo and math.hypot(gx, gy) > 2.0 * _REFINE_RADIUS:
                    continue
                if t2 >= b2_lo:
                    t = math.hypot(ex_, ey_)
                    if t >= best:
                        continue
                if 0 <= hint < nkeep:
                    hx = px - kx[hint]
                    hy = py - ky[hint]
                    if hx * hx + hy * hy < lim2:
                        continue  # the last violator cuts this crossing too
                hint = _violator(px, py, kx, ky, nkeep, lim2, hint, 0)
                if hint < 0:
                    best = math.hypot(ex_, ey_)
                    bx = px
                    by = py
                    hint = 0
                    b2_lo = best * best * (1.0 - _SQ_MARGIN)
                    b2_hi = best * best * (1.0 + _SQ_MARGIN)
    if not best < vr:
        return (math.nan, math.nan, 0, 3)
    cx = bx
    cy = by
    return (cx, cy, 2, 2)


@njit(cache=True)
def _arc_segment_distance(
    ranges: NDArray[np.float64],
    angle_min: float,
    inc: float,
    rmin: float,
    rmax: float,
    x1: float,
    x2: float,
    heading: float,
    cx: float,
    cy: float,
    vr: float,
    tol: float,
) -> float:
    """d(Ls(x, 0), Y): the distance from the straight path [x, 0] to the arc Y (4.41) of
    the wedged ring ∂B_vr(c), the smallest arc of the ring that holds every contact (the
    returns within ``tol`` of the ring), sampled every ≤ 0.5° (error ≤ vr(1 − cos 0.25°)
    ≈ 1e-5·vr).  inf when fewer than two contacts are found."""
    n = ranges.shape[0]
    ang = np.empty(n)
    m = 0
    # a return farther from x than ‖x − c‖ + vr + tol (by a margin far above rounding)
    # cannot be a contact: skip it before the trigonometry
    rfar = (math.hypot(x1 - cx, x2 - cy) + vr + tol) * (1.0 + _SQ_MARGIN)
    # The bearing's cosine and sine from a rotation recurrence, reseeded every
    # _ARC_RESEED beams (drift ≤ ~1e-14), screen the returns: only one within tol + 1e-9
    # of the ring by that estimate is tested exactly (math.cos, math.sin, math.hypot).
    c_inc = math.cos(inc)
    s_inc = math.sin(inc)
    ce = 1.0
    se = 0.0
    for i in range(n):
        if i % _ARC_RESEED == 0:
            th = angle_min + i * inc + heading
            ce = math.cos(th)
            se = math.sin(th)
        else:
            ce, se = ce * c_inc - se * s_inc, se * c_inc + ce * s_inc
        r = ranges[i]
        if not (math.isfinite(r) and rmin <= r <= rmax) or r > rfar:
            continue
        ex = x1 + r * ce - cx
        ey = x2 + r * se - cy
        if abs(math.sqrt(ex * ex + ey * ey) - vr) > tol + 1e-9:
            continue
        th = angle_min + i * inc + heading
        qx = x1 + r * math.cos(th) - cx
        qy = x2 + r * math.sin(th) - cy
        if abs(math.hypot(qx, qy) - vr) <= tol:
            ang[m] = math.atan2(qy, qx)
            m += 1
    if m < 2:
        return math.inf
    a = np.sort(ang[:m])
    gap = a[0] + _TWO_PI - a[m - 1]
    start = a[0]
    for k in range(1, m):
        g = a[k] - a[k - 1]
        if g > gap:
            gap = g
            start = a[k]
    span = _TWO_PI - gap
    steps = max(2, math.ceil(span / (0.5 * math.pi / 180.0)) + 1)
    sx = -x1
    sy = -x2
    ll = sx * sx + sy * sy
    best = math.inf
    # Consecutive samples are at most dstep = vr·span/(steps − 1) apart (an arc is longer
    # than its chord) and d(·, Ls) is 1-Lipschitz: after a sample at d, the next
    # ⌊(d − best)/dstep⌋ cannot be below best and are not computed (with a slack far
    # above rounding: the minimum is that of every sample, bit for bit).
    dstep = vr * span / (steps - 1) * (1.0 + 1e-9)
    k = 0
    while k < steps:  # k grows by at least 1 per pass
        t = start + span * k / (steps - 1)
        px = cx + vr * math.cos(t) - x1
        py = cy + vr * math.sin(t) - x2
        u = 0.0 if ll == 0.0 else min(1.0, max(0.0, (px * sx + py * sy) / ll))
        d = math.hypot(px - u * sx, py - u * sy)
        if d < best:
            best = d
        k += 1
        ahead = d - best - 1e-12
        if ahead > 0.0 and dstep > 0.0:
            k += int(min(ahead / dstep, float(steps)))
    return best


def ring_center(
    scan: LaserScan,
    x: NDArray[np.float64],
    ring_radius: float,
    heading: float = 0.0,
    tolerance: float = 5e-3,
    ranges: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], int, int]:
    """(c*, contacts, status) of the virtual ring at x; see :func:`_ring_center_kernel`."""
    rr = scan.ranges if ranges is None else ranges
    cx, cy, contacts, status = _ring_center_kernel(
        np.ascontiguousarray(rr, dtype=np.float64),
        scan.angle_min,
        scan.angle_increment,
        scan.range_min,
        scan.range_max,
        float(x[0]),
        float(x[1]),
        float(heading),
        float(ring_radius),
        float(tolerance),
    )
    return np.array([cx, cy]), int(contacts), int(status)


@dataclass(frozen=True)
class RingScanPerception(ScanPerception):
    """Algorithms 3–4: the chapter-4 observation from one scan, through the virtual ring.

    Same constructor as :class:`ScanPerception` (r, rs, γ, and its keyword options) plus
    ``ring_radius`` vr (None: ra + γ, as (4.40) sets it).  ``observe_scan`` returns the
    :class:`Observation` of the locally reshaped boundary (see the module docstring);
    ``n_closest`` is 1 when the ring touches the scanned boundary once and 2 when it is
    wedged against several points.
    """

    ring_radius: float | None = None
    corner_angle: float = DEFAULT_CORNER_ANGLE
    """φ_min (degrees): the smallest interior angle of a convex obstacle corner; seg_d is
    lowered by the resolution allowance :func:`corner_allowance` for it (module
    docstring, "Decision (resolution)")."""

    _unsmoothed: ScanPerception = field(init=False, repr=False, compare=False)
    """This perception's chapter-3 part without smoothing (the conservative d, seg_d)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        phi = self.corner_angle
        if isinstance(phi, bool) or not (isinstance(phi, int | float) and 0.0 < phi <= 180.0):
            raise ValueError(f"corner_angle must be a number in (0, 180] degrees, got {phi!r}")
        plain = ScanPerception(
            self.radius,
            self.safety_margin,
            self.gamma,
            segment_gap=self.gap,
            tie_tolerance=self.tie,
            smoothing_beams=1,
        )
        object.__setattr__(self, "_unsmoothed", plain)

    @property
    def vr(self) -> float:
        """The ring radius in use."""
        return self.ra + self.gamma if self.ring_radius is None else float(self.ring_radius)

    def observe_scan(
        self, scan: LaserScan, x: NDArray[np.float64], heading: float = 0.0
    ) -> Observation:
        """The observation at x: Algorithm 4's raw quantities, then the ring (4.40)–(4.42).

        With smoothing, d and seg_d are the smaller of the smoothed and the unsmoothed
        scan's (module docstring, "Decision (conservative distances from a smoothed
        scan)")."""
        raw = super().observe_scan(scan, x, heading)
        if self.smoothing_beams > 1 and raw.k >= 0:
            plain = ScanPerception.observe_scan(self._unsmoothed, scan, x, heading)
            raw = raw._replace(d=min(raw.d, plain.d), seg_d=min(raw.seg_d, plain.seg_d))
        if raw.k >= 0:
            corner = _corner_segment_distance(
                np.ascontiguousarray(scan.ranges, dtype=np.float64),
                scan.angle_min,
                scan.angle_increment,
                scan.range_min,
                scan.range_max,
                float(x[0]),
                float(x[1]),
                float(heading),
                self.gap,
                bool(is_full_circle(scan)),
                math.sin(math.radians(min(float(self.corner_angle), 90.0))),
                self.ra + self.gamma,
            )
            raw = raw._replace(seg_d=min(raw.seg_d, corner))
        vr = self.vr
        if raw.k < 0 or not raw.d < vr:
            return raw
        ranges = self.smoothed(scan)
        cx, cy, contacts, status = _ring_center_kernel(
            np.ascontiguousarray(ranges, dtype=np.float64),
            scan.angle_min,
            scan.angle_increment,
            scan.range_min,
            scan.range_max,
            float(x[0]),
            float(x[1]),
            float(heading),
            vr,
            self.tie,
        )
        if status != 2:
            return raw
        x1 = float(x[0])
        x2 = float(x[1])
        t = math.hypot(x1 - cx, x2 - cy)
        if t == 0.0:
            return raw
        s = vr / t
        px = cx + (x1 - cx) * s
        py = cy + (x2 - cy) * s
        seg_d = min(
            raw.seg_d,
            _arc_segment_distance(
                np.ascontiguousarray(ranges, dtype=np.float64),
                scan.angle_min,
                scan.angle_increment,
                scan.range_min,
                scan.range_max,
                x1,
                x2,
                float(heading),
                cx,
                cy,
                vr,
                max(self.tie, 1e-3 * vr),
            ),
        )
        return Observation(min(vr - t, raw.d), raw.k, px, py, contacts, seg_d)
