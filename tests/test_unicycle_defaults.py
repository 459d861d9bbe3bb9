"""A unicycle's default layers pass the loader's rules whenever some layers do (issue 14).

The families' default γ and γs (γ from r̄s or α, γs = γ/2) ignore the robot; the
unicycle's layer rule (:func:`hybridnav.control.unicycle.unicycle_check`) can refuse them
where wider layers pass.  The loader then takes the first passing pair of
:data:`hybridnav.scenario.load.LAYER_FRACTIONS` (:func:`~hybridnav.scenario.load.unicycle_layers`).
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hybridnav.scenario.load as load
from hybridnav.errors import ScenarioError
from hybridnav.scenario import parse_scenario

CH3 = """name: unicycle-chapter-3
robot: {{radius: 0.105, start: [-4.0, 0.2], model: unicycle, max_speed: {vmax},
        max_turn_rate: {wmax}}}
obstacles:
  - disk: {{center: [-2.0, 0.0], radius: 0.5}}
  - disk: {{center: [-2.0, {sep}], radius: 0.5}}
controller: {{type: hybrid_convex_2d{keys}}}
simulation: {{t_max: 120.0}}
"""


def _load(text: str, search: bool = True) -> object:
    if search:
        return parse_scenario(text, "u.yaml")
    saved = load.unicycle_layers
    load.unicycle_layers = lambda *a, **k: None  # type: ignore[assignment]
    try:
        return parse_scenario(text, "u.yaml")
    finally:
        load.unicycle_layers = saved


def test_defaults_refused_today_pass_with_the_chosen_layers() -> None:
    """Fig.-4.20-like limits (ν 0.15 m/s, ω 2.84 rad/s) between two disks 1 m apart: the
    family's γs = 0.079 is refused ("too thin for the unicycle"); the loader picks layers
    that every rule accepts, keeps them in the scenario (check shows them) and the run
    reaches the target without touching anything."""
    text = CH3.format(vmax=0.15, wmax=2.84, sep=2.0, keys="")
    with pytest.raises(ScenarioError, match="gamma_s"):
        _load(text, search=False)
    sc = _load(text)
    p = sc.start_params[0]  # type: ignore[attr-defined]
    keys = dict(sc.controller_params)  # type: ignore[attr-defined]
    assert keys["gamma"] == pytest.approx(p.gamma) and keys["gamma_s"] == pytest.approx(p.gamma_s)
    assert p.gamma_s > 0.079 and p.gamma_s < p.gamma
    # the same file with those keys written out is accepted as it is
    given_keys = f", gamma: {keys['gamma']!r}, gamma_s: {keys['gamma_s']!r}"
    again = _load(CH3.format(vmax=0.15, wmax=2.84, sep=2.0, keys=given_keys), search=False)
    assert again.start_params[0].gamma_s == p.gamma_s  # type: ignore[attr-defined]
    from hybridnav.runner import run_scenario

    run = run_scenario(sc).runs[0]  # type: ignore[arg-type]
    assert run.reached and run.min_clearance > 0.0


def test_a_file_that_sets_the_layers_keeps_its_error() -> None:
    """Explicit keys are the user's: no search, the refusal names the key."""
    text = CH3.format(vmax=0.15, wmax=2.84, sep=2.0, keys=", gamma: 0.16, gamma_s: 0.08")
    with pytest.raises(ScenarioError, match="gamma_s"):
        _load(text)


GRID = sorted(set(load.LAYER_FRACTIONS[0]) | set(load.LAYER_FRACTIONS[1]))
"""The fractions the loader tries, each for γ and for γs: the property is that the
loader's search misses no passing pair among them (whatever order it tries them in)."""


@pytest.mark.slow
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    vmax=st.sampled_from((0.1, 0.15, 0.22, 0.3)),
    wmax=st.sampled_from((1.5, 2.0, 2.84)),
    sep=st.sampled_from((1.6, 2.0, 2.6, 3.2)),
)
def test_defaults_never_refused_when_explicit_layers_pass(
    vmax: float, wmax: float, sep: float
) -> None:
    """The property: if the loader refuses the defaults at γ or γs, no pair of a grid of
    explicit γ, γs (fractions of the bound hybridnav check reports) passes either."""
    text = CH3.format(vmax=vmax, wmax=wmax, sep=sep, keys="")
    try:
        _load(text)
        return
    except ScenarioError as e:
        if e.key not in ("controller.gamma", "controller.gamma_s"):
            return
    from hybridnav.cli.check import _check_report

    point = CH3.format(vmax=vmax, wmax=wmax, sep=sep, keys="").split("\n")
    point[1:3] = ["robot: {radius: 0.105, start: [-4.0, 0.2]}"]
    base = _load("\n".join(point))
    hi = float(_check_report(base)["ranges"]["gamma"][1])  # type: ignore[arg-type]
    for fg, fs in itertools.product(GRID, GRID):
        keys = f", gamma: {fg * hi!r}, gamma_s: {fs * fg * hi!r}"
        with pytest.raises(ScenarioError):
            _load(CH3.format(vmax=vmax, wmax=wmax, sep=sep, keys=keys))
