"""Running an episode in compiled code: the driver of :mod:`hybridnav.hybrid._episode`.

A family that has a compiled law declares ``compiled_law`` (``"module:function"``,
:class:`~hybridnav.control.family.ControllerFamily`); the function returns a
:class:`CompiledLaw` for a run it can take (the map-based, continuous-time single
integrator) and None otherwise, and :func:`simulate_compiled` then replaces
:func:`hybridnav.hybrid.solver.simulate` for that run: the same hybrid arc (rows, jumps,
discrete states), status and termination, from one numba call per chunk of rows.

``HYBRIDNAV_ENGINE=python`` runs every episode on the Python reference instead (the
golden test compares the two).
"""

from __future__ import annotations

import itertools
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.hybrid.solver import Solution, SolverConfig

ENGINE_ENV = "HYBRIDNAV_ENGINE"
"""``python``: every episode on the reference solver; ``compiled`` (the default): the
compiled episode wherever the family has one for the run."""

CHUNK_ROWS = 8192
"""Rows per kernel call: between calls the driver checks the wall-time bound and reports
progress (a bound on how long one call runs: at most CHUNK_ROWS steps)."""


@dataclass(frozen=True)
class CompiledLaw:
    """A family's law as the episode kernel takes it (see hybridnav.hybrid._episode)."""

    observe: Any
    flow: Any
    in_jump_set: Any
    in_flow_set: Any
    jump: Any
    clearance: Any
    scene: NDArray[np.float64]
    """The packed scene the law observes (its map)."""
    true_scene: NDArray[np.float64]
    """The packed scene that decides clearance (the world)."""
    params: NDArray[np.float64]
    n_obs: int
    pack_state: Callable[[Any], NDArray[np.float64]]
    unpack_state: Callable[[NDArray[np.float64]], Any]


def engine() -> str:
    """The engine :data:`ENGINE_ENV` asks for (``compiled`` unless ``python``)."""
    value = os.environ.get(ENGINE_ENV, "compiled")
    if value not in ("compiled", "python"):
        raise ValueError(f"{ENGINE_ENV} must be 'compiled' or 'python', got {value!r}")
    return value


def _nan_if_none(v: float | None) -> float:
    return math.nan if v is None else float(v)


def simulate_compiled(
    law: CompiledLaw,
    x0: NDArray[np.float64],
    q0: Any,
    config: SolverConfig,
    *,
    goal_tolerance: float,
    radius: float,
    max_speed: float | None,
    progress: Callable[[float], None] | None = None,
    chunk_rows: int = CHUNK_ROWS,
) -> Solution[Any]:
    """:func:`~hybridnav.hybrid.solver.simulate` (continuous time, the runner's monitor)
    in compiled code."""
    from hybridnav.hybrid import _episode as ep

    cfg = config
    if cfg.control_period is not None:
        raise ValueError("simulate_compiled runs the continuous-time model only")
    wall0 = time.perf_counter()
    dim = int(np.asarray(x0).shape[0])
    c = np.array(
        [
            cfg.t_max,
            cfg.dt,
            _nan_if_none(cfg.max_displacement),
            cfg.dwell_time,
            cfg.max_consecutive_jumps,
            cfg.max_jumps,
            cfg.event_tolerance,
            _nan_if_none(cfg.stall_window),
            cfg.stall_distance,
            cfg.stall_radius,
            goal_tolerance,
            radius,
            _nan_if_none(max_speed),
            cfg.step_budget,
            1.0 if cfg.priority == "jump" else 0.0,
            dim,
        ]
    )
    st = np.zeros(ep.ST_SIZE)
    st[2] = -math.inf
    x = np.array(x0, dtype=float)
    q = np.ascontiguousarray(law.pack_state(q0), dtype=float)
    nq = q.shape[0]
    obs = np.zeros(law.n_obs)
    n = max(16, int(chunk_rows))
    T = np.empty(n)
    J = np.empty(n, dtype=np.int64)
    X = np.empty((n, dim))
    U = np.empty((n, dim))
    Q = np.empty((n, nq))
    C = np.empty(n)
    jr = np.empty(n, dtype=np.int64)
    parts: list[tuple[NDArray[Any], ...]] = []
    jump_rows: list[NDArray[np.int64]] = []
    rows = 0
    jumps = 0
    termination = ""
    wall_deadline = wall0 + cfg.max_wall_time
    # every call advances ≥ 1 row until the episode stops, and the kernel stops it within
    # the step budget, so step_budget·(max_consecutive_jumps + 1) + 1 calls bound the loop
    for _ in range(cfg.step_budget * (cfg.max_consecutive_jumps + 1) + 1):
        steps_before = int(st[5])
        k = int(
            ep.episode(
                law.observe,
                law.flow,
                law.in_jump_set,
                law.in_flow_set,
                law.jump,
                law.clearance,
                law.scene,
                law.true_scene,
                law.params,
                c,
                st,
                x,
                q,
                obs,
                T,
                J,
                X,
                U,
                Q,
                C,
                jr,
                rows,
                steps_before + n,
            )
        )
        parts.append(tuple(a[:k].copy() for a in (T, J, X, U, Q, C)))
        new_jumps = int(st[10]) - jumps
        jump_rows.append(jr[:new_jumps].copy())
        jumps += new_jumps
        rows += k
        if int(st[8]) != ep.RUNNING:
            break
        if progress is not None:
            progress(float(st[0]))
        if time.perf_counter() > wall_deadline:
            termination = "max_wall_time"
            break
    code = int(st[8])
    if code == ep.RUNNING:
        status, termination = "timeout", termination or "max_steps"
    else:
        status, termination = ep.STATUS[code]
    t_all = np.concatenate([p[0] for p in parts])
    q_rows = np.concatenate([p[4] for p in parts])
    x_all = np.concatenate([p[2] for p in parts])
    j_all = np.concatenate([p[1] for p in parts])
    before = np.concatenate(jump_rows).tolist()
    # q changes only at a jump (the row after it): one state object per stretch, shared by
    # its rows, as the reference solver records them
    starts = [0, *(i + 1 for i in before), len(t_all)]
    stretches = [law.unpack_state(q_rows[a]) for a in starts[:-1]]
    qs = tuple(
        itertools.chain.from_iterable(
            itertools.repeat(o, b - a)
            for o, a, b in zip(stretches, starts[:-1], starts[1:], strict=True)
        )
    )
    events = tuple(
        JumpEvent(int(i), float(t_all[i]), int(j_all[i]), x_all[i].copy(), qs[i], qs[i + 1])
        for i in before
    )
    arc = HybridArc(
        t=t_all,
        j=j_all,
        x=x_all,
        u=np.concatenate([p[3] for p in parts]),
        m=q_rows[:, 0].astype(np.int64),
        q=qs,
        clearance=np.concatenate([p[5] for p in parts]),
        jumps=events,
    )
    return Solution(
        arc, status, int(st[5]), int(st[4]), time.perf_counter() - wall0, termination
    )
