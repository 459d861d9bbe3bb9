"""ScanPerception3D: the chapter-5 controller's questions answered from one 3D point cloud.

This is the sensor-based implementation procedure of the thesis's §5.6 (Algorithm 5).
The robot at x (target frame: the target is the origin) holds one scan of a 3D range
sensor (:class:`~hybridnav.sensors.lidar3d.PointCloud`): beam i along the unit vector u_i
returns the range r_i to the first point of ∂O_W ∪ ∂W, and its detected point is
λ_i = x + r_i u_i.  The returns are the sampled set ∂O of (5.30), read as SPEC §3 asks:
the boundary points within Rs that are *visible* from x (as printed, (5.30) is empty:
every segment ending on ∂O_W enters int D_ra(O_W)).  From the cloud:

- d(x, ∂O) = min_i r_i (Algorithm 5, steps 5 and 16), attained at beam i*;
- Π = λ_{i*}, the closest detected point;
- ∂O_c = ∂O_i ∩ ∂O (5.31), the detected points of the closest obstacle, found by
  clustering the cloud (see :class:`ScanPerception3D`) and taking i*'s cluster;
- the landing test ∂O_c ∩ int D_ra(Ls(x, 0)) ≠ ∅ (steps 7 and 18), in the form the
  controller consumes: ``seg_d`` compared with ra, where ``seg_d`` is a lower bound of
  d(Ls(x, 0), O_k) from the cloud: min over q ∈ ∂O_c of d(q, Ls(x, 0)) − e(q), e the
  cloud's spacing and noise at q (the landing bound, :class:`ScanPerception3D`).  The
  controller reads it unchanged for landing (J_0, (5.12)) and exit (ER^h, (5.16)), so
  both err on the side of avoidance.

All the per-beam work (the minimum, the clustering, the segment distances and the tie
count) runs in one compiled numba kernel per call.  The cloud must lie on the beam grid
of :class:`~hybridnav.sensors.lidar3d.Lidar3D` (beam i = i_el · n_az + i_az, elevation
rings of a full azimuth turn); the grid's n_az is read off the directions once and
cached.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numba import njit, types
from numpy.typing import ArrayLike, NDArray

from hybridnav._numba import LazyEntry
from hybridnav.compile_notice import install as install_compile_notice
from hybridnav.perception.base import Observation3D
from hybridnav.sensors.lidar3d import PointCloud

install_compile_notice()

if TYPE_CHECKING:
    from hybridnav.geometry.scene3d import Scene3D
    from hybridnav.world import World

__all__ = [
    "DEFAULT_AZIMUTH_RESOLUTION_DEG",
    "DEFAULT_ELEVATION_RESOLUTION_DEG",
    "DEFAULT_FEATURE_ANGLE_DEG",
    "DEFAULT_NOISE_SIGMAS",
    "DEFAULT_TIE_TOLERANCE_3D",
    "MAX_CLOSEST_COUNT",
    "MAX_DROPPED_RUN",
    "RangeSensor3D",
    "ScanPerception3D",
    "SimulatedScanPerception3D",
    "exit_margin_check",
    "grid_shape",
    "grid_spacing",
    "landing_bound",
]

DEFAULT_AZIMUTH_RESOLUTION_DEG = 2.0
"""Azimuth beam spacing of a scenario's 3D lidar when ``resolution_deg`` is not given."""

DEFAULT_ELEVATION_RESOLUTION_DEG = 2.0
"""Elevation ring spacing of a scenario's 3D lidar when ``elevation_resolution_deg`` is
not given."""

DEFAULT_TIE_TOLERANCE_3D = 5e-3
"""Ranges within this of the minimum count as minimisers for ``n_closest`` (metres).

Two exactly equidistant minimisers are measured with different discretisation errors,
so the tolerance must exceed that error to report both.  Every direction lies within
δ = ½·√(Δaz² + Δel²) of a beam (the half-diagonal of a grid cell), so on a face of
curvature radius ρ_c at distance d the beam nearest to Π reads about d(d + ρ_c)δ²/(2ρ_c)
too long (a flat face: dδ²/2): 0.3 mm at d = 1 m for a 2° × 2° grid, 1.2 mm for 4° × 4°,
and a few mm on tight curvature.  5 mm is above that and far below the spacing
r̄ > 2(ra + γ) of two obstacles.  The chapter-5 controller never reads ``n_closest``
(every obstacle is convex, so Π is unique); it is reported for figures and tests.
"""

DEFAULT_FEATURE_ANGLE_DEG = 45.0
"""θ_min: the sharpest edge (dihedral angle) or vertex the landing bound assumes (degrees).

A box's edges are 90°; the hulls of the campaign worlds' polytopes were measured to need
no more than 1/sin 53° (see :class:`ScanPerception3D`, "Landing bound")."""

DEFAULT_NOISE_SIGMAS = 3.0
"""k of the landing bound's noise term kσ: a range reads more than kσ too long with
probability 0.13 % (one-sided Gaussian tail)."""

MAX_DROPPED_RUN = 8
"""The landing bound widens a beam's cell by the dropped beams next to it, counted up
to this many in each grid direction."""

MAX_CLOSEST_COUNT = 16
"""``n_closest`` counts at most this many groups of minimisers (a robot at the centre of
a ball-shaped workspace has a sphere of them)."""


_GRID_ATOL = 1e-9
"""Two beams whose direction z-components differ by more than this are on two rings."""


# -- the compiled kernel -------------------------------------------------------------------


@njit(cache=True, inline="always")
def _find(parent: NDArray[np.int64], i: int) -> int:
    """Root of i in the union-find forest, with path halving."""
    while parent[i] != i:
        g = parent[parent[i]]
        parent[i] = g
        i = g
    return i


@njit(cache=True, inline="always")
def _union(parent: NDArray[np.int64], a: int, b: int) -> None:
    """Join the trees of a and b; the smaller beam index stays the root."""
    ra = _find(parent, a)
    rb = _find(parent, b)
    if ra < rb:
        parent[rb] = ra
    elif rb < ra:
        parent[ra] = rb


@njit(cache=True, inline="always")
def _chord2(ranges: NDArray[np.float64], dirs: NDArray[np.float64], i: int, j: int) -> float:
    """|λ_i − λ_j|² = |r_i u_i − r_j u_j|² (the robot's position cancels)."""
    ri = ranges[i]
    rj = ranges[j]
    dx = ri * dirs[i, 0] - rj * dirs[j, 0]
    dy = ri * dirs[i, 1] - rj * dirs[j, 1]
    dz = ri * dirs[i, 2] - rj * dirs[j, 2]
    return dx * dx + dy * dy + dz * dz


@njit(cache=True, inline="always")
def _cluster_core(
    ranges: NDArray[np.float64],
    dirs: NDArray[np.float64],
    n_az: int,
    rmax: float,
    gap: float,
    parent: NDArray[np.int64],
    vidx: NDArray[np.int64],
) -> tuple[int, float, int]:
    """Union-find over the returns (0 ≤ r ≤ rmax), listed in beam order in ``vidx``.

    The grid has rings of ``n_az`` beams.  Returns (i*, d, n_returns): the first beam
    attaining the minimum range, that range (−1, inf without returns) and the number of
    returns.  ``parent`` is the forest, defined at the returns only.  A root is its
    cluster's smallest beam index and parent[i] ≤ i always (unions hang the larger root
    under the smaller, path halving only shortens), so one pass in beam order,
    parent[i] ← parent[parent[i]], flattens the forest: every parent is then the root.
    """
    n = ranges.shape[0]
    n_el = n // n_az
    dmin = math.inf
    istar = -1
    nv = 0
    for i in range(n):
        r = ranges[i]
        if r >= 0.0 and r <= rmax:
            parent[i] = i
            vidx[nv] = i
            nv += 1
            if r < dmin:
                dmin = r
                istar = i
    # join every return with its next neighbours on the grid: forward along its ring
    # (cyclically: the azimuth turn is full) and up its column, the next beam that is
    # not dropped (NaN or a negative range: skipped) is joined when it is a return too
    # and its point lies within the gap; a beam without a return (+inf) ends the walk
    # unjoined.  The two diagonal neighbours on the next ring are joined the same way
    # (without walking past dropped beams), so a sliver of an obstacle one beam wide
    # along a diagonal stays whole.  Forward steps from every return cover every
    # neighbouring pair once.
    # (Written out here, not called: that costs ~3x.)
    gap2 = gap * gap
    for m in range(nv):
        i = vidx[m]
        e = i // n_az
        a = i - e * n_az
        base = e * n_az
        for s in range(1, n_az):
            b = a + s
            if b >= n_az:
                b -= n_az
            j = base + b
            rj = ranges[j]
            if not rj >= 0.0:
                continue
            if rj <= rmax and _chord2(ranges, dirs, i, j) <= gap2:
                _union(parent, i, j)
            break
        for e2 in range(e + 1, n_el):
            j = e2 * n_az + a
            rj = ranges[j]
            if not rj >= 0.0:
                continue
            if rj <= rmax and _chord2(ranges, dirs, i, j) <= gap2:
                _union(parent, i, j)
            break
        if e + 1 < n_el:  # the two diagonal neighbours on the next ring (not walked)
            up = base + n_az
            for b in (a + 1 if a + 1 < n_az else 0, a - 1 if a > 0 else n_az - 1):
                j = up + b
                rj = ranges[j]
                if rj >= 0.0 and rj <= rmax and _chord2(ranges, dirs, i, j) <= gap2:
                    _union(parent, i, j)
    return istar, dmin, nv


@njit(cache=True)
def _labels_kernel(
    ranges: NDArray[np.float64],
    dirs: NDArray[np.float64],
    n_az: int,
    rmax: float,
    gap: float,
    labels: NDArray[np.int64],
) -> tuple[int, int]:
    """Compact cluster labels into ``labels`` (clusters numbered in the order of their
    first beam, −1 for beams without a return); returns (number of clusters, label of
    i*'s cluster or −1)."""
    n = ranges.shape[0]
    parent = np.empty(n, dtype=np.int64)
    vidx = np.empty(n, dtype=np.int64)
    istar, _, nv = _cluster_core(ranges, dirs, n_az, rmax, gap, parent, vidx)
    labels[:] = -1
    nlab = 0
    for m in range(nv):  # in beam order: flatten (see _cluster_core), then label
        i = vidx[m]
        rt = parent[parent[i]]
        parent[i] = rt
        if rt == i:
            labels[i] = nlab
            nlab += 1
        else:
            labels[i] = labels[rt]  # the root is the cluster's first beam: labelled
    return nlab, (labels[istar] if istar >= 0 else -1)


@njit(cache=True, inline="always")
def _dropped_run(ranges: NDArray[np.float64], n_az: int, i: int, max_run: int) -> int:
    """The longest run of dropped beams (NaN or negative) next to beam i on the grid.

    Walks from i along the 8 grid directions (ring, column, diagonals; cyclic in
    azimuth, ending at the first and last ring) at most ``max_run`` beams each.
    """
    n_el = ranges.shape[0] // n_az
    e = i // n_az
    a = i - e * n_az
    worst = 0
    for de in (-1, 0, 1):
        for da in (-1, 0, 1):
            if de == 0 and da == 0:
                continue
            run = 0
            for s in range(1, max_run + 1):
                e2 = e + s * de
                if e2 < 0 or e2 >= n_el:
                    break
                a2 = (a + s * da) % n_az
                if ranges[e2 * n_az + a2] >= 0.0:  # a return or +inf: not dropped
                    break
                run += 1
            if run > worst:
                worst = run
    return worst


@njit(cache=True)
def _observe_kernel(
    ranges: NDArray[np.float64],
    dirs: NDArray[np.float64],
    n_az: int,
    rmax: float,
    x1: float,
    x2: float,
    x3: float,
    gap: float,
    tie: float,
    d_az: float,
    d_el: float,
    edge: float,
    noise: float,
    max_run: int,
) -> tuple[float, int, float, float, float, int, float, float]:
    """(d, k, px, py, pz, n_closest, seg_d, seg_raw) from one cloud: Algorithm 5's
    quantities, ``seg_d`` the lower bound of :meth:`ScanPerception3D.observe_cloud`
    (``edge`` = 1/sin θ_min, ``noise`` = kσ; ``edge`` < 0 switches the bound off:
    seg_d = seg_raw)."""
    n = ranges.shape[0]
    parent = np.empty(n, dtype=np.int64)
    vidx = np.empty(n, dtype=np.int64)
    istar, d, nv = _cluster_core(ranges, dirs, n_az, rmax, gap, parent, vidx)
    if istar < 0:
        return (math.inf, -1, math.nan, math.nan, math.nan, 0, math.inf, math.inf)
    px = x1 + d * dirs[istar, 0]
    py = x2 + d * dirs[istar, 1]
    pz = x3 + d * dirs[istar, 2]
    root = _find(parent, istar)

    # k = the compact label of i*'s cluster (clusters numbered by their first beam);
    # seg_d = min over ∂O_c (5.31) of d(λ_i, Ls(x, 0)): with λ = x + r u and the foot
    # (1 − t)x, t = clamp(−r uᵀx/‖x‖², 0, 1), the offset is t x + r u
    thr = d + tie
    nm = 0  # the minimisers are collected at the front of vidx (nm ≤ m at step m)
    xx = x1 * x1 + x2 * x2 + x3 * x3
    ixx = 1.0 / xx if xx > 0.0 else 0.0
    ix = math.sqrt(ixx)
    k = 0
    best = math.inf
    low = math.inf
    for m in range(nv):  # in beam order, flattening the forest (see _cluster_core)
        i = vidx[m]
        rt = parent[parent[i]]
        parent[i] = rt
        if rt == i and i < root:
            k += 1
        r = ranges[i]
        if r <= thr:
            vidx[nm] = i
            nm += 1
        if rt == root:
            u1 = dirs[i, 0]
            u2 = dirs[i, 1]
            u3 = dirs[i, 2]
            t = 1.0
            if xx > 0.0:
                t = min(max(-r * (u1 * x1 + u2 * x2 + u3 * x3) * ixx, 0.0), 1.0)
            e1 = t * x1 + r * u1
            e2 = t * x2 + r * u2
            e3 = t * x3 + r * u3
            q = e1 * e1 + e2 * e2 + e3 * e3
            best = min(best, q)
            if edge >= 0.0:
                # the cell diagonal at this beam's ring, widened by dropped neighbours,
                # as a chord at range r over sin θ_min, plus kσ (the class docstring);
                # subtracted where the point may stand for one ahead on the path:
                # (λ − x)·v > −e with v = −x/‖x‖
                c_az = d_az * math.sqrt(u1 * u1 + u2 * u2)
                diag = (1 + _dropped_run(ranges, n_az, i, max_run)) * math.sqrt(
                    c_az * c_az + d_el * d_el
                )
                chord = 2.0 * math.sin(0.5 * min(diag, math.pi))
                e = r * chord * edge + noise
                ahead = -r * (u1 * x1 + u2 * x2 + u3 * x3) * ix
                low = min(low, math.sqrt(q) - e if ahead > -e else math.sqrt(q))
    seg_raw = math.sqrt(best)
    seg_d = max(low, 0.0) if edge >= 0.0 else seg_raw

    # n_closest: the minimisers (ranges within tie of d) in groups, leader style: a
    # minimiser farther than the gap from the first point of every group so far starts
    # a group; counting stops at MAX_CLOSEST_COUNT
    gap2 = gap * gap
    leaders = np.empty(MAX_CLOSEST_COUNT, dtype=np.int64)
    ncl = 0
    for m in range(nm):
        i = vidx[m]
        new = True
        for g in range(ncl):
            if _chord2(ranges, dirs, i, leaders[g]) <= gap2:
                new = False
                break
        if new:
            leaders[ncl] = i
            ncl += 1
            if ncl == MAX_CLOSEST_COUNT:
                break
    return (d, k, px, py, pz, ncl, seg_d, seg_raw)


"""The observe kernel without the dispatcher: its arrays are a PointCloud's, always
C-contiguous read-only float64 (PointCloud stores them so)."""


# -- the grid ------------------------------------------------------------------------------


def grid_shape(directions: ArrayLike) -> tuple[int, int]:
    """(n_el, n_az) of a beam grid laid out as :class:`~hybridnav.sensors.lidar3d.Lidar3D`'s.

    Beam i = i_el · n_az + i_az; every ring has one elevation, so n_az is the index of
    the first beam whose z-component differs from beam 0's (all of them for a single
    ring).  Raises ValueError when the directions are not such a grid: n_az must divide
    N, and every ring must hold one elevation, the rings ascending.  (Only adjacency
    matters to the clustering: a join is decided by the distance of the two points, so
    an uneven grid, or a ring that is not a full turn, is still clustered soundly.)
    """
    d = np.asarray(directions, dtype=np.float64)
    if d.ndim != 2 or d.shape[1] != 3 or d.shape[0] == 0:
        raise ValueError(f"directions must be a non-empty (N, 3) array, got {d.shape}")
    n = d.shape[0]
    z = d[:, 2]
    off = np.flatnonzero(np.abs(z - z[0]) > _GRID_ATOL)
    n_az = int(off[0]) if off.size else n
    if n % n_az != 0:
        raise ValueError(
            f"the {n} directions are not an elevation × azimuth grid (first ring has "
            f"{n_az} beams, which does not divide {n})"
        )
    n_el = n // n_az
    rings = z.reshape(n_el, n_az)
    if n_el > 1 and (
        np.any(np.abs(rings - rings[:, :1]) > _GRID_ATOL) or np.any(np.diff(rings[:, 0]) <= 0.0)
    ):
        raise ValueError(
            "the directions are not an elevation × azimuth grid (rings of one elevation, "
            "ascending, n_az beams each)"
        )
    return n_el, n_az


def grid_spacing(directions: ArrayLike) -> tuple[float, float]:
    """(Δaz, Δel) in radians of a :func:`grid_shape` grid: 2π/n_az (a full azimuth turn)
    and the widest gap between consecutive rings (Δaz for a single ring)."""
    d = np.asarray(directions, dtype=np.float64)
    n_el, n_az = grid_shape(d)
    d_az = 2.0 * math.pi / n_az
    if n_el == 1:
        return d_az, d_az
    el = np.arcsin(np.clip(d[::n_az, 2], -1.0, 1.0))
    return d_az, float(np.max(np.diff(el)))


def landing_bound(
    rng: float,
    d_az: float,
    d_el: float,
    noise_std: float,
    *,
    feature_angle_deg: float = DEFAULT_FEATURE_ANGLE_DEG,
    noise_sigmas: float = DEFAULT_NOISE_SIGMAS,
    dropped: int = 0,
) -> float:
    """e(ρ): how much nearer the segment Ls(x, 0) an obstacle can be than a return at
    range ρ says, on a grid of spacings (Δaz, Δel) (radians) with range noise σ.

    e = 2 sin(D/2)·ρ/sin θ_min + kσ, D = (1 + dropped)·√(Δaz² + Δel²) (the cell
    diagonal, widened by ``dropped`` dropped beams in a row); the derivation is in
    :class:`ScanPerception3D`, "Landing bound".  The kernel uses the azimuth spacing of
    the beam's ring, Δaz·cos φ ≤ Δaz, so this is an upper bound of what it subtracts.
    """
    diag = (1 + dropped) * math.hypot(d_az, d_el)
    chord = 2.0 * math.sin(0.5 * min(diag, math.pi))
    return rng * chord / math.sin(math.radians(feature_angle_deg)) + noise_sigmas * noise_std


def _grid_bound(
    azimuth_resolution_deg: float, elevation_resolution_deg: float, noise_std: float, at: float
) -> tuple[float, float, float]:
    """(e(at), Δaz, Δel) for a :class:`~hybridnav.sensors.lidar3d.Lidar3D` grid (its
    rounding: a full turn, rings from −90° to 90°) with the default θ_min and k."""
    n_az = max(1, round(360.0 / azimuth_resolution_deg))
    n_el = round(180.0 / elevation_resolution_deg) + 1
    d_az = 2.0 * math.pi / n_az
    d_el = math.pi / (n_el - 1) if n_el > 1 else d_az
    return landing_bound(at, d_az, d_el, noise_std), d_az, d_el


def _largest_passing(ok: Callable[[float], bool], start: float) -> float | None:
    """The first of start, 0.99·start, 0.99²·start, … (3 significant digits, at most 500
    steps) for which ``ok`` holds; None if none does."""
    v = start
    for _ in range(500):
        c = float(f"{v:.3g}")
        if c > 0.0 and ok(c):
            return c
        v *= 0.99
    return None


def exit_margin_check(
    azimuth_resolution_deg: float,
    elevation_resolution_deg: float,
    noise_std: float,
    ra: float,
    gamma_s: float,
    gamma_a: float,
) -> tuple[str, str] | None:
    """The load-time rule of the landing bound: e(ra + ϱ*) < ϱ*, ϱ* = (γa + γs)/2.

    The robot in avoidance settles on the level ϱ* of P(h, a) and must leave it where the
    path clears the obstacle (ER^h, (5.16); arrival, Theorem 5.1): there the returns
    ahead of x on the path must read at least ra + e, and at the point nearest the target
    they are no nearer than ra + ϱ*.  With e(ra + ϱ*) ≥ ϱ* an exit is not assured (σ
    0.02 m at 4° × 4° and γ 0.2: 1 run in 100 circled until t_max; 0.03 m: 2 in 100).
    Returns (key, reason with the nearest values that pass), or None when it holds.
    θ_min and k are :class:`ScanPerception3D`'s defaults.
    """
    rho = 0.5 * (gamma_a + gamma_s)
    at = ra + rho
    e, d_az, d_el = _grid_bound(azimuth_resolution_deg, elevation_resolution_deg, noise_std, at)
    if e < rho:
        return None
    noise = DEFAULT_NOISE_SIGMAS * noise_std
    fixes = []
    sigma = _largest_passing(
        lambda v: _grid_bound(azimuth_resolution_deg, elevation_resolution_deg, v, at)[0] < rho,
        max(rho - (e - noise), 0.0) / DEFAULT_NOISE_SIGMAS,
    )
    if sigma is not None:
        fixes.append(f"sensing.noise_std at most {sigma:g} m")
    s_theta = math.sin(math.radians(DEFAULT_FEATURE_ANGLE_DEG))
    half = min(1.0, max(rho - noise, 0.0) * s_theta / (2.0 * at))
    res = _largest_passing(
        lambda v: _grid_bound(v, v, noise_std, at)[0] < rho,
        math.degrees(2.0 * math.asin(half)) / math.sqrt(2.0),
    )
    if res is not None:
        fixes.append(
            f"resolution_deg and elevation_resolution_deg at most {res:g}° (with this noise)"
        )
    fixes.append("larger gamma_s and gamma_a (ϱ* grows with them)")
    key = (
        "noise_std"
        if res is None or noise >= e - noise
        else ("elevation_resolution_deg" if d_el > d_az else "resolution_deg")
    )
    return key, (
        f"the landing bound at the avoidance level, e(ra + ϱ*) = {e:.4g} m (the beam cell "
        f"at {at:.4g} m over sin {DEFAULT_FEATURE_ANGLE_DEG:g}°, plus "
        f"{DEFAULT_NOISE_SIGMAS:g}σ = {noise:.4g} m), is not below ϱ* = (γa + γs)/2 = "
        f"{rho:.4g} m: the robot could not be sure to leave obstacle avoidance where the "
        f"path clears the obstacle (ER^h, Theorem 5.1); use {', or '.join(fixes)}"
    )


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


class ScanPerception3D:
    """Algorithm 5: d, Π, ∂O_c and the landing test of the closest obstacle, from a cloud.

    ``radius`` r, ``safety_margin`` rs and ``gamma`` γ are the controller's (ra = r + rs);
    they set the default ``cluster_gap``.  :meth:`observe_cloud` returns an
    :class:`~hybridnav.perception.base.Observation3D` the chapter-5 controller consumes
    unchanged:

    - ``d`` = min r_i over the returns, d(x, ∂O); inf without returns.  The scan sees the
      workspace boundary O_0 like any obstacle, so this is min(d(x, O_W), d(x, O_0)) up
      to sampling (see "d0" below).
    - ``(px, py, pz)`` = λ_{i*} = x + d u_{i*}, i* the first beam attaining the minimum.
    - ``k`` = the label of i*'s cluster (clusters numbered 0, 1, … in the order of their
      first beam), −1 without returns.  **k indexes the scan's clusters, not world
      obstacles**; the controller only compares it with −1.
    - ``seg_d`` = the landing bound (below) of d(Ls(x, 0), O_k): min over ∂O_c, the
      points λ_i of i*'s cluster (5.31), of d(λ_i, Ls(x, 0)) − e_i, clipped at 0; inf
      without returns.  ``seg_d < ra`` is Algorithm 5's ∂O_c ∩ int D_ra(Ls(x, 0)) ≠ ∅
      read conservatively: the scan lands wherever the true path may meet D_ra, and
      exits avoidance (ER^h) only where it cannot.  With ``conservative=False`` it is
      the raw minimum, which is ≥ d(Ls(x, 0), O_k) (∂O_c ⊂ O_k) and so misses landings
      beside an edge or a vertex that lies between beams (cert-ch5-lidar: 9 runs in
      10,000 up to 7.9 mm inside rs; :meth:`segment_distances` gives both).
    - ``n_closest`` = the number of distinct minimisers: the beams within
      ``tie_tolerance`` of d, in groups — a minimiser farther than ``cluster_gap`` from
      the first point of every earlier group starts a new one (at most
      :data:`MAX_CLOSEST_COUNT`); 0 without returns.  Minimisers on two obstacles are
      more than r̄ > gap apart, so they count twice.  Those of one convex obstacle lie
      in the cap B(x, d + τ) ∩ H of its supporting half-space H at Π, within
      √((d + τ)² − d(x, O_k)²) of Π, far below the gap, so they count once — even
      where they are too sparse to be grid neighbours (along an edge of a box the
      near-minimal beams form a band thinner than the beam spacing).  Two closest
      points of O_0 nearer each other than the gap count once.  The chapter-5
      controller does not read it (see :data:`DEFAULT_TIE_TOLERANCE_3D`).
    - ``d0`` = inf, always (below).

    **Clustering (5.31).**  Two returns are neighbours when their beams are adjacent on
    the azimuth × elevation grid — the next beam of the same ring (cyclically) or of the
    same column, skipping dropped beams (NaN: real drivers drop beams, and the returns
    on either side are still compared by the distance of their points), or a diagonal
    neighbour on the next ring; a beam that saw nothing (+inf) is no neighbour.
    Neighbouring returns whose points are at most ``cluster_gap`` apart are joined, and
    the clusters are the connected components (union-find: O(N), one pass, not an
    O(N²) search).  A return of a different obstacle is never joined (below).  The set
    of directions in which one convex obstacle is detected is geodesically convex (the
    cone of the convex set O_i ∩ B_Rs(x), minus occlusion), so its beams form one grid
    patch, which the grid adjacency connects except where the patch is thinner than a
    beam, or where consecutive points are farther apart than the gap: on a grazing view
    (spacing ≈ ρΔ/cos α at range ρ, incidence α), across long runs of dropouts, or
    where another obstacle's silhouette cuts the patch.  Near Π the incidence is normal,
    so i*'s cluster always keeps Π's neighbourhood (in the tests, every return of O_k
    nearer than 1.2·d); a piece of O_k cut off from it (seen: single grazing beams at
    the silhouette) is missing from ∂O_c and can only make ``seg_d`` too large.

    **Default gap 2(ra + γ).**  r̄s ≤ r̄/2 − r (5.2) and γ < r̄s − rs (§5.3) give
    ra + γ = r + rs + γ < r̄/2, i.e. 2(ra + γ) < r̄ ≤ d(O_i, O_j) for every pair
    i ≠ j ∈ {0, …, b}, O_0 included (Assumption 5.1, (5.1)).  Two detected points on
    different obstacles are therefore more than the gap apart and never joined.  It is
    the largest gap the controller's own parameters guarantee, so it splits one obstacle
    as rarely as possible.

    **Landing bound.**  Let q* be the point of O_k nearest the segment Ls(x, 0), at range ρ
    in direction w, visible from x and within Rs.  The beam grid has spacings Δaz·cos φ (on
    the ring of elevation φ) and Δel, so every direction lies in a grid cell whose diagonal
    is D = √((Δaz cos φ)² + Δel²), and any line through w leaves a corner of that cell on
    each side.  Near q* the obstacle's silhouette (or the face of an edge that faces x) is
    such a side, so a beam of O_k's patch lies within the angle D of w: its ray passes
    within the chord 2ρ sin(D/2) of q*.  Where it meets O_k it lands on a face through q*
    (or beside it) inclined at most 90° − θ to that offset, θ the dihedral angle of the edge
    at q* (for a vertex, of its sharpest edge), so the return λ lies within 2ρ sin(D/2)/sin
    θ of q*, and d(λ, Ls) exceeds d(q*, Ls) by no more (1-Lipschitz).  The bound takes θ ≥
    θ_min = ``feature_angle_deg`` (default 45°: a box needs 90°).  A dropped beam (NaN)
    widens the cell: a run of m dropped beams next to beam i multiplies its D by 1 + m
    (counted up to :data:`MAX_DROPPED_RUN` along each grid direction).  A range reads long
    by more than kσ with probability 0.13 % for k = 3 (one-sided Gaussian); σ is the cloud's
    stated ``noise_std`` (or the ``noise_std`` given here).  So, per return, e_i = r_i·2
    sin(D_i/2)/sin θ_min + kσ, and ``seg_d`` = max(0, min_i (d(λ_i, Ls) − e_i)) ≤ d(Ls(x,
    0), O_k) under those assumptions.  The subtraction is needed only where the path may
    come nearer the obstacle than x is, i.e. for a q* ahead, (q* − x)·v > 0 with v = −x/‖x‖;
    a return standing for such a q* lies within e_i of it, so only returns with (λ_i − x)·v
    > −e_i have e_i subtracted — the others enter with their raw d(λ_i, Ls) = r_i.  This
    spares the workspace boundary O_0 mostly: the path from x ∈ W_ra into a convex W
    recedes from O_0 (below), whose nearest returns lie behind x; only where the path runs
    nearly along the wall, within about e of D_ra(O_0), can its returns ahead make the scan
    land (the avoidance that follows leaves at the point nearest the target).  The return's
    range r_i stands for ρ; r_i ≥ ρ(1 − c) with c = 2 sin(D/2)/sin θ_min (0.14 at 4° × 4°),
    which the choice of θ_min absorbs: measured in these units (noise-free, the campaign
    worlds' boxes and polytopes — hulls of 4–12 random points —, 7,000 band points with q*
    within Rs), the excess d(λ, Ls) − d(Ls, O_k) of the best return was at most 1.25·r_i·D
    for a polytope's sharp vertex and 0.66·r_i·D for a box, against 1.41·r_i·D subtracted.
    Not covered: a q* hidden from x or beyond Rs (as before), a sharper edge than θ_min (a
    needle's tip can slip between beams whatever the bound), and range errors beyond kσ on
    every beam near q* at once.

    **The price: avoidance is entered more often and left later.**  The robot lands
    wherever a return ahead is within ra + e of the path, and leaves only where none
    is.  At the point c* of Theorem 5.1's argument (on the level ϱ* = (γa + γs)/2 of
    P(h, a), nearest the target) the path leaves the obstacle along its normal, so the
    returns near Π lie behind x and keep their raw value; a sufficient condition for
    the exit there is e(ra + ϱ*) < ϱ*, which holds with the defaults at 4° × 4°,
    σ 0.01 m and γ = 0.2 m: e(0.275 m) = 0.068 m < ϱ* = 0.075 m
    (:func:`landing_bound`).  The campaign cert-ch5-lidar-200 went from 4.1 to 7.2
    jumps per run on average, every run arriving.

    **d0 = inf (the workspace boundary).**  A scan cannot tell O_0's points from an
    obstacle's; they form clusters like any other, and i*'s cluster may be O_0's.  This is
    sound for a convex W: along Ls(x, 0) the distance to O_0 (the complement of a convex
    set) is concave, hence at least min(d(x, O_0), d(0, O_0)) ≥ ra for x ∈ W_ra, so O_0's
    points never make the raw minimum < ra: its band lands nowhere (R_l^0 = ∅) and lies in
    F_0 and R_e, as with the map (the landing bound's exception is above). The one change is
    J_1 (5.15): with d0 = inf its term N_γ(D_ra(O_0)) is never decided through d0; a state
    in m = 1 inside O_0's band jumps only through the other two terms (leaving the γ-band of
    the nearest cluster, or ER^h), otherwise it flows.  Such a state is unreachable:
    avoidance starts in the band of an obstacle O_i, i ≥ 1 (O_0's band lands nowhere), and
    stays in it (Lemma D.1), which is disjoint from O_0's band (Remark 5.3), and a state
    initialised in m = 1 jumps at once (J_s, (5.18)).

    **Frames.**  λ_i = x + r_i u_i: the cloud's ranges and directions are taken as seen
    from x in the target frame (the world frame translated to the target); the cloud's
    ``origin`` is not used.
    """

    _observe = LazyEntry(
        _observe_kernel,
        types.Tuple((_F, _I, _F, _F, _F, _I, _F, _F))(
        _RO1, _RO2, _I, _F, _F, _F, _F, _F, _F, _F, _F, _F, _F, _I
    ),
    )
    """The observation kernel, compiled at its first use (hybridnav._numba.LazyEntry)."""

    __slots__ = (
        "_cache",
        "conservative",
        "edge",
        "feature_angle_deg",
        "gamma",
        "gap",
        "noise_sigmas",
        "noise_std",
        "radius",
        "safety_margin",
        "tie",
    )

    def __init__(
        self,
        radius: float,
        safety_margin: float,
        gamma: float,
        *,
        cluster_gap: float | None = None,
        tie_tolerance: float | None = None,
        conservative: bool = True,
        feature_angle_deg: float = DEFAULT_FEATURE_ANGLE_DEG,
        noise_sigmas: float = DEFAULT_NOISE_SIGMAS,
        noise_std: float | None = None,
    ) -> None:
        self.radius = _positive("radius", radius, allow_zero=True)
        self.safety_margin = _positive("safety_margin", safety_margin)
        self.gamma = _positive("gamma", gamma)
        self.gap = (
            2.0 * (self.radius + self.safety_margin + self.gamma)
            if cluster_gap is None
            else _positive("cluster_gap", cluster_gap)
        )
        """Largest distance between neighbouring points of one cluster."""
        self.tie = (
            DEFAULT_TIE_TOLERANCE_3D
            if tie_tolerance is None
            else _positive("tie_tolerance", tie_tolerance, allow_zero=True)
        )
        """The tie tolerance of ``n_closest``."""
        self.conservative = bool(conservative)
        """Report ``seg_d`` as the landing bound's lower bound (True) or the raw minimum."""
        theta = float(feature_angle_deg)
        if not (math.isfinite(theta) and 0.0 < theta <= 90.0):
            raise ValueError(f"feature_angle_deg must lie in (0, 90], got {feature_angle_deg!r}")
        self.feature_angle_deg = theta
        """θ_min of the landing bound (degrees)."""
        self.edge = 1.0 / math.sin(math.radians(theta))
        """1/sin θ_min."""
        self.noise_sigmas = _positive("noise_sigmas", noise_sigmas, allow_zero=True)
        """k of the bound's noise term kσ."""
        self.noise_std = (
            None if noise_std is None else _positive("noise_std", noise_std, allow_zero=True)
        )
        """σ of the bound; None: each cloud's stated ``noise_std``."""
        self._cache: tuple[NDArray[np.float64], int, float, float] | None = None

    @property
    def ra(self) -> float:
        """ra = r + rs."""
        return self.radius + self.safety_margin

    def __repr__(self) -> str:
        return (
            f"ScanPerception3D(radius={self.radius!r}, safety_margin={self.safety_margin!r}, "
            f"gamma={self.gamma!r}, cluster_gap={self.gap!r}, tie_tolerance={self.tie!r}, "
            f"conservative={self.conservative!r}, feature_angle_deg={self.feature_angle_deg!r}, "
            f"noise_sigmas={self.noise_sigmas!r}, noise_std={self.noise_std!r})"
        )

    def _grid(self, cloud: PointCloud) -> tuple[int, float, float]:
        """(n_az, Δaz, Δel) of the cloud's grid (:func:`grid_shape`, :func:`grid_spacing`),
        cached for the last directions array seen: a sensor hands out the same read-only
        array with every scan, and the cache holds a reference to it, so ``is``
        identifies it."""
        dirs = cloud.directions
        c = self._cache
        if c is not None and c[0] is dirs:
            return c[1], c[2], c[3]
        n_az = grid_shape(dirs)[1]
        d_az, d_el = grid_spacing(dirs)
        self._cache = (dirs, n_az, d_az, d_el)
        return n_az, d_az, d_el

    def _n_azimuth(self, cloud: PointCloud) -> int:
        return self._grid(cloud)[0]

    def _kernel(
        self, cloud: PointCloud, x: ArrayLike
    ) -> tuple[float, int, float, float, float, int, float, float]:
        xv = np.asarray(x, dtype=np.float64)
        n_az, d_az, d_el = self._grid(cloud)
        sigma = cloud.noise_std if self.noise_std is None else self.noise_std
        return self._observe(
            cloud.ranges,
            cloud.directions,
            n_az,
            cloud.range_max,
            float(xv[0]),
            float(xv[1]),
            float(xv[2]),
            self.gap,
            self.tie,
            d_az,
            d_el,
            self.edge if self.conservative else -1.0,
            self.noise_sigmas * sigma,
            MAX_DROPPED_RUN,
        )

    def observe_cloud(self, cloud: PointCloud, x: ArrayLike) -> Observation3D:
        """The :class:`Observation3D` of Algorithm 5 at x from one cloud taken there.

        One compiled call (see the class docstring for what each field means; ``seg_d``
        is the landing bound's lower bound unless ``conservative=False``).
        """
        d, k, px, py, pz, ncl, seg_d, _raw = self._kernel(cloud, x)
        return Observation3D(d, k, px, py, pz, ncl, seg_d, math.inf)

    def segment_distances(self, cloud: PointCloud, x: ArrayLike) -> tuple[float, float]:
        """(bound, raw): the landing bound's lower bound of d(Ls(x, 0), O_k) and the raw
        min over ∂O_c (5.31) of d(λ, Ls(x, 0)) (equal with ``conservative=False``)."""
        out = self._kernel(cloud, x)
        return out[6], out[7]

    def clusters(
        self, cloud: PointCloud, x: ArrayLike | None = None
    ) -> tuple[NDArray[np.int64], int]:
        """(labels, nearest): the cluster of every beam (−1 without a return) and the
        label of the closest return's cluster (−1 without returns), as
        :meth:`observe_cloud` numbers them.  ``x`` is accepted for symmetry; the
        clustering does not depend on it (points differ by r_i u_i − r_j u_j)."""
        labels = np.empty(len(cloud), dtype=np.int64)
        _nlab, nearest = _labels_kernel(
            cloud.ranges,
            cloud.directions,
            self._n_azimuth(cloud),
            cloud.range_max,
            self.gap,
            labels,
        )
        labels.setflags(write=False)
        return labels, int(nearest)

    def closest_obstacle_points(self, cloud: PointCloud, x: ArrayLike) -> NDArray[np.float64]:
        """∂O_c (5.31): the detected points λ_i = x + r_i u_i of the closest cluster, (M, 3)."""
        labels, nearest = self.clusters(cloud, x)
        xv = np.asarray(x, dtype=np.float64).reshape(3)
        sel = labels == nearest if nearest >= 0 else np.zeros(len(cloud), dtype=bool)
        return xv[None, :] + cloud.ranges[sel, None] * cloud.directions[sel]


# -- a perception that scans the true world --------------------------------------------------


class RangeSensor3D(Protocol):
    """What :class:`SimulatedScanPerception3D` needs of a sensor model (``Lidar3D``)."""

    def scan(
        self, scene: Scene3D, x: ArrayLike, rng: np.random.Generator | None = None
    ) -> PointCloud:
        """One cloud of ``scene`` from x."""
        ...


class SimulatedScanPerception3D:
    """A :class:`~hybridnav.perception.base.Perception` that scans the *true* 3D world at x.

    ``observe(x)`` asks the sensor for a cloud of ``world`` at x (noise and dropouts
    drawn from ``rng``) and answers from that cloud alone with
    :meth:`ScanPerception3D.observe_cloud`: the controller never sees the map.  The last
    cloud is kept in :attr:`last_cloud` (and its position in :attr:`last_position`) for
    figures and tests.
    """

    def __init__(
        self,
        world: World,
        lidar: RangeSensor3D,
        perception: ScanPerception3D,
        rng: np.random.Generator,
    ) -> None:
        if world.dimension != 3:
            raise ValueError(f"SimulatedScanPerception3D needs a 3D world, got {world.dimension}D")
        self.world = world
        self.lidar = lidar
        self.perception = perception
        self.rng = rng
        self._scene = world.scene
        self.last_cloud: PointCloud | None = None
        """The cloud of the last :meth:`observe` call (None before the first)."""
        self.last_position: NDArray[np.float64] | None = None
        """Where :attr:`last_cloud` was taken."""

    def observe(self, x: NDArray[np.float64]) -> Observation3D:
        """Scan the world at x (target frame), then Algorithm 5's questions on the cloud."""
        cloud = self.lidar.scan(self._scene, x, self.rng)
        self.last_cloud = cloud
        self.last_position = np.array(x, dtype=np.float64)
        return self.perception.observe_cloud(cloud, x)
