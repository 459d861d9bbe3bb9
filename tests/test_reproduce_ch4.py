"""The chapter-4 scenarios and the extra figures of `reproduce chapter4`."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from hybridnav.cli import main
from hybridnav.reproduce.chapter4 import (
    EXTRA_FIGURES,
    APFSettings,
    apf_comparison_figure,
    apf_runs,
    reshaping_figure,
)
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.viz.nonconvex import hit_points

CHAPTER4 = [
    "fig4-16-map",
    "fig4-16",
    "fig4-7-map",
    "fig4-8-map",
    "fig4-18-map",
    "fig4-18",
    "fig4-19",
    "u-trap",
]


def test_fig4_19_world_is_refused_map_based_and_accepted_from_a_lidar() -> None:
    """Assumption 4.2 fails in the Fig. 4.19 world: the map-based controller (Lemma 4.1)
    refuses it with that reason; from a LiDAR the virtual ring takes over."""
    from hybridnav.errors import ScenarioError
    from hybridnav.scenario import parse_scenario, shipped_scenario_path

    path = shipped_scenario_path("fig4-19")
    assert path is not None
    text = path.read_text()
    assert load_scenario("fig4-19").sensing.type == "lidar"
    head, _, _ = text.partition("sensing:")
    tail = text.split("simulation:", 1)[1]
    with pytest.raises(ScenarioError, match=r"Assumption 4\.2 fails"):
        parse_scenario(head + "sensing:\n  type: map\nsimulation:" + tail, "fig4-19-map.yaml")
    forced = text.replace("  epsilon: 0.1\n", "  epsilon: 0.1\n  require_assumption_4_2: true\n")
    with pytest.raises(ScenarioError, match=r"Assumption 4\.2 fails"):
        parse_scenario(forced, "fig4-19-strict.yaml")


def test_fig4_19_crosses_the_gap_in_avoidance_with_the_ring_wedged() -> None:
    """Fig. 4.19 / §4.6.2: O1 and O2 are closer than 2α, the reshaping (4.4) leaves them
    two modified obstacles, and from a LiDAR the robot moves across the gap between them
    in obstacle-avoidance mode, the virtual ring touching both (its projection is onto
    the arc Y (4.41), unique), then reaches the target without collision.

    The gap is defined from the geometry alone: the points within α of both O1 and O2.
    The ring's state at each sample is recomputed from the scan the controller saw there.
    """
    import shapely

    from hybridnav.assembly import perception_for
    from hybridnav.control.nonconvex2d import reshaped_world
    from hybridnav.perception.ring2d import RingScanPerception, ring_center
    from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception

    scenario = load_scenario("fig4-19")
    o1, o2 = (shapely.Polygon(o.vertices) for o in scenario.world.obstacles)
    alpha = scenario.controller_params["alpha"]
    assert o1.distance(o2) < 2.0 * alpha
    assert len(reshaped_world(scenario.world, alpha).obstacles) == 2  # O^M_W not connected

    result = run_scenario(scenario)
    assert result.all_reached and not result.any_collision
    run = result.runs[0]
    p = run.params
    assert run.min_clearance >= p.rs - 1e-3 * p.alpha
    per = perception_for(scenario, p, 0)
    assert isinstance(per, SimulatedScanPerception)
    ring = per.perception
    assert isinstance(ring, RingScanPerception)
    assert math.isclose(ring.vr, p.ra + p.gamma)  # (4.40)

    in_gap = [
        (x, int(m))
        for x, m in zip(run.arc.x, run.arc.m, strict=True)
        if o1.distance(shapely.Point(x)) < alpha and o2.distance(shapely.Point(x)) < alpha
    ]
    assert len(in_gap) >= 20, len(in_gap)
    # the whole passage of the gap is made in obstacle-avoidance mode, in one direction
    assert {m for _, m in in_gap} == {p.direction}
    raw = ScanPerception(p.r, p.rs, p.gamma)  # Π(x, O_W) from the scan, without the ring
    wedged = []
    ring_pi = []
    raw_pi = []
    for x, _ in in_gap:
        obs = per.observe(x)
        scan = per.last_scan
        assert scan is not None
        c, contacts, _ = ring_center(
            scan, x, ring.vr, tolerance=ring.tie, ranges=ring.smoothed(scan)
        )
        if contacts == 2:
            wedged.append(c)
        ring_pi.append((obs.px, obs.py))
        r = raw.observe_scan(scan, x)
        raw_pi.append((r.px, r.py))
    assert len(wedged) >= 5, len(wedged)
    # Assumption 4.2 fails here: across the gap the closest point of O_W jumps from O1 to
    # O2 between two samples 1 cm apart; the projection the controller uses (onto the
    # ring's arc Y where it is wedged) moves along without a jump
    raw_step = np.linalg.norm(np.diff(np.array(raw_pi), axis=0), axis=1).max()
    ring_step = np.linalg.norm(np.diff(np.array(ring_pi), axis=0), axis=1).max()
    assert raw_step > 0.8 * o1.distance(o2), raw_step
    assert ring_step < 0.2, ring_step
    # wedged between the two: the ring ∂B_vr(c) touches O1 and O2 (up to the beam spacing)
    for c in wedged:
        pt = shapely.Point(c)
        assert abs(o1.distance(pt) - ring.vr) < 0.02 and abs(o2.distance(pt) - ring.vr) < 0.02
    d1 = [o1.distance(shapely.Point(x)) for x, _ in in_gap]
    d2 = [o2.distance(shapely.Point(x)) for x, _ in in_gap]
    assert d1[0] < d2[0] and d1[-1] > d2[-1]  # it crossed from O1's side to O2's


@pytest.mark.slow
@pytest.mark.parametrize("name", CHAPTER4)
def test_scenario_passes_check(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", name]) == 0
    out = capsys.readouterr().out
    assert f"{name}: valid" in out and "hybrid_nonconvex_2d" in out


@pytest.mark.slow
@pytest.mark.parametrize("name", CHAPTER4)
def test_every_run_reaches_without_collision(name: str) -> None:
    scenario = load_scenario(name)
    result = run_scenario(scenario)
    assert result.all_reached and not result.any_collision
    for run in result.runs:
        eps = run.params.epsilon
        norms = [math.hypot(*h.h) for h in hit_points(run)]
        # Theorem 4.1's mechanism: each hit point ε closer to the target than the last
        assert all(b <= a - eps for a, b in itertools.pairwise(norms)), norms
        # the centre keeps ra from the true obstacles (the modified ones enclose them)
        assert run.min_clearance >= run.params.rs - 1e-3 * run.params.alpha
    if name in ("fig4-16-map", "fig4-16"):
        assert 4 <= len(hit_points(result.runs[0])) <= 6
    if name in ("fig4-18-map", "fig4-18"):
        assert len(result.runs) == 10 and result.runs[0].params.r == 0.0


def test_extra_figures_are_listed() -> None:
    assert set(EXTRA_FIGURES) == {"reshaping", "virtual_ring", "apf_comparison"}


def test_potential_field_stalls_in_the_u_trap(tmp_path: Path) -> None:
    scenario = load_scenario("u-trap")
    result = run_scenario(scenario)
    assert result.all_reached
    runs, apf = apf_runs(scenario, result.runs[0].params)
    assert apf.k_att == result.runs[0].params.kappa_s  # the same pull to the target
    for r in runs:
        assert r.status == "stalled"
        assert r.min_clearance > 0.0
        x1, x2 = r.arc.x[-1]
        assert -5.0 < x1 < -2.2 and abs(x2) < 1.8  # stuck inside the U
        assert r.final_distance > 2.0
    # a weaker pull does not get it out either
    weak, _ = apf_runs(scenario, result.runs[0].params, APFSettings(k_att=0.2, t_max=30.0))
    assert all(r.status != "reached" for r in weak)
    paths, info = apf_comparison_figure(scenario, result, tmp_path)
    assert [p.name for p in paths] == ["u-trap-apf-comparison.png"]
    assert paths[0].stat().st_size > 20_000
    assert [b["status"] for b in info["baseline_runs"]] == ["stalled"] * len(runs)
    np.testing.assert_allclose(
        [b["start"] for b in info["baseline_runs"]], [list(s) for s in scenario.starts]
    )


def test_reshaping_figure_reports_the_areas(tmp_path: Path) -> None:
    scenario = load_scenario("fig4-16-map")
    result = run_scenario(scenario)
    paths, info = reshaping_figure(scenario, result, tmp_path)
    assert paths[0].name == "fig4-16-map-reshaping.png" and paths[0].stat().st_size > 10_000
    assert 0.0 < info["added_by_reshaping"] < info["added_by_convex_hulls"]
