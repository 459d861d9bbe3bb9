"""The node's entry point without the ``ros`` extra: one line naming the extra."""

from __future__ import annotations

import sys

from hybridnav.ros import main


def test_without_rclpy_the_entry_point_names_the_extra(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "rclpy", None)  # `import rclpy` raises ImportError
    monkeypatch.delitem(sys.modules, "hybridnav.ros.node", raising=False)
    assert main([]) == 2
    err = capsys.readouterr().err
    assert "pip install 'hybridnav[ros]'" in err
    assert len(err.strip().splitlines()) == 1
