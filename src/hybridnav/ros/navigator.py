"""The ROS 2 node's logic without ROS: settings, scan/pose pairing, staleness, one step.

:class:`Navigator` is what :class:`hybridnav.ros.node.HybridnavNode` calls from its
callbacks; everything here is plain Python and tested without rclpy.

One control update per accepted scan (the thesis's Turtlebot3 runs Algorithms 3–4 at
the LiDAR's 5 Hz, §4.7.1):

1. the scan is converted and checked: its stamp (not ahead of the clock by more than
   ``max_future_stamp``), its geometry and REP 117 values
   (:func:`~hybridnav.ros.messages.scan_from_message`), then what the controller needs
   from it (:class:`ScanRules`: range_max > 2α, range_min < ra, beams dense enough, no
   invalid sector wider than the controller can tolerate);
2. it is paired with the pose at its stamp, interpolated in a short odometry history
   (:class:`~hybridnav.ros.pose_history.PoseHistory`); a scan newer than the newest
   odometry waits until odometry passes its stamp (several may wait, and are then used
   in stamp order, so odometry lagging by more than a scan period loses no update; one
   still waiting ``scan_timeout`` after its stamp is dropped as stale);
3. the pose is translated into the target frame (the controllers put the target at the
   origin): x = (x − g_x, y − g_y), θ unchanged;
4. ``UnicycleController.step(pose, q, perception)`` — the same call the simulators make —
   with a perception that answers from that one scan taken at that pose (chapter 4: the
   virtual ring of :class:`~hybridnav.perception.ring2d.RingScanPerception`), built by
   :func:`hybridnav.assembly.scan_perception_2d` as for every scenario run from a LiDAR;
5. within ``goal_tolerance`` of the goal the command is zero (``reached``).

The robot is stopped (zero command, :meth:`Navigator.watchdog`) while no scan has been
accepted for ``scan_timeout`` seconds (missing, stale, or only bad scans) or no odometry
for ``odom_timeout``; a scan that arrives more than ``scan_timeout`` after its stamp is
refused as stale.  Every refused scan or odometry message also stops it at once
(:meth:`Navigator.refuse`: a zero command whose reason is the refusal's).

**Stamps ahead of the clock.**  A scan or odometry message stamped more than
``max_future_stamp`` after the node's clock is refused (``future_stamp``): it never
enters the waiting queue, so it cannot hold back the scans after it, which must have
later stamps.  An accepted message stamped up to ``max_future_stamp`` ahead counts, for
the watchdog, as received at its arrival (the freshness of a scan is min(stamp,
arrival)), so no stamp keeps the robot moving, or the node locked out, for longer than
``scan_timeout`` / ``odom_timeout``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.errors import ParameterError
from hybridnav.perception.base import Observation
from hybridnav.ros.messages import (
    BadMessage,
    pose_from_odometry,
    scan_from_message,
    stamp_seconds,
    widest_gap,
)
from hybridnav.ros.parameters import CONTROLLER_TYPE, NavigatorSettings
from hybridnav.ros.pose_history import Pose2D, PoseHistory
from hybridnav.sensors.scan import LaserScan

__all__ = ["Command", "Navigator", "NavigatorSettings", "OneScanPerception", "ScanRules"]

@dataclass(frozen=True)
class ScanRules:
    """What the controller needs from a scan, derived from its parameters (the checks of
    :meth:`check`, each a :class:`~hybridnav.ros.messages.BadMessage` with its reason).

    **The distance the controller acts on.**  Algorithms 3–4 act on the obstacle points
    within the virtual ring's radius vr = ra + γ of the robot (4.40): the band
    N_γ(D_ra) in which it follows a boundary, the ring that reshapes it, the landing layer
    β = ra + γs < vr.  What it must not miss is an obstacle within vr.

    **Beam spacing (``too_few_beams``).**  Two adjacent beams Δθ apart are, at a distance
    ρ ≤ vr, at most the chord 2ρ·sin(Δθ/2) ≤ 2vr·sin(Δθ/2) apart, so an obstacle part
    within vr that no beam hits is narrower than that chord.  The rule: that chord is at
    most the safety margin rs, so every obstacle feature at least rs wide within vr is
    hit, and one that hides between two beams is thinner than the margin the controller
    keeps beyond the robot's radius r::

        Δθ ≤ Δθ_max = 2·arcsin(rs / (2(ra + γ))),   n ≥ ⌈2π / Δθ_max⌉ beams for 360°.

    Two consequences at Δθ_max: a flat face whose nearest point lies between two beams
    is seen at most vr·(1/cos(Δθ_max/2) − 1) too far (1.3 mm with the defaults), and a
    corner of interior angle ≥ 90° pointing between two beams protrudes by at most half
    the chord, rs/2.  Defaults (r 0.105, rs 0.03, γ 0.16): vr = 0.295 m, Δθ_max = 5.83°,
    ≥ 62 beams over 360°; the Burger's 1° LDS-01 passes, scans of 1 or 4 beams do not
    (with 4 beams the controller of the defaults reached 19 mm from a wall, rs = 30 mm;
    with 1 it collided).  One beam has no spacing at all and is always refused.

    **Invalid sectors (``invalid_sector``).**  A run of k invalid (NaN) beams is a wider
    spacing there: between the usable beams on either side lies a gap of (k + 1)·Δθ, and
    the argument above holds with the gap in place of Δθ.  So the rule is the same bound
    on the widest gap between consecutive usable beams (:func:`~hybridnav.ros.messages.
    widest_gap`), which counts the part of the circle the scan does not cover and wraps
    at ±π — not a fraction of the beams: 50 % of the beams spread one in two leave a 2°
    gap (fine), the same 50 % in one block hide half the circle.  The gap is checked
    where the robot can move before another scan is checked: the *reach sector*
    |bearing| < φ_reach = min(π, π/2 + ωmax·T_hold), T_hold = scan_timeout +
    1/watchdog_rate the longest a command computed from one scan is held (the next scan
    replaces it, a refused one stops the robot, and without scans the watchdog stops it
    once the scan is scan_timeout old, checked at watchdog_rate).  The unicycle moves
    forward only (ν ≥ 0, (4.47)) and turns by at most ωmax·T_hold meanwhile, so each of
    its displacements from the scan's pose points within ωmax·T_hold of the scan's
    heading, and its distance to any point beyond φ_reach does not decrease until a new
    scan is checked.  With the defaults ωmax·T_hold = 2.84 · 0.6 rad > π/2: φ_reach = π,
    the whole circle is checked.  This refuses far more than a sector "covering the
    direction of motion wider than what an obstacle at vr subtends" (the robot's disk
    sweeps 2·arcsin(ra/vr) = 54° at vr): any gap over Δθ_max = 5.83°, e.g. the 120° and
    180° NaN front sectors that ``max_invalid_fraction`` = 0.5 let through.

    **Ranges.**  range_max > 2α (§4.6: the ring needs points up to 2α away, the reshaping
    (4.4)); range_min < ra: an obstacle nearer than range_min comes as −inf (REP 117) and
    is read at range_min, which is a distance the controller reacts to (inside D_ra) only
    if range_min < ra.  A return nearer than the robot's radius r (``return_inside_robot``)
    contradicts the robot's footprint — a collision, the robot's own body, or a −inf read
    at a range_min below r — and the controller's geometry (the normal x − Π, the ring
    through Π) does not apply: the scan is refused and the robot stopped.
    """

    alpha: float
    r: float
    ra: float
    vr: float
    rs: float
    max_beam_gap: float
    """Δθ_max (rad)."""
    reach: float
    """φ_reach (rad), at most π."""

    @classmethod
    def for_settings(cls, settings: NavigatorSettings, params: Any) -> ScanRules:
        ra = float(params.r + params.rs)
        vr = ra + float(params.gamma)
        hold = settings.scan_timeout + 1.0 / settings.watchdog_rate
        max_turn_rate = settings.unicycle_params().max_turn_rate
        return cls(
            alpha=float(params.alpha),
            r=float(params.r),
            ra=ra,
            vr=vr,
            rs=float(params.rs),
            max_beam_gap=2.0 * math.asin(min(1.0, params.rs / (2.0 * vr))),
            reach=min(math.pi, 0.5 * math.pi + max_turn_rate * hold),
        )

    @property
    def min_beams(self) -> int:
        """The fewest beams of a 360° scan: ⌈2π / Δθ_max⌉."""
        return math.ceil(2.0 * math.pi / self.max_beam_gap - 1e-9)

    def check(self, scan: LaserScan) -> None:
        """BadMessage (``range_too_short``, ``range_min_too_long``, ``too_few_beams``,
        ``invalid_sector``, ``return_inside_robot``) for a scan the controller cannot act
        on safely."""
        if not scan.range_max > 2.0 * self.alpha:
            raise BadMessage(
                "range_too_short",
                f"range_max = {scan.range_max:g} must exceed 2α = {2 * self.alpha:g} (§4.6)",
            )
        if not scan.range_min < self.ra:
            raise BadMessage(
                "range_min_too_long",
                f"range_min = {scan.range_min:g} must be below ra = {self.ra:g}: nearer "
                "obstacles could not be told from safe ones",
            )
        limit = self.max_beam_gap * (1.0 + 1e-9)
        deg = math.degrees
        n = len(scan)
        if n < 2 or scan.angle_increment > limit:
            raise BadMessage(
                "too_few_beams",
                f"{n} beam{'s' * (n != 1)} at {deg(scan.angle_increment):.3g}°: the "
                f"controller needs beams at most Δθ_max = 2·asin(rs/(2(ra + γ))) = "
                f"{deg(self.max_beam_gap):.3g}° apart (≥ {self.min_beams} beams over 360°)",
            )
        width, centre = widest_gap(scan, self.reach)
        if width > limit:
            raise BadMessage(
                "invalid_sector",
                f"no usable beam over {deg(width):.1f}° around bearing {deg(centre):.0f}° "
                f"(NaN beams or outside the scan); at most Δθ_max = "
                f"{deg(self.max_beam_gap):.3g}° within ±{deg(self.reach):.0f}° of the heading",
            )
        r = scan.ranges
        with np.errstate(invalid="ignore"):
            inside = r < max(self.r, 1e-9)
        if np.any(inside):
            i = int(np.argmax(inside))
            raise BadMessage(
                "return_inside_robot",
                f"a return at {float(r[i]):.3g} m (bearing {deg(float(scan.angles[i])):.0f}°) "
                f"is inside the robot's radius r = {self.r:g} m",
            )


@dataclass(frozen=True)
class Command:
    """What the node publishes: (ν, ω) and why, with the controller's state.

    ``status``: ``moving`` (a control update), ``reached`` (within goal_tolerance: zero),
    ``stopped`` (zero; ``reason`` says why: ``no_scan``, ``stale_scan``, ``no_odometry``,
    ``stale_odometry``, ``shutdown``, or the reason of a refused message —
    ``invalid_sector``, ``future_stamp``, ... — with ``detail``).  ``hit_point`` is in the
    odometry frame.
    """

    nu: float
    omega: float
    status: str
    reason: str = ""
    mode: int | None = None
    hit_point: tuple[float, float] | None = None
    stamp: float = math.nan
    """The stamp of the scan the command answers (NaN for a stop)."""
    compute_s: float = math.nan
    """Wall time of the control update: the message's conversion and checks, then the
    pairing, perception and step (not the time a scan waited for odometry)."""
    detail: str = ""
    """Why, in words (a refused message's explanation)."""

    @property
    def is_stop(self) -> bool:
        return self.nu == 0.0 and self.omega == 0.0


class OneScanPerception:
    """A :class:`~hybridnav.perception.base.Perception2D` answering from one scan taken
    at the robot's pose: ``observe(x)`` is ``perception.observe_scan(scan, x, heading)``."""

    def __init__(self, perception: Any, scan: LaserScan, heading: float) -> None:
        self.perception = perception
        self.scan = scan
        self.heading = float(heading)

    def observe(self, x: NDArray[np.float64]) -> Observation:
        obs: Observation = self.perception.observe_scan(self.scan, x, self.heading)
        return obs


class Navigator:
    """The node's state machine (see the module docstring).  Times are the node clock's
    seconds (``now``), stamps the messages'."""

    def __init__(self, settings: NavigatorSettings) -> None:
        from hybridnav.assembly import scan_perception_2d
        from hybridnav.control.registry import family
        from hybridnav.control.unicycle import UnicycleController, unicycle_check

        settings.check()
        self.settings = settings
        self.params = settings.controller_params()
        uparams = settings.unicycle_params()
        unicycle_check(self.params, uparams, settings.control_rate)
        fam = family(CONTROLLER_TYPE)
        self.unicycle = UnicycleController(fam.make_controller(self.params), uparams)
        try:  # the perception checks the window (odd, ≥ 1); no range noise is assumed
            self.perception = scan_perception_2d(fam, self.params, settings.smoothing_beams, 0.0)
        except ValueError as e:
            raise ParameterError(
                "smoothing_beams", str(e).removeprefix("smoothing_beams ")
            ) from None
        self.rules = ScanRules.for_settings(settings, self.params)
        self.history = PoseHistory(settings.history)
        self.goal = (float(settings.goal_x), float(settings.goal_y))
        self.q: Any = None
        """The controller's discrete state; None until the first update (and after a new
        goal): then ``initial_state`` at the pose of that update."""
        self.last_scan_stamp: float | None = None
        self.last_scan_time: float | None = None
        """The freshness of the last used scan: min(its stamp, its arrival)."""
        self._odom_time: float | None = None
        """The freshness of the newest odometry: min(its stamp, its arrival)."""
        self.last_refusal: BadMessage | None = None
        self.last_command: Command | None = None
        self.rejected: dict[str, int] = {}
        self.updates = 0
        self._pending: list[tuple[float, LaserScan, float, float]] = []
        """Accepted scans newer than the newest odometry: (stamp, scan, conversion time,
        arrival), in stamp order."""
        self.last_accepted: tuple[float, LaserScan] | None = None
        """The last scan that passed the checks (stamp, scan)."""

    # -- inputs ----------------------------------------------------------------------------

    def set_goal(self, x: float, y: float) -> None:
        """A new goal (odometry frame): the hybrid state restarts at the next update."""
        if not (math.isfinite(x) and math.isfinite(y)):
            raise BadMessage("bad_pose", f"goal ({x}, {y}) is not finite")
        self.goal = (float(x), float(y))
        self.q = None

    def reject(self, err: BadMessage) -> None:
        """Count a refused message."""
        self.rejected[err.reason] = self.rejected.get(err.reason, 0) + 1
        self.last_refusal = err

    def refuse(self, err: BadMessage) -> Command:
        """Count a refused scan or odometry message and stop the robot: the zero command
        to publish, with the refusal's reason and detail."""
        self.reject(err)
        return self.stop(err.reason, err.detail)

    def _check_stamp(self, t: float, now: float, what: str) -> None:
        f = self.settings.max_future_stamp
        if t - now > f:
            raise BadMessage(
                "future_stamp",
                f"{what} stamped {t:.3f} s, {t - now:.3g} s ahead of the clock ({now:.3f} s; "
                f"max_future_stamp = {f:g} s)",
            )

    def on_odometry(self, msg: Any, now: float) -> Command | None:
        """Record an odometry message; returns the update of the newest scan that was
        waiting for it, if any (older waiting scans are used first, in order).
        BadMessage for a message the node refuses."""
        pose = pose_from_odometry(msg, self.settings.odom_frame)
        newest = self.history.newest
        if newest is not None and not pose.t > newest.t:
            raise BadMessage("out_of_order", f"odometry stamp {pose.t} not after {newest.t}")
        return self.add_pose(pose, now)

    def add_pose(self, pose: Pose2D, now: float) -> Command | None:
        """:meth:`on_odometry` for a pose already converted (BadMessage ``future_stamp``)."""
        self._check_stamp(pose.t, now, "odometry")
        self.history.add(pose)
        self._odom_time = min(pose.t, now)
        return self._try_pending(now)

    def on_scan(self, msg: Any, now: float) -> Command | None:
        """A LaserScan message: the update at its stamp, or None while it waits for
        odometry.  BadMessage for a scan the node refuses (it is not used)."""
        t0 = time.perf_counter()
        t = stamp_seconds(msg)
        self._check_stamp(t, now, "scan")
        s = self.settings
        scan = scan_from_message(msg, s.scan_frame, s.max_invalid_fraction, s.below_range_min)
        return self.on_laser_scan(t, scan, now, time.perf_counter() - t0)

    def on_laser_scan(
        self, t: float, scan: LaserScan, now: float, convert_s: float = 0.0
    ) -> Command | None:
        """:meth:`on_scan` for a scan already converted (in ``convert_s`` seconds), taken
        at time t."""
        s = self.settings
        self._check_stamp(t, now, "scan")
        self.rules.check(scan)
        if now - t > s.scan_timeout:
            raise BadMessage("stale_scan", f"scan stamped {t:.3f} arrived at {now:.3f}")
        last = self._pending[-1][0] if self._pending else self.last_scan_stamp
        if last is not None and not t > last:
            raise BadMessage("out_of_order", f"scan stamp {t} not after {last}")
        self.last_accepted = (t, scan)
        newest = self.history.newest
        if newest is None or t > newest.t:
            self._pending.append((t, scan, convert_s, now))
            self._drop_stale_pending(now)
            return None
        return self._update(t, scan, convert_s, now)

    def _drop_stale_pending(self, now: float) -> None:
        timeout = self.settings.scan_timeout
        while self._pending and now - min(self._pending[0][0], self._pending[0][3]) > timeout:
            self._pending.pop(0)
            self.reject(BadMessage("stale_scan", "no odometry reached the scan's stamp"))

    def _try_pending(self, now: float) -> Command | None:
        """Use the waiting scans odometry has now passed, oldest first; the last command."""
        self._drop_stale_pending(now)
        newest = self.history.newest
        cmd: Command | None = None
        while self._pending and newest is not None and self._pending[0][0] <= newest.t:
            t, scan, convert_s, arrival = self._pending.pop(0)
            try:
                cmd = self._update(t, scan, convert_s, arrival)
            except BadMessage as e:
                self.reject(e)
        return cmd

    def _update(self, t: float, scan: LaserScan, convert_s: float, arrival: float) -> Command:
        t0 = time.perf_counter()
        pose = self.history.at(t)
        if pose is None:
            raise BadMessage("no_pose", f"no odometry around the scan's stamp {t:.3f}")
        gx, gy = self.goal
        x = np.array([pose.x - gx, pose.y - gy, pose.theta])
        if self.q is None:
            self.q = self.unicycle.initial_state(x)
        perception = OneScanPerception(self.perception, scan, pose.theta)
        try:
            (nu, omega), q = self.unicycle.step(x, self.q, perception)
        except (ArithmeticError, ValueError) as e:  # never let a scan crash the node
            raise BadMessage("controller_error", f"{type(e).__name__}: {e}") from None
        if not (math.isfinite(nu) and math.isfinite(omega)):
            raise BadMessage("non_finite_command", f"the controller gave ({nu}, {omega})")
        self.q = q
        self.last_scan_stamp = t
        self.last_scan_time = min(t, arrival)
        self.updates += 1
        status = "moving"
        if math.hypot(float(x[0]), float(x[1])) <= self.settings.goal_tolerance:
            nu, omega, status = 0.0, 0.0, "reached"
        cmd = Command(
            float(nu),
            float(omega),
            status,
            mode=self.unicycle.mode(q),
            hit_point=self._hit_point(q),
            stamp=t,
            compute_s=convert_s + (time.perf_counter() - t0),
        )
        self.last_command = cmd
        return cmd

    def _hit_point(self, q: Any) -> tuple[float, float] | None:
        h = getattr(q, "hit_point", None)
        if h is None or not (math.isfinite(h[0]) and math.isfinite(h[1])):
            return None
        return (float(h[0]) + self.goal[0], float(h[1]) + self.goal[1])

    # -- the watchdog ----------------------------------------------------------------------

    def stale_reason(self, now: float) -> str | None:
        """Why the robot must stop now, or None."""
        s = self.settings
        if self.last_scan_time is None:
            return "no_scan"
        if now - self.last_scan_time > s.scan_timeout:
            return "stale_scan"
        if self._odom_time is None:
            return "no_odometry"
        if now - self._odom_time > s.odom_timeout:
            return "stale_odometry"
        return None

    def watchdog(self, now: float) -> Command | None:
        """A zero command when scans or odometry are missing or stale, else None."""
        reason = self.stale_reason(now)
        if reason is None:
            return None
        return self.stop(reason)

    def stop(self, reason: str, detail: str = "") -> Command:
        """A zero command (and the state it leaves the controller in)."""
        q = self.q
        cmd = Command(
            0.0,
            0.0,
            "stopped",
            reason,
            mode=self.unicycle.mode(q) if q is not None else None,
            hit_point=self._hit_point(q) if q is not None else None,
            detail=detail,
        )
        self.last_command = cmd
        return cmd
