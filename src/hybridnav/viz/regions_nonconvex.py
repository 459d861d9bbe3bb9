"""Chapter-4 region maps: the partition of Fig. 4.8 and the flow/jump sets of Fig. 4.11.

Around one connected modified obstacle O^M_k, every grid point of V_ra (at least ra from
O^M_W) is classified by :class:`~hybridnav.control.nonconvex2d.HybridNonconvex2D`
itself — ``region`` for the landing region R_l (4.13), the always-exit region R_a (4.16)
and the directional exit regions R_1, R_−1 (4.17)–(4.18) inside the band
N_γ(D_ra(O^M)), ``in_flow_set``/``in_jump_set`` for F_0, J_0 (4.19)–(4.20) and F_m,
J_m (4.21)–(4.24) — with one perception observation per point, so the picture shows
what the code decides.  The sets of m = ±1 depend on the hit point h through
ER^h_m = {x ∈ R_m ∪ R_a : ‖x‖ ≤ ‖h‖ − ε} (4.22): the panels mark h and the circle
‖x‖ = ‖h‖ − ε.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray

from . import _draw, style
from .nonconvex import PointLike, hit_points, modified_legend_handles, plot_modified_world
from .regions import CellGrid, _panel_legend, draw_target

if TYPE_CHECKING:
    from hybridnav.control.nonconvex2d import Nonconvex2DParams
    from hybridnav.geometry.reshaping import ReshapedWorld

MODES: tuple[int, ...] = (0, 1, -1)
"""Mode panels in the order of Fig. 4.11: move-to-target, clockwise, counter-clockwise."""

REGION_CODES: dict[str, int] = {
    "blocked": -1,
    "outside": 0,
    "landing": 1,
    "always_exit": 2,
    "exit_1": 3,
    "exit_-1": 4,
}
"""Integer code of each label of ``HybridNonconvex2D.region`` (and of "not in V_ra")."""

REGION_COLORS: dict[str, str] = {
    "blocked": style.REGION_COLORS["blocked"],
    "outside": "#ffffff",
    "landing": "#fb9a99",
    "always_exit": "#a6cee3",
    "exit_1": "#fdd49e",
    "exit_-1": "#b2df8a",
}
"""Colour of each region of Fig. 4.8 (right)."""

REGION_LABELS: dict[str, str] = {
    "blocked": r"not in $\mathcal{V}_{r_a}$",
    "outside": r"outside $\mathcal{N}_\gamma(\mathcal{D}_{r_a}(\mathcal{O}^M))$",
    "landing": r"landing $\mathcal{R}_l$",
    "always_exit": r"always exit $\mathcal{R}_a$",
    "exit_1": r"clockwise exit $\mathcal{R}_1$",
    "exit_-1": r"counter-clockwise exit $\mathcal{R}_{-1}$",
}

DEFAULT_RESOLUTION = 240
"""Grid cells along the longer side of the window (at least)."""
MAX_RESOLUTION = 720
"""Grid cells along the longer side at most (:func:`auto_resolution`)."""


@dataclass
class NonconvexRegionGrid(CellGrid):
    """The classification of a grid of points around one modified obstacle.

    Arrays are indexed ``[row, col]`` (rows along ``ys``, columns along ``xs``);
    coordinates are in the USER frame (target-frame point + ``target``).
    """

    obstacle_index: int
    """Index k of the modified obstacle (``len(reshaped.obstacles)`` for O^M_0)."""
    obstacle_label: str
    hit_point: NDArray[np.float64]
    """h of the discrete states of the flow/jump panels (user frame)."""
    xs: NDArray[np.float64]
    ys: NDArray[np.float64]
    target: NDArray[np.float64]
    free: NDArray[np.bool_]
    """True where the point is in V_ra (classified)."""
    region: NDArray[np.int8]
    """:data:`REGION_CODES` of ``controller.region`` (−1 where not free)."""
    flow: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    jump: dict[int, NDArray[np.bool_]] = field(default_factory=dict)
    seconds: float = 0.0

    def region_at(self, point: PointLike) -> str:
        """The region label of the cell containing a user-frame point."""
        code = int(self.region[self.cell(point)])
        return next(k for k, v in REGION_CODES.items() if v == code)

    def region_rgba(self) -> NDArray[np.float64]:
        """The region image (ny, nx, 4)."""
        img = np.zeros((*self.region.shape, 4))
        for name, code in REGION_CODES.items():
            img[self.region == code] = to_rgba(REGION_COLORS[name])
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
    size = max(x1 - x0, y1 - y0)
    pad = margin * size
    x0, y0, x1, y1 = x0 - pad, y0 - pad, x1 + pad, y1 + pad
    gap = max(x0, -x1, y0, -y1, 0.0)
    if gap <= include_target_within * size:
        pad_t = 0.08 * size
        x0, y0 = min(x0, -pad_t), min(y0, -pad_t)
        x1, y1 = max(x1, pad_t), max(y1, pad_t)
    return (x0, y0, x1, y1)


def nonconvex_region_grid(
    reshaped: ReshapedWorld,
    params: Nonconvex2DParams,
    k: int,
    hit_point: PointLike,
    *,
    controller: Any = None,
    perception: Any = None,
    resolution: int = DEFAULT_RESOLUTION,
    target: PointLike = (0.0, 0.0),
    window: tuple[float, float, float, float] | None = None,
) -> NonconvexRegionGrid:
    """Classify a grid around modified obstacle k with the controller's own tests.

    ``hit_point`` (target frame) is the h of the states (m, h) of the flow/jump tests;
    ``window`` is in the target frame (default :func:`region_window`); ``controller``
    defaults to ``HybridNonconvex2D(params)`` and ``perception`` to the map of O^M_W.
    """
    from hybridnav.control.nonconvex2d import HybridNonconvex2D, NonconvexState
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    if resolution < 2:
        raise ValueError("resolution must be at least 2")
    n_mod = len(reshaped.obstacles)
    if not 0 <= k <= n_mod or (k == n_mod and reshaped.workspace is None):
        raise IndexError(f"modified obstacle {k} out of range for {n_mod} modified obstacles")
    ctrl = controller if controller is not None else HybridNonconvex2D(params)
    perc = perception if perception is not None else ReshapedMapPerception(reshaped)
    off = _draw.as_offset(target)
    h = (float(hit_point[0]), float(hit_point[1]))
    x0, y0, x1, y1 = window if window is not None else region_window(reshaped, params, k)
    w, ht = x1 - x0, y1 - y0
    cell = max(w, ht) / resolution
    nx = max(2, round(w / cell))
    ny = max(2, round(ht / cell))
    xs = x0 + (np.arange(nx) + 0.5) * (w / nx)
    ys = y0 + (np.arange(ny) + 0.5) * (ht / ny)
    gx, gy = np.meshgrid(xs, ys)
    ra = float(params.ra)

    free = np.ones(gx.shape, dtype=bool)
    if reshaped.workspace is not None:
        free &= shapely.contains_xy(reshaped.workspace.inner(ra), gx, gy)
    region = np.full(gx.shape, REGION_CODES["blocked"], dtype=np.int8)
    flow = {m: np.zeros(gx.shape, dtype=bool) for m in MODES}
    jump = {m: np.zeros(gx.shape, dtype=bool) for m in MODES}
    states = {m: NonconvexState(m, h) for m in MODES}

    start = time.perf_counter()
    rows, cols = np.nonzero(free)
    for r_, c_ in zip(rows.tolist(), cols.tolist(), strict=True):
        x = np.array([xs[c_], ys[r_]], dtype=np.float64)
        obs = perc.observe(x)
        if obs.d < ra:
            free[r_, c_] = False
            continue
        region[r_, c_] = REGION_CODES[ctrl.region(x, obs)]
        for m in MODES:
            q = states[m]
            flow[m][r_, c_] = bool(ctrl.in_flow_set(x, q, obs))
            jump[m][r_, c_] = bool(ctrl.in_jump_set(x, q, obs))
    seconds = time.perf_counter() - start
    return NonconvexRegionGrid(
        obstacle_index=k,
        obstacle_label=obstacle_label(reshaped, k),
        hit_point=np.asarray(h, dtype=np.float64) + off,
        xs=xs + off[0],
        ys=ys + off[1],
        target=off,
        free=free,
        region=region,
        flow=flow,
        jump=jump,
        seconds=seconds,
    )


def region_figure(
    reshaped: ReshapedWorld, params: Any, k: int, target: PointLike = (0.0, 0.0)
) -> tuple[Figure, list[Axes]]:
    """A figure of four panels shaped to the window around modified obstacle k: one row
    for a tall window, 2 × 2 otherwise (legends below)."""
    from .figures import new_figure

    x0, y0, x1, y1 = region_window(reshaped, params, k)
    aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.4), 2.5)
    if aspect > 1.3:
        pw = min(3.4, 5.5 / aspect)
        fig = new_figure(4 * (pw + 0.7) + 0.2, pw * aspect + 0.9 + 1.5)
        axs = fig.subplots(1, 4)
    else:
        pw = 4.8 if aspect < 0.8 else 4.4
        fig = new_figure(2 * (pw + 0.7) + 0.2, 2 * (pw * aspect + 0.9) + 1.5)
        axs = fig.subplots(2, 2)
    return fig, list(axs.flat)


def plot_nonconvex_region_map(
    axs: Sequence[Axes],
    world: Any,
    reshaped: ReshapedWorld,
    params: Nonconvex2DParams,
    k: int,
    hit_point: PointLike,
    *,
    controller: Any = None,
    perception: Any = None,
    resolution: int = DEFAULT_RESOLUTION,
    target: PointLike = (0.0, 0.0),
    grid: NonconvexRegionGrid | None = None,
    legend: str | None = "right",
) -> NonconvexRegionGrid:
    """Draw the regions of Fig. 4.8 and the flow/jump sets of Fig. 4.11 around O^M_k.

    ``axs`` holds 1 axes (regions only) or 4 (regions, then m = 0, 1, −1).  ``legend``:
    ``"right"``, ``"figure"`` (two figure legends below; constrained layout) or None.
    Returns the grid drawn (pass ``grid`` to redraw without recomputing).
    """
    if len(axs) not in (1, 4):
        raise ValueError(f"plot_nonconvex_region_map needs 1 or 4 axes, got {len(axs)}")
    if legend not in (None, "right", "figure"):
        raise ValueError(f"legend must be 'right', 'figure' or None, got {legend!r}")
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
    region_layers = ("ra", "ra+gamma")
    set_layers = ("ra", "ra+gamma")

    ax = axs[0]
    ax.imshow(
        g.region_rgba(),
        origin="lower",
        extent=g.extent,
        interpolation="nearest",
        zorder=0.0,
        gid="region-image",
    )
    _decorate(ax, world, reshaped, params, g, off, region_layers, hit=False)
    ax.set_title(f"Regions around {g.obstacle_label} (cf. Fig. 4.8)", fontsize=10)
    target_in = _inside(g, off)
    if legend is not None:
        present = (
            "blocked",
            *[n for n, c in REGION_CODES.items() if c >= 0 and np.any(g.region == c)],
        )
        handles: list[Any] = [
            *[
                Patch(
                    facecolor=REGION_COLORS[n],
                    edgecolor="0.4",
                    linewidth=0.5,
                    label=REGION_LABELS[n],
                )
                for n in dict.fromkeys(present)
            ],
            *_world_handles(region_layers),
            *([style.target_legend_handle()] if target_in else []),
        ]
        _panel_legend(ax, handles, legend, "left")

    if len(axs) == 4:
        titles = {
            0: r"$m = 0$ (move-to-target): $\mathcal{F}_0$, $\mathcal{J}_0$",
            1: r"$m = 1$ (clockwise): $\mathcal{F}_{1}$, $\mathcal{J}_{1}$",
            -1: r"$m = -1$ (counter-clockwise): $\mathcal{F}_{-1}$, $\mathcal{J}_{-1}$",
        }
        for axm, m in zip(axs[1:], MODES, strict=True):
            axm.imshow(
                g.set_rgba(m),
                origin="lower",
                extent=g.extent,
                interpolation="nearest",
                zorder=0.0,
                gid=f"sets-image-{m}",
            )
            _decorate(axm, world, reshaped, params, g, off, set_layers, hit=m != 0)
            axm.set_title(titles[m], fontsize=10)
        if legend is not None:
            handles = [
                *set_legend_handles(),
                *_world_handles(set_layers)[1:],
                *_hit_handles(),
                *([style.target_legend_handle()] if target_in else []),
            ]
            _panel_legend(axs[1], handles, legend, "right")
    return g


def set_legend_handles() -> list[Patch]:
    """Legend patches of a flow/jump panel (Fig. 4.11)."""
    labels = {
        "flow": r"flow set $\mathcal{F}_m$ only",
        "jump": r"jump set $\mathcal{J}_m$ only",
        "both": r"$\mathcal{F}_m\cap\mathcal{J}_m$",
        "neither": "neither",
        "blocked": REGION_LABELS["blocked"],
    }
    return [
        Patch(facecolor=style.SET_COLORS[k], edgecolor="0.4", linewidth=0.5, label=labels[k])
        for k in ("flow", "jump", "both", "neither", "blocked")
    ]


def auto_resolution(
    window: tuple[float, float, float, float], gamma: float, cells_per_band: float = 6.0
) -> int:
    """Cells along the window's longer side so the band N_γ spans ``cells_per_band``
    cells: at least :data:`DEFAULT_RESOLUTION`, at most :data:`MAX_RESOLUTION`."""
    x0, y0, x1, y1 = window
    size = max(x1 - x0, y1 - y0)
    want = int(np.ceil(cells_per_band * size / max(float(gamma), 1e-12)))
    return int(min(max(want, DEFAULT_RESOLUTION), MAX_RESOLUTION))


def _inside(g: NonconvexRegionGrid, p: NDArray[np.float64]) -> bool:
    left, right, bottom, top = g.extent
    return bool(left <= p[0] <= right and bottom <= p[1] <= top)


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
    g: NonconvexRegionGrid,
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
        if not geom.intersects(view):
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
    ws = world.workspace
    if ws is not None:
        _draw.outline_geometry(
            ax, ws.to_shapely(), off, colors=style.WORKSPACE_EDGE, linewidths=1.5, zorder=1.6
        )
    if hit:
        h = g.hit_point
        rad = float(np.linalg.norm(h - off)) - float(params.epsilon)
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
        if _inside(g, h):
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
    draw_target(ax, g.extent, off)
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
