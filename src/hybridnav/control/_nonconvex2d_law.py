"""Chapter 4's law compiled for the episode kernel (:mod:`hybridnav.hybrid._episode`).

The same sets, flow and jump map as :class:`hybridnav.control.nonconvex2d.HybridNonconvex2D`
(the readable reference, with the thesis's equations), on arrays with the kernel's
signatures.  Imported only when a compiled run starts.

Layouts: ``q = [m, h1, h2]`` (:class:`NonconvexState`), ``obs = [d, k, px, py, n_closest,
seg_d, tilt]`` (:class:`~hybridnav.perception.base.Observation`, from the reshaped map
M(O_W, α): :func:`hybridnav.perception._compiled2d.observe_reshaped`), ``p`` =
:func:`pack_params`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hybridnav.control.common import band_keeping_xy
from hybridnav.control.nonconvex2d import (
    LANDING_MARGIN,
    Nonconvex2DParams,
    NonconvexState,
    band_keeping_lambda,
)
from hybridnav.hybrid._episode import FLOW, IN_SET, JUMP

N_OBS = 7

_band_keeping_lambda = njit(cache=True)(band_keeping_lambda)
_band_keeping_xy = njit(cache=True)(band_keeping_xy)


def pack_params(params: Nonconvex2DParams) -> NDArray[np.float64]:
    """p = [ra, ra(1 − τ), ra + γ, ra + γs, band exit, γ, γs, κs, κr, ε, δ, direction]."""
    ra = params.ra
    exit_width = params.alpha if params.band_exit == "alpha" else params.gamma
    return np.array(
        [
            ra,
            ra * (1.0 - LANDING_MARGIN),
            ra + params.gamma,
            ra + params.gamma_s,
            ra + exit_width,
            params.gamma,
            params.gamma_s,
            params.kappa_s,
            params.kappa_r,
            params.epsilon,
            params.delta,
            float(params.direction),
        ]
    )


def pack_state(q: NonconvexState) -> NDArray[np.float64]:
    """q as the kernel's array."""
    return np.array([float(q.m), float(q.hit_point[0]), float(q.hit_point[1])])


def unpack_state(row: NDArray[np.float64]) -> NonconvexState:
    """The :class:`NonconvexState` of a row of the arc's Q."""
    return NonconvexState(int(row[0]), (float(row[1]), float(row[2])))


# -- the regions of Fig. 4.8, as HybridNonconvex2D decides them --------------------------------


@njit(cache=True)
def _in_band(obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    return obs[1] >= 0.0 and obs[0] <= p[2]


@njit(cache=True)
def _landing(x, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """R_l (4.13)."""
    if not _in_band(obs, p) or not obs[5] < p[1]:
        return False
    return x[0] * (x[0] - obs[2]) + x[1] * (x[1] - obs[3]) >= 0.0


@njit(cache=True)
def _exit(x, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """R_e (4.14)."""
    return _in_band(obs, p) and not _landing(x, obs, p)


@njit(cache=True)
def _exit_with_progress(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover
    """ER^h_m (4.22): x ∈ R_m ∪ R_a and ‖h‖ − ‖x‖ ≥ ε."""
    if math.hypot(q[1], q[2]) - math.hypot(x[0], x[1]) < p[9]:
        return False
    if _in_band(obs, p) and obs[5] >= p[0]:  # R_a (4.16)
        return True
    if not _exit(x, obs, p) or obs[5] >= p[0]:  # R_m (4.17)–(4.18)
        return False
    cross = x[0] * (x[1] - obs[3]) - x[1] * (x[0] - obs[2])
    return cross <= 0.0 if int(q[0]) == 1 else cross >= 0.0


# -- the kernel's four functions --------------------------------------------------------------


@njit(IN_SET.signature, cache=True)
def in_jump_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ J: J_0 (4.19) for m = 0, J_m (4.21) for m = ±1."""
    if int(q[0]) == 0:
        return obs[0] <= p[3] and _landing(x, obs, p)
    if obs[1] < 0.0 or obs[0] >= p[4]:
        return True
    if math.hypot(x[0], x[1]) <= p[10]:
        return True
    return _exit_with_progress(x, q, obs, p)


@njit(IN_SET.signature, cache=True)
def in_flow_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ F: F_0 (4.20) for m = 0, F_m (4.24) for m = ±1."""
    if int(q[0]) == 0:
        if obs[1] < 0.0 or obs[0] >= p[3]:
            return True
        return _exit(x, obs, p)
    if obs[1] < 0.0 or obs[0] > p[4]:
        return False
    return not _exit_with_progress(x, q, obs, p)


@njit(FLOW.signature, cache=True)
def flow(x, q, obs, p, u):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """u(ξ) = −κs(1 − m²)x + κr m² v_d(x, m), as HybridNonconvex2D.flow."""
    m = int(q[0])
    if m == 0:
        k = p[7]
        u[0] = -k * x[0]
        u[1] = -k * x[1]
        return
    lam = _band_keeping_lambda(obs[0] - p[0], p[5], p[6])
    if lam == 0.0:
        n1 = x[0] - obs[2]
        n2 = x[1] - obs[3]
        nn = math.hypot(n1, n2)
        if nn == 0.0 or not math.isfinite(nn):
            v1 = 0.0
            v2 = 0.0
        else:
            v1 = m * n2 / nn
            v2 = -m * n1 / nn
    else:
        v1, v2 = _band_keeping_xy(x[0], x[1], m, obs[2], obs[3], lam)
    k = p[8]
    u[0] = k * v1
    u[1] = k * v2


@njit(JUMP.signature, cache=True)
def jump(x, q, obs, p, q_out):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """L(x, h, m): (4.27) from m = 0 (h ← x, m ← direction), (4.28) otherwise."""
    if int(q[0]) == 0:
        q_out[0] = p[11]
        q_out[1] = x[0]
        q_out[2] = x[1]
        return
    q_out[0] = 0.0
    q_out[1] = q[1]
    q_out[2] = q[2]


def compiled_law(params: Nonconvex2DParams, world: Any, perception: Any) -> Any:
    """The :class:`~hybridnav.hybrid.compiled.CompiledLaw` of a run that reads the
    reshaped map M(O_W, α) (``sensing: map``); None for any other perception."""
    from hybridnav.hybrid.compiled import CompiledLaw
    from hybridnav.perception import _compiled2d as pm
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    if type(perception) is not ReshapedMapPerception:
        return None
    reshaped = perception.reshaped
    if reshaped.scene.n_obstacles != perception.wall_index:
        return None  # the wall's index is the scene's obstacle count (observe_reshaped)
    return CompiledLaw(
        observe=pm.observe_reshaped,
        flow=flow,
        in_jump_set=in_jump_set,
        in_flow_set=in_flow_set,
        jump=jump,
        clearance=pm.clearance,
        scene=reshaped.scene._data,
        true_scene=world.scene._data,
        params=pack_params(params),
        n_obs=N_OBS,
        pack_state=pack_state,
        unpack_state=unpack_state,
    )


__all__ = ["N_OBS", "compiled_law", "flow", "in_flow_set", "in_jump_set", "jump", "pack_params"]
