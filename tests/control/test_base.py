"""The controller protocol (control/base.py) holds for every built-in family."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from hybridnav.assembly import assemble, map_perception
from hybridnav.control.base import HybridController
from hybridnav.control.registry import BUILT_IN, ENTRY_POINT_GROUP, family, load_reference
from hybridnav.control.unicycle import UnicycleController, UnicycleParams
from hybridnav.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]

SCENARIO_OF = {
    "hybrid_convex_2d": "fig1-1-hybrid",
    "hybrid_nonconvex_2d": "fig4-16-map",
    "hybrid_convex_3d": "fig5-3",
    "hybrid_sphere_3d": "fig5-6",
    "apf": "fig1-1-apf",
    "navigation_function": "fig1-3-nf",
    "separating_hyperplane": "fig3-10-sh",
}
"""A shipped scenario of each built-in family."""


def test_every_built_in_family_has_a_scenario_here() -> None:
    assert set(SCENARIO_OF) == set(BUILT_IN)


def test_built_in_table_is_the_entry_points_of_pyproject() -> None:
    """BUILT_IN (a source tree without entry points) and pyproject.toml say the same."""
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    declared = meta["project"]["entry-points"][ENTRY_POINT_GROUP]
    assert declared == dict(BUILT_IN)
    for name, ref in BUILT_IN.items():
        assert load_reference(ref) is family(name)


def _manual_step(ctrl: HybridController, x: np.ndarray, q: object, obs: object) -> tuple:
    for _ in range(ctrl.max_consecutive_jumps):
        if not ctrl.in_jump_set(x, q, obs):
            break
        q = ctrl.jump(x, q, obs)
    return tuple(float(v) for v in ctrl.flow(x, q, obs)), q


@pytest.mark.parametrize("ctype", sorted(SCENARIO_OF))
def test_protocol(ctype: str) -> None:
    """One signature for every chapter: initial state, modes, mode states, one step."""
    sc = load_scenario(SCENARIO_OF[ctype])
    setup = assemble(sc, 0)
    fam = family(ctype)
    ctrl = setup.controller
    assert isinstance(ctrl, HybridController), type(ctrl)
    assert ctrl.dimension == fam.dimension == sc.dimension
    x0 = np.asarray(setup.start, dtype=float)
    q0 = ctrl.initial_state(x0)
    assert ctrl.mode(q0) == 0
    assert 0 in ctrl.modes
    for m in ctrl.modes:
        assert ctrl.mode(ctrl.mode_state(m, k=0, hit_point=x0)) == m
    hit = ctrl.hit_point(q0)
    assert hit is None or len(hit) == fam.dimension
    for name in ctrl.regions:
        assert isinstance(name, str)
    # step() is: observe once, jump while in J (at most max_consecutive_jumps), flow
    perception = map_perception(fam, sc.world, setup.params)
    rng = np.random.default_rng(7)
    checked = jumped = 0
    for _ in range(200):
        x = x0 * rng.uniform(0.0, 1.0) + rng.normal(0.0, 0.3, size=x0.shape)
        if sc.world.scene.clearance(*(float(v) for v in x)) < setup.params.ra:
            continue
        obs = perception.observe(x)
        for m in ctrl.modes:
            q = ctrl.mode_state(m, k=max(int(getattr(obs, "k", 0)), 0), hit_point=x0)
            u, q1 = ctrl.step(x, q, perception)
            u_ref, q_ref = _manual_step(ctrl, x, q, obs)
            assert tuple(float(v) for v in u) == u_ref
            assert q1 == q_ref
            checked += 1
            jumped += q_ref != q
    assert checked > 50
    assert jumped > 0 or len(ctrl.modes) == 1  # the jumps were exercised


def test_unicycle_drives_only_what_says_how() -> None:
    """The unicycle reads unicycle_tracking(): 3D controllers and baselines are refused."""
    for ctype in ("hybrid_convex_3d", "apf"):
        setup = assemble(load_scenario(SCENARIO_OF[ctype]), 0)
        with pytest.raises(TypeError, match="unicycle_tracking"):
            UnicycleController(setup.controller, UnicycleParams())
    for ctype, ch4 in (("hybrid_convex_2d", False), ("hybrid_nonconvex_2d", True)):
        setup = assemble(load_scenario(SCENARIO_OF[ctype]), 0)
        t = setup.controller.unicycle_tracking()
        assert t is not None and family(ctype).unicycle
        assert t.decisive_turn is ch4
        assert (t.progress_epsilon == setup.params.epsilon) if ch4 else t.progress_epsilon is None
        assert (t.band_speed == setup.params.kappa_r) if ch4 else t.band_speed is None
