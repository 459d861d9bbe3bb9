"""The runs that broke a claim: one runnable scenario file per violating row.

A row violates when one of its verdicts (:mod:`hybridnav.campaign.verdicts`) is False.
For each, ``OUT/violations/<row-id>.yaml`` holds the run as a scenario
(:func:`hybridnav.campaign.scenarios.scenario_document`): the world, the start, the
controller's keys, the robot and the sensing with the run's own noise seed and
dropped-beam fraction.  ``hybridnav run OUT/violations/<row-id>.yaml --json`` runs it
again and ends with the row's status.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from hybridnav.campaign.store import Table, n_rows
from hybridnav.campaign.verdicts import VERDICT_NAMES

if TYPE_CHECKING:
    from hybridnav.campaign.model import Campaign

__all__ = [
    "MAX_VIOLATION_FILES",
    "VIOLATIONS_DIR",
    "violated",
    "violating_rows",
    "violation_scenario",
    "write_violations",
]

VIOLATIONS_DIR = "violations"
MAX_VIOLATION_FILES = 1000
"""At most this many scenario files per campaign (the first violating rows by key)."""


def violated(t: Table, i: int) -> list[str]:
    """The verdicts row i breaks (those that are False; null ones do not count)."""
    return [name for name in VERDICT_NAMES if t[name][i] is False]


def violating_rows(t: Table) -> list[int]:
    """The indices of the rows with at least one False verdict, in table order."""
    return [i for i in range(n_rows(t)) if violated(t, i)]


def violation_scenario(campaign: Campaign, t: Table, i: int) -> dict[str, Any]:
    """The scenario file (a mapping) that reruns row i of the campaign's rows ``t``
    (any row, violating or not: :func:`row_scenario_text`)."""
    from hybridnav.campaign.plan import world_and_starts
    from hybridnav.campaign.scenarios import (
        run_scenario_of,
        scenario_document,
        start_heading_deg,
    )

    g = campaign.group(str(t["world_group"][i]))
    names = [c.name for c in campaign.controllers]
    c = campaign.controllers[names.index(str(t["controller"][i]))]
    j = int(t["world_index"][i])
    k = int(t["start_index"][i])
    world, starts = world_and_starts(g, j)
    scenario = run_scenario_of(campaign, g, c, world, np.asarray(starts[k]), j, k)
    broken = ", ".join(violated(t, i)) or "none"
    clearance = float(t["min_clearance"][i])
    text = (
        f"Campaign {campaign.name}, row ({g.name}, world {j}, start {k}, {c.name}): "
        f"status {t['status'][i]}, min clearance {clearance:.6g} m, {int(t['jumps'][i])} "
        f"jumps; verdicts violated: {broken}. Written by hybridnav campaign; "
        f"`hybridnav run` reruns it."
    )
    return scenario_document(
        scenario,
        start_heading_deg(campaign, g, j, k),
        campaign.sensing.dropout,
        description=text,
    )


def scenario_yaml(doc: dict[str, Any]) -> str:
    """A scenario mapping as the YAML text of a file (keys in their order, flow lists)."""
    return str(
        yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=100, default_flow_style=None)
    )


def write_violations(campaign: Campaign, t: Table, out_dir: Path) -> list[Path]:
    """Write ``out_dir/violations/<row-id>.yaml`` for each violating row (at most
    :data:`MAX_VIOLATION_FILES`), after removing the files an earlier report wrote
    there; returns the files written.  A row whose world has no scenario-file form (a
    rotated ellipsoid) gets a ``.txt`` file saying so instead; a file the scenario loader
    refuses (it should not: the run passed the loader's rules) gets a ``.refused.txt``
    note with the loader's message next to it."""
    from hybridnav.campaign.scenarios import row_id
    from hybridnav.errors import ScenarioError
    from hybridnav.scenario import parse_scenario

    folder = Path(out_dir) / VIOLATIONS_DIR
    if folder.is_dir():
        for old in [*folder.glob("*.yaml"), *folder.glob("*.txt")]:
            old.unlink()
    rows = violating_rows(t)[:MAX_VIOLATION_FILES]
    if not rows:
        return []
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for i in rows:
        rid = row_id(
            str(t["world_group"][i]),
            int(t["world_index"][i]),
            int(t["start_index"][i]),
            str(t["controller"][i]),
        )
        try:
            doc = violation_scenario(campaign, t, i)
        except ValueError as e:
            path = folder / f"{rid}.txt"
            path.write_text(f"no scenario file for this row: {e}\n", encoding="utf-8")
        else:
            path = folder / f"{rid}.yaml"
            text = scenario_yaml(doc)
            path.write_text(text, encoding="utf-8")
            try:  # the file must be one `hybridnav run` accepts
                parse_scenario(text, str(path))
            except ScenarioError as e:
                note = folder / f"{rid}.refused.txt"
                note.write_text(f"hybridnav run refuses {path.name}: {e}\n", encoding="utf-8")
                written.append(note)
        written.append(path)
    return written


def row_ids(t: Table) -> list[str]:
    """The id of every row (:func:`~hybridnav.campaign.scenarios.row_id`), in table order."""
    from hybridnav.campaign.scenarios import row_id

    return [
        row_id(
            str(t["world_group"][i]),
            int(t["world_index"][i]),
            int(t["start_index"][i]),
            str(t["controller"][i]),
        )
        for i in range(n_rows(t))
    ]


def row_scenario_text(campaign: Campaign, t: Table, rid: str) -> str:
    """The scenario file, as YAML text, that reruns the row ``rid`` of the rows ``t``:
    ``hybridnav run`` or ``hybridnav run --out DIR`` (figures) takes it as it is.

    Raises :class:`~hybridnav.errors.HybridnavError` for an id that is not a row (with the
    closest ids), or a row whose world has no scenario-file form.
    """
    import difflib

    from hybridnav.errors import HybridnavError, ScenarioError
    from hybridnav.scenario import parse_scenario

    ids = row_ids(t)
    if rid not in ids:
        near = difflib.get_close_matches(rid, ids, n=3, cutoff=0.6)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise HybridnavError(
            f"no row {rid!r} in campaign {campaign.name} ({len(ids)} rows, ids "
            f"<group>-w<world>-s<start>-<controller>){hint}"
        )
    try:
        doc = violation_scenario(campaign, t, ids.index(rid))
    except ValueError as e:
        raise HybridnavError(f"row {rid}: no scenario file for it: {e}") from None
    text = scenario_yaml(doc)
    try:  # the file must be one `hybridnav run` accepts
        parse_scenario(text, f"{rid}.yaml")
    except ScenarioError as e:
        raise HybridnavError(f"row {rid}: hybridnav run would refuse its scenario: {e}") from None
    return text
