"""Regions, sets, flow and jump maps of the chapter-3 controller on hand-computed points.

The obstacle is a unit disk centred at c = (−5, 0); r = 0.3, rs = 0.1 (ra = 0.4),
γ = 0.4, γs = 0.2, γa = 0.1, κ = 0.2, s = (0, −1).  The γ-band N_γ(D_ra) is the annulus
1.4 ≤ ‖x − c‖ ≤ 1.8 and the landing layer ends at ‖x − c‖ = 1.6.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.control.convex2d import (
    BAND_KEEPING_LAMBDA_MAX,
    Convex2DParams,
    ConvexState,
    HybridConvex2D,
    default_s,
    eta,
    nu,
    params_for_start,
)
from hybridnav.errors import ParameterError
from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Workspace
from hybridnav.perception.map2d import MapPerception
from hybridnav.world import World

C = np.array((-5.0, 0.0))
WORLD = World((Disk((-5.0, 0.0), 1.0),))
PARAMS = Convex2DParams(
    r=0.3, rs=0.1, gamma=0.4, gamma_s=0.2, gamma_a=0.1, kappa=0.2, s=(0.0, -1.0)
)
CTRL = HybridConvex2D(PARAMS)
PER = MapPerception(WORLD)


def at(rho: float, angle: float) -> np.ndarray:
    """The point at distance rho from the disk's centre, at the given polar angle."""
    return C + rho * np.array((math.cos(angle), math.sin(angle)))


def gate_point(rho: float, m: int) -> np.ndarray:
    """The point of G_m at distance rho from c: x ⟂ x − c (Thales), ψ(x, x − c) = −mπ/2."""
    cos_t = rho / 5.0  # from c·(x − c) + rho² = 0 with ‖c‖ = 5 and c = (−5, 0)
    return at(rho, m * math.acos(cos_t))


def regions(x: np.ndarray) -> str:
    return CTRL.region(x, PER.observe(x))


def sets(x: np.ndarray, m: int) -> tuple[bool, bool]:
    obs = PER.observe(x)
    q = ConvexState(m, 0)
    return CTRL.in_flow_set(x, q, obs), CTRL.in_jump_set(x, q, obs)


def test_nu_rotates_by_minus_and_plus_ninety_degrees() -> None:
    assert nu(1, 1.0, 0.0) == (0.0, -1.0)  # clockwise
    assert nu(-1, 1.0, 0.0) == (-0.0, 1.0)  # counter-clockwise


def test_default_s_of_the_thesis_start() -> None:
    assert default_s((-22.0, 0.0)) == pytest.approx((0.0, -1.0))
    # x(0) ∈ L≥(0, ν_1(s))
    s = default_s((3.0, 4.0))
    v = nu(1, *s)
    assert v == pytest.approx((0.6, 0.8))


def test_eta_is_the_piecewise_linear_blend() -> None:
    assert eta(0.05, 0.1, 0.2) == 0.0
    assert eta(0.1, 0.1, 0.2) == 0.0
    assert eta(0.15, 0.1, 0.2) == pytest.approx(0.5)
    assert eta(0.2, 0.1, 0.2) == 1.0
    assert eta(3.0, 0.1, 0.2) == 1.0


def test_back_region_is_the_target_side() -> None:
    assert regions(at(1.5, 0.0)) == "back"
    assert regions(at(1.5, 0.3)) == "back"


def test_front_region_is_behind_the_obstacle() -> None:
    assert regions(at(1.5, math.pi)) == "front"
    assert regions(at(1.79, math.pi - 0.2)) == "front"


def test_side_regions_by_the_sign_of_the_cross_product() -> None:
    up, down = at(1.5, math.pi / 2), at(1.5, -math.pi / 2)
    assert regions(up) == "side_1"  # ψ(x, x − Π) ∈ [−π/2, 0]: clockwise side
    assert regions(down) == "side_-1"
    # ER_f: Ls(x, 0) passes 1.4367 − 1 = 0.4367 from the disk, inside ra + γa = 0.5
    assert CTRL.extended_front(up, PER.observe(up))
    assert not CTRL.front_region(up, PER.observe(up))


def test_outside_the_band() -> None:
    assert regions(at(1.81, math.pi)) == "outside"
    assert regions(np.array((0.0, 0.0))) == "outside"


def test_gate_points_are_on_the_back_region_boundary() -> None:
    g1 = gate_point(1.5, 1)
    obs = PER.observe(g1)
    assert CTRL.gate(g1, 1, obs)
    assert not CTRL.gate(g1, -1, obs)
    # xᵀ(x − Π) = 0 bounds R_b (3.9): a hair towards the target is back, away is R_1
    assert regions(at(1.5, math.acos(0.3) - 1e-9)) == "back"
    assert CTRL.gate(gate_point(1.5, -1), -1, PER.observe(gate_point(1.5, -1)))
    # just before the gate, on the far side, the point is in R_1
    assert regions(at(1.5, math.acos(0.3) + 0.01)) == "side_1"


def test_rotational_vector_equals_minus_x_at_the_gate() -> None:
    """(3.5): at G_m, v(x, m) = −x — the reason u is continuous at the exit."""
    for m in (1, -1):
        g = gate_point(1.47, m)
        v = CTRL.rotational_vector(g[0], g[1], m, PER.observe(g))
        assert v == pytest.approx((-g[0], -g[1]), abs=1e-9)


LMAX = BAND_KEEPING_LAMBDA_MAX


@pytest.mark.parametrize(
    ("rho", "lam"), [(0.075, 0.25 * LMAX), (0.05, 0.5 * LMAX), (0.0, LMAX), (-0.01, LMAX)]
)
def test_below_gamma_a_the_flow_turns_outwards(rho: float, lam: float) -> None:
    """Band keeping below γa (Decision, ch. 3 from a sensor): λ = λmax(γa − ϱ)/γa, (4.44)."""
    x = at(1.4 + rho, math.pi)
    n = (x - C) / np.linalg.norm(x - C)
    for m in (1, -1):
        u = np.array(CTRL.flow(x, ConvexState(m, 0), PER.observe(x)))
        assert np.linalg.norm(u) == pytest.approx(0.2 * np.linalg.norm(x))
        # outward component λ/‖v_d‖ of the normalised field, tangential part keeps m's sense
        vd_norm = math.hypot(lam, 1.0 - lam * lam)
        assert (u @ n) / np.linalg.norm(u) == pytest.approx(lam / vd_norm)
        assert m * u[1] > 0.0  # still going round in m's sense
    # at most 45° outwards
    assert LMAX == pytest.approx(1.0 - LMAX**2)


def test_move_to_target_flow_is_minus_kappa_x() -> None:
    x = at(1.55, math.pi)
    assert CTRL.flow(x, ConvexState(0, -1), PER.observe(x)) == pytest.approx(
        (-0.2 * x[0], -0.2 * x[1])
    )


def test_avoidance_flow_blends_and_rotates() -> None:
    # ϱ = γa: pure rotation, tangent to the level set, clockwise for m = 1
    x = at(1.5, math.pi)  # ϱ = 0.1 = γa
    u = np.array(CTRL.flow(x, ConvexState(1, 0), PER.observe(x)))
    assert abs(u @ (x - C)) < 1e-12
    assert u[1] > 0.0  # on the left of the disk, clockwise is upwards
    assert np.linalg.norm(u) == pytest.approx(0.2 * np.linalg.norm(x))
    u_ccw = np.array(CTRL.flow(x, ConvexState(-1, 0), PER.observe(x)))
    assert u_ccw == pytest.approx(-u)
    # ϱ = γs: σ = 1, u = −κx exactly, as in move-to-target mode (continuity on entry)
    x = at(1.6, math.pi)
    assert CTRL.flow(x, ConvexState(1, 0), PER.observe(x)) == pytest.approx(
        (-0.2 * x[0], -0.2 * x[1])
    )
    # halfway between γa and γs: σ = 1/2
    x = at(1.55, math.pi)
    v = CTRL.rotational_vector(x[0], x[1], 1, PER.observe(x))
    expected = -0.1 * x + 0.1 * np.array(v)
    assert CTRL.flow(x, ConvexState(1, 0), PER.observe(x)) == pytest.approx(tuple(expected))


def test_jump_set_of_move_to_target_mode() -> None:
    # J_0 = D_{ra+γs} ∩ closure(R_f)
    assert sets(at(1.55, math.pi), 0) == (False, True)
    assert sets(at(1.6, math.pi), 0)[1]  # on ∂D_{ra+γs}: closed
    assert sets(at(1.65, math.pi), 0) == (True, False)  # front, outside the landing layer
    assert sets(at(1.5, 0.0), 0) == (True, False)  # back region
    assert sets(at(1.5, math.pi / 2), 0) == (True, False)  # side region
    # on ∂D_ra next to the gate: behind it Ls(x, 0) cuts D_ra (J_0 only); in front of
    # it the point is in R_b (F_0 only) — M_0 (3.30) is the gate point in between
    th = math.acos(1.4 / 5.0)
    assert sets(at(1.4, th + 1e-7), 0) == (False, True)
    assert sets(at(1.4, th - 1e-7), 0) == (True, False)


def test_jump_and_flow_sets_of_avoidance_modes() -> None:
    up = at(1.5, math.pi / 2)  # R_1 ∩ ER_f
    assert sets(up, 1) == (True, False)
    assert sets(up, -1) == (True, False)  # in ER_f, so R_1 ∖ ER_f does not hold
    # R_{−1} outside ER_f: far round on the lower side, Ls(x, 0) clears D_{ra+γa}
    low = at(1.7, -1.3)
    obs = PER.observe(low)
    assert CTRL.region(low, obs) == "side_-1" and not CTRL.extended_front(low, obs)
    assert sets(low, 1) == (False, True)  # J_1 ∋ R_{−1} ∖ ER_f
    assert sets(low, -1) == (True, False)  # F_{−1} ∋ R_{−1}
    assert sets(at(1.5, 0.0), 1) == (False, True)  # back region: leave avoidance
    assert sets(at(1.85, math.pi), 1) == (False, True)  # left the γ-band
    assert sets(at(1.5, math.acos(0.3) - 1e-9), 1) == (False, True)


def test_every_free_state_is_in_some_set() -> None:
    rng = np.random.default_rng(0)
    for _ in range(2000):
        x = C + rng.uniform(-2.0, 2.0, 2)
        if np.linalg.norm(x - C) < 1.4 - 1e-3:
            continue
        for m in (-1, 0, 1):
            f, j = sets(x, m)
            assert f or j, (x, m)


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        ((-22.0, 0.0), 1),  # xᵀs = 0: the tie, +1 (SPEC §1)
        ((-5.0, 1e-12), 1),  # within the tie tolerance
        ((-5.0, 0.1), -1),
        ((-5.0, -0.1), 1),
    ],
)
def test_mode_selection(x: tuple[float, float], expected: int) -> None:
    assert CTRL.mode_selection(*x) == expected


def test_jump_maps() -> None:
    x = at(1.55, math.pi + 0.1)  # below the x-axis: xᵀs > 0 with s = (0, −1)
    q = CTRL.jump(x, ConvexState(0, -1), PER.observe(x))
    assert q == ConvexState(1, 0)
    assert CTRL.jump(x, ConvexState(-1, 0), PER.observe(x)) == ConvexState(0, 0)


def test_regions_around_a_box_with_corners() -> None:
    world = World((Box((-6.0, -1.0), (-4.0, 1.0)),))
    per = MapPerception(world)
    p = Convex2DParams(0.3, 0.1, 0.4, 0.2, 0.1, 0.2, (0.0, -1.0))
    ctrl = HybridConvex2D(p)

    def reg(x: tuple[float, float]) -> str:
        xa = np.array(x)
        return ctrl.region(xa, per.observe(xa))

    assert reg((-6.5, 0.0)) == "front"
    assert reg((-3.5, 0.0)) == "back"
    # near the top-left corner the closest point is the vertex (−6, 1)
    assert reg((-6.3, 1.3)) == "front"
    # above the box Ls(x, 0) passes close to the corner (−4, 1): 0.0877 < ra — front
    assert reg((-5.5, 1.5)) == "front"
    # further right it clears the corner by 0.404 ≥ ra: a side region
    assert reg((-4.2, 1.5)) == "side_1"
    assert reg((-4.2, -1.5)) == "side_-1"


# -- parameters and their validation -------------------------------------------------------


def test_defaults_follow_the_thesis_rules() -> None:
    world = World((Disk((-5.0, 0.0), 1.0), Disk((-5.0, 5.0), 1.0)))
    p = params_for_start(world, 0.3, 0.1, {}, (-10.0, 0.0))
    rs_bar = min(3.0 / 2 - 0.3, 4.0 - 0.3)
    assert p.gamma == pytest.approx(0.5 * (rs_bar - 0.1))
    assert p.gamma_s == pytest.approx(p.gamma / 2)
    assert p.gamma_a == pytest.approx(p.gamma_s / 2)
    assert p.kappa == 0.2
    assert p.s == pytest.approx((0.0, -1.0))


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"gamma": 5.0}, "gamma"),
        ({"gamma": -0.1}, "gamma"),
        ({"gamma": 0.3, "gamma_s": 0.3}, "gamma_s"),
        ({"gamma": 0.3, "gamma_s": 0.2, "gamma_a": 0.25}, "gamma_a"),
        ({"kappa": 0.0}, "kappa"),
        ({"s": [0.0, 0.0]}, "s"),
        ({"s": [1.0]}, "s"),
        ({"colour": "red"}, "colour"),
        ({"max_jumps": 0}, "max_jumps"),
        ({"dwell_time": -1.0}, "dwell_time"),
    ],
)
def test_bad_parameters_name_their_key(overrides: dict[str, object], key: str) -> None:
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, overrides, (-10.0, 0.0))
    assert e.value.key == key


def test_world_rules() -> None:
    close = World((Disk((-5.0, 0.0), 1.0), Disk((-5.0, 2.5), 1.0)))  # 0.5 apart < 2r
    with pytest.raises(ParameterError) as e:
        params_for_start(close, 0.3, 0.1, {}, (-10.0, 0.0))
    assert e.value.key == "obstacles" and "Assumption 3.1" in e.value.rule
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, {}, (-3.8, 0.0))  # 0.2 from the disk < ra
    assert e.value.key == "robot.start"
    near_target = World((Disk((1.2, 0.0), 1.0),))
    with pytest.raises(ParameterError) as e:
        params_for_start(near_target, 0.3, 0.1, {}, (-10.0, 0.0))
    assert e.value.key == "target"
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 5.0, {}, (-10.0, 0.0))
    assert e.value.key == "safety_margin"
    u_shape = Polygon([(-6, -1), (-4, -1), (-4, 1), (-4.5, 1), (-4.5, -0.5), (-6, -0.5)])
    with pytest.raises(ParameterError) as e:
        params_for_start(World((u_shape,)), 0.3, 0.1, {}, (-10.0, 0.0))
    assert e.value.key == "obstacles[0]"


def test_bounded_workspace_counts_in_r_bar() -> None:
    ws = Workspace(Box((-10.0, -3.0), (3.0, 3.0)))
    world = World((Ellipse((-5.0, 0.0), (1.0, 0.5), 0.3),), ws)
    # the ellipse is ~2 from the top/bottom walls and the target 3 from the right wall
    assert world.r_bar < 2.6
    assert world.rs_bar(0.3) == pytest.approx(min(world.r_bar / 2 - 0.3, 3.0 - 0.3))
    with pytest.raises(ParameterError) as e:
        params_for_start(world, 0.3, 0.1, {}, (-9.8, 0.0))  # 0.2 from the wall
    assert e.value.key == "robot.start"
