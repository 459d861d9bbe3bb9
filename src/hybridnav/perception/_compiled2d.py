"""The exact 2D map as the episode kernel observes it (:mod:`hybridnav.hybrid._episode`).

:class:`~hybridnav.perception.map2d.MapPerception` on arrays: one call of the packed
scene's kernel fills ``obs = [d, k, px, py, n_closest, seg_d, tilt = 0]``.  Imported only
by a compiled run.
"""

from __future__ import annotations

from numba import njit

import hybridnav.geometry._kernels2d as _k
from hybridnav.hybrid._episode import CLEARANCE, OBSERVE


@njit(cache=True)
def _fill(obs, d, k, cx, cy, count, seg_d):  # type: ignore[no-untyped-def]  # pragma: no cover
    """obs = [d, k, Π, n_closest, seg_d, tilt = 0] (an Observation from a map)."""
    obs[0] = d
    obs[1] = k
    obs[2] = cx
    obs[3] = cy
    obs[4] = count
    obs[5] = seg_d
    obs[6] = 0.0


@njit(OBSERVE.signature, cache=True)
def observe_map(scene, x, obs):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """MapPerception.observe(x) into obs."""
    k, d, cx, cy, count, seg_d = _k.scene_observe(scene, x[0], x[1])
    _fill(obs, d, k, cx, cy, count, seg_d)


@njit(CLEARANCE.signature, cache=True)
def clearance(scene, x):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """World.scene.clearance(x): the distance to every obstacle and to O_0."""
    return _k.scene_clearance(scene, x[0], x[1])


@njit(OBSERVE.signature, cache=True)
def observe_reshaped(scene, x, obs):  # type: ignore[no-untyped-def]  # pragma: no cover
    """ReshapedMapPerception.observe(x) into obs: the nearest modified obstacle, the
    modified workspace complement O^M_0 (index: the scene's obstacle count) included."""
    x1 = x[0]
    x2 = x[1]
    k, d, cx, cy, count, seg_d = _k.scene_observe(scene, x1, x2)
    wo = int(scene[1])
    if wo >= 0:
        dw = _k.scene_workspace_distance(scene, x1, x2)
        if dw < d:
            _, wx, wy, n = _k._ws_closest(scene, wo, x1, x2)
            seg_w = _k._ws_segment_distance(scene, wo, x1, x2, 0.0, 0.0)
            _fill(obs, dw, scene[0], wx, wy, n, seg_w)
            return
    _fill(obs, d, k, cx, cy, count, seg_d)
