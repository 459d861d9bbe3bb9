"""The chapter-4 figures that are not a scenario's run figures (``reproduce chapter4``).

- ``reshaping``: Fig. 4.5 — the scenario's obstacles, M(O_W, α) and the convex hulls;
- ``virtual_ring``: Fig. 4.7 — the virtual ring rolled on the scenario's obstacles;
- ``apf_comparison``: the scenario's starts run with the artificial potential field
  (SPEC §4, :class:`~hybridnav.control.baselines.apf.ArtificialPotentialField`) beside
  the hybrid controller's runs (a U-shaped trap: the field stalls, (4.10) arrives).

Each is a function ``(scenario, result, folder) -> (paths, info)``: ``result`` holds the
scenario's hybrid runs (their parameters give α, ra, κs), ``info`` goes into the
reproduce index.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.runner import RunResult, ScenarioResult, run_start
from hybridnav.scenario import Scenario

ExtraFigure = Callable[[Scenario, ScenarioResult, Path], tuple[list[Path], dict[str, Any]]]


@dataclass(frozen=True)
class APFSettings:
    """The potential field the trap comparison runs (Khatib 1986, SPEC §4).

    k_att defaults to the hybrid controller's κs, so both move to the target alike far
    from the obstacles; the repulsion acts within ρ0 of ra.
    """

    k_att: float | None = None
    k_rep: float = 0.5
    rho0: float = 1.0
    t_max: float = 60.0
    dt: float = 0.02
    max_displacement: float = 0.05


def apf_runs(
    scenario: Scenario, params: Any, settings: APFSettings = APFSettings()
) -> tuple[list[RunResult], Any]:
    """Run the potential field from every start of ``scenario`` on its exact map.

    ``params`` are the hybrid controller's (r, rs, κs).  Returns the runs (user-frame
    starts) and the controller, whose ``potential`` the figure draws.
    """
    from hybridnav.control.baselines import BaselineParams, MapQueries, solver_config
    from hybridnav.control.baselines.apf import ArtificialPotentialField

    world = scenario.world
    k_att = float(params.kappa_s) if settings.k_att is None else settings.k_att
    apf = ArtificialPotentialField(k_att, settings.k_rep, settings.rho0, float(params.ra))
    perception = MapQueries(world)
    config = solver_config(settings.t_max, settings.dt, settings.max_displacement)
    runs = [
        run_start(
            world,
            BaselineParams(r=float(params.r)),  # type: ignore[arg-type]
            x0,
            controller=apf,
            perception=perception,  # type: ignore[arg-type]
            config=config,
            goal_tolerance=scenario.simulation.goal_tolerance,
            offset=scenario.target,
        )
        for x0 in scenario.starts_centered
    ]
    return runs, apf


def _alpha(result: ScenarioResult) -> float:
    return float(result.runs[0].params.alpha)


def reshaping_figure(
    scenario: Scenario, result: ScenarioResult, folder: Path
) -> tuple[list[Path], dict[str, Any]]:
    """Fig. 4.5 for the scenario's world: ``{name}-reshaping.png``."""
    from hybridnav.viz.reshaping import reshaping_areas, write_reshaping_figure

    alpha = _alpha(result)
    path = write_reshaping_figure(
        scenario.world,
        alpha,
        folder / f"{scenario.name}-reshaping.png",
        title=f"{scenario.name}: original obstacles, M(O_W, α) and convex hulls (cf. Fig. 4.5)",
        target=scenario.target,
    )
    a = reshaping_areas(scenario.world, alpha)
    return [path], {
        "obstacle_area": a.original,
        "added_by_reshaping": a.added_by_reshaping,
        "added_by_convex_hulls": a.added_by_hull,
    }


def virtual_ring_figure(
    scenario: Scenario, result: ScenarioResult, folder: Path
) -> tuple[list[Path], dict[str, Any]]:
    """Fig. 4.7 for the scenario's world: ``{name}-virtual-ring.png``."""
    from hybridnav.viz.reshaping import ring_positions, write_virtual_ring_figure

    alpha = _alpha(result)
    path = write_virtual_ring_figure(
        scenario.world,
        alpha,
        folder / f"{scenario.name}-virtual-ring.png",
        title=f"{scenario.name} (cf. Fig. 4.7)",
        target=scenario.target,
    )
    multi = sum(1 for p in ring_positions(scenario.world, alpha) if p.multiple)
    return [path], {"ring_positions_with_several_contacts": multi}


def apf_comparison_figure(
    scenario: Scenario, result: ScenarioResult, folder: Path
) -> tuple[list[Path], dict[str, Any]]:
    """The potential field and the hybrid controller side by side:
    ``{name}-apf-comparison.png``."""
    from hybridnav.control.baselines import MapQueries
    from hybridnav.viz.trap_comparison import write_trap_comparison

    params = result.runs[0].params
    runs, apf = apf_runs(scenario, params)
    perception = MapQueries(scenario.world)

    def potential(x: NDArray[np.float64]) -> float:
        return float(apf.potential(x, perception.observe(x)))

    path = write_trap_comparison(
        scenario,
        result.runs,
        runs,
        folder / f"{scenario.name}-apf-comparison.png",
        baseline_name="potential field (Khatib 1986)",
        potential=potential,
    )
    return [path], {
        "baseline": "artificial_potential_field",
        "baseline_runs": [
            {
                "start": list(r.start),
                "status": r.status,
                "final_distance": r.final_distance,
                "min_clearance": r.min_clearance,
            }
            for r in runs
        ],
    }


EXTRA_FIGURES: dict[str, ExtraFigure] = {
    "reshaping": reshaping_figure,
    "virtual_ring": virtual_ring_figure,
    "apf_comparison": apf_comparison_figure,
}
"""The extra figures a reproduce job may ask for, by name."""
