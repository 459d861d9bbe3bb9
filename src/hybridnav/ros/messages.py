"""ROS messages → hybridnav values, validated at the edge.  No ROS import here.

The functions read messages by their ROS 2 field names (``msg.header.stamp.sec``,
``msg.ranges``, ``msg.pose.pose.orientation``, ...), so they take the rclpy message
classes and any object with the same attributes (tests build those without ROS).  A
message that cannot be used raises :class:`BadMessage` with the reason, which the node
reports and counts; it never reaches the controller.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hybridnav.ros.pose_history import Pose2D
from hybridnav.sensors.scan import LaserScan

__all__ = [
    "BadMessage",
    "goal_from_pose_stamped",
    "pose_from_odometry",
    "scan_from_message",
    "stamp_seconds",
    "yaw_from_quaternion",
]


class BadMessage(ValueError):
    """A message the node refuses; ``reason`` is a short key, ``str()`` says why."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason
        self.detail = detail


def stamp_seconds(msg: Any) -> float:
    """header.stamp in seconds; BadMessage for a negative or missing stamp."""
    try:
        st = msg.header.stamp
        sec = int(st.sec)
        nsec = int(st.nanosec)
    except (AttributeError, TypeError, ValueError):
        raise BadMessage("no_stamp", "the message has no header.stamp") from None
    if sec < 0 or not 0 <= nsec < 1_000_000_000:
        raise BadMessage("bad_stamp", f"invalid stamp {sec} s {nsec} ns")
    return sec + nsec * 1e-9


def _frame(msg: Any) -> str:
    try:
        return str(msg.header.frame_id)
    except AttributeError:
        raise BadMessage("no_frame", "the message has no header.frame_id") from None


def _check_frame(msg: Any, expected: str | None, what: str) -> None:
    if expected is None:
        return
    got = _frame(msg).lstrip("/")
    if got != expected.lstrip("/"):
        raise BadMessage(
            "wrong_frame", f"{what} in frame {got!r}, expected {expected.lstrip('/')!r}"
        )


def scan_from_message(
    msg: Any, expected_frame: str | None, max_invalid_fraction: float = 0.5
) -> LaserScan:
    """A ``sensor_msgs/LaserScan`` as a :class:`~hybridnav.sensors.scan.LaserScan`.

    Refused (BadMessage, ``reason``):

    - ``wrong_frame``: header.frame_id is not ``expected_frame`` (None: any frame);
    - ``empty_scan``: no ranges;
    - ``bad_geometry``: non-finite angle_min / angle_increment, a zero increment, a
      range_max that is not finite and > 0, a range_min outside [0, range_max);
    - ``invalid_ranges``: more than ``max_invalid_fraction`` of the beams are NaN or
      below range_min (dropped, REP 117) — the scan would hide obstacles, so the
      controller must not act on it.  +inf (nothing within range_max) is valid, and so
      are isolated NaN beams, which the perception skips.

    A negative angle_increment (a LiDAR spinning clockwise) is turned into the
    equivalent positive one with the beams reversed.
    """
    if not 0.0 <= max_invalid_fraction <= 1.0:
        raise ValueError(f"max_invalid_fraction must lie in [0, 1], got {max_invalid_fraction}")
    _check_frame(msg, expected_frame, "scan")
    try:
        ranges = np.asarray(msg.ranges, dtype=np.float64).reshape(-1)
        amin = float(msg.angle_min)
        inc = float(msg.angle_increment)
        rmin = float(msg.range_min)
        rmax = float(msg.range_max)
    except (AttributeError, TypeError, ValueError) as e:
        raise BadMessage("bad_geometry", f"not a LaserScan ({e})") from None
    n = ranges.shape[0]
    if n == 0:
        raise BadMessage("empty_scan", "the scan has no ranges")
    if not (math.isfinite(amin) and math.isfinite(inc)) or inc == 0.0:
        raise BadMessage(
            "bad_geometry", f"angle_min {amin!r} and angle_increment {inc!r} must be finite, "
            "the increment non-zero"
        )
    if not (math.isfinite(rmax) and rmax > 0.0):
        raise BadMessage("bad_geometry", f"range_max must be finite and > 0, got {rmax!r}")
    if not (math.isfinite(rmin) and 0.0 <= rmin < rmax):
        raise BadMessage("bad_geometry", f"range_min must lie in [0, range_max), got {rmin!r}")
    if inc < 0.0:
        amin = amin + (n - 1) * inc
        inc = -inc
        ranges = ranges[::-1]
    with np.errstate(invalid="ignore"):
        dropped = np.isnan(ranges) | (ranges < rmin)
    frac = float(np.count_nonzero(dropped)) / n
    if frac > max_invalid_fraction:
        raise BadMessage(
            "invalid_ranges",
            f"{frac:.0%} of the {n} beams are NaN or below range_min "
            f"(more than {max_invalid_fraction:.0%})",
        )
    return LaserScan(amin, inc, ranges, range_max=rmax, range_min=rmin)


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The heading θ (rotation about z) of a unit quaternion; BadMessage if it is not
    finite or not of unit length (within 1e-3)."""
    q = (float(x), float(y), float(z), float(w))
    if not all(math.isfinite(v) for v in q):
        raise BadMessage("bad_pose", f"orientation {q} is not finite")
    norm = math.sqrt(sum(v * v for v in q))
    if abs(norm - 1.0) > 1e-3:
        raise BadMessage("bad_pose", f"orientation {q} is not a unit quaternion (|q| = {norm:.4g})")
    x, y, z, w = (v / norm for v in q)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _position_yaw(pose: Any) -> tuple[float, float, float]:
    try:
        p = pose.position
        o = pose.orientation
        px, py = float(p.x), float(p.y)
        yaw = yaw_from_quaternion(o.x, o.y, o.z, o.w)
    except (AttributeError, TypeError, ValueError) as e:
        if isinstance(e, BadMessage):
            raise
        raise BadMessage("bad_pose", f"not a pose ({e})") from None
    if not (math.isfinite(px) and math.isfinite(py)):
        raise BadMessage("bad_pose", f"position ({px}, {py}) is not finite")
    return px, py, yaw


def pose_from_odometry(msg: Any, expected_frame: str | None) -> Pose2D:
    """``nav_msgs/Odometry`` → the planar pose at its stamp (frame checked)."""
    t = stamp_seconds(msg)
    _check_frame(msg, expected_frame, "odometry")
    try:
        pose = msg.pose.pose
    except AttributeError:
        raise BadMessage("bad_pose", "not an Odometry message") from None
    x, y, th = _position_yaw(pose)
    return Pose2D(t, x, y, th)


def goal_from_pose_stamped(msg: Any, expected_frame: str | None) -> tuple[float, float]:
    """``geometry_msgs/PoseStamped`` → the goal position (frame checked; the heading is
    not used: the controllers take a target point)."""
    _check_frame(msg, expected_frame, "goal")
    try:
        pose = msg.pose
    except AttributeError:
        raise BadMessage("bad_pose", "not a PoseStamped message") from None
    x, y, _ = _position_yaw(pose)
    return (x, y)
