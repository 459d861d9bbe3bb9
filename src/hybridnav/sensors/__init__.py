"""Sensor models: range scans of the true world, as a robot's sensors would return them."""

from hybridnav.sensors.scan import LaserScan

__all__ = ["LaserScan"]
