"""The MJCF model of a hybridnav world and a Turtlebot3-Burger-like robot.

:func:`world_mjcf` writes the XML text (no MuJoCo needed); :func:`build_model` compiles it.

**World** (target frame, z up): a floor plane at z = 0 and every obstacle as a static
geom of height ``obstacle_height`` standing on it — a polygon extruded (a convex polygon
as one mesh prism; a non-convex one cut into convex prisms by
:func:`~hybridnav.sim.decompose.convex_pieces`, since MuJoCo collides a mesh through its
convex hull), a disk as a cylinder, a box as a box, an ellipse as the circumscribed
64-gon prism (:func:`~hybridnav.sim.decompose.ellipse_polygon`).  A bounded workspace
becomes walls: W's bounding box grown by ``wall_thickness`` minus W, cut into convex
prisms (a box workspace gives four boxes).  Obstacles and walls are in geom group 0
(what the LiDAR sees), the floor in group 2, the robot in group 1.

**Robot** (:class:`Turtlebot3Burger`): a free body whose collision footprint is the
cylinder of radius r (the disk the controller plans for), standing on two wheels
(hinge joints, radius 0.033 m, separation 0.160 m) and two frictionless ball casters
front and back (condim 1), so it cannot tip; total mass ≈ 1 kg.  Each wheel is driven
by a MuJoCo ``velocity`` actuator (torque kv·(ω_ref − ω_wheel), clipped to
``wheel_torque``), the way a Dynamixel in velocity mode follows a ``cmd_vel``:
(ν, ω) → ω_ref = (ν ∓ ω b/2)/r_w.  The implicit-fast integrator keeps the stiff
actuator damping stable at a 5 ms step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace
from hybridnav.sim.decompose import convex_pieces, ellipse_polygon, workspace_frame
from hybridnav.world import World

__all__ = [
    "OBSTACLE_GROUP",
    "ROBOT_GROUP",
    "Turtlebot3Burger",
    "WorldGeoms",
    "build_model",
    "world_mjcf",
]

OBSTACLE_GROUP = 0
"""Geom group of obstacles and walls: what the LiDAR's rays may hit."""
ROBOT_GROUP = 1
FLOOR_GROUP = 2
ROBOT_BODY = "base"
"""Name of the robot's root body."""


@dataclass(frozen=True)
class Turtlebot3Burger:
    """Dimensions and limits of the robot (defaults: the Turtlebot3 Burger, SPEC §2).

    ``radius``: the footprint r the controller plans for (m); ``wheel_radius`` r_w and
    ``wheel_separation`` b (m); ``mass`` (kg, chassis + wheels + casters);
    ``max_speed`` ν_max (m/s) and ``max_turn_rate`` ω_max (rad/s), applied to every
    command; ``lidar_height`` (m) of the scan plane; ``wheel_kv`` (N·m·s/rad) and
    ``wheel_torque`` (N·m) of the wheel velocity servos.
    """

    radius: float = 0.105
    wheel_radius: float = 0.033
    wheel_separation: float = 0.160
    wheel_width: float = 0.018
    mass: float = 1.0
    max_speed: float = 0.15
    max_turn_rate: float = 2.84
    height: float = 0.192
    lidar_height: float = 0.17
    caster_radius: float = 0.008
    wheel_kv: float = 0.05
    wheel_torque: float = 1.0

    def __post_init__(self) -> None:
        for name in (
            "radius",
            "wheel_radius",
            "wheel_separation",
            "wheel_width",
            "mass",
            "max_speed",
            "max_turn_rate",
            "height",
            "lidar_height",
            "caster_radius",
            "wheel_kv",
            "wheel_torque",
        ):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, int | float) and math.isfinite(v)):
                raise ValueError(f"{name} must be a finite number, got {v!r}")
            if v <= 0.0:
                raise ValueError(f"{name} must be > 0, got {v!r}")
        if self.wheel_separation / 2.0 + self.wheel_width / 2.0 >= self.radius:
            raise ValueError("the wheels must lie inside the footprint radius")
        if not self.lidar_height < self.height:
            raise ValueError("lidar_height must be below the robot's height")

    @property
    def max_wheel_speed(self) -> float:
        """|ω_wheel| at ν = ν_max, |ω| = ω_max: the actuators' control range (rad/s)."""
        return (self.max_speed + self.max_turn_rate * self.wheel_separation / 2.0) / (
            self.wheel_radius
        )

    def clip(self, nu: float, omega: float) -> tuple[float, float]:
        """(ν, ω) clipped to |ν| ≤ ν_max, |ω| ≤ ω_max (NaN → 0: stop)."""
        n = 0.0 if not math.isfinite(nu) else max(-self.max_speed, min(self.max_speed, nu))
        w = (
            0.0
            if not math.isfinite(omega)
            else max(-self.max_turn_rate, min(self.max_turn_rate, omega))
        )
        return n, w

    def wheel_speeds(self, nu: float, omega: float) -> tuple[float, float]:
        """(ω_left, ω_right) of the wheels for body velocities (ν, ω), differential drive:
        ν = r_w(ω_r + ω_l)/2, ω = r_w(ω_r − ω_l)/b."""
        half = self.wheel_separation / 2.0
        return (nu - omega * half) / self.wheel_radius, (nu + omega * half) / self.wheel_radius


@dataclass(frozen=True)
class WorldGeoms:
    """How many MuJoCo geoms each obstacle became (index i: ``World.obstacles[i]``) and
    how many the walls took."""

    per_obstacle: tuple[int, ...]
    walls: int


def _f(v: float) -> str:
    return f"{float(v):.9g}"


def _prism(name: str, verts: np.ndarray, height: float) -> str:
    """A mesh asset: the polygon (n, 2) extruded from z = 0 to z = height."""
    bottom = [f"{_f(x)} {_f(y)} 0" for x, y in verts]
    top = [f"{_f(x)} {_f(y)} {_f(height)}" for x, y in verts]
    return f'    <mesh name="{name}" vertex="{" ".join(bottom + top)}"/>'


def _piece_vertices(p: shapely.Polygon) -> np.ndarray:
    return np.asarray(p.exterior.coords, dtype=np.float64)[:-1]


def _box_geom(name: str, x0: float, y0: float, x1: float, y1: float, h: float) -> str:
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    size = f"{_f(0.5 * (x1 - x0))} {_f(0.5 * (y1 - y0))} {_f(0.5 * h)}"
    return (
        f'    <geom name="{name}" type="box" pos="{_f(cx)} {_f(cy)} {_f(0.5 * h)}" '
        f'size="{size}" group="{OBSTACLE_GROUP}" class="obstacle"/>'
    )


def _obstacle_geoms(i: int, o: Any, height: float, assets: list[str], geoms: list[str]) -> int:
    """Append obstacle i's assets and geoms; return how many geoms it became."""
    if isinstance(o, Disk):
        cx, cy = o.center
        geoms.append(
            f'    <geom name="obs{i}" type="cylinder" pos="{_f(cx)} {_f(cy)} {_f(0.5 * height)}" '
            f'size="{_f(o.radius)} {_f(0.5 * height)}" group="{OBSTACLE_GROUP}" class="obstacle"/>'
        )
        return 1
    if isinstance(o, Box):
        geoms.append(_box_geom(f"obs{i}", *o.bounds, height))
        return 1
    if isinstance(o, Ellipse):
        pieces = [shapely.Polygon(ellipse_polygon(o))]
    elif isinstance(o, Polygon):
        pieces = convex_pieces(o.to_shapely())
    else:
        raise ValueError(f"obstacle {i}: no physics model for a {type(o).__name__}")
    for j, p in enumerate(pieces):
        mesh = f"obs{i}_{j}"
        assets.append(_prism(mesh, _piece_vertices(p), height))
        geoms.append(
            f'    <geom name="{mesh}" type="mesh" mesh="{mesh}" group="{OBSTACLE_GROUP}" '
            'class="obstacle"/>'
        )
    return len(pieces)


def _wall_geoms(
    ws: Workspace, thickness: float, height: float, assets: list[str], geoms: list[str]
) -> int:
    if isinstance(ws.shape, Box):
        x0, y0, x1, y1 = ws.bounds
        t = thickness
        for k, (a, b, c, d) in enumerate(
            (
                (x0 - t, y0 - t, x1 + t, y0),
                (x0 - t, y1, x1 + t, y1 + t),
                (x0 - t, y0, x0, y1),
                (x1, y0, x1 + t, y1),
            )
        ):
            geoms.append(_box_geom(f"wall{k}", a, b, c, d, height))
        return 4
    pieces = convex_pieces(workspace_frame(ws, thickness))
    for j, p in enumerate(pieces):
        mesh = f"wall{j}"
        assets.append(_prism(mesh, _piece_vertices(p), height))
        geoms.append(
            f'    <geom name="{mesh}" type="mesh" mesh="{mesh}" group="{OBSTACLE_GROUP}" '
            'class="obstacle"/>'
        )
    return len(pieces)


def _robot_body(robot: Turtlebot3Burger, pose: tuple[float, float, float]) -> str:
    x, y, th = pose
    rw, b, w = robot.wheel_radius, robot.wheel_separation, robot.wheel_width
    rc = robot.caster_radius
    m_wheel = 0.1 * robot.mass
    m_caster = 0.01 * robot.mass
    m_chassis = robot.mass - 2.0 * m_wheel - 2.0 * m_caster
    # chassis: the footprint cylinder, from a little above the floor to the robot's top;
    # the body frame is on the floor below the wheel axle, so the axle is at z = rw
    z0 = 0.5 * rw
    hz = 0.5 * (robot.height - z0)
    xc = 0.75 * robot.radius  # caster positions ±xc, touching the floor
    qw, qz = math.cos(0.5 * th), math.sin(0.5 * th)
    return f"""    <body name="{ROBOT_BODY}" pos="{_f(x)} {_f(y)} 0" quat="{_f(qw)} 0 0 {_f(qz)}">
      <freejoint name="root"/>
      <geom name="chassis" type="cylinder" size="{_f(robot.radius)} {_f(hz)}"
            pos="0 0 {_f(z0 + hz)}" mass="{_f(m_chassis)}" class="robot"/>
      <geom name="caster_front" type="sphere" size="{_f(rc)}" pos="{_f(xc)} 0 {_f(rc)}"
            mass="{_f(m_caster)}" condim="1" priority="1" class="robot"/>
      <geom name="caster_back" type="sphere" size="{_f(rc)}" pos="{_f(-xc)} 0 {_f(rc)}"
            mass="{_f(m_caster)}" condim="1" priority="1" class="robot"/>
      <site name="lidar" pos="0 0 {_f(robot.lidar_height)}"/>
      <body name="wheel_left" pos="0 {_f(b / 2)} {_f(rw)}">
        <joint name="wheel_left" type="hinge" axis="0 1 0" damping="1e-4"/>
        <geom name="wheel_left" type="cylinder" size="{_f(rw)} {_f(w / 2)}"
              quat="0.70710678 0.70710678 0 0" mass="{_f(m_wheel)}" class="robot"/>
      </body>
      <body name="wheel_right" pos="0 {_f(-b / 2)} {_f(rw)}">
        <joint name="wheel_right" type="hinge" axis="0 1 0" damping="1e-4"/>
        <geom name="wheel_right" type="cylinder" size="{_f(rw)} {_f(w / 2)}"
              quat="0.70710678 0.70710678 0 0" mass="{_f(m_wheel)}" class="robot"/>
      </body>
    </body>"""


def world_mjcf(
    world: World,
    robot: Turtlebot3Burger | None = None,
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    *,
    timestep: float = 0.005,
    obstacle_height: float = 0.3,
    wall_thickness: float = 0.05,
) -> tuple[str, WorldGeoms]:
    """The MJCF XML of ``world`` (target frame) with ``robot`` at ``pose`` = (x, y, θ),
    and the geom count per obstacle.  Raises ValueError for a 3D world or bad sizes."""
    if world.dimension != 2:
        raise ValueError("the physics simulation takes 2D worlds only")
    rb = robot if robot is not None else Turtlebot3Burger()
    for name, v in (
        ("timestep", timestep),
        ("obstacle_height", obstacle_height),
        ("wall_thickness", wall_thickness),
    ):
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be > 0, got {v!r}")
    if not obstacle_height > rb.lidar_height:
        raise ValueError("obstacle_height must exceed the LiDAR's height")
    assets: list[str] = []
    geoms: list[str] = []
    counts = tuple(
        _obstacle_geoms(i, o, obstacle_height, assets, geoms) for i, o in enumerate(world.obstacles)
    )
    walls = 0
    if world.workspace is not None:
        walls = _wall_geoms(world.workspace, wall_thickness, obstacle_height, assets, geoms)
    x0, y0, x1, y1 = world.bounds(margin=1.0)
    half = max(x1 - x0, y1 - y0, 2.0)
    wheel_max = rb.max_wheel_speed
    xml = f"""<mujoco model="hybridnav">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(timestep)}" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <default class="obstacle">
      <geom rgba="0.55 0.55 0.6 1" friction="0.6 0.005 0.0001"/>
    </default>
    <default class="robot">
      <geom group="{ROBOT_GROUP}" rgba="0.2 0.2 0.25 1" friction="1.0 0.005 0.0001"/>
    </default>
  </default>
  <asset>
{chr(10).join(assets)}
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="{_f(half)} {_f(half)} 0.1"
          pos="{_f(0.5 * (x0 + x1))} {_f(0.5 * (y0 + y1))} 0" group="{FLOOR_GROUP}"
          rgba="0.9 0.9 0.88 1" friction="1.0 0.005 0.0001"/>
{chr(10).join(geoms)}
{_robot_body(rb, pose)}
  </worldbody>
  <actuator>
    <velocity name="wheel_left" joint="wheel_left" kv="{_f(rb.wheel_kv)}"
              ctrlrange="{_f(-wheel_max)} {_f(wheel_max)}"
              forcerange="{_f(-rb.wheel_torque)} {_f(rb.wheel_torque)}"/>
    <velocity name="wheel_right" joint="wheel_right" kv="{_f(rb.wheel_kv)}"
              ctrlrange="{_f(-wheel_max)} {_f(wheel_max)}"
              forcerange="{_f(-rb.wheel_torque)} {_f(rb.wheel_torque)}"/>
  </actuator>
</mujoco>
"""
    return xml, WorldGeoms(counts, walls)


def build_model(
    world: World,
    robot: Turtlebot3Burger | None = None,
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    **kwargs: Any,
) -> Any:
    """The compiled ``mujoco.MjModel`` of :func:`world_mjcf` (needs the ``sim`` extra)."""
    from hybridnav.sim import require_mujoco

    mujoco = require_mujoco()
    xml, _ = world_mjcf(world, robot, pose, **kwargs)
    return mujoco.MjModel.from_xml_string(xml)
