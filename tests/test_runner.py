"""Running the chapter-3 closed loop: statuses, the Zeno set, the INTERFACE.md result."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hybridnav.control.convex2d import Convex2DParams
from hybridnav.geometry import Disk
from hybridnav.runner import ScenarioResult, run_start
from hybridnav.world import World

# A point of M (3.31): x = (−4, 0) lies on ∂D_ra of the disk and on its gate G_1, with
# every quantity exact in binary: Π = (−4, −0.5), d = ra = 0.5, xᵀ(x − Π) = 0 and
# d(Ls(x, 0), O) = ra.  There ξ is in J_0 (closure of R_f) and, after M(x) = 1, in J_1
# (back region) and outside F_1: jump priority without a dwell time chatters for ever.
ZENO_WORLD = World((Disk((-4.0, -1.5), 1.0),))
ZENO_X0 = (-4.0, 0.0)


def zeno_params(dwell: float | None) -> Convex2DParams:
    return Convex2DParams(
        r=0.3, rs=0.2, gamma=0.4, gamma_s=0.2, gamma_a=0.1, kappa=0.2, s=(-1.0, 0.0),
        dwell_time=dwell,
    )


def test_zeno_point_without_dwell_time_ends_as_zeno() -> None:
    run = run_start(ZENO_WORLD, zeno_params(0.0), ZENO_X0, t_max=50.0)
    assert run.status == "zeno"
    assert run.time == 0.0
    assert [e.q_after.m for e in run.arc.jumps[:4]] == [1, 0, 1, 0]


def test_dwell_time_lets_the_zeno_point_flow_away() -> None:
    """Remark 3.2: a dwell time forces the solution to leave M through the flow."""
    run = run_start(ZENO_WORLD, zeno_params(None), ZENO_X0, t_max=100.0)
    assert run.status == "reached"
    assert run.jumps == 2
    assert run.min_clearance >= 0.2 - 1e-9


def test_status_timeout_and_collision() -> None:
    world = World((Disk((-5.0, 0.0), 1.0),))
    p = Convex2DParams(0.3, 0.1, 0.4, 0.2, 0.1, 0.2, (0.0, -1.0))
    run = run_start(world, p, (-10.0, 0.0), t_max=1.0)
    assert run.status == "timeout" and not run.reached
    assert run.time == pytest.approx(1.0)
    # start inside the obstacle: the monitor stops at once with a negative clearance
    run = run_start(world, p, (-5.0, 0.5), t_max=1.0)
    assert run.status == "collision" and run.collided and run.min_clearance < 0


def test_run_metrics_and_json_shape() -> None:
    world = World((Disk((-5.0, 0.0), 1.0),))
    p = Convex2DParams(0.3, 0.1, 0.4, 0.2, 0.1, 0.2, (0.0, -1.0))
    run = run_start(world, p, (-10.0, 0.0), t_max=200.0, offset=(3.0, -2.0))
    assert run.status == "reached"
    assert run.start == (-7.0, -2.0)  # reported in the user frame
    assert run.jumps == 2
    assert run.final_distance <= 0.05
    assert 10.0 < run.path_length < 10.0 + math.pi * 1.6
    assert run.min_clearance >= 0.1 - 1e-6
    res = ScenarioResult("demo", (run,))
    d = json.loads(json.dumps(res.to_json_dict()))
    assert set(d) == {"scenario", "all_reached", "any_collision", "min_clearance", "runs"}
    assert set(d["runs"][0]) == {
        "start", "status", "reached", "collided", "final_distance", "min_clearance",
        "time", "jumps", "path_length", "steps", "wall_time_s", "termination",
    }
    assert d["runs"][0]["termination"] == "reached"
    assert d["all_reached"] is True and d["any_collision"] is False
    assert res.all_ok


def test_avoidance_keeps_between_the_layers() -> None:
    """In avoidance the robot settles between the γa and γs layers (the blend of (3.4a))."""
    world = World((Disk((-5.0, 0.0), 1.0),))
    p = Convex2DParams(0.3, 0.1, 0.4, 0.2, 0.1, 0.2, (0.0, -1.0))
    arc = run_start(world, p, (-10.0, 0.0), t_max=200.0).arc
    avoiding = arc.m != 0
    rho = arc.clearance[avoiding] + p.r - p.ra
    assert rho.max() <= p.gamma_s + 1e-6
    assert rho.min() >= 0.0
    # clockwise (m = 1) round a disk on the x-axis: the robot passes above it
    assert np.all(arc.x[avoiding, 1] >= -1e-9)
