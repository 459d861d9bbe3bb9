"""Golden results: every shipped scenario's JSON result, held against the committed values.

The result of ``hybridnav run NAME --json`` for every shipped scenario, every key but
``wall_time_s``, must equal the values in ``tests/data/golden_results/NAME.json``: exactly
for strings, booleans and integers (statuses, termination causes, jump and step counts),
within 1e-9 (absolute, or relative for numbers above 1) for floats.  The comparison of
every scenario is marked ``slow`` (half a minute): ``python -m pytest -m slow`` and
``.ci/run`` run it.  A refactoring that is
not meant to change what a run does must leave this test green; a change that is meant to
(a controller's law, a perception rule) regenerates the values and says so in its commit:

    python tests/test_golden_results.py --update [NAME ...]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import pytest

from hybridnav.runner import run_scenario
from hybridnav.scenario import list_scenarios, load_scenario

GOLDEN = Path(__file__).resolve().parent / "data" / "golden_results"
TOLERANCE = 1e-9
IGNORED = frozenset({"wall_time_s"})
SHIPPED = [name for name, _ in list_scenarios()]


def result_of(name: str) -> Any:
    """The JSON result of the shipped scenario ``name``, as ``hybridnav run --json`` writes it."""
    result = run_scenario(load_scenario(name))
    return json.loads(json.dumps(result.to_json_dict(), allow_nan=True))


def differences(got: Any, want: Any, where: str = "") -> list[str]:
    """Where ``got`` differs from ``want`` (keys in IGNORED are skipped)."""
    if isinstance(want, dict):
        if not isinstance(got, dict):
            return [f"{where}: {got!r} is not a mapping"]
        out: list[str] = []
        keys = (set(want) | set(got)) - IGNORED
        for k in sorted(keys):
            if k not in got or k not in want:
                out.append(f"{where}.{k}: only in {'golden' if k in want else 'result'}")
            else:
                out += differences(got[k], want[k], f"{where}.{k}")
        return out
    if isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [f"{where}: {len(got) if isinstance(got, list) else got!r} items, "
                    f"golden has {len(want)}"]
        return [d for i, (g, w) in enumerate(zip(got, want, strict=True))
                for d in differences(g, w, f"{where}[{i}]")]
    if isinstance(want, float) and isinstance(got, (int, float)) and not isinstance(got, bool):
        if math.isnan(want) and math.isnan(got):
            return []
        if abs(got - want) <= TOLERANCE * max(1.0, abs(want)):
            return []
        return [f"{where}: {got!r}, golden {want!r}"]
    if type(got) is not type(want) or got != want:
        return [f"{where}: {got!r}, golden {want!r}"]
    return []


def test_every_shipped_scenario_has_a_golden_result() -> None:
    have = {p.stem for p in GOLDEN.glob("*.json")}
    assert set(SHIPPED) <= have, f"no golden result for {sorted(set(SHIPPED) - have)}"
    extra = sorted(have - set(SHIPPED))
    assert not extra, f"golden results of no shipped scenario: {extra}"


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
def test_result_equals_the_golden_one(name: str) -> None:
    path = GOLDEN / f"{name}.json"
    assert path.exists(), f"no {path}; run: python tests/test_golden_results.py --update {name}"
    want = json.loads(path.read_text(encoding="utf-8"))
    diff = differences(result_of(name), want)
    assert not diff, f"{name}: {len(diff)} difference(s):\n" + "\n".join(diff[:20])


def test_differences_sees_what_it_must() -> None:
    """The comparison itself: a status, a count, a number beyond the tolerance, a missing
    key and a changed list length are differences; wall_time_s and 1e-12 are not."""
    want = {"runs": [{"status": "reached", "jumps": 2, "time": 1.0, "wall_time_s": 3.0}]}
    same = {"runs": [{"status": "reached", "jumps": 2, "time": 1.0 + 1e-12, "wall_time_s": 9.0}]}
    assert differences(same, want) == []
    for bad in (
        {"runs": [{"status": "timeout", "jumps": 2, "time": 1.0}]},
        {"runs": [{"status": "reached", "jumps": 3, "time": 1.0}]},
        {"runs": [{"status": "reached", "jumps": 2, "time": 1.0 + 1e-6}]},
        {"runs": [{"status": "reached", "jumps": 2}]},
        {"runs": []},
    ):
        assert differences(bad, want), bad


def _update(names: list[str]) -> None:
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for name in names or SHIPPED:
        res = result_of(name)
        (GOLDEN / f"{name}.json").write_text(
            json.dumps(res, indent=1, sort_keys=True) + "\n", encoding="utf-8"
        )
        print(f"wrote {GOLDEN / name}.json", flush=True)


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "--update":
        sys.exit("usage: python tests/test_golden_results.py --update [NAME ...]")
    _update(sys.argv[2:])
