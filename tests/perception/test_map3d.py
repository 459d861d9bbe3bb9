"""MapPerception3D answers the chapter-5 controller's questions exactly, from the shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.campaign.worlds3d import random_convex_world_3d
from hybridnav.geometry import Sphere
from hybridnav.perception.base import Observation3D
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.world import World


@pytest.mark.parametrize("workspace", [None, "box", "sphere"])
def test_observation_matches_the_shapes(workspace: str | None) -> None:
    rng = np.random.default_rng(1)
    world = random_convex_world_3d(rng, n_obstacles=8, extent=8.0, workspace=workspace)
    assert len(world.obstacles) >= 4
    per = MapPerception3D(world)
    for _ in range(300):
        x = rng.uniform(-8.0, 8.0, 3)
        obs = per.observe(x)
        assert isinstance(obs, Observation3D)
        dists = [o.distance(x) for o in world.obstacles]
        k = int(np.argmin(dists))
        assert obs.k == k
        assert obs.d == pytest.approx(dists[k], abs=1e-9)
        cp, n = world.obstacles[k].closest_point(x)
        assert np.allclose((obs.px, obs.py, obs.pz), cp, atol=1e-8)
        assert obs.n_closest == n == 1
        assert obs.seg_d == pytest.approx(
            world.obstacles[k].segment_distance(x, (0.0, 0.0, 0.0)), abs=1e-8
        )
        if workspace is None:
            assert obs.d0 == math.inf
        else:
            assert obs.d0 == pytest.approx(world.workspace.distance(x), abs=1e-12)


def test_a_ball_in_closed_form() -> None:
    per = MapPerception3D(World((Sphere((-5.0, 0.0, 0.0), 1.0),)))
    obs = per.observe(np.array((-5.0, 3.0, 0.0)))
    assert (obs.k, obs.n_closest) == (0, 1)
    assert obs.d == pytest.approx(2.0)
    assert (obs.px, obs.py, obs.pz) == pytest.approx((-5.0, 1.0, 0.0))
    # Ls(x, 0) passes 15/√34 from the centre
    assert obs.seg_d == pytest.approx(15.0 / math.sqrt(34.0) - 1.0)


def test_empty_world_and_2d_worlds() -> None:
    obs = MapPerception3D(World((), dimension=3)).observe(np.array((1.0, 2.0, 3.0)))
    assert obs.k == -1 and obs.d == math.inf and obs.seg_d == math.inf and obs.d0 == math.inf
    from hybridnav.geometry import Disk

    with pytest.raises(ValueError, match="3D"):
        MapPerception3D(World((Disk((0.0, 3.0), 1.0),)))
