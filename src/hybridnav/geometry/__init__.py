"""Geometry: obstacle shapes, bounded workspaces and the packed hot-path scenes, 2D and 3D.

2D (chapters 3–4): exact d(x, A), Π(x, A) with a count of distinct closest points,
d(Ls(p, q), A), dilations D_r(A) (as shapely geometry, for plots and reshaping) and
distances between shapes.  See :mod:`.shapes2d` and :mod:`.scene2d`.

3D (chapter 5): convex spheres, boxes, ellipsoids and polytopes with exact d(x, A),
Π(x, A), d(Ls(p, q), A), ray distances, distances between shapes (r̄, Assumption 5.1),
and :class:`Scene3D` with one-call observation and ray casting.  See :mod:`.shapes3d`
and :mod:`.scene3d`.
"""

from hybridnav.geometry.scene2d import Scene2D
from hybridnav.geometry.scene3d import Scene3D
from hybridnav.geometry.shapes2d import (
    Box,
    Disk,
    Ellipse,
    Polygon,
    Shape2D,
    Workspace,
    shape_distance,
    workspace_distance_to,
)
from hybridnav.geometry.shapes3d import (
    Box3D,
    Ellipsoid,
    Polytope,
    Shape3D,
    Sphere,
    Workspace3D,
    shape_distance_3d,
    shape_distance_bounds_3d,
    workspace_distance_to_3d,
)

__all__ = [
    "Box",
    "Box3D",
    "Disk",
    "Ellipse",
    "Ellipsoid",
    "Polygon",
    "Polytope",
    "Scene2D",
    "Scene3D",
    "Shape2D",
    "Shape3D",
    "Sphere",
    "Workspace",
    "Workspace3D",
    "shape_distance",
    "shape_distance_3d",
    "shape_distance_bounds_3d",
    "workspace_distance_to",
    "workspace_distance_to_3d",
]
