"""Figures and files: what every figure writer of :mod:`hybridnav.viz` shares.

Figures are :class:`matplotlib.figure.Figure` objects built directly (no pyplot): no
global state, nothing to close, and the Agg canvas is attached explicitly, so this works
whatever backend the caller has selected.  Every writer module imports this one and
nothing imports them back, so the imports of :mod:`hybridnav.viz` point one way.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hybridnav.control.family import ControllerFamily

from ._protocols import WorldLike
from .trajectory import trajectory_limits

DPI = 150

FIGURE_KINDS: tuple[str, ...] = ("trajectory", "distance", "norm", "regions")
"""The PNGs of a 2D hybrid scenario, ``{name}-{kind}.png``, in the order written."""

FIGURE_KINDS_3D: tuple[str, ...] = ("trajectory", "distance", "norm")
"""The PNGs of a 3D scenario; ``{name}-trajectory.html`` follows when plotly is there."""

COMMON_KINDS: tuple[str, ...] = ("trajectory", "distance", "norm")
"""The PNGs of a 2D family that declares no figures of its own."""


def new_figure(width: float, height: float) -> Figure:
    """A Figure with constrained layout and an Agg canvas attached."""
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig: Figure, path: Path, dpi: int = DPI, tight: bool = False) -> Path:
    """Write a figure as PNG through its Agg canvas (``tight``: trim the white margins)."""
    if tight:
        fig.savefig(path, dpi=dpi, format="png", bbox_inches="tight", pad_inches=0.08)
    else:
        fig.savefig(path, dpi=dpi, format="png")
    return path


def safe_name(name: str) -> str:
    """A scenario name usable as a file-name prefix (no path separators)."""
    return name.replace("/", "_").replace("\\", "_").strip() or "scenario"


def figure_paths(scenario: Any, out_dir: Path, kinds: Sequence[str]) -> dict[str, Path]:
    """``{out_dir}/{name}-{kind}.png`` per kind (``out_dir`` is created)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prefix = safe_name(str(scenario.name))
    return {kind: out / f"{prefix}-{kind}.png" for kind in kinds}


def scenario_family(scenario: Any) -> ControllerFamily:
    """The controller family of ``scenario.controller_type``: it says which figures a run
    draws and builds the controller its region maps ask.

    Raises TypeError for an object without ``controller_type`` and ValueError for a type
    this installation cannot run.
    """
    from hybridnav.control.registry import family, family_names

    ctype = getattr(scenario, "controller_type", None)
    if not isinstance(ctype, str):
        raise TypeError(
            f"the figures of a run are chosen by its controller family: "
            f"{type(scenario).__name__} has no controller_type naming one"
        )
    try:
        return family(ctype)
    except KeyError:
        known = ", ".join(sorted(family_names()))
        raise ValueError(
            f"no controller family {ctype!r} to draw figures for; known: {known}"
        ) from None


def trajectory_size(
    world: WorldLike, runs: Sequence[Any], params: Any, target: Any
) -> tuple[float, float]:
    """A figure size whose axes match the plotted region's aspect (legend below or right)."""
    x0, x1, y0, y1 = trajectory_limits(world, runs, params, target)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    if aspect < 1 / 1.3:  # wide: legend below
        width = 9.0
        height = min(max(width * aspect + 2.2, 3.5), 10.0)
    else:  # tall or square: legend right
        height = 6.5
        width = min(max(height / aspect + 3.2, 6.0), 12.0)
    return width, height


def region_panels(
    window: tuple[float, float, float, float], legend_height: float
) -> tuple[Figure, list[Axes]]:
    """Four panels (regions, then one per mode) shaped to a target-frame window
    (xmin, ymin, xmax, ymax): one row for a tall window, 2 × 2 otherwise, with
    ``legend_height`` inches below for the suptitle and the figure legends.

    A panel's decorations take ~0.9 in (title, x label) high and ~0.7 in (y label) wide.
    """
    x0, y0, x1, y1 = window
    aspect = min(max((y1 - y0) / max(x1 - x0, 1e-12), 0.4), 2.5)
    if aspect > 1.3:  # tall window: one row of four panels
        pw = min(3.4, 5.5 / aspect)
        fig = new_figure(4 * (pw + 0.7) + 0.2, pw * aspect + 0.9 + legend_height)
        axs = fig.subplots(1, 4)
    else:
        pw = 4.8 if aspect < 0.8 else 4.4
        fig = new_figure(2 * (pw + 0.7) + 0.2, 2 * (pw * aspect + 0.9) + legend_height)
        axs = fig.subplots(2, 2)
    return fig, list(axs.flat)
