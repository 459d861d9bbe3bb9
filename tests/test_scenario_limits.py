"""Regression tests of issue 11's bad-input failures: each input, once a traceback, a hang
or a silently wrong run, is now refused at load with the key and a rule in our words
(``hybridnav check`` and ``hybridnav run`` exit 2), or loads as it should.

Each reproducer is a small file written from the issue's description: a shipped scenario
with one value changed.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from hybridnav import cli
from hybridnav.errors import ScenarioError
from hybridnav.scenario import (
    MAX_BEAMS,
    MAX_STEPS,
    SensingSpec,
    SimulationSpec,
    load_scenario,
    parse_scenario,
    shipped_scenario_path,
)

Doc = dict[str, Any]


def shipped(name: str) -> Doc:
    path = shipped_scenario_path(name)
    assert path is not None
    doc: Doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    return doc


def changed(name: str, edit: Callable[[Doc], None]) -> str:
    """The shipped scenario's YAML with ``edit`` applied."""
    doc = copy.deepcopy(shipped(name))
    edit(doc)
    return yaml.safe_dump(doc, sort_keys=False)


def refusal(text: str) -> ScenarioError:
    t0 = time.perf_counter()
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "bad.yaml")
    assert time.perf_counter() - t0 < 10.0
    return info.value


def exits_2(tmp_path: Path, text: str, capsys: pytest.CaptureFixture[str], key: str) -> None:
    """``hybridnav check`` and ``hybridnav run`` both exit 2 naming ``key``, no traceback."""
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    for command in ("check", "run"):
        assert cli.main([command, str(path)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("hybridnav: error: ") and f": {key}: " in err, err
        assert "Traceback" not in err


def set_in(*path: Any, value: Any) -> Callable[[Doc], None]:
    def edit(doc: Doc) -> None:
        cur = doc
        for p in path[:-1]:
            cur = cur[p]
        cur[path[-1]] = value

    return edit


# ---------------------------------------------------------------- LiDAR resolution


@pytest.mark.parametrize(
    ("resolution", "key", "words"),
    [
        (360.0, "sensing.resolution_deg", "fewer than 2 beams"),  # was a ValueError in run
        (1e-7, "sensing.resolution_deg", f"more than {MAX_BEAMS:,}"),  # was 26.8 GiB
        (180.0, "sensing.resolution_deg", "ra = r + rs"),  # was accepted, and collided
    ],
)
def test_lidar_resolution_is_bounded(
    resolution: float,
    key: str,
    words: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    text = changed("fig3-8", set_in("sensing", "resolution_deg", value=resolution))
    err = refusal(text)
    assert err.key == key and words in err.rule, err
    exits_2(tmp_path, text, capsys, key)


def test_too_coarse_resolution_names_what_would_pass() -> None:
    """180° with Rs = 1.5 m and ra = 0.4 m: 2·Rs·sin(Δθ/2) = 3 m > ra; the message gives
    the coarsest resolution that passes, and that resolution loads."""
    err = refusal(changed("fig3-8", set_in("sensing", "resolution_deg", value=180.0)))
    best = float(err.rule.split("a resolution of at most ")[1].split("°")[0])
    assert best == pytest.approx(math.degrees(2 * math.asin(0.4 / 3.0)), rel=1e-3)
    ok = load_scenario_text(changed("fig3-8", set_in("sensing", "resolution_deg", value=best)))
    assert ok.sensing.resolution_deg == best
    with pytest.raises(ScenarioError):
        parse_scenario(changed("fig3-8", set_in("sensing", "resolution_deg", value=best * 1.01)))


def load_scenario_text(text: str) -> Any:
    return parse_scenario(text, "ok.yaml")


def test_rays_per_run_are_bounded() -> None:
    """90,000 beams at every step of a continuous-model run: 1.8e9 rays, refused."""

    def edit(doc: Doc) -> None:
        doc["sensing"] = {"type": "lidar", "range": 1.5, "resolution_deg": 0.004}

    err = refusal(changed("fig1-1-apf", edit))
    assert err.key == "sensing.resolution_deg" and "rays" in err.rule


# --------------------------------------------------------------------- the YAML text


@pytest.mark.parametrize("char", ["\x00", "\x07", "\x1b"])
def test_control_characters(char: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Was a ReaderError traceback: _StrictLoader(text) was outside the try."""
    text = "name: a" + char + "b\n" + changed("single-obstacle", lambda d: None)
    err = refusal(text)
    assert err.key == "line 1, column 8" and f"U+{ord(char):04X}" in err.rule
    exits_2(tmp_path, text, capsys, "line 1, column 8")


@pytest.mark.parametrize(
    "nest",
    [
        ("[" * 1500, "]" * 1500),
        ("{a: " * 1500, "}" * 1500),
        ("[" * 400_000, ""),
    ],
)
def test_deep_nesting(nest: tuple[str, str]) -> None:
    """Was a RecursionError."""
    err = refusal("name: " + nest[0] + "1" + nest[1] + "\n")
    assert err.key.startswith("line 1, column") and "nest more than 64 levels" in err.rule


def test_deep_block_nesting() -> None:
    text = "a:\n" + "".join(" " * i + "- \n" for i in range(0, 400, 2))
    assert "nest more than" in refusal(text).rule


def test_alias_bomb() -> None:
    """Nine lines that stand for 10⁹ values are refused before they are expanded."""
    bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"{c}: &{c} [{', '.join([f'*{p}'] * 10)}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    err = refusal(bomb)
    assert err.key == "(top level)" and "values" in err.rule
    assert "contains it" in refusal("a: &a [*a]\n").rule


@pytest.mark.parametrize("literal", ["1e-3", "1E-3", ".5", "5.", "+0.5", "2.5e-1", "25E-2"])
def test_every_number_form_is_a_number(literal: str) -> None:
    """YAML 1.1 (PyYAML) reads 1e-3 as a string: refused as "must be a number"."""
    base = changed("single-obstacle", lambda d: None)
    assert "simulation" not in base
    sc = parse_scenario(base + f"simulation:\n  goal_tolerance: {literal}\n", "ok.yaml")
    assert sc.simulation.goal_tolerance == float(literal)


def test_every_numeric_key_accepts_exponents() -> None:
    """1e-3-style numbers everywhere in a shipped file: the same scenario as the original."""
    path = shipped_scenario_path("fig3-8")
    assert path is not None
    original = path.read_text(encoding="utf-8")
    doc = yaml.safe_load(original)
    text = yaml.safe_dump(doc, sort_keys=False)
    lines = []
    for line in text.splitlines():
        head, sep, tail = line.partition(": ")
        try:
            v = float(tail)
        except ValueError:
            lines.append(line)
            continue
        lines.append(f"{head}{sep}{v:e}" if v != 0.0 and not tail.isdigit() else line)
    exp = "\n".join(lines)
    assert "e-01" in exp and "e+00" in exp
    a = parse_scenario(text, "a.yaml")
    b = parse_scenario(exp, "b.yaml")
    assert (a.sensing, a.simulation, a.controller_params) == (
        b.sensing,
        b.simulation,
        b.controller_params,
    )


def test_sexagesimal_is_refused() -> None:
    """``t_max: 1:30`` silently became 90 (YAML 1.1 base 60)."""
    text = changed("single-obstacle", lambda d: None) + "simulation:\n  t_max: 1:30\n"
    err = refusal(text)
    assert err.key == "simulation.t_max" and "base-60" in err.rule and "90" in err.rule


@pytest.mark.parametrize(("literal", "value"), [("017", 17), ("0o17", 15), ("0x11", 17)])
def test_integers_are_decimal(literal: str, value: int) -> None:
    text = changed("fig3-8", lambda d: None).replace("seed: 0", f"seed: {literal}")
    assert parse_scenario(text).sensing.seed == value


# ----------------------------------------------------------------------- magnitudes


@pytest.mark.parametrize(
    ("name", "edit", "key"),
    [
        ("single-obstacle", set_in("target", value=[0.0, 1e17]), "target[1]"),  # ValueError
        ("fig3-7", set_in("target", value=[1e17, 1e17]), "target[0]"),
        (
            "u-trap",
            set_in("obstacles", 0, "polygon", 1, value=[-1.5, -1e9]),
            "obstacles[0].polygon[1][1]",
        ),  # MemoryError in the admissibility resampling
        (
            "single-obstacle",
            set_in("obstacles", 0, value={"disk": {"center": [1.797e308, 0.0], "radius": 1.0}}),
            "obstacles[0].disk.center[0]",
        ),  # ZeroDivisionError in observe
        (
            "fig5-6",
            set_in(
                "obstacles", 0, value={"sphere": {"center": [1.797e308, 0.0, 0.0], "radius": 1.0}}
            ),
            "obstacles[0].sphere.center[0]",
        ),  # min_clearance null
        ("u-trap", set_in("controller", "alpha", value=1.797e308), "controller.alpha"),  # GEOS
        ("single-obstacle", set_in("controller", "kappa", value=1e300), "controller.kappa"),
        ("fig5-3", set_in("robot", "start", value=[1e200, 0.0, 0.0]), "robot.start[0]"),
        ("fig1-3-nf", set_in("target", value=[-1e9, 0.0]), "target[0]"),
    ],
)
def test_magnitudes_are_bounded(
    name: str,
    edit: Callable[[Doc], None],
    key: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    text = changed(name, edit)
    err = refusal(text)
    assert err.key == key and "10⁶" in err.rule, err
    exits_2(tmp_path, text, capsys, key)


def test_thin_ellipse_is_refused() -> None:
    """An ellipse 1e6 × 1e-6 (a load of minutes): its small axis is below 10⁻⁶ of the
    world it spans."""
    text = changed(
        "single-obstacle",
        set_in(
            "obstacles", 0, value={"ellipse": {"center": [-5.0, 3.0], "semi_axes": [1e6, 1e-6]}}
        ),
    )
    err = refusal(text)
    assert err.key == "obstacles[0].ellipse.semi_axes[1]" and "10⁻⁶" in err.rule


def test_scaled_nonconvex_world_is_refused() -> None:
    """The u-trap world ×1e6 (every length and coordinate) hung the admissibility check."""

    def scale(doc: Doc) -> None:
        k = 1e6
        doc["robot"]["radius"] *= k
        doc["robot"]["starts"] = [[c * k for c in s] for s in doc["robot"]["starts"]]
        doc["obstacles"][0]["polygon"] = [
            [c * k for c in p] for p in doc["obstacles"][0]["polygon"]
        ]
        for key in ("safety_margin", "alpha", "epsilon"):
            doc["controller"][key] *= k

    err = refusal(changed("u-trap", scale))
    assert "10⁶" in err.rule


def test_far_vertex_of_a_nonconvex_world() -> None:
    """A u-trap vertex 3 km away: 60,000 boundary samples for the admissibility check
    (minutes), refused with the length, the sampling and the α that would do."""
    err = refusal(changed("u-trap", set_in("obstacles", 0, "polygon", 1, value=[-1.5, -3000.0])))
    assert err.key == "controller.alpha" and "samples" in err.rule


# ---------------------------------------------------------------------------- work


def test_integration_steps_are_bounded() -> None:
    """``dt: 1e-300`` hung ``hybridnav run``."""
    text = changed("single-obstacle", lambda d: None) + "simulation:\n  dt: 1e-300\n"
    err = refusal(text)
    assert err.key == "simulation.dt" and f"{MAX_STEPS:,}" in err.rule


def test_gain_against_dt() -> None:
    """κ·dt > 1: the time constant of u = −κx is shorter than one step."""
    err = refusal(changed("single-obstacle", set_in("controller", "kappa", value=500.0)))
    assert err.key == "controller.kappa" and "κ·dt ≤ 1" in err.rule
    assert parse_scenario(changed("single-obstacle", set_in("controller", "kappa", value=50.0)))


def test_slow_unicycle_turn() -> None:
    """``max_turn_rate: 1e-9`` hung the landing analysis (10¹⁰ s of simulated turn)."""
    err = refusal(changed("fig4-20-kinematic", set_in("robot", "max_turn_rate", value=1e-9)))
    assert err.key == "robot.max_turn_rate" and "0.5 rad/s" in err.rule


def test_navigation_function_exponent() -> None:
    err = refusal(changed("fig1-3-nf", set_in("controller", "kappa", value=1e5)))
    assert err.key == "controller.kappa" and "10^200" in err.rule


# --------------------------------------------------------------------------- polygons


def test_collinear_polygon_is_called_collinear() -> None:
    """Was reported as a self-intersection."""
    err = refusal(
        changed("u-trap", set_in("obstacles", 0, "polygon", value=[[-5, 0], [-4, 0], [-3, 0]]))
    )
    assert err.key == "obstacles[0].polygon" and "collinear/degenerate polygon" in err.rule


def test_self_intersection_in_our_words() -> None:
    """GEOS said "Self-intersection[4 -3]"; we name the two edges by their vertices."""
    bowtie = [[-5.0, -2.0], [-3.0, 2.0], [-3.0, -2.0], [-5.0, 2.0]]
    err = refusal(changed("u-trap", set_in("obstacles", 0, "polygon", value=bowtie)))
    assert err.key == "obstacles[0].polygon"
    assert "edge 0 (vertex 0 to vertex 1) meets edge 2 (vertex 2 to vertex 3)" in err.rule
    assert "Self-intersection" not in err.rule and "[" not in err.rule
    assert "crosses or touches itself near (-4, 0):" in err.rule  # where the edges cross


def test_touching_polygon_names_the_point() -> None:
    """A vertex on a non-adjacent edge (GEOS: "Ring Self-intersection[1 0]")."""
    touching = [[-6.0, -2.0], [-2.0, -2.0], [-2.0, 2.0], [-4.0, -2.0]]
    err = refusal(changed("u-trap", set_in("obstacles", 0, "polygon", value=touching)))
    assert "near (-4, -2)" in err.rule and "Self-intersection" not in err.rule


def test_geometry_polygon_refuses_in_our_words() -> None:
    """The library's own Polygon (used from Python, not through a file)."""
    from hybridnav.geometry import Polygon

    with pytest.raises(ValueError) as info:
        Polygon([(3.0, -3.0), (5.0, -3.0), (3.0, -1.0), (5.0, -1.0)])
    assert "crosses or touches itself near (4, -2)" in str(info.value)
    assert "Self-intersection" not in str(info.value) and "[" not in str(info.value)


# ---------------------------------------------------------- the guards behind the loader


def test_observe_with_an_unreachable_obstacle() -> None:
    """scene2d observe: distances that overflow to inf give "no obstacle in reach", not
    a ZeroDivisionError."""
    from hybridnav.geometry import Disk
    from hybridnav.world import World

    k, d, *_ = World((Disk((1.797e308, 0.0), 1.0),)).scene.observe(-10.0, 0.0)
    assert k == -1 and d == math.inf


def test_worst_case_steps_far_away() -> None:
    """convex3d.worst_case_steps: squares of far coordinates raised OverflowError."""
    from hybridnav.control.convex3d import worst_case_steps
    from hybridnav.geometry import Sphere
    from hybridnav.world import World

    sc = load_scenario("fig5-6")
    from hybridnav.control.registry import family

    fam = family(sc.controller_type)
    p = fam.params_for_start(
        sc.world,
        sc.radius,
        sc.safety_margin,
        fam.overrides_for(sc.controller_params, "map", 0.0),
        sc.starts_centered[0],
    )
    far = World((Sphere((1e200, 0.0, 0.0), 1.0),))
    d0, d1 = worst_case_steps(p, far, [(1e200, 1e200, 0.0)], 0.1, None)
    assert math.isfinite(d1) and not math.isnan(d0)


def test_navigation_function_gradient_does_not_overflow() -> None:
    """navigation_function gradient: β = Π β_j of 60 far disks overflows; the gradient
    is then computed with the factor in logarithms, and matches the direct one where both
    are finite."""
    from hybridnav.control.baselines.navigation_function import NavigationFunction
    from hybridnav.geometry import Disk
    from hybridnav.world import World

    many = World(tuple(Disk((3.0 * i, 50.0), 0.5) for i in range(60)))
    g = NavigationFunction(10.0, 1.0, many, 0.2).gradient(np.array([-900.0, 100.0]))
    assert all(math.isfinite(c) for c in g)
    few = World((Disk((-5.0, 0.3), 1.0), Disk((3.0, 4.0), 0.5)))
    nf = NavigationFunction(3.0, 1.0, few, 0.2)
    for x in ((-8.0, 1.0), (2.0, -1.0), (10.0, 10.0)):
        betas, grads = nf._betas(*x)
        assert nf._gradient_scaled(x[0], x[1], betas, grads) == pytest.approx(
            nf.gradient(np.array(x)), rel=1e-9
        )


def test_assumption_4_1_far_world() -> None:
    """admissibility._assumption_4_1: (1e-9·scale)² raised OverflowError."""
    from hybridnav.control.admissibility import assumption_4_1
    from hybridnav.geometry import Box
    from hybridnav.world import World

    world = World((Box((-1e300, 1.0), (1e300, 2.0)),))
    ok, components, _, reasons = assumption_4_1(world, 0.3)
    assert isinstance(ok, bool) and components >= 0 and isinstance(reasons, tuple)


# ------------------------------------------------------------------------ new keys


def test_dropout_key() -> None:
    from hybridnav.assembly import perception_for

    text = changed("fig3-8", set_in("sensing", "dropout", value=0.01))
    sc = parse_scenario(text)
    assert sc.sensing.dropout == 0.01 and SensingSpec().dropout == 0.0
    from hybridnav.control.registry import family

    fam = family(sc.controller_type)
    p = fam.params_for_start(
        sc.world,
        sc.radius,
        sc.safety_margin,
        fam.overrides_for(sc.controller_params, "lidar", sc.sensing.noise_std),
        sc.starts_centered[0],
    )
    perception: Any = perception_for(sc, p, 0)
    assert perception.lidar.dropout == 0.01
    for bad, words in ((1.0, "less than 1"), (-0.1, "at least 0"), (math.nan, "finite")):
        err = refusal(changed("fig3-8", set_in("sensing", "dropout", value=bad)))
        assert err.key == "sensing.dropout" and words in err.rule, err
    err = refusal(changed("single-obstacle", set_in("sensing", value={"dropout": 0.1})))
    assert err.key == "sensing.dropout" and "lidar only" in err.rule


def test_max_wall_time_key() -> None:
    assert SimulationSpec().max_wall_time == 600.0
    assert (
        parse_scenario(changed("single-obstacle", lambda d: None)).simulation.max_wall_time == 600.0
    )
    text = changed("single-obstacle", lambda d: None) + "simulation:\n  max_wall_time: 30\n"
    assert parse_scenario(text).simulation.max_wall_time == 30.0
    for bad in (".inf", "0", "-1", "'x'"):
        text = changed("single-obstacle", lambda d: None) + f"simulation:\n  max_wall_time: {bad}\n"
        assert refusal(text).key == "simulation.max_wall_time"


def test_shipped_scenarios_still_load() -> None:
    """The limits refuse none of the shipped scenarios."""
    for name in ("fig3-8", "fig4-20-kinematic", "fig5-4-lidar", "fig1-3-nf", "u-trap"):
        assert load_scenario(name).name == name


def test_tiny_safety_margin_is_refused() -> None:
    """rs = 1e-300 loaded, and a baseline's step cap rs/4 made its run crawl."""
    err = refusal(changed("fig1-3-nf", set_in("controller", "safety_margin", value=1e-300)))
    assert err.key == "controller.safety_margin" and "10⁻⁶" in err.rule


def test_dropout_beyond_the_measured_envelope_is_refused() -> None:
    """Above MEASURED_DROPOUT the file is refused whatever its geometry; at it, fig3-8 loads."""
    from hybridnav.scenario import MEASURED_DROPOUT

    ok = load_scenario_text(changed("fig3-8", set_in("sensing", "dropout", value=MEASURED_DROPOUT)))
    assert ok.sensing.dropout == MEASURED_DROPOUT
    err = refusal(changed("fig3-8", set_in("sensing", "dropout", value=MEASURED_DROPOUT * 1.5)))
    assert err.key == "sensing.dropout" and "envelope" in err.rule, err


def test_dropout_gap_rule_names_the_dropout_that_passes() -> None:
    """fig5-3-lidar with coarse 4° beams: a dropout whose likely gaps of missing beams are
    wider than ra at ra + γ is refused, with the largest dropout that passes; that one
    loads and one 5 % above it does not."""
    def coarse(p: float) -> Callable[[Doc], None]:
        def edit(doc: Doc) -> None:
            doc["sensing"].update(resolution_deg=4.0, elevation_resolution_deg=4.0, dropout=p)

        return edit

    err = refusal(changed("fig5-3-lidar", coarse(0.09)))
    assert err.key == "sensing.dropout" and "apart, more than ra" in err.rule, err
    best = float(err.rule.split("a dropout of at most ")[1].split(",")[0])
    assert 0.0 < best < 0.09
    assert load_scenario_text(changed("fig5-3-lidar", coarse(best * 0.999))).sensing.dropout > 0
    with pytest.raises(ScenarioError):
        parse_scenario(changed("fig5-3-lidar", coarse(best * 1.05)))


def testwidest_likely_gap() -> None:
    """k is the shortest run of dropped beams with n·p^k below the per-scan bound."""
    from hybridnav.scenario import GAP_PROBABILITY_PER_SCAN
    from hybridnav.scenario.limits import widest_likely_gap

    for n, p in ((360.0, 0.01), (720.0, 0.1), (4140.0, 0.05)):
        k = widest_likely_gap(n, p)
        assert n * p**k <= GAP_PROBABILITY_PER_SCAN < n * p ** (k - 1)
    assert widest_likely_gap(360.0, 0.0) == 0


def test_chapter_4_lidar_step_beside_a_corner_between_beams() -> None:
    """fig4-16 (corners of 90°) with 4° beams at 10 Hz: the corner allowance ℓ(ra + γs)
    = 0.0375 m leaves γs − ℓ = 0.0625 m of the landing layer.  0.8 m/s (0.08 m a period,
    which the layer rule min(γs, γ − γs) = 0.1 m accepts) is refused with the speed that
    passes; 0.5 m/s loads.  15° beams cannot resolve the corner within γs at all."""
    def edit(resolution: float, speed: float | None) -> Callable[[Doc], None]:
        def apply(doc: Doc) -> None:
            doc["sensing"]["resolution_deg"] = resolution
            doc["simulation"]["control_rate"] = 10.0
            if speed is not None:
                doc["robot"]["max_speed"] = speed

        return apply

    err = refusal(changed("fig4-16", edit(4.0, 0.8)))
    assert err.key == "simulation.control_rate" and "convex corner" in err.rule, err
    best = float(err.rule.split("robot.max_speed below ")[1].split(" m/s")[0])
    assert 0.5 < best < 0.8
    assert load_scenario_text(changed("fig4-16", edit(4.0, 0.5))).max_speed == 0.5
    err = refusal(changed("fig4-16", edit(15.0, 0.5)))
    assert err.key == "sensing.resolution_deg" and "cannot resolve a convex corner" in err.rule
