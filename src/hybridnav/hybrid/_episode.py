"""The continuous-time solver of :func:`hybridnav.hybrid.solver.simulate`, compiled.

One episode — RK4 steps with event location, jump priority, the dwell time, the Zeno
guard, the monitors (clearance, arrival, stall) and the recording of the arc — runs in
one numba call instead of a few Python objects per step.  The control law is not
written here: it comes in as first-class functions with fixed signatures
(:data:`OBSERVE`, :data:`FLOW`, :data:`IN_SET`, :data:`JUMP`, :data:`CLEARANCE`), each
family's compiled law (e.g. :mod:`hybridnav.control._convex2d_law`) provides them, and
since the signatures are explicit the kernel is compiled once and cached on disk for
every law.  The Python solver stays the readable reference; this kernel follows it
line by line (the same order of tests, the same arithmetic), and
``tests/hybrid/test_episode.py`` and the golden results compare the two.

The state between calls is in arrays, so the Python driver
(:mod:`hybridnav.hybrid.compiled`) runs the episode in chunks of rows: it collects each
chunk, checks the wall-time bound and reports progress between them.

Layouts (float64 vectors unless said):

- ``x`` the plant's state (dim entries), ``q`` the law's discrete state, ``obs`` the
  law's observation buffer, ``p`` the law's parameters (each law documents its own);
- ``cfg``: :data:`CFG_FIELDS`; ``st``: :data:`ST_FIELDS` then f (dim) and the stall
  anchor (dim) at :data:`ST_F` and :data:`ST_ANCHOR`.
"""

from __future__ import annotations

import math

from numba import njit, types

from hybridnav.compile_notice import install as install_compile_notice

install_compile_notice()

DIM_MAX = 3
"""The largest plant state (x ∈ R³); buffers hold ``DIM_MAX`` entries per vector."""

CFG_FIELDS = (
    "t_max",
    "dt",
    "max_displacement",  # NaN: none
    "dwell_time",
    "max_consecutive_jumps",
    "max_jumps",
    "event_tolerance",
    "stall_window",  # NaN: no stall test
    "stall_distance",
    "stall_radius",
    "goal_tolerance",
    "radius",
    "max_speed",  # NaN: unbounded
    "step_budget",
    "priority_jump",  # 1: jump priority, 0: flow priority
    "dim",
)
"""The solver settings, in this order in ``cfg`` (SolverConfig, the monitor, the plant)."""

ST_FIELDS = (
    "t",
    "j",
    "last_jump_t",
    "consecutive",
    "neither",
    "steps",
    "stall_t",
    "clearance",
    "stop",  # a STOP_* code, 0 while running
    "started",  # 0 before the first call
    "n_jumps",
)
"""The resumable solver state, in this order in ``st``."""

ST_F = 16
"""Where f = the flow at the current state starts in ``st``."""
ST_ANCHOR = ST_F + DIM_MAX
"""Where the stall detector's anchor starts in ``st``."""
ST_SIZE = ST_ANCHOR + DIM_MAX

RUNNING = 0
T_MAX = 1
MAX_STEPS = 2
ZENO = 3
COLLISION = 4
REACHED = 5
STALLED = 6
STATUS = {
    T_MAX: ("timeout", "t_max"),
    MAX_STEPS: ("timeout", "max_steps"),
    ZENO: ("zeno", "zeno"),
    COLLISION: ("collision", "collision"),
    REACHED: ("reached", "reached"),
    STALLED: ("stalled", "stalled"),
}
"""Code → (status, termination) of :class:`~hybridnav.hybrid.solver.Solution`."""

_RO1 = types.Array(types.float64, 1, "C", readonly=True)
_F1 = types.Array(types.float64, 1, "C")
_F2 = types.Array(types.float64, 2, "C")
_I1 = types.Array(types.int64, 1, "C")

OBSERVE = types.FunctionType(types.void(_RO1, _F1, _F1))
"""observe(scene, x, obs): the law's observation of x into ``obs``."""
FLOW = types.FunctionType(types.void(_F1, _F1, _F1, _F1, _F1))
"""flow(x, q, obs, p, u): the control input u(x, q) into ``u``."""
IN_SET = types.FunctionType(types.boolean(_F1, _F1, _F1, _F1))
"""in_set(x, q, obs, p): ξ ∈ J (or ξ ∈ F)."""
JUMP = types.FunctionType(types.void(_F1, _F1, _F1, _F1, _F1))
"""jump(x, q, obs, p, q_out): the discrete state after a jump into ``q_out``."""
CLEARANCE = types.FunctionType(types.float64(_RO1, _F1))
"""clearance(true_scene, x): d(x, O_W ∪ O_0) on the true world (before −r)."""

EPISODE_SIGNATURE = types.int64(
    OBSERVE,
    FLOW,
    IN_SET,
    IN_SET,
    JUMP,
    CLEARANCE,
    _RO1,  # scene: what the law observes (the map it reads)
    _RO1,  # true_scene: what decides clearance
    _F1,  # p
    _F1,  # cfg
    _F1,  # st
    _F1,  # x
    _F1,  # q
    _F1,  # obs
    _F1,  # T
    _I1,  # J
    _F2,  # X
    _F2,  # U
    _F2,  # Q
    _F1,  # C
    _I1,  # jump_rows
    types.int64,  # row0: global index of this chunk's first row
    types.int64,  # steps_end: stop (RUNNING) once steps reaches it
)


@njit(cache=True)
def _flow_map(  # type: ignore[no-untyped-def]
    flow, observe, scene, x, q, obs, p, cfg, dim, u
):  # pragma: no cover - compiled
    """The plant's velocity under the law: u(x, q), saturated by max_speed."""
    observe(scene, x, obs)
    flow(x, q, obs, p, u)
    vmax = cfg[12]
    if vmax == vmax:  # not NaN
        n2 = 0.0
        for i in range(dim):
            n2 += u[i] * u[i]
        n = math.sqrt(n2)
        if n > vmax:
            s = vmax / n
            for i in range(dim):
                u[i] *= s


@njit(cache=True)
def _rk4(  # type: ignore[no-untyped-def]
    flow, observe, scene, x, q, obs, p, cfg, dim, h, k1, out, y, k2, k3, k4
):  # pragma: no cover - compiled
    """out = x + (h/6)(k1 + 2k2 + 2k3 + k4), as :func:`hybridnav.hybrid.solver._rk4`."""
    for i in range(dim):
        y[i] = x[i] + (0.5 * h) * k1[i]
    _flow_map(flow, observe, scene, y, q, obs, p, cfg, dim, k2)
    for i in range(dim):
        y[i] = x[i] + (0.5 * h) * k2[i]
    _flow_map(flow, observe, scene, y, q, obs, p, cfg, dim, k3)
    for i in range(dim):
        y[i] = x[i] + h * k3[i]
    _flow_map(flow, observe, scene, y, q, obs, p, cfg, dim, k4)
    for i in range(dim):
        out[i] = x[i] + (h / 6.0) * (((k1[i] + 2.0 * k2[i]) + 2.0 * k3[i]) + k4[i])


@njit(cache=True)
def _monitor(clearance, true_scene, x, cfg, dim):  # type: ignore[no-untyped-def]  # pragma: no cover
    """(clearance − r, stop code) as the runner's monitor decides them."""
    c = clearance(true_scene, x) - cfg[11]
    if c < 0.0:
        return c, COLLISION
    n2 = 0.0
    for i in range(dim):
        n2 += x[i] * x[i]
    if math.sqrt(n2) <= cfg[10]:
        return c, REACHED
    return c, RUNNING


@njit(cache=True)
def _record(n, t, j, x, f, q, clear, T, J, X, U, Q, C):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Row n of the arc: t, j, x, u = f, q and the clearance (the reference's ArcRecorder.add)."""
    T[n] = t
    J[n] = j
    for i in range(x.shape[0]):
        X[n, i] = x[i]
        U[n, i] = f[i]
    for i in range(q.shape[0]):
        Q[n, i] = q[i]
    C[n] = clear


@njit(EPISODE_SIGNATURE, cache=True)
def episode(  # type: ignore[no-untyped-def]
    observe,
    flow,
    in_jump_set,
    in_flow_set,
    jump,
    clearance,
    scene,
    true_scene,
    p,
    cfg,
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
    jump_rows,
    row0,
    steps_end,
):  # pragma: no cover - compiled
    """Run the episode until it stops, a chunk's rows are full or ``steps_end`` steps.

    Returns the rows written (the stop code is ``st[8]``, RUNNING when the chunk ended
    first; ``st[10]`` counts the jumps in total, and the global row before each jump of
    this chunk is in ``jump_rows``, which holds as many entries as the chunk has rows).
    """
    dim = int(cfg[15])
    nq = q.shape[0]
    cap = T.shape[0]
    f = st[ST_F : ST_F + dim]
    anchor = st[ST_ANCHOR : ST_ANCHOR + dim]
    x_new = x.copy()
    x_mid = x.copy()
    q_after = q.copy()
    y = x.copy()
    k2 = x.copy()
    k3 = x.copy()
    k4 = x.copy()
    t = st[0]
    j = int(st[1])
    last_jump_t = st[2]
    consecutive = int(st[3])
    neither = int(st[4])
    steps = int(st[5])
    stall_t = st[6]
    clear = st[7]
    stop = int(st[8])
    n_jumps = int(st[10])
    jumps0 = n_jumps
    t_max = cfg[0]
    dt = cfg[1]
    max_disp = cfg[2]
    dwell = cfg[3]
    max_consec = int(cfg[4])
    max_jumps = int(cfg[5])
    ev_tol = cfg[6]
    stall_window = cfg[7]
    stall_distance = cfg[8]
    stall_radius = cfg[9]
    budget = int(cfg[13])
    jump_priority = cfg[14] != 0.0
    t_end = t_max * (1.0 - 1e-12)
    n = 0

    if st[9] == 0.0:  # the first call: f, the monitor and the first row
        st[9] = 1.0
        _flow_map(flow, observe, scene, x, q, obs, p, cfg, dim, f)
        clear, stop = _monitor(clearance, true_scene, x, cfg, dim)
        for i in range(dim):
            anchor[i] = x[i]
        stall_t = 0.0
        _record(n, t, j, x, f, q, clear, T, J, X, U, Q, C)
        n += 1

    for _ in range(budget * (max_consec + 1) + 1):
        if stop != RUNNING:
            break
        if t >= t_end:
            stop = T_MAX
            break
        if steps >= budget:
            stop = MAX_STEPS
            break
        if steps >= steps_end or n + 2 > cap:
            break  # the chunk is full: the driver collects it and calls again
        observe(scene, x, obs)
        in_jump = in_jump_set(x, q, obs, p)
        in_flow = True
        blocked_by_dwell = False
        if in_jump:
            in_flow = in_flow_set(x, q, obs, p)
            if jump_priority:
                allowed = (t - last_jump_t >= dwell) or not in_flow
                blocked_by_dwell = not allowed
            else:
                allowed = not in_flow
            if allowed:
                jump(x, q, obs, p, q_after)
                jump_rows[n_jumps - jumps0] = row0 + n - 1
                n_jumps += 1
                for i in range(nq):
                    q[i] = q_after[i]
                j += 1
                consecutive += 1
                last_jump_t = t
                _flow_map(flow, observe, scene, x, q, obs, p, cfg, dim, f)
                _record(n, t, j, x, f, q, clear, T, J, X, U, Q, C)
                n += 1
                if consecutive > max_consec or n_jumps > max_jumps:
                    stop = ZENO
                    break
                continue
        elif not in_flow_set(x, q, obs, p):
            neither += 1

        # -- flow for one step --------------------------------------------------------------
        h = min(dt, t_max - t)
        s2 = 0.0
        for i in range(dim):
            s2 += f[i] * f[i]
        speed = math.sqrt(s2)
        if max_disp == max_disp and speed * h > max_disp:
            h = max_disp / speed
        if blocked_by_dwell:
            h = min(h, max(last_jump_t + dwell - t, 1e-12))
        _rk4(flow, observe, scene, x, q, obs, p, cfg, dim, h, f, x_new, y, k2, k3, k4)
        if not in_jump:
            observe(scene, x_new, obs)
            if in_jump_set(x_new, q, obs, p):
                lo = 0.0
                hi = h
                for _halving in range(64):
                    if not ((hi - lo) * speed > ev_tol and hi - lo > 1e-15):
                        break
                    mid = 0.5 * (lo + hi)
                    _rk4(flow, observe, scene, x, q, obs, p, cfg, dim, mid, f, x_mid, y, k2, k3, k4)
                    observe(scene, x_mid, obs)
                    if in_jump_set(x_mid, q, obs, p):
                        hi = mid
                        for i in range(dim):
                            x_new[i] = x_mid[i]
                    else:
                        lo = mid
                h = hi
        for i in range(dim):
            x[i] = x_new[i]
        t += h
        steps += 1
        consecutive = 0
        _flow_map(flow, observe, scene, x, q, obs, p, cfg, dim, f)
        clear, stop = _monitor(clearance, true_scene, x, cfg, dim)
        if stop == RUNNING and stall_window == stall_window:
            d2 = 0.0
            for i in range(dim):
                d2 += (x[i] - anchor[i]) * (x[i] - anchor[i])
            if math.sqrt(d2) > stall_distance:
                for i in range(dim):
                    anchor[i] = x[i]
                stall_t = t
            else:
                r2 = 0.0
                for i in range(dim):
                    r2 += x[i] * x[i]
                if t - stall_t >= stall_window and math.sqrt(r2) > stall_radius:
                    stop = STALLED
        _record(n, t, j, x, f, q, clear, T, J, X, U, Q, C)
        n += 1
    else:
        stop = MAX_STEPS

    st[0] = t
    st[1] = j
    st[2] = last_jump_t
    st[3] = consecutive
    st[4] = neither
    st[5] = steps
    st[6] = stall_t
    st[7] = clear
    st[8] = stop
    st[10] = n_jumps
    return n
