"""Every ROS 2 test keeps discovery on this machine's loopback, in a test-only domain.

Set here, at import, before any test module imports or initialises rclpy.
"""

from __future__ import annotations

import math
import os
from types import SimpleNamespace as NS
from typing import Any

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ["ROS_LOCALHOST_ONLY"] = "1"  # the pre-Jazzy name of the same setting; harmless
# A test-only domain: HYBRIDNAV_TEST_ROS_DOMAIN_ID if set, else one of 30..99 drawn from
# the process id, so two test sessions on one machine (two developers, or a developer
# and CI) do not hear each other's /clock, scan and cmd_vel.
os.environ["ROS_DOMAIN_ID"] = os.environ.get(
    "HYBRIDNAV_TEST_ROS_DOMAIN_ID", str(30 + os.getpid() % 70)
)


# ROS-shaped messages without ROS, for the plain-Python tests (the ROS 2 attribute names).


def header(t: float, frame: str) -> NS:
    ns = round(t * 1e9)
    return NS(stamp=NS(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), frame_id=frame)


def scan_msg(t: float, ranges: Any, frame: str = "base_scan", *, angle_min: float = -math.pi,
             angle_increment: float | None = None, angle_max: float | None = None,
             range_min: float = 0.0, range_max: float = 1.0) -> NS:
    """A LaserScan; angle_max defaults to the last beam's bearing (consistent)."""
    ranges = list(ranges)
    inc = angle_increment if angle_increment is not None else 2 * math.pi / max(len(ranges), 1)
    amax = angle_max if angle_max is not None else angle_min + (len(ranges) - 1) * inc
    return NS(header=header(t, frame), angle_min=angle_min, angle_max=amax,
              angle_increment=inc, range_min=range_min, range_max=range_max, ranges=ranges)


def odom_msg(t: float, x: float, y: float, theta: float, frame: str = "odom") -> NS:
    q = NS(x=0.0, y=0.0, z=math.sin(theta / 2), w=math.cos(theta / 2))
    return NS(header=header(t, frame), pose=NS(pose=NS(position=NS(x=x, y=y, z=0.0),
                                                        orientation=q)))


@pytest.fixture
def rosmsg() -> NS:
    """Builders of ROS-shaped messages (no ROS needed)."""
    return NS(header=header, scan=scan_msg, odom=odom_msg)
