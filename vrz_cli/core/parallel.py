"""Work shared among a few local workers: forked processes or threads.

Steps share their work over chunks: the motion graph's candidate search
(its tiles), its smoothness screen (transitions), the opening of a library's
assets (:meth:`vrz_cli.usd.stage.Asset.open_many`). The candidate search
spends a good part of its time in Python between numpy calls, so threads
contend for the GIL: on bandai1 its fine tiles took 4.25 s on two threads
(7.6 s CPU) and 3.47 s in two forked processes (6.8 s CPU), 6.17 s in one.
A forked worker inherits the work and its data (copy on write); only an
item's index and its result cross between processes, so the work may be a
closure over large arrays. Forked workers only run numpy: no USD, no logging
(USD work goes to threads).
They are forked on Linux only (elsewhere forking a process that has started
system frameworks' threads is not safe), and the kernel kills each worker
when the command dies (``PR_SET_PDEATHSIG``): a killed command leaves no
worker computing on, nor holding the output lock its descriptors share.
Forking costs a few hundredths of a second, so short work (the smoothness
screen: 0.48-0.61 s on threads, 0.64 s in processes) stays on threads.
Results come back in the order of the items, whoever ran them.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

__all__ = ["local_workers", "shared_jobs", "shared_map"]


def local_workers() -> int:
    """How many local workers a step uses by default: up to two, the CPU count (the development machine has two;
    past that the steps' Python between numpy calls and their memory are what grow)."""
    return min(2, os.cpu_count() or 1)

_WORK: tuple[Callable[[Any], Any], Sequence[Any]] | None = None
"""``(work, items)`` of the map in progress, inherited by the forked workers."""


def _follow_parent(parent: int) -> None:
    """A worker's initializer: die with the process that forked it (Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)``)."""
    import ctypes
    import signal

    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)  # 1: PR_SET_PDEATHSIG
    if os.getppid() != parent:
        os._exit(1)  # the command died before the request took effect


def _run(index: int):
    work, items = _WORK
    return work(items[index])


def shared_map(work: Callable[[Any], Any], items: Sequence[Any], workers: int, *, processes: bool = True) -> list:
    """``[work(item) for item in items]`` on up to ``workers`` forked processes with ``processes``, else threads.

    Threads too off Linux, or in a daemonic process (which may not start
    processes of its own); in this process for one worker or one item.
    """
    global _WORK
    items = list(items)
    count = min(max(1, int(workers)), len(items))
    if count < 2:
        return [work(item) for item in items]
    # Imported here: every command that opens assets imports this module, and a pool (with multiprocessing) costs
    # a one-file import about 30 ms.
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    if processes and sys.platform.startswith("linux") and not multiprocessing.current_process().daemon:
        _WORK = (work, items)
        try:
            with ProcessPoolExecutor(max_workers=count, mp_context=multiprocessing.get_context("fork"),
                                     initializer=_follow_parent, initargs=(os.getpid(),)) as pool:
                return list(pool.map(_run, range(len(items))))
        finally:
            _WORK = None
    with ThreadPoolExecutor(max_workers=count) as pool:
        return list(pool.map(work, items))


_SHARES_PER_WORKER = 8
"""Shares per worker in :func:`shared_jobs`: a worker takes the next share when it is done, so the last ones even
out the loads (with one share each, bandai1's two halves of the candidate search differed by 3-15 %)."""


def shared_jobs(work: Callable[[Sequence[Any]], list], jobs: Sequence[Any], workers: int) -> list:
    """``work`` over interleaved shares of ``jobs`` on ``workers`` forked processes (:func:`shared_map`), its lists
    of parts concatenated in share order; in this process for one worker or fewer than two jobs each.

    Each share interleaves the jobs (neighbouring jobs cost alike), and there are :data:`_SHARES_PER_WORKER`
    per worker. The parts' order depends on ``workers``; callers collect them order-free.
    """
    count = max(1, int(workers))
    if count == 1 or len(jobs) < 2 * count:
        return work(jobs)
    share_count = min(len(jobs), _SHARES_PER_WORKER * count)
    shares = [jobs[index::share_count] for index in range(share_count)]
    return [item for part in shared_map(work, shares, count) for item in part]
