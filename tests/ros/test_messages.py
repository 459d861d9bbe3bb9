import math

import numpy as np
import pytest

from hybridnav.ros.messages import (
    BadMessage,
    goal_from_pose_stamped,
    pose_from_odometry,
    scan_from_message,
    stamp_seconds,
    yaw_from_quaternion,
)


def test_a_good_scan_converts_with_rep117_values_kept(rosmsg):
    ranges = [0.5] * 358 + [math.inf, math.nan]
    scan = scan_from_message(rosmsg.scan(1.5, ranges), "base_scan")
    assert len(scan) == 360
    assert scan.angle_min == -math.pi
    assert scan.angle_increment == pytest.approx(2 * math.pi / 360)
    assert np.isinf(scan.ranges[358]) and np.isnan(scan.ranges[359])
    assert stamp_seconds(rosmsg.scan(1.5, ranges)) == pytest.approx(1.5)


def test_a_leading_slash_in_the_frame_is_the_same_frame(rosmsg):
    scan_from_message(rosmsg.scan(0.0, [0.5] * 10, frame="/base_scan"), "base_scan")


@pytest.mark.parametrize(
    ("kwargs", "reason"),
    [
        ({"ranges": [], "frame": "base_scan"}, "empty_scan"),
        ({"ranges": [math.nan] * 360, "frame": "base_scan"}, "invalid_ranges"),
        ({"ranges": [0.5] * 100 + [math.nan] * 260, "frame": "base_scan"}, "invalid_ranges"),
        ({"ranges": [0.5] * 360, "frame": "laser"}, "wrong_frame"),
        ({"ranges": [0.5] * 360, "frame": ""}, "wrong_frame"),
        ({"ranges": [0.5] * 360, "frame": "base_scan", "range_max": math.nan}, "bad_geometry"),
        ({"ranges": [0.5] * 360, "frame": "base_scan", "angle_increment": 0.0}, "bad_geometry"),
        ({"ranges": [0.5] * 360, "frame": "base_scan", "angle_min": math.inf}, "bad_geometry"),
        ({"ranges": [0.5] * 360, "frame": "base_scan", "range_min": 2.0}, "bad_geometry"),
    ],
)
def test_bad_scans_are_refused_with_the_reason(rosmsg, kwargs, reason):
    ranges = kwargs.pop("ranges")
    frame = kwargs.pop("frame")
    with pytest.raises(BadMessage) as e:
        scan_from_message(rosmsg.scan(0.0, ranges, frame, **kwargs), "base_scan")
    assert e.value.reason == reason


def test_isolated_dropped_beams_are_accepted(rosmsg):
    ranges = np.full(360, 0.7)
    ranges[::10] = np.nan  # 10 %
    scan = scan_from_message(rosmsg.scan(0.0, ranges), "base_scan", max_invalid_fraction=0.5)
    assert int(np.isnan(scan.ranges).sum()) == 36


def test_a_clockwise_scan_is_reversed(rosmsg):
    ranges = np.linspace(0.2, 0.9, 8)
    msg = rosmsg.scan(0.0, ranges, angle_min=0.7, angle_increment=-0.1)
    scan = scan_from_message(msg, None)
    assert scan.angle_increment == pytest.approx(0.1)
    assert scan.angle_min == pytest.approx(0.0)
    # the same bearing keeps its range: bearing 0.7 had ranges[0]
    assert scan.ranges[-1] == pytest.approx(ranges[0])
    assert scan.angles[-1] == pytest.approx(0.7)


def test_odometry_pose_and_frame(rosmsg):
    p = pose_from_odometry(rosmsg.odom(2.0, 1.0, -2.0, 2.5), "odom")
    assert (p.t, p.x, p.y, p.theta) == pytest.approx((2.0, 1.0, -2.0, 2.5))
    with pytest.raises(BadMessage, match="wrong_frame"):
        pose_from_odometry(rosmsg.odom(2.0, 1.0, -2.0, 2.5, frame="map"), "odom")
    bad = rosmsg.odom(2.0, math.nan, 0.0, 0.0)
    with pytest.raises(BadMessage, match="bad_pose"):
        pose_from_odometry(bad, "odom")


def test_quaternions_must_be_unit_and_finite():
    assert yaw_from_quaternion(0, 0, math.sin(-1.0), math.cos(-1.0)) == pytest.approx(-2.0)
    with pytest.raises(BadMessage, match="unit"):
        yaw_from_quaternion(0, 0, 0, 0)
    with pytest.raises(BadMessage, match="finite"):
        yaw_from_quaternion(0, 0, math.nan, 1)


def test_goal_from_pose_stamped(rosmsg):
    odom = rosmsg.odom(0.0, 3.0, 4.0, 1.0)
    goal = type(odom)(header=odom.header, pose=odom.pose.pose)
    assert goal_from_pose_stamped(goal, "odom") == (3.0, 4.0)
    with pytest.raises(BadMessage, match="wrong_frame"):
        goal_from_pose_stamped(goal, "map")
