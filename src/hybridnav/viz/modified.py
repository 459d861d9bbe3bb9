"""The modified obstacles O^M_W = M(O_W, α) (4.4) drawn, and the hit points of a run.

What every chapter-4 figure shares (the paths of Fig. 4.16, the region maps of Figs. 4.8
and 4.11, the reshaping and trap illustrations): the modified obstacles hatched under the
true ones with ∂O^M_W and its layers ∂D_r(O^M), and the hit points h — where a run
switched into obstacle avoidance, (4.27).  The geometry of O^M is the controller's own
(``params.reshaped``), or computed from the world and α when the parameters carry none
(a sensor-based run).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import NDArray

from . import _draw, style

if TYPE_CHECKING:
    from hybridnav.control.nonconvex2d import Nonconvex2DParams
    from hybridnav.geometry.reshaping import ReshapedWorld
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

FloatArray = NDArray[np.float64]
PointLike = Sequence[float] | NDArray[np.float64]
"""A point or offset: a tuple or an array of coordinates."""


def reshaped_of(world: Any, params: Nonconvex2DParams) -> ReshapedWorld:
    """M(O_W, α) the parameters were derived for, else computed from ``world`` and α."""
    if params.reshaped is not None:
        return params.reshaped
    from hybridnav.control.nonconvex2d import reshaped_world

    return reshaped_world(world, params.alpha)


def modified_perception(reshaped: ReshapedWorld) -> ReshapedMapPerception:
    """The map perception of the modified obstacles (O^M_0 included)."""
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    return ReshapedMapPerception(reshaped)


# -- hit points ---------------------------------------------------------------------------


@dataclass(frozen=True)
class HitPoint:
    """One switch into obstacle avoidance: the jump (4.27) with h ← x."""

    number: int
    """1-based order along the run (h1, h2, …)."""
    row: int
    """Row of the arc just before the jump."""
    t: float
    h: tuple[float, float]
    """The hit point in the target frame."""
    m: int
    """The avoidance direction chosen (1 clockwise, −1 counter-clockwise)."""


def hit_points(run: Any) -> list[HitPoint]:
    """The hit points of a run in order: the jumps from m = 0 to m = ±1.

    The hit point is the jump's new ``hit_point`` when the discrete state has one (it is
    x at the jump, (4.27)), else the position of the jump.
    """
    arc = _draw.arc_of(run)
    out: list[HitPoint] = []
    for ev in arc.jumps:
        before = int(getattr(ev.q_before, "m", 0))
        after = int(getattr(ev.q_after, "m", 0))
        if before != 0 or after == 0:
            continue
        h = getattr(ev.q_after, "hit_point", None)
        if h is None or not np.all(np.isfinite(h)):
            h = ev.x
        out.append(
            HitPoint(
                number=len(out) + 1,
                row=int(ev.index),
                t=float(ev.t),
                h=(float(h[0]), float(h[1])),
                m=after,
            )
        )
    return out


# -- the modified world ------------------------------------------------------------------


@dataclass
class ModifiedWorldArtists:
    """What :func:`plot_modified_world` added, by role."""

    fills: list[Any] = field(default_factory=list)
    """One hatched patch per modified obstacle (then the modified wall band, if any)."""
    edges: list[Any] = field(default_factory=list)
    """∂O^M_i, one per modified obstacle (then ∂ of the modified workspace)."""
    layers: dict[str, list[Any]] = field(default_factory=dict)
    """∂D_r(O^M_i) by layer key (``"ra"``, ``"ra+gamma_s"``, ``"ra+gamma"``)."""


def layer_radii(params: Any) -> dict[str, float]:
    """The dilation radius of each layer key of the chapter-4 figures."""
    ra = float(params.ra)
    return {
        "ra": ra,
        "ra+gamma_s": ra + float(params.gamma_s),
        "ra+gamma": ra + float(params.gamma),
    }


def plot_modified_world(
    ax: Axes,
    world: Any,
    reshaped: ReshapedWorld,
    params: Any,
    target: PointLike = (0.0, 0.0),
    *,
    layers: Sequence[str] = ("ra", "ra+gamma"),
    view: Any = None,
) -> ModifiedWorldArtists:
    """Draw O^M_W (hatched, under the true obstacles), ∂O^M_W and its dilation outlines.

    ``world`` is the true world (its workspace, if bounded, frames the band that the
    reshaping fused with the wall); ``view`` (a shapely geometry, target frame) skips
    modified obstacles whose D_{ra+γ} misses it.
    """
    off = _draw.as_offset(target)
    radii = layer_radii(params)
    out = ModifiedWorldArtists(layers={k: [] for k in layers})
    reach = radii["ra+gamma"]
    for i, ob in enumerate(reshaped.obstacles):
        geom = ob.to_shapely()
        if view is not None and not geom.intersects(view.buffer(reach)):
            continue
        patch = _draw.fill_modified(ax, geom, off)
        if patch is not None:
            patch.set_gid(f"modified-{i}")
            out.fills.append(patch)
        _add_edge_and_layers(ax, out, geom, ob.dilated, radii, off, str(i))
    mws = reshaped.workspace
    ws = getattr(world, "workspace", None)
    if mws is not None and ws is not None:
        band = ws.to_shapely().difference(mws.to_shapely())
        if not band.is_empty and band.area > 1e-9:
            patch = _draw.fill_modified(ax, band, off)
            if patch is not None:
                patch.set_gid("modified-wall")
                out.fills.append(patch)
        _add_edge_and_layers(ax, out, mws.to_shapely(), mws.inner, radii, off, "wall")
    return out


def _add_edge_and_layers(
    ax: Axes,
    out: ModifiedWorldArtists,
    geom: Any,
    layer_of: Callable[[float], Any],
    radii: dict[str, float],
    off: FloatArray,
    name: str,
) -> None:
    """∂ of one modified set (gid ``modified-edge-{name}``) and the outline of
    ``layer_of(r)`` for each layer of ``out`` (gid ``modified-layer-{key}-{name}``)."""
    edge = _draw.outline_geometry(
        ax, geom, off, colors=style.MODIFIED_EDGE, linewidths=1.0, zorder=1.4
    )
    if edge is not None:
        edge.set_gid(f"modified-edge-{name}")
        out.edges.append(edge)
    for key, artists in out.layers.items():
        lc = _draw.outline_geometry(
            ax,
            layer_of(radii[key]),
            off,
            colors=style.DILATION_COLOR,
            zorder=1.5,
            **_collection_style(key),
        )
        if lc is not None:
            lc.set_gid(f"modified-layer-{key}-{name}")
            artists.append(lc)


def modified_legend_handles(layers: Sequence[str] = ("ra", "ra+gamma")) -> list[Any]:
    """Legend entries of O^M_W and of its layers (∂D_r(O^M))."""
    labels = {
        "ra": r"$\partial\mathcal{D}_{r_a}(\mathcal{O}^M_\mathcal{W})$",
        "ra+gamma_s": r"$\partial\mathcal{D}_{r_a+\gamma_s}(\mathcal{O}^M_\mathcal{W})$",
        "ra+gamma": r"$\partial\mathcal{D}_{r_a+\gamma}(\mathcal{O}^M_\mathcal{W})$",
    }
    handles: list[Any] = [
        Patch(
            facecolor=style.MODIFIED_FACE,
            edgecolor=style.MODIFIED_HATCH_COLOR,
            hatch=style.MODIFIED_HATCH,
            linewidth=0.5,
            label=r"added by $\mathcal{M}(\mathcal{O}_\mathcal{W}, \alpha)$",
        ),
    ]
    for key in layers:
        handles.append(
            Line2D([], [], color=style.DILATION_COLOR, label=labels[key], **style.LAYER_STYLES[key])
        )
    return handles


def _collection_style(key: str) -> dict[str, Any]:
    s = style.LAYER_STYLES[key]
    return {"linestyles": s["linestyle"], "linewidths": s["linewidth"]}
