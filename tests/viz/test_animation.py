"""animate_run: GIF/MP4 files with the expected frames, growing paths, clear errors."""

from __future__ import annotations

import itertools
import math
import sys
from dataclasses import dataclass, field
from typing import Any

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_rgba
from PIL import Image

from hybridnav.errors import HybridnavError
from hybridnav.sensors.scan import LaserScan
from hybridnav.viz import MODE_COLORS, animate_run, frame_times


@dataclass(frozen=True)
class SceneWorld:
    obstacles: tuple[Any, ...]
    workspace: Any = None

    @property
    def scene(self) -> SceneWorld:
        return self


@dataclass(frozen=True)
class DiskLidar:
    """Exact 360° scan of a world of disks (a stand-in for ``Lidar2D``)."""

    range: float = 1.5
    n_beams: int = 72
    noise_std: float = 0.0
    positions: list[np.ndarray] = field(default_factory=list, compare=False, hash=False)

    def scan(self, scene: Any, x: Any, heading: float = 0.0, rng: Any = None) -> LaserScan:
        p = np.asarray(x, dtype=float)
        self.positions.append(p.copy())
        inc = 2.0 * math.pi / self.n_beams
        th = -math.pi + inc * np.arange(self.n_beams) + heading
        d = np.column_stack([np.cos(th), np.sin(th)])
        best = np.full(self.n_beams, np.inf)
        for o in scene.obstacles:
            q = p - np.asarray(o.center, dtype=float)
            b = d @ q
            disc = b * b - (q @ q - o.radius**2)
            with np.errstate(invalid="ignore"):
                s = -b - np.sqrt(disc)
            ok = (disc >= 0) & (s >= 0)
            best = np.where(ok & (s < best), s, best)
        best[best > self.range] = np.inf
        return LaserScan(-math.pi, inc, best, self.range)


@pytest.fixture
def scenario(fk) -> Any:
    w = SceneWorld((fk.FakeDisk((-4.0, 0.0), 1.0), fk.FakeDisk((-3.0, 4.0), 0.8)))
    return fk.FakeScenario("anim", (1.0, 2.0), w)


@pytest.fixture
def result(fk, params, detour_arc) -> Any:
    # two runs: the detour, and a straight run that ends earlier
    xs = np.column_stack([np.linspace(3.0, 0.0, 8), np.linspace(-4.0, 0.0, 8)])
    straight = fk.make_arc(xs, [0] * 8)
    return fk.FakeResult([fk.FakeRun(detour_arc, params), fk.FakeRun(straight, params)])


def _frames(path) -> list[np.ndarray]:
    out = []
    with Image.open(path) as im:
        for k in range(im.n_frames):
            im.seek(k)
            out.append(np.asarray(im.convert("RGB")).copy())
    return out


def _count_colour(img: np.ndarray, colour: str, tol: int = 12) -> int:
    rgb = np.array([round(255 * c) for c in to_rgba(colour)[:3]])
    return int(np.sum(np.all(np.abs(img.astype(int) - rgb) <= tol, axis=2)))


def test_frame_times_are_the_samples_or_evenly_spaced(fk, result):
    runs = result.runs
    every = np.unique(np.concatenate([r.arc.t for r in runs]))
    np.testing.assert_array_equal(frame_times(runs, 1000), every)
    ft = frame_times(runs, 10)
    assert ft.shape == (10,)
    assert ft[0] == min(r.arc.t[0] for r in runs) and ft[-1] == max(r.arc.t[-1] for r in runs)
    np.testing.assert_allclose(np.diff(ft), np.diff(ft)[0])
    with pytest.raises(ValueError):
        frame_times(runs, 0)


def test_gif_has_one_frame_per_frame_time_and_paths_grow(tmp_path, scenario, result):
    backend = matplotlib.get_backend()
    had_pyplot = "matplotlib.pyplot" in sys.modules
    out = tmp_path / "sub" / "anim.gif"
    path = animate_run(scenario, result, out, max_frames=12, fps=10, dpi=60)
    assert path == out and out.stat().st_size > 5_000
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == 12 == len(frame_times(result.runs, 12))
        assert im.info.get("duration") == 100  # 10 fps
        w, h = im.size
    assert w % 2 == 0 and h % 2 == 0 and 300 <= w <= 800 and 200 <= h <= 700
    frames = _frames(out)
    assert all(f.shape == frames[0].shape for f in frames)
    # the clockwise (m = 1) path piece appears during the run and stays
    orange = [_count_colour(f, MODE_COLORS[1]) for f in frames]
    assert orange[-1] > orange[0] + 30, orange
    assert all(b >= a - 5 for a, b in itertools.pairwise(orange)), orange
    blue = [_count_colour(f, MODE_COLORS[0]) for f in frames]
    assert blue[-1] > blue[0] + 50, blue
    assert not np.array_equal(frames[0], frames[-1])
    assert matplotlib.get_backend() == backend
    assert ("matplotlib.pyplot" in sys.modules) == had_pyplot


def test_fewer_samples_than_max_frames_gives_one_frame_per_sample(tmp_path, fk, params):
    xs = np.column_stack([np.linspace(-3.0, 0.0, 6), np.zeros(6)])
    res = fk.FakeResult([fk.FakeRun(fk.make_arc(xs, [0] * 6), params)])
    sc = fk.FakeScenario("six", (0.0, 0.0), SceneWorld(()))
    out = animate_run(sc, res, tmp_path / "six.gif", max_frames=400, dpi=50)
    with Image.open(out) as im:
        assert im.n_frames == 6


def test_frames_are_written_as_they_are_rendered(tmp_path, scenario, result):
    out = tmp_path / "stream.gif"
    sizes: list[int] = []

    def progress(done: int, total: int) -> None:
        assert total == 16
        sizes.append(out.stat().st_size)

    animate_run(scenario, result, out, max_frames=16, dpi=50, progress=progress)
    assert len(sizes) == 16
    assert sizes == sorted(sizes) and sizes[0] < sizes[-1] < out.stat().st_size + 1
    assert sizes[7] > sizes[0]  # the file grows during the run, not only at the end


def test_with_a_lidar_every_robot_scans_at_every_frame(tmp_path, scenario, result):
    lidar = DiskLidar()
    out = animate_run(scenario, result, tmp_path / "scan.gif", lidar=lidar, max_frames=8, dpi=50)
    with Image.open(out) as im:
        assert im.n_frames == 8
    # scans happen at the runs' positions (target frame), at least once per run per frame
    assert len(lidar.positions) >= 8 * 2
    starts = {tuple(np.round(r.arc.x[0], 9)) for r in result.runs}
    assert starts <= {tuple(np.round(p, 9)) for p in lidar.positions}
    # and the beams are drawn: the frames with a lidar differ from those without
    plain = animate_run(scenario, result, tmp_path / "plain.gif", max_frames=8, dpi=50)
    assert not np.array_equal(_frames(out)[0], _frames(plain)[0])


def test_mp4_frame_count(tmp_path, scenario, result):
    ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="imageio-ffmpeg is not installed")
    try:
        ffmpeg.get_ffmpeg_exe()
    except RuntimeError as exc:  # pragma: no cover - the wheel ships a binary
        pytest.skip(f"imageio-ffmpeg has no ffmpeg binary: {exc}")
    out = animate_run(scenario, result, tmp_path / "anim.mp4", max_frames=15, fps=15, dpi=50)
    n, secs = ffmpeg.count_frames_and_secs(str(out))
    assert n == 15
    assert secs == pytest.approx(1.0, abs=0.1)


def test_mp4_without_ffmpeg_says_what_to_install(tmp_path, scenario, result, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    out = tmp_path / "anim.mp4"
    with pytest.raises(HybridnavError, match="imageio-ffmpeg"):
        animate_run(scenario, result, out, max_frames=4)
    assert not out.exists()


@pytest.mark.parametrize("name", ["anim.avi", "anim"])
def test_unknown_format_is_refused(tmp_path, scenario, result, name):
    with pytest.raises(HybridnavError, match=r"\.mp4 or \.gif"):
        animate_run(scenario, result, tmp_path / name)


def test_long_runs_are_subsampled_to_max_frames(tmp_path, fk, params):
    """Runs of 3000 samples give exactly the default 400 frames (speed: benchmarks/)."""
    runs = []
    for k in range(3):
        a = 2 * math.pi * k / 3
        t = np.linspace(0.0, 30.0, 3000)
        r = 11.0 * np.exp(-0.2 * t)
        xs = np.column_stack([r * np.cos(a + 0.3 * np.sin(t)), r * np.sin(a + 0.3 * np.sin(t))])
        modes = [0] * 1000 + [1 if k % 2 else -1] * 800 + [0] * 1200
        runs.append(fk.FakeRun(fk.make_arc(xs, modes, t=t), params))
    sc = fk.FakeScenario("three", (0.0, 0.0), SceneWorld((fk.FakeDisk((3.0, 3.0), 1.0),)))
    out = animate_run(sc, fk.FakeResult(runs), tmp_path / "three.gif")
    with Image.open(out) as im:
        assert im.n_frames == 400


def test_a_failure_midway_leaves_no_partial_file(tmp_path, scenario, result):
    class Broken(DiskLidar):
        def scan(self, scene, x, heading=0.0, rng=None):
            if len(self.positions) >= 9:
                raise RuntimeError("sensor failure")
            return super().scan(scene, x, heading, rng)

    out = tmp_path / "broken.gif"
    with pytest.raises(RuntimeError, match="sensor failure"):
        animate_run(scenario, result, out, lidar=Broken(), max_frames=10, dpi=50)
    assert not out.exists()
