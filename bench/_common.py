"""What the benchmarks share (``bench/*.py``, run as scripts: ``python bench/bench_x.py``)."""

from __future__ import annotations

import statistics
import time


def best_of(fn, repeat: int = 3, number: int = 1, clock=time.perf_counter):
    """Best time per call [s] over ``repeat`` runs of ``number`` calls of ``fn``, and the result
    of its last call.

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    repeat : int
        Runs; the fastest is kept (the others waited for the machine, not for ``fn``).
    number : int
        Calls per run, for calls too short to time one by one (microseconds).
    clock : callable
        ``time.perf_counter`` (default): wall time, what a user waits, waits for a core included;
        ``time.thread_time``: the CPU time of the calling thread, the work done, steady on a
        shared machine but blind to other threads (single-thread work only).

    Returns
    -------
    (float, object)
        Seconds per call, and what ``fn`` returned last.
    """
    best, _, out = _runs(fn, repeat, number, clock)
    return best, out


def timings(fn, repeat: int = 3, number: int = 1, clock=time.perf_counter):
    """(best, median) time per call [s] over ``repeat`` runs of ``number`` calls of ``fn``; the
    arguments as :func:`best_of`."""
    best, median, _ = _runs(fn, repeat, number, clock)
    return best, median


def best_alternating(fns, rounds: int = 5, numbers=None, clock=time.perf_counter):
    """Best time per call [s] of each callable of ``fns``, timed in turn over ``rounds`` rounds
    (``numbers``: calls of each per round, each call timed alone; default 1): a change of the
    machine's load during the measurement meets every callable alike, so that their ratios
    compare like with like. Returns a list of (best seconds, last result) in the order of
    ``fns``."""
    numbers = numbers or [1] * len(fns)
    best = [float("inf")] * len(fns)
    out = [None] * len(fns)
    for _ in range(rounds):
        for i, (fn, number) in enumerate(zip(fns, numbers)):
            for _ in range(number):
                t = clock()
                out[i] = fn()
                best[i] = min(best[i], clock() - t)
    return list(zip(best, out))


def _runs(fn, repeat, number, clock):
    times = []
    out = None
    for _ in range(repeat):
        t = clock()
        for _ in range(number):
            out = fn()
        times.append((clock() - t) / number)
    return min(times), statistics.median(times), out
