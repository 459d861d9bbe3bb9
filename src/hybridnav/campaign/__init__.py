"""Campaigns: random worlds by construction, and many runs over them."""

from hybridnav.campaign.worlds import random_convex_world_2d, random_free_points

__all__ = ["random_convex_world_2d", "random_free_points"]
