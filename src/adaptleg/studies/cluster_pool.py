"""Batches on a Dask distributed cluster: ``--scheduler ADDRESS``, or ``local[:N]`` for a
``LocalCluster`` of N worker processes on this machine.

A batch's jobs go to the cluster in chunks of at least ``MIN_TASK_S`` of work each (the
scheduler's own cost is milliseconds a task, which ``adaptleg bench`` measures: chunks of one
short squat each would spend much of the cluster on it), every chunk a pure function of its
jobs. The results are the local
pool's **bit for bit**: each job is the same deterministic ``Scenario.run`` (its noise seeded by
its configuration), and only its metrics come back, in the jobs' order, whoever ran it.

A worker that dies (a machine lost, a process killed) loses the chunks it held; the scheduler
runs them again on another worker (up to ``distributed.scheduler.allowed-failures`` times, 3 by
default), and since a chunk is a pure function, its results are the same. An interrupt cancels
every chunk and closes the client, and a local cluster's workers with it.

What a worker needs: adaptleg at the client's version, with the extras its scenarios need (a URDF
leg's ``urdf``), and a user's own laws' modules importable; and its compile cache, which it
fills itself on its first chunk (``adaptleg warmup`` on each machine ahead saves that). Results
are bit-identical on workers of the same CPU family as the client's: numba compiles for the CPU
it runs on, and another's vector width or fused multiply-adds can change the last bits.
"""

from __future__ import annotations

import contextlib
import logging
import math
import re
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from adaptleg.errors import AdaptLegError

MIN_TASK_S = 0.1  # the least work a chunk carries (the "≥ 100 ms a task")
LOCAL = re.compile(r"local(?::(\d+))?")
ADDRESS = re.compile(r"(?:(tcp|tls|inproc|ucx|ws|wss)://)?[^\s:/]+(?::\d{1,5})?")
CONNECT_TIMEOUT_S = 10.0


def check_scheduler(text: str) -> str:
    """``--scheduler``: ``local``, ``local:N`` (N ≥ 1), or a scheduler's address; else one line."""
    local = LOCAL.fullmatch(text)
    if local and (local.group(1) is None or int(local.group(1)) >= 1):
        return text
    if not local and ADDRESS.fullmatch(text):
        return text
    raise AdaptLegError(f"--scheduler {text!r}: allowed local, local:N (N workers, N ≥ 1) or "
                        "a scheduler's address (tcp://HOST:PORT)")  # fmt: skip


def _distributed():
    try:
        import distributed
    except ImportError:
        raise AdaptLegError("Dask's distributed is not installed: pip install 'adaptleg[dask]' "
                            "(on the client and on every worker)") from None  # fmt: skip
    return distributed


@contextlib.contextmanager
def cluster_client(scheduler: str) -> Iterator[Any]:
    """A ``distributed.Client`` of ``scheduler`` (a ``LocalCluster`` it starts and stops for
    ``local[:N]``), closed however the block ends."""
    distributed = _distributed()
    check_scheduler(scheduler)
    local = LOCAL.fullmatch(scheduler)
    cluster = None
    try:
        if local:
            cluster = _local_cluster(distributed, int(local.group(1) or 0) or None)
            client = distributed.Client(cluster)
        else:
            client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except OSError as error:  # (distributed raises OSError for a scheduler that never answers)
        if cluster is not None:
            cluster.close()
        raise AdaptLegError(f"--scheduler {scheduler}: no scheduler answers there "
                            f"({error})") from None  # fmt: skip
    try:
        yield client
    except BaseException:
        _close(client, cluster)  # (inside the except: an interrupt's retries wait for it)
        raise
    _close(client, cluster)


def _local_cluster(distributed, workers: int | None):
    """Worker processes of one thread each (our kernels hold the GIL), no dashboard, quiet:
    only their CRITICAL lines shown. The client reports whatever fails in them (a task's error,
    a lost worker); the ERROR lines a worker prints itself are its shutdown's, a heartbeat that
    finds the scheduler closed after an interrupt, with a traceback a user need not read.

    They start with SIGINT and SIGHUP ignored (dispositions a process keeps across exec, and
    Python keeps at its start): a Ctrl-C at the terminal reaches the whole process group, and
    only this process decides (as the local pool's workers, ``worker_pool``)."""
    previous = {s: signal.signal(s, signal.SIG_IGN) for s in (signal.SIGINT, signal.SIGHUP)}
    try:
        return distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.CRITICAL)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)


def _close(client, cluster) -> None:
    with contextlib.suppress(Exception):  # a cluster already gone has nothing left to close
        client.close()
    if cluster is not None:
        with contextlib.suppress(Exception):
            cluster.close()


def _run_chunk(function: Callable[[Any], Any], jobs: Sequence[Any]) -> list[Any]:
    return [function(job) for job in jobs]


def chunk_size(seconds_per_job: float) -> int:
    """Jobs per chunk: enough for ``MIN_TASK_S`` of work."""
    return max(1, math.ceil(MIN_TASK_S / max(seconds_per_job, 1e-6)))


def map_on_cluster(function: Callable[[Any], Any], jobs: Sequence[Any], client, chunk: int,
                   on_result: Callable[[], object] | None = None) -> list[Any]:
    """``[function(job) for job in jobs]`` on the cluster of ``client``, ``chunk`` jobs a task,
    in the jobs' order. ``on_result`` is called once per finished job."""
    distributed = _distributed()
    chunks = [list(jobs[i:i + chunk]) for i in range(0, len(jobs), chunk)]
    tag = f"adaptleg-{time.time_ns():x}"
    futures = [client.submit(_run_chunk, function, part, key=f"{tag}-{i}", pure=False)
               for i, part in enumerate(chunks)]  # fmt: skip
    order = {future.key: i for i, future in enumerate(futures)}
    results: list[list[Any] | None] = [None] * len(chunks)
    try:
        for future in distributed.as_completed(futures):
            part = future.result()
            results[order[future.key]] = part
            for _ in part:
                if on_result:
                    on_result()
    except distributed.KilledWorker as error:
        client.cancel(futures)
        raise AdaptLegError(f"the cluster lost a chunk of the batch on every worker it tried "
                            f"({error}): a job that kills its worker?") from None  # fmt: skip
    except BaseException:
        client.cancel(futures)
        raise
    return [result for part in results if part is not None for result in part]
