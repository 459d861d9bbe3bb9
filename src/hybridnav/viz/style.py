"""Fixed colours, markers and legend entries shared by every hybridnav figure.

One colour per mode, the same in every plot, so that a path, a distance curve and a
norm curve read alike: move-to-target (m = 0), clockwise avoidance (m = 1),
counter-clockwise avoidance (m = −1).  Colours are from the Okabe–Ito palette
(distinguishable with the common colour-vision deficiencies).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

MODE_COLORS: dict[int, str] = {
    0: "#0072B2",  # blue: move-to-target
    1: "#E69F00",  # orange: clockwise avoidance
    -1: "#009E73",  # bluish green: counter-clockwise avoidance
}
"""Colour of each mode m."""

UNKNOWN_MODE_COLOR = "#7f7f7f"
"""Colour of a mode value outside {−1, 0, 1} (should not happen in chapter 3)."""

MODE_LABELS: dict[int, str] = {
    0: "move-to-target (m = 0)",
    1: "clockwise avoidance (m = 1)",
    -1: "counter-clockwise avoidance (m = −1)",
}
"""Legend text of each mode m."""

MODE_ORDER: tuple[int, ...] = (0, 1, -1)

TARGET_COLOR = "#D00000"
OBSTACLE_FACE = "#8c8c8c"
OBSTACLE_EDGE = "#404040"
DILATION_COLOR = "#202020"
WORKSPACE_EDGE = "#000000"
WORKSPACE_OUTSIDE = "#d9d9d9"

MODIFIED_FACE = "#ebe6f3"
"""Fill of the part of O^M_W the reshaping M(O_W, α) (4.4) added to the true obstacles."""
MODIFIED_EDGE = "#6a51a3"
"""Outline ∂O^M_W of the modified obstacles."""
MODIFIED_HATCH = "///"
MODIFIED_HATCH_COLOR = "#9e8fc4"
"""The hatch lines (matplotlib draws a patch's hatch in its edge colour)."""

ENTER_MARKER = "^"
"""Marker of a jump m = 0 → m ≠ 0 (entering obstacle avoidance)."""
LEAVE_MARKER = "v"
"""Marker of a jump m ≠ 0 → m = 0 (leaving obstacle avoidance)."""
START_MARKER = "o"
FAIL_MARKER = "X"
"""Marker at the end of a run whose status is not ``reached``."""

REGION_ORDER: tuple[str, ...] = ("outside", "back", "front", "side_1", "side_-1")
"""Labels returned by ``HybridConvex2D.region``, in legend order."""

REGION_COLORS: dict[str, str] = {
    "blocked": "#bdbdbd",  # not in W_ra: inside D_ra(O_W) or outside W's inner set
    "outside": "#ffffff",
    "back": "#a6cee3",
    "front": "#fb9a99",
    "side_1": "#fdd49e",
    "side_-1": "#b2df8a",
    # chapter 4 (Fig. 4.8), in the colours of the chapter-3 regions they play the part of
    "landing": "#fb9a99",
    "always_exit": "#a6cee3",
    "exit_1": "#fdd49e",
    "exit_-1": "#b2df8a",
}
"""Colour of each region of Figs. 3.2 and 4.8 (plus the part of the plane not in W_ra):
one palette for every controller's ``regions``."""

REGION_LABELS: dict[str, str] = {
    "blocked": r"not in $\mathcal{W}_{r_a}$",
    "outside": r"outside $\mathcal{N}_\gamma(\mathcal{D}_{r_a})$",
    "back": r"back $\mathcal{R}_b$",
    "front": r"front $\mathcal{R}_f$",
    "side_1": r"side $\mathcal{R}_{1}$",
    "side_-1": r"side $\mathcal{R}_{-1}$",
}

SET_COLORS: dict[str, str] = {
    "blocked": REGION_COLORS["blocked"],
    "neither": "#ffffff",
    "flow": "#92c5de",
    "jump": "#f4a582",
    "both": "#b08ac7",
}
"""Colours of the flow/jump-set panels (Fig. 3.3): only F_m, only J_m, both, neither."""

LAYER_STYLES: dict[str, dict[str, Any]] = {
    "ra": {"linestyle": "-", "linewidth": 1.2},
    "ra+gamma_a": {"linestyle": ":", "linewidth": 1.0},
    "ra+gamma_s": {"linestyle": "-.", "linewidth": 1.0},
    "ra+gamma": {"linestyle": "--", "linewidth": 1.0},
}
"""Line styles of the dilation outlines ∂D_{ra}, ∂D_{ra+γa}, ∂D_{ra+γs}, ∂D_{ra+γ}."""

LAYER_LABELS: dict[str, str] = {
    "ra": r"$\partial\mathcal{D}_{r_a}$",
    "ra+gamma_a": r"$\partial\mathcal{D}_{r_a+\gamma_a}$",
    "ra+gamma_s": r"$\partial\mathcal{D}_{r_a+\gamma_s}$",
    "ra+gamma": r"$\partial\mathcal{D}_{r_a+\gamma}$",
}


def mode_color(m: int) -> str:
    """The colour of mode m."""
    return MODE_COLORS.get(int(m), UNKNOWN_MODE_COLOR)


def mode_rgba(m: int) -> tuple[float, float, float, float]:
    """The colour of mode m as an RGBA tuple (what a LineCollection stores)."""
    return to_rgba(mode_color(m))


def mode_legend_handles(linewidth: float = 2.0) -> list[Line2D]:
    """Legend proxies for the three modes, in the fixed order 0, 1, −1."""
    return [
        Line2D([], [], color=MODE_COLORS[m], linewidth=linewidth, label=MODE_LABELS[m])
        for m in MODE_ORDER
    ]


def start_legend_handle() -> Line2D:
    """The legend entry of a start marker (white circle)."""
    return Line2D(
        [],
        [],
        linestyle="none",
        marker=START_MARKER,
        markerfacecolor="white",
        markeredgecolor="black",
        label="start",
    )


def target_legend_handle() -> Line2D:
    """The legend entry of the target marker (a filled circle at the origin)."""
    return Line2D(
        [],
        [],
        linestyle="none",
        marker="o",
        markerfacecolor=TARGET_COLOR,
        markeredgecolor="black",
        label="target",
    )


def jump_legend_handles() -> list[Line2D]:
    """Legend proxies for the two kinds of switching points."""
    return [
        Line2D(
            [],
            [],
            linestyle="none",
            marker=ENTER_MARKER,
            markerfacecolor="white",
            markeredgecolor="black",
            markersize=6,
            label="jump into avoidance",
        ),
        Line2D(
            [],
            [],
            linestyle="none",
            marker=LEAVE_MARKER,
            markerfacecolor="black",
            markeredgecolor="black",
            markersize=6,
            label="jump to move-to-target",
        ),
    ]


def region_legend_handles(
    keys: tuple[str, ...] | None = None, labels: Mapping[str, str] = REGION_LABELS
) -> list[Patch]:
    """Legend patches for a region map (Fig. 3.2 by default; ``labels`` name the regions
    of another chapter, e.g. Fig. 4.8)."""
    names = keys if keys is not None else ("blocked", *REGION_ORDER)
    return [
        Patch(facecolor=REGION_COLORS[k], edgecolor="0.4", linewidth=0.5, label=labels[k])
        for k in names
    ]


def set_legend_handles(m: int | None = None, blocked: str | None = None) -> list[Patch]:
    """Legend patches for a flow/jump panel (Fig. 3.3); with m, the labels name F_m, J_m.
    ``blocked`` labels the unclassified part (default: not in W_ra)."""
    sub = "m" if m is None else str(m)
    labels = {
        "flow": rf"flow set $\mathcal{{F}}_{{{sub}}}$ only",
        "jump": rf"jump set $\mathcal{{J}}_{{{sub}}}$ only",
        "both": rf"$\mathcal{{F}}_{{{sub}}}\cap\mathcal{{J}}_{{{sub}}}$",
        "neither": "neither",
        "blocked": REGION_LABELS["blocked"] if blocked is None else blocked,
    }
    return [
        Patch(facecolor=SET_COLORS[k], edgecolor="0.4", linewidth=0.5, label=labels[k])
        for k in ("flow", "jump", "both", "neither", "blocked")
    ]


def layer_legend_handles(keys: tuple[str, ...]) -> list[Line2D]:
    """Legend proxies for dilation outlines."""
    return [
        Line2D([], [], color=DILATION_COLOR, label=LAYER_LABELS[k], **LAYER_STYLES[k]) for k in keys
    ]
