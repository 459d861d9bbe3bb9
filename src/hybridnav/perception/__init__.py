"""Perceptions: the geometric questions a controller asks, answered from a map or a scan."""

from typing import TYPE_CHECKING, Any

from hybridnav.perception.base import Observation, Perception

if TYPE_CHECKING:
    from hybridnav.perception.map2d import MapPerception
    from hybridnav.perception.scan2d import (
        ScanPerception,
        ScanSegmentation,
        SimulatedScanPerception,
        distance_to_path,
        rectangle_hit,
    )

_LAZY = {
    "MapPerception": "hybridnav.perception.map2d",
    "ScanPerception": "hybridnav.perception.scan2d",
    "ScanSegmentation": "hybridnav.perception.scan2d",
    "SimulatedScanPerception": "hybridnav.perception.scan2d",
    "distance_to_path": "hybridnav.perception.scan2d",
    "rectangle_hit": "hybridnav.perception.scan2d",
}
"""Names imported at their first use (PEP 562): the scan processing and its kernels are
not loaded by what needs only the observation types (``perception.base``)."""


def __getattr__(name: str) -> Any:
    import importlib

    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'hybridnav.perception' has no attribute {name!r}")


__all__ = [
    "MapPerception",
    "Observation",
    "Perception",
    "ScanPerception",
    "ScanSegmentation",
    "SimulatedScanPerception",
    "distance_to_path",
    "rectangle_hit",
]
