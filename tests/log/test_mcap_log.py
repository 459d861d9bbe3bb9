"""MCAP logs read back by two independent readers: rosbags and mcap's own (mcap_ros2)."""

from __future__ import annotations

import json
import math
from pathlib import Path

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

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from hybridnav.log import TOPICS, McapLog
from hybridnav.log.msgdefs import DEFINITIONS, schema_text
from hybridnav.sensors.scan import LaserScan


def read_rosbags(path: Path) -> dict[str, list[tuple[int, object]]]:
    out: dict[str, list[tuple[int, object]]] = {}
    with AnyReader([path]) as reader:
        for c, t, raw in reader.messages():
            out.setdefault(c.topic, []).append((t, reader.deserialize(raw, c.msgtype)))
    return out


def _write_sample(path: Path) -> LaserScan:
    scan = LaserScan(-math.pi, 2 * math.pi / 8, [0.5, math.inf, math.nan, 1.25, 0.75, 2.0,
                                                  0.3, 0.4], range_max=3.0, range_min=0.1)
    with McapLog(path, metadata={"who": "test"}) as log:
        log.odometry(0.0, (1.0, 2.0, 0.5), 0.1, -0.2)
        log.scan(0.0, scan)
        log.command(0.0, 0.1, -0.2)
        log.state(0.0, 0, None, {"status": "moving", "d": math.inf})
        log.odometry(0.5, (1.5, 2.0, -3.0), 0.15, 0.0)
        log.command(0.5, 0.15, 0.0)
        log.state(0.5, -1, (3.0, 4.0))
    return scan


def test_every_topic_and_value_reads_back_with_rosbags(tmp_path):
    path = tmp_path / "sample.mcap"
    scan = _write_sample(path)
    msgs = read_rosbags(path)
    assert set(msgs) == {f"/{k}" for k in TOPICS}
    counts = {k: len(v) for k, v in msgs.items()}
    assert counts == {"/odom": 2, "/tf": 2, "/scan": 1, "/cmd_vel": 2,
                      "/hybridnav/mode": 2, "/hybridnav/state": 2, "/hybridnav/hit_point": 1}
    t, odom = msgs["/odom"][1]
    assert t == 500_000_000
    assert odom.header.stamp.nanosec == 500_000_000 and odom.header.frame_id == "odom"
    assert odom.child_frame_id == "base_link"
    p, o = odom.pose.pose.position, odom.pose.pose.orientation
    assert (p.x, p.y) == (1.5, 2.0)
    assert math.atan2(2 * o.w * o.z, 1 - 2 * o.z**2) == pytest.approx(-3.0)
    assert odom.twist.twist.linear.x == 0.15
    tf = msgs["/tf"][0][1].transforms[0]
    assert tf.child_frame_id == "base_link" and tf.transform.translation.x == 1.0
    _, s = msgs["/scan"][0]
    assert s.header.frame_id == "base_link"
    r = np.asarray(s.ranges)
    want = scan.ranges.astype(np.float32)
    assert np.array_equal(np.isnan(r), np.isnan(want))
    assert np.array_equal(r[~np.isnan(r)], want[~np.isnan(want)])  # inf kept
    assert s.angle_increment == pytest.approx(scan.angle_increment)
    assert (s.range_min, s.range_max) == pytest.approx((0.1, 3.0))
    assert [m.linear.x for _, m in msgs["/cmd_vel"]] == [0.1, 0.15]
    assert [m.angular.z for _, m in msgs["/cmd_vel"]] == [-0.2, 0.0]
    assert [m.data for _, m in msgs["/hybridnav/mode"]] == [0, -1]
    h = msgs["/hybridnav/hit_point"][0][1]
    assert (h.point.x, h.point.y, h.header.frame_id) == (3.0, 4.0, "odom")
    states = [json.loads(m.data) for _, m in msgs["/hybridnav/state"]]
    assert states[0] == {"t": 0.0, "mode": 0, "hit_point": None, "status": "moving", "d": None}
    assert states[1]["hit_point"] == [3.0, 4.0]


def test_the_same_file_reads_back_with_mcaps_reader(tmp_path):
    path = tmp_path / "sample.mcap"
    _write_sample(path)
    seen: dict[str, int] = {}
    schemas = {}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        for schema, channel, message, ros_msg in reader.iter_decoded_messages():
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
            schemas[channel.topic] = (schema.name, schema.encoding, channel.message_encoding)
            if channel.topic == "/odom" and message.log_time == 0:
                assert ros_msg.pose.pose.position.y == 2.0
    assert seen["/odom"] == 2 and seen["/scan"] == 1
    assert schemas["/scan"] == ("sensor_msgs/msg/LaserScan", "ros2msg", "cdr")
    assert schemas["/hybridnav/hit_point"][0] == "geometry_msgs/msg/PointStamped"


def test_schemas_embed_every_dependency():
    text = schema_text("nav_msgs/Odometry")
    for dep in ("std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
                "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
                "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist",
                "geometry_msgs/Vector3"):
        assert text.count(f"MSG: {dep}\n") == 1
    assert set(TOPICS.values()) <= set(DEFINITIONS)
    with pytest.raises(KeyError):
        schema_text("nav_msgs/Path")


def test_namespaces_and_closed_logs(tmp_path):
    path = tmp_path / "ns.mcap"
    log = McapLog(path)
    log.odometry(0.0, (0.0, 0.0, 0.0), 0.0, 0.0, ns="start_1")
    log.close()
    log.close()
    with pytest.raises(ValueError, match="closed"):
        log.command(0.0, 0.0, 0.0)
    msgs = read_rosbags(path)
    assert set(msgs) == {"/start_1/odom", "/start_1/tf"}
    assert msgs["/start_1/odom"][0][1].child_frame_id == "start_1/base_link"
    with McapLog(tmp_path / "bad.mcap") as log2, pytest.raises(ValueError, match="t must be"):
        log2.command(-1.0, 0.0, 0.0)
