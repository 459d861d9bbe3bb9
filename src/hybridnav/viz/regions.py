"""Region maps around one obstacle: the partition of Fig. 3.2 and the sets of Fig. 3.3.

Every grid point is classified by the controller itself (``region``, ``in_flow_set``,
``in_jump_set``), fed with one perception ``Observation`` per point, so the picture shows
what the code decides, not a re-derivation of it.  Points outside W_ra (inside D_ra of
an obstacle, or outside the workspace's inner set) are not classified.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from . import _draw, style
from ._protocols import ControllerLike, ParamsLike, PerceptionLike, WorldLike

MODES: tuple[int, ...] = (0, -1, 1)
"""Mode panels in the order of Fig. 3.3: move-to-target, counter-clockwise, clockwise."""

REGION_CODES: dict[str, int] = {
    "blocked": -1,
    "outside": 0,
    "back": 1,
    "front": 2,
    "side_1": 3,
    "side_-1": 4,
}
"""Integer code of each region label in :attr:`RegionGrid.region`."""

DEFAULT_RESOLUTION = 260
"""Grid cells along the longer side of the window."""

StateFactory = Callable[[int, int], Any]


class CellGrid:
    """The cells of a classification grid: centres ``xs`` (columns) and ``ys`` (rows)."""

    xs: NDArray[np.float64]
    ys: NDArray[np.float64]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(left, right, bottom, top) of the cells, for ``imshow``."""
        dx = float(self.xs[1] - self.xs[0]) if self.xs.size > 1 else 1.0
        dy = float(self.ys[1] - self.ys[0]) if self.ys.size > 1 else 1.0
        return (
            float(self.xs[0] - dx / 2),
            float(self.xs[-1] + dx / 2),
            float(self.ys[0] - dy / 2),
            float(self.ys[-1] + dy / 2),
        )

    def cell(self, point: Sequence[float] | NDArray[np.float64]) -> tuple[int, int]:
        """The (row, col) of the cell containing a user-frame point."""
        col = int(np.argmin(np.abs(self.xs - float(point[0]))))
        row = int(np.argmin(np.abs(self.ys - float(point[1]))))
        return row, col


@dataclass
class RegionGrid(CellGrid):
    """The classification of a grid of points around one obstacle.

    Arrays are indexed ``[row, col]`` with rows along y (``ys``) and columns along x
    (``xs``); coordinates are in the USER frame (target-frame point + ``target``).
    """

    obstacle_index: int
    xs: NDArray[np.float64]
    ys: NDArray[np.float64]
    target: NDArray[np.float64]
    free: NDArray[np.bool_]
    """True where the point is in W_ra (classified)."""
    region: NDArray[np.int8]
    """REGION_CODES of ``controller.region`` (−1 where not free)."""
    extended_front: NDArray[np.bool_]
    flow: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    """F_m membership per mode m (False where not free)."""
    jump: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    """J_m membership per mode m (False where not free)."""
    seconds: float = 0.0
    """Wall time spent classifying."""

    def region_at(self, point: Sequence[float]) -> str:
        """The region label of the cell containing a user-frame point."""
        code = int(self.region[self.cell(point)])
        return next(k for k, v in REGION_CODES.items() if v == code)

    def region_rgba(self) -> NDArray[np.float64]:
        """The region image (ny, nx, 4) in :data:`style.REGION_COLORS`."""
        img = np.zeros((*self.region.shape, 4))
        for name, code in REGION_CODES.items():
            img[self.region == code] = to_rgba(style.REGION_COLORS[name])
        return img

    def set_rgba(self, m: int) -> NDArray[np.float64]:
        """The flow/jump image (ny, nx, 4) of mode m in :data:`style.SET_COLORS`."""
        f = self.flow[m]
        j = self.jump[m]
        img = np.zeros((*self.free.shape, 4))
        img[:] = to_rgba(style.SET_COLORS["blocked"])
        for key, mask in (
            ("neither", ~f & ~j),
            ("flow", f & ~j),
            ("jump", ~f & j),
            ("both", f & j),
        ):
            img[self.free & mask] = to_rgba(style.SET_COLORS[key])
        return img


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
    x0, y0, x1, y1 = _draw.dilation(obstacle, float(params.ra) + float(params.gamma)).bounds
    size = max(x1 - x0, y1 - y0)
    pad = margin * size
    x0, y0, x1, y1 = x0 - pad, y0 - pad, x1 + pad, y1 + pad
    gap = max(x0 - 0.0, 0.0 - x1, y0 - 0.0, 0.0 - y1, 0.0)
    if gap <= include_target_within * size:
        pad_t = 0.08 * size
        x0, y0 = min(x0, -pad_t), min(y0, -pad_t)
        x1, y1 = max(x1, pad_t), max(y1, pad_t)
    return (x0, y0, x1, y1)


def _default_state_factory(controller: Any) -> StateFactory:
    """States (m, k) of the controller's own type: ``replace(initial_state(), m=, k=)``.

    Falls back to ``ConvexState(m, k)`` for a controller without ``initial_state``.
    """
    initial = getattr(controller, "initial_state", None)
    if callable(initial):
        q0 = initial()
        if dataclasses.is_dataclass(q0) and not isinstance(q0, type):
            proto = q0

            def from_initial(m: int, k: int) -> Any:
                return dataclasses.replace(proto, m=m, k=k)

            return from_initial
    from hybridnav.control.convex2d import ConvexState

    def convex(m: int, k: int) -> Any:
        return ConvexState(m=m, k=k)

    return convex


def region_grid(
    world: WorldLike,
    params: ParamsLike,
    obstacle_index: int,
    controller: ControllerLike,
    perception: PerceptionLike,
    resolution: int = DEFAULT_RESOLUTION,
    target: Sequence[float] = (0.0, 0.0),
    *,
    window: tuple[float, float, float, float] | None = None,
    make_state: StateFactory | None = None,
) -> RegionGrid:
    """Classify a grid around obstacle ``obstacle_index`` with the controller's own tests.

    ``window`` is in the target frame (default :func:`region_window`); ``resolution`` is
    the number of cells along its longer side.  For each free grid point one observation
    is made and reused for ``region``, ``extended_front`` and the flow/jump tests of
    every mode, with discrete state ``make_state(m, obstacle_index)`` (default: the
    controller's ``initial_state()`` with m and k replaced).
    """
    if not 0 <= obstacle_index < len(world.obstacles):
        raise IndexError(
            f"obstacle_index {obstacle_index} out of range for {len(world.obstacles)} obstacles"
        )
    if resolution < 2:
        raise ValueError("resolution must be at least 2")
    make = make_state if make_state is not None else _default_state_factory(controller)
    off = _draw.as_offset(target)
    x0, y0, x1, y1 = window if window is not None else region_window(world, params, obstacle_index)
    w, h = x1 - x0, y1 - y0
    cell = max(w, h) / resolution
    nx = max(2, round(w / cell))
    ny = max(2, round(h / cell))
    xs = x0 + (np.arange(nx) + 0.5) * (w / nx)
    ys = y0 + (np.arange(ny) + 0.5) * (h / ny)
    gx, gy = np.meshgrid(xs, ys)
    ra = float(params.ra)

    # Vectorised pre-mask: inside the workspace's inner set W ⊖ ... (shapely, one call).
    free = np.ones(gx.shape, dtype=bool)
    ws = world.workspace
    if ws is not None:
        free &= (
            shapely.contains_xy(ws.inner(ra), gx, gy)
            if ra > 0
            else shapely.contains_xy(ws.to_shapely(), gx, gy)
        )

    region = np.full(gx.shape, REGION_CODES["blocked"], dtype=np.int8)
    ext = np.zeros(gx.shape, dtype=bool)
    flow = {m: np.zeros(gx.shape, dtype=bool) for m in MODES}
    jump = {m: np.zeros(gx.shape, dtype=bool) for m in MODES}
    states = {m: make(m, obstacle_index) for m in MODES}
    codes = REGION_CODES

    start = time.perf_counter()
    rows, cols = np.nonzero(free)
    for r_, c_ in zip(rows.tolist(), cols.tolist(), strict=True):
        x = np.array([xs[c_], ys[r_]], dtype=np.float64)
        obs = perception.observe(x)
        if obs.d < ra:
            free[r_, c_] = False
            continue
        region[r_, c_] = codes[controller.region(x, obs)]
        ext[r_, c_] = bool(controller.extended_front(x, obs))
        for m in MODES:
            q = states[m]
            flow[m][r_, c_] = bool(controller.in_flow_set(x, q, obs))
            jump[m][r_, c_] = bool(controller.in_jump_set(x, q, obs))
    seconds = time.perf_counter() - start

    return RegionGrid(
        obstacle_index=obstacle_index,
        xs=xs + off[0],
        ys=ys + off[1],
        target=off,
        free=free,
        region=region,
        extended_front=ext,
        flow=flow,
        jump=jump,
        seconds=seconds,
    )


def plot_region_map(
    axs: Sequence[Axes],
    world: WorldLike,
    params: ParamsLike,
    obstacle_index: int,
    controller: ControllerLike,
    perception: PerceptionLike,
    resolution: int = DEFAULT_RESOLUTION,
    target: Sequence[float] = (0.0, 0.0),
    *,
    grid: RegionGrid | None = None,
    make_state: StateFactory | None = None,
    legend: str | None = "right",
) -> RegionGrid:
    """Draw the region partition (Fig. 3.2) and the flow/jump sets per mode (Fig. 3.3).

    ``axs`` holds 1 axes (the region panel only) or 4 (region, then m = 0, −1, 1).
    ``legend``: ``"right"`` (right of the region panel and of the first mode panel),
    ``"figure"`` (two figure legends below all panels; needs constrained layout) or None.
    Returns the :class:`RegionGrid` drawn (pass ``grid`` to redraw one without
    recomputing it).
    """
    if len(axs) not in (1, 4):
        raise ValueError(f"plot_region_map needs 1 or 4 axes, got {len(axs)}")
    if legend not in (None, "right", "figure"):
        raise ValueError(f"legend must be 'right', 'figure' or None, got {legend!r}")
    g = grid
    if g is None:
        g = region_grid(
            world,
            params,
            obstacle_index,
            controller,
            perception,
            resolution,
            target,
            make_state=make_state,
        )
    off = _draw.as_offset(target)
    label = rf"$\mathcal{{O}}_{{{obstacle_index + 1}}}$"

    ax = axs[0]
    ax.imshow(
        g.region_rgba(),
        origin="lower",
        extent=g.extent,
        interpolation="nearest",
        zorder=0.0,
        gid="region-image",
    )
    ext_handles: list[Any] = []
    if np.any(g.extended_front) and not np.all(g.extended_front[g.free]):
        # masked where not free, so the contour does not trace ∂D_ra
        ext = np.ma.masked_array(g.extended_front.astype(float), mask=~g.free)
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
    ax.set_title(f"Regions around {label} (cf. Fig. 3.2)", fontsize=10)
    target_in = _inside(g, off)
    if legend is not None:
        present = (
            "blocked",
            *[k for k in style.REGION_ORDER if np.any(g.region == REGION_CODES[k])],
        )
        handles: list[Any] = [
            *style.region_legend_handles(tuple(present)),
            *ext_handles,
            *style.layer_legend_handles(("ra", "ra+gamma")),
            *([style.target_legend_handle()] if target_in else []),
        ]
        _panel_legend(ax, handles, legend, "left")

    if len(axs) == 4:
        titles = {
            0: r"$m = 0$ (move-to-target): $\mathcal{F}_0$, $\mathcal{J}_0$",
            -1: r"$m = -1$ (counter-clockwise): $\mathcal{F}_{-1}$, $\mathcal{J}_{-1}$",
            1: r"$m = 1$ (clockwise): $\mathcal{F}_{1}$, $\mathcal{J}_{1}$",
        }
        layers = ("ra", "ra+gamma_a", "ra+gamma_s", "ra+gamma")
        for axm, m in zip(axs[1:], MODES, strict=True):
            axm.imshow(
                g.set_rgba(m),
                origin="lower",
                extent=g.extent,
                interpolation="nearest",
                zorder=0.0,
                gid=f"sets-image-{m}",
            )
            _decorate(axm, world, params, g, off, layers)
            axm.set_title(titles[m], fontsize=10)
        if legend is not None:
            handles = [
                *style.set_legend_handles(),
                *style.layer_legend_handles(layers),
                *([style.target_legend_handle()] if target_in else []),
            ]
            _panel_legend(axs[1], handles, legend, "right")
    return g


def _inside(g: RegionGrid, p: NDArray[np.float64]) -> bool:
    left, right, bottom, top = g.extent
    return bool(left <= p[0] <= right and bottom <= p[1] <= top)


def _panel_legend(ax: Axes, handles: list[Any], where: str, side: str) -> None:
    if where == "right":
        ax.legend(
            handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False
        )
        return
    fig = ax.get_figure()
    if fig is None:
        raise ValueError("legend='figure' needs axes that belong to a figure")
    kwargs: dict[str, Any] = {"handles": handles, "ncol": 3, "fontsize": 8, "frameon": False}
    if side == "left":
        fig.legend(loc="outside lower left", **kwargs)
    else:
        fig.legend(loc="outside lower right", **kwargs)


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
        _draw.fill_geometry(
            ax,
            geom,
            off,
            facecolor=style.OBSTACLE_FACE,
            edgecolor=style.OBSTACLE_EDGE,
            linewidth=0.8,
            zorder=1.0,
        )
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
    ws = world.workspace
    if ws is not None:
        _draw.outline_geometry(
            ax, ws.to_shapely(), off, colors=style.WORKSPACE_EDGE, linewidths=1.5, zorder=1.6
        )
    draw_target(ax, g.extent, off)
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_target(
    ax: Axes,
    extent: tuple[float, float, float, float],
    target: Sequence[float] | NDArray[np.float64],
) -> None:
    """The target as a red dot when it lies in ``extent`` (left, right, bottom, top),
    else an arrow along the window's border pointing towards it, labelled."""
    left, right, bottom, top = extent
    t = np.asarray(target, dtype=np.float64)
    if left <= t[0] <= right and bottom <= t[1] <= top:
        ax.plot(
            [t[0]],
            [t[1]],
            linestyle="none",
            marker="o",
            markersize=7,
            markerfacecolor=style.TARGET_COLOR,
            markeredgecolor="black",
            markeredgewidth=0.6,
            zorder=5.0,
        )
    else:
        # an arrow along the window's border, in the target's direction from the centre
        centre = np.array([(left + right) / 2, (bottom + top) / 2])
        direction = t - centre
        direction /= np.linalg.norm(direction)
        half = np.array([(right - left) / 2, (top - bottom) / 2])
        reach = float(np.min(half / np.maximum(np.abs(direction), 1e-12)))
        length = 0.12 * float(np.min(2 * half))
        tip = centre + (0.985 * reach) * direction
        tail = tip - length * direction
        ax.annotate(
            "",
            xy=(float(tip[0]), float(tip[1])),
            xytext=(float(tail[0]), float(tail[1])),
            arrowprops={"arrowstyle": "-|>", "color": style.TARGET_COLOR, "linewidth": 1.5},
            zorder=5.0,
        )
        normal = np.array([-direction[1], direction[0]])
        if normal[1] < 0:
            normal = -normal
        label_at = tip - 0.5 * length * direction + 0.05 * float(np.min(half)) * normal
        ax.text(
            float(label_at[0]),
            float(label_at[1]),
            "to target",
            color=style.TARGET_COLOR,
            fontsize=8,
            ha="center",
            va="bottom",
            zorder=5.0,
            bbox={
                "boxstyle": "round,pad=0.15",
                "facecolor": "white",
                "edgecolor": "none",
                "alpha": 0.8,
            },
        )
