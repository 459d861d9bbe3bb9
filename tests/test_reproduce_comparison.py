"""`hybridnav reproduce comparison`: the baselines against the hybrid controller
(Figs. 1.1, 1.3, 1.5, 3.10, 3.11), through the real command line for the fast jobs."""

from __future__ import annotations

import json
from pathlib import Path

from PIL import Image

from hybridnav.cli import main
from hybridnav.comparison import same_world
from hybridnav.reproduce import CHAPTERS
from hybridnav.reproduce.comparison import WRITERS
from hybridnav.scenario import load_scenario


def test_comparison_names_the_thesis_figures() -> None:
    jobs = CHAPTERS["comparison"]
    assert [(j.figure, j.scenario, j.writer) for j in jobs] == [
        ("1.1", "fig1-1-apf", "potential_field"),
        ("1.3", "fig1-3-nf", "navigation_function"),
        ("1.5 (right), 3.10", "fig3-10-sh", "hyperplane"),
        ("1.5 (left), 3.11", "fig3-11-sh", "hyperplane"),
    ]
    for j in jobs:
        assert j.writer in WRITERS
        base = load_scenario(j.scenario)
        assert not base.controller_type.startswith("hybrid_")
        compared = [load_scenario(n) for n in j.compare]
        # every figure compares with the hybrid controller, on the same world and starts
        assert any(sc.controller_type == "hybrid_convex_2d" for sc in compared)
        assert all(same_world(base, sc) for sc in compared)
    assert next(j for j in jobs if j.figure == "1.3").grid > 0  # the failure set


def test_reproduce_comparison_fig1_1_and_fig3_10(tmp_path: Path) -> None:
    # the baselines stall (the figures' point) and the command still succeeds: its
    # exit status is the hybrid controller's (every run reached, no collision)
    status = main(
        ["reproduce", "comparison", "--out", str(tmp_path), "--only", "fig1-1-apf", "fig3-10-sh"]
    )
    assert status == 0
    index = json.loads((tmp_path / "index.json").read_text(encoding="utf-8"))
    assert index["chapter"] == "comparison"
    fig11, fig310 = index["figures"]

    assert fig11["figure"] == "1.1" and fig11["all_reached"] and not fig11["any_collision"]
    assert not fig11["baselines_all_reached"]
    apf, hybrid = fig11["compared"]
    assert apf["controller"] == "apf" and hybrid["controller"] == "hybrid_convex_2d"
    assert [r["status"] for r in apf["runs"]] == ["reached", "stalled"]
    assert [r["status"] for r in hybrid["runs"]] == ["reached", "reached"]
    assert all(r["min_clearance"] > 0.0 for r in apf["runs"] + hybrid["runs"])

    assert fig310["all_reached"] and not fig310["any_collision"]
    sh, hybrid = fig310["compared"]
    assert sh["controller"] == "separating_hyperplane"
    sh_status = [r["status"] for r in sh["runs"]]
    assert sh_status.count("stalled") >= 4 and "collision" not in sh_status
    assert all(r["status"] == "reached" for r in hybrid["runs"])

    for fig, name in ((fig11, "fig1-1-apf"), (fig310, "fig3-10-sh")):
        (f,) = fig["files"]
        p = Path(f)
        assert p == tmp_path / name / f"{name}-comparison.png"
        with Image.open(p) as im:
            w, h = im.size
        assert w > 1200 and h > 500
        assert p.stat().st_size > 50_000
