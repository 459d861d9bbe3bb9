"""The one-line notice of a first run's kernel compilation (hybridnav.compile_notice)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from hybridnav.compile_notice import ENV, MESSAGE

# one small kernel: the distance from a point to a disk (compiled at its first call)
SNIPPET = (
    "from hybridnav.geometry.shapes2d import Disk; "
    "print(Disk((0.0, 0.0), 1.0).distance((3.0, 0.0)))"
)


def _run(cache: Path, notice: str | None) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != ENV}
    env["NUMBA_CACHE_DIR"] = str(cache)
    if notice is not None:
        env[ENV] = notice
    return subprocess.run(
        [sys.executable, "-c", SNIPPET], env=env, capture_output=True, text=True, timeout=600
    )


def test_notice_once_at_compilation_never_at_a_cache_load(tmp_path: Path) -> None:
    first = _run(tmp_path / "a", "1")
    assert first.returncode == 0, first.stderr
    assert first.stdout.strip() == "2.0"
    assert first.stderr.count(MESSAGE) == 1, first.stderr  # several kernels, one line
    again = _run(tmp_path / "a", "1")  # the same cache: loaded, not compiled
    assert again.returncode == 0 and MESSAGE not in again.stderr, again.stderr


def test_a_call_compiles_only_what_it_uses(tmp_path: Path) -> None:
    """Kernels compile lazily: one 2D distance compiles a few 2D kernels, none of the 3D
    kernels or the ray caster (which explicit signatures would compile at import)."""
    assert _run(tmp_path / "c", "0").returncode == 0
    cached = sorted(p.name for p in (tmp_path / "c").rglob("*.nbi"))
    assert cached, "nothing was cached: is cache=True gone?"
    assert all("_kernels2d" in name for name in cached), cached
    assert len(cached) < 20, cached  # of the 42 kernels of _kernels2d


def test_notice_stays_off_a_redirected_stderr(tmp_path: Path) -> None:
    """Without HYBRIDNAV_COMPILE_NOTICE the notice speaks only to a terminal; a pipe
    (a test, a log file) stays clean even when the kernels compile."""
    quiet = _run(tmp_path / "b", None)
    assert quiet.returncode == 0 and quiet.stderr == "", quiet.stderr
