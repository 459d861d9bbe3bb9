"""Malformed and degraded scans, injected into a scan stream: the ROS soak's faults.

Each fault class turns a good ``sensor_msgs/LaserScan``-shaped message (the rclpy class
or any object with its fields) into a degraded one, in place, and names the refusal
reason the node must give (None: a degraded scan the node may accept and must act on
safely).  :class:`ScanFaults` is a ``scan_filter`` for
:meth:`hybridnav.ros.sim_node.SimulatorNode.run` (or any loop): with probability
``rate`` it applies one class drawn at random, and it counts what it injected.  No ROS
import here.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["FAULTS", "SOAK_FAULTS", "Fault", "ScanFaults"]


def _bearings(msg: Any) -> np.ndarray:
    n = len(msg.ranges)
    return np.asarray(msg.angle_min + msg.angle_increment * np.arange(n), dtype=np.float64)


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.asarray(np.mod(a + math.pi, 2.0 * math.pi) - math.pi, dtype=np.float64)


def _nan_front(width_deg: float) -> Callable[[Any, np.random.Generator], None]:
    """NaN over the front sector [−w/2, w/2) (half-open: 180° is exactly half the beams)."""

    def apply(msg: Any, rng: np.random.Generator) -> None:
        half = math.radians(width_deg) / 2.0
        b = _wrap(_bearings(msg))
        r = np.asarray(msg.ranges, dtype=np.float64)
        r[(b >= -half) & (b < half)] = math.nan
        msg.ranges = [float(v) for v in r]

    return apply


def _half_increment(msg: Any, rng: np.random.Generator) -> None:
    """The declared increment half the true one (angle_max and the beams unchanged)."""
    msg.angle_increment = msg.angle_increment / 2.0


def _few_beams(k: int) -> Callable[[Any, np.random.Generator], None]:
    """k beams evenly spread over the turn, the first straight ahead, with their ranges."""

    def apply(msg: Any, rng: np.random.Generator) -> None:
        n = len(msg.ranges)
        b = _wrap(_bearings(msg))
        i0 = int(np.argmin(np.abs(b)))
        idx = [(i0 + j * n // k) % n for j in range(k)]
        inc = 2.0 * math.pi / k
        msg.ranges = [float(msg.ranges[i]) for i in idx]
        msg.angle_min = float(b[i0])
        msg.angle_increment = inc
        msg.angle_max = float(b[i0]) + (k - 1) * inc

    return apply


def _future(seconds: float) -> Callable[[Any, np.random.Generator], None]:
    def apply(msg: Any, rng: np.random.Generator) -> None:
        st = msg.header.stamp
        st.sec = int(st.sec) + int(seconds)

    return apply


def _neg_inf_ahead(msg: Any, rng: np.random.Generator) -> None:
    """Three beams straight ahead read −inf ("closer than range_min", REP 117), with
    range_min 0.12 m (the LDS-01's): the node must read an obstacle at range_min."""
    b = _wrap(_bearings(msg))
    i0 = int(np.argmin(np.abs(b)))
    n = len(msg.ranges)
    r = [float(v) for v in msg.ranges]
    for i in (i0 - 1, i0, i0 + 1):
        r[i % n] = -math.inf
    msg.ranges = r
    msg.range_min = 0.12


def _isolated_nan(msg: Any, rng: np.random.Generator) -> None:
    """5 % of the beams NaN, never two in a row: a tolerable scan."""
    r = np.asarray(msg.ranges, dtype=np.float64)
    n = len(r)
    picks = rng.choice(n // 2, size=max(1, n // 20), replace=False) * 2
    r[picks] = math.nan
    msg.ranges = [float(v) for v in r]


@dataclass(frozen=True)
class Fault:
    """One class of degraded scans: ``apply(msg, rng)`` spoils the message in place;
    ``expect`` the node's refusal reason, or None if the scan is usable."""

    name: str
    apply: Callable[[Any, np.random.Generator], None]
    expect: str | None


FAULTS: tuple[Fault, ...] = (
    Fault("nan_front_120", _nan_front(120.0), "invalid_sector"),
    Fault("nan_front_180", _nan_front(180.0), "invalid_sector"),
    Fault("half_increment", _half_increment, "bad_geometry"),
    Fault("one_beam", _few_beams(1), "too_few_beams"),
    Fault("four_beams", _few_beams(4), "too_few_beams"),
    Fault("future_20s", _future(20.0), "future_stamp"),
    Fault("future_3600s", _future(3600.0), "future_stamp"),
    Fault("neg_inf_ahead", _neg_inf_ahead, None),
    Fault("isolated_nan", _isolated_nan, None),
)
"""The classes the reviewer of issue 11 found accepted (NaN front sectors of 120° and
180°, a halved angle_increment, 1 and 4 beams, stamps 20 s and 1 h ahead), and two
degraded scans the node must accept and act on (−inf ahead, isolated NaN beams)."""

SOAK_FAULTS: tuple[Fault, ...] = tuple(f for f in FAULTS if f.name != "neg_inf_ahead")
"""The soak's default classes: all but ``neg_inf_ahead``.  That one is a *phantom*: the
simulated LiDAR reports "closer than range_min" where nothing is.  The node must believe
−inf (REP 117), so the controller avoids an obstacle that is not there, which is safe,
but it may set its hit point h there.  From such an h, following the real boundary may
never bring ‖x‖ below ‖h‖ − ε (4.22), and the robot then circles the obstacle in mode
±1 without arriving (seen in 6 of 200 soak runs; docs/ros2.md).  Nothing in a scan lets
the node tell a phantom from an obstacle, so the soak counts phantoms separately
(``SOAK_PHANTOMS=1``)."""


@dataclass
class ScanFaults:
    """A scan filter injecting :data:`FAULTS` (or ``faults``) at random.

    Each scan is spoilt with probability ``rate`` by one class drawn uniformly; the good
    scans of the first ``clean_start`` seconds are left alone.  ``injected`` counts the
    classes applied, ``scans`` every scan seen.
    """

    rate: float = 0.3
    seed: int = 0
    faults: Sequence[Fault] = FAULTS
    clean_start: float = 0.0
    injected: dict[str, int] = field(default_factory=dict)
    scans: int = 0
    log: list[tuple[float, str]] = field(default_factory=list)
    """(time, class) of every injection, in order."""
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not 0.0 <= self.rate <= 1.0:
            raise ValueError(f"rate must lie in [0, 1], got {self.rate!r}")
        if not self.faults:
            raise ValueError("no fault classes")
        self.rng = np.random.default_rng(self.seed)

    def __call__(self, t: float, msg: Any) -> Any:
        self.scans += 1
        if t < self.clean_start or self.rng.random() >= self.rate:
            return msg
        fault = self.faults[int(self.rng.integers(len(self.faults)))]
        fault.apply(msg, self.rng)
        self.injected[fault.name] = self.injected.get(fault.name, 0) + 1
        self.log.append((t, fault.name))
        return msg

    def expected_refusals(self) -> dict[str, int]:
        """The refusal counts by reason the injected classes must produce."""
        out: dict[str, int] = {}
        by_name = {f.name: f for f in self.faults}
        for name, k in self.injected.items():
            reason = by_name[name].expect
            if reason is not None:
                out[reason] = out.get(reason, 0) + k
        return out
