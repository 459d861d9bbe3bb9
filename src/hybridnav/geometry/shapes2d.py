"""2D obstacle shapes and the bounded workspace, with exact distance queries.

Notation is the thesis's: d(p, A) is the distance from p to the closed set A (0 inside),
Π(p, A) a closest point of A to p, D_r(A) = {q : d(q, A) <= r} the r-dilation, Ls(p, q)
the segment joining p and q, O_0 = closure(R^2 \\ W) the complement of a bounded
workspace W.

Each shape is an immutable, hashable frozen dataclass.  Its exact queries (distance,
projection with a count of distinct closest points, segment distance, containment) run
in the numba kernels of :mod:`hybridnav.geometry._kernels2d` on a packed record that the
shape builds once; shapely is used to validate polygons and to build plots and
dilations, never to answer the exact queries.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import TypeAlias

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely.geometry.base import BaseGeometry
from shapely.validation import explain_validity

import hybridnav.geometry._kernels2d as _k

FloatArray: TypeAlias = NDArray[np.float64]

__all__ = [
    "Box",
    "Disk",
    "Ellipse",
    "Polygon",
    "Shape2D",
    "Workspace",
    "shape_distance",
    "workspace_distance_to",
]

_ELLIPSE_MIN_VERTICES = 256


# ----------------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------------


def _xy(p: ArrayLike, name: str = "p") -> tuple[float, float]:
    """A point given as any 2-sequence, as two Python floats."""
    a = np.asarray(p, dtype=np.float64)
    if a.shape != (2,):
        raise ValueError(f"{name} must be a point (x, y), got an array of shape {a.shape}")
    return float(a[0]), float(a[1])


def _finite_vec2(v: ArrayLike, name: str) -> tuple[float, float]:
    try:
        x, y = _xy(v, name)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a finite 2-vector (x, y): {exc}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"{name} must be finite, got ({x}, {y})")
    return x, y


def _finite_positive(v: object, name: str) -> float:
    try:
        x = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(x) or x <= 0.0:
        raise ValueError(f"{name} must be finite and > 0, got {x}")
    return x


def _readonly(a: FloatArray) -> FloatArray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _polygon_record(verts: FloatArray, convex: bool) -> FloatArray:
    """Pack a counter-clockwise vertex array into a polygon record (see _kernels2d)."""
    xmin, ymin = verts.min(axis=0)
    xmax, ymax = verts.max(axis=0)
    bcx = 0.5 * (xmin + xmax)
    bcy = 0.5 * (ymin + ymax)
    brad = float(np.max(np.hypot(verts[:, 0] - bcx, verts[:, 1] - bcy)))
    size = max(xmax - xmin, ymax - ymin)
    head = [
        float(_k.KIND_POLYGON),
        bcx,
        bcy,
        brad * (1.0 + 1e-12),
        size,
        float(len(verts)),
        1.0 if convex else 0.0,
    ]
    return _readonly(np.concatenate([np.array(head), verts.ravel()]))


def _signed_area(v: FloatArray) -> float:
    x = v[:, 0]
    y = v[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _is_convex_ccw(v: FloatArray) -> bool:
    """All turns of a counter-clockwise vertex loop are left turns (collinear allowed)."""
    e = np.roll(v, -1, axis=0) - v
    f = np.roll(e, -1, axis=0)
    cross = e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]
    scale = np.hypot(e[:, 0], e[:, 1]) * np.hypot(f[:, 0], f[:, 1])
    return bool(np.all(cross >= -1e-12 * scale))


def _arclength_points(loop: FloatArray, n: int) -> FloatArray:
    """n points evenly spaced by arc length along the closed vertex loop."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    closed = np.vstack([loop, loop[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.linspace(0.0, cum[-1], n, endpoint=False)
    x = np.interp(s, cum, closed[:, 0])
    y = np.interp(s, cum, closed[:, 1])
    return np.column_stack([x, y])


class _Obstacle:
    """Exact queries shared by every obstacle shape, answered from its packed record."""

    _rec: FloatArray

    def distance(self, p: ArrayLike) -> float:
        """d(p, O): Euclidean distance from p to the closed set O, 0 inside."""
        x, y = _xy(p)
        return float(_k.shape_distance_point(self._rec, x, y))

    def closest_point(self, p: ArrayLike) -> tuple[FloatArray, int]:
        """(Π(p, O), number of distinct closest points).

        From outside a convex shape the count is always 1.  For a non-convex polygon
        boundary points within ``tol = 1e-9 * max(1, |p|, size)`` of the minimal
        distance tie, and tied points joined along the boundary within that band (in
        particular a vertex shared by two edges) count once.  A point inside O gives
        (p, 1) (distance 0).
        """
        x, y = _xy(p)
        _, cx, cy, cnt = _k.shape_closest(self._rec, x, y)
        return np.array([cx, cy]), int(cnt)

    def segment_distance(self, a: ArrayLike, b: ArrayLike) -> float:
        """d(Ls(a, b), O): 0 if the segment meets O (crosses it or lies inside)."""
        ax, ay = _xy(a, "a")
        bx, by = _xy(b, "b")
        return float(_k.shape_segment_distance(self._rec, ax, ay, bx, by))

    def contains(self, p: ArrayLike) -> bool:
        """p ∈ O (O closed; boundary tolerance 1e-12 * max(1, |p|, size))."""
        x, y = _xy(p)
        return bool(_k.shape_contains(self._rec, x, y))

    @property
    def size(self) -> float:
        """The length scale used in tolerances: the larger side of the bounding box of a
        polygon or box, the diameter 2R of a disk, the major axis 2a of an ellipse."""
        return float(self._rec[4])


# ----------------------------------------------------------------------------------
# shapes
# ----------------------------------------------------------------------------------


_GEOS_POINT = re.compile(r"\[\s*(\S+)\s+(\S+)\s*\]")


def _not_simple(ring: shapely.Polygon) -> str:
    """Why a polygon is refused, in our words: GEOS's "Self-intersection[4 -3]" becomes
    "the boundary crosses itself near (4, -3)"."""
    reason = explain_validity(ring)
    m = _GEOS_POINT.search(reason)
    where = f" near ({float(m.group(1)) + 0.0:.4g}, {float(m.group(2)) + 0.0:.4g})" if m else ""
    return (
        f"polygon must be simple: the boundary crosses or touches itself{where} (list the "
        "vertices in order round the boundary, with no edge meeting another)"
    )


@dataclass(frozen=True, init=False)
class Polygon(_Obstacle):
    """A simple polygon O (convex or not), stored counter-clockwise.

    Any orientation is accepted; a repeated closing vertex and consecutive duplicates
    are dropped.  Self-intersecting, degenerate (zero area) or < 3-vertex inputs raise
    ``ValueError``.
    """

    vertices: tuple[tuple[float, float], ...]
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, vertices: ArrayLike) -> None:
        object.__setattr__(self, "vertices", _clean_vertices(vertices))
        self.__post_init__()

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=np.float64)
        ring = shapely.Polygon(v)
        if not ring.is_valid or not ring.exterior.is_simple:
            raise ValueError(_not_simple(ring))
        area = _signed_area(v)
        if area == 0.0 or ring.area <= 0.0:
            raise ValueError("polygon must have non-zero area")
        if area < 0.0:
            v = v[::-1].copy()
            object.__setattr__(self, "vertices", tuple((float(x), float(y)) for x, y in v))
        object.__setattr__(self, "_rec", _polygon_record(v, _is_convex_ccw(v)))

    @property
    def vertex_array(self) -> FloatArray:
        """The vertices as a read-only (n, 2) array, counter-clockwise."""
        return self._rec[7:].reshape(-1, 2)

    @property
    def is_convex(self) -> bool:
        """True when every interior angle is at most π."""
        return bool(self._rec[6] != 0.0)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax)."""
        v = self.vertex_array
        return (
            float(v[:, 0].min()),
            float(v[:, 1].min()),
            float(v[:, 0].max()),
            float(v[:, 1].max()),
        )

    def translated(self, v: ArrayLike) -> Polygon:
        """The polygon moved by the vector v."""
        dx, dy = _finite_vec2(v, "v")
        return Polygon(self.vertex_array + np.array([dx, dy]))

    def to_shapely(self, quad_segs: int = 64) -> shapely.Polygon:
        """The polygon as a shapely Polygon (exact; ``quad_segs`` is unused)."""
        return shapely.Polygon(self.vertex_array)

    def dilated(self, r: float, quad_segs: int = 64) -> BaseGeometry:
        """D_r(O) = {q : d(q, O) <= r}, shapely's ``buffer(r, quad_segs)`` of O."""
        r = _nonnegative(r)
        poly = self.to_shapely()
        return poly if r == 0.0 else poly.buffer(r, quad_segs=quad_segs)

    def boundary_points(self, n: int) -> FloatArray:
        """n points evenly spaced along ∂O, starting at the first vertex."""
        return _arclength_points(self.vertex_array, n)


def _clean_vertices(vertices: ArrayLike) -> tuple[tuple[float, float], ...]:
    try:
        v = np.array(vertices, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"polygon vertices must be an (n, 2) array of numbers: {exc}") from None
    if v.ndim != 2 or v.shape[1] != 2:
        raise ValueError(f"polygon vertices must have shape (n, 2), got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("polygon vertices must be finite")
    if len(v) > 0:
        keep = np.any(v != np.roll(v, 1, axis=0), axis=1)
        if not np.any(keep):
            keep[0] = True
        v = v[keep]
    if len(v) < 3:
        raise ValueError(f"a polygon needs at least 3 distinct vertices, got {len(v)}")
    return tuple((float(x), float(y)) for x, y in v)


def _nonnegative(r: float) -> float:
    r = float(r)
    if not math.isfinite(r) or r < 0.0:
        raise ValueError(f"dilation radius must be finite and >= 0, got {r}")
    return r


@dataclass(frozen=True, init=False)
class Box(_Obstacle):
    """The axis-aligned box [min_x, max_x] × [min_y, max_y] (min < max componentwise)."""

    min: tuple[float, float]
    max: tuple[float, float]
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, min: ArrayLike, max: ArrayLike) -> None:
        object.__setattr__(self, "min", _finite_vec2(min, "box min"))
        object.__setattr__(self, "max", _finite_vec2(max, "box max"))
        self.__post_init__()

    def __post_init__(self) -> None:
        (x0, y0), (x1, y1) = self.min, self.max
        if not (x0 < x1 and y0 < y1):
            raise ValueError(
                f"box needs min < max componentwise, got min={self.min} max={self.max}"
            )
        object.__setattr__(self, "_rec", _polygon_record(self.vertex_array, True))

    @property
    def vertex_array(self) -> FloatArray:
        """The four corners, counter-clockwise from (min_x, min_y)."""
        (x0, y0), (x1, y1) = self.min, self.max
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    def to_polygon(self) -> Polygon:
        """The same set as a :class:`Polygon`."""
        return Polygon(self.vertex_array)

    @property
    def is_convex(self) -> bool:
        """Always True."""
        return True

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax)."""
        return (self.min[0], self.min[1], self.max[0], self.max[1])

    def translated(self, v: ArrayLike) -> Box:
        """The box moved by the vector v."""
        dx, dy = _finite_vec2(v, "v")
        return Box((self.min[0] + dx, self.min[1] + dy), (self.max[0] + dx, self.max[1] + dy))

    def to_shapely(self, quad_segs: int = 64) -> shapely.Polygon:
        """The box as a shapely Polygon (exact)."""
        return shapely.box(*self.bounds)

    def dilated(self, r: float, quad_segs: int = 64) -> BaseGeometry:
        """D_r(O): the box with rounded corners, ``buffer(r, quad_segs)``."""
        r = _nonnegative(r)
        b = self.to_shapely()
        return b if r == 0.0 else b.buffer(r, quad_segs=quad_segs)

    def boundary_points(self, n: int) -> FloatArray:
        """n points evenly spaced along ∂O."""
        return _arclength_points(self.vertex_array, n)


@dataclass(frozen=True, init=False)
class Disk(_Obstacle):
    """The closed disk of centre ``center`` and radius ``radius`` > 0."""

    center: tuple[float, float]
    radius: float
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, center: ArrayLike, radius: float) -> None:
        object.__setattr__(self, "center", _finite_vec2(center, "disk center"))
        object.__setattr__(self, "radius", _finite_positive(radius, "disk radius"))
        self.__post_init__()

    def __post_init__(self) -> None:
        cx, cy = self.center
        r = self.radius
        rec = [float(_k.KIND_DISK), cx, cy, r, 2.0 * r, cx, cy, r]
        object.__setattr__(self, "_rec", _readonly(np.array(rec)))

    @property
    def is_convex(self) -> bool:
        """Always True."""
        return True

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax)."""
        cx, cy = self.center
        r = self.radius
        return (cx - r, cy - r, cx + r, cy + r)

    def translated(self, v: ArrayLike) -> Disk:
        """The disk moved by the vector v."""
        dx, dy = _finite_vec2(v, "v")
        return Disk((self.center[0] + dx, self.center[1] + dy), self.radius)

    def to_shapely(self, quad_segs: int = 64) -> shapely.Polygon:
        """An inscribed polygon with 4 * quad_segs vertices (plots and oracles only)."""
        return shapely.Point(self.center).buffer(self.radius, quad_segs=quad_segs)

    def dilated(self, r: float, quad_segs: int = 64) -> BaseGeometry:
        """D_r(O): the disk of radius R + r, polygonised by shapely."""
        r = _nonnegative(r)
        return shapely.Point(self.center).buffer(self.radius + r, quad_segs=quad_segs)

    def boundary_points(self, n: int) -> FloatArray:
        """n points evenly spaced on the circle, from angle 0."""
        t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        return np.column_stack(
            [self.center[0] + self.radius * np.cos(t), self.center[1] + self.radius * np.sin(t)]
        )


@dataclass(frozen=True, init=False)
class Ellipse(_Obstacle):
    """The closed ellipse of centre c, semi-axes (a, b) > 0, the a-axis at ``angle`` (rad).

    Queries are exact: the foot point Π(p, E) solves Eberly's one-dimensional root
    equation to machine precision (no polygonisation).
    """

    center: tuple[float, float]
    semi_axes: tuple[float, float]
    angle: float
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, center: ArrayLike, semi_axes: ArrayLike, angle: float = 0.0) -> None:
        object.__setattr__(self, "center", _finite_vec2(center, "ellipse center"))
        try:
            ax = np.asarray(semi_axes, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"ellipse semi_axes must be two numbers, got {semi_axes!r}") from None
        if ax.shape != (2,):
            raise ValueError(f"ellipse semi_axes must be (a, b), got shape {ax.shape}")
        a = _finite_positive(ax[0], "ellipse semi-axis a")
        b = _finite_positive(ax[1], "ellipse semi-axis b")
        object.__setattr__(self, "semi_axes", (a, b))
        ang = float(angle)
        if not math.isfinite(ang):
            raise ValueError(f"ellipse angle must be finite, got {ang}")
        object.__setattr__(self, "angle", ang)
        self.__post_init__()

    def __post_init__(self) -> None:
        a, b = self.semi_axes
        ang = self.angle
        if b > a:  # the kernel wants the major axis first
            a, b = b, a
            ang += 0.5 * math.pi
        cx, cy = self.center
        rec = [
            float(_k.KIND_ELLIPSE),
            cx,
            cy,
            a * (1.0 + 1e-12),
            2.0 * a,
            cx,
            cy,
            a,
            b,
            math.cos(ang),
            math.sin(ang),
        ]
        object.__setattr__(self, "_rec", _readonly(np.array(rec)))

    @property
    def is_convex(self) -> bool:
        """Always True."""
        return True

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax), exact."""
        a, b = self.semi_axes
        c, s = math.cos(self.angle), math.sin(self.angle)
        hx = math.hypot(a * c, b * s)
        hy = math.hypot(a * s, b * c)
        cx, cy = self.center
        return (cx - hx, cy - hy, cx + hx, cy + hy)

    def translated(self, v: ArrayLike) -> Ellipse:
        """The ellipse moved by the vector v."""
        dx, dy = _finite_vec2(v, "v")
        return Ellipse((self.center[0] + dx, self.center[1] + dy), self.semi_axes, self.angle)

    def point_at(self, theta: ArrayLike) -> FloatArray:
        """Boundary points c + R(angle) (a cos θ, b sin θ); shape (..., 2)."""
        t = np.asarray(theta, dtype=np.float64)
        a, b = self.semi_axes
        c, s = math.cos(self.angle), math.sin(self.angle)
        u = a * np.cos(t)
        w = b * np.sin(t)
        return np.stack([self.center[0] + c * u - s * w, self.center[1] + s * u + c * w], -1)

    def support_point(self, phi: ArrayLike) -> FloatArray:
        """The boundary points whose outward normal has angle φ; shape (..., 2)."""
        f = np.asarray(phi, dtype=np.float64)
        a, b = self.semi_axes
        c, s = math.cos(self.angle), math.sin(self.angle)
        nx = np.cos(f)
        ny = np.sin(f)
        nu = c * nx + s * ny  # normal in the ellipse frame
        nw = -s * nx + c * ny
        h = np.hypot(a * nu, b * nw)
        u = a * a * nu / h
        w = b * b * nw / h
        return np.stack([self.center[0] + c * u - s * w, self.center[1] + s * u + c * w], -1)

    def boundary_closest_point(self, p: ArrayLike) -> tuple[FloatArray, int]:
        """(Π(p, ∂E), count) from either side of the curve.

        Inside, points of the medial axis (the major-axis segment within
        (a² − b²)/a of the centre) have two closest points (count 2; exact zero minor
        coordinate only); the centre of a circle returns count 3 meaning "all".
        """
        x, y = _xy(p)
        _, cx, cy, cnt = _k.ellipse_boundary_closest(self._rec, x, y)
        return np.array([cx, cy]), int(cnt)

    def to_shapely(self, quad_segs: int = 64) -> shapely.Polygon:
        """An inscribed polygon with max(256, 8 * quad_segs) vertices (plots/oracles)."""
        n = max(_ELLIPSE_MIN_VERTICES, 8 * quad_segs)
        t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        return shapely.Polygon(self.point_at(t))

    def dilated(self, r: float, quad_segs: int = 64) -> BaseGeometry:
        """D_r(E), from the exact offset curve e(φ) + r n(φ) sampled at max(2048,
        32 * quad_segs) normal angles φ (the polygon is inscribed in D_r(E))."""
        r = _nonnegative(r)
        n = max(2048, 32 * quad_segs)
        phi = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        pts = self.support_point(phi) + r * np.column_stack([np.cos(phi), np.sin(phi)])
        return shapely.Polygon(pts)

    def boundary_points(self, n: int) -> FloatArray:
        """n boundary points at evenly spaced parameters θ."""
        return self.point_at(np.linspace(0.0, 2.0 * math.pi, n, endpoint=False))


Shape2D: TypeAlias = Polygon | Disk | Ellipse | Box
"""Any 2D obstacle shape."""


# ----------------------------------------------------------------------------------
# workspace
# ----------------------------------------------------------------------------------


@dataclass(frozen=True, init=False)
class Workspace:
    """A bounded workspace W (a Box or a Polygon); O_0 = closure(R² ∖ W) is an obstacle.

    ``distance`` is d(p, O_0): the distance to ∂W from inside W, 0 outside.
    """

    shape: Box | Polygon
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, shape: Box | Polygon) -> None:
        if not isinstance(shape, Box | Polygon):
            raise ValueError(f"workspace shape must be a Box or a Polygon, got {type(shape)}")
        object.__setattr__(self, "shape", shape)
        self.__post_init__()

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rec", self.shape._rec)

    @property
    def vertex_array(self) -> FloatArray:
        """The boundary ∂W as a counter-clockwise (n, 2) vertex array."""
        return self.shape.vertex_array

    @property
    def is_convex(self) -> bool:
        """True when W is convex (required by chapter 3's controller)."""
        return self.shape.is_convex

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of W."""
        return self.shape.bounds

    def distance(self, p: ArrayLike) -> float:
        """d(p, O_0): distance from p to the boundary of W from inside, 0 outside."""
        x, y = _xy(p)
        return float(_k.workspace_distance_point(self._rec, x, y))

    def closest_point(self, p: ArrayLike) -> tuple[FloatArray, int]:
        """(Π(p, O_0), number of distinct closest points); (p, 1) outside W."""
        x, y = _xy(p)
        _, cx, cy, cnt = _k.workspace_closest(self._rec, x, y)
        return np.array([cx, cy]), int(cnt)

    def segment_distance(self, a: ArrayLike, b: ArrayLike) -> float:
        """d(Ls(a, b), O_0): 0 when the segment leaves the interior of W."""
        ax, ay = _xy(a, "a")
        bx, by = _xy(b, "b")
        return float(_k.workspace_segment_distance(self._rec, ax, ay, bx, by))

    def contains(self, p: ArrayLike) -> bool:
        """p ∈ W (closed)."""
        return self.shape.contains(p)

    def translated(self, v: ArrayLike) -> Workspace:
        """The workspace moved by the vector v."""
        return Workspace(self.shape.translated(v))

    def to_shapely(self, quad_segs: int = 64) -> shapely.Polygon:
        """W as a shapely Polygon (exact)."""
        return self.shape.to_shapely(quad_segs)

    def inner(self, r: float, quad_segs: int = 64) -> BaseGeometry:
        """W ∖ D_r(O_0) = {q ∈ W : d(q, O_0) > r} (up to its boundary): W eroded by r."""
        r = _nonnegative(r)
        w = self.to_shapely()
        return w if r == 0.0 else w.buffer(-r, quad_segs=quad_segs)

    def boundary_points(self, n: int) -> FloatArray:
        """n points evenly spaced along ∂W."""
        return self.shape.boundary_points(n)


# ----------------------------------------------------------------------------------
# distances between shapes (not hot path)
# ----------------------------------------------------------------------------------


def _edges(s: Polygon | Box) -> list[tuple[FloatArray, FloatArray]]:
    v = s.vertex_array
    return [(v[i], v[(i + 1) % len(v)]) for i in range(len(v))]


def _rep_point(s: Shape2D) -> FloatArray:
    """A point of the shape (used to detect containment of one shape in another)."""
    if isinstance(s, Polygon | Box):
        return s.vertex_array[0]
    return np.array(s.center)


def _ellipse_ellipse_distance(e1: Ellipse, e2: Ellipse, n: int = 4096) -> float:
    """d(E1, E2) by minimising θ ↦ d(e1(θ), E2) over the boundary parameter of E1.

    Dense sampling (n points) brackets the local minima; the three best are refined
    by golden-section search on their bracket down to |Δθ| ~ 1e-13.
    """
    theta = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    pts = e1.point_at(theta)
    rec = e2._rec
    f = np.array([_k.shape_distance_point(rec, float(x), float(y)) for x, y in pts])
    if f.min() == 0.0:
        return 0.0
    step = theta[1] - theta[0]
    is_min = (f <= np.roll(f, 1)) & (f <= np.roll(f, -1))
    cand = np.flatnonzero(is_min)
    cand = cand[np.argsort(f[cand])][:3]

    def fun(t: float) -> float:
        x, y = e1.point_at(t)
        return float(_k.shape_distance_point(rec, float(x), float(y)))

    best = float(f.min())
    invphi = (math.sqrt(5.0) - 1.0) / 2.0
    for i in cand:
        lo = theta[i] - step
        hi = theta[i] + step
        c = hi - invphi * (hi - lo)
        d = lo + invphi * (hi - lo)
        fc = fun(c)
        fd = fun(d)
        for _ in range(80):
            if fc < fd:
                hi, d, fd = d, c, fc
                c = hi - invphi * (hi - lo)
                fc = fun(c)
            else:
                lo, c, fc = c, d, fd
                d = lo + invphi * (hi - lo)
                fd = fun(d)
            if hi - lo < 1e-13:
                break
        best = min(best, fc, fd)
    return best


def shape_distance(a: Shape2D, b: Shape2D) -> float:
    """d(A, B) = min over p ∈ A, q ∈ B of |p − q| for two closed obstacle shapes.

    Exact (to rounding) whenever a disk or a polygon/box is involved:
    d(disk, X) = max(0, d(c, X) − R), d(polygon, X) = min over edges e of d(e, X)
    (0 if either contains a point of the other).  Ellipse–ellipse minimises over the
    boundary parameter of one of them (relative error well below 1e-7).  Used for the
    thesis's r̄ = min_{i≠j} d(O_i, O_j); not a hot path.
    """
    if isinstance(a, Disk) or isinstance(b, Disk):
        disk, other = (a, b) if isinstance(a, Disk) else (b, a)
        assert isinstance(disk, Disk)
        return max(0.0, other.distance(disk.center) - disk.radius)
    if b.contains(_rep_point(a)) or a.contains(_rep_point(b)):
        return 0.0
    if isinstance(a, Polygon | Box) or isinstance(b, Polygon | Box):
        poly, other = (a, b) if isinstance(a, Polygon | Box) else (b, a)
        assert isinstance(poly, Polygon | Box)
        return min(other.segment_distance(p, q) for p, q in _edges(poly))
    assert isinstance(a, Ellipse) and isinstance(b, Ellipse)
    return _ellipse_ellipse_distance(a, b)


def workspace_distance_to(ws: Workspace, shape: Shape2D) -> float:
    """d(O_0, A): distance from the obstacle to the complement of the workspace.

    0 when A is not inside the interior of W; otherwise min over the edges e of ∂W
    of d(e, A).
    """
    if not ws.contains(_rep_point(shape)):
        return 0.0
    if isinstance(shape, Disk):
        return max(0.0, ws.distance(shape.center) - shape.radius)
    return min(shape.segment_distance(p, q) for p, q in _edges(ws.shape))
