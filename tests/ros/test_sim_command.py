"""``hybridnav-ros-sim`` + ``hybridnav-ros-node``: a robot driving on the loopback.

The end-to-end tests start both commands as processes, with the environment
tests/ros/conftest.py sets (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, a test-only
ROS_DOMAIN_ID), and read the outcome from the simulator's closing JSON line: its own
pose, clearance and path, not what the node reports.  The argument checks need no rclpy.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from importlib.metadata import entry_points
from pathlib import Path

import pytest
import yaml

from hybridnav.ros.parameters import NavigatorSettings
from hybridnav.ros.sim_cli import build_parser, main, params_file_text, setup

WALL_SCENARIO = """\
name: ros-wall
robot:
  radius: 0.105
  start: [-1.3, 0.05]
  model: unicycle
  max_speed: 0.15
  max_turn_rate: 2.84
workspace:
  box: {min: [-2.0, -1.0], max: [0.8, 1.0]}
obstacles:
  - polygon: [[-0.9, -0.3], [-0.7, -0.3], [-0.7, 0.35], [-0.9, 0.35]]
controller:
  type: hybrid_nonconvex_2d
  safety_margin: 0.03
  alpha: 0.3
  gamma: 0.16
  gamma_s: 0.12
  epsilon: 0.1
sensing:
  type: lidar
  range: 1.0
  resolution_deg: 1.0
simulation:
  t_max: 60.0
  control_rate: 5.0
"""


def test_the_command_is_declared_as_a_console_script():
    """What a (non-editable) install writes into bin/: the entry point of pyproject.toml."""
    (ep,) = [e for e in entry_points(group="console_scripts") if e.name == "hybridnav-ros-sim"]
    assert ep.value == "hybridnav.ros:sim_main"
    with pytest.raises(SystemExit) as e:
        ep.load()(["--help"])
    assert e.value.code == 0


@pytest.mark.parametrize(("argv", "says"), [
    (["no-such-scenario"], "no shipped scenario of that name"),
    (["fig4-20", "--start", "3"], "--start 3: fig4-20 has 1 start(s)"),
    (["fig5-3"], "a 3D scenario"),
])
def test_a_bad_scenario_or_start_is_one_line_and_status_2(argv, says, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and err.startswith("hybridnav-ros-sim: error:")
    assert len(err.splitlines()) == 1


@pytest.mark.parametrize("argv", [
    ["fig4-20", "--speed", "0"], ["fig4-20", "--speed", "inf"], ["fig4-20", "--start", "-1"],
    ["fig4-20", "--duration", "x"], ["fig4-20", "--wait", "-1"], [],
])
def test_bad_arguments_exit_2_with_the_usage(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert "usage: hybridnav-ros-sim" in capsys.readouterr().err


def test_the_node_parameters_file_is_keyed_for_any_namespace_and_holds_the_scenario():
    s = setup(build_parser().parse_args(["fig4-20", "--node-params", "unused.yaml"]))
    doc = yaml.safe_load(params_file_text(s.node_params))
    assert list(doc) == ["/**"]
    values = doc["/**"]["ros__parameters"]
    assert {k: values[k] for k in ("alpha", "gamma", "gamma_s", "epsilon", "rs", "r")} == {
        "alpha": 0.3, "gamma": 0.16, "gamma_s": 0.12, "epsilon": 0.12, "rs": 0.03, "r": 0.105,
    }
    assert (values["goal_x"], values["goal_y"], values["control_rate"]) == (0.0, 0.0, 5.0)
    assert values["smoothing_beams"] == 5  # σ = 0.01 m in fig4-20
    NavigatorSettings.from_mapping(values)  # the node's own rules accept it


# -- end to end: two processes ---------------------------------------------------------------


def _command(name: str, function: str) -> list[str]:
    """The installed script beside this Python, else the same entry point through -c."""
    script = Path(sys.executable).with_name(name)
    if script.exists():
        return [str(script)]
    return [sys.executable, "-c", f"import sys; from hybridnav.ros import {function}; "
            f"sys.exit({function}())"]


def _drive(tmp_path: Path, scenario: str, sim_args: list[str], wall_budget: float,
           *, params_from_sim: bool) -> dict:
    """Both commands as processes; the node's parameters file is written by the
    simulator's ``--node-params`` (then the node starts once it exists), or here by the
    same function beforehand (then both start at once: a few seconds less)."""
    pytest.importorskip("rclpy", reason="the 'ros' extra is not installed", exc_type=ImportError)
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    params = tmp_path / "node.yaml"
    sim_cmd = [*_command("hybridnav-ros-sim", "sim_main"), scenario, "--exit-at-goal",
               "--quiet", *sim_args]
    if params_from_sim:
        sim_cmd += ["--node-params", str(params)]
    else:
        s = setup(build_parser().parse_args([scenario, "--node-params", str(params)]))
        params.write_text(params_file_text(s.node_params), encoding="utf-8")
    sim = subprocess.Popen(sim_cmd, env=dict(os.environ), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    node = None
    try:
        deadline = time.monotonic() + 30.0
        while not params.exists() and sim.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert params.exists(), sim.communicate(timeout=10)[1] if sim.poll() is not None else ""
        node = subprocess.Popen(
            [*_command("hybridnav-ros-node", "main"), "--ros-args",
             "-p", "use_sim_time:=true", "--params-file", str(params)],
            env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        )
        out, err = sim.communicate(timeout=wall_budget)
    finally:
        for p in (sim, node):
            if p is not None and p.poll() is None:
                p.terminate()
        node_out = node.communicate(timeout=20)[0] if node is not None else ""
        if sim.poll() is None:
            sim.kill()
    assert sim.returncode == 0, f"{err[-2000:]}\nnode:\n{node_out[-2000:]}"
    assert "none of it reached this node" not in node_out  # the /**: file applied
    assert node is not None and node.returncode == 0, node_out[-2000:]
    return json.loads(out.strip().splitlines()[-1])


@pytest.mark.slow
def test_the_two_commands_drive_a_robot_round_a_wall_to_the_goal(tmp_path: Path):
    """A wall between start and target: 14 s of simulated time at ×4, a few seconds."""
    world = tmp_path / "ros-wall.yaml"
    world.write_text(WALL_SCENARIO, encoding="utf-8")
    t0 = time.monotonic()
    run = _drive(tmp_path, str(world), ["--speed", "4", "--duration", "60"], wall_budget=60.0,
                 params_from_sim=False)
    assert run["reached"] and run["final_distance"] <= 0.05, run
    assert run["min_clearance"] > 0.0, run  # the simulator's own distance to the wall
    assert run["path_length"] > math.hypot(-1.3, 0.05) + 0.1  # round the wall
    assert run["modes"][:3] == [0, 1, 0]  # seen on the node's ~/mode
    assert run["commands"] > 0.5 * run["scans"]
    assert time.monotonic() - t0 < 60.0


@pytest.mark.slow
def test_the_shipped_fig4_20_world_is_driven_to_the_goal(tmp_path: Path):
    """The thesis's Turtlebot3 world by its shipped name (≈ 34 s simulated, ×4)."""
    run = _drive(tmp_path, "fig4-20", ["--speed", "4"], wall_budget=150.0, params_from_sim=True)
    assert run["reached"] and run["min_clearance"] >= 0.03 - 1e-3, run
    assert run["modes"][:3] == [0, 1, 0]
