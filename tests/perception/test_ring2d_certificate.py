"""What the virtual ring's radius vr = ra + γ certifies (ring2d, "Certificate (vr)").

Under Assumption 4.2 (a unique closest point on O^M from every point less than α from
it: O^M has reach ≥ α), the disk of radius vr < α tangent to O^M at Π = Π(x, O^M),
centred at c = Π + vr (x − Π)/‖x − Π‖, meets no modified obstacle, hence no obstacle
(O_W ⊂ O^M): the ring never cuts into what is there.  Checked on generated worlds that
pass the loader's Assumption-4.2 check; a radius above α breaks it (the ring tangent to
a fillet of the closing cuts the walls of the corner it fills), and from a scan the
construction keeps the ring off every return by itself.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d
from hybridnav.control.admissibility import admissibility
from hybridnav.control.nonconvex2d import params_for_start, scan_perception, smallest_corner_angle
from hybridnav.geometry.reshaping import ReshapedWorld, reshape
from hybridnav.perception.reshaped2d import ReshapedMapPerception
from hybridnav.perception.ring2d import RingScanPerception, corner_allowance, ring_center
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

ALPHA = 0.8
RA = 0.4
VR = RA + 0.5 * (ALPHA - RA)  # ra + γ with the default γ = (α − ra)/2
POLY_TOL = 2e-3
"""Relative tolerance for the polygonised arcs of the closing (64 chords per quarter
circle): a disk tangent to one chord of a fillet reaches the next by ≈ v·(π/128)²/2 and
more as v → α (measured ≤ 0.9 mm at v = 0.75 m)."""


def _world(seed: int) -> tuple[World, ReshapedWorld]:
    rng = np.random.default_rng(seed)
    world = random_nonconvex_world_2d(rng, ALPHA, RA, n_obstacles=4, extent=5.0)
    reshaped = reshape(world.obstacles, world.workspace, ALPHA)
    report = admissibility(world, ALPHA, RA, reshaped=reshaped)
    assert report.assumption_4_2 is True, report.reasons  # the loader's check
    return world, reshaped


@pytest.fixture(scope="module")
def worlds() -> list[tuple[World, ReshapedWorld, NDArray[np.float64]]]:
    """Three generated worlds and their points within α of O^M (outside O_W)."""
    out = []
    for seed in range(3):
        world, reshaped = _world(seed)
        per = ReshapedMapPerception(reshaped)
        rng = np.random.default_rng(100 + seed)
        rows = []
        for x in rng.uniform(-5.5, 5.5, (2500, 2)):
            o = per.observe(x)
            if 1e-3 < o.d < ALPHA * (1.0 - 1e-2) and world.clearance(x) > 0.0:
                rows.append((x[0], x[1], o.px, o.py))
        assert len(rows) > 300
        out.append((world, reshaped, np.array(rows)))
    return out


def _tangent_centres(rows: NDArray[np.float64], v: float) -> NDArray[np.float64]:
    """c = Π + v (x − Π)/‖x − Π‖ for every row (x1, x2, Π1, Π2)."""
    n = rows[:, :2] - rows[:, 2:]
    n /= np.linalg.norm(n, axis=1)[:, None]
    centres: NDArray[np.float64] = rows[:, 2:] + v * n
    return centres


def _cut(world: World, reshaped: ReshapedWorld, c: NDArray[np.float64], v: float) -> NDArray:
    """How far the disk B_v(c) reaches into O^M and into O_W (≤ 0: it does not)."""
    dm = np.array([reshaped.distance(float(a), float(b)) for a, b in c])
    dw = np.array([world.clearance(p) for p in c])
    return np.column_stack([v - dm, v - dw])


@pytest.mark.parametrize("v", [VR, 0.5 * ALPHA, 0.94 * ALPHA])
def test_the_tangent_ring_stays_in_the_free_space(
    worlds: list[tuple[World, ReshapedWorld, NDArray[np.float64]]], v: float
) -> None:
    """vr < α: the disk tangent at Π(x, O^M) meets neither O^M nor O_W."""
    for world, reshaped, rows in worlds:
        cut = _cut(world, reshaped, _tangent_centres(rows, v), v)
        assert cut.max() <= POLY_TOL * v, cut.max()


def test_a_ring_larger_than_alpha_cuts_into_the_obstacles(
    worlds: list[tuple[World, ReshapedWorld, NDArray[np.float64]]],
) -> None:
    """vr = 1.2α: tangent to a fillet of the closing (radius α), the disk reaches past
    the fillet's centre into the walls of the corner it fills — by (vr − α)(1 − 1/√2)
    ≈ 4.7 cm at a right-angled corner — so the certificate needs vr ≤ α."""
    v = 1.2 * ALPHA
    deepest = 0.0
    for world, reshaped, rows in worlds:
        cut = _cut(world, reshaped, _tangent_centres(rows, v), v)
        deepest = max(deepest, float(cut[:, 1].max()))
    assert deepest > 0.03, deepest


def test_from_a_scan_the_ring_keeps_off_the_obstacles(
    worlds: list[tuple[World, ReshapedWorld, NDArray[np.float64]]],
) -> None:
    """What the controller relies on from a LiDAR, where Assumption 4.2 cannot be
    checked: the ring it places (single contact (4.42) or wedged c* = Π(x, C)) is at
    least vr − tol from every return, so from the true obstacles at least vr − tol − ℓ
    (ℓ the resolution allowance of a corner between beams within 2vr)."""
    lidar = Lidar2D(range=3.0, resolution_deg=1.0)
    tie = RingScanPerception(0.3, 0.1, VR - RA).tie
    statuses: dict[int, int] = {}
    for world, _reshaped, rows in worlds:
        slack = tie + corner_allowance(
            2.0 * VR, lidar.angle_increment, min(smallest_corner_angle(world), 90.0)
        )
        for x1, x2, _, _ in rows[::4]:
            x = np.array([x1, x2])
            if world.clearance(x) >= VR:
                continue
            c, _, status = ring_center(lidar.scan(world.scene, x), x, VR)
            statuses[status] = statuses.get(status, 0) + 1
            if status in (1, 2):
                assert world.clearance(c) >= VR - slack, (x, c, status)
    assert statuses.get(1, 0) > 100 and statuses.get(2, 0) > 20, statuses



def test_the_controllers_ring_radius_is_below_alpha() -> None:
    """The ring the sensor-based controller builds has vr = ra + γ < α, because the
    loader keeps γ < α − ra (4.13): the certificate above applies to it."""
    world, _ = _world(0)
    params = params_for_start(world, 0.3, 0.1, {"alpha": ALPHA}, (6.0, 6.0))
    ring = scan_perception(params, 5)
    assert ring.vr == pytest.approx(params.ra + params.gamma)
    assert ring.vr < params.alpha
    assert ring.corner_angle == smallest_corner_angle(world)
