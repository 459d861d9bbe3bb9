"""Random 2D worlds that satisfy the thesis's assumptions by construction."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.spatial import ConvexHull

from hybridnav.geometry import Box, Disk, Ellipse, Polygon
from hybridnav.world import Obstacle2D, World

SHAPES = ("disk", "ellipse", "polygon", "box")


def _random_shape(rng: np.random.Generator, kind: str, c: np.ndarray, R: float) -> Obstacle2D:
    """A convex shape of the given kind inside the disk B_R(c)."""
    if kind == "disk":
        return Disk((float(c[0]), float(c[1])), float(R * rng.uniform(0.5, 1.0)))
    if kind == "ellipse":
        a = R * rng.uniform(0.6, 1.0)
        b = a * rng.uniform(0.15, 0.9)
        angle = float(rng.uniform(0.0, math.pi))
        return Ellipse((float(c[0]), float(c[1])), (float(a), float(b)), angle)
    if kind == "box":
        h = R / math.sqrt(2.0) * rng.uniform(0.4, 1.0, 2)
        h[1] = max(h[1], 0.15 * R)
        lo = (float(c[0] - h[0]), float(c[1] - h[1]))
        return Box(lo, (float(c[0] + h[0]), float(c[1] + h[1])))
    # a convex polygon: the hull of points on an ellipse-ish ring
    n = int(rng.integers(3, 9))
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    # keep the gaps below π so the hull has the centre inside and decent area
    while np.max(np.diff(np.concatenate([angles, angles[:1] + 2 * math.pi]))) > 0.9 * math.pi:
        angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    radii = R * rng.uniform(0.6, 1.0, n)
    pts = c + np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)
    hull = ConvexHull(pts)
    return Polygon([(float(pts[i, 0]), float(pts[i, 1])) for i in hull.vertices])


def random_convex_world_2d(
    rng: np.random.Generator,
    n_obstacles: int = 6,
    extent: float = 10.0,
    size: tuple[float, float] = (0.5, 2.0),
    min_separation: float = 1.5,
    target_clearance: float = 1.0,
    shapes: Sequence[str] = SHAPES,
    max_tries: int = 2000,
    blocking: Sequence[float] | None = None,
    n_blocking: int = 0,
) -> World:
    """Convex obstacles in [−extent, extent]², pairwise more than ``min_separation`` apart.

    Each obstacle lies inside a disk B_R(c) with R drawn from ``size``; disks are placed
    by rejection so that ‖c_i − c_j‖ − R_i − R_j > min_separation and ‖c_i‖ − R_i >
    target_clearance, which bounds d(O_i, O_j) and d(0, O_i) from below (Assumption 3.1
    by construction).  Fewer obstacles come back if the region fills up.

    ``blocking`` (a start point) with ``n_blocking`` > 0 puts the first obstacles' centres
    on the straight path from that point to the target, so runs from it must avoid them.
    """
    for kind in shapes:
        if kind not in SHAPES:
            raise ValueError(f"unknown shape kind {kind!r}; known: {', '.join(SHAPES)}")
    centres: list[np.ndarray] = []
    radii: list[float] = []
    obstacles: list[Obstacle2D] = []
    tries = 0
    while len(obstacles) < n_obstacles and tries < max_tries:
        tries += 1
        R = float(rng.uniform(*size))
        if blocking is not None and len(obstacles) < n_blocking and tries < max_tries // 2:
            c = np.asarray(blocking, dtype=float) * rng.uniform(0.15, 0.85)
            c = c + rng.normal(0.0, 0.3 * R, 2)
        else:
            c = rng.uniform(-extent + R, extent - R, 2)
        if np.linalg.norm(c) - R <= target_clearance:
            continue
        if any(
            np.linalg.norm(c - cj) - R - Rj <= min_separation
            for cj, Rj in zip(centres, radii, strict=True)
        ):
            continue
        centres.append(c)
        radii.append(R)
        obstacles.append(_random_shape(rng, str(rng.choice(list(shapes))), c, R))
    return World(tuple(obstacles))


def random_free_points(
    rng: np.random.Generator, world: World, n: int, extent: float, clearance: float
) -> np.ndarray:
    """n points in [−extent, extent]² at least ``clearance`` from every obstacle."""
    out: list[np.ndarray] = []
    scene = world.scene
    while len(out) < n:
        p = rng.uniform(-extent, extent, 2)
        if scene.clearance(float(p[0]), float(p[1])) >= clearance:
            out.append(p)
    return np.array(out).reshape(n, 2)
