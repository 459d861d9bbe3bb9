"""The node refuses the scans it cannot trust (issue 11): plain Python, no rclpy.

Each regression test reproduces a scan the node used to accept and drive on — a NaN
front sector of 120° or 180°, a declared angle_increment half the true one, 1 or 4
beams, a stamp 20 s or an hour ahead, −inf beams dropped instead of read as an obstacle
— and fails on the code before the fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.errors import ParameterError
from hybridnav.geometry.shapes2d import Polygon
from hybridnav.ros.faults import FAULTS, SOAK_FAULTS, ScanFaults
from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.ros.messages import BadMessage, scan_from_message, widest_gap
from hybridnav.ros.navigator import Navigator, NavigatorSettings, ScanRules
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.world import World

WALL = Polygon([(-0.9, -0.3), (-0.7, -0.3), (-0.7, 0.35), (-0.9, 0.35)])
RS = NavigatorSettings().controller["rs"]
FREE = [math.inf] * 360


def _robot():
    return KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                             radius=0.105, x=-1.4, y=0.05, theta=0.0)


def _nav(**kw):
    return Navigator(NavigatorSettings.from_mapping({"epsilon": 0.1, "kappa_r": 0.15, **kw}))


def _msg(rosmsg, t, scan):
    return rosmsg.scan(t, scan.ranges, angle_min=scan.angle_min,
                       angle_increment=scan.angle_increment, range_max=scan.range_max)


def _drive(rosmsg, nav, robot, spoil, t_max=20.0, dt=0.02, scan_every=5):
    """The node's loop without ROS: odometry every step, a scan every scan_every steps,
    ``spoil(t, msg)`` applied to each scan; a refusal stops the robot (the node's zero
    command).  Returns (reached, refusals, commands)."""
    k = 0
    refusals = []
    while robot.t < t_max:
        x, y, th = robot.pose
        nav.on_odometry(rosmsg.odom(robot.t, x, y, th), robot.t)
        if k % scan_every == 0:
            msg = spoil(robot.t, _msg(rosmsg, robot.t, robot.scan()))
            try:
                cmd = nav.on_scan(msg, robot.t)
            except BadMessage as e:
                cmd = nav.refuse(e)
                refusals.append(cmd)
            assert cmd is not None
            robot.command(cmd.nu, cmd.omega)
            if cmd.status == "reached":
                return True, refusals
        robot.step(dt)
        k += 1
    return False, refusals


# -- the reviewer's cases: the robot faced a wall and drove into it --------------------------


@pytest.mark.parametrize("fault", [f for f in FAULTS if f.expect in
                                   ("invalid_sector", "bad_geometry", "too_few_beams")],
                         ids=lambda f: f.name)
def test_a_degraded_scan_that_drove_into_the_wall_is_refused_and_the_robot_stays(
        rosmsg, fault):
    """Every scan spoilt: before the fix 120° NaN, a halved increment and 1 beam collided
    (clearance −8, −31, −27 mm) and 4 beams came 19 mm from the wall (rs = 30 mm); 180°
    of NaN is exactly the 50 % max_invalid_fraction allowed."""
    nav = _nav()
    robot = _robot()
    rng = np.random.default_rng(0)

    def spoil(t, msg):
        fault.apply(msg, rng)
        return msg

    reached, refusals = _drive(rosmsg, nav, robot, spoil, t_max=4.0)
    assert not reached
    assert nav.rejected == {fault.expect: len(refusals)} and len(refusals) >= 40
    assert all(c.is_stop and c.reason == fault.expect and c.detail for c in refusals)
    assert robot.path_length == 0.0 and robot.min_clearance >= RS - 1e-3
    assert nav.watchdog(robot.t).reason == "no_scan"  # never a usable scan


def test_a_stream_with_one_scan_in_three_degraded_still_arrives_safely(rosmsg):
    """The soak's classes at random into a third of the scans: each refused as it should
    be, the robot stops at each refusal and arrives on the good scans with clearance ≥ rs
    (phantom −inf obstacles are left out: see hybridnav.ros.faults.SOAK_FAULTS)."""
    nav = _nav()
    robot = _robot()
    faults = ScanFaults(rate=1 / 3, seed=3, faults=SOAK_FAULTS)
    reached, refusals = _drive(rosmsg, nav, robot, faults, t_max=40.0)
    assert reached
    assert robot.min_clearance >= RS - 1e-3
    assert set(faults.injected) == {f.name for f in SOAK_FAULTS}
    assert nav.rejected == faults.expected_refusals()
    assert len(refusals) == sum(faults.expected_refusals().values())


# -- 1. geometry ------------------------------------------------------------------------------


def test_a_halved_increment_is_refused_by_the_angle_max_check(rosmsg):
    inc = 2 * math.pi / 360
    msg = rosmsg.scan(0.0, [0.7] * 360, angle_increment=inc, angle_max=-math.pi + 359 * inc)
    scan_from_message(msg, "base_scan")
    msg.angle_increment = inc / 2
    with pytest.raises(BadMessage, match="angle_max") as e:
        scan_from_message(msg, "base_scan")
    assert e.value.reason == "bad_geometry"


@pytest.mark.parametrize(("off", "ok"), [(0.2, True), (-0.2, True), (0.3, False), (1.0, False)])
def test_angle_max_may_miss_the_last_beam_by_a_quarter_increment(rosmsg, off, ok):
    inc = math.radians(1.0)
    msg = rosmsg.scan(0.0, [0.7] * 100, angle_min=-0.5, angle_increment=inc,
                      angle_max=-0.5 + (99 + off) * inc)
    if ok:
        scan_from_message(msg, None)
    else:
        with pytest.raises(BadMessage, match="bad_geometry"):
            scan_from_message(msg, None)


@pytest.mark.parametrize(("amin", "amax", "inc"), [
    (0.0, 2 * math.pi, 2 * math.pi / 360),  # hls_lfcd_lds_driver (the Burger's LDS-01)
    (0.0, -359 * math.pi / 180, -math.pi / 180),  # the same, chronological_order
    (-math.pi, math.pi, 2 * math.pi / 359),  # Gazebo: first and last beam at ±π
])
def test_the_full_turn_conventions_of_real_drivers_are_accepted(rosmsg, amin, amax, inc):
    msg = rosmsg.scan(0.0, [0.7] * 360, angle_min=amin, angle_increment=inc, angle_max=amax)
    scan = scan_from_message(msg, "base_scan")
    assert len(scan) == 360


def test_the_end_of_turn_convention_is_only_for_a_full_turn(rosmsg):
    inc = math.radians(1.0)  # 180 beams over a half turn with angle_max one increment on
    msg = rosmsg.scan(0.0, [0.7] * 180, angle_min=0.0, angle_increment=inc, angle_max=180 * inc)
    with pytest.raises(BadMessage, match="bad_geometry"):
        scan_from_message(msg, None)


@pytest.mark.parametrize("kw", [
    {"angle_max": math.nan}, {"angle_increment": math.inf}, {"range_min": -0.1},
    {"range_min": 1.0}, {"range_max": 0.0}, {"range_max": math.inf},
])
def test_nonsense_geometry_is_refused(rosmsg, kw):
    with pytest.raises(BadMessage, match="bad_geometry"):
        scan_from_message(rosmsg.scan(0.0, [0.7] * 360, **kw), None)


def test_more_than_a_turn_of_beams_is_refused(rosmsg):
    with pytest.raises(BadMessage, match="more than one turn"):
        scan_from_message(rosmsg.scan(0.0, [0.7] * 400, angle_increment=math.radians(1)), None)


def test_a_range_min_the_controller_cannot_see_below_is_refused(rosmsg):
    nav = Navigator(NavigatorSettings())  # ra = 0.135
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    with pytest.raises(BadMessage, match="range_min_too_long"):
        nav.on_scan(rosmsg.scan(0.0, FREE, range_min=0.14), 0.0)
    assert nav.on_scan(rosmsg.scan(0.0, FREE, range_min=0.12), 0.0) is not None


# -- 2. too few beams -------------------------------------------------------------------------


def test_the_beam_spacing_rule_of_the_defaults():
    """Δθ_max = 2·asin(rs / (2(ra + γ))): 5.83° for rs 0.03, ra + γ = 0.295; 62 beams."""
    rules = Navigator(NavigatorSettings()).rules
    assert rules.vr == pytest.approx(0.295)
    assert math.degrees(rules.max_beam_gap) == pytest.approx(5.829, abs=1e-3)
    assert 2 * rules.vr * math.sin(rules.max_beam_gap / 2) == pytest.approx(RS)  # chord = rs
    assert rules.min_beams == 62
    assert rules.reach == math.pi  # ωmax·(scan_timeout + 1/watchdog_rate) > π/2


@pytest.mark.parametrize(("n", "ok"), [(1, False), (2, False), (4, False), (61, False),
                                       (62, True), (360, True)])
def test_scans_of_too_few_beams_are_refused(rosmsg, n, ok):
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    msg = rosmsg.scan(0.0, [math.inf] * n, angle_increment=2 * math.pi / n)
    if ok:
        assert nav.on_scan(msg, 0.0) is not None
    else:
        with pytest.raises(BadMessage, match="too_few_beams"):
            nav.on_scan(msg, 0.0)


def test_one_beam_straight_at_the_wall_is_refused(rosmsg):
    """The old node took one beam ahead reading 0.5 m as the whole world."""
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    with pytest.raises(BadMessage, match="too_few_beams") as e:
        nav.on_scan(rosmsg.scan(0.0, [0.5], angle_min=0.0, angle_increment=0.01), 0.0)
    assert "62 beams" in e.value.detail


# -- 3. invalid sectors -----------------------------------------------------------------------


def _scan(ranges, amin=-math.pi, inc=None):
    inc = 2 * math.pi / len(ranges) if inc is None else inc
    return LaserScan(amin, inc, ranges, range_max=1.0)


def test_widest_gap_wraps_at_pi_and_counts_the_unscanned_sector():
    r = np.full(360, 0.7)
    r[[357, 358, 359, 0, 1, 2]] = np.nan  # 6 NaN beams across the seam at ±π
    width, centre = widest_gap(_scan(r))
    assert math.degrees(width) == pytest.approx(7.0)
    assert abs(centre) == pytest.approx(math.pi - math.radians(0.5))
    # a 270° scan: the 90° behind it is a gap of 91° between its end beams
    s = LaserScan(-math.radians(135), math.radians(1), np.full(271, 0.7), range_max=1.0)
    assert math.degrees(widest_gap(s)[0]) == pytest.approx(90.0)
    assert widest_gap(s, reach=math.radians(100))[0] == pytest.approx(math.radians(1))
    assert widest_gap(_scan(np.full(10, np.nan)))[0] == 2 * math.pi


@pytest.mark.parametrize(("k", "ok"), [(1, True), (4, True), (5, False), (120, False),
                                       (180, False)])
def test_a_run_of_nan_beams_wider_than_the_beam_rule_is_refused(rosmsg, k, ok):
    """k NaN beams ahead at 1°: a gap of k + 1 degrees between usable beams; Δθ_max =
    5.83°.  120 and 180 NaN beams (the reviewer's front sectors) were accepted before."""
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    r = np.full(360, math.inf)
    r[180 - k // 2:180 - k // 2 + k] = math.nan
    msg = rosmsg.scan(0.0, r)
    if ok:
        assert nav.on_scan(msg, 0.0) is not None
    else:
        with pytest.raises(BadMessage, match="invalid_sector"):
            nav.on_scan(msg, 0.0)


def test_half_the_beams_spread_out_are_usable_and_the_global_cap_still_applies(rosmsg):
    r = np.full(360, math.inf)
    r[::2] = math.nan  # 50 %, gaps of 2°
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    assert nav.on_scan(rosmsg.scan(0.0, r), 0.0) is not None
    nav = Navigator(NavigatorSettings(max_invalid_fraction=0.4))
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    with pytest.raises(BadMessage, match="invalid_ranges"):
        nav.on_scan(rosmsg.scan(0.0, r), 0.0)


def test_a_blind_rear_is_allowed_only_where_the_robot_cannot_reach_before_the_next_scan():
    """A 270° LiDAR: refused with the defaults (reach = π); with ωmax = 0.5 rad/s the
    reach is 90° + 0.5·0.6 rad = 107°, and the 90° blind sector behind is outside it."""
    s = LaserScan(-math.radians(135), math.radians(1), np.full(271, math.inf), range_max=1.0)
    with pytest.raises(BadMessage, match="invalid_sector"):
        Navigator(NavigatorSettings()).rules.check(s)
    rules = ScanRules.for_settings(NavigatorSettings.from_mapping({"max_turn_rate": 0.5}),
                                   NavigatorSettings().controller_params())
    assert math.degrees(rules.reach) == pytest.approx(90 + math.degrees(0.3))
    rules.check(s)
    r = np.full(271, math.inf)
    r[30:40] = np.nan  # 11° of NaN at bearing −100°: inside the reach
    with pytest.raises(BadMessage, match="invalid_sector"):
        rules.check(LaserScan(-math.radians(135), math.radians(1), r, range_max=1.0))


# -- REP 117: −inf is an obstacle too close, not a dropped beam --------------------------------


def test_minus_inf_and_below_range_min_are_read_as_an_obstacle_at_range_min(rosmsg):
    r = [0.7] * 356 + [-math.inf, 0.05, -0.2, math.inf]
    scan = scan_from_message(rosmsg.scan(0.0, r, range_min=0.12), None)
    assert list(scan.ranges[356:359]) == [0.12, 0.12, 0.12]
    assert bool(scan.valid[356]) and np.isinf(scan.ranges[359])
    inv = scan_from_message(rosmsg.scan(0.0, r, range_min=0.12), None, below_range_min="invalid")
    assert inv.ranges[356] == 0.12 and np.isnan(inv.ranges[357]) and np.isnan(inv.ranges[358])


def test_minus_inf_straight_ahead_stops_the_advance(rosmsg):
    """Before the fix the −inf beams were dropped and the robot drove at νmax into what
    was too close to measure; now they are an obstacle at range_min = 0.12 < ra."""
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    r = [math.inf] * 360
    r[179:182] = [-math.inf] * 3  # bearings −1°, 0°, 1°
    cmd = nav.on_scan(rosmsg.scan(1.0, r, range_min=0.12, range_max=3.5), 1.0)
    assert cmd is not None and cmd.nu < 1e-3
    # with range_min = 0 the same beams are a return inside the robot: refused
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    with pytest.raises(BadMessage, match="return_inside_robot"):
        nav.on_scan(rosmsg.scan(1.0, r, range_min=0.0, range_max=3.5), 1.0)


# REP 117, each special value on its own: one beam straight ahead (bearing 0) of an
# otherwise empty 360° scan (range_min 0.12 < ra 0.135, range_max 3.5)

AHEAD = 180  # angle_min −π, 1° per beam


def _one_beam(rosmsg, t, value):
    r = [math.inf] * 360
    r[AHEAD] = value
    return rosmsg.scan(t, r, range_min=0.12, range_max=3.5)


def test_rep117_plus_inf_is_no_return_within_range_max(rosmsg):
    scan = scan_from_message(_one_beam(rosmsg, 0.0, math.inf), None)
    assert np.isposinf(scan.ranges[AHEAD]) and not bool(scan.valid[AHEAD])  # no return
    assert widest_gap(scan)[0] == pytest.approx(math.radians(1.0))  # but usable: no gap
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    cmd = nav.on_scan(_one_beam(rosmsg, 1.0, math.inf), 1.0)
    assert cmd is not None and cmd.status == "moving" and cmd.nu == pytest.approx(0.15)


def test_rep117_minus_inf_is_an_obstacle_at_range_min(rosmsg):
    scan = scan_from_message(_one_beam(rosmsg, 0.0, -math.inf), None)
    assert scan.ranges[AHEAD] == pytest.approx(0.12) and bool(scan.valid[AHEAD])  # a return
    assert scan.points([0.0, 0.0])[AHEAD] == pytest.approx([0.12, 0.0])  # ahead, at 0.12 m
    # the same with below_range_min: invalid (that applies to finite ranges only)
    inv = scan_from_message(_one_beam(rosmsg, 0.0, -math.inf), None, below_range_min="invalid")
    assert bool(inv.valid[AHEAD])
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    cmd = nav.on_scan(_one_beam(rosmsg, 1.0, -math.inf), 1.0)
    assert cmd is not None and cmd.nu < 1e-3  # too close ahead: no advance


def test_rep117_nan_is_an_invalid_measurement(rosmsg):
    scan = scan_from_message(_one_beam(rosmsg, 0.0, math.nan), None)
    assert np.isnan(scan.ranges[AHEAD]) and not bool(scan.valid[AHEAD])
    assert widest_gap(scan) == (pytest.approx(math.radians(2.0)), pytest.approx(0.0))
    # one NaN beam is a 2° gap (< Δθ_max = 5.83°): used, and the robot drives on
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    cmd = nav.on_scan(_one_beam(rosmsg, 1.0, math.nan), 1.0)
    assert cmd is not None and cmd.nu == pytest.approx(0.15)
    # NaN ahead over 7 beams is a gap of 8° > Δθ_max: refused, never read as free space
    r = [math.inf] * 360
    r[AHEAD - 3:AHEAD + 4] = [math.nan] * 7
    with pytest.raises(BadMessage, match="invalid_sector"):
        nav.on_scan(rosmsg.scan(1.1, r, range_min=0.12, range_max=3.5), 1.1)


def test_rep117_values_in_a_real_float32_laserscan():
    """The rclpy message stores float32: −inf still lands exactly at the (float32)
    range_min and counts as a return."""
    pytest.importorskip("sensor_msgs.msg", reason="the 'ros' extra is not installed",
                        exc_type=ImportError)
    from sensor_msgs.msg import LaserScan as LaserScanMsg

    msg = LaserScanMsg()
    msg.header.frame_id = "base_scan"
    msg.angle_min, msg.angle_increment = -math.pi, 2 * math.pi / 360
    msg.angle_max = msg.angle_min + 359 * msg.angle_increment
    msg.range_min, msg.range_max = 0.12, 3.5
    r = [1.0] * 360
    r[0:4] = [math.inf, -math.inf, math.nan, 0.05]
    msg.ranges = r
    scan = scan_from_message(msg, "base_scan")
    assert np.isposinf(scan.ranges[0]) and np.isnan(scan.ranges[2])
    assert scan.ranges[1] == scan.ranges[3] == scan.range_min
    assert scan.valid[1:4].tolist() == [True, False, True]


# -- 4. stamps ahead of the clock -------------------------------------------------------------


@pytest.mark.parametrize("ahead", [20.0, 3600.0])
def test_a_future_stamp_is_refused_and_locks_nothing_out(rosmsg, ahead):
    """The old node queued the scan and refused every later one as out of order until
    the clock passed it (20 s, or an hour)."""
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    with pytest.raises(BadMessage, match="future_stamp") as e:
        nav.on_scan(rosmsg.scan(1.0 + ahead, FREE), 1.0)
    assert nav.refuse(e.value).is_stop
    nav.on_odometry(rosmsg.odom(1.05, -1.0, 0.0, 0.0), 1.05)
    cmd = nav.on_scan(rosmsg.scan(1.05, FREE), 1.05)  # the next good scan, 50 ms later
    assert cmd is not None and cmd.status == "moving" and cmd.nu > 0.1
    assert nav.watchdog(1.1) is None
    assert nav.rejected == {"future_stamp": 1}


def test_future_odometry_is_refused_and_locks_nothing_out(rosmsg):
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    with pytest.raises(BadMessage, match="future_stamp"):
        nav.on_odometry(rosmsg.odom(21.0, -1.0, 0.0, 0.0), 1.02)
    nav.on_odometry(rosmsg.odom(1.04, -1.0, 0.0, 0.0), 1.04)  # not "out of order"
    assert nav.on_scan(rosmsg.scan(1.04, FREE), 1.04) is not None


def test_a_stamp_slightly_ahead_is_used_but_keeps_no_scan_fresh_past_the_timeout(rosmsg):
    """Within max_future_stamp (0.1 s) a scan is used; for the watchdog it is as old as
    its arrival, so it is stale scan_timeout after it arrived, not after its stamp."""
    nav = Navigator(NavigatorSettings(scan_timeout=0.5, odom_timeout=0.5))
    nav.on_odometry(rosmsg.odom(1.09, -1.0, 0.0, 0.0), 1.0)
    assert nav.on_scan(rosmsg.scan(1.09, FREE), 1.0) is not None
    assert nav.watchdog(1.49) is None
    assert nav.watchdog(1.51).reason == "stale_scan"
    with pytest.raises(BadMessage, match="future_stamp"):
        nav.on_scan(rosmsg.scan(1.2, FREE), 1.09)


def test_a_queued_scan_waits_no_longer_than_scan_timeout_after_its_arrival(rosmsg):
    nav = Navigator(NavigatorSettings(scan_timeout=0.5))
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    assert nav.on_scan(rosmsg.scan(1.08, FREE), 1.0) is None  # ahead of the odometry
    assert nav.on_odometry(rosmsg.odom(1.01, -1.0, 0.0, 0.0), 1.51) is None
    assert nav.rejected == {"stale_scan": 1}


# -- 5. every refusal stops, says why and counts ----------------------------------------------


def test_a_refusal_is_a_zero_command_with_the_reason(rosmsg):
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    assert nav.on_scan(rosmsg.scan(1.0, FREE), 1.0).nu > 0.1
    r = np.full(360, math.inf)
    r[120:240] = np.nan
    with pytest.raises(BadMessage) as e:
        nav.on_scan(rosmsg.scan(1.1, r), 1.1)
    cmd = nav.refuse(e.value)
    assert cmd.is_stop and cmd.status == "stopped" and cmd.reason == "invalid_sector"
    assert "121.0°" in cmd.detail and nav.last_command is cmd
    assert nav.rejected == {"invalid_sector": 1} and nav.last_refusal is e.value


@pytest.mark.parametrize(("key", "value"), [
    ("max_future_stamp", -0.1), ("max_future_stamp", 0.5), ("max_future_stamp", math.nan),
    ("below_range_min", "drop"), ("below_range_min", 0),
])
def test_the_new_parameters_are_checked_at_start_up(key, value):
    with pytest.raises(ParameterError) as e:
        Navigator(NavigatorSettings.from_mapping({key: value}))
    assert key in str(e.value)
