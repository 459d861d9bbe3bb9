"""A fuzz of the scenario loader: mutated shipped scenarios load or are refused with a key.

Each example takes a shipped scenario, applies one to three mutations (an extreme,
non-finite or wrongly typed value in place of any value, a scaled world, a deleted or
duplicated key or item, a deep nesting, a control character, a truncated file, ...) and
loads the text.  The loader must return a :class:`~hybridnav.scenario.Scenario` or raise
:class:`~hybridnav.errors.ScenarioError` naming a key — never another exception — and
each load must end within :data:`TIME_BOUND` seconds.  Only the loader runs (no
simulation).  ``benchmarks/fuzz_loader.py`` runs the same mutations at scale.
"""

from __future__ import annotations

import copy
import math
import random
import time
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybridnav.errors import ScenarioError
from hybridnav.scenario import Scenario, list_scenarios, parse_scenario, shipped_scenario_path

TIME_BOUND = 10.0
"""Seconds one load may take."""

SLOW = frozenset({"fig4-18", "fig4-18-map"})
"""Shipped scenarios whose load takes ~0.4 s (the admissibility check of a detailed
world): mutated only now and then, so the default run stays fast."""


def shipped_texts() -> dict[str, str]:
    """Every shipped scenario's YAML text, by name."""
    out = {}
    for name, _ in list_scenarios():
        path = shipped_scenario_path(name)
        assert path is not None
        out[name] = path.read_text(encoding="utf-8")
    return out


EXTREMES: tuple[Any, ...] = (
    0,
    -0.0,
    -1,
    1e-300,
    5e-324,
    1e-7,
    1e-3,
    0.5,
    2,
    180,
    360,
    3000.0,
    1e6,
    -1e9,
    1e17,
    1e300,
    1.797e308,
    -1.797e308,
    math.inf,
    -math.inf,
    math.nan,
    2**63,
    10**30,
    True,
    None,
    "",
    "x",
    "0.5",
    [],
    {},
    [1.0, 2.0, 3.0],
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
    {"a": 1},
    "a\u0007b",
)
"""Values put in place of any value of a file."""

TEXT_VALUES = (
    "1e-3",
    "1E-3",
    ".5",
    "5.",
    "1:30",
    "-1:30:00",
    "1_000",
    "0x10",
    "017",
    "~",
    ".inf",
    "-.nan",
    "2001-12-14",
    "2001-13-45",
    "!!int 1.5",
    "!!float x",
    "&a 1",
    "*nope",
    "yes",
    "'1'",
    "!!binary Zm9v",
    "[1, [2, [3]]]",
    "{x: 1}",
)
"""Literal YAML scalars put in place of a value at text level (the YAML resolver)."""

FACTORS = (-1.0, 1e-9, 1e-6, 1e-3, 0.5, 2.0, 1e3, 1e6, 1e9, 1e17)

NEW_KEYS = (
    "dropout",
    "max_wall_time",
    "resolution_deg",
    "range",
    "kappa",
    "alpha",
    "bogus",
    "noise_std",
    "control_rate",
    "model",
    "start",
    "starts",
    "elevation_resolution_deg",
    "smoothing_beams",
    "max_turn_rate",
    "gamma",
    "t_max",
    "dt",
)


# ----------------------------------------------------------------------------- mutations


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path into the document (mappings and lists), the root excluded."""
    out: list[tuple[Any, ...]] = []
    if isinstance(doc, dict):
        items: list[tuple[Any, Any]] = list(doc.items())
    elif isinstance(doc, list):
        items = list(enumerate(doc))
    else:
        return out
    for k, v in items:
        out.append((*prefix, k))
        out.extend(_paths(v, (*prefix, k)))
    return out


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        doc = doc[p]
    return doc


def _set(doc: Any, path: tuple[Any, ...], value: Any) -> None:
    _get(doc, path[:-1])[path[-1]] = value


def _numeric_paths(doc: Any) -> list[tuple[Any, ...]]:
    return [
        p
        for p in _paths(doc)
        if isinstance(_get(doc, p), (int, float)) and not isinstance(_get(doc, p), bool)
    ]


MAX_GROWTH = 120_000
"""Values one repetition may add (the loader's own limit is 100,000 values: some
mutations cross it, none makes a text too long to generate quickly)."""


def _size(value: Any) -> int:
    """The number of values in a parsed YAML value."""
    if isinstance(value, dict):
        return 1 + sum(_size(v) for v in value.values())
    if isinstance(value, list):
        return 1 + sum(_size(v) for v in value)
    return 1


def _scale_world(doc: dict[str, Any], k: float) -> None:
    """Every number of the file that is a length or a coordinate, times k."""
    skip = {
        "type",
        "model",
        "name",
        "description",
        "seed",
        "max_jumps",
        "n",
        "direction",
        "dimension",
        "angle_deg",
        "heading_deg",
        "resolution_deg",
        "elevation_resolution_deg",
        "smoothing_beams",
        "kappa",
        "kappa_s",
        "kappa_r",
        "kappa_nu",
        "kappa_omega",
        "k_att",
        "gain",
        "max_turn_rate",
        "t_max",
        "dt",
        "control_rate",
        "dwell_time",
        "stall_window",
        "p",
        "dropout",
        "max_wall_time",
    }
    for p in _numeric_paths(doc):
        if not any(isinstance(part, str) and part in skip for part in p):
            _set(doc, p, _get(doc, p) * k)


def mutate_doc(doc: dict[str, Any], rng: random.Random) -> None:
    """One structural mutation of the parsed document, in place."""
    paths = _paths(doc)
    numeric = _numeric_paths(doc)
    kind = rng.randrange(9)
    if kind == 0 and paths:  # any value -> an extreme or wrongly typed one
        _set(doc, rng.choice(paths), copy.deepcopy(rng.choice(EXTREMES)))
    elif kind == 1 and numeric:  # a number scaled
        p = rng.choice(numeric)
        _set(doc, p, _get(doc, p) * rng.choice(FACTORS))
    elif kind == 2 and paths:  # a key or an item deleted
        p = rng.choice(paths)
        parent = _get(doc, p[:-1])
        del parent[p[-1]]
    elif kind == 3:  # the whole world scaled
        _scale_world(doc, rng.choice(FACTORS))
    elif kind == 4:  # a list item repeated (obstacles, starts, vertices)
        lists = [p for p in [(), *paths] if isinstance(_get(doc, p), list) and _get(doc, p)]
        if lists:
            seq = _get(doc, rng.choice(lists))
            item = rng.choice(seq)
            times = min(rng.choice((1, 2, 50, 1200)), MAX_GROWTH // max(1, _size(item)))
            seq.extend(copy.deepcopy(item) for _ in range(times))
    elif kind == 5:  # a key added in a mapping (known elsewhere, or unknown)
        maps = [p for p in [(), *paths] if isinstance(_get(doc, p), dict)]
        m = _get(doc, rng.choice(maps))
        m[rng.choice(NEW_KEYS)] = copy.deepcopy(rng.choice(EXTREMES))
    elif kind == 6:  # a LiDAR in place of the map, with random settings
        doc["sensing"] = {
            "type": "lidar",
            "range": rng.choice((0.5, 1.5, 3.0, 100.0, 1e6)),
            "resolution_deg": rng.choice((1e-7, 0.004, 0.5, 1.0, 45.0, 180.0, 360.0)),
            "noise_std": rng.choice((0.0, 0.01, 0.05, 1.0)),
            "dropout": rng.choice((0.0, 0.01, 0.5, 0.999, 1.0)),
        }
    elif kind == 7:  # a simulation section with extreme settings
        sim = doc.setdefault("simulation", {}) if isinstance(doc, dict) else {}
        if isinstance(sim, dict):
            key = rng.choice(
                (
                    "t_max",
                    "dt",
                    "control_rate",
                    "goal_tolerance",
                    "stall_window",
                    "stall_distance",
                    "max_wall_time",
                )
            )
            sim[key] = copy.deepcopy(rng.choice(EXTREMES))
    elif numeric:  # a coordinate moved far away
        p = rng.choice(numeric)
        _set(doc, p, rng.choice((3000.0, -1e9, 1e17, 1.797e308, 1e-300)))


def mutate_text(text: str, rng: random.Random) -> str:
    """One mutation of the YAML text itself."""
    lines = text.splitlines()
    kind = rng.randrange(7)
    if kind == 0:  # a control character somewhere
        i = rng.randrange(len(text) + 1)
        return text[:i] + rng.choice("\x00\x01\x07\x1b\x7f\ufeff\ud800\x85") + text[i:]
    if kind == 1:  # truncated
        return text[: rng.randrange(len(text) + 1)]
    if kind == 2 and lines:  # a line given twice (a duplicate key, mostly)
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        return "\n".join(lines)
    if kind == 3:  # a value nested deeply
        depth = rng.choice((10, 70, 1000, 3000))
        nest = rng.choice((("[" * depth, "]" * depth), ("{a: " * depth, "}" * depth)))
        return _replace_value(lines, rng, nest[0] + "1" + nest[1])
    if kind == 4:  # a literal scalar the resolver must read as YAML 1.2 does
        return _replace_value(lines, rng, rng.choice(TEXT_VALUES))
    if kind == 5 and lines:  # a line deleted
        del lines[rng.randrange(len(lines))]
        return "\n".join(lines)
    # an alias bomb: a few lines that stand for a billion values
    bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"{c}: &{c} [{', '.join([f'*{p}'] * 10)}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    return bomb + text


def _replace_value(lines: list[str], rng: random.Random, value: str) -> str:
    """The text with the value of one ``key: value`` line replaced."""
    keyed = [i for i, line in enumerate(lines) if ":" in line and not line.lstrip().startswith("#")]
    if not keyed:
        return "\n".join(lines) + "\n" + "x: " + value
    i = rng.choice(keyed)
    head = lines[i].split(":", 1)[0]
    lines[i] = f"{head}: {value}"
    return "\n".join(lines)


_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_PARSED: dict[tuple[str, int], Any] = {}


def _parsed(texts: dict[str, str], name: str) -> Any:
    """The shipped scenario's parsed YAML (parsed once)."""
    key = (name, id(texts))
    if key not in _PARSED:
        _PARSED[key] = yaml.safe_load(texts[name])
    return _PARSED[key]


def mutated_scenario(texts: dict[str, str], rng: random.Random) -> tuple[str, str]:
    """(name of the shipped scenario, mutated YAML text)."""
    names = sorted(texts)
    name = rng.choice(names)
    if name in SLOW and rng.random() < 0.9:
        name = rng.choice(sorted(set(names) - SLOW))
    doc = copy.deepcopy(_parsed(texts, name))
    for _ in range(rng.choice((1, 1, 2, 3))):
        if isinstance(doc, dict) and rng.random() < 0.75:
            mutate_doc(doc, rng)
    out = yaml.dump(doc, Dumper=_DUMPER, sort_keys=False, allow_unicode=True)
    if rng.random() < 0.3:
        out = mutate_text(out, rng)
    return name, out


def load_outcome(text: str) -> tuple[str, float]:
    """Load the text: ("ok" | "refused <key>", seconds).  Any other exception propagates."""
    t0 = time.perf_counter()
    try:
        sc = parse_scenario(text, "fuzz.yaml")
    except ScenarioError as e:
        assert e.key and e.rule and e.file == "fuzz.yaml", repr(e)
        assert "Self-intersection" not in e.rule and "GEOS" not in e.rule, e.rule
        return f"refused {e.key}", time.perf_counter() - t0
    assert isinstance(sc, Scenario)
    return "ok", time.perf_counter() - t0


# ----------------------------------------------------------------------------- the fuzz

TEXTS = shipped_texts()


@settings(
    max_examples=2000,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@pytest.mark.slow
@given(seed=st.integers(min_value=0, max_value=2**64 - 1))
def test_mutated_scenarios_load_or_are_refused_with_a_key(seed: int) -> None:
    name, text = mutated_scenario(TEXTS, random.Random(seed))
    outcome, seconds = load_outcome(text)
    assert seconds < TIME_BOUND, f"{name}: {outcome} after {seconds:.1f} s"


def test_the_mutations_reach_both_outcomes() -> None:
    """The fuzz is not vacuous: some mutated files still load, most are refused, and the
    refusals name many different keys."""
    rng = random.Random(11)
    outcomes = [load_outcome(mutated_scenario(TEXTS, rng)[1])[0] for _ in range(200)]
    loaded = outcomes.count("ok")
    keys = {o for o in outcomes if o != "ok"}
    assert 10 <= loaded <= 190, loaded
    assert len(keys) >= 30, sorted(keys)
