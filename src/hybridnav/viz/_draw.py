"""Low-level drawing helpers: shapely geometry to artists, mode-coloured curves, jumps."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.patches import PathPatch
from matplotlib.path import Path
from numpy.typing import NDArray

from hybridnav.hybrid.arc import HybridArc

from . import style

FloatArray = NDArray[np.float64]


def as_offset(target: Sequence[float] | FloatArray) -> FloatArray:
    """The target as a length-2 float array: the shift from target frame to user frame."""
    v = np.asarray(target, dtype=np.float64).reshape(-1)
    if v.shape != (2,):
        raise ValueError(f"target must have 2 coordinates, got {v.shape[0]}")
    return v


def arc_of(run: Any) -> HybridArc:
    """The hybrid arc of a run (``RunResult``) or the arc itself."""
    if isinstance(run, HybridArc):
        return run
    arc = getattr(run, "arc", None)
    if not isinstance(arc, HybridArc):
        raise TypeError(f"expected a HybridArc or an object with .arc, got {type(run).__name__}")
    return arc


def _polygons(geom: Any) -> Iterator[Any]:
    """The polygons of a (multi)polygon or geometry collection."""
    if geom is None or geom.is_empty:
        return
    kind = geom.geom_type
    if kind == "Polygon":
        yield geom
    elif kind in ("MultiPolygon", "GeometryCollection"):
        for part in geom.geoms:
            yield from _polygons(part)


def _rings(geom: Any) -> Iterator[FloatArray]:
    """Coordinates of every boundary ring/line of a geometry."""
    if geom is None or geom.is_empty:
        return
    kind = geom.geom_type
    if kind == "Polygon":
        yield np.asarray(geom.exterior.coords, dtype=np.float64)
        for hole in geom.interiors:
            yield np.asarray(hole.coords, dtype=np.float64)
    elif kind in ("LineString", "LinearRing"):
        yield np.asarray(geom.coords, dtype=np.float64)
    elif kind in ("MultiPolygon", "MultiLineString", "GeometryCollection"):
        for part in geom.geoms:
            yield from _rings(part)


def geometry_path(geom: Any, offset: FloatArray) -> Path | None:
    """A compound matplotlib path (holes included) of a polygonal shapely geometry."""
    verts: list[FloatArray] = []
    codes: list[NDArray[np.uint8]] = []
    for poly in _polygons(geom):
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords, dtype=np.float64) + offset
            if xy.shape[0] < 3:
                continue
            c = np.full(xy.shape[0], Path.LINETO, dtype=np.uint8)
            c[0] = Path.MOVETO
            c[-1] = Path.CLOSEPOLY
            verts.append(xy)
            codes.append(c)
    if not verts:
        return None
    return Path(np.concatenate(verts), np.concatenate(codes))


def fill_geometry(ax: Axes, geom: Any, offset: FloatArray, **kwargs: Any) -> PathPatch | None:
    """Add a filled patch for a polygonal shapely geometry; None if it is empty."""
    path = geometry_path(geom, offset)
    if path is None:
        return None
    patch = PathPatch(path, **kwargs)
    ax.add_patch(patch)
    return patch


def outline_geometry(
    ax: Axes, geom: Any, offset: FloatArray, label: str | None = None, **kwargs: Any
) -> LineCollection | None:
    """Add the boundary of a shapely geometry as one LineCollection; None if empty."""
    lines = [ring + offset for ring in _rings(geom) if ring.shape[0] >= 2]
    if not lines:
        return None
    lc = LineCollection(lines, label=label, **kwargs)
    ax.add_collection(lc, autolim=True)
    return lc


def flow_pieces(
    tx: FloatArray, ty: FloatArray, arc: HybridArc
) -> tuple[list[FloatArray], NDArray[np.int64]]:
    """The arc's curve (tx, ty per row) cut into polylines of one mode on one flow interval.

    Segment i joins row i to row i + 1 and belongs to the mode of row i — the mode that
    flowed along it; the two rows of a jump (same t, consecutive j) are not joined, and
    nor are rows with a non-finite coordinate.  Consecutive segments of the same mode are
    merged into one polyline (drawing thousands of one-segment paths is slow, above all
    on a log axis).  Returns (polylines, each (k, 2) with k ≥ 2; mode of each polyline).
    """
    n = len(arc)
    if n < 2:
        return [], np.zeros(0, dtype=np.int64)
    xy = np.column_stack([tx, ty]).astype(np.float64)
    finite = np.all(np.isfinite(xy), axis=1)
    keep = (arc.j[1:] == arc.j[:-1]) & finite[:-1] & finite[1:]
    seg_mode = np.asarray(arc.m[:-1], dtype=np.int64)
    pieces: list[FloatArray] = []
    modes: list[int] = []
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        return pieces, np.zeros(0, dtype=np.int64)
    # a new piece starts where the kept segments are not contiguous or the mode changes
    breaks = np.flatnonzero((np.diff(idx) != 1) | (np.diff(seg_mode[idx]) != 0)) + 1
    for group in np.split(idx, breaks):
        a, b = int(group[0]), int(group[-1]) + 1
        pieces.append(xy[a : b + 1])
        modes.append(int(seg_mode[a]))
    return pieces, np.asarray(modes, dtype=np.int64)


def mode_collection(
    ax: Axes,
    pieces: Sequence[FloatArray],
    modes: NDArray[np.int64],
    linewidth: float = 1.8,
    **kwargs: Any,
) -> LineCollection:
    """Add polylines coloured by mode (:data:`style.MODE_COLORS`), one colour per polyline."""
    colors = [style.mode_rgba(int(m)) for m in modes]
    lc = LineCollection(
        list(pieces),
        colors=colors,
        linewidths=linewidth,
        capstyle="round",
        joinstyle="round",
        **kwargs,
    )
    ax.add_collection(lc, autolim=True)
    return lc


def jump_rows(arc: HybridArc) -> tuple[list[int], list[int]]:
    """Rows (just before the jump) of the jumps into and out of obstacle avoidance.

    The mode before and after is read from ``arc.m`` at the rows ``index`` and
    ``index + 1``; a jump that keeps the mode's zero-ness (e.g. m = 1 → m = −1) counts as
    entering avoidance.
    """
    enter: list[int] = []
    leave: list[int] = []
    n = len(arc)
    for ev in arc.jumps:
        i = int(ev.index)
        if not 0 <= i < n:
            continue
        before = int(arc.m[i])
        after = int(arc.m[i + 1]) if i + 1 < n else _mode_of(ev.q_after, before)
        if after == 0 and before != 0:
            leave.append(i)
        elif after != 0:
            enter.append(i)
    return enter, leave


def _mode_of(q: Any, default: int) -> int:
    m = getattr(q, "m", None)
    return int(m) if m is not None else default


def plot_jump_markers(
    ax: Axes,
    xs: FloatArray,
    ys: FloatArray,
    arc: HybridArc,
    markersize: float = 6.0,
    zorder: float = 4.0,
) -> tuple[Any, Any]:
    """Mark the jumps of an arc at (xs[i], ys[i]); entering: hollow ▲, leaving: filled ▼.

    Returns the two Line2D artists (or None where there is no such jump).
    """
    enter, leave = jump_rows(arc)
    out: list[Any] = []
    for rows, marker, face, kind in (
        (enter, style.ENTER_MARKER, "white", "enter"),
        (leave, style.LEAVE_MARKER, "black", "leave"),
    ):
        if not rows:
            out.append(None)
            continue
        idx = np.asarray(rows, dtype=np.int64)
        (line,) = ax.plot(
            xs[idx],
            ys[idx],
            linestyle="none",
            marker=marker,
            markersize=markersize,
            markeredgecolor="black",
            markeredgewidth=0.8,
            markerfacecolor=face,
            zorder=zorder,
            gid=f"jumps-{kind}",
        )
        out.append(line)
    return out[0], out[1]


def fill_obstacle(ax: Axes, geom: Any, offset: FloatArray, **kwargs: Any) -> PathPatch | None:
    """An obstacle filled and outlined in :data:`style.OBSTACLE_FACE` / ``OBSTACLE_EDGE``."""
    opts: dict[str, Any] = {
        "facecolor": style.OBSTACLE_FACE,
        "edgecolor": style.OBSTACLE_EDGE,
        "linewidth": 0.8,
        "zorder": 1.0,
        **kwargs,
    }
    return fill_geometry(ax, geom, offset, **opts)


def fill_modified(ax: Axes, geom: Any, offset: FloatArray, **kwargs: Any) -> PathPatch | None:
    """What the reshaping M(O_W, α) added, hatched in :data:`style.MODIFIED_FACE`."""
    opts: dict[str, Any] = {
        "facecolor": style.MODIFIED_FACE,
        "edgecolor": style.MODIFIED_HATCH_COLOR,
        "hatch": style.MODIFIED_HATCH,
        "linewidth": 0.0,
        "zorder": 0.9,
        **kwargs,
    }
    return fill_geometry(ax, geom, offset, **opts)


def outline_workspace(
    ax: Axes, ws_geom: Any, offset: FloatArray, **kwargs: Any
) -> LineCollection | None:
    """The workspace's boundary ∂W in :data:`style.WORKSPACE_EDGE`."""
    opts: dict[str, Any] = {"colors": style.WORKSPACE_EDGE, "linewidths": 1.5, "zorder": 1.6}
    return outline_geometry(ax, ws_geom, offset, **{**opts, **kwargs})


def plot_target(ax: Axes, offset: FloatArray, **kwargs: Any) -> Any:
    """The target (the target frame's origin, at ``offset`` in the user frame): a red dot."""
    (line,) = ax.plot(
        [float(offset[0])],
        [float(offset[1])],
        linestyle="none",
        marker="o",
        markersize=7,
        markerfacecolor=style.TARGET_COLOR,
        markeredgecolor="black",
        markeredgewidth=0.6,
        zorder=5.0,
        **kwargs,
    )
    return line


def dilation(shape: Any, r: float) -> Any:
    """D_r(O) as shapely geometry; r = 0 gives the shape itself."""
    if r <= 0.0:
        return shape.to_shapely()
    return shape.dilated(r)


def workspace_frame(ws_geom: Any, bounds: tuple[float, float, float, float]) -> Any:
    """The part of a box around ``bounds`` outside the workspace (for shading)."""
    x0, y0, x1, y1 = bounds
    pad = 0.5 * max(x1 - x0, y1 - y0) + 1.0
    big = shapely.box(x0 - pad, y0 - pad, x1 + pad, y1 + pad)
    return big.difference(ws_geom)


def label_obstacle(ax: Axes, geom: Any, i: int, offset: FloatArray, fontsize: float = 9) -> None:
    """Write O_{i+1} in white inside the shapely geometry ``geom`` (shifted by offset)."""
    p = geom.representative_point()
    ax.annotate(
        rf"$\mathcal{{O}}_{{{i + 1}}}$",
        (p.x + offset[0], p.y + offset[1]),
        ha="center",
        va="center",
        fontsize=fontsize,
        color="white",
        zorder=1.2,
    )


def place_legend(ax: Axes, handles: list[Any], where: str, ncol: int = 3) -> Any:
    """A legend below the axes (``"below"``, ``ncol`` columns), right of them
    (``"right"``) or inside at the best place (``"inside"``); constrained layout makes
    room for the outside ones."""
    if where == "below":
        return ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.14),
            ncol=ncol,
            fontsize=8,
            frameon=False,
        )
    if where == "right":
        return ax.legend(
            handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False
        )
    if where == "inside":
        return ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.9)
    raise ValueError(f"legend must be 'below', 'right', 'inside' or None, got {where!r}")
