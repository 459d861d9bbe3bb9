"""Chapter 4: hybrid feedback for 2D worlds with non-convex obstacles.

The controller is the hybrid system (4.29) with state ξ = (x, h, m): x the robot's centre
(target at the origin), h the hit point — where the robot last switched into obstacle
avoidance — and m ∈ {−1, 0, 1} the mode (0 move-to-target, 1 clockwise and −1
counter-clockwise around the nearest modified obstacle).

The controller reasons about the modified obstacles O^M_W = M(O_W, α) (4.4), whose
projection is unique within α of them (Lemma 4.1); the perception answers about the
nearest connected modified obstacle O^M_k (O^M_0, the workspace's complement, included):
d(x, O^M_k), Π(x, O^M_k) and d(Ls(x, 0), O^M_k).  Connected modified obstacles are at
least 2α apart (Lemma 4.2) and the band N_γ(D_ra(O^M_k)) has width γ < α − ra, so the
nearest obstacle decides every region (SPEC §2, "whose band").

Every band test is extended below ϱ = 0 (SPEC §5), so a state that rounding pushes a hair
inside D_ra(O^M) still belongs to a set.

Keeping to the band while avoiding (SPEC §2, "flow drift"): v (4.11) is tangent to the
level sets of d(·, O^M), so exact flows keep d constant; hybridnav integrates them with
RK4 whose displacement per step is capped (:func:`solver_config`) — a fraction of γs and
of γ − γs and at most 1 cm — and the landing is located by bisection, so the robot flows
at d ≈ ra + γs, far from both ra and ra + γ.  The property tests measure the drift.

**Decision (band keeping for the single integrator)**: SPEC §2 (sensor-based chapter 4
under noise) asks that a noisy range never take the robot out of the γ-band while it
avoids.  The pure tangent v (4.11) has no restoring term: a held (sampled-data) tangent
step of length s leaves a level set of d by about s²/(2ρ) (ρ the level set's radius of
curvature: ≥ ra at a convex corner, ≥ α − ra − γ at a concave fillet of O^M), so round a
corner the error adds up (measured: ϱ from γs to −0.026 in a U-trap corner at 1 m/s and
10 Hz without noise, and out of the band at ‖x‖ = 5.49 with ‖h‖ − ε = 2.55, re-landing
with ‖h₂‖ = 5.29 > ‖h₁‖ = 2.65, Theorem 4.1's decrease broken).  In avoidance the single
integrator therefore flows along κr v_d(x, m) of (4.44) — as the unicycle does (§4.7.1)
— with λ of (4.46) *centred on the landing level*: λ = 0 on [γs/2, γs + (γ − γs)/2],
rising linearly to 1 at ϱ = 0 and falling to −1 at ϱ = γ (clamped beyond), see
:func:`band_keeping_lambda`; v_d is normalised.  With the default γs = γ/2 this is
(4.46) with η̄ = γ exactly.  Where λ = 0, v_d is v bit for bit, and the exact map-based
flow stays at ϱ = γs ± 1e-4 (RK4 with capped steps), so map-based runs are unchanged.

**Decision (leaving the band from a sensor)**: (4.21) leaves avoidance when
d(x, O^M) ≥ ra + γ; Algorithm 4 (line 26), the thesis's sensor-based procedure, when
d(x, O_W) ≥ ra + α.  ``band_exit`` selects the rule: ``"gamma"`` (4.21), the default
from a map, or ``"alpha"`` (Algorithm 4), the default from a LiDAR
(:func:`sensing_defaults`).  Between ra + γ and ra + α the state stays in F_m (the band's
regions R_l, R_±1, R_a are still those of the γ-band, so no exit with progress is
taken there) and the band keeping (λ = −1) steers it back: a noisy or dropped range that
puts one observation beyond ra + γ no longer throws the robot into move-to-target
without the ε progress.  The exact map path never reaches d > ra + γs + 1e-4 in
avoidance, so the rule never acts there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.admissibility import admissibility, epsilon_h, largest_admissible_alpha
from hybridnav.control.base import HybridController, PointLike, UnicycleTracking
from hybridnav.control.common import (
    DWELL_TIME,
    MAX_CONSECUTIVE_JUMPS,
    MAX_JUMPS,
    band_keeping_vector,
    finite_positive,
    jump_settings,
)
from hybridnav.control.family import ControllerFamily
from hybridnav.control.keys import UNICYCLE_LAYERS, Key, check_unique, key_names
from hybridnav.errors import ParameterError
from hybridnav.geometry.reshaping import ReshapedWorld, reshape
from hybridnav.hybrid.solver import SolverConfig
from hybridnav.perception.base import Observation
from hybridnav.perception.ring2d import DEFAULT_CORNER_ANGLE
from hybridnav.world import World

LANDING_MARGIN = 1e-6
"""τ of SPEC §0, relative to ra: land when d(Ls(x, 0), O^M) < ra − τ, count the straight
path as free (always-exit) when ≥ ra."""

BAND_EXITS = ("gamma", "alpha")
"""Values of ``band_exit``: leave avoidance at d ≥ ra + γ (4.21) or at d ≥ ra + α
(Algorithm 4, line 26)."""

REGIONS = ("outside", "landing", "always_exit", "exit_1", "exit_-1")
"""Names returned by :meth:`HybridNonconvex2D.region`: outside the γ-band, R_l, R_a, R_1,
R_−1 (Fig. 4.8)."""


@dataclass(frozen=True)
class Nonconvex2DParams:
    """Parameters of the chapter-4 controller, checked against the world.

    r: robot radius; rs: safety margin; α: the reshaping radius (4.4), α > ra (Lemma 4.3);
    γ ∈ (0, α − ra): the band N_γ(D_ra(O^M)); γs ∈ (0, γ): the landing layer (4.19);
    κs, κr > 0: the gains of (4.10a); ε ∈ (0, ε_h]: the exit hysteresis (4.22)–(4.23);
    δ ∈ (0, d(0, O^M) − ra): the ball B_δ(0) of (4.21); direction: the sign of m after
    every switch into avoidance (+1 clockwise, −1 counter-clockwise; Remark 4.5).
    """

    r: float
    rs: float
    alpha: float
    gamma: float
    gamma_s: float
    kappa_s: float
    kappa_r: float
    epsilon: float
    delta: float
    direction: int = 1
    dwell_time: float | None = None
    """τ between consecutive jumps; None: one integration step."""
    max_jumps: int = 10_000
    band_exit: str = "gamma"
    """Where avoidance leaves the band: "gamma", d ≥ ra + γ (4.21); "alpha", d ≥ ra + α
    (Algorithm 4, the default from a LiDAR)."""
    reshaped: ReshapedWorld | None = field(default=None, compare=False, repr=False)
    """M(O_W, α) of the world these parameters were derived for (map-based perception)."""
    corner_angle: float = DEFAULT_CORNER_ANGLE
    """φ_min (degrees): the smallest interior angle of a convex obstacle corner, for the
    scan's resolution allowance (perception/ring2d.py, "Decision (resolution)"); the
    loader derives it from the world (:func:`smallest_corner_angle`).  Unused from a map."""

    @property
    def ra(self) -> float:
        """ra = r + rs: the radius the robot's centre keeps from every obstacle."""
        return self.r + self.rs


@dataclass(frozen=True)
class NonconvexState:
    """Discrete state (h, m) of (4.10): the hit point and the mode indicator."""

    m: int = 0
    hit_point: tuple[float, float] = (math.nan, math.nan)


class HybridNonconvex2D(HybridController[NonconvexState, Observation]):
    """The hybrid controller (4.10) with sets (4.19)–(4.26) and jump map (4.27)–(4.28)."""

    modes = (0, 1, -1)
    regions = REGIONS

    def __init__(self, params: Nonconvex2DParams) -> None:
        self.params = params
        p = params
        self._ra = p.ra
        self._land_seg = p.ra * (1.0 - LANDING_MARGIN)
        self._band = p.ra + p.gamma
        self._land = p.ra + p.gamma_s
        if p.band_exit not in BAND_EXITS:
            raise ValueError(f"band_exit must be one of {BAND_EXITS}, got {p.band_exit!r}")
        self._band_exit = p.ra + (p.alpha if p.band_exit == "alpha" else p.gamma)

    # -- hybrid-system interface ---------------------------------------------------------

    def initial_state(self, x0: PointLike) -> NonconvexState:
        """ξ(0, 0) = (x(0), x(0), 0): move-to-target, h = x(0) (Theorem 4.1)."""
        return NonconvexState(0, (float(x0[0]), float(x0[1])))

    def mode_state(
        self, m: int, *, k: int = -1, hit_point: PointLike | None = None
    ) -> NonconvexState:
        """(h, m): chapter 4 keeps the hit point (NaN when none is given)."""
        if hit_point is None:
            return NonconvexState(m)
        return NonconvexState(m, (float(hit_point[0]), float(hit_point[1])))

    def hit_point(self, q: NonconvexState) -> tuple[float, float]:
        """h of (4.10)."""
        return q.hit_point

    def unicycle_tracking(self) -> UnicycleTracking:
        """In avoidance the unicycle tracks κr·v_d (4.44) in the γ-band; in move-to-target
        the progress gate keeps ‖x‖ ≤ ‖h‖ − ε; the turn is decisive (§4.7.1)."""
        p = self.params
        return UnicycleTracking(
            band_speed=float(p.kappa_r),
            band_gamma=float(p.gamma),
            progress_epsilon=float(p.epsilon),
            decisive_turn=True,
        )

    def flow(
        self, x: NDArray[np.float64], q: NonconvexState, obs: Observation
    ) -> tuple[float, float]:
        """u(ξ) = −κs(1 − m²)x + κr m² v_d(x, m): (4.10a) with v (4.11) kept in the band
        by v_d (4.44) and the centred λ of :func:`band_keeping_lambda` (module docstring;
        v_d = v wherever λ = 0)."""
        if q.m == 0:
            k = self.params.kappa_s
            return (-k * float(x[0]), -k * float(x[1]))
        p = self.params
        lam = band_keeping_lambda(obs.d - self._ra, p.gamma, p.gamma_s)
        if lam == 0.0:
            v1, v2 = self.rotational_vector(float(x[0]), float(x[1]), q.m, obs)
        else:
            v1, v2 = band_keeping_vector(float(x[0]), float(x[1]), q.m, obs, lam)
        k = p.kappa_r
        return (k * v1, k * v2)

    def in_flow_set(self, x: NDArray[np.float64], q: NonconvexState, obs: Observation) -> bool:
        """ξ ∈ F: F_0 (4.20) for m = 0, F_m (4.24) for m = ±1."""
        if q.m == 0:
            return self.flow_set_0(x, obs)
        return self.flow_set_m(x, q, obs)

    def in_jump_set(self, x: NDArray[np.float64], q: NonconvexState, obs: Observation) -> bool:
        """ξ ∈ J: J_0 (4.19) for m = 0, J_m (4.21) for m = ±1."""
        if q.m == 0:
            return self.jump_set_0(x, obs)
        return self.jump_set_m(x, q, obs)

    def jump(self, x: NDArray[np.float64], q: NonconvexState, obs: Observation) -> NonconvexState:
        """L(x, h, m): (4.27) from m = 0 (h ← x, m ← direction), (4.28) otherwise."""
        if q.m == 0:
            return NonconvexState(self.params.direction, (float(x[0]), float(x[1])))
        return NonconvexState(0, q.hit_point)

    # -- the thesis's objects ------------------------------------------------------------

    def rotational_vector(
        self, x1: float, x2: float, m: int, obs: Observation
    ) -> tuple[float, float]:
        """v(x, m) = [[0, m], [−m, 0]] (x − Π(x, O^M))/‖x − Π(x, O^M)‖, (4.11)."""
        n1 = x1 - obs.px
        n2 = x2 - obs.py
        nn = math.hypot(n1, n2)
        if nn == 0.0 or not math.isfinite(nn):
            return (0.0, 0.0)
        return (m * n2 / nn, -m * n1 / nn)

    def in_band(self, obs: Observation) -> bool:
        """x ∈ N_γ(D_ra(O^M_k)), extended below ϱ = 0 (SPEC §5)."""
        return obs.k >= 0 and obs.d <= self._band

    @staticmethod
    def _normal_terms(x1: float, x2: float, obs: Observation) -> tuple[float, float]:
        """xᵀ(x − Π) and x × (x − Π): the cosine and sine parts of ψ(x, x − Π)."""
        n1 = x1 - obs.px
        n2 = x2 - obs.py
        return (x1 * n1 + x2 * n2, x1 * n2 - x2 * n1)

    def blocked(self, obs: Observation) -> bool:
        """Ls(x, 0) meets int D_ra(O^M_k): d(Ls(x, 0), O^M_k) < ra − τ (SPEC §0)."""
        return obs.seg_d < self._land_seg

    def landing_region(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_l (4.13): in the band, xᵀ(x − Π) ≥ 0 and Ls(x, 0) meets int D_ra(O^M_k)."""
        if not self.in_band(obs) or not self.blocked(obs):
            return False
        dot, _ = self._normal_terms(float(x[0]), float(x[1]), obs)
        return dot >= 0.0

    def exit_region(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_e (4.14): the band minus the landing region."""
        return self.in_band(obs) and not self.landing_region(x, obs)

    def always_exit_region(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_a (4.16): exit points whose straight path misses int D_ra(O^M_k) (≥ ra)."""
        return self.in_band(obs) and obs.seg_d >= self._ra

    def directional_exit_region(self, x: NDArray[np.float64], m: int, obs: Observation) -> bool:
        """R_m (4.17)–(4.18): R_e ∖ R_a with ψ(x, x − Π) ∈ [π, 2π] (m = 1) or [0, π].

        Decided by the sign of x × (x − Π): ≤ 0 for R_1, ≥ 0 for R_−1 (SPEC §2).
        """
        if not self.exit_region(x, obs) or obs.seg_d >= self._ra:
            return False
        _, cross = self._normal_terms(float(x[0]), float(x[1]), obs)
        return cross <= 0.0 if m == 1 else cross >= 0.0

    def exit_with_progress(
        self, x: NDArray[np.float64], q: NonconvexState, obs: Observation
    ) -> bool:
        """ER^h_m (4.22): x ∈ R_m ∪ R_a and ‖h‖ − ‖x‖ ≥ ε."""
        h1, h2 = q.hit_point
        if math.hypot(h1, h2) - math.hypot(float(x[0]), float(x[1])) < self.params.epsilon:
            return False
        return self.always_exit_region(x, obs) or self.directional_exit_region(x, q.m, obs)

    def region(self, x: NDArray[np.float64], obs: Observation) -> str:
        """Which region of Fig. 4.8 holds x: one of :data:`REGIONS` (R_1 on ψ = π ties)."""
        if not self.in_band(obs):
            return "outside"
        if self.landing_region(x, obs):
            return "landing"
        if self.always_exit_region(x, obs):
            return "always_exit"
        return "exit_1" if self.directional_exit_region(x, 1, obs) else "exit_-1"

    def jump_set_0(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """J_0 = N_γs(D_ra(O^M_W)) ∩ R_l, (4.19)."""
        return obs.d <= self._land and self.landing_region(x, obs)

    def flow_set_0(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """F_0 = (W ∖ int D_{ra+γs}(O^M_W)) ∪ R_e, (4.20)."""
        if obs.k < 0 or obs.d >= self._land:
            return True
        return self.exit_region(x, obs)

    def jump_set_m(self, x: NDArray[np.float64], q: NonconvexState, obs: Observation) -> bool:
        """J_m = (W ∖ int D_{ra+γ}(O^M_W)) ∪ ER^h_m ∪ B_δ(0), (4.21); with
        ``band_exit = "alpha"`` the first set is W ∖ int D_{ra+α}(O^M_W) (Algorithm 4)."""
        if obs.k < 0 or obs.d >= self._band_exit:
            return True
        if math.hypot(float(x[0]), float(x[1])) <= self.params.delta:
            return True
        return self.exit_with_progress(x, q, obs)

    def flow_set_m(self, x: NDArray[np.float64], q: NonconvexState, obs: Observation) -> bool:
        """F_m = (R_l ∪ R_−m ∪ R_m ∪ R_a) ∖ ER^h_m — the band minus ER^h_m, (4.24); with
        ``band_exit = "alpha"`` the band reaches out to ra + α (Algorithm 4)."""
        if obs.k < 0 or obs.d > self._band_exit:
            return False
        return not self.exit_with_progress(x, q, obs)


def band_keeping_lambda(rho: float, gamma: float, gamma_s: float) -> float:
    """λ(ϱ) of the band keeping (4.44), (4.46) centred on the landing level ϱ = γs.

    0 on [γs/2, γs + (γ − γs)/2]; 1 → 0 linearly on [0, γs/2]; 0 → −1 linearly on
    [γs + (γ − γs)/2, γ]; clamped to [−1, 1] outside [0, γ].  With γs = γ/2 this is
    (4.46) with η̄ = γ.  The landing level lies inside the plateau, so the exact flow
    (which keeps ϱ = γs) never sees λ ≠ 0.
    """
    lo = 0.5 * gamma_s
    hi = gamma_s + 0.5 * (gamma - gamma_s)
    if rho < lo:
        return min((lo - rho) / lo, 1.0)
    if rho <= hi:
        return 0.0
    return max((hi - rho) / (gamma - hi), -1.0)


def solver_config(params: Nonconvex2DParams, t_max: float, dt: float) -> SolverConfig:
    """Solver settings for the chapter-4 controller.

    The displacement per RK4 step is capped at min(γs, γ − γs)/8 and 1 cm (the drift of
    a capped RK4 step along a level set of d is far below that; SPEC §2); the dwell time
    defaults to one step dt.
    """
    dwell = dt if params.dwell_time is None else params.dwell_time
    layer = min(params.gamma_s, params.gamma - params.gamma_s)
    return SolverConfig(
        t_max=t_max,
        dt=dt,
        max_displacement=min(0.125 * layer, 0.01),
        dwell_time=dwell,
        max_consecutive_jumps=MAX_CONSECUTIVE_JUMPS,
        max_jumps=params.max_jumps,
        event_tolerance=1e-6 * params.gamma_s,
    )


# -- parameters from the world: the thesis's rules ----------------------------------------

DEFAULT_SAFETY_MARGIN = 0.1
"""rs when the file gives none: the thesis's value in every chapter-4 simulation."""


def reshaped_world(world: World, alpha: float) -> ReshapedWorld:
    """M(O_W, α) of ``world``, memoised per (world, α): every start of a scenario and
    every run of a campaign world shares one reshaping (it takes milliseconds)."""
    return _reshape_cached(world, float(alpha))


@lru_cache(maxsize=16)
def _reshape_cached(world: World, alpha: float) -> ReshapedWorld:
    return reshape(world.obstacles, world.workspace, alpha)


def _target_distance(reshaped: ReshapedWorld) -> float:
    """d(0, O^M_W), O^M_0 included."""
    scene = reshaped.scene
    d = float(scene.observe(0.0, 0.0)[1])
    return min(d, float(scene.workspace_distance(0.0, 0.0)))


def params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> Nonconvex2DParams:
    """Every parameter of the chapter-4 controller for one start, checked (§4.4 summary).

    ``world`` and ``start`` are in the target frame.  Defaults: rs = 0.1; α must be given
    (Lemma 4.3 leaves it to the user; ``hybridnav check`` reports the admissible range);
    γ = (α − ra)/2; γs = γ/2 (or β − ra when ``beta`` is given, Algorithm 4); κs = 0.5,
    κr = 2 (Fig. 4.16); ε = ε_h/2 (4.23); δ = (d(0, O^M) − ra)/2; direction = +1.
    The rules that need no map are :func:`params_from_keys`'s; this adds the world's:
    α admissible (Assumptions 4.1–4.2, Lemma 4.3), the target in int V_ra (Lemma 4.4),
    ε ≤ ε_h and δ < d(0, O^M) − ra, and the start in V_ra (Theorem 4.1).
    Raises :class:`ParameterError` naming the key and the rule that failed.
    """
    rs, alpha = _margin_and_alpha(radius, safety_margin, overrides)
    ra = radius + rs
    try:
        reshaped = reshaped_world(world, alpha)
    except ValueError as e:
        raise ParameterError("alpha", str(e)) from None
    require_4_2 = overrides.get("require_assumption_4_2", True)
    if not isinstance(require_4_2, bool):
        raise ParameterError(
            "require_assumption_4_2", f"must be true or false, got {require_4_2!r}"
        )
    check_admissible(world, reshaped, ra, require_assumption_4_2=require_4_2)
    d0 = _target_distance(reshaped)
    if not d0 > ra:
        raise ParameterError(
            "alpha",
            f"the target is {d0:.6g} from the reshaped obstacles M(O_W, α), not farther than "
            f"ra = {ra:.6g}: 0 ∉ int V_ra (Lemma 4.4); choose a smaller α",
        )
    params = params_from_keys(
        radius,
        safety_margin,
        overrides,
        target_distance=d0,
        reshaped=reshaped,
        corner_angle=smallest_corner_angle(world),
    )
    check_start(world, reshaped, ra, (float(start[0]), float(start[1])))
    return params


def _margin_and_alpha(
    radius: float, safety_margin: float | None, overrides: Mapping[str, Any]
) -> tuple[float, float]:
    """(rs, α), checked: the keys declared (:data:`KEYS`), r ≥ 0, rs > 0, α given and
    α > ra (Lemma 4.3) — what the reshaping M(O_W, α) needs before it is built."""
    unknown = set(overrides) - CONTROLLER_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise ParameterError(
            key,
            f"unknown key for hybrid_nonconvex_2d; known: {', '.join(sorted(CONTROLLER_KEYS))}",
        )
    if not math.isfinite(radius) or radius < 0.0:
        raise ParameterError("robot.radius", f"must be ≥ 0, got {radius!r}")
    rs = (
        DEFAULT_SAFETY_MARGIN
        if safety_margin is None
        else finite_positive("safety_margin", safety_margin)
    )
    ra = radius + rs
    if "alpha" not in overrides:
        raise ParameterError(
            "alpha",
            "is required for hybrid_nonconvex_2d: the reshaping radius α > ra of Lemma 4.3 "
            "(`hybridnav check` reports the admissible values)",
        )
    alpha = finite_positive("alpha", overrides["alpha"])
    if not alpha > ra:
        raise ParameterError(
            "alpha", f"α = {alpha:.6g} must exceed ra = r + rs = {ra:.6g} (Lemma 4.3)"
        )
    return rs, alpha


def params_from_keys(
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    *,
    target_distance: float | None = None,
    reshaped: ReshapedWorld | None = None,
    corner_angle: float = DEFAULT_CORNER_ANGLE,
) -> Nonconvex2DParams:
    """The chapter-4 parameters from the keys alone, with the rules that need no map.

    The defaults and rules of :data:`KEYS`: rs, α > ra (Lemma 4.3), 0 < γ < α − ra
    (4.13), 0 < γs < γ (or β ∈ (ra, ra + γ), Algorithm 4), κs, κr > 0, direction ±1
    (Remark 4.5), ``band_exit``, ``dwell_time`` and ``max_jumps``.  ε and δ depend on
    the world through ``target_distance`` d₀ = d(0, O^M_W) (:func:`params_for_start`
    gives it): ε ∈ (0, ε_h] with ε_h of (4.23), default ε_h/2, and δ ∈ (0, d₀ − ra),
    default (d₀ − ra)/2.  Without d₀ (a robot without a map, the ROS node) both must be
    given, and only what holds in every world is checked: ε < ra (ε_h < ra whatever
    d₀ > ra, Lemma 4.5) and δ > 0.  ``require_assumption_4_2`` is a rule of the map
    (:func:`params_for_start`) and is not read here.  ``reshaped`` and ``corner_angle``
    are stored as given.  Raises :class:`ParameterError` naming the key.
    """
    rs, alpha = _margin_and_alpha(radius, safety_margin, overrides)
    ra = radius + rs
    hi = alpha - ra
    gamma = finite_positive("gamma", overrides["gamma"]) if "gamma" in overrides else 0.5 * hi
    if not gamma < hi:
        raise ParameterError(
            "gamma", f"γ = {gamma:.6g} must lie in (0, α − ra) = (0, {hi:.6g}) (4.13)"
        )
    if "beta" in overrides and "gamma_s" in overrides:
        raise ParameterError("beta", "give beta or gamma_s, not both (γs = β − ra, Algorithm 4)")
    if "beta" in overrides:
        beta = finite_positive("beta", overrides["beta"])
        if not ra < beta < ra + gamma:
            raise ParameterError(
                "beta",
                f"β = {beta:.6g} must lie in (ra, ra + γ) = ({ra:.6g}, {ra + gamma:.6g}) "
                "(Algorithm 4: γs = β − ra < γ)",
            )
        gamma_s = beta - ra
    elif "gamma_s" in overrides:
        gamma_s = finite_positive("gamma_s", overrides["gamma_s"])
    else:
        gamma_s = 0.5 * gamma
    if not gamma_s < gamma:
        raise ParameterError("gamma_s", f"γs = {gamma_s:.6g} must lie in (0, γ = {gamma:.6g})")
    kappa_s = finite_positive("kappa_s", overrides["kappa_s"]) if "kappa_s" in overrides else 0.5
    kappa_r = finite_positive("kappa_r", overrides["kappa_r"]) if "kappa_r" in overrides else 2.0
    if target_distance is None:
        epsilon, delta = _epsilon_delta_without_map(overrides, ra)
    else:
        epsilon, delta = _epsilon_delta(overrides, ra, target_distance)
    direction = overrides.get("direction", 1)
    if isinstance(direction, bool) or direction not in (1, -1):
        raise ParameterError(
            "direction", f"must be 1 (clockwise) or -1 (counter-clockwise), got {direction!r}"
        )
    band_exit = overrides.get("band_exit", "gamma")
    if band_exit not in BAND_EXITS:
        raise ParameterError(
            "band_exit",
            f"must be gamma (leave avoidance at d ≥ ra + γ, (4.21)) or alpha (at d ≥ ra + α, "
            f"Algorithm 4), got {band_exit!r}",
        )
    dwell, max_jumps = jump_settings(overrides)
    return Nonconvex2DParams(
        r=radius,
        rs=rs,
        alpha=alpha,
        gamma=gamma,
        gamma_s=gamma_s,
        kappa_s=kappa_s,
        kappa_r=kappa_r,
        epsilon=epsilon,
        delta=delta,
        direction=int(direction),
        dwell_time=dwell,
        max_jumps=max_jumps,
        band_exit=str(band_exit),
        reshaped=reshaped,
        corner_angle=corner_angle,
    )


def _epsilon_delta(
    overrides: Mapping[str, Any], ra: float, target_distance: float
) -> tuple[float, float]:
    """(ε, δ) for a world whose target is d₀ = ``target_distance`` from O^M_W: ε ∈ (0, ε_h]
    (Lemma 4.5, (4.23)), default ε_h/2; δ ∈ (0, d₀ − ra) (4.21), default (d₀ − ra)/2."""
    eps_h = epsilon_h(target_distance, ra)
    if "epsilon" in overrides:
        epsilon = finite_positive("epsilon", overrides["epsilon"])
        if not epsilon <= eps_h:
            raise ParameterError(
                "epsilon",
                f"ε = {epsilon:.6g} must lie in (0, ε_h] with ε_h = √(d(0, O^M)² − ra²) − "
                f"(d(0, O^M) − ra) = {eps_h:.6g} (Lemma 4.5, (4.23))",
            )
    else:
        epsilon = 0.5 * eps_h
    delta_hi = target_distance - ra
    if "delta" in overrides:
        delta = finite_positive("delta", overrides["delta"])
        if not delta < delta_hi:
            raise ParameterError(
                "delta",
                f"δ = {delta:.6g} must lie in (0, d(0, O^M) − ra) = (0, {delta_hi:.6g}) (4.21)",
            )
    else:
        delta = 0.5 * delta_hi
    return epsilon, delta


def _epsilon_delta_without_map(overrides: Mapping[str, Any], ra: float) -> tuple[float, float]:
    """(ε, δ) given without a map: both required; ε < ra, the bound ε ≤ ε_h < ra of
    Lemma 4.5 takes in every world; δ > 0."""
    for key, default in (("epsilon", "ε_h/2 (4.23)"), ("delta", "(d(0, O^M) − ra)/2 (4.21)")):
        if key not in overrides:
            raise ParameterError(
                key, f"is required without a map: its default {default} needs d(0, O^M)"
            )
    epsilon = finite_positive("epsilon", overrides["epsilon"])
    if not epsilon < ra:
        raise ParameterError(
            "epsilon",
            f"ε = {epsilon:.6g} must be below ra = r + rs = {ra:.6g}: Lemma 4.5 bounds it by "
            "ε_h = √(d(0, O^M)² − ra²) − (d(0, O^M) − ra) < ra (4.23)",
        )
    return epsilon, finite_positive("delta", overrides["delta"])


def smallest_corner_angle(world: World) -> float:
    """φ_min (degrees, at most 180): the smallest interior angle of a convex corner of the
    obstacles — of a polygon or box, and of O_0 at a reflex vertex of a polygonal
    workspace.  Curved obstacles have none.  The resolution allowance of the scan
    perception covers corners down to this angle (perception/ring2d.py)."""
    smallest = 180.0
    rings: list[tuple[NDArray[np.float64], float]] = [
        (np.asarray(o.vertex_array, dtype=np.float64), 1.0)
        for o in world.obstacles
        if hasattr(o, "vertex_array")
    ]
    if world.workspace is not None:
        rings.append((np.asarray(world.workspace.vertex_array, dtype=np.float64), -1.0))
    for v, side in rings:
        a = v - np.roll(v, 1, axis=0)  # edge into each vertex (counter-clockwise)
        b = np.roll(v, -1, axis=0) - v  # edge out of it
        cross = side * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
        dot = a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]
        turn = np.arctan2(np.abs(cross), dot)  # the exterior angle at the vertex
        convex = cross > 0.0
        if np.any(convex):
            smallest = min(smallest, float(np.degrees(np.pi - np.max(turn[convex]))))
    return smallest


def check_admissible(
    world: World, reshaped: ReshapedWorld, ra: float, *, require_assumption_4_2: bool = True
) -> None:
    """Assumption 4.1, Lemma 4.3 and Assumption 4.2 for α (raises ParameterError with
    the reasons).

    Without ``require_assumption_4_2`` a failure of Assumption 4.2 alone is accepted: the
    sensor-based controller keeps the projection unique by the virtual ring of §4.6.2
    (Fig. 4.19 runs in such a world); the map-based one needs it (Lemma 4.1).
    """
    report = admissibility(world, reshaped.alpha, ra, reshaped=reshaped)
    reasons = [
        r
        for r in report.reasons
        if require_assumption_4_2 or not r.startswith("Assumption 4.2")
    ]
    if reasons:
        raise ParameterError("alpha", "; ".join(reasons))


def sensing_defaults(sensing_type: str, noise_std: float) -> dict[str, Any]:
    """From a LiDAR the virtual ring (§4.6.2) keeps the projection unique where
    Assumption 4.2 fails, so it is not required (``require_assumption_4_2: false``), and
    avoidance leaves the band by Algorithm 4's rule, d ≥ ra + α (``band_exit: alpha``;
    module docstring)."""
    del noise_std
    if sensing_type == "lidar":
        return {"require_assumption_4_2": False, "band_exit": "alpha"}
    return {}


def check_start(world: World, reshaped: ReshapedWorld, ra: float, x0: Sequence[float]) -> None:
    """x(0, 0) ∈ V_ra: at least ra from the modified obstacles (Theorem 4.1), and so from
    the true ones (the closing is extensive)."""
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    obs = ReshapedMapPerception(reshaped).observe(np.asarray(x0, dtype=float))
    true_d = world.clearance(x0)
    if true_d < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {true_d:.6g} from an obstacle, closer than ra = r + rs = {ra:.6g}: "
            "it must lie in the free workspace W_ra",
        )
    if obs.k >= 0 and obs.d < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {obs.d:.6g} from the reshaped obstacles M(O_W, α), closer than "
            f"ra = {ra:.6g}: it lies in what the reshaping removed from the free space; "
            "Theorem 4.1 needs x(0) ∈ V_ra (choose a smaller α)",
        )


def worst_case_speed(params: Nonconvex2DParams, starts: Sequence[Sequence[float]]) -> float:
    """max(κs·max‖x(0)‖, κr): move-to-target never increases ‖x‖ and ‖v‖ = 1; avoidance
    phases end with ‖x‖ ≤ ‖h‖ − ε, so κs‖x‖ stays below κs·max‖x(0)‖ + κs·(trip)
    — bounded here by the move-to-target speed from the farthest start plus κr."""
    radius = max((math.hypot(s[0], s[1]) for s in starts), default=0.0)
    return max(params.kappa_s * radius, params.kappa_r)


def sampled_data_check(
    params: Nonconvex2DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """Refuse a control period in which the robot could cross a layer (SPEC §5).

    With u held for T the robot moves v·T per tick; it must stay below γs (the landing
    layer is not jumped over into D_ra) and below γ − γs (a held tangent step does not
    leave the band).
    """
    v = worst_case_speed(params, starts)
    if max_speed is not None:
        v = min(v, max_speed)
    step = v / control_rate
    limit = min(params.gamma_s, params.gamma - params.gamma_s)
    if not step < limit:
        need_rate = v / limit
        raise ParameterError(
            "simulation.control_rate",
            f"the robot can move up to {step:.3g} m per control period (speed bound "
            f"{v:.3g} m/s at {control_rate:g} Hz), not below min(γs, γ − γs) = "
            f"{limit:.3g} m: raise control_rate above {need_rate:.3g} Hz or set "
            f"robot.max_speed below {limit * control_rate:.3g} m/s",
        )


def corner_step_check(
    params: Nonconvex2DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float | None,
    max_speed: float | None,
    sensing: Any,
) -> None:
    """From a LiDAR (``sensing``; its ``resolution_deg``, 1° when None): a landing
    beside a convex corner between beams must still come before D_ra.  The straight
    path's distance is lowered by the corner allowance ℓ (perception/ring2d.py,
    :func:`corner_allowance`), so the robot lands up to ℓ(ra + γs) late within the
    landing layer: a control step must stay below γs − ℓ(ra + γs).  Raises
    ParameterError naming the key to change."""
    from hybridnav.perception.ring2d import corner_allowance

    resolution_deg = sensing.resolution_deg or 1.0
    ell = corner_allowance(
        params.ra + params.gamma_s, math.radians(resolution_deg), params.corner_angle
    )
    if not ell < params.gamma_s:
        raise ParameterError(
            "sensing.resolution_deg",
            f"beams {resolution_deg:g}° apart cannot resolve a convex corner of "
            f"{params.corner_angle:.3g}° (the world's sharpest) within the landing layer "
            f"γs = {params.gamma_s:.3g} m at ra + γs = {params.ra + params.gamma_s:.3g} m "
            f"(the allowance is {ell:.3g} m): finer beams or a wider gamma_s",
        )
    if control_rate is None:
        return
    v = worst_case_speed(params, starts)
    if max_speed is not None:
        v = min(v, max_speed)
    step = v / control_rate
    limit = params.gamma_s - ell
    if not step < limit:
        raise ParameterError(
            "simulation.control_rate",
            f"the robot can move {step:.3g} m per control period ({v:.3g} m/s at "
            f"{control_rate:g} Hz), not below γs − ℓ = {params.gamma_s:.3g} − {ell:.3g} m, "
            "the landing layer left beside a convex corner between beams "
            f"{resolution_deg:g}° apart: raise control_rate above {v / limit:.3g} Hz or set "
            f"robot.max_speed below {limit * control_rate:.3g} m/s",
        )


NOISE_FACTOR = 2.0
"""The layers must exceed NOISE_FACTOR·σ of the range noise (as §3.6 asks in chapter 3)."""


def noise_check(params: Nonconvex2DParams, noise_std: float) -> None:
    """With range noise ±δ (δ = 2σ) the landing layer and the band beyond it must be
    wider than δ: γs > δ and γ − γs > δ, so noise neither lands the robot in D_ra nor
    throws it out of the band."""
    if noise_std <= 0.0:
        return
    delta = NOISE_FACTOR * noise_std
    if not params.gamma_s > delta:
        raise ParameterError(
            "gamma_s", f"γs = {params.gamma_s:.3g} must exceed the range noise 2σ = {delta:.3g}"
        )
    if not params.gamma - params.gamma_s > delta:
        raise ParameterError(
            "gamma",
            f"γ − γs = {params.gamma - params.gamma_s:.3g} must exceed the range noise "
            f"2σ = {delta:.3g}",
        )


def sensing_check(params: Nonconvex2DParams, sensing_range: float) -> None:
    """§4.6: the range-bearing sensor needs a sensing radius Rs > 2α."""
    if not sensing_range > 2.0 * params.alpha:
        raise ParameterError(
            "sensing.range",
            f"the sensing radius Rs = {sensing_range:g} must exceed 2α = "
            f"{2.0 * params.alpha:.6g} (§4.6)",
        )


def scan_perception(params: Nonconvex2DParams, smoothing_beams: int = 1) -> Any:
    """The sensor-based chapter-4 perception (Algorithms 3–4): the virtual ring of radius
    vr = ra + γ (4.40) on each scan."""
    from hybridnav.perception.ring2d import RingScanPerception

    return RingScanPerception(
        params.r,
        params.rs,
        params.gamma,
        smoothing_beams=smoothing_beams,
        corner_angle=params.corner_angle,
    )


def check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints: α's admissibility, ε_h, the ranges and the values."""
    per_start = [params_for_start(world, radius, safety_margin, overrides, s) for s in starts]
    p = per_start[0]
    assert p.reshaped is not None
    d0 = _target_distance(p.reshaped)
    adm = admissibility(world, p.alpha, p.ra, reshaped=p.reshaped)
    scan = largest_admissible_alpha(world, p.ra)
    alpha_bar: Any = scan.alpha if scan.alpha is not None else "none"
    a42: Any = "not checked" if adm.assumption_4_2 is None else adm.assumption_4_2
    return {
        "controller": "hybrid_nonconvex_2d",
        "obstacles": len(world.obstacles),
        "bounded_workspace": world.workspace is not None,
        "r": radius,
        "alpha": p.alpha,
        "modified_obstacles": len(p.reshaped.obstacles),
        "fused_with_wall": [i for i in p.reshaped.workspace_members],
        "modified_members": [list(m) for m in p.reshaped.members],
        "target_distance_modified": d0,
        "epsilon_h": epsilon_h(d0, p.ra),
        "admissibility": {
            "assumption_4_1": adm.assumption_4_1,
            "w_ra_components": adm.w_ra_components,
            "target_clearance": adm.target_clearance,
            "lemma_4_3_w_alpha_connected": adm.w_alpha_connected,
            "w_alpha_components": adm.w_alpha_components,
            "lemma_4_3_target_condition": adm.target_condition,
            "d(0, W_alpha)": adm.target_distance_w_alpha,
            "alpha - ra": p.alpha - p.ra,
            "assumption_4_2": a42,
            "largest_admissible_alpha": alpha_bar,
            "largest_admissible_alpha_resolution": scan.resolution,
        },
        "ranges": {
            "alpha": [p.ra, scan.alpha if scan.alpha is not None else math.inf],
            "gamma": [0.0, p.alpha - p.ra],
            "gamma_s": [0.0, p.gamma],
            "epsilon": [0.0, epsilon_h(d0, p.ra)],
            "delta": [0.0, d0 - p.ra],
            "kappa_s": [0.0, math.inf],
            "kappa_r": [0.0, math.inf],
        },
        "values": {
            "safety_margin": p.rs,
            "ra": p.ra,
            "alpha": p.alpha,
            "gamma": p.gamma,
            "gamma_s": p.gamma_s,
            "kappa_s": p.kappa_s,
            "kappa_r": p.kappa_r,
            "epsilon": p.epsilon,
            "delta": p.delta,
            "direction": p.direction,
            "require_assumption_4_2": overrides.get("require_assumption_4_2", True),
            "dwell_time": (
                p.dwell_time if p.dwell_time is not None else "one step (simulation.dt)"
            ),
            "max_jumps": p.max_jumps,
            "band_exit": p.band_exit,
        },
    }


# -- the scenario keys, declared once (hybridnav.control.keys) ------------------------------

KEYS = check_unique(
    "hybrid_nonconvex_2d",
    (
        Key(
            "alpha",
            "α (4.4)",
            "positive",
            default="**required**",
            rule="ra < α, and α admissible (Assumptions 4.1–4.2, Lemma 4.3)",
            meaning="the radius of the closing that reshapes the obstacles, M(O_W, α)",
            unit="m",
        ),
        Key(
            "safety_margin",
            "rs",
            "positive",
            default=f"{DEFAULT_SAFETY_MARGIN}",
            rule="> 0",
            meaning="the margin kept beyond the robot's radius: ra = r + rs",
            unit="m",
        ),
        Key(
            "gamma",
            "γ",
            "positive",
            default="(α − ra)/2"
            + UNICYCLE_LAYERS,
            rule="0 < γ < α − ra",
            meaning="the width of the band round D_ra(O^M) where avoidance may run",
            unit="m",
        ),
        Key(
            "gamma_s",
            "γs",
            "positive",
            default="γ/2, or β − ra when `beta` is given"
            + UNICYCLE_LAYERS,
            rule="0 < γs < γ",
            meaning="the landing layer",
            unit="m",
        ),
        Key(
            "beta",
            "β (Algorithm 4)",
            "positive",
            default="none",
            rule="ra < β < ra + γ; sets γs = β − ra (give `beta` or `gamma_s`, not both)",
            meaning="the landing distance of Algorithm 4",
            unit="m",
        ),
        Key(
            "epsilon",
            "ε (4.22)",
            "positive",
            default="ε_h/2",
            rule="0 < ε ≤ ε_h, ε_h = √(d₀² − ra²) − (d₀ − ra) (4.23), d₀ = d(0, O^M_W)",
            meaning="the decrease of ‖h‖ required between hit points",
            unit="m",
        ),
        Key(
            "delta",
            "δ (4.21)",
            "positive",
            default="(d₀ − ra)/2",
            rule="0 < δ < d₀ − ra",
            meaning="the ball B_δ(0) that ends avoidance near the target",
            unit="m",
        ),
        Key(
            "kappa_s",
            "κs (4.10a)",
            "positive",
            default="0.5",
            rule="> 0",
            meaning="the gain of the stabilising part of u",
            unit="1/s",
        ),
        Key(
            "kappa_r",
            "κr (4.10a)",
            "positive",
            default="2",
            rule="> 0",
            meaning="the gain of the rotational part of u",
            unit="1/s",
        ),
        Key(
            "direction",
            "m after a landing (4.27)",
            "choice",
            default="1 (clockwise)",
            rule="1 or −1, kept for the whole run (Remark 4.5)",
            meaning="the direction of motion round every obstacle",
            choices=(1, -1),
        ),
        Key(
            "require_assumption_4_2",
            "Assumption 4.2",
            "flag",
            default="`true` with `sensing.type: map`, `false` with `lidar`",
            rule="an **addition**. `false` accepts a world where Assumption 4.2 alone fails: "
            "from a LiDAR the virtual ring of §4.6.2 keeps the projection unique (Fig. 4.19). "
            "Map-based runs need it (Lemma 4.1)",
            meaning="whether the loader refuses a world where Assumption 4.2 fails",
        ),
        Key(
            "band_exit",
            "the first set of J_m (4.21)",
            "choice",
            default="`gamma` with `sensing.type: map`, `alpha` with `lidar`",
            rule="an **addition**. `gamma`: avoidance ends when d(x, O^M) ≥ ra + γ (4.21); "
            "`alpha`: when d ≥ ra + α, Algorithm 4 (line 26), so that one noisy or dropped "
            "range beyond ra + γ does not end avoidance without the ε progress (the band "
            "keeping steers the robot back)",
            meaning="where avoidance ends by leaving the band",
            choices=("gamma", "alpha"),
        ),
        DWELL_TIME,
        MAX_JUMPS,
    ),
)
"""The scenario keys of ``type: hybrid_nonconvex_2d`` (besides ``type``), declared once."""

CONTROLLER_KEYS = key_names(KEYS)
"""Their names."""


def map_perception(world: World, params: Nonconvex2DParams) -> Any:
    """From a map, chapter 4 reads the reshaped map M(O_W, α) (4.4), not the world."""
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    if params.reshaped is None:
        raise ValueError("the chapter-4 parameters were made without a map: no M(O_W, α)")
    return ReshapedMapPerception(params.reshaped)


FAMILY = ControllerFamily(
    name="hybrid_nonconvex_2d",
    dimension=2,
    params_for_start=params_for_start,
    check_report=check_report,
    make_controller=HybridNonconvex2D,
    solver_config=solver_config,
    sampled_data_check=sampled_data_check,
    sensing_defaults=sensing_defaults,
    noise_check=noise_check,
    scan_perception=scan_perception,
    sensing_check=sensing_check,
    map_perception=map_perception,
    lidar_check=corner_step_check,
    keys=KEYS,
    unicycle=True,
    summary="chapter 4: non-convex obstacles in the plane, reshaped (Algorithms 3–4)",
    figures="hybridnav.viz.nonconvex:write_run_figures_nonconvex",
    compiled_law="hybridnav.control._nonconvex2d_law:compiled_law",
)
"""``controller.type: hybrid_nonconvex_2d`` (entry point ``hybridnav.controllers``)."""
