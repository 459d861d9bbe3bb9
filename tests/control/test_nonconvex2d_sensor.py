"""Chapter 4 from a sensor: the band keeping, Algorithm 4's exit and the reviewer's cases.

The unit tests pin the two rules of the module docstring of
:mod:`hybridnav.control.nonconvex2d` (the centred λ of (4.46) for the single integrator,
``band_exit``); the regression runs are the cases found on main:

- the U-trap from a LiDAR at σ = 10 mm, 10 Hz, 0.99 m/s (the loader's largest speed is
  1 m/s there): the held tangent steps drifted out of the band round the U's corners,
  the robot left through "left the band" without the ε progress and re-landed farther
  from the target (‖h₂‖ = 5.29 > ‖h₁‖ = 2.65), and three of the four starts ended below
  rs (down to rs − 54 mm); clean from the map and without noise at low speed.
"""

from __future__ import annotations

import itertools
import math
from importlib.resources import files

import numpy as np
import pytest
import yaml

from hybridnav.control.nonconvex2d import (
    HybridNonconvex2D,
    NonconvexState,
    band_keeping_lambda,
    band_keeping_vector,
    params_for_start,
)
from hybridnav.control.registry import family
from hybridnav.control.unicycle import band_lambda
from hybridnav.errors import ParameterError
from hybridnav.geometry import Polygon
from hybridnav.perception.base import Observation
from hybridnav.runner import RunResult, run_scenario
from hybridnav.scenario import parse_scenario
from hybridnav.world import World

U = Polygon(
    [
        (-5, -2.5),
        (-1.5, -2.5),
        (-1.5, 2.5),
        (-5, 2.5),
        (-5, 1.8),
        (-2.2, 1.8),
        (-2.2, -1.8),
        (-5, -1.8),
    ]
)
WORLD = World((U,))
OVERRIDES = {"alpha": 0.8, "gamma": 0.2, "gamma_s": 0.1, "epsilon": 0.1}


@pytest.mark.parametrize("gamma", [0.05, 0.2, 0.8])
def test_centred_lambda_is_4_46_when_gamma_s_is_half_gamma(gamma: float) -> None:
    for rho in np.linspace(-0.5 * gamma, 1.5 * gamma, 81):
        assert band_keeping_lambda(float(rho), gamma, 0.5 * gamma) == pytest.approx(
            band_lambda(float(rho), gamma), abs=1e-12
        )


@pytest.mark.parametrize(("gamma", "gamma_s"), [(0.16, 0.12), (0.2, 0.02), (0.3, 0.15)])
def test_centred_lambda_vanishes_around_the_landing_level(gamma: float, gamma_s: float) -> None:
    lam = [band_keeping_lambda(float(r), gamma, gamma_s) for r in np.linspace(-1, 2, 301) * gamma]
    assert max(lam) == 1.0 and min(lam) == -1.0
    assert all(a >= b for a, b in itertools.pairwise(lam))  # non-increasing in ϱ
    for rho in (0.5 * gamma_s, gamma_s, gamma_s + 0.5 * (gamma - gamma_s)):
        assert band_keeping_lambda(rho, gamma, gamma_s) == 0.0
    assert band_keeping_lambda(0.0, gamma, gamma_s) == 1.0
    assert band_keeping_lambda(gamma, gamma_s=gamma_s, gamma=gamma) == -1.0


def test_avoidance_flow_is_v_at_the_landing_level_and_restoring_off_it() -> None:
    p = params_for_start(WORLD, 0.3, 0.1, OVERRIDES, (-8.0, 0.0))
    ctrl = HybridNonconvex2D(p)
    q = NonconvexState(1, (-8.0, 0.0))
    x = np.array([-6.0, 0.5])
    for rho in (p.gamma_s, 0.5 * p.gamma_s + 1e-9, p.gamma_s + 0.5 * (p.gamma - p.gamma_s)):
        o = Observation(p.ra + rho, 0, -6.0 - p.ra - rho, 0.5, 1, 0.0)  # Π straight to −x
        k = p.kappa_r
        v = ctrl.rotational_vector(-6.0, 0.5, 1, o)
        assert ctrl.flow(x, q, o) == (k * v[0], k * v[1])  # bit for bit: the map path
    for rho, sign in ((0.2 * p.gamma_s, 1.0), (0.95 * p.gamma, -1.0), (2.0 * p.gamma, -1.0)):
        o = Observation(p.ra + rho, 0, -6.0 - p.ra - rho, 0.5, 1, 0.0)
        u = ctrl.flow(x, q, o)
        assert math.hypot(*u) == pytest.approx(p.kappa_r)  # v_d is normalised
        assert sign * u[0] > 0.0  # f = +x: away from the obstacle near ra, back in near γ
    lam = 0.5
    o = Observation(p.ra, 0, -6.0 - p.ra, 0.5, 1, 0.0)
    v = band_keeping_vector(-6.0, 0.5, 1, o, lam)
    assert math.hypot(*v) == pytest.approx(1.0)
    assert band_keeping_vector(-6.0, 0.5, 1, o._replace(px=-6.0, py=0.5), lam) == (0.0, 0.0)


def test_band_exit_alpha_keeps_avoidance_out_to_ra_plus_alpha() -> None:
    fam = family("hybrid_nonconvex_2d")
    assert fam.overrides_for({}, "lidar", 0.01)["band_exit"] == "alpha"
    assert "band_exit" not in fam.overrides_for({}, "map", 0.0)
    gam = params_for_start(WORLD, 0.3, 0.1, OVERRIDES, (-8.0, 0.0))
    alp = params_for_start(WORLD, 0.3, 0.1, {**OVERRIDES, "band_exit": "alpha"}, (-8.0, 0.0))
    assert gam.band_exit == "gamma" and alp.band_exit == "alpha"
    q = NonconvexState(1, (-6.0, 0.5))  # h = x: no exit with progress
    x = np.array([-6.0, 0.5])
    for d, jumps_gamma, jumps_alpha in (
        (gam.ra + gam.gamma_s, False, False),
        (gam.ra + 0.5 * (gam.gamma + gam.alpha), True, False),
        (gam.ra + gam.alpha, True, True),
    ):
        o = Observation(d, 0, -6.0 - d, 0.5, 1, 0.0)
        for p, jumps in ((gam, jumps_gamma), (alp, jumps_alpha)):
            c = HybridNonconvex2D(p)
            assert c.in_jump_set(x, q, o) is jumps, (p.band_exit, d)
            edge = p.ra + (p.alpha if p.band_exit == "alpha" else p.gamma)
            assert c.in_flow_set(x, q, o) is (d <= edge), (p.band_exit, d)
    with pytest.raises(ParameterError) as e:
        params_for_start(WORLD, 0.3, 0.1, {**OVERRIDES, "band_exit": "beta"}, (-8.0, 0.0))
    assert e.value.key == "band_exit"


def _u_trap_from_lidar() -> list[RunResult]:
    text = files("hybridnav.scenarios").joinpath("u-trap.yaml").read_text()
    d = yaml.safe_load(text)
    d["sensing"] = {
        "type": "lidar",
        "range": 3.0,
        "resolution_deg": 1.0,
        "noise_std": 0.01,
        "seed": 0,
    }
    d["simulation"].update({"control_rate": 10.0, "t_max": 120.0})
    # the loader accepts below (γs − ℓ)·10 Hz = 0.911 m/s: the layer rule min(γs, γ − γs)
    # less the corner allowance ℓ(ra + γs) of 1° beams at the U's 90° corners
    d["robot"]["max_speed"] = 0.9
    return list(run_scenario(parse_scenario(yaml.safe_dump(d), "u-trap-lidar.yaml")).runs)


def test_u_trap_from_a_noisy_lidar_at_10_hz_keeps_theorem_4_1() -> None:
    for run in _u_trap_from_lidar():
        p = run.params
        assert run.status == "reached", run.start
        assert run.min_clearance >= p.rs - 1e-3, (run.start, run.min_clearance)
        hits = [math.hypot(*e.q_after.hit_point) for e in run.arc.jumps if e.q_before.m == 0]
        for h0, h1 in itertools.pairwise(hits):
            assert h1 <= h0 - p.epsilon + 1e-6, (run.start, hits)
        for e in run.arc.jumps:  # every exit is one with ε progress (no "left the band")
            if e.q_before.m != 0:
                xn = math.hypot(float(e.x[0]), float(e.x[1]))
                assert xn <= math.hypot(*e.q_before.hit_point) - p.epsilon + 1e-9, run.start
