"""Time series of a run: distance to the obstacles (Fig. 3.9) and distance to the target.

Curves are coloured by mode like the paths, and the jumps are marked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from . import _draw, style
from ._protocols import PathParamsLike, RunLike


@dataclass
class SeriesArtists:
    """The artists a time-series plot added (for callers and tests)."""

    curves: list[LineCollection] = field(default_factory=list)
    """One mode-coloured LineCollection per run, in run order."""
    levels: dict[str, Line2D] = field(default_factory=dict)
    """Horizontal reference lines by key (``"ra"``, ``"ra+gamma"``)."""
    jumps_enter: list[Line2D] = field(default_factory=list)
    jumps_leave: list[Line2D] = field(default_factory=list)
    legend: Any = None


def plot_distance(
    ax: Axes,
    runs: Sequence[RunLike | Any],
    params: PathParamsLike,
    *,
    ymax: float | None = None,
    legend: str | None = "below",
    levels: Sequence[str] = ("ra", "ra+gamma"),
) -> SeriesArtists:
    """d(x, O_W) = clearance + r against t, with the levels ra and ra + γ (Fig. 3.9).

    ``legend``: ``"below"``, ``"right"``, ``"inside"`` or None.  ``levels``: which of
    ``"ra"`` and ``"ra+gamma"`` to draw (γ is read only for the second).
    ``ymax`` caps the y-axis (distances far from every obstacle can dwarf the band);
    by default it is the largest finite distance.  Infinite clearances (no obstacle) are
    not drawn.
    """
    r = float(params.r)
    ra = float(params.ra)
    level_of = {"ra": ra}
    if "ra+gamma" in levels:
        level_of["ra+gamma"] = ra + float(params.gamma)
    out = SeriesArtists()
    top = max(level_of[key] for key in levels) if levels else ra
    t_end = 0.0
    for k, run in enumerate(runs):
        arc = _draw.arc_of(run)
        if len(arc) == 0:
            continue
        t = np.asarray(arc.t, dtype=np.float64)
        d = np.asarray(arc.clearance, dtype=np.float64) + r
        d = np.where(np.isfinite(d), d, np.nan)
        _add_series(ax, t, d, arc, k, out)
        if np.any(np.isfinite(d)):
            top = max(top, float(np.nanmax(d)))
        t_end = max(t_end, float(t[-1]))

    trans = blended_transform_factory(ax.transAxes, ax.transData)
    for key, ls, text in (
        ("ra", "-", r"$r_a = r + r_s$"),
        ("ra+gamma", "--", r"$r_a + \gamma$"),
    ):
        if key not in levels:
            continue
        level = level_of[key]
        line = ax.axhline(level, color="black", linestyle=ls, linewidth=1.0, zorder=1.0, gid=key)
        line.set_label(f"{text} = {level:.3g} m")
        out.levels[key] = line
        ax.text(
            1.005,
            level,
            text,
            transform=trans,
            ha="left",
            va="center",
            fontsize=8,
            clip_on=False,
        )
    ax.set_xlim(0.0, t_end if t_end > 0 else 1.0)
    hi = top if ymax is None else float(ymax)
    ax.set_ylim(0.0, 1.05 * hi)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(r"$d(x, \mathcal{O}_\mathcal{W})$ (m)")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    if legend is not None:
        handles: list[Any] = [*style.mode_legend_handles(), *out.levels.values()]
        if out.jumps_enter or out.jumps_leave:
            handles += style.jump_legend_handles()
        out.legend = _draw.place_legend(ax, handles, legend)
    return out


def plot_norm(
    ax: Axes,
    runs: Sequence[RunLike | Any],
    *,
    log: bool = True,
    legend: str | None = "below",
) -> SeriesArtists:
    """‖x‖ (distance to the target) against t, jumps marked; log y-axis by default.

    ``legend``: ``"below"``, ``"right"``, ``"inside"`` or None.
    """
    out = SeriesArtists()
    t_end = 0.0
    lo = np.inf
    hi = 0.0
    for k, run in enumerate(runs):
        arc = _draw.arc_of(run)
        if len(arc) == 0:
            continue
        t = np.asarray(arc.t, dtype=np.float64)
        n = np.linalg.norm(np.asarray(arc.x, dtype=np.float64), axis=1)
        if log:
            n = np.where(n > 0, n, np.nan)
        _add_series(ax, t, n, arc, k, out)
        if np.any(np.isfinite(n)):
            lo = min(lo, float(np.nanmin(n)))
            hi = max(hi, float(np.nanmax(n)))
        t_end = max(t_end, float(t[-1]))
    ax.set_xlim(0.0, t_end if t_end > 0 else 1.0)
    if log:
        ax.set_yscale("log")
        if np.isfinite(lo) and hi > 0:
            ax.set_ylim(lo / 1.5, hi * 1.5)
    elif hi > 0:
        ax.set_ylim(0.0, 1.05 * hi)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(r"$\|x\|$ (m)")
    ax.grid(True, which="major", linewidth=0.4, alpha=0.5)
    if legend is not None:
        handles: list[Any] = list(style.mode_legend_handles())
        if out.jumps_enter or out.jumps_leave:
            handles += style.jump_legend_handles()
        out.legend = _draw.place_legend(ax, handles, legend)
    return out


def _add_series(
    ax: Axes,
    t: np.ndarray,
    y: np.ndarray,
    arc: Any,
    k: int,
    out: SeriesArtists,
) -> None:
    pieces, modes = _draw.flow_pieces(t, y, arc)
    lc = _draw.mode_collection(ax, pieces, modes, linewidth=1.5, zorder=2.0)
    lc.set_gid(f"series-{k}")
    out.curves.append(lc)
    enter, leave = _draw.plot_jump_markers(ax, t, y, arc, markersize=5)
    if enter is not None:
        out.jumps_enter.append(enter)
    if leave is not None:
        out.jumps_leave.append(leave)
