"""Figures: paths coloured by mode, distance/norm time series, region and flow/jump maps,
LiDAR snapshots (Fig. 3.4), animations of runs, and 3D paths (chapter 5) as PNG and,
with plotly (extra ``html``), as an interactive HTML view.

An optional adapter on top of the core (it needs matplotlib).  Nothing here selects a
matplotlib backend or touches pyplot: figures are ``matplotlib.figure.Figure`` objects
with an Agg canvas (:func:`new_figure`), and the ``plot_*`` functions draw on axes the
caller provides.  :func:`write_run_figures` draws what the scenario's controller family
declares (``ControllerFamily.figures``); region maps are one grid over the controller
protocol (:mod:`hybridnav.viz.grid`).  Coordinates are drawn in the USER frame:
target-frame states, worlds and grids are shifted by the scenario's target.
"""

from ._figure import new_figure
from .animation import animate_run, frame_times
from .figures import region_obstacle, write_run_figures, write_run_figures_3d
from .html3d import plotly_available, trajectory_figure_3d, write_trajectory_html
from .regions import RegionGrid, plot_region_map, region_grid, region_window
from .snapshot import (
    NEAREST_COLOR,
    SnapshotArtists,
    plot_snapshot,
    rectangle_corners,
    segment_colors,
    snapshot_figure,
    snapshot_rows,
    write_snapshots,
)
from .style import MODE_COLORS, MODE_LABELS, REGION_COLORS, SET_COLORS
from .timeseries import SeriesArtists, plot_distance, plot_norm
from .trajectory import TrajectoryArtists, plot_trajectories, trajectory_limits
from .trajectory3d import (
    Trajectory3DArtists,
    avoidance_phases,
    plot_trajectories_3d,
    trajectory_limits_3d,
)

__all__ = [
    "MODE_COLORS",
    "MODE_LABELS",
    "NEAREST_COLOR",
    "REGION_COLORS",
    "SET_COLORS",
    "RegionGrid",
    "SeriesArtists",
    "SnapshotArtists",
    "Trajectory3DArtists",
    "TrajectoryArtists",
    "animate_run",
    "avoidance_phases",
    "frame_times",
    "new_figure",
    "plot_distance",
    "plot_norm",
    "plot_region_map",
    "plot_snapshot",
    "plot_trajectories",
    "plot_trajectories_3d",
    "plotly_available",
    "rectangle_corners",
    "region_grid",
    "region_obstacle",
    "region_window",
    "segment_colors",
    "snapshot_figure",
    "snapshot_rows",
    "trajectory_figure_3d",
    "trajectory_limits",
    "trajectory_limits_3d",
    "write_run_figures",
    "write_run_figures_3d",
    "write_snapshots",
    "write_trajectory_html",
]
