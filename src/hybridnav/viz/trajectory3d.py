"""Robot paths in 3D space, coloured by mode, through convex obstacles (Figs. 5.3, 5.4, 5.6).

What the chapter-5 figures show: the obstacles as translucent surfaces, each path
coloured by the mode that flowed along it (m = 0 move-to-target, m = 1 obstacle
avoidance, the colours of :mod:`hybridnav.viz.style`), its start, the hit points h where
the robot switched to avoidance, the target, and, for every avoidance phase, a patch of
the plane P(h, a) the robot's centre stays in during that phase.

P(h, a) is the plane through the hit point h with unit normal a = A(h) of (5.22); since
a = h × hπ/‖h × hπ‖ is orthogonal to h, it also contains the target: it is the plane
through the target with normal a.  Coordinates are drawn in the USER frame (target-frame
states and worlds shifted by the scenario's target).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d import Axes3D
from mpl_toolkits.mplot3d.art3d import Line3D, Line3DCollection, Poly3DCollection
from numpy.typing import NDArray

from hybridnav.hybrid.arc import HybridArc, JumpEvent

from . import _draw, style

FloatArray = NDArray[np.float64]

REACHED = "reached"

MODE_LABELS_3D: dict[int, str] = {
    0: "move-to-target (m = 0)",
    1: "obstacle avoidance (m = 1)",
}
"""Legend text of the two modes of chapter 5 (no clockwise/counter-clockwise there)."""

MODES_3D: tuple[int, ...] = (0, 1)

OBSTACLE_ALPHA = 0.42
PLANE_ALPHA = 0.16
PLANE_COLOR = style.MODE_COLORS[1]
PLANE_EDGE_ALPHA = 0.55
HIT_MARKER = style.ENTER_MARKER

DEFAULT_ELEV = 24.0
DEFAULT_AZIM = -58.0
DEFAULT_RESOLUTION = 24
"""Latitude bands of sphere and ellipsoid meshes (polytopes and boxes are exact)."""


class Shape3DLike(Protocol):
    """A 3D obstacle (``hybridnav.geometry.shapes3d``): a triangle mesh for plots."""

    def mesh(self, resolution: int = ...) -> tuple[NDArray[Any], NDArray[Any]]: ...


class World3DLike(Protocol):
    """Obstacles plus an optional workspace (``Workspace3D``), in the target frame."""

    @property
    def obstacles(self) -> Sequence[Any]: ...

    @property
    def workspace(self) -> Any: ...


@dataclass(frozen=True)
class AvoidancePhase:
    """One stretch of an arc in obstacle avoidance, from the jump into m = 1 on."""

    run: int
    """Index of the run in the list drawn."""
    first: int
    """Row of the arc just after the jump into avoidance."""
    last: int
    """Last row of the phase: the row before the jump back to m = 0, or the arc's end."""
    h: FloatArray
    """The hit point h (target frame): q_after.h of the jump, else the jump's x."""
    a: FloatArray
    """The unit normal a of the plane P(h, a) (target frame), or NaNs if the state has none."""


@dataclass
class Trajectory3DArtists:
    """The artists :func:`plot_trajectories_3d` added, by role (for callers and tests)."""

    obstacles: list[Poly3DCollection] = field(default_factory=list)
    """One translucent surface per obstacle, in ``world.obstacles`` order."""
    edges: list[Line3DCollection] = field(default_factory=list)
    """The edges of the polyhedral obstacles (boxes, polytopes)."""
    workspace: list[Any] = field(default_factory=list)
    paths: list[Line3DCollection] = field(default_factory=list)
    """One mode-coloured Line3DCollection per run, in run order: the parts in view."""
    path_modes: list[NDArray[np.int64]] = field(default_factory=list)
    """The mode of each polyline of ``paths[k]`` (the colour's source)."""
    hidden_paths: list[Line3DCollection] = field(default_factory=list)
    """Per run, the parts of the path behind an obstacle (drawn under the surfaces)."""
    hidden_modes: list[NDArray[np.int64]] = field(default_factory=list)
    view: tuple[float, float] | None = None
    """The (elev, azim) of the view, in degrees."""
    planes: list[Poly3DCollection] = field(default_factory=list)
    """One patch of P(h, a) per avoidance phase, in the order of ``phases``."""
    phases: list[AvoidancePhase] = field(default_factory=list)
    starts: Line3D | None = None
    target: Line3D | None = None
    hits: Line3D | None = None
    """The hit points h of all the runs (user frame)."""
    leaves: Line3D | None = None
    """The points where the runs jumped back to move-to-target."""
    hit_points: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    """Every hit point h drawn (user frame), visible or not, in phase order."""
    hidden_markers: dict[str, Line3D] = field(default_factory=dict)
    """The markers an obstacle hides, by kind (``"starts"``, ``"hit-points"``,
    ``"jumps-leave"``), drawn under the obstacle surfaces."""
    failures: list[Line3D] = field(default_factory=list)
    legend: Any = None
    limits: tuple[FloatArray, FloatArray] | None = None
    """The (lo, hi) corners of the view box (user frame)."""


def as_offset_3d(target: Sequence[float] | FloatArray) -> FloatArray:
    """The target as a length-3 float array: the shift from target frame to user frame."""
    v = np.asarray(target, dtype=np.float64).reshape(-1)
    if v.shape != (3,):
        raise ValueError(f"target must have 3 coordinates, got {v.shape[0]}")
    return v


def mode_pieces_3d(
    xyz: FloatArray, arc: HybridArc, hidden: NDArray[np.bool_] | None = None
) -> tuple[list[FloatArray], NDArray[np.int64], NDArray[np.bool_]]:
    """The arc's path cut into polylines of one mode (and one visibility) on one flow
    interval.

    As :func:`hybridnav.viz._draw.flow_pieces`, in 3D: segment i joins rows i and i + 1
    and takes the mode of row i (the mode that flowed along it); the two rows of a jump
    are not joined, nor rows with a non-finite coordinate.  ``hidden`` (one flag per
    segment) also cuts a polyline where it changes.  Returns (polylines, each (k, 3) with
    k ≥ 2; mode of each polyline; hidden flag of each polyline).
    """
    n = len(arc)
    empty = np.zeros(0, dtype=np.int64)
    none = np.zeros(0, dtype=np.bool_)
    if n < 2:
        return [], empty, none
    finite = np.all(np.isfinite(xyz), axis=1)
    keep = (arc.j[1:] == arc.j[:-1]) & finite[:-1] & finite[1:]
    seg_mode = np.asarray(arc.m[:-1], dtype=np.int64)
    seg_hidden = (
        np.zeros(n - 1, dtype=np.bool_) if hidden is None else np.asarray(hidden, dtype=np.bool_)
    )
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        return [], empty, none
    change = (np.diff(seg_mode[idx]) != 0) | (np.diff(seg_hidden[idx]) != 0)
    breaks = np.flatnonzero((np.diff(idx) != 1) | change) + 1
    pieces: list[FloatArray] = []
    modes: list[int] = []
    flags: list[bool] = []
    for group in np.split(idx, breaks):
        a, b = int(group[0]), int(group[-1]) + 1
        pieces.append(np.asarray(xyz[a : b + 1], dtype=np.float64))
        modes.append(int(seg_mode[a]))
        flags.append(bool(seg_hidden[a]))
    return pieces, np.asarray(modes, dtype=np.int64), np.asarray(flags, dtype=np.bool_)


def view_direction(elev: float, azim: float) -> FloatArray:
    """The unit vector from the scene towards the viewer of ``view_init(elev, azim)``."""
    e, a = math.radians(elev), math.radians(azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def hidden_points(
    world: World3DLike,
    points: FloatArray,
    direction: FloatArray,
    resolution: int = DEFAULT_RESOLUTION,
) -> NDArray[np.bool_]:
    """Which points (target frame) an obstacle hides from a viewer far along
    ``direction`` (orthographic view): the ray from the point towards the viewer meets
    an obstacle.  Uses the shape's exact ``ray_distance`` when it has one, else its
    mesh; a bounding sphere of the mesh culls first."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    d = np.asarray(direction, dtype=np.float64)
    d = d / float(np.linalg.norm(d))
    out = np.zeros(pts.shape[0], dtype=np.bool_)
    good = np.all(np.isfinite(pts), axis=1)
    for o in world.obstacles:
        v, t = obstacle_mesh(o, resolution)
        c = 0.5 * (v.min(axis=0) + v.max(axis=0))
        rad = float(np.max(np.linalg.norm(v - c, axis=1))) * (1.0 + 1e-9)
        w = c - pts
        along = w @ d
        far2 = np.einsum("ij,ij->i", w, w)
        maybe = good & ~out & ((far2 <= rad * rad) | ((along > 0) & (far2 - along**2 <= rad * rad)))
        idx = np.flatnonzero(maybe)
        if idx.size == 0:
            continue
        ray = getattr(o, "ray_distance", None)
        if callable(ray):
            for i in idx:
                if math.isfinite(float(ray(pts[i], d))):
                    out[i] = True
        else:
            out[idx] |= _rays_hit_mesh(pts[idx], d, v[t])
    return out


def _rays_hit_mesh(origins: FloatArray, d: FloatArray, tris: FloatArray) -> NDArray[np.bool_]:
    """Möller–Trumbore: does the ray o + s·d, s > 0, meet a triangle, for each origin."""
    e1 = tris[:, 1] - tris[:, 0]
    e2 = tris[:, 2] - tris[:, 0]
    pv = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, pv)
    ok = np.abs(det) > 1e-15
    e1, e2, pv, det, v0 = e1[ok], e2[ok], pv[ok], det[ok], tris[ok, 0]
    hit = np.zeros(origins.shape[0], dtype=np.bool_)
    inv = 1.0 / det
    for start in range(0, origins.shape[0], 256):
        o = origins[start : start + 256]
        tv = o[:, None, :] - v0[None, :, :]
        u = np.einsum("ptk,tk->pt", tv, pv) * inv
        qv = np.cross(tv, e1[None, :, :])
        v = (qv @ d) * inv
        s = np.einsum("ptk,tk->pt", qv, e2) * inv
        inside = (u >= 0) & (v >= 0) & (u + v <= 1) & (s > 1e-12)
        hit[start : start + 256] = inside.any(axis=1)
    return hit


def choose_view(
    world: World3DLike,
    paths: Sequence[tuple[FloatArray, NDArray[np.int64]]],
    *,
    resolution: int = DEFAULT_RESOLUTION,
    default: tuple[float, float] = (DEFAULT_ELEV, DEFAULT_AZIM),
    samples: int = 300,
) -> tuple[float, float]:
    """A view (elev, azim) that hides little of the paths behind the obstacles.

    ``paths``: (points (n, 3), mode of each point) per run, target frame.  Scores every
    view of a grid (azimuth every 30°, elevation 20° or 35°) by the share of sampled path
    points hidden, avoidance points (m ≠ 0) counting three times, plus a small penalty
    for turning away from ``default``; returns the best.
    """
    pts: list[FloatArray] = []
    wts: list[FloatArray] = []
    for xyz, m in paths:
        if len(xyz) == 0:
            continue
        step = max(1, len(xyz) // samples)
        pts.append(xyz[::step])
        wts.append(np.where(np.asarray(m)[::step] != 0, 3.0, 1.0))
    if not pts or not world.obstacles:
        return default
    p = np.vstack(pts)
    w = np.concatenate(wts)
    total = float(w.sum())
    best = (math.inf, default)
    for elev in (default[0], 35.0):
        for k in range(12):
            azim = (default[1] + 30.0 * k + 180.0) % 360.0 - 180.0
            hidden = hidden_points(world, p, view_direction(elev, azim), resolution)
            turn = abs((azim - default[1] + 180.0) % 360.0 - 180.0) / 180.0
            score = float(w[hidden].sum()) / total + 0.03 * turn + 0.01 * (elev != default[0])
            if score < best[0] - 1e-12:
                best = (score, (elev, azim))
    return best[1]


def _vec3(v: Any) -> FloatArray | None:
    if v is None:
        return None
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    return a if a.shape == (3,) and np.all(np.isfinite(a)) else None


def avoidance_phases(arc: HybridArc, run: int = 0) -> list[AvoidancePhase]:
    """The avoidance phases of an arc: one per jump into m ≠ 0, with its h and a."""
    events: dict[int, JumpEvent] = {int(e.index): e for e in arc.jumps}
    enter, _ = _draw.jump_rows(arc)
    order = sorted(events)
    n = len(arc)
    out: list[AvoidancePhase] = []
    for i in enter:
        ev = events.get(i)
        if ev is None:
            continue
        later = [k for k in order if k > i]
        last = later[0] if later else n - 1
        h = _vec3(getattr(ev.q_after, "h", None))
        if h is None:
            h = np.asarray(ev.x, dtype=np.float64).reshape(-1)[:3]
        a = _vec3(getattr(ev.q_after, "a", None))
        if a is not None and float(np.linalg.norm(a)) > 0.0:
            a = a / float(np.linalg.norm(a))
        else:
            a = np.full(3, np.nan)
        out.append(AvoidancePhase(run, min(i + 1, n - 1), last, h, a))
    return out


def plane_basis(h: FloatArray, a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """An orthonormal basis (e1, e2) of the plane ⟂ a: e1 along P(a)h when h ≠ 0."""
    a = a / float(np.linalg.norm(a))
    e1 = h - a * float(a @ h)
    if float(np.linalg.norm(e1)) < 1e-9 * max(1.0, float(np.linalg.norm(h))):
        ref = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = ref - a * float(a @ ref)
    e1 = e1 / float(np.linalg.norm(e1))
    e2 = np.cross(a, e1)
    return e1, e2


def plane_patch(h: FloatArray, a: FloatArray, points: FloatArray, pad: float) -> FloatArray:
    """The four corners (4, 3) of a rectangle of the plane through 0 with normal a that
    holds the projections of ``points`` (and h), grown by ``pad`` on every side."""
    e1, e2 = plane_basis(h, a)
    pts = np.vstack([points.reshape(-1, 3), h.reshape(1, 3)])
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    u = pts @ e1
    v = pts @ e2
    u0, u1 = float(u.min()) - pad, float(u.max()) + pad
    v0, v1 = float(v.min()) - pad, float(v.max()) + pad
    return np.array([u0 * e1 + v0 * e2, u1 * e1 + v0 * e2, u1 * e1 + v1 * e2, u0 * e1 + v1 * e2])


LIGHT_DIRECTION = np.array([-0.45, -0.55, 0.70]) / np.linalg.norm([-0.45, -0.55, 0.70])
"""Unit vector towards the light of the obstacle shading (from the viewer's upper left)."""


def shaded_face_colors(
    vertices: FloatArray, triangles: NDArray[Any], color: str, alpha: float
) -> FloatArray:
    """(T, 4) RGBA colours of outward-oriented triangles under a fixed light: ambient 0.55
    plus Lambert 0.45·max(0, n·l), so the surfaces read as solids."""
    tri = vertices[np.asarray(triangles, dtype=np.int64)]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, norm, out=np.zeros_like(n), where=norm > 0)
    k = 0.55 + 0.45 * np.clip(n @ LIGHT_DIRECTION, 0.0, 1.0)
    base = np.asarray(to_rgba(color), dtype=np.float64)
    rgba = np.empty((tri.shape[0], 4))
    rgba[:, :3] = np.clip(base[None, :3] * k[:, None] * 1.15, 0.0, 1.0)
    rgba[:, 3] = alpha
    return rgba


def obstacle_mesh(shape: Any, resolution: int = DEFAULT_RESOLUTION) -> tuple[FloatArray, Any]:
    """(vertices, triangles) of a shape's plot mesh."""
    v, t = shape.mesh(resolution)
    return np.asarray(v, dtype=np.float64), np.asarray(t, dtype=np.int64)


def polyhedral_edges(shape: Any) -> FloatArray | None:
    """The (E, 2, 3) edges of a box or polytope, None for a smooth shape."""
    poly = shape.to_polytope() if hasattr(shape, "to_polytope") else shape
    edges = getattr(poly, "edges", None)
    if edges is None:
        return None
    e = np.asarray(edges, dtype=np.float64)
    return e if e.ndim == 3 and e.shape[1:] == (2, 3) else None


def _plane_pad(params: Any, span: float) -> float:
    """Margin of a plane patch around its path: a little more than the band width."""
    ra = float(getattr(params, "ra", 0.0))
    gamma = float(getattr(params, "gamma", 0.0))
    return max(ra + gamma, 0.08 * span, 1e-3)


def _run_xyz(run: Any, off: FloatArray) -> tuple[HybridArc, FloatArray]:
    arc = _draw.arc_of(run)
    x = np.asarray(arc.x, dtype=np.float64)
    if len(arc) and (x.ndim != 2 or x.shape[1] != 3):
        raise ValueError(f"a 3D path needs (n, 3) states, got {x.shape}")
    return arc, x.reshape(-1, 3) + off


def trajectory_limits_3d(
    world: World3DLike,
    runs: Sequence[Any],
    params: Any,
    target: Sequence[float] = (0.0, 0.0, 0.0),
    *,
    resolution: int = DEFAULT_RESOLUTION,
    pad: float = 0.04,
    min_ratio: float = 0.25,
) -> tuple[FloatArray, FloatArray]:
    """User-frame view box (lo, hi) of :func:`plot_trajectories_3d`.

    The box holding the target, every obstacle, every path and its plane patches
    (the workspace's box when there is one), grown by ``pad`` of its largest side; a side
    shorter than ``min_ratio`` of the largest is widened about its centre, so a flat
    scene keeps some depth (the aspect stays equal: the box aspect follows the sides).
    """
    off = as_offset_3d(target)
    pts: list[FloatArray] = [off.reshape(1, 3) + np.array([[-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]])]
    ws = world.workspace
    if ws is not None:
        b = np.asarray(ws.bounds, dtype=np.float64)
        pts = [np.vstack([b[:3], b[3:]]) + off]
    else:
        for o in world.obstacles:
            v, _ = obstacle_mesh(o, resolution)
            pts.append(v + off)
        for k, run in enumerate(runs):
            arc, xyz = _run_xyz(run, off)
            good = xyz[np.all(np.isfinite(xyz), axis=1)]
            if good.size:
                pts.append(good)
            for ph in avoidance_phases(arc, k):
                if np.all(np.isfinite(ph.a)):
                    seg = xyz[ph.first : ph.last + 1] - off
                    span = _span(seg)
                    pts.append(plane_patch(ph.h, ph.a, seg, _plane_pad(params, span)) + off)
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    side = float(np.max(hi - lo))
    p = pad * side
    lo, hi = lo - p, hi + p
    side = float(np.max(hi - lo))
    mid = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo), 0.5 * min_ratio * side)
    return mid - half, mid + half


def _span(points: FloatArray) -> float:
    good = points[np.all(np.isfinite(points), axis=1)]
    if good.shape[0] < 2:
        return 0.0
    return float(np.max(good.max(axis=0) - good.min(axis=0)))


def _marker_line(ax: Axes3D, pts: FloatArray, gid: str, zorder: float, **kwargs: Any) -> Line3D:
    (line,) = ax.plot(
        pts[:, 0], pts[:, 1], pts[:, 2], linestyle="none", zorder=zorder, gid=gid, **kwargs
    )
    assert isinstance(line, Line3D)
    return line


HIDDEN_MARKER_ZORDER = 0.95
"""Markers behind an obstacle are drawn under the surfaces (just over hidden paths)."""


def _markers(
    ax: Axes3D,
    out: Trajectory3DArtists,
    pts: list[FloatArray],
    hidden: NDArray[np.bool_] | None,
    gid: str,
    zorder: float,
    **kwargs: Any,
) -> Line3D | None:
    """Markers at ``pts``: the visible ones at ``zorder`` (returned), the hidden ones
    under the obstacle surfaces (kept in ``out.hidden_markers[gid]``)."""
    if not pts:
        return None
    a = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
    hide = np.zeros(a.shape[0], dtype=np.bool_) if hidden is None else hidden
    if np.any(hide):
        out.hidden_markers[gid] = _marker_line(
            ax, a[hide], f"{gid}-hidden", HIDDEN_MARKER_ZORDER, **kwargs
        )
    if np.all(hide):
        return None
    return _marker_line(ax, a[~hide], gid, zorder, **kwargs)


def plot_trajectories_3d(
    ax: Axes3D,
    world: World3DLike,
    runs: Sequence[Any],
    params: Any,
    target: Sequence[float] = (0.0, 0.0, 0.0),
    *,
    resolution: int = DEFAULT_RESOLUTION,
    planes: bool = True,
    label_obstacles: bool = True,
    legend: str | None = "right",
    linewidth: float = 1.8,
    elev: float | None = None,
    azim: float | None = None,
    occlusion: bool = True,
    zoom: float = 1.0,
) -> Trajectory3DArtists:
    """Draw the 3D world and the runs' paths in the user frame on a 3D axes.

    Parameters
    ----------
    ax:
        A 3D axes (``fig.add_subplot(projection="3d")``); its box aspect is set from the
        data ranges (equal scales) and its draw order fixed (obstacles, planes, paths,
        markers: ``computed_zorder`` off).
    world:
        Obstacles with ``mesh(resolution)`` and an optional workspace, target frame.
    runs:
        ``RunResult``-like objects (``.arc``, optionally ``.status``) or ``HybridArc``s
        with 3D states in the target frame; the discrete states after the jumps into
        avoidance carry ``h`` and ``a`` (``State3D``).
    params:
        Supplies ra and γ for the size of the plane patches.
    target:
        The target in the user frame; every target-frame coordinate is shifted by it.
    planes:
        Draw a patch of P(h, a) around each avoidance phase.
    legend:
        ``"right"``, ``"below"``, ``"inside"`` or None.
    elev, azim:
        The view angle (degrees); None (both): :func:`choose_view` picks the view that
        hides the least of the paths, starting from (DEFAULT_ELEV, DEFAULT_AZIM).
    occlusion:
        Draw the parts of the paths that an obstacle hides from the viewer *under* the
        translucent obstacle surfaces (so they show dimmed, as seen through them), the
        rest over them.  The projection is orthographic, which makes this exact.
    zoom:
        Scale of the 3D box in its axes (matplotlib's ``set_box_aspect`` zoom).
    """
    off = as_offset_3d(target)
    out = Trajectory3DArtists()
    ax.computed_zorder = False
    ax.set_proj_type("ortho")
    arcs = [_run_xyz(run, off) for run in runs]
    if elev is None or azim is None:
        chosen = choose_view(
            world,
            [(xyz - off, np.asarray(arc.m)) for arc, xyz in arcs],
            resolution=resolution,
        )
        elev = chosen[0] if elev is None else elev
        azim = chosen[1] if azim is None else azim
    out.view = (float(elev), float(azim))
    eye = view_direction(elev, azim)

    ws = world.workspace
    if ws is not None:
        edges = polyhedral_edges(getattr(ws, "shape", ws))
        if edges is not None:
            lc = Line3DCollection(
                list(edges + off), colors=style.WORKSPACE_EDGE, linewidths=1.0, zorder=0.8
            )
            lc.set_gid("workspace")
            ax.add_collection3d(lc, autolim=False)
            out.workspace.append(lc)
        else:
            v, t = obstacle_mesh(ws, resolution)
            pc = Poly3DCollection(
                list((v + off)[t]),
                facecolors=to_rgba(style.WORKSPACE_OUTSIDE, 0.08),
                edgecolors="none",
                zorder=0.8,
            )
            pc.set_gid("workspace")
            ax.add_collection3d(pc, autolim=False)
            out.workspace.append(pc)

    for i, obstacle in enumerate(world.obstacles):
        v, t = obstacle_mesh(obstacle, resolution)
        vu = v + off
        pc = Poly3DCollection(
            list(vu[t]),
            facecolors=shaded_face_colors(vu, t, style.OBSTACLE_FACE, OBSTACLE_ALPHA),
            edgecolors="none",
            linewidths=0.0,
            zorder=1.0,
        )
        pc.set_gid(f"obstacle-{i}")
        ax.add_collection3d(pc, autolim=False)
        out.obstacles.append(pc)
        edges = polyhedral_edges(obstacle)
        if edges is not None and edges.size:
            lc = Line3DCollection(
                list(edges + off),
                colors=to_rgba(style.OBSTACLE_EDGE, 0.8),
                linewidths=0.7,
                zorder=1.1,
            )
            lc.set_gid(f"obstacle-edges-{i}")
            ax.add_collection3d(lc, autolim=False)
            out.edges.append(lc)
        if label_obstacles:
            top = vu[int(np.argmax(vu[:, 2]))]
            c = vu.mean(axis=0)
            span = float(np.max(vu.max(axis=0) - vu.min(axis=0)))
            ax.text(
                float(c[0]),
                float(c[1]),
                float(top[2]) + 0.08 * span,
                rf"$\mathcal{{O}}_{{{i + 1}}}$",
                ha="center",
                va="bottom",
                fontsize=10,
                color="black",
                zorder=6.0,
            )

    starts: list[FloatArray] = []
    hits: list[FloatArray] = []
    leaves: list[FloatArray] = []
    for k, (run, (arc, xyz)) in enumerate(zip(runs, arcs, strict=True)):
        if len(arc) == 0:
            continue
        seg_hidden: NDArray[np.bool_] | None = None
        if occlusion and world.obstacles and len(arc) > 1:
            pt_hidden = hidden_points(world, xyz - off, eye, resolution)
            seg_hidden = pt_hidden[:-1] | pt_hidden[1:]
        pieces, modes, flags = mode_pieces_3d(xyz, arc, seg_hidden)
        for hide, store, z, gid in (
            (False, out.paths, 2.0, f"path-{k}"),
            (True, out.hidden_paths, 0.9, f"path-hidden-{k}"),
        ):
            sel = [i for i in range(len(pieces)) if bool(flags[i]) == hide]
            lc = Line3DCollection(
                [pieces[i] for i in sel],
                colors=[style.mode_rgba(int(modes[i])) for i in sel],
                linewidths=linewidth,
                capstyle="round",
                joinstyle="round",
                zorder=z,
            )
            lc.set_gid(gid)
            ax.add_collection3d(lc, autolim=False)
            store.append(lc)
            (out.hidden_modes if hide else out.path_modes).append(modes[sel])
        starts.append(xyz[0])

        for ph in avoidance_phases(arc, k):
            out.phases.append(ph)
            hits.append(ph.h + off)
            if not planes or not np.all(np.isfinite(ph.a)):
                continue
            seg = xyz[ph.first : ph.last + 1] - off
            corners = plane_patch(ph.h, ph.a, seg, _plane_pad(params, _span(seg))) + off
            patch = Poly3DCollection(
                [corners],
                facecolors=to_rgba(PLANE_COLOR, PLANE_ALPHA),
                edgecolors=to_rgba(PLANE_COLOR, PLANE_EDGE_ALPHA),
                linewidths=0.8,
                linestyles="--",
                zorder=0.85,
            )
            patch.set_gid(f"plane-{k}-{len(out.planes)}")
            ax.add_collection3d(patch, autolim=False)
            out.planes.append(patch)
        _, leave_rows = _draw.jump_rows(arc)
        leaves.extend(xyz[i] for i in leave_rows)

        status = getattr(run, "status", REACHED)
        if status != REACHED:
            fail = _marker_line(
                ax,
                xyz[-1:],
                f"failure-{k}",
                4.5,
                marker=style.FAIL_MARKER,
                markersize=8,
                color="black",
                label=f"run ended: {status}",
            )
            out.failures.append(fail)

    def hidden_of(pts: list[FloatArray]) -> NDArray[np.bool_] | None:
        if not occlusion or not pts or not world.obstacles:
            return None
        return hidden_points(world, np.asarray(pts) - off, eye, resolution)

    out.hit_points = np.asarray(hits, dtype=np.float64).reshape(-1, 3)
    out.starts = _markers(
        ax,
        out,
        starts,
        hidden_of(starts),
        "starts",
        4.2,
        marker=style.START_MARKER,
        markersize=6,
        markerfacecolor="white",
        markeredgecolor="black",
        markeredgewidth=1.2,
    )
    out.hits = _markers(
        ax,
        out,
        hits,
        hidden_of(hits),
        "hit-points",
        4.4,
        marker=HIT_MARKER,
        markersize=7,
        markerfacecolor="white",
        markeredgecolor="black",
        markeredgewidth=0.9,
    )
    out.leaves = _markers(
        ax,
        out,
        leaves,
        hidden_of(leaves),
        "jumps-leave",
        4.3,
        marker=style.LEAVE_MARKER,
        markersize=6,
        markerfacecolor="black",
        markeredgecolor="black",
    )
    out.target = _marker_line(
        ax,
        off.reshape(1, 3),
        "target",
        5.0,
        marker="o",
        markersize=7,
        markerfacecolor=style.TARGET_COLOR,
        markeredgecolor="black",
        markeredgewidth=0.6,
    )

    lo, hi = trajectory_limits_3d(world, runs, params, target, resolution=resolution)
    out.limits = (lo, hi)
    ax.set_xlim(float(lo[0]), float(hi[0]))
    ax.set_ylim(float(lo[1]), float(hi[1]))
    ax.set_zlim(float(lo[2]), float(hi[2]))
    ax.set_box_aspect(tuple(float(s) for s in (hi - lo)), zoom=zoom)
    ax.view_init(elev=float(elev), azim=float(azim))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_alpha(0.35)
    ax.tick_params(labelsize=8)

    if legend is not None:
        out.legend = _draw.place_legend(ax, legend_handles_3d(out), legend)
    return out


def mode_legend_handles_3d(linewidth: float = 2.0) -> list[Line2D]:
    """Legend proxies for the two modes of chapter 5."""
    return [
        Line2D([], [], color=style.MODE_COLORS[m], linewidth=linewidth, label=MODE_LABELS_3D[m])
        for m in MODES_3D
    ]


def legend_handles_3d(out: Trajectory3DArtists) -> list[Any]:
    """The legend entries of what :func:`plot_trajectories_3d` drew."""
    handles: list[Any] = mode_legend_handles_3d()
    if out.hits is not None or "hit-points" in out.hidden_markers:
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=HIT_MARKER,
                markerfacecolor="white",
                markeredgecolor="black",
                label="hit point h (jump to avoidance)",
            )
        )
    if out.leaves is not None or "jumps-leave" in out.hidden_markers:
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=style.LEAVE_MARKER,
                markerfacecolor="black",
                markeredgecolor="black",
                label="jump to move-to-target",
            )
        )
    if out.planes:
        handles.append(
            Patch(
                facecolor=to_rgba(PLANE_COLOR, 0.3),
                edgecolor=PLANE_COLOR,
                linestyle="--",
                label=r"plane $\mathcal{P}(h, a)$ of the avoidance",
            )
        )
    if out.starts is not None or "starts" in out.hidden_markers:
        handles.append(style.start_legend_handle())
    handles.append(style.target_legend_handle())
    if out.obstacles:
        handles.append(
            Patch(
                facecolor=to_rgba(style.OBSTACLE_FACE, 0.6),
                edgecolor=style.OBSTACLE_EDGE,
                label="obstacle",
            )
        )
    seen: set[str] = set()
    for f in out.failures:
        lab = str(f.get_label())
        if lab not in seen:
            seen.add(lab)
            handles.append(f)
    return handles


def norm_rise(run: Any) -> float:
    """How far ‖x‖ ever climbs above its earlier minimum along a run's arc:
    max over rows i of ‖x_i‖ − min_{k ≤ i} ‖x_k‖.  0 exactly when ‖x‖ never increases,
    as Theorem 5.2 (iv) states for the sphere-world controller (Fig. 5.7 right)."""
    arc = _draw.arc_of(run)
    if len(arc) == 0:
        return 0.0
    n = np.linalg.norm(np.asarray(arc.x, dtype=np.float64), axis=1)
    return float(np.max(n - np.minimum.accumulate(n)))
