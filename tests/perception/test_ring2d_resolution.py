"""The scan's resolution at convex corners (ring2d's "Decision (resolution)").

A convex tip that falls between two beams is closer to the straight path than every
return: the cert-ch4-lidar campaign had one run (world 9286) pass a star's tip 2.1 mm
inside rs in move-to-target, because seg_d from the returns said the path was free.
The ring perception lowers seg_d by the allowance ℓ = ρa/(1 − a), a = 2 sin(Δ/2)/sin φ'
(:func:`corner_allowance`), so d(Ls(x, 0), O) ≥ seg_d for every corner of angle ≥ φ_min.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hybridnav.perception.ring2d as ring2d
from hybridnav.geometry import Polygon
from hybridnav.perception.ring2d import RingScanPerception, corner_allowance
from hybridnav.perception.scan2d import ScanPerception
from hybridnav.runner import run_scenario
from hybridnav.scenario import parse_scenario
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.scan import LaserScan
from hybridnav.world import World

LIDAR = Lidar2D(range=3.0, resolution_deg=1.0)


def _wedge(tip: tuple[float, float], phi_deg: float, heading: float, h: float = 0.6) -> Polygon:
    """A triangle whose tip of interior angle φ points along ``heading``."""
    t = math.tan(math.radians(0.5 * phi_deg))
    back = np.array([-math.cos(heading), -math.sin(heading)])
    side = np.array([-back[1], back[0]])
    p = np.asarray(tip, dtype=float)
    a = p + h * back + h * t * side
    b = p + h * back - h * t * side
    return Polygon([tuple(p), tuple(a), tuple(b)])


@settings(max_examples=150, deadline=None)
@given(
    phi=st.floats(25.0, 150.0),
    heading=st.floats(-math.pi, math.pi),
    bearing=st.floats(-math.pi, math.pi),
    rho=st.floats(0.3, 0.48),
    target_angle=st.floats(-math.pi, math.pi),
    drop=st.integers(-1, 359),
)
def test_seg_d_is_a_lower_bound_at_a_tip(
    phi: float, heading: float, bearing: float, rho: float, target_angle: float, drop: int
) -> None:
    """Noise-free, one dropped beam or none: the ring's seg_d never exceeds the path's
    true distance to a tip of angle ≥ ``corner_angle`` within ra + γ (0.55 m) of x."""
    tip = (3.0 * math.cos(target_angle), 3.0 * math.sin(target_angle))
    world = World((_wedge(tip, phi, heading),))
    x = np.array(tip) + rho * np.array([math.cos(bearing), math.sin(bearing)])
    if world.clearance(x) < 0.2:
        return
    scan = LIDAR.scan(world.scene, x)
    if drop >= 0:
        ranges = scan.ranges.copy()
        ranges[drop] = math.nan
        scan = LaserScan(
            scan.angle_min, scan.angle_increment, ranges, scan.range_max, scan.range_min
        )
    ring = RingScanPerception(0.2, 0.1, 0.25, corner_angle=25.0)
    obs = ring.observe_scan(scan, x)
    tip_seg = _path_distance(np.array(tip), x)
    assert obs.seg_d <= tip_seg + 1e-9, (obs.seg_d, tip_seg)


def _path_distance(q: np.ndarray, x: np.ndarray) -> float:
    """d(q, Ls(x, 0))."""
    t = min(max(float(np.dot(x - q, x) / np.dot(x, x)), 0.0), 1.0)
    return float(np.linalg.norm(q - (1.0 - t) * x))


def test_the_returns_alone_miss_a_tip_between_beams() -> None:
    """The negative control: without the allowance the returns over-estimate the path's
    distance to a 40° tip that points at the path (so the bound above is not idle);
    the tip is within ra + γ = 0.6 m of x."""
    world = World((_wedge((2.0, -0.398), 40.0, math.pi / 2),))
    worst = -math.inf
    for x1 in np.linspace(2.0, 2.3, 31):
        x = np.array([x1, 0.0])
        scan = LIDAR.scan(world.scene, x)
        raw = ScanPerception(0.3, 0.1, 0.2).observe_scan(scan, x)
        ring = RingScanPerception(0.3, 0.1, 0.2, corner_angle=40.0).observe_scan(scan, x)
        true_seg = world.scene.segment_distance(0, x1, 0.0, 0.0, 0.0)
        worst = max(worst, raw.seg_d - true_seg)
        assert ring.seg_d <= true_seg + 1e-9
    assert worst > 2e-3, worst


def test_corner_allowance_values() -> None:
    """ℓ at 0.5 m, 1°: ρΔθ/(1 − a) for a right angle, about ρΔθ/sin φ below it, twice
    that across a dropped beam, +inf when the beams are too far apart to resolve φ."""
    d1 = math.radians(1.0)
    assert corner_allowance(0.5, d1, 90.0) == pytest.approx(0.5 * d1, rel=0.02)
    assert corner_allowance(0.5, d1, 180.0) == corner_allowance(0.5, d1, 90.0)
    assert corner_allowance(0.5, d1, 30.0) == pytest.approx(0.5 * d1 / 0.5, rel=0.04)
    assert corner_allowance(0.5, 2 * d1, 30.0) == pytest.approx(
        2 * corner_allowance(0.5, d1, 30.0), rel=0.04
    )
    assert corner_allowance(0.5, math.radians(60.0), 30.0) == math.inf


def _tip_scenario(x0: float) -> str:
    t = math.tan(math.radians(20.0))
    tip, a, b = (2.0, -0.398), (2.0 - 0.6 * t, -0.998), (2.0 + 0.6 * t, -0.998)
    return f"""
name: tip-between-beams
dimension: 2
robot: {{radius: 0.3, start: [{x0}, 0.0], max_speed: 0.5}}
obstacles:
- polygon: [[{tip[0]}, {tip[1]}], [{a[0]}, {a[1]}], [{b[0]}, {b[1]}]]
controller: {{type: hybrid_nonconvex_2d, safety_margin: 0.1, alpha: 0.8, kappa_s: 0.5,
  kappa_r: 2.0, epsilon: 0.1}}
sensing: {{type: lidar, range: 3.0, resolution_deg: 1.0, noise_std: 0.0, seed: 1}}
simulation: {{t_max: 60.0, dt: 0.01, control_rate: 10.0}}
"""


def test_move_to_target_lands_beside_a_tip_between_beams(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The reproduction of the campaign's violation, noise-free: the straight path from
    (3.005, 0) passes a 40° tip 2 mm inside D_ra.  With the allowance the robot lands
    and goes round the tip (clearance ≥ rs − 1 mm); the returns alone let it drive past
    in move-to-target 2 mm inside rs, with no jump."""
    scenario = parse_scenario(_tip_scenario(3.005))
    rs = 0.1
    run = run_scenario(scenario).runs[0]
    assert run.reached
    assert run.jumps >= 1
    assert run.min_clearance >= rs - 1e-3, run.min_clearance
    # the same start with seg_d from the returns alone (the code before the allowance)
    monkeypatch.setattr(ring2d, "_corner_segment_distance", lambda *args: math.inf)
    before = run_scenario(parse_scenario(_tip_scenario(3.005))).runs[0]
    assert before.jumps == 0
    assert before.min_clearance < rs - 1e-3, before.min_clearance
