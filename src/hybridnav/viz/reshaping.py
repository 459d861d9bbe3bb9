"""Illustrations of the obstacle reshaping M(O_W, α) (4.4): Figs. 4.5 and 4.7.

Fig. 4.5 (Remark 4.3): the original obstacles, the modified ones M(O_W, α) and the convex
hulls side by side — the reshaping removes far less free space than the hull does.
Fig. 4.7 (Remark 4.4): a virtual ring ∂B_α(c) rolled round the obstacles, touching them
without entering them, traces ∂O^M: where the ring touches at one point that point is on
∂O^M; where it touches at several, the arc Y(c) = CH(c, PJ(c, O)) ∩ ∂B_α(c) (4.9)
between them is.  The ring centres c run along ∂D_α(O_W); the positions with several
contacts are the inward corners of that curve.

The modified obstacles drawn are the library's (:func:`hybridnav.geometry.reshaping.reshape`);
the rings are computed from the original obstacles alone, so their agreement with ∂O^M
is a check of the reshaping, not a re-drawing of it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from . import _draw, style
from .modified import PointLike
from .style import MODIFIED_EDGE, MODIFIED_FACE, MODIFIED_HATCH, MODIFIED_HATCH_COLOR

FloatArray = NDArray[np.float64]

HULL_FACE = "#fdd0a2"
HULL_EDGE = "#d94801"
RING_COLOR = "#9e9e9e"
MULTI_RING_COLOR = "#e6550d"
ARC_COLOR = "#d7301f"
CONTACT_TOLERANCE = 5e-3
"""Contacts of a ring: boundary points within (1 + tol)·α of its centre."""


def _obstacle_union(world: Any) -> BaseGeometry:
    return shapely.union_all([o.to_shapely() for o in world.obstacles])


def _world_of(world: Any, obstacle: int | None) -> Any:
    """The world itself, or a world holding only obstacle ``obstacle`` (unbounded)."""
    if obstacle is None:
        return world
    from hybridnav.world import World

    return World((world.obstacles[obstacle],))


def _modified_geometry(reshaped: Any) -> BaseGeometry:
    """O^M_W inside the workspace (the modified obstacles, and for a bounded world the
    band between W and the modified workspace)."""
    return reshaped.closed


@dataclass(frozen=True)
class ReshapingAreas:
    """Free area removed by the reshaping and by the convex hulls (m²)."""

    original: float
    modified: float
    hull: float

    @property
    def added_by_reshaping(self) -> float:
        return self.modified - self.original

    @property
    def added_by_hull(self) -> float:
        return self.hull - self.original


def reshaping_areas(world: Any, alpha: float, obstacle: int | None = None) -> ReshapingAreas:
    """Areas of O_W, of M(O_W, α) and of ∪ conv(O_i) (within W when it is bounded)."""
    from hybridnav.geometry.reshaping import reshape

    w = _world_of(world, obstacle)
    orig = _obstacle_union(w)
    rw = reshape(w.obstacles, w.workspace, alpha)
    mod = _modified_geometry(rw)
    hull = shapely.union_all([o.to_shapely().convex_hull for o in w.obstacles])
    ws = getattr(w, "workspace", None)
    if ws is not None:
        box = ws.to_shapely()
        orig = orig.intersection(box)
        hull = hull.intersection(box)
        mod = mod.intersection(box)
    return ReshapingAreas(float(orig.area), float(mod.area), float(hull.area))


def plot_reshaping_comparison(
    axs: Sequence[Axes],
    world: Any,
    alpha: float,
    *,
    obstacle: int | None = None,
    target: PointLike = (0.0, 0.0),
) -> ReshapingAreas:
    """Fig. 4.5 on three axes: O_W, M(O_W, α) (O_W outlined inside) and the convex hulls.

    ``obstacle``: draw only that obstacle (as in the thesis's figure) instead of the
    whole world.  The panel titles give the area each adds to the obstacles.
    """
    from hybridnav.geometry.reshaping import reshape

    if len(axs) != 3:
        raise ValueError(f"plot_reshaping_comparison needs 3 axes, got {len(axs)}")
    w = _world_of(world, obstacle)
    off = _draw.as_offset(target)
    rw = reshape(w.obstacles, w.workspace, alpha)
    areas = reshaping_areas(world, alpha, obstacle)
    orig = _obstacle_union(w)
    hulls = [o.to_shapely().convex_hull for o in w.obstacles]
    ws = getattr(w, "workspace", None)
    view = orig.buffer(alpha).bounds if ws is None else ws.to_shapely().bounds

    def base(ax: Axes, face: str) -> None:
        if ws is not None:
            _draw.outline_geometry(
                ax, ws.to_shapely(), off, colors=style.WORKSPACE_EDGE, linewidths=1.2, zorder=1.6
            )
        _draw.fill_obstacle(ax, orig, off, facecolor=face)

    ax0, ax1, ax2 = axs
    base(ax0, style.OBSTACLE_FACE)
    ax0.set_title(r"$\mathcal{O}_\mathcal{W}$" + f"\n{areas.original:.3g} m²", fontsize=10)

    mod = _modified_geometry(rw)
    _draw.fill_modified(ax1, mod, off)
    base(ax1, style.OBSTACLE_FACE)
    for ob in rw.obstacles:
        _draw.outline_geometry(
            ax1, ob.to_shapely(), off, colors=MODIFIED_EDGE, linewidths=1.4, zorder=1.7
        )
    if rw.workspace is not None:
        _draw.outline_geometry(
            ax1, rw.workspace.to_shapely(), off, colors=MODIFIED_EDGE, linewidths=1.4, zorder=1.7
        )
    ax1.set_title(
        rf"$\mathcal{{M}}(\mathcal{{O}}_\mathcal{{W}}, \alpha = {alpha:g})$"
        + f"\n+{areas.added_by_reshaping:.3g} m² ({len(rw.obstacles)} connected)",
        fontsize=10,
    )

    for hull in hulls:
        _draw.fill_geometry(
            ax2, hull, off, facecolor=HULL_FACE, edgecolor=HULL_EDGE, linewidth=1.2, zorder=0.9
        )
    base(ax2, style.OBSTACLE_FACE)
    ax2.set_title(
        r"$\mathrm{conv}(\mathcal{O}_i)$" + f"\n+{areas.added_by_hull:.3g} m²", fontsize=10
    )

    x0, y0, x1, y1 = view
    pad = 0.04 * max(x1 - x0, y1 - y0)
    for ax in axs:
        ax.set_xlim(x0 - pad + off[0], x1 + pad + off[0])
        ax.set_ylim(y0 - pad + off[1], y1 + pad + off[1])
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (m)")
    axs[0].set_ylabel("y (m)")
    return areas


# -- the virtual ring (Fig. 4.7) --------------------------------------------------------------


@dataclass(frozen=True)
class RingPosition:
    """One position of the virtual ring ∂B_α(c) rolled round the obstacles."""

    center: tuple[float, float]
    contacts: tuple[tuple[float, float], ...]
    """PJ(c, O_W): where the ring touches the obstacles."""
    arc: FloatArray | None
    """Y(c) (4.9) as an (n, 2) polyline when the ring touches at several points."""

    @property
    def multiple(self) -> bool:
        return len(self.contacts) > 1


def _boundary_samples(obstacles: BaseGeometry, spacing: float) -> FloatArray:
    pts = [np.asarray(r, dtype=np.float64) for r in _draw._rings(obstacles)]
    dense = [np.asarray(shapely.segmentize(shapely.LineString(p), spacing).coords) for p in pts]
    return np.concatenate(dense) if dense else np.zeros((0, 2))


def ring_contacts(
    center: PointLike,
    samples: FloatArray,
    alpha: float,
    tol: float = CONTACT_TOLERANCE,
) -> tuple[tuple[float, float], ...]:
    """PJ(c, O): the boundary samples at distance ≤ (1 + tol)·α from c, one per cluster
    (samples closer than α/4 to each other are one contact; its nearest sample stands
    for it)."""
    c = np.asarray(center, dtype=np.float64)
    d = np.linalg.norm(samples - c, axis=1)
    near = np.flatnonzero(d <= (1.0 + tol) * alpha)
    contacts: list[FloatArray] = []
    best: list[float] = []
    for i in near[np.argsort(d[near])].tolist():
        p = samples[i]
        if any(float(np.linalg.norm(p - q)) < 0.25 * alpha for q in contacts):
            continue
        contacts.append(p)
        best.append(float(d[i]))
    return tuple((float(p[0]), float(p[1])) for p in contacts)


def ring_arc(
    center: PointLike, contacts: Sequence[PointLike], alpha: float, n: int = 48
) -> FloatArray:
    """Y(c) = CH(c, PJ(c, O)) ∩ ∂B_α(c) (4.9): the ring's arc inside the cone spanned at
    c by the contact points (narrower than π, the obstacles being on one side)."""
    c = np.asarray(center, dtype=np.float64)
    v = np.asarray(contacts, dtype=np.float64) - c
    theta = np.arctan2(v[:, 1], v[:, 0])
    mean = math.atan2(float(np.sin(theta).sum()), float(np.cos(theta).sum()))
    rel = (theta - mean + math.pi) % (2 * math.pi) - math.pi
    a = np.linspace(mean + float(rel.min()), mean + float(rel.max()), n)
    return np.column_stack([c[0] + alpha * np.cos(a), c[1] + alpha * np.sin(a)])


def _inward_corners(ring: FloatArray, min_turn_deg: float) -> list[int]:
    """Vertices where a closed ring turns against its orientation by more than
    ``min_turn_deg`` — the corners of ∂D_α(O) where arcs of two features meet."""
    p = ring[:-1] if np.allclose(ring[0], ring[-1]) else ring
    n = p.shape[0]
    if n < 3:
        return []
    x, y = p[:, 0], p[:, 1]
    orient = 1.0 if float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)) > 0 else -1.0
    e_in = p - np.roll(p, 1, axis=0)
    e_out = np.roll(p, -1, axis=0) - p
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = np.einsum("ij,ij->i", e_in, e_out)
    turn = np.degrees(np.arctan2(cross, dot)) * orient
    return [int(i) for i in np.flatnonzero(turn < -min_turn_deg)]


def ring_positions(
    world: Any, alpha: float, n_single: int = 10, min_turn_deg: float = 4.0
) -> list[RingPosition]:
    """Positions of the ring: every inward corner of ∂D_α(O_W) (several contacts) and
    ``n_single`` more spread evenly along ∂D_α(O_W) (their outer boundaries)."""
    obstacles = _obstacle_union(world)
    grown = obstacles.buffer(alpha, quad_segs=64)
    samples = _boundary_samples(obstacles, alpha / 150.0)
    centres: list[FloatArray] = []
    for poly in _draw._polygons(grown):
        ring = np.asarray(poly.exterior.coords, dtype=np.float64)
        centres += [ring[i] for i in _inward_corners(ring, min_turn_deg)]
    corners = len(centres)
    rings = [poly.exterior for poly in _draw._polygons(grown)]
    total = sum(r.length for r in rings)
    if n_single > 0 and total > 0:
        for r in rings:
            k = max(1, round(n_single * r.length / total))
            for s in (np.arange(k) + 0.5) / k:
                pt = r.interpolate(float(s), normalized=True)
                c = np.array([pt.x, pt.y])
                # keep the picture readable: no ring on top of a corner's ring
                if all(float(np.linalg.norm(c - q)) >= alpha for q in centres[:corners]):
                    centres.append(c)
    out: list[RingPosition] = []
    for c in centres:
        contacts = ring_contacts(c, samples, alpha)
        arc = ring_arc(c, contacts, alpha) if len(contacts) > 1 else None
        out.append(RingPosition((float(c[0]), float(c[1])), contacts, arc))
    return out


@dataclass
class VirtualRingArtists:
    """What :func:`plot_virtual_ring` drew (for tests)."""

    positions: list[RingPosition] = field(default_factory=list)
    arcs: list[Line2D] = field(default_factory=list)
    rings: list[Circle] = field(default_factory=list)
    arc_error: float = 0.0
    """Largest distance of a point of the arcs Y(c) from ∂O^M (the library's)."""


def plot_virtual_ring(
    ax: Axes,
    world: Any,
    alpha: float,
    *,
    n_single: int = 10,
    target: PointLike = (0.0, 0.0),
    legend: str | None = "below",
) -> VirtualRingArtists:
    """Fig. 4.7: the obstacles, ∂O^M_W = ∂M(O_W, α), the centre path ∂D_α(O_W) and the
    virtual ring at a few positions (several contacts: the arc Y(c) drawn thick)."""
    from hybridnav.geometry.reshaping import reshape

    off = _draw.as_offset(target)
    rw = reshape(world.obstacles, world.workspace, alpha)
    obstacles = _obstacle_union(world)
    _draw.fill_modified(ax, rw.closed, off)
    _draw.fill_obstacle(ax, obstacles, off)
    boundary = shapely.union_all([ob.to_shapely().exterior for ob in rw.obstacles])
    _draw.outline_geometry(ax, boundary, off, colors=MODIFIED_EDGE, linewidths=1.6, zorder=1.7)
    _draw.outline_geometry(
        ax,
        shapely.union_all([p.exterior for p in _draw._polygons(obstacles.buffer(alpha))]),
        off,
        colors=RING_COLOR,
        linewidths=0.9,
        linestyles=":",
        zorder=1.5,
    )
    for i, ob in enumerate(world.obstacles):
        _draw.label_obstacle(ax, ob.to_shapely(), i, off)
    out = VirtualRingArtists(positions=ring_positions(world, alpha, n_single))
    for pos in out.positions:
        color = MULTI_RING_COLOR if pos.multiple else RING_COLOR
        c = np.asarray(pos.center) + off
        ring = Circle(
            (float(c[0]), float(c[1])),
            alpha,
            fill=False,
            edgecolor=color,
            linewidth=1.2 if pos.multiple else 0.8,
            zorder=2.0,
        )
        ax.add_patch(ring)
        out.rings.append(ring)
        ax.plot([c[0]], [c[1]], marker="+", color=color, markersize=5, zorder=2.1)
        pts = np.asarray(pos.contacts, dtype=np.float64) + off
        ax.plot(
            pts[:, 0],
            pts[:, 1],
            linestyle="none",
            marker="o",
            markersize=3.5,
            color="black",
            zorder=2.3,
        )
        if pos.arc is not None:
            (line,) = ax.plot(
                pos.arc[:, 0] + off[0],
                pos.arc[:, 1] + off[1],
                color=ARC_COLOR,
                linewidth=3.0,
                solid_capstyle="round",
                zorder=2.2,
            )
            out.arcs.append(line)
            d = shapely.distance(boundary, shapely.points(pos.arc))
            out.arc_error = max(out.arc_error, float(np.max(d)))
    x0, y0, x1, y1 = obstacles.buffer(2.2 * alpha).bounds
    ax.set_xlim(x0 + off[0], x1 + off[0])
    ax.set_ylim(y0 + off[1], y1 + off[1])
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if legend is not None:
        handles: list[Any] = [
            Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacles"),
            Patch(
                facecolor=MODIFIED_FACE,
                edgecolor=MODIFIED_HATCH_COLOR,
                hatch=MODIFIED_HATCH,
                label=r"added by $\mathcal{M}(\mathcal{O}_\mathcal{W}, \alpha)$",
            ),
            Line2D([], [], color=MODIFIED_EDGE, linewidth=1.6, label=r"$\partial\mathcal{O}^M$"),
            Line2D(
                [],
                [],
                color=RING_COLOR,
                linewidth=0.9,
                linestyle=":",
                label=r"ring centres $c$: $\partial\mathcal{D}_\alpha(\mathcal{O}_\mathcal{W})$",
            ),
            Line2D(
                [],
                [],
                color=RING_COLOR,
                linewidth=0.8,
                label=r"ring $\partial\mathcal{B}_\alpha(c)$, one contact",
            ),
            Line2D(
                [], [], color=MULTI_RING_COLOR, linewidth=1.2, label="ring with several contacts"
            ),
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=3.5,
                color="black",
                label=r"contacts $\mathcal{PJ}(c, \mathcal{O})$",
            ),
            Line2D([], [], color=ARC_COLOR, linewidth=3.0, label=r"$\mathcal{Y}(c)$ (4.9)"),
        ]
        _draw.place_legend(ax, handles, legend, ncol=2)
    return out


def _sci(v: float) -> str:
    """A number for mathtext: 1.1e-04 as 1.1\\times10^{-4}."""
    if v == 0.0 or not math.isfinite(v):
        return f"{v:g}"
    e = math.floor(math.log10(abs(v)))
    if -3 <= e <= 3:
        return f"{v:.3g}"
    return rf"{v / 10**e:.2g}\times10^{{{e}}}"


# -- writers ------------------------------------------------------------------------------------


def write_reshaping_figure(
    world: Any,
    alpha: float,
    path: Path,
    *,
    obstacle: int | None = None,
    title: str | None = None,
    target: PointLike = (0.0, 0.0),
) -> Path:
    """Fig. 4.5 as a PNG (three panels side by side)."""
    from ._figure import new_figure, save

    w = _world_of(world, obstacle)
    ws = getattr(w, "workspace", None)
    x0, y0, x1, y1 = (
        _obstacle_union(w).buffer(alpha).bounds if ws is None else ws.to_shapely().bounds
    )
    aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.3), 2.0)
    pw = 4.2
    fig = new_figure(3 * pw + 0.6, pw * aspect + 1.4)
    axs = list(fig.subplots(1, 3, sharey=True))
    plot_reshaping_comparison(axs, world, alpha, obstacle=obstacle, target=target)
    if title:
        fig.suptitle(title, fontsize=11)
    path.parent.mkdir(parents=True, exist_ok=True)
    return save(fig, path, tight=True)


def write_virtual_ring_figure(
    world: Any,
    alpha: float,
    path: Path,
    *,
    title: str | None = None,
    target: PointLike = (0.0, 0.0),
) -> Path:
    """Fig. 4.7 as a PNG."""
    from ._figure import new_figure, save

    x0, y0, x1, y1 = _obstacle_union(world).buffer(2.2 * alpha).bounds
    aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.4), 2.0)
    fig = new_figure(7.5, 7.5 * aspect + 1.8)
    ax = fig.add_subplot()
    art = plot_virtual_ring(ax, world, alpha, target=target)
    ax.set_title(
        (title + "\n" if title else "")
        + rf"virtual ring of radius $\alpha = {alpha:g}$ m rolled on the obstacles; "
        + rf"$\max\, d(\mathcal{{Y}}, \partial\mathcal{{O}}^M) = {_sci(art.arc_error)}$ m",
        fontsize=10,
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    return save(fig, path, tight=True)
