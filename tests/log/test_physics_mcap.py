"""MCAP logs of physics runs (``hybridnav sim --mcap``), read back with rosbags and mcap."""

from __future__ import annotations

import json
import math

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
pytest.importorskip(
    "mujoco", reason="the 'sim' extra is not installed (pip install 'hybridnav[sim]')",
    exc_type=ImportError,
)

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from hybridnav.cli import main
from hybridnav.log.from_run import write_physics_mcap
from hybridnav.scenario import load_scenario
from hybridnav.sim.runner import run_physics_scenario

# a wall between start and target; the target away from the origin, so the frame shift
# back to the user's coordinates is checked
WALL = """
name: physics-wall
target: [1.0, 2.0]
robot:
  radius: 0.105
  start: [-0.4, 2.05]
  model: unicycle
  heading_deg: 30.0
obstacles:
  - polygon: [[0.1, 1.7], [0.3, 1.7], [0.3, 2.35], [0.1, 2.35]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.03
  alpha: 0.3
  gamma: 0.16
  gamma_s: 0.12
  epsilon: 0.1
  kappa_s: 1.0
  kappa_r: 0.15
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
  noise_std: 0.01
simulation:
  t_max: 60.0
  control_rate: 5
"""

TOPICS = {"/scan", "/odom", "/tf", "/cmd_vel", "/hybridnav/mode", "/hybridnav/hit_point",
          "/hybridnav/state"}


@pytest.fixture(scope="module")
def physics(tmp_path_factory):
    d = tmp_path_factory.mktemp("physics")
    f = d / "wall.yaml"
    f.write_text(WALL)
    scenario = load_scenario(f)
    result = run_physics_scenario(scenario)
    path = d / "wall.mcap"
    counts = write_physics_mcap(path, scenario, result)
    return scenario, result, path, counts


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def test_a_physics_run_logs_what_the_robot_exchanged(physics):
    scenario, result, path, counts = physics
    run = result.runs[0]
    assert run.reached and run.contacts == 0
    msgs: dict[str, list] = {}
    with AnyReader([path]) as reader:
        for c, t, raw in reader.messages():
            msgs.setdefault(c.topic, []).append((t, reader.deserialize(raw, c.msgtype)))
    assert set(msgs) == TOPICS
    assert {k: len(v) for k, v in msgs.items()} == counts
    recs = run.records
    assert len(msgs["/scan"]) == len(recs) == len(msgs["/cmd_vel"]) > 20
    off = np.asarray(scenario.target)
    # the scans are the ones the controller read, at the update times
    for (t, s), rec in zip(msgs["/scan"], recs, strict=True):
        assert t == round(rec.t * 1e9)
        got = np.asarray(s.ranges)
        want = rec.scan.ranges.astype(np.float32)
        assert np.array_equal(np.isinf(got), np.isinf(want))
        assert np.array_equal(got[np.isfinite(got)], want[np.isfinite(want)])
    # the commands are the ones sent to the wheels
    for (_, c), rec in zip(msgs["/cmd_vel"], recs, strict=True):
        assert (c.linear.x, c.angular.z) == pytest.approx(rec.command)
    # odometry: the recorded body poses, in the user's frame
    odoms = [m for _, m in msgs["/odom"]]
    assert len(odoms) == len(run.t)
    for o, pose in zip(odoms, run.poses, strict=True):
        p = o.pose.pose.position
        assert (p.x, p.y) == pytest.approx(tuple(pose[:2] + off))
        assert math.remainder(_yaw(o.pose.pose.orientation) - pose[2], 2 * math.pi) == (
            pytest.approx(0.0, abs=1e-9))
    last = odoms[-1].pose.pose.position
    assert math.hypot(last.x - off[0], last.y - off[1]) <= scenario.simulation.goal_tolerance
    # moving forward at about νmax on the way: the twist is the measured one
    assert max(o.twist.twist.linear.x for o in odoms) == pytest.approx(0.15, abs=0.02)
    # the controller's state: its modes (0 → 1 → 0 round the wall), its hit point
    modes = [m.data for _, m in msgs["/hybridnav/mode"]]
    assert modes == [rec.mode for rec in recs]
    assert 1 in modes and modes[0] == 0 and modes[-1] == 0
    h = msgs["/hybridnav/hit_point"][-1][1]
    hx, hy = recs[-1].hit_point
    assert (h.point.x, h.point.y) == pytest.approx((hx + off[0], hy + off[1]))
    state = json.loads(msgs["/hybridnav/state"][-1][1].data)
    assert state["controller"] == "hybrid_nonconvex_2d"
    assert state["pose"][:2] == pytest.approx(list(recs[-1].pose[:2] + off))


def test_the_physics_log_reads_with_mcaps_own_reader(physics):
    _, _, path, counts = physics
    seen: dict[str, int] = {}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        for _, channel, _, msg in reader.iter_decoded_messages():
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
            if channel.topic == "/scan":
                assert len(msg.ranges) == 360
    assert seen == counts


def test_hybridnav_sim_writes_the_mcap_file(tmp_path, capsys):
    f = tmp_path / "wall.yaml"
    f.write_text(WALL)
    out = tmp_path / "sim.mcap"
    code = main(["sim", str(f), "--mcap", str(out), "--quiet"])
    assert code == 0
    assert f"wrote {out}" in capsys.readouterr().out
    with AnyReader([out]) as reader:
        topics = {c.topic for c in reader.connections}
    assert topics == TOPICS
