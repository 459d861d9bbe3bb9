"""Comparing controllers on one world: the same scenario from other starts.

The thesis's comparative figures (Figs. 1.1, 1.3, 1.5, 3.10, 3.11) run a baseline and the
hybrid controller on the same world, from the same starts, and Fig. 1.3 asks from which
starts a navigation function fails.  This module gives the pieces the ``comparison``
chapter of :mod:`hybridnav.reproduce` uses: a scenario with its starts replaced, a
grid of starts every compared controller accepts, and the outcome of each.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from hybridnav.assembly import controller_overrides
from hybridnav.control.registry import family
from hybridnav.errors import ParameterError
from hybridnav.runner import ScenarioResult, run_scenario
from hybridnav.scenario import Scenario

__all__ = ["OutcomeGrid", "grid_starts", "outcome_grid", "same_world", "with_starts"]


def with_starts(scenario: Scenario, starts: Sequence[Sequence[float]]) -> Scenario:
    """The scenario from other starts (user frame), each checked by its controller.

    Raises :class:`~hybridnav.errors.ParameterError` for a start the controller refuses.
    """
    pts = tuple(tuple(float(c) for c in s) for s in starts)
    for s in pts:
        if not _accepts(scenario, s):
            raise ParameterError(
                "robot.starts", f"{scenario.controller_type} refuses the start {s}"
            )
    return replace(scenario, starts=pts)


def _accepts(scenario: Scenario, start: Sequence[float]) -> bool:
    """Whether the scenario's controller accepts ``start`` (user frame)."""
    x0 = tuple(a - b for a, b in zip(start, scenario.target, strict=True))
    for o in scenario.world.obstacles:
        if o.contains(x0):
            return False
    ws = scenario.world.workspace
    if ws is not None and not ws.contains(x0):
        return False
    fam = family(scenario.controller_type)
    try:
        overrides = controller_overrides(scenario)
        fam.params_for_start(scenario.world, scenario.radius, scenario.safety_margin, overrides, x0)
    except ParameterError:
        return False
    return True


def grid_starts(
    scenarios: Sequence[Scenario],
    n: int,
    bounds: tuple[float, float, float, float] | None = None,
) -> tuple[tuple[float, float], ...]:
    """An n×n grid of starts (user frame) that every scenario's controller accepts.

    ``bounds`` (xmin, ymin, xmax, ymax, user frame) defaults to the box of the first
    scenario's world (its workspace, or its obstacles and target, grown by a tenth), or
    of its navigation function's workspace disk.  The grid has a point on every line
    through the target parallel to an axis when the box is symmetric about it: the
    saddle points of Fig. 1.3 lie on such lines.
    """
    if n < 2:
        raise ValueError(f"a grid needs n ≥ 2, got {n}")
    first = scenarios[0]
    if bounds is None:
        bounds = _default_bounds(first)
    x0, y0, x1, y1 = bounds
    xs = np.linspace(x0, x1, n)
    ys = np.linspace(y0, y1, n)
    out = []
    for y in ys:
        for x in xs:
            p = (float(x), float(y))
            if all(_accepts(s, p) for s in scenarios):
                out.append(p)
    return tuple(out)


def _default_bounds(scenario: Scenario) -> tuple[float, float, float, float]:
    disk = scenario.controller_params.get("workspace_disk")
    tx, ty = (float(c) for c in scenario.target)
    if disk is not None:
        (cx, cy), r0 = disk["center"], float(disk["radius"])
        return (cx - r0 + tx, cy - r0 + ty, cx + r0 + tx, cy + r0 + ty)
    b = scenario.world.bounds()
    pad = 0.1 * max(b[2] - b[0], b[3] - b[1])
    return (b[0] - pad + tx, b[1] - pad + ty, b[2] + pad + tx, b[3] + pad + ty)


@dataclass(frozen=True)
class OutcomeGrid:
    """How each start of a grid ended, for one scenario's controller."""

    scenario: str
    controller: str
    starts: tuple[tuple[float, float], ...]
    """User frame."""
    statuses: tuple[str, ...]
    result: ScenarioResult

    @property
    def counts(self) -> dict[str, int]:
        """Runs per status."""
        return dict(Counter(self.statuses))

    @property
    def failure_fraction(self) -> float:
        """The share of starts that did not reach the target."""
        n = len(self.statuses)
        return math.nan if n == 0 else sum(s != "reached" for s in self.statuses) / n


def outcome_grid(
    scenario: Scenario,
    starts: Sequence[Sequence[float]],
    progress: Callable[[float, float], None] | None = None,
) -> OutcomeGrid:
    """Run the scenario's controller from every start; the status of each."""
    sc = with_starts(scenario, starts)
    result = run_scenario(sc, progress)
    return OutcomeGrid(
        scenario=scenario.name,
        controller=scenario.controller_type,
        starts=tuple((float(s[0]), float(s[1])) for s in sc.starts),
        statuses=tuple(r.status for r in result.runs),
        result=result,
    )


def same_world(a: Scenario, b: Scenario) -> bool:
    """Whether two scenarios share their world, target, robot radius and starts (the
    premise of a comparison figure)."""
    return (
        a.world == b.world
        and a.target == b.target
        and a.radius == b.radius
        and a.starts == b.starts
    )
