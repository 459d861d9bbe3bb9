"""plot_snapshot / write_snapshots: the Fig. 3.4 picture of one scan and its segmentation.

The scans come from an exact ray caster for disks and the segmentation from "which disk
is this return on" (test doubles with the attributes of ``LaserScan``'s producers and of
``ScanSegmentation``), so every expected artist is known independently of the code.
"""

from __future__ import annotations

import math
import struct
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from hybridnav.sensors.scan import LaserScan
from hybridnav.viz import (
    NEAREST_COLOR,
    plot_snapshot,
    rectangle_corners,
    segment_colors,
    snapshot_rows,
    write_snapshots,
)
from hybridnav.viz.snapshot import CLOSEST_COLOR

# ----------------------------------------------------------------------------- doubles


@dataclass(frozen=True)
class DiskLidar:
    """360° scan of a world of disks, exact; beam i at −π + i·2π/n (robot frame)."""

    range: float = 2.5
    n_beams: int = 180
    noise_std: float = 0.0
    calls: list[float] = field(default_factory=list, compare=False, hash=False)

    def scan(self, scene: Any, x: Any, heading: float = 0.0, rng: Any = None) -> LaserScan:
        self.calls.append(self.noise_std)
        p = np.asarray(x, dtype=float)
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
        if self.noise_std > 0:
            fin = np.isfinite(best)
            best[fin] = np.clip(best[fin] + rng.normal(0, self.noise_std, fin.sum()), 0, self.range)
        return LaserScan(-math.pi, inc, best, self.range)


@dataclass
class Segmentation:
    points: np.ndarray
    labels: np.ndarray
    n_segments: int
    theta_star: int
    nearest: int
    asked: list[int] = field(default_factory=list)

    def boundary(self, label: int) -> np.ndarray:
        self.asked.append(label)
        return self.points[self.labels == label]


class DiskSegmenter:
    """Label each return by the disk it lies on (labels in order of first beam)."""

    def __init__(self, world: Any) -> None:
        self.world = world

    def segment(self, scan: LaserScan, x: Any, heading: float = 0.0) -> Segmentation:
        pts = scan.points(x, heading)
        n = len(scan)
        labels = np.full(n, -1, dtype=np.int64)
        order: dict[int, int] = {}
        for i in np.flatnonzero(scan.valid):
            gaps = [abs(math.dist(pts[i], o.center) - o.radius) for o in self.world.obstacles]
            k = int(np.argmin(gaps))
            labels[i] = order.setdefault(k, len(order))
        r = np.where(scan.valid, scan.ranges, np.inf)
        ts = int(np.argmin(r)) if np.any(scan.valid) else -1
        return Segmentation(pts, labels, len(order), ts, int(labels[ts]) if ts >= 0 else -1)


@dataclass(frozen=True)
class SceneWorld:
    """A fake world whose ``scene`` is itself (what the lidar double scans)."""

    obstacles: tuple[Any, ...]
    workspace: Any = None

    @property
    def scene(self) -> SceneWorld:
        return self


@pytest.fixture
def world(fk) -> SceneWorld:
    # three disks around (0, 0), at different distances: the nearest is the one below
    return SceneWorld(
        (
            fk.FakeDisk((1.6, 0.3), 0.5),
            fk.FakeDisk((-0.4, -1.2), 0.45),
            fk.FakeDisk((-1.5, 1.2), 0.6),
        )
    )


def _axes() -> tuple[Any, Any]:
    fig = Figure(figsize=(10, 4.5), layout="constrained")
    a, b = fig.subplots(1, 2)
    return a, b


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


X = np.array([0.1, 0.2])
TARGET = (2.0, -1.0)


def _draw(world, params, x=X, heading=0.0, scan=None, seg=None, target=TARGET):
    lidar = DiskLidar()
    scan = scan if scan is not None else lidar.scan(world, x, heading)
    seg = seg if seg is not None else DiskSegmenter(world).segment(scan, x, heading)
    art = plot_snapshot(_axes(), world, x, scan, seg, params, target, heading)
    return art, scan, seg


# ------------------------------------------------------------------------------ left


def test_one_beam_line_per_beam_to_the_return_or_to_rs(world, params):
    lidar = DiskLidar(n_beams=120)
    scan0 = lidar.scan(world, X)
    r = np.array(scan0.ranges)
    r[5] = np.nan  # a dropped beam is a beam too
    scan = LaserScan(scan0.angle_min, scan0.angle_increment, r, scan0.range_max)
    seg = DiskSegmenter(world).segment(scan, X)
    art = plot_snapshot(_axes(), world, X, scan, seg, params, TARGET)
    segs = art.beams.get_segments()
    assert len(segs) == len(scan) == 120
    off = np.asarray(TARGET)
    starts = np.array([s[0] for s in segs])
    ends = np.array([s[-1] for s in segs])
    np.testing.assert_allclose(starts, np.broadcast_to(X + off, starts.shape))
    valid = scan.valid
    assert 0 < valid.sum() < len(scan)
    np.testing.assert_allclose(ends[valid], scan.points(X)[valid] + off)
    # no return (inf) and dropped (NaN): drawn to the sensing radius
    np.testing.assert_allclose(np.linalg.norm(ends[~valid] - (X + off), axis=1), scan.range_max)


def test_points_are_coloured_by_segment_with_pairwise_different_colours(world, params):
    art, _, seg = _draw(world, params)
    assert seg.n_segments == 3
    assert set(art.points) == {0, 1, 2}
    off = np.asarray(TARGET)
    colours = {}
    for k, coll in art.points.items():
        np.testing.assert_allclose(coll.get_offsets(), seg.points[seg.labels == k] + off)
        face = coll.get_facecolor()
        assert len(face) == 1
        colours[k] = tuple(np.round(face[0], 6))
        # the range curve shows the same segment in the same colour
        np.testing.assert_allclose(art.range_points[k].get_facecolor()[0], face[0])
    assert len(set(colours.values())) == 3, colours
    # the nearest segment is green (Fig. 3.4), the others are not
    assert colours[seg.nearest] == tuple(np.round(to_rgba(NEAREST_COLOR), 6))


def test_segment_palette_never_repeats_nor_uses_the_reserved_colours():
    for n in (1, 2, 8, 9, 40):
        cols = segment_colors(n)
        assert len(cols) == n
        assert len(set(cols)) == n
        assert to_rgba(NEAREST_COLOR) not in cols
        assert to_rgba(CLOSEST_COLOR) not in cols


def test_visible_boundary_is_drawn_for_the_nearest_segment_only(world, params):
    art, _, seg = _draw(world, params)
    assert seg.asked == [seg.nearest]
    ax = art.points[0].axes
    lines = [a for a in ax.get_lines() if a.get_gid() == "boundary"]
    assert lines == [art.boundary]
    xy = np.column_stack(art.boundary.get_data())
    np.testing.assert_allclose(xy, seg.points[seg.labels == seg.nearest] + np.asarray(TARGET))
    assert to_rgba(art.boundary.get_color()) == to_rgba(NEAREST_COLOR)
    assert art.boundary.get_linewidth() > 2.0


def test_no_nearest_segment_no_boundary(params):
    far = SceneWorld(())
    art, scan, seg = _draw(far, params)
    assert seg.nearest == -1 and seg.asked == []
    assert art.boundary is None and art.closest is None and art.theta_star is None
    assert art.points == {} and art.range_points == {}
    assert len(art.no_return.get_offsets()) == len(scan)


def test_closest_point_is_lambda_of_theta_star(world, params):
    art, scan, seg = _draw(world, params)
    ts = seg.theta_star
    np.testing.assert_allclose(
        np.column_stack(art.closest.get_data())[0], seg.points[ts] + np.asarray(TARGET)
    )
    assert to_rgba(art.closest.get_markerfacecolor()) == to_rgba(CLOSEST_COLOR)
    # on the range curve: (θ*, rg(x, θ*)) = (bearing of beam ts, min range)
    th, rg = (float(v[0]) for v in art.theta_star.get_data())
    assert th == pytest.approx(float(_wrap(scan.angles[ts : ts + 1])[0]))
    assert rg == pytest.approx(float(np.nanmin(np.where(scan.valid, scan.ranges, np.nan))))


@pytest.mark.parametrize(
    "x", [(0.1, 0.2), (-3.0, 1.5), (2.5, -4.0), (-1.0, -0.0), (0.0, 3.0)], ids=str
)
def test_rectangle_corners_are_x_and_the_target_plus_minus_ra_e(params, x):
    x = np.asarray(x, dtype=float)
    ra = params.ra
    th = math.pi / 2 + math.atan2(x[1], x[0])
    e = np.array([math.cos(th), math.sin(th)])
    expected = np.array([x - ra * e, x + ra * e, ra * e, -ra * e])
    np.testing.assert_allclose(rectangle_corners(x, ra), expected, atol=1e-12)
    # and as drawn: the patch's vertices, in the user frame
    lidar = DiskLidar(n_beams=36)
    scan = lidar.scan(SceneWorld(()), x)
    seg = DiskSegmenter(SceneWorld(())).segment(scan, x)
    art = plot_snapshot(_axes(), SceneWorld(()), x, scan, seg, params, TARGET)
    got = np.asarray(art.rectangle.get_xy())[:4]
    np.testing.assert_allclose(got, expected + np.asarray(TARGET), atol=1e-12)
    assert art.rectangle.get_linestyle() == "--"
    assert not art.rectangle.get_fill()
    # a rectangle: the long sides are parallel to x (the path to the target), width 2 ra
    np.testing.assert_allclose(np.linalg.norm(got[1] - got[0]), 2 * ra)
    side = got[1] - got[2]
    assert side[0] * x[1] - side[1] * x[0] == pytest.approx(0.0, abs=1e-9)


# ----------------------------------------------------------------------------- right


@pytest.mark.parametrize("heading", [0.0, 0.7])
def test_range_curve_has_one_point_per_beam(world, params, heading):
    art, scan, seg = _draw(world, params, heading=heading)
    pts = [c.get_offsets() for c in art.range_points.values()]
    if art.no_return is not None:
        pts.append(art.no_return.get_offsets())
    allp = np.concatenate(pts)
    assert allp.shape[0] == len(scan)
    bearings = _wrap(scan.angles + heading)
    np.testing.assert_allclose(np.sort(allp[:, 0]), np.sort(bearings))
    assert np.all((allp[:, 0] >= -math.pi) & (allp[:, 0] <= math.pi))
    # returns at their range, no-returns at Rs
    miss = art.no_return.get_offsets()
    np.testing.assert_allclose(miss[:, 1], scan.range_max)
    for k, c in art.range_points.items():
        sel = scan.valid & (seg.labels == k)
        np.testing.assert_allclose(c.get_offsets()[:, 0], bearings[sel])
        np.testing.assert_allclose(c.get_offsets()[:, 1], scan.ranges[sel])


def test_robot_disk_or_dot_and_sensing_disk(world, params, fk):
    art, scan, _ = _draw(world, params)
    off = np.asarray(TARGET)
    assert art.robot.get_radius() == pytest.approx(params.r)
    np.testing.assert_allclose(art.robot.center, X + off)
    assert art.sensing.get_radius() == pytest.approx(scan.range_max)
    point = fk.FakeParams(r=0.0, rs=0.1)
    art0, _, _ = _draw(world, point)
    np.testing.assert_allclose(np.column_stack(art0.robot.get_data())[0], X + off)


def test_segmentation_of_another_scan_is_refused(world, params):
    scan = DiskLidar(n_beams=90).scan(world, X)
    seg = DiskSegmenter(world).segment(DiskLidar(n_beams=45).scan(world, X), X)
    with pytest.raises(ValueError, match="90 beams"):
        plot_snapshot(_axes(), world, X, scan, seg, params, TARGET)


# ----------------------------------------------------------------------- along a run


@pytest.fixture
def approach_arc(fk):
    """Towards the disk at (-4, 0), around it (m = 1), then to the target (m = 0)."""
    a = np.linspace(-8.0, -5.6, 6)
    first = np.column_stack([a, np.zeros_like(a)])
    th = np.linspace(math.pi, math.pi / 2 - 0.3, 12)
    around = np.column_stack([-4.0 + 1.6 * np.cos(th), 1.6 * np.sin(th)])
    s = np.linspace(0.0, 1.0, 8)[1:]
    last = around[-1][None, :] * (1.0 - s[:, None])
    xs = np.vstack([first, around, last])
    modes = [0] * len(first) + [1] * len(around) + [0] * len(last)
    return fk.make_arc(xs, modes)


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", data[16:24])


def test_default_rows_start_enter_middle_of_avoidance_end(approach_arc):
    rows = snapshot_rows(approach_arc)
    assert [tag for _, tag in rows] == ["start", "enter", "avoid", "end"]
    arc = approach_arc
    (i0, _), (i1, _), (i2, _), (i3, _) = rows
    assert i0 == 0 and i3 == len(arc) - 1
    assert arc.m[i1] == 0 and arc.m[i1 + 1] == 1 and arc.t[i1 + 1] == arc.t[i1]
    assert arc.m[i2] == 1
    leave = next(i for i in range(i1 + 1, len(arc) - 1) if arc.m[i] == 1 and arc.m[i + 1] == 0)
    assert abs(arc.t[i2] - 0.5 * (arc.t[i1] + arc.t[leave])) <= 1.0  # one sample of 1 s


def test_rows_at_given_times(approach_arc, fk):
    arc = approach_arc
    rows = snapshot_rows(arc, times=[-5.0, 2.0, 2.5, 1e9])
    assert [i for i, _ in rows] == [0, 2, len(arc) - 1]  # 2.0 and 2.5 share row 2
    assert rows[1][1] == "t2.00s"
    no_jump = fk.make_arc(arc.x[:5], [0] * 5)
    assert [t for _, t in snapshot_rows(no_jump)] == ["start", "middle", "end"]


def test_write_snapshots_rescans_noiselessly_by_default(fk, tmp_path, params, approach_arc):
    backend = matplotlib.get_backend()
    had_pyplot = "matplotlib.pyplot" in sys.modules
    w = SceneWorld((fk.FakeDisk((-4.0, 0.0), 1.0), fk.FakeDisk((-3.0, 4.0), 0.8)))
    scenario = fk.FakeScenario("one/disk", (1.0, 2.0), w)
    run = fk.FakeRun(approach_arc, params)
    lidar = DiskLidar(range=1.5, n_beams=120, noise_std=0.05)
    out = tmp_path / "snaps"
    paths = write_snapshots(scenario, run, lidar, DiskSegmenter(w), out)
    assert [p.name for p in paths] == [
        f"one_disk-snapshot-{i}-{tag}.png"
        for i, tag in enumerate(["start", "enter", "avoid", "end"], start=1)
    ]
    for p in paths:
        assert p.parent == out and p.stat().st_size > 20_000
        wpx, hpx = _png_size(p)
        assert 1200 <= wpx <= 2200 and 600 <= hpx <= 1200, (p.name, wpx, hpx)
    # a noiseless copy of the lidar (sharing its call log) did the four scans
    assert lidar.calls == [0.0] * 4
    assert matplotlib.get_backend() == backend
    assert ("matplotlib.pyplot" in sys.modules) == had_pyplot


def test_write_snapshots_with_noise_is_reproducible(fk, tmp_path, params, approach_arc):
    w = SceneWorld((fk.FakeDisk((-4.0, 0.0), 1.0),))
    scenario = fk.FakeScenario("noisy", (0.0, 0.0), w)
    run = fk.FakeRun(approach_arc, params)
    seen: list[np.ndarray] = []

    class Recording(DiskSegmenter):
        def segment(self, scan, x, heading=0.0):
            seen.append(np.array(scan.ranges))
            return super().segment(scan, x, heading)

    lidar = DiskLidar(range=2.0, n_beams=90, noise_std=0.05)
    a = write_snapshots(scenario, run, lidar, Recording(w), tmp_path / "a", times=[3.0], noise=True)
    b = write_snapshots(scenario, run, lidar, Recording(w), tmp_path / "b", times=[3.0], noise=True)
    assert len(a) == len(b) == 1 and lidar.calls == [0.05, 0.05]
    np.testing.assert_array_equal(seen[0], seen[1])
    exact = DiskLidar(range=2.0, n_beams=90).scan(w, approach_arc.x[3])
    fin = np.isfinite(exact.ranges)
    assert fin.any() and not np.allclose(seen[0][fin], exact.ranges[fin])
