"""write_run_figures: four non-empty PNGs of sensible size, no global matplotlib state."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import matplotlib
import pytest

from hybridnav.viz import region_obstacle, write_run_figures

KINDS = ("trajectory", "distance", "norm", "regions")


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def _check_pngs(paths: list[Path], out: Path, name: str) -> None:
    assert [p.name for p in paths] == [f"{name}-{k}.png" for k in KINDS]
    for p in paths:
        assert p.parent == out
        assert p.stat().st_size > 10_000, p
        w, h = _png_size(p)
        # 150 dpi figures of a few inches: between ~3 and ~17 inches on each side
        assert 450 <= w <= 2600 and 450 <= h <= 2600, (p.name, w, h)


def test_writes_four_pngs_with_fakes(fk, tmp_path, disk_world, params, detour_arc):
    backend = matplotlib.get_backend()
    had_pyplot = "matplotlib.pyplot" in sys.modules
    scenario = fk.FakeScenario("one-disk", (1.0, 2.0), disk_world)
    result = fk.FakeResult([fk.FakeRun(detour_arc, params)])
    out = tmp_path / "nested" / "figs"
    paths = write_run_figures(
        scenario,
        result,
        out,
        controller=fk.OracleController(params),
        perception=fk.DiskPerception(disk_world),
        resolution=80,
    )
    _check_pngs(paths, out, "one-disk")
    assert matplotlib.get_backend() == backend
    assert ("matplotlib.pyplot" in sys.modules) == had_pyplot


def test_region_obstacle_is_the_first_avoided_one(fk, disk_world, params):
    import numpy as np

    xs = np.array([[-1.0, 3.0], [-2.0, 3.5], [-2.5, 3.8], [-3.0, 3.9]])
    arc = fk.make_arc(xs, [0, 0, 1, 1])  # the jump's q_after has k = 0
    assert region_obstacle(disk_world, [fk.FakeRun(arc, params)]) == 0
    # without k in the state: the obstacle nearest the jump point, here the disk at (-3, 4)
    ev = arc.jumps[0]
    bare = type(arc)(
        t=arc.t,
        j=arc.j,
        x=arc.x,
        u=arc.u,
        m=arc.m,
        q=arc.q,
        clearance=arc.clearance,
        jumps=(type(ev)(ev.index, ev.t, ev.j, ev.x, None, None),),
    )
    assert region_obstacle(disk_world, [bare]) == 1
    no_jump = fk.make_arc(xs, [0, 0, 0, 0])
    assert region_obstacle(disk_world, [no_jump]) == 0


def test_no_obstacles_still_writes_four_files(fk, tmp_path, params, detour_arc):
    scenario = fk.FakeScenario("empty", (0.0, 0.0), fk.FakeWorld(obstacles=()))
    result = fk.FakeResult([fk.FakeRun(detour_arc, params)])
    paths = write_run_figures(scenario, result, tmp_path, controller=object(), perception=object())
    assert all(p.exists() and p.stat().st_size > 1000 for p in paths)


def test_empty_result_is_refused(fk, tmp_path, disk_world):
    with pytest.raises(ValueError):
        write_run_figures(fk.FakeScenario("x", (0.0, 0.0), disk_world), fk.FakeResult([]), tmp_path)


def test_real_scenario_end_to_end(tmp_path):
    scenario_mod = pytest.importorskip("hybridnav.scenario", exc_type=ImportError)
    runner = pytest.importorskip("hybridnav.runner", exc_type=ImportError)
    scenario = scenario_mod.load_scenario("single-obstacle")
    result = runner.run_scenario(scenario)
    paths = write_run_figures(scenario, result, tmp_path)  # real controller and perception
    _check_pngs(paths, tmp_path, scenario.name)


def test_the_family_chooses_the_figures(fk, tmp_path, disk_world, detour_arc):
    from hybridnav.control.baselines.families import APFParams
    from hybridnav.control.registry import family

    apf = APFParams(r=0.3, rs=0.1, k_att=1.0, k_rep=0.5, rho0=0.5)
    result = fk.FakeResult([fk.FakeRun(detour_arc, apf)])
    # a baseline family declares its own figures: the paths and ‖x‖, no layers or regions
    assert family("apf").figures == "hybridnav.viz.comparison:write_baseline_figures"
    scenario = fk.FakeScenario("apf-run", (0.0, 0.0), disk_world, controller_type="apf")
    paths = write_run_figures(scenario, result, tmp_path / "apf")
    assert [p.name for p in paths] == ["apf-run-trajectory.png", "apf-run-norm.png"]
    # a writer without a region map refuses a controller for one
    with pytest.raises(TypeError):
        write_run_figures(scenario, result, tmp_path / "apf", controller=object())


def test_common_figures_of_a_family_that_declares_none(fk, tmp_path, disk_world, detour_arc):
    from hybridnav.viz.figures import write_common_figures

    # the parameters of such a family may have no band: only the scenario's r and rs are read
    scenario = fk.FakeScenario("plain", (1.0, 2.0), disk_world, radius=0.25, safety_margin=0.05)
    result = fk.FakeResult([fk.FakeRun(detour_arc, params=None)])
    paths = write_common_figures(scenario, result, tmp_path)
    assert [p.name for p in paths] == [f"plain-{k}.png" for k in ("trajectory", "distance", "norm")]
    assert all(p.stat().st_size > 10_000 for p in paths)
    assert not (tmp_path / "plain-regions.png").exists()
