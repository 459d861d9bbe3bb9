"""A physics simulation of the robot loop (the ``sim`` extra: MuJoCo), headless.

A hybridnav :class:`~hybridnav.world.World` becomes a MuJoCo model (obstacles as static
bodies, a Turtlebot3-Burger-like differential-drive robot: :mod:`hybridnav.sim.model`),
a ray-cast 360° LiDAR produces :class:`~hybridnav.sensors.scan.LaserScan` scans
(:mod:`hybridnav.sim.lidar`), and :mod:`hybridnav.sim.run` closes the loop with the
unicycle controller's ``step()`` at the LiDAR's rate, counting the contacts MuJoCo
reports between the robot and the obstacles.

Only :mod:`hybridnav.sim.decompose` and the XML writer of :mod:`hybridnav.sim.model`
work without MuJoCo; everything that steps the physics calls :func:`require_mujoco`.
"""

from __future__ import annotations

from types import ModuleType

from hybridnav.errors import HybridnavError

__all__ = ["MujocoMissing", "mujoco_available", "require_mujoco"]

INSTALL_HINT = "pip install 'hybridnav[sim]'"


class MujocoMissing(HybridnavError):
    """The ``sim`` extra (MuJoCo) is not installed."""


def mujoco_available() -> bool:
    """Whether ``import mujoco`` works."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return True


def require_mujoco() -> ModuleType:
    """The ``mujoco`` module, or :class:`MujocoMissing` saying how to install it."""
    try:
        import mujoco
    except ImportError as e:
        raise MujocoMissing(
            f"the physics simulation needs the 'sim' extra (MuJoCo): {INSTALL_HINT} ({e})"
        ) from None
    return mujoco
