"""What the figures need from the core, stated structurally.

The plotting code only reads a few attributes of worlds, parameters, runs and
controllers.  Stating them as protocols keeps :mod:`hybridnav.viz` importable and
type-checkable on its own (it is an adapter on top of the core, ARCHITECTURE.md idea 3)
and lets tests hand it small hand-made objects.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from hybridnav.hybrid.arc import HybridArc
from hybridnav.perception.base import Observation


class ShapeLike(Protocol):
    """An obstacle shape (``hybridnav.geometry``): exact geometry and its dilations."""

    def to_shapely(self) -> Any:
        """The obstacle as a shapely geometry."""
        ...

    def dilated(self, r: float) -> Any:
        """The r-dilation D_r(O) as a shapely geometry."""
        ...


class WorkspaceLike(Protocol):
    """A bounded workspace W (``hybridnav.geometry.Workspace``)."""

    def to_shapely(self) -> Any:
        """W as a shapely geometry."""
        ...

    def inner(self, r: float) -> Any:
        """W minus the r-dilation of its complement, as a shapely geometry."""
        ...


class WorldLike(Protocol):
    """Obstacles plus an optional workspace, in the target frame (``hybridnav.world``)."""

    @property
    def obstacles(self) -> Sequence[ShapeLike]: ...

    @property
    def workspace(self) -> WorkspaceLike | None: ...


class ParamsLike(Protocol):
    """The chapter-3 controller parameters (``Convex2DParams``) the figures use."""

    @property
    def r(self) -> float: ...

    @property
    def rs(self) -> float: ...

    @property
    def gamma(self) -> float: ...

    @property
    def gamma_s(self) -> float: ...

    @property
    def gamma_a(self) -> float: ...

    @property
    def ra(self) -> float: ...


class PathParamsLike(Protocol):
    """What paths and distance plots read of any controller's parameters: r, ra and γ
    (``Convex2DParams``, ``Nonconvex2DParams``, …)."""

    @property
    def r(self) -> float: ...

    @property
    def ra(self) -> float: ...

    @property
    def gamma(self) -> float: ...


class RunLike(Protocol):
    """One run (``hybridnav.runner.RunResult``): its hybrid arc and its end status."""

    @property
    def arc(self) -> HybridArc: ...

    @property
    def status(self) -> str: ...


class ControllerLike(Protocol):
    """The set-membership questions of ``HybridConvex2D`` the region maps ask."""

    def region(self, x: NDArray[np.float64], obs: Observation) -> str: ...

    def extended_front(self, x: NDArray[np.float64], obs: Observation) -> bool: ...

    def in_flow_set(self, x: NDArray[np.float64], q: Any, obs: Observation) -> bool: ...

    def in_jump_set(self, x: NDArray[np.float64], q: Any, obs: Observation) -> bool: ...


class PerceptionLike(Protocol):
    """Anything answering :class:`~hybridnav.perception.base.Observation` questions."""

    def observe(self, x: NDArray[np.float64]) -> Observation: ...
