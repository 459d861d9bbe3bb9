"""Chapter 5's laws compiled for the episode kernel (:mod:`hybridnav.hybrid._episode`).

The same sets (5.9)–(5.19), flow (5.5a) and update law (5.20)–(5.24) as
:class:`hybridnav.control.convex3d.HybridConvex3D` and the sphere-world field (5.27) of
:class:`~hybridnav.control.convex3d.HybridSphere3D` (the readable references), on arrays
with the kernel's signatures; the linear algebra (A(x), P⊥(x), R(a), P(a), η) is the
reference's own functions, compiled as they are.  Imported only when a compiled run
starts.

Layouts: ``q = [m, h1, h2, h3, a1, a2, a3, s]`` (:class:`State3D`), ``obs = [d, k, px, py,
pz, n_closest, seg_d, d0]`` (:class:`~hybridnav.perception.base.Observation3D`), ``p`` =
:func:`pack_params`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

import hybridnav.geometry._kernels3d as _k
from hybridnav.control.convex3d import (
    S0,
    Convex3DParams,
    State3D,
    avoidance_axis,
    eta,
    project,
    rotate,
)
from hybridnav.hybrid._episode import CLEARANCE, FLOW, IN_SET, JUMP, OBSERVE

N_OBS = 8


def pack_params(params: Convex3DParams, sphere: bool) -> NDArray[np.float64]:
    """p = [ra, ra + γ, ra + γs, ra − τ, ε, κs, κr, γa, γs, sphere (1/0)]."""
    ra = params.ra
    return np.array(
        [
            ra,
            ra + params.gamma,
            ra + params.gamma_s,
            ra - params.tau,
            params.epsilon,
            params.kappa_s,
            params.kappa_r,
            params.gamma_a,
            params.gamma_s,
            1.0 if sphere else 0.0,
        ]
    )


def pack_state(q: State3D) -> NDArray[np.float64]:
    """q as the kernel's array."""
    return np.array([float(q.m), *q.h, *q.a, float(q.s)])


def unpack_state(row: NDArray[np.float64]) -> State3D:
    """The :class:`State3D` of a row of the arc's Q."""
    v = row.tolist()
    return State3D(int(v[0]), (v[1], v[2], v[3]), (v[4], v[5], v[6]), v[7])


@njit(OBSERVE.signature, cache=True)
def observe_map(scene, x, obs):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """MapPerception3D.observe(x) into obs."""
    k, d, cx, cy, cz, count, seg_d = _k.scene_observe(scene, x[0], x[1], x[2])
    obs[0] = d
    obs[1] = k
    obs[2] = cx
    obs[3] = cy
    obs[4] = cz
    obs[5] = count
    obs[6] = seg_d
    obs[7] = _k.scene_workspace_distance(scene, x[0], x[1], x[2]) if scene[1] >= 0 else np.inf


@njit(CLEARANCE.signature, cache=True)
def clearance(scene, x):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """World.scene.clearance(x) in R³."""
    return _k.scene_clearance(scene, x[0], x[1], x[2])


# -- the regions, as HybridConvex3D decides them -----------------------------------------------


@njit(cache=True)
def _exit_with_progress(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover
    """ER^h (5.16): x ∈ R_e (5.11) and ‖h‖ − ‖x‖ ≥ ε."""
    band = p[1]
    if obs[7] <= band:
        in_exit = True
    else:
        in_exit = obs[1] >= 0.0 and obs[0] <= band and obs[6] >= p[0]
    if not in_exit:
        return False
    nh = math.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    nx = math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)
    return nh - nx >= p[4]


@njit(cache=True)
def _landing(obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """R_l (5.9)–(5.10), open, with the margin τ."""
    return obs[1] >= 0.0 and obs[0] <= p[1] and obs[6] < p[3]


@njit(IN_SET.signature, cache=True)
def in_jump_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ J (5.19): J_0 (5.12) for m = 0, J_1 = J_x ∪ J_s (5.15), (5.18) for m = 1."""
    if int(q[0]) == 0:
        return obs[0] <= p[2] and _landing(obs, p)
    if q[7] == S0:
        return True
    if min(obs[0], obs[7]) >= p[1]:
        return True
    return obs[7] <= p[1] or _exit_with_progress(x, q, obs, p)


@njit(IN_SET.signature, cache=True)
def in_flow_set(x, q, obs, p):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ ∈ F (5.19): F_0 (5.13) for m = 0, F_1 (5.17)–(5.18) for m = 1."""
    if int(q[0]) == 0:
        return obs[0] >= p[2] or not _landing(obs, p)
    if q[7] == S0:
        return False
    if not (obs[1] >= 0.0 and obs[0] <= p[1]) or obs[7] <= p[1]:
        return False
    return not _exit_with_progress(x, q, obs, p)


@njit(FLOW.signature, cache=True)
def flow(x, q, obs, p, u):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """u(ξ) = −κs(1 − m)x + κr m v(x, a), (5.5a), v of (5.6) or v_s of (5.27)."""
    if int(q[0]) == 0:
        ks = p[5]
        u[0] = -ks * x[0]
        u[1] = -ks * x[1]
        u[2] = -ks * x[2]
        return
    kr = p[6]
    if obs[1] < 0.0:
        u[0] = kr * 0.0
        u[1] = kr * 0.0
        u[2] = kr * 0.0
        return
    a = (q[4], q[5], q[6])
    x_pi = (x[0] - obs[2], x[1] - obs[3], x[2] - obs[4])
    if p[9] != 0.0:  # the sphere world's v_s = R(a)P(a)xπ
        v = rotate(a, project(a, x_pi))
        u[0] = kr * v[0]
        u[1] = kr * v[1]
        u[2] = kr * v[2]
        return
    p1, p2, p3 = x_pi
    a1, a2, a3 = a
    c = (a1 * p1 + a2 * p2 + a3 * p3) / (a1 * a1 + a2 * a2 + a3 * a3)
    w1 = p1 - c * a1
    w2 = p2 - c * a2
    w3 = p3 - c * a3
    e = eta(obs[0] - p[0], p[7], p[8])
    b = 1.0 - abs(e)
    aw = b * (a1 * w1 + a2 * w2 + a3 * w3)
    u[0] = kr * (e * w1 + aw * a1 + b * (a2 * w3 - a3 * w2))
    u[1] = kr * (e * w2 + aw * a2 + b * (a3 * w1 - a1 * w3))
    u[2] = kr * (e * w3 + aw * a3 + b * (a1 * w2 - a2 * w1))


@njit(JUMP.signature, cache=True)
def jump(x, q, obs, p, q_out):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """ξ⁺ = L(ξ), (5.20): L_0 (5.21) from m = 0, L_1 (5.24) from m = 1."""
    if int(q[0]) == 0:
        h = (x[0], x[1], x[2])
        x_pi = (h[0] - obs[2], h[1] - obs[3], h[2] - obs[4])
        a = avoidance_axis(h, x_pi)
        q_out[0] = 1.0
        q_out[1] = h[0]
        q_out[2] = h[1]
        q_out[3] = h[2]
        q_out[4] = a[0]
        q_out[5] = a[1]
        q_out[6] = a[2]
        q_out[7] = q[7] + 1.0
        return
    q_out[0] = 0.0
    for i in range(1, 7):
        q_out[i] = q[i]
    q_out[7] = q[7] + 1.0


def compiled_law(params: Convex3DParams, world: Any, perception: Any) -> Any:
    """The :class:`~hybridnav.hybrid.compiled.CompiledLaw` of a run that reads the exact
    3D map (``sensing: map``); None for any other perception."""
    from hybridnav.hybrid.compiled import CompiledLaw
    from hybridnav.perception.map3d import MapPerception3D

    if type(perception) is not MapPerception3D or perception.world is not world:
        return None
    scene = world.scene._data
    return CompiledLaw(
        observe=observe_map,
        flow=flow,
        in_jump_set=in_jump_set,
        in_flow_set=in_flow_set,
        jump=jump,
        clearance=clearance,
        scene=scene,
        true_scene=scene,
        params=pack_params(params, sphere=False),
        n_obs=N_OBS,
        pack_state=pack_state,
        unpack_state=unpack_state,
    )


def compiled_sphere_law(params: Convex3DParams, world: Any, perception: Any) -> Any:
    """:func:`compiled_law` with the sphere world's field v_s (5.27)."""
    law = compiled_law(params, world, perception)
    if law is None:
        return None
    from dataclasses import replace

    return replace(law, params=pack_params(params, sphere=True))


__all__ = ["N_OBS", "compiled_law", "compiled_sphere_law", "flow", "in_flow_set", "in_jump_set"]
