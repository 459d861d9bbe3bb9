"""Where a campaign's chunks run: in this process, a local process pool, or Dask.

Each executor has one method, ``map_unordered(fn, shared, items)``: it calls
``fn(shared, item)`` for every item and yields the results as they complete, in any
order, keeping only a bounded number of items in flight — so a campaign's results
stream to disk as chunks finish and neither the queue of work nor the results pile up
in memory.  ``shared`` (the campaign) is sent once per task to a process pool (it is
small) and scattered once to a Dask cluster.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from itertools import islice
from typing import Any, Protocol, TypeVar

from hybridnav.errors import HybridnavError

__all__ = [
    "DaskExecutor",
    "Executor",
    "InProcessExecutor",
    "LocalPoolExecutor",
    "available_cores",
    "dask_available",
    "make_executor",
]

S = TypeVar("S")
I = TypeVar("I")
R = TypeVar("R")

IN_FLIGHT_PER_WORKER = 3
"""Chunks queued per worker: enough to keep it busy, few enough to bound memory."""


def available_cores() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


class Executor(Protocol):
    """What :func:`~hybridnav.campaign.runner.run_campaign` needs of an executor."""

    def map_unordered(
        self, fn: Callable[[S, I], R], shared: S, items: Iterable[I]
    ) -> Iterator[R]: ...

    def describe(self) -> str: ...

    def close(self) -> None: ...


class InProcessExecutor:
    """Runs every chunk here, one after the other (``--workers 1``; tests, debugging)."""

    workers = 1

    def map_unordered(self, fn: Callable[[S, I], R], shared: S, items: Iterable[I]) -> Iterator[R]:
        for item in items:
            yield fn(shared, item)

    def describe(self) -> str:
        return "in-process (1 worker)"

    def close(self) -> None:
        pass

    def __enter__(self) -> InProcessExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _bounded(submit: Callable[[I], Future[R]], items: Iterable[I], limit: int) -> Iterator[R]:
    """Results of ``submit(item)`` as they complete, at most ``limit`` in flight."""
    it = iter(items)
    pending: set[Future[R]] = {submit(x) for x in islice(it, limit)}
    while pending:
        done, pending = wait(pending, return_when=FIRST_COMPLETED)
        for f in done:
            for x in islice(it, 1):
                pending.add(submit(x))
            yield f.result()


class LocalPoolExecutor:
    """A pool of ``workers`` processes on this machine (spawned: safe with numba and
    threads; each worker compiles or loads the numba kernels once, ``cache=True``)."""

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise HybridnavError(f"--workers: must be ≥ 1, got {workers}")
        self.workers = workers
        self._pool = ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("spawn")
        )

    def map_unordered(self, fn: Callable[[S, I], R], shared: S, items: Iterable[I]) -> Iterator[R]:
        def submit(item: I) -> Future[R]:
            return self._pool.submit(fn, shared, item)

        return _bounded(submit, items, IN_FLIGHT_PER_WORKER * self.workers)

    def describe(self) -> str:
        return f"process pool ({self.workers} worker{'s' if self.workers != 1 else ''})"

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> LocalPoolExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def dask_available() -> bool:
    """Whether dask.distributed is installed (the ``dask`` extra)."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


class DaskExecutor:
    """Chunks as tasks on a Dask cluster: ``address`` of its scheduler, or ``"local"``
    for a :class:`distributed.LocalCluster` of ``workers`` processes with one thread
    each, listening on 127.0.0.1 only and without a dashboard.

    The workers must be able to import hybridnav (the same version as here).
    """

    def __init__(self, address: str, workers: int | None = None, timeout_s: float = 30.0) -> None:
        if not dask_available():
            raise HybridnavError(
                "--scheduler: needs dask.distributed: pip install 'hybridnav[dask]'"
            )
        from distributed import Client, LocalCluster

        self._cluster: Any = None
        self.address = address
        if address == "local":
            n = workers if workers is not None else available_cores()
            if n < 1:
                raise HybridnavError(f"--workers: must be ≥ 1, got {n}")
            self._cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=logging.WARNING,
            )
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(address, timeout=timeout_s)
            except (OSError, TimeoutError, ValueError) as e:
                raise HybridnavError(f"--scheduler: cannot connect to {address!r}: {e}") from None
        self.workers = max(1, sum(self._client.nthreads().values()))

    @property
    def client(self) -> Any:
        return self._client

    def map_unordered(self, fn: Callable[[S, I], R], shared: S, items: Iterable[I]) -> Iterator[R]:
        from distributed import as_completed

        client = self._client
        [remote] = client.scatter([shared], broadcast=True, hash=False)
        it = iter(items)
        first = [client.submit(fn, remote, x, pure=False) for x in islice(it, self._limit())]
        ac = as_completed(first)
        for fut in ac:
            for x in islice(it, 1):
                ac.add(client.submit(fn, remote, x, pure=False))
            result: R = fut.result()
            fut.release()
            yield result

    def _limit(self) -> int:
        return IN_FLIGHT_PER_WORKER * self.workers

    def describe(self) -> str:
        where = "LocalCluster on 127.0.0.1" if self._cluster is not None else self.address
        return f"dask ({where}, {self.workers} worker thread{'s' if self.workers != 1 else ''})"

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()

    def __enter__(self) -> DaskExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def make_executor(workers: int | None = None, scheduler: str | None = None) -> Any:
    """The executor a command line asks for: Dask with ``scheduler``, else a process
    pool of ``workers`` (default: every core), in-process for one worker."""
    if scheduler is not None:
        return DaskExecutor(scheduler, workers)
    n = workers if workers is not None else available_cores()
    if n < 1:
        raise HybridnavError(f"--workers: must be ≥ 1, got {n}")
    if n == 1:
        return InProcessExecutor()
    return LocalPoolExecutor(n)
