"""2D geometry: obstacle shapes, the bounded workspace and the packed hot-path scene.

Exact d(x, A), Π(x, A) with a count of distinct closest points, d(Ls(p, q), A),
dilations D_r(A) (as shapely geometry, for plots and reshaping) and distances between
shapes.  See :mod:`.shapes2d` and :mod:`.scene2d`.
"""

from hybridnav.geometry.scene2d import Scene2D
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

__all__ = [
    "Box",
    "Disk",
    "Ellipse",
    "Polygon",
    "Scene2D",
    "Shape2D",
    "Workspace",
    "shape_distance",
    "workspace_distance_to",
]
