"""Chapter-4 region maps: the partition of Fig. 4.8 and the flow/jump sets of Fig. 4.11.

Around one connected modified obstacle O^M_k, every grid point of V_ra (at least ra from
O^M_W) is classified by :class:`~hybridnav.control.nonconvex2d.HybridNonconvex2D`
itself — ``region`` for the landing region R_l (4.13), the always-exit region R_a (4.16)
and the directional exit regions R_1, R_−1 (4.17)–(4.18) inside the band
N_γ(D_ra(O^M)), ``in_flow_set``/``in_jump_set`` for F_0, J_0 (4.19)–(4.20) and F_m,
J_m (4.21)–(4.24) — with one perception observation per point, so the picture shows
what the code decides (the grid is :func:`hybridnav.viz.grid.classify`).  The sets of
m = ±1 depend on the hit point h through ER^h_m = {x ∈ R_m ∪ R_a : ‖x‖ ≤ ‖h‖ − ε}
(4.22): the panels mark h and the circle ‖x‖ = ‖h‖ − ε.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, Observer
from hybridnav.control.nonconvex2d import REGIONS
from hybridnav.perception.base import Observation

from . import _draw, style
from .grid import (
    RegionGrid,
    check_panels,
    classify,
    draw_regions,
    draw_sets,
    finish_panel,
    pad_window,
    region_codes,
    region_legend,
    sets_legend,
)
from .modified import PointLike, hit_points, modified_legend_handles, plot_modified_world

if TYPE_CHECKING:
    from hybridnav.control.nonconvex2d import Nonconvex2DParams
    from hybridnav.geometry.reshaping import ReshapedWorld

MODES: tuple[int, ...] = (0, 1, -1)
"""Mode panels in the order of Fig. 4.11: move-to-target, clockwise, counter-clockwise."""

REGION_CODES: dict[str, int] = region_codes(REGIONS)
"""Integer code of each label of ``HybridNonconvex2D.region`` (and of "not in V_ra")."""

REGION_LABELS: dict[str, str] = {
    "blocked": r"not in $\mathcal{V}_{r_a}$",
    "outside": r"outside $\mathcal{N}_\gamma(\mathcal{D}_{r_a}(\mathcal{O}^M))$",
    "landing": r"landing $\mathcal{R}_l$",
    "always_exit": r"always exit $\mathcal{R}_a$",
    "exit_1": r"clockwise exit $\mathcal{R}_1$",
    "exit_-1": r"counter-clockwise exit $\mathcal{R}_{-1}$",
}
"""Legend text of each region of Fig. 4.8 (right), drawn in :data:`style.REGION_COLORS`."""

DEFAULT_RESOLUTION = 240
"""Grid cells along the longer side of the window (at least)."""
MAX_RESOLUTION = 720
"""Grid cells along the longer side at most (:func:`auto_resolution`)."""

NonconvexRegionGrid = RegionGrid
"""The grid of a chapter-4 map: a :class:`~hybridnav.viz.grid.RegionGrid` whose
``hit_point`` is the h of its flow/jump states."""


def obstacle_label(reshaped: ReshapedWorld, k: int) -> str:
    """The modified obstacle k named by what it holds: M(O_1 ∪ O_2, α), or O^M_0 (with the
    obstacles fused with the wall) for the modified workspace complement."""
    if k >= len(reshaped.obstacles):
        members: tuple[int, ...] = tuple(reshaped.workspace_members)
        if not members:
            return r"$\mathcal{O}^M_0$"
        parts = [r"\mathcal{O}_0", *(rf"\mathcal{{O}}_{{{i + 1}}}" for i in members)]
    else:
        members = reshaped.members[k] if k < len(reshaped.members) else ()
        parts = [rf"\mathcal{{O}}_{{{i + 1}}}" for i in members if i >= 0]
        if not parts:
            return rf"$\mathcal{{O}}^M_{{{k + 1}}}$"
    union = r" \cup ".join(parts)
    return rf"$\mathcal{{M}}({union}, \alpha)$"


def region_focus(runs: Sequence[Any], perception: Any) -> tuple[int, NDArray[np.float64]]:
    """(k, h): the modified obstacle of the first hit point over the runs and that hit
    point (target frame); with no hit point, modified obstacle 0 (or O^M_0) and the
    first start — h(0, 0) = x(0, 0)."""
    for run in runs:
        hits = hit_points(run)
        if hits:
            h = np.asarray(hits[0].h, dtype=np.float64)
            return int(perception.observe(h).k), h
    x0 = np.asarray(_draw.arc_of(runs[0]).x[0], dtype=np.float64)
    return 0, x0


def region_window(
    reshaped: ReshapedWorld,
    params: Any,
    k: int,
    margin: float = 0.12,
    include_target_within: float = 1.0,
) -> tuple[float, float, float, float]:
    """Target-frame window (xmin, ymin, xmax, ymax) around modified obstacle k.

    The bounds of D_{ra+γ}(O^M_k) (of the modified workspace for O^M_0) plus ``margin``
    of their size; grown to include the target when it lies within
    ``include_target_within`` window-sizes.
    """
    grow = float(params.ra) + float(params.gamma)
    if k >= len(reshaped.obstacles):
        if reshaped.workspace is None:
            raise IndexError(f"modified obstacle {k} out of range: the world is unbounded")
        x0, y0, x1, y1 = reshaped.workspace.to_shapely().bounds
    else:
        x0, y0, x1, y1 = reshaped.obstacles[k].dilated(grow).bounds
    return pad_window((x0, y0, x1, y1), margin, include_target_within)


def nonconvex_region_grid(
    reshaped: ReshapedWorld,
    params: Nonconvex2DParams,
    k: int,
    hit_point: PointLike,
    *,
    controller: HybridController[Any, Observation] | None = None,
    perception: Observer[Observation] | None = None,
    resolution: int = DEFAULT_RESOLUTION,
    target: PointLike = (0.0, 0.0),
    window: tuple[float, float, float, float] | None = None,
) -> RegionGrid:
    """Classify a grid around modified obstacle k with the controller's own tests.

    ``hit_point`` (target frame) is the h of the states ``mode_state(m, hit_point=h)``
    of the flow/jump tests; ``window`` is in the target frame (default
    :func:`region_window`); ``controller`` defaults to ``HybridNonconvex2D(params)`` and
    ``perception`` to the map of O^M_W.  The free set is V_ra: the modified workspace's
    inner set, at least ra from O^M_W.
    """
    n_mod = len(reshaped.obstacles)
    if not 0 <= k <= n_mod or (k == n_mod and reshaped.workspace is None):
        raise IndexError(f"modified obstacle {k} out of range for {n_mod} modified obstacles")
    if controller is None:
        from hybridnav.control.nonconvex2d import HybridNonconvex2D

        controller = HybridNonconvex2D(params)
    if perception is None:
        from hybridnav.perception.reshaped2d import ReshapedMapPerception

        perception = ReshapedMapPerception(reshaped)
    ra = float(params.ra)
    return classify(
        controller,
        perception,
        window if window is not None else region_window(reshaped, params, k),
        resolution,
        ra,
        within=None if reshaped.workspace is None else reshaped.workspace.inner(ra),
        k=k,
        hit_point=(float(hit_point[0]), float(hit_point[1])),
        target=target,
        obstacle_label=obstacle_label(reshaped, k),
    )


def plot_nonconvex_region_map(
    axs: Sequence[Axes],
    world: Any,
    reshaped: ReshapedWorld,
    params: Nonconvex2DParams,
    k: int,
    hit_point: PointLike,
    *,
    controller: HybridController[Any, Observation] | None = None,
    perception: Observer[Observation] | None = None,
    resolution: int = DEFAULT_RESOLUTION,
    target: PointLike = (0.0, 0.0),
    grid: RegionGrid | None = None,
    legend: str | None = "right",
) -> RegionGrid:
    """Draw the regions of Fig. 4.8 and the flow/jump sets of Fig. 4.11 around O^M_k.

    ``axs`` holds 1 axes (regions only) or 4 (regions, then m = 0, 1, −1).  ``legend``:
    ``"right"``, ``"figure"`` (two figure legends below; constrained layout) or None.
    Returns the grid drawn (pass ``grid`` to redraw without recomputing).
    """
    check_panels(axs, legend, "plot_nonconvex_region_map")
    g = grid
    if g is None:
        g = nonconvex_region_grid(
            reshaped,
            params,
            k,
            hit_point,
            controller=controller,
            perception=perception,
            resolution=resolution,
            target=target,
        )
    off = _draw.as_offset(target)
    layers = ("ra", "ra+gamma")

    ax = axs[0]
    draw_regions(ax, g)
    _decorate(ax, world, reshaped, params, g, off, layers, hit=False)
    ax.set_title(f"Regions around {g.obstacle_label} (cf. Fig. 4.8)", fontsize=10)
    region_legend(ax, g, legend, REGION_LABELS, _world_handles(layers))

    if len(axs) == 4:
        for axm, m in zip(axs[1:], MODES, strict=True):
            draw_sets(axm, g, m)
            _decorate(axm, world, reshaped, params, g, off, layers, hit=m != 0)
        extra = [*_world_handles(layers)[1:], *_hit_handles()]
        sets_legend(axs[1], g, legend, REGION_LABELS["blocked"], extra)
    return g


def set_legend_handles() -> list[Patch]:
    """Legend patches of a flow/jump panel (Fig. 4.11)."""
    return style.set_legend_handles(blocked=REGION_LABELS["blocked"])


def auto_resolution(
    window: tuple[float, float, float, float], gamma: float, cells_per_band: float = 6.0
) -> int:
    """Cells along the window's longer side so the band N_γ spans ``cells_per_band``
    cells: at least :data:`DEFAULT_RESOLUTION`, at most :data:`MAX_RESOLUTION`."""
    x0, y0, x1, y1 = window
    size = max(x1 - x0, y1 - y0)
    want = int(np.ceil(cells_per_band * size / max(float(gamma), 1e-12)))
    return int(min(max(want, DEFAULT_RESOLUTION), MAX_RESOLUTION))


def _world_handles(layers: tuple[str, ...]) -> list[Any]:
    return [
        Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacle"),
        *modified_legend_handles(layers),
    ]


def _hit_handles() -> list[Any]:
    return [
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=5,
            markerfacecolor="black",
            markeredgecolor="white",
            label=r"hit point $h$ ($m = \pm 1$)",
        ),
        Line2D(
            [], [], color="black", linestyle=":", linewidth=1.0, label=r"$\|x\| = \|h\| - \epsilon$"
        ),
    ]


def _decorate(
    ax: Axes,
    world: Any,
    reshaped: ReshapedWorld,
    params: Any,
    g: RegionGrid,
    off: NDArray[np.float64],
    layers: tuple[str, ...],
    *,
    hit: bool,
) -> None:
    """True and modified obstacles, their layers, the workspace, h, target, limits."""
    left, right, bottom, top = g.extent
    view = shapely.box(left - off[0], bottom - off[1], right - off[0], top - off[1])
    plot_modified_world(ax, world, reshaped, params, off, layers=layers, view=view)
    for obstacle in world.obstacles:
        geom = obstacle.to_shapely()
        if geom.intersects(view):
            _draw.fill_obstacle(ax, geom, off)
    if hit and g.hit_point is not None:
        _draw_hit_point(ax, g, g.hit_point, off, float(params.epsilon))
    finish_panel(ax, world, g, off)


def _draw_hit_point(
    ax: Axes, g: RegionGrid, h: NDArray[np.float64], off: NDArray[np.float64], epsilon: float
) -> None:
    """h (when in the window) and the circle ‖x‖ = ‖h‖ − ε of ER^h_m (4.22)."""
    rad = float(np.linalg.norm(h - off)) - epsilon
    if rad > 0:
        ax.add_patch(
            Circle(
                (float(off[0]), float(off[1])),
                rad,
                fill=False,
                edgecolor="black",
                linestyle=":",
                linewidth=1.0,
                zorder=1.7,
                gid="hysteresis-circle",
            )
        )
    if g.contains(h):
        ax.plot(
            [h[0]],
            [h[1]],
            linestyle="none",
            marker="o",
            markersize=5,
            markerfacecolor="black",
            markeredgecolor="white",
            zorder=5.0,
            gid="hit-point",
        )
        ax.annotate(
            "$h$",
            (float(h[0]), float(h[1])),
            xytext=(6.0, 6.0),
            textcoords="offset points",
            fontsize=9,
            zorder=5.0,
        )
