"""Sensor models: range scans of the true world, as a robot's sensors would return them."""

from hybridnav.sensors.lidar2d import Lidar2D
from hybridnav.sensors.lidar3d import Lidar3D, PointCloud
from hybridnav.sensors.scan import LaserScan

__all__ = ["LaserScan", "Lidar2D", "Lidar3D", "PointCloud"]
