"""Random non-convex worlds for chapter 4: admissible, reproducible, with fused pairs and
walls, and starts in V_ra or W_ra."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from hybridnav.campaign.worlds_nonconvex import (
    NONCONVEX_SHAPES,
    random_nonconvex_shape,
    random_nonconvex_world_2d,
    random_start_points,
)
from hybridnav.control.admissibility import admissibility
from hybridnav.geometry import Polygon
from hybridnav.geometry.reshaping import reshape
from hybridnav.world import World

ALPHA = 0.8
RA = 0.3


@pytest.fixture(scope="module")
def worlds() -> list[tuple[int, bool, World]]:
    out = []
    for seed in range(4):
        for bounded in (False, True):
            rng = np.random.default_rng(seed)
            w = random_nonconvex_world_2d(
                rng, ALPHA, RA, n_obstacles=7, extent=8.0, bounded=bounded
            )
            out.append((seed, bounded, w))
    return out


def test_worlds_are_admissible_and_non_convex(worlds: list[tuple[int, bool, World]]) -> None:
    for seed, bounded, w in worlds:
        assert len(w.obstacles) >= 5, (seed, bounded)
        assert (w.workspace is not None) == bounded
        assert all(isinstance(o, Polygon) for o in w.obstacles)
        assert sum(not o.is_convex for o in w.obstacles) >= 3
        rep = admissibility(w, ALPHA, RA)
        assert rep.ok, (seed, bounded, rep.reasons)
        assert rep.target_clearance >= 2 * ALPHA - 1e-9
        if bounded:
            ws = shapely.Polygon(w.workspace.vertex_array)
            # every obstacle meets W (wall-fused ones may stick out of it)
            assert all(ws.intersects(shapely.Polygon(o.vertex_array)) for o in w.obstacles)


def test_some_pairs_are_closer_than_2alpha_and_fuse(
    worlds: list[tuple[int, bool, World]],
) -> None:
    fused_pairs = 0
    wall_fused = 0
    for _, _, w in worlds:
        sep = w.separations
        close = np.argwhere(np.triu(sep < 2 * ALPHA, 1))
        rw = reshape(w.obstacles, w.workspace, ALPHA)
        for i, j in close:
            # a pair closer than 2α ends up in one connected modified obstacle (or both
            # in the wall's): Lemma 4.2 under Assumption 4.2
            same = any(i in m and j in m for m in rw.members) or (
                i in rw.workspace_members and j in rw.workspace_members
            )
            assert same, (i, j, sep[i, j])
        fused_pairs += len(close)
        wall_fused += len(rw.workspace_members)
        if w.workspace is not None and rw.workspace_members:
            assert rw.workspace is not None and not rw.workspace.is_convex
    assert fused_pairs >= 4
    assert wall_fused >= 2


def test_seeded_reproducibility() -> None:
    a = random_nonconvex_world_2d(np.random.default_rng(11), ALPHA, RA, n_obstacles=5)
    b = random_nonconvex_world_2d(np.random.default_rng(11), ALPHA, RA, n_obstacles=5)
    c = random_nonconvex_world_2d(np.random.default_rng(12), ALPHA, RA, n_obstacles=5)
    assert a == b
    assert a != c
    pa = random_start_points(np.random.default_rng(3), a, 6, ALPHA, RA)
    pb = random_start_points(np.random.default_rng(3), b, 6, ALPHA, RA)
    assert np.array_equal(pa, pb)


@pytest.mark.parametrize("kind", NONCONVEX_SHAPES)
def test_each_shape_kind_is_a_simple_non_convex_polygon(kind: str) -> None:
    rng = np.random.default_rng(5)
    made = 0
    for _ in range(10):
        g = random_nonconvex_shape(rng, kind, 1.5, ALPHA)
        if g is None:
            continue
        made += 1
        p = Polygon(np.asarray(g.exterior.coords)[:-1])
        assert not p.is_convex
        c = g.centroid
        assert math.hypot(c.x, c.y) < 1e-9
    assert made >= 8


def test_starts_are_in_v_ra_or_w_ra(worlds: list[tuple[int, bool, World]]) -> None:
    outside_v = 0
    for seed, _, w in worlds[:6]:
        rw = reshape(w.obstacles, w.workspace, ALPHA)
        rng = np.random.default_rng(seed)
        v = random_start_points(rng, w, 40, ALPHA, RA, reshaped=rw, min_target_distance=2.0)
        assert v.shape == (40, 2)
        for x, y in v:
            assert rw.distance(x, y) >= RA
            assert w.clearance((x, y)) >= RA
            assert math.hypot(x, y) >= 2.0
            if w.workspace is not None:
                assert w.workspace.contains((x, y))
        wra = random_start_points(rng, w, 200, ALPHA, RA, region="W_ra")
        for x, y in wra:
            assert w.clearance((x, y)) >= RA
        outside_v += sum(rw.distance(x, y) < RA for x, y in wra)
    # W_ra is larger: some of its points lie where the reshaping removed free space
    assert outside_v > 0


def test_bad_arguments_are_refused() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="ra < alpha"):
        random_nonconvex_world_2d(rng, 0.3, 0.3)
    with pytest.raises(ValueError, match="unknown shape kind"):
        random_nonconvex_world_2d(rng, ALPHA, RA, shapes=("blob",))
    w = World(())
    with pytest.raises(ValueError, match="start region"):
        random_start_points(rng, w, 3, ALPHA, RA, region="V_0")
    crowded = World((), None)
    with pytest.raises(RuntimeError, match="starts found"):
        random_start_points(rng, crowded, 3, ALPHA, RA, extent=1.0, min_target_distance=5.0,
                            max_draws=50)  # fmt: skip
