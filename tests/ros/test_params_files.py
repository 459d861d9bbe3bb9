"""A parameters file keyed by the plain node name is silently ignored by a namespaced
node (standard ROS 2); the node says so at start-up, and ``/**:`` applies everywhere."""

from __future__ import annotations

from pathlib import Path

import pytest

from hybridnav.ros.params_files import file_parameter_names, params_files, unapplied_files

PLAIN = "hybridnav:\n  ros__parameters:\n    goal_x: 1.5\n    epsilon: 0.1\n"
WILDCARD = "/**:\n  ros__parameters:\n    goal_x: 1.5\n    epsilon: 0.1\n"


def test_the_params_files_of_a_command_line_are_found_in_ros_args_only():
    argv = ["prog", "--params-file", "not-ros.yaml", "--ros-args", "-r", "__ns:=/r1",
            "--params-file", "a.yaml", "--", "--params-file", "mine.yaml",
            "--ros-args", "--params-file", "b.yaml"]
    assert params_files(argv) == ["a.yaml", "b.yaml"]
    assert params_files(["prog", "--ros-args", "--params-file"]) == []


def test_the_names_a_file_sets_in_any_section(tmp_path: Path):
    f = tmp_path / "p.yaml"
    f.write_text("/robot1:\n  hybridnav:\n    ros__parameters:\n      goal_x: 1.0\n"
                 "      nested: {a: 1}\nother:\n  ros__parameters:\n    rate: 2\n")
    assert file_parameter_names(f) == {"goal_x", "nested.a", "rate"}
    assert file_parameter_names(tmp_path / "missing.yaml") == set()
    (tmp_path / "list.yaml").write_text("- 1\n")
    assert file_parameter_names(tmp_path / "list.yaml") == set()


def test_a_file_is_unapplied_only_when_none_of_its_names_reached_the_node(tmp_path: Path):
    f = tmp_path / "p.yaml"
    f.write_text(PLAIN)
    assert unapplied_files([str(f)], []) == [(str(f), {"goal_x", "epsilon"})]
    assert unapplied_files([str(f)], ["epsilon"]) == []
    assert unapplied_files([str(tmp_path / "missing.yaml")], []) == []


@pytest.fixture(scope="module")
def ros():
    rclpy = pytest.importorskip("rclpy", reason="the 'ros' extra is not installed",
                                exc_type=ImportError)
    rclpy.init()
    yield
    rclpy.try_shutdown()


@pytest.mark.parametrize(("text", "namespace", "applied"), [
    (PLAIN, "/", True),            # the root namespace: the plain key matches
    (PLAIN, "/robot1", False),     # namespaced: ignored, and the node warns
    (WILDCARD, "/robot1", True),   # /**: applies in any namespace
])
def test_the_node_warns_when_its_params_file_gave_it_nothing(ros, tmp_path, text, namespace,
                                                             applied):
    from hybridnav.ros.node import HybridnavNode

    f = tmp_path / "node.yaml"
    f.write_text(text)
    node = HybridnavNode(namespace=namespace, cli_args=["--ros-args", "--params-file", str(f)])
    try:
        assert (node.navigator.goal == (1.5, 0.0)) is applied
        assert node.unapplied_params_files == ([] if applied else [str(f)])
    finally:
        node.close()
