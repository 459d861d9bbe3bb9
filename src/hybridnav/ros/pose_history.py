"""A short odometry history, to pair each scan with the pose at its stamp.

A LiDAR's scan and the odometry arrive on separate topics at separate rates, and the
controller's perception (:meth:`~hybridnav.perception.scan2d.ScanPerception.observe_scan`)
places the beams from the pose the scan was taken at.  :class:`PoseHistory` keeps the
poses of the last ``max_age`` seconds and interpolates between the two that bracket a
stamp: linearly in position, along the shorter arc in heading.  No ROS here.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

__all__ = ["Pose2D", "PoseHistory", "wrap_angle"]


def wrap_angle(a: float) -> float:
    """a in [−π, π)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Pose2D:
    """A planar pose (x, y, θ) at time t (s)."""

    t: float
    x: float
    y: float
    theta: float

    @property
    def xytheta(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.theta)


class PoseHistory:
    """Poses by time, oldest first; poses older than ``max_age`` behind the newest are
    dropped.  A pose whose stamp is not after the newest (out of order or a repeat)
    replaces nothing and is refused (ValueError), as is a non-finite one."""

    def __init__(self, max_age: float = 2.0) -> None:
        if not (max_age > 0.0 and math.isfinite(max_age)):
            raise ValueError(f"max_age must be a finite number > 0 s, got {max_age!r}")
        self.max_age = float(max_age)
        self._t: list[float] = []
        self._p: list[Pose2D] = []

    def __len__(self) -> int:
        return len(self._p)

    @property
    def newest(self) -> Pose2D | None:
        return self._p[-1] if self._p else None

    @property
    def oldest(self) -> Pose2D | None:
        return self._p[0] if self._p else None

    def clear(self) -> None:
        self._t.clear()
        self._p.clear()

    def add(self, pose: Pose2D) -> None:
        """Append a pose (stamp after the newest's)."""
        vals = (pose.t, pose.x, pose.y, pose.theta)
        if not all(math.isfinite(v) for v in vals):
            raise ValueError(f"a pose must be finite, got {pose!r}")
        if self._t and not pose.t > self._t[-1]:
            raise ValueError(
                f"pose stamp {pose.t!r} is not after the newest {self._t[-1]!r} (out of order)"
            )
        self._t.append(pose.t)
        self._p.append(pose)
        cut = bisect.bisect_left(self._t, pose.t - self.max_age)
        if cut > 0:
            del self._t[:cut]
            del self._p[:cut]

    def at(self, t: float) -> Pose2D | None:
        """The pose at time t, interpolated between the poses bracketing t; None when t
        lies outside [oldest, newest] (not yet known, or forgotten)."""
        if not self._t or not math.isfinite(t):
            return None
        if t < self._t[0] or t > self._t[-1]:
            return None
        i = bisect.bisect_left(self._t, t)
        b = self._p[i]
        if self._t[i] == t or i == 0:
            return b
        a = self._p[i - 1]
        s = (t - a.t) / (b.t - a.t)
        dth = wrap_angle(b.theta - a.theta)
        return Pose2D(
            t,
            a.x + s * (b.x - a.x),
            a.y + s * (b.y - a.y),
            wrap_angle(a.theta + s * dth),
        )
