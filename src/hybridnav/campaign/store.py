"""A campaign's rows on disk: one file per finished chunk, merged into one table.

Layout of a campaign's output directory::

    manifest.json        the campaign (every default filled in) and its fingerprint
    runs.parquet         the merged rows (runs.csv without pyarrow)
    runs.parts/          part-000001.parquet, ...: chunks not merged yet

A chunk's rows are written to a new part file (to a temporary name, then renamed, so
a part is either complete or absent) as soon as the chunk finishes; :meth:`compact`
merges the parts into the main file, again through a rename.  A run killed at any
moment leaves only complete files, and the keys in them are the runs already done.
When a key occurs twice (a run repeated after an ``error``), the later row wins.
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hybridnav.campaign.verdicts import VERDICT_NAMES
from hybridnav.errors import HybridnavError

if TYPE_CHECKING:
    from hybridnav.campaign.model import Campaign

__all__ = [
    "COLUMNS",
    "KEY_COLUMNS",
    "TIMING_COLUMNS",
    "NullableBool",
    "RunStore",
    "Table",
    "n_rows",
    "parquet_available",
    "read_rows",
    "row_key",
    "select",
]


class NullableBool:
    """The type of a verdict column: True, False or None (the claim does not apply);
    object arrays in a table, nullable booleans in Parquet, ``true``/``false``/empty in
    CSV."""


COLUMNS: tuple[tuple[str, type], ...] = (
    ("world_group", str),
    ("world_kind", str),
    ("world_index", int),
    ("world_seed", int),
    ("n_obstacles", int),
    ("start_index", int),
    ("start_x", float),
    ("start_y", float),
    ("start_z", float),
    ("controller", str),
    ("controller_type", str),
    ("status", str),
    ("reached", bool),
    ("collided", bool),
    ("final_distance", float),
    ("min_clearance", float),
    ("time", float),
    ("path_length", float),
    ("straight_distance", float),
    ("jumps", int),
    ("steps", int),
    ("wall_time_s", float),
    ("message", str),
    ("cpu_time_s", float),
    ("run_seed", int),
    ("start_heading_deg", float),
    *((name, NullableBool) for name in VERDICT_NAMES),
)
"""The columns of a row, in file order, with their types (start_z is NaN in 2D; the
verdict columns ``ok_*`` of :mod:`hybridnav.campaign.verdicts` are null where a claim
does not apply)."""

_ADDED_COLUMNS: dict[str, Any] = {
    "cpu_time_s": math.nan,
    "run_seed": 0,
    "start_heading_deg": math.nan,
    **{name: None for name in VERDICT_NAMES},
}
"""Columns added after the first campaigns ran, with the value rows written before them
read as (null verdicts: not computed)."""

TIMING_COLUMNS = ("wall_time_s", "cpu_time_s")
"""The columns that differ between executions of the same run (everything else is a
function of the campaign and the row's key)."""

KEY_COLUMNS = ("world_group", "world_index", "start_index", "controller")
"""The columns that identify a run."""

Table = dict[str, np.ndarray]
"""Rows as columns: object arrays for strings, int64, float64, bool."""

_NAMES = tuple(n for n, _ in COLUMNS)
_TYPES = dict(COLUMNS)


def parquet_available() -> bool:
    """Whether pyarrow is installed (the ``parquet`` extra)."""
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def row_key(row: Mapping[str, Any]) -> tuple[str, int, int, str]:
    """The key of a row: (world group, world index, start index, controller)."""
    return (
        str(row["world_group"]),
        int(row["world_index"]),
        int(row["start_index"]),
        str(row["controller"]),
    )


def _columns_of(rows: Sequence[Mapping[str, Any]]) -> dict[str, list[Any]]:
    return {n: [r[n] for r in rows] for n in _NAMES}


def _verdict(x: Any) -> bool | None:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return None
    return bool(x)


def _to_table(cols: Mapping[str, Sequence[Any]]) -> Table:
    out: Table = {}
    size = len(cols["world_group"]) if "world_group" in cols else 0
    for n, tp in COLUMNS:
        v = cols.get(n)
        if v is None:
            v = [_ADDED_COLUMNS[n]] * size if n in _ADDED_COLUMNS else []
        if tp is NullableBool:
            arr = np.empty(len(v), dtype=object)
            arr[:] = [_verdict(x) for x in v]
            out[n] = arr
        elif tp is str:
            out[n] = np.array([str(x) if x is not None else "" for x in v], dtype=object)
        elif tp is int:
            out[n] = np.array(v, dtype=np.int64)
        elif tp is float:
            out[n] = np.array([math.nan if x is None else x for x in v], dtype=np.float64)
        else:
            out[n] = np.array(v, dtype=bool)
    return out


def _n_rows(t: Table) -> int:
    return len(t["world_group"])


def _concat(tables: Sequence[Table]) -> Table:
    if not tables:
        return _to_table({})
    return {n: np.concatenate([t[n] for t in tables]) for n in _NAMES}


def _take(t: Table, idx: np.ndarray) -> Table:
    return {n: v[idx] for n, v in t.items()}


# -- the two file formats -------------------------------------------------------------------


def _as_list(v: Sequence[Any]) -> list[Any]:
    tolist = getattr(v, "tolist", None)
    return list(tolist()) if callable(tolist) else list(v)


def _write_parquet(cols: Mapping[str, Sequence[Any]], path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    types = {
        str: pa.string(),
        int: pa.int64(),
        float: pa.float64(),
        bool: pa.bool_(),
        NullableBool: pa.bool_(),
    }
    table = pa.table({n: pa.array(_as_list(cols[n]), type=types[tp]) for n, tp in COLUMNS})
    pq.write_table(table, path)


def _read_parquet(path: Path) -> Table:
    import pyarrow.parquet as pq

    return _to_table(pq.read_table(path).to_pydict())


def _csv_cell(v: Any, tp: type) -> str:
    if tp is NullableBool:
        return "" if v is None else ("true" if v else "false")
    if tp is bool:
        return "true" if v else "false"
    if tp is float:
        return repr(float(v))
    return str(v)


def _write_csv(cols: Mapping[str, Sequence[Any]], path: Path) -> None:
    lists = {name: _as_list(cols[name]) for name in _NAMES}
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(_NAMES)
        for i in range(len(lists["world_group"])):
            w.writerow([_csv_cell(lists[name][i], tp) for name, tp in COLUMNS])


def _read_csv(path: Path) -> Table:
    with path.open(newline="", encoding="utf-8") as f:
        r = csv.reader(f)
        header = next(r, None)
        if header is None:
            return _to_table({})
        raw: dict[str, list[Any]] = {h: [] for h in header}
        for rec in r:
            for h, v in zip(header, rec, strict=True):
                raw[h].append(v)
    cols: dict[str, list[Any]] = {}
    for n, tp in COLUMNS:
        cells = raw.get(n)
        if cells is None:
            if n in _ADDED_COLUMNS:
                continue
            raise HybridnavError(f"{path}: column {n!r} is missing")
        if tp is NullableBool:
            cols[n] = [None if x == "" else x == "true" for x in cells]
        elif tp is bool:
            cols[n] = [x == "true" for x in cells]
        elif tp is int:
            cols[n] = [int(x) for x in cells]
        elif tp is float:
            cols[n] = [float(x) for x in cells]
        else:
            cols[n] = cells
    return _to_table(cols)


_WRITERS = {"parquet": _write_parquet, "csv": _write_csv}
_READERS = {"parquet": _read_parquet, "csv": _read_csv}


def _atomic(path: Path, write: Any, cols: Mapping[str, Any]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(cols, tmp)
    os.replace(tmp, path)


# -- the store ------------------------------------------------------------------------------


class RunStore:
    """The rows of one campaign in one directory (see the module docstring)."""

    def __init__(self, out_dir: Path, fmt: str) -> None:
        if fmt not in _WRITERS:
            raise HybridnavError(f"format: must be parquet or csv, got {fmt!r}")
        self.out_dir = Path(out_dir)
        self.fmt = fmt
        self.rows_path = self.out_dir / f"runs.{fmt}"
        self.parts_dir = self.out_dir / "runs.parts"
        self._seq = max((self._seq_of(p) for p in self._parts()), default=0)

    @staticmethod
    def _seq_of(p: Path) -> int:
        return int(p.stem.split("-")[-1])

    @staticmethod
    def existing_format(out_dir: Path) -> str | None:
        """The format of the rows already in ``out_dir`` (None: no rows yet)."""
        for fmt in ("parquet", "csv"):
            if (out_dir / f"runs.{fmt}").exists() or any(
                (out_dir / "runs.parts").glob(f"part-*.{fmt}")
            ):
                return fmt
        return None

    @classmethod
    def open(cls, out_dir: Path, campaign: Campaign, fmt: str | None = None) -> RunStore:
        """The store of ``campaign`` in ``out_dir`` (created if needed).

        Refuses a directory that holds the rows of a campaign with another
        fingerprint, or rows in another format than ``fmt``.  ``fmt`` None: the
        existing rows' format, else Parquet when pyarrow is installed, else CSV.
        """
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        existing = cls.existing_format(out_dir)
        if fmt is not None and existing is not None and fmt != existing:
            raise HybridnavError(
                f"{out_dir}: --format: the directory already holds {existing} rows; "
                f"resume with --format {existing} or use another --out"
            )
        chosen = fmt or existing or ("parquet" if parquet_available() else "csv")
        if chosen == "parquet" and not parquet_available():
            raise HybridnavError(
                f"{out_dir}: Parquet rows need pyarrow: pip install 'hybridnav[parquet]' "
                "(or start a new --out with --format csv)"
            )
        manifest = out_dir / "manifest.json"
        fp = campaign.fingerprint
        if manifest.exists():
            try:
                old = json.loads(manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError) as e:
                raise HybridnavError(f"{manifest}: unreadable: {e}") from None
            if old.get("fingerprint") != fp:
                raise HybridnavError(
                    f"{out_dir}: --out: holds the rows of another campaign "
                    f"({old.get('campaign')!r}, fingerprint {old.get('fingerprint')}; this "
                    f"spec: {fp}); only worlds[].count, starts.per_world, expect_reached, "
                    "expect_verdicts, name and description may change between runs into one "
                    "directory"
                )
        tmp = manifest.with_name("manifest.json.tmp")
        tmp.write_text(
            json.dumps(
                {
                    "campaign": campaign.name,
                    "fingerprint": fp,
                    "format": chosen,
                    "spec": campaign.normalized,
                },
                indent=2,
                ensure_ascii=False,
            )
            + "\n",
            encoding="utf-8",
        )
        os.replace(tmp, manifest)
        return cls(out_dir, chosen)

    def _parts(self) -> list[Path]:
        if not self.parts_dir.is_dir():
            return []
        return sorted(self.parts_dir.glob(f"part-*.{self.fmt}"), key=self._seq_of)

    def append(self, rows: Sequence[Mapping[str, Any]]) -> Path | None:
        """Write the rows of one finished chunk as a new part file."""
        if not rows:
            return None
        self.parts_dir.mkdir(parents=True, exist_ok=True)
        self._seq += 1
        path = self.parts_dir / f"part-{self._seq:06d}.{self.fmt}"
        _atomic(path, _WRITERS[self.fmt], _columns_of(rows))
        return path

    def read(self) -> Table:
        """Every row on disk, one per key (the last written), sorted by key."""
        read = _READERS[self.fmt]
        tables = []
        if self.rows_path.exists():
            tables.append(read(self.rows_path))
        tables.extend(read(p) for p in self._parts())
        t = _concat(tables)
        last: dict[tuple[str, int, int, str], int] = {}
        for i, key in enumerate(_keys(t)):
            last[key] = i
        order = sorted(last, key=lambda k: k)
        return _take(t, np.array([last[k] for k in order], dtype=np.int64))

    def done_keys(self) -> set[tuple[str, int, int, str]]:
        """The keys of the runs on disk, except those that ended in ``error``."""
        t = self.read()
        return {k for k, s in zip(_keys(t), t["status"], strict=True) if s != "error"}

    def compact(self) -> Path:
        """Merge the part files into the main file; returns its path."""
        parts = self._parts()
        if not parts and self.rows_path.exists():
            return self.rows_path
        t = self.read()
        _atomic(self.rows_path, _WRITERS[self.fmt], t)
        for p in parts:
            p.unlink()
        try:
            self.parts_dir.rmdir()
        except OSError:  # not empty (a leftover temporary file) or absent
            pass
        return self.rows_path


def _keys(t: Table) -> Iterable[tuple[str, int, int, str]]:
    return zip(
        (str(v) for v in t["world_group"]),
        (int(v) for v in t["world_index"]),
        (int(v) for v in t["start_index"]),
        (str(v) for v in t["controller"]),
        strict=True,
    )


def read_rows(path: Path) -> Table:
    """The rows of a campaign: its output directory, or a runs.parquet / runs.csv file."""
    path = Path(path)
    if path.is_dir():
        fmt = RunStore.existing_format(path)
        if fmt is None:
            raise HybridnavError(f"{path}: no campaign rows here")
        return RunStore(path, fmt).read()
    if path.suffix == ".parquet":
        return _read_parquet(path)
    if path.suffix == ".csv":
        return _read_csv(path)
    raise HybridnavError(f"{path}: not a campaign directory, .parquet or .csv file")


def n_rows(t: Table) -> int:
    """The number of rows of a table."""
    return _n_rows(t)


def select(t: Table, mask: np.ndarray) -> Table:
    """The rows of ``t`` where ``mask`` is true."""
    return _take(t, np.flatnonzero(mask))
