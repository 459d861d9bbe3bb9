import math

import pytest

from hybridnav.ros.pose_history import Pose2D, PoseHistory, wrap_angle


def test_interpolates_position_and_heading_along_the_short_arc():
    h = PoseHistory(max_age=5.0)
    h.add(Pose2D(1.0, 0.0, 0.0, math.pi - 0.1))
    h.add(Pose2D(2.0, 1.0, 2.0, -math.pi + 0.1))  # +0.2 rad across ±π
    p = h.at(1.25)
    assert p is not None
    assert (p.x, p.y) == pytest.approx((0.25, 0.5))
    assert wrap_angle(p.theta - (math.pi - 0.05)) == pytest.approx(0.0, abs=1e-12)
    assert h.at(1.0) == h.oldest
    assert h.at(2.0) == h.newest


def test_outside_the_history_is_unknown():
    h = PoseHistory(max_age=1.0)
    assert h.at(0.0) is None
    for k in range(30):
        h.add(Pose2D(0.1 * k, float(k), 0.0, 0.0))
    assert h.at(2.95) is None  # newer than the newest
    assert h.at(0.5) is None  # forgotten: older than max_age behind the newest
    assert h.oldest is not None and h.oldest.t >= 2.9 - 1.0 - 1e-9
    assert h.at(2.85) is not None


def test_refuses_out_of_order_and_non_finite_poses():
    h = PoseHistory()
    h.add(Pose2D(1.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="out of order"):
        h.add(Pose2D(1.0, 1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="finite"):
        h.add(Pose2D(2.0, math.nan, 0.0, 0.0))
    with pytest.raises(ValueError, match="max_age"):
        PoseHistory(0.0)
