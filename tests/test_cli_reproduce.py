"""`hybridnav reproduce` and `hybridnav run --animate`, through the real command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from hybridnav.cli import main


def test_reproduce_writes_figures_and_an_index(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(["reproduce", "chapter3", "--out", str(tmp_path), "--only", "fig3-6"])
    assert status == 0
    out, err = capsys.readouterr()  # progress on stderr, the closing summary on stdout
    assert "[1/1] Fig. 3.4, 3.6: running fig3-6 (1 start)" in err
    assert "[1/1] Fig. 3.4, 3.6: done in " in err and "1/1 run reached the target" in err
    (summary,) = out.splitlines()
    assert summary.startswith("reproduce chapter3: 1 figure job done, ")
    assert summary.endswith("every run reached the target")
    index = json.loads((tmp_path / "index.json").read_text(encoding="utf-8"))
    (fig,) = index["figures"]
    assert fig["figure"] == "3.4, 3.6" and fig["all_reached"] and not fig["any_collision"]
    names = {Path(f).name for f in fig["files"]}
    assert "fig3-6-trajectory.png" in names and "fig3-6-distance.png" in names
    assert sum("snapshot" in n for n in names) == 4  # Fig. 3.4-like scan snapshots
    for f in fig["files"]:
        assert Path(f).stat().st_size > 10_000


def test_reproduce_refuses_an_unknown_chapter(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["reproduce", "chapter9", "--out", str(tmp_path)]) == 2
    assert "chapter9" in capsys.readouterr().err


@pytest.mark.slow
def test_run_animate_writes_an_animation(tmp_path: Path) -> None:
    assert main(["run", "single-obstacle", "--out", str(tmp_path), "--animate", "-q"]) == 0
    anims = list(tmp_path.glob("single-obstacle.*"))
    assert len(anims) == 1 and anims[0].suffix in (".mp4", ".gif")
    if anims[0].suffix == ".gif":
        with Image.open(anims[0]) as im:
            assert im.n_frames > 10


def test_animate_needs_out(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "single-obstacle", "--animate"]) == 2
    assert "--out" in capsys.readouterr().err
