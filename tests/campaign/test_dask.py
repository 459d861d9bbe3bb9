"""The Dask path for real: a LocalCluster of two worker processes on 127.0.0.1 runs the
micro campaign and writes the rows the local process pool writes (wall time aside)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybridnav.campaign.executors import DaskExecutor, dask_available
from hybridnav.campaign.runner import run_campaign
from hybridnav.campaign.spec import load_campaign
from hybridnav.campaign.store import COLUMNS, TIMING_COLUMNS, read_rows

pytestmark = pytest.mark.skipif(
    not dask_available(),
    reason="dask.distributed not installed (pip install 'hybridnav[dask]')",
)


@pytest.mark.slow
def test_local_cluster_gives_the_rows_of_the_local_pool(
    micro_pool_dir: Path, tmp_path: Path
) -> None:
    campaign = load_campaign(micro_pool_dir.parent / "micro.yaml")
    with DaskExecutor("local", workers=2) as ex:
        client = ex.client
        info = client.scheduler_info()
        assert len(info["workers"]) == 2
        assert all(w["nthreads"] == 1 for w in info["workers"].values())
        assert all(a.startswith("tcp://127.0.0.1:") for a in info["workers"])
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")
        res = run_campaign(campaign, tmp_path / "dask", executor=ex, chunk_size=4)
    assert res.ran == res.planned and res.executor.startswith("dask (LocalCluster")
    a = read_rows(micro_pool_dir)
    b = read_rows(tmp_path / "dask")
    assert len(a["status"]) == len(b["status"]) == res.planned
    # real runs on both sides (not rows of errors that would agree trivially)
    assert "error" not in set(b["status"]) and "reached" in set(b["status"])
    assert np.all(np.asarray(b["steps"]) > 0)
    for name, tp in COLUMNS:
        if name in TIMING_COLUMNS:
            continue
        if tp is float:
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)
        else:
            assert list(a[name]) == list(b[name]), name


def test_unreachable_scheduler_is_an_input_error() -> None:
    from hybridnav.errors import HybridnavError

    with pytest.raises(HybridnavError, match="cannot connect"):
        DaskExecutor("tcp://127.0.0.1:9", timeout_s=1.0)
