"""The thesis figures each chapter of ``hybridnav reproduce`` writes, and the shipped
scenario behind each."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FigureJob:
    """One thesis figure (or group of figures) and the shipped scenario behind it."""

    figure: str
    """The thesis's figure numbers, e.g. ``"3.8, 3.9"``."""
    scenario: str
    """Name of the shipped scenario."""
    what: str
    """What the figure shows, in a few words."""
    snapshots: bool = False
    """Also write Fig. 3.4-like scan snapshots (LiDAR scenarios)."""
    extras: tuple[str, ...] = ()
    """Further figures of the job's scenario, by name in
    :data:`hybridnav.reproduce.chapter4.EXTRA_FIGURES` (e.g. ``"reshaping"``, Fig. 4.5)."""
    compare: tuple[str, ...] = ()
    """Further shipped scenarios run for the same figure (chapter ``comparison``)."""
    writer: str | None = None
    """A comparison figure of :data:`hybridnav.reproduce.comparison.WRITERS` drawn from
    the runs of ``scenario`` and ``compare``, instead of the standard figures."""
    grid: int = 0
    """n > 0: also run every compared controller from an n×n grid of starts (an outcome
    map, the failure set of Fig. 1.3)."""


CHAPTERS: dict[str, tuple[FigureJob, ...]] = {
    "chapter3": (
        FigureJob(
            "3.2, 3.3",
            "fig3-6-map",
            "regions, flow and jump sets around an obstacle (the -regions.png), "
            "and the Fig. 3.6 world from the exact map",
        ),
        FigureJob(
            "3.4, 3.6",
            "fig3-6",
            "the Fig. 3.6 run from a noiseless LiDAR, with scan snapshots like Fig. 3.4",
            snapshots=True,
        ),
        FigureJob("3.7", "fig3-7", "14 starts of a point robot, map-based"),
        FigureJob("3.7 (LiDAR)", "fig3-7-lidar", "the same 14 starts from a LiDAR"),
        FigureJob(
            "3.8, 3.9",
            "fig3-8",
            "the Fig. 3.6 world from a LiDAR with σ = 50 mm range noise; the "
            "-distance.png is Fig. 3.9",
            snapshots=True,
        ),
    ),
    "chapter4": (
        FigureJob(
            "4.5, 4.16, 4.17",
            "fig4-16-map",
            "3 non-convex obstacles, the robot from (-16, 4) with its hit points h1, h2, …; "
            "the -distance.png is Fig. 4.17 (distance from the true obstacles), the "
            "-reshaping.png Fig. 4.5 (O_W, M(O_W, α) and the convex hulls)",
            extras=("reshaping",),
        ),
        FigureJob(
            "4.7",
            "fig4-7-map",
            "three obstacles closer than 2α fused into one modified obstacle; the "
            "-virtual-ring.png is Fig. 4.7 (a ring of radius α rolled on them traces ∂O^M)",
            extras=("virtual_ring",),
        ),
        FigureJob(
            "4.8, 4.11",
            "fig4-8-map",
            "the -regions.png: landing, always-exit and directional exit regions (Fig. 4.8) "
            "and the flow and jump sets of m = 0, 1, −1 (Fig. 4.11) around a U",
        ),
        FigureJob(
            "4.16, 4.17 (LiDAR)",
            "fig4-16",
            "the Fig. 4.16 run from a LiDAR (Rs = 3 m, 1°) through the virtual ring of §4.6; "
            "the -distance.png is Fig. 4.17",
        ),
        FigureJob("4.18", "fig4-18-map", "10 starts of a point robot among 8 non-convex obstacles"),
        FigureJob("4.18 (LiDAR)", "fig4-18", "the same 10 starts from a LiDAR (Rs = 3 m, 1°)"),
        FigureJob(
            "4.19",
            "fig4-19",
            "from a LiDAR, two obstacles closer than 2α that the reshaping does not fuse "
            "(Assumption 4.2 fails; a map-based run is refused); the robot crosses the gap "
            "in avoidance mode with the virtual ring touching both obstacles",
        ),
        FigureJob(
            "U-trap",
            "u-trap",
            "a U-shaped trap: the -apf-comparison.png shows a potential field stalling in it "
            "and the hybrid controller reaching the target from the same starts",
            extras=("apf_comparison",),
        ),
    ),
    "chapter5": (
        FigureJob(
            "5.3",
            "fig5-3",
            "one convex polytope in 3D: the path in move-to-target and obstacle-avoidance "
            "mode, the hit point h and the plane P(h, a) of the avoidance",
        ),
        FigureJob(
            "5.4, 5.5",
            "fig5-4",
            "8 starts around a polytope and an ellipsoid; the -distance.png is Fig. 5.5 "
            "(the centre stays at least ra from the obstacles)",
        ),
        FigureJob(
            "5.6, 5.7",
            "fig5-6",
            "a point robot from 8 starts among two spheres with the sphere-world law; "
            "the -distance.png is Fig. 5.7 left, the -norm.png Fig. 5.7 right (‖x‖ never "
            "increases)",
        ),
        FigureJob("5.3 (range sensor)", "fig5-3-lidar", "Fig. 5.3 sensed with Rs = 1 m"),
        FigureJob("5.4 (range sensor)", "fig5-4-lidar", "Fig. 5.4 sensed with Rs = 1 m"),
        FigureJob("5.6 (range sensor)", "fig5-6-lidar", "Fig. 5.6 sensed with Rs = 1 m"),
    ),
    "comparison": (
        FigureJob(
            "1.1",
            "fig1-1-apf",
            "a potential field reaching the target from one start and stalling in a "
            "U-shaped trap from another; the hybrid controller (dashed) arrives from both",
            compare=("fig1-1-hybrid",),
            writer="potential_field",
        ),
        FigureJob(
            "1.3",
            "fig1-3-nf",
            "a navigation function in a sphere world: κ = 10 stalls only at the saddle "
            "behind O_1 (from its axis), κ = 3 at spurious minima; the hybrid controller "
            "arrives; bottom row: the outcome from a grid of starts (the failure set)",
            compare=("fig1-3-nf-small-kappa", "fig1-3-hybrid"),
            writer="navigation_function",
            grid=17,
        ),
        FigureJob(
            "1.5 (right), 3.10",
            "fig3-10-sh",
            "separating hyperplanes from a LiDAR stalling at long flat obstacles, the hybrid "
            "controller from the same LiDAR and starts arriving, and ‖x(t)‖ of both",
            compare=("fig3-10-hybrid",),
            writer="hyperplane",
        ),
        FigureJob(
            "1.5 (left), 3.11",
            "fig3-11-sh",
            "separating hyperplanes and the hybrid controller among disks, where both "
            "arrive: the hyperplanes' ‖x‖ decreases, the hybrid's may grow round an obstacle",
            compare=("fig3-11-hybrid",),
            writer="hyperplane",
        ),
    ),
}
"""The figures each chapter's ``reproduce`` writes."""
