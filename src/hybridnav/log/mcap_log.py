"""Writing a robot run to an MCAP file: LaserScan, Odometry, Twist, TF and the controller's
state, ROS 2 CDR with the message definitions embedded (the ``ros2`` profile).

Needs the ``log`` extra (``mcap``, ``mcap-ros2-support``), not ROS.  The file opens in
Foxglove (3D panel: ``/scan`` in ``base_link``, placed by ``/tf``; Plot panel:
``/hybridnav/mode``; Raw Messages: ``/hybridnav/state``) and in ``rosbags``
(``rosbags.highlevel.AnyReader``) or ``mcap``'s own reader.

Topics (``ns`` prefixes them, e.g. one namespace per start of a scenario):

======================== =========================== =========================================
topic                    type                        content
======================== =========================== =========================================
``/scan``                sensor_msgs/LaserScan       one range scan, robot frame
``/odom``                nav_msgs/Odometry           pose (x, y, θ) and (ν, ω) in the robot frame
``/tf``                  tf2_msgs/TFMessage          odom → base_link at the same pose
``/cmd_vel``             geometry_msgs/Twist         the command (ν, ω)
``/hybridnav/mode``      std_msgs/Int8               the mode indicator m
``/hybridnav/hit_point`` geometry_msgs/PointStamped  the hit point h (only while it is set)
``/hybridnav/state``     std_msgs/String             the controller's state as JSON
======================== =========================== =========================================

Times are seconds of the run (log time = ``start_ns`` + t·1e9).
"""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

import hybridnav.log.msgdefs as msgdefs
from hybridnav.sensors.scan import LaserScan

__all__ = ["TOPICS", "McapLog", "require_log_extra"]

TOPICS: dict[str, str] = {
    "scan": "sensor_msgs/LaserScan",
    "odom": "nav_msgs/Odometry",
    "tf": "tf2_msgs/TFMessage",
    "cmd_vel": "geometry_msgs/Twist",
    "hybridnav/mode": "std_msgs/Int8",
    "hybridnav/hit_point": "geometry_msgs/PointStamped",
    "hybridnav/state": "std_msgs/String",
}
"""Topic (without its leading ``/`` and namespace) → message type."""


def require_log_extra() -> None:
    """Raise ImportError naming the extra when ``mcap``/``mcap-ros2-support`` are missing."""
    try:
        import mcap  # noqa: F401
        import mcap_ros2.writer  # noqa: F401
    except ImportError as e:
        raise ImportError(
            f"writing MCAP needs the 'log' extra: pip install 'hybridnav[log]' ({e})"
        ) from None


def _json_number(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


class McapLog:
    """An MCAP file being written; use as a context manager or call :meth:`close`.

    ``frame_id`` is the fixed frame of the poses (``odom``), ``base_frame`` the robot's
    (``base_link``; prefixed by the namespace when one is given, so several robots can
    share a file).  Every method takes the time t in seconds and an optional ``ns``.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        frame_id: str = "odom",
        base_frame: str = "base_link",
        start_ns: int = 0,
        metadata: Mapping[str, str] | None = None,
    ) -> None:
        require_log_extra()
        from mcap_ros2.writer import Writer

        self.path = Path(path)
        self.frame_id = frame_id
        self.base_frame = base_frame
        self.start_ns = int(start_ns)
        self._file = self.path.open("wb")
        try:
            self._writer = Writer(self._file)
            self._schemas = {
                t: self._writer.register_msgdef(msgdefs.schema_name(t), msgdefs.schema_text(t))
                for t in sorted(set(TOPICS.values()))
            }
            if metadata:
                meta = {str(k): str(v) for k, v in metadata.items()}
                self._writer.add_metadata("hybridnav", meta)
        except BaseException:
            self._file.close()
            raise
        self.counts: Counter[str] = Counter()
        """Messages written per topic (full topic names)."""
        self._closed = False

    # -- plumbing ----------------------------------------------------------------------------

    def topic(self, name: str, ns: str = "") -> str:
        """The full topic name of ``name`` (a key of :data:`TOPICS`) in namespace ``ns``."""
        if name not in TOPICS:
            raise KeyError(f"unknown topic {name!r}; known: {sorted(TOPICS)}")
        prefix = "/" + ns.strip("/") if ns.strip("/") else ""
        return f"{prefix}/{name}"

    def child_frame(self, ns: str = "") -> str:
        """The robot's frame in namespace ``ns``."""
        n = ns.strip("/")
        return f"{n}/{self.base_frame}" if n else self.base_frame

    def _write(self, name: str, ns: str, t: float, message: Mapping[str, Any]) -> None:
        if self._closed:
            raise ValueError("the MCAP log is closed")
        if not (math.isfinite(t) and t >= 0.0):
            raise ValueError(f"t must be a finite time ≥ 0 s, got {t!r}")
        topic = self.topic(name, ns)
        log_time = self.start_ns + round(t * 1e9)
        self._writer.write_message(
            topic, self._schemas[TOPICS[name]], message, log_time=log_time, publish_time=log_time
        )
        self.counts[topic] += 1

    # -- what a run writes ---------------------------------------------------------------------

    def scan(
        self, t: float, scan: LaserScan, *, frame_id: str | None = None, ns: str = ""
    ) -> None:
        """One LaserScan (default frame: the robot's)."""
        frame = frame_id if frame_id is not None else self.child_frame(ns)
        self._write("scan", ns, t, msgdefs.laser_scan(self._stamp_t(t), frame, scan))

    def odometry(
        self, t: float, pose: Sequence[float], nu: float, omega: float, *, ns: str = ""
    ) -> None:
        """The pose (x, y, θ) with its body-frame velocity (ν, ω), as Odometry and TF."""
        st = self._stamp_t(t)
        child = self.child_frame(ns)
        self._write("odom", ns, t, msgdefs.odometry(st, pose, nu, omega, self.frame_id, child))
        self._write("tf", ns, t, msgdefs.tf_message(st, pose, self.frame_id, child))

    def command(self, t: float, nu: float, omega: float, *, ns: str = "") -> None:
        """The command (ν, ω) sent to the robot."""
        self._write("cmd_vel", ns, t, msgdefs.twist(nu, omega))

    def state(
        self,
        t: float,
        mode: int,
        hit_point: Sequence[float] | None,
        extra: Mapping[str, Any] | None = None,
        *,
        ns: str = "",
    ) -> None:
        """The controller's mode m and hit point h (world frame; None or NaN: unset)."""
        st = self._stamp_t(t)
        self._write("hybridnav/mode", ns, t, {"data": int(mode)})
        h = None
        if hit_point is not None and all(math.isfinite(float(v)) for v in hit_point):
            h = (float(hit_point[0]), float(hit_point[1]))
            self._write(
                "hybridnav/hit_point", ns, t, msgdefs.point_stamped(st, self.frame_id, *h)
            )
        doc: dict[str, Any] = {"t": t, "mode": int(mode), "hit_point": list(h) if h else None}
        for k, v in (extra or {}).items():
            doc[k] = _json_number(v) if isinstance(v, float) else v
        self._write("hybridnav/state", ns, t, {"data": json.dumps(doc, sort_keys=True)})

    def _stamp_t(self, t: float) -> float:
        return self.start_ns * 1e-9 + t

    def close(self) -> None:
        """Finish the file (summary, index); safe to call twice."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()

    def __enter__(self) -> McapLog:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
