"""Numba kernels of the range-bearing sensor: exact 2D ray casting by angular raster.

The thesis models the sensor by the polar curve (3.33)

    rg(x, θ) = min(Rs, min{‖x − y‖ : y ∈ ∂O_W, atan2(y − x) = θ}),

the distance along the ray of bearing θ to the first point of the boundary of the unsafe
region (every obstacle and, with a bounded workspace W, the boundary ∂W of
O_0 = closure(R² ∖ W)), and the detected point λ(x, θ) = x + rg(x, θ)(cos θ, sin θ)
(3.34).  The kernels here evaluate the inner minimum for a whole scan at once — beam i
has the world bearing ``angle_min + i·inc`` — and write ``+inf`` where nothing lies
within ``max_range`` (= Rs), as ``sensor_msgs/LaserScan`` does (REP 117).

Method: an *angular raster*.  Instead of intersecting every beam with every shape, each
shape visits only the beams inside the angular interval it subtends from p and keeps, per
beam, the smallest exact hit distance:

* polygons (obstacles, convex or not, and the workspace polygon): seen from outside,
  the first hit of a ray on a counter-clockwise polygon lies on an edge that turns
  clockwise around p (p on its outer side), a *front* edge; seen from inside the
  workspace, on a counter-clockwise one.  Each maximal run of consecutive front edges
  is walked with a *beam cursor*: the index of the first beam at or after the current
  vertex in angular order, with that beam's direction, moved one beam at a time by a
  fixed rotation (beam 0 always gets its exact direction).  Whether a beam lies before
  or after a vertex is decided once, by the sign of one cross product, so two edges
  sharing a vertex split the beams between them with no gap and no atan2 per vertex;
  only the start of a run needs an angle.  The hit is the exact line intersection
  t = (V × W) / (d × (W − V)) for the edge V→W (coordinates relative to p);
* disks and ellipses visit the beams between their two tangent directions from p
  (computed in the ellipse's normalised frame, where it is the unit disk; the ray
  parameter is affine-invariant) and solve the quadratic exactly, the root taken in the
  cancellation-free form t = c / (B + √(B² − A c)).  A ray tangent within a relative
  1e-12 counts as a hit at the tangent point;
* shapes are cast near ones first (two rounds by the lower bound |p − c| − ρ of their
  bounding circle) and skipped when that bound exceeds ``max_range`` or every beam of
  the circle's cone already has a range no greater than it (occlusion);
* angles that only choose which beams to look at come from a polynomial atan2
  (error < 1e-7 rad); the ranges so found are widened by a beam on each side and every
  beam in them is decided exactly.

The beams are ordered from a *cut* direction placed in the middle of the gap after the
last beam (between beam n−1 and beam 0 for a full circle), so the ±π seam of the bearing
is never special.  A grid that wraps onto itself (n·inc > 2π) is cast in chunks that do
not; very coarse or extremely fine grids (inc > π/16, inc < 1e-6 or n < 4) use a
direct per-beam cast.

A ray starting inside (or on the boundary of) an obstacle, or outside W, has range 0 —
every beam is 0.  Scene layout and records: see :mod:`._kernels2d`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridnav.compile_notice import install as install_compile_notice
from hybridnav.geometry._kernels2d import (
    CONTAIN_RTOL,
    KIND_DISK,
    KIND_ELLIPSE,
    _rec_contains,
    _ws_distance,
)

install_compile_notice()

TWO_PI = 2.0 * math.pi
GRAZE_RTOL = 1e-12
"""Relative tolerance under which a ray tangent to a disk or an ellipse still hits it."""
MAX_RASTER_INC = math.pi / 16.0
"""Beam spacing above which the direct per-beam cast is used instead of the raster."""
MIN_RASTER_INC = 1e-6
"""Beam spacing below which the direct cast is used (the fast angles' error would be
comparable to the spacing)."""
MIN_RASTER_BEAMS = 4
FAST_ATAN_ERR = 1e-7
"""Bound on the error (radians) of :func:`_atan2_fast`, used only to pick which beams to
look at: every beam so picked is then decided exactly, and the ranges widen by
:func:`_margin` beams to cover it."""

# atan(a) ≈ a·P(a²) on [0, 1] (max error 3.8e-8), coefficients fitted for this module
_ATAN_C = (
    0.9999993356753109,
    -0.33329861129147464,
    0.1994656947252635,
    -0.13908648603839197,
    0.0964224630341333,
    -0.055913000055359326,
    0.0218634277694781,
    -0.004054697920323424,
)



# ----------------------------------------------------------------------------------
# the beam grid
# ----------------------------------------------------------------------------------
# A grid is passed as the tuple
#   g = (amin, inc, ci, si, ux, uy, d0x, d0y, dnx, dny, cut, a0)
# amin, inc: bearing of beam 0 and the spacing; (ci, si) = (cos inc, sin inc);
# u = (ux, uy) the cut direction; d0 the direction of beam 0; dn the direction of the
# (virtual) beam n; cut its angle; a0 = pos(beam 0) = half the gap after the last beam,
# where pos(θ) = (θ − cut) mod 2π orders the directions, beam i at pos a0 + i·inc.


@njit(cache=True)
def _grid(amin: float, inc: float, n: int) -> tuple[float, ...]:
    gap = TWO_PI - (n - 1) * inc
    a0 = 0.5 * gap
    cut = amin - a0
    an = amin + n * inc
    return (
        amin,
        inc,
        math.cos(inc),
        math.sin(inc),
        math.cos(cut),
        math.sin(cut),
        math.cos(amin),
        math.sin(amin),
        math.cos(an),
        math.sin(an),
        cut,
        a0,
    )


@njit(cache=True, inline="always")
def _atan2_fast(y: float, x: float) -> float:
    """atan2(y, x) within FAST_ATAN_ERR (a polynomial on one octant, no libm call)."""
    ax = abs(x)
    ay = abs(y)
    mx = max(ax, ay)
    if mx == 0.0:
        return 0.0
    a = min(ax, ay) / mx
    z = a * a
    c = _ATAN_C
    r = a * (
        c[0]
        + z * (c[1] + z * (c[2] + z * (c[3] + z * (c[4] + z * (c[5] + z * (c[6] + z * c[7]))))))
    )
    if ay > ax:
        r = 0.5 * math.pi - r
    if x < 0.0:
        r = math.pi - r
    return -r if y < 0.0 else r


@njit(cache=True, inline="always")
def _wrap(x: float) -> float:
    """x reduced to [0, 2π)."""
    r = x - TWO_PI * math.floor(x / TWO_PI)
    return r - TWO_PI if r >= TWO_PI else r


@njit(cache=True, inline="always")
def _margin(inc: float) -> int:
    """Beams by which an angular range found with _atan2_fast is widened on each side."""
    return 1 + int(3.0 * FAST_ATAN_ERR / inc)


@njit(cache=True, inline="always")
def _fwd(dx: float, dy: float, ci: float, si: float) -> tuple[float, float]:
    """The direction one beam further counter-clockwise."""
    return dx * ci - dy * si, dx * si + dy * ci


@njit(cache=True, inline="always")
def _next(k: int, n: int, dx: float, dy: float, g: tuple) -> tuple[float, float]:
    """The direction of beam k + 1 from that of beam k (exact d_n at the end)."""
    if k + 1 == n:
        return g[8], g[9]
    return dx * g[2] - dy * g[3], dx * g[3] + dy * g[2]


@njit(cache=True, inline="always")
def _prev(k: int, dx: float, dy: float, g: tuple) -> tuple[float, float]:
    """The direction of beam k − 1 from that of beam k (exact d_0 at the start, so that
    beam 0 always has the direction (cos angle_min, sin angle_min))."""
    if k == 1:
        return g[6], g[7]
    return dx * g[2] + dy * g[3], dy * g[2] - dx * g[3]


@njit(cache=True)
def _cursor_init(vx: float, vy: float, n: int, g: tuple) -> tuple[int, float, float]:
    """(k, d_k): the first beam at or after the direction of V (relative to p), in the
    order starting at the cut; k = n when there is none (d is then the virtual d_n)."""
    amin, inc, ux, uy = g[0], g[1], g[4], g[5]
    d0x, d0y, dnx, dny, cut, a0 = g[6], g[7], g[8], g[9], g[10], g[11]
    pos = _wrap(_atan2_fast(vy, vx) - cut)  # a guess: the cross products below decide
    if pos < a0 or pos > TWO_PI - a0:
        # within half a gap of the cut, where there are no beams: the side of the cut
        # decides, by the same cross product as the cut test of the edge walk
        k = 0 if ux * vy - uy * vx >= 0.0 else n
    else:
        k = math.ceil((pos - a0) / inc)
    if k <= 0:
        k = 0
        dx = d0x
        dy = d0y
    elif k >= n:
        k = n
        dx = dnx
        dy = dny
    else:
        ang = amin + k * inc
        dx = math.cos(ang)
        dy = math.sin(ang)
    # the guess is within a beam; the cross products decide exactly
    while k < n and vx * dy - vy * dx < 0.0:  # beam k strictly before V
        dx, dy = _next(k, n, dx, dy, g)
        k += 1
    while k > 0:
        bx, by = _prev(k, dx, dy, g)
        if vx * by - vy * bx >= 0.0:  # beam k − 1 at or after V
            k -= 1
            dx = bx
            dy = by
        else:
            break
    return k, dx, dy


# ----------------------------------------------------------------------------------
# polygons: the cursor walk
# ----------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _edge_hit(
    out: np.ndarray,
    k: int,
    dx: float,
    dy: float,
    cr: float,
    ex: float,
    ey: float,
    tmin2: float,
    tmax2: float,
) -> None:
    """Keep in out[k] the hit of the ray p + t·d on the edge V→W (V × W = cr, W − V = e)."""
    den = dx * ey - dy * ex
    t = cr / den if den != 0.0 else -1.0
    if not t > 0.0:  # rounding on a ray along the edge: the near end
        t = math.sqrt(tmin2)
    elif t * t > tmax2:
        t = math.sqrt(tmax2)
    if t < out[k]:
        out[k] = t


@njit(cache=True)
def _walk_polygon(
    data: np.ndarray,
    off: int,
    px: float,
    py: float,
    n: int,
    g: tuple,
    out: np.ndarray,
    inner: bool,
) -> bool:
    """Raster the polygon record at ``off`` into ``out`` (min per beam).

    ``inner`` False: an obstacle seen from outside, whose first hits lie on the edges
    that turn clockwise around p (p on their outer side); True: the workspace seen from
    inside, hits on the counter-clockwise edges.  Only those *front* edges are walked:
    each maximal run of consecutive front edges starts its cursor at its first vertex
    and carries it from edge to edge.  Returns False when p turns out to lie on an edge
    (the caller then reports range 0).
    """
    amin, inc, ux, uy, d0x, d0y, dnx, dny = g[0], g[1], g[4], g[5], g[6], g[7], g[8], g[9]
    m = int(data[off + 5])
    v = off + 7
    sgn = 1.0 if inner else -1.0
    # a first edge for the walk: a front edge after a non-front one (the runs then never
    # straddle the end of the loop); none when every edge is front (a convex W)
    start = -1
    px0 = data[v + 2 * (m - 1)] - px
    py0 = data[v + 2 * (m - 1) + 1] - py
    qx = data[v] - px
    qy = data[v + 1] - py
    prev_front = sgn * (px0 * qy - py0 * qx) > 0.0
    for e in range(m):
        j = e + 1 if e + 1 < m else 0
        wx = data[v + 2 * j] - px
        wy = data[v + 2 * j + 1] - py
        front = sgn * (qx * wy - qy * wx) > 0.0
        if front and not prev_front:
            start = e
            break
        prev_front = front
        qx = wx
        qy = wy
    closed = start < 0
    if closed:
        if not prev_front:
            return True  # no front edge (degenerate: every edge along a ray from p)
        start = 0
    k = 0
    dx = 0.0
    dy = 0.0
    k0 = 0
    active = False
    # the first and the last edge of a closed run, for the repair at its vertex
    f_cr = f_ex = f_ey = f_tmin2 = f_tmax2 = 0.0
    cr = ex = ey = tmin2 = tmax2 = 0.0
    vx = data[v + 2 * start] - px
    vy = data[v + 2 * start + 1] - py
    for step in range(m):
        e = start + step
        if e >= m:
            e -= m
        j = e + 1 if e + 1 < m else 0
        wx = data[v + 2 * j] - px
        wy = data[v + 2 * j + 1] - py
        cr = vx * wy - vy * wx
        if sgn * cr > 0.0:
            vl2 = vx * vx + vy * vy
            wl2 = wx * wx + wy * wy
            ex = wx - vx
            ey = wy - vy
            tmin2 = min(vl2, wl2)
            tmax2 = max(vl2, wl2)
            if not active:
                k, dx, dy = _cursor_init(vx, vy, n, g)
                active = True
                if step == 0:
                    k0 = k
                    f_cr, f_ex, f_ey, f_tmin2, f_tmax2 = cr, ex, ey, tmin2, tmax2
            if inner:
                # counter-clockwise sweep from V to W: beams after V up to W (inclusive)
                if (vx * uy - vy * ux > 0.0) and (ux * wy - uy * wx >= 0.0):
                    while k < n:  # the sweep contains the cut: every beam up to it
                        _edge_hit(out, k, dx, dy, cr, ex, ey, tmin2, tmax2)
                        dx, dy = _next(k, n, dx, dy, g)
                        k += 1
                    k = 0
                    dx = d0x
                    dy = d0y
                while k < n:
                    c_w = dx * wy - dy * wx  # d × W >= 0: at or before W
                    if c_w < 0.0:
                        break
                    _edge_hit(out, k, dx, dy, cr, ex, ey, tmin2, tmax2)
                    if c_w == 0.0:
                        break  # exactly at W: it stays the cursor for the next edge
                    dx, dy = _next(k, n, dx, dy, g)
                    k += 1
            else:
                # clockwise sweep from V down to W: beams at or before V down to W
                if k < n and vx * dy - vy * dx == 0.0 and vx * dx + vy * dy > 0.0:
                    _edge_hit(out, k, dx, dy, cr, ex, ey, tmin2, tmax2)
                if (wx * uy - wy * ux > 0.0) and (ux * vy - uy * vx >= 0.0):
                    while k > 0:  # the sweep contains the cut: every beam down to it
                        dx, dy = _prev(k, dx, dy, g)
                        k -= 1
                        _edge_hit(out, k, dx, dy, cr, ex, ey, tmin2, tmax2)
                    k = n
                    dx = dnx
                    dy = dny
                while k > 0:
                    bx, by = _prev(k, dx, dy, g)
                    if wx * by - wy * bx < 0.0:  # beam k − 1 strictly before W
                        break
                    k -= 1
                    dx = bx
                    dy = by
                    _edge_hit(out, k, dx, dy, cr, ex, ey, tmin2, tmax2)
        elif cr == 0.0:
            if vx * wx + vy * wy <= 0.0:
                return False  # p on the edge (or on a vertex)
            # an edge along a ray from p: only a beam exactly along it sees it
            if active and k < n and vx * dy - vy * dx == 0.0 and vx * dx + vy * dy > 0.0:
                t = math.sqrt(min(vx * vx + vy * vy, wx * wx + wy * wy))
                if t < out[k]:
                    out[k] = t
        else:
            active = False
        vx = wx
        vy = wy
    # Closing a run that goes all the way round (a convex workspace) at its first vertex
    # V: where V sits was decided twice, by the cursor's start (exact sin/cos) and by the
    # last edge (the rotated direction), which can disagree on the one beam within
    # rounding of V, seen then by neither edge: cast it on both.
    if closed and active and sgn * cr > 0.0:
        lo = min(k, k0)
        hi = max(k, k0)
        if hi - lo <= 2 and not (lo == 0 and hi == n):
            for kk in range(lo, min(hi, n)):
                ang = amin + kk * inc
                bx = math.cos(ang)
                by = math.sin(ang)
                _edge_hit(out, kk, bx, by, f_cr, f_ex, f_ey, f_tmin2, f_tmax2)
                _edge_hit(out, kk, bx, by, cr, ex, ey, tmin2, tmax2)
    return True


# ----------------------------------------------------------------------------------
# disks and ellipses
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _conic_beams(
    lo: int,
    hi: int,
    g: tuple,
    qx: float,
    qy: float,
    c2: float,
    ce: float,
    se: float,
    ia: float,
    ib: float,
    out: np.ndarray,
) -> None:
    """Exact hits of beams lo..hi on the unit disk of the normalised frame (p at q)."""
    amin, inc, ci, si = g[0], g[1], g[2], g[3]
    ang = amin + lo * inc
    dx = math.cos(ang)
    dy = math.sin(ang)
    for k in range(lo, hi + 1):
        # the direction in the normalised frame (the ray parameter t is unchanged)
        mx = (ce * dx + se * dy) * ia
        my = (ce * dy - se * dx) * ib
        bb = -(qx * mx + qy * my)
        if bb > 0.0:
            aa = mx * mx + my * my
            disc = bb * bb - aa * c2
            if disc < 0.0 and disc >= -GRAZE_RTOL * bb * bb:
                disc = 0.0
            if disc >= 0.0:
                t = c2 / (bb + math.sqrt(disc))
                if t < out[k]:
                    out[k] = t
        dx, dy = _fwd(dx, dy, ci, si)


@njit(cache=True)
def _cast_conic(
    px: float,
    py: float,
    cx: float,
    cy: float,
    a: float,
    b: float,
    ce: float,
    se: float,
    n: int,
    g: tuple,
    out: np.ndarray,
) -> bool:
    """Raster the ellipse (centre c, semi-axes a, b, a-axis at (ce, se)) into ``out``.

    Returns False when p is inside it (the caller then reports range 0).
    """
    inc = g[1]
    cut = g[10]
    a0 = g[11]
    ia = 1.0 / a
    ib = 1.0 / b
    rx = px - cx
    ry = py - cy
    qx = (ce * rx + se * ry) * ia
    qy = (ce * ry - se * rx) * ib
    q2 = qx * qx + qy * qy
    c2 = q2 - 1.0
    if c2 <= 0.0:
        return False
    # tangent points of the unit circle from q: T = (q ± s q⊥) / |q|², s = √(|q|² − 1);
    # the rays from q to them bound the cone of beams that meet the disk
    # (up to the positive factor 1/|q|², written without cancellation near the curve)
    s = math.sqrt(c2)
    w1x = -c2 * qx - s * qy
    w1y = -c2 * qy + s * qx
    w2x = -c2 * qx + s * qy
    w2y = -c2 * qy - s * qx
    # back to world directions: R(angle) diag(a, b)
    u1x = ce * a * w1x - se * b * w1y
    u1y = se * a * w1x + ce * b * w1y
    u2x = ce * a * w2x - se * b * w2y
    u2y = se * a * w2x + ce * b * w2y
    cr = u1x * u2y - u1y * u2x
    if cr < 0.0:
        u1x, u1y, u2x, u2y = u2x, u2y, u1x, u1y
        cr = -cr
    width = _atan2_fast(cr, u1x * u2x + u1y * u2y)
    pos = _wrap(_atan2_fast(u1y, u1x) - cut)
    mg = _margin(inc)
    # beams with pos in [pos, pos + width], widened by one beam against rounding (the
    # exact quadratic decides), on this lap and on the next one past the cut
    for lap in range(2):
        p0 = pos - lap * TWO_PI
        p1 = p0 + width
        if p1 < 0.0:
            break
        lo = math.ceil((p0 - a0) / inc) - mg if p0 > a0 else 0
        hi = math.floor((p1 - a0) / inc) + mg if p1 > a0 else 0
        if lo < 0:
            lo = 0
        if hi > n - 1:
            hi = n - 1
        if lo <= hi:
            _conic_beams(lo, hi, g, qx, qy, c2, ce, se, ia, ib, out)
        if pos + width + mg * inc < TWO_PI:
            break
    return True


# ----------------------------------------------------------------------------------
# the scene
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _blocked(data: np.ndarray, px: float, py: float) -> bool:
    """p in some obstacle (closed) or outside the interior of W: every range is 0."""
    nob = int(data[0])
    pn = math.sqrt(px * px + py * py)
    for i in range(nob):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        # the bounding circle, widened by the boundary tolerance of _rec_contains
        lim = data[off + 3] + CONTAIN_RTOL * max(1.0, pn, data[off + 4]) * 2.0
        if dx * dx + dy * dy <= lim * lim:
            if _rec_contains(data, off, px, py):
                return True
    wo = int(data[1])
    if wo >= 0:
        eps = CONTAIN_RTOL * max(1.0, math.sqrt(px * px + py * py), data[wo + 4])
        if _ws_distance(data, wo, px, py) <= eps:
            return True
    return False


@njit(cache=True)
def _occluded(
    px: float,
    py: float,
    cx: float,
    cy: float,
    rho: float,
    lb: float,
    n: int,
    g: tuple,
    out: np.ndarray,
) -> bool:
    """True when every beam that can meet the bounding circle (c, ρ) already has a
    range <= lb = |p − c| − ρ, the closest any point of the shape can be: the shape
    cannot lower any range and is skipped."""
    inc = g[1]
    cut = g[10]
    a0 = g[11]
    dx = cx - px
    dy = cy - py
    dd = math.sqrt(dx * dx + dy * dy)
    if dd <= rho:
        return False
    # tan α >= α = asin(ρ / |c − p|): a cone at least as wide as the circle's
    h2 = dd * dd - rho * rho
    alpha = rho / math.sqrt(h2) if h2 > 0.0 else 0.5 * math.pi
    if alpha > 0.5 * math.pi:
        alpha = 0.5 * math.pi
    pos = _wrap(_atan2_fast(dy, dx) - alpha - cut)
    mg = _margin(inc)
    width = 2.0 * alpha
    for lap in range(2):
        p0 = pos - lap * TWO_PI
        p1 = p0 + width
        if p1 < 0.0:
            break
        lo = math.ceil((p0 - a0) / inc) - mg if p0 > a0 else 0
        hi = math.floor((p1 - a0) / inc) + mg if p1 > a0 else 0
        if lo < 0:
            lo = 0
        if hi > n - 1:
            hi = n - 1
        for k in range(lo, hi + 1):
            if out[k] > lb:
                return False
        if pos + width + mg * inc < TWO_PI:
            break
    return True


@njit(cache=True)
def _raster_shape(
    data: np.ndarray, off: int, px: float, py: float, n: int, g: tuple, out: np.ndarray
) -> bool:
    kind = int(data[off])
    if kind == KIND_DISK:
        r = data[off + 7]
        return _cast_conic(px, py, data[off + 5], data[off + 6], r, r, 1.0, 0.0, n, g, out)
    if kind == KIND_ELLIPSE:
        return _cast_conic(
            px,
            py,
            data[off + 5],
            data[off + 6],
            data[off + 7],
            data[off + 8],
            data[off + 9],
            data[off + 10],
            n,
            g,
            out,
        )
    return _walk_polygon(data, off, px, py, n, g, out, False)


@njit(cache=True)
def _raster(
    data: np.ndarray,
    px: float,
    py: float,
    amin: float,
    inc: float,
    max_range: float,
    out: np.ndarray,
) -> bool:
    """Min-raster every shape into ``out`` (pre-filled with inf) for a grid whose beams do
    not wrap (n·inc < 2π); False if p was found on a boundary.

    Near shapes first: a first round takes the obstacles whose bounding-circle lower
    bound lb = |p − c| − ρ is within a few sizes of the nearest one, a second round the
    others, and each is skipped when out of range or occluded (:func:`_occluded`).  The
    workspace walls come last (they occlude nothing inside W).
    """
    n = out.shape[0]
    g = _grid(amin, inc, n)
    nob = int(data[0])
    lbmin = np.inf
    rho_near = 0.0
    for i in range(nob):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        lb = math.sqrt(dx * dx + dy * dy) - data[off + 3]
        if lb < lbmin:
            lbmin = lb
            rho_near = data[off + 3]
    split = 2.0 * max(lbmin, 0.0) + 2.0 * rho_near
    for rnd in range(2):
        for i in range(nob):
            off = int(data[2 + i])
            cx = data[off + 1]
            cy = data[off + 2]
            rho = data[off + 3]
            dx = px - cx
            dy = py - cy
            lb = math.sqrt(dx * dx + dy * dy) - rho
            if (lb <= split) != (rnd == 0) or lb > max_range:
                continue
            if lb > 0.0 and _occluded(px, py, cx, cy, rho, lb, n, g, out):
                continue
            if not _raster_shape(data, off, px, py, n, g, out):
                return False
    wo = int(data[1])
    if wo >= 0:
        if not _walk_polygon(data, wo, px, py, n, g, out, True):
            return False
    return True


# ---- direct per-beam cast (coarse grids; also a cross-check in tests) ---------------


@njit(cache=True)
def _ray_segment(dx: float, dy: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Distance along the ray 0 + t·d (t >= 0) to the segment [a, b]; inf if none."""
    ex = bx - ax
    ey = by - ay
    den = dx * ey - dy * ex
    if den == 0.0:
        if ax * dy - ay * dx != 0.0:
            return np.inf  # parallel, off the line
        ta = ax * dx + ay * dy
        tb = bx * dx + by * dy
        lo = min(ta, tb)
        hi = max(ta, tb)
        if hi < 0.0:
            return np.inf
        return lo if lo > 0.0 else 0.0
    t = (ax * ey - ay * ex) / den
    s = (ax * dy - ay * dx) / den
    if t >= 0.0 and s >= 0.0 and s <= 1.0:
        return t
    return np.inf


@njit(cache=True)
def _ray_polygon(data: np.ndarray, off: int, px: float, py: float, dx: float, dy: float) -> float:
    m = int(data[off + 5])
    v = off + 7
    best = np.inf
    jx = data[v + 2 * (m - 1)] - px
    jy = data[v + 2 * (m - 1) + 1] - py
    for i in range(m):
        ix = data[v + 2 * i] - px
        iy = data[v + 2 * i + 1] - py
        t = _ray_segment(dx, dy, jx, jy, ix, iy)
        if t < best:
            best = t
        jx = ix
        jy = iy
    return best


@njit(cache=True)
def _ray_conic(
    px: float,
    py: float,
    dx: float,
    dy: float,
    cx: float,
    cy: float,
    a: float,
    b: float,
    ce: float,
    se: float,
) -> float:
    rx = px - cx
    ry = py - cy
    qx = (ce * rx + se * ry) / a
    qy = (ce * ry - se * rx) / b
    c2 = qx * qx + qy * qy - 1.0
    mx = (ce * dx + se * dy) / a
    my = (ce * dy - se * dx) / b
    bb = -(qx * mx + qy * my)
    if bb <= 0.0:
        return np.inf
    disc = bb * bb - (mx * mx + my * my) * c2
    if disc < 0.0 and disc >= -GRAZE_RTOL * bb * bb:
        disc = 0.0
    if disc < 0.0:
        return np.inf
    return c2 / (bb + math.sqrt(disc))


@njit(cache=True)
def _direct(
    data: np.ndarray, px: float, py: float, amin: float, inc: float, out: np.ndarray
) -> None:
    """Per-beam exact cast against every shape (O(beams × edges))."""
    nob = int(data[0])
    wo = int(data[1])
    for k in range(out.shape[0]):
        ang = amin + k * inc
        dx = math.cos(ang)
        dy = math.sin(ang)
        best = np.inf
        for i in range(nob):
            off = int(data[2 + i])
            kind = int(data[off])
            if kind == KIND_DISK:
                r = data[off + 7]
                t = _ray_conic(px, py, dx, dy, data[off + 5], data[off + 6], r, r, 1.0, 0.0)
            elif kind == KIND_ELLIPSE:
                t = _ray_conic(
                    px,
                    py,
                    dx,
                    dy,
                    data[off + 5],
                    data[off + 6],
                    data[off + 7],
                    data[off + 8],
                    data[off + 9],
                    data[off + 10],
                )
            else:
                t = _ray_polygon(data, off, px, py, dx, dy)
            if t < best:
                best = t
        if wo >= 0:
            t = _ray_polygon(data, wo, px, py, dx, dy)
            if t < best:
                best = t
        out[k] = best


@njit(cache=True)
def _cast(
    data: np.ndarray,
    px: float,
    py: float,
    amin: float,
    inc: float,
    max_range: float,
    out: np.ndarray,
    direct: bool,
) -> None:
    n = out.shape[0]
    for i in range(n):
        out[i] = np.inf
    if n == 0:
        return
    if _blocked(data, px, py):
        for i in range(n):
            out[i] = 0.0
        return
    if direct or inc > MAX_RASTER_INC or inc < MIN_RASTER_INC or n < MIN_RASTER_BEAMS:
        _direct(data, px, py, amin, inc, out)
    else:
        # chunks of beams that do not wrap onto themselves: a gap of >= inc/2 after each
        chunk = math.floor((TWO_PI - 0.5 * inc) / inc) + 1
        start = 0
        while start < n:
            stop = min(n, start + chunk)
            if stop - start < MIN_RASTER_BEAMS:
                _direct(data, px, py, amin + start * inc, inc, out[start:stop])
            elif not _raster(data, px, py, amin + start * inc, inc, max_range, out[start:stop]):
                for i in range(n):
                    out[i] = 0.0
                return
            start = stop
    for i in range(n):
        if out[i] > max_range:
            out[i] = np.inf


# ----------------------------------------------------------------------------------
# entry points
# ----------------------------------------------------------------------------------


@njit(cache=True)
def scene_ray_cast(
    data: np.ndarray,
    px: float,
    py: float,
    angle_min: float,
    angle_increment: float,
    max_range: float,
    out: np.ndarray,
) -> None:
    """out[i] = distance from p along the bearing angle_min + i·angle_increment to the
    first point of ∂O_W (obstacles and ∂W), +inf beyond max_range; 0 from inside."""
    _cast(data, px, py, angle_min, angle_increment, max_range, out, False)


@njit(cache=True)
def scene_ray_cast_direct(
    data: np.ndarray,
    px: float,
    py: float,
    angle_min: float,
    angle_increment: float,
    max_range: float,
    out: np.ndarray,
) -> None:
    """``scene_ray_cast`` by a plain per-beam loop over every shape (reference)."""
    _cast(data, px, py, angle_min, angle_increment, max_range, out, True)


@njit(cache=True)
def scene_ray_cast_many(
    data: np.ndarray,
    origins: np.ndarray,
    angle_mins: np.ndarray,
    angle_increment: float,
    max_range: float,
    out: np.ndarray,
) -> None:
    """``scene_ray_cast`` from every row of ``origins`` (with its own angle_min) into the
    rows of ``out``."""
    for j in range(origins.shape[0]):
        _cast(
            data,
            origins[j, 0],
            origins[j, 1],
            angle_mins[j],
            angle_increment,
            max_range,
            out[j],
            False,
        )


@njit(cache=True)
def perturb_scan(
    ranges: np.ndarray,
    normal: np.ndarray,
    sigma: float,
    uniform: np.ndarray,
    p_drop: float,
    lo: float,
    hi: float,
) -> None:
    """The sensor model on an exact scan, in place: every return (finite range) gets
    sigma·normal[i] added (if ``normal`` is not empty) and is clipped to [lo, hi]; beam
    i is dropped (NaN) when uniform[i] < p_drop (if ``uniform`` is not empty)."""
    noisy = normal.shape[0] > 0
    drops = uniform.shape[0] > 0
    for i in range(ranges.shape[0]):
        r = ranges[i]
        if r < np.inf:
            if noisy:
                r += sigma * normal[i]
            if r < lo:
                r = lo
            elif r > hi:
                r = hi
        if drops and uniform[i] < p_drop:
            r = np.nan
        ranges[i] = r
