"""The MJCF model of a world and the Turtlebot3 Burger."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace
from hybridnav.sim.model import Turtlebot3Burger, world_mjcf
from hybridnav.world import World

mujoco = pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")

from hybridnav.sensors.lidar2d import Lidar2D  # noqa: E402
from hybridnav.sim.model import build_model  # noqa: E402
from hybridnav.sim.run import PhysicsSim  # noqa: E402

U = Polygon(
    [
        (-1.4, 0.45),
        (-0.85, 0.45),
        (-0.85, -0.45),
        (-1.4, -0.45),
        (-1.4, -0.6),
        (-0.7, -0.6),
        (-0.7, 0.6),
        (-1.4, 0.6),
    ]
)


def _mixed_world(workspace: Workspace | None) -> World:
    return World(
        (
            U,
            Disk((0.6, 0.6), 0.2),
            Ellipse((0.5, -0.7), (0.3, 0.1), 0.4),
            Box((-0.3, 0.8), (0.1, 1.0)),
        ),
        workspace,
    )


@pytest.mark.parametrize(
    "workspace",
    [
        None,
        Workspace(Box((-2.0, -1.5), (1.5, 1.5))),
        Workspace(
            Polygon([(-2, -1.5), (1.5, -1.5), (1.5, 1.5), (0.5, 1.5), (0.5, 1.2), (-2, 1.2)])
        ),
    ],
)
def test_model_builds_with_every_shape(workspace: Workspace | None) -> None:
    world = _mixed_world(workspace)
    xml, geoms = world_mjcf(world)
    model = mujoco.MjModel.from_xml_string(xml)
    assert geoms.per_obstacle[0] >= 2  # the U is cut into convex pieces
    assert geoms.per_obstacle[1:] == (1, 1, 1)
    assert (geoms.walls > 0) == (workspace is not None)
    if workspace is not None and isinstance(workspace.shape, Box):
        assert geoms.walls == 4
    obstacle_geoms = int(np.sum(np.asarray(model.geom_group) == 0))
    assert obstacle_geoms == sum(geoms.per_obstacle) + geoms.walls
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    robot = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "base")
    assert math.isclose(float(model.body_subtreemass[robot]), 1.0, rel_tol=1e-9)


def test_mesh_pieces_sit_where_the_polygon_is() -> None:
    """MuJoCo re-centres meshes: the compiled pieces must still cover the polygon."""
    model = build_model(World((U,)))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    # a vertical ray down onto a point inside the U's back wall hits at the top, 0.3 m
    geomid = np.zeros(1, dtype=np.int32)
    for p, inside in (((-0.78, 0.0), True), ((-1.1, 0.0), False), ((-1.1, 0.52), True)):
        d = mujoco.mj_ray(
            model,
            data,
            np.array([p[0], p[1], 1.0]),
            np.array([0.0, 0.0, -1.0]),
            np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8),
            1,
            -1,
            geomid,
        )
        assert (abs(d - 0.7) < 1e-6) == inside, p  # mesh vertices are float32


def test_the_robot_stands_still_and_drives_at_the_commanded_velocity() -> None:
    sim = PhysicsSim(World(()), (0.3, -0.2, 0.5), Lidar2D(1.0, 1.0))
    sim.step(200)  # settles on its wheels and casters, does not move or tip
    pose = sim.odometry()
    np.testing.assert_allclose(pose, [0.3, -0.2, 0.5], atol=1e-4)
    assert abs(float(sim.data.qpos[2])) < 1e-3
    sent = sim.command(1.0, 0.0)  # clipped to ν_max
    assert sent == (0.15, 0.0)
    sim.step(200)
    p0 = sim.odometry()
    sim.step(200)
    p1 = sim.odometry()
    speed = float(np.hypot(*(p1[:2] - p0[:2]))) / 1.0
    assert 0.14 < speed <= 0.1501
    heading = math.atan2(p1[1] - p0[1], p1[0] - p0[0])
    assert abs(heading - 0.5) < 1e-2
    sim.command(0.0, 2.84)
    sim.step(200)
    a = sim.odometry()[2]
    sim.step(200)
    b = sim.odometry()[2]
    rate = (b - a + math.pi) % (2 * math.pi) - math.pi
    assert 2.3 < rate <= 2.85  # turning in place, some wheel scrub


def test_turtlebot_limits_and_wheel_speeds() -> None:
    tb = Turtlebot3Burger()
    assert tb.clip(0.5, -9.0) == (0.15, -2.84)
    assert tb.clip(math.nan, 1.0) == (0.0, 1.0)
    wl, wr = tb.wheel_speeds(0.1, 1.0)
    assert math.isclose(tb.wheel_radius * (wl + wr) / 2, 0.1)
    assert math.isclose(tb.wheel_radius * (wr - wl) / tb.wheel_separation, 1.0)
    with pytest.raises(ValueError, match="wheels"):
        Turtlebot3Burger(radius=0.05)
    with pytest.raises(ValueError, match="mass"):
        Turtlebot3Burger(mass=0.0)


def test_3d_world_is_refused() -> None:
    from hybridnav.geometry import Sphere

    with pytest.raises(ValueError, match="2D"):
        world_mjcf(World((Sphere((0.0, 0.0, 2.0), 0.5),)))
