"""Regions, sets, flow and jump maps of the chapter-4 controller on hand-computed points.

World: a U-shaped obstacle opening to the left (towards −x), the target to its right:
outer box [−5, −1.5] × [−2.5, 2.5] minus the slot [−5, −2.2] × [−1.8, 1.8].  The slot is
3.6 m wide, far wider than 2α, so M(O, α) only rounds the slot's inner corners with
radius α.  r = 0.3, rs = 0.1 (ra = 0.4), α = 0.8, γ = 0.2, γs = 0.1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.control.nonconvex2d import (
    HybridNonconvex2D,
    NonconvexState,
    epsilon_h,
    params_for_start,
    solver_config,
)
from hybridnav.errors import ParameterError
from hybridnav.geometry import Box, Disk, Polygon, Workspace
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.world import World

U = Polygon(
    [(-5, -2.5), (-1.5, -2.5), (-1.5, 2.5), (-5, 2.5), (-5, 1.8), (-2.2, 1.8), (-2.2, -1.8),
     (-5, -1.8)]
)
WORLD = World((U,))
OVERRIDES = {"alpha": 0.8, "gamma": 0.2, "gamma_s": 0.1, "epsilon": 0.1}
PARAMS = params_for_start(WORLD, 0.3, 0.1, OVERRIDES, (-8.0, 0.0))
CTRL = HybridNonconvex2D(PARAMS)
assert PARAMS.reshaped is not None
PER = ReshapedMapPerception(PARAMS.reshaped)


def obs(x: tuple[float, float]):  # type: ignore[no-untyped-def]
    return PER.observe(np.asarray(x, dtype=float))


def test_parameters_and_defaults() -> None:
    p = params_for_start(WORLD, 0.3, None, {"alpha": 0.8}, (-8.0, 0.0))
    assert p.rs == 0.1 and p.ra == pytest.approx(0.4)
    assert p.gamma == pytest.approx(0.2)  # (α − ra)/2
    assert p.gamma_s == pytest.approx(0.1)
    assert (p.kappa_s, p.kappa_r, p.direction) == (0.5, 2.0, 1)
    d0 = 1.5  # d(0, O^M): the U's right face at x = −1.5
    assert p.epsilon == pytest.approx(0.5 * epsilon_h(d0, 0.4))
    assert p.delta == pytest.approx(0.5 * (d0 - 0.4))
    assert epsilon_h(1.5, 0.4) == pytest.approx(math.sqrt(1.5**2 - 0.16) - 1.1)
    # β sets γs = β − ra (Algorithm 4)
    pb = params_for_start(WORLD, 0.3, 0.1, {"alpha": 0.8, "beta": 0.55}, (-8.0, 0.0))
    assert pb.gamma_s == pytest.approx(0.15)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({}, "alpha"),
        ({"alpha": 0.35}, "alpha"),  # α ≤ ra
        ({"alpha": 0.8, "gamma": 0.4}, "gamma"),  # γ ≥ α − ra
        ({"alpha": 0.8, "gamma_s": 0.2}, "gamma_s"),  # γs ≥ γ
        ({"alpha": 0.8, "epsilon": 0.5}, "epsilon"),  # ε > ε_h
        ({"alpha": 0.8, "delta": 1.2}, "delta"),  # δ ≥ d(0, O^M) − ra
        ({"alpha": 0.8, "direction": 0}, "direction"),
        ({"alpha": 0.8, "beta": 0.3}, "beta"),  # β ≤ ra
        ({"alpha": 0.8, "beta": 0.5, "gamma_s": 0.1}, "beta"),
        ({"alpha": 0.8, "kappa": 1.0}, "kappa"),  # a chapter-3 key
    ],
)
def test_bad_parameters_name_the_key(overrides: dict[str, object], key: str) -> None:
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, overrides, (-8.0, 0.0))
    assert e.value.key == key


def test_start_inside_what_reshaping_removed_is_refused() -> None:
    # a narrow slot (0.9 m wide < 2α = 1.6): the closing fills it, a start in it is not
    # in V_ra even though it is in W_ra
    slot = Polygon([(-4, -2), (-2, -2), (-2, 2), (-4, 2), (-4, 0.45), (-2.6, 0.45),
                    (-2.6, -0.45), (-4, -0.45)])
    w = World((slot,))
    with pytest.raises(ParameterError) as e:
        params_for_start(w, 0.0, 0.1, {"alpha": 0.8}, (-3.6, 0.0))
    assert e.value.key == "robot.start"
    assert "V_ra" in e.value.rule


def test_regions_on_hand_computed_points() -> None:
    # in front of the slot's back wall, path to the target through the U: landing
    assert CTRL.region(np.array((-2.7, 0.0)), obs((-2.7, 0.0))) == "landing"
    # right of the U, moving away from it: always exit
    assert CTRL.region(np.array((-1.0, 0.0)), obs((-1.0, 0.0))) == "always_exit"
    # far from everything
    assert CTRL.region(np.array((-8.0, 0.0)), obs((-8.0, 0.0))) == "outside"
    # above the upper arm's top face: x = (−3, 3); Π = (−3, 2.5), n = (0, 0.5):
    # xᵀn > 0 and the path to 0 crosses the U: landing
    assert CTRL.region(np.array((-3.0, 3.0)), obs((-3.0, 3.0))) == "landing"
    # inside the slot under the upper arm, x = (−3.5, 1.3): Π = (−3.5, 1.8), n = (0, −0.5)
    # so xᵀn < 0 while the path to 0 is blocked: an exit region, and
    # x × n = (−3.5)(−0.5) − 0 > 0: counter-clockwise exit R_−1
    x = np.array((-3.5, 1.3))
    o = obs(tuple(x))
    assert o.d == pytest.approx(0.5, abs=1e-9)
    assert CTRL.region(x, o) == "exit_-1"
    x = np.array((-3.5, -1.3))  # the mirror image: R_1
    assert CTRL.region(x, obs(tuple(x))) == "exit_1"


def test_sets_cover_the_free_space() -> None:
    """F_m ∪ J_m covers V_ra for every m (§4.4.2), on a grid round the U."""
    rng = np.random.default_rng(3)
    q0 = NonconvexState(0, (-8.0, 0.0))
    hits = [NonconvexState(m, h) for m in (1, -1) for h in ((-8.0, 0.0), (-2.7, 0.0))]
    n = 0
    for x in rng.uniform((-6.5, -4.0), (0.5, 4.0), (4000, 2)):
        o = PER.observe(x)
        if o.d < PARAMS.ra:
            continue
        n += 1
        assert CTRL.in_flow_set(x, q0, o) or CTRL.in_jump_set(x, q0, o)
        for q in hits:
            assert CTRL.in_flow_set(x, q, o) or CTRL.in_jump_set(x, q, o)
    assert n > 1000


def test_flow_and_jump_maps() -> None:
    x = np.array((-2.7, 0.0))
    o = obs((-2.7, 0.0))
    q0 = CTRL.initial_state((-8.0, 0.0))
    assert q0.m == 0 and q0.hit_point == (-8.0, 0.0)
    assert CTRL.flow(x, q0, o) == pytest.approx((0.5 * 2.7, 0.0))
    assert CTRL.in_jump_set(x, q0, o)  # d = 0.5 = ra + γs, landing
    q1 = CTRL.jump(x, q0, o)
    assert q1 == NonconvexState(1, (-2.7, 0.0))
    # (4.11): Π = (−2.2, 0) on the slot's back wall, n = (x − Π)/‖x − Π‖ = (−1, 0) and
    # ν_1(n) = (0, 1): κr = 2 upwards, the obstacle on the right — clockwise round it
    assert CTRL.flow(x, q1, o) == pytest.approx((0.0, 2.0))
    assert not CTRL.in_jump_set(x, q1, o)  # ‖h‖ − ‖x‖ = 0 < ε
    # an always-exit point closer than ‖h‖ − ε: ER^h_1, jump back with h kept
    y = np.array((-1.0, 0.0))
    assert CTRL.in_jump_set(y, q1, obs((-1.0, 0.0)))
    assert CTRL.jump(y, q1, obs((-1.0, 0.0))) == NonconvexState(0, (-2.7, 0.0))
    # B_δ(0) ⊂ J_m
    z = np.array((0.1, 0.0))
    assert CTRL.in_jump_set(z, q1, obs((0.1, 0.0)))
    # the direction parameter picks m after every switch (Remark 4.5)
    p = params_for_start(WORLD, 0.3, 0.1, {**OVERRIDES, "direction": -1}, (-8.0, 0.0))
    assert HybridNonconvex2D(p).jump(x, q0, o).m == -1


def test_wall_is_an_obstacle_in_chapter_4() -> None:
    """O_0 is followed like any obstacle; a box fused with the wall becomes part of O^M_0."""
    ws = Workspace(Box((-6.0, -3.0), (2.0, 3.0)))
    near_wall = Box((-3.0, 1.9), (-2.0, 2.5))  # 0.5 from the top wall: fused for α = 0.8
    w = World((near_wall, Disk((-3.5, -0.8), 0.4)), ws)
    p = params_for_start(w, 0.3, 0.1, {"alpha": 0.8}, (-5.0, 0.0))
    assert p.reshaped is not None
    per = ReshapedMapPerception(p.reshaped)
    assert p.reshaped.workspace_members == (0,)
    o = per.observe(np.array((-2.5, 1.3)))
    assert o.k == per.wall_index
    assert o.d == pytest.approx(0.6, abs=1e-6)  # to the bottom face of the fused box
    o = per.observe(np.array((-3.5, -0.1)))
    assert o.k != per.wall_index and o.d == pytest.approx(0.3, abs=1e-3)


def test_solver_config_caps_displacement() -> None:
    cfg = solver_config(PARAMS, 100.0, 0.01)
    assert cfg.max_displacement == pytest.approx(min(0.125 * 0.1, 0.01))
    assert cfg.dwell_time == 0.01
