"""Separating-hyperplane / local-free-space planner (Arslan–Koditschek 2019), SPEC §4.

For each obstacle O_i (O_0 included) sensed within the range Rs, Π_i = Π(x, O_i) and
n_i = (x − Π_i)/‖x − Π_i‖; the local free space is

    LF(x) = B(x, (Rs − r)/2) ∩ ∩_i {q : (q − Π_i)ᵀ n_i ≥ (‖x − Π_i‖ + r)/2},

and u = −k (x − Π(0, LF(x))); with Rs = inf (a map) the ball is dropped.  x ∈ LF(x)
whenever d(x, O_i) ≥ r, so LF(x) ≠ ∅ and ‖Π(0, LF)‖ ≤ ‖x‖: the law decreases ‖x‖
(d/dt ½‖x‖² = −k xᵀ(x − p) ≤ 0).  LF(x) is convex and holds x, so with u held for T
(sampled data) the robot stays on the segment [x, Π(0, LF(x))] ⊂ LF(x) when kT ≤ 1.

Π(0, LF) is the minimum-norm point of a disk cut by half-planes, found exactly: in 2D the
minimiser has one or two active constraints, so it is the best feasible candidate among
0, the projections of 0 onto each line and onto the circle, and the pairwise
intersections of lines and circle.  A candidate counts as feasible when it violates no
constraint by more than FEASIBILITY_TOL·(1 + ‖x‖ + Rs) (absolute, metres; Rs taken as 0
when infinite).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.baselines.base import MapObservation, SingleModeController, unit_normal
from hybridnav.control.common import finite_positive
from hybridnav.errors import ParameterError

FEASIBILITY_TOL = 1e-9
"""Relative tolerance of the feasibility test of the projection's candidates."""


def project_origin(
    x1: float,
    x2: float,
    radius: float,
    lines: list[tuple[float, float, float]],
    tol: float = FEASIBILITY_TOL,
) -> tuple[float, float]:
    """Π(0, B(x, radius) ∩ ∩ {q : aᵀq ≥ b}) for unit normals a; lines are (a1, a2, b).

    ``radius = inf`` drops the ball (the map-based planner, which sees every obstacle).
    Falls back to x (always feasible for LF(x)) if no candidate passes the test.
    """
    ball = math.isfinite(radius)
    eps = tol * (1.0 + math.hypot(x1, x2) + (radius if ball else 0.0))

    def feasible(p1: float, p2: float) -> bool:
        if ball and math.hypot(p1 - x1, p2 - x2) > radius + eps:
            return False
        return all(a1 * p1 + a2 * p2 >= b - eps for a1, a2, b in lines)

    cands: list[tuple[float, float]] = [(0.0, 0.0)]
    nx = math.hypot(x1, x2)
    if ball and nx > 0.0:
        s = 1.0 - radius / nx
        cands.append((x1 * s, x2 * s))
    for a1, a2, b in lines:
        cands.append((a1 * b, a2 * b))
        if not ball:
            continue
        # line ∩ circle: q = foot + t·(−a2, a1), ‖q − x‖ = radius
        f1 = a1 * b
        f2 = a2 * b
        t1, t2 = -a2, a1
        w1 = f1 - x1
        w2 = f2 - x2
        bq = w1 * t1 + w2 * t2
        cq = w1 * w1 + w2 * w2 - radius * radius
        disc = bq * bq - cq
        if disc >= 0.0:
            sq = math.sqrt(disc)
            for t in (-bq - sq, -bq + sq):
                cands.append((f1 + t * t1, f2 + t * t2))
    for i in range(len(lines)):
        a1, a2, b = lines[i]
        for j in range(i + 1, len(lines)):
            c1, c2, e = lines[j]
            det = a1 * c2 - a2 * c1
            if abs(det) < 1e-12:
                continue
            cands.append(((b * c2 - a2 * e) / det, (a1 * e - b * c1) / det))
    best: tuple[float, float] | None = None
    best_n = math.inf
    for p1, p2 in cands:
        n = math.hypot(p1, p2)
        if n < best_n and feasible(p1, p2):
            best, best_n = (p1, p2), n
    return best if best is not None else (x1, x2)


class SeparatingHyperplane(SingleModeController):
    """Move towards the projection of the target onto the local free space LF(x)."""

    def __init__(self, gain: float, sensing_range: float, r: float) -> None:
        """``sensing_range`` Rs may be inf (every obstacle counts, LF has no ball);
        ``r`` is the radius of the body the hyperplanes separate from the obstacles."""
        self.gain = finite_positive("gain", gain)
        rs_ = float(sensing_range)
        if not rs_ > 0.0:  # NaN fails too
            raise ParameterError(
                "sensing_range", f"must be a number > 0 (or inf), got {sensing_range!r}"
            )
        self.sensing_range = rs_
        r = float(r)
        if not (r >= 0.0 and math.isfinite(r)):
            raise ParameterError("robot.radius", f"must be a finite number ≥ 0, got {r!r}")
        if not self.sensing_range > r:
            raise ParameterError(
                "sensing_range", f"Rs = {self.sensing_range:.6g} must exceed r = {r:.6g}"
            )
        self.r = r

    def local_free_space(
        self, x: NDArray[np.float64], obs: MapObservation
    ) -> tuple[float, list[tuple[float, float, float]]]:
        """LF(x) as (ball radius, half-planes (n1, n2, b) meaning nᵀq ≥ b).

        Rs is the smaller of ``sensing_range`` and how far the perception sees (a scan's
        range); an obstacle counts when d(x, O_i) < Rs.
        """
        x1 = float(x[0])
        x2 = float(x[1])
        lines: list[tuple[float, float, float]] = []
        rs_ = min(self.sensing_range, obs.sensing_range)
        for d, px, py in zip(obs.d.tolist(), obs.px.tolist(), obs.py.tolist(), strict=True):
            if not d < rs_:
                continue
            n1, n2, dist = unit_normal(x1, x2, px, py)
            if dist == 0.0:
                continue
            lines.append((n1, n2, n1 * px + n2 * py + 0.5 * (dist + self.r)))
        return 0.5 * (rs_ - self.r), lines

    def goal(self, x: NDArray[np.float64], obs: MapObservation) -> tuple[float, float]:
        """Π(0, LF(x))."""
        radius, lines = self.local_free_space(x, obs)
        return project_origin(float(x[0]), float(x[1]), radius, lines)

    def flow(self, x: NDArray[np.float64], q: Any, obs: MapObservation) -> tuple[float, float]:
        """u = −k (x − Π(0, LF(x)))."""
        g1, g2 = self.goal(x, obs)
        return (-self.gain * (float(x[0]) - g1), -self.gain * (float(x[1]) - g2))
