"""An interactive 3D view of a scenario's runs, as one self-contained HTML file.

Needs plotly (the optional extra ``html``).  Obstacles are ``Mesh3d`` traces (one per
obstacle, named ``O_1``, ``O_2``, ...), the paths one ``Scatter3d`` line trace per mode
(every run's pieces of that mode, separated by gaps), then the starts, the hit points,
the target and the planes P(h, a) of the avoidance phases (``Surface`` traces).  The
plotly.js library is embedded in the file (no network is needed to open it).

Without plotly, :func:`write_trajectory_html` logs a warning and writes nothing.
"""

from __future__ import annotations

import importlib.util
import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import style
from .trajectory3d import (
    DEFAULT_RESOLUTION,
    MODE_LABELS_3D,
    PLANE_COLOR,
    World3DLike,
    _plane_pad,
    _run_xyz,
    _span,
    as_offset_3d,
    avoidance_phases,
    mode_pieces_3d,
    obstacle_mesh,
    plane_patch,
    polyhedral_edges,
)

log = logging.getLogger(__name__)

OBSTACLE_TRACE_PREFIX = "O_"
"""Obstacle traces are named O_1, O_2, ... (1-based, as in the thesis)."""
MODE_TRACE_PREFIX = "mode "
"""Path traces carry ``meta = {"kind": "mode", "m": m}`` and the mode's legend label."""


def plotly_available() -> bool:
    """Whether plotly can be imported (the ``html`` extra)."""
    return importlib.util.find_spec("plotly") is not None


def _nan_joined(pieces: Sequence[np.ndarray]) -> tuple[list[float | None], ...]:
    """x, y, z lists of polylines separated by None (a gap in a plotly line)."""
    xs: list[float | None] = []
    ys: list[float | None] = []
    zs: list[float | None] = []
    for p in pieces:
        if xs:
            xs.append(None)
            ys.append(None)
            zs.append(None)
        xs.extend(float(v) for v in p[:, 0])
        ys.extend(float(v) for v in p[:, 1])
        zs.extend(float(v) for v in p[:, 2])
    return xs, ys, zs


def trajectory_figure_3d(
    world: World3DLike,
    runs: Sequence[Any],
    params: Any,
    target: Sequence[float] = (0.0, 0.0, 0.0),
    *,
    title: str | None = None,
    resolution: int = DEFAULT_RESOLUTION,
    planes: bool = True,
) -> Any:
    """The plotly Figure of the 3D world and the runs' paths, user frame.

    Raises ImportError when plotly is missing.
    """
    import plotly.graph_objects as go

    off = as_offset_3d(target)
    fig = go.Figure()
    for i, obstacle in enumerate(world.obstacles):
        v, t = obstacle_mesh(obstacle, resolution)
        vu = v + off
        fig.add_trace(
            go.Mesh3d(
                x=vu[:, 0],
                y=vu[:, 1],
                z=vu[:, 2],
                i=t[:, 0],
                j=t[:, 1],
                k=t[:, 2],
                name=f"{OBSTACLE_TRACE_PREFIX}{i + 1}",
                meta={"kind": "obstacle", "index": i},
                color=style.OBSTACLE_FACE,
                opacity=0.45,
                flatshading=polyhedral_edges(obstacle) is not None,
                lighting={"ambient": 0.55, "diffuse": 0.7, "specular": 0.1},
                showlegend=True,
                hoverinfo="name",
            )
        )
        edges = polyhedral_edges(obstacle)
        if edges is not None and edges.size:
            ex, ey, ez = _nan_joined(list(edges + off))
            fig.add_trace(
                go.Scatter3d(
                    x=ex,
                    y=ey,
                    z=ez,
                    mode="lines",
                    line={"color": style.OBSTACLE_EDGE, "width": 2},
                    name=f"{OBSTACLE_TRACE_PREFIX}{i + 1} edges",
                    meta={"kind": "edges", "index": i},
                    legendgroup=f"obstacle-{i}",
                    showlegend=False,
                    hoverinfo="skip",
                )
            )

    by_mode: dict[int, list[np.ndarray]] = {}
    starts: list[np.ndarray] = []
    hits: list[np.ndarray] = []
    plane_corners: list[np.ndarray] = []
    for k, run in enumerate(runs):
        arc, xyz = _run_xyz(run, off)
        if len(arc) == 0:
            continue
        pieces, modes, _ = mode_pieces_3d(xyz, arc)
        for p, m in zip(pieces, modes, strict=True):
            by_mode.setdefault(int(m), []).append(p)
        starts.append(xyz[0])
        for ph in avoidance_phases(arc, k):
            hits.append(ph.h + off)
            if planes and np.all(np.isfinite(ph.a)):
                seg = xyz[ph.first : ph.last + 1] - off
                plane_corners.append(
                    plane_patch(ph.h, ph.a, seg, _plane_pad(params, _span(seg))) + off
                )

    for m in sorted(by_mode, key=lambda v: (v != 0, v)):
        x, y, z = _nan_joined(by_mode[m])
        fig.add_trace(
            go.Scatter3d(
                x=x,
                y=y,
                z=z,
                mode="lines",
                line={"color": style.mode_color(m), "width": 5},
                connectgaps=False,
                name=MODE_LABELS_3D.get(m, f"{MODE_TRACE_PREFIX}{m}"),
                meta={"kind": "mode", "m": m},
            )
        )

    for n, corners in enumerate(plane_corners):
        # a 2 × 2 grid over the rectangle: corners 0, 1 then 3, 2
        grid = np.array([[corners[0], corners[1]], [corners[3], corners[2]]])
        fig.add_trace(
            go.Surface(
                x=grid[:, :, 0],
                y=grid[:, :, 1],
                z=grid[:, :, 2],
                surfacecolor=np.zeros((2, 2)),
                colorscale=[[0.0, PLANE_COLOR], [1.0, PLANE_COLOR]],
                showscale=False,
                opacity=0.25,
                name="plane P(h, a)",
                meta={"kind": "plane", "index": n},
                legendgroup="planes",
                showlegend=n == 0,
                hoverinfo="name",
            )
        )

    def markers(pts: list[np.ndarray], name: str, kind: str, **marker: Any) -> None:
        a = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
        fig.add_trace(
            go.Scatter3d(
                x=a[:, 0],
                y=a[:, 1],
                z=a[:, 2],
                mode="markers",
                marker=marker,
                name=name,
                meta={"kind": kind},
            )
        )

    if starts:
        markers(
            starts, "start", "starts", size=5, color="white", line={"color": "black", "width": 2}
        )
    if hits:
        markers(
            hits,
            "hit point h",
            "hits",
            size=5,
            symbol="diamond-open",
            color="black",
        )
    markers([off], "target", "target", size=6, color=style.TARGET_COLOR)

    fig.update_layout(
        title={"text": title} if title else None,
        scene={
            "aspectmode": "data",
            "xaxis": {"title": {"text": "x (m)"}},
            "yaxis": {"title": {"text": "y (m)"}},
            "zaxis": {"title": {"text": "z (m)"}},
            "camera": {"eye": {"x": -1.2, "y": -1.6, "z": 0.9}},
        },
        legend={"itemsizing": "constant"},
        margin={"l": 0, "r": 0, "t": 40 if title else 10, "b": 0},
        template="plotly_white",
    )
    return fig


def write_trajectory_html(
    world: World3DLike,
    runs: Sequence[Any],
    params: Any,
    target: Sequence[float],
    path: Path,
    *,
    title: str | None = None,
    resolution: int = DEFAULT_RESOLUTION,
) -> Path | None:
    """Write the interactive view to ``path`` (plotly.js embedded); None without plotly."""
    if not plotly_available():
        log.warning("plotly is not installed (extra 'html'): not writing %s", path)
        return None
    try:
        fig = trajectory_figure_3d(world, runs, params, target, title=title, resolution=resolution)
    except ImportError as e:  # plotly present but broken
        log.warning("plotly cannot be imported (%s): not writing %s", e, path)
        return None
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.write_html(
        str(path),
        include_plotlyjs=True,
        include_mathjax=False,
        full_html=True,
        auto_open=False,
        config={"displaylogo": False},
    )
    return path


__all__ = [
    "MODE_TRACE_PREFIX",
    "OBSTACLE_TRACE_PREFIX",
    "plotly_available",
    "trajectory_figure_3d",
    "write_trajectory_html",
]
