"""What the figures need from the core, stated structurally.

The plotting code only reads a few attributes of worlds, parameters and runs; stating
them as protocols keeps :mod:`hybridnav.viz` type-checkable on its own and lets tests
hand it small hand-made objects.  Controllers are read through the controller protocol
itself, :class:`hybridnav.control.base.HybridController` (and perceptions through
:class:`~hybridnav.control.base.Observer`): no second declaration here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from hybridnav.control.base import LayeredParams
from hybridnav.hybrid.arc import HybridArc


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


PathParamsLike = LayeredParams
"""What paths and distance plots read of any controller's parameters: r, rs, ra and γ."""


@dataclass(frozen=True)
class RaLayer:
    """The :data:`PathParamsLike` of a controller drawn without a band: r and ra = r + rs
    (γ = 0), for the figures of a baseline or of a family that declares no figures; draw
    them with ``layers=("ra",)``."""

    r: float
    ra: float
    gamma: float = 0.0

    @property
    def rs(self) -> float:
        """rs = ra − r."""
        return self.ra - self.r


class ParamsLike(LayeredParams, Protocol):
    """The chapter-3 controller parameters (``Convex2DParams``) the figures use: the
    layers plus the landing and avoidance widths γs, γa."""

    @property
    def gamma_s(self) -> float: ...

    @property
    def gamma_a(self) -> float: ...


class RunLike(Protocol):
    """One run (``hybridnav.runner.RunResult``): its hybrid arc and its end status."""

    @property
    def arc(self) -> HybridArc: ...

    @property
    def status(self) -> str: ...
