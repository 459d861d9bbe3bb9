"""The paths of a scenario's runs as CSV files: ``hybridnav run SCENARIO --save-paths DIR``.

One file per run, ``DIR/<scenario>-<i>.csv`` (``i`` the run's index, 0-based as in the
JSON result's ``runs`` and the summary table's ``#``), with the columns

    t, j, x, y[, z], mode[, theta]

— the hybrid time (t, j) of §2.4, the robot's centre in the user frame (the target added
back, as the JSON result's ``start`` is), the mode indicator m and, for a unicycle run
(4.43), its heading θ ∈ [−π, π).  There is one row per row of the run's hybrid arc: the
arc records every integration step and one row at each jump (the two rows of a jump
share t and have consecutive j, :class:`~hybridnav.hybrid.arc.HybridArc`).  Numbers are
written with Python's shortest round-trip representation, so a file read back gives
the arc's values exactly (up to the user-frame shift).

Pure: numbers in, files out; no plotting library is imported.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hybridnav.hybrid.arc import HybridArc

if TYPE_CHECKING:
    from hybridnav.runner import ScenarioResult

__all__ = ["path_columns", "path_file_name", "path_rows", "write_path_csv", "write_paths"]

_AXES = ("x", "y", "z")


def path_file_name(scenario_name: str, index: int) -> str:
    """``<scenario>-<i>.csv``; path separators in the name become ``_`` (as the figures'
    file names do), an empty name ``scenario``."""
    if isinstance(index, bool) or not isinstance(index, int) or index < 0:
        raise ValueError(f"a run index is an integer ≥ 0, got {index!r}")
    stem = scenario_name.replace("/", "_").replace("\\", "_").strip() or "scenario"
    return f"{stem}-{index}.csv"


def path_columns(arc: HybridArc) -> tuple[str, ...]:
    """The header of the arc's file: t, j, x, y[, z], mode[, theta]."""
    dim = _dimension(arc)
    head = ("t", "j", *_AXES[:dim], "mode")
    return (*head, "theta") if arc.heading is not None else head


def path_rows(
    arc: HybridArc, offset: Sequence[float] | None = None
) -> list[tuple[float | int, ...]]:
    """The arc's rows in the order of :func:`path_columns`, positions shifted by
    ``offset`` (the user-frame target; None: the target frame)."""
    dim = _dimension(arc)
    n = len(arc)
    off = np.zeros(dim) if offset is None else np.asarray(offset, dtype=float).reshape(-1)
    if off.shape != (dim,):
        raise ValueError(f"offset must have {dim} coordinates, got {off.shape[0]}")
    x = np.asarray(arc.x, dtype=float).reshape(n, dim) + off
    t = np.asarray(arc.t, dtype=float)
    j = np.asarray(arc.j)
    m = np.asarray(arc.m)
    heading = None if arc.heading is None else np.asarray(arc.heading, dtype=float)
    for name, column in (("j", j), ("m", m), ("heading", heading)):
        if column is not None and column.shape[0] != n:
            raise ValueError(f"the arc's {name} has {column.shape[0]} rows, its t {n}")
    rows: list[tuple[float | int, ...]] = []
    for i in range(n):
        row: tuple[float | int, ...] = (
            float(t[i]),
            int(j[i]),
            *(float(v) for v in x[i]),
            int(m[i]),
        )
        if heading is not None:
            row = (*row, float(heading[i]))
        rows.append(row)
    return rows


def write_path_csv(path: Path, arc: HybridArc, offset: Sequence[float] | None = None) -> Path:
    """Write one arc as CSV (header :func:`path_columns`, rows :func:`path_rows`)."""
    rows = path_rows(arc, offset)
    with Path(path).open("w", encoding="utf-8", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(path_columns(arc))
        writer.writerows(rows)
    return Path(path)


def write_paths(
    result: ScenarioResult, out_dir: Path, target: Sequence[float] | None = None
) -> list[Path]:
    """Write every run of ``result`` to ``out_dir/<name>-<i>.csv`` in the user frame
    (``target``: the scenario's target, added to the target-frame positions; None: the
    origin).  ``out_dir`` is created.  Returns the files in run order."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [
        write_path_csv(out / path_file_name(result.name, i), run.arc, target)
        for i, run in enumerate(result.runs)
    ]


def _dimension(arc: HybridArc) -> int:
    x = np.asarray(arc.x)
    if x.ndim != 2 or x.shape[1] not in (2, 3) or x.shape[0] != len(arc):
        raise ValueError(f"a path needs (n, 2) or (n, 3) positions, got shape {x.shape}")
    return int(x.shape[1])
