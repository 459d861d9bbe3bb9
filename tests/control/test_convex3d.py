"""Regions, sets, flow and jump maps of the chapter-5 controller on hand-computed points.

The obstacle is the unit ball centred at c = (−5, 0, 0); r = 0.3, rs = 0.1 (ra = 0.4),
γ = 0.4, γs = 0.2, γa = 0.1, ε = 0.1, κs = κr = 0.5.  The γ-band N_γ(D_ra) is the shell
1.4 ≤ ‖x − c‖ ≤ 1.8, the landing layer N_γs(D_ra) ends at ‖x − c‖ = 1.6 and the level
the general law settles on, ϱ* = (γa + γs)/2 = 0.15, is ‖x − c‖ = 1.55.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridnav.closed_loop import ClosedLoop
from hybridnav.control.convex3d import (
    Convex3DParams,
    HybridConvex3D,
    HybridSphere3D,
    State3D,
    avoidance_axis,
    cross,
    eta,
    params_for_start,
    perpendicular_axis,
    project,
    projection_matrix,
    rotate,
    rotation_matrix,
    solver_config,
    sphere_params_for_start,
)
from hybridnav.control.registry import family
from hybridnav.errors import ParameterError
from hybridnav.geometry import Box3D, Sphere, Workspace3D
from hybridnav.hybrid.solver import simulate
from hybridnav.perception.base import Observation3D
from hybridnav.perception.map3d import MapPerception3D
from hybridnav.robots import SingleIntegrator
from hybridnav.runner import run_family_start
from hybridnav.world import World

C = np.array((-5.0, 0.0, 0.0))
WORLD = World((Sphere((-5.0, 0.0, 0.0), 1.0),))
PARAMS = Convex3DParams(
    r=0.3, rs=0.1, gamma=0.4, gamma_s=0.2, gamma_a=0.1, epsilon=0.1, kappa_s=0.5, kappa_r=0.5
)
CTRL = HybridConvex3D(PARAMS)
SPHERE_CTRL = HybridSphere3D(PARAMS)
PER = MapPerception3D(WORLD)
TAU = PARAMS.tau
EX, EY, EZ = np.eye(3)


def at(rho: float, direction: tuple[float, float, float]) -> np.ndarray:
    """The point at distance rho from the ball's centre c, in the given direction."""
    u = np.asarray(direction, dtype=float)
    return C + rho * u / np.linalg.norm(u)


def segment_distance_to_ball(x: np.ndarray) -> float:
    """d(Ls(x, 0), O) for the unit ball at c, in closed form."""
    t = float(np.clip(x @ C / (x @ x), 0.0, 1.0))
    return max(0.0, float(np.linalg.norm(t * x - C)) - 1.0)


def sets(x: np.ndarray, q: State3D, ctrl: HybridConvex3D = CTRL) -> tuple[bool, bool]:
    obs = PER.observe(x)
    return ctrl.in_flow_set(x, q, obs), ctrl.in_jump_set(x, q, obs)


def avoiding(h: np.ndarray | tuple[float, float, float]) -> State3D:
    """A state in avoidance mode with hit point h, after at least one jump (s ≠ s0)."""
    hh = tuple(float(v) for v in h)
    return State3D(1, hh, perpendicular_axis(hh), 1.0)  # type: ignore[arg-type]


def synthetic(d: float, seg_d: float, d0: float = math.inf) -> Observation3D:
    """An observation with chosen distances (Π straight below x along −e_z)."""
    return Observation3D(d, 0, 0.0, 0.0, -d, 1, seg_d, d0)


MOVE = State3D(0)


# -- the linear algebra of §5.3.1 ------------------------------------------------------------


def test_rotation_matrix_is_a_quarter_turn_about_a() -> None:
    assert rotation_matrix(EZ) @ EX == pytest.approx(EY)
    assert rotation_matrix(EZ) @ EY == pytest.approx(-EX)
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        R = rotation_matrix(a)
        assert R @ a == pytest.approx(a)
        assert R @ R.T == pytest.approx(np.eye(3), abs=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        # R(a) = aaᵀ + a× equals Rodrigues' R(θ, a) at θ = π/2
        assert R == pytest.approx(rotation_matrix(a, math.pi / 2 - 1e-15), abs=1e-12)
        p = rng.normal(size=3)
        w = p - (a @ p) * a  # ⟂ a: turned by π/2, so R(a)²w = −w and (R(a)w)ᵀw = 0
        assert R @ (R @ w) == pytest.approx(-w, abs=1e-12)
        assert abs((R @ w) @ w) < 1e-12
        assert rotate(a, p) == pytest.approx(tuple(R @ p), abs=1e-12)


def test_projection_matrix_projects_onto_the_plane_orthogonal_to_a() -> None:
    a = np.array((1.0, 2.0, 2.0))  # not unit: (5.7) divides by ‖a‖²
    P = projection_matrix(a)
    assert P @ a == pytest.approx(np.zeros(3), abs=1e-15)
    assert P @ P == pytest.approx(P)
    assert P == pytest.approx(P.T)
    assert P @ np.array((2.0, -1.0, 0.0)) == pytest.approx((2.0, -1.0, 0.0))  # ⟂ a: kept
    assert projection_matrix(3.0 * a) == pytest.approx(P)
    p = (0.3, -1.2, 4.0)
    assert project(a, p) == pytest.approx(tuple(P @ np.array(p)))


@pytest.mark.parametrize(
    ("rho", "expected"),
    [
        (-0.01, 1.0),  # below ϱ = 0 (rounding): the innermost case
        (0.05, 1.0),
        (0.1, 1.0),  # ϱ = γa
        (0.125, 0.5),
        (0.15, 0.0),  # ϱ* = (γa + γs)/2
        (0.175, -0.5),
        (0.2, -1.0),  # ϱ = γs
        (0.3, -1.0),
    ],
)
def test_eta_cases_on_minus_one_to_one(rho: float, expected: float) -> None:
    assert eta(rho, 0.1, 0.2) == pytest.approx(expected, abs=1e-12)


def test_avoidance_axis_of_a_side_point() -> None:
    x = at(1.5, (0.0, 1.0, 0.0))  # (−5, 1.5, 0), Π = (−5, 1, 0), xπ = (0, 0.5, 0)
    x_pi = x - np.array((-5.0, 1.0, 0.0))
    # x × xπ = (0, 0, −2.5)
    assert cross(x, x_pi) == pytest.approx((0.0, 0.0, -2.5))
    assert avoidance_axis(x, x_pi) == pytest.approx((0.0, 0.0, -1.0))
    rng = np.random.default_rng(1)
    for _ in range(20):
        x, x_pi = rng.normal(size=3), rng.normal(size=3)
        a = np.array(avoidance_axis(x, x_pi))
        assert np.linalg.norm(a) == pytest.approx(1.0)
        assert abs(a @ x) < 1e-12 and abs(a @ x_pi) < 1e-12
        assert a @ np.cross(x, x_pi) > 0.0


def test_avoidance_axis_fallback_when_x_is_parallel_to_x_pi() -> None:
    x = at(1.5, (-1.0, 0.0, 0.0))  # (−6.5, 0, 0): x, Π = (−6, 0, 0) and 0 are collinear
    x_pi = x - np.array((-6.0, 0.0, 0.0))
    assert avoidance_axis(x, x_pi) == (0.0, 0.0, 1.0)  # the unit vector ⟂ x closest to e_z
    # closest to e_z in general: the normalised projection of e_z
    x = np.array((1.0, 0.0, 1.0))
    assert perpendicular_axis(x) == pytest.approx((-math.sqrt(0.5), 0.0, math.sqrt(0.5)))
    assert avoidance_axis(x, 2.0 * x) == pytest.approx(perpendicular_axis(x))
    # x ∥ e_z: every unit vector ⟂ x is as close to e_z; the fallback takes e_x
    assert avoidance_axis((0.0, 0.0, -7.0), (0.0, 0.0, -0.5)) == (1.0, 0.0, 0.0)
    # within the relative tolerance (rounding noise), still the fallback
    assert avoidance_axis((-6.5, 1e-17, 0.0), (-0.5, 0.0, 0.0)) == (0.0, 0.0, 1.0)


# -- regions (5.9)–(5.11), (5.16) ---------------------------------------------------------------


def test_landing_region_is_where_the_straight_path_cuts_the_dilated_ball() -> None:
    behind = at(1.5, (-1.0, 0.0, 0.0))
    assert CTRL.landing_region(behind, PER.observe(behind))
    front = at(1.5, (1.0, 0.0, 0.0))  # (−3.5, 0, 0): Ls(x, 0) is 0.5 ≥ ra from O
    assert not CTRL.landing_region(front, PER.observe(front))
    assert CTRL.exit_region(front, PER.observe(front))
    # above the ball at height ρ, Ls(x, 0) passes 5ρ/√(25 + ρ²) − 1 from O:
    # 0.43675 ≥ ra at ρ = 1.5 (ϱ = 0.1), 0.36598 < ra at ρ = 1.42 (ϱ = 0.02)
    up = at(1.5, (0.0, 1.0, 0.0))
    assert segment_distance_to_ball(up) == pytest.approx(0.43675, abs=1e-4)
    assert PER.observe(up).seg_d == pytest.approx(segment_distance_to_ball(up), abs=1e-9)
    assert CTRL.exit_region(up, PER.observe(up))
    low = at(1.42, (0.0, 1.0, 0.0))
    assert segment_distance_to_ball(low) == pytest.approx(0.36598, abs=1e-4)
    assert CTRL.landing_region(low, PER.observe(low))
    assert not CTRL.exit_region(low, PER.observe(low))
    # outside the band nothing is landing or exit
    far = at(1.85, (-1.0, 0.0, 0.0))
    assert not CTRL.landing_region(far, PER.observe(far))
    assert not CTRL.exit_region(far, PER.observe(far))


def test_landing_is_open_with_margin_tau_and_exit_is_closed_at_ra() -> None:
    x = np.zeros(3)
    ra = PARAMS.ra
    assert CTRL.landing_region(x, synthetic(ra + 0.1, ra - 2 * TAU))
    assert not CTRL.landing_region(x, synthetic(ra + 0.1, ra - TAU))
    assert not CTRL.exit_region(x, synthetic(ra + 0.1, ra - TAU))  # the hysteresis gap
    assert not CTRL.exit_region(x, synthetic(ra + 0.1, ra - 1e-12))
    assert CTRL.exit_region(x, synthetic(ra + 0.1, ra))


def test_exit_with_progress_needs_epsilon_closer_than_the_hit_point() -> None:
    front = at(1.5, (1.0, 0.0, 0.0))  # ‖x‖ = 3.5
    obs = PER.observe(front)
    assert CTRL.exit_with_progress(front, (-6.6, 0.0, 0.0), obs)
    assert CTRL.exit_with_progress(front, (0.0, 0.0, 3.6), obs)  # ‖h‖ − ‖x‖ = ε: closed
    assert not CTRL.exit_with_progress(front, (0.0, 0.0, 3.55), obs)
    behind = at(1.5, (-1.0, 0.0, 0.0))  # in R_l: never ER^h, whatever h
    assert not CTRL.exit_with_progress(behind, (100.0, 0.0, 0.0), PER.observe(behind))


def test_workspace_band_belongs_to_the_exit_region() -> None:
    x = np.zeros(3)
    band_obs = synthetic(5.0, 5.0, d0=PARAMS.ra + 0.5 * PARAMS.gamma)
    assert CTRL.workspace_band(x, band_obs)
    assert CTRL.exit_region(x, band_obs)
    assert not CTRL.workspace_band(x, synthetic(5.0, 5.0, d0=PARAMS.ra + 1.01 * PARAMS.gamma))


# -- flow and jump sets (5.12)–(5.18) ---------------------------------------------------------


def test_jump_and_flow_sets_of_move_to_target_mode() -> None:
    assert sets(at(1.55, (-1.0, 0.0, 0.0)), MOVE) == (False, True)  # J_0: landing, ϱ < γs
    on_layer = synthetic(PARAMS.ra + PARAMS.gamma_s, 0.0)  # on ∂D_{ra+γs}: both (closed)
    assert CTRL.flow_set_0(np.zeros(3), on_layer) and CTRL.jump_set_0(np.zeros(3), on_layer)
    assert sets(at(1.65, (-1.0, 0.0, 0.0)), MOVE) == (True, False)  # in R_l, ϱ > γs
    assert sets(at(1.45, (1.0, 0.0, 0.0)), MOVE) == (True, False)  # exit region
    assert sets(at(1.42, (0.0, 1.0, 0.0)), MOVE) == (False, True)
    assert sets(np.array((-20.0, 0.0, 0.0)), MOVE) == (True, False)
    # the hysteresis gap flows in m = 0; below ϱ = 0 (rounding) landing still jumps
    x = np.zeros(3)
    gap = synthetic(PARAMS.ra + 0.05, PARAMS.ra - 0.5 * TAU)
    assert CTRL.flow_set_0(x, gap) and not CTRL.jump_set_0(x, gap)
    inside = synthetic(PARAMS.ra - 1e-12, 0.0)
    assert CTRL.jump_set_0(x, inside) and not CTRL.flow_set_0(x, inside)
    # O_0 never lands: its band is exit region, so F_0 and not J_0
    ws = synthetic(5.0, 5.0, d0=PARAMS.ra + 0.05)
    assert CTRL.flow_set_0(x, ws) and not CTRL.jump_set_0(x, ws)


def test_jump_and_flow_sets_of_avoidance_mode() -> None:
    h = at(1.6, (-1.0, 0.0, 0.0))  # ‖h‖ = 6.6
    q = avoiding(h)
    assert sets(at(1.5, (-1.0, 0.2, 0.0)), q) == (True, False)  # landing: keep avoiding
    assert sets(at(1.5, (1.0, 0.0, 0.0)), q) == (False, True)  # ER^h: leave
    front = at(1.5, (1.0, 0.0, 0.0))
    near_h = avoiding((0.0, 0.0, float(np.linalg.norm(front)) + 0.05))
    assert sets(front, near_h) == (True, False)  # exit but not ε closer than h
    assert sets(at(1.85, (-1.0, 0.0, 0.0)), q) == (False, True)  # left the γ-band
    x = np.zeros(3)
    on_band = synthetic(PARAMS.ra + PARAMS.gamma, 0.0)  # on ∂D_{ra+γ}: both (closed)
    assert CTRL.flow_set_1(x, q.h, on_band) and CTRL.jump_set_1(x, q.h, on_band)
    # the hysteresis gap flows in m = 1 too (no exit before d(Ls) ≥ ra)
    gap = synthetic(PARAMS.ra + 0.05, PARAMS.ra - 0.5 * TAU)
    assert CTRL.flow_set_1(x, (0.0, 0.0, 50.0), gap)
    assert not CTRL.jump_set_1(x, (0.0, 0.0, 50.0), gap)
    # N_γ(D_ra(O_0)) ⊂ J_1 and never in F_1 (Remark 5.1)
    ws = synthetic(PARAMS.ra + 0.1, 0.0, d0=PARAMS.ra + 0.1)
    assert CTRL.jump_set_1(x, (0.0, 0.0, 50.0), ws)
    assert not CTRL.flow_set_1(x, (0.0, 0.0, 50.0), ws)
    # no obstacle at all: J_1
    empty = Observation3D(math.inf, -1, math.nan, math.nan, math.nan, 0, math.inf, math.inf)
    assert CTRL.in_jump_set(x, q, empty) and not CTRL.in_flow_set(x, q, empty)


def test_every_free_state_is_in_some_set() -> None:
    rng = np.random.default_rng(0)
    hs = [at(1.6, tuple(rng.normal(size=3))) for _ in range(4)]
    for _ in range(1500):
        x = C + rng.uniform(-2.0, 2.0, 3)
        if np.linalg.norm(x - C) < 1.4 - 1e-3:
            continue
        assert any(sets(x, MOVE)), x
        for h in hs:
            assert any(sets(x, avoiding(h))), (x, h)


def test_remark_5_2_a_state_initialised_in_avoidance_jumps_at_once() -> None:
    x0 = at(1.7, (0.0, 0.0, 1.0))  # in the band but not in J_0
    q0 = CTRL.mode_state(1, hit_point=x0)
    assert q0.m == 1 and q0.s == 0.0 and q0.h == tuple(x0)
    obs = PER.observe(x0)
    assert CTRL.in_jump_set(x0, q0, obs) and not CTRL.in_flow_set(x0, q0, obs)
    q1 = CTRL.jump(x0, q0, obs)
    assert q1 == State3D(0, q0.h, q0.a, 1.0)
    assert CTRL.in_flow_set(x0, q1, obs) and not CTRL.in_jump_set(x0, q1, obs)
    # from a point of J_0 the jump to m = 0 is followed by L_0: h = x(0), a = A(x(0))
    x0 = at(1.5, (-1.0, 0.3, 0.0))
    u, q = CTRL.step(x0, CTRL.mode_state(1, hit_point=x0), PER)
    assert q.m == 1 and q.s == 2.0 and q.h == tuple(x0)
    x_pi = x0 - np.array(PER.observe(x0)[2:5])
    assert q.a == pytest.approx(avoidance_axis(x0, x_pi))
    assert u == pytest.approx(CTRL.flow(x0, q, PER.observe(x0)))


def test_remark_5_2_in_a_simulation() -> None:
    x0 = at(1.7, (-1.0, 0.1, 0.0))
    system = ClosedLoop(CTRL, PER, SingleIntegrator())

    def monitor(x: np.ndarray) -> tuple[float, str | None]:
        return WORLD.clearance(x) - PARAMS.r, "reached" if np.linalg.norm(x) < 0.05 else None

    sol = simulate(
        system, x0, CTRL.mode_state(1, hit_point=x0), solver_config(PARAMS, 100.0, 0.05), monitor
    )
    assert sol.status == "reached"
    first = sol.arc.jumps[0]
    assert first.t == 0.0 and first.q_before.m == 1 and first.q_after.m == 0


# -- jump maps (5.20)–(5.24) ------------------------------------------------------------------


def test_jump_maps() -> None:
    x = at(1.5, (0.0, 1.0, 0.0))
    obs = PER.observe(x)
    q = CTRL.jump(x, State3D(0, (1.0, 2.0, 3.0), (1.0, 0.0, 0.0), 4.0), obs)
    assert q == State3D(1, (-5.0, 1.5, 0.0), (0.0, 0.0, -1.0), 5.0)  # L_0 (5.21)
    assert q.hit_point == q.h
    back = CTRL.jump(x, q, obs)
    assert back == State3D(0, q.h, q.a, 6.0)  # L_1 (5.24): h and a kept


# -- flow maps (5.5a), (5.6), (5.27) ----------------------------------------------------------


def test_move_to_target_flow_is_minus_kappa_s_x() -> None:
    x = at(1.55, (-1.0, 0.2, 0.1))
    assert CTRL.flow(x, MOVE, PER.observe(x)) == pytest.approx(tuple(-0.5 * x))


def _avoid_at(rho: float, ctrl: HybridConvex3D = CTRL) -> tuple[np.ndarray, ...]:
    h = at(1.6, (-1.0, 0.4, 0.3))
    obs_h = PER.observe(h)
    q = CTRL.jump(h, MOVE, obs_h)
    a = np.array(q.a)
    # a point of the plane P(h, a) at distance rho from c, off the axis
    c_in = C - (a @ C) * a  # c projected onto the plane (the plane holds c for a ball)
    e = np.cross(a, c_in)
    e /= np.linalg.norm(e)
    x = c_in + rho * (0.6 * e + 0.8 * (-c_in / np.linalg.norm(c_in)))
    obs = PER.observe(x)
    x_pi = x - np.array(obs[2:5])
    return x, q, a, x_pi, np.array(ctrl.flow(x, q, obs))


def test_avoidance_flow_layers() -> None:
    P = projection_matrix
    # ϱ ≤ γa: η = 1, u = κr P(a)xπ (radially out, Fig. D.1's S1)
    _, _, a, x_pi, u = _avoid_at(1.45)
    assert u == pytest.approx(0.5 * P(a) @ x_pi)
    # ϱ ≥ γs: η = −1, u = −κr P(a)xπ (the avoidance phase starts with a radial move)
    _, _, a, x_pi, u = _avoid_at(1.65)
    assert u == pytest.approx(-0.5 * P(a) @ x_pi)
    # ϱ = ϱ*: η = 0, u = κr R(a)P(a)xπ, tangent to the level set
    _, _, a, x_pi, u = _avoid_at(1.55)
    assert u == pytest.approx(0.5 * rotation_matrix(a) @ P(a) @ x_pi)
    assert abs(u @ x_pi) < 1e-12
    # every layer: u in the plane P(h, a) and ϱ̇ = κr η ‖P(a)xπ‖²/‖xπ‖
    for rho in (1.41, 1.47, 1.52, 1.55, 1.58, 1.63, 1.75):
        _, _, a, x_pi, u = _avoid_at(rho)
        assert abs(u @ a) < 1e-12
        e = eta(rho - 1.0 - PARAMS.ra, PARAMS.gamma_a, PARAMS.gamma_s)
        pw = P(a) @ x_pi
        rate = u @ x_pi / np.linalg.norm(x_pi)
        assert rate == pytest.approx(0.5 * e * (pw @ pw) / np.linalg.norm(x_pi), abs=1e-12)


def test_sphere_variant_flow_is_the_rotation_of_x_pi() -> None:
    for rho in (1.41, 1.55, 1.75):
        _, _, a, x_pi, u = _avoid_at(rho, SPHERE_CTRL)
        # on the plane through the sphere's centre v_s = R(a)xπ (5.27), tangent to ∂D
        assert u == pytest.approx(0.5 * rotation_matrix(a) @ x_pi, abs=1e-12)
        assert abs(u @ x_pi) < 1e-12 and abs(u @ a) < 1e-12


def test_sphere_variant_stays_in_the_plane_off_it_too() -> None:
    """v_s = R(a)P(a)xπ ⟂ a even for a robot slightly off P(h, a) (SPEC §3): without P(a)
    the term aaᵀxπ would push it further out of the plane."""
    _, q, a, _, _ = _avoid_at(1.55, SPHERE_CTRL)
    x, *_ = _avoid_at(1.55, SPHERE_CTRL)
    tilted = x + 0.05 * a
    obs = PER.observe(tilted)
    x_pi = tilted - np.array(obs[2:5])
    assert abs(x_pi @ a) > 1e-3  # xπ has a component along a off the plane
    u = np.array(SPHERE_CTRL.flow(tilted, q, obs))
    assert abs(u @ a) < 1e-12
    assert u == pytest.approx(0.5 * rotation_matrix(a) @ projection_matrix(a) @ x_pi)


def test_the_orientation_of_a_turns_the_robot_towards_the_target() -> None:
    """At the hit point xᵀv_s ≤ 0 with a = x × xπ/‖·‖; with −a it would be > 0."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        d = rng.normal(size=3)
        d[0] = -abs(d[0]) - 1.0  # the far side of the ball
        h = at(1.6, tuple(d))
        obs = PER.observe(h)
        if not CTRL.jump_set_0(h, obs):
            continue
        q = SPHERE_CTRL.jump(h, MOVE, obs)
        u = np.array(SPHERE_CTRL.flow(h, q, obs))
        assert u @ h <= 1e-12
        flipped = State3D(1, q.h, tuple(-v for v in q.a), q.s)  # type: ignore[arg-type]
        assert np.array(SPHERE_CTRL.flow(h, flipped, obs)) @ h >= -1e-12


# -- parameters, families, runner -------------------------------------------------------------


TWO = World((Sphere((-5.0, 0.0, 0.0), 1.0), Sphere((-5.0, 5.0, 0.0), 1.0)))


def test_defaults_follow_the_thesis_rules() -> None:
    p = params_for_start(TWO, 0.3, 0.1, {}, (-10.0, 0.0, 0.0))
    rs_bar = min(3.0 / 2 - 0.3, 4.0 - 0.3)  # (5.2)
    assert p.gamma == pytest.approx(0.5 * (rs_bar - 0.1))
    assert p.gamma_s == pytest.approx(p.gamma / 2)
    assert p.gamma_a == pytest.approx(p.gamma_s / 2)
    assert p.epsilon == pytest.approx(p.gamma_s / 2)
    assert (p.kappa_s, p.kappa_r) == (0.5, 0.5)
    assert p.tau == pytest.approx(1e-6 * (p.ra + p.gamma))
    q = params_for_start(TWO, 0.0, None, {"epsilon": 0.1, "kappa_r": 2.0}, (-10.0, 0.0, 0.0))
    assert q.rs == pytest.approx(min(0.1, 0.2 * min(1.5, 4.0)))
    assert (q.epsilon, q.kappa_r) == (0.1, 2.0)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"gamma": 5.0}, "gamma"),
        ({"gamma": -0.1}, "gamma"),
        ({"gamma": 0.3, "gamma_s": 0.3}, "gamma_s"),
        ({"gamma": 0.3, "gamma_s": 0.2, "gamma_a": 0.25}, "gamma_a"),
        ({"gamma": 0.4, "epsilon": 0.11}, "epsilon"),  # ε̄ = γs/2 = 0.1
        ({"epsilon": 0.0}, "epsilon"),
        ({"kappa_s": 0.0}, "kappa_s"),
        ({"kappa_r": "fast"}, "kappa_r"),
        ({"kappa": 1.0}, "kappa"),  # chapter 3's key is unknown here
        ({"max_jumps": 0}, "max_jumps"),
        ({"dwell_time": -1.0}, "dwell_time"),
    ],
)
def test_bad_parameters_name_their_key(overrides: dict[str, object], key: str) -> None:
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, overrides, (-10.0, 0.0, 0.0))
    assert e.value.key == key


def test_a_too_large_epsilon_is_refused_with_the_reason() -> None:
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, {"gamma": 0.4, "epsilon": 0.5}, (-10.0, 0.0, 0.0))
    assert "ε̄" in e.value.rule and "γs/2" in e.value.rule and "ER^h" in e.value.rule


def test_world_rules() -> None:
    close = World((Sphere((-5.0, 0.0, 0.0), 1.0), Sphere((-5.0, 2.5, 0.0), 1.0)))
    with pytest.raises(ParameterError) as e:
        params_for_start(close, 0.3, 0.1, {}, (-10.0, 0.0, 0.0))  # 0.5 apart < 2r
    assert e.value.key == "obstacles" and "Assumption 5.1" in e.value.rule
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, {}, (-3.8, 0.0, 0.0))  # 0.2 from the ball < ra
    assert e.value.key == "robot.start"
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, {}, (-10.0, 0.0))
    assert e.value.key == "robot.start"
    with pytest.raises(ParameterError) as e:
        params_for_start(World((Sphere((1.2, 0.0, 0.0), 1.0),)), 0.3, 0.1, {}, (9.0, 0, 0))
    assert e.value.key == "target"
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 5.0, {}, (-10.0, 0.0, 0.0))
    assert e.value.key == "safety_margin"
    from hybridnav.geometry import Disk

    with pytest.raises(ParameterError) as e:
        params_for_start(World((Disk((-5.0, 0.0), 1.0),)), 0.3, 0.1, {}, (-10.0, 0.0))
    assert e.value.key == "dimension"


def test_bounded_workspace_counts_in_r_bar_and_the_start() -> None:
    ws = Workspace3D(Box3D((-10.0, -3.0, -3.0), (3.0, 3.0, 3.0)))
    world = World((Sphere((-5.0, 0.0, 0.0), 1.0),), ws)
    assert world.r_bar == pytest.approx(2.0)  # the ball is 2 from four walls
    assert world.rs_bar(0.3) == pytest.approx(min(1.0 - 0.3, 3.0 - 0.3))
    with pytest.raises(ParameterError) as e:
        params_for_start(world, 0.3, 0.1, {}, (-9.8, 0.0, 0.0))  # 0.2 from the wall
    assert e.value.key == "robot.start"
    p = params_for_start(world, 0.3, 0.1, {}, (-9.0, 0.5, 0.0))
    assert p.gamma < world.rs_bar(0.3) - 0.1


def test_sphere_family_refuses_other_shapes_and_bounds_epsilon_at_deep_starts() -> None:
    mixed = World((Sphere((-5.0, 0.0, 0.0), 1.0), Box3D((3.0, 3.0, 3.0), (4.0, 4.0, 4.0))))
    with pytest.raises(ParameterError) as e:
        sphere_params_for_start(mixed, 0.3, 0.1, {}, (-10.0, 0.0, 0.0))
    assert e.value.key == "obstacles[1]" and "sphere" in e.value.rule
    # from outside the landing layer ε̄ = γs/2
    p = sphere_params_for_start(WORLD, 0.3, 0.1, {"gamma": 0.4}, (-10.0, 0.0, 0.0))
    assert p.epsilon == pytest.approx(0.1)
    # a tiny ball far from the target, a start just off it in J_0: ε̄ = f + 2ϱ(x(0)),
    # f = √(D² − R²) − (D − R) with D = 5, R = ri + ra
    tiny = World((Sphere((-5.0, 0.0, 0.0), 0.01),))
    x0 = (-5.0 - 0.01 - 0.1 - 0.001, 0.0, 0.0)
    p = sphere_params_for_start(tiny, 0.0, 0.1, {"gamma": 2.0}, x0)
    R = 0.11
    f = math.sqrt(25.0 - R * R) - (5.0 - R)
    assert p.epsilon == pytest.approx(f + 2 * 0.001)
    assert p.epsilon < 0.5 * p.gamma_s
    with pytest.raises(ParameterError) as e:
        sphere_params_for_start(tiny, 0.0, 0.1, {"gamma": 2.0, "epsilon": 0.2}, x0)
    assert e.value.key == "epsilon"


def test_solver_config_suits_the_layers() -> None:
    cfg = solver_config(PARAMS, 50.0, 0.05)
    assert cfg.max_displacement == pytest.approx(0.25 * PARAMS.gamma_a)
    assert cfg.event_tolerance == pytest.approx(1e-6 * PARAMS.gamma_a)
    assert cfg.dwell_time == 0.05


def test_check_report_lists_the_derived_quantities() -> None:
    rep = family("hybrid_convex_3d").check_report(TWO, 0.3, 0.1, {}, [(-10.0, 0.0, 0.0)])
    assert rep["controller"] == "hybrid_convex_3d"
    assert rep["rs_bar"] == pytest.approx(1.2)
    assert rep["values"]["epsilon"] == pytest.approx(0.5 * rep["values"]["gamma_s"])
    assert rep["ranges"]["epsilon"][1] == pytest.approx(rep["values"]["epsilon"])
    rep = family("hybrid_sphere_3d").check_report(TWO, 0.3, 0.1, {}, [(-10.0, 0.0, 0.0)])
    assert rep["controller"] == "hybrid_sphere_3d"


@pytest.mark.parametrize("name", ["hybrid_convex_3d", "hybrid_sphere_3d"])
def test_the_families_run_through_the_generic_runner(name: str) -> None:
    fam = family(name)
    start = (-10.0, 0.3, 0.2)
    p = fam.params_for_start(TWO, 0.3, 0.1, {}, start)
    run = run_family_start(fam, TWO, p, start, t_max=100.0, dt=0.05, perception=PER)
    assert isinstance(fam.make_controller(p), HybridConvex3D)
    assert run.status == "reached" and run.jumps == 2
    assert run.min_clearance >= p.rs - 1e-6
    fam.sampled_data_check(p, TWO, [start], 50.0, None)
    with pytest.raises(ParameterError) as e:
        fam.sampled_data_check(p, TWO, [start], 2.0, None)
    assert e.value.key == "simulation.control_rate"
