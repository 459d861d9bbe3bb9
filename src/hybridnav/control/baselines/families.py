"""The SPEC §4 baselines as scenario families: parameters from the world, checked.

What :mod:`hybridnav.control.registry` needs of ``type: apf | navigation_function |
separating_hyperplane``: the keys each type takes, their defaults and rules
(``params_for_start``), what ``hybridnav check`` prints, the controller, the solver
settings, the sampled-data and sensing rules, and the perception each reads.

Shared by the three (2D only in this version):

- ``safety_margin`` rs, default :data:`DEFAULT_SAFETY_MARGIN`; ra = r + rs is the
  distance the centre keeps from the obstacles (the potential field's ρ = d − ra, the
  navigation function's dilated disks r_i + ra, the separating hyperplanes' body radius).
  The start must lie in W_ra and the target farther than ra from every obstacle.
- The gains default to :data:`DEFAULT_GAIN` = 0.2, the thesis's κ in every chapter-3
  simulation, so that far from the obstacles every controller moves at κ‖x‖.
- The displacement per integration step is capped at rs/4 (the repulsions grow without
  bound near an obstacle; rs is the margin a step must not eat).
- Sampled data (SPEC §5): a held u moves the robot v·T per period.  The potential field
  and the navigation function have no speed bound of their own, so they need
  ``robot.max_speed`` with max_speed·T < rs; the separating-hyperplane law is safe while
  kT ≤ 1 (the robot stays on the segment from x to Π(0, LF(x)) ⊂ LF(x)).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.baselines import SingleModeController, solver_config
from hybridnav.control.baselines.apf import ArtificialPotentialField
from hybridnav.control.baselines.navigation_function import NavigationFunction
from hybridnav.control.baselines.separating_hyperplane import SeparatingHyperplane
from hybridnav.control.common import finite_positive
from hybridnav.control.family import ControllerFamily
from hybridnav.control.keys import Key, check_unique, key_names
from hybridnav.errors import ParameterError
from hybridnav.hybrid.solver import DEFAULT_STALL_DISTANCE, SolverConfig
from hybridnav.perception.obstacles2d import MapObstacles, ScanObstacles
from hybridnav.world import World, obstacle_label

__all__ = [
    "APF_KEYS",
    "DEFAULT_GAIN",
    "DEFAULT_NF_KAPPA",
    "DEFAULT_SAFETY_MARGIN",
    "NF_KEYS",
    "SH_KEYS",
    "APFParams",
    "NavigationFunctionParams",
    "SeparatingHyperplaneParams",
    "apf_params_for_start",
    "nf_params_for_start",
    "sh_params_for_start",
]

DEFAULT_SAFETY_MARGIN = 0.1
"""rs of a baseline when the file gives none (m)."""

DEFAULT_GAIN = 0.2
"""k_att of the potential field and k of the separating hyperplanes: the thesis's κ."""

DEFAULT_NF_KAPPA = 10.0
"""κ of the navigation function when the file gives none.  Koditschek and Rimon prove
that a large enough κ leaves only the target and saddles for every sphere world, but
their bound is far too large to use, and the threshold depends on the world: κ = 4
suffices in the thesis's Fig. 1.2, while in the shipped ``fig1-3-nf`` world (5 disks in a
disk) κ ≤ 6 leaves spurious minima and κ = 8 none (measured).  10 is above both; a κ too
small for a world shows as runs that end ``stalled`` at a spurious minimum."""

_SAFETY_MARGIN = Key(
    "safety_margin",
    "rs",
    "positive",
    default=f"{DEFAULT_SAFETY_MARGIN}",
    rule="> 0; the start in W_ra, ra = r + rs",
    meaning="the margin kept beyond the robot's radius: ra = r + rs",
    unit="m",
)

APF = check_unique(
    "apf",
    (
        _SAFETY_MARGIN,
        Key(
            "k_att",
            "attraction gain, U_att = ½ k_att‖x‖²",
            "positive",
            default=f"{DEFAULT_GAIN} (the thesis's κ)",
            rule="> 0",
            meaning="the gain of the attraction to the target",
            unit="1/s",
        ),
        Key(
            "k_rep",
            "repulsion gain, U_rep = ½ k_rep(1/ρ − 1/ρ0)², ρ = d − ra",
            "positive",
            default="k_att·max(‖x(0)‖, 1)·ρ0³/4",
            rule="> 0",
            meaning="the gain of the repulsion from the obstacles",
        ),
        Key(
            "rho0",
            "influence distance ρ0 beyond ra",
            "positive",
            default="max(2ra, 0.5)",
            rule="> 0; with a LiDAR, Rs > ra + ρ0",
            meaning="the distance beyond ra within which an obstacle repels",
            unit="m",
        ),
    ),
)
"""The scenario keys of ``type: apf`` (besides ``type``), declared once."""

NAVIGATION_FUNCTION = check_unique(
    "navigation_function",
    (
        _SAFETY_MARGIN,
        Key(
            "kappa",
            "κ of Koditschek–Rimon (1.1)",
            "positive",
            default=f"{DEFAULT_NF_KAPPA:g}",
            rule="> 0; too small a κ leaves spurious minima (`fig1-3-nf-small-kappa`)",
            meaning="the exponent that makes φ a navigation function for a large enough κ",
        ),
        Key(
            "gain",
            "k of u = −k∇φ",
            "positive",
            default="speed 0.2‖x(0)‖ at the start",
            rule="> 0",
            meaning="the gain of the gradient descent",
            unit="1/s",
        ),
        Key(
            "workspace_disk",
            "the outer boundary B(c0, r0) of the sphere world",
            "disk",
            default="none (β0 = 1, the plane)",
            rule="`{center: [x, y], radius: R}`, R > ra, in the file's frame",
            meaning="the disk the sphere world lies in",
        ),
    ),
)
"""The scenario keys of ``type: navigation_function``, declared once."""

SEPARATING_HYPERPLANE = check_unique(
    "separating_hyperplane",
    (
        _SAFETY_MARGIN,
        Key(
            "gain",
            "k of u = −k(x − Π(0, LF(x)))",
            "positive",
            default=f"{DEFAULT_GAIN}",
            rule="> 0",
            meaning="the gain towards the projection of the target on the local free space",
            unit="1/s",
        ),
        Key(
            "sensing_range",
            "Rs of the local free space LF(x)",
            "positive",
            default="none (every obstacle); a LiDAR's range bounds it",
            rule="> ra",
            meaning="the range within which obstacles bound the local free space",
            unit="m",
        ),
    ),
)
"""The scenario keys of ``type: separating_hyperplane``, declared once."""

APF_KEYS = key_names(APF)
"""The names of the keys of ``type: apf``."""
NF_KEYS = key_names(NAVIGATION_FUNCTION)
"""The names of the keys of ``type: navigation_function``."""
SH_KEYS = key_names(SEPARATING_HYPERPLANE)
"""The names of the keys of ``type: separating_hyperplane``."""


# -- the parameters ----------------------------------------------------------------------


@dataclass(frozen=True)
class APFParams:
    """Khatib's potential field: U_att = ½ k_att‖x‖², U_rep = ½ k_rep(1/ρ − 1/ρ0)² for
    ρ = d(x, O_i) − ra < ρ0 (SPEC §4)."""

    r: float
    rs: float
    k_att: float
    k_rep: float
    rho0: float

    @property
    def ra(self) -> float:
        """ra = r + rs."""
        return self.r + self.rs


@dataclass(frozen=True)
class NavigationFunctionParams:
    """The Koditschek–Rimon navigation function (1.1) of a sphere world, u = −k∇φ."""

    r: float
    rs: float
    kappa: float
    gain: float
    max_speed: float
    """v̄: ‖u‖ is capped there (the direction of −∇φ is kept)."""
    workspace_disk: tuple[tuple[float, float], float] | None
    """(c0, r0) of the outer boundary B(c0, r0) (target frame); None: unbounded (β0 = 1)."""
    world: World = field(repr=False, compare=False)
    """The sphere world (disks only) φ is built from."""

    @property
    def ra(self) -> float:
        """ra = r + rs."""
        return self.r + self.rs


@dataclass(frozen=True)
class SeparatingHyperplaneParams:
    """Arslan–Koditschek's local-free-space planner, u = −k(x − Π(0, LF(x)))."""

    r: float
    rs: float
    gain: float
    sensing_range: float
    """Rs of LF(x) (inf: no ball; a LiDAR's range bounds it further)."""

    @property
    def ra(self) -> float:
        """ra = r + rs: the body the hyperplanes separate from the obstacles."""
        return self.r + self.rs


# -- shared rules --------------------------------------------------------------------------


def _check_keys(overrides: Mapping[str, Any], known: frozenset[str], name: str) -> None:
    unknown = set(overrides) - known
    if unknown:
        key = sorted(unknown)[0]
        raise ParameterError(key, f"unknown key for {name}; known: {', '.join(sorted(known))}")


def _common(
    world: World, radius: float, safety_margin: float | None, name: str
) -> tuple[float, float]:
    """(r, rs), checked: a 2D world, r ≥ 0, rs > 0, the target farther than ra from O_W."""
    if world.dimension != 2:
        raise ParameterError("type", f"{name} is 2D only in this version")
    if not (math.isfinite(radius) and radius >= 0.0):
        raise ParameterError("robot.radius", f"must be ≥ 0, got {radius!r}")
    rs = (
        DEFAULT_SAFETY_MARGIN
        if safety_margin is None
        else finite_positive("safety_margin", safety_margin)
    )
    ra = radius + rs
    d0 = world.target_clearance
    if not d0 > ra:
        raise ParameterError(
            "target",
            f"the target must be farther than ra = r + rs = {ra:.6g} from every obstacle, "
            f"d(0, O_W) = {d0:.6g}",
        )
    return float(radius), rs


def _check_start(world: World, ra: float, x0: Sequence[float]) -> None:
    """x(0) ∈ W_ra: at least ra from every obstacle and from O_0."""
    k, d, *_ = world.scene.observe(float(x0[0]), float(x0[1]))
    if k >= 0 and d < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {d:.6g} from {obstacle_label(k)}, closer than ra = r + rs = "
            f"{ra:.6g}: it must lie in the free workspace W_ra",
        )
    dw = world.scene.workspace_distance(float(x0[0]), float(x0[1]))
    if dw < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {dw:.6g} from the workspace boundary, closer than ra = {ra:.6g}",
        )


def _gain(overrides: Mapping[str, Any], key: str = "gain") -> float:
    return finite_positive(key, overrides[key]) if key in overrides else DEFAULT_GAIN


def _step_config(params: Any, t_max: float, dt: float) -> SolverConfig:
    """Solver settings: one mode, steps of at most dt and of displacement ≤ rs/4."""
    return solver_config(t_max, dt, max_displacement=0.25 * params.rs)


def _bounded_speed_check(
    name: str, params: Any, control_rate: float, max_speed: float | None
) -> None:
    """A held u moves the robot ≤ max_speed·T per period: it must be below rs."""
    limit = params.rs * control_rate
    if max_speed is None:
        raise ParameterError(
            "robot.max_speed",
            f"{name} has no speed bound of its own (its gradient grows without limit "
            "near an obstacle), so with simulation.control_rate set the robot needs "
            f"robot.max_speed below rs·control_rate = {limit:.3g} m/s, so that one "
            f"control period moves it less than rs = {params.rs:.3g} m (SPEC §5)",
        )
    step = max_speed / control_rate
    if not step < params.rs:
        raise ParameterError(
            "simulation.control_rate",
            f"the robot can move up to {step:.3g} m per control period (max_speed "
            f"{max_speed:.3g} m/s at {control_rate:g} Hz), not below rs = {params.rs:.3g} "
            f"m: raise control_rate above {max_speed / params.rs:.3g} Hz or set "
            f"robot.max_speed below {limit:.3g} m/s",
        )


def _report(name: str, world: World, p: Any, values: dict[str, Any]) -> dict[str, Any]:
    return {
        "controller": name,
        "obstacles": len(world.obstacles),
        "bounded_workspace": world.workspace is not None,
        "r": p.r,
        "target_clearance": world.target_clearance,
        "values": {"safety_margin": p.rs, "ra": p.ra, **values},
    }


def scan_obstacles(params: Any, smoothing_beams: int = 1) -> ScanObstacles:
    """The LiDAR perception of the potential field and the separating hyperplanes: one
    entry per scan segment, segments cut at gaps wider than the robot's diameter 2ra."""
    return ScanObstacles(2.0 * params.ra, smoothing_beams=smoothing_beams)


def map_obstacles(world: World, params: Any) -> MapObstacles:
    """The map perception of the potential field and the separating hyperplanes."""
    return MapObstacles(world)


# -- artificial potential field ----------------------------------------------------------


def apf_params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> APFParams:
    """The potential field's parameters for one start (target frame), checked.

    Defaults: rs = 0.1; k_att = 0.2; ρ0 = max(2ra, 0.5) (the influence distance beyond
    ra, like the chapter-3 default γ's floor); k_rep = k_att·max(‖x(0)‖, 1)·ρ0³/4, which
    makes the repulsion of an obstacle as far from the target as the start balance the
    attraction at ρ = ρ0/2, halfway through the influence zone.
    """
    _check_keys(overrides, APF_KEYS, "apf")
    r, rs = _common(world, radius, safety_margin, "apf")
    ra = r + rs
    k_att = _gain(overrides, "k_att")
    rho0 = finite_positive("rho0", overrides["rho0"]) if "rho0" in overrides else max(2.0 * ra, 0.5)
    if "k_rep" in overrides:
        k_rep = finite_positive("k_rep", overrides["k_rep"])
    else:
        k_rep = k_att * max(math.hypot(float(start[0]), float(start[1])), 1.0) * rho0**3 / 4.0
    _check_start(world, ra, start)
    return APFParams(r=r, rs=rs, k_att=k_att, k_rep=k_rep, rho0=rho0)


def apf_controller(params: APFParams) -> ArtificialPotentialField:
    """−∇(U_att + U_rep) with the parameters."""
    return ArtificialPotentialField(params.k_att, params.k_rep, params.rho0, params.ra)


def apf_check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints for ``type: apf``."""
    per = [apf_params_for_start(world, radius, safety_margin, overrides, s) for s in starts]
    p = per[0]
    out = _report("apf", world, p, {"k_att": p.k_att, "rho0": p.rho0})
    out["k_rep"] = [q.k_rep for q in per]
    return out


def apf_sampled_data_check(
    params: APFParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """max_speed·T < rs (the repulsion has no bound of its own)."""
    _bounded_speed_check("apf", params, control_rate, max_speed)


def apf_sensing_check(params: APFParams, sensing_range: float) -> None:
    """A LiDAR must see the whole influence zone: Rs > ra + ρ0."""
    if not sensing_range > params.ra + params.rho0:
        raise ParameterError(
            "sensing.range",
            f"the sensing radius Rs = {sensing_range:g} must exceed ra + ρ0 = "
            f"{params.ra + params.rho0:.6g}, so that every obstacle whose repulsion acts "
            "is seen",
        )


# -- navigation function -----------------------------------------------------------------


class _NoObservation:
    """The navigation function is built from the map once: it observes nothing."""

    def observe(self, x: NDArray[np.float64]) -> None:
        return None


def _workspace_disk(value: Any) -> tuple[tuple[float, float], float]:
    try:
        center = value["center"]
        c = (float(center[0]), float(center[1]))
        if len(center) != 2:
            raise ValueError
        radius = value["radius"]
    except (TypeError, KeyError, IndexError, ValueError):
        raise ParameterError(
            "workspace_disk", f"must be {{center: [x, y], radius: R}}, got {value!r}"
        ) from None
    if not (math.isfinite(c[0]) and math.isfinite(c[1])):
        raise ParameterError("workspace_disk.center", f"must be finite, got {center!r}")
    return c, finite_positive("workspace_disk.radius", radius)


def nf_params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> NavigationFunctionParams:
    """The navigation function's parameters for one start (target frame), checked.

    The world must be a sphere world: disks only, no polygonal workspace; the outer
    boundary is ``workspace_disk`` B(c0, r0) (2D scenario files have no disk workspace),
    with β0 = (r0 − ra)² − ‖x − c0‖², so the body stays inside B(c0, r0); without it β0 = 1
    (an unbounded plane).  The dilated disks D_ra(O_i) must be pairwise disjoint and
    inside B(c0, r0 − ra), the start inside B(c0, r0 − ra).

    Defaults: rs = 0.1; κ = :data:`DEFAULT_NF_KAPPA`; k such that the speed at the start
    is 0.2‖x(0)‖ (the hybrid law's κ‖x‖ with κ = 0.2): φ is very flat away from the
    target for large κ, so a fixed gain would crawl there; k = 1 if ∇φ(x(0)) = 0.

    ‖u‖ is capped at v̄ = 0.2·max(‖x(0)‖, 1): the same direction field, so the same paths
    and equilibria, at a bounded speed.  Without it a large κ makes −k∇φ stiff near the
    obstacles (measured at the saddle behind a disk with κ = 20: an eigenvalue of 2·10⁴
    s⁻¹), and an explicit integrator would need steps of 10⁻⁴ s.
    """
    _check_keys(overrides, NF_KEYS, "navigation_function")
    r, rs = _common(world, radius, safety_margin, "navigation_function")
    ra = r + rs
    kappa = (
        finite_positive("kappa", overrides["kappa"]) if "kappa" in overrides else DEFAULT_NF_KAPPA
    )
    disk: tuple[tuple[float, float], float] | None = None
    if overrides.get("workspace_disk") is not None:
        disk = _workspace_disk(overrides["workspace_disk"])
        if not disk[1] > ra:
            raise ParameterError(
                "workspace_disk.radius", f"r0 = {disk[1]:.6g} must exceed ra = {ra:.6g}"
            )
    nf = NavigationFunction(kappa, 1.0, world, ra, _inner(disk, ra))
    _check_start(world, ra, start)
    x0 = np.asarray(start, dtype=float)
    if disk is not None:
        (c0x, c0y), r0 = disk
        if not math.hypot(x0[0] - c0x, x0[1] - c0y) < r0 - ra:
            raise ParameterError(
                "robot.start",
                f"the start must lie inside the workspace disk shrunk by ra, B(c0, r0 − ra) "
                f"with r0 − ra = {r0 - ra:.6g}",
            )
    if "gain" in overrides:
        gain = finite_positive("gain", overrides["gain"])
    else:
        g = math.hypot(*nf.gradient(x0))
        gain = DEFAULT_GAIN * float(np.hypot(*x0)) / g if g > 0.0 and math.isfinite(g) else 1.0
        if not (gain > 0.0 and math.isfinite(gain)):
            gain = 1.0
    max_speed = DEFAULT_GAIN * max(float(np.hypot(*x0)), 1.0)
    return NavigationFunctionParams(
        r=r,
        rs=rs,
        kappa=kappa,
        gain=gain,
        max_speed=max_speed,
        workspace_disk=disk,
        world=world,
    )


def _inner(
    disk: tuple[tuple[float, float], float] | None, ra: float
) -> tuple[tuple[float, float], float] | None:
    """B(c0, r0 − ra): the disk the centre must stay in."""
    return None if disk is None else (disk[0], disk[1] - ra)


def nf_controller(params: NavigationFunctionParams) -> NavigationFunction:
    """−k∇φ with the parameters."""
    return NavigationFunction(
        params.kappa,
        params.gain,
        params.world,
        params.ra,
        _inner(params.workspace_disk, params.ra),
        max_speed=params.max_speed,
    )


def nf_check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints for ``type: navigation_function``."""
    per = [nf_params_for_start(world, radius, safety_margin, overrides, s) for s in starts]
    p = per[0]
    disk = None if p.workspace_disk is None else [list(p.workspace_disk[0]), p.workspace_disk[1]]
    out = _report("navigation_function", world, p, {"kappa": p.kappa, "workspace_disk": disk})
    out["gain"] = [q.gain for q in per]
    return out


def nf_sampled_data_check(
    params: NavigationFunctionParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """max_speed·T < rs (−k∇φ has no useful bound of its own)."""
    _bounded_speed_check("navigation_function", params, control_rate, max_speed)


def nf_sensing_check(params: NavigationFunctionParams, sensing_range: float) -> None:
    """The navigation function is map-based: a LiDAR is refused."""
    raise ParameterError(
        "sensing.type",
        "navigation_function is map-based: φ is built from every obstacle's centre and "
        "radius, which one scan does not give (use sensing.type: map)",
    )


def no_observation(world: World, params: Any) -> _NoObservation:
    """The navigation function's perception: none (φ holds the map)."""
    return _NoObservation()


# -- separating hyperplanes ----------------------------------------------------------------


def sh_params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> SeparatingHyperplaneParams:
    """The separating-hyperplane planner's parameters for one start, checked.

    Defaults: rs = 0.1; k = 0.2; Rs = inf with the map (every obstacle bounds LF(x), which
    then has no ball); with a LiDAR the scan's range bounds it (``sensing_range`` may only
    make it smaller).  Rs must exceed ra (the ball B(x, (Rs − ra)/2)).
    """
    _check_keys(overrides, SH_KEYS, "separating_hyperplane")
    r, rs = _common(world, radius, safety_margin, "separating_hyperplane")
    ra = r + rs
    gain = _gain(overrides)
    sensing_range = math.inf
    if "sensing_range" in overrides:
        sensing_range = finite_positive("sensing_range", overrides["sensing_range"])
        if not sensing_range > ra:
            raise ParameterError(
                "sensing_range", f"Rs = {sensing_range:.6g} must exceed ra = {ra:.6g}"
            )
    _check_start(world, ra, start)
    return SeparatingHyperplaneParams(r=r, rs=rs, gain=gain, sensing_range=sensing_range)


def sh_controller(params: SeparatingHyperplaneParams) -> SingleModeController:
    """−k(x − Π(0, LF(x))) for a body of radius ra."""
    return SeparatingHyperplane(params.gain, params.sensing_range, params.ra)


def sh_check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints for ``type: separating_hyperplane``."""
    p = sh_params_for_start(world, radius, safety_margin, overrides, starts[0])
    rs_ = p.sensing_range if math.isfinite(p.sensing_range) else "inf (every obstacle)"
    return _report("separating_hyperplane", world, p, {"gain": p.gain, "sensing_range": rs_})


def sh_sampled_data_check(
    params: SeparatingHyperplaneParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """kT ≤ 1: the held u keeps the robot on [x, Π(0, LF(x))] ⊂ LF(x)."""
    if not params.gain / control_rate <= 1.0:
        raise ParameterError(
            "simulation.control_rate",
            f"k·T = {params.gain / control_rate:.3g} must be ≤ 1 so that the held u keeps "
            f"the robot inside LF(x): raise control_rate to {params.gain:.3g} Hz or more, "
            "or lower controller.gain",
        )


def sh_sensing_check(params: SeparatingHyperplaneParams, sensing_range: float) -> None:
    """Rs > ra, and ``sensing_range`` not beyond what the LiDAR sees."""
    if not sensing_range > params.ra:
        raise ParameterError(
            "sensing.range",
            f"the sensing radius Rs = {sensing_range:g} must exceed ra = {params.ra:.6g} "
            "(LF(x) holds the ball B(x, (Rs − ra)/2))",
        )
    if math.isfinite(params.sensing_range) and params.sensing_range > sensing_range:
        raise ParameterError(
            "sensing_range",
            f"{params.sensing_range:g} exceeds the LiDAR's range sensing.range = "
            f"{sensing_range:g}: the planner cannot use what the sensor does not see",
        )


def nf_solver_config(params: NavigationFunctionParams, t_max: float, dt: float) -> SolverConfig:
    """Steps of displacement ≤ min(rs/4, δ/2), δ the default stall distance: near a
    stiff equilibrium (large κ) the integrator chatters by about one step, and that must
    stay within δ for the run to end ``stalled`` rather than ``timeout``."""
    cap = min(0.25 * params.rs, 0.5 * DEFAULT_STALL_DISTANCE)
    return solver_config(t_max, dt, max_displacement=cap)


# the potential field and the hyperplanes share the plain settings
apf_solver_config = _step_config
sh_solver_config = _step_config


APF_FAMILY = ControllerFamily(
    name="apf",
    dimension=2,
    params_for_start=apf_params_for_start,
    check_report=apf_check_report,
    make_controller=apf_controller,
    solver_config=apf_solver_config,
    sampled_data_check=apf_sampled_data_check,
    scan_perception=scan_obstacles,
    sensing_check=apf_sensing_check,
    map_perception=map_obstacles,
    keys=APF,
    summary="baseline: Khatib's artificial potential field (SPEC §4)",
    figures="hybridnav.viz.comparison:write_baseline_figures",
)
"""``controller.type: apf`` (entry point ``hybridnav.controllers``)."""

NAVIGATION_FUNCTION_FAMILY = ControllerFamily(
    name="navigation_function",
    dimension=2,
    params_for_start=nf_params_for_start,
    check_report=nf_check_report,
    make_controller=nf_controller,
    solver_config=nf_solver_config,
    sampled_data_check=nf_sampled_data_check,
    sensing_check=nf_sensing_check,
    map_perception=no_observation,
    keys=NAVIGATION_FUNCTION,
    summary="baseline: the Koditschek–Rimon navigation function (1.1) (SPEC §4)",
    figures="hybridnav.viz.comparison:write_baseline_figures",
)
"""``controller.type: navigation_function`` (entry point ``hybridnav.controllers``)."""

SEPARATING_HYPERPLANE_FAMILY = ControllerFamily(
    name="separating_hyperplane",
    dimension=2,
    params_for_start=sh_params_for_start,
    check_report=sh_check_report,
    make_controller=sh_controller,
    solver_config=sh_solver_config,
    sampled_data_check=sh_sampled_data_check,
    scan_perception=scan_obstacles,
    sensing_check=sh_sensing_check,
    map_perception=map_obstacles,
    keys=SEPARATING_HYPERPLANE,
    summary="baseline: Arslan–Koditschek separating hyperplanes (SPEC §4)",
    figures="hybridnav.viz.comparison:write_baseline_figures",
)
"""``controller.type: separating_hyperplane`` (entry point ``hybridnav.controllers``)."""
