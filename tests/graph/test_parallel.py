"""Work shared among forked processes or threads: the results in the items' order, whoever ran them."""

from __future__ import annotations

import multiprocessing
import os

import numpy as np
import pytest

from vrz_cli.graph.parallel import shared_map


@pytest.mark.parametrize("processes", [True, False])
def test_results_come_back_in_order(processes):
    data = np.arange(1000.0)  # a closure over an array: inherited by forked workers, never pickled

    def work(item):
        return float(data[item::7].sum()), os.getpid()

    results = shared_map(work, range(7), 2, processes=processes)
    assert [value for value, _ in results] == [float(data[item::7].sum()) for item in range(7)]
    pids = {pid for _, pid in results}
    if processes and "fork" in multiprocessing.get_all_start_methods():
        assert os.getpid() not in pids  # really forked
    else:
        assert pids == {os.getpid()}


def test_one_worker_or_one_item_runs_here():
    assert shared_map(lambda item: (item, os.getpid()), [3], 2) == [(3, os.getpid())]
    assert shared_map(lambda item: (item, os.getpid()), [1, 2], 1) == [(1, os.getpid()), (2, os.getpid())]


def _in_a_daemon(_):
    # A pool's worker is daemonic and may not fork workers of its own: the map runs on threads there.
    return [pid == os.getpid() for pid in shared_map(lambda item: os.getpid(), range(4), 2)]


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="the platform cannot fork")
def test_a_daemonic_process_shares_on_threads():
    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.map(_in_a_daemon, [0]) == [[True, True, True, True]]
