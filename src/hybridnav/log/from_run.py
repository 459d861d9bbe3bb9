"""MCAP logs of simulated runs (``hybridnav run --mcap FILE``) and of physics runs
(``hybridnav sim --mcap FILE``, :func:`write_physics_mcap`).

**Simulated runs** (:func:`write_scenario_mcap`).

The simulator stores the hybrid arc (t, j, x, q) of each start, not the messages a robot
would exchange, so they are rebuilt from it at fixed rates:

- ``/odom`` and ``/tf`` at ``odom_rate``: the pose at the last arc row at or before the
  sample time (after a jump: the row after it), in the user's frame (target added back);
  the heading is the arc's for a unicycle, else the direction of motion (a point robot
  has none: the last direction it moved in, 0 before it moves); (ν, ω) are a
  unicycle's inputs as the arc holds them, else the finite differences of the arc over
  the row's step;
- ``/cmd_vel``: the same (ν, ω) as the command (the sampled plant applies the command);
- ``/hybridnav/mode``, ``/hybridnav/hit_point``, ``/hybridnav/state`` at ``odom_rate``
  and at every jump (the row before and the row after it, so no switch is missed);
- ``/scan`` at ``scan_rate``: **synthesised** from the true world with
  :class:`~hybridnav.sensors.lidar2d.Lidar2D` at the logged pose — with the scenario's
  LiDAR (range, resolution, noise drawn from a generator seeded by (seed, start, 1):
  *not* the draws the controller saw) for ``sensing: lidar``, and for ``sensing: map``
  with ``map_scan_range`` (default 3 m) at 1°.  ``scan_rate=None`` omits the scans.

Only 2D scenarios can be logged (ValueError otherwise).

**Physics runs** (:func:`write_physics_mcap`): the MuJoCo loop records what the robot
exchanged, so nothing is synthesised — ``/scan`` holds the scans the controller read (one
per control update, the LiDAR's rate), ``/cmd_vel`` the (ν, ω) sent to the wheels at
each update, ``/hybridnav/*`` the mode, hit point and state after each update, and
``/odom``, ``/tf`` the body's pose at the run's record rate (20 Hz) with (ν, ω) the finite
differences of the recorded poses (the pose (x1, x2, θ) of (4.43), the user's frame).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.log.mcap_log import McapLog

if TYPE_CHECKING:
    from hybridnav.hybrid.arc import HybridArc
    from hybridnav.runner import RunResult, ScenarioResult
    from hybridnav.scenario import Scenario
    from hybridnav.sim.run import PhysicsRun
    from hybridnav.sim.runner import PhysicsResult

__all__ = [
    "DEFAULT_MAP_SCAN_RANGE",
    "run_samples",
    "write_physics_mcap",
    "write_physics_run",
    "write_run",
    "write_scenario_mcap",
]

DEFAULT_MAP_SCAN_RANGE = 3.0
"""Range (m) of the scans synthesised for a map-sensed scenario."""


def _headings(arc: HybridArc) -> NDArray[np.float64]:
    """θ at every row: the arc's (unicycle), else the direction of motion, carried over."""
    given = getattr(arc, "heading", None)
    if given is not None:
        return np.asarray(given, dtype=float)
    x = arc.x
    out = np.zeros(len(arc))
    th = 0.0
    for i in range(len(arc) - 1):
        dx = x[i + 1] - x[i]
        if float(dx @ dx) > 1e-24:
            th = math.atan2(float(dx[1]), float(dx[0]))
        out[i] = th
    if len(arc):
        out[-1] = th
    return out


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _velocities(arc: HybridArc, heading: NDArray[np.float64]) -> NDArray[np.float64]:
    """(ν, ω) over each row's step: ν the displacement along θ per second, ω = Δθ/Δt; a
    row followed by a jump (no step) and the last row repeat the previous row's."""
    n = len(arc)
    out = np.zeros((n, 2))
    for i in range(n):
        dt = float(arc.t[i + 1] - arc.t[i]) if i + 1 < n else 0.0
        if dt <= 0.0:
            if i > 0:
                out[i] = out[i - 1]
            continue
        d = arc.x[i + 1] - arc.x[i]
        th = float(heading[i])
        out[i, 0] = (float(d[0]) * math.cos(th) + float(d[1]) * math.sin(th)) / dt
        out[i, 1] = _wrap(float(heading[i + 1]) - th) / dt
    return out


def run_samples(arc: HybridArc, rate: float) -> NDArray[np.int64]:
    """Arc rows logged at ``rate`` Hz: for each sample time k/rate ≤ t_end the last row
    with t ≤ k/rate, plus the rows on either side of every jump; sorted, unique."""
    if not (rate > 0.0 and math.isfinite(rate)):
        raise ValueError(f"rate must be a finite number > 0 Hz, got {rate!r}")
    t = arc.t
    if len(t) == 0:
        return np.zeros(0, dtype=np.int64)
    times = np.arange(0.0, float(t[-1]) + 1e-12, 1.0 / rate)
    rows = np.searchsorted(t, times + 1e-12, side="right") - 1
    jump_rows = [e.index for e in arc.jumps] + [e.index + 1 for e in arc.jumps]
    allrows = np.concatenate([rows, np.asarray(jump_rows, dtype=np.int64), [len(t) - 1]])
    allrows = allrows[(allrows >= 0) & (allrows < len(t))]
    return np.unique(allrows).astype(np.int64)


def _hit_point(q: Any, offset: NDArray[np.float64]) -> tuple[float, float] | None:
    h = getattr(q, "hit_point", None)
    if h is None:
        return None
    hx, hy = float(h[0]), float(h[1])
    if not (math.isfinite(hx) and math.isfinite(hy)):
        return None
    return (hx + float(offset[0]), hy + float(offset[1]))


def _lidar_for(scenario: Scenario, map_scan_range: float) -> Any:
    from hybridnav.sensors.lidar2d import Lidar2D

    sens = scenario.sensing
    if sens.type == "lidar":
        assert sens.range is not None
        res = sens.resolution_deg if sens.resolution_deg is not None else 1.0
        return Lidar2D(
            range=sens.range, resolution_deg=res, noise_std=sens.noise_std, dropout=sens.dropout
        )
    return Lidar2D(range=map_scan_range, resolution_deg=1.0)


def write_run(
    log: McapLog,
    scenario: Scenario,
    run: RunResult,
    index: int = 0,
    *,
    ns: str = "",
    odom_rate: float = 20.0,
    scan_rate: float | None = 5.0,
    map_scan_range: float = DEFAULT_MAP_SCAN_RANGE,
) -> None:
    """Write one run (start ``index`` of ``scenario``) into ``log`` (see the module doc)."""
    if scenario.dimension != 2:
        raise ValueError(f"MCAP logs are written for 2D scenarios, not {scenario.dimension}D")
    arc = run.arc
    if len(arc) == 0:
        return
    off = np.asarray(scenario.target, dtype=float)
    heading = _headings(arc)
    if getattr(arc, "heading", None) is not None and arc.u.ndim == 2 and arc.u.shape[1] == 2:
        vel = np.asarray(arc.u, dtype=float)  # a unicycle's arc holds its inputs (ν, ω)
    else:
        vel = _velocities(arc, heading)
    extra_base = {"controller": scenario.controller_type, "start": index}

    def pose(i: int) -> tuple[float, float, float]:
        return (float(arc.x[i, 0] + off[0]), float(arc.x[i, 1] + off[1]), float(heading[i]))

    for i in run_samples(arc, odom_rate):
        i = int(i)
        t = float(arc.t[i])
        nu, om = float(vel[i, 0]), float(vel[i, 1])
        log.odometry(t, pose(i), nu, om, ns=ns)
        log.command(t, nu, om, ns=ns)
        q = arc.q[i]
        extra = {**extra_base, "j": int(arc.j[i]), "clearance": float(arc.clearance[i])}
        log.state(t, int(arc.m[i]), _hit_point(q, off), extra, ns=ns)
    if scan_rate is None:
        return
    lidar = _lidar_for(scenario, map_scan_range)
    rng = np.random.default_rng([scenario.sensing.seed, index, 1])
    scene = scenario.world.scene
    for i in _scan_rows(arc, scan_rate):
        x = arc.x[i]
        scan = lidar.scan(scene, x, heading=float(heading[i]), rng=rng)
        log.scan(float(arc.t[i]), scan, ns=ns)


def _scan_rows(arc: HybridArc, rate: float) -> Iterable[int]:
    """The last row at or before each time k/rate."""
    if not (rate > 0.0 and math.isfinite(rate)):
        raise ValueError(f"scan_rate must be a finite number > 0 Hz, got {rate!r}")
    t = arc.t
    times = np.arange(0.0, float(t[-1]) + 1e-12, 1.0 / rate)
    rows = np.searchsorted(t, times + 1e-12, side="right") - 1
    return [int(r) for r in rows if r >= 0]


def write_scenario_mcap(
    path: str | Path,
    scenario: Scenario,
    result: ScenarioResult,
    *,
    odom_rate: float = 20.0,
    scan_rate: float | None = 5.0,
    map_scan_range: float = DEFAULT_MAP_SCAN_RANGE,
) -> dict[str, int]:
    """Write every run of a scenario to one MCAP file; returns the message count per topic.

    One start: the topics of :mod:`hybridnav.log.mcap_log` as they are; several starts:
    each under ``/start_<i>`` (its frames under ``start_<i>/``), all from t = 0.
    """
    if scenario.dimension != 2:
        raise ValueError(f"MCAP logs are written for 2D scenarios, not {scenario.dimension}D")
    meta = {"scenario": scenario.name, "controller": scenario.controller_type,
            "sensing": scenario.sensing.type, "starts": str(len(result.runs))}
    with McapLog(path, metadata=meta) as log:
        several = len(result.runs) > 1
        for i, run in enumerate(result.runs):
            write_run(
                log,
                scenario,
                run,
                i,
                ns=f"start_{i}" if several else "",
                odom_rate=odom_rate,
                scan_rate=scan_rate,
                map_scan_range=map_scan_range,
            )
        return dict(log.counts)


def _pose_velocities(t: NDArray[np.float64], poses: NDArray[np.float64]) -> NDArray[np.float64]:
    """(ν, ω) at each recorded pose from the step to the next one (the last repeats the
    previous): ν the displacement along θ per second, ω the heading change per second."""
    n = len(t)
    out = np.zeros((n, 2))
    for i in range(n - 1):
        dt = float(t[i + 1] - t[i])
        if dt <= 0.0:
            out[i] = out[i - 1] if i > 0 else 0.0
            continue
        d = poses[i + 1, :2] - poses[i, :2]
        th = float(poses[i, 2])
        out[i, 0] = (float(d[0]) * math.cos(th) + float(d[1]) * math.sin(th)) / dt
        out[i, 1] = _wrap(float(poses[i + 1, 2]) - th) / dt
    if n > 1:
        out[-1] = out[-2]
    return out


def write_physics_run(
    log: McapLog,
    run: PhysicsRun,
    target: Sequence[float],
    index: int = 0,
    *,
    ns: str = "",
    controller: str = "",
) -> None:
    """Write one physics run into ``log`` (module docstring); ``target`` is the user-frame
    target the run's target-frame poses are shifted by."""
    off = np.asarray(target, dtype=float)
    t = np.asarray(run.t, dtype=float)
    poses = np.asarray(run.poses, dtype=float)
    vel = _pose_velocities(t, poses)
    for i in range(len(t)):
        pose = (float(poses[i, 0] + off[0]), float(poses[i, 1] + off[1]), float(poses[i, 2]))
        log.odometry(float(t[i]), pose, float(vel[i, 0]), float(vel[i, 1]), ns=ns)
    for rec in run.records:
        log.scan(rec.t, rec.scan, ns=ns)
        nu, om = (float(v) for v in rec.command)
        log.command(rec.t, nu, om, ns=ns)
        h = rec.hit_point
        hit = (h[0] + float(off[0]), h[1] + float(off[1])) if math.isfinite(h[0]) else None
        extra = {
            "controller": controller,
            "start": index,
            "pose": [rec.pose[0] + float(off[0]), rec.pose[1] + float(off[1]), rec.pose[2]],
            "d": _json_float(float(rec.obs.d)),
            "n_closest": int(rec.obs.n_closest),
            "u_mod": [_json_float(v) for v in rec.u_mod],
            "nu": nu,
            "omega": om,
        }
        log.state(rec.t, rec.mode, hit, extra, ns=ns)


def _json_float(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def write_physics_mcap(
    path: str | Path, scenario: Scenario, result: PhysicsResult
) -> dict[str, int]:
    """Write every physics run of a scenario (``hybridnav sim``) to one MCAP file; returns
    the message count per topic.  One start: the plain topics; several: each under
    ``/start_<i>``, as :func:`write_scenario_mcap`.  The runs must keep their records
    (``keep_records=True``, the default) for the scans, commands and states."""
    meta = {"scenario": scenario.name, "controller": scenario.controller_type,
            "simulation": "physics (MuJoCo)", "starts": str(len(result.runs))}
    with McapLog(path, metadata=meta) as log:
        several = len(result.runs) > 1
        for i, run in enumerate(result.runs):
            write_physics_run(
                log,
                run,
                scenario.target,
                i,
                ns=f"start_{i}" if several else "",
                controller=scenario.controller_type,
            )
        return dict(log.counts)
