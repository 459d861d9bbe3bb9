"""Figures of a physics run (``hybridnav sim``): the trajectory, Fig. 4.20-style
snapshots and a video.

A snapshot shows what the robot knew at one control update (§4.7.1, Fig. 4.20): the
obstacles, the robot's footprint, the LiDAR beams and returns, the heading θ (red
arrow) and the desired heading θd = atan2(u_mod) (blue arrow), the dotted line to the
target (green dot), and in obstacle avoidance the projection Π the controller used
(magenta dot) and, for chapter 4, the virtual ring ∂B_vr(c) (4.40)–(4.42) (red dotted
circle, computed from that scan), the hit point h and the arc of radius ‖h‖ − ε about
the target (blue dotted) inside which the robot may switch back to move-to-target
(4.21)–(4.22).
Everything is drawn in the user's frame (target at ``scenario.target``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrow
from numpy.typing import NDArray

from hybridnav.errors import HybridnavError

from . import style
from ._draw import fill_geometry, outline_geometry, workspace_frame

__all__ = [
    "pick_snapshots",
    "plot_physics_trajectory",
    "plot_snapshot",
    "snapshot_figure",
    "write_physics_figures",
    "write_physics_video",
]

TARGET_GREEN = "#7CFC00"
RING_RED = "#D00000"
PROJECTION_MAGENTA = "#FF00FF"
HEADING_RED = "#D00000"
DESIRED_BLUE = "#0050FF"
BEAM_COLOR = "#E0B000"


def _offset(scenario: Any) -> NDArray[np.float64]:
    return np.asarray(scenario.target, dtype=np.float64).reshape(2)


def _draw_world(ax: Axes, world: Any, off: NDArray[np.float64], margin: float = 0.05) -> None:
    for o in world.obstacles:
        fill_geometry(
            ax, o.to_shapely(), off, facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE
        )
    ws = world.workspace
    x0, y0, x1, y1 = world.bounds(margin=margin)
    if ws is not None:
        frame = workspace_frame(ws.to_shapely(), (x0, y0, x1, y1))
        fill_geometry(ax, frame, off, facecolor=style.OBSTACLE_FACE, edgecolor="none")
        outline_geometry(ax, ws.to_shapely(), off, color=style.WORKSPACE_EDGE, lw=1.0)
    ax.set_xlim(x0 + off[0], x1 + off[0])
    ax.set_ylim(y0 + off[1], y1 + off[1])
    ax.set_aspect("equal")


def _arrow(ax: Axes, x: float, y: float, angle: float, length: float, color: str) -> None:
    ax.add_patch(
        FancyArrow(
            x,
            y,
            length * math.cos(angle),
            length * math.sin(angle),
            width=0.12 * length,
            head_width=0.35 * length,
            head_length=0.3 * length,
            length_includes_head=True,
            color=color,
            zorder=6,
        )
    )


def plot_snapshot(
    ax: Axes, scenario: Any, run: Any, index: int, *, beams: bool = True, trail: bool = True
) -> None:
    """Draw control update ``index`` of a physics run (its ``records``) on ``ax``."""
    _draw_world(ax, scenario.world, _offset(scenario))
    _draw_state(ax, scenario, run, index, beams=beams, trail=trail)


def _draw_ring(
    ax: Axes,
    scenario: Any,
    params: Any,
    scan: Any,
    pose: tuple[float, float, float],
    off: NDArray[np.float64],
) -> str:
    """Draw chapter 4's virtual ring ∂B_vr(c), vr = ra + γ (4.40), for the scan at pose;
    returns the title suffix.  ring_center's status 1: one contact, c is (4.42)
    (Fig. 4.20b); 2: wedged against several points (Fig. 4.20c); else no ring."""
    from hybridnav.assembly import smoothing_beams
    from hybridnav.perception.ring2d import RingScanPerception, ring_center

    x, y, th = pose
    vr = float(params.r + params.rs + params.gamma)
    perc = RingScanPerception(
        params.r,
        params.rs,
        params.gamma,
        smoothing_beams=smoothing_beams(
            scenario.sensing.smoothing_beams, scenario.sensing.noise_std
        ),
    )
    ranges = perc.smoothed(scan)
    c, contacts, status = ring_center(scan, np.array([x, y]), vr, th, perc.tie, ranges=ranges)
    if status not in (1, 2) or not np.all(np.isfinite(c)):
        return ""
    ax.add_patch(
        Circle(
            (c[0] + off[0], c[1] + off[1]),
            vr,
            fill=False,
            ls=":",
            lw=1.4,
            edgecolor=RING_RED,
            zorder=6,
        )
    )
    return f", ring contacts {contacts}" if status == 2 else ", ring on one contact"


def _draw_state(
    ax: Axes, scenario: Any, run: Any, index: int, *, beams: bool = True, trail: bool = True
) -> list[Any]:
    """The robot-state layers of a snapshot (everything but the world); returns the
    artists added, so a video can remove them for the next frame."""
    n_lines, n_patches, n_colls = len(ax.lines), len(ax.patches), len(ax.collections)
    rec = run.records[index]
    params = run.params
    off = _offset(scenario)
    x, y, th = rec.pose
    X, Y = x + off[0], y + off[1]
    r = scenario.radius
    if trail:
        sel = run.t <= rec.t + 1e-9
        p = run.poses[sel]
        ax.plot(p[:, 0] + off[0], p[:, 1] + off[1], color="0.3", lw=0.8, zorder=3)
    scan = rec.scan
    pts = scan.points((x, y), th)
    ok = np.isfinite(pts[:, 0])
    if beams and np.any(ok):
        segs = np.stack([np.tile([X, Y], (int(ok.sum()), 1)), pts[ok] + off], axis=1)
        ax.add_collection(LineCollection(list(segs), colors=BEAM_COLOR, linewidths=0.3, alpha=0.5))
    ax.plot(pts[ok, 0] + off[0], pts[ok, 1] + off[1], ".", ms=1.5, color="#B00000", zorder=5)
    ax.plot([X, off[0]], [Y, off[1]], ":", color=RING_RED, lw=1.0)
    ax.add_patch(Circle((X, Y), r, facecolor="#303030", edgecolor="k", alpha=0.85, zorder=5))
    ax.plot(off[0], off[1], "o", ms=7, color=TARGET_GREEN, mec="k", mew=0.5, zorder=7)
    L = max(2.0 * r, 0.2)
    _arrow(ax, X, Y, th, L, HEADING_RED)
    um = rec.u_mod
    if math.isfinite(um[0]) and math.hypot(um[0], um[1]) > 0.0:
        # shorter, so that the heading's tip shows when the two agree
        _arrow(ax, X, Y, math.atan2(um[1], um[0]), 0.7 * L, DESIRED_BLUE)
    title = f"t = {rec.t:.0f} s, m = {rec.mode}"
    if rec.mode != 0 and params is not None:
        if scenario.controller_type == "hybrid_nonconvex_2d":
            title += _draw_ring(ax, scenario, params, scan, (x, y, th), off)
        ax.plot(
            rec.obs.px + off[0],
            rec.obs.py + off[1],
            "o",
            ms=5,
            color=PROJECTION_MAGENTA,
            mec="k",
            mew=0.4,
            zorder=8,
        )
        h = rec.hit_point
        if all(math.isfinite(v) for v in h):
            ax.plot(h[0] + off[0], h[1] + off[1], "x", color="k", ms=6, zorder=8)
            rad = math.hypot(h[0], h[1]) - float(params.epsilon)
            if rad > 0.0:
                ax.add_patch(
                    Circle(
                        (off[0], off[1]),
                        rad,
                        fill=False,
                        ls=(0, (1, 2)),
                        lw=1.2,
                        edgecolor=DESIRED_BLUE,
                        zorder=4,
                    )
                )
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=7)
    return [*ax.lines[n_lines:], *ax.patches[n_patches:], *ax.collections[n_colls:]]


def _legend_handles() -> list[Line2D]:
    """The legend of a snapshot (and of a video frame)."""
    return [
        Line2D([], [], color=HEADING_RED, lw=2, label="heading θ"),
        Line2D([], [], color=DESIRED_BLUE, lw=2, label="desired heading θd"),
        Line2D([], [], color=RING_RED, ls=":", lw=1.4, label="virtual ring ∂B_vr(c)"),
        Line2D(
            [], [], color=DESIRED_BLUE, ls=(0, (1, 2)), lw=1.2, label="‖h‖ − ε about the target"
        ),
        Line2D([], [], marker="o", ls="", color=PROJECTION_MAGENTA, mec="k", label="projection Π"),
        Line2D([], [], marker="x", ls="", color="k", label="hit point h"),
        Line2D([], [], marker=".", ls="", color="#B00000", label="LiDAR returns"),
        Line2D([], [], color=BEAM_COLOR, lw=1.0, label="LiDAR beams (hits)"),
        Line2D([], [], marker="o", ls="", color=TARGET_GREEN, mec="k", label="target"),
    ]


def pick_snapshots(run: Any, n: int = 4) -> list[int]:
    """Record indices for a Fig. 4.20-like sequence: the start, the first update in
    obstacle avoidance, the first one with the ring wedged (several contacts: the
    observation's n_closest ≥ 2) if any, else mid-avoidance, and the last update."""
    recs = run.records
    if not recs:
        return []
    first = 0
    last = len(recs) - 1
    avoid = next((i for i, r in enumerate(recs) if r.mode != 0), None)
    out = [first]
    if avoid is not None:
        out.append(avoid)
        run_len = 5  # several consecutive updates: a corner, not one noisy scan
        wedged = next(
            (
                i
                for i in range(avoid + 1, len(recs) - run_len)
                if all(r.mode != 0 and r.obs.n_closest >= 2 for r in recs[i : i + run_len])
            ),
            None,
        )
        if wedged is not None:
            wedged += run_len // 2
        if wedged is None:
            end = next((i for i in range(avoid, len(recs)) if recs[i].mode == 0), last)
            wedged = (avoid + end) // 2
        out.append(wedged)
    out.append(last)
    seen: list[int] = []
    for i in out:
        if i not in seen:
            seen.append(i)
    return sorted(seen)[:n]


def snapshot_figure(
    scenario: Any, run: Any, path: Path, indices: Sequence[int] | None = None
) -> Path:
    """Fig. 4.20-style panels (2 × 2 for four snapshots) of a physics run, as PNG."""
    idx = list(indices) if indices is not None else pick_snapshots(run)
    if not idx:
        raise HybridnavError("snapshots: the run has no control updates to show")
    n = len(idx)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    x0, y0, x1, y1 = scenario.world.bounds(margin=0.05)
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig: Figure = plt.figure(figsize=(5.0 * cols, (5.0 * aspect + 0.5) * rows + 1.0))
    try:
        for k, i in enumerate(idx):
            ax = fig.add_subplot(rows, cols, k + 1)
            plot_snapshot(ax, scenario, run, i)
        fig.legend(handles=_legend_handles(), loc="lower center", ncol=3, fontsize=8, frameon=False)
        fig.suptitle(
            f"{scenario.name}: physics simulation (MuJoCo), Turtlebot3 Burger", fontsize=10
        )
        fig.tight_layout(rect=(0, 0.8 / fig.get_figheight(), 1, 1 - 0.4 / fig.get_figheight()))
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path


def plot_physics_trajectory(scenario: Any, result: Any, path: Path) -> Path:
    """Every run's path, coloured by mode, with starts, the target and contact counts."""
    off = _offset(scenario)
    x0, y0, x1, y1 = scenario.world.bounds(margin=0.05)
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig: Figure = plt.figure(figsize=(6.0, 6.0 * aspect + 1.0))
    try:
        ax = fig.add_subplot(1, 1, 1)
        _draw_world(ax, scenario.world, off)
        for run in result.runs:
            recs = run.records
            if recs:
                xy = np.array([rec.pose[:2] for rec in recs]) + off
                modes = [rec.mode for rec in recs]
                for a in range(len(recs) - 1):
                    ax.plot(
                        xy[a : a + 2, 0],
                        xy[a : a + 2, 1],
                        color=style.MODE_COLORS.get(modes[a], style.UNKNOWN_MODE_COLOR),
                        lw=1.6,
                    )
            else:
                ax.plot(run.poses[:, 0] + off[0], run.poses[:, 1] + off[1], color="k", lw=1.2)
            ax.plot(run.start[0], run.start[1], "s", color="k", ms=5)
            end = run.poses[-1]
            ax.add_patch(
                Circle((end[0] + off[0], end[1] + off[1]), scenario.radius, fill=False, lw=0.8)
            )
        ax.plot(off[0], off[1], "o", ms=7, color=TARGET_GREEN, mec="k", mew=0.5, zorder=7)
        handles = [
            Line2D([], [], color=style.MODE_COLORS[m], lw=2, label=style.MODE_LABELS[m])
            for m in style.MODE_ORDER
        ]
        handles += [
            Line2D([], [], marker="s", ls="", color="k", ms=5, label="start"),
            Line2D(
                [], [], marker="o", ls="", color="k", fillstyle="none", label="robot at the end"
            ),
            Line2D([], [], marker="o", ls="", color=TARGET_GREEN, mec="k", label="target"),
        ]
        fig.legend(handles=handles, fontsize=7, loc="lower center", ncol=3, frameon=False)
        reached = sum(1 for r in result.runs if r.reached)
        ax.set_title(
            f"{scenario.name} (MuJoCo): {reached}/{len(result.runs)} reached, "
            f"{result.contacts} contacts, min clearance {result.min_clearance:.3g} m",
            fontsize=9,
        )
        fig.tight_layout(rect=(0, 0.5 / fig.get_figheight(), 1, 1))
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path


def write_physics_video(
    scenario: Any,
    run: Any,
    path: Path,
    fps: float = 10.0,
    every: int = 1,
    max_frames: int = 600,
) -> Path:
    """An MP4 of the run: one frame per ``every`` control updates (more apart when the
    run has over ``max_frames`` updates), drawn as a snapshot; at the 5 Hz control rate
    and 10 fps the video plays at twice real time (needs imageio-ffmpeg: the ``anim``
    extra)."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise HybridnavError(
            "--video: needs imageio-ffmpeg (pip install 'hybridnav[anim]')"
        ) from None
    recs = run.records
    if not recs:
        raise HybridnavError("--video: the run has no control updates to show")
    x0, y0, x1, y1 = scenario.world.bounds(margin=0.05)
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    w_in = 6.4
    h_in = max(2.0, round(w_in * aspect * 10) / 10 + 1.0)
    dpi = 100
    fig: Figure = plt.figure(figsize=(w_in, h_in), dpi=dpi)
    size = (round(w_in * dpi), round(h_in * dpi))
    path.parent.mkdir(parents=True, exist_ok=True)
    gen = imageio_ffmpeg.write_frames(
        str(path),
        size,
        fps=fps,
        codec="libx264",
        pix_fmt_in="rgba",
        quality=7,
        macro_block_size=1,
        ffmpeg_log_level="error",
    )
    gen.send(None)
    try:
        ax = fig.add_subplot(1, 1, 1)
        _draw_world(ax, scenario.world, _offset(scenario))
        fig.legend(
            handles=_legend_handles(), loc="lower center", ncol=3, fontsize=6.5, frameon=False
        )
        fig.tight_layout(rect=(0, 0.65 / h_in, 1, 1))
        step = max(1, every, math.ceil(len(recs) / max_frames))
        for i in range(0, len(recs), step):
            artists = _draw_state(ax, scenario, run, i)
            fig.canvas.draw()
            rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
            gen.send(np.ascontiguousarray(rgba[: size[1], : size[0]]))
            for a in artists:
                a.remove()
    finally:
        gen.close()
        plt.close(fig)
    return path


def write_physics_figures(
    scenario: Any, result: Any, out_dir: Path, *, video: bool = False
) -> list[Path]:
    """The trajectory figure, the snapshots of every run and (``video``) an MP4 per run,
    into ``out_dir``; returns the paths written."""
    name = "".join(c if c.isalnum() or c in "-_." else "_" for c in scenario.name)
    out = [plot_physics_trajectory(scenario, result, out_dir / f"{name}-sim-trajectory.png")]
    for i, run in enumerate(result.runs):
        if not run.records:
            continue
        tag = "" if len(result.runs) == 1 else f"-{i}"
        out.append(snapshot_figure(scenario, run, out_dir / f"{name}-sim-snapshots{tag}.png"))
        if video:
            out.append(write_physics_video(scenario, run, out_dir / f"{name}-sim{tag}.mp4"))
    return out
