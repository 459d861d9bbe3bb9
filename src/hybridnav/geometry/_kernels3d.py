"""Numba kernels of the 3D geometry layer (private: callers use shapes3d / scene3d).

The 3D mirror of :mod:`._kernels2d`: every obstacle is packed into one *record*, a run
of float64 values; a scene is one float64 array holding a header and the records of all
its obstacles, so the hot path ``scene_observe`` unboxes a single array.

Record layout (``off`` is the record's first index)::

    [off + 0]      kind: KIND_SPHERE, KIND_ELLIPSOID, KIND_POLYTOPE or KIND_BOX
    [off + 1 .. 3] bounding-sphere centre     (lower/upper bounds on d(p, O), culling)
    [off + 4]      bounding-sphere radius
    [off + 5]      size, the shape's scale in the tolerances
    sphere:     [off + 6 .. 8] centre c, [off + 9] radius R
    ellipsoid:  [off + 6 .. 8] centre c, [off + 9 .. 11] semi-axes e0 >= e1 >= e2 > 0,
                [off + 12 .. 20] M (row-major 3×3, orthonormal): the local coordinates
                are u = M (p − c), E = {u : Σ (u_i / e_i)² <= 1}
    polytope and box (same layout; a box answers point and ray queries from its AABB):
                [off + 6 .. 8] AABB min, [off + 9 .. 11] AABB max,
                [off + 12] nf faces, [off + 13] nv vertices, [off + 14] nt triangles,
                [off + 15] ne edges, then from ``off + 16``:
                faces      nf × 6: unit outward normal n (3), offset b (P = {n·x <= b}),
                           first triangle index, number of triangles
                vertices   nv × 3
                triangles  nt × 9: the three corners, grouped by face
                edges      ne × 8: both ends (6), the two adjacent faces (edges interior
                           to a face, between coplanar hull triangles, are dropped)

Scene layout::

    [0] number of obstacles b, [1] offset of the workspace record (-1: none),
    [2 .. 2 + b) record offsets of the obstacles, [2 + b .. 2 + 2b) d(0, O_i) (the
    distance from the target, used by the segment test of ``scene_observe``), then
    the records.

The workspace record is a sphere or box record describing W; O_0 = closure(R³ ∖ W).

Notation as in the thesis: d(p, A) distance to a closed set, Π(p, A) a closest point,
Ls(a, b) the segment from a to b.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hybridnav.compile_notice import install as install_compile_notice

install_compile_notice()

KIND_SPHERE = 0
KIND_ELLIPSOID = 1
KIND_POLYTOPE = 2
KIND_BOX = 3
HEADER = 6
"""Number of leading values shared by all record kinds."""
POLY_HEAD = 16
"""Index (relative to the record) of the first face of a polytope record."""
FACE_W = 6
TRI_W = 9
EDGE_W = 8

TIE_RTOL = 1e-9
"""Relative tolerance for ties between distances (closest-point counts)."""
CONTAIN_RTOL = 1e-12
"""Relative tolerance of ``contains`` on the boundary of a closed set."""
COUNT_CONTINUUM = 1_000_000
"""Count returned when the closest points form a continuum (centre of a spherical W)."""

_MAX_ROOT_ITER = 100
_ROOT_RTOL = 1e-14
_MAX_LINE_ITER = 200
_GJK_MAX_ITER = 2000



# ----------------------------------------------------------------------------------
# elementary pieces
# ----------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _clamp01(t: float) -> float:
    if t < 0.0:
        return 0.0
    if t > 1.0:
        return 1.0
    return t


@njit(cache=True)
def _point_segment_d2(
    px: float,
    py: float,
    pz: float,
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
) -> tuple[float, float, float, float]:
    """|p − Π(p, Ls(a, b))|² and the foot point Π(p, Ls(a, b))."""
    ex = bx - ax
    ey = by - ay
    ez = bz - az
    l2 = ex * ex + ey * ey + ez * ez
    t = 0.0
    if l2 > 0.0:
        t = _clamp01(((px - ax) * ex + (py - ay) * ey + (pz - az) * ez) / l2)
    if t == 1.0:
        fx, fy, fz = bx, by, bz
    else:
        fx = ax + t * ex
        fy = ay + t * ey
        fz = az + t * ez
    dx = px - fx
    dy = py - fy
    dz = pz - fz
    return dx * dx + dy * dy + dz * dz, fx, fy, fz


@njit(cache=True)
def _segment_segment_d2(
    p1x: float,
    p1y: float,
    p1z: float,
    q1x: float,
    q1y: float,
    q1z: float,
    p2x: float,
    p2y: float,
    p2z: float,
    q2x: float,
    q2y: float,
    q2z: float,
) -> float:
    """min |x − y|² over x ∈ Ls(p1, q1), y ∈ Ls(p2, q2).

    The interior critical point of the convex quadratic in (s, t), clamped to the unit
    square with one re-projection (Ericson, *Real-Time Collision Detection*, 5.1.9).
    Its determinant a·e − b² and the numerator of s are evaluated as
    |d1 × d2|² and (d1 × d2)·(d2 × r) (Lagrange's identity), whose relative error is
    ~eps/θ for segments at angle θ instead of eps/θ² — nearly parallel pairs stay
    accurate.  Parallel pairs (|d1 × d2|² <= 1e-28·a·e) use the four
    endpoint-to-segment distances, exact for parallel segments.
    """
    d1x = q1x - p1x
    d1y = q1y - p1y
    d1z = q1z - p1z
    d2x = q2x - p2x
    d2y = q2y - p2y
    d2z = q2z - p2z
    rx = p1x - p2x
    ry = p1y - p2y
    rz = p1z - p2z
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    b = d1x * d2x + d1y * d2y + d1z * d2z
    nx = d1y * d2z - d1z * d2y
    ny = d1z * d2x - d1x * d2z
    nz = d1x * d2y - d1y * d2x
    denom = nx * nx + ny * ny + nz * nz
    if a == 0.0 or e == 0.0 or denom <= 1e-28 * a * e:
        best, _, _, _ = _point_segment_d2(p1x, p1y, p1z, p2x, p2y, p2z, q2x, q2y, q2z)
        d, _, _, _ = _point_segment_d2(q1x, q1y, q1z, p2x, p2y, p2z, q2x, q2y, q2z)
        best = min(best, d)
        d, _, _, _ = _point_segment_d2(p2x, p2y, p2z, p1x, p1y, p1z, q1x, q1y, q1z)
        best = min(best, d)
        d, _, _, _ = _point_segment_d2(q2x, q2y, q2z, p1x, p1y, p1z, q1x, q1y, q1z)
        return min(best, d)
    c = d1x * rx + d1y * ry + d1z * rz
    f = d2x * rx + d2y * ry + d2z * rz
    mx = d2y * rz - d2z * ry
    my = d2z * rx - d2x * rz
    mz = d2x * ry - d2y * rx
    s = _clamp01((nx * mx + ny * my + nz * mz) / denom)
    t = (b * s + f) / e
    if t < 0.0:
        t = 0.0
        s = _clamp01(-c / a)
    elif t > 1.0:
        t = 1.0
        s = _clamp01((b - c) / a)
    dx = rx + s * d1x - t * d2x
    dy = ry + s * d1y - t * d2y
    dz = rz + s * d1z - t * d2z
    return dx * dx + dy * dy + dz * dz


@njit(cache=True)
def _point_triangle(
    px: float,
    py: float,
    pz: float,
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
    cx: float,
    cy: float,
    cz: float,
) -> tuple[float, float, float, float]:
    """|p − q|² and q = Π(p, T) for the triangle T = conv(a, b, c).

    Voronoi-region case analysis (Ericson, *Real-Time Collision Detection*, 5.1.5).
    """
    abx = bx - ax
    aby = by - ay
    abz = bz - az
    acx = cx - ax
    acy = cy - ay
    acz = cz - az
    apx = px - ax
    apy = py - ay
    apz = pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        qx, qy, qz = ax, ay, az
    else:
        bpx = px - bx
        bpy = py - by
        bpz = pz - bz
        d3 = abx * bpx + aby * bpy + abz * bpz
        d4 = acx * bpx + acy * bpy + acz * bpz
        if d3 >= 0.0 and d4 <= d3:
            qx, qy, qz = bx, by, bz
        else:
            vc = d1 * d4 - d3 * d2
            if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
                v = d1 / (d1 - d3)
                qx = ax + v * abx
                qy = ay + v * aby
                qz = az + v * abz
            else:
                cpx = px - cx
                cpy = py - cy
                cpz = pz - cz
                d5 = abx * cpx + aby * cpy + abz * cpz
                d6 = acx * cpx + acy * cpy + acz * cpz
                if d6 >= 0.0 and d5 <= d6:
                    qx, qy, qz = cx, cy, cz
                else:
                    vb = d5 * d2 - d1 * d6
                    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
                        w = d2 / (d2 - d6)
                        qx = ax + w * acx
                        qy = ay + w * acy
                        qz = az + w * acz
                    else:
                        va = d3 * d6 - d5 * d4
                        if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
                            w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
                            qx = bx + w * (cx - bx)
                            qy = by + w * (cy - by)
                            qz = bz + w * (cz - bz)
                        else:
                            den = 1.0 / (va + vb + vc)
                            v = vb * den
                            w = vc * den
                            qx = ax + abx * v + acx * w
                            qy = ay + aby * v + acy * w
                            qz = az + abz * v + acz * w
    dx = px - qx
    dy = py - qy
    dz = pz - qz
    return dx * dx + dy * dy + dz * dz, qx, qy, qz


# ----------------------------------------------------------------------------------
# sphere
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _sphere_foot(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """(d(p, S), Π(p, S)); (0, p) inside."""
    cx = data[off + 6]
    cy = data[off + 7]
    cz = data[off + 8]
    r = data[off + 9]
    dx = px - cx
    dy = py - cy
    dz = pz - cz
    q = math.sqrt(dx * dx + dy * dy + dz * dz)
    if q <= r:
        return 0.0, px, py, pz
    s = r / q
    return q - r, cx + s * dx, cy + s * dy, cz + s * dz


@njit(cache=True)
def _sphere_ray(
    cx: float,
    cy: float,
    cz: float,
    r: float,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Smallest t >= 0 with o + t d in the ball B(c, r) (d a unit vector); inf if none."""
    qx = ox - cx
    qy = oy - cy
    qz = oz - cz
    c = qx * qx + qy * qy + qz * qz - r * r
    if c <= 0.0:
        return 0.0
    b = qx * dx + qy * dy + qz * dz
    if b >= 0.0:
        return np.inf
    disc = b * b - c
    if disc < 0.0:
        return np.inf
    q = -b + math.sqrt(disc)  # > 0; the near root c / q is the stable one
    return c / q


# ----------------------------------------------------------------------------------
# ellipsoid
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _ellipsoid_local(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float]:
    """u = M (p − c), the coordinates of p in the ellipsoid's principal frame."""
    dx = px - data[off + 6]
    dy = py - data[off + 7]
    dz = pz - data[off + 8]
    m = off + 12
    u0 = data[m] * dx + data[m + 1] * dy + data[m + 2] * dz
    u1 = data[m + 3] * dx + data[m + 4] * dy + data[m + 5] * dz
    u2 = data[m + 6] * dx + data[m + 7] * dy + data[m + 8] * dz
    return u0, u1, u2


@njit(cache=True)
def _ellipsoid_world(
    data: np.ndarray, off: int, u0: float, u1: float, u2: float
) -> tuple[float, float, float]:
    """c + Mᵀ u, back to world coordinates."""
    m = off + 12
    x = data[off + 6] + data[m] * u0 + data[m + 3] * u1 + data[m + 6] * u2
    y = data[off + 7] + data[m + 1] * u0 + data[m + 4] * u1 + data[m + 7] * u2
    z = data[off + 8] + data[m + 2] * u0 + data[m + 5] * u1 + data[m + 8] * u2
    return x, y, z


@njit(cache=True)
def _ellipsoid_root(n0: float, n1: float, z2: float, c0: float, c1: float) -> float:
    """Root t > 1 of G(t) = (n0/(t + c0))² + (n1/(t + c1))² + (z2/t)² = 1, G(1) > 1.

    The Lagrange-multiplier equation of the foot point from outside (Eberly, "Distance
    from a point to an ellipse, an ellipsoid, or a hyperellipsoid"), written in
    t = s + 1 with c_i = r_i − 1 = (e_i² − e2²)/e2² >= 0, n_i = r_i y_i / e_i,
    z2 = y2 / e2 (all >= 0, not all 0).  G decreases on t > 0 and G(1) = Σ (y_i/e_i)² > 1,
    so the root lies in (max(1, n_i − c_i, z2), |n|].  Newton runs on
    H(t) = G(t)^(−1/2) − 1, increasing and concave (a power mean of exponent −2 of the
    affine functions (t + c_i)/n_i): from a lower bound the iterates increase
    monotonically to the root without overshooting; a bracket guards against rounding.
    This is the 3D analogue of ``_kernels2d._ellipse_root``.
    """
    lo = max(1.0, z2, n0 - c0, n1 - c1)
    hi = math.sqrt(n0 * n0 + n1 * n1 + z2 * z2)
    if hi < lo:
        hi = lo
    t = lo
    right = False
    for _ in range(_MAX_ROOT_ITER):
        u0 = t + c0
        u1 = t + c1
        q0 = n0 / u0
        q1 = n1 / u1
        q2 = z2 / t
        gg = q0 * q0 + q1 * q1 + q2 * q2
        if gg > 1.0:
            lo = t
        elif gg < 1.0:
            hi = t
        else:
            return t
        if hi - lo <= _ROOT_RTOL * hi:
            return t
        s3 = q0 * q0 / u0 + q1 * q1 / u1 + q2 * q2 / t
        step = gg * (math.sqrt(gg) - 1.0) / s3
        if abs(step) <= _ROOT_RTOL * t:
            return t + step
        if right and gg > 1.0 and abs(step) <= 1e-9 * t:
            return t + step
        right = gg < 1.0
        tn = t + step
        if tn < lo or tn > hi:
            tn = 0.5 * (lo + hi)
        t = tn
    return t


@njit(cache=True)
def _ellipsoid_foot_outside(
    data: np.ndarray, off: int, u0: float, u1: float, u2: float
) -> tuple[float, float, float, float]:
    """(d(u, E), Π(u, E)) in local coordinates, for u strictly outside E."""
    e0 = data[off + 9]
    e1 = data[off + 10]
    e2 = data[off + 11]
    y0 = abs(u0)
    y1 = abs(u1)
    y2 = abs(u2)
    r0 = (e0 / e2) * (e0 / e2)
    r1 = (e1 / e2) * (e1 / e2)
    c0 = ((e0 - e2) / e2) * ((e0 + e2) / e2)
    c1 = ((e1 - e2) / e2) * ((e1 + e2) / e2)
    t = _ellipsoid_root(r0 * y0 / e0, r1 * y1 / e1, y2 / e2, c0, c1)
    x0 = r0 * y0 / (t + c0)
    x1 = r1 * y1 / (t + c1)
    x2 = y2 / t
    d = math.sqrt((y0 - x0) * (y0 - x0) + (y1 - x1) * (y1 - x1) + (y2 - x2) * (y2 - x2))
    if u0 < 0.0:
        x0 = -x0
    if u1 < 0.0:
        x1 = -x1
    if u2 < 0.0:
        x2 = -x2
    return d, x0, x1, x2


@njit(cache=True)
def _ellipsoid_foot(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """(d(p, E), Π(p, E)) in world coordinates; (0, p) inside."""
    u0, u1, u2 = _ellipsoid_local(data, off, px, py, pz)
    a = u0 / data[off + 9]
    b = u1 / data[off + 10]
    c = u2 / data[off + 11]
    if a * a + b * b + c * c <= 1.0:
        return 0.0, px, py, pz
    d, x0, x1, x2 = _ellipsoid_foot_outside(data, off, u0, u1, u2)
    fx, fy, fz = _ellipsoid_world(data, off, x0, x1, x2)
    return d, fx, fy, fz


@njit(cache=True)
def _ellipsoid_distance(data: np.ndarray, off: int, px: float, py: float, pz: float) -> float:
    u0, u1, u2 = _ellipsoid_local(data, off, px, py, pz)
    a = u0 / data[off + 9]
    b = u1 / data[off + 10]
    c = u2 / data[off + 11]
    if a * a + b * b + c * c <= 1.0:
        return 0.0
    d, _, _, _ = _ellipsoid_foot_outside(data, off, u0, u1, u2)
    return d


@njit(cache=True)
def _ellipsoid_line_slope(
    data: np.ndarray,
    off: int,
    u0: float,
    u1: float,
    u2: float,
    v0: float,
    v1: float,
    v2: float,
) -> tuple[float, float]:
    """(f(t), f'(t)·|v|⁻¹·...) at the local point u for f = d(·, E) along direction v.

    Returns d(u, E) and (u − Π(u, E))·v, which has the sign of the derivative of
    t ↦ d(u + t v, E) (its gradient is (u − Π)/d).  u must be outside E.
    """
    d, x0, x1, x2 = _ellipsoid_foot_outside(data, off, u0, u1, u2)
    return d, (u0 - x0) * v0 + (u1 - x1) * v1 + (u2 - x2) * v2


@njit(cache=True)
def _ellipsoid_segment_distance(
    data: np.ndarray,
    off: int,
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
    da: float,
    db: float,
) -> float:
    """d(Ls(a, b), E).

    The chord test runs in E's normalised frame, where E is the unit ball (the segment
    parameter t of a + t(b − a) is affine-invariant): the chord [t1, t2] of the line is
    the root interval of a quadratic.  A segment meeting the chord gives 0.  Otherwise
    f(t) = d(a + t(b − a), E) is convex on [0, 1]; when the line meets E outside the
    segment, f vanishes on the chord and its minimum over [0, 1] is at the nearer
    endpoint.  When the line misses E, f is C¹ with f'(t) of the sign of
    (x(t) − Π(x(t), E))·(b − a); its minimiser is an endpoint when f' does not change
    sign, else the root of f', found by false position with the Illinois weight
    halving (superlinear, never stalls at one end) until the step or the bracket is
    below ~1e-12 in t; f is flat there, so the error in f is O(Δt²).
    ``da``, ``db`` are d(a, E), d(b, E) if known, else negative.
    """
    e0 = data[off + 9]
    e1 = data[off + 10]
    e2 = data[off + 11]
    ua0, ua1, ua2 = _ellipsoid_local(data, off, ax, ay, az)
    ub0, ub1, ub2 = _ellipsoid_local(data, off, bx, by, bz)
    pa0 = ua0 / e0
    pa1 = ua1 / e1
    pa2 = ua2 / e2
    pb0 = ub0 / e0
    pb1 = ub1 / e1
    pb2 = ub2 / e2
    aa = pa0 * pa0 + pa1 * pa1 + pa2 * pa2 - 1.0
    bb = pb0 * pb0 + pb1 * pb1 + pb2 * pb2 - 1.0
    if aa <= 0.0 or bb <= 0.0:
        return 0.0
    q0 = pb0 - pa0
    q1 = pb1 - pa1
    q2 = pb2 - pa2
    dd = q0 * q0 + q1 * q1 + q2 * q2
    if dd == 0.0:
        if da < 0.0:
            da, _, _, _ = _ellipsoid_foot_outside(data, off, ua0, ua1, ua2)
        return da
    ad = pa0 * q0 + pa1 * q1 + pa2 * q2
    disc = ad * ad - dd * aa
    if disc >= 0.0:
        sq = math.sqrt(disc)
        t1 = (-ad - sq) / dd
        t2 = (-ad + sq) / dd
        if t2 >= 0.0 and t1 <= 1.0:
            return 0.0
        if t2 < 0.0:  # the chord lies before a: f increases on [0, 1]
            if da < 0.0:
                da, _, _, _ = _ellipsoid_foot_outside(data, off, ua0, ua1, ua2)
            return da
        if db < 0.0:
            db, _, _, _ = _ellipsoid_foot_outside(data, off, ub0, ub1, ub2)
        return db
    v0 = ub0 - ua0
    v1 = ub1 - ua1
    v2 = ub2 - ua2
    fa, ga = _ellipsoid_line_slope(data, off, ua0, ua1, ua2, v0, v1, v2)
    if ga >= 0.0:
        return fa
    fb, gb = _ellipsoid_line_slope(data, off, ub0, ub1, ub2, v0, v1, v2)
    if gb <= 0.0:
        return fb
    lo = 0.0
    hi = 1.0
    glo = ga
    ghi = gb
    best = min(fa, fb)
    side = 0
    t_prev = -1.0
    for _ in range(_MAX_LINE_ITER):
        t = (lo * ghi - hi * glo) / (ghi - glo)
        if not (t > lo and t < hi):
            t = 0.5 * (lo + hi)
        f, g = _ellipsoid_line_slope(
            data, off, ua0 + t * v0, ua1 + t * v1, ua2 + t * v2, v0, v1, v2
        )
        if f < best:
            best = f
        if g == 0.0:
            break
        if g < 0.0:
            lo = t
            glo = g
            if side == -1:
                ghi *= 0.5  # Illinois: halve the weight of the end that stays
            side = -1
        else:
            hi = t
            ghi = g
            if side == 1:
                glo *= 0.5
            side = 1
        if abs(t - t_prev) <= 1e-12 or hi - lo <= 1e-13:
            break
        t_prev = t
    return best


@njit(cache=True)
def _ellipsoid_ray(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Smallest t >= 0 with o + t d ∈ E (d a unit vector), solved in the normalised
    frame where E is the unit ball (t is unchanged by the affine map); inf if none."""
    u0, u1, u2 = _ellipsoid_local(data, off, ox, oy, oz)
    m = off + 12
    w0 = data[m] * dx + data[m + 1] * dy + data[m + 2] * dz
    w1 = data[m + 3] * dx + data[m + 4] * dy + data[m + 5] * dz
    w2 = data[m + 6] * dx + data[m + 7] * dy + data[m + 8] * dz
    e0 = data[off + 9]
    e1 = data[off + 10]
    e2 = data[off + 11]
    p0 = u0 / e0
    p1 = u1 / e1
    p2 = u2 / e2
    q0 = w0 / e0
    q1 = w1 / e1
    q2 = w2 / e2
    c = p0 * p0 + p1 * p1 + p2 * p2 - 1.0
    if c <= 0.0:
        return 0.0
    b = p0 * q0 + p1 * q1 + p2 * q2
    if b >= 0.0:
        return np.inf
    a = q0 * q0 + q1 * q1 + q2 * q2
    disc = b * b - a * c
    if disc < 0.0:
        return np.inf
    q = -b + math.sqrt(disc)
    return c / q


# ----------------------------------------------------------------------------------
# polytope and box
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _box_foot(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """(d(p, B), Π(p, B)) for an axis-aligned box: the componentwise clamp; (0, p) inside."""
    qx = min(max(px, data[off + 6]), data[off + 9])
    qy = min(max(py, data[off + 7]), data[off + 10])
    qz = min(max(pz, data[off + 8]), data[off + 11])
    dx = px - qx
    dy = py - qy
    dz = pz - qz
    return math.sqrt(dx * dx + dy * dy + dz * dz), qx, qy, qz


@njit(cache=True)
def _poly_face_slack(data: np.ndarray, fo: int, px: float, py: float, pz: float) -> float:
    """n·p − b for the face at ``fo`` (> 0: p is strictly outside its halfspace)."""
    return data[fo] * px + data[fo + 1] * py + data[fo + 2] * pz - data[fo + 3]


@njit(cache=True)
def _poly_face_foot(
    data: np.ndarray, off: int, f: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """Squared distance from p to face f (a union of hull triangles) and a closest point."""
    nf = int(data[off + 12])
    nv = int(data[off + 13])
    fo = off + POLY_HEAD + FACE_W * f
    to = off + POLY_HEAD + FACE_W * nf + 3 * nv
    t0 = int(data[fo + 4])
    nt = int(data[fo + 5])
    best = np.inf
    qx = np.nan
    qy = np.nan
    qz = np.nan
    for t in range(t0, t0 + nt):
        o = to + TRI_W * t
        d2, x, y, z = _point_triangle(
            px,
            py,
            pz,
            data[o],
            data[o + 1],
            data[o + 2],
            data[o + 3],
            data[o + 4],
            data[o + 5],
            data[o + 6],
            data[o + 7],
            data[o + 8],
        )
        if d2 < best:
            best = d2
            qx = x
            qy = y
            qz = z
    return best, qx, qy, qz


@njit(cache=True)
def _poly_foot(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """(d(p, P), Π(p, P)) for a convex polytope; (0, p) inside.

    Every closed face lies in P, so min over faces of d(p, face) >= d(p, P); and the
    closest point Π lies on a face F that p sees (n_F·p > b_F): writing
    p − Π = Σ λ_F n_F over the faces active at Π, |p − Π|² > 0 forces some λ_F > 0
    with n_F·(p − Π) > 0.  Each face's slack n_F·p − b_F is a lower bound on d(p, P).
    So: the face of largest slack is tried first (when p projects inside it, its
    distance equals the lower bound and we stop), then the other visible faces whose
    slack is below the best distance so far.  Exact up to rounding.
    """
    nf = int(data[off + 12])
    fo0 = off + POLY_HEAD
    smax = -np.inf
    fm = 0
    for f in range(nf):
        s = _poly_face_slack(data, fo0 + FACE_W * f, px, py, pz)
        if s > smax:
            smax = s
            fm = f
    if smax <= 0.0:
        return 0.0, px, py, pz
    best, qx, qy, qz = _poly_face_foot(data, off, fm, px, py, pz)
    if math.sqrt(best) <= smax * (1.0 + 1e-12):
        return math.sqrt(best), qx, qy, qz
    for f in range(nf):
        if f == fm:
            continue
        s = _poly_face_slack(data, fo0 + FACE_W * f, px, py, pz)
        if s <= 0.0 or s * s >= best:
            continue
        d2, x, y, z = _poly_face_foot(data, off, f, px, py, pz)
        if d2 < best:
            best = d2
            qx = x
            qy = y
            qz = z
    return math.sqrt(best), qx, qy, qz


@njit(cache=True)
def _poly_foot_bounded(
    data: np.ndarray, off: int, px: float, py: float, pz: float, bound: float
) -> tuple[float, float, float, float]:
    """``_poly_foot`` when d(p, P) < bound; else some value >= bound (and NaN point),
    found as soon as a face slack (a lower bound on d) reaches the bound."""
    nf = int(data[off + 12])
    fo0 = off + POLY_HEAD
    for f in range(nf):
        s = _poly_face_slack(data, fo0 + FACE_W * f, px, py, pz)
        if s >= bound:
            return s, np.nan, np.nan, np.nan
    return _poly_foot(data, off, px, py, pz)


@njit(cache=True)
def _poly_segment_distance(
    data: np.ndarray,
    off: int,
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
    da: float,
    db: float,
) -> float:
    """d(Ls(a, b), P) for a convex polytope (or box), exact up to rounding.

    1. Clip the segment against every halfspace n·x <= b (Cyrus–Beck); a non-empty
       parameter interval means the segment meets P: distance 0.
    2. Otherwise f(t) = d(a + t(b − a), P) is convex.  Its minimum over [0, 1] is at an
       endpoint (d(a, P), d(b, P)), or at an interior t* with x* − q* ⟂ u = b − a,
       where it equals the distance from the line to P, i.e. the 2D distance from the
       projection of x* to the shadow of P on the plane ⟂ u.  The shadow's boundary is
       the projection of the silhouette edges (adjacent face normals n1, n2 with
       (n1·u)(n2·u) <= 0), so some silhouette edge e holds a point q* + s·u; if
       x* + s·u is still on the segment, d(Ls(a, b), e) attains the minimum, else the
       segment leaves through an endpoint at which f equals the minimum too.  So
       d = min(d(a, P), d(b, P), d(Ls(a, b), e) over silhouette edges e) — a few
       edges, about √(#faces).
    ``max_F min(slack_F(a), slack_F(b))`` is a lower bound that often ends the search
    at step 2 early.  ``da``, ``db`` are d(a, P), d(b, P) if known, else negative.
    """
    if da == 0.0 or db == 0.0:
        return 0.0
    nf = int(data[off + 12])
    nv = int(data[off + 13])
    nt = int(data[off + 14])
    ne = int(data[off + 15])
    fo0 = off + POLY_HEAD
    t0 = 0.0
    t1 = 1.0
    meets = True
    lb = 0.0
    for f in range(nf):
        fo = fo0 + FACE_W * f
        sa = _poly_face_slack(data, fo, ax, ay, az)
        sb = _poly_face_slack(data, fo, bx, by, bz)
        m = min(sa, sb)
        if m > lb:
            lb = m
        if sa > 0.0 and sb > 0.0:
            meets = False
        elif sa > 0.0:
            t = sa / (sa - sb)
            if t > t0:
                t0 = t
        elif sb > 0.0:
            t = sa / (sa - sb)
            if t < t1:
                t1 = t
    if meets and t0 <= t1:
        return 0.0
    if da < 0.0:
        if int(data[off]) == KIND_BOX:
            da, _, _, _ = _box_foot(data, off, ax, ay, az)
        else:
            da, _, _, _ = _poly_foot(data, off, ax, ay, az)
    if db < 0.0:
        if int(data[off]) == KIND_BOX:
            db, _, _, _ = _box_foot(data, off, bx, by, bz)
        else:
            db, _, _, _ = _poly_foot(data, off, bx, by, bz)
    best = min(da, db)
    if best <= lb * (1.0 + 1e-12):
        return best
    best2 = best * best
    ux = bx - ax
    uy = by - ay
    uz = bz - az
    eo0 = fo0 + FACE_W * nf + 3 * nv + TRI_W * nt
    for e in range(ne):
        eo = eo0 + EDGE_W * e
        fa = fo0 + FACE_W * int(data[eo + 6])
        fb = fo0 + FACE_W * int(data[eo + 7])
        ha = data[fa] * ux + data[fa + 1] * uy + data[fa + 2] * uz
        hb = data[fb] * ux + data[fb + 1] * uy + data[fb + 2] * uz
        if (ha > 0.0 and hb > 0.0) or (ha < 0.0 and hb < 0.0):
            continue  # not a silhouette edge
        d2 = _segment_segment_d2(
            ax,
            ay,
            az,
            bx,
            by,
            bz,
            data[eo],
            data[eo + 1],
            data[eo + 2],
            data[eo + 3],
            data[eo + 4],
            data[eo + 5],
        )
        if d2 < best2:
            best2 = d2
    return math.sqrt(best2)


@njit(cache=True)
def _box_ray(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Smallest t >= 0 with o + t d in the AABB (slab method); inf if none."""
    tn = 0.0
    tf = np.inf
    lo = data[off + 6]
    hi = data[off + 9]
    if dx == 0.0:
        if ox < lo or ox > hi:
            return np.inf
    else:
        ta = (lo - ox) / dx
        tb = (hi - ox) / dx
        if ta > tb:
            ta, tb = tb, ta
        tn = max(tn, ta)
        tf = min(tf, tb)
    lo = data[off + 7]
    hi = data[off + 10]
    if dy == 0.0:
        if oy < lo or oy > hi:
            return np.inf
    else:
        ta = (lo - oy) / dy
        tb = (hi - oy) / dy
        if ta > tb:
            ta, tb = tb, ta
        tn = max(tn, ta)
        tf = min(tf, tb)
    lo = data[off + 8]
    hi = data[off + 11]
    if dz == 0.0:
        if oz < lo or oz > hi:
            return np.inf
    else:
        ta = (lo - oz) / dz
        tb = (hi - oz) / dz
        if ta > tb:
            ta, tb = tb, ta
        tn = max(tn, ta)
        tf = min(tf, tb)
    if tn > tf:
        return np.inf
    return tn


@njit(cache=True)
def _poly_ray(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Smallest t >= 0 with o + t d ∈ P, clipping the ray by every halfspace; inf if none."""
    nf = int(data[off + 12])
    fo0 = off + POLY_HEAD
    tn = 0.0
    tf = np.inf
    for f in range(nf):
        fo = fo0 + FACE_W * f
        s = _poly_face_slack(data, fo, ox, oy, oz)
        den = data[fo] * dx + data[fo + 1] * dy + data[fo + 2] * dz
        if den == 0.0:
            if s > 0.0:
                return np.inf
            continue
        t = -s / den
        if den < 0.0:
            if t > tn:
                tn = t
        elif t < tf:
            tf = t
        if tn > tf:
            return np.inf
    return tn


@njit(cache=True)
def _poly_slacks(
    data: np.ndarray, off: int, ox: float, oy: float, oz: float, sl: np.ndarray, so: int
) -> None:
    """sl[so + f] = n_f·o − b_f for every face f: the per-origin part of ``_poly_ray``."""
    nf = int(data[off + 12])
    fo0 = off + POLY_HEAD
    for f in range(nf):
        sl[so + f] = _poly_face_slack(data, fo0 + FACE_W * f, ox, oy, oz)


@njit(cache=True)
def _poly_ray_slack(
    data: np.ndarray, off: int, sl: np.ndarray, so: int, dx: float, dy: float, dz: float
) -> float:
    """``_poly_ray`` from an origin whose face slacks are ``sl[so:so + nf]``.

    A face seen from the origin (slack > 0) that the ray does not approach
    (n·d >= 0) rejects the ray at once; otherwise the entry parameter is the largest
    s_f / (−n_f·d) over entering faces and the exit the smallest over leaving ones.
    """
    nf = int(data[off + 12])
    fo0 = off + POLY_HEAD
    tn = 0.0
    tf = np.inf
    for f in range(nf):
        fo = fo0 + FACE_W * f
        den = data[fo] * dx + data[fo + 1] * dy + data[fo + 2] * dz
        sf = sl[so + f]
        if den >= 0.0:
            if sf > 0.0:
                return np.inf
            if den > 0.0:
                t = -sf / den
                if t < tf:
                    tf = t
        elif sf > 0.0:
            t = sf / -den
            if t > tn:
                tn = t
    if tn > tf:
        return np.inf
    return tn


# ----------------------------------------------------------------------------------
# one record: distance, closest point, segment distance, ray, containment, support
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _rec_foot(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float]:
    """(d(p, O), Π(p, O)) for the obstacle record at ``off``; (0, p) inside O."""
    kind = int(data[off])
    if kind == KIND_SPHERE:
        return _sphere_foot(data, off, px, py, pz)
    if kind == KIND_ELLIPSOID:
        return _ellipsoid_foot(data, off, px, py, pz)
    if kind == KIND_BOX:
        return _box_foot(data, off, px, py, pz)
    return _poly_foot(data, off, px, py, pz)


@njit(cache=True)
def _rec_distance(data: np.ndarray, off: int, px: float, py: float, pz: float) -> float:
    """d(p, O) for the obstacle record at ``off`` (0 inside)."""
    kind = int(data[off])
    if kind == KIND_SPHERE:
        dx = px - data[off + 6]
        dy = py - data[off + 7]
        dz = pz - data[off + 8]
        d = math.sqrt(dx * dx + dy * dy + dz * dz) - data[off + 9]
        return d if d > 0.0 else 0.0
    if kind == KIND_ELLIPSOID:
        return _ellipsoid_distance(data, off, px, py, pz)
    if kind == KIND_BOX:
        d, _, _, _ = _box_foot(data, off, px, py, pz)
        return d
    d, _, _, _ = _poly_foot(data, off, px, py, pz)
    return d


@njit(cache=True)
def _rec_segment_distance(
    data: np.ndarray,
    off: int,
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
    da: float,
    db: float,
) -> float:
    """d(Ls(a, b), O): 0 when the segment meets O.  ``da``, ``db`` as known or < 0."""
    kind = int(data[off])
    if kind == KIND_SPHERE:
        d2, _, _, _ = _point_segment_d2(
            data[off + 6], data[off + 7], data[off + 8], ax, ay, az, bx, by, bz
        )
        d = math.sqrt(d2) - data[off + 9]
        return d if d > 0.0 else 0.0
    if kind == KIND_ELLIPSOID:
        return _ellipsoid_segment_distance(data, off, ax, ay, az, bx, by, bz, da, db)
    return _poly_segment_distance(data, off, ax, ay, az, bx, by, bz, da, db)


@njit(cache=True)
def _rec_ray(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Smallest t >= 0 with o + t d ∈ O (d a unit vector): 0 inside, inf if missed."""
    kind = int(data[off])
    if kind == KIND_SPHERE:
        return _sphere_ray(
            data[off + 6], data[off + 7], data[off + 8], data[off + 9], ox, oy, oz, dx, dy, dz
        )
    if kind == KIND_ELLIPSOID:
        return _ellipsoid_ray(data, off, ox, oy, oz, dx, dy, dz)
    if kind == KIND_BOX:
        return _box_ray(data, off, ox, oy, oz, dx, dy, dz)
    return _poly_ray(data, off, ox, oy, oz, dx, dy, dz)


@njit(cache=True)
def _rec_support(
    data: np.ndarray, off: int, ux: float, uy: float, uz: float
) -> tuple[float, float, float]:
    """A point s of O maximising u·s (the support point in direction u ≠ 0)."""
    kind = int(data[off])
    if kind == KIND_SPHERE:
        n = math.sqrt(ux * ux + uy * uy + uz * uz)
        r = data[off + 9] / n
        return data[off + 6] + r * ux, data[off + 7] + r * uy, data[off + 8] + r * uz
    if kind == KIND_ELLIPSOID:
        m = off + 12
        w0 = data[m] * ux + data[m + 1] * uy + data[m + 2] * uz
        w1 = data[m + 3] * ux + data[m + 4] * uy + data[m + 5] * uz
        w2 = data[m + 6] * ux + data[m + 7] * uy + data[m + 8] * uz
        e0 = data[off + 9]
        e1 = data[off + 10]
        e2 = data[off + 11]
        h = math.sqrt((e0 * w0) ** 2 + (e1 * w1) ** 2 + (e2 * w2) ** 2)
        return _ellipsoid_world(data, off, e0 * e0 * w0 / h, e1 * e1 * w1 / h, e2 * e2 * w2 / h)
    if kind == KIND_BOX:
        sx = data[off + 9] if ux >= 0.0 else data[off + 6]
        sy = data[off + 10] if uy >= 0.0 else data[off + 7]
        sz = data[off + 11] if uz >= 0.0 else data[off + 8]
        return sx, sy, sz
    nf = int(data[off + 12])
    nv = int(data[off + 13])
    vo = off + POLY_HEAD + FACE_W * nf
    best = -np.inf
    k = 0
    for i in range(nv):
        o = vo + 3 * i
        h = ux * data[o] + uy * data[o + 1] + uz * data[o + 2]
        if h > best:
            best = h
            k = o
    return data[k], data[k + 1], data[k + 2]


# ----------------------------------------------------------------------------------
# workspace: O_0 = closure(R³ ∖ W), W a sphere or box record
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _ws_tol(data: np.ndarray, off: int, px: float, py: float, pz: float) -> float:
    return TIE_RTOL * max(1.0, math.sqrt(px * px + py * py + pz * pz), data[off + 5])


@njit(cache=True)
def _ws_closest(
    data: np.ndarray, off: int, px: float, py: float, pz: float
) -> tuple[float, float, float, float, int]:
    """(d(p, O_0), Π(p, O_0), count); (0, p, 1) outside the interior of W.

    From inside, closest points of ∂W can tie: the centre of a cube has six, the
    centre of a spherical W a continuum (count ``COUNT_CONTINUUM``).  Faces within
    1e-9·max(1, |p|, size) of the minimum count as ties.
    """
    if int(data[off]) == KIND_SPHERE:
        cx = data[off + 6]
        cy = data[off + 7]
        cz = data[off + 8]
        r = data[off + 9]
        dx = px - cx
        dy = py - cy
        dz = pz - cz
        q = math.sqrt(dx * dx + dy * dy + dz * dz)
        if q >= r:
            return 0.0, px, py, pz, 1
        if q == 0.0:
            return r, cx + r, cy, cz, COUNT_CONTINUUM
        s = r / q
        return r - q, cx + s * dx, cy + s * dy, cz + s * dz, 1
    best = np.inf
    k = 0
    for i in range(6):
        ax = i % 3
        c = px if ax == 0 else (py if ax == 1 else pz)
        g = c - data[off + 6 + ax] if i < 3 else data[off + 9 + ax] - c
        if g < best:
            best = g
            k = i
    if best <= 0.0:
        return 0.0, px, py, pz, 1
    tol = _ws_tol(data, off, px, py, pz)
    cnt = 0
    for i in range(6):
        ax = i % 3
        c = px if ax == 0 else (py if ax == 1 else pz)
        g = c - data[off + 6 + ax] if i < 3 else data[off + 9 + ax] - c
        if g <= best + tol:
            cnt += 1
    qx, qy, qz = px, py, pz
    ax = k % 3
    v = data[off + 6 + ax] if k < 3 else data[off + 9 + ax]
    if ax == 0:
        qx = v
    elif ax == 1:
        qy = v
    else:
        qz = v
    return best, qx, qy, qz, cnt


@njit(cache=True)
def _ws_distance(data: np.ndarray, off: int, px: float, py: float, pz: float) -> float:
    """d(p, O_0): distance to ∂W from inside W, 0 outside."""
    if int(data[off]) == KIND_SPHERE:
        dx = px - data[off + 6]
        dy = py - data[off + 7]
        dz = pz - data[off + 8]
        d = data[off + 9] - math.sqrt(dx * dx + dy * dy + dz * dz)
        return d if d > 0.0 else 0.0
    d = min(
        px - data[off + 6],
        py - data[off + 7],
        pz - data[off + 8],
        data[off + 9] - px,
        data[off + 10] - py,
        data[off + 11] - pz,
    )
    return d if d > 0.0 else 0.0


@njit(cache=True)
def _ws_ray(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
) -> float:
    """Distance along the unit direction d from o to the first point of O_0: the exit
    from W (0 when o is not in the interior of W)."""
    if int(data[off]) == KIND_SPHERE:
        qx = ox - data[off + 6]
        qy = oy - data[off + 7]
        qz = oz - data[off + 8]
        r = data[off + 9]
        c = qx * qx + qy * qy + qz * qz - r * r
        if c >= 0.0:
            return 0.0
        b = qx * dx + qy * dy + qz * dz
        disc = b * b - c  # > 0 since c < 0
        sq = math.sqrt(disc)
        if b <= 0.0:
            return sq - b
        return -c / (b + sq)
    lx = data[off + 6]
    ly = data[off + 7]
    lz = data[off + 8]
    hx = data[off + 9]
    hy = data[off + 10]
    hz = data[off + 11]
    if not (lx < ox < hx and ly < oy < hy and lz < oz < hz):
        return 0.0
    tf = np.inf
    if dx > 0.0:
        tf = (hx - ox) / dx
    elif dx < 0.0:
        tf = (lx - ox) / dx
    if dy > 0.0:
        tf = min(tf, (hy - oy) / dy)
    elif dy < 0.0:
        tf = min(tf, (ly - oy) / dy)
    if dz > 0.0:
        tf = min(tf, (hz - oz) / dz)
    elif dz < 0.0:
        tf = min(tf, (lz - oz) / dz)
    return tf


# ----------------------------------------------------------------------------------
# GJK distance between two convex records (not a hot path)
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _simplex_closest(w: np.ndarray, k: int, lam: np.ndarray) -> tuple[float, float, float, int]:
    """Closest point to the origin of conv(w[0..k)), k <= 4, by subset enumeration.

    For every subset S the closest point of its affine hull is solved from the normal
    equations; the answer is the candidate of smallest norm among those with all
    barycentric weights >= 0 (the true closest point is one of them, and every such
    candidate lies in the hull).  Writes the weights into ``lam`` (0 off the support)
    and returns (v, mask of the support set).
    """
    best = np.inf
    bx = 0.0
    by = 0.0
    bz = 0.0
    bmask = 0
    g = np.empty((3, 3))
    rhs = np.empty(3)
    mu = np.empty(3)
    lam_try = np.empty(4)
    idx = np.empty(4, dtype=np.int64)
    for mask in range(1, 1 << k):
        m = 0
        for i in range(k):
            if mask & (1 << i):
                idx[m] = i
                m += 1
        i0 = idx[0]
        ok = True
        if m == 1:
            lam_try[:] = 0.0
            lam_try[i0] = 1.0
        else:
            nm = m - 1
            scale = 0.0
            for r in range(nm):
                er = idx[r + 1]
                for c in range(nm):
                    ec = idx[c + 1]
                    s = 0.0
                    for a in range(3):
                        s += (w[er, a] - w[i0, a]) * (w[ec, a] - w[i0, a])
                    g[r, c] = s
                s = 0.0
                for a in range(3):
                    s -= (w[er, a] - w[i0, a]) * w[i0, a]
                rhs[r] = s
                scale = max(scale, g[r, r])
            # Gaussian elimination with partial pivoting on the nm × nm system
            for c in range(nm):
                p = c
                for r in range(c + 1, nm):
                    if abs(g[r, c]) > abs(g[p, c]):
                        p = r
                if abs(g[p, c]) <= 1e-13 * scale:
                    ok = False
                    break
                if p != c:
                    for cc in range(nm):
                        tmp = g[c, cc]
                        g[c, cc] = g[p, cc]
                        g[p, cc] = tmp
                    tmp = rhs[c]
                    rhs[c] = rhs[p]
                    rhs[p] = tmp
                for r in range(c + 1, nm):
                    fct = g[r, c] / g[c, c]
                    for cc in range(c, nm):
                        g[r, cc] -= fct * g[c, cc]
                    rhs[r] -= fct * rhs[c]
            if not ok:
                continue
            for r in range(nm - 1, -1, -1):
                s = rhs[r]
                for cc in range(r + 1, nm):
                    s -= g[r, cc] * mu[cc]
                mu[r] = s / g[r, r]
            lam_try[:] = 0.0
            l0 = 1.0
            for r in range(nm):
                lam_try[idx[r + 1]] = mu[r]
                l0 -= mu[r]
            lam_try[i0] = l0
            for r in range(m):
                if lam_try[idx[r]] < 0.0:
                    ok = False
            if not ok:
                continue
        vx = 0.0
        vy = 0.0
        vz = 0.0
        for i in range(k):
            vx += lam_try[i] * w[i, 0]
            vy += lam_try[i] * w[i, 1]
            vz += lam_try[i] * w[i, 2]
        n2 = vx * vx + vy * vy + vz * vz
        if n2 < best:
            best = n2
            bx = vx
            by = vy
            bz = vz
            bmask = mask
            lam[:k] = lam_try[:k]
    return bx, by, bz, bmask


@njit(cache=True)
def _gjk(
    da: np.ndarray, oa: int, db: np.ndarray, ob: int, rtol: float
) -> tuple[float, float, float, float, float, float, float, float]:
    """GJK distance between two convex records with exact support functions.

    Minimises |z| over the Minkowski difference C = A − B.  Each iteration returns an
    upper bound |v| (v ∈ C, realised by points of A and B) and a lower bound
    v̂·w, w = argmin_{z ∈ C} z·v̂ (the separating plane ⟂ v certifies it); the loop ends
    when upper − lower <= rtol·scale, when the support point brings no progress, or
    when the simplex swallows the origin (distance 0).
    Returns (upper, lower, closest point on A (3), closest point on B (3)).
    """
    scale = max(1.0, da[oa + 5], db[ob + 5])
    tol = rtol * scale
    w = np.zeros((4, 3))
    pa = np.zeros((4, 3))
    pb = np.zeros((4, 3))
    lam = np.zeros(4)
    vx = da[oa + 1] - db[ob + 1]
    vy = da[oa + 2] - db[ob + 2]
    vz = da[oa + 3] - db[ob + 3]
    if vx * vx + vy * vy + vz * vz == 0.0:
        vx = 1.0
    ax, ay, az = _rec_support(da, oa, -vx, -vy, -vz)
    bx, by, bz = _rec_support(db, ob, vx, vy, vz)
    w[0, 0] = ax - bx
    w[0, 1] = ay - by
    w[0, 2] = az - bz
    pa[0, 0] = ax
    pa[0, 1] = ay
    pa[0, 2] = az
    pb[0, 0] = bx
    pb[0, 1] = by
    pb[0, 2] = bz
    lam[0] = 1.0
    k = 1
    vx = w[0, 0]
    vy = w[0, 1]
    vz = w[0, 2]
    lower = -np.inf
    for _ in range(_GJK_MAX_ITER):
        vn = math.sqrt(vx * vx + vy * vy + vz * vz)
        if vn <= 1e-15 * scale:
            vn = 0.0
            break
        ax, ay, az = _rec_support(da, oa, -vx, -vy, -vz)
        bx, by, bz = _rec_support(db, ob, vx, vy, vz)
        wx = ax - bx
        wy = ay - by
        wz = az - bz
        lb = (wx * vx + wy * vy + wz * vz) / vn
        if lb > lower:
            lower = lb
        if vn - lower <= tol:
            break
        dup = False
        for i in range(k):
            if w[i, 0] == wx and w[i, 1] == wy and w[i, 2] == wz:
                dup = True
        if dup:
            break
        w[k, 0] = wx
        w[k, 1] = wy
        w[k, 2] = wz
        pa[k, 0] = ax
        pa[k, 1] = ay
        pa[k, 2] = az
        pb[k, 0] = bx
        pb[k, 1] = by
        pb[k, 2] = bz
        k += 1
        nx, ny, nz, mask = _simplex_closest(w, k, lam)
        if nx * nx + ny * ny + nz * nz >= vn * vn:
            # no progress (rounding): keep the previous simplex and stop
            k -= 1
            break
        vx = nx
        vy = ny
        vz = nz
        # compact the simplex to its support set
        m = 0
        for i in range(k):
            if mask & (1 << i):
                for a in range(3):
                    w[m, a] = w[i, a]
                    pa[m, a] = pa[i, a]
                    pb[m, a] = pb[i, a]
                lam[m] = lam[i]
                m += 1
        k = m
        if k == 4:
            vx = 0.0
            vy = 0.0
            vz = 0.0
    vn = math.sqrt(vx * vx + vy * vy + vz * vz)
    qa = np.zeros(3)
    qb = np.zeros(3)
    for i in range(k):
        for a in range(3):
            qa[a] += lam[i] * pa[i, a]
            qb[a] += lam[i] * pb[i, a]
    if vn == 0.0:
        lower = 0.0
    return vn, min(max(lower, 0.0), vn), qa[0], qa[1], qa[2], qb[0], qb[1], qb[2]


# ----------------------------------------------------------------------------------
# entry points outside the scene kernels
# ----------------------------------------------------------------------------------
# A shape answers its own queries through the scene kernels, on a one-obstacle scene
# (fewer compiled entry points: numba compiles each with its whole call tree).


@njit(cache=True)
def gjk_distance(
    rec_a: np.ndarray, rec_b: np.ndarray, rtol: float
) -> tuple[float, float, float, float, float, float, float, float]:
    """(upper, lower, Π on A, Π on B): GJK bounds on d(A, B).

    Not a hot path, so compiled lazily at its first call (then cached on disk).
    """
    return _gjk(rec_a, 0, rec_b, 0, rtol)


@njit(cache=True)
def workspace_closest(
    rec: np.ndarray, px: float, py: float, pz: float
) -> tuple[float, float, float, float, int]:
    """(d(p, O_0), Π(p, O_0), count) for the workspace record W."""
    return _ws_closest(rec, 0, px, py, pz)


# ----------------------------------------------------------------------------------
# scene kernels (the hot path)
# ----------------------------------------------------------------------------------


@njit(cache=True)
def _nearest(
    data: np.ndarray, px: float, py: float, pz: float
) -> tuple[int, float, float, float, float]:
    """(k, d(p, O_k), Π(p, O_k)) for the nearest obstacle; ties go to the lowest index.

    Bounding spheres order and prune the search: the obstacle of smallest lower bound
    |p − c_i| − ρ_i is evaluated first, then only those whose lower bound is below the
    best distance so far (polytopes stop as soon as a face slack, also a lower bound,
    reaches it).  Inside an obstacle: d = 0 and Π = p.
    """
    n = int(data[0])
    first = 0
    lbmin = np.inf
    for i in range(n):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        dz = pz - data[off + 3]
        lb = math.sqrt(dx * dx + dy * dy + dz * dz) - data[off + 4]
        if lb < lbmin:
            lbmin = lb
            first = i
    off = int(data[2 + first])
    best, cx, cy, cz = _rec_foot(data, off, px, py, pz)
    k = first
    for i in range(n):
        if i == first:
            continue
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        dz = pz - data[off + 3]
        lb = math.sqrt(dx * dx + dy * dy + dz * dz) - data[off + 4]
        if lb > best or (lb == best and i > k):
            continue
        kind = int(data[off])
        if kind == KIND_POLYTOPE:
            bound = best if i > k else np.nextafter(best, np.inf)
            d, x, y, z = _poly_foot_bounded(data, off, px, py, pz, bound)
        else:
            d, x, y, z = _rec_foot(data, off, px, py, pz)
        if d < best or (d == best and i < k):
            best = d
            cx = x
            cy = y
            cz = z
            k = i
    return k, best, cx, cy, cz


@njit(cache=True)
def _observe(
    data: np.ndarray, px: float, py: float, pz: float
) -> tuple[int, float, float, float, float, int, float]:
    n = int(data[0])
    if n == 0:
        return -1, np.inf, np.nan, np.nan, np.nan, 0, np.inf
    k, d, cx, cy, cz = _nearest(data, px, py, pz)
    if d == 0.0:
        return k, 0.0, px, py, pz, 1, 0.0
    off = int(data[2 + k])
    sd = _rec_segment_distance(data, off, px, py, pz, 0.0, 0.0, 0.0, d, data[2 + n + k])
    return k, d, cx, cy, cz, 1, sd


@njit(cache=True)
def scene_observe(
    data: np.ndarray, px: float, py: float, pz: float
) -> tuple[int, float, float, float, float, int, float]:
    """(k, d(p, O_k), Π(p, O_k), count, d(Ls(p, 0), O_k)) for the nearest obstacle k."""
    return _observe(data, px, py, pz)


@njit(cache=True)
def scene_clearance(data: np.ndarray, px: float, py: float, pz: float) -> float:
    """min(d(p, O_W) over the obstacles, d(p, O_0))."""
    best = np.inf
    if int(data[0]) > 0:
        _, best, _, _, _ = _nearest(data, px, py, pz)
    wo = int(data[1])
    if wo >= 0:
        w = _ws_distance(data, wo, px, py, pz)
        if w < best:
            best = w
    return best


@njit(cache=True)
def scene_workspace_distance(data: np.ndarray, px: float, py: float, pz: float) -> float:
    """d(p, O_0); inf when the scene has no workspace."""
    wo = int(data[1])
    if wo < 0:
        return np.inf
    return _ws_distance(data, wo, px, py, pz)


@njit(cache=True)
def scene_distances(data: np.ndarray, px: float, py: float, pz: float, out: np.ndarray) -> None:
    """out[i] = d(p, O_i) for every obstacle."""
    n = int(data[0])
    for i in range(n):
        out[i] = _rec_distance(data, int(data[2 + i]), px, py, pz)


@njit(cache=True)
def scene_closest(
    data: np.ndarray, i: int, px: float, py: float, pz: float
) -> tuple[float, float, float, int]:
    """(Π(p, O_i), count) for obstacle i (count is 1: obstacles are convex)."""
    _, cx, cy, cz = _rec_foot(data, int(data[2 + i]), px, py, pz)
    return cx, cy, cz, 1


@njit(cache=True)
def scene_segment_distance(
    data: np.ndarray, i: int, ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> float:
    """d(Ls(a, b), O_i) for obstacle i."""
    return _rec_segment_distance(data, int(data[2 + i]), ax, ay, az, bx, by, bz, -1.0, -1.0)


@njit(cache=True)
def scene_observe_many(
    data: np.ndarray,
    pts: np.ndarray,
    k_out: np.ndarray,
    d_out: np.ndarray,
    cx_out: np.ndarray,
    cy_out: np.ndarray,
    cz_out: np.ndarray,
    cnt_out: np.ndarray,
    sd_out: np.ndarray,
) -> None:
    """``scene_observe`` at every row of ``pts``, written into the output arrays."""
    for j in range(pts.shape[0]):
        k, d, cx, cy, cz, cnt, sd = _observe(data, pts[j, 0], pts[j, 1], pts[j, 2])
        k_out[j] = k
        d_out[j] = d
        cx_out[j] = cx
        cy_out[j] = cy
        cz_out[j] = cz
        cnt_out[j] = cnt
        sd_out[j] = sd


@njit(cache=True)
def _ray_one(
    data: np.ndarray,
    off: int,
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
    best: float,
    max_range: float,
    sl: np.ndarray,
    so: int,
) -> float:
    """min(best, first hit of O along the unit ray), skipping the exact test when the
    ray misses O's bounding sphere or enters it beyond min(best, max_range).  For a
    polytope, ``sl[so:]`` holds the face slacks of the origin (``_poly_slacks``)."""
    qx = data[off + 1] - ox
    qy = data[off + 2] - oy
    qz = data[off + 3] - oz
    rho = data[off + 4]
    b = qx * dx + qy * dy + qz * dz
    q2 = qx * qx + qy * qy + qz * qz
    r2 = rho * rho
    if q2 > r2:
        if b < 0.0:
            return best
        h2 = q2 - b * b
        if h2 > r2:
            return best
        cut = best if best < max_range else max_range
        if b - math.sqrt(r2 - h2) > cut:
            return best
    if int(data[off]) == KIND_POLYTOPE:
        t = _poly_ray_slack(data, off, sl, so, dx, dy, dz)
    else:
        t = _rec_ray(data, off, ox, oy, oz, dx, dy, dz)
    return t if t < best else best


@njit(cache=True)
def _ray_cast(
    data: np.ndarray,
    px: float,
    py: float,
    pz: float,
    dirs: np.ndarray,
    max_range: float,
    out: np.ndarray,
) -> int:
    n = int(data[0])
    nr = dirs.shape[0]
    bad = 0
    active = np.empty(n, dtype=np.int64)
    slo = np.empty(n, dtype=np.int64)
    na = 0
    tot = 0
    for i in range(n):
        off = int(data[2 + i])
        dx = px - data[off + 1]
        dy = py - data[off + 2]
        dz = pz - data[off + 3]
        if math.sqrt(dx * dx + dy * dy + dz * dz) - data[off + 4] <= max_range:
            active[na] = off
            slo[na] = tot
            if int(data[off]) == KIND_POLYTOPE:
                tot += int(data[off + 12])
            na += 1
    sl = np.empty(tot)
    for a in range(na):
        if int(data[active[a]]) == KIND_POLYTOPE:
            _poly_slacks(data, active[a], px, py, pz, sl, slo[a])
    wo = int(data[1])
    for j in range(nr):
        dx = dirs[j, 0]
        dy = dirs[j, 1]
        dz = dirs[j, 2]
        ln = math.sqrt(dx * dx + dy * dy + dz * dz)
        if not (ln > 0.0 and ln < np.inf):
            out[j] = np.nan
            bad += 1
            continue
        dx /= ln
        dy /= ln
        dz /= ln
        best = np.inf
        if wo >= 0:
            best = _ws_ray(data, wo, px, py, pz, dx, dy, dz)
        for a in range(na):
            best = _ray_one(data, active[a], px, py, pz, dx, dy, dz, best, max_range, sl, slo[a])
        out[j] = best if best <= max_range else np.inf
    return bad


@njit(cache=True)
def scene_ray_cast(
    data: np.ndarray,
    px: float,
    py: float,
    pz: float,
    dirs: np.ndarray,
    max_range: float,
    out: np.ndarray,
) -> int:
    """out[j] = distance along dirs[j] (normalised here) to the first point of O_W ∪ O_0,
    inf beyond max_range; returns the number of zero or non-finite directions (their
    entries are NaN)."""
    return _ray_cast(data, px, py, pz, dirs, max_range, out)


@njit(cache=True)
def _ray_run(
    data: np.ndarray,
    off: int,
    px: float,
    py: float,
    pz: float,
    dirs: np.ndarray,
    r0: int,
    r1: int,
    best: np.ndarray,
    max_range: float,
    sl: np.ndarray,
) -> None:
    """best[r] = min(best[r], hit of the record at ``off``) for beams r0 <= r < r1."""
    for r in range(r0, r1):
        best[r] = _ray_one(
            data, off, px, py, pz, dirs[r, 0], dirs[r, 1], dirs[r, 2], best[r], max_range, sl, 0
        )


@njit(cache=True)
def _wrap_pi(a: float) -> float:
    """a mapped into [−π, π)."""
    two = 2.0 * math.pi
    a = a - two * math.floor((a + math.pi) / two)
    return a


@njit(cache=True)
def scene_ray_cast_grid(
    data: np.ndarray,
    px: float,
    py: float,
    pz: float,
    dirs: np.ndarray,
    az0: float,
    daz: float,
    n_az: int,
    elev: np.ndarray,
    max_range: float,
    out: np.ndarray,
) -> int:
    """``scene_ray_cast`` for a spherical grid of unit directions, visiting per shape only
    the beams inside its angular window.

    ``dirs[i * n_az + j]`` is the unit vector at elevation ``elev[i]`` (ascending) and
    azimuth ``az0 + j * daz``.  The bounding sphere (centre c, radius ρ) of a shape at
    distance D > ρ is seen within the cone of half-angle α = asin(ρ / D) around c − p:
    elevations within α of its elevation φ and, unless the cone reaches a pole,
    azimuths within asin(sin α / cos φ) of its azimuth.  Windows are widened by one
    beam; beams inside them still pass the per-ray bounding-sphere test.
    """
    nr = dirs.shape[0]
    n_el = elev.shape[0]
    best = out
    wo = int(data[1])
    for j in range(nr):
        best[j] = np.inf
        if wo >= 0:
            best[j] = _ws_ray(data, wo, px, py, pz, dirs[j, 0], dirs[j, 1], dirs[j, 2])
    n = int(data[0])
    half = 0.5 * math.pi
    mf = 1
    for i in range(n):
        off = int(data[2 + i])
        if int(data[off]) == KIND_POLYTOPE:
            mf = max(mf, int(data[off + 12]))
    sl = np.empty(mf)
    for i in range(n):
        off = int(data[2 + i])
        qx = data[off + 1] - px
        qy = data[off + 2] - py
        qz = data[off + 3] - pz
        rho = data[off + 4]
        dist = math.sqrt(qx * qx + qy * qy + qz * qz)
        if dist - rho > max_range:
            continue
        if int(data[off]) == KIND_POLYTOPE:
            _poly_slacks(data, off, px, py, pz, sl, 0)
        if dist <= rho * (1.0 + 1e-9) + 1e-12:
            _ray_run(data, off, px, py, pz, dirs, 0, nr, best, max_range, sl)
            continue
        alpha = math.asin(min(1.0, rho / dist))
        phi = math.asin(max(-1.0, min(1.0, qz / dist)))
        margin_el = 1e-9
        lo_el = phi - alpha - margin_el
        hi_el = phi + alpha + margin_el
        full_az = lo_el <= -half or hi_el >= half or n_az == 1
        beta = 0.0
        theta = 0.0
        if not full_az:
            beta = math.asin(min(1.0, math.sin(alpha) / math.cos(phi)))
            theta = math.atan2(qy, qx)
        for ie in range(n_el):
            e = elev[ie]
            # widen by one beam in elevation
            e_prev = elev[ie - 1] if ie > 0 else e
            e_next = elev[ie + 1] if ie + 1 < n_el else e
            if e_next < lo_el or e_prev > hi_el:
                continue
            base = ie * n_az
            if full_az:
                _ray_run(data, off, px, py, pz, dirs, base, base + n_az, best, max_range, sl)
                continue
            rel = _wrap_pi(theta - az0)
            for shift in range(-1, 2):
                c = rel + shift * 2.0 * math.pi
                jlo = int(np.floor((c - beta) / daz)) - 1
                jhi = int(np.ceil((c + beta) / daz)) + 1
                if jlo < 0:
                    jlo = 0
                if jhi > n_az - 1:
                    jhi = n_az - 1
                _ray_run(
                    data, off, px, py, pz, dirs, base + jlo, base + jhi + 1, best, max_range, sl
                )
    for j in range(nr):
        if best[j] > max_range:
            out[j] = np.inf
    return 0
