"""A campaign's figures: outcomes per controller, clearance and path-length
distributions, and a map of the starts from which each controller arrives or stalls.

Figures are built on :class:`matplotlib.figure.Figure` with an Agg canvas (no pyplot),
as in :mod:`hybridnav.viz.figures`.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from hybridnav.campaign.store import Table, select
from hybridnav.campaign.summary import ordered_statuses
from hybridnav.viz import _draw, style
from hybridnav.viz.figures import new_figure, save

if TYPE_CHECKING:
    from hybridnav.campaign.model import Campaign

__all__ = [
    "STATUS_COLORS",
    "plot_distributions",
    "plot_outcomes",
    "plot_stall_map",
    "representative_world",
    "write_plots",
]

log = logging.getLogger(__name__)

STATUS_COLORS: dict[str, str] = {
    "reached": "#009E73",
    "stalled": "#E69F00",
    "timeout": "#7f7f7f",
    "collision": "#D55E00",
    "zeno": "#CC79A7",
    "rejected": "#c8c8c8",
    "error": "#000000",
}
"""Colour of each run status (Okabe–Ito), the same in every campaign figure."""

STATUS_MARKERS: dict[str, str] = {
    "reached": "o",
    "stalled": "X",
    "timeout": "s",
    "collision": "P",
    "zeno": "D",
    "rejected": ".",
    "error": "*",
}

_OTHER_COLOR = "#56B4E9"

_HORIZONTAL: dict[str, Any] = (
    {"orientation": "horizontal"}
    if tuple(int(v) for v in matplotlib.__version__.split(".")[:2]) >= (3, 10)
    else {"vert": False}
)
"""Horizontal box plots (``vert`` is deprecated from Matplotlib 3.10 on)."""


def _color(status: str) -> str:
    return STATUS_COLORS.get(status, _OTHER_COLOR)


def plot_outcomes(summary: Mapping[str, Any]) -> Figure:
    """Stacked bars: the share of each status per controller, success rate written out."""
    rows = list(summary["by_controller"])
    statuses = ordered_statuses([s for r in rows for s in r["status_counts"]])
    fig = new_figure(7.0, 1.0 + 0.55 * max(len(rows), 1))
    ax = fig.add_subplot()
    y = np.arange(len(rows))[::-1]
    left = np.zeros(len(rows))
    for st in statuses:
        share = np.array(
            [r["status_counts"].get(st, 0) / r["runs"] if r["runs"] else 0.0 for r in rows]
        )
        ax.barh(y, share, left=left, color=_color(st), label=st, edgecolor="white", height=0.7)
        left += share
    for yi, r in zip(y, rows, strict=True):
        ax.text(
            1.01,
            yi,
            f"{100.0 * r['success_rate']:.1f}% of {r['runs']}" if r["runs"] else "no runs",
            va="center",
            fontsize=8,
        )
    ax.set_yticks(y, [r["controller"] for r in rows])
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("share of runs")
    ax.legend(
        loc="lower left",
        bbox_to_anchor=(0.0, 1.0),
        ncol=len(statuses),
        fontsize=8,
        frameon=False,
    )
    fig.suptitle(f"{summary['campaign']}: outcome per controller (reached = success)", fontsize=10)
    return fig


def _sample_rows(t: Table, summary: Mapping[str, Any], controller: str) -> Table:
    groups = next(
        r["world_groups"] for r in summary["by_controller"] if r["controller"] == controller
    )
    return select(t, (t["controller"] == controller) & np.isin(t["world_group"], groups))


def plot_distributions(t: Table, summary: Mapping[str, Any], metric: str) -> Figure:
    """Box plots per controller: ``metric`` ``"clearance"`` (min clearance of every
    simulated run, collision below 0) or ``"path_length"`` (path length and path length
    over ‖x(0)‖ of the runs that reached the target)."""
    names = [r["controller"] for r in summary["by_controller"]]
    if metric == "clearance":
        panels = [("min clearance d(x, O) − r [m]", "min_clearance", False)]
    elif metric == "path_length":
        panels = [
            ("path length, reached runs [m]", "path_length", True),
            ("path length / ‖x(0)‖, reached runs", "ratio", True),
        ]
    else:
        raise ValueError(f"metric must be 'clearance' or 'path_length', got {metric!r}")
    fig = new_figure(4.0 * len(panels) + 2.0, 0.9 + 0.5 * max(len(names), 2))
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (label, col, reached_only) in zip(axes, panels, strict=True):
        data = []
        for n in names:
            rows = _sample_rows(t, summary, n)
            keep = (
                rows["reached"].astype(bool)
                if reached_only
                else ~np.isin(rows["status"], ("rejected", "error"))
            )
            if col == "ratio":
                with np.errstate(divide="ignore", invalid="ignore"):
                    v = rows["path_length"][keep] / rows["straight_distance"][keep]
            else:
                v = rows[col][keep]
            data.append(v[np.isfinite(v)])
        pos = np.arange(len(names))[::-1]
        nonempty = [i for i, d in enumerate(data) if d.size]
        if nonempty:
            ax.boxplot(
                [data[i] for i in nonempty],
                positions=[pos[i] for i in nonempty],
                **_HORIZONTAL,
                widths=0.6,
                showfliers=True,
                flierprops={"markersize": 2, "alpha": 0.5},
            )
        ax.set_yticks(pos, [f"{n} ({d.size})" for n, d in zip(names, data, strict=True)])
        ax.set_xlabel(label)
        if col == "min_clearance":
            ax.axvline(0.0, color=STATUS_COLORS["collision"], lw=1.0, ls="--")
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(f"{summary['campaign']}: {metric.replace('_', ' ')} per controller")
    return fig


def representative_world(t: Table, campaign: Campaign) -> tuple[str, int] | None:
    """The 2D world the stall map shows: the one where the most runs did not reach the
    target (the first ``map`` group's on a tie), else, when every run arrived, the first
    ``map`` group's world 0 (None: no 2D world)."""
    two_d = [g for g in campaign.groups if g.dimension == 2]
    if not two_d:
        return None
    best: tuple[int, int, str, int] | None = None
    for g in two_d:
        rows = select(t, t["world_group"] == g.name)
        if rows["world_index"].size == 0:
            continue
        failed = ~rows["reached"].astype(bool)
        counts = np.bincount(rows["world_index"][failed], minlength=g.count)
        j = int(np.argmax(counts))
        key = (int(counts[j]), 1 if g.role == "map" else 0, g.name, j)
        if counts[j] > 0 and (best is None or key[:2] > best[:2]):
            best = key
    if best is not None:
        return best[2], best[3]
    for g in two_d:
        if g.role == "map":
            return g.name, 0
    return two_d[0].name, 0


def _draw_world(ax: Any, world: Any, extent: float, radius: float) -> None:
    offset = np.zeros(2)
    for o in world.obstacles:
        geom = o.to_shapely()
        _draw.fill_geometry(
            ax, geom, offset, facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, lw=0.6
        )
        if radius > 0.0:
            _draw.outline_geometry(
                ax,
                geom.buffer(radius),
                offset,
                colors=style.DILATION_COLOR,
                lw=0.4,
                linestyles="dotted",
            )
    if world.workspace is not None:
        _draw.outline_geometry(ax, world.workspace.to_shapely(), offset, colors="black", lw=1.0)
    ax.plot([0.0], [0.0], marker="*", ms=11, color=style.TARGET_COLOR, ls="none", zorder=5)
    pad = 0.05 * extent
    ax.set_xlim(-extent - pad, extent + pad)
    ax.set_ylim(-extent - pad, extent + pad)
    ax.set_aspect("equal")


def plot_stall_map(
    t: Table, campaign: Campaign, where: tuple[str, int] | None = None
) -> Figure | None:
    """One panel per controller over one world: each start coloured by how its run
    ended (reached, stalled, ...), so the stall sets of the baselines show against the
    hybrid controller's.  None when the campaign has no 2D world."""
    from hybridnav.campaign.plan import world_and_starts

    where = where if where is not None else representative_world(t, campaign)
    if where is None:
        return None
    gname, j = where
    g = campaign.group(gname)
    world, _ = world_and_starts(g, j)
    ctrls = [c for c in campaign.controllers if gname in c.worlds]
    rows_w = select(t, (t["world_group"] == gname) & (t["world_index"] == j))
    ncol = min(len(ctrls), 4) or 1
    nrow = (len(ctrls) + ncol - 1) // ncol or 1
    fig = new_figure(3.4 * ncol, 3.4 * nrow + 0.7)
    axes = np.atleast_1d(fig.subplots(nrow, ncol, squeeze=False).ravel())
    statuses = ordered_statuses(list(rows_w["status"]))
    marker_size = 14.0 if g.starts.grid is not None else 30.0
    for ax, c in zip(axes, ctrls, strict=False):
        _draw_world(ax, world, g.starts.extent, campaign.radius)
        rows = select(rows_w, rows_w["controller"] == c.name)
        for st in statuses:
            m = rows["status"] == st
            if not m.any():
                continue
            ax.scatter(
                rows["start_x"][m],
                rows["start_y"][m],
                s=marker_size if st != "reached" else 0.6 * marker_size,
                c=_color(st),
                marker=STATUS_MARKERS.get(st, "o"),
                linewidths=0,
                zorder=4,
            )
        n = rows["status"].size
        k = int(rows["reached"].astype(bool).sum())
        ax.set_title(f"{c.name}: {k}/{n} reached", fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in axes[len(ctrls) :]:
        ax.set_visible(False)
    handles = [
        Line2D([], [], marker=STATUS_MARKERS.get(st, "o"), color=_color(st), ls="none", label=st)
        for st in statuses
    ]
    handles.append(Line2D([], [], marker="*", color=style.TARGET_COLOR, ls="none", label="target"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8)
    fig.suptitle(
        f"{campaign.name}: where each controller arrives or stalls\n"
        f"world {gname}[{j}] (seed {g.world_seed(j)})",
        fontsize=10,
    )
    fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))  # type: ignore[union-attr,call-arg]
    return fig


def write_plots(
    t: Table, summary: Mapping[str, Any], campaign: Campaign, out_dir: Path
) -> list[Path]:
    """Write success_rate.png, clearance.png, path_length.png and stall_map.png (the
    world of :func:`representative_world`: where the most runs failed), and
    stall_map-<group>.png for every further 2D map group."""
    out_dir = Path(out_dir)
    written: list[Path] = []
    maps = [g.name for g in campaign.groups if g.role == "map" and g.dimension == 2]
    figs: list[tuple[str, Figure | None]] = [
        ("success_rate.png", plot_outcomes(summary)),
        ("clearance.png", plot_distributions(t, summary, "clearance")),
        ("path_length.png", plot_distributions(t, summary, "path_length")),
        ("stall_map.png", plot_stall_map(t, campaign)),
    ]
    figs += [(f"stall_map-{g}.png", plot_stall_map(t, campaign, (g, 0))) for g in maps[1:]]
    for name, fig in figs:
        if fig is None:
            log.info("%s: no 2D world to draw", name)
            continue
        written.append(save(fig, out_dir / name))
    return written
