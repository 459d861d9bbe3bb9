import math

import pytest

from hybridnav.errors import ParameterError
from hybridnav.geometry.shapes2d import Polygon
from hybridnav.ros.kinematic_sim import KinematicUnicycle
from hybridnav.ros.messages import BadMessage
from hybridnav.ros.navigator import Navigator, NavigatorSettings
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

WALL = Polygon([(-0.9, -0.3), (-0.7, -0.3), (-0.7, 0.35), (-0.9, 0.35)])


def _scan_msg(rosmsg, t, scan, frame="base_scan"):
    return rosmsg.scan(t, scan.ranges, frame, angle_min=scan.angle_min,
                       angle_increment=scan.angle_increment, range_max=scan.range_max)


def _loop(rosmsg, nav, robot, goal=(0.0, 0.0), t_max=40.0, dt=0.02, scan_every=5):
    """The node's loop without ROS: odometry every step, a scan every scan_every steps."""
    k = 0
    modes = []
    while robot.t < t_max:
        x, y, th = robot.pose
        nav.on_odometry(rosmsg.odom(robot.t, x + goal[0], y + goal[1], th), robot.t)
        if k % scan_every == 0:
            cmd = nav.on_scan(_scan_msg(rosmsg, robot.t, robot.scan()), robot.t)
            assert cmd is not None
            robot.command(cmd.nu, cmd.omega)
            if not modes or modes[-1] != cmd.mode:
                modes.append(cmd.mode)
            if cmd.status == "reached":
                return True, modes
        robot.step(dt)
        k += 1
    return False, modes


@pytest.mark.parametrize("goal", [(0.0, 0.0), (3.0, -2.0)])
def test_the_loop_goes_round_a_wall_to_the_goal(rosmsg, goal):
    """The controllers put the target at the origin: a goal elsewhere is a translation."""
    nav = Navigator(NavigatorSettings.from_mapping(
        {"epsilon": 0.1, "kappa_r": 0.15, "goal_x": goal[0], "goal_y": goal[1]}))
    robot = KinematicUnicycle(World((WALL,)), Lidar2D(range=1.0, resolution_deg=1.0),
                              radius=0.105, x=-1.4, y=0.05, theta=0.0)
    reached, modes = _loop(rosmsg, nav, robot, goal)
    assert reached
    assert robot.min_clearance > 0.0
    assert modes[:3] == [0, 1, 0]  # around the wall in obstacle avoidance, then home
    assert nav.rejected == {}


def test_a_scan_waits_for_odometry_at_its_stamp(rosmsg):
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    ranges = [math.inf] * 360
    assert nav.on_scan(rosmsg.scan(1.05, ranges), 1.05) is None  # newer than the odometry
    cmd = nav.on_odometry(rosmsg.odom(1.1, -0.9, 0.0, 0.0), 1.1)
    assert cmd is not None and cmd.stamp == pytest.approx(1.05)
    assert cmd.nu == pytest.approx(0.15)  # νmax towards the goal straight ahead
    assert abs(cmd.omega) < 1e-9
    assert cmd.mode == 0


def test_the_watchdog_stops_the_robot_without_fresh_scans(rosmsg):
    s = NavigatorSettings(scan_timeout=0.5, odom_timeout=0.3)
    nav = Navigator(s)
    cmd = nav.watchdog(0.0)
    assert cmd is not None and cmd.is_stop and cmd.reason == "no_scan"
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    assert nav.on_scan(rosmsg.scan(1.0, [math.inf] * 360), 1.0) is not None
    assert nav.watchdog(1.2) is None
    cmd = nav.watchdog(1.41)
    assert cmd is not None and cmd.reason == "stale_odometry"
    nav.on_odometry(rosmsg.odom(1.45, -1.0, 0.0, 0.0), 1.45)
    cmd = nav.watchdog(1.51)
    assert cmd is not None and cmd.is_stop and cmd.reason == "stale_scan"
    # a late scan is refused, and does not refresh the watchdog
    with pytest.raises(BadMessage, match="stale_scan"):
        nav.on_scan(rosmsg.scan(0.9 + 0.1, [math.inf] * 360), 1.6)
    # bad scans do not refresh it either
    for t in (1.5, 1.55):
        with pytest.raises(BadMessage):
            nav.on_scan(rosmsg.scan(t, [math.nan] * 360), t)
    assert nav.watchdog(1.6).reason == "stale_scan"


def test_a_new_goal_restarts_the_hybrid_state(rosmsg):
    nav = Navigator(NavigatorSettings())
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    nav.on_scan(rosmsg.scan(0.0, [math.inf] * 360), 0.0)
    assert nav.q is not None and nav.q.hit_point == pytest.approx((-1.0, 0.0))
    nav.set_goal(2.0, 0.0)
    assert nav.q is None
    nav.on_odometry(rosmsg.odom(0.1, -1.0, 0.0, math.pi / 2), 0.1)
    cmd = nav.on_scan(rosmsg.scan(0.1, [math.inf] * 360), 0.1)
    assert nav.q.hit_point == pytest.approx((-3.0, 0.0))  # target frame
    assert cmd.hit_point == pytest.approx((-1.0, 0.0))  # odometry frame
    # heading +y, the new goal along +x: turn right at ωmax (4.48), ν from (4.47)
    assert cmd.omega == pytest.approx(-2.84)
    assert cmd.nu == pytest.approx(0.15)  # min(‖κs x‖ cos²(π/4), νmax) = min(1.5, 0.15)


def test_scans_shorter_than_2alpha_are_refused(rosmsg):
    nav = Navigator(NavigatorSettings.from_mapping({"alpha": 0.3}))
    nav.on_odometry(rosmsg.odom(0.0, -1.0, 0.0, 0.0), 0.0)
    with pytest.raises(BadMessage, match="range_too_short"):
        nav.on_scan(rosmsg.scan(0.0, [0.5] * 360, range_max=0.5), 0.0)


@pytest.mark.parametrize(
    ("key", "value"),
    [("alpha", 0.1), ("gamma", 0.2), ("gamma_s", 0.2), ("kappa_s", 0.0), ("direction", 2),
     ("smoothing_beams", 2), ("max_speed", -1.0), ("scan_timeout", 0.0),
     ("epsilon", 0.135), ("epsilon", 0.15), ("alpha", "0.3"), ("n", 1.5),
     ("scan_frame", 3), ("control_rate", 0.0)],
)
def test_bad_parameters_name_the_key(key, value):
    with pytest.raises(ParameterError) as e:
        Navigator(NavigatorSettings.from_mapping({key: value}))
    assert key in str(e.value)


def test_the_defaults_pass_the_unicycle_band_check_at_the_lidar_rate():
    """The defaults (the fig4-20 layers) pass at 5 Hz; a LiDAR rate far below the
    Burger's does not (the unicycle check names the rate)."""
    nav = Navigator(NavigatorSettings())
    assert (nav.params.gamma, nav.params.gamma_s, nav.params.epsilon) == (0.16, 0.12, 0.12)
    s = NavigatorSettings.from_mapping({"alpha": 1, "goal_x": 2})
    assert s.controller["alpha"] == 1.0 and type(s.controller["alpha"]) is float
    assert s.goal_x == 2.0 and type(s.goal_x) is float
    with pytest.raises(ParameterError, match="control_rate"):
        Navigator(NavigatorSettings(control_rate=0.5))


def test_unknown_parameters_are_refused():
    with pytest.raises(ParameterError, match="unknown"):
        NavigatorSettings.from_mapping({"alfa": 0.3})


def test_odometry_lagging_by_more_than_a_scan_period_loses_no_update(rosmsg):
    """Two scans wait for odometry; when it passes both, both are used, in stamp order,
    each at its own pose; one that waits longer than scan_timeout is dropped as stale."""
    nav = Navigator(NavigatorSettings(scan_timeout=0.5))
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    free = [math.inf] * 360
    assert nav.on_scan(rosmsg.scan(1.1, free), 1.1) is None
    assert nav.on_scan(rosmsg.scan(1.2, free), 1.2) is None
    with pytest.raises(BadMessage, match="out_of_order"):
        nav.on_scan(rosmsg.scan(1.15, free), 1.2)
    assert nav.updates == 0
    cmd = nav.on_odometry(rosmsg.odom(1.25, -0.9, 0.0, 0.0), 1.25)
    assert nav.updates == 2
    assert cmd is not None and cmd.stamp == pytest.approx(1.2)
    assert nav.last_scan_stamp == pytest.approx(1.2)
    # a scan whose odometry never comes within scan_timeout is refused as stale
    assert nav.on_scan(rosmsg.scan(1.3, free), 1.3) is None
    assert nav.on_odometry(rosmsg.odom(1.28, -0.9, 0.0, 0.0), 1.9) is None
    assert nav.rejected == {"stale_scan": 1}  # (a refused message is counted by the node)
    assert nav.on_odometry(rosmsg.odom(1.35, -0.9, 0.0, 0.0), 1.95) is None  # gone
    assert nav.updates == 2


def test_a_scan_is_paired_with_the_pose_interpolated_at_its_stamp(rosmsg):
    """The scan of t = 1.1 arrives after the odometry of 1.2: the update uses the pose at
    1.1 (halfway), not the newest one (the first update sets h = x, Theorem 4.1)."""
    nav = Navigator(NavigatorSettings(goal_x=1.0, goal_y=0.0))
    nav.on_odometry(rosmsg.odom(1.0, -1.0, 0.0, 0.0), 1.0)
    nav.on_odometry(rosmsg.odom(1.2, -0.8, 0.2, 0.4), 1.2)
    cmd = nav.on_scan(rosmsg.scan(1.1, [math.inf] * 360), 1.2)
    assert cmd is not None and cmd.stamp == pytest.approx(1.1)
    assert cmd.hit_point == pytest.approx((-0.9, 0.1))  # odometry frame
    assert nav.q.hit_point == pytest.approx((-1.9, 0.1))  # target frame
    # (4.48) at the interpolated pose: θ = 0.2, θd = atan2(0 − 0.1, 1 − (−0.9)); the
    # newest pose (θ = 0.4 at (−0.8, 0.2)) would give −1.39
    theta_d = math.atan2(-0.1, 1.9)
    assert cmd.omega == pytest.approx(-2.84 * math.sin(0.2 - theta_d))
