"""Figures: paths coloured by mode, distance/norm time series, region and flow/jump maps.

An optional adapter on top of the core (it needs matplotlib).  Nothing here selects a
matplotlib backend or touches pyplot: figures are ``matplotlib.figure.Figure`` objects
with an Agg canvas (:func:`new_figure`), and the ``plot_*`` functions draw on axes the
caller provides.  Coordinates are drawn in the USER frame: target-frame states, worlds
and grids are shifted by the scenario's target.
"""

from .figures import new_figure, region_obstacle, write_run_figures
from .regions import RegionGrid, plot_region_map, region_grid, region_window
from .style import MODE_COLORS, MODE_LABELS, REGION_COLORS, SET_COLORS
from .timeseries import SeriesArtists, plot_distance, plot_norm
from .trajectory import TrajectoryArtists, plot_trajectories, trajectory_limits

__all__ = [
    "MODE_COLORS",
    "MODE_LABELS",
    "REGION_COLORS",
    "SET_COLORS",
    "RegionGrid",
    "SeriesArtists",
    "TrajectoryArtists",
    "new_figure",
    "plot_distance",
    "plot_norm",
    "plot_region_map",
    "plot_trajectories",
    "region_grid",
    "region_obstacle",
    "region_window",
    "trajectory_limits",
    "write_run_figures",
]
