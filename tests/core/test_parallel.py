"""Work shared among forked processes or threads: the results in the items' order, whoever ran them."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from vrz_cli.core.parallel import shared_map


@pytest.mark.parametrize("processes", [True, False])
def test_results_come_back_in_order(processes):
    data = np.arange(1000.0)  # a closure over an array: inherited by forked workers, never pickled

    def work(item):
        return float(data[item::7].sum()), os.getpid()

    results = shared_map(work, range(7), 2, processes=processes)
    assert [value for value, _ in results] == [float(data[item::7].sum()) for item in range(7)]
    pids = {pid for _, pid in results}
    if processes and sys.platform.startswith("linux"):
        assert os.getpid() not in pids  # really forked
    else:
        assert pids == {os.getpid()}


def test_one_worker_or_one_item_runs_here():
    assert shared_map(lambda item: (item, os.getpid()), [3], 2) == [(3, os.getpid())]
    assert shared_map(lambda item: (item, os.getpid()), [1, 2], 1) == [(1, os.getpid()), (2, os.getpid())]


def _in_a_daemon(_):
    # A pool's worker is daemonic and may not fork workers of its own: the map runs on threads there.
    return [pid == os.getpid() for pid in shared_map(lambda item: os.getpid(), range(4), 2)]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux only")
def test_a_daemonic_process_shares_on_threads():
    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.map(_in_a_daemon, [0]) == [[True, True, True, True]]


_KILLED_PARENT = """
import os, sys, time
from vrz_cli.core.parallel import shared_map

def work(item):
    os.write(1, f"{os.getpid()}\\n".encode())  # one write: the two workers' lines cannot interleave
    time.sleep(60)

shared_map(work, range(2), 2)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux only")
def test_workers_die_with_a_killed_command():
    # A command killed with SIGKILL (no cleanup of its own) takes its workers with it: none computes on, nor keeps
    # the command's file descriptors (its output lock) open.
    process = subprocess.Popen([sys.executable, "-c", _KILLED_PARENT], stdout=subprocess.PIPE, text=True)
    workers = [int(process.stdout.readline()) for _ in range(2)]
    process.send_signal(signal.SIGKILL)
    process.wait()
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and any(_running(pid) for pid in workers):
        time.sleep(0.05)
    assert not any(_running(pid) for pid in workers)


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (a dead worker that its new parent has not reaped yet)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False
