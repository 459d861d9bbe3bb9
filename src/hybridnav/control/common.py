"""Parameter rules the thesis's controllers share (chapters 3 and 5).

r̄ and r̄s are defined the same way in (3.1) and (5.2), the separation assumptions 3.1
and 5.1 read alike, and the defaults hybridnav derives from them are the same; the
controllers' own modules add what is specific to each chapter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from hybridnav.control.keys import Key
from hybridnav.errors import ParameterError
from hybridnav.perception.base import Observation
from hybridnav.world import World, obstacle_label

MAX_CONSECUTIVE_JUMPS = 8
"""Jumps in a row without flowing before a run ends as ``zeno``."""


def finite_positive(key: str, value: Any) -> float:
    """``value`` as a finite float > 0, or a ParameterError naming ``key``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(key, f"must be a number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ParameterError(key, f"must be a finite number > 0, got {value!r}")
    return v


DEFAULT_MAX_JUMPS = 10_000
"""A run with more jumps than this ends with status ``zeno``."""

DWELL_TIME = Key(
    "dwell_time",
    "τ (Remark 3.2)",
    "nonnegative",
    default="one integration step",
    rule="≥ 0",
    meaning="the least time between two jumps",
    unit="s",
)
"""``dwell_time``, a key of every hybrid family."""

MAX_JUMPS = Key(
    "max_jumps",
    "",
    "count",
    default=f"{DEFAULT_MAX_JUMPS}",
    rule="an integer ≥ 1. A run with more jumps than this ends with status `zeno`",
    meaning="the bound on jumps that makes every run end",
)
"""``max_jumps``, a key of every hybrid family."""


def jump_settings(overrides: Mapping[str, Any]) -> tuple[float | None, int]:
    """The ``dwell_time`` (τ ≥ 0, Remark 3.2; None: one integration step) and
    ``max_jumps`` (an integer ≥ 1) keys, checked."""
    dwell: float | None = None
    if overrides.get("dwell_time") is not None:
        try:
            dwell = float(overrides["dwell_time"])
        except (TypeError, ValueError):
            raise ParameterError("dwell_time", "must be a number ≥ 0") from None
        if not math.isfinite(dwell) or dwell < 0.0:
            raise ParameterError("dwell_time", f"must be a finite number ≥ 0, got {dwell!r}")
    max_jumps = DEFAULT_MAX_JUMPS
    if "max_jumps" in overrides:
        mj = overrides["max_jumps"]
        if isinstance(mj, bool) or not isinstance(mj, int) or mj < 1:
            raise ParameterError("max_jumps", f"must be an integer ≥ 1, got {mj!r}")
        max_jumps = mj
    return dwell, max_jumps


def check_separation(world: World, radius: float, rule: str) -> None:
    """Every pair of obstacles (O_0 included) more than 2r apart — Assumption 3.1 or 5.1
    (``rule`` names it in the message)."""
    i, j, dist = world.closest_pair()
    if dist <= 2.0 * radius:
        raise ParameterError(
            "obstacles",
            f"{rule} fails: d({obstacle_label(i)}, {obstacle_label(j)}) = {dist:.6g}"
            f" is not greater than 2r = {2.0 * radius:.6g}",
        )


@dataclass(frozen=True)
class DerivedQuantities:
    """What the thesis derives from the world: r̄ and r̄s ((3.1), (5.2))."""

    r_bar: float
    rs_bar: float
    target_clearance: float
    closest_pair: tuple[int, int, float]


def derived_quantities(world: World, radius: float) -> DerivedQuantities:
    """r̄ (Assumptions 3.1, 5.1) and r̄s ((3.1), (5.2)) for a robot of the given radius."""
    return DerivedQuantities(
        r_bar=world.r_bar,
        rs_bar=world.rs_bar(radius),
        target_clearance=world.target_clearance,
        closest_pair=world.closest_pair(),
    )


def default_safety_margin(rs_bar: float) -> float:
    """rs when the file gives none: 0.1, or a fifth of r̄s when that is smaller."""
    return min(0.1, 0.2 * rs_bar)


def default_gamma(rs_bar: float, rs: float, ra: float) -> float:
    """γ when the file gives none: half of its admissible range (0, r̄s − rs).

    Capped at max(2·ra, 0.5) so that a lone obstacle far from the target does not get a
    band of many metres.
    """
    return min(0.5 * (rs_bar - rs), max(2.0 * ra, 0.5))


def band_keeping_vector(
    x1: float, x2: float, m: int, obs: Observation, lam: float
) -> tuple[float, float]:
    """v_d(x, m) of (4.44), normalised: [[λ, m(1 − λ²)], [−m(1 − λ²), λ]] f with
    f = (x − Π)/‖x − Π‖ (4.45); (0, 0) where f is undefined.

    λ = 0 gives the unit rotational vector ν_m(f) of (4.11) (and, times ‖x‖, v of
    (3.5)); λ = 1 a purely radial move away from the obstacle, λ = −1 towards it.  The
    one band-keeping field of the chapter-3 and chapter-4 controllers and the unicycle.
    """
    return band_keeping_xy(x1, x2, m, obs.px, obs.py, lam)


def band_keeping_xy(
    x1: float, x2: float, m: int, px: float, py: float, lam: float
) -> tuple[float, float]:
    """:func:`band_keeping_vector` with Π = (px, py) (numba compiles this one too)."""
    n1 = x1 - px
    n2 = x2 - py
    nn = math.hypot(n1, n2)
    if nn == 0.0 or not math.isfinite(nn):
        return (0.0, 0.0)
    f1 = n1 / nn
    f2 = n2 / nn
    c = m * (1.0 - lam * lam)
    s = math.hypot(lam, c)  # ‖[[λ, c], [−c, λ]] f‖ = √(λ² + c²) ≥ √3/2
    return ((lam * f1 + c * f2) / s, (-c * f1 + lam * f2) / s)
