"""Numba kernels of the 2D geometry layer (private: callers use shapes2d / scene2d).

Every obstacle is packed into one *record*, a run of float64 values; a scene is one
float64 array holding a header and the records of all its obstacles, so the hot path
``scene_observe`` unboxes a single array.  All kernels read records by offset.

Record layout (``off`` is the record's first index)::

    [off + 0]  kind: KIND_DISK, KIND_ELLIPSE or KIND_POLYGON
    [off + 1]  bounding-circle centre x      (for lower/upper bounds on d(p, O))
    [off + 2]  bounding-circle centre y
    [off + 3]  bounding-circle radius
    [off + 4]  size, the shape's scale in the tie tolerance 1e-9 * max(1, |p|, size)
    disk:      [off + 5] cx, [off + 6] cy, [off + 7] R
    ellipse:   [off + 5] cx, [off + 6] cy, [off + 7] a, [off + 8] b (a >= b > 0),
               [off + 9] cos(angle), [off + 10] sin(angle)   (angle of the a-axis)
    polygon:   [off + 5] n, [off + 6] 1.0 if convex else 0.0,
               [off + 7 ...] x0, y0, x1, y1, ... (n vertices, counter-clockwise)

Scene layout::

    [0] number of obstacles b, [1] offset of the workspace polygon record (-1: none),
    [2 .. 2 + b) record offsets of the obstacles, [2 + b .. 2 + 2b) d(0, O_i) (the
    distance from the target, used by the segment test of ``scene_observe``), then
    the records.

The workspace record is a polygon record describing W; O_0 = closure(R^2 \\ W).

Notation as in the thesis: d(p, A) distance to a closed set, Π(p, A) a closest point,
Ls(a, b) the segment from a to b.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridnav.compile_notice import install as install_compile_notice

install_compile_notice()

KIND_DISK = 0
KIND_ELLIPSE = 1
KIND_POLYGON = 2
HEADER = 5
"""Number of leading values shared by all record kinds."""

TIE_RTOL = 1e-9
"""Relative tolerance for ties between distances and for merging close points."""
CONTAIN_RTOL = 1e-12
"""Relative tolerance of ``contains`` on the boundary of a closed set."""

_MAX_ROOT_ITER = 100
_ROOT_RTOL = 1e-14
"""Relative precision of the ellipse root t (G's rounding noise is a few ulps)."""



# ----------------------------------------------------------------------------------
# elementary pieces
# ----------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _point_segment_d2(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> tuple[float, float, float]:
    """Squared distance from p to Ls(a, b) and the foot point Π(p, Ls(a, b))."""
    ex = bx - ax
    ey = by - ay
    l2 = ex * ex + ey * ey
    t = 0.0
    if l2 > 0.0:
        t = ((px - ax) * ex + (py - ay) * ey) / l2
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
    if t == 1.0:
        fx = bx
        fy = by
    else:
        fx = ax + t * ex
        fy = ay + t * ey
    dx = px - fx
    dy = py - fy
    return dx * dx + dy * dy, fx, fy


@njit(cache=True, inline="always")
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    """Twice the signed area of the triangle (a, b, c): > 0 when c is left of a -> b."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True)
def _segments_cross(
    ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float
) -> bool:
    """True when Ls(a, b) and Ls(c, d) cross properly (each strictly splits the other).

    Touching and collinear overlaps are not reported; callers detect them through a
    zero point-segment distance.
    """
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    if (o1 > 0.0 and o2 > 0.0) or (o1 < 0.0 and o2 < 0.0) or o1 == 0.0 or o2 == 0.0:
        return False
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    return (o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)


@njit(cache=True)
def _tol(data: np.ndarray, off: int, px: float, py: float) -> float:
    """The tie tolerance 1e-9 * max(1, |p|, size of the shape)."""
    s = max(1.0, math.sqrt(px * px + py * py), data[off + 4])
    return TIE_RTOL * s


# ----------------------------------------------------------------------------------
# polygon
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _poly_scan(
    data: np.ndarray, off: int, px: float, py: float
) -> tuple[bool, float, float, float]:
    """(crossing-number inside test, d(p, ∂P)², a closest boundary point) in one pass."""
    n = int(data[off + 5])
    v = off + 7
    inside = False
    best = np.inf
    cx = np.nan
    cy = np.nan
    jx = data[v + 2 * (n - 1)]
    jy = data[v + 2 * (n - 1) + 1]
    for i in range(n):
        ix = data[v + 2 * i]
        iy = data[v + 2 * i + 1]
        if (iy > py) != (jy > py):
            xint = jx + (py - jy) * (ix - jx) / (iy - jy)
            if px < xint:
                inside = not inside
        d2, fx, fy = _point_segment_d2(px, py, jx, jy, ix, iy)
        if d2 < best:
            best = d2
            cx = fx
            cy = fy
        jx = ix
        jy = iy
    return inside, best, cx, cy


@njit(cache=True)
def _poly_inside(data: np.ndarray, off: int, px: float, py: float) -> bool:
    """Crossing-number test (points on ∂P may go either way; callers use distances)."""
    n = int(data[off + 5])
    v = off + 7
    inside = False
    jx = data[v + 2 * (n - 1)]
    jy = data[v + 2 * (n - 1) + 1]
    for i in range(n):
        ix = data[v + 2 * i]
        iy = data[v + 2 * i + 1]
        if (iy > py) != (jy > py):
            xint = jx + (py - jy) * (ix - jx) / (iy - jy)
            if px < xint:
                inside = not inside
        jx = ix
        jy = iy
    return inside


@njit(cache=True)
def _poly_count(data: np.ndarray, off: int, px: float, py: float, d: float) -> int:
    """Number of distinct closest points of ∂P to p, given d = d(p, ∂P).

    Ties are counted as connected pieces of the *tie set*
    T = {q ∈ ∂P : |p − q| <= d + tol}, tol = 1e-9 * max(1, |p|, size): on each edge T is
    an interval (distance along a line is convex), and the intervals of two consecutive
    edges join exactly when their shared vertex is in T.  So the number of pieces is
    #edges meeting T − #vertices in T (at least 1).  This counts the two walls of a slot
    as 2, an edge with a near-flat neighbouring vertex as 1, and a vertex shared by two
    edges once.
    """
    n = int(data[off + 5])
    v = off + 7
    lim = d + _tol(data, off, px, py)
    lim2 = lim * lim
    edges = 0
    verts = 0
    jx = data[v + 2 * (n - 1)]
    jy = data[v + 2 * (n - 1) + 1]
    for i in range(n):
        ix = data[v + 2 * i]
        iy = data[v + 2 * i + 1]
        d2, _, _ = _point_segment_d2(px, py, jx, jy, ix, iy)
        if d2 <= lim2:
            edges += 1
            ex = px - ix
            ey = py - iy
            if ex * ex + ey * ey <= lim2:
                verts += 1
        jx = ix
        jy = iy
    count = edges - verts
    return count if count > 1 else 1


@njit(cache=True)
def _poly_boundary_closest(
    data: np.ndarray, off: int, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, ∂P), Π(p, ∂P), number of distinct closest points), from either side."""
    _, d2, cx, cy = _poly_scan(data, off, px, py)
    d = math.sqrt(d2)
    return d, cx, cy, _poly_count(data, off, px, py, d)


@njit(cache=True)
def _poly_segment_d2_boundary(
    data: np.ndarray, off: int, ax: float, ay: float, bx: float, by: float
) -> float:
    """Squared d(Ls(a, b), ∂P); 0 when the segment crosses the boundary."""
    n = int(data[off + 5])
    v = off + 7
    best = np.inf
    jx = data[v + 2 * (n - 1)]
    jy = data[v + 2 * (n - 1) + 1]
    for i in range(n):
        ix = data[v + 2 * i]
        iy = data[v + 2 * i + 1]
        if _segments_cross(ax, ay, bx, by, jx, jy, ix, iy):
            return 0.0
        # segments that do not cross: the distance is attained at an endpoint
        d2, _, _ = _point_segment_d2(ax, ay, jx, jy, ix, iy)
        if d2 < best:
            best = d2
        d2, _, _ = _point_segment_d2(bx, by, jx, jy, ix, iy)
        if d2 < best:
            best = d2
        d2, _, _ = _point_segment_d2(ix, iy, ax, ay, bx, by)
        if d2 < best:
            best = d2
        jx = ix
        jy = iy
    return best


# ----------------------------------------------------------------------------------
# ellipse
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _ellipse_root(r0m1: float, n0: float, z1: float, g: float) -> float:
    """Root t > 0 of G(t) = (n0 / (t + r0m1))² + (z1 / t)² = 1.

    This is Eberly's root equation written in t = s + 1 (his s + r0 = t + r0m1 with
    r0m1 = r0 − 1 >= 0), so that a root near his s = −1 (points near the centre, deep
    inside) keeps full relative precision.  G is decreasing on t > 0 and the root lies
    in [z1, |(n0, z1)|] from outside (g > 0), in [z1, 1] from inside.  We run Newton on
    H(t) = G(t)^(−1/2) − 1, which is increasing and concave (a negative-exponent power
    mean of affine functions of t) and almost affine away from the curve: from the left
    of the root Newton never overshoots and converges in a few steps, even near the
    axes.  A bracket with bisection guards against rounding.
    """
    lo = z1
    if g < 0.0:
        hi = 1.0
        t = lo
    else:
        hi = math.hypot(n0, z1)
        t = max(1.0, z1, n0 - r0m1)  # lower bounds of the root: each term of G <= 1
    right = False  # exact Newton iterates stay left of the root (G > 1)
    for _ in range(_MAX_ROOT_ITER):
        u = t + r0m1
        q0 = n0 / u
        q1 = z1 / t
        gg = q0 * q0 + q1 * q1
        if gg > 1.0:
            lo = t
        elif gg < 1.0:
            hi = t
        else:
            return t
        if hi - lo <= _ROOT_RTOL * hi:
            return t  # the bracket has collapsed to rounding level
        s3 = q0 * q0 / u + q1 * q1 / t
        step = gg * (math.sqrt(gg) - 1.0) / s3
        if abs(step) <= _ROOT_RTOL * t:
            return t + step  # converged
        if right and gg > 1.0 and abs(step) <= 1e-9 * t:
            return t + step  # crossed the root and back: only rounding noise is left
        right = gg < 1.0
        tn = t + step
        if tn < lo or tn > hi:
            tn = 0.5 * (lo + hi)
        t = tn
    return t


@njit(cache=True)
def _ellipse_foot_q1(e0: float, e1: float, y0: float, y1: float) -> tuple[float, float, int]:
    """Closest point of the ellipse curve (x0/e0)² + (x1/e1)² = 1 to y, first quadrant.

    e0 >= e1 > 0, y0, y1 >= 0.  Returns (x0, x1, count) where count is 2 when y lies
    on the medial axis (the segment of the major axis within (e0² − e1²)/e0 of the
    centre), where ±x1 are both closest.  Follows the case analysis of D. Eberly,
    "Distance from a point to an ellipse" (the root by safeguarded Newton here).
    """
    if y1 > 0.0:
        if y0 > 0.0:
            z0 = y0 / e0
            z1 = y1 / e1
            g = z0 * z0 + z1 * z1 - 1.0
            if g != 0.0:
                r0 = (e0 / e1) * (e0 / e1)
                r0m1 = ((e0 - e1) / e1) * ((e0 + e1) / e1)
                t = _ellipse_root(r0m1, r0 * z0, z1, g)
                return r0 * y0 / (t + r0m1), y1 / t, 1
            return y0, y1, 1
        return 0.0, e1, 1
    numer0 = e0 * y0
    denom0 = (e0 - e1) * (e0 + e1)
    if numer0 < denom0:
        xde0 = numer0 / denom0
        return e0 * xde0, e1 * math.sqrt(max(0.0, 1.0 - xde0 * xde0)), 2
    return e0, 0.0, 1


@njit(cache=True)
def _ellipse_local(data: np.ndarray, off: int, px: float, py: float) -> tuple[float, float]:
    """Coordinates of p in the ellipse's frame (centre at 0, a-axis along x)."""
    dx = px - data[off + 5]
    dy = py - data[off + 6]
    c = data[off + 9]
    s = data[off + 10]
    return c * dx + s * dy, -s * dx + c * dy


@njit(cache=True)
def _ellipse_boundary_foot(
    data: np.ndarray, off: int, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, ∂E), Π(p, ∂E) in world coordinates, number of closest points)."""
    u, w = _ellipse_local(data, off, px, py)
    a = data[off + 7]
    b = data[off + 8]
    x0, x1, cnt = _ellipse_foot_q1(a, b, abs(u), abs(w))
    if u < 0.0:
        x0 = -x0
    if w < 0.0:
        x1 = -x1
    c = data[off + 9]
    s = data[off + 10]
    fx = data[off + 5] + c * x0 - s * x1
    fy = data[off + 6] + s * x0 + c * x1
    d = math.sqrt((px - fx) * (px - fx) + (py - fy) * (py - fy))
    if a == b and u == 0.0 and w == 0.0:
        cnt = 3  # the centre of a circle: every boundary point is closest
    return d, fx, fy, cnt


@njit(cache=True)
def _ellipse_inside(data: np.ndarray, off: int, px: float, py: float) -> bool:
    u, w = _ellipse_local(data, off, px, py)
    a = data[off + 7]
    b = data[off + 8]
    return (u / a) * (u / a) + (w / b) * (w / b) <= 1.0


@njit(cache=True)
def _ellipse_segment_distance(
    data: np.ndarray, off: int, ax: float, ay: float, bx: float, by: float, da: float, db: float
) -> float:
    """d(Ls(a, b), E), exact.

    Whether the line and the segment meet E is decided in E's normalised frame, where E
    is the unit disk (the line parameter t of a + t(b − a) is affine-invariant): the
    chord [t1, t2] is a root interval of a quadratic.  If the segment meets the chord,
    the distance is 0.  If the line meets E elsewhere, t ↦ d(a + t(b − a), E) is convex
    and vanishes on the chord, so its minimum over [0, 1] is at an endpoint.  If the line
    misses E, the minimiser on the line is unique (E strictly convex): the foot of the
    support point of E in the direction n normal to the line, at distance
    n·(a − c) − h_E(n); if that foot is outside the segment, an endpoint wins again.
    Tangent lines are consistent on both branches (the result tends to 0).  ``da``,
    ``db`` are d(a, E), d(b, E) if known, else negative.
    """
    ea = data[off + 7]
    eb = data[off + 8]
    ua, wa = _ellipse_local(data, off, ax, ay)
    ub, wb = _ellipse_local(data, off, bx, by)
    pa = ua / ea
    qa = wa / eb
    pd = ub / ea - pa
    qd = wb / eb - qa
    aa = pa * pa + qa * qa - 1.0
    if aa <= 0.0 or (ub / ea) ** 2 + (wb / eb) ** 2 <= 1.0:
        return 0.0  # an endpoint is in E
    dd = pd * pd + qd * qd
    if dd == 0.0:
        if da < 0.0:
            da, _, _, _ = _ellipse_boundary_foot(data, off, ax, ay)
        return da
    ad = pa * pd + qa * qd
    disc = ad * ad - dd * aa
    if disc >= 0.0:
        sq = math.sqrt(disc)
        t1 = (-ad - sq) / dd
        t2 = (-ad + sq) / dd
        if t2 >= 0.0 and t1 <= 1.0:
            return 0.0
    else:
        tx = ub - ua
        ty = wb - wa
        ln2 = tx * tx + ty * ty
        ln = math.sqrt(ln2)
        nx = -ty / ln
        ny = tx / ln
        off_line = nx * ua + ny * wa
        if off_line < 0.0:
            nx = -nx
            ny = -ny
            off_line = -off_line
        h = math.sqrt(ea * ea * nx * nx + eb * eb * ny * ny)
        sx = ea * ea * nx / h
        sy = eb * eb * ny / h
        t = ((sx - ua) * tx + (sy - wa) * ty) / ln2
        if t >= 0.0 and t <= 1.0:
            return off_line - h if off_line > h else 0.0
    if da < 0.0:
        da, _, _, _ = _ellipse_boundary_foot(data, off, ax, ay)
    if db < 0.0:
        db, _, _, _ = _ellipse_boundary_foot(data, off, bx, by)
    return min(da, db)


# ----------------------------------------------------------------------------------
# one record: distance, closest point, segment distance, containment
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _rec_distance(data: np.ndarray, off: int, px: float, py: float) -> float:
    """d(p, O) for the obstacle record at ``off`` (0 inside)."""
    kind = int(data[off])
    if kind == KIND_DISK:
        dx = px - data[off + 5]
        dy = py - data[off + 6]
        d = math.sqrt(dx * dx + dy * dy) - data[off + 7]
        return d if d > 0.0 else 0.0
    if kind == KIND_ELLIPSE:
        if _ellipse_inside(data, off, px, py):
            return 0.0
        d, _, _, _ = _ellipse_boundary_foot(data, off, px, py)
        return d
    inside, d2, _, _ = _poly_scan(data, off, px, py)
    if inside:
        return 0.0
    return math.sqrt(d2)


@njit(cache=True)
def _rec_foot(data: np.ndarray, off: int, px: float, py: float) -> tuple[float, float, float]:
    """(d(p, O), Π(p, O)) without the count of closest points; (0, p) inside O."""
    kind = int(data[off])
    if kind == KIND_DISK:
        cx = data[off + 5]
        cy = data[off + 6]
        r = data[off + 7]
        dx = px - cx
        dy = py - cy
        q = math.sqrt(dx * dx + dy * dy)
        if q <= r:
            return 0.0, px, py
        return q - r, cx + r * dx / q, cy + r * dy / q
    if kind == KIND_ELLIPSE:
        if _ellipse_inside(data, off, px, py):
            return 0.0, px, py
        d, fx, fy, _ = _ellipse_boundary_foot(data, off, px, py)
        return d, fx, fy
    inside, d2, fx, fy = _poly_scan(data, off, px, py)
    if inside:
        return 0.0, px, py
    return math.sqrt(d2), fx, fy


@njit(cache=True)
def _rec_count(data: np.ndarray, off: int, px: float, py: float, d: float) -> int:
    """Number of distinct closest points of O to p given d = d(p, O) (1 unless O is a
    non-convex polygon and p is outside it)."""
    if d > 0.0 and int(data[off]) == KIND_POLYGON and data[off + 6] == 0.0:
        return _poly_count(data, off, px, py, d)
    return 1


@njit(cache=True)
def _rec_closest(
    data: np.ndarray, off: int, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, O), Π(p, O), number of distinct closest points); (0, p, 1) inside O."""
    d, cx, cy = _rec_foot(data, off, px, py)
    return d, cx, cy, _rec_count(data, off, px, py, d)


@njit(cache=True)
def _rec_segment_distance(
    data: np.ndarray, off: int, ax: float, ay: float, bx: float, by: float, da: float, db: float
) -> float:
    """d(Ls(a, b), O): 0 when the segment meets O.

    ``da``, ``db`` are d(a, O), d(b, O) when the caller knows them, else negative.
    """
    kind = int(data[off])
    if kind == KIND_DISK:
        d2, _, _ = _point_segment_d2(data[off + 5], data[off + 6], ax, ay, bx, by)
        d = math.sqrt(d2) - data[off + 7]
        return d if d > 0.0 else 0.0
    if kind == KIND_ELLIPSE:
        return _ellipse_segment_distance(data, off, ax, ay, bx, by, da, db)
    if da == 0.0 or db == 0.0:
        return 0.0
    if da < 0.0 and _poly_inside(data, off, ax, ay):
        return 0.0
    if db < 0.0 and _poly_inside(data, off, bx, by):
        return 0.0
    return math.sqrt(_poly_segment_d2_boundary(data, off, ax, ay, bx, by))


@njit(cache=True)
def _rec_contains(data: np.ndarray, off: int, px: float, py: float) -> bool:
    """p ∈ O (closed), with a boundary tolerance of 1e-12 * max(1, |p|, size)."""
    eps = CONTAIN_RTOL * max(1.0, math.sqrt(px * px + py * py), data[off + 4])
    return _rec_distance(data, off, px, py) <= eps


# ----------------------------------------------------------------------------------
# workspace: O_0 = closure(R² ∖ W), W a polygon record
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _ws_distance(data: np.ndarray, off: int, px: float, py: float) -> float:
    """d(p, O_0): distance to ∂W from inside W, 0 outside."""
    inside, d2, _, _ = _poly_scan(data, off, px, py)
    if not inside:
        return 0.0
    return math.sqrt(d2)


@njit(cache=True)
def _ws_closest(
    data: np.ndarray, off: int, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, O_0), Π(p, O_0), count); (0, p, 1) outside W.

    From inside, even a convex W can have several closest boundary points (the centre
    of a square has four), so ties are always counted.
    """
    inside, d2, cx, cy = _poly_scan(data, off, px, py)
    if not inside:
        return 0.0, px, py, 1
    d = math.sqrt(d2)
    return d, cx, cy, _poly_count(data, off, px, py, d)


@njit(cache=True)
def _ws_segment_distance(
    data: np.ndarray, off: int, ax: float, ay: float, bx: float, by: float
) -> float:
    """d(Ls(a, b), O_0): 0 when the segment leaves the interior of W."""
    if not _poly_inside(data, off, ax, ay) or not _poly_inside(data, off, bx, by):
        return 0.0
    return math.sqrt(_poly_segment_d2_boundary(data, off, ax, ay, bx, by))


# ----------------------------------------------------------------------------------
# entry points for a single record (used by the shape classes)
# ----------------------------------------------------------------------------------


@njit(cache=True)
def shape_distance_point(rec: np.ndarray, px: float, py: float) -> float:
    """d(p, O) for one packed obstacle record."""
    return _rec_distance(rec, 0, px, py)


@njit(cache=True)
def shape_closest(rec: np.ndarray, px: float, py: float) -> tuple[float, float, float, int]:
    """(d(p, O), Π(p, O), count) for one packed obstacle record."""
    return _rec_closest(rec, 0, px, py)


@njit(cache=True)
def shape_segment_distance(rec: np.ndarray, ax: float, ay: float, bx: float, by: float) -> float:
    """d(Ls(a, b), O) for one packed obstacle record."""
    return _rec_segment_distance(rec, 0, ax, ay, bx, by, -1.0, -1.0)


@njit(cache=True)
def shape_contains(rec: np.ndarray, px: float, py: float) -> bool:
    """p ∈ O for one packed obstacle record."""
    return _rec_contains(rec, 0, px, py)


@njit(cache=True)
def ellipse_boundary_closest(
    rec: np.ndarray, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, ∂E), Π(p, ∂E), count) for an ellipse record, from inside or outside."""
    return _ellipse_boundary_foot(rec, 0, px, py)


@njit(cache=True)
def polygon_boundary_closest(
    rec: np.ndarray, px: float, py: float
) -> tuple[float, float, float, int]:
    """(d(p, ∂P), Π(p, ∂P), count of distinct closest points) for a polygon record."""
    return _poly_boundary_closest(rec, 0, px, py)


@njit(cache=True)
def workspace_distance_point(rec: np.ndarray, px: float, py: float) -> float:
    """d(p, O_0) for the workspace polygon record W."""
    return _ws_distance(rec, 0, px, py)


@njit(cache=True)
def workspace_closest(rec: np.ndarray, px: float, py: float) -> tuple[float, float, float, int]:
    """(d(p, O_0), Π(p, O_0), count) for the workspace polygon record W."""
    return _ws_closest(rec, 0, px, py)


@njit(cache=True)
def workspace_segment_distance(
    rec: np.ndarray, ax: float, ay: float, bx: float, by: float
) -> float:
    """d(Ls(a, b), O_0) for the workspace polygon record W."""
    return _ws_segment_distance(rec, 0, ax, ay, bx, by)


# ----------------------------------------------------------------------------------
# scene kernels (the hot path)
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _nearest(data: np.ndarray, px: float, py: float) -> tuple[int, float]:
    """(k, d(p, O_k)) for the nearest obstacle; ties go to the lowest index.

    Bounding circles prune: O_i is evaluated exactly only if its lower bound
    |p − c_i| − ρ_i does not exceed the best distance found so far, which starts at the
    upper bound min_j (|p − c_j| + ρ_j).
    """
    n = int(data[0])
    ub = np.inf
    for i in range(n):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        u = math.sqrt(dx * dx + dy * dy) + data[off + 3]
        if u < ub:
            ub = u
    best = np.inf
    k = -1
    for i in range(n):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        lb = math.sqrt(dx * dx + dy * dy) - data[off + 3]
        if lb > ub:
            continue
        d = _rec_distance(data, off, px, py)
        if d < best:
            best = d
            k = i
            if d < ub:
                ub = d
    return k, best


@njit(cache=True)
def _observe(data: np.ndarray, px: float, py: float) -> tuple[int, float, float, float, int, float]:
    n = int(data[0])
    if n == 0:
        return -1, np.inf, np.nan, np.nan, 0, np.inf
    k, _ = _nearest(data, px, py)
    if k < 0:  # every distance overflowed to inf (obstacles ~1e154 m away): none in reach
        return -1, np.inf, np.nan, np.nan, 0, np.inf
    off = int(data[2 + k])
    d, cx, cy = _rec_foot(data, off, px, py)
    if d == 0.0:
        return k, 0.0, px, py, 1, 0.0
    cnt = _rec_count(data, off, px, py, d)
    sd = _rec_segment_distance(data, off, px, py, 0.0, 0.0, d, data[2 + n + k])
    return k, d, cx, cy, cnt, sd


@njit(cache=True)
def scene_observe(
    data: np.ndarray, px: float, py: float
) -> tuple[int, float, float, float, int, float]:
    """(k, d(p, O_k), Π(p, O_k), count, d(Ls(p, 0), O_k)) for the nearest obstacle k."""
    return _observe(data, px, py)


@njit(cache=True)
def scene_clearance(data: np.ndarray, px: float, py: float) -> float:
    """min(d(p, O_W) over the obstacles, d(p, O_0))."""
    best = np.inf
    if int(data[0]) > 0:
        _, best = _nearest(data, px, py)
    wo = int(data[1])
    if wo >= 0:
        w = _ws_distance(data, wo, px, py)
        if w < best:
            best = w
    return best


@njit(cache=True)
def scene_workspace_distance(data: np.ndarray, px: float, py: float) -> float:
    """d(p, O_0); inf when the scene has no workspace."""
    wo = int(data[1])
    if wo < 0:
        return np.inf
    return _ws_distance(data, wo, px, py)


@njit(cache=True)
def scene_distances(data: np.ndarray, px: float, py: float, out: np.ndarray) -> None:
    """out[i] = d(p, O_i) for every obstacle."""
    n = int(data[0])
    for i in range(n):
        out[i] = _rec_distance(data, int(data[2 + i]), px, py)


@njit(cache=True)
def scene_closest(data: np.ndarray, i: int, px: float, py: float) -> tuple[float, float, int]:
    """(Π(p, O_i), count) for obstacle i."""
    _, cx, cy, cnt = _rec_closest(data, int(data[2 + i]), px, py)
    return cx, cy, cnt


@njit(cache=True)
def scene_segment_distance(
    data: np.ndarray, i: int, ax: float, ay: float, bx: float, by: float
) -> float:
    """d(Ls(a, b), O_i) for obstacle i."""
    return _rec_segment_distance(data, int(data[2 + i]), ax, ay, bx, by, -1.0, -1.0)


@njit(cache=True)
def scene_observe_many(
    data: np.ndarray,
    pts: np.ndarray,
    k_out: np.ndarray,
    d_out: np.ndarray,
    cx_out: np.ndarray,
    cy_out: np.ndarray,
    cnt_out: np.ndarray,
    sd_out: np.ndarray,
) -> None:
    """``scene_observe`` at every row of ``pts``, written into the output arrays."""
    for j in range(pts.shape[0]):
        k, d, cx, cy, cnt, sd = _observe(data, pts[j, 0], pts[j, 1])
        k_out[j] = k
        d_out[j] = d
        cx_out[j] = cx
        cy_out[j] = cy
        cnt_out[j] = cnt
        sd_out[j] = sd
