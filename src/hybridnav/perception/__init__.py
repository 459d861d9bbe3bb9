"""Perceptions: the geometric questions a controller asks, answered from a map or a scan."""

from hybridnav.perception.base import Observation, Perception
from hybridnav.perception.map2d import MapPerception
from hybridnav.perception.scan2d import (
    ScanPerception,
    ScanSegmentation,
    SimulatedScanPerception,
    distance_to_path,
    rectangle_hit,
)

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
