"""3D convex obstacle shapes and the bounded workspace, with exact distance queries.

Notation is the thesis's (chapter 5): d(p, A) is the distance from p to the closed set A
(0 inside), Π(p, A) a closest point of A to p, D_r(A) = {q : d(q, A) <= r} the
r-dilation, Ls(p, q) the segment joining p and q, O_0 = closure(R³ ∖ W) the complement
of a bounded workspace W, r̄ = min_{i≠j} d(O_i, O_j) (Assumption 5.1).

Each shape is an immutable, hashable frozen dataclass validated in its constructor
(``ValueError`` on bad input).  Its queries (distance, projection, segment distance, ray
distance, containment, support point) run in the numba kernels of
:mod:`hybridnav.geometry._kernels3d` on a packed record that the shape builds once.
Spheres, boxes and polytopes are exact to rounding; ellipsoids solve the foot-point
equation to machine precision (no tessellation).  ``mesh`` tessellates for plots only.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

import hybridnav.geometry._kernels3d as _k

FloatArray: TypeAlias = NDArray[np.float64]
IntArray: TypeAlias = NDArray[np.int64]
Vec3: TypeAlias = tuple[float, float, float]
Bounds3D: TypeAlias = tuple[float, float, float, float, float, float]

__all__ = [
    "Box3D",
    "Ellipsoid",
    "Polytope",
    "Shape3D",
    "Sphere",
    "Workspace3D",
    "shape_distance_3d",
    "shape_distance_bounds_3d",
    "workspace_distance_to_3d",
]

_ORTHO_TOL = 1e-9
"""Tolerance of the orthonormality check of an ellipsoid's rotation matrix."""
_GJK_RTOL = 1e-13
"""Stopping gap of GJK, relative to max(1, size of A, size of B)."""


# ----------------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------------


def _xyz(p: ArrayLike, name: str = "p") -> Vec3:
    """A point given as any 3-sequence, as three Python floats."""
    a = np.asarray(p, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{name} must be a point (x, y, z), got an array of shape {a.shape}")
    return float(a[0]), float(a[1]), float(a[2])


def _finite_vec3(v: ArrayLike, name: str) -> Vec3:
    try:
        x, y, z = _xyz(v, name)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a finite 3-vector (x, y, z): {exc}") from None
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ValueError(f"{name} must be finite, got ({x}, {y}, {z})")
    return x, y, z


def _finite_positive(v: object, name: str) -> float:
    try:
        x = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(x) or x <= 0.0:
        raise ValueError(f"{name} must be finite and > 0, got {x}")
    return x


def _unit_direction(d: ArrayLike) -> Vec3:
    x, y, z = _finite_vec3(d, "direction")
    n = math.sqrt(x * x + y * y + z * z)
    if n == 0.0:
        raise ValueError("direction must be a non-zero vector")
    return x / n, y / n, z / n


def _readonly(a: ArrayLike) -> FloatArray:
    out: FloatArray = np.array(a, dtype=np.float64, order="C")
    out.setflags(write=False)
    return out


def _readonly_int(a: ArrayLike) -> IntArray:
    out: IntArray = np.array(a, dtype=np.int64, order="C")
    out.setflags(write=False)
    return out


def _resolution(resolution: int) -> int:
    n = int(resolution)
    if n < 3:
        raise ValueError(f"mesh resolution must be an integer >= 3, got {resolution!r}")
    return n


def _uv_sphere(resolution: int) -> tuple[FloatArray, IntArray]:
    """A unit UV sphere: ``resolution`` latitude bands, 2·resolution meridians, two pole
    vertices; triangles counter-clockwise seen from outside (outward normals)."""
    n_lat = _resolution(resolution)
    n_lon = 2 * n_lat
    theta = np.linspace(0.0, math.pi, n_lat + 1)[1:-1]  # polar angle of the rings
    phi = np.linspace(0.0, 2.0 * math.pi, n_lon, endpoint=False)
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    ring = np.stack(
        [
            st * np.cos(phi)[None, :],
            st * np.sin(phi)[None, :],
            np.broadcast_to(ct, (len(theta), n_lon)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    verts = np.vstack([[0.0, 0.0, 1.0], ring, [0.0, 0.0, -1.0]])
    south = len(verts) - 1
    tris: list[tuple[int, int, int]] = []

    def idx(i: int, j: int) -> int:
        return 1 + i * n_lon + (j % n_lon)

    for j in range(n_lon):
        tris.append((0, idx(0, j), idx(0, j + 1)))
    for i in range(n_lat - 2):
        for j in range(n_lon):
            a, b = idx(i, j), idx(i, j + 1)
            c, d = idx(i + 1, j), idx(i + 1, j + 1)
            tris.append((a, c, d))
            tris.append((a, d, b))
    for j in range(n_lon):
        tris.append((south, idx(n_lat - 2, j + 1), idx(n_lat - 2, j)))
    return verts, np.array(tris, dtype=np.int64)


def _polytope_record(
    kind: int,
    verts: FloatArray,
    normals: FloatArray,
    offsets: FloatArray,
    face_tris: list[list[tuple[int, int, int]]],
) -> tuple[FloatArray, FloatArray, IntArray, FloatArray]:
    """Pack a convex polytope (see _kernels3d): returns (record, halfspaces, triangles,
    edges), the triangles being outward-oriented vertex index triples grouped by face."""
    lo = verts.min(axis=0)
    hi = verts.max(axis=0)
    bc = 0.5 * (lo + hi)
    brad = float(np.max(np.linalg.norm(verts - bc, axis=1)))
    size = float(np.max(hi - lo))
    tri_list: list[tuple[int, int, int]] = []
    face_rows = []
    for f, tris in enumerate(face_tris):
        face_rows.append(
            [normals[f, 0], normals[f, 1], normals[f, 2], offsets[f], len(tri_list), len(tris)]
        )
        tri_list.extend(tris)
    tri = np.array(tri_list, dtype=np.int64)
    tri_face = np.repeat(np.arange(len(face_tris)), [len(t) for t in face_tris])
    edge_faces: dict[tuple[int, int], list[int]] = {}
    for (i, j, k), f in zip(tri.tolist(), tri_face.tolist(), strict=True):
        for a, b in ((i, j), (j, k), (k, i)):
            key = (min(a, b), max(a, b))
            edge_faces.setdefault(key, []).append(int(f))
    edges = []
    for (a, b), fs in sorted(edge_faces.items()):
        if len(fs) != 2:
            raise ValueError("polytope hull is not a closed 2-manifold")  # pragma: no cover
        if fs[0] == fs[1]:
            continue  # a diagonal inside a face, not an edge of P
        edges.append([*verts[a], *verts[b], fs[0], fs[1]])
    head = [
        float(kind),
        *bc,
        brad * (1.0 + 1e-12),
        size,
        *lo,
        *hi,
        float(len(face_tris)),
        float(len(verts)),
        float(len(tri)),
        float(len(edges)),
    ]
    assert len(head) == _k.POLY_HEAD
    rec = np.concatenate(
        [
            np.array(head),
            np.array(face_rows, dtype=np.float64).ravel(),
            verts.ravel(),
            verts[tri].reshape(-1),
            np.array(edges, dtype=np.float64).ravel(),
        ]
    )
    halfspaces = np.column_stack([normals, offsets])
    edge_arr = np.array(edges, dtype=np.float64).reshape(-1, 8)
    return (
        _readonly(rec),
        _readonly(halfspaces),
        _readonly_int(tri),
        _readonly(edge_arr[:, :6].reshape(-1, 2, 3)),
    )


def _solo(rec: FloatArray | None, workspace: FloatArray | None = None) -> FloatArray:
    """A packed scene (see _kernels3d) holding one obstacle record or one workspace."""
    if rec is not None:
        return _readonly(np.concatenate([[1.0, -1.0, 4.0, -1.0], rec]))
    assert workspace is not None
    return _readonly(np.concatenate([[0.0, 2.0], workspace]))


def _ray(scene: FloatArray, origin: ArrayLike, direction: ArrayLike) -> float:
    ox, oy, oz = _xyz(origin, "origin")
    d = np.array([_unit_direction(direction)])
    out = np.empty(1)
    _k.scene_ray_cast(scene, ox, oy, oz, d, math.inf, out)
    return float(out[0])


class _Obstacle3D(ABC):
    """Queries shared by every 3D obstacle shape, answered by the scene kernels on a
    one-obstacle packed scene (``_solo``) built from the shape's record."""

    _rec: FloatArray
    _one: FloatArray

    def distance(self, p: ArrayLike) -> float:
        """d(p, O): Euclidean distance from p to the closed set O, 0 inside."""
        x, y, z = _xyz(p)
        return float(_k.scene_clearance(self._one, x, y, z))

    def closest_point(self, p: ArrayLike) -> tuple[FloatArray, int]:
        """(Π(p, O), number of distinct closest points): always 1, O being convex.

        A point inside O gives (p, 1) (distance 0).
        """
        x, y, z = _xyz(p)
        cx, cy, cz, cnt = _k.scene_closest(self._one, 0, x, y, z)
        return np.array([cx, cy, cz]), int(cnt)

    def segment_distance(self, a: ArrayLike, b: ArrayLike) -> float:
        """d(Ls(a, b), O): 0 if the segment meets O."""
        ax, ay, az = _xyz(a, "a")
        bx, by, bz = _xyz(b, "b")
        return float(_k.scene_segment_distance(self._one, 0, ax, ay, az, bx, by, bz))

    def ray_distance(self, origin: ArrayLike, direction: ArrayLike) -> float:
        """min{t >= 0 : origin + t·d̂ ∈ O}, d̂ = direction/|direction|; inf if the ray misses
        O, 0 when the origin is in O."""
        return _ray(self._one, origin, direction)

    def contains(self, p: ArrayLike) -> bool:
        """p ∈ O (O closed; boundary tolerance 1e-12 * max(1, |p|, size))."""
        x, y, z = _xyz(p)
        eps = _k.CONTAIN_RTOL * max(1.0, math.sqrt(x * x + y * y + z * z), self.size)
        return bool(_k.scene_clearance(self._one, x, y, z) <= eps)

    def support(self, u: ArrayLike) -> FloatArray:
        """A support point argmax_{s ∈ O} u·s (u ≠ 0)."""
        uu = np.array(_finite_vec3(u, "u"))
        if not np.any(uu):
            raise ValueError("support direction must be non-zero")
        return self._support(uu)

    @abstractmethod
    def _support(self, u: FloatArray) -> FloatArray:
        """A support point for a checked, non-zero u (each shape defines it)."""

    @property
    def size(self) -> float:
        """The length scale used in tolerances: 2R for a sphere, the largest side of the
        bounding box for a box or polytope, 2·(largest semi-axis) for an ellipsoid."""
        return float(self._rec[5])

    @property
    def is_convex(self) -> bool:
        """Always True: chapter 5 handles convex obstacles."""
        return True

    @property
    def bounding_sphere(self) -> tuple[FloatArray, float]:
        """(centre, radius) of a sphere containing O (used for culling)."""
        return np.array(self._rec[1:4]), float(self._rec[4])


# ----------------------------------------------------------------------------------
# shapes
# ----------------------------------------------------------------------------------


@dataclass(frozen=True, init=False)
class Sphere(_Obstacle3D):
    """The closed ball of centre ``center`` and radius ``radius`` > 0."""

    center: Vec3
    radius: float
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _one: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, center: ArrayLike, radius: float) -> None:
        object.__setattr__(self, "center", _finite_vec3(center, "sphere center"))
        object.__setattr__(self, "radius", _finite_positive(radius, "sphere radius"))
        self.__post_init__()

    def __post_init__(self) -> None:
        c = self.center
        r = self.radius
        rec = [float(_k.KIND_SPHERE), *c, r, 2.0 * r, *c, r]
        object.__setattr__(self, "_rec", _readonly(rec))
        object.__setattr__(self, "_one", _solo(self._rec))

    def _support(self, u: FloatArray) -> FloatArray:
        return np.array(self.center) + self.radius * u / np.linalg.norm(u)

    @property
    def bounds(self) -> Bounds3D:
        """(xmin, ymin, zmin, xmax, ymax, zmax)."""
        (x, y, z), r = self.center, self.radius
        return (x - r, y - r, z - r, x + r, y + r, z + r)

    def translated(self, v: ArrayLike) -> Sphere:
        """The sphere moved by the vector v."""
        d = np.array(_finite_vec3(v, "v"))
        return Sphere(np.array(self.center) + d, self.radius)

    def mesh(self, resolution: int = 16) -> tuple[FloatArray, IntArray]:
        """(vertices (V, 3), triangles (T, 3)): a UV sphere with ``resolution`` latitude
        bands, vertices on the surface, outward-oriented (plots only)."""
        v, t = _uv_sphere(resolution)
        return np.array(self.center) + self.radius * v, t


@dataclass(frozen=True, init=False)
class Box3D(_Obstacle3D):
    """The axis-aligned box [min_x, max_x] × [min_y, max_y] × [min_z, max_z]."""

    min: Vec3
    max: Vec3
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _one: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _tri: IntArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, min: ArrayLike, max: ArrayLike) -> None:
        object.__setattr__(self, "min", _finite_vec3(min, "box min"))
        object.__setattr__(self, "max", _finite_vec3(max, "box max"))
        self.__post_init__()

    def __post_init__(self) -> None:
        lo, hi = np.array(self.min), np.array(self.max)
        if not np.all(lo < hi):
            raise ValueError(
                f"box needs min < max componentwise, got min={self.min} max={self.max}"
            )
        v = self.vertex_array
        normals = np.array(
            [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]], dtype=float
        )
        offsets = np.array([-lo[0], hi[0], -lo[1], hi[1], -lo[2], hi[2]])
        # corner index = ix + 2 iy + 4 iz; two outward triangles per face
        faces = [
            [(0, 4, 6), (0, 6, 2)],  # x = min
            [(1, 3, 7), (1, 7, 5)],  # x = max
            [(0, 1, 5), (0, 5, 4)],  # y = min
            [(2, 6, 7), (2, 7, 3)],  # y = max
            [(0, 2, 3), (0, 3, 1)],  # z = min
            [(4, 5, 7), (4, 7, 6)],  # z = max
        ]
        rec, _, tri, _ = _polytope_record(_k.KIND_BOX, v, normals, offsets, faces)
        object.__setattr__(self, "_rec", rec)
        object.__setattr__(self, "_tri", tri)
        object.__setattr__(self, "_one", _solo(rec))

    def _support(self, u: FloatArray) -> FloatArray:
        return np.where(u >= 0.0, np.array(self.max), np.array(self.min))

    @property
    def vertex_array(self) -> FloatArray:
        """The eight corners; corner ix + 2·iy + 4·iz takes max along the axes set."""
        lo, hi = self.min, self.max
        return np.array(
            [
                [hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]]
                for i in range(8)
            ]
        )

    @property
    def bounds(self) -> Bounds3D:
        """(xmin, ymin, zmin, xmax, ymax, zmax)."""
        return (*self.min, *self.max)

    def translated(self, v: ArrayLike) -> Box3D:
        """The box moved by the vector v."""
        d = np.array(_finite_vec3(v, "v"))
        return Box3D(np.array(self.min) + d, np.array(self.max) + d)

    def to_polytope(self) -> Polytope:
        """The same set as a :class:`Polytope`."""
        return Polytope(self.vertex_array)

    def mesh(self, resolution: int = 16) -> tuple[FloatArray, IntArray]:
        """(vertices (8, 3), triangles (12, 3)), exact and outward-oriented (``resolution``
        is validated but unused)."""
        _resolution(resolution)
        return self.vertex_array, np.array(self._tri)


@dataclass(frozen=True, init=False)
class Ellipsoid(_Obstacle3D):
    """E = {c + R u : (u_1/a)² + (u_2/b)² + (u_3/c)² <= 1}.

    ``semi_axes`` = (a, b, c) > 0 in any order; ``rotation`` R is a 3×3 rotation
    matrix (orthonormal within 1e-9, det +1) whose columns are the directions of the
    a-, b- and c-axes in the world frame; None means the identity.  Queries are exact:
    the foot point Π(p, E) solves the 1-D Lagrange-multiplier equation to machine
    precision (the 3D analogue of the 2D ellipse solver).
    """

    center: Vec3
    semi_axes: Vec3
    rotation: tuple[Vec3, Vec3, Vec3]
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _one: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(
        self, center: ArrayLike, semi_axes: ArrayLike, rotation: ArrayLike | None = None
    ) -> None:
        object.__setattr__(self, "center", _finite_vec3(center, "ellipsoid center"))
        try:
            ax = np.asarray(semi_axes, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(
                f"ellipsoid semi_axes must be three numbers, got {semi_axes!r}"
            ) from None
        if ax.shape != (3,):
            raise ValueError(f"ellipsoid semi_axes must be (a, b, c), got shape {ax.shape}")
        axes = tuple(
            _finite_positive(x, f"ellipsoid semi-axis {n}") for x, n in zip(ax, "abc", strict=True)
        )
        object.__setattr__(self, "semi_axes", axes)
        object.__setattr__(self, "rotation", _rotation(rotation))
        self.__post_init__()

    def __post_init__(self) -> None:
        e = np.array(self.semi_axes)
        r = self.rotation_matrix
        order = np.argsort(-e, kind="stable")  # the kernel wants e0 >= e1 >= e2
        m = r[:, order].T  # rows: the sorted axes; u = M (p − c)
        rec = [
            float(_k.KIND_ELLIPSOID),
            *self.center,
            float(e.max()) * (1.0 + 1e-12),
            2.0 * float(e.max()),
            *self.center,
            *e[order],
            *m.ravel(),
        ]
        object.__setattr__(self, "_rec", _readonly(rec))
        object.__setattr__(self, "_one", _solo(self._rec))

    def _support(self, u: FloatArray) -> FloatArray:
        r = self.rotation_matrix
        e = np.array(self.semi_axes)
        w = u @ r  # the direction in the ellipsoid's frame
        s = e * e * w / np.linalg.norm(e * w)
        return np.array(self.center) + r @ s

    @property
    def rotation_matrix(self) -> FloatArray:
        """R as a 3×3 array."""
        return np.array(self.rotation, dtype=np.float64)

    @property
    def bounds(self) -> Bounds3D:
        """(xmin, ymin, zmin, xmax, ymax, zmax), exact: half-extent |row_i(R) ⊙ e|."""
        h = np.sqrt(((self.rotation_matrix * np.array(self.semi_axes)[None, :]) ** 2).sum(1))
        c = np.array(self.center)
        lo, hi = c - h, c + h
        return (*map(float, lo), *map(float, hi))  # type: ignore[return-value]

    def translated(self, v: ArrayLike) -> Ellipsoid:
        """The ellipsoid moved by the vector v."""
        d = np.array(_finite_vec3(v, "v"))
        return Ellipsoid(np.array(self.center) + d, self.semi_axes, self.rotation_matrix)

    def point_at(self, u: ArrayLike) -> FloatArray:
        """c + R (e ⊙ u) for points u of the unit sphere; shape (..., 3)."""
        uu = np.asarray(u, dtype=np.float64)
        return np.array(self.center) + (uu * np.array(self.semi_axes)) @ self.rotation_matrix.T

    def normal_at(self, q: ArrayLike) -> FloatArray:
        """The outward unit normal at boundary points q; shape (..., 3)."""
        qq = np.asarray(q, dtype=np.float64)
        r = self.rotation_matrix
        u = (qq - np.array(self.center)) @ r  # local coordinates
        g = (u / np.array(self.semi_axes) ** 2) @ r.T
        return np.asarray(g / np.linalg.norm(g, axis=-1, keepdims=True), dtype=np.float64)

    def mesh(self, resolution: int = 16) -> tuple[FloatArray, IntArray]:
        """(vertices, triangles): the image of a UV sphere, vertices on the surface,
        outward-oriented (plots only)."""
        v, t = _uv_sphere(resolution)
        return self.point_at(v), t


def _rotation(rotation: ArrayLike | None) -> tuple[Vec3, Vec3, Vec3]:
    if rotation is None:
        return ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    try:
        r = np.asarray(rotation, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"rotation must be a 3×3 matrix of numbers, got {rotation!r}") from None
    if r.shape != (3, 3):
        raise ValueError(f"rotation must have shape (3, 3), got {r.shape}")
    if not np.all(np.isfinite(r)):
        raise ValueError("rotation must be finite")
    err = float(np.max(np.abs(r.T @ r - np.eye(3))))
    if err > _ORTHO_TOL:
        raise ValueError(f"rotation must be orthonormal (max |RᵀR − I| = {err:.3g} > 1e-9)")
    if np.linalg.det(r) <= 0.0:
        raise ValueError("rotation must be a proper rotation (det +1), got a reflection")
    return tuple(tuple(float(x) for x in row) for row in r)  # type: ignore[return-value]


@dataclass(frozen=True, init=False)
class Polytope(_Obstacle3D):
    """The convex hull P of at least 4 affinely independent points (scipy's Qhull).

    ``vertices`` holds the hull's extreme points only (interior and repeated input
    points are dropped).  The hull is stored as halfspaces A x <= b (unit outward
    normals, coplanar hull triangles merged into one face), its vertices, its
    outward-oriented triangles and its edges; distance, projection, segment and ray
    queries are exact (see :mod:`._kernels3d`).
    """

    vertices: tuple[Vec3, ...]
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _one: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _halfspaces: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _tri: IntArray = field(init=False, repr=False, compare=False, hash=False)
    _edges: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, vertices: ArrayLike) -> None:
        try:
            pts = np.array(vertices, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"polytope vertices must be an (n, 3) array: {exc}") from None
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ValueError(f"polytope vertices must have shape (n, 3), got {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise ValueError("polytope vertices must be finite")
        if len(pts) < 4:
            raise ValueError(f"a polytope needs at least 4 points, got {len(pts)}")
        centred = pts - pts.mean(axis=0)
        sv = np.linalg.svd(centred, compute_uv=False)
        if sv[0] == 0.0 or sv[2] <= 1e-10 * sv[0]:
            raise ValueError(
                "polytope points must be affinely independent (not all in a plane); "
                f"singular values {sv}"
            )
        from scipy.spatial import ConvexHull, QhullError  # only for polytopes: not at import

        try:
            hull = ConvexHull(pts)
        except QhullError as exc:
            raise ValueError(f"polytope hull failed (degenerate points?): {exc}") from None
        hv = np.asarray(hull.vertices, dtype=np.int64)
        object.__setattr__(
            self, "vertices", tuple((float(x), float(y), float(z)) for x, y, z in pts[hv])
        )
        self._build(pts, hull)

    def _build(self, pts: FloatArray, hull: Any) -> None:
        hv = np.asarray(hull.vertices, dtype=np.int64)
        remap = -np.ones(len(pts), dtype=np.int64)
        remap[hv] = np.arange(len(hv))
        verts = pts[hv]
        scale = max(1.0, float(np.max(np.ptp(verts, axis=0))))
        eq = np.asarray(hull.equations)
        simp = remap[np.asarray(hull.simplices)]
        normals: list[FloatArray] = []
        faces: list[list[tuple[int, int, int]]] = []
        for s, row in zip(simp, eq, strict=True):
            n = row[:3] / np.linalg.norm(row[:3])
            i, j, k = (int(x) for x in s)
            if np.dot(np.cross(verts[j] - verts[i], verts[k] - verts[i]), n) < 0.0:
                j, k = k, j
            b = -row[3] / np.linalg.norm(row[:3])
            for f, m in enumerate(normals):
                if np.max(np.abs(m - n)) <= 1e-12 and abs(float(m @ verts[faces[f][0][0]]) - b) <= (
                    1e-12 * scale
                ):
                    faces[f].append((i, j, k))
                    break
            else:
                normals.append(n)
                faces.append([(i, j, k)])
        nrm = np.array(normals)
        offsets = np.max(verts @ nrm.T, axis=0)  # b_f = max_v n_f·v: every vertex satisfies
        rec, hs, tri, edges = _polytope_record(_k.KIND_POLYTOPE, verts, nrm, offsets, faces)
        object.__setattr__(self, "_rec", rec)
        object.__setattr__(self, "_one", _solo(rec))
        object.__setattr__(self, "_halfspaces", hs)
        object.__setattr__(self, "_tri", tri)
        object.__setattr__(self, "_edges", edges)

    def _support(self, u: FloatArray) -> FloatArray:
        v = self.vertex_array
        return np.array(v[int(np.argmax(v @ u))])

    @property
    def vertex_array(self) -> FloatArray:
        """The hull vertices as a read-only (V, 3) array."""
        nf = int(self._rec[12])
        nv = int(self._rec[13])
        o = _k.POLY_HEAD + _k.FACE_W * nf
        return self._rec[o : o + 3 * nv].reshape(nv, 3)

    @property
    def triangles(self) -> IntArray:
        """(T, 3) outward-oriented triangles, indices into ``vertex_array``."""
        return self._tri

    @property
    def halfspaces(self) -> tuple[FloatArray, FloatArray]:
        """(A, b) with P = {x : A x <= b}; the rows of A are unit outward face normals."""
        return self._halfspaces[:, :3], self._halfspaces[:, 3]

    @property
    def edges(self) -> FloatArray:
        """(E, 2, 3): the end points of every edge of P (diagonals of faces excluded)."""
        return self._edges

    @property
    def n_faces(self) -> int:
        """Number of faces (coplanar hull triangles merged)."""
        return int(self._rec[12])

    @property
    def bounds(self) -> Bounds3D:
        """(xmin, ymin, zmin, xmax, ymax, zmax)."""
        return tuple(float(x) for x in self._rec[6:12])  # type: ignore[return-value]

    def translated(self, v: ArrayLike) -> Polytope:
        """The polytope moved by the vector v."""
        d = np.array(_finite_vec3(v, "v"))
        return Polytope(self.vertex_array + d)

    def mesh(self, resolution: int = 16) -> tuple[FloatArray, IntArray]:
        """(vertex_array, triangles), exact and outward-oriented (``resolution`` is
        validated but unused)."""
        _resolution(resolution)
        return np.array(self.vertex_array), np.array(self._tri)


Shape3D: TypeAlias = Sphere | Box3D | Ellipsoid | Polytope
"""Any 3D obstacle shape."""


# ----------------------------------------------------------------------------------
# workspace
# ----------------------------------------------------------------------------------


@dataclass(frozen=True, init=False)
class Workspace3D:
    """A bounded convex workspace W (a Box3D or a Sphere); O_0 = closure(R³ ∖ W).

    ``distance`` is d(p, O_0): the distance to ∂W from inside W, 0 outside.
    """

    shape: Box3D | Sphere
    _rec: FloatArray = field(init=False, repr=False, compare=False, hash=False)
    _one: FloatArray = field(init=False, repr=False, compare=False, hash=False)

    def __init__(self, shape: Box3D | Sphere) -> None:
        if not isinstance(shape, Box3D | Sphere):
            raise ValueError(f"workspace shape must be a Box3D or a Sphere, got {type(shape)}")
        object.__setattr__(self, "shape", shape)
        self.__post_init__()

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rec", self.shape._rec)
        object.__setattr__(self, "_one", _solo(None, self.shape._rec))

    @property
    def is_convex(self) -> bool:
        """Always True (chapter 5 needs a convex W)."""
        return True

    @property
    def bounds(self) -> Bounds3D:
        """(xmin, ymin, zmin, xmax, ymax, zmax) of W."""
        return self.shape.bounds

    @property
    def size(self) -> float:
        """The scale of W (see the shape's ``size``)."""
        return self.shape.size

    def distance(self, p: ArrayLike) -> float:
        """d(p, O_0): distance from p to ∂W from inside W, 0 outside."""
        x, y, z = _xyz(p)
        return float(_k.scene_workspace_distance(self._one, x, y, z))

    def closest_point(self, p: ArrayLike) -> tuple[FloatArray, int]:
        """(Π(p, O_0), number of distinct closest points); (p, 1) outside int W.

        Ties are faces within 1e-9·max(1, |p|, size) of the minimum (a cube's centre
        has 6); the centre of a spherical W returns ``COUNT_CONTINUUM`` (every point of
        ∂W is closest) with one of them.
        """
        x, y, z = _xyz(p)
        _, cx, cy, cz, cnt = _k.workspace_closest(self._rec, x, y, z)
        return np.array([cx, cy, cz]), int(cnt)

    def segment_distance(self, a: ArrayLike, b: ArrayLike) -> float:
        """d(Ls(a, b), O_0): 0 when the segment leaves int W, else the smaller endpoint
        distance (p ↦ d(p, O_0) is concave on the convex W)."""
        return min(self.distance(a), self.distance(b))

    def ray_distance(self, origin: ArrayLike, direction: ArrayLike) -> float:
        """Distance along the ray to the first point of O_0: the exit from W (0 when the
        origin is not in the interior of W)."""
        return _ray(self._one, origin, direction)

    def contains(self, p: ArrayLike) -> bool:
        """p ∈ W (closed)."""
        return self.shape.contains(p)

    def translated(self, v: ArrayLike) -> Workspace3D:
        """The workspace moved by the vector v."""
        return Workspace3D(self.shape.translated(v))

    def mesh(self, resolution: int = 16) -> tuple[FloatArray, IntArray]:
        """The mesh of ∂W (normals pointing out of W)."""
        return self.shape.mesh(resolution)

    COUNT_CONTINUUM = _k.COUNT_CONTINUUM


# ----------------------------------------------------------------------------------
# distances between shapes (not hot path)
# ----------------------------------------------------------------------------------


def shape_distance_bounds_3d(a: Shape3D, b: Shape3D) -> tuple[float, float]:
    """(lower, upper) bounds on d(A, B) from GJK with exact support functions.

    ``upper`` = |Π_A − Π_B| for points of A and B; ``lower`` = the width of the slab
    between the separating planes ⟂ v, a certificate.  GJK stops when
    upper − lower <= 1e-13·max(1, sizes); on polytopes and boxes it ends exactly.
    """
    _check_shape(a, "a")
    _check_shape(b, "b")
    up, lo, *_ = _k.gjk_distance(a._rec, b._rec, _GJK_RTOL)
    return float(lo), float(up)


def shape_distance_3d(a: Shape3D, b: Shape3D) -> float:
    """d(A, B) = min over p ∈ A, q ∈ B of |p − q| for two convex obstacles (0 if they meet).

    Sphere–X is exact: max(0, d(c, X) − R); box–box exact (the per-axis gaps); every
    other pair runs GJK with exact support functions (finite and exact on polytopes,
    to the certified gap 1e-13·scale on ellipsoids) and returns its upper bound.  For
    the thesis's r̄ = min_{i≠j} d(O_i, O_j) (Assumption 5.1); not a hot path.
    """
    _check_shape(a, "a")
    _check_shape(b, "b")
    if isinstance(a, Sphere) or isinstance(b, Sphere):
        s, other = (a, b) if isinstance(a, Sphere) else (b, a)
        assert isinstance(s, Sphere)
        return max(0.0, other.distance(s.center) - s.radius)
    if isinstance(a, Box3D) and isinstance(b, Box3D):
        gap = np.maximum(
            0.0, np.maximum(np.array(a.min) - np.array(b.max), np.array(b.min) - np.array(a.max))
        )
        return float(np.sqrt(np.sum(gap * gap)))
    _, up = shape_distance_bounds_3d(a, b)
    return up


def _check_shape(s: object, name: str) -> None:
    if not isinstance(s, Sphere | Box3D | Ellipsoid | Polytope):
        raise ValueError(f"{name} must be a Sphere, Box3D, Ellipsoid or Polytope, got {type(s)}")


def _farthest_distance(shape: Shape3D, y: FloatArray) -> float:
    """max over q ∈ A of |q − y| (attained at an extreme point of A)."""
    if isinstance(shape, Sphere):
        return float(np.linalg.norm(np.array(shape.center) - y)) + shape.radius
    if isinstance(shape, Box3D | Polytope):
        return float(np.max(np.linalg.norm(shape.vertex_array - y, axis=1)))
    return _ellipsoid_farthest(shape, y)


def _ellipsoid_farthest(e: Ellipsoid, y: FloatArray) -> float:
    """max over q ∈ ∂E of |q − y|, from the Lagrange condition.

    In E's frame (semi-axes e_i, point y), stationary points are
    x_i = e_i² y_i / (e_i² − μ) with Σ (x_i/e_i)² = 1; the farthest one has the largest
    multiplier μ >= e_max².  F(μ) = Σ (e_i y_i / (μ − e_i²))² decreases on (e_max², ∞);
    if F(e_max²⁺) > 1 the root is found by bisection, else μ = e_max² and the
    coordinates of the longest axes take the remaining mass (several farthest points).
    """
    r = e.rotation_matrix
    ax = np.array(e.semi_axes)
    u = (np.asarray(y, dtype=np.float64) - np.array(e.center)) @ r
    emax2 = float(np.max(ax) ** 2)
    long_ = ax * ax == emax2

    a2 = ax * ax
    short = ~long_

    def f(mu: float) -> float:
        return float(np.sum((ax * u / (mu - a2)) ** 2))

    if np.any(u[long_] != 0.0):
        f0 = np.inf
    else:
        f0 = float(np.sum((ax[short] * u[short] / (emax2 - a2[short])) ** 2))
    if f0 > 1.0:
        lo = emax2
        hi = emax2 + float(np.linalg.norm(ax * u)) + 1e-300
        for _ in range(300):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            if f(mid) > 1.0:
                lo = mid
            else:
                hi = mid
        x = a2 * u / (a2 - hi)
        return float(np.linalg.norm(x - u))
    x = np.zeros(3)
    x[short] = a2[short] * u[short] / (a2[short] - emax2)
    rest = max(0.0, 1.0 - float(np.sum((x / ax) ** 2)))
    return float(math.sqrt(float(np.sum((x - u)[short] ** 2)) + emax2 * rest))


def workspace_distance_to_3d(ws: Workspace3D, shape: Shape3D) -> float:
    """d(O_0, A): distance from the obstacle A to the complement of the workspace.

    0 when A is not inside int W.  For a box W it is min over the six faces of the gap
    between the face and A's support plane; for a spherical W (centre c, radius R) it is
    R − max_{q ∈ A} |q − c|.  Exact (ellipsoids: the farthest-point multiplier equation).
    """
    if not isinstance(ws, Workspace3D):
        raise ValueError(f"ws must be a Workspace3D, got {type(ws)}")
    _check_shape(shape, "shape")
    w = ws.shape
    if isinstance(w, Box3D):
        gaps = []
        for i in range(3):
            e = np.zeros(3)
            e[i] = 1.0
            gaps.append(float(shape.support(-e)[i]) - w.min[i])
            gaps.append(w.max[i] - float(shape.support(e)[i]))
        return max(0.0, min(gaps))
    far = _farthest_distance(shape, np.array(w.center))
    return max(0.0, w.radius - far)
