"""One region-map grid for every controller, classified through the controller protocol.

A region map (Figs. 3.2–3.3, 4.8 and 4.11) shows what a controller decides around one
obstacle: which of its ``regions`` each point lies in, and for every mode m of its
``modes`` whether (x, q) is in the flow set F and the jump set J, with q its own
discrete state in mode m (``mode_state(m, k=…, hit_point=…)``).  Every free grid point
gets one perception observation, reused for all of these questions, so the picture shows
what the code decides, not a re-derivation of it.  Nothing here knows a chapter: the
chapter front-ends (:mod:`.regions`, :mod:`.regions_nonconvex`) choose the window, the
free set, the discrete-state memory and the labels, and draw with the helpers below.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, Observer, PointLike
from hybridnav.perception.base import Observation

from . import _draw, style

BLOCKED = "blocked"
"""The label of a point that is not classified (inside D_ra, or outside the free set)."""

Window = tuple[float, float, float, float]
"""A target-frame window (xmin, ymin, xmax, ymax)."""

PointTest = Callable[[NDArray[np.float64], Observation], bool]
"""A chapter's extra set of x, decided from the observation (chapter 3's ER_f (3.18))."""


def region_codes(regions: Sequence[str]) -> dict[str, int]:
    """The integer code of each region name in a grid: its index in ``regions``, and
    −1 for :data:`BLOCKED`."""
    return {BLOCKED: -1, **{name: i for i, name in enumerate(regions)}}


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

    def cell(self, point: PointLike) -> tuple[int, int]:
        """The (row, col) of the cell containing a user-frame point."""
        col = int(np.argmin(np.abs(self.xs - float(point[0]))))
        row = int(np.argmin(np.abs(self.ys - float(point[1]))))
        return row, col

    def contains(self, point: PointLike) -> bool:
        """Whether a user-frame point lies within the grid's extent."""
        left, right, bottom, top = self.extent
        return bool(left <= point[0] <= right and bottom <= point[1] <= top)


@dataclass
class RegionGrid(CellGrid):
    """The classification of a grid of points around one obstacle.

    Arrays are indexed ``[row, col]`` with rows along y (``ys``) and columns along x
    (``xs``); coordinates are in the USER frame (target-frame point + ``target``).
    """

    obstacle_index: int
    """The obstacle the map is around (chapter 4: the modified obstacle k)."""
    xs: NDArray[np.float64]
    ys: NDArray[np.float64]
    target: NDArray[np.float64]
    free: NDArray[np.bool_]
    """True where the point was classified (in W_ra, or V_ra for chapter 4)."""
    region: NDArray[np.int8]
    """:func:`region_codes` of ``controller.region`` (−1 where not free)."""
    regions: tuple[str, ...] = ()
    """The controller's region names, in the order of their codes."""
    flow: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    """F_m membership per mode m (False where not free)."""
    jump: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    """J_m membership per mode m (False where not free)."""
    extras: dict[str, NDArray[np.bool_]] = field(default_factory=dict)
    """A chapter's extra sets by name (False where not free)."""
    hit_point: NDArray[np.float64] | None = None
    """h of the discrete states of the flow/jump tests (user frame), if the chapter keeps
    one."""
    obstacle_label: str = ""
    """The obstacle's name in the panel titles (TeX)."""
    seconds: float = 0.0
    """Wall time spent classifying."""

    @property
    def codes(self) -> dict[str, int]:
        """The code of each label of :attr:`region`."""
        return region_codes(self.regions)

    @property
    def extended_front(self) -> NDArray[np.bool_]:
        """Chapter 3's ER_f (3.18) where it was classified, else all False."""
        return self.extras.get("extended_front", np.zeros_like(self.free))

    def region_at(self, point: PointLike) -> str:
        """The region label of the cell containing a user-frame point."""
        code = int(self.region[self.cell(point)])
        return next(k for k, v in self.codes.items() if v == code)

    def present(self) -> tuple[str, ...]:
        """:data:`BLOCKED` and the regions the grid holds, in the controller's order."""
        return (BLOCKED, *[n for n, c in self.codes.items() if c >= 0 and np.any(self.region == c)])

    def region_rgba(self, colors: Mapping[str, str] = style.REGION_COLORS) -> NDArray[np.float64]:
        """The region image (ny, nx, 4) in ``colors``."""
        img = np.zeros((*self.region.shape, 4))
        for name, code in self.codes.items():
            img[self.region == code] = to_rgba(colors[name])
        return img

    def set_rgba(self, m: int) -> NDArray[np.float64]:
        """The flow/jump image (ny, nx, 4) of mode m in :data:`style.SET_COLORS`."""
        f = self.flow[m]
        j = self.jump[m]
        img = np.zeros((*self.free.shape, 4))
        img[:] = to_rgba(style.SET_COLORS[BLOCKED])
        for key, mask in (
            ("neither", ~f & ~j),
            ("flow", f & ~j),
            ("jump", ~f & j),
            ("both", f & j),
        ):
            img[self.free & mask] = to_rgba(style.SET_COLORS[key])
        return img


def pad_window(bounds: Window, margin: float = 0.12, include_target_within: float = 1.0) -> Window:
    """A window around target-frame ``bounds`` (xmin, ymin, xmax, ymax): ``margin`` of
    their size on each side, grown to include the target (the origin) when it lies
    within ``include_target_within`` window-sizes, so a region's cone is seen down to its
    apex."""
    x0, y0, x1, y1 = bounds
    size = max(x1 - x0, y1 - y0)
    pad = margin * size
    x0, y0, x1, y1 = x0 - pad, y0 - pad, x1 + pad, y1 + pad
    gap = max(x0, -x1, y0, -y1, 0.0)
    if gap <= include_target_within * size:
        pad_t = 0.08 * size
        x0, y0 = min(x0, -pad_t), min(y0, -pad_t)
        x1, y1 = max(x1, pad_t), max(y1, pad_t)
    return (x0, y0, x1, y1)


def cell_centres(
    window: Window, resolution: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The cell centres (xs, ys) of a window, ``resolution`` cells along its longer side."""
    if resolution < 2:
        raise ValueError("resolution must be at least 2")
    x0, y0, x1, y1 = window
    w, h = x1 - x0, y1 - y0
    cell = max(w, h) / resolution
    nx = max(2, round(w / cell))
    ny = max(2, round(h / cell))
    xs = x0 + (np.arange(nx) + 0.5) * (w / nx)
    ys = y0 + (np.arange(ny) + 0.5) * (h / ny)
    return xs, ys


def classify(
    controller: HybridController[Any, Observation],
    perception: Observer[Observation],
    window: Window,
    resolution: int,
    ra: float,
    *,
    within: Any = None,
    k: int = -1,
    hit_point: PointLike | None = None,
    extras: Mapping[str, PointTest] | None = None,
    target: PointLike = (0.0, 0.0),
    obstacle_label: str = "",
) -> RegionGrid:
    """Classify a grid over ``window`` (target frame) with the controller's own tests.

    A cell centre x is classified when it lies in ``within`` (a shapely geometry, e.g.
    the workspace's inner set; None: everywhere) and its observation has d ≥ ``ra``.
    Then ``controller.region(x, obs)`` gives its region, and for every m of
    ``controller.modes`` the state ``controller.mode_state(m, k=k, hit_point=hit_point)``
    its membership of F_m and J_m; each test of ``extras`` adds a named mask.
    """
    off = _draw.as_offset(target)
    xs, ys = cell_centres(window, resolution)
    gx, gy = np.meshgrid(xs, ys)
    free = np.ones(gx.shape, dtype=bool)
    if within is not None:
        free &= shapely.contains_xy(within, gx, gy)
    regions = tuple(controller.regions)
    codes = region_codes(regions)
    modes = tuple(controller.modes)
    tests = dict(extras or {})
    region = np.full(gx.shape, codes[BLOCKED], dtype=np.int8)
    flow = {m: np.zeros(gx.shape, dtype=bool) for m in modes}
    jump = {m: np.zeros(gx.shape, dtype=bool) for m in modes}
    extra = {name: np.zeros(gx.shape, dtype=bool) for name in tests}
    states = {m: controller.mode_state(m, k=k, hit_point=hit_point) for m in modes}

    start = time.perf_counter()
    rows, cols = np.nonzero(free)
    for r_, c_ in zip(rows.tolist(), cols.tolist(), strict=True):
        x = np.array([xs[c_], ys[r_]], dtype=np.float64)
        obs = perception.observe(x)
        if obs.d < ra:
            free[r_, c_] = False
            continue
        region[r_, c_] = codes[controller.region(x, obs)]
        for name, test in tests.items():
            extra[name][r_, c_] = bool(test(x, obs))
        for m in modes:
            q = states[m]
            flow[m][r_, c_] = bool(controller.in_flow_set(x, q, obs))
            jump[m][r_, c_] = bool(controller.in_jump_set(x, q, obs))
    seconds = time.perf_counter() - start

    h = None if hit_point is None else np.asarray(hit_point, dtype=np.float64)[:2] + off
    return RegionGrid(
        obstacle_index=k,
        xs=xs + off[0],
        ys=ys + off[1],
        target=off,
        free=free,
        region=region,
        regions=regions,
        flow=flow,
        jump=jump,
        extras=extra,
        hit_point=h,
        obstacle_label=obstacle_label,
        seconds=seconds,
    )


# -- drawing a grid ---------------------------------------------------------------------------

SET_TITLES: dict[int, str] = {
    0: r"$m = 0$ (move-to-target): $\mathcal{F}_0$, $\mathcal{J}_0$",
    1: r"$m = 1$ (clockwise): $\mathcal{F}_{1}$, $\mathcal{J}_{1}$",
    -1: r"$m = -1$ (counter-clockwise): $\mathcal{F}_{-1}$, $\mathcal{J}_{-1}$",
}
"""The title of the flow/jump panel of each mode (Figs. 3.3 and 4.11)."""


def check_panels(axs: Sequence[Axes], legend: str | None, who: str) -> None:
    """A region map draws on 1 axes (regions) or 4 (regions, then three modes)."""
    if len(axs) not in (1, 4):
        raise ValueError(f"{who} needs 1 or 4 axes, got {len(axs)}")
    if legend not in (None, "right", "figure"):
        raise ValueError(f"legend must be 'right', 'figure' or None, got {legend!r}")


def draw_regions(ax: Axes, g: RegionGrid, colors: Mapping[str, str] = style.REGION_COLORS) -> None:
    """The region image of a grid (gid ``region-image``)."""
    _image(ax, g, g.region_rgba(colors), "region-image")


def draw_sets(ax: Axes, g: RegionGrid, m: int) -> None:
    """The flow/jump image of mode m (gid ``sets-image-{m}``), titled."""
    _image(ax, g, g.set_rgba(m), f"sets-image-{m}")
    ax.set_title(SET_TITLES.get(m, f"$m = {m}$"), fontsize=10)


def _image(ax: Axes, g: RegionGrid, rgba: NDArray[np.float64], gid: str) -> None:
    """An RGBA image over the grid's cells, under everything else."""
    ax.imshow(rgba, origin="lower", extent=g.extent, interpolation="nearest", zorder=0.0, gid=gid)


def panel_legend(ax: Axes, handles: list[Any], where: str, side: str) -> None:
    """A legend right of ``ax`` (``where="right"``) or below all panels of its figure
    (``"figure"``; ``side`` ``"left"`` or ``"right"``, for the two legends of a map)."""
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


def region_legend(
    ax: Axes,
    g: RegionGrid,
    legend: str | None,
    labels: Mapping[str, str],
    extra: Sequence[Any] = (),
) -> None:
    """The region panel's legend: the regions present (named by ``labels``), ``extra``
    entries and the target when it is in the window (None: no legend)."""
    if legend is None:
        return
    handles: list[Any] = [
        *style.region_legend_handles(g.present(), labels),
        *extra,
        *([style.target_legend_handle()] if g.contains(g.target) else []),
    ]
    panel_legend(ax, handles, legend, "left")


def sets_legend(
    ax: Axes, g: RegionGrid, legend: str | None, blocked: str, extra: Sequence[Any] = ()
) -> None:
    """The flow/jump panels' legend: the four set colours, the unclassified part named
    ``blocked``, ``extra`` entries and the target when it is in the window."""
    if legend is None:
        return
    handles: list[Any] = [
        *style.set_legend_handles(blocked=blocked),
        *extra,
        *([style.target_legend_handle()] if g.contains(g.target) else []),
    ]
    panel_legend(ax, handles, legend, "right")


def finish_panel(ax: Axes, world: Any, g: RegionGrid, off: NDArray[np.float64]) -> None:
    """The workspace edge, the target (or an arrow to it), the grid's limits and labels."""
    ws = world.workspace
    if ws is not None:
        _draw.outline_workspace(ax, ws.to_shapely(), off)
    draw_target(ax, g.extent, off)
    left, right, bottom, top = g.extent
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_target(
    ax: Axes,
    extent: tuple[float, float, float, float],
    target: PointLike,
) -> None:
    """The target as a red dot when it lies in ``extent`` (left, right, bottom, top),
    else an arrow along the window's border pointing towards it, labelled."""
    left, right, bottom, top = extent
    t = np.asarray(target, dtype=np.float64)
    if left <= t[0] <= right and bottom <= t[1] <= top:
        _draw.plot_target(ax, t)
        return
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
