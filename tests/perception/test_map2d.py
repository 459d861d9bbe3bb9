"""MapPerception answers the controller's questions exactly, from the world's shapes."""

from __future__ import annotations

import numpy as np

from hybridnav.campaign.worlds import random_convex_world_2d
from hybridnav.perception.map2d import MapPerception


def test_observation_matches_the_shapes() -> None:
    rng = np.random.default_rng(1)
    world = random_convex_world_2d(rng, n_obstacles=8, extent=10.0)
    per = MapPerception(world)
    for _ in range(300):
        x = rng.uniform(-10.0, 10.0, 2)
        obs = per.observe(x)
        dists = [o.distance(x) for o in world.obstacles]
        k = int(np.argmin(dists))
        assert obs.k == k
        assert obs.d == np.float64(dists[k]) or abs(obs.d - dists[k]) < 1e-9
        cp, n = world.obstacles[k].closest_point(x)
        assert np.allclose((obs.px, obs.py), cp, atol=1e-9)
        assert obs.n_closest == n == 1
        assert abs(obs.seg_d - world.obstacles[k].segment_distance(x, (0.0, 0.0))) < 1e-9


def test_empty_world() -> None:
    from hybridnav.world import World

    obs = MapPerception(World(())).observe(np.array((1.0, 2.0)))
    assert obs.k == -1 and obs.d == np.inf and obs.seg_d == np.inf
