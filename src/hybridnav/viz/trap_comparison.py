"""A trap side by side: a classical feedback law stalling, the chapter-4 controller arriving.

Left: the runs of a single-mode baseline (e.g. the potential field of
:mod:`hybridnav.control.baselines.apf`) from the scenario's starts, over the level sets of
its potential when given, a cross where a run ended without reaching the target.
Right: the runs of the hybrid controller (4.10) from the same starts, over the modified
obstacles, hit points marked.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from numpy.typing import NDArray

from . import _draw, style
from ._protocols import RaLayer
from .nonconvex import PointLike, plot_trajectories_nonconvex
from .trajectory import REACHED, plot_trajectories, trajectory_limits

Potential = Callable[[NDArray[np.float64]], float]


def _count(runs: Sequence[Any], status: str) -> int:
    return sum(1 for r in runs if getattr(r, "status", REACHED) == status)


def outcome(runs: Sequence[Any]) -> str:
    """'3/4 reached, 1 stalled' — how the runs ended."""
    n = len(runs)
    statuses: dict[str, int] = {}
    for r in runs:
        s = str(getattr(r, "status", REACHED))
        statuses[s] = statuses.get(s, 0) + 1
    parts = [f"{statuses.pop(REACHED, 0)}/{n} reached"]
    parts += [f"{v} {k}" for k, v in sorted(statuses.items())]
    return ", ".join(parts)


def plot_potential(
    ax: Axes,
    world: Any,
    potential: Potential,
    limits: tuple[float, float, float, float],
    target: PointLike = (0.0, 0.0),
    ra: float = 0.0,
    resolution: int = 160,
) -> Any:
    """Level sets of ``potential`` (target frame) on the free part of the view, log-spaced."""
    off = _draw.as_offset(target)
    x0, x1, y0, y1 = limits
    xs = np.linspace(x0, x1, resolution) - off[0]
    ys = np.linspace(y0, y1, max(2, round(resolution * (y1 - y0) / max(x1 - x0, 1e-12)))) - off[1]
    gx, gy = np.meshgrid(xs, ys)
    blocked = shapely.union_all([o.to_shapely() for o in world.obstacles]).buffer(ra)
    free = ~shapely.contains_xy(blocked, gx, gy)
    z = np.full(gx.shape, np.nan)
    for i, j in zip(*np.nonzero(free), strict=True):
        z[i, j] = potential(np.array([gx[i, j], gy[i, j]]))
    finite = z[np.isfinite(z) & (z > 0)]
    if finite.size == 0:
        return None
    levels = np.geomspace(max(float(finite.min()), 1e-3), float(np.percentile(finite, 98)), 14)
    return ax.contour(
        gx + off[0],
        gy + off[1],
        z,
        levels=levels,
        colors="#bdbdbd",
        linewidths=0.6,
        zorder=0.6,
    )


def plot_trap_comparison(
    axs: Sequence[Axes],
    world: Any,
    baseline_runs: Sequence[Any],
    hybrid_runs: Sequence[Any],
    hybrid_params: Any,
    target: PointLike = (0.0, 0.0),
    *,
    baseline_name: str = "potential field",
    potential: Potential | None = None,
) -> None:
    """Two panels: the baseline's runs (left) and the hybrid controller's (right)."""
    if len(axs) != 2:
        raise ValueError(f"plot_trap_comparison needs 2 axes, got {len(axs)}")
    left, right = axs
    target = tuple(float(v) for v in _draw.as_offset(target))
    draw = RaLayer(r=float(hybrid_params.r), ra=float(hybrid_params.ra))
    plot_trajectories(left, world, baseline_runs, draw, target, legend=None, layers=("ra",))
    if potential is not None:
        xl = left.get_xlim()
        yl = left.get_ylim()
        plot_potential(left, world, potential, (*xl, *yl), target, ra=draw.ra)
    plot_trajectories_nonconvex(right, world, hybrid_runs, hybrid_params, target, legend=None)
    # the same view on both sides
    limits = [
        trajectory_limits(world, baseline_runs, draw, target),
        trajectory_limits(world, hybrid_runs, hybrid_params, target),
    ]
    x0 = min(v[0] for v in limits)
    x1 = max(v[1] for v in limits)
    y0 = min(v[2] for v in limits)
    y1 = max(v[3] for v in limits)
    for ax in axs:
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    left.set_title(f"{baseline_name}: {outcome(baseline_runs)}", fontsize=10)
    right.set_title(f"hybrid feedback (4.10): {outcome(hybrid_runs)}", fontsize=10)


def write_trap_comparison(
    scenario: Any,
    hybrid_runs: Sequence[Any],
    baseline_runs: Sequence[Any],
    path: Path,
    *,
    baseline_name: str = "potential field",
    potential: Potential | None = None,
) -> Path:
    """The comparison as a PNG, a shared legend below the two panels."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ._figure import new_figure, save
    from .modified import modified_legend_handles

    world = scenario.world
    target = tuple(float(v) for v in scenario.target)
    params = hybrid_runs[0].params
    x0, x1, y0, y1 = trajectory_limits(world, hybrid_runs, params, target)
    aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.35), 1.6)
    pw = 5.6
    fig = new_figure(2 * pw + 0.8, pw * aspect + 2.2)
    axs = list(fig.subplots(1, 2, sharey=True))
    plot_trap_comparison(
        axs,
        world,
        baseline_runs,
        hybrid_runs,
        params,
        target,
        baseline_name=baseline_name,
        potential=potential,
    )
    handles: list[Any] = [
        *style.mode_legend_handles(),
        *style.jump_legend_handles(),
        style.start_legend_handle(),
        style.target_legend_handle(),
        Line2D(
            [],
            [],
            linestyle="none",
            marker=style.FAIL_MARKER,
            color="black",
            label="run ended away from the target",
        ),
        Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacle"),
        Line2D(
            [],
            [],
            color=style.DILATION_COLOR,
            label=r"$\partial\mathcal{D}_{r_a}(\mathcal{O}_\mathcal{W})$ (left)",
            **style.LAYER_STYLES["ra"],
        ),
        *modified_legend_handles(),
    ]
    if potential is not None:
        handles.append(Line2D([], [], color="#bdbdbd", linewidth=0.6, label="level sets of U"))
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"{scenario.name}: the same starts, two controllers", fontsize=11)
    path.parent.mkdir(parents=True, exist_ok=True)
    return save(fig, path, tight=True)
