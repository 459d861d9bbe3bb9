"""``--mcap`` without the ``log`` extra: a clear error before any run, no file.

Runs whether or not the extra is installed: its absence is simulated by hiding the
``mcap`` modules from the import system."""

from __future__ import annotations

import sys

import pytest

from hybridnav.cli import main


@pytest.fixture
def no_log_extra(monkeypatch):
    for name in ("mcap", "mcap.writer", "mcap.reader", "mcap_ros2", "mcap_ros2.writer"):
        monkeypatch.setitem(sys.modules, name, None)  # `import name` raises ImportError


def test_hybridnav_run_says_which_extra_to_install(no_log_extra, tmp_path, capsys):
    out = tmp_path / "run.mcap"
    code = main(["run", "fig4-19", "--mcap", str(out), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--mcap" in err and "pip install 'hybridnav[log]'" in err
    assert len(err.strip().splitlines()) == 1  # one line, no traceback
    assert not out.exists()


def test_hybridnav_sim_says_which_extra_to_install(no_log_extra, tmp_path, capsys):
    pytest.importorskip(
        "mujoco", reason="the 'sim' extra is not installed (pip install 'hybridnav[sim]')",
        exc_type=ImportError,
    )
    out = tmp_path / "sim.mcap"
    code = main(["sim", "fig4-20", "--mcap", str(out), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--mcap" in err and "pip install 'hybridnav[log]'" in err
    assert not out.exists()


def test_the_node_refuses_mcap_file_without_the_extra(no_log_extra, tmp_path):
    from hybridnav.log.mcap_log import McapLog

    with pytest.raises(ImportError, match=r"pip install 'hybridnav\[log\]'"):
        McapLog(tmp_path / "x.mcap")
    assert not (tmp_path / "x.mcap").exists()
