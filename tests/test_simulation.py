"""The stepping API (hybridnav.simulation): one's own loop over a scenario's runs."""

from __future__ import annotations

import math
import runpy
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib.collections import LineCollection
from scipy.spatial import cKDTree

from hybridnav.errors import HybridnavError, ScenarioError
from hybridnav.perception.base import Observation, Observation3D
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.simulation import RUNNING, Simulation, SimulationEnded


def drive(sim: Simulation) -> int:
    """The user's loop: step until done (bounded by the ticks to t_max); the steps taken."""
    bound = math.ceil(sim.scenario.simulation.t_max / sim.period) + 1
    for n in range(bound):
        if sim.done:
            return n
        sim.step()
    raise AssertionError(f"not done after {bound} steps")


@pytest.mark.parametrize(
    ("name", "model", "sensing"),
    [
        ("fig3-6-map", "single_integrator", "map"),  # chapter 3 from a map
        ("fig4-19", "single_integrator", "lidar"),  # chapter 4 from a LiDAR
        ("fig4-20", "unicycle", "lidar"),  # a unicycle, chapter 4, a noisy LiDAR
        ("fig5-3", "single_integrator", "map"),  # chapter 5, 3D
    ],
)
def test_stepping_reaches_the_target_without_collision(
    name: str, model: str, sensing: str
) -> None:
    sim = Simulation.from_scenario(name)
    assert (sim.scenario.model, sim.scenario.sensing.type) == (model, sensing)
    assert sim.status == RUNNING and sim.t == 0.0 and sim.ticks == 0
    n = drive(sim)
    assert sim.status == "reached" and sim.reached and sim.done
    assert not sim.collided and sim.min_clearance >= 0.0
    assert n == sim.ticks
    # each step covered one period (the last one may be cut by reaching the target)
    assert (n - 1) * sim.period < sim.t <= n * sim.period + 1e-9
    tol = sim.scenario.simulation.goal_tolerance
    assert np.linalg.norm(sim.position - np.asarray(sim.scenario.target)) <= tol
    result = sim.result()
    assert result.status == "reached" and result.time == sim.t and result.jumps == sim.j
    assert len(result.arc) == sim.steps + sim.j + 1  # a row per step and per jump
    if model == "unicycle":
        assert sim.state.shape == (3,) and sim.heading is not None
        assert -math.pi <= sim.state[2] < math.pi and sim.u.shape == (2,)
        assert result.arc.heading is not None
    else:
        assert sim.heading is None
        np.testing.assert_array_equal(sim.state, sim.position)
    kind = Observation3D if sim.scenario.dimension == 3 else Observation
    assert isinstance(sim.observation, kind)


@pytest.mark.parametrize("name", ["fig3-6", "fig4-20"])
def test_sampled_data_steps_follow_hybridnav_run(name: str) -> None:
    """With control_rate set the models coincide: the same arc as ``hybridnav run``."""
    scenario = load_scenario(name)
    assert scenario.simulation.control_rate is not None
    ref = run_scenario(scenario).runs[0]
    sim = Simulation.from_scenario(scenario)
    drive(sim)
    mine = sim.result()
    assert (mine.status, mine.jumps, mine.steps, len(mine.arc)) == (
        ref.status,
        ref.jumps,
        ref.steps,
        len(ref.arc),
    )
    np.testing.assert_allclose(mine.arc.t, ref.arc.t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(mine.arc.x, ref.arc.x, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(mine.arc.j, ref.arc.j)
    np.testing.assert_array_equal(mine.arc.m, ref.arc.m)
    if ref.arc.heading is not None:
        assert mine.arc.heading is not None
        np.testing.assert_allclose(mine.arc.heading, ref.arc.heading, rtol=0, atol=1e-9)
    a, b = mine.to_json_dict(), ref.to_json_dict()
    for key in ("start", "status", "jumps", "steps", "time", "final_distance", "min_clearance"):
        assert a[key] == pytest.approx(b[key], abs=1e-9), key


def test_continuous_time_steps_stay_near_hybridnav_run() -> None:
    """Without control_rate a step is one period dt without event location: the path
    stays within a few steps' displacement of the run's (measured 0.025 m here)."""
    scenario = load_scenario("fig4-19")
    assert scenario.simulation.control_rate is None
    ref = run_scenario(scenario).runs[0]
    sim = Simulation.from_scenario(scenario)
    drive(sim)
    mine = sim.arc()
    gap = max(
        cKDTree(ref.arc.x).query(mine.x)[0].max(), cKDTree(mine.x).query(ref.arc.x)[0].max()
    )
    assert gap < 0.05
    assert sim.j == ref.jumps and sim.t == pytest.approx(ref.time, abs=0.1)


def test_reset_restarts_identically() -> None:
    """Same seeds, same path: the noisy LiDAR is re-seeded by reset()."""
    sim = Simulation.from_scenario("fig4-20")
    assert sim.scenario.sensing.noise_std > 0.0
    for _ in range(40):
        sim.step()
    first = sim.arc()
    mid = (sim.t, sim.j, sim.mode, sim.state.copy())
    drive(sim)
    whole = sim.arc()
    sim.reset()
    assert sim.t == 0.0 and sim.j == 0 and sim.ticks == 0 and sim.status == RUNNING
    assert len(sim.arc()) == 1
    for _ in range(40):
        sim.step()
    assert (sim.t, sim.j, sim.mode) == mid[:3]
    np.testing.assert_array_equal(sim.state, mid[3])
    np.testing.assert_array_equal(sim.arc().x, first.x)
    drive(sim)
    np.testing.assert_array_equal(sim.arc().x, whole.x)
    # another instance of the same start gives the same path too
    other = Simulation.from_scenario("fig4-20")
    drive(other)
    np.testing.assert_array_equal(other.arc().x, whole.x)
    # ... and the noise matters: another seed, another path
    reseeded = replace(sim.scenario, sensing=replace(sim.scenario.sensing, seed=1))
    moved = Simulation(reseeded)
    drive(moved)
    x = moved.arc().x
    assert x.shape != whole.x.shape or not np.array_equal(x, whole.x)


def test_the_state_is_in_the_user_frame(tmp_path: Path) -> None:
    doc = {
        "target": [3.0, -2.0],
        "robot": {"radius": 0.2, "starts": [[-7.0, -2.0], [-6.0, 1.0]], "max_speed": 1.0},
        "obstacles": [{"disk": {"center": [-2.0, -2.0], "radius": 1.5}}],
        "controller": {"type": "hybrid_convex_2d", "safety_margin": 0.1, "gamma": 0.3},
        "simulation": {"t_max": 100.0, "control_rate": 20.0},
    }
    path = tmp_path / "moved.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    sim = Simulation.from_scenario(path, start=1)
    np.testing.assert_allclose(sim.position, [-6.0, 1.0])
    np.testing.assert_allclose(sim.setup.initial_state, [-9.0, 3.0])  # target frame
    assert sim.period == pytest.approx(0.05)
    drive(sim)
    assert sim.reached
    np.testing.assert_allclose(sim.position, [3.0, -2.0], atol=0.05)
    assert sim.result().start == (-6.0, 1.0)


def test_a_run_that_times_out_ends_at_t_max(tmp_path: Path) -> None:
    doc = yaml.safe_load(
        (Path(load_scenario("single-obstacle").source or "")).read_text(encoding="utf-8")
    )
    doc["simulation"] = {"t_max": 1.0, "control_rate": 10.0}
    doc["robot"]["max_speed"] = 0.5  # the loader's rule for a 10 Hz period
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    sim = Simulation.from_scenario(path)
    assert drive(sim) == 10
    assert (sim.status, sim.termination, sim.t) == ("timeout", "t_max", 1.0)
    with pytest.raises(SimulationEnded, match="call reset"):
        sim.step()
    assert sim.run().status == "timeout"  # run() on an ended simulation does nothing more
    sim.reset()
    result = sim.run()
    assert result.status == "timeout" and result.time == 1.0


def test_inputs_are_checked_at_the_edge() -> None:
    scenario = load_scenario("fig4-8-map")
    assert len(scenario.starts) == 2
    Simulation.from_scenario(scenario, start=1)
    with pytest.raises(HybridnavError, match="has 2 starts"):
        Simulation.from_scenario(scenario, start=2)
    with pytest.raises(HybridnavError, match="has 2 starts"):
        Simulation.from_scenario(scenario, start=-1)
    with pytest.raises(HybridnavError, match="an integer"):
        Simulation.from_scenario(scenario, start=1.0)  # type: ignore[arg-type]
    with pytest.raises(HybridnavError, match="an integer"):
        Simulation.from_scenario(scenario, start=True)
    with pytest.raises(ScenarioError):
        Simulation.from_scenario("no-such-scenario")
    with pytest.raises(TypeError, match="Scenario, a shipped"):
        Simulation.from_scenario(42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="loaded Scenario"):
        Simulation("fig3-6")  # type: ignore[arg-type]


def test_figures_of_the_path_so_far(tmp_path: Path) -> None:
    sim = Simulation.from_scenario("fig3-6-map")
    for _ in range(300):
        sim.step()
    fig = sim.figure()
    ax = fig.axes[0]
    paths = [c for c in ax.collections if isinstance(c, LineCollection) and c.get_gid() == "path-0"]
    assert paths, [c.get_gid() for c in ax.collections]
    assert not [ln for ln in ax.lines if (ln.get_gid() or "").startswith("failure")]
    assert "t = 3.00 s" in ax.get_title() and "running" in ax.get_title()
    fig.savefig(tmp_path / "partial.png")
    assert (tmp_path / "partial.png").stat().st_size > 0

    sim3 = Simulation.from_scenario("fig5-3")
    drive(sim3)
    fig3 = sim3.figure()
    assert hasattr(fig3.axes[0], "get_zlim") and "reached" in fig3.axes[0].get_title()
    from hybridnav.viz import new_figure

    flat = new_figure(4, 4).add_subplot()
    with pytest.raises(TypeError, match="3D axes"):
        sim3.plot(flat)


def test_the_own_loop_example(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """examples/own_loop.py as documented in docs/own-loop.md."""
    script = Path(__file__).resolve().parents[1] / "examples" / "own_loop.py"
    monkeypatch.setattr(sys, "argv", [str(script), str(tmp_path)])
    runpy.run_path(str(script), run_name="__main__")
    out = capsys.readouterr().out
    assert "now clockwise avoidance (m = 1)" in out
    assert "\nreached at t = " in out
    assert "after reset() and run(): reached, same end point: True" in out
    for name in ("own-loop-halfway.png", "own-loop.png"):
        assert (tmp_path / name).stat().st_size > 0
