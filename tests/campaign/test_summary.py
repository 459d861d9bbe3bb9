"""The summary of a campaign against its rows, its Markdown and JSON, and its figures."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hybridnav.campaign.plots import (
    plot_distributions,
    plot_outcomes,
    plot_stall_map,
    representative_world,
    write_plots,
)
from hybridnav.campaign.runner import campaign_rows, write_report
from hybridnav.campaign.spec import Campaign, load_campaign
from hybridnav.campaign.summary import summarize, summary_markdown, write_summary


@pytest.fixture
def tiny(tiny_dir: Path) -> Campaign:
    return load_campaign(tiny_dir.parent / "tiny.yaml")


def test_summary_numbers_match_the_rows(tiny: Campaign, tiny_dir: Path) -> None:
    t = campaign_rows(tiny, tiny_dir)
    s = summarize(t, tiny)
    assert s["runs"] == len(t["status"])
    assert [r["controller"] for r in s["by_controller"]] == [c.name for c in tiny.controllers]
    for r in s["by_group"]:
        m = (t["controller"] == r["controller"]) & (t["world_group"] == r["world_group"])
        n = int(m.sum())
        assert r["runs"] == n > 0
        status = t["status"][m]
        assert r["reached"] == int(np.sum(status == "reached"))
        assert r["success_rate"] == pytest.approx(r["reached"] / n)
        assert r["collisions"] == int(np.sum(t["min_clearance"][m] < 0.0))
        assert r["stalled"] == int(np.sum(status == "stalled"))
        assert sum(r["status_counts"].values()) == n
        ok = m & (t["status"] == "reached")
        sim = m & ~np.isin(t["status"], ("rejected", "error"))
        if ok.any():
            assert r["median_path_length"] == pytest.approx(np.median(t["path_length"][ok]))
            assert r["median_time"] == pytest.approx(np.median(t["time"][ok]))
            ratio = t["path_length"][ok] / t["straight_distance"][ok]
            assert r["median_path_ratio"] == pytest.approx(np.median(ratio))
        if sim.any():
            assert r["min_clearance"] == pytest.approx(np.min(t["min_clearance"][sim]))
            assert r["median_clearance"] == pytest.approx(np.median(t["min_clearance"][sim]))
            assert r["mean_jumps"] == pytest.approx(np.mean(t["jumps"][sim]))
    # per controller: the sample groups only (the map group is left out of the pool)
    # (the navigation function runs on the map group only: summarised over it)
    for r in s["by_controller"]:
        g = "mixed" if r["controller"] != "navigation_function" else "disks"
        m = (t["controller"] == r["controller"]) & (t["world_group"] == g)
        assert r["world_groups"] == [g]
        assert r["runs"] == int(m.sum()) > 0
    (e,) = s["expectations"]
    assert e["controller"] == "hybrid_convex_2d" and e["met"] and e["failures"] == 0


def test_markdown_json_and_figures(tiny: Campaign, tiny_dir: Path, tmp_path: Path) -> None:
    t = campaign_rows(tiny, tiny_dir)
    s = summarize(t, tiny)
    md = summary_markdown(s)
    for r in s["by_controller"]:
        assert f"| `{r['controller']}` | {r['runs']} | {r['reached']} (" in md
    assert "Per controller and world group" in md and "expect" not in md.split("##")[1]
    paths = write_summary(s, tmp_path)
    back = json.loads((tmp_path / "summary.json").read_text(encoding="utf-8"))
    assert back["by_group"][0]["runs"] == s["by_group"][0]["runs"]
    assert {p.name for p in paths} == {"summary.md", "summary.json"}
    failed = ~t["reached"].astype(bool)
    if not failed.any():
        assert representative_world(t, tiny) == ("disks", 0)  # the map group
    for fig in (
        plot_outcomes(s),
        plot_distributions(t, s, "clearance"),
        plot_distributions(t, s, "path_length"),
        plot_stall_map(t, tiny),
    ):
        assert fig is not None and fig.axes
    written = write_plots(t, s, tiny, tmp_path)
    assert [p.name for p in written] == [
        "success_rate.png",
        "clearance.png",
        "path_length.png",
        "stall_map.png",
    ]
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_write_report_in_the_campaign_directory(tiny: Campaign, tiny_dir: Path) -> None:
    summary, written = write_report(tiny, tiny_dir, plots=False)
    assert [p.name for p in written] == ["summary.md", "summary.json"]
    assert summary["fingerprint"] == tiny.fingerprint


def test_the_stall_map_shows_the_world_where_runs_failed(tiny: Campaign, tiny_dir: Path) -> None:
    """A world where runs did not arrive is drawn, not the map group's world 0 where
    every controller arrived (the convex2d-small report's mistake)."""
    t = dict(campaign_rows(tiny, tiny_dir))
    g = next(g for g in tiny.groups if g.dimension == 2 and g.count > 1)
    reached = np.ones_like(t["reached"], dtype=bool)
    where = (t["world_group"] == g.name) & (t["world_index"] == g.count - 1)
    assert where.any()
    reached[np.flatnonzero(where)[:2]] = False
    t["reached"] = reached
    assert representative_world(t, tiny) == (g.name, g.count - 1)
    t["reached"] = np.ones_like(reached)
    first_map = next(g.name for g in tiny.groups if g.role == "map" and g.dimension == 2)
    assert representative_world(t, tiny) == (first_map, 0)  # all arrived: the map world
