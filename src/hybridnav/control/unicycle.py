"""Driving a unicycle (Turtlebot3) with the 2D hybrid controllers (§4.7.1).

The plant is the nonholonomic model (4.43): ẋ1 = ν cos θ, ẋ2 = ν sin θ, θ̇ = ω, with the
robot's centre x = (x1, x2) (target at the origin), its heading θ, and the inputs ν
(linear) and ω (angular velocity).  The 2D controllers of chapters 3 and 4 compute a
velocity u for a point that can move in any direction; this module turns it into (ν, ω).

Where u_mod comes from (the decision this module makes, after §4.7.1):

- **Chapter 4** (:class:`~hybridnav.control.nonconvex2d.HybridNonconvex2D`, the thesis's
  Turtlebot controller): u_mod is (4.10a) with v(x, m) replaced by the band-keeping field
  v_d(x, m) of (4.44)–(4.46): u_mod = −κs x in move-to-target (m = 0, unchanged) and
  u_mod = κr v_d(x, m) in obstacle avoidance (m = ±1).  v_d is computed from the same
  observation the controller's sets use (Π(x, O^M) and d(x, O^M) of the nearest modified
  obstacle, or of the virtual ring (4.42) with scan perception).  Following SPEC §2
  ("Decision" on λ): λ is scaled by η̄ = γ — the band the robot must stay in is ϱ ≤ γ, and
  γ = α − ra is the thesis's η̄ at its maximum — and clamped to [−1, 1] outside [0, η̄];
  v_d is normalised (‖v_d‖ = √(λ² + (1 − λ²)²) ∈ [√3/2, 1] otherwise), so ‖u_mod‖ = κr in
  avoidance as ‖κr v‖ is for the point robot.
- **Chapter 3** (:class:`~hybridnav.control.convex2d.HybridConvex2D`): the thesis gives no
  modification; its flow (3.4a) already blends an attractive term in through η(ϱ) (3.8),
  so u_mod is the controller's own u.

The jump logic is the 2D controller's, evaluated at the position x = pose[:2]: the hybrid
state q is the controller's discrete state (for chapter 4 (h, m), for chapter 3 (m, k)),
unchanged by this module.  The velocity mapping (4.47)–(4.48) then gives

    θd = atan2(u_mod),  ν = κν min(‖u_mod‖ cos^{2n}((θ − θd)/2), νmax),
    ω = −κω ωmax sin(θ − θd).

Two choices the thesis leaves open, made here: (i) ν and ω are finally clamped to
[0, νmax] and [−ωmax, ωmax] — the formulas stay within them for κν, κω ≤ 1 (the thesis
uses 1), and the bounds are the robot's, so a larger gain must not exceed them; (ii) the
text says n > 1 but names (1 + cos(θ − θd))/2 = cos²((θ − θd)/2), i.e. n = 1, as the
factor; n ≥ 1 is accepted and 1 is the default.  With u_mod = 0 (at the target) θd is
undefined and (ν, ω) = (0, 0).

**Decision (the approach gate, chapters 4 and 3)**: (4.47) lets the robot drive at νmax
with a large heading error whenever ‖u_mod‖ ≫ νmax (κs‖x‖ = 2 m/s: full speed up to 148°
off θd), so a unicycle that starts, lands or turns near an obstacle heading into it
moves into it while it turns (measured, Fig. 4.20 settings: a start 5 cm outside D_ra
heading at a wall in move-to-target reached ϱ = −0.031, a start in the band −0.031,
both collisions; the loader's landing rule never saw them; chapter 3 from a map, γ 0.3,
γs 0.2, γa 0.1: starts 1 to 50 mm outside D_ra facing a disk collided).  The
UnicycleController therefore caps ν by a barrier on the observed ϱ = d(x, O^M) − ra
(chapter 4: the reshaped or virtual-ring distance, never larger than the true one;
chapter 3: d(x, O)):

    ν ≤ (ϱ + τ) / (T_h · a),  a = max ⟨(cos ψ, sin ψ), −f⟩ over the headings ψ between θ
    and θ + ω T_h/2,

applied only when a > 0 (the robot's heading, or where it turns to within T_h/2, has a
component towards Π); f = (x − Π)/‖x − Π‖ (4.45), T_h = ``approach_horizon`` (0.5 s),
τ = :data:`APPROACH_RESERVE` (0.5 mm).  With ν held for a period T ≤ T_h/2 the
observed ϱ + τ shrinks by at most a factor 1 − T/T_h per period, so ϱ stays above −τ
whatever the start pose, the mode or the landing heading; ν = 0 makes the robot turn in
place (ω is unchanged) until it no longer faces the obstacle.  The gate acts only below
ϱ = νmax T_h − τ (7.5 cm for the Burger) and only while approaching: at the landing level
γs of the shipped settings it is idle.  :func:`unicycle_check` refuses a control period
above T_h/2 and verifies the gated landing on a straight wall
(:func:`flat_wall_overshoot`) stays above ϱ = −:data:`CLEARANCE_TOLERANCE` (1 mm): the
chapter-4 promise is clearance ≥ rs − 1 mm, not merely no contact.  A start anywhere in
V_ra is thereby handled (no start-in-band refusal is needed): in the band it jumps to
avoidance at once when ξ ∈ J_0 and the gate holds it off the wall while it turns.

The gate caps the radial closing rate ν·a, not the tangential speed: a sweep whose a is
at most :data:`APPROACH_TANGENT` (1e-9) is left alone.  Without this a rounding error
stopped a run for good (cert-ch4-lidar-unicycle, world 5507): in move-to-target, heading
along −x (ω = 0) on a straight path tangent to D_ra, the observed ϱ was −0.73 mm, below
the barrier, with Π abeam — xᵀ(x − Π) = −1.6e-15, so no landing, and a = +1.2e-15, so
ν = 0; with ν = ω = 0 nothing changes again (in the simulation not even the scan, which
is taken at the same pose).  In exact arithmetic a heading along −x has a > 0 exactly
when xᵀ(x − Π) > 0, and then ϱ < 0 implies a landing (the straight path is blocked
whenever the observation has seg_d ≤ d), so the gate's ν = 0 with ω = 0 arises only at
such a tie; the tolerance adds at most νmax·1e-9 m/s of closing (below 0.1 µm over a
600 s run).

**Decision (the progress gate, chapter 4)**: Theorem 4.1's hit-point decrease rests on
two facts: avoidance ends in ER^h (4.22), ‖x‖ ≤ ‖h‖ − ε, and ‖x‖ does not grow in
move-to-target (ẋ = −κs x), so the next hit point has ‖h'‖ ≤ ‖h‖ − ε.  A unicycle moves
along its heading, and leaving avoidance it may face away from the target: until it
has turned within 90° of θd, ‖x‖ grows, by up to νmax/(κω ωmax) = 53 mm for the Burger
with the decisive turn (measured: ‖h₂‖ = 2.0098 m against ‖h₁‖ − ε = 2.0086 m,
cert-ch4-lidar-unicycle world 2964).  Tightening ER^h by that much instead would ask
for ε + 53 mm of progress, which Lemma 4.5 does not provide (ε ≤ ε_h).  In
move-to-target the speed is therefore capped, as the approach gate caps it, so that ‖x‖
stays ≤ ‖h‖ − ε + τ (τ = :data:`PROGRESS_RESERVE`, 0.1 µm, for rounding) once it is
there: with room = ‖h‖ − ε − ‖x‖ ≥ −τ and b = the largest outward component
⟨(cos ψ, sin ψ), x/‖x‖⟩ over the headings between θ and θ + ω T_h/2,

    ν b + ν² T_h/(4‖x‖) ≤ (room + τ)/T_h.

Held for T ≤ T_h/2, ‖x + d‖ ≤ ‖x‖ + ⟨x/‖x‖, d⟩ + ‖d‖²/(2‖x‖) with ⟨x/‖x‖, d⟩ ≤ νTb
and ‖d‖ ≤ νT, so room + τ shrinks by at most a factor 1 − T/T_h per period (in
continuous time it decays at most exponentially) and stays ≥ 0: every later landing
records ‖h'‖ ≤ ‖h‖ − ε + τ.  The gate is idle while room < −τ — from the start (h =
x(0)) and after a "left the band" exit without progress — and binds only while the
heading has an outward component, i.e. facing more than 90° away from θd, where the
decisive turn turns at κω ωmax: ν = 0 there is a turn in place, never a standstill.

**Decision (a decisive turn, chapter 4)**: (4.48) has an equilibrium at θ − θd = π: ω =
−κω ωmax sin(π) = 0 and ν = 0 by (4.47).  The band keeping reaches it — a robot that
drives out along f past ϱ = γ (λ = −1, u_mod = −κr f) faces exactly away from θd — and
then stands still for ever (measured: one stalled run of 939 at the Fig. 4.20 settings).
With chapter 4 the turn rate is therefore ω = −κω ωmax sgn(sin(θ − θd)) whenever
cos(θ − θd) < 0 (facing away by more than 90°), (4.48) otherwise: continuous at ±90°,
a faster turn when facing away, and a tie broken counter-clockwise.  ν is (4.47)'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hybridnav.control.base import HybridController
from hybridnav.control.common import band_keeping_vector
from hybridnav.control.keys import Key, check_unique
from hybridnav.errors import ParameterError
from hybridnav.perception.base import Observation, Perception2D

TURTLEBOT3_BURGER_MAX_SPEED = 0.15
"""ν_max of the Turtlebot3 Burger (m/s), §4.7.1 and SPEC §2."""
TURTLEBOT3_BURGER_MAX_TURN_RATE = 2.84
"""ω_max of the Turtlebot3 Burger (rad/s), §4.7.1 and SPEC §2."""
TURTLEBOT3_BURGER_RADIUS = 0.105
"""The Burger's footprint radius r (m)."""
DEFAULT_APPROACH_HORIZON = 0.5
"""T_h of the approach gate (s): the observed ϱ + τ may be closed at rate (ϱ + τ)/T_h."""
APPROACH_RESERVE = 5e-4
"""τ of the approach gate (m): the barrier sits at ϱ = −τ, inside the 1 mm tolerance."""
CLEARANCE_TOLERANCE = 1e-3
"""The chapter-4 unicycle keeps ϱ ≥ −this (true clearance ≥ rs − 1 mm)."""
APPROACH_TANGENT = 1e-9
"""A heading sweep whose approach component a is at most this is tangential: the approach
gate leaves ν alone (closing at most νmax·1e-9 m/s; module docstring)."""
PROGRESS_RESERVE = 1e-7
"""τ of the progress gate (m): ‖x‖ ≤ ‖h‖ − ε + τ in move-to-target after an exit, so the
next hit point keeps Theorem 4.1's decrease to 0.1 µm (rounding, not a tolerance)."""


def _finite_positive(key: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(key, f"must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ParameterError(key, f"must be a finite number > 0, got {value!r}")
    return v


@dataclass(frozen=True)
class UnicycleParams:
    """Parameters of the velocity mapping (4.47)–(4.48), validated on construction.

    max_speed: ν_max (m/s); max_turn_rate: ω_max (rad/s); kappa_nu, kappa_omega: κν, κω > 0;
    n: the integer exponent of cos^{2n}((θ − θd)/2), n ≥ 1.  Defaults: Turtlebot3 Burger
    limits and the thesis's gains (§4.7.1).
    """

    max_speed: float = TURTLEBOT3_BURGER_MAX_SPEED
    max_turn_rate: float = TURTLEBOT3_BURGER_MAX_TURN_RATE
    kappa_nu: float = 1.0
    kappa_omega: float = 1.0
    n: int = 1
    approach_horizon: float = DEFAULT_APPROACH_HORIZON
    """T_h of the chapter-4 approach gate (s; module docstring)."""

    def __post_init__(self) -> None:
        for key in ("max_speed", "max_turn_rate", "kappa_nu", "kappa_omega", "approach_horizon"):
            object.__setattr__(self, key, _finite_positive(key, getattr(self, key)))
        n = self.n
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ParameterError("n", f"must be an integer ≥ 1 (cos^2n, (4.47)), got {n!r}")
        object.__setattr__(self, "n", int(n))


def band_lambda(rho: float, eta_bar: float) -> float:
    """λ(ϱ) of (4.46) with η̄ = ``eta_bar``: 1 → 0 on [0, η̄/4], 0 on [η̄/4, 3η̄/4],
    0 → −1 on [3η̄/4, η̄]; clamped to [−1, 1] outside [0, η̄] (SPEC §2)."""
    q = 0.25 * eta_bar
    if rho <= q:
        return min((q - rho) / q, 1.0)
    if rho <= 3.0 * q:
        return 0.0
    return max((3.0 * q - rho) / q, -1.0)


def band_keeping_field(
    x: Sequence[float] | NDArray[np.float64], obs: Observation, m: int, gamma: float, ra: float
) -> tuple[float, float]:
    """v_d(x, m) of (4.44), normalised: [[λ, m(1 − λ²)], [−m(1 − λ²), λ]] f(x, m) with
    f = (x − Π)/‖x − Π‖ (4.45) and λ = λ(ϱ) (4.46), ϱ = d(x, O^M) − ra, η̄ = γ (SPEC §2).

    ``obs`` supplies Π = (obs.px, obs.py) and d = obs.d; ``m`` is ±1.  With λ = 0 this is
    the rotational vector v(x, m) (4.11).  Returns (0, 0) where f is undefined (x = Π, or
    no obstacle observed).
    """
    if m not in (-1, 1):
        raise ValueError(f"m must be 1 or -1 (obstacle avoidance), got {m!r}")
    if not gamma > 0.0:
        raise ValueError(f"gamma must be > 0, got {gamma!r}")
    return band_keeping_vector(float(x[0]), float(x[1]), m, obs, band_lambda(obs.d - ra, gamma))


def velocity_mapping(
    theta: float, u_mod: Sequence[float], params: UnicycleParams, decisive_turn: bool = False
) -> tuple[float, float]:
    """(ν, ω) of (4.47)–(4.48) for heading θ and the planar velocity u_mod.

    θd = atan2(u_mod); ν = κν min(‖u_mod‖ cos^{2n}((θ − θd)/2), νmax) ∈ [0, νmax];
    ω = −κω ωmax sin(θ − θd) ∈ [−ωmax, ωmax] (both clamped to the robot's bounds).
    ``decisive_turn`` (chapter 4, module docstring): facing away from θd by more than
    90°, ω = −κω ωmax sgn(sin(θ − θd)) (sgn 0 = −1, i.e. turn counter-clockwise).
    """
    u1 = float(u_mod[0])
    u2 = float(u_mod[1])
    speed = math.hypot(u1, u2)
    if speed == 0.0 or not math.isfinite(speed):
        return (0.0, 0.0)
    theta_d = math.atan2(u2, u1)
    e = float(theta) - theta_d
    c = math.cos(0.5 * e)
    c2 = c * c
    c2n = c2 if params.n == 1 else c2**params.n
    nu_max = params.max_speed
    nu = params.kappa_nu * min(speed * c2n, nu_max)
    w_max = params.max_turn_rate
    se = math.sin(e)
    if decisive_turn and math.cos(e) < 0.0:
        se = 1.0 if se > 0.0 else -1.0
    omega = -params.kappa_omega * w_max * se
    return (min(nu, nu_max), max(-w_max, min(omega, w_max)))


def sweep_max_cos(theta: float, sweep: float, direction: float) -> float:
    """max cos(ψ − ``direction``) over the headings ψ between θ and θ + ``sweep``: the
    largest component along ``direction`` of a heading the robot holds while it turns by
    ``sweep`` (1 where the sweep passes through ``direction``)."""
    a = max(math.cos(theta - direction), math.cos(theta + sweep - direction))
    lo = min(0.0, sweep)
    hi = max(0.0, sweep)
    off = math.remainder(direction - theta, 2.0 * math.pi)
    if any(lo <= off + k * 2.0 * math.pi <= hi for k in (-1, 0, 1)):
        return 1.0
    return a


def approach_gate(
    nu: float,
    omega: float,
    theta: float,
    f_angle: float,
    rho: float,
    horizon: float,
    reserve: float = APPROACH_RESERVE,
) -> float:
    """ν capped by the approach barrier (module docstring): with ``f_angle`` the angle of
    f = (x − Π)/‖x − Π‖ and ϱ = ``rho``, the worst approach rate a over the headings
    between θ and θ + ω·``horizon``/2 must satisfy ν·a ≤ (ϱ + τ)/``horizon``.  A sweep
    with a ≤ :data:`APPROACH_TANGENT` is tangential and not capped (the radial closing
    rate ν·a is capped, not the tangential speed)."""
    if not nu > 0.0:
        return nu
    a = sweep_max_cos(theta, 0.5 * horizon * omega, f_angle + math.pi)
    if a <= APPROACH_TANGENT:
        return nu
    room = rho + reserve
    if room <= 0.0:
        return 0.0
    return min(nu, room / (horizon * a))


def progress_gate(
    nu: float,
    omega: float,
    theta: float,
    x: Sequence[float] | NDArray[np.float64],
    hit_norm: float,
    epsilon: float,
    horizon: float,
    reserve: float = PROGRESS_RESERVE,
) -> float:
    """ν capped in move-to-target so that ‖x‖ stays ≤ ‖h‖ − ε + τ once it got there
    (module docstring, "the progress gate"): with room = ‖h‖ − ε − ‖x‖ ≥ −τ and b the
    largest outward component ⟨(cos ψ, sin ψ), x/‖x‖⟩ over the headings ψ between θ and
    θ + ω·``horizon``/2, ν is the largest value with
    ν·b + ν²·``horizon``/(4‖x‖) ≤ (room + τ)/``horizon``.  Inactive (ν unchanged) while
    room < −τ: before the first ε of progress, e.g. from the start, where h = x(0)."""
    if not nu > 0.0:
        return nu
    x1 = float(x[0])
    x2 = float(x[1])
    xn = math.hypot(x1, x2)
    if not (xn > 0.0 and math.isfinite(xn) and math.isfinite(hit_norm)):
        return nu
    slack = hit_norm - epsilon - xn + reserve  # room + τ
    if slack < 0.0:
        return nu
    b = sweep_max_cos(theta, 0.5 * horizon * omega, math.atan2(x2, x1))
    big_r = slack / horizon
    c = 0.25 * horizon / xn
    disc = math.sqrt(b * b + 4.0 * c * big_r)
    # the positive root of c ν² + b ν − R, in the form without cancellation
    cap = 2.0 * big_r / (b + disc) if b > 0.0 else (disc - b) / (2.0 * c)
    return min(nu, cap)


def _gate_terms(x: NDArray[np.float64], obs: Observation) -> tuple[float, float] | None:
    """(angle of f, ‖x − Π‖) of an observation; None where f is undefined."""
    n1 = float(x[0]) - obs.px
    n2 = float(x[1]) - obs.py
    nn = math.hypot(n1, n2)
    if nn == 0.0 or not math.isfinite(nn):
        return None
    return (math.atan2(n2, n1), nn)


def turn_in_depth(
    params: UnicycleParams, control_rate: float | None = None, speed: float = math.inf
) -> float:
    """How far past the landing level ϱ = γs a unicycle can move towards the obstacle.

    At the landing the heading is θd + φ0, φ0 ∈ [0, π] measured from the tangent θd
    towards the obstacle (φ0 = π/2: head-on; φ0 → π: grazing against the direction of
    circulation m, which a fixed ``direction`` allows).  The robot turns back by
    φ̇ = −κω ωmax sin φ (4.48) while moving inwards at ν sin φ, with
    ν(φ) = κν min(‖u_mod‖ cos^{2n}(φ/2), νmax) (4.47); over the worst turn, φ0 → π,

        D = 1/(κω ωmax) ∫_0^π min(ν(φ), νmax) dφ,

    ‖u_mod‖ = ``speed`` (κr in chapter-4 avoidance; unbounded by default, which gives
    D = π νmax/(κω ωmax) = 0.166 m for the Burger: with ‖u_mod‖ ≫ νmax the factor
    cos^{2n} slows the robot only when it is far off course; κr = 1 gives 0.138 m,
    κr = νmax 0.083 m).  The sampled-data model adds νmax/control_rate (the landing is
    seen up to one period late).  The band-keeping term λ acts only below ϱ = γ/4 and
    is left out, so D bounds the overshoot from above.
    """
    n = params.n
    nu_max = params.max_speed
    k = 256  # Simpson's rule on [0, π]; the integrand is continuous
    h = math.pi / k
    acc = 0.0
    for i in range(k + 1):
        w = 1.0 if i in (0, k) else (4.0 if i % 2 else 2.0)
        c2n = math.cos(0.5 * math.pi * i / k) ** (2 * n)
        nu = params.kappa_nu * min(speed * c2n, nu_max)
        acc += w * min(nu, nu_max)
    depth = acc * h / 3.0 / (params.kappa_omega * params.max_turn_rate)
    if control_rate is not None:
        depth += nu_max / control_rate
    return depth


def flat_wall_overshoot(
    params: UnicycleParams,
    gamma: float,
    gamma_s: float,
    kappa_r: float,
    control_rate: float | None = None,
    n_headings: int = 37,
    gated: bool = True,
) -> float:
    """The lowest ϱ a chapter-4 unicycle reaches after landing on a straight wall: the
    first value of :func:`flat_wall_extent`."""
    return flat_wall_extent(params, gamma, gamma_s, kappa_r, control_rate, n_headings, gated)[0]


@lru_cache(maxsize=64)
def flat_wall_extent(
    params: UnicycleParams,
    gamma: float,
    gamma_s: float,
    kappa_r: float,
    control_rate: float | None = None,
    n_headings: int = 37,
    gated: bool = True,
) -> tuple[float, float]:
    """(lowest, highest) ϱ a chapter-4 unicycle reaches after landing on a straight wall.

    ``gated``: with the approach gate and the decisive turn of :class:`UnicycleController`
    (the default; False gives the bare mapping (4.47)–(4.48)).

    The closed loop (4.44)–(4.48) in wall coordinates (ϱ the distance to D_ra, θ the
    heading from the tangent of circulation): ϱ̇ = ν sin θ, θ̇ = ω, with θd = the angle of
    v_d = (1 − λ², λ)/‖·‖ (4.44) and (ν, ω) by (4.47)–(4.48) for ‖u_mod‖ = κr.  It starts
    at the landing, ϱ = γs, with every heading θ = −φ0, φ0 ∈ [0, π] (``n_headings``
    values; φ0 = π/2 head-on, φ0 → π grazing against the circulation); in the
    sampled-data model the landing is seen up to one period late (ϱ lower by
    νmax T sin φ0) and (ν, ω) are held for T.  A wall that curves towards the robot (a
    concave fillet of M(O_W, α)) turns the level sets away from it by at most
    1/(α − ra − ϱ) and is not modelled.  Memoised; about 0.1 s per new set of values.
    """
    period = None if control_rate is None else 1.0 / control_rate
    dt = 0.004 if period is None else period / max(1, math.ceil(period / 0.004))
    t_end = 4.0 * math.pi / (params.kappa_omega * params.max_turn_rate) + 1.0
    steps = int(t_end / dt)
    per_tick = 1 if period is None else round(period / dt)
    lags = (0.0,) if period is None else (0.0, 1.0)
    lowest = math.inf
    highest = -math.inf
    for i in range(n_headings):
        phi0 = math.pi * i / (n_headings - 1)
        for lag in lags:
            late = 0.0 if period is None else lag * params.max_speed * period
            rho = gamma_s - late * math.sin(phi0)
            th = -phi0
            nu = w = 0.0
            for k in range(steps):
                if k % per_tick == 0:
                    lam = band_lambda(rho, gamma)
                    c = 1.0 - lam * lam
                    nu, w = velocity_mapping(
                        th, (kappa_r * c, kappa_r * lam), params, decisive_turn=gated
                    )
                    if gated:
                        nu = approach_gate(nu, w, th, 0.5 * math.pi, rho, params.approach_horizon)
                rho += dt * nu * math.sin(th)
                th += dt * w
                if rho < lowest:
                    lowest = rho
                if rho > highest:
                    highest = rho
    return (lowest, highest)


def unicycle_check(
    controller_params: Any, params: UnicycleParams, control_rate: float | None
) -> None:
    """Refuse settings the unicycle cannot keep safe (ParameterError).

    The point robot turns at once when it lands at ϱ = γs; the unicycle overshoots.
    Both chapters: the approach gate (module docstring) needs ν held no longer than
    T_h/2, so a control period 1/control_rate above ``approach_horizon``/2 is refused.
    Chapter 4: the lowest ϱ of :func:`flat_wall_overshoot` (the gated band-keeping loop
    on a straight wall, every landing heading) must stay above
    −:data:`CLEARANCE_TOLERANCE`, so the true clearance stays ≥ rs − 1 mm.  The gate
    covers starts too (any pose in V_ra).  Chapter 3 (no band keeping in the mapping):
    the bound γs + rs > :func:`turn_in_depth` with ‖u‖ unbounded on the landing; the
    gate holds a start inside the band facing the obstacle off it.
    """
    gamma_s = float(controller_params.gamma_s)
    rs = float(controller_params.rs)
    rate = "" if control_rate is None else f" at {control_rate:g} Hz"
    limits = (
        f"turning at ωmax = {params.max_turn_rate:g} rad/s from ν up to "
        f"{params.max_speed:g} m/s{rate}"
    )
    horizon = params.approach_horizon
    if control_rate is not None and not 1.0 / control_rate <= 0.5 * horizon:
        raise ParameterError(
            "simulation.control_rate",
            f"the unicycle's approach gate holds ν for one control period, which must "
            f"not exceed T_h/2 = {0.5 * horizon:.4g} s (approach_horizon {horizon:g} s): "
            f"{control_rate:g} Hz is too slow; raise control_rate to at least "
            f"{2.0 / horizon:.4g} Hz",
        )
    kappa_r = getattr(controller_params, "kappa_r", None)
    if kappa_r is not None:
        gamma = float(controller_params.gamma)
        low, high = flat_wall_extent(params, gamma, gamma_s, float(kappa_r), control_rate)
        exit_rho = (
            float(controller_params.alpha)
            if getattr(controller_params, "band_exit", "gamma") == "alpha"
            else gamma
        )
        if not high < exit_rho:
            raise ParameterError(
                "gamma",
                f"the band is too thin for the unicycle: {limits}, landing at γs = "
                f"{gamma_s:.4g} on a straight wall it swings out to ϱ = {high:.4g}, beyond "
                f"the band's exit at ϱ = {exit_rho:.4g} (it would leave avoidance without "
                f"progress); raise gamma (below α − ra) or lower kappa_r towards max_speed",
            )
        tol = CLEARANCE_TOLERANCE
        if not low > -tol:
            raise ParameterError(
                "gamma_s",
                f"the band is too thin for the unicycle: {limits}, landing at γs = "
                f"{gamma_s:.4g} on a straight wall it reaches ϱ = {low:.4g} < −{tol:g} "
                f"(clearance below rs − {tol:g} m = {rs - tol:.4g}); raise gamma_s (and "
                f"gamma, below α − ra), lower kappa_r towards max_speed, or raise "
                f"control_rate",
            )
        return
    depth = turn_in_depth(params, control_rate)
    if not gamma_s + rs > depth:
        raise ParameterError(
            "gamma_s",
            f"γs = {gamma_s:.4g} is too thin for the unicycle: {limits} it can move "
            f"D = {depth:.4g} m past the landing level, so γs + rs must exceed D "
            f"(choose gamma_s > {depth - rs:.4g}, with gamma above it)",
        )


class UnicycleController:
    """A 2D hybrid controller (chapter 3 or 4, map or scan perception) driving a unicycle.

    ``step(pose, q, perception)`` is one control update as a robot runs it: observe at
    x = pose[:2] (:func:`observe_at`: with the heading if the perception takes one), jump
    if ξ ∈ J (the 2D controller's sets and jump map), then u_mod (see
    the module docstring) and (ν, ω) by (4.47)–(4.48).  The hybrid-system pieces
    (:meth:`u_mod`, :meth:`command`, and the 2D controller's sets) are exposed for the
    closed-loop simulation.  What the controller asks of the mapping — v_d in the band,
    the progress gate, the decisive turn — is its
    :meth:`~hybridnav.control.base.HybridController.unicycle_tracking`.
    """

    def __init__(self, controller: HybridController[Any, Any], params: UnicycleParams) -> None:
        tracking = (
            controller.unicycle_tracking() if isinstance(controller, HybridController) else None
        )
        if tracking is None or controller.dimension != 2:
            raise TypeError(
                "UnicycleController drives a planar hybrid controller whose "
                "unicycle_tracking() says how (chapters 3 and 4), not "
                f"{type(controller).__name__}"
            )
        if not isinstance(params, UnicycleParams):
            raise TypeError(f"params must be UnicycleParams, got {type(params).__name__}")
        self.controller = controller
        self.params = params
        self.tracking = tracking
        self._ra = float(controller.params.ra)

    def initial_state(self, pose: ArrayLike) -> Any:
        """The controller's initial discrete state at x(0) = pose[:2] (chapter 4: h = x(0),
        m = 0, Theorem 4.1; chapter 3: m = 0)."""
        return self.controller.initial_state(_position(pose))

    def mode(self, q: Any) -> int:
        """The mode indicator m of a discrete state."""
        return int(self.controller.mode(q))

    def u_mod(self, x: NDArray[np.float64], q: Any, obs: Observation) -> tuple[float, float]:
        """The planar velocity the unicycle tracks (module docstring): chapter 4 (4.10a)
        with v replaced by v_d (4.44); chapter 3 the controller's u (3.4a)."""
        t = self.tracking
        if t.band_speed is not None and self.controller.mode(q) != 0:
            v1, v2 = band_keeping_field(x, obs, self.controller.mode(q), t.band_gamma, self._ra)
            k = t.band_speed
            return (k * v1, k * v2)
        u = self.controller.flow(x, q, obs)
        return (float(u[0]), float(u[1]))

    def command(self, pose: NDArray[np.float64], q: Any, obs: Observation) -> tuple[float, float]:
        """(ν, ω) for the pose in discrete state q, given the observation at pose[:2]:
        (4.47)–(4.48), then the approach gate and (chapter 4, move-to-target) the progress
        gate (module docstring)."""
        x = pose[:2]
        theta = float(pose[2])
        t = self.tracking
        nu, omega = velocity_mapping(theta, self.u_mod(x, q, obs), self.params, t.decisive_turn)
        horizon = self.params.approach_horizon
        if obs.k >= 0:
            terms = _gate_terms(x, obs)
            if terms is not None:
                nu = approach_gate(nu, omega, theta, terms[0], obs.d - self._ra, horizon)
        if t.progress_epsilon is not None and self.controller.mode(q) == 0:
            h = self.controller.hit_point(q)
            if h is not None:
                nu = progress_gate(
                    nu, omega, theta, x, math.hypot(*h), t.progress_epsilon, horizon
                )
        return (nu, omega)

    def step(
        self, pose: ArrayLike, q: Any, perception: Perception2D
    ) -> tuple[tuple[float, float], Any]:
        """One control update: ((ν, ω), q') for pose (x1, x2, θ) in discrete state q."""
        p = np.asarray(pose, dtype=float)
        if p.shape != (3,):
            raise ValueError(f"pose must be (x1, x2, θ), got shape {p.shape}")
        x = p[:2]
        obs = observe_at(perception, p)
        if self.controller.in_jump_set(x, q, obs):
            q = self.controller.jump(x, q, obs)
        return self.command(p, q, obs), q


_TAKES_HEADING: dict[type, bool] = {}


def observe_at(perception: Perception2D, pose: NDArray[np.float64]) -> Observation:
    """``perception.observe(pose[:2])``, with ``heading=pose[2]`` when the perception's
    ``observe`` takes a heading (the simulated LiDAR, whose beams turn with the robot)."""
    cls = type(perception)
    takes = _TAKES_HEADING.get(cls)
    if takes is None:
        import inspect

        try:
            takes = "heading" in inspect.signature(perception.observe).parameters
        except (TypeError, ValueError):  # pragma: no cover - no signature to read
            takes = False
        _TAKES_HEADING[cls] = takes
    if takes:
        return perception.observe(pose[:2], heading=float(pose[2]))  # type: ignore[call-arg]
    return perception.observe(pose[:2])


def _position(pose: ArrayLike) -> NDArray[np.float64]:
    p = np.asarray(pose, dtype=float)
    if p.ndim != 1 or p.shape[0] not in (2, 3):
        raise ValueError(f"pose must be (x1, x2, θ) (or (x1, x2)), got shape {p.shape}")
    return p[:2].copy()


# -- the velocity mapping's keys, declared once (hybridnav.control.keys) ----------------------

KEYS = check_unique(
    "unicycle",
    (
        Key(
            "kappa_nu",
            "κν (4.47)",
            "positive",
            default=f"{UnicycleParams.kappa_nu:g}",
            rule="> 0; ν stays within [0, νmax] (clamped)",
            meaning="the gain of the linear velocity ν",
        ),
        Key(
            "kappa_omega",
            "κω (4.48)",
            "positive",
            default=f"{UnicycleParams.kappa_omega:g}",
            rule="> 0; ω stays within [−ωmax, ωmax] (clamped)",
            meaning="the gain of the turn rate ω",
        ),
        Key(
            "n",
            "n (4.47)",
            "count",
            default=f"{UnicycleParams.n}",
            rule="an integer ≥ 1",
            meaning="the exponent of cos^2n((θ − θd)/2): how fast ν falls with the heading "
            "error",
        ),
        Key(
            "max_speed",
            "νmax (4.47)",
            "positive",
            default=f"{TURTLEBOT3_BURGER_MAX_SPEED:g} (Turtlebot3 Burger)",
            rule="> 0",
            meaning="the largest linear velocity ν, in m/s",
        ),
        Key(
            "max_turn_rate",
            "ωmax (4.48)",
            "positive",
            default=f"{TURTLEBOT3_BURGER_MAX_TURN_RATE:g} (Turtlebot3 Burger)",
            rule="> 0",
            meaning="the largest turn rate |ω|, in rad/s",
        ),
    ),
)
"""The keys of the velocity mapping (4.47)–(4.48), :class:`UnicycleParams`' fields but
``approach_horizon`` (the ROS node's parameters of the same names come from them)."""
