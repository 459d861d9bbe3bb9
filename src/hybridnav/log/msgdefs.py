"""ROS 2 message definitions embedded in the MCAP files, and the messages as plain dicts.

An MCAP file of the ``ros2`` profile carries, for each channel, a schema of encoding
``ros2msg``: the definition of the message type followed by the definitions of every
type it uses, each after a line of 80 ``=`` and a ``MSG: package/Type`` line (the layout
rosbag2 records).  Foxglove and ``rosbags`` decode the CDR payloads from these texts
alone, so no ROS installation is needed to write or to read the files.

The definitions below are the field lists of the standard ROS 2 interfaces
(``builtin_interfaces``, ``std_msgs``, ``geometry_msgs``, ``sensor_msgs``, ``nav_msgs``,
``tf2_msgs``) without their comments.  The builders return the nested dicts that
``mcap_ros2``'s serializer takes (field names as in the definitions).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from hybridnav.sensors.scan import LaserScan

__all__ = [
    "DEFINITIONS",
    "header",
    "laser_scan",
    "odometry",
    "point_stamped",
    "quaternion_from_yaw",
    "schema_name",
    "schema_text",
    "stamp",
    "tf_message",
    "twist",
]

_SEP = "=" * 80

# Field lists of each type, by full name.  Dependencies are written with full names.
_FIELDS: dict[str, str] = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "std_msgs/String": "string data",
    "std_msgs/Int8": "int8 data",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/Pose": "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    "geometry_msgs/PoseWithCovariance": "geometry_msgs/Pose pose\nfloat64[36] covariance",
    "geometry_msgs/Twist": "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    "geometry_msgs/TwistWithCovariance": "geometry_msgs/Twist twist\nfloat64[36] covariance",
    "geometry_msgs/PointStamped": "std_msgs/Header header\ngeometry_msgs/Point point",
    "geometry_msgs/PoseStamped": "std_msgs/Header header\ngeometry_msgs/Pose pose",
    "geometry_msgs/Transform": (
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation"
    ),
    "geometry_msgs/TransformStamped": (
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform"
    ),
    "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms",
    "sensor_msgs/LaserScan": (
        "std_msgs/Header header\n"
        "float32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\n"
        "float32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities"
    ),
    "nav_msgs/Odometry": (
        "std_msgs/Header header\nstring child_frame_id\n"
        "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist"
    ),
}

_PRIMITIVES = frozenset(
    "bool byte char float32 float64 int8 uint8 int16 uint16 int32 uint32 int64 uint64 "
    "string wstring".split()
)


def _field_types(name: str) -> list[str]:
    """The non-primitive types the fields of ``name`` use, in order."""
    out = []
    for line in _FIELDS[name].splitlines():
        t = line.split()[0].split("[")[0]
        if t not in _PRIMITIVES:
            out.append(t)
    return out


def _dependencies(name: str) -> list[str]:
    """Every type ``name`` uses, transitively, each once, depth-first."""
    seen: list[str] = []

    def visit(t: str) -> None:
        for d in _field_types(t):
            if d not in seen:
                seen.append(d)
                visit(d)

    visit(name)
    return seen


def schema_name(name: str) -> str:
    """The ROS 2 name of a type, ``package/msg/Type`` (what rosbag2 records as the schema
    name, and what ``rosbags`` looks up)."""
    pkg, typ = name.split("/")
    return f"{pkg}/msg/{typ}"


def schema_text(name: str) -> str:
    """The ``ros2msg`` schema of a type (``package/Type``): its fields, then each
    dependency's, separated."""
    if name not in _FIELDS:
        raise KeyError(f"no message definition for {name!r}; known: {sorted(_FIELDS)}")
    parts = [_FIELDS[name]]
    for dep in _dependencies(name):
        parts.append(f"{_SEP}\nMSG: {dep}\n{_FIELDS[dep]}")
    return "\n".join(parts) + "\n"


DEFINITIONS = tuple(sorted(_FIELDS))
"""The types this module can embed."""


# -- messages as dicts -----------------------------------------------------------------------


def stamp(t: float) -> dict[str, int]:
    """builtin_interfaces/Time of t seconds (t ≥ 0)."""
    ns = round(t * 1e9)
    if ns < 0:
        raise ValueError(f"a stamp must be ≥ 0 s, got {t!r}")
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def header(t: float, frame_id: str) -> dict[str, Any]:
    """std_msgs/Header."""
    return {"stamp": stamp(t), "frame_id": frame_id}


def quaternion_from_yaw(yaw: float) -> dict[str, float]:
    """The rotation by ``yaw`` about z as a geometry_msgs/Quaternion."""
    return {"x": 0.0, "y": 0.0, "z": math.sin(0.5 * yaw), "w": math.cos(0.5 * yaw)}


def _vec(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> dict[str, float]:
    return {"x": float(x), "y": float(y), "z": float(z)}


def twist(nu: float, omega: float, vy: float = 0.0) -> dict[str, Any]:
    """geometry_msgs/Twist: forward speed ν, turn rate ω (and a lateral speed, holonomic)."""
    return {"linear": _vec(nu, vy), "angular": _vec(0.0, 0.0, omega)}


def laser_scan(t: float, frame_id: str, scan: LaserScan, scan_time: float = 0.0) -> dict[str, Any]:
    """sensor_msgs/LaserScan of a :class:`~hybridnav.sensors.scan.LaserScan` (REP 117
    values kept: +inf for no return, NaN for a dropped beam)."""
    return {
        "header": header(t, frame_id),
        "angle_min": scan.angle_min,
        "angle_max": scan.angle_max,
        "angle_increment": scan.angle_increment,
        "time_increment": 0.0,
        "scan_time": float(scan_time),
        "range_min": scan.range_min,
        "range_max": scan.range_max,
        "ranges": np.asarray(scan.ranges, dtype=np.float32).tolist(),
        "intensities": [],
    }


def odometry(
    t: float,
    pose: Sequence[float],
    nu: float,
    omega: float,
    frame_id: str = "odom",
    child_frame_id: str = "base_link",
    vy: float = 0.0,
) -> dict[str, Any]:
    """nav_msgs/Odometry at pose (x, y, θ), twist in the child frame (ν forward, ω)."""
    x, y, th = (float(v) for v in pose)
    return {
        "header": header(t, frame_id),
        "child_frame_id": child_frame_id,
        "pose": {
            "pose": {"position": _vec(x, y), "orientation": quaternion_from_yaw(th)},
            "covariance": [0.0] * 36,
        },
        "twist": {"twist": twist(nu, omega, vy), "covariance": [0.0] * 36},
    }


def tf_message(
    t: float, pose: Sequence[float], frame_id: str = "odom", child_frame_id: str = "base_link"
) -> dict[str, Any]:
    """tf2_msgs/TFMessage with the one transform frame_id → child_frame_id at pose."""
    x, y, th = (float(v) for v in pose)
    return {
        "transforms": [
            {
                "header": header(t, frame_id),
                "child_frame_id": child_frame_id,
                "transform": {"translation": _vec(x, y), "rotation": quaternion_from_yaw(th)},
            }
        ]
    }


def point_stamped(t: float, frame_id: str, x: float, y: float, z: float = 0.0) -> dict[str, Any]:
    """geometry_msgs/PointStamped."""
    return {"header": header(t, frame_id), "point": _vec(x, y, z)}
