"""Obstacle reshaping M(O_W, α) (4.4): the morphological closing of the obstacle set.

``M(O_W, α) = (O_W ⊕ B°_α) ⊖ B°_α``.  By Remark 4.2 the modified free space is the opening
of the free space, ``V_0 = W_α ⊕ B_α`` with ``W_α`` the free space eroded by α, which is how
it is computed here (shapely ``buffer(−α).buffer(α)`` with ``quad_segs`` segments per
quarter circle).  The result is packed for the hot path like any world: each connected
modified obstacle O^M_i inside the workspace is a :class:`Polygon` (a hole of V_0), and
the modified complement of the workspace O^M_0 is the complement of a :class:`Workspace`
whose boundary is the outer ring of V_0 — non-convex as soon as an obstacle fuses with
the wall.

Numerics.  Disks and ellipses enter the closing as *circumscribed* polygons (4·quad_segs
and max(256, 8·quad_segs) vertices; they exceed the shape by at most R(1/cos(π/n) − 1)
≈ 7.5e-5·R at the default), so ``O_W ⊂ O^M`` holds up to GEOS's chipping of convex
corners: the chords of the arcs and GEOS's input simplification cut a convex corner by
up to ~2.5e-4·α (more for very sharp corners).  Flat faces are exact; the arcs of radius
α the closing creates are chords of the true arcs (sagitta ≈ 7.5e-5·α).  Measured
against the exact closing (tests/geometry/test_reshaping.py), d(x, O^M) is within
~3e-4·α everywhere in V_0 near O^M.
Everything here takes the shapes — the obstacles O_1..O_b and the optional bounded
workspace W — not a :class:`~hybridnav.world.World` (geometry imports nothing above it):
a caller holding a world passes ``world.obstacles, world.workspace``.  The admissibility
of α (Assumptions 4.1–4.2, Lemma 4.3, the bounds ε_h and δ) is a rule of the chapter-4
controller and lives next to it, in :mod:`hybridnav.control.admissibility`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from hybridnav.geometry.scene2d import Scene2D
from hybridnav.geometry.shapes2d import Box, Disk, Ellipse, Polygon, Shape2D, Workspace

__all__ = [
    "DEFAULT_QUAD_SEGS",
    "ReshapedWorld",
    "eroded_free_space",
    "obstacle_union",
    "reshape",
    "reshape_with",
]

DEFAULT_QUAD_SEGS = 64
"""Segments per quarter circle of the closing's arcs (ARCHITECTURE.md: lower leaves
distance errors near 1e-3·α, much higher hits GEOS artefacts)."""


def _circumscribed(shape: Disk | Ellipse, n: int) -> shapely.Polygon:
    """A polygon with n vertices whose edges touch the disk or ellipse from outside.

    The regular n-gon circumscribed about the unit circle, mapped by the shape's affine
    map (an affine image of a circumscribed polygon is circumscribed), so the polygon
    contains the shape and exceeds it by at most R(1/cos(π/n) − 1).
    """
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    grow = 1.0 / math.cos(math.pi / n)
    if isinstance(shape, Disk):
        cx, cy = shape.center
        r = shape.radius * grow
        return shapely.Polygon(np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)]))
    c = np.array(shape.center)
    pts = c + grow * (shape.point_at(t) - c)
    return shapely.Polygon(pts)


def _obstacle_geometry(o: Any, quad_segs: int) -> BaseGeometry:
    """O_i as a shapely polygon that contains it (exact for polygons and boxes)."""
    if isinstance(o, Disk):
        return _circumscribed(o, 4 * quad_segs)
    if isinstance(o, Ellipse):
        return _circumscribed(o, max(256, 8 * quad_segs))
    if isinstance(o, Polygon | Box):
        return o.to_shapely()
    raise ValueError(f"obstacle reshaping needs 2D shapes, got {type(o).__name__}")


def obstacle_union(
    obstacles: Sequence[Shape2D], quad_segs: int = DEFAULT_QUAD_SEGS
) -> BaseGeometry:
    """O_W = ∪ O_i (i ≥ 1) as one shapely geometry, disks and ellipses circumscribed."""
    return shapely.union_all([_obstacle_geometry(o, quad_segs) for o in obstacles])


def _bounds(
    obstacles: Sequence[Shape2D], workspace: Workspace | None, margin: float = 0.0
) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax): the box of W when it is bounded, else the box holding
    every obstacle and the target (the origin), grown by ``margin``."""
    if workspace is not None:
        x0, y0, x1, y1 = workspace.bounds
    else:
        bs = [tuple(o.bounds) for o in obstacles] + [(0.0, 0.0, 0.0, 0.0)]
        x0, y0 = min(b[0] for b in bs), min(b[1] for b in bs)
        x1, y1 = max(b[2] for b in bs), max(b[3] for b in bs)
    return x0 - margin, y0 - margin, x1 + margin, y1 + margin


def _frame(obstacles: Sequence[Shape2D], margin: float) -> shapely.Polygon:
    """A box holding every obstacle and the target with ``margin`` to spare."""
    xmin, ymin, xmax, ymax = _bounds(obstacles, None, margin)
    return shapely.box(xmin, ymin, xmax, ymax)


def eroded_free_space(
    obstacles: Sequence[Shape2D],
    workspace: Workspace | None,
    r: float,
    quad_segs: int = DEFAULT_QUAD_SEGS,
    union: BaseGeometry | None = None,
) -> BaseGeometry:
    """W_r (4.2): the free space eroded by r, {x ∈ W : d(x, O_W ∪ O_0) ≥ r}, as shapely
    (``buffer(−r, quad_segs)``: its polygonised arcs are chords, up to ≈ 7.5e-5·r inside
    the exact arcs), W the bounded ``workspace`` or the plane (None).  For an unbounded
    world the set is unbounded; it is returned clipped to a box that holds every
    obstacle and the target with a margin of 2r + 1 + 10 % of the world's size, so that
    its outer component stays connected and a disk of radius r fits between the
    obstacles and the box (components and distances from the target are
    those of the unclipped set).
    """
    rr = float(r)
    if not (math.isfinite(rr) and rr >= 0.0):
        raise ValueError(f"erosion radius must be finite and >= 0, got {r!r}")
    u = obstacle_union(obstacles, quad_segs) if union is None else union
    if workspace is not None:
        free = workspace.to_shapely().difference(u)
        return free if rr == 0.0 else free.buffer(-rr, quad_segs=quad_segs)
    xmin, ymin, xmax, ymax = _bounds(obstacles, None)
    margin = 2.0 * rr + 1.0 + 0.1 * max(xmax - xmin, ymax - ymin)
    frame = _frame(obstacles, margin)
    return frame.difference(u if rr == 0.0 else u.buffer(rr, quad_segs=quad_segs))


def _polygons(geom: BaseGeometry) -> list[shapely.Polygon]:
    if geom.is_empty:
        return []
    if isinstance(geom, shapely.Polygon):
        return [geom]
    out: list[shapely.Polygon] = []
    for g in getattr(geom, "geoms", []):
        out.extend(_polygons(g))
    return out


def _ring_polygon(coords: Any) -> Polygon | None:
    """A ring of the closing as a hybridnav Polygon (None for a degenerate sliver)."""
    pts = np.asarray(coords, dtype=np.float64)[:-1]
    try:
        return Polygon(pts)
    except ValueError:
        # GEOS rings are simple; a failure means a sliver of (nearly) zero area, or a
        # ring that touches itself: keep its largest valid part.
        parts = _polygons(shapely.make_valid(shapely.Polygon(pts)))
        parts = [p for p in parts if p.area > 0.0]
        if not parts:
            return None
        best = max(parts, key=lambda p: p.area)
        try:
            return Polygon(np.asarray(best.exterior.coords)[:-1])
        except ValueError:
            return None


def _main_component(parts: list[shapely.Polygon]) -> tuple[shapely.Polygon, int]:
    """The component of V_0 the target is in (else the largest) and the count."""
    origin = shapely.Point(0.0, 0.0)
    holding = [p for p in parts if p.covers(origin)]
    main = holding[0] if holding else max(parts, key=lambda p: p.area)
    return main, len(parts)


@dataclass(frozen=True)
class ReshapedWorld:
    """The modified obstacle-occupied workspace O^M_W = M(O_W, α) of a 2D world.

    ``obstacles`` are the connected modified obstacles inside W (their outer rings: a
    free pocket enclosed by one is unreachable from V_0 and is part of O^M); ``workspace``
    is the modified workspace whose complement is O^M_0 (None for an unbounded world);
    ``free`` is V_0, the modified free space (shapely, for plots and checks; an empty
    Polygon for an unbounded world, where V_0 is the complement of ``closed``);
    ``closed`` is O^M (for a bounded world, its part inside W); ``members[i]`` lists the
    original obstacles (0-based indices into the ``obstacles`` reshaped) inside modified
    obstacle i, and ``workspace_members`` those fused with the wall (part of O^M_0).

    When V_0 has several components (W_α not path-connected: Lemma 4.3 fails and
    :func:`~hybridnav.control.admissibility.admissibility` refuses such α) only the one
    holding the target (else the largest) is kept as V_0, the others are counted in
    ``free_components`` and are part of ``closed`` and of the packed obstacles, so the
    scene, ``free`` and ``closed`` always describe the same sets.  ``w_alpha`` is W_α
    (for an unbounded world clipped to a box around the obstacles, see
    :func:`eroded_free_space`).
    """

    alpha: float
    obstacles: tuple[Polygon, ...]
    workspace: Workspace | None
    free: BaseGeometry
    closed: BaseGeometry
    members: tuple[tuple[int, ...], ...]
    workspace_members: tuple[int, ...]
    quad_segs: int = DEFAULT_QUAD_SEGS
    free_components: int = 1
    w_alpha: BaseGeometry | None = None

    @cached_property
    def scene(self) -> Scene2D:
        """The modified obstacles (and modified workspace) packed for fast queries."""
        return Scene2D(self.obstacles, self.workspace)

    def distance(self, px: float, py: float) -> float:
        """d(p, O^M_W): to the nearest modified obstacle or to O^M_0 (0 inside O^M)."""
        d = self.scene.observe(px, py)[1]
        if self.workspace is not None:
            d = min(d, self.scene.workspace_distance(px, py))
        return float(d)

    @property
    def target_distance(self) -> float:
        """d(0, O^M_W), the distance the bounds ε_h (4.23) and δ depend on."""
        return self.distance(0.0, 0.0)


def _members(
    rings: list[shapely.Polygon], originals: list[BaseGeometry], scale: float
) -> tuple[list[tuple[int, ...]], list[int]]:
    """Which original obstacles lie in which modified obstacle (the rest: in O^M_0).

    An original obstacle is connected and O ⊂ O^M, so it lies in exactly one component
    of O^M: the ring containing an interior point of it, or (for an obstacle GEOS chips
    near that point) the ring it overlaps most.
    """
    prepared = [r.buffer(1e-9 * scale) for r in rings]
    for p in prepared:
        shapely.prepare(p)
    members: list[list[int]] = [[] for _ in rings]
    wall: list[int] = []
    for i, g in enumerate(originals):
        rep = g.representative_point()
        hit = next((k for k, p in enumerate(prepared) if p.contains(rep)), -1)
        if hit < 0:
            areas = [p.intersection(g).area if p.intersects(g) else 0.0 for p in prepared]
            if areas and max(areas) > 0.5 * g.area:
                hit = int(np.argmax(areas))
        if hit >= 0:
            members[hit].append(i)
        else:
            wall.append(i)
    return [tuple(m) for m in members], wall


def _checked_shapes(
    obstacles: Sequence[Shape2D], workspace: Workspace | None
) -> tuple[Shape2D, ...]:
    """The obstacles as a tuple, refused unless every one (and the workspace) is 2D."""
    obs = tuple(obstacles)
    for i, o in enumerate(obs):
        if not isinstance(o, Polygon | Box | Disk | Ellipse):
            raise ValueError(
                f"obstacle reshaping (chapter 4) is for 2D shapes: obstacle {i} is a "
                f"{type(o).__name__}"
            )
    if workspace is not None and not isinstance(workspace, Workspace):
        raise ValueError(
            f"obstacle reshaping (chapter 4) is for 2D shapes: the workspace is a "
            f"{type(workspace).__name__}, not a Workspace"
        )
    return obs


def reshape(
    obstacles: Sequence[Shape2D],
    workspace: Workspace | None,
    alpha: float,
    quad_segs: int = DEFAULT_QUAD_SEGS,
) -> ReshapedWorld:
    """M(O_W, α) (4.4) of the 2D obstacles O_1..O_b, and of O_0 when ``workspace`` (W)
    is bounded (None: the plane).  For a world: ``reshape(world.obstacles,
    world.workspace, alpha)``.

    Raises ValueError for α ≤ 0, a 3D shape, ``quad_segs`` < 1, or when W_α is empty
    (nothing is left of the free space after eroding it by α).
    """
    obs = _checked_shapes(obstacles, workspace)
    a = float(alpha)
    if not (math.isfinite(a) and a > 0.0):
        raise ValueError(f"alpha must be finite and > 0, got {alpha!r}")
    if int(quad_segs) != quad_segs or quad_segs < 1:
        raise ValueError(f"quad_segs must be an integer >= 1, got {quad_segs!r}")
    return reshape_with(obs, workspace, a, int(quad_segs))


def reshape_with(
    obstacles: Sequence[Shape2D],
    workspace: Workspace | None,
    alpha: float,
    quad_segs: int,
    union: BaseGeometry | None = None,
    w_alpha: BaseGeometry | None = None,
) -> ReshapedWorld:
    """:func:`reshape` reusing an already computed :func:`obstacle_union` and W_α
    (:func:`eroded_free_space` by α) of the same shapes and ``quad_segs``; no validation."""
    a = float(alpha)
    q = int(quad_segs)
    originals = [_obstacle_geometry(o, q) for o in obstacles]
    if union is None:
        union = shapely.union_all(originals)
    xmin, ymin, xmax, ymax = _bounds(obstacles, workspace)
    scale = max(1.0, a, xmax - xmin, ymax - ymin)
    if w_alpha is None:
        w_alpha = eroded_free_space(obstacles, workspace, a, q, union)
    # V_0 = W_α ⊕ B_α (Remark 4.2)
    opened = _polygons(w_alpha.buffer(a, quad_segs=q))
    if workspace is not None:
        if not opened:
            raise ValueError(f"W_α is empty for α = {a:g}: no free space is left")
        main, n_parts = _main_component(opened)
        ws = _ring_polygon(main.exterior.coords)
        if ws is None:
            raise ValueError(f"W_α is empty for α = {a:g}: no free space is left")
        modified: Workspace | None = Workspace(ws)
        rings = [shapely.Polygon(r) for r in main.interiors]
        free: BaseGeometry = main
        closed = workspace.to_shapely().difference(main)
    else:
        # the component reaching the clipping box is the unbounded one; the others are
        # pockets enclosed by an obstacle, unreachable from it, and filled
        main = max(opened, key=lambda p: p.area)
        n_parts = len(opened)
        rings = [shapely.Polygon(r) for r in main.interiors]
        closed = shapely.union_all(rings) if rings else shapely.Polygon()
        free = shapely.Polygon()  # unbounded: V_0 is the complement of ``closed``
        modified = None
    modified_obstacles: list[Polygon] = []
    kept: list[shapely.Polygon] = []
    for ring in rings:
        poly = _ring_polygon(ring.exterior.coords)
        if poly is not None:
            modified_obstacles.append(poly)
            kept.append(shapely.Polygon(poly.vertex_array))
    members, wall = _members(kept, originals, scale)
    return ReshapedWorld(
        alpha=a,
        obstacles=tuple(modified_obstacles),
        workspace=modified,
        free=free,
        closed=closed,
        members=tuple(members),
        workspace_members=tuple(wall),
        quad_segs=q,
        free_components=n_parts,
        w_alpha=w_alpha,
    )
