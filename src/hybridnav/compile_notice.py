"""One line on standard error when numba compiles hybridnav's kernels (the first run).

The kernels are compiled lazily, at their first call, and cached on disk (``cache=True``):
a first run compiles what it uses, later runs load it.  Numba reports a compilation (a
cache miss, never a cache load) as a ``numba:compile`` event; the listener here prints
:data:`MESSAGE` at the first one in the process, so a new user's first, slower run says
why it is slow.  It speaks only to a terminal (a captured or redirected standard error
stays clean) unless ``HYBRIDNAV_COMPILE_NOTICE=1``; ``HYBRIDNAV_COMPILE_NOTICE=0``
silences it.
"""

from __future__ import annotations

import os
import sys
from typing import Any

from numba.core import event

MESSAGE = "hybridnav: compiling kernels, first run only (cached afterwards)"

ENV = "HYBRIDNAV_COMPILE_NOTICE"


class CompileNotice(event.Listener):
    """Prints :data:`MESSAGE` once, at the first ``numba:compile`` event."""

    def __init__(self) -> None:
        self.said = False

    def on_start(self, ev: Any) -> None:
        if self.said:
            return
        self.said = True
        wanted = os.environ.get(ENV)
        if wanted == "0" or (wanted != "1" and not sys.stderr.isatty()):
            return
        print(MESSAGE, file=sys.stderr, flush=True)

    def on_end(self, ev: Any) -> None:
        return None


def install() -> None:
    """Register the notice with numba (once per process; the kernel modules call it)."""
    if not any(isinstance(x, CompileNotice) for x in event._registered["numba:compile"]):
        event.register("numba:compile", CompileNotice())
