"""Figures of a physics run: trajectory, Fig. 4.20-style snapshots, video."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hybridnav.scenario import load_scenario

pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")

from hybridnav.sim.runner import run_physics_scenario
from hybridnav.viz.sim_snapshots import (
    pick_snapshots,
    plot_physics_trajectory,
    snapshot_figure,
    write_physics_figures,
    write_physics_video,
)


@pytest.fixture(scope="module")
def fig4_20() -> tuple[Any, Any]:
    scenario = load_scenario("fig4-20")
    return scenario, run_physics_scenario(scenario)


def _png(p: Path) -> None:
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert p.stat().st_size > 20_000


def test_snapshots_follow_fig4_20(fig4_20: tuple[Any, Any], tmp_path: Path) -> None:
    scenario, result = fig4_20
    run = result.runs[0]
    idx = pick_snapshots(run)
    assert len(idx) == 4 and idx[0] == 0 and idx[-1] == len(run.records) - 1
    modes = [run.records[i].mode for i in idx]
    assert modes[0] == 0 and modes[1] != 0 and modes[2] != 0 and modes[3] == 0
    assert run.records[idx[2]].obs.n_closest >= 2  # the ring wedged in a corner
    _png(snapshot_figure(scenario, run, tmp_path / "snap.png"))
    _png(plot_physics_trajectory(scenario, result, tmp_path / "traj.png"))


def test_write_figures_and_video(fig4_20: tuple[Any, Any], tmp_path: Path) -> None:
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="the 'anim' extra")
    scenario, result = fig4_20
    written = write_physics_figures(scenario, result, tmp_path)
    assert [p.name for p in written] == ["fig4-20-sim-trajectory.png", "fig4-20-sim-snapshots.png"]
    run = result.runs[0]
    video = write_physics_video(scenario, run, tmp_path / "run.mp4", every=20)
    reader = imageio_ffmpeg.read_frames(str(video))
    meta = next(reader)
    frames = [np.frombuffer(f, dtype=np.uint8) for f in reader]
    assert len(frames) == len(range(0, len(run.records), 20))
    assert meta["size"][0] > 300
    # frames differ: the robot moves
    assert np.any(frames[0] != frames[-1])


def test_snapshot_layers_are_those_of_fig4_20(fig4_20: tuple[Any, Any]) -> None:
    """The virtual ring (radius ra + γ) in both avoidance panels — on one contact at the
    landing (Fig. 4.20b) and wedged (Fig. 4.20c) — with h and the ‖h‖ − ε circle; none
    of them at the start."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    from hybridnav.viz.sim_snapshots import plot_snapshot

    scenario, result = fig4_20
    run = result.runs[0]
    p = run.params
    vr = p.r + p.rs + p.gamma
    idx = pick_snapshots(run)
    radii = []
    titles = []
    for i in idx[:3]:
        fig, ax = plt.subplots()
        plot_snapshot(ax, scenario, run, i)
        radii.append([a.radius for a in ax.patches if isinstance(a, Circle)])
        titles.append(ax.get_title())
        plt.close(fig)
    h = run.records[idx[1]].hit_point
    shrink = float(np.hypot(*h)) - p.epsilon
    assert not any(np.isclose(r, vr) for r in radii[0])
    for k in (1, 2):
        assert any(np.isclose(r, vr) for r in radii[k]), titles[k]
        assert any(np.isclose(r, shrink) for r in radii[k])
    assert "one contact" in titles[1] and "ring contacts 2" in titles[2]
