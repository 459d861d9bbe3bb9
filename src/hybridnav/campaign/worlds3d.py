"""Random 3D worlds that satisfy Assumption 5.1 by construction (chapter 5).

Every obstacle is drawn inside a ball B_R(c); the balls are placed by rejection so that
‖c_i − c_j‖ − R_i − R_j > ``min_separation`` and ‖c_i‖ − R_i > ``target_clearance``,
which bound d(O_i, O_j) and d(0, O_i) from below; with a bounded workspace, every ball
also keeps more than ``min_separation`` from the workspace boundary ∂W, bounding
d(O_0, O_i).  So r̄ > ``min_separation`` (5.1) and d(0, O_W) > ``target_clearance``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull

from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Sphere, Workspace3D
from hybridnav.world import World

SHAPES_3D = ("sphere", "ellipsoid", "box", "polytope")
WORKSPACES_3D = ("box", "sphere")


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A rotation matrix drawn uniformly from SO(3) (QR of a Gaussian matrix)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0.0:
        q[:, 0] = -q[:, 0]
    return np.asarray(q, dtype=float)


def _random_shape(rng: np.random.Generator, kind: str, c: np.ndarray, R: float) -> Any:
    """A convex 3D shape of the given kind inside the ball B_R(c)."""
    cc = (float(c[0]), float(c[1]), float(c[2]))
    if kind == "sphere":
        return Sphere(cc, float(R * rng.uniform(0.5, 1.0)))
    if kind == "ellipsoid":
        a = R * rng.uniform(0.6, 1.0)
        axes = a * np.array([1.0, rng.uniform(0.25, 0.9), rng.uniform(0.25, 0.9)])
        return Ellipsoid(cc, tuple(float(v) for v in axes), random_rotation(rng))
    if kind == "box":
        h = R / math.sqrt(3.0) * rng.uniform(0.4, 1.0, 3)
        h = np.maximum(h, 0.15 * R)
        return Box3D(tuple(float(v) for v in c - h), tuple(float(v) for v in c + h))
    if kind == "polytope":
        # the hull of points on a sphere of radius ≤ R, kept only if it is not too flat
        for _ in range(100):
            n = int(rng.integers(4, 13))
            u = rng.normal(size=(n, 3))
            u /= np.linalg.norm(u, axis=1, keepdims=True)
            pts = c + (R * rng.uniform(0.6, 1.0, n))[:, None] * u
            try:
                hull = ConvexHull(pts)
            except Exception:  # degenerate draw (coplanar points)
                continue
            if hull.volume > 0.08 * R**3:
                return Polytope([tuple(float(v) for v in pts[i]) for i in hull.vertices])
        raise RuntimeError("could not draw a non-degenerate polytope")
    raise ValueError(f"unknown shape kind {kind!r}; known: {', '.join(SHAPES_3D)}")


def _workspace(kind: str, extent: float) -> tuple[Any, Any]:
    """The workspace W ([−extent, extent]³ or the ball B_extent(0)) and a function
    giving the distance from a ball B_R(c) ⊂ W to ∂W."""
    if kind == "box":

        def gap(c: np.ndarray, R: float) -> float:
            return float(extent - np.max(np.abs(c))) - R

        return Workspace3D(Box3D((-extent,) * 3, (extent,) * 3)), gap
    if kind == "sphere":

        def gap(c: np.ndarray, R: float) -> float:
            return extent - float(np.linalg.norm(c)) - R

        return Workspace3D(Sphere((0.0, 0.0, 0.0), extent)), gap
    raise ValueError(f"unknown workspace kind {kind!r}; known: {', '.join(WORKSPACES_3D)}")


def random_convex_world_3d(
    rng: np.random.Generator,
    n_obstacles: int = 6,
    extent: float = 8.0,
    size: tuple[float, float] = (0.5, 2.0),
    min_separation: float = 1.5,
    target_clearance: float = 1.0,
    shapes: Sequence[str] = SHAPES_3D,
    max_tries: int = 2000,
    blocking: Sequence[float] | None = None,
    n_blocking: int = 0,
    workspace: str | None = None,
) -> World:
    """Convex obstacles in [−extent, extent]³, pairwise more than ``min_separation`` apart.

    Each obstacle lies inside a ball B_R(c) with R drawn from ``size`` (see the module
    docstring for why Assumption 5.1 holds).  Fewer obstacles come back if the region
    fills up.  ``workspace`` is None (unbounded R³), ``"box"`` ([−extent, extent]³) or
    ``"sphere"`` (B_extent(0)); obstacles then also keep ``min_separation`` from ∂W.

    ``blocking`` (a start point) with ``n_blocking`` > 0 puts the first obstacles' centres
    on the straight path from that point to the target, so runs from it must avoid them.
    """
    for kind in shapes:
        if kind not in SHAPES_3D:
            raise ValueError(f"unknown shape kind {kind!r}; known: {', '.join(SHAPES_3D)}")
    ws, gap = _workspace(workspace, extent) if workspace is not None else (None, None)
    centres: list[np.ndarray] = []
    radii: list[float] = []
    obstacles: list[Any] = []
    tries = 0
    while len(obstacles) < n_obstacles and tries < max_tries:
        tries += 1
        R = float(rng.uniform(*size))
        if blocking is not None and len(obstacles) < n_blocking and tries < max_tries // 2:
            c = np.asarray(blocking, dtype=float) * rng.uniform(0.15, 0.85)
            c = c + rng.normal(0.0, 0.3 * R, 3)
        else:
            c = rng.uniform(-extent + R, extent - R, 3)
        if np.linalg.norm(c) - R <= target_clearance:
            continue
        if gap is not None and gap(c, R) <= min_separation:
            continue
        if any(
            np.linalg.norm(c - cj) - R - Rj <= min_separation
            for cj, Rj in zip(centres, radii, strict=True)
        ):
            continue
        centres.append(c)
        radii.append(R)
        obstacles.append(_random_shape(rng, str(rng.choice(list(shapes))), c, R))
    return World(tuple(obstacles), ws, 3)


def random_sphere_world_3d(
    rng: np.random.Generator,
    n_obstacles: int = 6,
    extent: float = 8.0,
    size: tuple[float, float] = (0.5, 2.0),
    min_separation: float = 1.5,
    target_clearance: float = 1.0,
    max_tries: int = 2000,
    blocking: Sequence[float] | None = None,
    n_blocking: int = 0,
    bounded: bool = True,
) -> World:
    """A sphere world (§5.5): spherical obstacles, and W = B_extent(0) if ``bounded``."""
    return random_convex_world_3d(
        rng,
        n_obstacles=n_obstacles,
        extent=extent,
        size=size,
        min_separation=min_separation,
        target_clearance=target_clearance,
        shapes=("sphere",),
        max_tries=max_tries,
        blocking=blocking,
        n_blocking=n_blocking,
        workspace="sphere" if bounded else None,
    )


def random_free_points_3d(
    rng: np.random.Generator,
    world: World,
    n: int,
    extent: float,
    clearance: float,
    max_tries: int = 100_000,
) -> np.ndarray:
    """n points in [−extent, extent]³ at least ``clearance`` from every obstacle and ∂W."""
    out: list[np.ndarray] = []
    scene = world.scene
    for _ in range(max_tries):
        if len(out) == n:
            break
        p = rng.uniform(-extent, extent, 3)
        if scene.clearance(float(p[0]), float(p[1]), float(p[2])) >= clearance:
            out.append(p)
    if len(out) < n:
        raise RuntimeError(f"found only {len(out)} of {n} free points")
    return np.array(out).reshape(n, 3)
