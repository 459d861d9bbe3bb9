"""An animation of a scenario's runs: growing mode-coloured paths, robots, optional scans.

Frames are rendered with one Agg canvas by blitting, and written as they are rendered
(memory stays bounded whatever the number of frames):

* the static picture (workspace, obstacles and their layers, the legend) is drawn
  once, by :func:`~hybridnav.viz.trajectory.plot_trajectories` without its paths;
* at each frame only the path pieces flown since the previous frame (and the new
  switching points) are drawn onto that picture, which is kept as the new background;
* the robots, the scans, the starts, the target and the time label are drawn on top,
  the frame is grabbed, and the background is restored for the next one.

The output format follows the suffix of the path: ``.mp4`` (H.264 through the ffmpeg
binary shipped by ``imageio-ffmpeg``, the ``anim`` extra) or ``.gif`` (through Pillow,
which matplotlib already needs; one global palette taken from a picture of the whole
animation, each frame stored as the rectangle that changed).
"""

from __future__ import annotations

import logging
import math
import struct
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any, Protocol

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from numpy.typing import NDArray

from hybridnav.errors import HybridnavError

from . import _draw, style
from .snapshot import BEAM_COLOR, CLOSEST_COLOR, NEAREST_COLOR, noiseless
from .trajectory import plot_trajectories, trajectory_limits

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]

__all__ = ["POINT_COLOR", "animate_run", "frame_times"]

POINT_COLOR = "#D55E00"
"""The detected points λ(x, θ) of the animation's scans (Okabe–Ito vermilion)."""
MAX_BEAM_LINES = 120
"""At most this many beam lines per robot and frame (every k-th beam); all the
detected points are drawn."""
SUFFIXES = (".mp4", ".gif")
LEGEND_COLUMNS = 4
"""Columns of the legend when it is below the axes."""

_INSTALL_FFMPEG = (
    "writing an MP4 needs the ffmpeg binary of the Python package imageio-ffmpeg: "
    "`pip install imageio-ffmpeg` (or `pip install hybridnav[anim]`), "
    "or ask for a .gif instead"
)


# --------------------------------------------------------------------------------------
# Frame times
# --------------------------------------------------------------------------------------


def frame_times(runs: Sequence[Any], max_frames: int = 400) -> FloatArray:
    """The times of the frames of :func:`animate_run`.

    Every distinct sample time of the runs' arcs when there are at most ``max_frames``
    of them; otherwise ``max_frames`` evenly spaced times from the earliest start to the
    latest end (both included).  A run that ended earlier stays at its last state.
    """
    if max_frames < 1:
        raise ValueError(f"max_frames must be ≥ 1, got {max_frames}")
    arcs = [_draw.arc_of(r) for r in runs]
    ts = [np.asarray(a.t, dtype=np.float64) for a in arcs if len(a)]
    if not ts:
        raise ValueError("frame_times: no run has a sample")
    t0 = min(float(t[0]) for t in ts)
    t1 = max(float(t[-1]) for t in ts)
    total = sum(t.shape[0] for t in ts)
    if total <= max_frames:
        u = np.unique(np.concatenate(ts))
        if u.shape[0] <= max_frames:
            return np.asarray(u, dtype=np.float64)
    if max_frames == 1 or t1 <= t0:
        return np.array([t1], dtype=np.float64)
    return np.linspace(t0, t1, max_frames)


# --------------------------------------------------------------------------------------
# Writers: frames go to disk as they come
# --------------------------------------------------------------------------------------


class _FrameWriter(Protocol):
    def write(self, rgba: NDArray[np.uint8]) -> None: ...

    def close(self) -> None: ...


def _ffmpeg_module() -> Any:
    """imageio_ffmpeg with a working binary, or a HybridnavError saying what to install."""
    try:
        import imageio_ffmpeg
    except ImportError as exc:
        raise HybridnavError(_INSTALL_FFMPEG) from exc
    try:
        imageio_ffmpeg.get_ffmpeg_exe()
    except (RuntimeError, OSError) as exc:
        raise HybridnavError(f"{_INSTALL_FFMPEG} ({exc})") from exc
    return imageio_ffmpeg


class _Mp4Writer:
    """H.264 (yuv420p) through imageio-ffmpeg's pipe to the ffmpeg binary."""

    def __init__(self, module: Any, path: Path, size: tuple[int, int], fps: float) -> None:
        self._gen = module.write_frames(
            str(path),
            size,
            fps=fps,
            codec="libx264",
            pix_fmt_in="rgba",
            quality=7,
            macro_block_size=1,
            ffmpeg_log_level="error",
        )
        self._gen.send(None)

    def write(self, rgba: NDArray[np.uint8]) -> None:
        self._gen.send(rgba)

    def close(self) -> None:
        self._gen.close()


def _gif_palette(reference: Any, keys: Sequence[str]) -> list[int]:
    """256 RGB entries (a flat list of 768 ints): the exact ``keys`` colours and their
    blends with white (antialiased edges), then median-cut colours of ``reference``
    (a picture of the whole animation) for the rest."""
    exact: list[tuple[int, int, int]] = []
    for c in ("#ffffff", "#000000", *keys):
        rgb = np.asarray(to_rgba(c)[:3])
        for t in (1.0, 0.75, 0.5, 0.25):
            v = t * rgb + (1.0 - t) * 1.0
            e = (round(255 * v[0]), round(255 * v[1]), round(255 * v[2]))
            if e not in exact:
                exact.append(e)
    exact = exact[:128]
    rest = reference.quantize(colors=256 - len(exact), method=0, dither=0)
    flat = list(rest.getpalette() or [])[: 3 * (256 - len(exact))]
    pal = [v for e in exact for v in e] + flat
    return pal + [0] * (3 * 256 - len(pal))


class _GifWriter:
    """An animated GIF written frame by frame with one global palette.

    Pillow's own ``save(append_images=...)`` keeps every frame until the end; here the
    header (GIF89a, the 256-colour palette, loop forever) is written first, and each
    frame is quantized to the palette (no dithering) and only the rectangle that differs
    from the previous frame is encoded (Pillow's LZW encoder, ``GifImagePlugin.getdata``),
    with "do not dispose" so the rest stays.
    """

    def __init__(
        self,
        path: Path,
        size: tuple[int, int],
        fps: float,
        reference: Any,
        keys: Sequence[str] = (),
    ) -> None:
        from PIL import Image

        self._Image = Image
        pal = _gif_palette(reference, keys)
        self._palette = Image.new("P", (1, 1))
        self._palette.putpalette(pal)
        self._duration = max(round(1000.0 / fps), 10)
        self._prev: NDArray[np.uint8] | None = None
        self._fp: IO[bytes] = open(path, "wb")  # closed in close()
        w, h = size
        self._fp.write(b"GIF89a" + struct.pack("<HHBBB", w, h, 0xF7, 0, 0) + bytes(pal))
        # NETSCAPE2.0 application extension: loop forever
        self._fp.write(b"!\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", 0) + b"\x00")

    def write(self, rgba: NDArray[np.uint8]) -> None:
        from PIL import GifImagePlugin

        im = (
            self._Image.fromarray(rgba, mode="RGBA")
            .convert("RGB")
            .quantize(palette=self._palette, dither=self._Image.Dither.NONE)
        )
        idx = np.asarray(im, dtype=np.uint8)
        if self._prev is None:
            box = (0, 0, idx.shape[1], idx.shape[0])
        else:
            changed = idx != self._prev
            rows = np.flatnonzero(changed.any(axis=1))
            cols = np.flatnonzero(changed.any(axis=0))
            if rows.size == 0:
                box = (0, 0, 1, 1)
            else:
                box = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        self._prev = idx
        part = im.crop(box)
        for chunk in GifImagePlugin.getdata(
            part, offset=(box[0], box[1]), duration=self._duration, disposal=1
        ):
            self._fp.write(chunk)

    def close(self) -> None:
        if not self._fp.closed:
            self._fp.write(b";")
            self._fp.close()


def _key_colors() -> list[str]:
    """The colours the animation draws with (kept exact in a GIF's palette)."""
    return [
        *style.MODE_COLORS.values(),
        style.TARGET_COLOR,
        style.OBSTACLE_FACE,
        style.OBSTACLE_EDGE,
        style.WORKSPACE_OUTSIDE,
        style.DILATION_COLOR,
        BEAM_COLOR,
        POINT_COLOR,
        NEAREST_COLOR,
        CLOSEST_COLOR,
        "#808080",
        "#404040",
    ]


# --------------------------------------------------------------------------------------
# Drawing helpers
# --------------------------------------------------------------------------------------


def _pieces(
    xy: FloatArray, j: NDArray[np.int64], m: NDArray[np.int64], a: int, b: int
) -> tuple[list[FloatArray], list[int]]:
    """Mode-constant polylines of the flow segments i → i + 1 for a ≤ i < b (as
    :func:`~hybridnav.viz._draw.flow_pieces`: no join across a jump or a NaN row)."""
    if b <= a:
        return [], []
    i = np.arange(a, b)
    ok = (j[i + 1] == j[i]) & np.all(np.isfinite(xy[i]), axis=1)
    ok &= np.all(np.isfinite(xy[i + 1]), axis=1)
    idx = i[ok]
    if idx.size == 0:
        return [], []
    mm = m[idx]
    breaks = np.flatnonzero((np.diff(idx) != 1) | (np.diff(mm) != 0)) + 1
    out: list[FloatArray] = []
    modes: list[int] = []
    for group in np.split(idx, breaks):
        s, e = int(group[0]), int(group[-1]) + 1
        out.append(xy[s : e + 1])
        modes.append(int(m[s]))
    return out, modes


def _layout(
    world: Any,
    runs: Sequence[Any],
    params: Any,
    target: Sequence[float],
    dpi: int,
    n_handles: int,
) -> tuple[int, int, str]:
    """(width, height) in pixels (multiples of 16) fitting the plotted region's aspect,
    and where the legend goes (``"below"`` a wide region, ``"right"`` of a tall one).

    Allowance for the decorations: ~0.9 in of y label and ticks, ~0.8 in of title and
    x label, the legend below (~0.25 in + 0.2 in a row) or ~3.2 in of it on the right.
    """
    x0, x1, y0, y1 = trajectory_limits(world, runs, params, target)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    if aspect < 1 / 1.3:
        where = "below"
        w_in = 9.0
        legend_h = 0.25 + 0.2 * math.ceil(n_handles / LEGEND_COLUMNS)
        h_in = min(max((w_in - 0.9) * aspect + 0.8 + legend_h, 3.5), 11.0)
    else:
        where = "right"
        h_in = 7.0
        w_in = min(max((h_in - 0.8) / aspect + 0.9 + 3.2, 6.0), 12.0)
    wpx = 16 * max(round(w_in * dpi / 16), 2)
    hpx = 16 * max(round(h_in * dpi / 16), 2)
    return wpx, hpx, where


def _legend_handles(obstacles: bool, r: float, scans: bool, segments: bool) -> list[Any]:
    """The legend of :func:`plot_trajectories` plus the scan's entries."""
    h: list[Any] = list(style.mode_legend_handles())
    h += style.jump_legend_handles()
    h.append(style.start_legend_handle())
    h.append(style.target_legend_handle())
    if obstacles:
        h.append(
            Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, label="obstacle")
        )
        h += style.layer_legend_handles(("ra", "ra+gamma"))
    if r > 0:
        h.append(
            Patch(facecolor="#d9d9d9", edgecolor="black", label=f"robot (r = {r:g} m), mode colour")
        )
    if scans:
        h.append(Line2D([], [], color=BEAM_COLOR, linewidth=1.0, label="LiDAR beams"))
        h.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=3,
                color=POINT_COLOR,
                label="detected points",
            )
        )
    if segments:
        h.append(Line2D([], [], color=NEAREST_COLOR, linewidth=2.4, label="ðO$_k$ (nearest)"))
        h.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markerfacecolor=CLOSEST_COLOR,
                markeredgecolor="black",
                label=r"$\Pi = \lambda(\mathbf{x},\theta^*)$",
            )
        )
    return h


class _Scanner:
    """The per-frame scan of each robot: beams, points, and with a perception ðO_k, Π."""

    def __init__(
        self,
        ax: Any,
        scene: Any,
        lidar: Any,
        perception: Any,
        off: FloatArray,
        rng: np.random.Generator,
    ) -> None:
        self.scene = scene
        self.lidar = lidar
        self.perception = perception
        self.off = off
        self.rng = rng
        # one NaN-separated Line2D per kind: one path to draw, however many beams
        (self.beams,) = ax.plot(
            [], [], color=BEAM_COLOR, linewidth=0.4, alpha=0.8, zorder=2.6, animated=True
        )
        self.points = ax.scatter(
            [], [], s=3.0, color=[to_rgba(POINT_COLOR)], linewidths=0, zorder=3.1
        )
        self.points.set_animated(True)
        (self.boundary,) = ax.plot(
            [],
            [],
            color=NEAREST_COLOR,
            linewidth=2.4,
            solid_capstyle="round",
            zorder=3.2,
            animated=True,
        )
        self.closest = ax.scatter(
            [],
            [],
            s=22.0,
            color=[to_rgba(CLOSEST_COLOR)],
            edgecolors="black",
            linewidths=0.4,
            zorder=3.3,
        )
        self.closest.set_animated(True)

    def update(self, positions: FloatArray) -> list[Any]:
        """Scan at each position (target frame); returns the artists to draw."""
        beams: list[FloatArray] = []
        pts: list[FloatArray] = []
        bds: list[FloatArray] = []
        pis: list[FloatArray] = []
        gap = np.full((1, 2), np.nan)
        for x in positions:
            scan = self.lidar.scan(self.scene, x, heading=0.0, rng=self.rng)
            n = len(scan)
            valid = np.asarray(scan.valid, dtype=bool)
            rs = float(scan.range_max)
            r = np.where(valid, np.asarray(scan.ranges, dtype=np.float64), rs)
            th = np.asarray(scan.angles, dtype=np.float64)
            ends = np.column_stack([x[0] + r * np.cos(th), x[1] + r * np.sin(th)]) + self.off
            step = max(1, math.ceil(n / MAX_BEAM_LINES))
            e = ends[::step]
            fan = np.empty((3 * e.shape[0], 2))
            fan[0::3] = x + self.off
            fan[1::3] = e
            fan[2::3] = np.nan
            beams.append(fan)
            pts.append(ends[valid])
            if self.perception is not None:
                seg = self.perception.segment(scan, x, heading=0.0)
                k = int(seg.nearest)
                if 0 <= k < int(seg.n_segments):
                    bd = np.asarray(seg.boundary(k), dtype=np.float64).reshape(-1, 2)
                    if bd.shape[0] >= 1:
                        bds += [bd + self.off, gap]
                ts = int(seg.theta_star)
                sp = np.asarray(seg.points, dtype=np.float64).reshape(-1, 2)
                if 0 <= ts < sp.shape[0] and np.all(np.isfinite(sp[ts])):
                    pis.append(sp[ts] + self.off)
        fans = np.concatenate(beams) if beams else np.zeros((0, 2))
        self.beams.set_data(fans[:, 0], fans[:, 1])
        self.points.set_offsets(np.concatenate(pts) if pts else np.zeros((0, 2)))
        out: list[Any] = [self.beams, self.points]
        if self.perception is not None:
            b = np.concatenate(bds) if bds else np.zeros((0, 2))
            self.boundary.set_data(b[:, 0], b[:, 1])
            self.closest.set_offsets(np.asarray(pis).reshape(-1, 2))
            out += [self.boundary, self.closest]
        return out


# --------------------------------------------------------------------------------------
# The animation
# --------------------------------------------------------------------------------------


def animate_run(
    scenario: Any,
    result: Any,
    out_path: Path,
    lidar: Any = None,
    fps: float = 20,
    max_frames: int = 400,
    dpi: int = 100,
    *,
    perception: Any = None,
    noise: bool = False,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write an animation of every run of ``result`` in ``scenario``'s world.

    Parameters
    ----------
    scenario:
        Supplies ``name``, ``target`` (user frame) and ``world`` (target frame; with a
        lidar, ``world.scene`` is what it scans).
    result:
        ``result.runs``: ``RunResult``-like objects (``.arc``, ``.params``, ``.status``);
        the first run's parameters give r, ra and γ.
    out_path:
        ``*.mp4`` (needs imageio-ffmpeg; a :class:`~hybridnav.errors.HybridnavError`
        saying so otherwise) or ``*.gif`` (Pillow).  The parent directory is created.
    lidar:
        When given (``Lidar2D``-like: ``scan(scene, x, heading, rng)``), each robot
        scans the true world at each frame: a fan of its beams (at most
        :data:`MAX_BEAM_LINES` lines) and all its detected points are drawn.  The scan
        is noiseless unless ``noise`` (then drawn from ``default_rng(seed)``).
    perception:
        With a lidar, a ``ScanPerception``-like ``segment(scan, x)``: the nearest
        obstacle's visible boundary ðO_k (green) and Π = λ(x, θ*) (pink) are drawn too.
    fps, max_frames, dpi:
        Frame rate; the arcs are shown at :func:`frame_times` (at most ``max_frames``
        frames); pixels per inch of the ~9-inch-wide frame.
    progress:
        ``progress(done, total)`` after each frame.

    Returns ``out_path``.
    """
    out = Path(out_path)
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise HybridnavError(
            f"animation file {out.name!r}: the suffix must be .mp4 or .gif, "
            f"got {suffix or 'none'!r}"
        )
    if not fps > 0:
        raise HybridnavError(f"animation fps must be > 0, got {fps!r}")
    ffmpeg = _ffmpeg_module() if suffix == ".mp4" else None
    runs = list(result.runs)
    if not runs:
        raise HybridnavError("animate_run: the result has no runs")
    world = scenario.world
    if int(getattr(world, "dimension", 2)) != 2:
        raise HybridnavError("animate_run draws 2D worlds only")
    params = runs[0].params
    target = tuple(float(v) for v in scenario.target)[:2]
    off = _draw.as_offset(target)
    r = max(float(params.r), 0.0)
    times = frame_times(runs, max_frames)
    arcs = [_draw.arc_of(run) for run in runs]
    xys = [np.asarray(a.x, dtype=np.float64)[:, :2] + off for a in arcs]
    js = [np.asarray(a.j, dtype=np.int64) for a in arcs]
    ms = [np.asarray(a.m, dtype=np.int64) for a in arcs]
    ts = [np.asarray(a.t, dtype=np.float64) for a in arcs]
    jumps = [_draw.jump_rows(a) for a in arcs]

    # ------------------------------------------------------------------ the figure
    scans, segments = lidar is not None, lidar is not None and perception is not None
    n_handles = len(_legend_handles(bool(world.obstacles), r, scans, segments))
    wpx, hpx, where = _layout(world, runs, params, target, dpi, n_handles)
    fig = Figure(figsize=(wpx / dpi, hpx / dpi), dpi=dpi, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    art = plot_trajectories(ax, world, runs, params, target, legend=None, linewidth=1.8)
    # a figure legend "outside": constrained layout reserves its room (never clipped)
    fig.legend(
        handles=_legend_handles(bool(art.obstacles), r, scans, segments),
        loc="outside lower center" if where == "below" else "outside right upper",
        ncol=LEGEND_COLUMNS if where == "below" else 1,
        fontsize=8,
        frameon=False,
    )
    for a in (*art.paths, *art.robots, *art.jumps_enter, *art.jumps_leave, *art.failures):
        a.remove()
    overlay: list[Any] = [a for a in (art.starts, art.target) if a is not None]
    for a in overlay:
        a.set_animated(True)
    n_runs = len(runs)
    ax.set_title(
        f"{scenario.name}: {n_runs} run{'s' if n_runs != 1 else ''}"
        + (", LiDAR scans" if lidar is not None else ""),
        fontsize=11,
    )

    new_paths = LineCollection([], linewidths=1.8, capstyle="round", joinstyle="round", zorder=2)
    new_paths.set_animated(True)
    ax.add_collection(new_paths, autolim=False)
    (enter_marks,) = ax.plot(
        [],
        [],
        linestyle="none",
        marker=style.ENTER_MARKER,
        markersize=6,
        markeredgecolor="black",
        markeredgewidth=0.8,
        markerfacecolor="white",
        zorder=4,
        animated=True,
    )
    (leave_marks,) = ax.plot(
        [],
        [],
        linestyle="none",
        marker=style.LEAVE_MARKER,
        markersize=6,
        markeredgecolor="black",
        markeredgewidth=0.8,
        markerfacecolor="black",
        zorder=4,
        animated=True,
    )
    disks: list[Circle] = []
    if r > 0:
        for _ in runs:
            c = Circle((0.0, 0.0), r, edgecolor="black", linewidth=0.9, zorder=3.5, animated=True)
            ax.add_patch(c)
            disks.append(c)
    dots = ax.scatter(
        np.zeros(n_runs),
        np.zeros(n_runs),
        s=14.0 if r == 0 else 6.0,
        color="black",
        edgecolors="black",
        linewidths=0.5,
        zorder=3.6,
    )
    dots.set_animated(True)
    clock = ax.text(
        0.012,
        0.985,
        "",
        transform=ax.transAxes,
        ha="left",
        va="top",
        fontsize=10,
        family="monospace",
        bbox={"boxstyle": "round,pad=0.25", "facecolor": "white", "alpha": 0.85, "lw": 0.5},
        zorder=6,
        animated=True,
    )
    scanner = None
    if lidar is not None:
        sensor = lidar if noise else noiseless(lidar)
        scanner = _Scanner(ax, world.scene, sensor, perception, off, np.random.default_rng(seed))

    canvas.draw()  # static picture; animated artists are left out
    fig.set_layout_engine("none")  # keep the layout of this draw
    background = canvas.copy_from_bbox(fig.bbox)

    def rows_at(t: float) -> list[int]:
        return [
            min(max(int(np.searchsorted(tt, t, side="right")) - 1, 0), len(tt) - 1) for tt in ts
        ]

    def draw_growth(prev: list[int], cur: list[int]) -> None:
        segs: list[FloatArray] = []
        cols: list[tuple[float, float, float, float]] = []
        ein: list[FloatArray] = []
        eout: list[FloatArray] = []
        for k in range(n_runs):
            p, mm = _pieces(xys[k], js[k], ms[k], prev[k], cur[k])
            segs += p
            cols += [style.mode_rgba(m) for m in mm]
            enter, leave = jumps[k]
            ein += [xys[k][i] for i in enter if prev[k] <= i < cur[k]]
            eout += [xys[k][i] for i in leave if prev[k] <= i < cur[k]]
        if segs:
            new_paths.set_segments(segs)
            new_paths.set_colors(cols)
            ax.draw_artist(new_paths)
        for line, pts in ((enter_marks, ein), (leave_marks, eout)):
            if pts:
                a = np.asarray(pts)
                line.set_data(a[:, 0], a[:, 1])
                ax.draw_artist(line)

    def draw_overlay(cur: list[int], t: float) -> None:
        pos = np.array([xys[k][cur[k]] for k in range(n_runs)])
        face = [style.mode_rgba(int(ms[k][cur[k]])) for k in range(n_runs)]
        if scanner is not None:
            for a in scanner.update(pos - off):
                ax.draw_artist(a)
        for a in overlay:
            ax.draw_artist(a)
        for k, c in enumerate(disks):
            c.set_center((float(pos[k, 0]), float(pos[k, 1])))
            fc = face[k]
            c.set_facecolor((fc[0], fc[1], fc[2], 0.45))
            ax.draw_artist(c)
        dots.set_offsets(pos)
        dots.set_facecolor(face if r == 0 else "black")
        ax.draw_artist(dots)
        clock.set_text(f"t = {t:7.2f} s")
        ax.draw_artist(clock)

    def grab() -> NDArray[np.uint8]:
        """The canvas as a contiguous (h, w, 4) RGBA copy, cropped to even sizes."""
        buf = np.asarray(canvas.buffer_rgba())
        h, w = buf.shape[0] - buf.shape[0] % 2, buf.shape[1] - buf.shape[1] % 2
        return np.array(buf[:h, :w], copy=True, order="C")

    # the GIF's palette: the whole animation in one picture (all paths, the first and
    # the last robots and scans), so every colour a frame will show is in it
    zero = [0] * n_runs
    last = rows_at(float(times[-1]))
    first = rows_at(float(times[0]))
    reference = None
    if suffix == ".gif":
        from PIL import Image

        draw_growth(zero, last)
        draw_overlay(first, float(times[0]))
        draw_overlay(last, float(times[-1]))
        reference = Image.fromarray(grab(), mode="RGBA").convert("RGB")
        canvas.restore_region(background)
    first_frame = grab()
    size = (first_frame.shape[1], first_frame.shape[0])

    out.parent.mkdir(parents=True, exist_ok=True)
    writer: _FrameWriter
    if ffmpeg is not None:
        writer = _Mp4Writer(ffmpeg, out, size, float(fps))
    else:
        writer = _GifWriter(out, size, float(fps), reference, _key_colors())
    n_frames = int(times.shape[0])
    done = False
    try:
        prev = zero
        for f, t in enumerate(times):
            cur = rows_at(float(t))
            canvas.restore_region(background)
            draw_growth(prev, cur)
            background = canvas.copy_from_bbox(fig.bbox)
            draw_overlay(cur, float(t))
            writer.write(grab())
            prev = cur
            if progress is not None:
                progress(f + 1, n_frames)
        done = True
    finally:
        writer.close()
        if not done:  # no half-written animation left behind
            out.unlink(missing_ok=True)
    log.debug("wrote %d frames to %s", n_frames, out)
    return out
