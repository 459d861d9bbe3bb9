"""Perceptions: the geometric questions a controller asks, answered from a map or a scan."""

from hybridnav.perception.base import Observation, Perception
from hybridnav.perception.map2d import MapPerception

__all__ = ["MapPerception", "Observation", "Perception"]
