"""Run metrics: clearance, path length, final distance, status (INTERFACE.md JSON)."""

from __future__ import annotations

import math

import numpy as np

from hybridnav.hybrid.arc import HybridArc

STATUSES = ("reached", "timeout", "zeno", "collision", "stalled")


def min_clearance(arc: HybridArc) -> float:
    """min_t d(x(t), O_W) − r on the true geometry (arc.clearance is d(x, O_W) − r)."""
    return float(np.min(arc.clearance)) if len(arc) else math.nan


def final_distance(arc: HybridArc) -> float:
    """‖x‖ at the end of the arc: the distance from the robot's centre to the target."""
    return float(np.linalg.norm(arc.x[-1])) if len(arc) else math.nan


def jump_count(arc: HybridArc) -> int:
    """Number of mode switches."""
    return len(arc.jumps)


def max_input_step(arc: HybridArc) -> float:
    """Largest change of u between consecutive samples (for continuity checks)."""
    if len(arc) < 2:
        return 0.0
    return float(np.max(np.linalg.norm(np.diff(arc.u, axis=0), axis=1)))
