"""The robot loop in the physics simulation: LiDAR and odometry in, (ν, ω) out.

:class:`PhysicsSim` steps a MuJoCo model of the world and the robot
(:mod:`hybridnav.sim.model`).  Every scan period (5 Hz by default, the Burger's LDS and
the thesis's §4.7.1 loop) it takes one LiDAR scan (:class:`~hybridnav.sim.lidar.
MujocoLidar`) and the pose from the simulation at the same instant (odometry: the
robot body's true pose (x1, x2, θ)), hands both to the controller's ``step(pose, q,
perception)`` — exactly the call a robot's node makes, with a perception that answers
from that one scan — and sends the returned (ν, ω) to the wheel velocity servos until
the next scan.

**Why control at the LiDAR rate.**  The scan perception answers about the position the
scan was taken from (λ(x, θ) (3.34) is relative to it), so a command computed between
scans would pair a new pose with an old scan and misplace Π(x, O_W) by the distance
driven since (up to ν_max/5 Hz = 3 cm, a large part of the γ-layers of Fig. 4.20's
parameters, γs ≈ 4 cm).  Pairing each scan with the pose of its own instant, as the
thesis's Gazebo loop and the ROS node do, keeps the controller's geometry exact up to
the sensor noise; the heading loop (4.48) at 5 Hz has gain κω ωmax T = 0.57 < 1 per
period, so it does not oscillate.  The physics runs at ``timestep`` (5 ms): 40 steps a
scan.

**Contacts** are read from the engine after every physics step: a step counts when
``data.contact`` holds a contact between one of the robot's geoms and an obstacle or
wall geom (the floor does not count); a *contact* is a maximal run of such steps.  The
clearance d(x, O_W ∪ O_0) − r is measured on the true geometry at every step.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.perception.base import Observation
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.sim import require_mujoco
from hybridnav.sim.lidar import MujocoLidar
from hybridnav.sim.model import (
    OBSTACLE_GROUP,
    ROBOT_BODY,
    ROBOT_GROUP,
    Turtlebot3Burger,
    world_mjcf,
)
from hybridnav.world import World

__all__ = [
    "PhysicsConfig",
    "PhysicsRun",
    "PhysicsSim",
    "ScanObservation",
    "StepRecord",
]


@dataclass(frozen=True)
class PhysicsConfig:
    """Settings of one physics run.

    ``timestep`` (s) of the physics; ``scan_rate`` (Hz) of the LiDAR and the controller;
    ``t_max`` (s); ``goal_tolerance`` (m): reached when ‖x‖ ≤ it; ``stall_window`` (s,
    None: off) and ``stall_distance`` (m): stalled when the robot stayed within
    stall_distance of one point that long while farther than max(goal_tolerance,
    2·stall_distance) from the target; ``record_rate`` (Hz) of the stored trajectory;
    ``obstacle_height`` and ``wall_thickness`` (m) of the model.
    """

    timestep: float = 0.005
    scan_rate: float = 5.0
    t_max: float = 300.0
    goal_tolerance: float = 0.05
    stall_window: float | None = 10.0
    stall_distance: float = 0.01
    record_rate: float = 20.0
    obstacle_height: float = 0.3
    wall_thickness: float = 0.05

    def __post_init__(self) -> None:
        for name in ("timestep", "scan_rate", "t_max", "goal_tolerance", "record_rate"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if (
            self.steps_per_scan < 1
            or abs(self.steps_per_scan * self.timestep * self.scan_rate - 1.0) > 1e-6
        ):
            raise ValueError(
                f"the scan period 1/scan_rate = {1.0 / self.scan_rate:g} s must be a whole "
                f"number of physics steps of {self.timestep:g} s"
            )
        if self.stall_window is not None and not self.stall_window > 0.0:
            raise ValueError(f"stall_window must be > 0 or None, got {self.stall_window!r}")

    @property
    def steps_per_scan(self) -> int:
        """Physics steps between two scans (and control updates)."""
        return max(1, round(1.0 / (self.scan_rate * self.timestep)))


class ScanObservation:
    """The perception a control step sees: one scan, taken at a known heading.

    ``observe(x)`` answers the controller's questions from that scan with
    ``perception.observe_scan(scan, x, heading)`` (a
    :class:`~hybridnav.perception.scan2d.ScanPerception` or
    :class:`~hybridnav.perception.ring2d.RingScanPerception`); x must be the position the
    scan was taken from.  The last observation is kept for the records.
    """

    def __init__(self, perception: Any, scan: LaserScan, heading: float) -> None:
        self.perception = perception
        self.scan = scan
        self.heading = float(heading)
        self.last: Observation | None = None

    def observe(self, x: NDArray[np.float64]) -> Observation:
        obs: Observation = self.perception.observe_scan(self.scan, x, self.heading)
        self.last = obs
        return obs


@dataclass(frozen=True)
class StepRecord:
    """One control update: what the controller saw and what it sent."""

    t: float
    pose: tuple[float, float, float]
    """Odometry at the scan: (x1, x2, θ), target frame."""
    scan: LaserScan
    obs: Observation
    mode: int
    """m after the step (0 move-to-target, ±1 obstacle avoidance)."""
    hit_point: tuple[float, float]
    u_mod: tuple[float, float]
    """The planar velocity tracked: θd = atan2(u_mod)."""
    command: tuple[float, float]
    """(ν, ω) sent to the wheels (after the robot's limits)."""


@dataclass(frozen=True)
class PhysicsRun:
    """One physics run: status, the measured numbers, the trajectory and the records."""

    start: tuple[float, float]
    heading: float
    status: str
    """``reached``, ``stalled`` or ``timeout``."""
    time: float
    final_distance: float
    min_clearance: float
    """min over the physics steps of d(x, O_W ∪ O_0) − r, on the true geometry."""
    contacts: int
    """Number of contacts (maximal runs of steps with a robot–obstacle contact)."""
    contact_steps: int
    """Physics steps with at least one robot–obstacle contact."""
    jumps: int
    path_length: float
    steps: int
    wall_time_s: float
    t: NDArray[np.float64] = field(repr=False)
    poses: NDArray[np.float64] = field(repr=False)
    """(N, 3): (x1, x2, θ) at ``record_rate``, target frame."""
    records: tuple[StepRecord, ...] = field(repr=False)
    params: Any = field(default=None, repr=False)
    """The controller's parameters (set by :func:`~hybridnav.sim.runner.run_physics_start`)."""

    @property
    def reached(self) -> bool:
        return self.status == "reached"

    @property
    def collided(self) -> bool:
        """A contact was reported by the physics engine."""
        return self.contacts > 0

    @property
    def ok(self) -> bool:
        """Reached the target without any contact."""
        return self.reached and not self.collided

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "start": [float(v) for v in self.start],
            "heading": self.heading,
            "status": self.status,
            "reached": self.reached,
            "collided": self.collided,
            "contacts": self.contacts,
            "contact_steps": self.contact_steps,
            "final_distance": self.final_distance,
            "min_clearance": self.min_clearance,
            "time": self.time,
            "jumps": self.jumps,
            "path_length": self.path_length,
            "steps": self.steps,
            "wall_time_s": self.wall_time_s,
        }


def _yaw(qw: float, qx: float, qy: float, qz: float) -> float:
    return math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


class PhysicsSim:
    """A MuJoCo model of ``world`` (target frame) with ``robot`` at ``pose``, and its
    LiDAR (beam grid and noise of ``lidar``).  :meth:`run` closes the loop."""

    def __init__(
        self,
        world: World,
        pose: Sequence[float],
        lidar: Lidar2D,
        robot: Turtlebot3Burger | None = None,
        config: PhysicsConfig | None = None,
    ) -> None:
        mujoco = require_mujoco()
        self._mj = mujoco
        self.world = world
        self.robot = robot if robot is not None else Turtlebot3Burger()
        self.config = config if config is not None else PhysicsConfig()
        p = tuple(float(v) for v in pose)
        if len(p) != 3 or not all(math.isfinite(v) for v in p):
            raise ValueError(f"pose must be a finite (x1, x2, θ), got {pose!r}")
        self.initial_pose = p
        cfg = self.config
        xml, self.geoms = world_mjcf(
            world,
            self.robot,
            (p[0], p[1], p[2]),
            timestep=cfg.timestep,
            obstacle_height=cfg.obstacle_height,
            wall_thickness=cfg.wall_thickness,
        )
        self.xml = xml
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.lidar = MujocoLidar(self.model, lidar)
        m = self.model
        self._body = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, ROBOT_BODY))
        group = np.asarray(m.geom_group)
        self._robot_geom = group == ROBOT_GROUP
        self._obstacle_geom = group == OBSTACLE_GROUP
        self._act = (
            int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "wheel_left")),
            int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "wheel_right")),
        )

    # -- the robot's interface -----------------------------------------------------------

    def odometry(self) -> NDArray[np.float64]:
        """The robot's pose (x1, x2, θ) in the simulation (its base body's frame)."""
        q = self.data.qpos
        return np.array(
            [float(q[0]), float(q[1]), _yaw(float(q[3]), float(q[4]), float(q[5]), float(q[6]))]
        )

    def scan(self, rng: np.random.Generator | None = None) -> LaserScan:
        """A LiDAR scan at the current state.

        After ``mj_step`` the body and site poses are those of the state before the
        step's integration; ``mj_kinematics`` brings them to the current qpos first, so
        the scan is taken from the pose :meth:`odometry` reports."""
        self._mj.mj_kinematics(self.model, self.data)
        return self.lidar.scan(self.data, rng)

    def command(self, nu: float, omega: float) -> tuple[float, float]:
        """Send (ν, ω) — clipped to the robot's limits — to the wheel servos; returns what
        was sent."""
        nu, omega = self.robot.clip(nu, omega)
        wl, wr = self.robot.wheel_speeds(nu, omega)
        self.data.ctrl[self._act[0]] = wl
        self.data.ctrl[self._act[1]] = wr
        return nu, omega

    def contact_now(self) -> bool:
        """Whether the engine reports a contact between the robot and an obstacle/wall."""
        d = self.data
        if d.ncon == 0:
            return False
        g = np.asarray(d.contact.geom)
        a = g[:, 0]
        b = g[:, 1]
        hit = (self._robot_geom[a] & self._obstacle_geom[b]) | (
            self._robot_geom[b] & self._obstacle_geom[a]
        )
        return bool(np.any(hit))

    def step(self, n: int = 1) -> None:
        """n physics steps."""
        for _ in range(n):
            self._mj.mj_step(self.model, self.data)

    # -- the loop ---------------------------------------------------------------------

    def run(
        self,
        controller: Any,
        perception: Any,
        rng: np.random.Generator | None = None,
        *,
        offset: Sequence[float] = (0.0, 0.0),
        keep_records: bool = True,
        progress: Callable[[float], None] | None = None,
    ) -> PhysicsRun:
        """Close the loop until the target is reached, the robot stalls or t_max.

        ``controller`` has ``initial_state(pose)`` and ``step(pose, q, perception) ->
        ((ν, ω), q')`` (:class:`~hybridnav.control.unicycle.UnicycleController`);
        ``perception`` answers from one scan (``observe_scan``).  ``offset`` (the
        user-frame target) is added back to the reported start.  ``progress(t)`` is
        called once per control update.
        """
        wall0 = time.perf_counter()
        cfg = self.config
        dt = cfg.timestep
        n_scan = cfg.steps_per_scan
        n_max = math.ceil(cfg.t_max / dt)
        n_rec = max(1, round(1.0 / (cfg.record_rate * dt)))
        clearance_at = self.world.scene.clearance
        r = self.robot.radius
        pose = self.odometry()
        q = controller.initial_state(pose)
        mode = int(controller.mode(q))
        u_mod = getattr(controller, "u_mod", None)
        records: list[StepRecord] = []
        ts: list[float] = [0.0]
        poses: list[NDArray[np.float64]] = [pose]
        jumps = 0
        contacts = 0
        contact_steps = 0
        in_contact = False
        min_clear = clearance_at(float(pose[0]), float(pose[1])) - r
        path = 0.0
        prev_xy = pose[:2].copy()
        status = "timeout"
        stall_anchor = pose[:2].copy()
        stall_t = 0.0
        stall_r = max(cfg.goal_tolerance, 2.0 * cfg.stall_distance)
        k = 0
        t = 0.0
        while True:
            t = k * dt
            if k % n_scan == 0:
                pose = self.odometry()
                x = pose[:2]
                if math.hypot(float(x[0]), float(x[1])) <= cfg.goal_tolerance:
                    status = "reached"
                    self.command(0.0, 0.0)
                    break
                if cfg.stall_window is not None:
                    if float(np.hypot(*(x - stall_anchor))) > cfg.stall_distance:
                        stall_anchor = x.copy()
                        stall_t = t
                    elif t - stall_t >= cfg.stall_window and float(np.hypot(*x)) > stall_r:
                        status = "stalled"
                        break
                if k >= n_max:
                    break
                scan = self.scan(rng)
                seen = ScanObservation(perception, scan, float(pose[2]))
                (nu, omega), q = controller.step(pose, q, seen)
                new_mode = int(controller.mode(q))
                if new_mode != mode:
                    jumps += 1
                    mode = new_mode
                sent = self.command(float(nu), float(omega))
                if keep_records and seen.last is not None:
                    um = (
                        tuple(float(v) for v in u_mod(x, q, seen.last))
                        if callable(u_mod)
                        else (math.nan, math.nan)
                    )
                    h = getattr(q, "hit_point", (math.nan, math.nan))
                    records.append(
                        StepRecord(
                            t=t,
                            pose=(float(pose[0]), float(pose[1]), float(pose[2])),
                            scan=scan,
                            obs=seen.last,
                            mode=mode,
                            hit_point=(float(h[0]), float(h[1])),
                            u_mod=(um[0], um[1]),
                            command=sent,
                        )
                    )
                if progress is not None:
                    progress(t)
            self._mj.mj_step(self.model, self.data)
            k += 1
            qp = self.data.qpos
            px, py = float(qp[0]), float(qp[1])
            c = clearance_at(px, py) - r
            if c < min_clear:
                min_clear = c
            touching = self.contact_now()
            if touching:
                contact_steps += 1
                if not in_contact:
                    contacts += 1
            in_contact = touching
            path += math.hypot(px - prev_xy[0], py - prev_xy[1])
            prev_xy[0], prev_xy[1] = px, py
            if k % n_rec == 0:
                ts.append(k * dt)
                poses.append(self.odometry())
        final = self.odometry()
        if ts[-1] != t:
            ts.append(t)
            poses.append(final)
        off = np.asarray(offset, dtype=float)
        x0, y0, th0 = self.initial_pose
        return PhysicsRun(
            start=(x0 + float(off[0]), y0 + float(off[1])),
            heading=th0,
            status=status,
            time=t,
            final_distance=float(np.hypot(final[0], final[1])),
            min_clearance=float(min_clear),
            contacts=contacts,
            contact_steps=contact_steps,
            jumps=jumps,
            path_length=path,
            steps=k,
            wall_time_s=time.perf_counter() - wall0,
            t=np.asarray(ts, dtype=np.float64),
            poses=np.asarray(poses, dtype=np.float64),
            records=tuple(records),
        )
