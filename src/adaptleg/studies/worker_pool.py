"""Worker processes that Ctrl-C stops: what batches, sweeps and comparisons run on.

``concurrent.futures.ProcessPoolExecutor`` was not safe to interrupt: a Ctrl-C reached every
worker too (they share the terminal's process group) and its shutdown deadlocked in 3 of 5 tries,
and workers of a killed parent ran on as orphans holding the terminal's pipes. Here:

* workers ignore SIGINT and SIGHUP (a closed terminal reaches its whole process group) — only
  the parent decides, and on an interrupt (or any error) it terminates them
  (``multiprocessing.Pool.terminate``: SIGTERM, which ends a worker at once, not through the
  parent's handler it inherited, ``cli.interrupts``) before the exception goes on;
* on Linux each worker asks the kernel for SIGTERM when its parent dies
  (``prctl(PR_SET_PDEATHSIG)``), and exits at once if the parent is already gone.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterable
from typing import Any

_PR_SET_PDEATHSIG = 1


def _worker_start(parent_pid: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGHUP, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGALRM, signal.SIG_DFL)
    signal.setitimer(signal.ITIMER_REAL, 0.0)  # a retry timer the parent had running
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):  # a libc without prctl: no guard
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)


def map_in_workers(
    function: Callable[[Any], Any],
    jobs: Iterable[Any],
    workers: int,
    chunk: int = 1,
    on_result: Callable[[], object] | None = None,
) -> list[Any]:
    """``[function(job) for job in jobs]`` on ``workers`` processes, in the jobs' order.

    ``on_result`` is called once per finished job. An interrupt or an error in a worker stops
    every worker before it propagates (``KeyboardInterrupt``, or the worker's exception).
    """
    pool = multiprocessing.Pool(workers, initializer=_worker_start, initargs=(os.getpid(),))
    results = []
    try:
        for result in pool.imap(function, jobs, chunksize=chunk):
            results.append(result)
            if on_result:
                on_result()
    except BaseException:
        pool.terminate()
        pool.join()
        raise
    pool.close()
    pool.join()
    return results
