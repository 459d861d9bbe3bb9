"""What the subcommands share: JSON and table output, the progress bar, loading a
scenario argument, the exit statuses."""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from hybridnav.errors import ParameterError, ScenarioError

if TYPE_CHECKING:
    from hybridnav.scenario import Scenario
import logging

PROG = "hybridnav"
EXIT_OK = 0
EXIT_FAILED_RUN = 1
EXIT_INVALID = 2

_log = logging.getLogger("hybridnav.cli")


def _jsonable(obj: Any) -> Any:
    """Plain JSON values: numpy scalars and arrays, tuples, paths; NaN and ±inf -> null.

    JSON has no NaN or Infinity (``json.loads`` of other tools refuses them), so a
    non-finite number — e.g. the clearance of a world without obstacles — becomes null.
    """
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, bool) or obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    tolist = getattr(obj, "tolist", None)
    if callable(tolist):  # numpy scalar or array
        return _jsonable(tolist())
    return str(obj)


def _dump_json(obj: Any, out: IO[str]) -> None:
    out.write(json.dumps(_jsonable(obj), indent=2, allow_nan=False, ensure_ascii=False))
    out.write("\n")


def _silence_stdout() -> None:
    """After a broken pipe (``hybridnav ... | head``): send the rest to /dev/null.

    Python's recommended handling: without it the interpreter reports the pipe again
    when it flushes standard output at exit.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout has no file descriptor (e.g. captured)
        pass


def _fmt(v: Any, digits: int = 4) -> str:
    """A number for a table: compact, '-' for missing, 'inf' for infinities."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "-"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.{digits}g}"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_fmt(x, digits) for x in v) + ")"
    return str(v)


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], right: Sequence[bool]) -> str:
    """A plain-text table with aligned columns."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(
            c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right, strict=True)
        ).rstrip()

    out = [line(headers), line(["-" * w for w in widths])]
    out.extend(line(r) for r in rows)
    return "\n".join(out)


def _runs_bar_class() -> Any:
    """A tqdm class whose bar format can show ``{runs_done}/{runs_total}``: the counts of
    whole runs (the runner reports fractions of a run; "1.0/14.0 runs" reads badly)."""
    from tqdm import tqdm

    class _RunsBar(tqdm):
        @property
        def format_dict(self) -> dict[str, Any]:
            d = dict(super().format_dict)
            total = d.get("total")
            d["runs_done"] = int(d.get("n") or 0)
            d["runs_total"] = "?" if total is None else int(total)
            return d

    return _RunsBar


class _Progress:
    """A tqdm bar on standard error fed by the runner's ``progress(done, total)`` calls.

    ``delay=1.0``: runs shorter than a second show no bar at all.  The bar fills with the
    fractions of a run; the counts it shows are whole runs (``3/14 runs``).
    """

    def __init__(self, enabled: bool, desc: str) -> None:
        self._bar: Any = None
        if enabled:
            self._bar = _runs_bar_class()(
                total=None,
                desc=desc,
                delay=1.0,
                file=sys.stderr,
                leave=False,
                dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {runs_done}/{runs_total} runs "
                "[{elapsed}<{remaining}]",
            )

    def text(self) -> str:
        """What the bar shows now ('' when disabled)."""
        return "" if self._bar is None else str(self._bar)

    def __call__(self, done: float, total: float) -> None:
        bar = self._bar
        if bar is None:
            return
        if bar.total != total:
            bar.total = total
        step = done - bar.n
        if step >= 0:
            bar.update(step)
        else:  # the runner restarted its count: follow it
            bar.n = done
            bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _load(arg: str) -> Scenario:
    from hybridnav.scenario import load_scenario

    return load_scenario(arg)


def _runs_table(runs: Sequence[Mapping[str, Any]], count: str, path_header: str) -> str:
    """One row per start: start, status, time, ``count`` (a key of each run), min
    clearance and path length."""
    headers = ["#", "start", "status", "time [s]", count, "min clearance [m]", path_header]
    rows = [
        [
            str(i),
            _fmt(r.get("start"), 4),
            str(r.get("status")),
            _fmt(r.get("time"), 5),
            _fmt(r.get(count)),
            _fmt(r.get("min_clearance"), 4),
            _fmt(r.get("path_length"), 5),
        ]
        for i, r in enumerate(runs)
    ]
    return _table(headers, rows, [True, False, False, True, True, True, True])


def _as_scenario_error(e: ParameterError, label: str) -> ScenarioError:
    from hybridnav.scenario import parameter_error_to_scenario_error

    return parameter_error_to_scenario_error(e, label)


def _error(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return EXIT_INVALID
