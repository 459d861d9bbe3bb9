"""`reproduce`: the chapter tables and an end-to-end chapter-5 job (Fig. 5.3, fast)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

from hybridnav.reproduce import CHAPTERS, reproduce
from hybridnav.scenario import load_scenario


def test_chapter5_names_the_thesis_figures() -> None:
    jobs = CHAPTERS["chapter5"]
    assert [(j.figure, j.scenario) for j in jobs] == [
        ("5.3", "fig5-3"),
        ("5.4, 5.5", "fig5-4"),
        ("5.6, 5.7", "fig5-6"),
        ("5.3 (range sensor)", "fig5-3-lidar"),
        ("5.4 (range sensor)", "fig5-4-lidar"),
        ("5.6 (range sensor)", "fig5-6-lidar"),
    ]
    for j in jobs:
        assert load_scenario(j.scenario).dimension == 3
        assert not j.snapshots
    # chapter 3 is untouched
    assert [j.scenario for j in CHAPTERS["chapter3"]] == [
        "fig3-6-map",
        "fig3-6",
        "fig3-7",
        "fig3-7-lidar",
        "fig3-8",
    ]


def test_reproduce_chapter5_fig5_3(tmp_path: Path) -> None:
    lines: list[str] = []
    index = reproduce("chapter5", tmp_path, only=["fig5-3"], animate=True, log=lines.append)
    on_disk = json.loads((tmp_path / "index.json").read_text(encoding="utf-8"))
    assert on_disk == json.loads(json.dumps(index))
    assert on_disk["chapter"] == "chapter5"
    (fig,) = on_disk["figures"]
    assert fig["figure"] == "5.3" and fig["scenario"] == "fig5-3"
    assert fig["all_reached"] and not fig["any_collision"]
    (run,) = fig["runs"]
    assert run["status"] == "reached" and run["jumps"] == 2  # into avoidance and out
    assert run["min_clearance"] >= 0.1 - 1e-6  # rs = 0.1: the centre keeps ra
    assert fig["norm_rise"] >= 0.0

    names = [Path(f).name for f in fig["files"]]
    want = ["fig5-3-trajectory.png", "fig5-3-distance.png", "fig5-3-norm.png"]
    if importlib.util.find_spec("plotly") is not None:
        want.append("fig5-3-trajectory.html")
    assert names == want
    for f in fig["files"]:
        p = Path(f)
        assert p.parent == tmp_path / "fig5-3"
        assert p.stat().st_size > 10_000, p
    assert not (tmp_path / "fig5-3" / "fig5-3-regions.png").exists()
    # a 3D scenario has no animation: said, not failed
    assert any("no animation for fig5-3" in line for line in lines)
    assert "[1/1] Fig. 5.3: running fig5-3 (1 start)" in lines
    assert any(line.startswith("[1/1] Fig. 5.3: done in ") for line in lines)


# -- chapter 4 --------------------------------------------------------------------------------


def test_chapter4_names_the_thesis_figures() -> None:
    from hybridnav.reproduce.chapter4 import EXTRA_FIGURES

    jobs = CHAPTERS["chapter4"]
    assert [(j.figure, j.scenario) for j in jobs] == [
        ("4.5, 4.16, 4.17", "fig4-16-map"),
        ("4.7", "fig4-7-map"),
        ("4.8, 4.11", "fig4-8-map"),
        ("4.16, 4.17 (LiDAR)", "fig4-16"),
        ("4.18", "fig4-18-map"),
        ("4.18 (LiDAR)", "fig4-18"),
        ("4.19", "fig4-19"),
        ("U-trap", "u-trap"),
    ]
    assert [j.extras for j in jobs] == [
        ("reshaping",),
        ("virtual_ring",),
        (),
        (),
        (),
        (),
        (),
        ("apf_comparison",),
    ]
    for j in jobs:
        assert set(j.extras) <= set(EXTRA_FIGURES)
        sc = load_scenario(j.scenario)
        assert sc.controller_type == "hybrid_nonconvex_2d"
        # the LiDAR versions are marked so in the figure name, the map-based ones not
        assert (sc.sensing.type == "lidar") == (
            "(LiDAR)" in j.figure or j.scenario == "fig4-19"
        ), j.scenario
    # the other chapters keep their jobs and no extras
    assert all(not j.extras for c in ("chapter3", "chapter5") for j in CHAPTERS[c])


def test_reproduce_chapter4_fig4_7(tmp_path: Path) -> None:
    lines: list[str] = []
    index = reproduce("chapter4", tmp_path, only=["fig4-7-map"], log=lines.append)
    on_disk = json.loads((tmp_path / "index.json").read_text(encoding="utf-8"))
    assert on_disk == json.loads(json.dumps(index))
    (fig,) = on_disk["figures"]
    assert fig["figure"] == "4.7" and fig["all_reached"] and not fig["any_collision"]
    names = [Path(f).name for f in fig["files"]]
    assert names == [
        "fig4-7-map-trajectory.png",
        "fig4-7-map-distance.png",
        "fig4-7-map-norm.png",
        "fig4-7-map-regions.png",
        "fig4-7-map-virtual-ring.png",
    ]
    for f in fig["files"]:
        assert Path(f).stat().st_size > 10_000, f
    # the ring wedges between the fused obstacles at several places
    assert fig["extras"]["virtual_ring"]["ring_positions_with_several_contacts"] >= 3
    assert any(line.startswith("[1/1] Fig. 4.7: running fig4-7-map") for line in lines)
