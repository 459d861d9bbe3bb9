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
    "BELOW_RANGE_MIN",
    "GEOMETRY_TOLERANCE",
    "BadMessage",
    "goal_from_pose_stamped",
    "pose_from_odometry",
    "scan_from_message",
    "stamp_seconds",
    "widest_gap",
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


GEOMETRY_TOLERANCE = 0.25
"""How far (a fraction of one ``angle_increment``) ``angle_max`` may lie from the bearing of
the last beam that ``angle_min``, ``angle_increment`` and ``len(ranges)`` give.  Within it,
every beam's bearing as the node computes it is within a quarter increment of the one
``angle_max`` implies (the error grows linearly from 0 at the first beam), so no beam is
placed nearer to its neighbour's bearing than to its own; float32 rounding of the fields
(≈ 1e-6 rad) is far below it.  A declared increment half the true one misses by
(n − 1)/2 increments."""

BELOW_RANGE_MIN = ("obstacle", "invalid")
"""How a finite range below ``range_min`` is read: ``obstacle`` (at range_min, "too close",
as REP 117's −inf) or ``invalid`` (NaN: a dropped beam, for drivers that write 0 for "no
echo", e.g. the Turtlebot3 LDS-01)."""


def _consistent_angle_max(amin: float, inc: float, amax: float, n: int) -> bool:
    """angle_max against the beams (GEOMETRY_TOLERANCE): either the bearing of the last
    beam, angle_min + (n − 1)·increment (the message definition), or — for a scan of one
    full turn only — the end of the turn, angle_min + n·increment = angle_min ± 2π, which
    drivers of 360° LiDARs publish (hls_lfcd_lds_driver: 0, 2π, 2π/360, 360 beams)."""
    tol = GEOMETRY_TOLERANCE * abs(inc)
    if abs(amax - (amin + (n - 1) * inc)) <= tol:
        return True
    return abs(amax - (amin + n * inc)) <= tol and abs(n * abs(inc) - 2.0 * math.pi) <= tol


def scan_from_message(
    msg: Any,
    expected_frame: str | None,
    max_invalid_fraction: float = 0.5,
    below_range_min: str = "obstacle",
) -> LaserScan:
    """A ``sensor_msgs/LaserScan`` as a :class:`~hybridnav.sensors.scan.LaserScan`.

    Refused (BadMessage, ``reason``):

    - ``wrong_frame``: header.frame_id is not ``expected_frame`` (None: any frame);
    - ``empty_scan``: no ranges;
    - ``bad_geometry``: non-finite angle_min / angle_max / angle_increment, a zero
      increment, ``angle_max`` inconsistent with ``angle_min + (n − 1)·angle_increment``
      (:data:`GEOMETRY_TOLERANCE`; a declared increment that is not the true one, or a
      truncated ``ranges``), beams covering more than one turn, a range_max that is not
      finite and > 0, a range_min outside [0, range_max);
    - ``invalid_ranges``: more than ``max_invalid_fraction`` of the beams are invalid
      (NaN) — a global cap; the rule that protects the controller is the widest invalid
      sector (:func:`widest_gap`, checked by the navigator).

    REP 117: +inf (and any range above range_max) means nothing within range — valid;
    NaN is an invalid measurement, kept as NaN (the perception skips it); −inf means
    closer than range_min: it becomes a return *at range_min*, an obstacle too close,
    never a dropped beam.  A finite range below range_min (negative ones too) is read as
    ``below_range_min`` says (:data:`BELOW_RANGE_MIN`): an obstacle at range_min (the
    default, conservative) or invalid (NaN).

    A negative angle_increment (a LiDAR spinning clockwise) is turned into the
    equivalent positive one with the beams reversed.
    """
    if not 0.0 <= max_invalid_fraction <= 1.0:
        raise ValueError(f"max_invalid_fraction must lie in [0, 1], got {max_invalid_fraction}")
    if below_range_min not in BELOW_RANGE_MIN:
        raise ValueError(
            f"below_range_min must be one of {BELOW_RANGE_MIN}, got {below_range_min!r}"
        )
    _check_frame(msg, expected_frame, "scan")
    try:
        ranges = np.array(msg.ranges, dtype=np.float64).reshape(-1)
        amin = float(msg.angle_min)
        amax = float(msg.angle_max)
        inc = float(msg.angle_increment)
        rmin = float(msg.range_min)
        rmax = float(msg.range_max)
    except (AttributeError, TypeError, ValueError) as e:
        raise BadMessage("bad_geometry", f"not a LaserScan ({e})") from None
    n = ranges.shape[0]
    if n == 0:
        raise BadMessage("empty_scan", "the scan has no ranges")
    if not (math.isfinite(amin) and math.isfinite(amax) and math.isfinite(inc)) or inc == 0.0:
        raise BadMessage(
            "bad_geometry", f"angle_min {amin!r}, angle_max {amax!r} and angle_increment "
            f"{inc!r} must be finite, the increment non-zero"
        )
    if not _consistent_angle_max(amin, inc, amax, n):
        raise BadMessage(
            "bad_geometry",
            f"angle_max = {amax:.6g} but angle_min + (n − 1)·angle_increment = "
            f"{amin + (n - 1) * inc:.6g} for n = {n} beams (tolerance "
            f"{GEOMETRY_TOLERANCE:g} increment): the increment or the beam count is wrong",
        )
    if (n - 1) * abs(inc) > 2.0 * math.pi + GEOMETRY_TOLERANCE * abs(inc):
        raise BadMessage(
            "bad_geometry", f"{n} beams at {abs(inc):.6g} rad cover more than one turn"
        )
    if not (math.isfinite(rmax) and rmax > 0.0):
        raise BadMessage("bad_geometry", f"range_max must be finite and > 0, got {rmax!r}")
    if not (math.isfinite(rmin) and 0.0 <= rmin < rmax):
        raise BadMessage("bad_geometry", f"range_min must lie in [0, range_max), got {rmin!r}")
    if inc < 0.0:
        amin = amin + (n - 1) * inc
        inc = -inc
        ranges = ranges[::-1].copy()
    with np.errstate(invalid="ignore"):
        too_close = np.isneginf(ranges)
        below = np.isfinite(ranges) & (ranges < rmin)
    ranges[too_close] = rmin
    ranges[below] = rmin if below_range_min == "obstacle" else math.nan
    frac = float(np.count_nonzero(np.isnan(ranges))) / n
    if frac > max_invalid_fraction:
        raise BadMessage(
            "invalid_ranges",
            f"{frac:.0%} of the {n} beams are invalid (NaN"
            f"{' or below range_min' if below_range_min == 'invalid' else ''}; "
            f"more than max_invalid_fraction = {max_invalid_fraction:.0%})",
        )
    return LaserScan(amin, inc, ranges, range_max=rmax, range_min=rmin)


def widest_gap(scan: LaserScan, reach: float = math.pi) -> tuple[float, float]:
    """The widest angular gap between consecutive usable beams, as (width, centre bearing),
    over the gaps that reach into the sector |bearing| < ``reach`` (π: the whole circle).

    A beam is usable unless its range is NaN (after :func:`scan_from_message`: returns,
    +inf and −inf are all usable).  Bearings are taken modulo 2π and the gaps wrap at ±π,
    so the part of the circle the scan does not cover is a gap like a run of NaN beams: a
    run of k invalid beams between two usable ones is a gap of (k + 1) increments.
    No usable beam: (2π, 0).  O(n log n), one sort.
    """
    valid = ~np.isnan(scan.ranges)
    if not np.any(valid):
        return (2.0 * math.pi, 0.0)
    two_pi = 2.0 * math.pi
    b = np.sort(np.mod(scan.angles[valid] + math.pi, two_pi)) - math.pi  # in [−π, π)
    starts = b
    widths = np.diff(np.append(b, b[0] + two_pi))
    if reach < math.pi:
        # a gap (s, s + w) reaches into (−reach, reach) unless it lies inside
        # [reach, 2π − reach] modulo 2π
        s = np.mod(starts, two_pi)
        inside_rear = (s >= reach) & (s + widths <= two_pi - reach)
        widths = np.where(inside_rear, 0.0, widths)
    i = int(np.argmax(widths))
    centre = math.remainder(float(starts[i] + 0.5 * widths[i]), two_pi)
    return (float(widths[i]), centre)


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
