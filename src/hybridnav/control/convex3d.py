"""Chapter 5: hybrid feedback for 3D worlds with convex obstacles, and its sphere variant.

The controller is the hybrid system (5.25) with state ξ = (x, h, a, m, s): x the robot's
centre (target at the origin), h the hit point, a ∈ S² the normal of the plane P(h, a)
the robot is confined to while it avoids an obstacle, m ∈ {0, 1} the mode indicator
(0 move-to-target, 1 obstacle avoidance) and s the counter of (5.5b) that makes a state
initialised in m = 1 jump at once (Remark 5.2).

Every set is decided from one :class:`~hybridnav.perception.base.Observation3D` at x:
the nearest obstacle O_k among O_1..O_b with d(x, O_k), Π(x, O_k) and d(Ls(x, 0), O_k),
and d(x, O_0) for the complement of a bounded workspace.  As in chapter 3, only the
nearest obstacle matters: γ < r̄s − rs makes the dilations D_{ra+γ}(O_i), i ∈ {0..b},
pairwise disjoint (Remark 5.3), so at most one band N_γ(D_ra(O_i)) contains x and the
unions over i in (5.10), (5.12), (5.13), (5.15) and (5.17) reduce to that obstacle's
terms.  O_0 never lands: W is convex, so for x ∈ W_ra the segment Ls(x, 0) stays in W_ra
and R_l^0 (5.9) is empty; its band belongs to R_e and to J_1 (5.15), never to F_1
(Remark 5.1).

Decisions where the thesis is ambiguous (SPEC §3, §0, §5):

- η (5.8) ranges over [−1, 1] as its cases say; ϱ̇ = η‖P(a)xπ‖²/‖xπ‖ in avoidance, so ϱ
  moves monotonically to the level (γa + γs)/2.
- Landing is open with a margin τ (:attr:`Convex3DParams.tau`): x ∈ R_l when
  d(Ls(x, 0), O_k) < ra − τ; x counts as exit (ER^h) when d(Ls(x, 0), O_k) ≥ ra.  In the
  gap between, both modes flow (hysteresis); F_0 is read as the complement of J_0 so
  that F_0 ∪ J_0 covers W_ra with that R_l.
- Every band test is extended below ϱ = 0 (``d ≤ ra + γ`` with no lower bound), so a
  state pushed by rounding slightly inside D_ra still belongs to a set (SPEC §5).
- A(x) (5.22) = x × xπ/‖x × xπ‖; when x × xπ = 0 (to the relative tolerance
  :data:`ALIGN_TOLERANCE`) the fallback is deterministic: the unit vector ⟂ x closest
  to e_z, or to e_x when x ∥ e_z (:func:`perpendicular_axis`).
- s is the counter of (5.5b) *sampled at jumps*: the solver holds the discrete state
  during flows, so s = s0 + j here rather than s0 + t + j.  The two agree on the only
  thing s decides — the test s = s0 of (5.18) — because s = s0 holds only at
  (t, j) = (0, 0) in both (a state in m = 1 with s = s0 is outside F_1 and jumps before
  it can flow).  s0 = :data:`S0`.
- The sphere variant (§5.5) uses v_s = R(a)P(a)xπ, equal to (5.27) on the plane through
  the sphere's centre and robust off it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba.extending import register_jitable
from numpy.typing import NDArray

from hybridnav.control.base import HybridController, PointLike
from hybridnav.control.common import (
    DWELL_TIME,
    MAX_CONSECUTIVE_JUMPS,
    MAX_JUMPS,
    check_separation,
    default_gamma,
    default_safety_margin,
    derived_quantities,
    finite_positive,
    jump_settings,
)
from hybridnav.control.family import ControllerFamily
from hybridnav.control.keys import Key, check_unique, key_names
from hybridnav.errors import ParameterError
from hybridnav.geometry import Sphere
from hybridnav.hybrid.solver import SolverConfig
from hybridnav.perception.base import Observation3D
from hybridnav.world import World, obstacle_label

Vec3 = tuple[float, float, float]

S0 = 0.0
"""s(0, 0): the initial value of the counter s of (5.5b); J_s of (5.18) is s = S0."""

ALIGN_TOLERANCE = 1e-12
"""‖x × xπ‖ ≤ ALIGN_TOLERANCE·‖x‖‖xπ‖ counts as x × xπ = 0 in A(x) (5.22)."""

REFERENCE_AXIS: Vec3 = (0.0, 0.0, 1.0)
"""The fixed axis of the fallback of A(x): a = the unit vector ⟂ x closest to it."""

SECOND_AXIS: Vec3 = (1.0, 0.0, 0.0)
"""The fallback's axis when x is parallel to :data:`REFERENCE_AXIS`."""

LANDING_MARGIN_REL = 1e-6
"""Default landing margin τ = LANDING_MARGIN_REL·(ra + γ) (SPEC §0)."""


DEFAULT_KAPPA = 0.5
"""κs = κr = 0.5: the gains of the thesis's sphere-world simulation (Fig. 5.6)."""


# -- the thesis's linear algebra -----------------------------------------------------------
# (register_jitable: plain Python here, and compiled as they are by the episode kernel's
# chapter-5 law, control/_convex3d_law.py)


@register_jitable
def cross(p: Sequence[float], q: Sequence[float]) -> Vec3:
    """p × q."""
    return (
        p[1] * q[2] - p[2] * q[1],
        p[2] * q[0] - p[0] * q[2],
        p[0] * q[1] - p[1] * q[0],
    )


def skew(a: Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
    """a×, the skew-symmetric matrix with (a×)p = a × p, (2.1)."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]], dtype=float)


def rotation_matrix(a: Sequence[float], theta: float = math.pi / 2) -> NDArray[np.float64]:
    """R(θ, a) = I + sin θ a× + (1 − cos θ)(a×)²; R(a) = R(π/2, a) = aaᵀ + a× (§5.3.1)."""
    av = np.asarray(a, dtype=float)
    ax = skew(av)
    if theta == math.pi / 2:
        return np.outer(av, av) + ax
    return np.eye(3) + math.sin(theta) * ax + (1.0 - math.cos(theta)) * (ax @ ax)


def projection_matrix(a: Sequence[float]) -> NDArray[np.float64]:
    """P(a) = I − aaᵀ/‖a‖², the projection onto the plane ⟂ a, (5.7)."""
    av = np.asarray(a, dtype=float)
    return np.eye(3) - np.outer(av, av) / float(av @ av)


@register_jitable
def project(a: Sequence[float], p: Sequence[float]) -> Vec3:
    """P(a)p = p − a(aᵀp)/‖a‖², (5.7), without building the matrix."""
    c = (a[0] * p[0] + a[1] * p[1] + a[2] * p[2]) / (a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return (p[0] - c * a[0], p[1] - c * a[1], p[2] - c * a[2])


@register_jitable
def rotate(a: Sequence[float], p: Sequence[float]) -> Vec3:
    """R(a)p = a(aᵀp) + a × p: p rotated by π/2 about the unit vector a (§5.3.1)."""
    c = a[0] * p[0] + a[1] * p[1] + a[2] * p[2]
    w = cross(a, p)
    return (c * a[0] + w[0], c * a[1] + w[1], c * a[2] + w[2])


@register_jitable
def eta(rho: float, gamma_a: float, gamma_s: float) -> float:
    """η of (5.8) on ϱ = d(x, O_W) − ra, with values in [−1, 1] (SPEC §3).

    −1 for ϱ ≥ γs, 1 − (ϱ − γa)/(0.5(γs − γa)) for γa ≤ ϱ ≤ γs, 1 for ϱ ≤ γa.
    """
    if rho >= gamma_s:
        return -1.0
    if rho <= gamma_a:
        return 1.0
    return 1.0 - (rho - gamma_a) / (0.5 * (gamma_s - gamma_a))


@register_jitable
def perpendicular_axis(x: Sequence[float]) -> Vec3:
    """A unit vector of P⊥(x) (5.23), deterministically: the one closest to e_z.

    That is the normalised projection of :data:`REFERENCE_AXIS` onto the plane ⟂ x; when
    x is (nearly) parallel to it, the projection of :data:`SECOND_AXIS` instead; any unit
    vector for x = 0.
    """
    nx = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    if nx == 0.0:
        return REFERENCE_AXIS
    u = (x[0] / nx, x[1] / nx, x[2] / nx)
    for e in (REFERENCE_AXIS, SECOND_AXIS):
        q = project(u, e)
        nq = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2])
        if nq > 1e-6:
            return (q[0] / nq + 0.0, q[1] / nq + 0.0, q[2] / nq + 0.0)
    raise AssertionError("unreachable: x cannot be parallel to two orthogonal axes")


@register_jitable
def avoidance_axis(x: Sequence[float], x_pi: Sequence[float]) -> Vec3:
    """A(x) of (5.22): x × xπ/‖x × xπ‖, or :func:`perpendicular_axis` when x × xπ = 0.

    The orientation x × xπ (not xπ × x) makes the rotation R(a) turn the robot towards
    the target first; flipped, Theorem 5.2 (iv) fails (SPEC §3).
    """
    c = cross(x, x_pi)
    nc = math.sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
    nx = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    npi = math.sqrt(x_pi[0] * x_pi[0] + x_pi[1] * x_pi[1] + x_pi[2] * x_pi[2])
    if nc <= ALIGN_TOLERANCE * nx * npi or nc == 0.0:
        return perpendicular_axis(x)
    return (c[0] / nc, c[1] / nc, c[2] / nc)


# -- parameters and discrete state ----------------------------------------------------------


@dataclass(frozen=True)
class Convex3DParams:
    """Parameters of the chapter-5 controller, all checked against the world.

    r: robot radius; rs: safety margin; γ > γs > γa > 0: the widths of the layers around
    D_ra(O_i) ((5.8), (5.12), (5.15)); ε: the progress ‖h‖ − ‖x‖ required to leave
    avoidance (5.16); κs, κr: the gains of (5.5a).
    """

    r: float
    rs: float
    gamma: float
    gamma_s: float
    gamma_a: float
    epsilon: float
    kappa_s: float
    kappa_r: float
    dwell_time: float | None = None
    """τ between consecutive jumps (as Remark 3.2); None: one integration step."""
    max_jumps: int = 10_000
    """A run with more jumps than this ends with status ``zeno``."""
    landing_margin: float | None = None
    """τ of the open landing test (SPEC §0); None: LANDING_MARGIN_REL·(ra + γ)."""

    @property
    def ra(self) -> float:
        """ra = r + rs: the radius the robot's centre keeps from every obstacle."""
        return self.r + self.rs

    @property
    def tau(self) -> float:
        """The landing margin τ: land when d(Ls(x, 0), O_k) < ra − τ (SPEC §0)."""
        if self.landing_margin is not None:
            return self.landing_margin
        return LANDING_MARGIN_REL * (self.ra + self.gamma)


@dataclass(frozen=True)
class State3D:
    """Discrete state (m, h, a, s) of (5.25): mode, hit point, plane normal, counter."""

    m: int = 0
    h: Vec3 = (0.0, 0.0, 0.0)
    """The hit point: x where the robot last switched to obstacle avoidance (5.21)."""
    a: Vec3 = REFERENCE_AXIS
    """The unit normal of the plane P(h, a) of the current avoidance phase (5.22)."""
    s: float = S0
    """The counter of (5.5b), incremented at every jump (see the module docstring)."""

    @property
    def hit_point(self) -> Vec3:
        """h, under its thesis name."""
        return self.h


# -- the controller ---------------------------------------------------------------------------


class HybridConvex3D(HybridController[State3D, Observation3D]):
    """The hybrid controller (5.5) with sets (5.9)–(5.19) and update law (5.20)–(5.24)."""

    dimension = 3
    modes = (0, 1)
    max_consecutive_jumps = MAX_CONSECUTIVE_JUMPS

    def __init__(self, params: Convex3DParams) -> None:
        self.params = params
        p = params
        self._ra = p.ra
        self._band = p.ra + p.gamma
        self._land = p.ra + p.gamma_s
        self._land_seg = p.ra - p.tau
        self._eps = p.epsilon
        self._ks = p.kappa_s
        self._kr = p.kappa_r
        self._ga = p.gamma_a
        self._gs = p.gamma_s

    # -- hybrid-system interface ---------------------------------------------------------

    def initial_state(self, x0: PointLike) -> State3D:
        """ξ(0, 0): m = 0, h = x(0) ∈ W_ra, a ∈ P⊥(x(0)), s = s0."""
        return self.mode_state(0, hit_point=x0)

    def mode_state(
        self, m: int, *, k: int = -1, hit_point: PointLike | None = None
    ) -> State3D:
        """(m, h, a, s0) with a ∈ P⊥(h) (h = 0 and the reference axis when none is given).

        With m = 1 the state lies in J_s (5.18) and jumps to m = 0 at once (Remark 5.2).
        """
        if m not in (0, 1):
            raise ValueError(f"m must be 0 or 1, got {m!r}")
        if hit_point is None:
            return State3D(m, (0.0, 0.0, 0.0), REFERENCE_AXIS, S0)
        h = (float(hit_point[0]), float(hit_point[1]), float(hit_point[2]))
        return State3D(m, h, perpendicular_axis(h), S0)

    def hit_point(self, q: State3D) -> Vec3:
        """h of (5.5b)."""
        return q.h

    def flow(self, x: NDArray[np.float64], q: State3D, obs: Observation3D) -> Vec3:
        """u(ξ) = −κs(1 − m)x + κr m v(x, a), (5.5a)."""
        if q.m == 0:
            ks = self._ks
            return (-ks * float(x[0]), -ks * float(x[1]), -ks * float(x[2]))
        v = self.avoidance_vector(x, q.a, obs)
        kr = self._kr
        return (kr * v[0], kr * v[1], kr * v[2])

    def in_flow_set(self, x: NDArray[np.float64], q: State3D, obs: Observation3D) -> bool:
        """ξ ∈ F (5.19): F_0 (5.13)–(5.14) for m = 0, F_1 (5.17)–(5.18) for m = 1."""
        if q.m == 0:
            return self.flow_set_0(x, obs)
        return q.s != S0 and self.flow_set_1(x, q.h, obs)

    def in_jump_set(self, x: NDArray[np.float64], q: State3D, obs: Observation3D) -> bool:
        """ξ ∈ J (5.19): J_0 (5.12), (5.14) for m = 0, J_1 = J_x ∪ J_s (5.15), (5.18)."""
        if q.m == 0:
            return self.jump_set_0(x, obs)
        return q.s == S0 or self.jump_set_1(x, q.h, obs)

    def jump(self, x: NDArray[np.float64], q: State3D, obs: Observation3D) -> State3D:
        """ξ⁺ = L(ξ), (5.20): L_0 (5.21) from m = 0, L_1 (5.24) from m = 1."""
        if q.m == 0:
            h = (float(x[0]), float(x[1]), float(x[2]))
            x_pi = (h[0] - obs.px, h[1] - obs.py, h[2] - obs.pz)
            return State3D(1, h, avoidance_axis(h, x_pi), q.s + 1.0)
        return State3D(0, q.h, q.a, q.s + 1.0)

    # -- the thesis's objects ------------------------------------------------------------

    def avoidance_vector(
        self, x: NDArray[np.float64], a: Sequence[float], obs: Observation3D
    ) -> Vec3:
        """v(x, a) = [η(x)I + (1 − |η(x)|)R(a)] P(a) xπ, (5.6), xπ = x − Π(x, O_W).

        Π is that of the nearest obstacle O_k: F_1 excludes the band of O_0 (5.17).
        """
        if obs.k < 0:
            return (0.0, 0.0, 0.0)
        # w = P(a)xπ (5.7), then R(a)w = a(aᵀw) + a × w, written out (hot path)
        p1 = float(x[0]) - obs.px
        p2 = float(x[1]) - obs.py
        p3 = float(x[2]) - obs.pz
        a1, a2, a3 = a
        c = (a1 * p1 + a2 * p2 + a3 * p3) / (a1 * a1 + a2 * a2 + a3 * a3)
        w1 = p1 - c * a1
        w2 = p2 - c * a2
        w3 = p3 - c * a3
        e = eta(obs.d - self._ra, self._ga, self._gs)
        b = 1.0 - abs(e)
        aw = b * (a1 * w1 + a2 * w2 + a3 * w3)
        return (
            e * w1 + aw * a1 + b * (a2 * w3 - a3 * w2),
            e * w2 + aw * a2 + b * (a3 * w1 - a1 * w3),
            e * w3 + aw * a3 + b * (a1 * w2 - a2 * w1),
        )

    def in_band(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """x ∈ N_γ(D_ra(O_k)) for the nearest obstacle O_k ≠ O_0, extended below ϱ = 0."""
        return obs.k >= 0 and obs.d <= self._band

    def workspace_band(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """x ∈ N_γ(D_ra(O_0)): within ra + γ of the workspace boundary (5.15), (5.17)."""
        return obs.d0 <= self._band

    def landing_region(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """R_l (5.9)–(5.10): in the band and Ls(x, 0) meets int D_ra(O_k).

        Open, with the margin τ: d(Ls(x, 0), O_k) < ra − τ (SPEC §0, §3).  R_l^0 = ∅.
        """
        return obs.k >= 0 and obs.d <= self._band and obs.seg_d < self._land_seg

    def exit_region(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """R_e = N_γ(D_ra(O_W)) ∖ R_l (5.11), as the exit test: d(Ls(x, 0), O_k) ≥ ra.

        The band of O_0 belongs to R_e whole (R_l^0 = ∅).  Points with
        ra − τ ≤ d(Ls(x, 0), O_k) < ra are in neither R_l nor R_e (the hysteresis gap).
        """
        if obs.d0 <= self._band:
            return True
        return obs.k >= 0 and obs.d <= self._band and obs.seg_d >= self._ra

    def exit_with_progress(
        self, x: NDArray[np.float64], h: Sequence[float], obs: Observation3D
    ) -> bool:
        """ER^h = {x ∈ R_e : ‖h‖ − ‖x‖ ≥ ε}, (5.16)."""
        if not self.exit_region(x, obs):
            return False
        nh = math.sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2])
        nx = math.sqrt(float(x[0]) ** 2 + float(x[1]) ** 2 + float(x[2]) ** 2)
        return nh - nx >= self._eps

    def jump_set_0(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """J_0^W = N_γs(D_ra(O_W)) ∩ R_l, (5.12)."""
        return obs.d <= self._land and self.landing_region(x, obs)

    def flow_set_0(self, x: NDArray[np.float64], obs: Observation3D) -> bool:
        """F_0^W = (W ∖ int D_{ra+γs}(O_W)) ∪ R_e, (5.13), with R_e = band ∖ R_l (5.11).

        Read with the open landing region, F_0^W is everything outside int D_{ra+γs}(O_k)
        or outside R_l, so F_0^W ∪ J_0^W covers W_ra (the thesis's remark after (5.13)).
        """
        return obs.d >= self._land or not self.landing_region(x, obs)

    def jump_set_1(self, x: NDArray[np.float64], h: Sequence[float], obs: Observation3D) -> bool:
        """J_1^W = (W ∖ int D_{ra+γ}(O_W)) ∪ ER^h ∪ N_γ(D_ra(O_0)), (5.15)."""
        if min(obs.d, obs.d0) >= self._band:
            return True
        return self.workspace_band(x, obs) or self.exit_with_progress(x, h, obs)

    def flow_set_1(self, x: NDArray[np.float64], h: Sequence[float], obs: Observation3D) -> bool:
        """F_1^W = N_γ(D_ra(O_W)) ∖ (ER^h ∪ N_γ(D_ra(O_0))), (5.17)."""
        if not self.in_band(x, obs) or self.workspace_band(x, obs):
            return False
        return not self.exit_with_progress(x, h, obs)


class HybridSphere3D(HybridConvex3D):
    """The sphere-world variant (5.28)–(5.29): v replaced by v_s (5.27).

    v_s(x, a) = R(a)P(a)xπ (SPEC §3): equal to R(a)xπ (5.27) on the plane P(h, a), which
    passes through the avoided sphere's centre, and tangent to the level sets of the
    distance everywhere, so the robot keeps ϱ(h) and ‖x‖ never increases (Thm 5.2 iv).
    """

    def avoidance_vector(
        self, x: NDArray[np.float64], a: Sequence[float], obs: Observation3D
    ) -> Vec3:
        """v_s(x, a) = R(a)P(a)xπ, (5.27) with the projection of SPEC §3."""
        if obs.k < 0:
            return (0.0, 0.0, 0.0)
        x_pi = (float(x[0]) - obs.px, float(x[1]) - obs.py, float(x[2]) - obs.pz)
        return rotate(a, project(a, x_pi))


def solver_config(params: Convex3DParams, t_max: float, dt: float) -> SolverConfig:
    """Solver settings for the chapter-5 controllers.

    The displacement per step is capped at γa/4, so an avoidance flow is integrated in
    steps well inside the innermost layer N_γa and the level (γa + γs)/2 it settles on;
    the entry into a jump set is located to 1e-6·γa; the dwell time defaults to one step.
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


def worst_case_steps(
    params: Convex3DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_period: float,
    max_speed: float | None,
) -> tuple[float, float]:
    """Upper bounds (δ0, δ1) on the displacement per control period in each mode.

    m = 0: u = −κs x, and ‖x‖ ≤ R0 = max‖x(0)‖ (move-to-target decreases ‖x‖, each
    avoidance phase ends closer to the target than its hit point, (5.16)).  What matters
    is the tick that enters a landing layer N_γs(D_ra(O_i)): it starts within δ0 of
    D_{ra+γs}(O_i), whose points are at most M = max_i sup_{p∈O_i}‖p‖ + ra + γs from the
    target, so δ0 ≤ κsT·min(R0, M/(1 − κsT)).
    m = 1: ‖v‖ ≤ ‖P(a)xπ‖ ≤ ‖xπ‖ ≤ ra + γ (the two terms of (5.6) are orthogonal and
    η² + (1 − |η|)² ≤ 1), so δ1 ≤ κr(ra + γ)T.  ``max_speed`` bounds both further.
    """
    T = control_period
    # math.hypot: no overflow of the squares for far-away points (float ** 2 raises)
    r0 = max((math.hypot(*(float(v) for v in s)) for s in starts), default=0.0)
    reach = 0.0
    for o in world.obstacles:
        b = o.bounds
        corner = (max(abs(b[0]), abs(b[3])), max(abs(b[1]), abs(b[4])), max(abs(b[2]), abs(b[5])))
        reach = max(reach, math.hypot(*corner))
    m_reach = reach + params.ra + params.gamma_s
    ks_t = params.kappa_s * T
    x_max = min(r0, m_reach / (1.0 - ks_t)) if ks_t < 1.0 else r0
    v0 = params.kappa_s * x_max
    v1 = params.kappa_r * (params.ra + params.gamma)
    if max_speed is not None:
        v0, v1 = min(v0, max_speed), min(v1, max_speed)
    return v0 * T, v1 * T


def sampled_data_check(
    params: Convex3DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float,
    max_speed: float | None,
) -> None:
    """Refuse a control period in which the robot could cross a layer (SPEC §5).

    With u held for T = 1/control_rate, the tick that enters a landing layer must not
    cross it (δ0 < γs − γa, so avoidance starts at ϱ > γa), and an avoidance tick must
    stay within the innermost layer (δ1 < γa, safety); see :func:`worst_case_steps`.
    """
    d0, d1 = worst_case_steps(params, world, starts, 1.0 / control_rate, max_speed)
    for step, limit, what, gain in (
        (d0, params.gamma_s - params.gamma_a, "in move-to-target mode", "κs"),
        (d1, params.gamma_a, "in obstacle-avoidance mode", "κr"),
    ):
        if not step < limit:
            need = control_rate * step / limit
            raise ParameterError(
                "simulation.control_rate",
                f"the robot can move up to {step:.3g} m per control period {what} at "
                f"{control_rate:g} Hz, not below {limit:.3g} m "
                f"({'γs − γa' if gain == 'κs' else 'γa'}): raise control_rate above "
                f"{need:.3g} Hz, or lower robot.max_speed or {gain}",
            )


# -- parameters from the world: the thesis's rules ----------------------------------------

def check_world(world: World, radius: float, family_name: str = "hybrid_convex_3d") -> None:
    """A 3D world, Assumption 5.1 and d(0, O_W) > r; raises ParameterError naming the rule.

    Every 3D shape (sphere, box, ellipsoid, polytope = convex hull) is convex, and so is
    every bounded workspace, as §5.2 requires.
    """
    if world.dimension != 3:
        raise ParameterError(
            "dimension", f"{family_name} (chapter 5) needs a 3D world, got {world.dimension}D"
        )
    if world.obstacles or world.workspace is not None:
        check_separation(world, radius, "Assumption 5.1")
    d0 = world.target_clearance
    if not d0 > radius:
        raise ParameterError(
            "target",
            f"the target must be farther than r = {radius:.6g} from every obstacle and "
            f"from the workspace boundary, d(0, O_W) = {d0:.6g} (§5.2)",
        )


def check_sphere_world(world: World) -> None:
    """§5.5: every obstacle O_i, i ≥ 1, is a sphere B_ri(ci); ParameterError otherwise.

    The workspace is not restricted to a ball: the proof of Theorem 5.2 never uses the
    shape of O_0, whose band belongs to J_1 (avoidance never runs there, Remark 5.1).
    """
    for i, o in enumerate(world.obstacles):
        if not isinstance(o, Sphere):
            raise ParameterError(
                f"obstacles[{i}]",
                f"{obstacle_label(i)} is a {type(o).__name__}, not a sphere; "
                "hybrid_sphere_3d (§5.5) needs a sphere world (use hybrid_convex_3d)",
            )


def epsilon_bar(gamma_s: float) -> float:
    """ε̄ = γs/2 (SPEC §3): a computable bound where Lemma 5.1 gives none.

    Sufficient for the general law (5.6) from every hit point: the robot settles on the
    level ϱ* = (γa + γs)/2 in the plane P(h, a), and the point c* of that level closest to
    the target satisfies Ls(c*, 0) ∩ int D_ra(O_i) = ∅ and ‖c*‖ ≤ ‖h‖ − ϱ* (in-plane
    dilation of the convex slice D_ra(O_i) ∩ P(h, a), 1-Lipschitz distance), and
    γs/2 < ϱ*.  For hit points located on ∂D_{ra+γs} it is also SPEC's ε ≤ ϱ(h).
    """
    return 0.5 * gamma_s


def sphere_epsilon_bar(
    world: World,
    radius: float,
    rs: float,
    gamma: float,
    gamma_s: float,
    start: Sequence[float],
) -> float:
    """ε̄ for the sphere variant from this start: γs/2, or less if the start is in J_0.

    With v_s the robot keeps ϱ(h) and must exit before the point c* of its great circle
    closest to the target, so ε ≤ ‖h‖ − ‖c*‖ ≥ f + 2ϱ(h), f = √(D² − R²) − (D − R),
    D = ‖ci‖, R = ri + ra.  Hit points from flows have ϱ(h) = γs; only a start inside the
    landing layer can have ϱ(h) < γs/4, and then ε̄ = min(γs/2, f + 2ϱ(x(0))).
    """
    ra = radius + rs
    tau = LANDING_MARGIN_REL * (ra + gamma)
    k, d, *_, seg_d = world.scene.observe(float(start[0]), float(start[1]), float(start[2]))
    e = epsilon_bar(gamma_s)
    if k < 0 or d > ra + gamma_s or not seg_d < ra - tau:
        return e
    o = world.obstacles[k]
    D = float(np.linalg.norm(np.asarray(o.center, dtype=float)))
    R = float(o.radius) + ra
    f = math.sqrt(max(D * D - R * R, 0.0)) - (D - R)
    return min(e, f + 2.0 * max(d - ra, 0.0))


def _params(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
    family_name: str,
) -> Convex3DParams:
    unknown = set(overrides) - CONTROLLER_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise ParameterError(
            key, f"unknown key for {family_name}; known: {', '.join(sorted(CONTROLLER_KEYS))}"
        )
    if not math.isfinite(radius) or radius < 0.0:
        raise ParameterError("robot.radius", f"must be ≥ 0, got {radius!r}")
    if family_name == "hybrid_sphere_3d" and world.dimension == 3:
        check_sphere_world(world)
    check_world(world, radius, family_name)
    x0 = _start_vector(start)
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
            f"= {rs_bar:.6g} (5.2)",
        )
    ra = radius + rs
    hi = rs_bar - rs
    gamma = (
        finite_positive("gamma", overrides["gamma"])
        if "gamma" in overrides
        else default_gamma(rs_bar, rs, ra)
    )
    if not gamma < hi:
        raise ParameterError(
            "gamma", f"γ = {gamma:.6g} must lie in (0, r̄s − rs) = (0, {hi:.6g}) (§5.3)"
        )
    gamma_s = (
        finite_positive("gamma_s", overrides["gamma_s"]) if "gamma_s" in overrides else 0.5 * gamma
    )
    if not gamma_s < gamma:
        raise ParameterError(
            "gamma_s", f"γs = {gamma_s:.6g} must lie in (0, γ = {gamma:.6g}) (5.12)"
        )
    gamma_a = (
        finite_positive("gamma_a", overrides["gamma_a"])
        if "gamma_a" in overrides
        else 0.5 * gamma_s
    )
    if not gamma_a < gamma_s:
        raise ParameterError(
            "gamma_a", f"γa = {gamma_a:.6g} must lie in (0, γs = {gamma_s:.6g}) (5.8)"
        )
    kappa_s = (
        finite_positive("kappa_s", overrides["kappa_s"])
        if "kappa_s" in overrides
        else DEFAULT_KAPPA
    )
    kappa_r = (
        finite_positive("kappa_r", overrides["kappa_r"])
        if "kappa_r" in overrides
        else DEFAULT_KAPPA
    )
    dwell, max_jumps = jump_settings(overrides)

    check_start(world, ra, x0)
    if family_name == "hybrid_sphere_3d":
        e_bar = sphere_epsilon_bar(world, radius, rs, gamma, gamma_s, x0)
        why = (
            "(γs/2, and for the sphere variant at most f + 2ϱ(x(0)) when the start lies "
            "in J_0: ε must not exceed ‖h‖ − ‖c*‖, Theorem 5.2)"
        )
    else:
        e_bar = epsilon_bar(gamma_s)
        why = "(γs/2, SPEC §3; the robot settles on the level (γa + γs)/2 of P(h, a))"
    if "epsilon" in overrides:
        epsilon = finite_positive("epsilon", overrides["epsilon"])
        if epsilon > e_bar:
            raise ParameterError(
                "epsilon",
                f"ε = {epsilon:.6g} must lie in (0, ε̄] with ε̄ = {e_bar:.6g} {why}: "
                "Lemma 5.1 gives no computable ε̄; a larger ε can leave the robot circling "
                "in avoidance mode without ever reaching ER^h (5.16)",
            )
    else:
        epsilon = e_bar
    return Convex3DParams(
        r=radius,
        rs=rs,
        gamma=gamma,
        gamma_s=gamma_s,
        gamma_a=gamma_a,
        epsilon=epsilon,
        kappa_s=kappa_s,
        kappa_r=kappa_r,
        dwell_time=dwell,
        max_jumps=max_jumps,
    )


def _start_vector(start: Sequence[float]) -> Vec3:
    try:
        if len(start) != 3:
            raise ValueError
        x0 = (float(start[0]), float(start[1]), float(start[2]))
    except (TypeError, ValueError):
        raise ParameterError("robot.start", f"must be a 3-vector, got {start!r}") from None
    if not all(math.isfinite(v) for v in x0):
        raise ParameterError("robot.start", f"must be finite, got {start!r}")
    return x0


def params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> Convex3DParams:
    """Every parameter of the chapter-5 controller for one start, checked (§5.3 summary).

    ``world`` and ``start`` are in the target frame.  Defaults: rs = min(0.1, r̄s/5);
    γ = min((r̄s − rs)/2, max(2ra, 0.5)) as in chapter 3; γs = γ/2; γa = γs/2; ε = γs/2
    (SPEC §3; a larger ε is refused); κs = κr = 0.5 (the thesis's sphere-world values,
    Fig. 5.6).  Raises :class:`ParameterError` naming the key and the rule that failed.
    """
    return _params(world, radius, safety_margin, overrides, start, "hybrid_convex_3d")


def sphere_params_for_start(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    start: Sequence[float],
) -> Convex3DParams:
    """:func:`params_for_start` for the sphere variant: refuses non-sphere obstacles
    (key ``obstacles[i]``) and bounds ε by :func:`sphere_epsilon_bar`."""
    return _params(world, radius, safety_margin, overrides, start, "hybrid_sphere_3d")


def check_start(world: World, ra: float, x0: Sequence[float]) -> None:
    """x(0, 0) ∈ W_ra: at least ra from every obstacle and from O_0 (§5.6)."""
    k, d, *_ = world.scene.observe(float(x0[0]), float(x0[1]), float(x0[2]))
    if k >= 0 and d < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {d:.6g} from {obstacle_label(k)}, closer than ra = r + rs = "
            f"{ra:.6g}: it must lie in the free workspace W_ra (5.3)",
        )
    dw = world.scene.workspace_distance(float(x0[0]), float(x0[1]), float(x0[2]))
    if dw < ra:
        raise ParameterError(
            "robot.start",
            f"the start is {dw:.6g} from the workspace boundary, closer than ra = {ra:.6g}",
        )


def _report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
    family_name: str,
) -> dict[str, Any]:
    per_start = [_params(world, radius, safety_margin, overrides, s, family_name) for s in starts]
    dq = derived_quantities(world, radius)
    p = per_start[0]
    i, j, dist = dq.closest_pair
    return {
        "controller": family_name,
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
            "epsilon": [0.0, epsilon_bar(p.gamma_s)],
            "kappa_s": [0.0, math.inf],
            "kappa_r": [0.0, math.inf],
        },
        "values": {
            "safety_margin": p.rs,
            "ra": p.ra,
            "gamma": p.gamma,
            "gamma_s": p.gamma_s,
            "gamma_a": p.gamma_a,
            "epsilon": p.epsilon,
            "kappa_s": p.kappa_s,
            "kappa_r": p.kappa_r,
            "landing_margin": p.tau,
            "dwell_time": (
                p.dwell_time if p.dwell_time is not None else "one step (simulation.dt)"
            ),
            "max_jumps": p.max_jumps,
        },
        "epsilon": [q.epsilon for q in per_start],
    }


def check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """What `hybridnav check` prints: r̄, r̄s, the admissible ranges and the chosen values."""
    return _report(world, radius, safety_margin, overrides, starts, "hybrid_convex_3d")


def sphere_check_report(
    world: World,
    radius: float,
    safety_margin: float | None,
    overrides: Mapping[str, Any],
    starts: Sequence[Sequence[float]],
) -> dict[str, Any]:
    """:func:`check_report` for ``hybrid_sphere_3d``."""
    return _report(world, radius, safety_margin, overrides, starts, "hybrid_sphere_3d")


def exit_margin_rule(
    params: Convex3DParams,
    world: World,
    starts: Sequence[Sequence[float]],
    control_rate: float | None,
    max_speed: float | None,
    sensing: Any,
) -> None:
    """From a 3D LiDAR (the family's ``lidar_check``): the landing bound must leave room
    to exit avoidance, e(ra + ϱ*) < ϱ*
    (:func:`hybridnav.perception.scan3d.exit_margin_check`)."""
    from hybridnav.perception.scan3d import (
        DEFAULT_AZIMUTH_RESOLUTION_DEG,
        DEFAULT_ELEVATION_RESOLUTION_DEG,
        exit_margin_check,
    )

    bad = exit_margin_check(
        sensing.resolution_deg or DEFAULT_AZIMUTH_RESOLUTION_DEG,
        sensing.elevation_resolution_deg or DEFAULT_ELEVATION_RESOLUTION_DEG,
        sensing.noise_std,
        params.ra,
        params.gamma_s,
        params.gamma_a,
    )
    if bad is not None:
        raise ParameterError(f"sensing.{bad[0]}", bad[1])


# -- the scenario keys, declared once (hybridnav.control.keys) ------------------------------

KEYS = check_unique(
    "hybrid_convex_3d",
    (
        Key(
            "safety_margin",
            "rs",
            "positive",
            default="min(0.1, r̄s/5)",
            rule="0 < rs < r̄s (5.2)",
            meaning="the margin kept beyond the robot's radius: ra = r + rs",
            unit="m",
        ),
        Key(
            "gamma",
            "γ",
            "positive",
            default="as in chapter 3",
            rule="0 < γ < r̄s − rs",
            meaning="the width of the band round D_ra(O_i) where avoidance may run (5.8)",
            unit="m",
        ),
        Key(
            "gamma_s",
            "γs",
            "positive",
            default="γ/2",
            rule="0 < γs < γ",
            meaning="the landing layer (5.12)",
            unit="m",
        ),
        Key(
            "gamma_a",
            "γa",
            "positive",
            default="γs/2",
            rule="0 < γa < γs",
            meaning="the inner layer (5.15)",
            unit="m",
        ),
        Key(
            "epsilon",
            "ε (5.16)",
            "positive",
            default="γs/2",
            rule="0 < ε ≤ γs/2 (SPEC §3)",
            meaning="the progress ‖h‖ − ‖x‖ required to leave avoidance",
            unit="m",
        ),
        Key(
            "kappa_s",
            "κs (5.5a)",
            "positive",
            default="0.5",
            rule="> 0",
            meaning="the gain of the stabilising part of u",
            unit="1/s",
        ),
        Key(
            "kappa_r",
            "κr (5.5a)",
            "positive",
            default="0.5",
            rule="> 0",
            meaning="the gain of the rotational part of u",
            unit="1/s",
        ),
        DWELL_TIME,
        MAX_JUMPS,
    ),
)
"""The scenario keys of ``type: hybrid_convex_3d`` and ``hybrid_sphere_3d`` (besides
``type``), declared once."""

CONTROLLER_KEYS = key_names(KEYS)
"""Their names."""


FAMILY = ControllerFamily(
    name="hybrid_convex_3d",
    dimension=3,
    params_for_start=params_for_start,
    check_report=check_report,
    make_controller=HybridConvex3D,
    solver_config=solver_config,
    sampled_data_check=sampled_data_check,
    lidar_check=exit_margin_rule,
    keys=KEYS,
    summary="chapter 5: convex obstacles in space (Algorithm 5)",
    figures="hybridnav.viz.figures:write_run_figures_3d",
    compiled_law="hybridnav.control._convex3d_law:compiled_law",
)
"""``controller.type: hybrid_convex_3d`` (entry point ``hybridnav.controllers``)."""

SPHERE_FAMILY = ControllerFamily(
    name="hybrid_sphere_3d",
    dimension=3,
    params_for_start=sphere_params_for_start,
    check_report=sphere_check_report,
    make_controller=HybridSphere3D,
    solver_config=solver_config,
    sampled_data_check=sampled_data_check,
    lidar_check=exit_margin_rule,
    keys=KEYS,
    summary="chapter 5.5: sphere worlds, the law v_s = R(a)P(a)xπ",
    figures="hybridnav.viz.figures:write_run_figures_3d",
    compiled_law="hybridnav.control._convex3d_law:compiled_sphere_law",
)
"""``controller.type: hybrid_sphere_3d`` (entry point ``hybridnav.controllers``)."""
