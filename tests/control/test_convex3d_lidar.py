"""Chapter 5 from a 3D range sensor (§5.6, Algorithm 5): the same controller on clouds.

Runs use the sampled-data model, as a robot does: one cloud and one control update per
tick, u held in between (25 Hz, speed ≤ 1 m/s; ``sampled_data_check`` accepts every
drawn world).  The sensor is the thesis's range, Rs = 1 m, on a coarse 4° × 4° grid
(46 × 90 beams) so that the property runs stay fast.  The worlds come from the same
generator as the map-based property tests (mixed polytopes, boxes, spheres, ellipsoids,
obstacles put on the straight path to the target, a bounded box workspace for every
third seed).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from hybridnav.assembly import perception_for
from hybridnav.campaign.worlds3d import random_convex_world_3d, random_free_points_3d
from hybridnav.control.convex3d import Convex3DParams, sampled_data_check
from hybridnav.control.registry import family
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.perception.scan3d import ScanPerception3D, SimulatedScanPerception3D
from hybridnav.runner import RunResult, run_family_start, run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.sensors.lidar3d import Lidar3D
from hybridnav.world import World

N_WORLDS = 600
"""Sensor-based runs on this many generated worlds (≈ 30 s on one core: runs of a few
hundred ticks, ~150 µs per tick for the cloud and its perception)."""
EXTENT = 6.0
RATE = 25.0
MAX_SPEED = 1.0
RESOLUTION_DEG = 4.0
SENSING_RANGE = 1.0

PLANE_TOL = 1e-9
"""|aᵀx| ≤ PLANE_TOL·(1 + ‖x‖) in avoidance: u = κr v(x, a) is ⟂ a whatever Π the scan
reports (v = [ηI + (1 − |η|)R(a)]P(a)xπ), so only rounding moves x off P(h, a)."""


def sampling_tolerance(params: Convex3DParams) -> float:
    """How far the robot may enter D_ra: 1 mm, the promise of docs/sensor-safety.md.

    The scan's landing test reads the landing bound of ScanPerception3D (the raw minimum
    less the cloud's spacing, dropped beams and noise at each return ahead), so it lands
    wherever the true straight path may meet D_ra; before it, the raw minimum let the
    robot follow a path passing up to a beam spacing inside D_ra beside an edge between
    beams (cert-ch5-lidar: 9 runs in 10,000, up to 7.9 mm;
    tests/control/test_convex3d_lidar_edges.py)."""
    del params
    return 1e-3


def draw(seed: int) -> tuple[World, float, float, np.ndarray, np.random.Generator]:
    """A world, r, γ, a start in W_ra and the seed's generator (for the gains)."""
    rng = np.random.default_rng(20_000 + seed)
    r = float(rng.choice([0.0, 0.1, 0.2, 0.3]))
    rs = 0.1
    gamma = float(rng.uniform(0.25, 0.5))  # ra + γ ≤ 0.9 < Rs = 1 (§5.6)
    sep = 2.0 * (r + rs + gamma) + 0.3
    u = rng.normal(size=3)
    aim = EXTENT * rng.uniform(0.7, 0.85) * u / np.linalg.norm(u)
    world = random_convex_world_3d(
        rng,
        n_obstacles=int(rng.integers(3, 10)),
        extent=EXTENT,
        size=(0.4, 1.8),
        min_separation=sep,
        target_clearance=r + rs + gamma + 0.3,
        blocking=aim.tolist(),
        n_blocking=int(rng.integers(2, 4)),
        workspace="box" if seed % 3 == 0 else None,
    )
    start = aim if world.clearance(aim) >= r + rs + 1e-3 else None
    if start is None or seed % 10 == 0:
        start = random_free_points_3d(rng, world, 1, EXTENT * 0.95, r + rs)[0]
    return world, r, gamma, start, rng


def lidar_run(seed: int) -> tuple[RunResult, World]:
    world, r, gamma, start, rng = draw(seed)
    fam = family("hybrid_convex_3d")
    overrides: dict[str, float] = {"gamma": gamma}
    if seed % 2:
        overrides["kappa_s"] = float(rng.uniform(0.5, 1.5))
        overrides["kappa_r"] = float(rng.uniform(0.5, 1.5))
    x0 = start.tolist()
    params = fam.params_for_start(world, r, 0.1, overrides, x0)
    sampled_data_check(params, world, [x0], RATE, MAX_SPEED)
    lidar = Lidar3D(SENSING_RANGE, RESOLUTION_DEG, RESOLUTION_DEG)
    perception = SimulatedScanPerception3D(
        world,
        lidar,
        ScanPerception3D(params.r, params.rs, params.gamma),
        np.random.default_rng(seed),
    )
    res = run_family_start(
        fam,
        world,
        params,
        x0,
        t_max=300.0,
        dt=1.0 / RATE,
        max_speed=MAX_SPEED,
        perception=perception,
        control_rate=RATE,
    )
    return res, world


def avoidance_phases(res: RunResult) -> list[tuple[int, int]]:
    """(first row, last row) of every flow in m = 1."""
    arc = res.arc
    out = []
    for i, e in enumerate(arc.jumps):
        if e.q_after.m != 1:
            continue
        first = e.index + 1
        last = arc.jumps[i + 1].index if i + 1 < len(arc.jumps) else len(arc) - 1
        out.append((first, last))
    return out


def check_run(res: RunResult, world: World, label: Any) -> None:
    p: Convex3DParams = res.params
    arc = res.arc
    # Theorem 5.1 (ii)–(iii) from the scan: convergence, finitely many jumps
    assert res.status == "reached", (label, res.status, res.final_distance)
    assert res.jumps < 60 and np.isfinite(arc.t[-1]), label
    # safety on the true geometry: no collision, and rs eaten into by at most the
    # sampling tolerance
    assert res.min_clearance >= 0.0, (label, res.min_clearance)
    assert res.min_clearance >= p.rs - sampling_tolerance(p), (label, res.min_clearance)
    # modes alternate 0 → 1 → 0 …
    for i, e in enumerate(arc.jumps):
        assert e.q_after.m == (1 if i % 2 == 0 else 0), label
    exact = MapPerception3D(world)
    for first, last in avoidance_phases(res):
        q = arc.q[first]
        a = np.array(q.a)
        xs = arc.x[first : last + 1]
        # Lemma D.1: the robot stays in the plane P(h, a) through the target
        assert abs(float(np.array(q.h) @ a)) <= PLANE_TOL * (1.0 + float(np.linalg.norm(q.h)))
        off = np.abs(xs @ a)
        assert np.all(off <= PLANE_TOL * (1.0 + np.linalg.norm(xs, axis=1))), label
        # ... near one obstacle, and never in the workspace's band, where the scan's
        # J_1 differs from the map's (d0 = inf, see ScanPerception3D)
        obs = [exact.observe(x) for x in xs]
        assert len({o.k for o in obs}) == 1, label
        assert all(o.d0 > p.ra + p.gamma for o in obs), label


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(N_WORLDS))
def test_lidar_runs_reach_the_target_safely(seed: int) -> None:
    res, world = lidar_run(seed)
    check_run(res, world, seed)


def test_the_worlds_make_the_runs_avoid_and_include_workspaces() -> None:
    """The properties prove something: most runs avoid an obstacle, some in a box W."""
    avoided = bounded = 0
    for seed in range(12):
        res, world = lidar_run(seed)
        check_run(res, world, seed)
        avoided += res.jumps > 0
        bounded += world.workspace is not None
    assert avoided >= 8 and bounded >= 4


# -- one end-to-end scenario -------------------------------------------------------------------


SCENARIO: dict[str, Any] = {
    "name": "lidar3d",
    "description": "Two obstacles on the way, a box workspace, a 4° × 4° range sensor.",
    "dimension": 3,
    "target": [0.5, 0.0, 0.0],
    "robot": {
        "radius": 0.15,
        "starts": [[-5.5, 0.3, 0.2], [0.8, 6.0, -0.4]],
        "max_speed": 1.0,
    },
    "workspace": {"box": {"min": [-8, -8, -8], "max": [8, 8, 8]}},
    "obstacles": [
        {"sphere": {"center": [-2.5, 0.0, 0.0], "radius": 1.0}},
        {"box": {"min": [-0.3, 2.5, -0.8], "max": [1.3, 3.5, 0.8]}},
    ],
    "controller": {
        "type": "hybrid_convex_3d",
        "safety_margin": 0.1,
        "gamma": 0.4,
        "kappa_s": 1.0,
        "kappa_r": 1.0,
    },
    "sensing": {"type": "lidar", "range": 1.0, "resolution_deg": 4, "elevation_resolution_deg": 4},
    "simulation": {"t_max": 100.0, "dt": 0.04, "control_rate": 25.0},
}


def test_a_3d_lidar_scenario_loads_and_runs(tmp_path: Path) -> None:
    path = tmp_path / "lidar3d.yaml"
    path.write_text(yaml.safe_dump(SCENARIO), encoding="utf-8")
    sc = load_scenario(path)
    assert sc.dimension == 3 and sc.sensing.type == "lidar"
    assert sc.sensing.resolution_deg == 4 and sc.sensing.elevation_resolution_deg == 4
    fam = family(sc.controller_type)
    params = fam.params_for_start(sc.world, sc.radius, sc.safety_margin, {}, sc.starts_centered[0])
    per = perception_for(sc, params, 0)
    assert isinstance(per, SimulatedScanPerception3D)
    assert (per.lidar.n_elevation, per.lidar.n_azimuth) == (46, 90)  # type: ignore[attr-defined]
    result = run_scenario(sc)
    assert result.all_ok, [r.to_json_dict() for r in result.runs]
    assert all(r.jumps >= 2 for r in result.runs)  # both starts avoid an obstacle
    assert result.min_clearance >= 0.1 - 0.02


def test_3d_lidar_defaults_and_rules(tmp_path: Path) -> None:
    """resolution_deg / elevation_resolution_deg default to 2°; Rs > ra + γ is enforced."""
    from hybridnav.errors import ScenarioError

    doc = yaml.safe_load(yaml.safe_dump(SCENARIO))
    doc["sensing"] = {"type": "lidar", "range": 1.0}
    path = tmp_path / "defaults.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    sc = load_scenario(path)
    fam = family(sc.controller_type)
    params = fam.params_for_start(sc.world, sc.radius, sc.safety_margin, {}, sc.starts_centered[0])
    lidar = perception_for(sc, params, 0).lidar  # type: ignore[union-attr]
    assert (lidar.n_elevation, lidar.n_azimuth) == (91, 180)
    doc["sensing"] = {"type": "lidar", "range": 0.6, "resolution_deg": 4}  # ra + γ = 0.65
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.key == "sensing.range" and "ra + γ" in err.value.rule
