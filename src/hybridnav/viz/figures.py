"""The standard set of figures of one scenario's runs, written as PNG files.

Figures are built with :class:`matplotlib.figure.Figure` directly (no pyplot): no global
state, nothing to close, and the Agg canvas is attached explicitly, so this works
whatever backend the caller has selected.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from . import _draw
from ._protocols import ControllerLike, PerceptionLike, WorldLike
from .html3d import write_trajectory_html
from .regions import DEFAULT_RESOLUTION, plot_region_map, region_window
from .style import jump_legend_handles
from .timeseries import plot_distance, plot_norm
from .trajectory import plot_trajectories, trajectory_limits
from .trajectory3d import mode_legend_handles_3d, norm_rise, plot_trajectories_3d

log = logging.getLogger(__name__)

DPI = 150
FIGURE_KINDS: tuple[str, ...] = ("trajectory", "distance", "norm", "regions")
FIGURE_KINDS_3D: tuple[str, ...] = ("trajectory", "distance", "norm")
"""The PNGs of a 3D scenario; ``{name}-trajectory.html`` follows when plotly is there."""


def new_figure(width: float, height: float) -> Figure:
    """A Figure with constrained layout and an Agg canvas attached."""
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig: Figure, path: Path, dpi: int = DPI, tight: bool = False) -> Path:
    """Write a figure as PNG through its Agg canvas (``tight``: trim the white margins)."""
    if tight:
        fig.savefig(path, dpi=dpi, format="png", bbox_inches="tight", pad_inches=0.08)
    else:
        fig.savefig(path, dpi=dpi, format="png")
    return path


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


def _safe_name(name: str) -> str:
    return name.replace("/", "_").replace("\\", "_").strip() or "scenario"


def _trajectory_size(
    world: WorldLike, runs: Sequence[Any], params: Any, target: Any
) -> tuple[float, float]:
    """A figure size whose axes match the plotted region's aspect (legend below or right)."""
    x0, x1, y0, y1 = trajectory_limits(world, runs, params, target)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    if aspect < 1 / 1.3:  # wide: legend below
        width = 9.0
        height = min(max(width * aspect + 2.2, 3.5), 10.0)
    else:  # tall or square: legend right
        height = 6.5
        width = min(max(height / aspect + 3.2, 6.0), 12.0)
    return width, height


def write_run_figures(
    scenario: Any,
    result: Any,
    out_dir: Path,
    *,
    controller: ControllerLike | None = None,
    perception: PerceptionLike | None = None,
    resolution: int = DEFAULT_RESOLUTION,
) -> list[Path]:
    """Write ``{name}-trajectory.png``, ``-distance.png``, ``-norm.png``, ``-regions.png``.

    ``scenario`` supplies ``name``, ``target`` (user frame) and ``world`` (target frame);
    ``result.runs`` the runs, whose first run's ``params`` draw the layers.  The region
    map is around the obstacle of the first jump into avoidance (obstacle 0 if none),
    classified by ``controller`` / ``perception`` — by default
    ``HybridConvex2D(result.runs[0].params)`` and ``MapPerception(scenario.world)``.
    Creates ``out_dir``; returns the four paths in that order.

    A 3D scenario (``scenario.dimension == 3``, or its world's) writes the figures of
    :func:`write_run_figures_3d` instead (``controller``, ``perception`` and
    ``resolution`` are then unused).  Runs of the chapter-4 controller (their params
    are ``Nonconvex2DParams``) write the figures of
    :func:`~hybridnav.viz.nonconvex.write_run_figures_nonconvex` — the modified
    obstacles, numbered hit points, the regions of Fig. 4.8 and sets of Fig. 4.11
    (``controller`` and ``perception`` are then unused).
    """
    runs = list(result.runs)
    if not runs:
        raise ValueError("write_run_figures: the result has no runs")
    if scenario_dimension(scenario) == 3:
        return write_run_figures_3d(scenario, result, out_dir)
    from .nonconvex import is_nonconvex_params, write_run_figures_nonconvex

    if is_nonconvex_params(runs[0].params):
        # the chapter-4 map picks its resolution from the band width unless told
        res = None if resolution == DEFAULT_RESOLUTION else resolution
        return write_run_figures_nonconvex(scenario, result, out_dir, resolution=res)
    if not hasattr(runs[0].params, "gamma"):  # a SPEC §4 baseline: no layers, no regions
        from .comparison import write_baseline_figures

        return write_baseline_figures(scenario, result, out_dir)
    world: WorldLike = scenario.world
    params = runs[0].params
    target = tuple(float(v) for v in scenario.target)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prefix = _safe_name(str(scenario.name))
    paths = {kind: out / f"{prefix}-{kind}.png" for kind in FIGURE_KINDS}
    title = str(scenario.name)

    w, h = _trajectory_size(world, runs, params, target)
    fig = new_figure(w, h)
    ax = fig.add_subplot()
    plot_trajectories(ax, world, runs, params, target)
    ax.set_title(f"{title}: paths coloured by mode", fontsize=11)
    save(fig, paths["trajectory"], tight=True)

    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    plot_distance(ax, runs, params)
    ax.set_title(f"{title}: distance to the obstacles", fontsize=11)
    save(fig, paths["distance"])

    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    plot_norm(ax, runs)
    ax.set_title(f"{title}: distance to the target", fontsize=11)
    save(fig, paths["norm"])

    if controller is None:
        from hybridnav.control.convex2d import HybridConvex2D

        controller = HybridConvex2D(params)
    if perception is None:
        from hybridnav.perception.map2d import MapPerception

        perception = MapPerception(scenario.world)
    k = region_obstacle(world, runs) if world.obstacles else 0
    if world.obstacles:
        x0, y0, x1, y1 = region_window(world, params, k)
        aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.4), 2.5)
        # panel decorations: ~0.9 in (title, x label) high, ~0.7 in (y label) wide;
        # suptitle and the two legends below: ~1.3 in
        if aspect > 1.3:  # tall window: one row of four panels
            pw = min(3.4, 5.5 / aspect)
            fig = new_figure(4 * (pw + 0.7) + 0.2, pw * aspect + 0.9 + 1.3)
            axs = fig.subplots(1, 4)
        else:
            pw = 4.8 if aspect < 0.8 else 4.4
            fig = new_figure(2 * (pw + 0.7) + 0.2, 2 * (pw * aspect + 0.9) + 1.3)
            axs = fig.subplots(2, 2)
        grid = plot_region_map(
            list(axs.flat),
            world,
            params,
            k,
            controller,
            perception,
            resolution,
            target,
            legend="figure",
        )
        log.debug("region map of obstacle %d: %.2f s", k, grid.seconds)
        fig.suptitle(f"{title}: regions and flow/jump sets around obstacle {k + 1}", fontsize=12)
    else:
        fig = new_figure(6.0, 4.0)
        ax = fig.add_subplot()
        ax.set_axis_off()
        ax.text(0.5, 0.5, "no obstacles: no region map", ha="center", va="center")
    save(fig, paths["regions"], tight=True)
    return [paths[kind] for kind in FIGURE_KINDS]


def scenario_dimension(scenario: Any) -> int:
    """2 or 3: ``scenario.dimension``, else its world's ``dimension``, else 2."""
    dim = getattr(scenario, "dimension", None)
    if dim is None:
        dim = getattr(getattr(scenario, "world", None), "dimension", None)
    return int(dim) if dim is not None else 2


def write_run_figures_3d(scenario: Any, result: Any, out_dir: Path) -> list[Path]:
    """The figures of a 3D scenario (chapter 5): paths, distances and norms, and HTML.

    Writes ``{name}-trajectory.png`` (the 3D paths through the obstacles, Figs. 5.3, 5.4,
    5.6), ``-distance.png`` (d(x, O_W) with ra and ra + γ, Figs. 5.5, 5.7 left),
    ``-norm.png`` (‖x‖ on a linear axis, Fig. 5.7 right) and, when plotly is installed,
    ``-trajectory.html`` (an interactive, self-contained view; otherwise a warning is
    logged).  Returns the paths written, in that order.
    """
    runs = list(result.runs)
    if not runs:
        raise ValueError("write_run_figures: the result has no runs")
    world = scenario.world
    params = runs[0].params
    target = tuple(float(v) for v in scenario.target)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prefix = _safe_name(str(scenario.name))
    paths = {kind: out / f"{prefix}-{kind}.png" for kind in FIGURE_KINDS_3D}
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
    series = plot_distance(ax, runs, params, legend=None)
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
        out / f"{prefix}-trajectory.html",
        title=f"{title}: paths coloured by mode",
    )
    if html is not None:
        written.append(html)
    return written
