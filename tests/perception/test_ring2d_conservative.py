"""The virtual ring's distances from a smoothed scan are conservative (ring2d's
"Decision (conservative distances from a smoothed scan)").

Averaging beams over-estimates ranges at a convex corner; the ring perception reports
the smaller of the smoothed and the raw scan's d and seg_d, so near a wedge's tip it
never reads the obstacle farther than the raw returns do.
"""

from __future__ import annotations

import numpy as np

from hybridnav.geometry import Polygon
from hybridnav.perception.ring2d import RingScanPerception, corner_allowance
from hybridnav.perception.scan2d import ScanPerception
from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.world import World

WEDGE = World((Polygon([(-1.0, 0.3), (-1.6, 1.5), (-2.2, 0.9)]),))
LIDAR = Lidar2D(range=3.0, resolution_deg=1.0)


def test_smoothed_ring_distances_are_the_smaller_of_smoothed_and_raw() -> None:
    ring = RingScanPerception(0.2, 0.1, 0.25, smoothing_beams=5)
    smoothed = ScanPerception(0.2, 0.1, 0.25, smoothing_beams=5)
    raw = ScanPerception(0.2, 0.1, 0.25, smoothing_beams=1)
    bias_smoothed = bias_ring = -np.inf
    seen = 0
    for x1 in np.linspace(-1.3, -0.8, 11):
        for x2 in np.linspace(-0.15, 0.1, 6):
            x = np.array([x1, x2])
            true_d = WEDGE.clearance(x)
            if true_d < 0.3:
                continue
            scan = LIDAR.scan(WEDGE.scene, x)
            o, s, r = (p.observe_scan(scan, x) for p in (ring, smoothed, raw))
            assert o.d <= min(s.d, r.d) + 1e-12
            assert o.seg_d <= min(s.seg_d, r.seg_d) + 1e-12
            bias_smoothed = max(bias_smoothed, s.d - true_d)
            bias_ring = max(bias_ring, o.d - true_d)
            seen += 1
    assert seen >= 20
    # the corner bias of smoothing is real here (26 mm at this 53° tip), and the ring
    # reading keeps only the raw scan's: a tip between two beams at range ρ is missed by
    # up to ρΔθ/(2 tan(φ/2)), 6.5 mm at ρ = 0.35 m, Δθ = 1°, φ = 53°
    assert bias_smoothed > 0.02 and bias_ring < 7e-3, (bias_smoothed, bias_ring)


def test_without_smoothing_the_ring_reading_is_the_raw_one() -> None:
    """d and Π are the raw scan's; seg_d is lowered by at most the resolution allowance
    at ra + γ (ring2d, "Decision (resolution)")."""
    ring = RingScanPerception(0.2, 0.1, 0.25)
    raw = ScanPerception(0.2, 0.1, 0.25)
    x = np.array([-1.0, -0.1])
    scan = LIDAR.scan(WEDGE.scene, x)
    o, r = ring.observe_scan(scan, x), raw.observe_scan(scan, x)
    assert o._replace(seg_d=r.seg_d) == r
    allowance = corner_allowance(0.55, LIDAR.angle_increment, ring.corner_angle)
    assert r.seg_d - allowance <= o.seg_d <= r.seg_d
