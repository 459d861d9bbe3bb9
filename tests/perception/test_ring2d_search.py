"""The wedged-ring search of :func:`_ring_center_kernel` against plain enumeration.

The search (ring2d, ``_ring_center_kernel``) finds c* = Π(x, C) for the returns within
2vr of x without enumerating every pair of circles.  Here it is held, on generated scans
(straight faces, concave corners of 30°–170°, gaps narrower than 2vr, range noise up to
σ = 10 mm, dropped beams, two beam spacings and random headings), against

- ``_exhaustive``, the O(m³) enumeration of every radial point and every crossing of two
  circles ∂B_vr(λ_i), ∂B_vr(λ_j) that is admissible (at least vr − tol from every return);
- the values the search gave before it was reorganised for speed (recorded from the
  previous implementation on the same generated cases): the same c*, status and contacts
  to 1e-12.

The search's candidates are points of ∂C (radial points, offset points, the ends of the
admissible arcs of a circle, crossings near the best point), so it is never farther from
x than the enumeration's best (measured: ≤ 1.1e-16 over 400 generated cases and the 1061
wedged rings of the shipped scenarios) and is nearer by up to 8 mm where an arc end
beats every crossing.  A larger run of the first comparison is
``python benchmarks/bench_nonconvex.py --check N``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

from hybridnav.geometry import Box, Polygon, Scene2D
from hybridnav.perception.ring2d import _exhaustive, _ring_center_kernel
from hybridnav.sensors.lidar2d import Lidar2D

Case = tuple[NDArray[np.float64], float, float, float, float, float, float, float, float, float]


def generated_scan(seed: int) -> tuple[Case, str]:
    """One generated (ranges, angle_min, inc, range_min, range_max, x1, x2, heading, vr, tol)
    and its kind: a point within vr of a straight face, in a concave corner or at a gap
    narrower than 2vr, with noise and dropped beams."""
    rng = np.random.default_rng(seed)
    kind = ("face", "corner", "corner", "gap")[seed % 4]
    vr = float(rng.uniform(0.3, 0.8))
    tol = float(rng.choice([1e-3, 5e-3]))
    res = float(rng.choice([0.5, 1.0]))
    heading = float(rng.uniform(-math.pi, math.pi))
    psi = float(rng.uniform(-math.pi, math.pi))
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    for _attempt in range(50):  # a point outside the obstacles, at most vr from them
        if kind == "face":
            face = np.array([(-4, -4), (4, -4), (4, 0), (-4, 0)])
            shapes: list[Polygon | Box] = [Polygon(face @ rot.T)]
            x = np.array((float(rng.uniform(-1, 1)), float(rng.uniform(0.05, 0.95) * vr))) @ rot.T
        elif kind == "corner":
            beta = math.radians(float(rng.uniform(30.0, 170.0)))
            ang = np.linspace(0.0, beta - 2.0 * math.pi, 12)
            shapes = [Polygon(np.r_[[[0.0, 0.0]], 5.0 * np.c_[np.cos(ang), np.sin(ang)]] @ rot.T)]
            bis = psi + 0.5 * beta
            c0 = vr / math.sin(0.5 * beta) * np.array((math.cos(bis), math.sin(bis)))
            w = float(rng.uniform(-1.3, 1.3))
            x = c0 + float(rng.uniform(0.05, 1.1)) * vr * np.array(
                (math.cos(bis + math.pi + w), math.sin(bis + math.pi + w))
            )
        else:
            gap = float(rng.uniform(0.6, 1.95)) * vr
            shapes = [
                Polygon(np.array([(-4, -3), (-0.5 * gap, -3), (-0.5 * gap, 0), (-4, 0)]) @ rot.T),
                Polygon(np.array([(0.5 * gap, -3), (4, -3), (4, 0), (0.5 * gap, 0)]) @ rot.T),
            ]
            x = np.array((float(rng.uniform(-0.5, 0.5)) * gap, float(rng.uniform(-0.3, 0.9)) * vr))
            x = x @ rot.T
        scene = Scene2D(shapes)
        if 0.005 < scene.clearance(float(x[0]), float(x[1])) < vr:
            break
    scan = Lidar2D(range=3.0, resolution_deg=res).scan(scene, x, heading)
    r = np.array(scan.ranges, dtype=np.float64)
    sigma = float(rng.choice([0.0, 0.002, 0.01]))
    hit = np.isfinite(r)
    r[hit] = r[hit] + sigma * rng.standard_normal(int(hit.sum()))
    r[rng.random(len(r)) < float(rng.choice([0.0, 0.05]))] = math.nan  # dropped beams
    case: Case = (
        np.ascontiguousarray(r),
        scan.angle_min,
        scan.angle_increment,
        scan.range_min,
        scan.range_max,
        float(x[0]),
        float(x[1]),
        heading,
        vr,
        tol,
    )
    return case, kind


def returns(case: Case) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The returns within 2vr of x, as the kernel builds them."""
    rr, amin, inc, rmin, rmax, x1, x2, heading, vr, _tol = case
    qx, qy, qr = [], [], []
    for i, r in enumerate(rr):
        if not (r >= rmin and r <= rmax) or r >= 2.0 * vr:
            continue
        th = heading + amin + i * inc
        qx.append(x1 + r * math.cos(th))
        qy.append(x2 + r * math.sin(th))
        qr.append(r)
    return np.array(qx), np.array(qy), np.array(qr)


N_CASES = 120


@pytest.mark.parametrize("seed", range(N_CASES))
def test_search_against_enumeration(seed: int) -> None:
    case, _kind = generated_scan(seed)
    x1, x2, vr, tol = case[5], case[6], case[8], case[9]
    cx, cy, contacts, status = _ring_center_kernel(*case)
    qx, qy, qr = returns(case)
    if status == 0:
        assert len(qr) == 0 or qr.min() >= vr
        return
    lim2 = (vr - tol) ** 2
    ex, ey, _, est = _exhaustive(qx, qy, qr, len(qx), x1, x2, vr, lim2, float(qr.min()))
    if status == 1:
        assert contacts == 1 and est == 2
        assert math.hypot(cx - x1, cy - x2) == pytest.approx(vr - qr.min(), abs=1e-12)
        return
    if status == 3:
        assert est == 3  # no admissible radial point or crossing nearer than vr either
        return
    assert contacts == 2
    gaps = np.hypot(qx - cx, qy - cy)
    assert gaps.min() >= vr - tol - 1e-12  # admissible
    assert abs(gaps - vr).min() <= 1e-9  # on one of the circles
    t = math.hypot(cx - x1, cy - x2)
    assert t < vr
    if est == 2:  # (the search also tries arc ends: it may find a centre where the
        # enumeration finds none, measured once in 400 generated gaps, seed 383)
        assert t <= math.hypot(ex - x1, ey - x2) + 1e-12


RECORDED = [
    (1, -0.8729216607071041, -0.28952740415391764),
    (3, -0.15672652602287473, 0.27704828340037185),
    (5, 1.1445996007580925, -1.8556652699041893),
    (6, 0.5289902176183279, 0.29608680737313203),
    (9, -0.8625841403240438, 0.5845195255121242),
    (14, -0.8103592303796459, -0.1358512388324315),
    (17, 1.3811742428418297, -0.43488383273222386),
    (18, 0.16950902567032178, -0.49997778693183437),
    (21, -0.18068743440640073, -0.9451759743397848),
    (23, 0.2828437534803736, -0.31829536892866506),
    (26, -0.5057815724368339, 0.3030108917386264),
    (27, 0.22971864668295483, 0.11558631996123897),
    (33, 0.5374163366508546, -0.3454543289792124),
    (38, -0.728046798306426, 0.23865616615689833),
    (39, 0.37110153849962824, 0.13905045559960608),
    (41, -0.807193734355899, -0.21685283839678646),
    (45, -0.7431869209134121, 0.22539836020973553),
    (47, 0.11362980859824379, -0.14873949410130075),
]
"""(seed, cx, cy) of every wedged ring (status 2) among the first 48 generated cases, from
the implementation before the search was reorganised (rounds in place of a full sort,
branch-free crossings): the reorganisation must not move them."""


@pytest.mark.parametrize(("seed", "cx", "cy"), RECORDED)
def test_search_gives_the_recorded_centres(seed: int, cx: float, cy: float) -> None:
    case, _kind = generated_scan(seed)
    got = _ring_center_kernel(*case)
    assert got[2:] == (2, 2)
    assert abs(got[0] - cx) <= 1e-12 and abs(got[1] - cy) <= 1e-12


def test_the_recorded_cases_cover_every_kind() -> None:
    kinds = {generated_scan(seed)[1] for seed, _, _ in RECORDED}
    assert kinds >= {"corner", "gap"}
