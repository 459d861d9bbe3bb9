"""Chapter-3 region maps around one obstacle: the partition of Fig. 3.2 and the sets of
Fig. 3.3.

The grid is :func:`hybridnav.viz.grid.classify`: every grid point is classified by the
controller itself (``region``, ``in_flow_set``, ``in_jump_set`` in the states
``mode_state(m, k=i)``, and chapter 3's ``extended_front``), fed with one perception
``Observation`` per point, so the picture shows what the code decides, not a
re-derivation of it.  Points outside W_ra (inside D_ra of an obstacle, or outside the
workspace's inner set) are not classified.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, Observer
from hybridnav.control.convex2d import REGIONS
from hybridnav.perception.base import Observation

from . import _draw, style
from ._protocols import ParamsLike, WorldLike
from .grid import (
    CellGrid,
    PointTest,
    RegionGrid,
    check_panels,
    classify,
    draw_regions,
    draw_sets,
    draw_target,
    finish_panel,
    pad_window,
    region_codes,
    region_legend,
    sets_legend,
)

__all__ = [
    "DEFAULT_RESOLUTION",
    "MODES",
    "REGION_CODES",
    "CellGrid",
    "RegionGrid",
    "draw_target",
    "plot_region_map",
    "region_grid",
    "region_window",
]

MODES: tuple[int, ...] = (0, -1, 1)
"""Mode panels in the order of Fig. 3.3: move-to-target, counter-clockwise, clockwise."""

REGION_CODES: dict[str, int] = region_codes(REGIONS)
"""Integer code of each region label of ``HybridConvex2D.region`` in
:attr:`RegionGrid.region` (and −1 for "not in W_ra")."""

DEFAULT_RESOLUTION = 260
"""Grid cells along the longer side of the window."""


def region_window(
    world: WorldLike,
    params: ParamsLike,
    obstacle_index: int,
    margin: float = 0.12,
    include_target_within: float = 1.0,
) -> tuple[float, float, float, float]:
    """Target-frame window (xmin, ymin, xmax, ymax) around one obstacle.

    The bounds of D_{ra+γ}(O_i) plus ``margin`` times their size on each side; if the
    target (the origin) lies within ``include_target_within`` window-sizes of that box,
    the window grows to include it, so the front region's cone is seen down to its apex.
    """
    obstacle = world.obstacles[obstacle_index]
    bounds = _draw.dilation(obstacle, float(params.ra) + float(params.gamma)).bounds
    return pad_window(bounds, margin, include_target_within)


def region_grid(
    world: WorldLike,
    params: ParamsLike,
    obstacle_index: int,
    controller: HybridController[Any, Observation],
    perception: Observer[Observation],
    resolution: int = DEFAULT_RESOLUTION,
    target: Sequence[float] = (0.0, 0.0),
    *,
    window: tuple[float, float, float, float] | None = None,
    extended_front: PointTest | None = None,
) -> RegionGrid:
    """Classify a grid around obstacle ``obstacle_index`` with the controller's own tests.

    ``window`` is in the target frame (default :func:`region_window`); ``resolution`` is
    the number of cells along its longer side.  For each free grid point one observation
    is made and reused for ``region``, the flow/jump tests of every mode in the discrete
    state ``controller.mode_state(m, k=obstacle_index)`` and ``extended_front`` (chapter
    3's ER_f (3.18), e.g. ``HybridConvex2D.extended_front``; None: not drawn).
    """
    if not 0 <= obstacle_index < len(world.obstacles):
        raise IndexError(
            f"obstacle_index {obstacle_index} out of range for {len(world.obstacles)} obstacles"
        )
    ra = float(params.ra)
    ws = world.workspace
    within = None if ws is None else (ws.inner(ra) if ra > 0 else ws.to_shapely())
    extras = None if extended_front is None else {"extended_front": extended_front}
    return classify(
        controller,
        perception,
        window if window is not None else region_window(world, params, obstacle_index),
        resolution,
        ra,
        within=within,
        k=obstacle_index,
        extras=extras,
        target=target,
        obstacle_label=rf"$\mathcal{{O}}_{{{obstacle_index + 1}}}$",
    )


def plot_region_map(
    axs: Sequence[Axes],
    world: WorldLike,
    params: ParamsLike,
    obstacle_index: int,
    controller: HybridController[Any, Observation] | None,
    perception: Observer[Observation] | None,
    resolution: int = DEFAULT_RESOLUTION,
    target: Sequence[float] = (0.0, 0.0),
    *,
    grid: RegionGrid | None = None,
    extended_front: PointTest | None = None,
    legend: str | None = "right",
) -> RegionGrid:
    """Draw the region partition (Fig. 3.2) and the flow/jump sets per mode (Fig. 3.3).

    ``axs`` holds 1 axes (the region panel only) or 4 (region, then m = 0, −1, 1).
    ``legend``: ``"right"`` (right of the region panel and of the first mode panel),
    ``"figure"`` (two figure legends below all panels; needs constrained layout) or None.
    ``extended_front`` (ER_f (3.18)) is outlined when given.  Returns the
    :class:`RegionGrid` drawn (pass ``grid`` to redraw one without recomputing it; the
    controller and perception are then not used).
    """
    check_panels(axs, legend, "plot_region_map")
    g = grid
    if g is None:
        if controller is None or perception is None:
            raise ValueError("plot_region_map needs a controller and a perception, or a grid")
        g = region_grid(
            world,
            params,
            obstacle_index,
            controller,
            perception,
            resolution,
            target,
            extended_front=extended_front,
        )
    off = _draw.as_offset(target)

    ax = axs[0]
    draw_regions(ax, g)
    ext_handles: list[Any] = []
    ext_mask = g.extended_front
    if np.any(ext_mask) and not np.all(ext_mask[g.free]):
        # masked where not free, so the contour does not trace ∂D_ra
        ext = np.ma.masked_array(ext_mask.astype(float), mask=~g.free)
        ax.contour(
            g.xs,
            g.ys,
            ext,
            levels=[0.5],
            colors="#7a0177",
            linewidths=1.0,
            linestyles="-",
            zorder=1.8,
        )
        ext_handles.append(
            Line2D([], [], color="#7a0177", linewidth=1.0, label=r"$\partial\,E\mathcal{R}_f$")
        )
    _decorate(ax, world, params, g, off, ("ra", "ra+gamma"))
    ax.set_title(f"Regions around {g.obstacle_label} (cf. Fig. 3.2)", fontsize=10)
    extra = [*ext_handles, *style.layer_legend_handles(("ra", "ra+gamma"))]
    region_legend(ax, g, legend, style.REGION_LABELS, extra)

    if len(axs) == 4:
        layers = ("ra", "ra+gamma_a", "ra+gamma_s", "ra+gamma")
        for axm, m in zip(axs[1:], MODES, strict=True):
            draw_sets(axm, g, m)
            _decorate(axm, world, params, g, off, layers)
        blocked = style.REGION_LABELS["blocked"]
        sets_legend(axs[1], g, legend, blocked, style.layer_legend_handles(layers))
    return g


def _decorate(
    ax: Axes,
    world: WorldLike,
    params: ParamsLike,
    g: RegionGrid,
    off: NDArray[np.float64],
    layers: tuple[str, ...],
) -> None:
    """Obstacles, dilation outlines, workspace edge, target (or an arrow to it), limits."""
    ra = float(params.ra)
    radii = {
        "ra": ra,
        "ra+gamma_a": ra + float(params.gamma_a),
        "ra+gamma_s": ra + float(params.gamma_s),
        "ra+gamma": ra + float(params.gamma),
    }
    left, right, bottom, top = g.extent
    view = shapely.box(left - off[0], bottom - off[1], right - off[0], top - off[1])
    for obstacle in world.obstacles:
        geom = obstacle.to_shapely()
        if not geom.intersects(view.buffer(radii["ra+gamma"])):
            continue
        _draw.fill_obstacle(ax, geom, off)
        for key in layers:
            s = style.LAYER_STYLES[key]
            _draw.outline_geometry(
                ax,
                _draw.dilation(obstacle, radii[key]),
                off,
                colors=style.DILATION_COLOR,
                linestyles=s["linestyle"],
                linewidths=s["linewidth"],
                zorder=1.5,
            )
    finish_panel(ax, world, g, off)
