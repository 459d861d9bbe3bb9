"""A campaign's summary: per controller, success and collision rates, clearance, path
length, time and jumps; printed and written as ``summary.md`` and ``summary.json``.

Rates are over every run of the controller (a start the controller refused counts as a
run that did not arrive); clearance and jumps are over the runs that were simulated;
path length, path length over the straight-line distance ‖x(0)‖ and time are over the
runs that reached the target (a stalled run's path says nothing about its efficiency).

``by_controller`` pools the controller's runs over the ``sample`` world groups (a
``map`` group, a grid of starts over one world, would weight one world heavily; a
controller that only runs on map groups is summarised over those);
``by_group`` has one line per controller and world group, map groups included.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.campaign.store import Table, n_rows, select
from hybridnav.campaign.verdicts import VERDICT_NAMES

if TYPE_CHECKING:
    from hybridnav.campaign.model import Campaign

__all__ = [
    "STATUS_ORDER",
    "controller_stats",
    "expectations",
    "summarize",
    "summary_markdown",
    "to_jsonable",
    "write_summary",
]

STATUS_ORDER = ("reached", "stalled", "timeout", "collision", "zeno", "rejected", "error")
"""Statuses in the order tables and plots list them (others follow, sorted)."""

_NOT_SIMULATED = ("rejected", "error")


def _finite(v: np.ndarray) -> np.ndarray:
    return v[np.isfinite(v)]


def _median(v: np.ndarray) -> float:
    v = _finite(v)
    return float(np.median(v)) if v.size else math.nan


def _mean(v: np.ndarray) -> float:
    v = _finite(v)
    return float(np.mean(v)) if v.size else math.nan


def _min(v: np.ndarray) -> float:
    v = _finite(v)
    return float(np.min(v)) if v.size else math.nan


def ordered_statuses(statuses: Sequence[str]) -> list[str]:
    """The statuses present, in :data:`STATUS_ORDER` then alphabetical."""
    present = set(statuses)
    return [s for s in STATUS_ORDER if s in present] + sorted(present - set(STATUS_ORDER))


def verdict_stats(t: Table) -> dict[str, dict[str, int]]:
    """Per verdict: the rows it was checked on (not null) and those that broke it."""
    out: dict[str, dict[str, int]] = {}
    for name in VERDICT_NAMES:
        col = t[name]
        out[name] = {
            "checked": int(sum(v is not None for v in col)),
            "violations": int(sum(v is False for v in col)),
        }
    return out


def controller_stats(t: Table) -> dict[str, Any]:
    """The summary numbers of a set of rows (one controller's, usually)."""
    n = n_rows(t)
    status = t["status"]
    counts = Counter(str(s) for s in status)
    simulated = ~np.isin(status, _NOT_SIMULATED)
    reached = t["reached"].astype(bool)
    collided = t["collided"].astype(bool)
    straight = t["straight_distance"]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = t["path_length"] / straight

    def rate(k: int) -> float:
        return k / n if n else math.nan

    return {
        "runs": n,
        "reached": int(reached.sum()),
        "success_rate": rate(int(reached.sum())),
        "collisions": int(collided.sum()),
        "collision_rate": rate(int(collided.sum())),
        "stalled": counts.get("stalled", 0),
        "stall_rate": rate(counts.get("stalled", 0)),
        "timeout": counts.get("timeout", 0),
        "status_counts": {s: counts[s] for s in ordered_statuses(list(counts))},
        "min_clearance": _min(t["min_clearance"][simulated]),
        "median_clearance": _median(t["min_clearance"][simulated]),
        "median_path_length": _median(t["path_length"][reached]),
        "median_path_ratio": _median(ratio[reached]),
        "median_time": _median(t["time"][reached]),
        "mean_jumps": _mean(t["jumps"][simulated].astype(float)),
        "mean_wall_time_s": _mean(t["wall_time_s"]),
        "total_wall_time_s": float(np.nansum(t["wall_time_s"])) if n else 0.0,
        "mean_cpu_time_s": _mean(t["cpu_time_s"]),
        "total_cpu_time_s": float(np.nansum(t["cpu_time_s"])) if n else 0.0,
        "runs_with_jumps": int((t["jumps"] > 0).sum()),
        "verdicts": verdict_stats(t),
        "violating_runs": int(sum(any(t[v][i] is False for v in VERDICT_NAMES) for i in range(n))),
    }


def summarize(t: Table, campaign: Campaign) -> dict[str, Any]:
    """The summary of a campaign's rows (JSON-ready; NaN where a number is undefined)."""
    sample = [g.name for g in campaign.groups if g.role == "sample"] or [
        g.name for g in campaign.groups
    ]
    by_controller = []
    by_group = []
    for c in campaign.controllers:
        mine = t["controller"] == c.name
        # its sample groups; a controller that runs on map groups only: those
        pooled = [g for g in c.worlds if g in sample] or list(c.worlds)
        rows = select(t, mine & np.isin(t["world_group"], pooled))
        by_controller.append(
            {"controller": c.name, "type": c.type, "world_groups": pooled, **controller_stats(rows)}
        )
        for g in c.worlds:
            rows_g = select(t, mine & (t["world_group"] == g))
            by_group.append(
                {
                    "controller": c.name,
                    "type": c.type,
                    "world_group": g,
                    "role": campaign.group(g).role,
                    **controller_stats(rows_g),
                }
            )
    return {
        "campaign": campaign.name,
        "description": campaign.description,
        "fingerprint": campaign.fingerprint,
        "runs": n_rows(t),
        "world_groups": [
            {"name": g.name, "kind": g.kind, "role": g.role, "worlds": g.count, "seed": g.seed}
            for g in campaign.groups
        ],
        "by_controller": by_controller,
        "by_group": by_group,
        "expectations": expectations(t, campaign),
    }


def expectations(t: Table, campaign: Campaign) -> list[dict[str, Any]]:
    """For each controller with ``expect_reached``: whether every run reached the target
    without collision, and how many did not; with ``expect_verdicts``: whether no run
    broke a verdict, and how many did."""
    out = []
    for c in campaign.controllers:
        mine = t["controller"] == c.name
        if c.expect_reached:
            bad = mine & ~(t["reached"].astype(bool) & ~t["collided"].astype(bool))
            out.append(
                {
                    "controller": c.name,
                    "expect_reached": True,
                    "runs": int(mine.sum()),
                    "failures": int(bad.sum()),
                    "met": not bool(bad.any()),
                }
            )
        if c.expect_verdicts:
            broke = np.array(
                [any(t[v][i] is False for v in VERDICT_NAMES) for i in range(n_rows(t))],
                dtype=bool,
            )
            bad = mine & broke
            out.append(
                {
                    "controller": c.name,
                    "expect_verdicts": True,
                    "runs": int(mine.sum()),
                    "failures": int(bad.sum()),
                    "met": not bool(bad.any()),
                }
            )
    return out


def _fmt(v: Any, digits: int = 3) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "–"
        return f"{v:.{digits}g}"
    return str(v)


def _count_rate(k: int, n: int) -> str:
    return f"{k} ({100.0 * k / n:.1f}%)" if n else "0"


_HEADERS = (
    "runs",
    "reached",
    "collisions",
    "stalled",
    "timeout",
    "other",
    "min clearance [m]",
    "median clearance [m]",
    "median path [m]",
    "median path / ‖x(0)‖",
    "median time [s]",
    "mean jumps",
    "ms / run",
)


def _cells(s: Mapping[str, Any]) -> list[str]:
    n = int(s["runs"])
    counts: Mapping[str, int] = s["status_counts"]
    other = {k: v for k, v in counts.items() if k not in ("reached", "stalled", "timeout")}
    other.pop("collision", None)
    other_txt = ", ".join(f"{k} {v}" for k, v in other.items()) or "0"
    return [
        str(n),
        _count_rate(int(s["reached"]), n),
        _count_rate(int(s["collisions"]), n),
        _count_rate(int(s["stalled"]), n),
        _count_rate(int(s["timeout"]), n),
        other_txt,
        _fmt(s["min_clearance"]),
        _fmt(s["median_clearance"]),
        _fmt(s["median_path_length"]),
        _fmt(s["median_path_ratio"]),
        _fmt(s["median_time"]),
        _fmt(s["mean_jumps"]),
        _fmt(1000.0 * s["mean_wall_time_s"] if math.isfinite(s["mean_wall_time_s"]) else math.nan),
    ]


_VERDICT_HEADERS = {
    "ok_clearance": "clearance ≥ rs − tol",
    "ok_arrival": "arrival",
    "ok_finite_jumps": "finite jumps",
    "ok_hit_decrease": "hit-point decrease (Thm 4.1)",
    "ok_u_continuity": "u continuous (Prop 3.1)",
    "ok_no_half_line_return": "no half-line return (Lem 3.3)",
    "ok_plane": "plane P(h, a) (ch5)",
    "ok_norm_nonincreasing": "‖x‖ non-increasing (Thm 5.2 iv)",
}


def _verdict_cells(s: Mapping[str, Any]) -> list[str]:
    cells = [str(s["runs"])]
    for v in VERDICT_NAMES:
        c = s["verdicts"][v]
        cells.append(f"{c['violations']} / {c['checked']}" if c["checked"] else "–")
    cells.append(str(s["violating_runs"]))
    cells.append(str(s["runs_with_jumps"]))
    cpu = s["mean_cpu_time_s"]
    cells.append(_fmt(cpu) if math.isfinite(cpu) else "–")
    return cells


def _md_table(headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines.extend("| " + " | ".join(r) + " |" for r in rows)
    return "\n".join(lines)


def summary_markdown(summary: Mapping[str, Any]) -> str:
    """The summary as Markdown: a table per controller, then per controller and group."""
    out = [f"# Campaign `{summary['campaign']}`", ""]
    if summary.get("description"):
        out += [str(summary["description"]), ""]
    groups = ", ".join(
        f"`{g['name']}` ({g['worlds']} {g['kind']} world{'s' if g['worlds'] != 1 else ''}"
        f"{', map' if g['role'] == 'map' else ''})"
        for g in summary["world_groups"]
    )
    out += [f"{summary['runs']} runs over the world groups {groups}.", ""]
    out += ["## Per controller (sample groups pooled)", ""]
    out.append(
        _md_table(
            ("controller", *_HEADERS),
            [[f"`{s['controller']}`", *_cells(s)] for s in summary["by_controller"]],
        )
    )
    if len({s["world_group"] for s in summary["by_group"]}) > 1:
        out += ["", "## Per controller and world group", ""]
        out.append(
            _md_table(
                ("controller", "world group", *_HEADERS),
                [
                    [f"`{s['controller']}`", f"`{s['world_group']}`", *_cells(s)]
                    for s in summary["by_group"]
                ],
            )
        )
    out += ["", "## Verdicts (runs that broke the claim / runs it applies to)", ""]
    out.append(
        _md_table(
            (
                "controller",
                "runs",
                *(_VERDICT_HEADERS[v] for v in VERDICT_NAMES),
                "violating runs",
                "runs with a jump",
                "CPU s / run",
            ),
            [[f"`{s['controller']}`", *_verdict_cells(s)] for s in summary["by_controller"]],
        )
    )
    files = summary.get("violation_files")
    if files:
        out += ["", f"{len(files)} scenario file(s) of violating runs in `violations/`."]
    exp = summary.get("expectations") or []
    if exp:
        out += ["", "## Expectations", ""]
        for e in exp:
            verdict = "met" if e["met"] else f"NOT met ({e['failures']} of {e['runs']} runs)"
            what = (
                "keeps every verdict on every run"
                if e.get("expect_verdicts")
                else "reaches the target without collision from every start"
            )
            out.append(f"- `{e['controller']}` {what}: {verdict}")
    out += [
        "",
        "Rates are over all runs; clearance and jumps over simulated runs; path length, "
        "path / ‖x(0)‖ and time over runs that reached the target.",
    ]
    return "\n".join(out) + "\n"


def to_jsonable(v: Any) -> Any:
    if isinstance(v, Mapping):
        return {str(k): to_jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [to_jsonable(x) for x in v]
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, np.generic):
        return to_jsonable(v.item())
    return v


def write_summary(summary: Mapping[str, Any], out_dir: Path) -> list[Path]:
    """Write ``summary.md`` and ``summary.json`` (NaN as null) into ``out_dir``."""
    md = Path(out_dir) / "summary.md"
    js = Path(out_dir) / "summary.json"
    md.write_text(summary_markdown(summary), encoding="utf-8")
    js.write_text(
        json.dumps(to_jsonable(summary), indent=2, allow_nan=False, ensure_ascii=False) + "\n",
        encoding="utf-8",
    )
    return [md, js]
