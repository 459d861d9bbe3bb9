"""Building a scenario file's world (stage 5 of :mod:`hybridnav.scenario`).

Each shape is built (a polygon's degeneracy and self-crossings are reported in our
words, with its vertices' indices), the world is translated so the target is the
origin, and no start and no target may lie inside an obstacle or outside the
workspace.  Geometry (shapely, numba) is imported only when a file is built.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from hybridnav.scenario.messages import Checker
from hybridnav.scenario.model import ScenarioFile

__all__ = ["build_world", "check_points"]


def _check_polygon(
    vertices: Sequence[Sequence[float]], loc: tuple[str | int, ...], chk: Checker
) -> None:
    """A polygon's vertices: at least 3 distinct, not all on one line, a simple boundary
    (no edge crossing or touching another).  Refused in our words with the vertices'
    indices in the file's list."""
    import numpy as np
    import shapely

    v = np.array(vertices, dtype=np.float64)
    keep = np.any(v != np.roll(v, 1, axis=0), axis=1)
    if not np.any(keep):
        keep[0] = True
    distinct = v[keep]
    if len(distinct) < 3:
        raise chk.error(loc, f"a polygon needs at least 3 distinct vertices, got {len(distinct)}")
    d = distinct - distinct[0]
    far = int(np.argmax(np.hypot(d[:, 0], d[:, 1])))
    span = float(np.hypot(*d[far]))
    cross = d[:, 0] * d[far, 1] - d[:, 1] * d[far, 0]
    if span == 0.0 or float(np.max(np.abs(cross))) <= 1e-12 * span * span:
        raise chk.error(
            loc,
            f"collinear/degenerate polygon: its {len(distinct)} vertices lie on one line, "
            "so it has no area; give at least 3 vertices not on one line",
        )
    ring = shapely.Polygon(distinct)
    if ring.is_valid and ring.exterior.is_simple:
        return
    raise chk.error(loc, _crossing_rule(v))


def _coord(c: float) -> str:
    """A coordinate for a message, in the file's frame: 4.0 -> 4, 0.1234567 -> 0.1235."""
    c = float(c) + 0.0  # no "-0"
    return f"{c:.4g}"


def _crossing_rule(v: Any) -> str:
    """Where a polygon's boundary crosses or touches itself, in words: a point where it
    does and the first pair of non-adjacent edges that meet there (edge k runs from
    vertex k to vertex k + 1)."""
    import numpy as np

    n = len(v)
    nxt = np.roll(v, -1, axis=0)
    edges = np.flatnonzero(np.any(v != nxt, axis=1))
    m = len(edges)
    p, r = v[edges], nxt[edges] - v[edges]
    for x in range(m - 2):
        ys = np.arange(x + 2, m - 1 if x == 0 else m)  # not adjacent round the ring
        if len(ys) == 0:
            continue
        q, s = p[ys], r[ys]
        qp = q - p[x]
        den = r[x, 0] * s[:, 1] - r[x, 1] * s[:, 0]
        cross_qp = qp[:, 0] * r[x, 1] - qp[:, 1] * r[x, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / den
            u = cross_qp / den
            rr = float(r[x] @ r[x])
            t0, t1 = (qp @ r[x]) / rr, ((qp + s) @ r[x]) / rr
        crossing = (den != 0.0) & (t >= 0.0) & (t <= 1.0) & (u >= 0.0) & (u <= 1.0)
        overlap = (den == 0.0) & (cross_qp == 0.0) & (np.maximum(t0, t1) >= 0.0)
        overlap &= np.minimum(t0, t1) <= 1.0
        hit = np.flatnonzero(crossing | overlap)
        if len(hit):
            h = int(hit[0])
            i, k = int(edges[x]), int(edges[ys[h]])
            along = float(t[h]) if crossing[h] else max(0.0, float(min(t0[h], t1[h])))
            near = p[x] + along * r[x]
            return (
                f"the boundary crosses or touches itself near ({_coord(near[0])}, "
                f"{_coord(near[1])}): edge {i} (vertex {i} to vertex "
                f"{(i + 1) % n}) meets edge {k} (vertex {k} to vertex {(k + 1) % n}); a "
                "polygon must be simple: list its vertices in order round its boundary, "
                "with no edge meeting another"
            )
    return (
        "the boundary crosses or touches itself (a polygon must be simple: list its "
        "vertices in order round its boundary, with no edge meeting another)"
    )


def _build_shape(kind: str, spec: Any, loc: tuple[str | int, ...], chk: Checker) -> Any:
    """One 2D geometry object; its constructor's ValueError is reported at ``loc``."""
    from hybridnav import geometry

    try:
        if kind == "polygon":
            _check_polygon(spec, loc, chk)
            return geometry.Polygon(tuple(tuple(p) for p in spec))
        if kind == "disk":
            return geometry.Disk(tuple(spec.center), spec.radius)
        if kind == "ellipse":
            return geometry.Ellipse(
                tuple(spec.center), tuple(spec.semi_axes), math.radians(spec.angle_deg)
            )
        if kind == "box":
            for c, (lo, hi) in enumerate(zip(spec.min, spec.max, strict=True)):
                if not lo < hi:
                    raise chk.error(
                        (*loc, "max"),
                        f"must exceed min in every coordinate: coordinate {c} has "
                        f"min = {lo!r}, max = {hi!r}",
                    )
            if len(spec.min) == 3:
                return geometry.Box3D(tuple(spec.min), tuple(spec.max))
            return geometry.Box(tuple(spec.min), tuple(spec.max))
        if kind == "sphere":
            return geometry.Sphere(tuple(spec.center), spec.radius)
        if kind == "ellipsoid":
            return geometry.Ellipsoid(tuple(spec.center), tuple(spec.semi_axes))
        if kind == "polytope":
            return geometry.Polytope(tuple(tuple(v) for v in spec.vertices))
    except ValueError as e:
        raise chk.error(loc, str(e)) from None
    raise chk.error(loc, f"{kind} is not available yet in this version")


def build_world(doc: ScenarioFile, target: tuple[float, ...], chk: Checker) -> Any:
    """The World, translated so the target is the origin."""
    from hybridnav import geometry
    from hybridnav.world import World

    obstacles = []
    for i, item in enumerate(doc.obstacles or []):
        kind, spec = item.choice()
        obstacles.append(_build_shape(kind, spec, ("obstacles", i, kind), chk))
    workspace: Any = None
    if doc.workspace is not None:
        kind, spec = doc.workspace.choice()
        shape = _build_shape(kind, spec, ("workspace", kind), chk)
        try:
            if isinstance(shape, geometry.Sphere | geometry.Box3D):
                workspace = geometry.Workspace3D(shape)
            else:
                workspace = geometry.Workspace(shape)
        except ValueError as e:
            raise chk.error(("workspace", kind), str(e)) from None
    try:
        world = World(tuple(obstacles), workspace)
    except ValueError as e:
        raise chk.error(("obstacles",), str(e)) from None
    return world.translated(tuple(-c for c in target))


def check_points(
    world: Any,
    radius: float,
    target: tuple[float, ...],
    starts: tuple[tuple[float, ...], ...],
    start_keys: Sequence[tuple[str | int, ...]],
    chk: Checker,
) -> None:
    """No start overlaps an obstacle or leaves the workspace; the target is free.

    Controller-independent; the controller adds its own margins (W_ra) afterwards.
    """
    points: list[tuple[tuple[str | int, ...], tuple[float, ...], str]] = [
        (("target",), (0.0,) * len(target), "the target")
    ]
    for loc, s in zip(start_keys, starts, strict=True):
        points.append((loc, tuple(a - b for a, b in zip(s, target, strict=True)), "the start"))
    for loc, p, what in points:
        for i, o in enumerate(world.obstacles):
            if o.contains(p):
                raise chk.error(loc, f"{what} lies inside obstacles[{i}] (O_{i + 1})")
            if what == "the start" and o.distance(p) < radius:
                raise chk.error(
                    loc,
                    f"the robot's body overlaps obstacles[{i}] (O_{i + 1}) at the start: "
                    f"distance {o.distance(p):.6g} < radius {radius:.6g}",
                )
        if world.workspace is not None and not world.workspace.contains(p):
            raise chk.error(loc, f"{what} lies outside the workspace")
