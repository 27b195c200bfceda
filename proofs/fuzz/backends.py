"""Where a Monte-Carlo campaign's chunks run: local processes, a ray cluster or a dask cluster.

navproof schedules nothing itself: each backend hands the chunks to an existing engine
(``concurrent.futures`` process pool, ``ray`` remote tasks, ``dask.distributed`` futures) and
yields the results as they complete. ray and dask are optional extras (``pip install
'navproof[ray]'`` or ``'navproof[dask]'``); they join the cluster at ``RAY_ADDRESS`` or
``DASK_SCHEDULER_ADDRESS`` when set, else start a local one with ``workers`` processes.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

from spec.errors import InputError

BACKENDS = ("local", "ray", "dask")

P = TypeVar("P")
R = TypeVar("R")


class Backend(Protocol):
    """Runs ``fn(plan, chunk)`` for every chunk and yields each result as it completes."""

    @property
    def name(self) -> str:
        """The backend's name, as ``--backend`` spells it."""
        ...

    def map_unordered(self, fn: Callable[[P, Sequence[int]], R], plan: P, chunks: Sequence[Sequence[int]]) -> Iterator[R]:
        """The results of every chunk, in completion order."""
        ...


@dataclass(frozen=True)
class _Local:
    """This machine: in this process for one worker, else a forked process pool."""

    workers: int
    name: str = "local"

    def map_unordered(self, fn: Callable[[P, Sequence[int]], R], plan: P, chunks: Sequence[Sequence[int]]) -> Iterator[R]:
        if self.workers == 1:
            for c in chunks:
                yield fn(plan, c)
            return
        with ProcessPoolExecutor(self.workers, mp_context=mp.get_context("fork")) as pool:
            futures = [pool.submit(fn, plan, c) for c in chunks]
            try:
                for f in as_completed(futures):
                    yield f.result()
            finally:
                for f in futures:
                    f.cancel()


@dataclass(frozen=True)
class _Ray:
    """A ray cluster (``RAY_ADDRESS``) or a local one of ``workers`` CPUs."""

    workers: int
    name: str = "ray"

    def map_unordered(self, fn: Callable[[P, Sequence[int]], R], plan: P, chunks: Sequence[Sequence[int]]) -> Iterator[R]:
        import ray

        if not ray.is_initialized():
            address = os.environ.get("RAY_ADDRESS")
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=self.workers, log_to_driver=False)
        task = ray.remote(fn)
        plan_ref = ray.put(plan)
        pending = [task.remote(plan_ref, list(c)) for c in chunks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])


@dataclass(frozen=True)
class _Dask:
    """A dask.distributed cluster (``DASK_SCHEDULER_ADDRESS``) or a local one of ``workers`` processes."""

    workers: int
    name: str = "dask"

    def map_unordered(self, fn: Callable[[P, Sequence[int]], R], plan: P, chunks: Sequence[Sequence[int]]) -> Iterator[R]:
        from distributed import Client, LocalCluster
        from distributed import as_completed as dask_completed

        address = os.environ.get("DASK_SCHEDULER_ADDRESS")
        cluster: Any = None if address else LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True)
        client = Client(address or cluster)
        try:
            futures = client.map(fn, [plan] * len(chunks), [list(c) for c in chunks], pure=False)
            for f in dask_completed(futures):
                yield f.result()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


def local_backend(workers: int) -> Backend:
    """Local processes (one worker: this process)."""
    return _Local(workers)


def backend(name: str, workers: int) -> Backend:
    """The backend called ``name`` with ``workers`` workers; an extra that is not installed is an
    input error naming the pip extra."""
    if name == "local":
        return _Local(workers)
    modules = {"ray": "ray", "dask": "distributed"}
    if name not in modules:
        raise InputError(f"backend={name!r}: expected one of {', '.join(BACKENDS)}")
    try:
        __import__(modules[name])
    except ImportError:
        raise InputError(f"backend={name!r}: {modules[name]} is not installed (pip install 'navproof[{name}]')") from None
    return _Ray(workers) if name == "ray" else _Dask(workers)


__all__ = ["BACKENDS", "Backend", "backend", "local_backend"]
