"""The unicycle mapping of §4.7.1: band-keeping field (4.44)–(4.46) and (4.47)–(4.48)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybridnav.control import nonconvex2d as nc
from hybridnav.control.unicycle import (
    TURTLEBOT3_BURGER_MAX_SPEED,
    TURTLEBOT3_BURGER_MAX_TURN_RATE,
    UnicycleController,
    UnicycleParams,
    approach_gate,
    band_keeping_field,
    band_lambda,
    flat_wall_extent,
    flat_wall_overshoot,
    progress_gate,
    sweep_max_cos,
    turn_in_depth,
    unicycle_check,
    velocity_mapping,
)
from hybridnav.errors import ParameterError
from hybridnav.geometry import Disk
from hybridnav.perception.base import Observation
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.robots import Unicycle
from hybridnav.world import World

BURGER = UnicycleParams()
angles = st.floats(-20.0, 20.0, allow_nan=False)
planar = st.tuples(st.floats(-5.0, 5.0), st.floats(-5.0, 5.0))
gains = st.floats(0.05, 5.0)


def wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def obs_at(x: tuple[float, float], p: tuple[float, float], d: float) -> Observation:
    return Observation(d, 0, p[0], p[1], 1, 0.0)


# -- parameters ---------------------------------------------------------------------------


def test_defaults_are_the_turtlebot3_burger() -> None:
    assert BURGER.max_speed == TURTLEBOT3_BURGER_MAX_SPEED == 0.15
    assert BURGER.max_turn_rate == TURTLEBOT3_BURGER_MAX_TURN_RATE == 2.84
    assert (BURGER.kappa_nu, BURGER.kappa_omega, BURGER.n) == (1.0, 1.0, 1)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("max_speed", 0.0),
        ("max_speed", -0.1),
        ("max_speed", math.inf),
        ("max_turn_rate", math.nan),
        ("kappa_nu", 0.0),
        ("kappa_omega", -1.0),
        ("n", 0),
        ("n", 1.5),
        ("n", True),
    ],
)
def test_bad_parameters_are_refused(key: str, value: object) -> None:
    with pytest.raises(ParameterError) as e:
        UnicycleParams(**{key: value})  # type: ignore[arg-type]
    assert e.value.key == key


def test_plant_is_4_43_with_saturation() -> None:
    plant = Unicycle(0.15, 2.84)
    assert plant.saturate((1.0, -9.0)).tolist() == [0.15, -2.84]
    assert plant.saturate((-0.1, 1.0)).tolist() == [0.0, 1.0]
    rhs = plant.rhs(np.array([1.0, 2.0, math.pi / 2]), np.array([0.1, 0.5]))
    assert rhs == pytest.approx([0.0, 0.1, 0.5])
    with pytest.raises(ValueError):
        Unicycle(0.0, 1.0)


# -- the velocity mapping (4.47)–(4.48) -------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(angles, planar, gains, gains, st.integers(1, 4))
def test_mapping_respects_the_bounds(
    theta: float, u: tuple[float, float], k_nu: float, k_w: float, n: int
) -> None:
    p = UnicycleParams(0.15, 2.84, k_nu, k_w, n)
    nu, w = velocity_mapping(theta, u, p)
    assert 0.0 <= nu <= p.max_speed
    assert abs(w) <= p.max_turn_rate


@settings(max_examples=300, deadline=None)
@given(angles, planar)
def test_mapping_is_4_47_4_48_and_turns_towards_theta_d(
    theta: float, u: tuple[float, float]
) -> None:
    speed = math.hypot(*u)
    nu, w = velocity_mapping(theta, u, BURGER)
    if speed == 0.0:
        assert (nu, w) == (0.0, 0.0)
        return
    theta_d = math.atan2(u[1], u[0])
    e = wrap(theta - theta_d)
    assert nu == pytest.approx(min(speed * math.cos(e / 2.0) ** 2, 0.15), abs=1e-12)
    assert w == pytest.approx(-2.84 * math.sin(e), abs=1e-12)
    if 1e-9 < abs(e) < math.pi - 1e-9:
        assert w * e < 0.0  # the heading error shrinks: θ̇ has the sign of θd − θ


def test_mapping_aligned_and_opposite() -> None:
    nu, w = velocity_mapping(0.3, (math.cos(0.3), math.sin(0.3)), BURGER)
    assert nu == 0.15 and w == pytest.approx(0.0, abs=1e-12)
    nu, w = velocity_mapping(0.0, (0.05, 0.0), BURGER)
    assert nu == pytest.approx(0.05)  # below νmax the speed is ‖u_mod‖
    nu, w = velocity_mapping(math.pi, (1.0, 0.0), BURGER)
    assert nu == pytest.approx(0.0, abs=1e-12) and w == pytest.approx(0.0, abs=1e-12)
    # the exponent n sharpens the slow-down: cos^{2n}
    p3 = UnicycleParams(n=3)
    nu1, _ = velocity_mapping(1.0, (0.1, 0.0), BURGER)
    nu3, _ = velocity_mapping(1.0, (0.1, 0.0), p3)
    assert nu3 == pytest.approx(0.1 * math.cos(0.5) ** 6) and nu3 < nu1


def test_heading_converges_to_theta_d() -> None:
    theta, theta_d = 2.5, -0.4
    u = (math.cos(theta_d), math.sin(theta_d))
    errors = []
    for _ in range(400):
        _, w = velocity_mapping(theta, u, BURGER)
        theta += 0.01 * w
        errors.append(abs(wrap(theta - theta_d)))
    assert all(b <= a for a, b in itertools.pairwise(errors))
    assert errors[-1] < 1e-3


# -- λ (4.46) and the band-keeping field (4.44)–(4.45) ----------------------------------------


@pytest.mark.parametrize("eta", [0.08, 0.16, 1.0])
def test_lambda_on_its_three_pieces(eta: float) -> None:
    q = eta / 4.0
    assert band_lambda(0.0, eta) == 1.0
    assert band_lambda(0.5 * q, eta) == pytest.approx(0.5)  # (0.25η − ϱ)/(0.25η)
    assert band_lambda(q, eta) == pytest.approx(0.0)
    for rho in np.linspace(q, 3 * q, 9):
        assert band_lambda(float(rho), eta) == pytest.approx(0.0, abs=1e-12)
    assert band_lambda(3.5 * q, eta) == pytest.approx(-0.5)  # (0.75η − ϱ)/(0.25η)
    assert band_lambda(eta, eta) == pytest.approx(-1.0)
    # clamped outside [0, η] (SPEC §2)
    assert band_lambda(-0.3, eta) == 1.0
    assert band_lambda(5.0 * eta, eta) == -1.0


def test_lambda_and_v_d_are_continuous_in_rho() -> None:
    gamma, ra = 0.16, 0.135
    rhos = np.linspace(-0.05, 0.25, 30_001)
    step = float(rhos[1] - rhos[0])
    lam = np.array([band_lambda(float(r), gamma) for r in rhos])
    assert np.max(np.abs(np.diff(lam))) <= 4.0 / gamma * step * (1 + 1e-9)  # Lipschitz 4/η
    x = (0.3, 0.4)
    p = (0.3, 0.4 - 1.0)  # f = (0, 1)
    v = np.array([band_keeping_field(x, obs_at(x, p, ra + float(r)), 1, gamma, ra) for r in rhos])
    assert np.max(np.linalg.norm(np.diff(v, axis=0), axis=1)) < 10.0 / gamma * step


@settings(max_examples=200, deadline=None)
@given(
    st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
    st.floats(0.0, 2.0 * math.pi),
    st.floats(-0.1, 0.3),
    st.sampled_from([1, -1]),
)
def test_v_d_is_unit_and_its_radial_part_has_the_sign_of_lambda(
    x: tuple[float, float], phi: float, rho: float, m: int
) -> None:
    gamma, ra = 0.16, 0.135
    f = (math.cos(phi), math.sin(phi))
    p = (x[0] - 0.5 * f[0], x[1] - 0.5 * f[1])
    v = band_keeping_field(x, obs_at(x, p, ra + rho), m, gamma, ra)
    assert math.hypot(*v) == pytest.approx(1.0)
    lam = band_lambda(rho, gamma)
    radial = v[0] * f[0] + v[1] * f[1]
    s = math.hypot(lam, 1.0 - lam * lam)
    assert radial == pytest.approx(lam / s, abs=1e-9)
    # the tangential part turns as m does: m = 1 clockwise, ν_1(f) = (f2, −f1)
    tangential = v[0] * f[1] - v[1] * f[0]
    assert tangential == pytest.approx(m * (1.0 - lam * lam) / s, abs=1e-9)


def test_v_d_reduces_to_4_11_f_and_minus_f() -> None:
    world = World((Disk((-2.0, 0.0), 0.5),))
    params = nc.params_for_start(world, 0.105, 0.03, {"alpha": 0.3}, (-3.0, 0.0))
    ctrl = nc.HybridNonconvex2D(params)
    per = ReshapedMapPerception(params.reshaped)
    gamma, ra = params.gamma, params.ra
    for x in [(-2.0, 0.5 + ra + 0.5 * gamma), (-2.0 - 0.5 - ra - 0.4 * gamma, 0.1)]:
        xa = np.array(x)
        obs = per.observe(xa)
        for m in (1, -1):
            vd = band_keeping_field(xa, obs, m, gamma, ra)
            assert vd == pytest.approx(ctrl.rotational_vector(x[0], x[1], m, obs))
    x = np.array([-2.0, 0.5 + ra + 0.01 * gamma])
    f = (0.0, 1.0)
    for rho, sign in [(0.0, 1.0), (-0.02, 1.0), (gamma, -1.0), (2 * gamma, -1.0)]:
        obs = obs_at((x[0], x[1]), (-2.0, 0.5), ra + rho)
        assert band_keeping_field(x, obs, 1, gamma, ra) == pytest.approx((sign * f[0], sign * f[1]))
    with pytest.raises(ValueError):
        band_keeping_field(x, obs, 0, gamma, ra)
    assert band_keeping_field(x, obs_at((0, 0), (x[0], x[1]), ra), 1, gamma, ra) == (0.0, 0.0)


# -- the controller --------------------------------------------------------------------------


def nonconvex_setup(overrides: dict[str, object] | None = None) -> tuple[object, object, object]:
    world = World((Disk((-1.0, 0.0), 0.3),))
    over: dict[str, object] = {"alpha": 0.3, "kappa_s": 1.0, "kappa_r": 1.0}
    over.update(overrides or {})
    params = nc.params_for_start(world, 0.105, 0.03, over, (-2.0, 0.0))
    return world, params, ReshapedMapPerception(params.reshaped)


def test_controller_drives_chapter_4_and_switches_at_the_band() -> None:
    _, params, per = nonconvex_setup()
    uc = UnicycleController(nc.HybridNonconvex2D(params), BURGER)  # type: ignore[arg-type]
    pose = np.array([-2.0, 0.0, 0.7])
    q = uc.initial_state(pose)
    assert q.m == 0 and q.hit_point == (-2.0, 0.0)
    (nu, w), q1 = uc.step(pose, q, per)  # type: ignore[arg-type]
    assert q1 == q
    expected = velocity_mapping(0.7, (2.0, 0.0), BURGER)  # u_mod = −κs x
    assert (nu, w) == pytest.approx(expected)
    # inside J_0: in front of the disk, at ϱ < γs
    ra = params.ra  # type: ignore[attr-defined]
    pose = np.array([-1.0 - 0.3 - ra - 0.5 * params.gamma_s, 0.0, 0.0])  # type: ignore[attr-defined]
    (nu, w), q2 = uc.step(pose, q, per)  # type: ignore[arg-type]
    assert q2.m == params.direction  # type: ignore[attr-defined]
    assert q2.hit_point == pytest.approx(tuple(pose[:2]))
    obs = per.observe(pose[:2])  # type: ignore[attr-defined]
    vd = band_keeping_field(pose[:2], obs, q2.m, params.gamma, ra)  # type: ignore[attr-defined]
    assert uc.u_mod(pose[:2], q2, obs) == pytest.approx(vd)  # κr = 1
    nu0, w0 = velocity_mapping(0.0, vd, BURGER)
    # head-on at ϱ = γs/2: the approach gate caps ν at (ϱ + τ)/T_h, ω is (4.48)
    f_angle = math.atan2(pose[1] - obs.py, pose[0] - obs.px)
    gated = approach_gate(nu0, w0, 0.0, f_angle, obs.d - ra, BURGER.approach_horizon)
    assert gated < nu0
    assert (nu, w) == pytest.approx((gated, w0))
    assert w > 0.0  # clockwise round a disk in front: v_d points up, the robot turns left


def test_controller_refuses_other_controllers_and_bad_poses() -> None:
    with pytest.raises(TypeError):
        UnicycleController(object(), BURGER)
    _, params, per = nonconvex_setup()
    uc = UnicycleController(nc.HybridNonconvex2D(params), BURGER)  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        uc.step(np.zeros(2), uc.initial_state(np.zeros(3)), per)  # type: ignore[arg-type]


def test_controller_drives_chapter_3() -> None:
    from hybridnav.control import convex2d

    world = World((Disk((-3.0, 0.0), 0.5),))
    params = convex2d.params_for_start(world, 0.105, 0.03, {}, (-5.0, 0.0))
    ctrl = convex2d.HybridConvex2D(params)
    uc = UnicycleController(ctrl, BURGER)
    from hybridnav.perception.map2d import MapPerception

    per = MapPerception(world)
    pose = np.array([-5.0, 0.0, 0.0])
    q = uc.initial_state(pose)
    (nu, w), _ = uc.step(pose, q, per)
    u = ctrl.flow(pose[:2], q, per.observe(pose[:2]))
    assert (nu, w) == pytest.approx(velocity_mapping(0.0, u, BURGER))


# -- how deep a landing overshoots --------------------------------------------------------------


def test_turn_in_depth_closed_forms() -> None:
    # ‖u_mod‖ ≫ νmax: ν = νmax over the whole turn, D = π νmax/(κω ωmax)
    assert turn_in_depth(BURGER) == pytest.approx(math.pi * 0.15 / 2.84, rel=1e-6)
    # ‖u_mod‖ = νmax, n = 1: D = νmax/ωmax ∫_0^π cos²(φ/2) dφ = νmax π/(2 ωmax)
    assert turn_in_depth(BURGER, speed=0.15) == pytest.approx(0.5 * math.pi * 0.15 / 2.84)
    assert turn_in_depth(BURGER, 5.0) == pytest.approx(turn_in_depth(BURGER) + 0.03)


def test_flat_wall_overshoot_grows_with_rate_and_gain() -> None:
    """The bare mapping (4.47)–(4.48), no approach gate."""

    def bare(gs: float, k: float, rate: float | None) -> float:
        return flat_wall_overshoot(BURGER, 0.16, gs, k, rate, gated=False)

    low = bare(0.12, 1.0, None)
    assert -turn_in_depth(BURGER, speed=1.0) + 0.12 <= low < 0.12  # λ only helps
    assert bare(0.12, 1.0, 5.0) < low
    assert bare(0.12, 0.15, None) > low
    assert bare(0.13, 1.0, None) > low


@pytest.mark.parametrize("rate", [None, 4.0, 5.0, 10.0])
@pytest.mark.parametrize(("gamma", "gamma_s", "kappa_r"), [(0.16, 0.12, 1.0), (0.08, 0.04, 1.0)])
def test_the_approach_gate_keeps_a_landing_outside_d_ra(
    rate: float | None, gamma: float, gamma_s: float, kappa_r: float
) -> None:
    """Gated, every landing heading stays above ϱ = −1 mm, where the bare mapping goes
    tens of millimetres deep; and the gate is idle at the landing level."""
    low, high = flat_wall_extent(BURGER, gamma, gamma_s, kappa_r, rate)
    bare = flat_wall_overshoot(BURGER, gamma, gamma_s, kappa_r, rate, gated=False)
    assert low > -1e-3 and low > bare
    assert high < gamma
    # at ϱ = γs, heading straight at the wall at νmax: no cap (γs + τ ≥ νmax T_h)
    assert approach_gate(0.15, 0.0, -0.5 * math.pi, 0.5 * math.pi, 0.12, 0.5) == 0.15


def test_approach_gate_sweeps_the_turn_and_stops_at_the_barrier() -> None:
    up = 0.5 * math.pi  # f points up: the wall is below
    # heading along the wall (a = 0) but turning down: the sweep sees the approach
    assert approach_gate(0.15, 0.0, 0.0, up, 0.01, 0.5) == 0.15
    assert approach_gate(0.15, -2.84, 0.0, up, 0.01, 0.5) < 0.15
    # heading away: no cap, even at ϱ < 0
    assert approach_gate(0.15, 0.0, up, up, -0.01, 0.5) == 0.15
    # at or below the barrier ϱ = −τ and facing the wall: turn in place
    assert approach_gate(0.15, 1.0, -up, up, -0.001, 0.5) == 0.0


def test_flat_wall_overshoot_bounds_a_closed_loop_landing() -> None:
    """A long straight wall, approached head-on: the run goes no deeper than predicted."""
    from hybridnav.control.registry import family
    from hybridnav.geometry import Box
    from hybridnav.runner import run_unicycle_start

    world = World((Box((-1.6, -3.0), (-1.2, 3.0)),))
    over = {"alpha": 0.3, "kappa_s": 1.0, "kappa_r": 1.0, "gamma": 0.15, "gamma_s": 0.07}
    start = (-2.5, 0.05)
    params = nc.params_for_start(world, 0.105, 0.03, over, start)
    predicted = flat_wall_overshoot(BURGER, 0.15, 0.07, 1.0, None)
    run = run_unicycle_start(
        family("hybrid_nonconvex_2d"), world, params, start, heading=0.0, t_max=20.0
    )
    assert len(run.arc.jumps) >= 1
    lowest_rho = float(np.min(run.arc.clearance)) + 0.105 - params.ra
    assert predicted - 2e-3 <= lowest_rho < 0.07


def test_unicycle_check_refuses_slow_rates_and_admits_gated_thin_layers() -> None:
    _, thin, _ = nonconvex_setup()  # γ = (α − ra)/2 = 0.0825, γs = 0.041
    unicycle_check(thin, BURGER, 5.0)  # the gate holds the turn above ϱ = −1 mm
    with pytest.raises(ParameterError) as e:
        unicycle_check(thin, BURGER, 3.0)  # period 0.33 s > T_h/2 = 0.25 s
    assert e.value.key == "simulation.control_rate" and "4 Hz" in e.value.rule
    _, wide, _ = nonconvex_setup({"gamma": 0.16, "gamma_s": 0.12})
    unicycle_check(wide, BURGER, 5.0)
    unicycle_check(wide, BURGER, None)
    # a band whose landing turn swings past γ (the map's exit, (4.21)) is refused
    with pytest.raises(ParameterError) as e:
        unicycle_check(
            nonconvex_setup({"gamma": 0.03, "gamma_s": 0.025, "kappa_r": 3.0})[1], BURGER, 5.0
        )
    assert e.value.key == "gamma" and "swings out" in e.value.rule


def test_step_scans_with_the_robot_heading() -> None:
    """A perception whose observe takes a heading (the simulated LiDAR) gets θ."""
    from hybridnav.perception.ring2d import RingScanPerception
    from hybridnav.perception.scan2d import SimulatedScanPerception
    from hybridnav.sensors.lidar2d import Lidar2D

    world, params, _ = nonconvex_setup()
    ring = RingScanPerception(params.r, params.rs, params.gamma)  # type: ignore[attr-defined]
    lidar = Lidar2D(range=1.0, resolution_deg=1.0)
    per = SimulatedScanPerception(world, lidar, ring, np.random.default_rng(0))  # type: ignore[arg-type]
    uc = UnicycleController(nc.HybridNonconvex2D(params), BURGER)  # type: ignore[arg-type]
    pose = np.array([-1.6, 0.1, 0.8])
    uc.step(pose, uc.initial_state(pose), per)
    assert per.last_scan is not None
    turned = lidar.scan(world.scene, pose[:2], heading=0.8)  # noise-free: deterministic
    straight = lidar.scan(world.scene, pose[:2], heading=0.0)
    assert np.array_equal(per.last_scan.ranges, turned.ranges)
    assert not np.array_equal(per.last_scan.ranges, straight.ranges)


# -- band keeping in closed loop (4.44)–(4.48) -------------------------------------------------


def circulate_disk(
    radius: float, rho0: float, m: int, rate: float | None, laps: float = 1.5
) -> np.ndarray:
    """ϱ(t) of a Burger circling a disk of ``radius`` at the origin under v_d (4.44) and
    (4.47)–(4.48), the plant (4.43) by Euler at 5 ms, commands held for 1/rate (None:
    updated every step); it starts at ϱ = rho0 facing θd, and stops after ``laps`` turns."""
    gamma, ra, dt = 0.16, 0.135, 0.005

    def obs(x: np.ndarray) -> Observation:
        n = float(np.hypot(x[0], x[1]))
        return Observation(n - radius, 0, radius * x[0] / n, radius * x[1] / n, 1, 0.0)

    x = np.array([radius + ra + rho0, 0.0])
    v = band_keeping_field(x, obs(x), m, gamma, ra)
    th = math.atan2(v[1], v[0])
    hold = 1 if rate is None else round(1.0 / (rate * dt))
    turned, prev, k = 0.0, 0.0, 0
    nu = w = 0.0
    rhos = []
    while turned < laps * 2.0 * math.pi:
        if k % hold == 0:
            nu, w = velocity_mapping(th, band_keeping_field(x, obs(x), m, gamma, ra), BURGER)
        x = x + dt * nu * np.array([math.cos(th), math.sin(th)])
        th += dt * w
        a = math.atan2(x[1], x[0])
        turned += abs(wrap(a - prev))
        prev = a
        rhos.append(float(np.hypot(x[0], x[1])) - radius - ra)
        k += 1
        assert k < 100_000, "the robot stopped circling"
    return np.array(rhos)


@pytest.mark.parametrize("radius", [0.1, 1.0])
@pytest.mark.parametrize("rho0", [0.0, 0.15])
@pytest.mark.parametrize("rate", [None, 5.0])
@pytest.mark.parametrize("m", [1, -1])
def test_band_keeping_holds_the_robot_between_the_quarter_levels(
    radius: float, rho0: float, rate: float | None, m: int
) -> None:
    """§4.7.1: λ (4.46) steers the unicycle back from both edges of the band — ϱ never
    leaves [min(ϱ0, γ/4), max(ϱ0, 3γ/4) + 1 cm] and after the first lap it stays in the
    λ = 0 zone [γ/4, 3γ/4] up to 1 cm outward (the robot drifts out on a curved path
    until λ < 0 balances it).  Without λ, with its sign flipped or with η̄ doubled the
    robot leaves the band γ = 0.16 (measured: ϱ reaches 0.24 to 150)."""
    gamma = 0.16
    rho = circulate_disk(radius, rho0, m, rate)
    assert rho.min() >= min(rho0, 0.25 * gamma) - 1e-3
    assert rho.max() <= max(rho0, 0.75 * gamma + 0.01)
    settled = rho[len(rho) * 2 // 3 :]
    assert settled.min() >= 0.25 * gamma - 1e-3
    assert settled.max() <= 0.75 * gamma + 0.01


# -- the reviewer's cases: starts in and next to the band, heading at the wall -------------


def _fig_4_20_start(start: tuple[float, float], heading_deg: float) -> str:
    """The Fig. 4.20 settings (rs 0.03, α 0.3, γ 0.16, γs 0.12, ε 0.12, gains 1, LiDAR
    1 m at 1°, σ = 10 mm, 5 Hz) in front of a long wall 0.8 m above the target."""
    import yaml

    return yaml.safe_dump(
        {
            "robot": {
                "radius": 0.105,
                "start": list(start),
                "model": "unicycle",
                "heading_deg": heading_deg,
            },
            "obstacles": [{"polygon": [[-2.0, 0.8], [0.5, 0.8], [0.5, 1.0], [-2.0, 1.0]]}],
            "controller": {
                "type": "hybrid_nonconvex_2d",
                "safety_margin": 0.03,
                "alpha": 0.3,
                "gamma": 0.16,
                "gamma_s": 0.12,
                "epsilon": 0.12,
                "kappa_s": 1.0,
                "kappa_r": 1.0,
            },
            "sensing": {"type": "lidar", "range": 1.0, "resolution_deg": 1.0, "noise_std": 0.01},
            "simulation": {"t_max": 120.0, "control_rate": 5.0},
        }
    )


@pytest.mark.parametrize(
    ("start", "heading_deg"),
    [
        ((-1.0, 0.8 - 0.136), 90.0),  # 1 mm outside D_ra, move-to-target, facing the wall
        ((-1.0, 1.0 + 0.136), -60.0),  # 1 mm outside D_ra in J_0: avoidance from t = 0
        ((-1.5, 0.8 - 0.2), 100.0),  # in the band, 65 mm out, facing the wall
    ],
)
def test_a_start_next_to_the_wall_facing_it_keeps_its_clearance(
    start: tuple[float, float], heading_deg: float
) -> None:
    """Accepted by the loader; without the approach gate these went 30, 26 and 3.5 mm
    inside rs (the first one a collision)."""
    from hybridnav.runner import run_scenario
    from hybridnav.scenario import parse_scenario

    (run,) = run_scenario(parse_scenario(_fig_4_20_start(start, heading_deg))).runs
    assert run.status == "reached"
    assert run.min_clearance >= 0.03 - 1e-3, run.min_clearance


def test_decisive_turn_leaves_the_equilibrium_of_4_48() -> None:
    """Facing exactly away from θd, (4.48) gives ω = 0 (and (4.47) ν = 0): the robot
    would stand still; chapter 4's decisive turn turns at ωmax, (4.48) elsewhere."""
    nu, w = velocity_mapping(math.pi, (1.0, 0.0), BURGER)
    assert nu == pytest.approx(0.0, abs=1e-15) and w == pytest.approx(0.0, abs=1e-12)
    nu, w = velocity_mapping(math.pi, (1.0, 0.0), BURGER, decisive_turn=True)
    assert abs(w) == pytest.approx(TURTLEBOT3_BURGER_MAX_TURN_RATE)
    for e in (0.3, 1.2, -1.5):  # within 90°: (4.48) unchanged
        assert velocity_mapping(e, (1.0, 0.0), BURGER, True) == velocity_mapping(
            e, (1.0, 0.0), BURGER
        )
    for e in (2.0, -2.5):  # beyond 90°: full rate, towards θd
        w = velocity_mapping(e, (1.0, 0.0), BURGER, True)[1]
        assert w == pytest.approx(-math.copysign(TURTLEBOT3_BURGER_MAX_TURN_RATE, e))


# -- the tangent tie and the progress gate (cert-ch4-lidar-unicycle, 10,000 worlds) ----------


def test_approach_gate_caps_the_closing_rate_not_a_tangent_heading() -> None:
    """Below the barrier a heading whose approach component is a rounding error moves on
    (the stalled run had a = 1.2e-15 at ϱ = −0.73 mm); a real approach is still stopped."""
    up = 0.5 * math.pi  # f points up: the wall is below
    for a in (1e-15, 1e-12, 1e-10):
        theta = -math.asin(a)  # along the wall, tilted down by a
        assert sweep_max_cos(theta, 0.0, -up) == pytest.approx(a, rel=1e-6)
        assert approach_gate(0.15, 0.0, theta, up, -7.3e-4, 0.5) == 0.15
    assert approach_gate(0.15, 0.0, -math.asin(1e-3), up, -7.3e-4, 0.5) == 0.0
    assert approach_gate(0.15, 0.0, -math.asin(0.1), up, 1e-3, 0.5) == pytest.approx(0.03)


def test_a_tangent_straight_path_below_the_barrier_is_not_a_standstill() -> None:
    """The stalled run of cert-ch4-lidar-unicycle (world 5507), reduced: move-to-target,
    heading along −x (ω ≈ 0), the observed closest point abeam and a hair behind (no
    landing: xᵀ(x − Π) < 0), the observed ϱ = −0.73 mm below the barrier −τ, and a heading
    a hair towards Π.  The gate gave ν = 0, so the pose, and with it the scan, stayed
    the same for ever (stalled after 10 s); the radial closing rate is ν·1e-12."""
    _, params, _ = nonconvex_setup()
    uc = UnicycleController(nc.HybridNonconvex2D(params), BURGER)  # type: ignore[arg-type]
    ra = params.ra  # type: ignore[attr-defined]
    x = np.array([1.48106228, 0.91819043])
    xn = float(np.linalg.norm(x))
    t_d = math.atan2(-x[1], -x[0])
    d = ra - 7.3e-4
    # Π abeam of the path, 1e-13 rad behind; the heading turned 1e-12 rad towards it
    side = t_d - 0.5 * math.pi - 1e-13
    px, py = x[0] + d * math.cos(side), x[1] + d * math.sin(side)
    obs = Observation(d, 0, px, py, 1, d)
    q = nc.NonconvexState(0, (3.0, 0.0))  # move-to-target, h far behind: no progress cap
    pose = np.array([x[0], x[1], t_d - 1e-12])
    assert float(x @ (x - np.array([px, py]))) < 0.0  # exit region: no landing
    assert not uc.controller.in_jump_set(x, q, obs)
    nu, w = uc.command(pose, q, obs)
    assert abs(w) < 1e-10
    assert nu == pytest.approx(min(BURGER.max_speed, 2.0 * xn * math.cos(1e-12)))


def test_progress_gate_keeps_x_inside_the_exit_level() -> None:
    """ν·b + ν²T_h/(4‖x‖) ≤ (room + τ)/T_h; idle before the first ε of progress."""
    x = (2.0, 0.0)  # the target is to the left: facing left is towards it
    eps, th = 0.12, 0.5
    h = 2.0 + eps + 0.005  # room 5 mm
    assert progress_gate(0.15, 0.0, math.pi, x, h, eps, th) == 0.15  # heading at the target
    assert progress_gate(0.15, 0.0, 0.0, x, 2.0, eps, th) == 0.15  # room −ε: the start
    away = progress_gate(0.15, 0.0, 0.0, x, h, eps, th)  # straight away
    assert 0.0 < away < 0.15
    # the bound it keeps, with ν held for T_h/2: ‖x‖ grows by at most (room + τ)/2
    s = away * 0.5 * th
    assert math.hypot(2.0 + s, 0.0) - 2.0 <= 0.5 * (0.005 + 1e-7) + 1e-15
    sideways = progress_gate(0.15, 0.0, 0.5 * math.pi, x, 2.0 + eps, eps, th)  # room 0
    assert sideways == pytest.approx(math.sqrt(1e-7 / 0.5 / (0.25 * 0.5 / 2.0)))  # √(R/c)
    assert progress_gate(0.15, 0.0, 0.0, x, 2.0 + eps - 1e-7, eps, th) < 1e-12  # at −τ
    # 108° from x: inwards; turning outwards, the sweep's worst heading (67°) counts
    assert progress_gate(0.15, 0.0, 0.6 * math.pi, x, h, eps, th) == 0.15
    assert progress_gate(0.15, -2.84, 0.6 * math.pi, x, h, eps, th) < 0.15


def _exit_run(rate: float | None, heading_off_deg: float, room: float) -> tuple[object, float]:
    """Move-to-target right after an exit with ‖x‖ = ‖h‖ − ε − room, facing away from the
    target by ``heading_off_deg``; the Burger, the map perception, 20 s."""
    from hybridnav.closed_loop import UnicycleClosedLoop
    from hybridnav.control.registry import family
    from hybridnav.hybrid.solver import simulate

    world = World((Disk((-3.0, 3.0), 0.3),))
    start = (2.0, 0.5)
    over = {"alpha": 0.3, "kappa_s": 1.0, "kappa_r": 1.0, "gamma": 0.16, "gamma_s": 0.12}
    params = nc.params_for_start(world, 0.105, 0.03, over, start)
    fam = family("hybrid_nonconvex_2d")
    uc = UnicycleController(fam.make_controller(params), BURGER)
    per = ReshapedMapPerception(params.reshaped)
    system = UnicycleClosedLoop(uc, per, Unicycle(BURGER.max_speed, BURGER.max_turn_rate))
    xn = math.hypot(*start)
    h_norm = xn + params.epsilon + room
    q0 = nc.NonconvexState(0, (0.0, h_norm))
    theta = math.atan2(-start[1], -start[0]) + math.radians(heading_off_deg)
    cfg = fam.solver_config(params, 20.0, 0.01)
    if rate is not None:
        from dataclasses import replace

        cfg = replace(cfg, control_period=1.0 / rate)

    def monitor(pose: np.ndarray) -> tuple[float, str | None]:
        return 1.0, "reached" if math.hypot(pose[0], pose[1]) <= 0.05 else None

    sol = simulate(system, np.array([start[0], start[1], theta]), q0, cfg, monitor)
    return sol, h_norm - params.epsilon


@pytest.mark.parametrize("rate", [5.0, None])
@pytest.mark.parametrize("heading_off_deg", [135.0, -120.0, 179.0])
def test_move_to_target_after_an_exit_keeps_the_hit_point_decrease(
    rate: float | None, heading_off_deg: float
) -> None:
    """The hit-point decrease of cert-ch4-lidar-unicycle (world 2964: ‖h₂‖ = 2.0098 against
    ‖h₁‖ − ε = 2.0086), reduced: after an exit with 5 mm to spare, facing away from the
    target, the unicycle moves along its heading while it turns (up to νmax/ωmax =
    53 mm outwards), so a landing on the way would record a hit point above ‖h‖ − ε.
    With the progress gate ‖x‖ stays ≤ ‖h‖ − ε + τ at every sample, and it arrives."""
    sol, level = _exit_run(rate, heading_off_deg, 0.005)
    norms = np.hypot(sol.arc.x[:, 0], sol.arc.x[:, 1])
    assert float(np.max(norms)) <= level + 1e-7 + 1e-12, float(np.max(norms)) - level
    assert sol.status == "reached"
