"""Running campaigns: the rows written, resuming, growing, formats, the process pool."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import pytest

from hybridnav.campaign.executors import InProcessExecutor
from hybridnav.campaign.runner import (
    campaign_rows,
    plan_tasks,
    run_campaign,
    task_key,
    world_and_starts,
)
from hybridnav.campaign.spec import Campaign, load_campaign
from hybridnav.campaign.store import (
    COLUMNS,
    TIMING_COLUMNS,
    RunStore,
    Table,
    n_rows,
    parquet_available,
    read_rows,
)
from hybridnav.errors import HybridnavError

S = TypeVar("S")
I = TypeVar("I")
R = TypeVar("R")


def keys_of(t: Table) -> list[tuple[str, int, int, str]]:
    return [
        (str(g), int(w), int(s), str(c))
        for g, w, s, c in zip(
            t["world_group"], t["world_index"], t["start_index"], t["controller"], strict=True
        )
    ]


def same_rows(a: Table, b: Table) -> None:
    """Equal tables, wall time aside (NaN equal to NaN)."""
    assert keys_of(a) == keys_of(b)
    for name, tp in COLUMNS:
        if name in TIMING_COLUMNS:
            continue
        if tp is float:
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)
        else:
            assert list(a[name]) == list(b[name]), name


class StopAfter(InProcessExecutor):
    """In-process, but the campaign is interrupted after ``n`` chunks (Ctrl-C)."""

    def __init__(self, n: int) -> None:
        self.n = n

    def map_unordered(self, fn: Callable[[S, I], R], shared: S, items: Iterable[I]) -> Iterator[R]:
        for i, r in enumerate(super().map_unordered(fn, shared, items)):
            if i == self.n:
                raise KeyboardInterrupt
            yield r


@pytest.fixture
def tiny(tiny_dir: Path) -> Campaign:
    return load_campaign(tiny_dir.parent / "tiny.yaml")


@pytest.fixture
def micro(tmp_path: Path, micro_spec: dict[str, Any], write_spec: Any) -> Campaign:
    return load_campaign(write_spec(tmp_path, micro_spec, "micro.yaml"))


def test_rows_of_a_small_campaign(tiny: Campaign, tiny_dir: Path) -> None:
    out = tiny_dir
    tasks = plan_tasks(tiny)
    assert 20 <= len(tasks) <= 100
    t = read_rows(out)
    assert sorted(keys_of(t)) == sorted(task_key(tiny, x) for x in tasks)
    assert set(t) == {n for n, _ in COLUMNS}
    assert (out / ("runs.parquet" if parquet_available() else "runs.csv")).is_file()
    assert not (out / "runs.parts").exists()  # merged
    for i in range(n_rows(t)):
        g = tiny.group(str(t["world_group"][i]))
        j = int(t["world_index"][i])
        world, starts = world_and_starts(g, j)
        x0 = np.array([t["start_x"][i], t["start_y"][i]])
        np.testing.assert_array_equal(x0, starts[int(t["start_index"][i])])
        assert math.isnan(t["start_z"][i])
        assert t["world_seed"][i] == g.seed + j
        assert t["n_obstacles"][i] == len(world.obstacles)
        assert world.clearance(x0) >= tiny.radius + 0.5 - 1e-12
        assert np.all(np.abs(x0) <= g.starts.extent) and np.linalg.norm(x0) >= 1.5
        assert t["straight_distance"][i] == pytest.approx(np.linalg.norm(x0))
        if t["status"][i] in ("rejected", "error"):
            continue
        assert t["reached"][i] == (t["status"][i] == "reached")
        assert t["collided"][i] == (t["min_clearance"][i] < 0.0)
        assert t["steps"][i] > 0 and t["time"][i] > 0.0 and t["wall_time_s"][i] > 0.0
        if t["reached"][i]:
            assert t["final_distance"][i] <= tiny.goal_tolerance
            assert t["path_length"][i] >= t["straight_distance"][i] - tiny.goal_tolerance
    hybrid = t["controller_type"] == "hybrid_convex_2d"
    assert hybrid.sum() > 0
    assert np.all(t["status"][hybrid] == "reached")  # Theorem 3.1 on these worlds
    assert not np.any(t["collided"][hybrid])
    assert set(t["controller"][t["world_group"] == "disks"]) >= {"hybrid_convex_2d"}
    assert "hybrid-k05" not in set(t["controller"][t["world_group"] == "disks"])


def test_resume_runs_only_the_missing_rows(micro: Campaign, tmp_path: Path) -> None:
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_campaign(micro, out, executor=StopAfter(2), chunk_size=3)
    store = RunStore.open(out, micro)
    assert len(store.done_keys()) == 6  # two chunks of three, each on disk at once
    assert not store.rows_path.exists()
    res = run_campaign(micro, out, chunk_size=5)
    assert res.planned == len(plan_tasks(micro)) > 6
    assert res.skipped == 6 and res.ran == res.planned - 6
    again = run_campaign(micro, out)
    assert again.ran == 0 and again.skipped == again.planned
    fresh = tmp_path / "fresh"
    run_campaign(micro, fresh, chunk_size=7)
    same_rows(read_rows(out), read_rows(fresh))


def test_error_rows_are_run_again(micro: Campaign, tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_campaign(micro, out)
    store = RunStore.open(out, micro)
    t = store.read()
    row = {n: t[n][0].item() if hasattr(t[n][0], "item") else t[n][0] for n, _ in COLUMNS}
    row.update(status="error", message="RuntimeError: a worker died", reached=False)
    store.append([row])
    assert store.read()["status"][0] == "error"  # the later row wins
    assert len(store.done_keys()) == n_rows(t) - 1
    res = run_campaign(micro, out)
    assert res.ran == 1
    same_rows(read_rows(out), t)


def test_growing_a_campaign_keeps_its_rows(
    tmp_path: Path, micro_spec: dict[str, Any], write_spec: Any
) -> None:
    out = tmp_path / "out"
    small = load_campaign(write_spec(tmp_path, micro_spec, "a.yaml"))
    run_campaign(small, out)
    before = read_rows(out)
    micro_spec["worlds"][0]["count"] += 1
    micro_spec["worlds"][0]["starts"]["per_world"] += 1
    big = load_campaign(write_spec(tmp_path, micro_spec, "b.yaml"))
    res = run_campaign(big, out)
    assert res.skipped == n_rows(before) and res.planned == len(plan_tasks(big))
    after = read_rows(out)
    old = {k: i for i, k in enumerate(keys_of(after))}
    idx = np.array([old[k] for k in keys_of(before)])
    same_rows(before, {n: v[idx] for n, v in after.items()})
    # shrinking back: the rows of the larger plan stay on disk, the report leaves them out
    assert n_rows(campaign_rows(small, out)) == n_rows(before)


def test_another_spec_is_refused(
    tmp_path: Path, tiny_dir: Path, tiny_spec: dict[str, Any], write_spec: Any
) -> None:
    tiny_spec["worlds"][0]["seed"] = 99
    other = load_campaign(write_spec(tmp_path, tiny_spec, "b.yaml"))
    with pytest.raises(HybridnavError, match="holds the rows of another campaign"):
        run_campaign(other, tiny_dir)


@pytest.mark.skipif(not parquet_available(), reason="pyarrow (the parquet extra) not installed")
def test_csv_and_parquet_hold_the_same_rows(micro: Campaign, tmp_path: Path) -> None:
    a = run_campaign(micro, tmp_path / "pq", fmt="parquet")
    b = run_campaign(micro, tmp_path / "csv", fmt="csv")
    assert a.rows_path.suffix == ".parquet" and b.rows_path.suffix == ".csv"
    same_rows(read_rows(a.rows_path), read_rows(b.rows_path))
    with pytest.raises(HybridnavError, match="already holds csv rows"):
        run_campaign(micro, tmp_path / "csv", fmt="parquet")


def test_process_pool_gives_the_rows_of_one_process(micro: Campaign, micro_pool_dir: Path) -> None:
    res = run_campaign(micro, micro_pool_dir.parent / "one", chunk_size=100)
    assert res.ran == res.planned > 0
    same_rows(read_rows(micro_pool_dir), read_rows(res.rows_path))


@pytest.mark.slow
def test_a_3d_campaign(tmp_path: Path, write_spec: Any) -> None:
    spec = {
        "name": "c3d",
        "robot": {"radius": 0.2},
        "simulation": {"t_max": 60.0},
        "worlds": [
            {
                "kind": "convex_3d",
                "params": {"n_obstacles": 4, "extent": 5.0, "workspace": "box"},
                "starts": {"per_world": 2, "min_distance": 2.0},
            },
            {
                "kind": "sphere_3d",
                "params": {"n_obstacles": 3, "extent": 5.0},
                "starts": {"per_world": 2, "min_distance": 2.0},
            },
        ],
        "controllers": [
            {"type": "hybrid_convex_3d", "worlds": ["convex_3d"]},
            {"type": "hybrid_sphere_3d", "worlds": ["sphere_3d"]},
        ],
    }
    c = load_campaign(write_spec(tmp_path, spec, "c3d.yaml"))
    res = run_campaign(c, tmp_path / "out")
    t = read_rows(res.rows_path)
    assert n_rows(t) == 4 and np.all(np.isfinite(t["start_z"]))
    for i in range(4):
        world, _ = world_and_starts(c.group(str(t["world_group"][i])), 0)
        x0 = np.array([t["start_x"][i], t["start_y"][i], t["start_z"][i]])
        assert world.dimension == 3 and world.workspace is not None
        assert world.clearance(x0) >= 0.7 - 1e-12
    assert list(t["status"]) == ["reached"] * 4
