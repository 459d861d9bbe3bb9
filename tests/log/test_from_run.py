"""MCAP logs of simulated runs (``hybridnav run --mcap``), read back with rosbags."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip(
    "mcap_ros2.writer", reason="the 'log' extra is not installed (pip install 'hybridnav[log]')",
    exc_type=ImportError,
)
pytest.importorskip(
    "rosbags", reason="the 'log' extra is not installed (pip install 'hybridnav[log]')",
    exc_type=ImportError,
)

from rosbags.highlevel import AnyReader

from hybridnav.cli import main
from hybridnav.log.from_run import run_samples, write_scenario_mcap
from hybridnav.runner import run_scenario
from hybridnav.scenario import load_scenario
from hybridnav.sensors.lidar2d import Lidar2D

TWO_STARTS = """
name: two-starts
target: [1.0, 2.0]
robot:
  radius: 0.2
  starts: [[-3.0, 2.0], [1.0, -2.0]]
obstacles:
  - disk: {center: [-1.0, 2.0], radius: 0.6}
controller:
  type: hybrid_convex_2d
  safety_margin: 0.1
  gamma: 0.3
  kappa: 0.5
simulation:
  t_max: 60.0
"""


def _read(path: Path) -> dict[str, list]:
    out: dict[str, list] = {}
    with AnyReader([path]) as reader:
        for c, t, raw in reader.messages():
            out.setdefault(c.topic, []).append((t, reader.deserialize(raw, c.msgtype)))
    return out


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def test_a_lidar_run_logs_every_topic_and_the_arc(tmp_path):
    scenario = load_scenario("fig4-19")
    result = run_scenario(scenario)
    run = result.runs[0]
    path = tmp_path / "fig4-19.mcap"
    counts = write_scenario_mcap(path, scenario, result, odom_rate=10.0, scan_rate=2.0)
    msgs = _read(path)
    assert {k: len(v) for k, v in msgs.items()} == counts
    assert set(msgs) == {"/scan", "/odom", "/tf", "/cmd_vel", "/hybridnav/mode",
                         "/hybridnav/hit_point", "/hybridnav/state"}
    arc = run.arc
    rows = run_samples(arc, 10.0)
    assert counts["/odom"] == len(rows)
    # poses are the arc's, in the user's frame, at the arc's times
    for (t, odom), i in zip(msgs["/odom"], rows, strict=True):
        assert t == round(float(arc.t[i]) * 1e9)
        p = odom.pose.pose.position
        assert (p.x, p.y) == pytest.approx(tuple(arc.x[i] + np.asarray(scenario.target)))
    # the modes are the arc's, every jump included
    modes = [m.data for _, m in msgs["/hybridnav/mode"]]
    assert modes == [int(arc.m[i]) for i in rows]
    assert set(modes) >= {0, 1} or set(modes) >= {0, -1}
    switches = sum(1 for a, b in itertools.pairwise(modes) if a != b)
    assert switches == len(arc.jumps)
    # the hit point is published while it is set, and is the state's
    first_h = next(i for i in rows if math.isfinite(arc.q[i].hit_point[0]))
    assert counts["/hybridnav/hit_point"] == sum(1 for i in rows if i >= first_h)
    state = json.loads(msgs["/hybridnav/state"][-1][1].data)
    assert state["controller"] == "hybrid_nonconvex_2d"
    assert state["hit_point"] == pytest.approx(list(arc.q[rows[-1]].hit_point))
    # scans: 2 Hz, synthesised by the scenario's LiDAR at the logged pose
    assert counts["/scan"] == math.floor(float(arc.t[-1]) * 2.0) + 1
    sens = scenario.sensing
    lidar = Lidar2D(range=sens.range, resolution_deg=sens.resolution_deg)
    t0, s0 = msgs["/scan"][0]
    assert t0 == 0
    heading0 = _yaw(msgs["/odom"][0][1].pose.pose.orientation)  # the direction of motion
    want = lidar.scan(scenario.world.scene, arc.x[0], heading=heading0).ranges
    want = want.astype(np.float32)
    got = np.asarray(s0.ranges)
    assert np.array_equal(np.isinf(got), np.isinf(want))
    assert np.array_equal(got[np.isfinite(got)], want[np.isfinite(want)])
    assert s0.range_max == pytest.approx(sens.range)
    # the last pose is at the target
    last = msgs["/odom"][-1][1].pose.pose.position
    assert math.hypot(last.x, last.y) <= scenario.simulation.goal_tolerance + 1e-9


def test_a_point_robot_heads_where_it_moves(tmp_path):
    f = tmp_path / "two.yaml"
    f.write_text(TWO_STARTS)
    scenario = load_scenario(f)
    result = run_scenario(scenario)
    path = tmp_path / "two.mcap"
    counts = write_scenario_mcap(path, scenario, result, odom_rate=5.0, scan_rate=None)
    msgs = _read(path)
    assert "/start_0/scan" not in msgs and "/start_1/odom" in msgs
    assert {k: len(v) for k, v in msgs.items()} == counts
    odoms = [m for _, m in msgs["/start_0/odom"]]
    assert odoms[0].child_frame_id == "start_0/base_link"
    p0 = odoms[0].pose.pose.position
    assert (p0.x, p0.y) == pytest.approx((-3.0, 2.0))
    # heading: the direction of motion at the row; ν: the speed along it
    arc = result.runs[0].arc
    rows = run_samples(arc, 5.0)
    assert len(odoms) == len(rows)
    for odom, i in zip(odoms, rows, strict=True):
        step = arc.x[i + 1] - arc.x[i] if i + 1 < len(arc) else None
        if step is None or arc.t[i + 1] == arc.t[i]:
            continue  # a jump or the end: the previous row's
        dt = float(arc.t[i + 1] - arc.t[i])
        yaw = _yaw(odom.pose.pose.orientation)
        assert abs(math.remainder(yaw - math.atan2(step[1], step[0]), 2 * math.pi)) < 1e-9
        assert odom.twist.twist.linear.x == pytest.approx(float(np.linalg.norm(step)) / dt)
    assert odoms[0].twist.twist.linear.x == pytest.approx(0.5 * 4.0, rel=0.01)  # κ‖x‖ (3.4a)


UNICYCLE = """
name: unicycle-wall
robot:
  radius: 0.105
  start: [-1.4, 0.05]
  model: unicycle
  heading_deg: 30.0
obstacles:
  - polygon: [[-0.9, -0.3], [-0.7, -0.3], [-0.7, 0.35], [-0.9, 0.35]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.03
  alpha: 0.3
  epsilon: 0.1
  kappa_s: 1.0
  kappa_r: 0.15
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
simulation:
  t_max: 60.0
  control_rate: 10
"""


def test_a_unicycle_run_logs_its_heading_and_inputs(tmp_path):
    f = tmp_path / "uni.yaml"
    f.write_text(UNICYCLE)
    scenario = load_scenario(f)
    result = run_scenario(scenario)
    arc = result.runs[0].arc
    if getattr(arc, "heading", None) is None:
        pytest.skip("this version's unicycle runs do not record the heading")
    path = tmp_path / "uni.mcap"
    write_scenario_mcap(path, scenario, result, odom_rate=10.0, scan_rate=1.0)
    msgs = _read(path)
    rows = run_samples(arc, 10.0)
    odoms = [m for _, m in msgs["/odom"]]
    cmds = [m for _, m in msgs["/cmd_vel"]]
    assert _yaw(odoms[0].pose.pose.orientation) == pytest.approx(math.radians(30.0))
    for odom, cmd, i in zip(odoms, cmds, rows, strict=True):
        assert math.remainder(_yaw(odom.pose.pose.orientation) - arc.heading[i],
                              2 * math.pi) == pytest.approx(0.0, abs=1e-9)
        assert (cmd.linear.x, cmd.angular.z) == pytest.approx(tuple(arc.u[i]))
        assert odom.twist.twist.linear.x == cmd.linear.x


def test_hybridnav_run_writes_the_mcap_file(tmp_path, capsys):
    out = tmp_path / "run.mcap"
    code = main(["run", "fig4-19", "--mcap", str(out), "--quiet"])
    assert code == 0
    assert f"wrote {out}" in capsys.readouterr().out
    msgs = _read(out)
    assert len(msgs["/scan"]) > 10 and len(msgs["/odom"]) > 50


def test_hybridnav_run_refuses_mcap_for_3d(tmp_path, capsys):
    code = main(["run", "fig5-3", "--mcap", str(tmp_path / "x.mcap"), "--quiet"])
    assert code == 2
    assert "--mcap" in capsys.readouterr().err
    assert not (tmp_path / "x.mcap").exists()
