"""The standard set of figures of one scenario's runs, written as PNG files.

:func:`write_run_figures` draws what the scenario's controller family declares
(``ControllerFamily.figures``, a ``"module:function"`` reference): chapter 3's paths,
distances, norms and region map (:func:`write_run_figures_convex2d`), chapter 4's
(:func:`~hybridnav.viz.nonconvex.write_run_figures_nonconvex`), chapter 5's 3D set
(:func:`write_run_figures_3d`), the baselines'
(:func:`~hybridnav.viz.comparison.write_baseline_figures`), or — for a family that
declares none, such as a plug-in — the figures every family has
(:func:`write_common_figures`).  Every writer has one signature,
``(scenario, result, out_dir, *, resolution=None) -> list[Path]``.

Figures are built with :class:`matplotlib.figure.Figure` directly (no pyplot; see
:mod:`hybridnav.viz._figure`), so this works whatever backend the caller has selected.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from hybridnav.control.base import HybridController, Observer
from hybridnav.control.convex2d import HybridConvex2D
from hybridnav.control.registry import load_reference
from hybridnav.perception.base import Observation, Perception2D

from . import _draw
from ._figure import (
    COMMON_KINDS,
    DPI,
    FIGURE_KINDS,
    FIGURE_KINDS_3D,
    figure_paths,
    new_figure,
    region_panels,
    save,
    scenario_family,
    trajectory_size,
)
from ._protocols import RaLayer, WorldLike
from .html3d import write_trajectory_html
from .regions import DEFAULT_RESOLUTION, plot_region_map, region_window
from .style import jump_legend_handles
from .timeseries import plot_distance, plot_norm
from .trajectory import plot_trajectories
from .trajectory3d import mode_legend_handles_3d, norm_rise, plot_trajectories_3d

__all__ = [
    "DPI",
    "FIGURE_KINDS",
    "FIGURE_KINDS_3D",
    "FigureWriter",
    "new_figure",
    "region_obstacle",
    "save",
    "write_common_figures",
    "write_run_figures",
    "write_run_figures_3d",
    "write_run_figures_convex2d",
]

log = logging.getLogger(__name__)

FigureWriter = Callable[..., list[Path]]
"""``(scenario, result, out_dir, *, resolution=None) -> list[Path]``: what a family's
``figures`` reference names (chapter 3's and 4's also take ``controller=`` and
``perception=``)."""


def write_run_figures(
    scenario: Any,
    result: Any,
    out_dir: Path,
    *,
    controller: HybridController[Any, Observation] | None = None,
    perception: Observer[Observation] | None = None,
    resolution: int | None = None,
) -> list[Path]:
    """Write the figures of a scenario's runs into ``out_dir``; returns their paths.

    The writer is the one the family of ``scenario.controller_type`` declares
    (``ControllerFamily.figures``; :func:`write_common_figures` when it declares none),
    called with ``resolution`` (the region map's grid cells along its longer side;
    None: the writer's default).  ``controller`` / ``perception`` replace those a
    region map is classified with, and are passed only when given (a writer without a
    region map refuses them).  ``scenario`` supplies ``name``, ``controller_type``,
    ``target`` (user frame) and ``world`` (target frame), ``result.runs`` the runs.

    Raises TypeError for a ``scenario`` without ``controller_type`` (a caller without a
    scenario builds one, or calls a writer directly) and ValueError for a result
    without runs.
    """
    fam = scenario_family(scenario)
    if not list(result.runs):
        raise ValueError("write_run_figures: the result has no runs")
    overrides: dict[str, Any] = {}
    if controller is not None:
        overrides["controller"] = controller
    if perception is not None:
        overrides["perception"] = perception
    writer: FigureWriter = (
        write_common_figures if fam.figures is None else load_reference(fam.figures)
    )
    return writer(scenario, result, out_dir, resolution=resolution, **overrides)


def region_obstacle(world: WorldLike, runs: Sequence[Any]) -> int:
    """The obstacle of the first jump into obstacle avoidance over the runs, else 0.

    The obstacle is the discrete state's ``k`` after the jump when it has one, else the
    obstacle nearest the jump point.
    """
    for run in runs:
        arc = _draw.arc_of(run)
        enter, _ = _draw.jump_rows(arc)
        if not enter:
            continue
        i = enter[0]
        ev = next(e for e in arc.jumps if int(e.index) == i)
        k = getattr(ev.q_after, "k", None)
        if isinstance(k, int | np.integer) and 0 <= int(k) < len(world.obstacles):
            return int(k)
        return _nearest_obstacle(world, np.asarray(ev.x, dtype=np.float64))
    return 0


def _nearest_obstacle(world: WorldLike, x: np.ndarray) -> int:
    import shapely

    if not world.obstacles:
        return 0
    p = shapely.Point(float(x[0]), float(x[1]))
    d = [o.to_shapely().distance(p) for o in world.obstacles]
    return int(np.argmin(d))


def _runs(result: Any) -> list[Any]:
    runs = list(result.runs)
    if not runs:
        raise ValueError("write_run_figures: the result has no runs")
    return runs


def _target(scenario: Any) -> tuple[float, ...]:
    return tuple(float(v) for v in scenario.target)


def _paths_figure(
    scenario: Any, runs: Sequence[Any], params: Any, path: Path, layers: Sequence[str]
) -> None:
    """``{name}-trajectory.png``: the paths coloured by mode over the world."""
    target = _target(scenario)
    w, h = trajectory_size(scenario.world, runs, params, target)
    fig = new_figure(w, h)
    ax = fig.add_subplot()
    plot_trajectories(ax, scenario.world, runs, params, target, layers=layers)
    ax.set_title(f"{scenario.name}: paths coloured by mode", fontsize=11)
    save(fig, path, tight=True)


def _distance_figure(
    scenario: Any, runs: Sequence[Any], params: Any, path: Path, levels: Sequence[str]
) -> None:
    """``{name}-distance.png``: d(x, O_W) against t with the layers' levels."""
    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    plot_distance(ax, runs, params, levels=levels)
    ax.set_title(f"{scenario.name}: distance to the obstacles", fontsize=11)
    save(fig, path)


def _norm_figure(scenario: Any, runs: Sequence[Any], path: Path) -> None:
    """``{name}-norm.png``: ‖x‖ against t (log axis)."""
    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    plot_norm(ax, runs)
    ax.set_title(f"{scenario.name}: distance to the target", fontsize=11)
    save(fig, path)


def write_run_figures_convex2d(
    scenario: Any,
    result: Any,
    out_dir: Path,
    *,
    resolution: int | None = None,
    controller: HybridConvex2D | None = None,
    perception: Observer[Observation] | None = None,
) -> list[Path]:
    """``{name}-trajectory.png``, ``-distance.png``, ``-norm.png``, ``-regions.png`` of a
    chapter-3 scenario (Figs. 3.6–3.9 and the regions and sets of Figs. 3.2–3.3).

    The first run's ``params`` draw the layers.  The region map is around the obstacle
    of the first jump into avoidance (obstacle 0 if none), ``resolution`` cells along
    its longer side (None: :data:`~hybridnav.viz.regions.DEFAULT_RESOLUTION`),
    classified by ``controller`` reading ``perception`` — by default the scenario's
    family's controller for those parameters and its map perception — with the
    controller's ``extended_front`` (ER_f (3.18)) outlined.  Creates ``out_dir``;
    returns the four paths in that order.
    """
    runs = _runs(result)
    world: WorldLike = scenario.world
    params = runs[0].params
    target = _target(scenario)
    paths = figure_paths(scenario, out_dir, FIGURE_KINDS)
    title = str(scenario.name)
    _paths_figure(scenario, runs, params, paths["trajectory"], ("ra", "ra+gamma"))
    _distance_figure(scenario, runs, params, paths["distance"], ("ra", "ra+gamma"))
    _norm_figure(scenario, runs, paths["norm"])

    if not world.obstacles:
        fig = new_figure(6.0, 4.0)
        ax = fig.add_subplot()
        ax.set_axis_off()
        ax.text(0.5, 0.5, "no obstacles: no region map", ha="center", va="center")
        save(fig, paths["regions"], tight=True)
        return [paths[kind] for kind in FIGURE_KINDS]
    if controller is None or perception is None:
        from hybridnav.assembly import map_perception

        fam = scenario_family(scenario)
        controller = fam.make_controller(params) if controller is None else controller
        if perception is None:  # a 2D family's map answers with 2D observations
            perception = cast(Perception2D, map_perception(fam, scenario.world, params))
    k = region_obstacle(world, runs)
    fig, axs = region_panels(region_window(world, params, k), legend_height=1.3)
    grid = plot_region_map(
        axs,
        world,
        params,
        k,
        controller,
        perception,
        DEFAULT_RESOLUTION if resolution is None else resolution,
        target,
        extended_front=controller.extended_front,
        legend="figure",
    )
    log.debug("region map of obstacle %d: %.2f s", k, grid.seconds)
    fig.suptitle(f"{title}: regions and flow/jump sets around obstacle {k + 1}", fontsize=12)
    save(fig, paths["regions"], tight=True)
    return [paths[kind] for kind in FIGURE_KINDS]


def write_common_figures(
    scenario: Any, result: Any, out_dir: Path, *, resolution: int | None = None
) -> list[Path]:
    """The figures every family has, for one that declares none (a plug-in): in 2D
    ``{name}-trajectory.png``, ``-distance.png`` and ``-norm.png``; in 3D (the family's
    dimension) those of :func:`write_run_figures_3d`.  The layer drawn is ∂D_ra, with
    r and rs of the scenario (``radius``, ``safety_margin``).  ``resolution`` is
    unused (no region map).  Returns the paths written."""
    runs = _runs(result)
    r = float(scenario.radius)
    layers = RaLayer(r=r, ra=r + float(scenario.safety_margin))
    if scenario_family(scenario).dimension == 3:
        return _figures_3d(scenario, runs, out_dir, layers, ("ra",))
    paths = figure_paths(scenario, out_dir, COMMON_KINDS)
    _paths_figure(scenario, runs, layers, paths["trajectory"], ("ra",))
    _distance_figure(scenario, runs, layers, paths["distance"], ("ra",))
    _norm_figure(scenario, runs, paths["norm"])
    return [paths[kind] for kind in COMMON_KINDS]


def write_run_figures_3d(
    scenario: Any, result: Any, out_dir: Path, *, resolution: int | None = None
) -> list[Path]:
    """The figures of a 3D scenario (chapter 5): paths, distances and norms, and HTML.

    Writes ``{name}-trajectory.png`` (the 3D paths through the obstacles, Figs. 5.3, 5.4,
    5.6), ``-distance.png`` (d(x, O_W) with ra and ra + γ, Figs. 5.5, 5.7 left),
    ``-norm.png`` (‖x‖ on a linear axis, Fig. 5.7 right) and, when plotly is installed,
    ``-trajectory.html`` (an interactive, self-contained view; otherwise a warning is
    logged).  ``resolution`` is unused (no region map in 3D).  Returns the paths
    written, in that order.
    """
    runs = _runs(result)
    return _figures_3d(scenario, runs, out_dir, runs[0].params, ("ra", "ra+gamma"))


def _figures_3d(
    scenario: Any, runs: Sequence[Any], out_dir: Path, params: Any, levels: Sequence[str]
) -> list[Path]:
    world = scenario.world
    target = _target(scenario)
    paths = figure_paths(scenario, out_dir, FIGURE_KINDS_3D)
    title = str(scenario.name)
    controller = str(getattr(scenario, "controller_type", ""))

    fig = new_figure(9.5, 6.8)
    ax = fig.add_subplot(projection="3d")
    plot_trajectories_3d(ax, world, runs, params, target, legend="right")
    n = len(runs)
    ax.set_title(f"{title}: {n} path{'s' if n != 1 else ''} coloured by mode", fontsize=11)
    save(fig, paths["trajectory"], tight=True)

    def legend_below(ax: Any, out: Any, extra: list[Any]) -> None:
        handles: list[Any] = [*mode_legend_handles_3d(), *extra]
        if out.jumps_enter or out.jumps_leave:
            handles += jump_legend_handles()
        _draw.place_legend(ax, handles, "below")

    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    series = plot_distance(ax, runs, params, legend=None, levels=levels)
    legend_below(ax, series, list(series.levels.values()))
    ax.set_title(f"{title}: distance of the centre to the obstacles", fontsize=11)
    save(fig, paths["distance"])

    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    series = plot_norm(ax, runs, log=False, legend=None)
    legend_below(ax, series, [])
    rise = max(norm_rise(r) for r in runs)
    note = r"$\|x\|$ " + ("never increases" if rise <= 0.0 else f"rises by up to {rise:.3g} m")
    if controller == "hybrid_sphere_3d":
        note += (
            ", as Theorem 5.2 (iv) states"
            if rise <= 0.0
            else " although Theorem 5.2 (iv) says it never does"
        )
    ax.text(0.99, 0.97, note, transform=ax.transAxes, ha="right", va="top", fontsize=8)
    ax.set_title(f"{title}: distance to the target", fontsize=11)
    save(fig, paths["norm"])

    written = [paths[kind] for kind in FIGURE_KINDS_3D]
    html = write_trajectory_html(
        world,
        runs,
        params,
        target,
        Path(out_dir) / f"{paths['trajectory'].stem}.html",
        title=f"{title}: paths coloured by mode",
    )
    if html is not None:
        written.append(html)
    return written
