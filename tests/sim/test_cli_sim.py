"""``hybridnav sim``: the table, the JSON, the figures, the video, the refusals."""

from __future__ import annotations

import builtins
import json
from pathlib import Path
from typing import Any

import pytest

from hybridnav.cli import main


def test_sim_refuses_clearly_without_mujoco(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real_import = builtins.__import__

    def no_mujoco(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "mujoco" or name.startswith("mujoco."):
            raise ImportError("No module named 'mujoco'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    assert main(["sim", "fig4-20"]) == 2
    err = capsys.readouterr().err
    assert "sim' extra" in err and "pip install" in err
    assert "Traceback" not in err


@pytest.fixture
def mujoco_installed() -> None:
    pytest.importorskip("mujoco", reason="the 'sim' extra (MuJoCo) is not installed")


@pytest.mark.usefixtures("mujoco_installed")
def test_sim_prints_the_table_and_writes_the_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sim", "fig4-20", "--out", str(tmp_path), "-q"]) == 0
    out = capsys.readouterr().out
    assert "contacts" in out and "reached" in out
    assert "1/1 reached the target, 0 contacts" in out
    for name in ("fig4-20-sim-trajectory.png", "fig4-20-sim-snapshots.png"):
        p = tmp_path / name
        assert p.stat().st_size > 10_000
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.usefixtures("mujoco_installed")
def test_sim_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "fig4-20", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scenario"] == "fig4-20"
    assert doc["all_reached"] is True and doc["any_collision"] is False
    assert doc["contacts"] == 0
    (run,) = doc["runs"]
    assert run["status"] == "reached" and run["contacts"] == 0
    assert run["min_clearance"] > 0.0


@pytest.mark.usefixtures("mujoco_installed")
def test_sim_refuses_a_point_robot_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "fig4-19"]) == 2
    assert "unicycle" in capsys.readouterr().err


@pytest.mark.usefixtures("mujoco_installed")
def test_video_needs_out(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "fig4-20", "--video"]) == 2
    assert "--out" in capsys.readouterr().err


@pytest.mark.usefixtures("mujoco_installed")
def test_video_without_imageio_ffmpeg_is_refused_before_the_run(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    real_import = builtins.__import__

    def no_ffmpeg(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "imageio_ffmpeg":
            raise ImportError("No module named 'imageio_ffmpeg'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ffmpeg)
    assert main(["sim", "fig4-20", "--out", str(tmp_path), "--video", "-q"]) == 2
    captured = capsys.readouterr()
    assert "hybridnav[anim]" in captured.err and "Traceback" not in captured.err
    assert "reached" not in captured.out  # refused before running
    assert not any(tmp_path.iterdir())
