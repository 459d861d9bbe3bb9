"""Bounds on a scenario file's magnitudes and work (stage 4 of :mod:`hybridnav.scenario`),
and the LiDAR's load-time rules that are no controller's own.

Every number is finite and of a size this version can compute with, and what a file
asks for (integration steps, beams, rays, boundary samples) is bounded before anything
is built (:func:`check_magnitudes`, :func:`check_work`): every number at most 10⁶,
every length at least 10⁻⁶ of the world's extent, the integration steps, gains against
dt, LiDAR beams and rays, the chapter-4 boundary samples.  Each bound is refused with
the key and the numbers.  The beam-spacing and dropped-beam rules against ra = r + rs
(:func:`beam_gap_check`, :func:`dropout_gap_check`) are applied once the controller's
parameters are known (:func:`hybridnav.scenario.check_scenario`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any

from pydantic import BaseModel

from hybridnav.control.keys import Unit, keys_with_unit
from hybridnav.scenario.messages import Checker, describe, dotted
from hybridnav.scenario.model import (
    OneOf,
    ScenarioFile,
    SensingModel,
    SimulationModel,
    controller_keys,
)
from hybridnav.scenario.spec import SensingSpec

__all__ = [
    "GAP_PROBABILITY_PER_SCAN",
    "MAX_BEAMS",
    "MAX_BOUNDARY_SAMPLES",
    "MAX_JUMPS",
    "MAX_MAGNITUDE",
    "MAX_OBSTACLES",
    "MAX_RAYS",
    "MAX_SEED",
    "MAX_STARTS",
    "MAX_STEPS",
    "MAX_UNICYCLE_GAIN",
    "MAX_VERTICES",
    "MEASURED_DROPOUT",
    "MIN_RELATIVE_LENGTH",
    "MIN_TURN_RATE",
    "beam_gap_check",
    "beam_gap_key",
    "check_magnitudes",
    "check_work",
    "dropout_gap_check",
    "widest_likely_gap",
]

MAX_MAGNITUDE = 1e6
"""Every coordinate, length, time, speed, gain and angle of a file is at most this in
magnitude (metres, seconds, degrees, 1/s): 1000 km, 11 days."""

MIN_RELATIVE_LENGTH = 1e-6
"""Every positive length (a radius, a semi-axis, a box side, a polygon edge, rs, γ, α,
Rs, ...) is at least this fraction of the world's extent L (the side of the box round
every point of the file, at least 1 m): double precision resolves it in every
computation on that world."""

MAX_STEPS = 10_000_000
"""``simulation.t_max / simulation.dt``: the integration steps of one run."""

MAX_BEAMS = 100_000
"""Beams in one LiDAR scan (2D: 360°/resolution; 3D: azimuths × elevations)."""

MAX_RAYS = 100_000_000
"""Rays one LiDAR run casts: beams per scan × scans (t_max·control_rate, or t_max/dt in
the continuous model, where every integration step scans) — about a minute of ray
casting."""

MAX_BOUNDARY_SAMPLES = 10_000
"""``hybrid_nonconvex_2d``: points at which the admissibility of α samples the
boundaries (every α/8 along the obstacles and the workspace, Assumption 4.2)."""

MAX_OBSTACLES = 1_000
"""Obstacles in one file (the rules between obstacles look at every pair)."""

MAX_VERTICES = 10_000
"""Vertices of one polygon or polytope."""

MAX_STARTS = 1_000
"""Starts in one file (one run each)."""

MIN_TURN_RATE = 0.5
"""``model: unicycle``: κω·ωmax in rad/s (the landing analysis simulates the turn for
4π/(κω·ωmax) + 1 seconds)."""

MAX_UNICYCLE_GAIN = 1_000.0
"""``model: unicycle``: κν and κω (dimensionless) and the exponent n."""

MAX_JUMPS = 1_000_000_000
"""``controller.max_jumps``."""

MAX_SEED = 2**63 - 1
"""``sensing.seed``."""


def _keys_of_unit(ctype: str, unit: Unit) -> frozenset[str]:
    """The controller keys of ``ctype`` in ``unit``: lengths (metres) are held to the
    world's scale, gains of a velocity law u = −κx (1/s) to κ·dt ≤ 1."""
    return keys_with_unit(controller_keys(ctype), unit)


def _shape_box(kind: str, spec: Any) -> list[list[float]]:
    """Points whose bounding box holds the shape."""
    if kind == "polygon":
        return [list(p) for p in spec]
    if kind == "polytope":
        return [list(p) for p in spec.vertices]
    if kind == "box":
        return [list(spec.min), list(spec.max)]
    size = spec.radius if hasattr(spec, "radius") else max(spec.semi_axes, default=0.0)
    return [[c - size for c in spec.center], [c + size for c in spec.center]]


def _extent(doc: ScenarioFile) -> tuple[float, str]:
    """L: the largest side of the box round every point of the file (target, starts,
    obstacles, workspace), at least 1 m, and which keys span it.  Called once every
    number is known finite and at most :data:`MAX_MAGNITUDE`."""
    points: list[tuple[tuple[str | int, ...], list[float]]] = []
    if doc.target is not None:
        points.append((("target",), list(doc.target)))
    if doc.robot.start is not None:
        points.append((("robot", "start"), list(doc.robot.start)))
    points.extend((("robot", "starts", i), list(s)) for i, s in enumerate(doc.robot.starts or []))
    shapes: list[tuple[tuple[str | int, ...], tuple[str, Any]]] = [
        (("obstacles", i), item.choice()) for i, item in enumerate(doc.obstacles or [])
    ]
    if doc.workspace is not None:
        shapes.append((("workspace",), doc.workspace.choice()))
    for loc, (kind, spec) in shapes:
        points.extend(((*loc, kind), p) for p in _shape_box(kind, spec))
    extent, span = 1.0, ""
    dim = max((len(p) for _, p in points), default=0)
    for c in range(dim):
        values = [(p[c], loc) for loc, p in points if len(p) > c]
        if values:
            lo, hi = min(values), max(values)
            if hi[0] - lo[0] > extent:
                extent, span = hi[0] - lo[0], f"from {dotted(lo[1])} to {dotted(hi[1])}"
    return extent, span


def _numbers(value: Any, loc: tuple[str | int, ...]) -> Iterator[tuple[tuple[str | int, ...], Any]]:
    """Every number in a validated model (or list), with its key, depth first."""
    if isinstance(value, BaseModel):
        for name in type(value).model_fields:
            yield from _numbers(getattr(value, name), (*loc, name))
        for name, v in (value.model_extra or {}).items():
            yield from _numbers(v, (*loc, name))
    elif isinstance(value, Mapping):
        for name, v in value.items():
            yield from _numbers(v, (*loc, str(name)))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            yield from _numbers(v, (*loc, i))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield loc, value


def check_magnitudes(doc: ScenarioFile, params: Mapping[str, Any], chk: Checker) -> float:
    """Every number of the file finite and at most :data:`MAX_MAGNITUDE`; the counts and
    integers bounded; every positive length at least ``MIN_RELATIVE_LENGTH·L``.
    Returns L (:func:`_extent`)."""
    obstacles = doc.obstacles or []
    if len(obstacles) > MAX_OBSTACLES:
        raise chk.error(
            ("obstacles",), f"has {len(obstacles)} obstacles; at most {MAX_OBSTACLES:,} per file"
        )
    starts = doc.robot.starts or []
    if len(starts) > MAX_STARTS:
        raise chk.error(
            ("robot", "starts"), f"has {len(starts)} starts; at most {MAX_STARTS:,} per file"
        )
    shapes: list[tuple[tuple[str | int, ...], OneOf]] = [
        (("obstacles", i), item) for i, item in enumerate(obstacles)
    ]
    if doc.workspace is not None:
        shapes.append((("workspace",), doc.workspace))
    for loc, item in shapes:
        kind, spec = item.choice()
        points = spec if kind == "polygon" else getattr(spec, "vertices", [])
        if len(points) > MAX_VERTICES:
            where = (*loc, kind) if kind == "polygon" else (*loc, kind, "vertices")
            raise chk.error(
                where, f"has {len(points):,} vertices; at most {MAX_VERTICES:,} per shape"
            )
    integers: dict[tuple[str | int, ...], int] = {
        ("controller", "max_jumps"): MAX_JUMPS,
        ("sensing", "seed"): MAX_SEED,
        ("robot", "n"): int(MAX_UNICYCLE_GAIN),
        ("sensing", "smoothing_beams"): MAX_BEAMS,
    }
    for loc, v in _numbers(doc, ()):
        if loc in integers:
            if v > integers[loc]:
                raise chk.error(loc, f"must be at most {integers[loc]:,}, got {describe(v)}")
            continue
        if isinstance(v, int) and abs(v) > 2**53:
            raise chk.error(loc, f"must be at most 10⁶ in magnitude, got {v:.3e}")
        if not math.isfinite(v):  # the schema refuses them; a controller key may be Any
            raise chk.error(loc, f"must be a finite number, got {v!r}")
        if abs(v) > MAX_MAGNITUDE:
            raise chk.error(
                loc,
                f"must be at most 10⁶ in magnitude (metres, seconds, degrees, 1/s), got {v!r}",
            )
    extent, span = _extent(doc)
    floor = MIN_RELATIVE_LENGTH * extent
    world = f"L = {extent:.6g} m, the side of the box round every point of the file" + (
        f", {span}" if span else ""
    )
    lengths: list[tuple[tuple[str | int, ...], float]] = []
    for loc, item in shapes:
        kind, spec = item.choice()
        at = (*loc, kind)
        if kind in ("disk", "sphere"):
            lengths.append(((*at, "radius"), spec.radius))
        elif kind in ("ellipse", "ellipsoid"):
            lengths.extend(((*at, "semi_axes", j), a) for j, a in enumerate(spec.semi_axes))
        elif kind == "box":
            sides = [hi - lo for lo, hi in zip(spec.min, spec.max, strict=False)]
            lengths.extend(((*at, "max"), d) for d in sides if d > 0.0)
        elif kind == "polygon":
            n = len(spec)
            for j in range(n):
                d = math.dist(spec[j], spec[(j + 1) % n])
                if 0.0 < d < floor:
                    raise chk.error(
                        (*at, (j + 1) % n),
                        f"lies {d:.3g} m from vertex {j}: vertices closer than "
                        f"10⁻⁶·L = {floor:.3g} m ({world}) cannot be told apart; "
                        "merge them",
                    )
    if doc.robot.radius > 0.0:
        lengths.append((("robot", "radius"), doc.robot.radius))
    if doc.controller.safety_margin is not None:
        lengths.append((("controller", "safety_margin"), doc.controller.safety_margin))
    length_keys = _keys_of_unit(doc.controller.type, "m")
    for key, v in params.items():
        if key in length_keys and isinstance(v, float):
            lengths.append((("controller", key), v))
        if key == "workspace_disk":
            lengths.append((("controller", key, "radius"), float(v["radius"])))
    if doc.sensing is not None:
        for key in ("range", "noise_std"):
            v = getattr(doc.sensing, key)
            if v:
                lengths.append((("sensing", key), v))
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    lengths.append((("simulation", "goal_tolerance"), sim.goal_tolerance))
    lengths.append((("simulation", "stall_distance"), sim.stall_distance))
    for loc, d in lengths:
        if d < floor:
            raise chk.error(
                loc,
                f"{d:.3g} m is below 10⁻⁶·L = {floor:.3g} m: every length must be at least "
                f"10⁻⁶ of the world's extent ({world})",
            )
    s = params.get("s")
    if s is not None and math.hypot(*s) < MIN_RELATIVE_LENGTH:
        raise chk.error(
            ("controller", "s"),
            f"must be a direction of norm at least {MIN_RELATIVE_LENGTH:g}, got "
            f"norm {math.hypot(*s):.3g}",
        )
    return extent


def check_work(
    doc: ScenarioFile, params: Mapping[str, Any], extent: float, dim: int, chk: Checker
) -> None:
    """The work a file asks for, bounded: steps, gains against dt, speeds, beams, the
    unicycle's turn, the boundary samples of the chapter-4 admissibility check."""
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    steps = sim.t_max / sim.dt
    if steps > MAX_STEPS:
        raise chk.error(
            ("simulation", "dt"),
            f"t_max/dt = {sim.t_max:g}/{sim.dt:g} = {steps:.3g} integration steps, more than "
            f"{MAX_STEPS:,} per run: raise dt to at least {sim.t_max / MAX_STEPS:.3g} or "
            "lower t_max",
        )
    for key in sorted(_keys_of_unit(doc.controller.type, "1/s") & set(params)):
        v = params[key]
        if isinstance(v, float) and v * sim.dt > 1.0:
            raise chk.error(
                ("controller", key),
                f"{key} = {v:g} /s with dt = {sim.dt:g} s: a gain's time constant 1/{key} "
                f"must be at least one integration step (κ·dt ≤ 1): at most {1.0 / sim.dt:g}, "
                "or lower simulation.dt",
            )
    if doc.controller.type == "navigation_function" and "kappa" in params:
        kappa = float(params["kappa"])
        # φ = ‖x‖²/(‖x‖^{2κ} + β)^{1/κ} (1.1): ‖x‖^{2κ} and β^κ must stay finite
        reach = 2.0 * max(extent, 1.0)
        digits = 2.0 * kappa * math.log10(reach)
        if digits > 200.0:
            raise chk.error(
                ("controller", "kappa"),
                f"κ = {kappa:g} makes ‖x‖^(2κ) of (1.1) reach 10^{digits:.0f} in this world "
                f"(distances up to {reach:.4g} m); κ must keep it below 10^200: at most "
                f"{100.0 / math.log10(reach):.4g}",
            )
    robot = doc.robot
    speed = robot.max_speed
    if speed is not None:
        gain = robot.kappa_nu if robot.kappa_nu is not None else 1.0
        if speed * gain * sim.dt > extent:
            raise chk.error(
                ("robot", "max_speed"),
                f"{speed * gain:g} m/s crosses more than the world's extent L = {extent:.6g} m "
                f"in one integration step dt = {sim.dt:g} s: at most {extent / sim.dt:.4g} m/s",
            )
    if robot.model == "unicycle":
        for key in ("kappa_nu", "kappa_omega"):
            v = getattr(robot, key)
            if v is not None and v > MAX_UNICYCLE_GAIN:
                raise chk.error(("robot", key), f"must be at most {MAX_UNICYCLE_GAIN:g}, got {v:g}")
        omega = robot.max_turn_rate if robot.max_turn_rate is not None else _DEFAULT_TURN_RATE
        k_omega = robot.kappa_omega if robot.kappa_omega is not None else 1.0
        if k_omega * omega < MIN_TURN_RATE:
            key = "max_turn_rate" if robot.max_turn_rate is not None else "kappa_omega"
            raise chk.error(
                ("robot", key),
                f"κω·ωmax = {k_omega:g} × {omega:g} = {k_omega * omega:.3g} rad/s: the robot "
                f"must turn at least {MIN_TURN_RATE:g} rad/s (a half turn in "
                f"{math.pi / MIN_TURN_RATE:.0f} s) for the landing analysis of the band",
            )
    _beams(doc, dim, chk)
    if doc.controller.type == "hybrid_nonconvex_2d" and "alpha" in params:
        _boundary_samples(doc, float(params["alpha"]), chk)


_DEFAULT_TURN_RATE = 2.84
"""ωmax of a unicycle without ``max_turn_rate`` (the Turtlebot3 Burger's, UnicycleParams)."""


def _beam_counts(sensing: SensingModel | SensingSpec, dim: int) -> tuple[float, float, float]:
    """(beams per scan, azimuth spacing, elevation spacing in degrees) of a LiDAR."""
    az = sensing.resolution_deg or (_DEFAULT_RES_2D if dim == 2 else _DEFAULT_RES_3D)
    n = 360.0 / az
    if dim == 2:
        return n, az, 0.0
    el = sensing.elevation_resolution_deg or _DEFAULT_RES_3D
    return n * (180.0 / el + 1.0), az, el


_DEFAULT_RES_2D = 1.0
_DEFAULT_RES_3D = 2.0


def _beams(doc: ScenarioFile, dim: int, chk: Checker) -> None:
    """At most :data:`MAX_BEAMS` beams per scan, at least 2 per axis."""
    s = doc.sensing
    if s is None or s.type != "lidar":
        return
    n, az, el = _beam_counts(s, dim)
    if az > 180.0:
        raise chk.error(
            ("sensing", "resolution_deg"),
            f"{az:g}° gives fewer than 2 beams per turn; it must be at most 180° "
            "(and fine enough for the robot: see sensing.range)",
        )
    if el > 90.0:
        raise chk.error(
            ("sensing", "elevation_resolution_deg"),
            f"{el:g}° gives fewer than 3 elevations from −90° to 90°; at most 90°",
        )
    if n > MAX_BEAMS:
        if dim == 3 and s.elevation_resolution_deg is not None and el < az:
            key = "elevation_resolution_deg"
        else:
            key = "resolution_deg"
        raise chk.error(
            ("sensing", key),
            f"{n:.4g} beams per scan, more than {MAX_BEAMS:,}: coarsen the resolution "
            f"(2D: at least {360.0 / MAX_BEAMS:g}°)",
        )
    sim = doc.simulation if doc.simulation is not None else SimulationModel()
    rate = sim.control_rate
    scans = sim.t_max * rate if rate is not None else sim.t_max / sim.dt
    if n * scans > MAX_RAYS:
        how = (
            f"t_max × control_rate = {sim.t_max:g} s × {rate:g} Hz"
            if rate is not None
            else f"t_max/dt = {sim.t_max:g}/{sim.dt:g} (no control_rate: every step scans)"
        )
        raise chk.error(
            ("sensing", "resolution_deg"),
            f"{n:.4g} beams per scan and {scans:.4g} scans per run ({how}) cast {n * scans:.3g} "
            f"rays, more than {MAX_RAYS:.0e}: coarsen the resolution, set or lower "
            "simulation.control_rate, or lower t_max",
        )
    if s.smoothing_beams is not None and s.smoothing_beams > n:
        raise chk.error(
            ("sensing", "smoothing_beams"),
            f"averages {s.smoothing_beams} beams, more than the {n:.0f} of a scan",
        )


def beam_gap_check(sensing: SensingSpec, dim: int, ra: float) -> str | None:
    """The rule between the beam spacing, the range and the robot: adjacent beams are at
    most ra = r + rs apart at the sensing range, 2·Rs·sin(Δθ/2) ≤ ra, so no obstacle
    wider than the robot's dilated disk B(x, ra) lies between two beams unseen.  Returns
    the reason it fails (None: it holds)."""
    if sensing.type != "lidar" or sensing.range is None:
        return None
    worst = max(
        sensing.resolution_deg or (_DEFAULT_RES_2D if dim == 2 else _DEFAULT_RES_3D),
        (sensing.elevation_resolution_deg or _DEFAULT_RES_3D) if dim == 3 else 0.0,
    )
    gap = 2.0 * sensing.range * math.sin(math.radians(worst) / 2.0)
    if gap <= ra:
        return None
    best = math.degrees(2.0 * math.asin(min(1.0, ra / (2.0 * sensing.range))))
    longest = ra / (2.0 * math.sin(math.radians(worst) / 2.0))
    return (
        f"adjacent beams {worst:g}° apart are {gap:.4g} m apart at the range Rs = "
        f"{sensing.range:g} m, more than ra = r + rs = {ra:.4g} m (an obstacle narrower "
        f"than that could lie between two beams unseen): a resolution of at most "
        f"{best:.4g}° or a range of at most {longest:.4g} m"
    )


def beam_gap_key(sensing: SensingSpec, dim: int) -> str:
    """The ``sensing`` key a failed :func:`beam_gap_check` names: the coarser of the
    azimuth and (3D) elevation spacings."""
    if dim == 3 and (sensing.elevation_resolution_deg or _DEFAULT_RES_3D) > (
        sensing.resolution_deg or _DEFAULT_RES_3D
    ):
        return "elevation_resolution_deg"
    return "resolution_deg"


GAP_PROBABILITY_PER_SCAN = 1e-6
"""The dropout rule's bound on the chance that one scan holds a run of dropped beams
wider than the beam-spacing rule allows (:func:`dropout_gap_check`)."""

MEASURED_DROPOUT = 0.10
"""The largest dropped-beam fraction the sensor-based controllers were measured at
(docs/sensor-safety.md, "The envelope"): above it the loader refuses the file."""


def widest_likely_gap(n: float, p: float) -> int:
    """k: the fewest consecutive dropped beams whose chance somewhere in a scan of n beams,
    at most n·p^k, is below GAP_PROBABILITY_PER_SCAN (0 when p = 0)."""
    if p <= 0.0:
        return 0
    k = math.ceil(math.log(GAP_PROBABILITY_PER_SCAN / n) / math.log(p))
    return max(1, min(k, int(n)))


def dropout_gap_check(
    sensing: SensingSpec, dim: int, ra: float, gamma: float
) -> tuple[str, str] | None:
    """The dropped-beam rule: (key, reason) when it fails, None when it holds.

    A LiDAR that drops each beam with probability p leaves runs of missing beams; a run
    of k has probability at most n·p^k somewhere in a scan of n beams.  With k the
    shortest run whose probability is below :data:`GAP_PROBABILITY_PER_SCAN`, the widest
    gap to be expected between valid beams is (k + 1)·Δθ.  The beam-spacing rule of
    :func:`beam_gap_check` must then hold for that gap at the distance ra + γ where the
    controller enters the band, 2·(ra + γ)·sin((k + 1)Δθ/2) ≤ ra, so no obstacle wider than
    B(x, ra) hides in a gap of dropped beams where the controller decides.  Beyond the
    measured envelope (p > :data:`MEASURED_DROPOUT`) the file is refused whatever the
    geometry: the guarantee is measured, not proved (docs/sensor-safety.md).
    """
    p = sensing.dropout
    if sensing.type != "lidar" or p <= 0.0:
        return None
    if p > MEASURED_DROPOUT:
        return "dropout", (
            f"{p:g} of the beams dropped is outside the envelope the sensor-based "
            f"controllers were measured in (at most {MEASURED_DROPOUT:g}, "
            "docs/sensor-safety.md): at most that"
        )
    n, az, el = _beam_counts(sensing, dim)
    worst = max(az, el)
    k = widest_likely_gap(n, p)
    reach = ra + gamma
    chord = 2.0 * reach * math.sin(math.radians((k + 1) * worst) / 2.0)
    if chord <= ra:
        return None
    k_max = math.floor(2.0 * math.degrees(math.asin(min(1.0, ra / (2.0 * reach)))) / worst) - 1
    if k_max >= 1:
        p_max = (GAP_PROBABILITY_PER_SCAN / n) ** (1.0 / k_max)
        nearest = f"a dropout of at most {p_max:.3g}, or finer beams"
    else:
        nearest = "finer beams (at this spacing one dropped beam is already too wide a gap)"
    return "dropout", (
        f"with {p:g} of the beams dropped, runs of {k} dropped beams ({k + 1} × {worst:g}° "
        f"between valid beams) are likelier than {GAP_PROBABILITY_PER_SCAN:g} per scan of "
        f"{n:.0f} beams; at the band's edge ra + γ = {reach:.4g} m they are {chord:.4g} m "
        f"apart, more than ra = {ra:.4g} m (an obstacle could hide there where the "
        f"controller decides): {nearest}"
    )


def _perimeter(kind: str, spec: Any) -> float:
    """The length of a 2D shape's boundary (Ramanujan's bound for an ellipse)."""
    if kind == "polygon":
        n = len(spec)
        return sum(math.dist(spec[j], spec[(j + 1) % n]) for j in range(n))
    if kind == "box":
        return 2.0 * sum(hi - lo for lo, hi in zip(spec.min, spec.max, strict=False))
    if kind == "disk":
        return 2.0 * math.pi * spec.radius
    if kind == "ellipse":
        a, b = [*spec.semi_axes, 0.0, 0.0][:2]
        return math.pi * (3.0 * (a + b) - math.sqrt(max(0.0, (3.0 * a + b) * (a + 3.0 * b))))
    return 0.0


def _boundary_samples(doc: ScenarioFile, alpha: float, chk: Checker) -> None:
    """Chapter 4: the admissibility of α samples ∂O^M every α/8 (Assumption 4.2); the
    boundaries of the file (obstacles and workspace, an upper bound of the reshaped
    ones) must need at most :data:`MAX_BOUNDARY_SAMPLES` samples."""
    shapes = [item.choice() for item in doc.obstacles or []]
    if doc.workspace is not None:
        shapes.append(doc.workspace.choice())
    length = sum(_perimeter(kind, spec) for kind, spec in shapes)
    n = 8.0 * length / alpha
    if n > MAX_BOUNDARY_SAMPLES:
        raise chk.error(
            ("controller", "alpha"),
            f"the boundaries of the obstacles and the workspace are {length:.4g} m long; the "
            f"admissibility check samples them every α/8 = {alpha / 8:.3g} m: {n:.3g} "
            f"samples, more than the {MAX_BOUNDARY_SAMPLES:,} this version checks (the "
            f"world is too large or too detailed for α = {alpha:g}: at most "
            f"{MAX_BOUNDARY_SAMPLES * alpha / 8:.4g} m of boundary, or α at least "
            f"{8.0 * length / MAX_BOUNDARY_SAMPLES:.3g})",
        )
