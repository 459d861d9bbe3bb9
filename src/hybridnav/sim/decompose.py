"""Convex pieces of 2D obstacles, for a physics engine that collides convex bodies.

MuJoCo collides a mesh geom through its convex hull, so a non-convex polygon extruded as
one mesh would fill its own concavities.  :func:`convex_pieces` cuts a polygon (holes
allowed, e.g. the frame around a bounded workspace) into convex polygons whose union is
the polygon: a constrained Delaunay triangulation (shapely/GEOS), then a greedy
Hertel–Mehlhorn-style merge of neighbouring pieces while their union stays convex, which
keeps the piece count small (a few per L, U or C shape).  Ellipses, which the engine has
no planar primitive for, become circumscribed polygons (:func:`ellipse_polygon`): the
polygon contains the ellipse, so contact is never missed, and its boundary is within
a(1/cos(π/n) − 1) of the ellipse.

Pure functions on shapely geometry; nothing here imports MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from hybridnav.geometry import Ellipse, Workspace

__all__ = ["convex_pieces", "ellipse_polygon", "is_convex_polygon", "workspace_frame"]

_CONVEX_RTOL = 1e-9


def is_convex_polygon(p: shapely.Polygon) -> bool:
    """A polygon without holes whose area equals its convex hull's (to 1e-9 relative)."""
    if len(p.interiors) > 0:
        return False
    return bool(p.convex_hull.area <= p.area * (1.0 + _CONVEX_RTOL))


def _shared_edge(a: shapely.Polygon, b: shapely.Polygon, tol: float) -> bool:
    """a and b touch along a segment of positive length (not just at a vertex)."""
    if a.distance(b) > tol:
        return False
    inter = a.boundary.intersection(b.boundary.buffer(tol))
    return bool(inter.length > 10.0 * tol)


def convex_pieces(geom: BaseGeometry) -> list[shapely.Polygon]:
    """Convex polygons whose union is ``geom`` (a Polygon or MultiPolygon, holes allowed).

    A convex polygon comes back as itself.  Otherwise: constrained Delaunay triangles,
    merged greedily — two pieces sharing an edge are replaced by their union when that
    union is convex — until no pair merges.  Raises ValueError for an empty or
    zero-area geometry.
    """
    if geom.is_empty or geom.area <= 0.0:
        raise ValueError("convex_pieces: the geometry is empty or has no area")
    if geom.geom_type == "MultiPolygon":
        out: list[shapely.Polygon] = []
        for part in geom.geoms:
            out.extend(convex_pieces(part))
        return out
    if geom.geom_type != "Polygon":
        raise ValueError(f"convex_pieces: expected a polygon, got {geom.geom_type}")
    poly = shapely.Polygon(geom.exterior.coords, [h.coords for h in geom.interiors])
    if is_convex_polygon(poly):
        return [shapely.normalize(poly)]
    tris = shapely.constrained_delaunay_triangles(poly)
    pieces: list[shapely.Polygon] = [t for t in tris.geoms if t.area > 0.0]
    x0, y0, x1, y1 = poly.bounds
    tol = 1e-9 * max(1.0, x1 - x0, y1 - y0)
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                a, b = pieces[i], pieces[j]
                if not _shared_edge(a, b, tol):
                    continue
                u = shapely.union(a, b, grid_size=None)
                if u.geom_type != "Polygon":
                    continue
                u = shapely.simplify(u, tol)  # drop the vertices left on the old edge
                if is_convex_polygon(u):
                    pieces[i] = u
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    return [shapely.normalize(p) for p in pieces]


def ellipse_polygon(e: Ellipse, n: int = 64) -> NDArray[np.float64]:
    """An n-gon circumscribing the ellipse, (n, 2), counter-clockwise.

    The affine image of the regular n-gon circumscribing the unit circle (vertices at
    radius 1/cos(π/n)): it contains the ellipse and its edges touch it.
    """
    if n < 3:
        raise ValueError(f"n must be >= 3, got {n}")
    a, b = e.semi_axes
    t = 2.0 * math.pi * np.arange(n) / n
    s = 1.0 / math.cos(math.pi / n)
    ca, sa = math.cos(e.angle), math.sin(e.angle)
    ux = s * a * np.cos(t)
    uy = s * b * np.sin(t)
    cx, cy = e.center
    return np.column_stack([cx + ca * ux - sa * uy, cy + sa * ux + ca * uy])


def workspace_frame(ws: Workspace, thickness: float) -> shapely.Polygon:
    """The walls of a bounded workspace: W's bounding box grown by ``thickness``, minus W
    (a polygon with W as its hole)."""
    if not (math.isfinite(thickness) and thickness > 0.0):
        raise ValueError(f"thickness must be > 0, got {thickness!r}")
    x0, y0, x1, y1 = ws.bounds
    outer = shapely.box(x0 - thickness, y0 - thickness, x1 + thickness, y1 + thickness)
    frame = outer.difference(ws.to_shapely())
    if frame.geom_type != "Polygon":
        raise ValueError("workspace_frame: the walls are not one polygon")
    return frame
