"""Comparison figures: a baseline and the hybrid controller on the same world.

What the thesis's Figs. 1.1, 1.3, 1.5, 3.10 and 3.11 show: a potential field reaching the
target from one start and stalling in a trap from another (1.1), a navigation function
stalling at a saddle or a spurious minimum and the set of starts from which it fails
(1.3), separating hyperplanes stalling at flat obstacles where the hybrid controller
arrives (1.5, 3.10), and the paths of both where both arrive (3.11).

A baseline's path is drawn in one colour (:data:`BASELINE_COLOR`), the hybrid
controller's in its mode colours (:mod:`.style`), as in the chapter figures; a run that
did not reach the target ends with a cross coloured by its status.  Every writer takes
(scenario, result) pairs — the ``comparison`` chapter of :mod:`hybridnav.reproduce`
runs them — and returns the paths it wrote.  Coordinates are drawn in the user frame.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from . import _draw, style
from ._figure import figure_paths, new_figure, save, scenario_family

__all__ = [
    "BASELINE_COLOR",
    "CONTROLLER_LABELS",
    "STATUS_COLORS",
    "draw_paths",
    "draw_world",
    "hyperplane_figure",
    "navigation_function_figure",
    "plot_outcomes",
    "potential_field_figure",
    "write_baseline_figures",
]

BASELINE_COLOR = "#CC79A7"
"""The colour of a baseline's path (Okabe–Ito reddish purple, apart from the modes)."""

STATUS_COLORS: dict[str, str] = {
    "reached": "#009E73",
    "stalled": "#D55E00",
    "timeout": "#56B4E9",
    "collision": "#000000",
    "zeno": "#F0E442",
}
"""The colour of each run status (outcome maps, end markers)."""

CONTROLLER_LABELS: dict[str, str] = {
    "apf": "potential field (Khatib)",
    "navigation_function": "navigation function (Koditschek–Rimon)",
    "separating_hyperplane": "separating hyperplanes (Arslan–Koditschek)",
    "hybrid_convex_2d": "hybrid feedback (chapter 3)",
    "hybrid_nonconvex_2d": "hybrid feedback (chapter 4)",
}

Pair = tuple[Any, Any]
"""(scenario, result): a :class:`~hybridnav.scenario.Scenario` and its runs."""


def _label(scenario: Any) -> str:
    ctype = str(getattr(scenario, "controller_type", ""))
    return CONTROLLER_LABELS.get(ctype, ctype)


def _is_hybrid(scenario: Any, result: Any) -> bool:
    """Whether the pair's controller switches modes (more than one of the protocol's
    ``modes``): its paths are drawn in the mode colours, a baseline's in one colour."""
    if not result.runs:
        return False
    controller = scenario_family(scenario).make_controller(result.runs[0].params)
    return len(controller.modes) > 1


def _ra(scenario: Any, result: Any) -> float:
    params = result.runs[0].params if result.runs else None
    ra = getattr(params, "ra", None)
    return float(ra) if ra is not None else float(scenario.radius)


def _workspace_disk(scenario: Any) -> tuple[tuple[float, float], float] | None:
    """The navigation function's outer boundary B(c0, r0) in the user frame, if any."""
    disk = getattr(scenario, "controller_params", {}).get("workspace_disk")
    if disk is None:
        return None
    c = disk["center"]
    t = scenario.target
    return (float(c[0]) + float(t[0]), float(c[1]) + float(t[1])), float(disk["radius"])


def _fmt_point(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{float(v):g}" for v in p) + ")"


# -- drawing -----------------------------------------------------------------------------------


def draw_world(
    ax: Axes,
    world: Any,
    target: Sequence[float],
    ra: float,
    *,
    workspace_disk: tuple[tuple[float, float], float] | None = None,
    label_obstacles: bool = True,
) -> None:
    """The obstacles, their ∂D_ra, the workspace (or the sphere world's outer circle) and
    the target, in the user frame (``world`` is in the target frame)."""
    off = _draw.as_offset(target)
    ws = world.workspace
    if ws is not None:
        _draw.outline_workspace(ax, ws.to_shapely(), off)
    if workspace_disk is not None:
        (cx, cy), r0 = workspace_disk
        ax.add_patch(
            Circle(
                (cx, cy), r0, fill=False, edgecolor=style.WORKSPACE_EDGE, linewidth=1.5, zorder=1.6
            )
        )
    for i, obstacle in enumerate(world.obstacles):
        geom = obstacle.to_shapely()
        _draw.fill_obstacle(ax, geom, off)
        if ra > 0.0:
            _draw.outline_geometry(
                ax,
                _draw.dilation(obstacle, ra),
                off,
                colors=style.DILATION_COLOR,
                linewidths=0.8,
                linestyles="-",
                zorder=1.5,
            )
        if label_obstacles:
            _draw.label_obstacle(ax, geom, i, off, fontsize=8)
    _draw.plot_target(ax, off)


def draw_paths(
    ax: Axes,
    runs: Sequence[Any],
    target: Sequence[float],
    *,
    color: str | None = BASELINE_COLOR,
    linewidth: float = 1.6,
    linestyle: str = "-",
    zorder: float = 2.0,
) -> None:
    """Each run's path from its start (white dot); ``color=None`` colours by mode (the
    hybrid controller).  A run that did not reach the target ends with a cross in its
    status colour."""
    off = _draw.as_offset(target)
    for run in runs:
        arc = _draw.arc_of(run)
        if len(arc) == 0:
            continue
        xy = np.asarray(arc.x, dtype=np.float64)[:, :2] + off
        if color is None:
            pieces, modes = _draw.flow_pieces(xy[:, 0], xy[:, 1], arc)
            lc = _draw.mode_collection(ax, pieces, modes, linewidth=linewidth, zorder=zorder)
            lc.set_linestyle(linestyle)  # type: ignore[arg-type]
        else:
            ax.plot(
                xy[:, 0],
                xy[:, 1],
                color=color,
                linewidth=linewidth,
                linestyle=linestyle,
                zorder=zorder,
                solid_capstyle="round",
            )
        ax.plot(
            [xy[0, 0]],
            [xy[0, 1]],
            linestyle="none",
            marker=style.START_MARKER,
            markersize=5.5,
            markerfacecolor="white",
            markeredgecolor="black",
            markeredgewidth=1.0,
            zorder=4.2,
        )
        status = str(getattr(run, "status", "reached"))
        if status != "reached":
            ax.plot(
                [xy[-1, 0]],
                [xy[-1, 1]],
                linestyle="none",
                marker=style.FAIL_MARKER,
                markersize=9,
                markerfacecolor=STATUS_COLORS.get(status, "black"),
                markeredgecolor="black",
                markeredgewidth=0.7,
                zorder=4.5,
            )


def plot_outcomes(
    ax: Axes,
    starts: Sequence[Sequence[float]],
    statuses: Sequence[str],
    *,
    markersize: float = 4.5,
) -> dict[str, int]:
    """Each start (user frame) as a square in the colour of how its run ended (the
    failure set of Fig. 1.3); returns the count per status."""
    pts = np.asarray(starts, dtype=np.float64).reshape(-1, 2)
    counts: dict[str, int] = {}
    for status in STATUS_COLORS:
        mask = np.array([s == status for s in statuses], dtype=bool)
        if not mask.any():
            continue
        counts[status] = int(mask.sum())
        ax.plot(
            pts[mask, 0],
            pts[mask, 1],
            linestyle="none",
            marker="s",
            markersize=markersize,
            markerfacecolor=STATUS_COLORS[status],
            markeredgecolor="none",
            alpha=0.85,
            zorder=3.0,
        )
    return counts


def _limits(
    ax: Axes,
    world: Any,
    target: Sequence[float],
    paths: Sequence[Any],
    *,
    workspace_disk: tuple[tuple[float, float], float] | None = None,
    grow: float = 0.0,
) -> None:
    """A view holding the workspace (or disk), the obstacles, the target and the paths."""
    off = _draw.as_offset(target)
    boxes: list[tuple[float, float, float, float]] = [
        (off[0] - 0.5, off[1] - 0.5, off[0] + 0.5, off[1] + 0.5)
    ]
    if workspace_disk is not None:
        (cx, cy), r0 = workspace_disk
        boxes.append((cx - r0, cy - r0, cx + r0, cy + r0))
    elif world.workspace is not None:
        b = world.workspace.to_shapely().bounds
        boxes.append((b[0] + off[0], b[1] + off[1], b[2] + off[0], b[3] + off[1]))
    for o in world.obstacles:
        b = o.to_shapely().bounds
        boxes.append(
            (b[0] - grow + off[0], b[1] - grow + off[1], b[2] + grow + off[0], b[3] + grow + off[1])
        )
    for run in paths:
        xy = np.asarray(_draw.arc_of(run).x, dtype=np.float64)[:, :2]
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if xy.size:
            lo, hi = xy.min(axis=0) + off, xy.max(axis=0) + off
            boxes.append((lo[0], lo[1], hi[0], hi[1]))
    a = np.asarray(boxes)
    x0, y0, x1, y1 = a[:, 0].min(), a[:, 1].min(), a[:, 2].max(), a[:, 3].max()
    p = 0.04 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - p, x1 + p)
    ax.set_ylim(y0 - p, y1 + p)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def _view_box(scenario: Any, runs: Sequence[Any]) -> tuple[float, float, float, float]:
    """(xmin, xmax, ymin, ymax) of the view :func:`_limits` would choose."""
    from matplotlib.figure import Figure

    ax = Figure().add_subplot()
    _limits(
        ax,
        scenario.world,
        scenario.target,
        runs,
        workspace_disk=_workspace_disk(scenario),
        grow=float(scenario.radius),
    )
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return float(x0), float(x1), float(y0), float(y1)


def _legend_handles(
    *, baseline: str | None = None, hybrid: bool = False, statuses: Sequence[str] = ()
) -> list[Any]:
    handles: list[Any] = []
    if baseline is not None:
        handles.append(Line2D([], [], color=BASELINE_COLOR, linewidth=2.0, label=baseline))
    if hybrid:
        handles += style.mode_legend_handles()
    handles.append(style.start_legend_handle())
    handles.append(style.target_legend_handle())
    handles.append(
        Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacle")
    )
    handles.append(
        Line2D(
            [], [], color=style.DILATION_COLOR, linewidth=0.8, label=r"$\partial\mathcal{D}_{r_a}$"
        )
    )
    for s in statuses:
        if s == "reached":
            continue
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=style.FAIL_MARKER,
                markersize=8,
                markerfacecolor=STATUS_COLORS.get(s, "black"),
                markeredgecolor="black",
                label=f"run ended: {s}",
            )
        )
    return handles


def _status_patches(statuses: Sequence[str]) -> list[Patch]:
    return [
        Patch(facecolor=STATUS_COLORS[s], edgecolor="none", label=f"start: {s}")
        for s in STATUS_COLORS
        if s in set(statuses)
    ]


def _statuses(*results: Any) -> list[str]:
    seen: list[str] = []
    for res in results:
        for r in res.runs:
            if r.status not in seen:
                seen.append(r.status)
    return seen


def _panel(
    ax: Axes,
    pair: Pair,
    runs: Sequence[Any],
    title: str,
    *,
    overlay: Pair | None = None,
    overlay_runs: Sequence[Any] = (),
    view: Sequence[Any] | None = None,
    view_disk: tuple[tuple[float, float], float] | None = None,
) -> None:
    """One world with one controller's paths (and another's, dashed, over them).

    The view holds the world and the paths drawn, or the paths of ``view`` when given
    (panels side by side share one view); ``view_disk`` also holds a sphere world's
    outer circle.
    """
    scenario, result = pair
    disk = _workspace_disk(scenario)
    ra = _ra(scenario, result)
    draw_world(ax, scenario.world, scenario.target, ra, workspace_disk=disk)
    hybrid = _is_hybrid(scenario, result)
    draw_paths(ax, runs, scenario.target, color=None if hybrid else BASELINE_COLOR)
    shown = list(runs)
    if overlay is not None:
        osc, ores = overlay
        draw_paths(
            ax,
            overlay_runs,
            osc.target,
            color=None if _is_hybrid(osc, ores) else BASELINE_COLOR,
            linewidth=1.3,
            linestyle=(0, (4, 2)),  # type: ignore[arg-type]
            zorder=1.9,
        )
        shown += list(overlay_runs)
    _limits(
        ax,
        scenario.world,
        scenario.target,
        shown if view is None else view,
        workspace_disk=disk or view_disk,
        grow=ra,
    )
    ax.set_title(title, fontsize=9.5)


# -- the figures ---------------------------------------------------------------------------------


def potential_field_figure(
    apf: Pair, hybrid: Pair | None, path: Path, title: str | None = None
) -> Path:
    """Fig. 1.1: the potential field from each start (one panel per start, at most 3),
    with the hybrid controller's path from the same start dashed over it."""
    sc, res = apf
    runs = list(res.runs)[:3]
    view = runs + (list(hybrid[1].runs[: len(runs)]) if hybrid is not None else [])
    x0, x1, y0, y1 = _view_box(sc, view)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    width = 4.6
    fig = new_figure(width * len(runs) + 0.4, width * aspect + 2.0)
    axs = fig.subplots(1, len(runs), squeeze=False)[0]
    for k, (ax, run) in enumerate(zip(axs, runs, strict=True)):
        overlay_runs = [hybrid[1].runs[k]] if hybrid is not None else []
        _panel(
            ax,
            apf,
            [run],
            f"potential field from {_fmt_point(run.start)}: {run.status}",
            overlay=hybrid,
            overlay_runs=overlay_runs,
            view=view,
        )
    handles = _legend_handles(
        baseline=CONTROLLER_LABELS["apf"],
        hybrid=hybrid is not None,
        statuses=_statuses(res),
    )
    if hybrid is not None:
        handles.insert(1, Line2D([], [], color="0.3", linestyle="--", label="hybrid (dashed)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(
        title or f"{sc.name}: a potential field reaching the target and stalling", fontsize=11
    )
    return save(fig, path, tight=True)


def _outcome_line(runs: Sequence[Any]) -> str:
    """The panel's outcome line: "n of N runs reached (stalled 6, timeout 1)"."""
    n = len(runs)
    reached = sum(r.status == "reached" for r in runs)
    others: dict[str, int] = {}
    for r in runs:
        if r.status != "reached":
            others[r.status] = others.get(r.status, 0) + 1
    line = f"{reached} of {n} runs reached"
    if others:
        line += " (" + ", ".join(f"{s} {c}" for s, c in sorted(others.items())) + ")"
    return line


def _ghost_circle(ax: Axes, disk: tuple[tuple[float, float], float]) -> None:
    """Another controller's outer circle B(c0, r0), dotted: not part of this world."""
    (cx, cy), r0 = disk
    ax.add_patch(
        Circle(
            (cx, cy),
            r0,
            fill=False,
            edgecolor=style.WORKSPACE_EDGE,
            linewidth=1.0,
            linestyle=":",
            zorder=1.6,
        )
    )


def navigation_function_figure(
    panels: Sequence[Pair],
    grids: Mapping[str, Any],
    path: Path,
    title: str | None = None,
) -> Path:
    """Fig. 1.3: each scenario's paths (top row) and, when ``grids`` holds an
    :class:`~hybridnav.comparison.OutcomeGrid` under its name, the outcome of every start
    of a grid (bottom row: green reached, orange stalled)."""
    n = len(panels)
    rows = 2 if grids else 1
    fig = new_figure(4.2 * n + 0.4, 4.5 * rows + 0.9)
    axs = fig.subplots(rows, n, squeeze=False)
    statuses: list[str] = []
    view = [r for _, res in panels for r in res.runs]
    view_disk = next((d for d in (_workspace_disk(p[0]) for p in panels) if d is not None), None)
    for k, pair in enumerate(panels):
        sc, res = pair
        kappa = getattr(res.runs[0].params, "kappa", None) if res.runs else None
        gain = kappa is not None and not _is_hybrid(sc, res)
        what = _label(sc) + (f", κ = {kappa:g}" if gain else "")
        _panel(
            axs[0, k],
            pair,
            res.runs,
            f"{what}\n{_outcome_line(res.runs)}",
            view=view,
            view_disk=view_disk,
        )
        statuses += [s for s in _statuses(res) if s not in statuses]
        grid = grids.get(sc.name)
        if rows == 2:
            ax = axs[1, k]
            disk = _workspace_disk(sc)
            draw_world(ax, sc.world, sc.target, _ra(sc, res), workspace_disk=disk)
            if grid is not None:
                counts = plot_outcomes(ax, grid.starts, grid.statuses)
                statuses += [s for s in counts if s not in statuses]
                fails = len(grid.statuses) - counts.get("reached", 0)
                ax.set_title(
                    f"{what}\nfails from {fails} of {len(grid.statuses)} grid starts",
                    fontsize=9.5,
                )
            else:
                ax.set_axis_off()
            _limits(ax, sc.world, sc.target, view, workspace_disk=disk or view_disk)
        if disk is None and view_disk is not None:
            # the hybrid controller runs in the plane outside the disks: the navigation
            # function's outer circle, dotted, only so the panels read alike
            for ax in axs[:, k]:
                if ax.axison:
                    _ghost_circle(ax, view_disk)
    handles = _legend_handles(
        baseline=CONTROLLER_LABELS["navigation_function"],
        hybrid=any(_is_hybrid(*p) for p in panels),
        statuses=statuses,
    )
    if view_disk is not None and any(_workspace_disk(p[0]) is None for p in panels):
        handles.append(
            Line2D(
                [],
                [],
                color=style.WORKSPACE_EDGE,
                linewidth=1.0,
                linestyle=":",
                label="the navigation function's outer circle\n(no boundary for the hybrid)",
            )
        )
    if grids:
        handles += _status_patches(statuses)
    fig.legend(handles=handles, loc="outside lower center", ncol=5, fontsize=8, frameon=False)
    fig.suptitle(
        title
        or f"{panels[0][0].name}: a navigation function's spurious equilibria and failure set",
        fontsize=11,
    )
    return save(fig, path, tight=True)


def hyperplane_figure(sh: Pair, hybrid: Pair, path: Path, title: str) -> Path:
    """Figs. 1.5, 3.10, 3.11: separating hyperplanes (left) and the hybrid controller
    (middle) from the same starts, and ‖x(t)‖ of both (right): monotone for the
    hyperplanes, which may stall; not for the hybrid controller, which arrives."""
    fig = new_figure(13.6, 5.6)
    axs = fig.subplots(1, 3, width_ratios=[1.0, 1.0, 0.9])
    view = list(sh[1].runs) + list(hybrid[1].runs)
    for ax, pair in zip(axs[:2], (sh, hybrid), strict=True):
        sc, res = pair
        n_ok = sum(r.status == "reached" for r in res.runs)
        _panel(
            ax, pair, res.runs, f"{_label(sc)}\n{n_ok} of {len(res.runs)} runs reached", view=view
        )
    ax = axs[2]
    for pair, color in ((sh, BASELINE_COLOR), (hybrid, style.MODE_COLORS[0])):
        _, res = pair
        for run in res.runs:
            arc = run.arc
            ax.plot(arc.t, np.linalg.norm(arc.x, axis=1), color=color, linewidth=1.1)
            if run.status != "reached":
                ax.plot(
                    [arc.t[-1]],
                    [float(np.linalg.norm(arc.x[-1]))],
                    linestyle="none",
                    marker=style.FAIL_MARKER,
                    markersize=8,
                    markerfacecolor=STATUS_COLORS.get(run.status, "black"),
                    markeredgecolor="black",
                    markeredgewidth=0.7,
                )
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\|x\|$ (m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.set_title("distance to the target", fontsize=9.5)
    ax.legend(
        handles=[
            Line2D([], [], color=BASELINE_COLOR, label="separating hyperplanes"),
            Line2D([], [], color=style.MODE_COLORS[0], label="hybrid"),
        ],
        fontsize=8,
        loc="upper right",
    )
    handles = _legend_handles(
        baseline=CONTROLLER_LABELS["separating_hyperplane"],
        hybrid=True,
        statuses=_statuses(sh[1], hybrid[1]),
    )
    fig.legend(handles=handles, loc="outside lower center", ncol=5, fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=11)
    return save(fig, path, tight=True)


def write_baseline_figures(
    scenario: Any, result: Any, out_dir: Path, *, resolution: int | None = None
) -> list[Path]:
    """``hybridnav run --out`` for a baseline: ``{name}-trajectory.png`` (the paths) and
    ``{name}-norm.png`` (‖x(t)‖); a baseline has no regions or layers to draw
    (``resolution`` is unused)."""
    paths = figure_paths(scenario, out_dir, ("trajectory", "norm"))
    traj = paths["trajectory"]
    fig = new_figure(7.5, 6.8)
    ax = fig.add_subplot()
    _panel(ax, (scenario, result), result.runs, f"{scenario.name}: {_label(scenario)}")
    handles = _legend_handles(baseline=_label(scenario), statuses=_statuses(result))
    _draw.place_legend(ax, handles, "below")
    save(fig, traj, tight=True)
    norm = paths["norm"]
    fig = new_figure(8.0, 4.6)
    ax = fig.add_subplot()
    for run in result.runs:
        ax.plot(run.arc.t, np.linalg.norm(run.arc.x, axis=1), color=BASELINE_COLOR, linewidth=1.2)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\|x\|$ (m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.set_title(f"{scenario.name}: distance to the target", fontsize=11)
    save(fig, norm)
    return [traj, norm]
