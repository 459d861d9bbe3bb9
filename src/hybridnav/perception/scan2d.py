"""ScanPerception: the chapter-3 controller's questions answered from one range scan.

This is the sensor-based implementation procedure of the thesis's §3.5 (Algorithm 2).
The robot at x (target frame: the target is the origin) holds one scan, the sampled polar
curve rg(x, θ) (3.33); beam i has the robot-frame bearing ``angle_min + i·angle_increment``
and the world bearing ``heading + bearing``.  From it:

- the detected points λ(x, θ) = x + rg(x, θ)(cos θ, sin θ) (3.34);
- d(x, O_W) ≈ min_θ rg(x, θ) (3.35), attained at θ* = argmin rg (3.37);
- Π(x, O_k) ≈ λ(x, θ*) (3.36);
- the scan's angular segments [θ_i, θ̄_i], one per detected obstacle, and k, the segment
  holding θ* (3.39); its points are the visible boundary ðO_k (3.40);
- the straight-path test: ðO_k ∩ □(x) ≠ ∅ (3.41)–(3.42), in the form the controller
  consumes, ``seg_d = min_{q ∈ ðO_k} d(q, Ls(x, 0))`` compared with ra (see
  :class:`ScanPerception` for why the two agree).

The per-beam loops (segmentation, the minimum, the tie count and the segment distances of
the nearest segment) run in one compiled numba kernel per call; the Python side only
unpacks the scan.  Nothing here is global mutable state: a :class:`ScanPerception` is a
frozen value and :class:`SimulatedScanPerception` keeps only what its last call saw.
"""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numba import njit, types
from numpy.typing import ArrayLike, NDArray

from hybridnav._numba import LazyEntry
from hybridnav.compile_notice import install as install_compile_notice
from hybridnav.perception.base import Observation
from hybridnav.sensors.scan import LaserScan

install_compile_notice()

if TYPE_CHECKING:
    from hybridnav.geometry import Scene2D
    from hybridnav.world import World

__all__ = [
    "DEFAULT_TIE_TOLERANCE",
    "RangeSensor2D",
    "ScanPerception",
    "ScanSegmentation",
    "SimulatedScanPerception",
    "distance_to_path",
    "is_full_circle",
    "normal_tilt",
    "rectangle_hit",
]

DEFAULT_TIE_TOLERANCE = 5e-3
"""Ranges within this of the minimum count as minimisers, Θ of (4.35) (scan units, m).

Two exactly equidistant minimisers are measured with different discretisation errors,
so the tolerance must exceed that error to report both.  The beam nearest to the
direction of Π lies within Δθ/2 of it, so on a face of curvature radius ρ_c at distance d
its range exceeds d by about d(d + ρ_c)Δθ²/(8ρ_c) (a flat face: dΔθ²/8): ≤ 0.4 mm for
d ≤ 2 m (the γ-band, where the decisions are taken), Δθ ≤ 0.5° and ρ_c ≥ 0.1 m.  5 mm is
above that and above the range resolution of common 2D LiDARs (~1 mm), yet far below the
spacing r̄ > 2(ra + γ) of two obstacles.  With range noise σ larger than this, distinct
minimisers cannot be told apart anyway; the scatter of near-minimal beams around one Π
stays one cluster (see ``n_closest`` in :class:`ScanPerception`).
"""

_TWO_PI = 2.0 * math.pi
_RESEED = 64
"""The kernel rotates (cos θ, sin θ) from beam to beam and recomputes them every
_RESEED beams, so the rounding drift of the recurrence stays ~1e-14."""


# -- the compiled kernel -------------------------------------------------------------------



@njit(cache=True, inline="always")
def _chord2(r0: float, r1: float, half_angle_sin: float) -> float:
    """|p0 − p1|² for two returns r0, r1 whose bearings differ by Δ: (r0 − r1)² +
    4 r0 r1 sin²(Δ/2), the law of cosines in a form without cancellation."""
    dr = r0 - r1
    return dr * dr + 4.0 * r0 * r1 * half_angle_sin * half_angle_sin


@njit(cache=True, inline="always")
def _segment_core(
    ranges: NDArray[np.float64],
    inc: float,
    rmin: float,
    rmax: float,
    gap: float,
    full: bool,
    labels: NDArray[np.int64],
    starts: NDArray[np.int64],
) -> tuple[int, int, float]:
    """Label every beam with its segment (3.39); return (n_segments, θ* index, min range).

    A return is a range in [rmin, rmax].  A range above rmax (+inf) saw nothing and
    splits; NaN or a range below rmin (−inf) is a dropped beam and is skipped.  Two
    returns consecutive among the returns of one unbroken run are joined iff their
    points are at most ``gap`` apart.  ``starts[j]`` is the first beam of segment j.
    """
    n = ranges.shape[0]
    gap2 = gap * gap
    sh1 = math.sin(0.5 * inc)
    nseg = 0
    prev = -1
    first = -1
    split_before_first = False
    dmin = math.inf
    istar = -1
    for i in range(n):
        r = ranges[i]
        labels[i] = -1
        if not r >= rmin:  # NaN, -inf, below range_min: dropped, skipped
            continue
        if r > rmax:  # +inf: nothing within range_max, a split
            prev = -1
            if first < 0:
                split_before_first = True
            continue
        joined = False
        if prev >= 0:
            k = i - prev
            sh = sh1 if k == 1 else math.sin(0.5 * k * inc)
            joined = _chord2(r, ranges[prev], sh) <= gap2
        if not joined:
            starts[nseg] = i
            nseg += 1
        labels[i] = nseg - 1
        if first < 0:
            first = i
        if r < dmin:
            dmin = r
            istar = i
        prev = i
    # the seam at ±π: the last return and the first are neighbours in a 360° scan
    if full and nseg >= 2 and prev >= 0 and not split_before_first:
        sh = math.sin(0.5 * (_TWO_PI - (prev - first) * inc))
        if _chord2(ranges[prev], ranges[first], sh) <= gap2:
            last = nseg - 1
            for i in range(starts[last], n):
                if labels[i] == last:
                    labels[i] = 0
            starts[0] = starts[last]
            nseg -= 1
    return nseg, istar, dmin


@njit(cache=True)
def _smooth_kernel(
    r: NDArray[np.float64], w: int, full: bool, rmin: float, rmax: float, gap: float
) -> NDArray[np.float64]:
    """:meth:`ScanPerception.smoothed` in one pass: each valid range becomes the mean of
    the valid ranges among its w neighbours (circular when ``full``) within ``gap`` of
    it; beams without a return keep their value."""
    n = r.shape[0]
    h = w // 2
    out = r.copy()
    for i in range(n):
        ri = r[i]
        if not (math.isfinite(ri) and rmin <= ri <= rmax):
            continue
        total = 0.0
        count = 0
        for k in range(i - h, i + h + 1):
            if k < 0 or k >= n:
                if not full:
                    continue
                k %= n
            rk = r[k]
            if math.isfinite(rk) and rmin <= rk <= rmax and abs(rk - ri) <= gap:
                total += rk
                count += 1
        if count > 0:
            out[i] = total / count
    return out


@njit(cache=True)
def _segment_kernel(
    ranges: NDArray[np.float64],
    inc: float,
    rmin: float,
    rmax: float,
    gap: float,
    full: bool,
    labels: NDArray[np.int64],
    starts: NDArray[np.int64],
) -> tuple[int, int, float]:
    """:func:`_segment_core` as a callable kernel (for :meth:`ScanPerception.segment`)."""
    return _segment_core(ranges, inc, rmin, rmax, gap, full, labels, starts)


@njit(cache=True)
def _observe_kernel(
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
    tie: float,
) -> tuple[float, int, float, float, int, float]:
    """(d, k, px, py, n_closest, seg_d) from one scan: Algorithm 2's quantities."""
    n = ranges.shape[0]
    labels = np.empty(n, dtype=np.int64)
    starts = np.empty(n + 1, dtype=np.int64)
    _nseg, istar, d = _segment_core(ranges, inc, rmin, rmax, gap, full, labels, starts)
    if istar < 0:
        return (math.inf, -1, math.nan, math.nan, 0, math.inf)
    k = labels[istar]
    th0 = heading + angle_min
    th = th0 + istar * inc
    px = x1 + d * math.cos(th)
    py = x2 + d * math.sin(th)

    # seg_d: min over ðO_k (3.40) of d(q, Ls(x, 0)).  Walk the segment from its first
    # beam, cyclically, through dropped beams, until a +inf beam or another segment.
    xx = x1 * x1 + x2 * x2
    cd = math.cos(inc)
    sd = math.sin(inc)
    best = math.inf
    i = starts[k]
    c = 0.0
    s = 0.0
    for step in range(n):
        if step % _RESEED == 0 or i == 0:
            c = math.cos(th0 + i * inc)
            s = math.sin(th0 + i * inc)
        else:
            c, s = c * cd - s * sd, s * cd + c * sd
        lab = labels[i]
        if lab == k:
            r = ranges[i]
            qx = x1 + r * c
            qy = x2 + r * s
            t = 1.0
            if xx > 0.0:
                t = ((x1 - qx) * x1 + (x2 - qy) * x2) / xx
                t = min(max(t, 0.0), 1.0)
            ex = qx - (1.0 - t) * x1
            ey = qy - (1.0 - t) * x2
            best = min(best, ex * ex + ey * ey)
        elif lab >= 0 or ranges[i] > rmax:
            break
        i += 1
        if i == n:
            if not full:
                break
            i = 0  # across the seam (beam 0's direction is recomputed, see above)
    seg_d = math.sqrt(best)

    # n_closest: beams within tie of the minimum, chained in beam order into clusters;
    # two consecutive minimisers closer than the gap are one (3.36)–(3.37), (4.35)
    thr = d + tie
    gap2 = gap * gap
    sh1 = math.sin(0.5 * inc)
    ncl = 0
    prevt = -1
    firstt = -1
    for j in range(n):
        if labels[j] < 0 or ranges[j] > thr:
            continue
        if prevt < 0:
            ncl = 1
            firstt = j
        else:
            m = j - prevt
            sh = sh1 if m == 1 else math.sin(0.5 * m * inc)
            if _chord2(ranges[j], ranges[prevt], sh) > gap2:
                ncl += 1
        prevt = j
    if full and ncl >= 2:
        sh = math.sin(0.5 * (_TWO_PI - (prevt - firstt) * inc))
        if _chord2(ranges[prevt], ranges[firstt], sh) <= gap2:
            ncl -= 1
    return (d, k, px, py, ncl, seg_d)




# -- helpers ---------------------------------------------------------------------------------


TILT_SIGMAS = 3.0
"""k of :func:`normal_tilt`: the near-minimal beams lie within k smoothed σ of d."""


def normal_tilt(noise_std: float, smoothing_beams: int, d: float) -> float:
    """sin φ, φ = √(2kσ_w/d) capped at π/2: a bound on the tilt of the normal x − Π.

    With Π = λ(x, θ*), θ* the argmin of ranges carrying noise σ_w = σ/√w (w the
    smoothing beams), any beam whose true range is within kσ_w of d can win.  The range
    profile is flattest in front of a flat face, r(φ) = d/cos φ ≈ d(1 + φ²/2), so the
    winner lies within φ = √(2kσ_w/d) of the true normal; curved faces and corners
    rise faster and only narrow it.  With k = 3 (:data:`TILT_SIGMAS`) the measured
    tilt stayed below 0.84 of this bound over 12,000 positions in the γ-band of
    generated convex worlds (σ = 10, 50 and 100 mm, w = 1, 5 and 11, 0.5° beams,
    1 % dropped).
    """
    if not (d > 0.0 and math.isfinite(d)):
        return 1.0
    phi = math.sqrt(2.0 * TILT_SIGMAS * noise_std / math.sqrt(smoothing_beams) / d)
    return math.sin(min(phi, 0.5 * math.pi))


def is_full_circle(scan: LaserScan) -> bool:
    """True for a 360° scan: angle span + increment ≈ 2π (to half an increment).

    Only then are the last and the first beam neighbours across the seam at ±π, and
    only then does :meth:`ScanPerception.segment` join the last and the first segment.
    """
    return len(scan) * scan.angle_increment >= _TWO_PI - 0.5 * scan.angle_increment


def distance_to_path(points: ArrayLike, x: ArrayLike) -> float:
    """min over the rows q of ``points`` of d(q, Ls(x, 0)); NaN rows ignored, inf if none.

    With the points of ðO_k this is the ``seg_d`` of :meth:`ScanPerception.observe_scan`.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    xv = np.asarray(x, dtype=np.float64).reshape(2)
    p = p[~np.isnan(p).any(axis=1)]
    if p.shape[0] == 0:
        return math.inf
    xx = float(xv @ xv)
    if xx == 0.0:
        return float(np.min(np.hypot(p[:, 0], p[:, 1])))
    t = np.clip(((xv - p) @ xv) / xx, 0.0, 1.0)
    foot = (1.0 - t)[:, None] * xv[None, :]
    return float(np.min(np.hypot(*(p - foot).T)))


def rectangle_hit(points: ArrayLike, x: ArrayLike, ra: float) -> bool:
    """ðO_k ∩ □(x) ≠ ∅, the literal test (3.41)–(3.42).

    □(x) is the closed rectangle with vertices x_z = x + z·ra·e and 0_z = z·ra·e,
    z ∈ {−1, 1}, e = (cos θd, sin θd), θd = π/2 + atan2(x) (Fig. 3.5): the segment
    Ls(x, 0) swept sideways by ±ra.  A point q is inside iff its coordinate along
    u = x/‖x‖ lies in [0, ‖x‖] and |qᵀe| ≤ ra.  NaN rows (beams without a return) are
    ignored.  At x = 0, atan2 gives θd = π/2 and the rectangle degenerates to the
    segment {t·e : |t| ≤ ra} (u = (1, 0)).
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x1, x2 = (float(v) for v in np.asarray(x, dtype=np.float64).reshape(2))
    theta_d = 0.5 * math.pi + math.atan2(x2, x1)
    e1, e2 = math.cos(theta_d), math.sin(theta_d)
    u1, u2 = e2, -e1  # u = e rotated by −90°: x/‖x‖ (and (1, 0) at x = 0)
    nx = math.hypot(x1, x2)
    along = p[:, 0] * u1 + p[:, 1] * u2
    across = p[:, 0] * e1 + p[:, 1] * e2
    with np.errstate(invalid="ignore"):
        inside = (along >= 0.0) & (along <= nx) & (np.abs(across) <= ra)
    return bool(np.any(inside))


# -- segmentation --------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ScanSegmentation:
    """One scan cut into its obstacles' angular segments [θ_i, θ̄_i] (3.39), Fig. 3.4.

    Segment labels index the *scan's* segments, in the order their first beam appears
    (a segment joined across the seam at ±π keeps label 0 and starts in the scan's
    tail); they are not indices into ``World.obstacles``.
    """

    points: NDArray[np.float64]
    """(N, 2): λ(x, θ) (3.34) per beam, world (target) frame; NaN rows without a return."""
    labels: NDArray[np.int64]
    """(N,): the segment of each beam; −1 for a beam without a return."""
    n_segments: int
    """Number of segments, labelled 0..n_segments − 1."""
    theta_star: int
    """Beam index of θ* = argmin rg (3.37) (the first minimum); −1 if no return at all."""
    nearest: int
    """Label of the segment owning θ* — k of (3.39); −1 if none."""
    starts: NDArray[np.int64] = field(repr=False)
    """(n_segments,): the first beam of each segment, so :meth:`boundary` can list a
    segment across the seam in beam order."""

    def boundary(self, label: int) -> NDArray[np.float64]:
        """ðO_k (3.40) for k = ``label``: the segment's points in beam order, (M, 2).

        A segment joined across the seam starts at its first beam in the scan's tail
        and continues from beam 0.
        """
        if not 0 <= label < self.n_segments:
            raise IndexError(f"segment label {label} out of range 0..{self.n_segments - 1}")
        idx = np.flatnonzero(self.labels == label)
        shift = int(np.searchsorted(idx, self.starts[label]))
        return np.asarray(self.points[np.roll(idx, -shift)], dtype=np.float64)


# -- the perception ------------------------------------------------------------------------


def _positive(name: str, v: float, allow_zero: bool = False) -> float:
    f = float(v)
    ok = f >= 0.0 if allow_zero else f > 0.0
    if not (math.isfinite(f) and ok):
        raise ValueError(
            f"{name} must be a finite number {'≥' if allow_zero else '>'} 0, got {v!r}"
        )
    return f


_RO1 = types.Array(types.float64, 1, "C", readonly=True)
_RO2 = types.Array(types.float64, 2, "C", readonly=True)
_F = types.float64
_I = types.int64
_B = types.boolean


@dataclass(frozen=True)
class ScanPerception:
    """Algorithm 2: d, Π, k and the straight-path test of the nearest obstacle, from a scan.

    ``radius`` r, ``safety_margin`` rs and ``gamma`` γ are the controller's (ra = r + rs);
    they set the default ``segment_gap``.  :meth:`observe_scan` returns an
    :class:`~hybridnav.perception.Observation` the chapter-3 controller consumes
    unchanged:

    - ``d`` = min rg over the returns (3.35); inf if the scan has none.
    - ``(px, py)`` = λ(x, θ*) (3.36)–(3.37), θ* the first beam attaining the minimum.
    - ``k`` = the label of θ*'s scan segment (3.39), −1 if none.  **k indexes scan
      segments, not world obstacles**: labels are renumbered at every scan, so k is only
      meaningful within one observation.  The controller only compares it with −1 and
      stores/reports it; it never uses it to look up geometry.
    - ``n_closest`` = the number of distinct minimisers, Θ of (4.35): beams whose range
      is within ``tie_tolerance`` of d, chained in beam order into clusters, where two
      consecutive minimisers whose points are at most ``segment_gap`` apart are one
      (under Assumption 3.1 they lie on one convex obstacle, whose Π is unique).  Counted
      over all segments, so two obstacles (or two walls) equidistant to within the
      tolerance give 2.  0 without returns.
    - ``seg_d`` = min_{q ∈ ðO_k} d(q, Ls(x, 0)), over the points of the nearest segment
      only; inf without returns.

    **Why seg_d < ra is the test (3.42).**  ``seg_d < ra`` says some point of ðO_k lies
    in the open capsule {q : d(q, Ls(x, 0)) < ra}, which is the rectangle □(x) (3.41)
    plus the half-disks B(x, ra) and B(0, ra) at its ends.  No obstacle point lies in
    the interior of either cap: d(x, O_W) ≥ ra for x ∈ W_ra, and §3.5 chooses γ so that
    the target is farther than ra + γ from O_W.  So ``seg_d < ra`` and
    :func:`rectangle_hit` agree except on the rectangle's boundary (|qᵀe| = ra exactly),
    and the controller's map-based comparisons (3.11), (3.14) apply as written.

    **Segmentation (3.39).**  Consecutive returns belong to one segment unless their
    points are farther apart than ``segment_gap``; a beam that saw nothing (range above
    range_max, +inf in REP 117) splits.  Dropped beams (NaN, or below range_min / −inf)
    are *skipped, not splits*: real drivers drop single beams, and the two returns on
    either side are still compared by the distance of their points, so a run of dropped
    beams splits exactly when it spans more than the gap.  In a 360° scan
    (:func:`is_full_circle`) the seam at ±π is not a split: the last and the first
    segment are joined when their end points are within the gap and no +inf beam lies
    between them.

    **Default gap 2(ra + γ).**  By (3.1), r̄s ≤ r̄/2 − r, and the parameters satisfy
    γ < r̄s − rs, so r + rs + γ < r̄/2, i.e. 2(ra + γ) < r̄ ≤ d(O_i, O_j) for every pair of
    obstacles (O_0 included, SPEC §1).  Two detected points on different obstacles are
    therefore more than the gap apart and are never joined, while any gap below r̄
    splits only one obstacle when its consecutive points are farther apart than the gap.
    2(ra + γ) is the largest gap the controller's own parameters guarantee.
    *Failure mode*: at range ρ, consecutive hits on one obstacle are about ρΔθ/cos α
    apart, α the angle of incidence, so a grazing view (cos α < ρΔθ/(2(ra + γ))) or a
    long run of dropped beams splits one obstacle in two.  That is harmless unless the
    split-off part belongs to the nearest obstacle: near Π the incidence is normal, so
    θ*'s segment always keeps Π and its neighbourhood, but a grazing far part of O_k cut
    off from it is missing from ðO_k and can only make seg_d too large.

    **Scan versus map.**  A scan sees the workspace boundary O_0 like any obstacle (its
    walls become segments and may be the nearest), while :class:`MapPerception` reports
    O_1..O_b only.  For a convex W, O_0 never triggers J_0: along Ls(x, 0) the distance
    to O_0 is concave, hence at least min(d(x, O_0), d(0, O_0)) ≥ ra.
    """

    _observe = LazyEntry(
        _observe_kernel,
        types.Tuple((_F, _I, _F, _F, _I, _F))(_RO1, _F, _F, _F, _F, _F, _F, _F, _F, _B, _F),
    )
    """The observation kernel, compiled at its first use (hybridnav._numba.LazyEntry)."""

    radius: float
    safety_margin: float
    gamma: float
    _: KW_ONLY
    segment_gap: float | None = None
    """Largest distance between consecutive points of one segment; None: 2(ra + γ)."""
    tie_tolerance: float | None = None
    """Ranges within this of the minimum are minimisers; None: DEFAULT_TIE_TOLERANCE."""
    smoothing_beams: int = 1
    """Odd number w of consecutive beams averaged into each range before (3.35)–(3.37)
    (1: the raw scan).  Only returns within ``segment_gap`` of the centre beam's range
    count, so an average never mixes two obstacles.  Why: with Gaussian range noise σ
    the minimum over the hundreds of beams facing an obstacle is biased by −2σ to −3σ
    (an extreme value; measured ≈ −2σ on average at 0.5°), and a single beam clipped
    to 0 puts Π at x itself, where the normal x − Π and the back-region test (3.38)
    are meaningless.  Averaging w beams
    divides σ by √w; the bias of the average on the smooth range profile near θ* is
    of order d·(wΔθ)²/24."""
    noise_std: float = 0.0
    """σ of the sensor's Gaussian range noise, as its data sheet gives it (0: exact
    ranges).  It sets the ``tilt`` of every observation (:func:`normal_tilt`): how far
    the normal x − Π may be from the true one when Π is the argmin of noisy ranges."""
    gap: float = field(init=False, repr=False)
    """The segment gap in use."""
    tie: float = field(init=False, repr=False)
    """The tie tolerance in use."""

    def __post_init__(self) -> None:
        r = _positive("radius", self.radius, allow_zero=True)
        rs = _positive("safety_margin", self.safety_margin)
        g = _positive("gamma", self.gamma)
        gap = (
            2.0 * (r + rs + g)
            if self.segment_gap is None
            else _positive("segment_gap", self.segment_gap)
        )
        tie = (
            DEFAULT_TIE_TOLERANCE
            if self.tie_tolerance is None
            else _positive("tie_tolerance", self.tie_tolerance, allow_zero=True)
        )
        object.__setattr__(self, "gap", gap)
        object.__setattr__(self, "tie", tie)
        _positive("noise_std", self.noise_std, allow_zero=True)
        w = self.smoothing_beams
        if isinstance(w, bool) or not isinstance(w, int) or w < 1 or w % 2 == 0:
            raise ValueError(f"smoothing_beams must be an odd integer ≥ 1, got {w!r}")

    def smoothed(self, scan: LaserScan) -> NDArray[np.float64]:
        """The ranges averaged over ``smoothing_beams`` consecutive beams (circular for a
        360° scan); beams without a return keep their value and take no part."""
        r = scan.ranges
        w = self.smoothing_beams
        if w == 1 or len(r) < w:
            return r
        out: NDArray[np.float64] = _smooth_kernel(
            np.ascontiguousarray(r, dtype=np.float64),
            int(w),
            bool(is_full_circle(scan)),
            float(scan.range_min),
            float(scan.range_max),
            float(self.gap),
        )
        return out

    @property
    def ra(self) -> float:
        """ra = r + rs."""
        return self.radius + self.safety_margin

    def segment(self, scan: LaserScan, x: ArrayLike, heading: float = 0.0) -> ScanSegmentation:
        """The scan's points λ(x, θ) (3.34), its segments (3.39), θ* (3.37) and k."""
        n = len(scan)
        labels = np.empty(n, dtype=np.int64)
        starts = np.empty(n + 1, dtype=np.int64)
        nseg, istar, _ = _segment_kernel(
            scan.ranges,
            scan.angle_increment,
            scan.range_min,
            scan.range_max,
            self.gap,
            is_full_circle(scan),
            labels,
            starts,
        )
        points = scan.points(x, heading)
        points.setflags(write=False)
        labels.setflags(write=False)
        st = starts[:nseg].copy()
        st.setflags(write=False)
        nearest = int(labels[istar]) if istar >= 0 else -1
        return ScanSegmentation(points, labels, int(nseg), int(istar), nearest, st)

    def observe_scan(
        self, scan: LaserScan, x: NDArray[np.float64], heading: float = 0.0
    ) -> Observation:
        """The :class:`Observation` of Algorithm 2 at x from one scan taken there.

        x is the robot's position in the target frame; ``heading`` the world angle of
        the scan's zero bearing.  One compiled call.
        """
        inc = scan.angle_increment
        d, k, px, py, ncl, seg_d = self._observe(
            self.smoothed(scan),
            scan.angle_min,
            inc,
            scan.range_min,
            scan.range_max,
            float(x[0]),
            float(x[1]),
            float(heading),
            self.gap,
            len(scan.ranges) * inc >= _TWO_PI - 0.5 * inc,
            self.tie,
        )
        tilt = normal_tilt(self.noise_std, self.smoothing_beams, d) if self.noise_std else 0.0
        return Observation(d, k, px, py, ncl, seg_d, tilt)


# -- a perception that scans the true world --------------------------------------------------


class RangeSensor2D(Protocol):
    """What :class:`SimulatedScanPerception` needs of a sensor model (e.g. ``Lidar2D``)."""

    def scan(
        self,
        scene: Scene2D,
        x: NDArray[np.float64],
        /,
        heading: float = 0.0,
        rng: np.random.Generator | None = None,
    ) -> LaserScan:
        """One scan of ``scene`` from x with the given heading."""
        ...


class SimulatedScanPerception:
    """A :class:`~hybridnav.perception.Perception` that scans the *true* world at x.

    ``observe(x)`` asks the sensor for a scan of ``world`` at x (noise and dropouts
    drawn from ``rng``) and answers from that scan alone with
    :meth:`ScanPerception.observe_scan`: the controller never sees the map.  What the
    last call saw is kept for figures and tests: :attr:`last_scan` and, computed on
    demand, :attr:`last_segmentation`.
    """

    def __init__(
        self,
        world: World,
        lidar: RangeSensor2D,
        perception: ScanPerception,
        rng: np.random.Generator,
    ) -> None:
        self.world = world
        self.lidar = lidar
        self.perception = perception
        self.rng = rng
        self._scene = world.scene
        self.last_scan: LaserScan | None = None
        """The scan of the last :meth:`observe` call (None before the first)."""
        self._last_pose: tuple[NDArray[np.float64], float] | None = None
        self._last_seg: ScanSegmentation | None = None

    def observe(self, x: NDArray[np.float64], heading: float = 0.0) -> Observation:
        """Scan the world at x (target frame) with the given heading, then Algorithm 2."""
        scan = self.lidar.scan(self._scene, x, heading=heading, rng=self.rng)
        self.last_scan = scan
        self._last_pose = (np.array(x, dtype=np.float64), float(heading))
        self._last_seg = None
        return self.perception.observe_scan(scan, x, heading)

    @property
    def last_segmentation(self) -> ScanSegmentation | None:
        """The segmentation of :attr:`last_scan` (None before the first observe)."""
        if self.last_scan is None or self._last_pose is None:
            return None
        if self._last_seg is None:
            x, heading = self._last_pose
            self._last_seg = self.perception.segment(self.last_scan, x, heading)
        return self._last_seg
