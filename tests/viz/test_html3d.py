"""The interactive 3D view: one Mesh3d per obstacle, one line trace per mode, a
self-contained HTML file (plotly.js embedded); without plotly a warning and no file."""

from __future__ import annotations

import json
import logging
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import hybridnav.viz.html3d as html3d
from hybridnav.control.convex3d import Convex3DParams, State3D
from hybridnav.geometry import Box3D, Ellipsoid, Sphere
from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.viz import style, write_run_figures
from hybridnav.world import World

PARAMS = Convex3DParams(
    r=0.15, rs=0.1, gamma=0.4, gamma_s=0.2, gamma_a=0.1, epsilon=0.1, kappa_s=1.0, kappa_r=0.5
)
WORLD = World(
    (
        Sphere((-4.0, 0.0, 0.0), 1.0),
        Box3D((1.0, -3.0, -1.0), (2.0, -2.0, 0.5)),
        Ellipsoid((0.0, 3.0, 0.0), (0.5, 0.8, 0.3)),
    )
)


@dataclass
class Run:
    arc: HybridArc
    params: Any = PARAMS
    status: str = "reached"


def detour_arc() -> HybridArc:
    """m = 0 to (-5.6, 0, 0), m = 1 around the sphere in z = 0 (a = e_z), m = 0 home."""
    a = np.linspace(-8.0, -5.6, 6)
    first = np.column_stack([a, np.zeros_like(a), np.zeros_like(a)])
    th = np.linspace(math.pi, math.pi / 2 - 0.3, 12)
    around = np.column_stack([-4.0 + 1.6 * np.cos(th), 1.6 * np.sin(th), np.zeros_like(th)])
    s = np.linspace(0.0, 1.0, 8)[1:]
    last = around[-1][None, :] * (1.0 - s[:, None])
    rows = [*first, around[0], *around, last[0], *last]
    n0, n1 = len(first), len(around)
    m = [0] * (n0 + 1) + [1] * (n1 + 1) + [0] * len(last)
    j = [0] * (n0 + 1) + [1] * (n1 + 1) + [2] * len(last)
    h = tuple(float(v) for v in around[0])
    q1 = State3D(1, h, (0.0, 0.0, 1.0), 1.0)
    q2 = State3D(0, q1.h, q1.a, 2.0)
    qs = [State3D(0)] * (n0 + 1) + [q1] * (n1 + 1) + [q2] * len(last)
    x = np.asarray(rows, dtype=float)
    jumps = (
        JumpEvent(n0, 0.0, 0, x[n0].copy(), State3D(0), q1),
        JumpEvent(n0 + n1 + 1, 0.0, 1, x[n0 + n1 + 1].copy(), q1, q2),
    )
    n = len(rows)
    return HybridArc(
        t=np.arange(n, dtype=float),
        j=np.asarray(j, dtype=np.int64),
        x=x,
        u=np.zeros((n, 3)),
        m=np.asarray(m, dtype=np.int64),
        q=tuple(qs),
        clearance=np.linspace(2.0, 0.3, n),
        jumps=jumps,
    )


@dataclass
class Scenario3D:
    name: str
    target: tuple[float, float, float]
    world: Any
    dimension: int = 3
    controller_type: str = "hybrid_convex_3d"


@dataclass
class Result:
    runs: list[Run]


def _plot_data(html: str) -> list[dict[str, Any]]:
    """The trace list passed to Plotly.newPlot in a written HTML file."""
    start = html.index("Plotly.newPlot(")
    i = html.index("[", html.index(",", start))
    data, _ = json.JSONDecoder().raw_decode(html[i:])
    assert isinstance(data, list)
    return data


def _plotly() -> Any:
    return pytest.importorskip(
        "plotly", reason="plotly is not installed (optional extra 'html'): no HTML view"
    )


def test_figure_has_one_mesh_per_obstacle_and_one_trace_per_mode() -> None:
    _plotly()
    target = (1.0, -2.0, 0.5)
    arc = detour_arc()
    fig = html3d.trajectory_figure_3d(WORLD, [Run(arc), Run(arc)], PARAMS, target)
    meshes = [t for t in fig.data if t.type == "mesh3d"]
    assert [t.name for t in meshes] == ["O_1", "O_2", "O_3"]
    for t, shape in zip(meshes, WORLD.obstacles, strict=True):
        v, tri = shape.mesh(24)
        assert len(t.i) == len(tri)
        assert np.allclose(np.mean(t.x), np.mean(v[:, 0]) + target[0])  # user frame
    modes = [t for t in fig.data if t.meta and t.meta.get("kind") == "mode"]
    assert [t.meta["m"] for t in modes] == [0, 1]
    for t in modes:
        assert t.type == "scatter3d" and t.mode == "lines"
        assert t.line.color == style.MODE_COLORS[t.meta["m"]]
    # the m = 1 trace holds exactly the avoidance rows of both runs (two polylines)
    m1 = modes[1]
    pts = np.array([[x, y, z] for x, y, z in zip(m1.x, m1.y, m1.z, strict=True) if x is not None])
    want = np.asarray(arc.x)[arc.m == 1] + np.asarray(target)
    assert len(pts) == 2 * len(want)
    assert np.allclose(pts[: len(want)], want)
    assert sum(x is None for x in m1.x) == 1  # one gap between the two runs' pieces
    # hit point and plane patch (a Surface, not a Mesh3d)
    hits = [t for t in fig.data if t.meta and t.meta.get("kind") == "hits"]
    assert np.allclose([hits[0].x[0], hits[0].y[0], hits[0].z[0]], arc.jumps[0].x + target)
    planes = [t for t in fig.data if t.meta and t.meta.get("kind") == "plane"]
    assert len(planes) == 2 and all(t.type == "surface" for t in planes)
    assert np.allclose(np.asarray(planes[0].z), target[2])
    assert fig.layout.scene.aspectmode == "data"


def test_html_is_written_self_contained(tmp_path: Path) -> None:
    _plotly()
    path = html3d.write_trajectory_html(
        WORLD, [Run(detour_arc())], PARAMS, (0.0, 0.0, 0.0), tmp_path / "v.html", title="t"
    )
    assert path == tmp_path / "v.html"
    html = path.read_text(encoding="utf-8")
    assert len(html) > 1_000_000  # plotly.js is in the file
    assert "plotly.js v" in html
    assert not re.search(r"<script[^>]*\bsrc=", html), "no script may be loaded from elsewhere"
    data = _plot_data(html)
    assert sum(t["type"] == "mesh3d" for t in data) == len(WORLD.obstacles)
    assert [t["name"] for t in data if t["type"] == "mesh3d"] == ["O_1", "O_2", "O_3"]
    mode_traces = [t for t in data if (t.get("meta") or {}).get("kind") == "mode"]
    assert [t["meta"]["m"] for t in mode_traces] == [0, 1]
    assert [t["line"]["color"] for t in mode_traces] == [style.MODE_COLORS[0], style.MODE_COLORS[1]]


def test_write_run_figures_3d_adds_the_html(tmp_path: Path) -> None:
    _plotly()
    scen = Scenario3D("ball", (0.0, 0.0, 0.0), WORLD)
    paths = write_run_figures(scen, Result([Run(detour_arc())]), tmp_path)
    assert [p.name for p in paths] == [
        "ball-trajectory.png",
        "ball-distance.png",
        "ball-norm.png",
        "ball-trajectory.html",
    ]
    assert all(p.exists() for p in paths)


def test_without_plotly_a_warning_and_no_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    monkeypatch.setattr(html3d, "plotly_available", lambda: False)
    with caplog.at_level(logging.WARNING, logger="hybridnav.viz.html3d"):
        got = html3d.write_trajectory_html(
            WORLD, [Run(detour_arc())], PARAMS, (0.0, 0.0, 0.0), tmp_path / "v.html"
        )
        paths = write_run_figures(
            Scenario3D("ball", (0.0, 0.0, 0.0), WORLD), Result([Run(detour_arc())]), tmp_path
        )
    assert got is None and not (tmp_path / "v.html").exists()
    assert [p.suffix for p in paths] == [".png", ".png", ".png"]
    assert not (tmp_path / "ball-trajectory.html").exists()
    msgs = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(msgs) == 2 and all("plotly is not installed" in m for m in msgs)


def test_plotly_available_reports_the_import() -> None:
    try:
        import plotly  # noqa: F401
    except ImportError:
        assert not html3d.plotly_available()
    else:
        assert html3d.plotly_available()
