"""Hand-made worlds, perceptions and arcs for the figure tests (no solver needed).

The suite runs with ``--import-mode=importlib``, so tests cannot import this module:
the helpers reach them through the ``fk`` fixture (a namespace of the classes below).

The fakes only have what the figures read: obstacles with ``to_shapely``/``dilated``,
a workspace with ``to_shapely``/``inner``, a perception of disks answering the
``Observation`` questions exactly, and a tiny oracle controller implementing SPEC §1's
region/set tests for disks (used until — and besides — the real ``HybridConvex2D``).
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, field
from typing import Any

import matplotlib

matplotlib.use("Agg", force=False)

import numpy as np
import pytest
import shapely

from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.perception.base import Observation


@dataclass(frozen=True)
class FakeDisk:
    center: tuple[float, float]
    radius: float

    def to_shapely(self) -> Any:
        return shapely.Point(self.center).buffer(self.radius, quad_segs=64)

    def dilated(self, r: float) -> Any:
        return shapely.Point(self.center).buffer(self.radius + r, quad_segs=64)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        cx, cy = self.center
        r = self.radius
        return (cx - r, cy - r, cx + r, cy + r)


@dataclass(frozen=True)
class FakeBoxWorkspace:
    lo: tuple[float, float]
    hi: tuple[float, float]

    def to_shapely(self) -> Any:
        return shapely.box(*self.lo, *self.hi)

    def inner(self, r: float) -> Any:
        return shapely.box(self.lo[0] + r, self.lo[1] + r, self.hi[0] - r, self.hi[1] - r)


@dataclass(frozen=True)
class FakeWorld:
    obstacles: tuple[FakeDisk, ...]
    workspace: FakeBoxWorkspace | None = None


@dataclass(frozen=True)
class FakeParams:
    r: float = 0.3
    rs: float = 0.1
    gamma: float = 0.35
    gamma_s: float = 0.175
    gamma_a: float = 0.0875
    kappa: float = 0.2
    s: tuple[float, float] = (0.0, -1.0)

    @property
    def ra(self) -> float:
        return self.r + self.rs


class DiskPerception:
    """Exact Observation for a world of disks."""

    def __init__(self, world: FakeWorld) -> None:
        self.c = np.array([o.center for o in world.obstacles], dtype=float).reshape(-1, 2)
        self.R = np.array([o.radius for o in world.obstacles], dtype=float)

    def observe(self, x: np.ndarray) -> Observation:
        if self.R.size == 0:
            return Observation(math.inf, -1, math.nan, math.nan, 0, math.inf)
        diff = x - self.c
        dc = np.linalg.norm(diff, axis=1)
        d = dc - self.R
        k = int(np.argmin(d))
        n = diff[k] / dc[k]
        p = self.c[k] + self.R[k] * n
        # distance from the centre to the segment [x, 0]
        c = self.c[k]
        xx = np.asarray(x, dtype=float)
        lam = float(np.clip(np.dot(c, xx) / max(np.dot(xx, xx), 1e-300), 0.0, 1.0))
        seg = max(float(np.linalg.norm(c - lam * xx)) - self.R[k], 0.0)
        return Observation(float(d[k]), k, float(p[0]), float(p[1]), 1, seg)


@dataclass(frozen=True)
class State:
    m: int
    k: int = -1


class OracleController:
    """SPEC §1 region/flow/jump tests for the nearest obstacle (a test double)."""

    modes = (0, 1, -1)
    regions = ("outside", "back", "front", "side_1", "side_-1")

    def __init__(self, params: FakeParams) -> None:
        self.p = params

    def initial_state(self, x0: Any) -> State:
        return State(0, -1)

    def mode_state(self, m: int, *, k: int = -1, hit_point: Any = None) -> State:
        return State(m, k)

    def _terms(self, x: np.ndarray, obs: Observation) -> tuple[float, float]:
        n1, n2 = x[0] - obs.px, x[1] - obs.py
        return (x[0] * n1 + x[1] * n2, x[0] * n2 - x[1] * n1)

    def _band(self, obs: Observation) -> bool:
        return obs.k >= 0 and obs.d <= self.p.ra + self.p.gamma

    def region(self, x: np.ndarray, obs: Observation) -> str:
        if not self._band(obs):
            return "outside"
        dot, cross = self._terms(x, obs)
        if dot <= 0:
            return "back"
        if obs.seg_d < self.p.ra:
            return "front"
        return "side_1" if cross <= 0 else "side_-1"

    def extended_front(self, x: np.ndarray, obs: Observation) -> bool:
        return self._band(obs) and obs.seg_d < self.p.ra + self.p.gamma_a

    def in_flow_set(self, x: np.ndarray, q: State, obs: Observation) -> bool:
        reg = self.region(x, obs)
        if q.m == 0:
            return obs.d >= self.p.ra + self.p.gamma_s or reg in ("back", "side_1", "side_-1")
        if reg in ("outside", "back"):
            return False
        return reg == f"side_{q.m}" or self.extended_front(x, obs)

    def in_jump_set(self, x: np.ndarray, q: State, obs: Observation) -> bool:
        reg = self.region(x, obs)
        if q.m == 0:
            dot, _ = self._terms(x, obs)
            return (
                self._band(obs)
                and obs.d <= self.p.ra + self.p.gamma_s
                and obs.seg_d <= self.p.ra
                and dot >= 0
            )
        if reg in ("outside", "back"):
            return True
        return reg == f"side_{-q.m}" and not self.extended_front(x, obs)


def make_arc(
    xs: np.ndarray,
    modes: list[int],
    t: np.ndarray | None = None,
    clearance: np.ndarray | None = None,
) -> HybridArc:
    """An arc through the points xs with the modes per point; a mode change at row i
    (modes[i] != modes[i-1]) becomes a jump: row i is duplicated with j + 1."""
    xs = np.asarray(xs, dtype=float)
    n = xs.shape[0]
    tt = np.linspace(0.0, float(n - 1), n) if t is None else np.asarray(t, dtype=float)
    cl = np.linspace(2.0, 0.5, n) if clearance is None else np.asarray(clearance, dtype=float)
    rows_t: list[float] = []
    rows_j: list[int] = []
    rows_x: list[np.ndarray] = []
    rows_m: list[int] = []
    rows_c: list[float] = []
    jumps: list[JumpEvent] = []
    j = 0
    for i in range(n):
        if i > 0 and modes[i] != modes[i - 1]:
            # the jump happens at point i: a row with the old mode, then one with the new
            rows_t.append(tt[i])
            rows_j.append(j)
            rows_x.append(xs[i])
            rows_m.append(modes[i - 1])
            rows_c.append(cl[i])
            jumps.append(
                JumpEvent(
                    index=len(rows_t) - 1,
                    t=float(tt[i]),
                    j=j,
                    x=xs[i].copy(),
                    q_before=State(modes[i - 1], 0),
                    q_after=State(modes[i], 0),
                )
            )
            j += 1
        rows_t.append(tt[i])
        rows_j.append(j)
        rows_x.append(xs[i])
        rows_m.append(modes[i])
        rows_c.append(cl[i])
    m = np.asarray(rows_m, dtype=np.int64)
    return HybridArc(
        t=np.asarray(rows_t),
        j=np.asarray(rows_j, dtype=np.int64),
        x=np.asarray(rows_x),
        u=np.zeros((len(rows_t), 2)),
        m=m,
        q=tuple(State(int(v), 0) for v in m),
        clearance=np.asarray(rows_c),
        jumps=tuple(jumps),
    )


@dataclass
class FakeRun:
    arc: HybridArc
    params: FakeParams
    status: str = "reached"
    start: tuple[float, float] = (0.0, 0.0)


@dataclass
class FakeScenario:
    name: str
    target: tuple[float, float]
    world: FakeWorld
    radius: float = 0.3
    controller_type: str = "hybrid_convex_2d"
    safety_margin: float = 0.1


@dataclass
class FakeResult:
    runs: list[FakeRun] = field(default_factory=list)


@pytest.fixture
def disk_world() -> FakeWorld:
    """One disk of radius 1 at (-4, 0) between a start at (-8, 0) and the target."""
    return FakeWorld(obstacles=(FakeDisk((-4.0, 0.0), 1.0), FakeDisk((-3.0, 4.0), 0.8)))


@pytest.fixture
def params() -> FakeParams:
    return FakeParams()


@pytest.fixture
def detour_arc() -> HybridArc:
    """Straight at the disk (m = 0), around it clockwise (m = 1), then straight in (m = 0)."""
    a = np.linspace(-8.0, -5.6, 6)
    first = np.column_stack([a, np.zeros_like(a)])
    th = np.linspace(math.pi, math.pi / 2 - 0.3, 12)
    around = np.column_stack([-4.0 + 1.6 * np.cos(th), 1.6 * np.sin(th)])
    last_start = around[-1]
    s = np.linspace(0.0, 1.0, 8)[1:]
    last = last_start[None, :] * (1.0 - s[:, None])
    xs = np.vstack([first, around, last])
    modes = [0] * len(first) + [1] * len(around) + [0] * len(last)
    return make_arc(xs, modes)


@pytest.fixture
def fk() -> types.SimpleNamespace:
    """The fakes of this module, for tests (which cannot import conftest)."""
    return types.SimpleNamespace(
        FakeDisk=FakeDisk,
        FakeBoxWorkspace=FakeBoxWorkspace,
        FakeWorld=FakeWorld,
        FakeParams=FakeParams,
        DiskPerception=DiskPerception,
        State=State,
        OracleController=OracleController,
        make_arc=make_arc,
        FakeRun=FakeRun,
        FakeScenario=FakeScenario,
        FakeResult=FakeResult,
    )
