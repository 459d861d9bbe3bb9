"""Chapter 3: hybrid feedback for 2D worlds with convex obstacles.

The controller is the hybrid system (3.28) with state ξ = (x, m, k): x the robot's centre
(target at the origin), m ∈ {−1, 0, 1} the mode indicator (0 move-to-target, 1 clockwise
and −1 counter-clockwise obstacle avoidance), k the obstacle being avoided.

Every set is decided from one :class:`~hybridnav.perception.Observation` of the nearest
obstacle O_k: its distance d, its closest point Π, and d(Ls(x, 0), O_k).  Only the nearest
obstacle matters: γ < r̄s − rs makes the γ-bands N_γ(D_ra(O_i)) pairwise disjoint
(Assumption 3.1), so for every other obstacle i the point lies outside its band, where
F_0^i and J_m^i hold and J_0^i and F_m^i do not — the unions and intersections of
(3.16) and (3.20) reduce to the nearest obstacle's terms.

Following SPEC §5, every band test is extended below ϱ = 0 (``d ≤ ra + γ`` with no lower
bound), so a state pushed by rounding slightly inside D_ra still belongs to a set.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, PointLike, UnicycleTracking
from hybridnav.control.common import (
    DWELL_TIME,
    MAX_CONSECUTIVE_JUMPS,
    MAX_JUMPS,
    band_keeping_vector,
    check_separation,
    default_gamma,
    default_safety_margin,
    derived_quantities,
    finite_positive,
    jump_settings,
)
from hybridnav.control.family import ControllerFamily
from hybridnav.control.keys import UNICYCLE_LAYERS, Key, check_unique, key_names
from hybridnav.errors import ParameterError
from hybridnav.hybrid.solver import SolverConfig
from hybridnav.perception.base import Observation
from hybridnav.world import World, obstacle_label

TIE_TOLERANCE = 1e-9
"""|xᵀs| ≤ TIE_TOLERANCE·‖x‖‖s‖ counts as xᵀs = 0 in M(x) (3.23) (SPEC §1)."""

REGIONS = ("outside", "back", "front", "side_1", "side_-1")
"""Names returned by :meth:`HybridConvex2D.region`: outside the γ-band, R_b, R_f, R_1, R_−1."""


def nu(z: int, p1: float, p2: float) -> tuple[float, float]:
    """ν_z(p) = [[0, z], [−z, 0]] p: ν_1 rotates by −90°, ν_{−1} by +90° (SPEC §0)."""
    return (z * p2, -z * p1)


def default_s(x0: Sequence[float]) -> tuple[float, float]:
    """s = ν_{−1}(x(0)/‖x(0)‖), so that x(0) ∈ L≥(0, ν_1(s)) (Algorithm 1, SPEC §1)."""
    n = math.hypot(x0[0], x0[1])
    if n == 0.0:
        return (0.0, -1.0)
    s1, s2 = nu(-1, x0[0] / n, x0[1] / n)
    return (s1 + 0.0, s2 + 0.0)  # + 0.0 turns −0.0 into 0.0


@dataclass(frozen=True)
class Convex2DParams:
    """Parameters of the chapter-3 controller, all checked against the world.

    r: robot radius; rs: safety margin; γ > γs > γa > 0: the widths of the layers of
    Fig. 3.1 around D_ra(O_i); κ: the gain of (3.4a); s: the vector of M(x) (3.23).
    """

    r: float
    rs: float
    gamma: float
    gamma_s: float
    gamma_a: float
    kappa: float
    s: tuple[float, float]
    dwell_time: float | None = None
    """τ between consecutive jumps (Remark 3.2); None: one integration step."""
    max_jumps: int = 10_000
    """A run with more jumps than this ends with status ``zeno``."""
    online_gammas: bool = False
    """Algorithm 1's sensor-based steps: land anywhere in the γ-band (Algorithm 2) and set
    γs = d(x, O_W) − ra, γa = p·γs at the switch, instead of fixed γs, γa."""
    p: float = 0.5
    """γa = p·γs when ``online_gammas`` (Algorithm 1, p ∈ (0, 1))."""

    @property
    def ra(self) -> float:
        """ra = r + rs: the radius the robot's centre keeps from every obstacle."""
        return self.r + self.rs


@dataclass(frozen=True)
class ConvexState:
    """Discrete state (m, k) of (3.28): mode indicator and index of the avoided obstacle.

    With on-line layers (Algorithm 1) the state also carries the γs and γa chosen at the
    last switch into avoidance; None means the parameters' values.
    """

    m: int = 0
    k: int = -1
    gamma_s: float | None = None
    gamma_a: float | None = None


def eta(rho: float, gamma_a: float, gamma_s: float) -> float:
    """η(ϱ) of (3.8): 0 for ϱ ≤ γa, (ϱ − γa)/(γs − γa) between, 1 for ϱ ≥ γs."""
    if rho <= gamma_a:
        return 0.0
    if rho >= gamma_s:
        return 1.0
    return (rho - gamma_a) / (gamma_s - gamma_a)


BAND_KEEPING_LAMBDA_MAX = 0.5 * (math.sqrt(5.0) - 1.0)
"""The largest λ of :func:`band_keeping_lambda`: λ = 1 − λ², so the band-keeping field
turns v at most 45° outwards and its tangential part is never smaller than its radial."""


def band_keeping_lambda(rho: float, gamma_a: float) -> float:
    """λ of the band-keeping field below the γa level: λ_max·(γa − ϱ)/γa, λ_max below 0.

    **Decision (chapter 3 from a sensor).**  In avoidance (3.4a) the flow settles at
    ϱ = γa, where σ = 0 and u = κv is tangent to the level set of d(x, O_k): nothing
    restores ϱ once a noisy Π (a tilted normal), a zero-order hold or a mode-0 tick
    beside the obstacle has pushed it lower, so under range noise ϱ random-walks
    downwards across repeated switches until the robot touches the obstacle.  Below
    γa the rotational vector is therefore turned outwards as the unicycle's
    band-keeping field (4.44) does, with λ rising linearly from 0 at ϱ = γa to
    λ_max = (√5 − 1)/2 at ϱ = 0 and held there below: at most 45° outwards, so the
    robot keeps going round the obstacle (a purely radial λ = 1 makes a sampled-data
    robot in thin layers bounce between ϱ ≈ 0 and γs without progressing).  At and
    above γa, λ = 0 and the law is (3.4)–(3.8) unchanged, so a map-based run, which
    never flows below γa, is the thesis's; a normal estimate tilted by up to φ < 45°
    still gives an outward drift wherever λ/√(λ² + (1 − λ²)²) > sin φ.
    """
    if rho >= gamma_a:
        return 0.0
    if rho <= 0.0:
        return BAND_KEEPING_LAMBDA_MAX
    return BAND_KEEPING_LAMBDA_MAX * (gamma_a - rho) / gamma_a


class HybridConvex2D(HybridController[ConvexState, Observation]):
    """The hybrid controller (3.4) with sets (3.14)–(3.21) and jump map (3.22)–(3.27)."""

    modes = (0, 1, -1)
    regions = REGIONS

    def __init__(self, params: Convex2DParams) -> None:
        self.params = params
        p = params
        self._ra = p.ra
        self._band = p.ra + p.gamma
        # Algorithm 2 lands anywhere in the γ-band; the map-based J_0 (3.14) in D_{ra+γs}
        self._land = p.ra + (p.gamma if p.online_gammas else p.gamma_s)
        s1, s2 = p.s
        self._s = (float(s1), float(s2))
        self._s_norm = math.hypot(s1, s2)

    # -- hybrid-system interface ---------------------------------------------------------

    def initial_state(self, x0: PointLike) -> ConvexState:
        """ξ(0, 0) has m = 0 (Algorithm 1); k is set at the first jump."""
        return ConvexState(0, -1)

    def mode_state(
        self, m: int, *, k: int = -1, hit_point: PointLike | None = None
    ) -> ConvexState:
        """(m, k): chapter 3 keeps the avoided obstacle, no hit point."""
        return ConvexState(m, k)

    def unicycle_tracking(self) -> UnicycleTracking:
        """The unicycle tracks u (3.4a) itself (§4.7.1 applied to chapter 3)."""
        return UnicycleTracking()

    def flow(self, x: NDArray[np.float64], q: ConvexState, obs: Observation) -> tuple[float, float]:
        """u(x, m) = −κσx + κ(1 − σ)v(x, m), (3.4a), with v (3.5) and σ (3.6)."""
        x1 = float(x[0])
        x2 = float(x[1])
        kappa = self.params.kappa
        m = q.m
        if m == 0:
            return (-kappa * x1, -kappa * x2)
        gamma_s = self.params.gamma_s if q.gamma_s is None else q.gamma_s
        gamma_a = self.params.gamma_a if q.gamma_a is None else q.gamma_a
        rho = obs.d - self._ra
        sigma = eta(rho, gamma_a, gamma_s)
        if rho < gamma_a:
            # v of (3.5) turned outwards: the unit field (4.44) times ‖x‖
            w1, w2 = band_keeping_vector(x1, x2, m, obs, band_keeping_lambda(rho, gamma_a))
            nx = math.hypot(x1, x2)
            v1, v2 = w1 * nx, w2 * nx
        else:
            v1, v2 = self.rotational_vector(x1, x2, m, obs)
        a = -kappa * sigma
        b = kappa * (1.0 - sigma)
        return (a * x1 + b * v1, a * x2 + b * v2)

    def in_flow_set(self, x: NDArray[np.float64], q: ConvexState, obs: Observation) -> bool:
        """ξ ∈ F: F_0 (3.15)–(3.16) for m = 0, F_m (3.17), (3.20) for m = ±1."""
        if q.m == 0:
            return self.flow_set_0(x, obs)
        return self.flow_set_m(x, q.m, obs, q.gamma_a)

    def in_jump_set(self, x: NDArray[np.float64], q: ConvexState, obs: Observation) -> bool:
        """ξ ∈ J: J_0 (3.14), (3.16) for m = 0, J_m (3.19)–(3.20) for m = ±1."""
        if q.m == 0:
            return self.jump_set_0(x, obs)
        return self.jump_set_m(x, q.m, obs, q.gamma_a)

    def jump(self, x: NDArray[np.float64], q: ConvexState, obs: Observation) -> ConvexState:
        """(m, k)⁺ = (L(x, m), K(ξ)), (3.22), (3.27); with on-line layers also γs, γa."""
        if q.m == 0:
            m = self.mode_selection(float(x[0]), float(x[1]))
            if not self.params.online_gammas:
                return ConvexState(m, obs.k)
            gamma_s = self.online_gamma_s(obs)
            return ConvexState(m, obs.k, gamma_s, self.params.p * gamma_s)
        return ConvexState(0, q.k)

    def online_gamma_s(self, obs: Observation) -> float:
        """γs = d(x, O_W) − ra at the switch (Algorithm 1, step 7).

        Kept at least γ/10: a switch detected at ϱ ≤ 0 (a late tick) would otherwise give
        γs ≤ 0, where η ≡ 1 and the robot would never turn.
        """
        return min(max(obs.d - self._ra, 0.1 * self.params.gamma), self.params.gamma)

    # -- the thesis's objects ------------------------------------------------------------

    def rotational_vector(
        self, x1: float, x2: float, m: int, obs: Observation
    ) -> tuple[float, float]:
        """Rotational vector v(x, m) = ν_m((x − Π)/‖x − Π‖)·‖x‖, (3.5)."""
        n1 = x1 - obs.px
        n2 = x2 - obs.py
        nn = math.hypot(n1, n2)
        if nn == 0.0 or not math.isfinite(nn):
            return (0.0, 0.0)
        scale = math.hypot(x1, x2) / nn
        return (m * n2 * scale, -m * n1 * scale)

    def mode_selection(self, x1: float, x2: float) -> int:
        """M(x) of (3.23): −1 if xᵀs < 0, +1 if xᵀs > 0, +1 on the tie (SPEC §1)."""
        s1, s2 = self._s
        xs = x1 * s1 + x2 * s2
        if abs(xs) <= TIE_TOLERANCE * math.hypot(x1, x2) * self._s_norm:
            return 1
        return -1 if xs < 0.0 else 1

    def in_band(self, obs: Observation) -> bool:
        """x ∈ N_γ(D_ra(O_k)), extended below ϱ = 0 (SPEC §5)."""
        return obs.k >= 0 and obs.d <= self._band

    @staticmethod
    def _normal_terms(x1: float, x2: float, obs: Observation) -> tuple[float, float]:
        """xᵀ(x − Π) and x × (x − Π) (the cosine and sine parts of ψ(x, x − Π))."""
        n1 = x1 - obs.px
        n2 = x2 - obs.py
        return (x1 * n1 + x2 * n2, x1 * n2 - x2 * n1)

    def back_region(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_b (3.9): in the band and xᵀ(x − Π(x, O_k)) ≤ 0."""
        if not self.in_band(obs):
            return False
        dot, _ = self._normal_terms(float(x[0]), float(x[1]), obs)
        return dot <= 0.0

    def back_region_certain(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_b as the avoidance mode leaves it: xᵀ(x − Π) ≤ −tilt·‖x‖‖x − Π‖.

        **Decision (chapter 3 from a sensor).**  With a noisy Π the sign of xᵀ(x − Π)
        is unknown near the gate G_m, and a false "back region" there sends the robot
        to move-to-target while the obstacle still blocks its way: it re-lands at once
        with the direction M(x), which flips when x has crossed the line xᵀs = 0, and
        can then go back and forth between two gates for ever (measured: 1 run in
        1,500, 75 jumps, timeout).  The exit through R_b therefore waits until x is
        in R_b for every normal within the observation's tilt bound φ (sin φ =
        ``obs.tilt``, :func:`~hybridnav.perception.scan2d.normal_tilt`), i.e. φ past
        the gate.  From a map the tilt is 0 and this is R_b of (3.9).
        """
        if not self.in_band(obs):
            return False
        x1 = float(x[0])
        x2 = float(x[1])
        dot, _ = self._normal_terms(x1, x2, obs)
        if obs.tilt == 0.0:
            return dot <= 0.0
        return dot <= -obs.tilt * math.hypot(x1, x2) * math.hypot(x1 - obs.px, x2 - obs.py)

    def front_region(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """R_f (3.11): in the band and Ls(x, 0) meets int D_ra(O_k) — open: d(Ls) < ra."""
        return self.in_band(obs) and obs.seg_d < self._ra

    def front_region_closure(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """The closure of R_f used in (3.14): d(Ls(x, 0), O_k) ≤ ra and xᵀ(x − Π) ≥ 0."""
        if not self.in_band(obs) or obs.seg_d > self._ra:
            return False
        dot, _ = self._normal_terms(float(x[0]), float(x[1]), obs)
        return dot >= 0.0

    def extended_front(
        self, x: NDArray[np.float64], obs: Observation, gamma_a: float | None = None
    ) -> bool:
        """ER_f (3.18): in the band and Ls(x, 0) meets int D_{ra+γa}(O_k)."""
        ga = self.params.gamma_a if gamma_a is None else gamma_a
        return self.in_band(obs) and obs.seg_d < self._ra + ga

    def side_region(self, x: NDArray[np.float64], m: int, obs: Observation) -> bool:
        """R_m (3.12): neither back nor front, ψ(x, x − Π) ∈ [−π/2, 0] (m = 1) or [0, π/2].

        Outside R_b, xᵀ(x − Π) > 0, so the angle condition is the sign of the cross
        product x × (x − Π): ≤ 0 for R_1, ≥ 0 for R_{−1}.
        """
        if not self.in_band(obs) or obs.seg_d < self._ra:
            return False
        dot, cross = self._normal_terms(float(x[0]), float(x[1]), obs)
        if dot <= 0.0:
            return False
        return cross <= 0.0 if m == 1 else cross >= 0.0

    def gate(self, x: NDArray[np.float64], m: int, obs: Observation, tol: float = 1e-9) -> bool:
        """G_m (3.10): in the band and ψ(x, x − Π) = −mπ/2 (to a relative tolerance)."""
        if not self.in_band(obs):
            return False
        dot, cross = self._normal_terms(float(x[0]), float(x[1]), obs)
        scale = math.hypot(x[0], x[1]) * math.hypot(x[0] - obs.px, x[1] - obs.py)
        return abs(dot) <= tol * scale and cross * m < 0.0

    def region(self, x: NDArray[np.float64], obs: Observation) -> str:
        """Which of the regions of Fig. 3.2 holds x: one of :data:`REGIONS`.

        Back and front are disjoint for convex obstacles; a point on R_1 ∩ R_{−1}
        (ψ = 0) is reported as ``side_1``.
        """
        if not self.in_band(obs):
            return "outside"
        if self.back_region(x, obs):
            return "back"
        if self.front_region(x, obs):
            return "front"
        return "side_1" if self.side_region(x, 1, obs) else "side_-1"

    def jump_set_0(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """J_0 = ∪_i D_{ra+γs}(O_i) ∩ closure(R_f^i), (3.14), (3.16)."""
        return obs.d <= self._land and self.front_region_closure(x, obs)

    def flow_set_0(self, x: NDArray[np.float64], obs: Observation) -> bool:
        """F_0 = ∩_i (W_ra ∖ int D_{ra+γs}(O_i)) ∪ R_{−1}^i ∪ R_1^i ∪ R_b^i, (3.15)–(3.16)."""
        if obs.k < 0 or obs.d >= self._land:
            return True
        return (
            self.back_region(x, obs)
            or self.side_region(x, 1, obs)
            or self.side_region(x, -1, obs)
        )

    def jump_set_m(
        self, x: NDArray[np.float64], m: int, obs: Observation, gamma_a: float | None = None
    ) -> bool:
        """J_m = ∩_i (W_ra ∖ int D_{ra+γ}(O_i)) ∪ R_b^i ∪ (R_{−m}^i ∖ ER_f^i), (3.19)–(3.20)."""
        if obs.k < 0 or obs.d >= self._band:
            return True
        if self.back_region_certain(x, obs):
            return True
        return self.side_region(x, -m, obs) and not self.extended_front(x, obs, gamma_a)

    def flow_set_m(
        self, x: NDArray[np.float64], m: int, obs: Observation, gamma_a: float | None = None
    ) -> bool:
        """F_m = ∪_i (R_m^i ∪ ER_f^i) ∖ R_b^i, (3.17), (3.20) (R_b as
        :meth:`back_region_certain` decides it)."""
        if not self.in_band(obs) or self.back_region_certain(x, obs):
            return False
        if obs.tilt != 0.0 and self.back_region(x, obs):
            return True  # within the tilt of the gate: keep avoiding
        return self.side_region(x, m, obs) or self.extended_front(x, obs, gamma_a)


def solver_config(params: Convex2DParams, t_max: float, dt: float) -> SolverConfig:
    """Solver settings for the chapter-3 controller.

    The displacement per step is capped at γa/4, so an avoidance flow is integrated in
    steps well inside the innermost layer; the dwell time defaults to one step dt.
    """
    dwell = dt if params.dwell_time is None else params.dwell_time
    return SolverConfig(
        t_max=t_max,
        dt=dt,
        max_displacement=0.25 * params.gamma_a,
        dwell_time=dwell,
        max_consecutive_jumps=MAX_CONSECUTIVE_JUMPS,
        max_jumps=params.max_jumps,
        event_tolerance=1e-6 * params.gamma_a,
    )


# -- parameters from the world: the thesis's rules ----------------------------------------


KEYS = check_unique(
    "hybrid_convex_2d",
    (
        Key(
            "safety_margin",
            "rs",
            "positive",
            default="min(0.1, r̄s/5)",
            rule="0 < rs < r̄s (3.1)",
            meaning="the margin kept beyond the robot's radius: ra = r + rs",
            unit="m",
        ),
        Key(
            "gamma",
            "γ",
            "positive",
            default="min((r̄s − rs)/2, max(2ra, 0.5))"
            + UNICYCLE_LAYERS,
            rule="0 < γ < r̄s − rs",
            meaning="the width of the band round D_ra(O_i) where avoidance may run (§3.3.2)",
            unit="m",
        ),
        Key(
            "gamma_s",
            "γs",
            "positive",
            default="γ/2"
            + UNICYCLE_LAYERS,
            rule="0 < γs < γ",
            meaning="the landing layer: move-to-target jumps to avoidance within ra + γs",
            unit="m",
        ),
        Key(
            "gamma_a",
            "γa",
            "positive",
            default="γs/2",
            rule="0 < γa < γs",
            meaning="the inner layer: at ϱ = γa avoidance is purely tangent (3.4a)",
            unit="m",
        ),
        Key(
            "kappa",
            "κ",
            "positive",
            default="0.2",
            rule="κ > 0",
            meaning="the gain of u = −κx and of the rotational vector",
            unit="1/s",
        ),
        Key(
            "s",
            "s (3.23)",
            "vector",
            default="per start: s = ν₋₁(x(0)/‖x(0)‖), which puts x(0) on the half-line "
            "L≥(0, ν₁(s)) (Algorithm 1)",
            rule="a 2-vector, not `[0, 0]`",
            meaning="the vector whose half-line fixes the direction M(x) of avoidance",
        ),
        DWELL_TIME,
        MAX_JUMPS,
        Key(
            "online_gammas",
            "Algorithm 1, steps 7–8",
            "flag",
            default="`true` with `sensing.type: lidar` and no noise, else `false`",
            rule="`true`: land anywhere in the γ-band (Algorithm 2) and set γs = d − ra, "
            "γa = p·γs at each switch. Refused with range noise: the layers must then be "
            "fixed and wider than 2σ (§3.6)",
            meaning="the layers set at each landing from the measured distance",
        ),
        Key(
            "p",
            "p (Algorithm 1)",
            "positive",
            default="0.5",
            rule="0 < p < 1: γa = p·γs with `online_gammas`",
            meaning="the fraction of γs that γa takes with on-line layers",
        ),
    ),
)
"""The scenario keys of ``type: hybrid_convex_2d`` (besides ``type``), declared once."""

CONTROLLER_KEYS = key_names(KEYS)
"""Their names."""


def check_world(world: World, radius: float) -> None:
    """Assumption 3.1, convexity and d(0, O_W) > r; raises ParameterError naming the rule."""
    for i, o in enumerate(world.obstacles):
        if not o.is_convex:
            raise ParameterError(
                f"obstacles[{i}]",
                f"{obstacle_label(i)} is not convex; hybrid_convex_2d (chapter 3) needs "
                "convex obstacles (use hybrid_nonconvex_2d)",
            )
    if world.workspace is not None and not world.workspace.is_convex:
        raise ParameterError(
            "workspace", "a bounded workspace must be convex for hybrid_convex_2d (SPEC §1)"
        )
    check_separation(world, radius, "Assumption 3.1")
    d0 = world.target_clearance
    if d0 <= radius:
        raise ParameterError(
            "target",
            f"the target must be farther than r = {radius:.6g} from every obstacle, "
            f"d(0, O_W) = {d0:.6g}",
        )


def params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> Convex2DParams:
    """Every parameter of the chapter-3 controller for one start, checked (§3.3 summary).

    ``world`` and ``start`` are in the target frame.  Defaults: rs = min(0.1, r̄s/5);
    γ = min((r̄s − rs)/2, max(2ra, 0.5)); γs = γ/2; γa = γs/2; κ = 0.2 (the thesis's
    value in all chapter-3 simulations); s = ν_{−1}(x(0)/‖x(0)‖).  Raises
    :class:`ParameterError` naming the key and the rule that failed.
    """
    unknown = set(overrides) - CONTROLLER_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise ParameterError(
            key, f"unknown key for hybrid_convex_2d; known: {', '.join(sorted(CONTROLLER_KEYS))}"
        )
    if not math.isfinite(radius) or radius < 0.0:
        raise ParameterError("robot.radius", f"must be ≥ 0, got {radius!r}")
    check_world(world, radius)
    rs_bar = world.rs_bar(radius)

    rs = (
        default_safety_margin(rs_bar)
        if safety_margin is None
        else finite_positive("safety_margin", safety_margin)
    )
    if not rs < rs_bar:
        raise ParameterError(
            "safety_margin",
            f"rs = {rs:.6g} must lie in (0, r̄s) with r̄s = min(r̄/2 − r, d(0, O_W) − r) "
            f"= {rs_bar:.6g} (3.1)",
        )
    ra = radius + rs
    hi = rs_bar - rs
    if "gamma" in overrides:
        gamma = finite_positive("gamma", overrides["gamma"])
    else:
        gamma = default_gamma(rs_bar, rs, ra)
    if not gamma < hi:
        raise ParameterError(
            "gamma", f"γ = {gamma:.6g} must lie in (0, r̄s − rs) = (0, {hi:.6g}) (§3.3.2)"
        )
    gamma_s = (
        finite_positive("gamma_s", overrides["gamma_s"])
        if "gamma_s" in overrides
        else 0.5 * gamma
    )
    if not gamma_s < gamma:
        raise ParameterError("gamma_s", f"γs = {gamma_s:.6g} must lie in (0, γ = {gamma:.6g})")
    gamma_a = (
        finite_positive("gamma_a", overrides["gamma_a"])
        if "gamma_a" in overrides
        else 0.5 * gamma_s
    )
    if not gamma_a < gamma_s:
        raise ParameterError(
            "gamma_a", f"γa = {gamma_a:.6g} must lie in (0, γs = {gamma_s:.6g})"
        )
    kappa = finite_positive("kappa", overrides["kappa"]) if "kappa" in overrides else 0.2

    x0 = (float(start[0]), float(start[1]))
    if "s" in overrides:
        sv = overrides["s"]
        try:
            s = (float(sv[0]), float(sv[1]))
            if len(sv) != 2:
                raise ValueError
        except (TypeError, ValueError, IndexError):
            raise ParameterError("s", f"must be a 2-vector, got {sv!r}") from None
        if not (math.isfinite(s[0]) and math.isfinite(s[1])) or math.hypot(*s) == 0.0:
            raise ParameterError("s", "must be a finite non-zero vector (3.23)")
    else:
        s = default_s(x0)

    dwell, max_jumps = jump_settings(overrides)

    online = overrides.get("online_gammas", False)
    if not isinstance(online, bool):
        raise ParameterError("online_gammas", f"must be true or false, got {online!r}")
    p_frac = 0.5
    if "p" in overrides:
        p_frac = finite_positive("p", overrides["p"])
        if not p_frac < 1.0:
            raise ParameterError("p", f"γa = p·γs needs p ∈ (0, 1), got {p_frac!r}")

    check_start(world, ra, x0)
    return Convex2DParams(
        r=radius,
        rs=rs,
        gamma=gamma,
        gamma_s=gamma_s,
        gamma_a=gamma_a,
        kappa=kappa,
        s=s,
        dwell_time=dwell,
        max_jumps=max_jumps,
        online_gammas=online,
        p=p_frac,
    )


def worst_case_speed(
    params: Convex2DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    max_speed: float | None,
) -> float:
    """An upper bound on ‖u‖ over any run from these starts.

    ‖u‖ ≤ κ‖x‖ in every mode (v has norm ‖x‖ and u blends −κx and κv), and ‖x‖ stays
    below R = max‖x(0)‖ + the largest obstacle diameter + 2(ra + γ): move-to-target
    decreases ‖x‖ and one avoidance phase can add at most a trip round one obstacle's
    band.  ``max_speed`` bounds it further.
    """
    diam = 0.0
    for o in world.obstacles:
        b = o.bounds
        diam = max(diam, math.hypot(b[2] - b[0], b[3] - b[1]))
    radius = max((math.hypot(s[0], s[1]) for s in starts), default=0.0)
    v = params.kappa * (radius + diam + 2.0 * (params.ra + params.gamma))
    return v if max_speed is None else min(v, max_speed)


def sampled_data_check(
    params: Convex2DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """Refuse a control period in which the robot could cross a layer (SPEC §5).

    With u held for T = 1/control_rate the robot moves up to v·T per tick; the sets are
    only meaningful when that is below γa (safety in avoidance) and below γs − γa (the
    landing layer is not jumped over).  With on-line layers the nominal γs is γ − v·T
    (the switch happens within one tick of entering the band) and γa = p·γs.
    """
    v = worst_case_speed(params, world, starts, max_speed)
    step = v / control_rate
    if params.online_gammas:
        gamma_s = params.gamma - step
        gamma_a = params.p * gamma_s
    else:
        gamma_s, gamma_a = params.gamma_s, params.gamma_a
    limit = min(gamma_a, gamma_s - gamma_a)
    if not step < limit:
        need_rate = v / limit if limit > 0 else math.inf
        raise ParameterError(
            "simulation.control_rate",
            f"the robot can move up to {step:.3g} m per control period (speed bound "
            f"{v:.3g} m/s at {control_rate:g} Hz), not below min(γa, γs − γa) = "
            f"{limit:.3g} m: raise control_rate above {need_rate:.3g} Hz or set "
            f"robot.max_speed below {limit * control_rate:.3g} m/s",
        )


def sensing_defaults(sensing_type: str, noise_std: float) -> dict[str, Any]:
    """Controller keys a sensing type implies (a file's own keys take precedence).

    From a noiseless scan, Algorithm 1's on-line layers: γs = d − ra and γa = p·γs at each
    switch.  With range noise they are not used: a switch is detected at the band's
    edge, so the on-line γs is ≈ γ and γ − γs falls below the noise, and a switch deep
    in the band (a re-entry right after a noisy exit) shrinks γs and γa further — the
    fixed layers, checked by :func:`noise_check`, keep §3.6's rule instead.
    """
    if sensing_type == "lidar":
        return {"online_gammas": noise_std == 0.0}
    return {}


NOISE_FACTOR = 2.0
"""The layers must exceed NOISE_FACTOR·σ of the range noise (§3.6)."""


def noise_check(params: Convex2DParams, noise_std: float) -> None:
    """§3.6: with range noise ±δ, γ − γs > δ and γa > δ; δ is taken as 2σ."""
    if noise_std <= 0.0:
        return
    delta = NOISE_FACTOR * noise_std
    if params.online_gammas:
        raise ParameterError(
            "online_gammas",
            "on-line layers (Algorithm 1) put γs at the band's edge, so γ − γs cannot "
            f"exceed the noise δ = 2σ = {delta:.3g}; use fixed layers (online_gammas: false)",
        )
    if not params.gamma_a > delta:
        raise ParameterError(
            "gamma_a",
            f"γa = {params.gamma_a:.3g} must exceed the range noise δ = 2σ = {delta:.3g} (§3.6)",
        )
    if not params.gamma - params.gamma_s > delta:
        raise ParameterError(
            "gamma_s",
            f"γ − γs = {params.gamma - params.gamma_s:.3g} must exceed the range noise "
            f"δ = 2σ = {delta:.3g} (§3.6)",
        )


def check_start(world: World, ra: float, x0: Sequence[float]) -> None:
    """x(0, 0) ∈ W_ra: at least ra from every obstacle and from O_0 (Algorithm 1)."""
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


def check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints: r̄, r̄s, the admissible ranges and the chosen values."""
    per_start = [params_for_start(world, radius, safety_margin, overrides, s) for s in starts]
    dq = derived_quantities(world, radius)
    p = per_start[0]
    i, j, dist = dq.closest_pair
    return {
        "controller": "hybrid_convex_2d",
        "obstacles": len(world.obstacles),
        "bounded_workspace": world.workspace is not None,
        "r": radius,
        "r_bar": dq.r_bar,
        "closest_pair": [obstacle_label(i), obstacle_label(j), dist] if j >= 0 else None,
        "target_clearance": dq.target_clearance,
        "rs_bar": dq.rs_bar,
        "ranges": {
            "safety_margin": [0.0, dq.rs_bar],
            "gamma": [0.0, dq.rs_bar - p.rs],
            "gamma_s": [0.0, p.gamma],
            "gamma_a": [0.0, p.gamma_s],
            "kappa": [0.0, math.inf],
        },
        "values": {
            "safety_margin": p.rs,
            "ra": p.ra,
            "gamma": p.gamma,
            "gamma_s": p.gamma_s,
            "gamma_a": p.gamma_a,
            "kappa": p.kappa,
            "dwell_time": (
                p.dwell_time if p.dwell_time is not None else "one step (simulation.dt)"
            ),
            "max_jumps": p.max_jumps,
        },
        "s": [list(q.s) for q in per_start],
    }


FAMILY = ControllerFamily(
    name="hybrid_convex_2d",
    dimension=2,
    params_for_start=params_for_start,
    check_report=check_report,
    make_controller=HybridConvex2D,
    solver_config=solver_config,
    sampled_data_check=sampled_data_check,
    sensing_defaults=sensing_defaults,
    noise_check=noise_check,
    keys=KEYS,
    unicycle=True,
    summary="chapter 3: convex obstacles in the plane (Algorithms 1–2)",
    figures="hybridnav.viz.figures:write_run_figures_convex2d",
    compiled_law="hybridnav.control._convex2d_law:compiled_law",
)
"""``controller.type: hybrid_convex_2d`` (entry point ``hybridnav.controllers``)."""
