"""The baselines the thesis compares against (SPEC §4), as single-mode controllers.

Each baseline has the interface of :class:`~hybridnav.control.convex2d.HybridConvex2D`
(``initial_state``, ``mode``, ``flow``, ``in_flow_set``, ``in_jump_set``, ``jump``,
``step``) with one mode: the flow set is everything, the jump set is empty and the
discrete state is the trivial :class:`BaselineState`.  They read the world through a
perception that answers with every obstacle's distance and closest point
(:mod:`hybridnav.perception.obstacles2d`: :class:`MapQueries` from the map, or
:class:`~hybridnav.perception.obstacles2d.ScanObstacles` from a LiDAR scan); the
chapter-3 :class:`~hybridnav.perception.Observation` only has the nearest one.  Their
scenario families (parameter rules and defaults) are in
:mod:`hybridnav.control.baselines.families`.

- :class:`~hybridnav.control.baselines.apf.ArtificialPotentialField` (Khatib 1986)
- :class:`~hybridnav.control.baselines.navigation_function.NavigationFunction`
  (Koditschek–Rimon 1990)
- :class:`~hybridnav.control.baselines.separating_hyperplane.SeparatingHyperplane`
  (Arslan–Koditschek 2019)
"""

from hybridnav.control.baselines.apf import ArtificialPotentialField
from hybridnav.control.baselines.base import (
    BaselineParams,
    BaselineState,
    MapObservation,
    MapQueries,
    SingleModeController,
    solver_config,
)
from hybridnav.control.baselines.navigation_function import NavigationFunction
from hybridnav.control.baselines.separating_hyperplane import SeparatingHyperplane

__all__ = [
    "ArtificialPotentialField",
    "BaselineParams",
    "BaselineState",
    "MapObservation",
    "MapQueries",
    "NavigationFunction",
    "SeparatingHyperplane",
    "SingleModeController",
    "solver_config",
]
