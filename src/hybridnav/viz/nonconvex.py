"""Chapter-4 figures: paths among non-convex obstacles and their reshaped versions.

What Figs. 4.16–4.18 show: the true obstacles O_W, the modified obstacles
O^M_W = M(O_W, α) (4.4) the controller moves around, with the unsafe layer ∂D_ra(O^M) and
the band boundary ∂D_{ra+γ}(O^M); each path coloured by mode and its hit points — where
the robot switched into obstacle avoidance — marked and numbered h1, h2, … in order
(Fig. 4.16; Theorem 4.1: each is closer to the target than the one before).  The distance
plot (Fig. 4.17) is the distance of the centre from the TRUE obstacles, with the levels
ra and ra + γ; the distance from O^M, which the controller keeps in avoidance, is drawn
thin beside it.

The geometry of O^M is the controller's own (``params.reshaped``), or computed from the
world and α when the parameters carry none (a sensor-based run).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.text import Annotation
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, Observer
from hybridnav.perception.base import Observation

from . import _draw, _figure, style
from ._figure import FIGURE_KINDS, figure_paths, new_figure, save
from .modified import (
    FloatArray,
    HitPoint,
    ModifiedWorldArtists,
    PointLike,
    hit_points,
    layer_radii,
    modified_legend_handles,
    modified_perception,
    plot_modified_world,
    reshaped_of,
)
from .regions_nonconvex import (
    auto_resolution,
    plot_nonconvex_region_map,
    region_focus,
    region_window,
)
from .style import MODIFIED_EDGE, MODIFIED_FACE, MODIFIED_HATCH, MODIFIED_HATCH_COLOR
from .timeseries import SeriesArtists, plot_distance, plot_norm
from .trajectory import TrajectoryArtists, plot_trajectories

if TYPE_CHECKING:
    from hybridnav.control.nonconvex2d import Nonconvex2DParams
    from hybridnav.geometry.reshaping import ReshapedWorld

__all__ = [
    "HIT_COLOR",
    "MODIFIED_DISTANCE_COLOR",
    "MODIFIED_EDGE",
    "MODIFIED_FACE",
    "MODIFIED_HATCH",
    "MODIFIED_HATCH_COLOR",
    "FloatArray",
    "HitPoint",
    "ModifiedWorldArtists",
    "NonconvexTrajectoryArtists",
    "PointLike",
    "hit_points",
    "label_hits_on_norm",
    "layer_radii",
    "modified_distance",
    "modified_legend_handles",
    "modified_perception",
    "plot_distance_nonconvex",
    "plot_modified_world",
    "plot_trajectories_nonconvex",
    "reshaped_of",
    "write_run_figures_nonconvex",
]

log = logging.getLogger(__name__)

HIT_COLOR = "#000000"
MODIFIED_DISTANCE_COLOR = "#7f7f7f"


# -- paths ----------------------------------------------------------------------------------


@dataclass
class NonconvexTrajectoryArtists:
    """The artists of :func:`plot_trajectories_nonconvex`."""

    paths: TrajectoryArtists
    modified: ModifiedWorldArtists
    hit_markers: list[Line2D] = field(default_factory=list)
    """One marker line per run that has hit points."""
    hit_labels: list[Annotation] = field(default_factory=list)
    """The h1, h2, … labels, in run then hit order."""


def plot_trajectories_nonconvex(
    ax: Axes,
    world: Any,
    runs: Sequence[Any],
    params: Nonconvex2DParams,
    target: PointLike = (0.0, 0.0),
    *,
    reshaped: ReshapedWorld | None = None,
    label_hit_points: bool | None = None,
    legend: str | None = "auto",
) -> NonconvexTrajectoryArtists:
    """The paths of chapter-4 runs over O_W and O^M_W, hit points marked (Fig. 4.16).

    ``label_hit_points``: number the hit points h1, h2, … (default: when there is one
    run — with many runs, as in Fig. 4.18, the labels would hide the paths; the hit
    points are still marked).  Labels sit outside the modified obstacle, along
    x − Π(x, O^M).
    """
    rw = reshaped if reshaped is not None else reshaped_of(world, params)
    modified = plot_modified_world(ax, world, rw, params, target)
    label = len(runs) == 1 if label_hit_points is None else bool(label_hit_points)
    handles = [
        *modified_legend_handles(),
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=4,
            markerfacecolor=HIT_COLOR,
            markeredgecolor=HIT_COLOR,
            label=r"hit points $h_1, h_2, \ldots$" if label else "hit points",
        ),
    ]
    user_target = tuple(float(v) for v in _draw.as_offset(target))
    paths = plot_trajectories(
        ax, world, runs, params, user_target, legend=legend, layers=(), extra_handles=handles
    )
    out = NonconvexTrajectoryArtists(paths=paths, modified=modified)
    off = _draw.as_offset(target)
    perception = modified_perception(rw) if label else None
    for k, run in enumerate(runs):
        hits = hit_points(run)
        if not hits:
            continue
        xy = np.asarray([hp.h for hp in hits], dtype=np.float64) + off
        (line,) = ax.plot(
            xy[:, 0],
            xy[:, 1],
            linestyle="none",
            marker="o",
            markersize=3.5,
            markerfacecolor=HIT_COLOR,
            markeredgecolor=HIT_COLOR,
            zorder=4.4,
            gid=f"hit-points-{k}",
        )
        out.hit_markers.append(line)
        if perception is None:
            continue
        for hp, p in zip(hits, xy, strict=True):
            n = _outward(perception, hp.h)
            ann = ax.annotate(
                rf"$h_{{{hp.number}}}$",
                (float(p[0]), float(p[1])),
                xytext=(13.0 * n[0], 13.0 * n[1]),
                textcoords="offset points",
                ha="center",
                va="center",
                fontsize=9,
                zorder=5.5,
                bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.85},
                gid=f"hit-label-{k}-{hp.number}",
            )
            out.hit_labels.append(ann)
    return out


def _outward(perception: Any, h: PointLike) -> FloatArray:
    """Unit x − Π(x, O^M) at h (the label's direction); straight up if undefined."""
    x = np.asarray(h, dtype=np.float64)
    obs = perception.observe(x)
    n = x - np.array([obs.px, obs.py])
    nn = float(np.linalg.norm(n))
    if not np.isfinite(nn) or nn == 0.0:
        return np.array([0.0, 1.0])
    return n / nn


# -- time series ----------------------------------------------------------------------------


def modified_distance(
    run: Any, perception: Any, max_points: int = 4000
) -> tuple[NDArray[np.int64], FloatArray, Any]:
    """d(x, O^M_W) along a run, O^M_0 included: (row indices, distances, arc).

    At most ``max_points`` rows are evaluated (evenly spaced, the jump rows kept), so a
    long run costs a fraction of a second.
    """
    arc = _draw.arc_of(run)
    n = len(arc)
    if n == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0), arc
    rows = np.unique(
        np.concatenate(
            [
                np.linspace(0, n - 1, min(n, max_points)).round().astype(np.int64),
                np.asarray([e.index for e in arc.jumps], dtype=np.int64),
                np.asarray([e.index + 1 for e in arc.jumps if e.index + 1 < n], dtype=np.int64),
            ]
        )
    )
    x = np.asarray(arc.x, dtype=np.float64)
    d = np.array([perception.observe(x[i]).d for i in rows.tolist()], dtype=np.float64)
    return rows, d, arc


def plot_distance_nonconvex(
    ax: Axes,
    runs: Sequence[Any],
    params: Nonconvex2DParams,
    *,
    perception: Any = None,
    legend: str | None = "below",
    ymax_bands: float = 5.0,
) -> SeriesArtists:
    """d(x, O_W) of the true obstacles against t with ra and ra + γ (Fig. 4.17).

    With ``perception`` (of O^M_W), d(x, O^M_W) is drawn thin, dashed and grey over it
    while the robot avoids (m ≠ 0): the distance the controller keeps at ra + γs (the two
    differ where the reshaping filled a concavity).  The y-axis stops at ``ymax_bands``
    times ra + γ (far from the obstacles the distance says little).
    """
    band = float(params.ra) + float(params.gamma)
    clearances = [np.asarray(_draw.arc_of(run).clearance, dtype=np.float64) for run in runs]
    top = max(
        (float(c[np.isfinite(c)].max()) for c in clearances if np.any(np.isfinite(c))),
        default=band,
    ) + float(params.r)
    out = plot_distance(ax, runs, params, legend=None, ymax=min(max(top, band), ymax_bands * band))
    extra: list[Any] = []
    if perception is not None:
        for k, run in enumerate(runs):
            rows, d, arc = modified_distance(run, perception)
            if rows.size == 0:
                continue
            t = np.asarray(arc.t, dtype=np.float64)[rows]
            j = np.asarray(arc.j)[rows]
            # only while avoiding; break the line at the jumps (same t, new j)
            y = np.where(np.asarray(arc.m)[rows] != 0, d, np.nan)
            cut = np.flatnonzero(np.diff(j) != 0)
            t_plot = np.insert(t, cut + 1, np.nan)
            y_plot = np.insert(y, cut + 1, np.nan)
            ax.plot(
                t_plot,
                y_plot,
                color=MODIFIED_DISTANCE_COLOR,
                linewidth=0.9,
                linestyle=(0, (3, 2)),
                zorder=2.6,
                gid=f"modified-distance-{k}",
            )
        extra.append(
            Line2D(
                [],
                [],
                color=MODIFIED_DISTANCE_COLOR,
                linewidth=0.9,
                linestyle=(0, (3, 2)),
                label=r"$d(x, \mathcal{O}^M_\mathcal{W})$ (what the controller keeps)",
            )
        )
    if legend is not None:
        handles: list[Any] = [*style.mode_legend_handles(), *out.levels.values(), *extra]
        if out.jumps_enter or out.jumps_leave:
            handles += style.jump_legend_handles()
        out.legend = _draw.place_legend(ax, handles, legend)
    ax.set_ylabel(r"$d(x, \mathcal{O}_\mathcal{W})$ (m)")
    return out


def label_hits_on_norm(ax: Axes, runs: Sequence[Any]) -> list[Annotation]:
    """Write h1, h2, … at the hit points of the ‖x‖ curve (the jumps into avoidance)."""
    out: list[Annotation] = []
    for k, run in enumerate(runs):
        arc = _draw.arc_of(run)
        x = np.asarray(arc.x, dtype=np.float64)
        for hp in hit_points(run):
            n = float(np.linalg.norm(x[hp.row]))
            if n <= 0:
                continue
            out.append(
                ax.annotate(
                    rf"$h_{{{hp.number}}}$",
                    (hp.t, n),
                    xytext=(0.0, 9.0),
                    textcoords="offset points",
                    ha="center",
                    va="bottom",
                    fontsize=8,
                    gid=f"norm-hit-label-{k}-{hp.number}",
                )
            )
    return out


# -- the standard figure set ------------------------------------------------------------------


def write_run_figures_nonconvex(
    scenario: Any,
    result: Any,
    out_dir: Path,
    *,
    resolution: int | None = None,
    controller: HybridController[Any, Observation] | None = None,
    perception: Observer[Observation] | None = None,
) -> list[Path]:
    """``{name}-trajectory.png``, ``-distance.png``, ``-norm.png``, ``-regions.png`` of a
    chapter-4 scenario (Figs. 4.16, 4.17, ‖x‖, and Figs. 4.8/4.11 around the modified
    obstacle of the first hit point, with that hit point as h).  ``resolution``: grid
    cells of the region map along its longer side (None: enough for the band γ to span
    a few cells, :func:`~hybridnav.viz.regions_nonconvex.auto_resolution`).  The map is
    classified by ``controller`` (default: the scenario's family's, for the first run's
    parameters) reading ``perception`` (default: the map of O^M_W).  Returns the four
    paths in that order."""
    runs = list(result.runs)
    if not runs:
        raise ValueError("write_run_figures: the result has no runs")
    world = scenario.world
    params = runs[0].params
    target = tuple(float(v) for v in scenario.target)
    rw = reshaped_of(world, params)
    modified = modified_perception(rw)
    paths = figure_paths(scenario, out_dir, FIGURE_KINDS)
    title = str(scenario.name)

    w, h = _figure.trajectory_size(world, runs, params, target)
    fig = new_figure(w, h)
    ax = fig.add_subplot()
    plot_trajectories_nonconvex(ax, world, runs, params, target, reshaped=rw)
    ax.set_title(
        f"{title}: paths coloured by mode around $\\mathcal{{M}}(\\mathcal{{O}}_\\mathcal{{W}},"
        f" \\alpha = {params.alpha:g})$",
        fontsize=11,
    )
    save(fig, paths["trajectory"], tight=True)

    fig = new_figure(8.0, 4.8)
    ax = fig.add_subplot()
    plot_distance_nonconvex(ax, runs, params, perception=modified)
    ax.set_title(f"{title}: distance of the centre from the obstacles", fontsize=11)
    save(fig, paths["distance"])

    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    plot_norm(ax, runs)
    if len(runs) == 1:
        label_hits_on_norm(ax, runs)
    ax.set_title(f"{title}: distance to the target", fontsize=11)
    save(fig, paths["norm"])

    if controller is None:
        controller = _figure.scenario_family(scenario).make_controller(params)
    reader = modified if perception is None else perception
    k, hit = region_focus(runs, reader)
    window = region_window(rw, params, k)
    if resolution is None:
        resolution = auto_resolution(window, params.gamma)
    fig, axs = _figure.region_panels(window, legend_height=1.5)
    grid = plot_nonconvex_region_map(
        axs,
        world,
        rw,
        params,
        k,
        hit,
        controller=controller,
        perception=reader,
        resolution=resolution,
        target=target,
        legend="figure",
    )
    log.debug("chapter-4 region map of modified obstacle %d: %.2f s", k, grid.seconds)
    fig.suptitle(
        f"{title}: regions (cf. Fig. 4.8) and flow/jump sets (cf. Fig. 4.11) around "
        f"{grid.obstacle_label}",
        fontsize=12,
    )
    save(fig, paths["regions"], tight=True)
    return [paths[kind] for kind in FIGURE_KINDS]
