"""Helpers shared by the numba-backed hot paths."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray


class LazyEntry:
    """A kernel's compiled CPython wrapper for one explicit signature, bound at first use.

    Declared as a class attribute (``_observe = LazyEntry(kernel, signature)``): the first
    access compiles the signature (or loads it from numba's disk cache) and replaces the
    attribute by the wrapper, so later calls skip the dispatcher's argument typing (~0.25
    µs of a ~0.5 µs call) and nothing compiles at import — a 2D run never compiles a 3D
    kernel.  The wrapper converts scalar arguments (an int for a float) and refuses a
    wrong type with TypeError; array arguments must have the signature's dtype and
    layout (the callers pass buffers they built themselves).
    """

    def __init__(self, kernel: Any, signature: Any) -> None:
        self.kernel = kernel
        self.signature = signature
        self.name = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj: Any, owner: type | None = None) -> Callable[..., Any]:
        entry = self.kernel.compile(self.signature)
        fn: Callable[..., Any] = entry if callable(entry) else self.kernel
        if owner is not None and self.name:
            setattr(owner, self.name, staticmethod(fn))
        return fn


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
