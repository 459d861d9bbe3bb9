"""ROS 2 deployment (the ``ros`` extra): the hybridnav node and a test simulator node.

:mod:`hybridnav.ros.parameters`, :mod:`hybridnav.ros.navigator`,
:mod:`hybridnav.ros.messages`, :mod:`hybridnav.ros.pose_history`,
:mod:`hybridnav.ros.kinematic_sim` and :mod:`hybridnav.ros.faults` are plain Python (no
rclpy): the node's parameters (declared once), its logic, message checks, scan/pose
pairing, the simulated plant and the malformed scans of the ROS soak.
:mod:`hybridnav.ros.node` and :mod:`hybridnav.ros.sim_node` import rclpy.  :func:`main`
is the ``hybridnav-ros-node`` entry point: the node, or a one-line error naming the extra
when rclpy is missing; :func:`sim_main` is ``hybridnav-ros-sim``, the simulator node as a
command (:mod:`hybridnav.ros.sim_cli`).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

from hybridnav.ros._extra import INSTALL_HINT

__all__ = ["INSTALL_HINT", "main", "sim_main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the hybridnav node (:func:`hybridnav.ros.node.main`); exit status 2 with the
    reason when the ``ros`` extra (rclpy and the message packages) cannot be imported."""
    try:
        node = importlib.import_module("hybridnav.ros.node")
    except ImportError as e:
        print(
            f"hybridnav-ros-node: error: the ROS 2 node needs the 'ros' extra: {INSTALL_HINT} "
            f"({e})",
            file=sys.stderr,
        )
        return 2
    return node.main(argv)


def sim_main(argv: Sequence[str] | None = None) -> int:
    """Run the simulator node (:func:`hybridnav.ros.sim_cli.main`, ``hybridnav-ros-sim``)."""
    from hybridnav.ros.sim_cli import main as run

    return run(argv)
