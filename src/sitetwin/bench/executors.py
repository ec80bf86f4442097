"""Where a bench's cases run in parallel: local worker processes, or Ray tasks.

Both call the same ``run_case`` on the same picklable cases and report each record as it
finishes, so a run's records do not depend on the executor. Ray is imported only when it
is chosen: the CLI starts without it.
"""

from __future__ import annotations

import logging
import multiprocessing
import socket
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from typing import TYPE_CHECKING, Any

from sitetwin.bench.cases import Case
from sitetwin.bench.records import Record

if TYPE_CHECKING:
    from sitetwin.bench.harness import RunConfig

__all__ = ["Done", "RunFn", "run_in_processes", "run_on_ray"]

RunFn = Callable[[Case, "RunConfig"], Record]
Done = Callable[[int, Record], None]
"""Called with a case's index and its record, in the order the cases finish."""


def run_in_processes(cases: Sequence[Case], config: RunConfig, run: RunFn, done: Done) -> None:
    """``config.jobs`` spawned worker processes (spawn: no state shared with this one)."""
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=config.jobs, mp_context=spawn) as pool:
        futures: dict[Future[Record], int] = {
            pool.submit(run, case, config): i for i, case in enumerate(cases)
        }
        try:
            for future in as_completed(futures):
                done(futures[future], future.result())
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise


PROBE_S = 5.0
"""How long a cluster's address may take to accept a TCP connection before we give up."""


def _probe(address: str) -> None:
    """Fail fast on an address nothing listens on (Ray itself retries for minutes).

    ``host:port`` and ``ray://host:port`` are probed; ``auto`` and the like are left to Ray.
    """
    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        return
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=PROBE_S).close()
    except OSError as e:
        raise ConnectionError(f"cannot reach the Ray cluster at {address}: {e}") from None


def _connect(address: str | None, jobs: int) -> bool:
    """Connect to ``address`` or start a local Ray; True if this call started it."""
    import ray

    if ray.is_initialized():
        return False
    if address is not None:
        _probe(address)
    common: dict[str, Any] = {"logging_level": logging.WARNING, "log_to_driver": False}
    try:
        if address is not None:
            ray.init(address=address, **common)
        else:
            ray.init(num_cpus=jobs, include_dashboard=False, **common)
    except Exception as e:
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        raise ConnectionError(f"cannot start {where}: {type(e).__name__}: {e}") from e
    return True


def run_on_ray(cases: Sequence[Case], config: RunConfig, run: RunFn, done: Done) -> None:
    """At most ``config.jobs`` cases at a time as Ray tasks of one CPU each.

    Uses the Ray already initialised in this process (a test's ``ray.init``), else
    connects to ``config.ray_address`` or starts a local one, and shuts down what it
    started. A cluster's workers need sitetwin installed (or a ``runtime_env``).
    """
    import ray

    started = _connect(config.ray_address, config.jobs)
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(run)
        pending: dict[Any, int] = {}
        queue = iter(enumerate(cases))
        for i, case in queue:
            pending[remote.remote(case, config)] = i
            if len(pending) >= config.jobs:
                break
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                done(pending.pop(ref), ray.get(ref))
                nxt = next(queue, None)
                if nxt is not None:
                    pending[remote.remote(nxt[1], config)] = nxt[0]
    finally:
        if started:
            ray.shutdown()
