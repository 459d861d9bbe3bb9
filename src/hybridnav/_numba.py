"""Helpers shared by the numba-backed hot paths."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray


def fast_entry(fn: Any) -> Callable[..., Any]:
    """The compiled CPython wrapper of a numba kernel with one explicit signature.

    Calling it skips the dispatcher's argument typing (~0.15 µs of a ~0.5 µs call).
    Safe where the array arguments are buffers the caller built itself with the
    signature's dtype and layout; scalar arguments are still converted (or refused with
    TypeError) by the wrapper.  Falls back to the dispatcher if numba's internals differ.
    """
    try:
        (sig,) = fn.signatures
        ep = fn.overloads[sig].entry_point
    except (AttributeError, KeyError, TypeError, ValueError):
        return fn
    return ep if callable(ep) else fn


def pack_scene(
    obstacles: Sequence[Any], workspace: Any, origin: Sequence[float]
) -> NDArray[np.float64]:
    """The packed scene layout of the 2D and 3D kernels, one read-only float64 array:

    ``[b, workspace offset or −1, offset of each obstacle record, d(0, O_i) for each,
    the obstacle records, the workspace record]`` — each shape contributes its ``_rec``.
    """
    n = len(obstacles)
    recs = [o._rec for o in obstacles]
    if workspace is not None:
        recs.append(workspace._rec)
    head = np.empty(2 + 2 * n)
    head[0] = n
    off = len(head)
    for i, r in enumerate(recs[:n]):
        head[2 + i] = off
        off += len(r)
    head[1] = off if workspace is not None else -1.0
    head[2 + n :] = [o.distance(tuple(origin)) for o in obstacles]  # d(0, O_i)
    data = np.concatenate([head, *recs]) if recs else head
    data = np.ascontiguousarray(data, dtype=np.float64)
    data.setflags(write=False)
    return data
