"""Chapter 3's law compiled for the episode kernel (:mod:`hybridnav.hybrid._episode`).

The same sets, flow and jump map as :class:`hybridnav.control.convex2d.HybridConvex2D`
(the readable reference, with the thesis's equations in its docstrings), written on
arrays with the kernel's signatures.  Imported only when a compiled run starts, so a
run that never uses chapter 3 never compiles it.

Layouts: ``q = [m, k, γs or NaN, γa or NaN]`` (:class:`ConvexState`; NaN: the
parameters' layers), ``obs = [d, k, px, py, n_closest, seg_d, tilt]``
(:class:`~hybridnav.perception.base.Observation`), ``p`` = :func:`pack_params`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hybridnav.control.common import band_keeping_xy
from hybridnav.control.convex2d import (
    TIE_TOLERANCE,
    Convex2DParams,
    ConvexState,
    band_keeping_lambda,
    eta,
)
from hybridnav.hybrid._episode import FLOW, IN_SET, JUMP

N_OBS = 7
N_Q = 4

_eta = njit(cache=True)(eta)
_band_keeping_lambda = njit(cache=True)(band_keeping_lambda)
_band_keeping_xy = njit(cache=True)(band_keeping_xy)


def pack_params(params: Convex2DParams) -> NDArray[np.float64]:
    """p = [ra, ra + γ, landing level, γs, γa, κ, s1, s2, ‖s‖, γ, on-line, p]."""
    ra = params.ra
    land = ra + (params.gamma if params.online_gammas else params.gamma_s)
    s1, s2 = (float(v) for v in params.s)
    return np.array(
        [
            ra,
            ra + params.gamma,
            land,
            params.gamma_s,
            params.gamma_a,
            params.kappa,
            s1,
            s2,
            math.hypot(s1, s2),
            params.gamma,
            1.0 if params.online_gammas else 0.0,
            params.p,
        ]
    )


def pack_state(q: ConvexState) -> NDArray[np.float64]:
    """q as the kernel's array."""
    return np.array(
        [
            float(q.m),
            float(q.k),
            math.nan if q.gamma_s is None else q.gamma_s,
            math.nan if q.gamma_a is None else q.gamma_a,
        ]
    )


def unpack_state(row: NDArray[np.float64]) -> ConvexState:
    """The :class:`ConvexState` of a row of the arc's Q."""
    gs = float(row[2])
    ga = float(row[3])
    return ConvexState(
        int(row[0]), int(row[1]), None if gs != gs else gs, None if ga != ga else ga
    )


# -- the regions, as HybridConvex2D decides them -----------------------------------------------


@njit(cache=True)
def _in_band(obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    return obs[1] >= 0.0 and obs[0] <= p[1]


@njit(cache=True)
def _dot_cross(x, obs):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    n1 = x[0] - obs[2]
    n2 = x[1] - obs[3]
    return (x[0] * n1 + x[1] * n2, x[0] * n2 - x[1] * n1)


@njit(cache=True)
def _back(x, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if not _in_band(obs, p):
        return False
    dot, _ = _dot_cross(x, obs)
    return dot <= 0.0


@njit(cache=True)
def _back_certain(x, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if not _in_band(obs, p):
        return False
    dot, _ = _dot_cross(x, obs)
    tilt = obs[6]
    if tilt == 0.0:
        return dot <= 0.0
    return dot <= -tilt * math.hypot(x[0], x[1]) * math.hypot(x[0] - obs[2], x[1] - obs[3])


@njit(cache=True)
def _front_closure(x, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if not _in_band(obs, p) or obs[5] > p[0]:
        return False
    dot, _ = _dot_cross(x, obs)
    return dot >= 0.0


@njit(cache=True)
def _extended_front(obs, p, gamma_a):  # type: ignore[no-untyped-def]  # pragma: no cover
    return _in_band(obs, p) and obs[5] < p[0] + gamma_a


@njit(cache=True)
def _side(x, m, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if not _in_band(obs, p) or obs[5] < p[0]:
        return False
    dot, cross = _dot_cross(x, obs)
    if dot <= 0.0:
        return False
    return cross <= 0.0 if m == 1 else cross >= 0.0


@njit(cache=True)
def _gamma_a(q, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    return p[4] if q[3] != q[3] else q[3]


# -- the kernel's four functions --------------------------------------------------------------


@njit(IN_SET.signature, cache=True)
def in_jump_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ J: J_0 (3.14) for m = 0, J_m (3.19)–(3.20) for m = ±1."""
    m = int(q[0])
    if m == 0:
        return obs[0] <= p[2] and _front_closure(x, obs, p)
    if obs[1] < 0.0 or obs[0] >= p[1]:
        return True
    if _back_certain(x, obs, p):
        return True
    return _side(x, -m, obs, p) and not _extended_front(obs, p, _gamma_a(q, p))


@njit(IN_SET.signature, cache=True)
def in_flow_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ F: F_0 (3.15)–(3.16) for m = 0, F_m (3.17), (3.20) for m = ±1."""
    m = int(q[0])
    if m == 0:
        if obs[1] < 0.0 or obs[0] >= p[2]:
            return True
        return _back(x, obs, p) or _side(x, 1, obs, p) or _side(x, -1, obs, p)
    if not _in_band(obs, p) or _back_certain(x, obs, p):
        return False
    if obs[6] != 0.0 and _back(x, obs, p):
        return True
    return _side(x, m, obs, p) or _extended_front(obs, p, _gamma_a(q, p))


@njit(FLOW.signature, cache=True)
def flow(x, q, obs, p, u):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """u(x, m) = −κσx + κ(1 − σ)v(x, m), (3.4a), as HybridConvex2D.flow."""
    x1 = x[0]
    x2 = x[1]
    kappa = p[5]
    m = int(q[0])
    if m == 0:
        u[0] = -kappa * x1
        u[1] = -kappa * x2
        return
    gamma_s = p[3] if q[2] != q[2] else q[2]
    gamma_a = _gamma_a(q, p)
    rho = obs[0] - p[0]
    sigma = _eta(rho, gamma_a, gamma_s)
    if rho < gamma_a:
        w1, w2 = _band_keeping_xy(x1, x2, m, obs[2], obs[3], _band_keeping_lambda(rho, gamma_a))
        nx = math.hypot(x1, x2)
        v1 = w1 * nx
        v2 = w2 * nx
    else:
        n1 = x1 - obs[2]
        n2 = x2 - obs[3]
        nn = math.hypot(n1, n2)
        if nn == 0.0 or not math.isfinite(nn):
            v1 = 0.0
            v2 = 0.0
        else:
            scale = math.hypot(x1, x2) / nn
            v1 = m * n2 * scale
            v2 = -m * n1 * scale
    a = -kappa * sigma
    b = kappa * (1.0 - sigma)
    u[0] = a * x1 + b * v1
    u[1] = a * x2 + b * v2


@njit(JUMP.signature, cache=True)
def jump(x, q, obs, p, q_out):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """(m, k)⁺ = (M(x), K(ξ)) (3.22)–(3.23), (3.27), as HybridConvex2D.jump."""
    if int(q[0]) != 0:
        q_out[0] = 0.0
        q_out[1] = q[1]
        q_out[2] = math.nan
        q_out[3] = math.nan
        return
    x1 = x[0]
    x2 = x[1]
    xs = x1 * p[6] + x2 * p[7]
    if abs(xs) <= TIE_TOLERANCE * math.hypot(x1, x2) * p[8]:
        m = 1
    else:
        m = -1 if xs < 0.0 else 1
    q_out[0] = float(m)
    q_out[1] = obs[1]
    if p[10] == 0.0:
        q_out[2] = math.nan
        q_out[3] = math.nan
        return
    gamma = p[9]
    gamma_s = min(max(obs[0] - p[0], 0.1 * gamma), gamma)
    q_out[2] = gamma_s
    q_out[3] = p[11] * gamma_s


__all__ = [
    "N_OBS",
    "N_Q",
    "compiled_law",
    "flow",
    "in_flow_set",
    "in_jump_set",
    "jump",
    "pack_params",
]


def compiled_law(params: Convex2DParams, world: Any, perception: Any) -> Any:
    """The :class:`~hybridnav.hybrid.compiled.CompiledLaw` of a run that reads the exact
    map (``sensing: map``); None for any other perception (the Python path runs it)."""
    from hybridnav.hybrid.compiled import CompiledLaw
    from hybridnav.perception import _compiled2d as pm
    from hybridnav.perception.map2d import MapPerception

    if type(perception) is not MapPerception or perception.world is not world:
        return None
    scene = world.scene._data
    return CompiledLaw(
        observe=pm.observe_map,
        flow=flow,
        in_jump_set=in_jump_set,
        in_flow_set=in_flow_set,
        jump=jump,
        clearance=pm.clearance,
        scene=scene,
        true_scene=scene,
        params=pack_params(params),
        n_obs=N_OBS,
        pack_state=pack_state,
        unpack_state=unpack_state,
    )
