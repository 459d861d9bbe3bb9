"""Robot paths in the plane, coloured by mode, over the obstacles and their layers.

What Figs. 3.6–3.8 show: the obstacles, the unsafe layer ∂D_ra and the γ-band boundary
∂D_{ra+γ} (the layers of Fig. 3.2), the workspace, and each path coloured by the mode
that flowed along it, with its start, the switching points and the target.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, PathPatch

from . import _draw, style
from ._protocols import PathParamsLike, RunLike, WorldLike

REACHED = "reached"


@dataclass
class TrajectoryArtists:
    """The artists :func:`plot_trajectories` added, by role (for callers and tests)."""

    paths: list[LineCollection] = field(default_factory=list)
    """One mode-coloured LineCollection per run, in run order."""
    obstacles: list[PathPatch] = field(default_factory=list)
    """One filled patch per obstacle, in ``world.obstacles`` order."""
    layers: dict[str, list[LineCollection]] = field(default_factory=dict)
    """Dilation outlines by layer key (``"ra"``, ``"ra+gamma"``), one per obstacle."""
    workspace: list[Any] = field(default_factory=list)
    robots: list[Circle] = field(default_factory=list)
    starts: Line2D | None = None
    target: Line2D | None = None
    jumps_enter: list[Line2D] = field(default_factory=list)
    jumps_leave: list[Line2D] = field(default_factory=list)
    failures: list[Line2D] = field(default_factory=list)
    legend: Any = None


def plot_trajectories(
    ax: Axes,
    world: WorldLike,
    runs: Sequence[RunLike | Any],
    params: PathParamsLike,
    target: Sequence[float] = (0.0, 0.0),
    *,
    label_obstacles: bool = True,
    legend: str | None = "auto",
    linewidth: float = 1.8,
    layers: Sequence[str] = ("ra", "ra+gamma"),
    extra_handles: Sequence[Any] = (),
) -> TrajectoryArtists:
    """Draw the world and the runs' paths in the user frame.

    Parameters
    ----------
    ax:
        The axes to draw on (aspect is set equal).
    world:
        Obstacles and optional workspace, in the target frame.
    runs:
        ``RunResult``-like objects (``.arc``, optionally ``.status``) or bare ``HybridArc``s;
        their states are in the target frame.
    params:
        Supplies r, ra = r + rs and γ for the robot disks and the layers.
    target:
        The target in the user frame; every target-frame coordinate is shifted by it.
    label_obstacles:
        Write O_1, O_2, ... at the obstacles (1-based as in the thesis).
    legend:
        ``"auto"`` (below a wide plot, right of a tall one), ``"right"``, ``"below"``,
        ``"inside"`` or None for no legend.
    layers:
        Which outlines of the true obstacles to draw: ``"ra"`` (∂D_ra, also the
        workspace's inner ∂) and ``"ra+gamma"`` (∂D_{ra+γ}); ``()`` when the caller
        draws the layers of other sets (chapter 4 draws those of the modified
        obstacles).
    extra_handles:
        Legend entries the caller adds (placed after the obstacle's).
    """
    off = _draw.as_offset(target)
    ra = float(params.ra)
    gamma = float(params.gamma)
    r = float(params.r)
    out = TrajectoryArtists(layers={"ra": [], "ra+gamma": []})

    ws = world.workspace
    if ws is not None:
        ws_geom = ws.to_shapely()
        wb = ws_geom.bounds
        frame = _draw.workspace_frame(ws_geom, wb)
        patch = _draw.fill_geometry(
            ax, frame, off, facecolor=style.WORKSPACE_OUTSIDE, edgecolor="none", zorder=0.5
        )
        if patch is not None:
            patch.set_gid("workspace-outside")
            out.workspace.append(patch)
        edge = _draw.outline_workspace(ax, ws_geom, off)
        if edge is not None:
            edge.set_gid("workspace")
            out.workspace.append(edge)
        if ra > 0 and "ra" in layers:
            inner = _draw.outline_geometry(
                ax,
                ws.inner(ra),
                off,
                colors=style.DILATION_COLOR,
                zorder=1.5,
                **_collection_style("ra"),
            )
            if inner is not None:
                inner.set_gid("workspace-inner-ra")
                out.workspace.append(inner)

    for i, obstacle in enumerate(world.obstacles):
        geom = obstacle.to_shapely()
        patch = _draw.fill_obstacle(ax, geom, off)
        if patch is not None:
            patch.set_gid(f"obstacle-{i}")
            out.obstacles.append(patch)
        for key, rad in (("ra", ra), ("ra+gamma", ra + gamma)):
            if rad <= 0 or key not in layers:
                continue
            lc = _draw.outline_geometry(
                ax,
                _draw.dilation(obstacle, rad),
                off,
                colors=style.DILATION_COLOR,
                zorder=1.5,
                **_collection_style(key),
            )
            if lc is not None:
                lc.set_gid(f"layer-{key}-{i}")
                out.layers[key].append(lc)
        if label_obstacles:
            _draw.label_obstacle(ax, geom, i, off)

    starts: list[np.ndarray] = []
    for k, run in enumerate(runs):
        arc = _draw.arc_of(run)
        if len(arc) == 0:
            continue
        xy = np.asarray(arc.x, dtype=np.float64)[:, :2] + off
        pieces, modes = _draw.flow_pieces(xy[:, 0], xy[:, 1], arc)
        lc = _draw.mode_collection(ax, pieces, modes, linewidth=linewidth, zorder=2.0)
        lc.set_gid(f"path-{k}")
        out.paths.append(lc)
        starts.append(xy[0])
        enter, leave = _draw.plot_jump_markers(ax, xy[:, 0], xy[:, 1], arc, markersize=6)
        if enter is not None:
            out.jumps_enter.append(enter)
        if leave is not None:
            out.jumps_leave.append(leave)
        if r > 0:
            for where, p in (("start", xy[0]), ("end", xy[-1])):
                disk = Circle(
                    (float(p[0]), float(p[1])),
                    r,
                    facecolor="#ffffff80",
                    edgecolor="black",
                    linewidth=0.9,
                    zorder=2.5,
                )
                disk.set_gid(f"robot-{where}-{k}")
                ax.add_patch(disk)
                out.robots.append(disk)
        status = getattr(run, "status", REACHED)
        if status != REACHED:
            (fail,) = ax.plot(
                [xy[-1, 0]],
                [xy[-1, 1]],
                linestyle="none",
                marker=style.FAIL_MARKER,
                markersize=8,
                color="black",
                zorder=4.5,
                gid=f"failure-{k}",
                label=f"run ended: {status}",
            )
            out.failures.append(fail)

    if starts:
        s = np.asarray(starts)
        (out.starts,) = ax.plot(
            s[:, 0],
            s[:, 1],
            linestyle="none",
            marker=style.START_MARKER,
            markersize=6,
            markerfacecolor="white",
            markeredgecolor="black",
            markeredgewidth=1.2,
            zorder=4.2,
            gid="starts",
        )
    out.target = _draw.plot_target(ax, off, gid="target")

    x0, x1, y0, y1 = trajectory_limits(world, runs, params, target)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")

    if legend is not None:
        handles: list[Any] = list(style.mode_legend_handles())
        if out.jumps_enter or out.jumps_leave:
            handles += style.jump_legend_handles()
        if out.starts is not None:
            handles.append(style.start_legend_handle())
        handles.append(style.target_legend_handle())
        if out.obstacles:
            handles.append(
                Patch(
                    facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacle"
                )
            )
        handles += list(extra_handles)
        if out.obstacles and layers:
            handles += style.layer_legend_handles(tuple(layers))
        if out.robots:
            handles.append(
                Patch(facecolor="white", edgecolor="black", label=f"robot (r = {r:g} m)")
            )
        seen: set[str] = set()
        for f in out.failures:
            lab = str(f.get_label())
            if lab not in seen:
                seen.add(lab)
                handles.append(f)
        where = legend
        if where == "auto":
            where = "below" if (x1 - x0) > 1.3 * (y1 - y0) else "right"
        out.legend = _draw.place_legend(ax, handles, where)
    return out


def trajectory_limits(
    world: WorldLike,
    runs: Sequence[RunLike | Any],
    params: PathParamsLike,
    target: Sequence[float] = (0.0, 0.0),
    pad: float = 0.04,
) -> tuple[float, float, float, float]:
    """User-frame view (xmin, xmax, ymin, ymax) of :func:`plot_trajectories`.

    The workspace's box when there is one; otherwise the box holding every path, the
    target and every D_{ra+γ}(O_i); grown by the robot radius and ``pad`` of its size.
    """
    off = _draw.as_offset(target)
    r = max(float(params.r), 0.0)
    grow = float(params.ra) + float(params.gamma)
    boxes: list[tuple[float, float, float, float]] = [
        (off[0] - 0.5, off[1] - 0.5, off[0] + 0.5, off[1] + 0.5)
    ]
    ws = world.workspace
    if ws is not None:
        b = ws.to_shapely().bounds
        boxes = [(b[0] + off[0], b[1] + off[1], b[2] + off[0], b[3] + off[1])]
    else:
        for obstacle in world.obstacles:
            b = obstacle.to_shapely().bounds  # D_r(O) has the bounds of O grown by r
            boxes.append(
                (
                    b[0] - grow + off[0],
                    b[1] - grow + off[1],
                    b[2] + grow + off[0],
                    b[3] + grow + off[1],
                )
            )
        for run in runs:
            arc = _draw.arc_of(run)
            xy = np.asarray(arc.x, dtype=np.float64)[:, :2]
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            if xy.size:
                lo, hi = xy.min(axis=0) + off, xy.max(axis=0) + off
                boxes.append((lo[0] - r, lo[1] - r, hi[0] + r, hi[1] + r))
    a = np.asarray(boxes, dtype=np.float64)
    x0, y0 = float(a[:, 0].min()), float(a[:, 1].min())
    x1, y1 = float(a[:, 2].max()), float(a[:, 3].max())
    p = pad * max(x1 - x0, y1 - y0)
    return (x0 - p, x1 + p, y0 - p, y1 + p)


def _collection_style(key: str) -> dict[str, Any]:
    """LAYER_STYLES translated to LineCollection keyword names."""
    s = style.LAYER_STYLES[key]
    return {"linestyles": s["linestyle"], "linewidths": s["linewidth"]}
