"""Random non-convex 2D worlds for chapter 4, admissible for a given α and ra.

Obstacles are L, U and C shapes, star-ish polygons and notched boxes, at random
orientations.  They are placed by rules that aim at Assumptions 4.1–4.2 and Lemma 4.3
(every slot or opening is either clearly narrower than 2α, so the closing fills it, or
clearly wider; two obstacles are either more than 2α apart or placed a small gap from
each other — or from the wall — so that they fuse), and every world is then *checked*
with :func:`hybridnav.control.admissibility.admissibility`: an obstacle whose addition
makes α inadmissible is rejected and drawn again.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
import shapely.affinity
from numpy.typing import NDArray

from hybridnav.control.admissibility import admissibility
from hybridnav.geometry import Box, Polygon, Workspace
from hybridnav.geometry.reshaping import ReshapedWorld, reshape
from hybridnav.world import World

__all__ = [
    "NONCONVEX_SHAPES",
    "START_REGIONS",
    "random_nonconvex_shape",
    "random_nonconvex_world_2d",
    "random_start_points",
]

NONCONVEX_SHAPES = ("L", "U", "C", "star", "notched")
START_REGIONS = ("V_ra", "W_ra")

_SEPARATION_MARGIN = 0.15
"""Unfused obstacles are more than 2α(1 + this) apart (and from the wall)."""


# ----------------------------------------------------------------------------------
# shapes (local frame, then rotated and moved)
# ----------------------------------------------------------------------------------


def _slot_width(rng: np.random.Generator, alpha: float, fill: bool) -> float:
    """A slot or opening width clearly below 2α (the closing fills it) or clearly above."""
    return float(alpha * (rng.uniform(0.3, 1.4) if fill else rng.uniform(2.6, 3.4)))


def _shape_L(rng: np.random.Generator, R: float, alpha: float) -> shapely.Polygon:
    t = R * rng.uniform(0.3, 0.6)
    a = R * rng.uniform(1.0, 2.0)
    b = R * rng.uniform(1.0, 2.0)
    return shapely.union_all([shapely.box(0, 0, a, t), shapely.box(0, 0, t, b)])


def _shape_U(rng: np.random.Generator, R: float, alpha: float) -> shapely.Polygon:
    t = R * rng.uniform(0.3, 0.55)
    w = _slot_width(rng, alpha, bool(rng.random() < 0.4))
    h = max(R * rng.uniform(1.2, 2.2), t + 0.8 * w)
    return shapely.box(0, 0, 2 * t + w, h).difference(shapely.box(t, t, t + w, h + 1.0))


def _shape_C(rng: np.random.Generator, R: float, alpha: float) -> shapely.Polygon:
    """A box with a cavity opening on one side through a gap wider than 2α."""
    t = R * rng.uniform(0.3, 0.5)
    g = _slot_width(rng, alpha, False)
    lip = R * rng.uniform(0.3, 0.7)
    inner_h = g + 2 * lip
    inner_w = max(R * rng.uniform(1.0, 2.0), 2.2 * alpha)
    outer = shapely.box(0, 0, inner_w + 2 * t, inner_h + 2 * t)
    cavity = shapely.box(t, t, t + inner_w, t + inner_h)
    mouth = shapely.box(t + inner_w - 1e-9, t + lip, inner_w + 2 * t + 1.0, t + lip + g)
    return outer.difference(cavity).difference(mouth)


def _shape_star(rng: np.random.Generator, R: float, alpha: float) -> shapely.Polygon:
    n = int(rng.integers(5, 9))
    inner = R * rng.uniform(0.45, 0.75)
    base = np.arange(2 * n) * math.pi / n
    ang = base + rng.uniform(-0.25, 0.25, 2 * n) * math.pi / n
    rad = np.where(np.arange(2 * n) % 2 == 0, R * rng.uniform(0.85, 1.0, 2 * n), inner)
    return shapely.Polygon(np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]))


def _shape_notched(rng: np.random.Generator, R: float, alpha: float) -> shapely.Polygon:
    a = R * rng.uniform(0.8, 1.4)
    b = R * rng.uniform(0.5, 1.0)
    box = shapely.box(-a, -b, a, b)
    cuts = []
    for side in rng.choice(4, size=int(rng.integers(1, 4)), replace=False):
        along = a if side in (0, 2) else b  # half-length of that side
        across = b if side in (0, 2) else a  # half-depth behind it
        w = _slot_width(rng, alpha, bool(rng.random() < 0.5))
        if w > 1.6 * along:  # no room for a wide notch on this side: a narrow one
            w = _slot_width(rng, alpha, True)
        if w > 1.6 * along:
            continue
        c = rng.uniform(-along + 0.6 * w, along - 0.6 * w)
        depth = 2 * across * rng.uniform(0.25, 0.45)  # two opposite notches never meet
        if side == 0:  # bottom
            cuts.append(shapely.box(c - w / 2, -b - 1.0, c + w / 2, -b + depth))
        elif side == 2:  # top
            cuts.append(shapely.box(c - w / 2, b - depth, c + w / 2, b + 1.0))
        elif side == 1:  # right
            cuts.append(shapely.box(a - depth, c - w / 2, a + 1.0, c + w / 2))
        else:  # left
            cuts.append(shapely.box(-a - 1.0, c - w / 2, -a + depth, c + w / 2))
    return box.difference(shapely.union_all(cuts)) if cuts else box


_BUILDERS = {
    "L": _shape_L,
    "U": _shape_U,
    "C": _shape_C,
    "star": _shape_star,
    "notched": _shape_notched,
}


def random_nonconvex_shape(
    rng: np.random.Generator, kind: str, size: float, alpha: float
) -> shapely.Polygon | None:
    """A random obstacle of the given kind, about ``size`` across its arms, centred on
    its centroid at a random orientation; None when the draw is degenerate."""
    if kind not in _BUILDERS:
        raise ValueError(f"unknown shape kind {kind!r}; known: {', '.join(NONCONVEX_SHAPES)}")
    g = _BUILDERS[kind](rng, float(size), float(alpha))
    if isinstance(g, shapely.MultiPolygon):  # notches that cut a corner off
        g = max(g.geoms, key=lambda p: p.area)
    if not isinstance(g, shapely.Polygon) or g.is_empty or g.interiors or not g.is_valid:
        return None
    g = shapely.affinity.rotate(g, float(rng.uniform(0.0, 2.0 * math.pi)), use_radians=True)
    c = g.centroid
    return shapely.affinity.translate(g, -c.x, -c.y)


# ----------------------------------------------------------------------------------
# worlds
# ----------------------------------------------------------------------------------


def _place_at_gap(
    shape: shapely.Polygon,
    other: shapely.geometry.base.BaseGeometry,
    anchor: NDArray[np.float64],
    direction: NDArray[np.float64],
    gap: float,
) -> shapely.Polygon | None:
    """``shape`` moved along ``anchor + ρ·direction`` to (about) distance ``gap`` from
    ``other``, by bisection on ρ."""
    lo, hi = 0.0, 1.0
    moved = shapely.affinity.translate(shape, *(anchor + hi * direction))
    for _ in range(60):
        if moved.distance(other) > gap:
            break
        hi *= 2.0
        moved = shapely.affinity.translate(shape, *(anchor + hi * direction))
    else:
        return None
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        moved = shapely.affinity.translate(shape, *(anchor + mid * direction))
        if moved.distance(other) > gap:
            hi = mid
        else:
            lo = mid
    return shapely.affinity.translate(shape, *(anchor + hi * direction))


def _at_wall(
    rng: np.random.Generator, g: shapely.Polygon, extent: float, gap: float
) -> shapely.Polygon:
    """``g`` moved next to a random wall of [−extent, extent]²: ``gap`` inside it, or
    (probability 0.3) across it by up to a third of its depth (then O_i ∩ O_0 ≠ ∅)."""
    side = int(rng.integers(4))
    x0, y0, x1, y1 = g.bounds
    depth = (y1 - y0) if side in (0, 2) else (x1 - x0)
    offset = -depth * rng.uniform(0.05, 0.33) if rng.random() < 0.3 else gap
    t = float(rng.uniform(-0.7, 0.7) * extent)
    if side == 0:  # bottom wall y = −extent
        dx, dy = t - 0.5 * (x0 + x1), -extent + offset - y0
    elif side == 2:  # top
        dx, dy = t - 0.5 * (x0 + x1), extent - offset - y1
    elif side == 1:  # right
        dx, dy = extent - offset - x1, t - 0.5 * (y0 + y1)
    else:  # left
        dx, dy = -extent + offset - x0, t - 0.5 * (y0 + y1)
    return shapely.affinity.translate(g, dx, dy)


def _to_polygon(g: shapely.Polygon) -> Polygon:
    return Polygon(np.asarray(g.exterior.coords)[:-1])


def random_nonconvex_world_2d(
    rng: np.random.Generator,
    alpha: float,
    ra: float,
    n_obstacles: int = 8,
    extent: float = 10.0,
    size: tuple[float, float] = (1.0, 2.2),
    shapes: Sequence[str] = NONCONVEX_SHAPES,
    fuse_prob: float = 0.35,
    bounded: bool = False,
    wall_fuse_prob: float = 0.25,
    target_clearance: float | None = None,
    max_tries: int = 300,
) -> World:
    """Non-convex obstacles in [−extent, extent]², admissible for (α, ra) (Assumption 4.1,
    Lemma 4.3, Assumption 4.2), checked with :func:`admissibility`.

    Each obstacle is drawn from ``shapes`` (see :data:`NONCONVEX_SHAPES`) with arms about
    ``size`` long and placed either (probability ``fuse_prob``, when another obstacle
    exists) a gap in [0.1α, 0.5α] from a random earlier one, so that the closing fuses
    them; or (``bounded`` worlds, probability ``wall_fuse_prob``) that gap from a wall
    of the workspace [−extent, extent]², or across it; or anywhere more than
    2α(1 + 15 %) from every other obstacle and from the wall.  Every obstacle keeps
    ``target_clearance`` (default 2α, which keeps the target out of the reshaped
    obstacles: d(0, O^M) ≥ α) from the target.  A draw that breaks a rule, or after
    which α is no longer admissible, is rejected; after ``max_tries`` draws the world
    comes back with fewer obstacles.  Reproducible from ``rng``.
    """
    a = float(alpha)
    r = float(ra)
    if not (math.isfinite(a) and math.isfinite(r) and 0.0 < r < a):
        raise ValueError(f"need 0 < ra < alpha, got ra = {ra!r}, alpha = {alpha!r}")
    for kind in shapes:
        if kind not in _BUILDERS:
            raise ValueError(f"unknown shape kind {kind!r}; known: {', '.join(NONCONVEX_SHAPES)}")
    if not shapes:
        raise ValueError("shapes must name at least one shape kind")
    clear = 2.0 * a if target_clearance is None else float(target_clearance)
    far = 2.0 * a * (1.0 + _SEPARATION_MARGIN)
    frame = shapely.box(-extent, -extent, extent, extent)
    workspace = Workspace(Box((-extent, -extent), (extent, extent))) if bounded else None
    placed: list[shapely.Polygon] = []
    obstacles: list[Polygon] = []
    origin = shapely.Point(0.0, 0.0)
    tries = 0
    while len(obstacles) < n_obstacles and tries < max_tries:
        tries += 1
        kind = str(rng.choice(list(shapes)))
        g = random_nonconvex_shape(rng, kind, float(rng.uniform(*size)), a)
        if g is None:
            continue
        mode = "free"
        u = rng.random()
        if placed and u < fuse_prob:
            mode = "fuse"
        elif bounded and u < fuse_prob + wall_fuse_prob:
            mode = "wall"
        gap = float(a * rng.uniform(0.1, 0.5))
        partner = -1
        cand: shapely.Polygon | None
        if mode == "fuse":
            partner = int(rng.integers(len(placed)))
            phi = float(rng.uniform(0.0, 2.0 * math.pi))
            c = placed[partner].representative_point()
            direction = np.array([math.cos(phi), math.sin(phi)])
            cand = _place_at_gap(g, placed[partner], np.array([c.x, c.y]), direction, gap)
        elif mode == "wall":
            cand = _at_wall(rng, g, extent, gap)
        else:
            x0, y0, x1, y1 = g.bounds
            lo = -extent - min(x0, y0)
            hi = extent - max(x1, y1)
            if hi <= lo:
                continue
            cand = shapely.affinity.translate(g, *rng.uniform(lo, hi, 2))
        if cand is None:
            continue
        if cand.distance(origin) < clear:
            continue
        if mode != "wall" and not frame.buffer(-far if bounded else 0.0).contains(cand):
            continue
        if mode == "wall" and not frame.buffer(extent * 0.5).contains(cand):
            continue
        if any(k != partner and cand.distance(p) <= far for k, p in enumerate(placed)) or (
            mode == "fuse" and cand.distance(placed[partner]) < 0.5 * gap
        ):
            continue
        try:
            poly = _to_polygon(cand)
        except ValueError:
            continue
        world = World((*obstacles, poly), workspace)
        try:
            ok = admissibility(world, a, r).ok
        except ValueError:
            ok = False
        if not ok:
            continue
        placed.append(cand)
        obstacles.append(poly)
    return World(tuple(obstacles), workspace)


# ----------------------------------------------------------------------------------
# starts
# ----------------------------------------------------------------------------------


def random_start_points(
    rng: np.random.Generator,
    world: World,
    n: int,
    alpha: float,
    ra: float,
    region: str = "V_ra",
    extent: float | None = None,
    min_target_distance: float = 0.0,
    reshaped: ReshapedWorld | None = None,
    max_draws: int = 200_000,
) -> NDArray[np.float64]:
    """n starts drawn uniformly in V_ra (default) or W_ra, shape (n, 2).

    ``"V_ra"``: at least ra from the reshaped obstacles M(O_W, α) and O^M_0 (and from the
    true ones), the set Theorem 4.1 covers; ``"W_ra"``: at least ra from the true
    obstacles and the wall only (starts the reshaping may have covered).  The draws are in
    the workspace's bounding box, or in [−extent, extent]² for an unbounded world
    (default: the box around the obstacles and the target grown by 2α); points closer
    than ``min_target_distance`` to the target are skipped.  Raises RuntimeError if
    ``max_draws`` draws do not give n points.
    """
    if region not in START_REGIONS:
        raise ValueError(f"unknown start region {region!r}; known: {', '.join(START_REGIONS)}")
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    r = float(ra)
    rw: ReshapedWorld | None = None
    if region == "V_ra":
        rw = reshape(world.obstacles, world.workspace, alpha) if reshaped is None else reshaped
    if world.workspace is not None:
        x0, y0, x1, y1 = world.workspace.bounds
    elif extent is not None:
        x0, y0, x1, y1 = -extent, -extent, extent, extent
    else:
        x0, y0, x1, y1 = world.bounds(2.0 * float(alpha))
    scene = world.scene
    out: list[tuple[float, float]] = []
    draws = 0
    while len(out) < n:
        if draws >= max_draws:
            raise RuntimeError(
                f"only {len(out)} of {n} starts found in {region} after {max_draws} draws"
            )
        draws += 1
        px = float(rng.uniform(x0, x1))
        py = float(rng.uniform(y0, y1))
        if math.hypot(px, py) < min_target_distance:
            continue
        if scene.clearance(px, py) < r:
            continue
        if rw is not None and rw.distance(px, py) < r:
            continue
        out.append((px, py))
    return np.array(out, dtype=np.float64).reshape(n, 2)
