"""Hybrid arcs: solutions on a hybrid time domain (t, j), §2.4 of the thesis."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class JumpEvent:
    """One jump of a hybrid arc: at (t, j) the state x is mapped from q_before to q_after."""

    index: int
    """Row of the arc holding the state just before the jump (row index + 1 is after it)."""
    t: float
    j: int
    x: NDArray[np.float64]
    q_before: Any
    q_after: Any


@dataclass(frozen=True)
class HybridArc:
    """A sampled hybrid arc (t, j, x, q) with the input u applied at each sample.

    Row i holds the state at hybrid time (t[i], j[i]).  A jump appears as two rows with
    the same t and consecutive j; flows as rows with the same j and increasing t.
    ``m`` is the controller's mode indicator at each row (for plots and tests);
    ``q`` holds the full discrete state at each row.
    """

    t: NDArray[np.float64]
    j: NDArray[np.int64]
    x: NDArray[np.float64]
    u: NDArray[np.float64]
    m: NDArray[np.int64]
    q: tuple[Any, ...]
    clearance: NDArray[np.float64]
    jumps: tuple[JumpEvent, ...] = field(default=())
    heading: NDArray[np.float64] | None = None
    """The heading θ ∈ [−π, π) at each row for a unicycle run (4.43), None otherwise;
    x stays the 2D position and u holds the inputs (ν, ω) then."""

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def path_length(self) -> float:
        """Length of the polygonal path through the samples."""
        if len(self) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.x, axis=0), axis=1)))
