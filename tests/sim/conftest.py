"""Fixtures of the physics tests: Turtlebot-sized generated worlds and starts (no MuJoCo
needed).

The campaign generators (:mod:`hybridnav.campaign.worlds`,
:mod:`hybridnav.campaign.worlds_nonconvex`) scaled to the Burger: obstacles of 0.1–0.7 m
in a 4 m × 4 m (convex) or 3.2 m × 3.2 m (non-convex) walled workspace, α = 0.3,
ra = 0.105 + 0.03.  Starts are in V_ra, 1.2 m or more from the target, and outside the
γ-band (clearance ≥ ra + γ): the unicycle starts with a random heading, and law (4.47)
drives at ν_max while it turns (‖u_mod‖ ≫ ν_max), so a start inside the band facing
the wall can touch it before the heading comes round — a property of the controller,
not of the simulation, that the landing-layer rule does not cover.  Among the
admissible starts one whose straight path to the target is blocked (passes within ra
of an obstacle) is preferred, so most runs exercise obstacle avoidance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from hybridnav.campaign.worlds import random_convex_world_2d
from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d, random_start_points
from hybridnav.geometry import Box, Workspace
from hybridnav.world import World

ALPHA = 0.3
RADIUS = 0.105
RS = 0.03
RA = RADIUS + RS
GAMMA = 0.16
OVERRIDES = {"alpha": ALPHA, "gamma": GAMMA, "gamma_s": 0.12, "kappa_s": 1.0, "kappa_r": 1.0}
"""The controller keys of shipped fig4-20.yaml (rs = 0.03 is the safety margin)."""


def convex_world(seed: int) -> tuple[World, np.random.Generator]:
    rng = np.random.default_rng([1, seed])
    phi = rng.uniform(-math.pi, math.pi)
    aim = 1.5 * np.array([math.cos(phi), math.sin(phi)])
    w = random_convex_world_2d(
        rng,
        n_obstacles=4,
        extent=1.3,
        size=(0.12, 0.3),
        min_separation=0.75,
        target_clearance=0.45,
        blocking=aim,
        n_blocking=1,
    )
    return World(w.obstacles, Workspace(Box((-2.0, -2.0), (2.0, 2.0)))), rng


def nonconvex_world(seed: int) -> tuple[World, np.random.Generator]:
    rng = np.random.default_rng([2, seed])
    w = random_nonconvex_world_2d(
        rng, ALPHA, RA, n_obstacles=3, extent=1.6, size=(0.4, 0.7), bounded=True
    )
    return w, rng


def start_for(world: World, rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """(start, heading): see the module docstring."""
    cands = random_start_points(rng, world, 60, ALPHA, RA, region="V_ra", min_target_distance=1.2)
    ok = [c for c in cands if world.clearance(c) >= RA + GAMMA]
    if not ok:
        raise RuntimeError("no start outside the band")
    obstacles = shapely.union_all([o.to_shapely() for o in world.obstacles])

    def blocked(c: np.ndarray) -> bool:
        return bool(shapely.LineString([tuple(c), (0.0, 0.0)]).distance(obstacles) < RA)

    start = next((c for c in ok if blocked(c)), ok[0])
    return start, float(rng.uniform(-math.pi, math.pi))


class SimWorlds:
    """The helpers above, handed to tests as the ``sim_worlds`` fixture."""

    ALPHA = ALPHA
    RADIUS = RADIUS
    RS = RS
    RA = RA
    GAMMA = GAMMA
    OVERRIDES = OVERRIDES
    convex_world = staticmethod(convex_world)
    nonconvex_world = staticmethod(nonconvex_world)
    start_for = staticmethod(start_for)


@pytest.fixture
def sim_worlds() -> type[SimWorlds]:
    return SimWorlds
