"""What the robot sees: one LiDAR scan, its segmentation and Algorithm 2's objects (Fig. 3.4).

LEFT panel: the obstacles, the robot disk B_r(x), the sensing disk B_Rs(x), the beams,
the detected points λ(x, θ) (3.34) coloured by obstacle segment, the visible boundary
ðO_k (3.40) of the nearest obstacle drawn thicker in green (as in Figs. 3.4 and 3.6),
the closest point Π = λ(x, θ*) (3.36)–(3.37) as a pink dot (Fig. 3.6), and the rectangle
□(x) (3.41) swept from x to the target with half-width ra, dashed.  RIGHT panel: the
polar curve rg(x, θ) (3.33) for θ ∈ [−π, π] in the same segment colours, with the beams
that detected nothing at Rs in light grey, and θ* marked.

Everything is drawn in the USER frame: the robot position, the world and the scan's
points are in the target frame and are shifted by ``target``.  The scan's bearings are
robot-frame; ``heading`` turns them into the world-frame θ of the thesis.
"""

from __future__ import annotations

import colorsys
import dataclasses
import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, PathPatch
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from . import _draw, style
from ._figure import new_figure, safe_name, save
from ._protocols import ParamsLike, WorldLike

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]
RGBA = tuple[float, float, float, float]

__all__ = [
    "BEAM_COLOR",
    "CLOSEST_COLOR",
    "NEAREST_COLOR",
    "NO_RETURN_COLOR",
    "SnapshotArtists",
    "plot_snapshot",
    "rectangle_corners",
    "segment_colors",
    "snapshot_figure",
    "snapshot_rows",
    "write_snapshots",
]

# --------------------------------------------------------------------------------------
# Colours
# --------------------------------------------------------------------------------------

NEAREST_COLOR = "#4cbb17"
"""ðO_k, the visible boundary of the nearest obstacle, and its points (green, Fig. 3.4;
a yellowish green, apart from the bluish green of mode m = −1)."""
CLOSEST_COLOR = "#ff1f8e"
"""Π(x, O_k) = λ(x, θ*), the closest detected point (the pink dot of Fig. 3.6)."""
BEAM_COLOR = "#b4b4b4"
"""A beam that returned."""
NO_RETURN_COLOR = "#d2d2d2"
"""A beam that detected nothing within Rs (drawn to Rs; at Rs on the range curve)."""
UNLABELLED_COLOR = "#404040"
"""A return that the segmentation put in no segment (label −1)."""
SENSING_COLOR = "#6a8fc7"
RECTANGLE_COLOR = "#303030"

_BASE_PALETTE: tuple[str, ...] = (
    "#1f5fd1",  # blue: the thesis draws the other obstacles' boundaries in blue
    "#ff7f0e",  # orange
    "#8e44c9",  # purple
    "#8c564b",  # brown
    "#0fb5c9",  # cyan
    "#b8a900",  # olive
    "#c0392b",  # dark red
    "#f2b134",  # amber
)
"""Segment colours: qualitative, without green (the nearest segment) or pink (Π)."""


def _is_reserved_hue(h: float) -> bool:
    """Hues kept for ðO_k (green, 80°–170°) and Π (pink/magenta, 300°–345°)."""
    deg = 360.0 * h
    return 80.0 <= deg <= 170.0 or 300.0 <= deg <= 345.0


def segment_colors(n: int) -> list[RGBA]:
    """n pairwise different RGBA colours, one per segment label 0..n−1.

    The first eight are a fixed qualitative palette; beyond it, hues step by the golden
    angle (never repeating) over the hues not reserved for ðO_k and Π, alternating two
    lightness levels.
    """
    out = [to_rgba(c) for c in _BASE_PALETTE[: max(n, 0)]]
    h = 0.07
    i = 0
    seen = set(out)
    while len(out) < n:
        h = (h + 0.6180339887498949) % 1.0
        if _is_reserved_hue(h):
            continue
        light = 0.42 if i % 2 == 0 else 0.58
        r, g, b = colorsys.hls_to_rgb(h, light, 0.85)
        c = (float(r), float(g), float(b), 1.0)
        i += 1
        if c in seen:
            continue
        seen.add(c)
        out.append(c)
    return out


def _label_colors(n_segments: int, nearest: int) -> list[RGBA]:
    """Colour of every segment label; the nearest one is green."""
    cols = segment_colors(n_segments)
    if 0 <= nearest < n_segments:
        cols[nearest] = to_rgba(NEAREST_COLOR)
    return cols


# --------------------------------------------------------------------------------------
# What the snapshot reads (stated structurally; tests hand it small objects)
# --------------------------------------------------------------------------------------


class ScanLike(Protocol):
    """A ``hybridnav.sensors.scan.LaserScan``."""

    @property
    def ranges(self) -> FloatArray: ...

    @property
    def range_max(self) -> float: ...

    @property
    def angles(self) -> FloatArray: ...

    @property
    def valid(self) -> NDArray[np.bool_]: ...

    def points(self, x: Any, heading: float = 0.0) -> FloatArray: ...

    def __len__(self) -> int: ...


class SegmentationLike(Protocol):
    """A ``hybridnav.perception.scan2d.ScanSegmentation``."""

    @property
    def points(self) -> FloatArray: ...

    @property
    def labels(self) -> NDArray[np.int64]: ...

    @property
    def n_segments(self) -> int: ...

    @property
    def theta_star(self) -> int: ...

    @property
    def nearest(self) -> int: ...

    def boundary(self, label: int) -> FloatArray: ...


class LidarLike(Protocol):
    """A ``hybridnav.sensors.lidar2d.Lidar2D``."""

    def scan(self, scene: Any, x: Any, heading: float = 0.0, rng: Any = None) -> Any: ...


class SegmenterLike(Protocol):
    """A ``hybridnav.perception.scan2d.ScanPerception``."""

    def segment(self, scan: Any, x: Any, heading: float = 0.0) -> Any: ...


# --------------------------------------------------------------------------------------
# Geometry of the picture
# --------------------------------------------------------------------------------------


def rectangle_corners(x: Sequence[float] | FloatArray, ra: float) -> FloatArray:
    """The vertices x_{−1}, x_1, 0_1, 0_{−1} of □(x) (3.41), in the target frame.

    x_z = x + z·ra·e and 0_z = z·ra·e with e = (cos θd, sin θd), θd = π/2 + atan2(x2, x1):
    the segment from x to the target swept by the half-width ra.  Returns a (4, 2) array
    in that order (a simple polygon).
    """
    p = np.asarray(x, dtype=np.float64).reshape(-1)[:2]
    th = math.pi / 2.0 + math.atan2(float(p[1]), float(p[0]))
    e = float(ra) * np.array([math.cos(th), math.sin(th)])
    return np.array([p - e, p + e, e, -e], dtype=np.float64)


def _wrap(theta: FloatArray) -> FloatArray:
    """Angles wrapped to [−π, π)."""
    return np.asarray((theta + np.pi) % (2.0 * np.pi) - np.pi, dtype=np.float64)


def _beam_ends(
    scan: ScanLike, x: FloatArray, heading: float
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """(end points (N, 2), has-return mask): each return, or the point at Rs."""
    valid = np.asarray(scan.valid, dtype=bool)
    rs = float(scan.range_max)
    r = np.where(valid, np.asarray(scan.ranges, dtype=np.float64), rs)
    th = np.asarray(scan.angles, dtype=np.float64) + heading
    ends = np.column_stack([x[0] + r * np.cos(th), x[1] + r * np.sin(th)])
    return ends, valid


@dataclass
class SnapshotArtists:
    """The artists :func:`plot_snapshot` added, by role (for callers and tests)."""

    obstacles: list[PathPatch] = field(default_factory=list)
    robot: Any = None
    """A Circle of radius r, or a Line2D dot when r = 0."""
    sensing: Circle | None = None
    beams: LineCollection | None = None
    """One segment per beam, in beam order: x → return, or x → the point at Rs."""
    points: dict[int, PathCollection] = field(default_factory=dict)
    """Detected points by segment label (−1: returns in no segment), LEFT panel."""
    boundary: Line2D | None = None
    """ðO_k of the nearest segment (None when there is no nearest segment)."""
    closest: Line2D | None = None
    """Π = λ(x, θ*)."""
    rectangle: PolygonPatch | None = None
    target: Line2D | None = None
    range_points: dict[int, PathCollection] = field(default_factory=dict)
    """rg(x, θ) by segment label on the RIGHT panel (−1: returns in no segment)."""
    no_return: PathCollection | None = None
    """Beams without a return, at Rs on the RIGHT panel."""
    theta_star: Line2D | None = None
    """The marker of (θ*, rg(x, θ*)) on the RIGHT panel."""
    colors: dict[int, RGBA] = field(default_factory=dict)
    """The colour given to each segment label."""
    handles: list[Any] = field(default_factory=list)
    """Legend proxies of everything drawn."""
    legend: Any = None


def plot_snapshot(
    axs: tuple[Axes, Axes] | Sequence[Axes],
    world: WorldLike,
    x: Sequence[float] | FloatArray,
    scan: ScanLike,
    segmentation: SegmentationLike,
    params: ParamsLike,
    target: Sequence[float] = (0.0, 0.0),
    heading: float = 0.0,
    *,
    view_radius: float | None = None,
    legend: str | None = "figure",
) -> SnapshotArtists:
    """Draw one scan and its segmentation at robot position x, like Fig. 3.4.

    Parameters
    ----------
    axs:
        (left, right): the plane around the robot and the range-versus-bearing curve.
    world:
        Obstacles and optional workspace, in the target frame.
    x:
        The robot position, target frame.
    scan:
        The ``LaserScan`` taken at x (Rs = ``scan.range_max``).
    segmentation:
        ``ScanPerception.segment(scan, x, heading)``: points (target frame), labels,
        θ* (beam index), the nearest segment and ``boundary(label)`` = ðO_k.
    params:
        Supplies r (the robot disk), ra (□(x) and the range curve's ra line) and γ.
    target:
        The target in the user frame.
    heading:
        The robot's heading: world-frame bearing of a beam = its scan angle + heading.
    view_radius:
        Half-width of the left view around x; default 1.3·Rs (at least r + 0.3·Rs more
        than Rs).
    legend:
        ``"figure"``: one legend under both panels (``fig.legend``, outside, lower
        centre); ``"below"``: under the left panel; None: none (the proxies are in
        ``handles`` either way).
    """
    if len(axs) != 2:
        raise ValueError(f"plot_snapshot needs two axes (left, right), got {len(axs)}")
    ax, axr = axs[0], axs[1]
    off = _draw.as_offset(target)
    p = np.asarray(x, dtype=np.float64).reshape(-1)[:2]
    pu = p + off
    r = max(float(params.r), 0.0)
    ra = float(params.ra)
    gamma = float(params.gamma)
    rs_max = float(scan.range_max)
    n = len(scan)
    out = SnapshotArtists()

    labels = np.asarray(segmentation.labels, dtype=np.int64).reshape(-1)
    pts = np.asarray(segmentation.points, dtype=np.float64).reshape(-1, 2)
    if labels.shape[0] != n or pts.shape[0] != n:
        raise ValueError(
            f"the segmentation has {labels.shape[0]} labels and {pts.shape[0]} points "
            f"for a scan of {n} beams"
        )
    n_seg = int(segmentation.n_segments)
    nearest = int(segmentation.nearest)
    ts = int(segmentation.theta_star)
    cols = _label_colors(n_seg, nearest)
    out.colors = {k: cols[k] for k in range(n_seg)}
    unl = to_rgba(UNLABELLED_COLOR)

    # ---------------------------------------------------------------- LEFT: the plane
    ws = world.workspace
    if ws is not None:
        wsg = ws.to_shapely()
        b = wsg.bounds
        frame = _draw.workspace_frame(wsg, b)
        _draw.fill_geometry(
            ax, frame, off, facecolor=style.WORKSPACE_OUTSIDE, edgecolor="none", zorder=0.5
        )
        _draw.outline_geometry(ax, wsg, off, colors=style.WORKSPACE_EDGE, linewidths=1.2, zorder=1)
    for i, obstacle in enumerate(world.obstacles):
        patch = _draw.fill_geometry(
            ax,
            obstacle.to_shapely(),
            off,
            facecolor=style.OBSTACLE_FACE,
            edgecolor=style.OBSTACLE_EDGE,
            linewidth=0.8,
            alpha=0.55,
            zorder=1.0,
        )
        if patch is not None:
            patch.set_gid(f"obstacle-{i}")
            out.obstacles.append(patch)

    ends, has_return = _beam_ends(scan, p, heading)
    ends = ends + off
    segs = np.stack([np.broadcast_to(pu, ends.shape), ends], axis=1)
    beam_cols = [to_rgba(BEAM_COLOR if h else NO_RETURN_COLOR) for h in has_return]
    out.beams = LineCollection(
        list(segs), colors=beam_cols, linewidths=0.35, zorder=1.5, gid="beams"
    )
    ax.add_collection(out.beams, autolim=False)

    out.sensing = Circle(
        (float(pu[0]), float(pu[1])),
        rs_max,
        fill=False,
        edgecolor=SENSING_COLOR,
        linewidth=1.0,
        linestyle="-",
        alpha=0.8,
        zorder=1.6,
        gid="sensing",
    )
    ax.add_patch(out.sensing)

    corners = rectangle_corners(p, ra) + off
    out.rectangle = PolygonPatch(
        corners,
        closed=True,
        fill=False,
        edgecolor=RECTANGLE_COLOR,
        linestyle="--",
        linewidth=1.1,
        zorder=2.2,
        gid="rectangle",
    )
    ax.add_patch(out.rectangle)

    hit = np.all(np.isfinite(pts), axis=1)
    for k in [*range(n_seg), -1]:
        sel = hit & (labels == k) if k >= 0 else hit & ((labels < 0) | (labels >= n_seg))
        if not np.any(sel):
            continue
        colour = cols[k] if k >= 0 else unl
        sc = ax.scatter(
            pts[sel, 0] + off[0],
            pts[sel, 1] + off[1],
            s=5.0,
            color=[colour],
            linewidths=0,
            zorder=3.0,
            gid=f"points-{k}",
        )
        out.points[k] = sc

    if 0 <= nearest < n_seg:
        bd = np.asarray(segmentation.boundary(nearest), dtype=np.float64).reshape(-1, 2) + off
        if bd.shape[0] >= 1:
            (out.boundary,) = ax.plot(
                bd[:, 0],
                bd[:, 1],
                color=NEAREST_COLOR,
                linewidth=3.0,
                solid_capstyle="round",
                solid_joinstyle="round",
                zorder=3.2,
                gid="boundary",
            )

    if r > 0.0:
        out.robot = Circle(
            (float(pu[0]), float(pu[1])),
            r,
            facecolor="#ffffffd0",
            edgecolor="black",
            linewidth=1.0,
            zorder=3.5,
            gid="robot",
        )
        ax.add_patch(out.robot)
    else:
        (out.robot,) = ax.plot(
            [pu[0]], [pu[1]], "o", color="black", markersize=4, zorder=3.5, gid="robot"
        )

    if 0 <= ts < n and np.all(np.isfinite(pts[ts])):
        pi = pts[ts] + off
        ax.plot(
            [pu[0], pi[0]],
            [pu[1], pi[1]],
            color=CLOSEST_COLOR,
            linewidth=0.9,
            linestyle=":",
            zorder=3.3,
            gid="closest-ray",
        )
        (out.closest,) = ax.plot(
            [pi[0]],
            [pi[1]],
            "o",
            markersize=7,
            markerfacecolor=CLOSEST_COLOR,
            markeredgecolor="black",
            markeredgewidth=0.6,
            zorder=4.0,
            gid="closest",
        )

    (out.target,) = ax.plot(
        [off[0]],
        [off[1]],
        "o",
        markersize=7,
        markerfacecolor=style.TARGET_COLOR,
        markeredgecolor="black",
        markeredgewidth=0.6,
        zorder=4.5,
        gid="target",
    )

    half = view_radius if view_radius is not None else max(1.3 * rs_max, rs_max + r + 0.3 * rs_max)
    ax.set_xlim(pu[0] - half, pu[0] + half)
    ax.set_ylim(pu[1] - half, pu[1] + half)
    ax.set_aspect("equal", adjustable="box")
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=5))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")

    # --------------------------------------------------------- RIGHT: rg(x, θ) vs θ
    bearing = _wrap(np.asarray(scan.angles, dtype=np.float64) + heading)
    ranges = np.asarray(scan.ranges, dtype=np.float64)
    rg = np.where(has_return, np.minimum(ranges, rs_max), rs_max)
    for k in [*range(n_seg), -1]:
        sel = (
            has_return & (labels == k)
            if k >= 0
            else has_return & ((labels < 0) | (labels >= n_seg))
        )
        if not np.any(sel):
            continue
        colour = cols[k] if k >= 0 else unl
        out.range_points[k] = axr.scatter(
            bearing[sel],
            rg[sel],
            s=4.0,
            color=[colour],
            linewidths=0,
            zorder=3.0,
            gid=f"range-{k}",
        )
    miss = ~has_return
    if np.any(miss):
        out.no_return = axr.scatter(
            bearing[miss],
            rg[miss],
            s=3.0,
            color=[to_rgba(NO_RETURN_COLOR)],
            linewidths=0,
            zorder=2.5,
            gid="no-return",
        )
    axr.axhline(rs_max, color=SENSING_COLOR, linewidth=0.9, linestyle="-", alpha=0.8, zorder=1)
    axr.axhline(ra + gamma, color=style.DILATION_COLOR, zorder=1, **style.LAYER_STYLES["ra+gamma"])
    axr.axhline(ra, color=style.DILATION_COLOR, zorder=1, **style.LAYER_STYLES["ra"])
    if 0 <= ts < n:
        axr.axvline(
            float(bearing[ts]), color=CLOSEST_COLOR, linewidth=0.9, linestyle=":", zorder=2.0
        )
        axr.annotate(
            r"$\theta^*$",
            (float(bearing[ts]), 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(3, -3),
            textcoords="offset points",
            ha="left",
            va="top",
            color=CLOSEST_COLOR,
            fontsize=10,
        )
        (out.theta_star,) = axr.plot(
            [bearing[ts]],
            [rg[ts]],
            "o",
            markersize=7,
            markerfacecolor=CLOSEST_COLOR,
            markeredgecolor="black",
            markeredgewidth=0.6,
            zorder=4.0,
            gid="theta-star",
        )
    axr.set_xlim(-math.pi, math.pi)
    top = max(rs_max, ra + gamma) * 1.08
    axr.set_ylim(0.0, top)
    axr.set_xticks(
        [-math.pi, -math.pi / 2, 0.0, math.pi / 2, math.pi],
        [r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$"],
    )
    axr.set_xlabel(r"bearing $\theta$ (rad)")
    axr.set_ylabel(r"range $r_g(\mathbf{x},\theta)$ (m)")
    axr.grid(True, linewidth=0.4, alpha=0.5)

    out.handles = _handles(out, r, ra, gamma, rs_max)
    if legend == "figure":
        fig = ax.get_figure()
        if fig is not None:
            out.legend = fig.legend(
                handles=out.handles,
                loc="outside lower center",
                ncol=min(5, len(out.handles)),
                fontsize=8,
                frameon=False,
            )
    elif legend is not None:
        out.legend = _draw.place_legend(ax, out.handles, legend, ncol=3)
    return out


def _handles(out: SnapshotArtists, r: float, ra: float, gamma: float, rs: float) -> list[Any]:
    h: list[Any] = []
    if out.obstacles:
        h.append(
            Patch(
                facecolor=style.OBSTACLE_FACE,
                edgecolor=style.OBSTACLE_EDGE,
                alpha=0.55,
                label="obstacle",
            )
        )
    if r > 0:
        h.append(Patch(facecolor="white", edgecolor="black", label=f"robot (r = {r:g} m)"))
    else:
        h.append(Line2D([], [], linestyle="none", marker="o", color="black", label="robot"))
    h.append(Line2D([], [], color=SENSING_COLOR, label=rf"sensing range $R_s$ = {rs:g} m"))
    h.append(Line2D([], [], color=BEAM_COLOR, linewidth=1.0, label="beams"))
    others = [k for k in out.points if k >= 0 and k in out.colors]
    near = [k for k in others if out.colors[k] == to_rgba(NEAREST_COLOR)]
    far = [k for k in others if k not in near]
    if far:
        h.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=4,
                color=out.colors[far[0]],
                label="detected points (by segment)",
            )
        )
    if out.boundary is not None:
        h.append(
            Line2D([], [], color=NEAREST_COLOR, linewidth=3.0, label=r"ðO$_k$ (nearest obstacle)")
        )
    if out.closest is not None:
        h.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markerfacecolor=CLOSEST_COLOR,
                markeredgecolor="black",
                label=r"$\Pi = \lambda(\mathbf{x},\theta^*)$",
            )
        )
    h.append(Line2D([], [], color=RECTANGLE_COLOR, linestyle="--", label="□(x), half-width $r_a$"))
    if out.no_return is not None:
        h.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=4,
                color=NO_RETURN_COLOR,
                label=r"no return ($r_g = R_s$)",
            )
        )
    h += [
        Line2D(
            [],
            [],
            color=style.DILATION_COLOR,
            label=rf"$r_a$ = {ra:g} m",
            **style.LAYER_STYLES["ra"],
        ),
        Line2D(
            [],
            [],
            color=style.DILATION_COLOR,
            label=rf"$r_a+\gamma$ = {ra + gamma:g} m",
            **style.LAYER_STYLES["ra+gamma"],
        ),
    ]
    h.append(style.target_legend_handle())
    return h


def snapshot_figure(
    world: WorldLike,
    x: Sequence[float] | FloatArray,
    scan: ScanLike,
    segmentation: SegmentationLike,
    params: ParamsLike,
    target: Sequence[float] = (0.0, 0.0),
    heading: float = 0.0,
    title: str | None = None,
) -> tuple[Any, SnapshotArtists]:
    """A two-panel figure (Agg canvas, no pyplot) with :func:`plot_snapshot` drawn on it."""
    fig = new_figure(11.0, 5.4)
    axs = fig.subplots(1, 2, width_ratios=(1.0, 1.25))
    art = plot_snapshot(
        (axs[0], axs[1]), world, x, scan, segmentation, params, target, heading, legend="figure"
    )
    axs[0].set_title("scan and its segmentation", fontsize=10)
    axs[1].set_title(r"range measurements $r_g(\mathbf{x},\theta)$", fontsize=10)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig, art


# --------------------------------------------------------------------------------------
# Snapshots along a run
# --------------------------------------------------------------------------------------


def snapshot_rows(arc: Any, times: Sequence[float] | None = None) -> list[tuple[int, str]]:
    """The arc rows to draw, each with a tag for the file name.

    Default: ``start`` (row 0), ``enter`` (the row just before the first jump into
    obstacle avoidance: the state at which the scan decided ðO_k ∩ □(x) ≠ ∅),
    ``avoid`` (the row halfway in time through that first avoidance phase, which ends at
    the next jump back to move-to-target or at the end of the arc) and ``end`` (the last
    row).  Without avoidance: start, the middle in time, end.  With ``times``: for each
    t the last row with arc.t ≤ t (after a jump at t; clipped to the arc), tagged
    ``t{t:.2f}s``.  Repeated rows are dropped.
    """
    a = _draw.arc_of(arc)
    n = len(a)
    if n == 0:
        return []
    t = np.asarray(a.t, dtype=np.float64)
    rows: list[tuple[int, str]] = []
    if times is not None:
        for tt in times:
            i = int(np.searchsorted(t, float(tt), side="right")) - 1
            rows.append((min(max(i, 0), n - 1), f"t{float(tt):.2f}s"))
    else:
        enter, leave = _draw.jump_rows(a)
        rows.append((0, "start"))
        if enter:
            i0 = enter[0]
            after = [i for i in leave if i > i0]
            i1 = after[0] if after else n - 1
            tmid = 0.5 * (t[i0] + t[i1])
            lo = min(i0 + 1, n - 1)
            im = lo + int(np.searchsorted(t[lo : i1 + 1], tmid, side="left"))
            rows.append((i0, "enter"))
            rows.append((min(im, i1), "avoid"))
        else:
            tmid = 0.5 * (t[0] + t[-1])
            rows.append((min(int(np.searchsorted(t, tmid)), n - 1), "middle"))
        rows.append((n - 1, "end"))
    seen: set[int] = set()
    unique: list[tuple[int, str]] = []
    for i, tag in rows:
        if i not in seen:
            seen.add(i)
            unique.append((i, tag))
    return unique


def noiseless(lidar: Any) -> Any:
    """The lidar without range noise: itself when ``noise_std`` is 0 or absent, else a
    ``dataclasses.replace`` copy with ``noise_std=0``; a lidar that is no dataclass is
    returned as it is (its noise then comes from the fixed-seed generator)."""
    std = getattr(lidar, "noise_std", 0.0)
    if not std:
        return lidar
    if dataclasses.is_dataclass(lidar) and not isinstance(lidar, type):
        return dataclasses.replace(lidar, noise_std=0.0)
    log.warning("lidar %r is not a dataclass: scanning with its noise (fixed seed)", lidar)
    return lidar


def write_snapshots(
    scenario: Any,
    run: Any,
    lidar: LidarLike,
    perception: SegmenterLike,
    out_dir: Path,
    times: Sequence[float] | None = None,
    *,
    noise: bool = False,
    seed: int = 0,
    prefix: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[Path]:
    """Write Fig. 3.4-like snapshots at a few states of one run, as PNG files.

    At each row of :func:`snapshot_rows` (``times`` or the default start / first jump
    into avoidance / middle of that avoidance / end) the TRUE world
    ``scenario.world.scene`` is scanned again by ``lidar`` at the run's position — the
    scan the controller saw is not stored in the arc — and segmented by
    ``perception.segment(scan, x)``.  By default the re-scan is noiseless
    (:func:`noiseless`), so the picture shows the geometry; ``noise=True`` keeps the
    lidar's noise, drawn from ``numpy.random.default_rng(seed)`` (the same pictures every
    time, not the noise realisation of the run).  The heading is 0 (single integrator:
    scan angles are world bearings).

    Files: ``{prefix}-snapshot-{i}-{tag}.png`` in ``out_dir`` (created), ``prefix``
    defaulting to the scenario name; returns the paths in time order.
    """
    arc = _draw.arc_of(run)
    params = run.params
    world = scenario.world
    scene = world.scene
    target = tuple(float(v) for v in scenario.target)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    name = safe_name(str(prefix if prefix is not None else scenario.name))
    sensor = lidar if noise else noiseless(lidar)
    rng = np.random.default_rng(seed)
    rows = snapshot_rows(arc, times)
    paths: list[Path] = []
    for n_done, (i, tag) in enumerate(rows, start=1):
        x = np.asarray(arc.x[i], dtype=np.float64)[:2]
        scan = sensor.scan(scene, x, heading=0.0, rng=rng)
        seg = perception.segment(scan, x, heading=0.0)
        m = int(arc.m[i])
        what = {
            "start": "start",
            "enter": "jump into obstacle avoidance",
            "avoid": "middle of the first avoidance",
            "middle": "middle of the run",
            "end": "end",
        }.get(tag, "")
        xu = x + np.asarray(target[:2])
        title = (
            f"{scenario.name}: t = {float(arc.t[i]):.2f} s, x = ({xu[0]:.2f}, {xu[1]:.2f}), "
            f"m = {m}" + (f" — {what}" if what else "")
        )
        fig, _ = snapshot_figure(world, x, scan, seg, params, target, 0.0, title=title)
        path = out / f"{name}-snapshot-{n_done}-{tag}.png"
        save(fig, path)
        paths.append(path)
        if progress is not None:
            progress(n_done, len(rows))
    return paths
