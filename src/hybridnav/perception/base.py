"""What a controller may ask about the world at the robot's position.

Every set of the thesis's chapter-3 controller is decided by a few geometric questions at
x: how far is the nearest obstacle, where is its closest point and is it unique, and how
close does the straight path Ls(x, 0) to the target pass to that obstacle.  A perception
answers them in one :class:`Observation`; `MapPerception` from exact geometry,
`ScanPerception` (sensor-based, Algorithm 2) from one range scan.  Coordinates are in the
target frame: the target is the origin.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray


class Observation(NamedTuple):
    """Answers to the controller's geometric questions at one position x.

    A NamedTuple (immutable, cheap to build) because one is made per control step.
    """

    d: float
    """d(x, O_W) over the obstacles O_1..O_b (not the workspace complement); inf if none."""
    k: int
    """Index of the nearest obstacle (0-based, into ``World.obstacles``); -1 if none."""
    px: float
    """First coordinate of Π(x, O_k), the closest point of the nearest obstacle."""
    py: float
    """Second coordinate of Π(x, O_k)."""
    n_closest: int
    """Number of distinct closest points on O_k (1: Π is unique)."""
    seg_d: float
    """d(Ls(x, 0), O_k): distance from the segment joining x and the target to O_k."""
    tilt: float = 0.0
    """sin φ, φ the largest angle by which the normal x − Π may be tilted from the true
    one (0: exact, as from a map; a noisy scan's bound, see ScanPerception.noise_std)."""


class Observation3D(NamedTuple):
    """What the chapter-5 controller asks at x ∈ R³ (Algorithm 5), in one query."""

    d: float
    """d(x, O_W) over the obstacles O_1..O_b (not O_0); inf if none."""
    k: int
    """Index of the nearest obstacle; -1 if none."""
    px: float
    """Π(x, O_k), first coordinate."""
    py: float
    pz: float
    n_closest: int
    """Number of distinct closest points on O_k."""
    seg_d: float
    """d(Ls(x, 0), O_k)."""
    d0: float
    """d(x, O_0): distance to the complement of a bounded workspace; inf if unbounded."""


class Perception(Protocol):
    """Anything that answers a controller's questions at a position: an
    :class:`Observation` in 2D, an :class:`Observation3D` in 3D."""

    def observe(self, x: NDArray[np.float64]) -> Observation | Observation3D:
        """The observation at robot position x (target frame)."""
        ...


class Perception2D(Protocol):
    """A perception for the 2D controllers: answers with an :class:`Observation`."""

    def observe(self, x: NDArray[np.float64]) -> Observation:
        """The observation at robot position x (target frame)."""
        ...
