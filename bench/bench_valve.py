"""Benchmark of the valve model: throughput, memory, threads and small-call latency.

Measured in one run, best of several, each against a baseline measured in the same run (issue 14):

1. ``pressure_drop``, ``damping_force``, ``flow_split`` on 10^6 stroke velocities x 4 currents, both
   loss models, on one thread (``MRSHOCK_THREADS=1``): evaluations/s against a per-point Python
   loop over the same equations (tau_y(H(I)) of Eq 35, 36 and ``valve_point``, all on floats),
   sorted and shuffled velocities, bytes allocated per evaluation. Aims: >= 3e8/s, >= 1000x,
   <= 10 B.
2. The same call on the free cores against one thread (a ratio > 1 only if a core is free).
3. A scalar and a 10-point call against the plain-Python float evaluation of one point (tau_y by
   float arithmetic and ``valve_point``, constants ready). Aims: <= 5 us, <= 3x.
4. Accuracy: the kernel against the per-point loop, rtol 1e-12.

Single-thread times are the CPU time of the calling thread (steady on a shared machine); the
thread comparison is wall time.

Run:  .venv/bin/python bench/bench_valve.py
"""

from __future__ import annotations

import os
import time
import tracemalloc

import numpy as np

import mrshock
from _common import best_of
from mrshock import valve
from mrshock._jit import free_cores
from mrshock.hydraulics import valve_constants

N_VELOCITIES = 1_000_000
CURRENTS = np.array([0.0, 0.5, 1.0, 1.5])
LOOP_POINTS = 20_000
REPEATS = 7


def cpu_time(fn, repeats=REPEATS, number=1):
    """Best CPU time of this thread per call [s] (:func:`_common.best_of`): on a shared machine
    it measures the work done rather than the waits for a core (single-thread timings only)."""
    return best_of(fn, repeats, number, clock=time.thread_time)[0]


def one_thread(fn):
    old = os.environ.get("MRSHOCK_THREADS")
    os.environ["MRSHOCK_THREADS"] = "1"
    try:
        return fn()
    finally:
        if old is None:
            del os.environ["MRSHOCK_THREADS"]
        else:
            os.environ["MRSHOCK_THREADS"] = old


def main():
    design = mrshock.designs.kang2021()
    v = np.linspace(-1.5, 2.5, N_VELOCITIES)
    shuffled = np.random.default_rng(1).permutation(v)
    grid_i = CURRENTS[:, None]
    n_evals = v.size * CURRENTS.size
    mrshock.pressure_drop(design, v[:10], grid_i)  # load (or compile) the kernels
    mrshock.pressure_drop(design, v[: N_VELOCITIES // 20], grid_i)
    mrshock.pressure_drop(design, 1.0, 0.5)

    # baseline: a per-point Python loop of the same equations
    rng = np.random.default_rng(2)
    vs = rng.choice(v, LOOP_POINTS).tolist()
    cs = rng.choice(CURRENTS, LOOP_POINTS).tolist()
    taus = {c: float(design.yield_stress_at_current(c)) for c in CURRENTS.tolist()}
    tau_float = valve._Valve(design).yield_stress  # Eq 35, 36 in float arithmetic

    def plain(vi, ci, k):
        return valve.valve_point(vi, tau_float(ci), k)

    def loop(losses):
        k = valve_constants(design, losses)
        for vi, ci in zip(vs, cs):
            plain(vi, ci, k)

    rate_loop = {m: LOOP_POINTS / cpu_time(lambda m=m: loop(m), 3) for m in ("total", "major")}
    print(f"valve model, {N_VELOCITIES:.0e} velocities x {CURRENTS.size} currents, one thread")
    print(
        f"  per-point Python loop (baseline): total {rate_loop['total']:.3e}/s, "
        f"major {rate_loop['major']:.3e}/s"
    )
    print(
        f"  {'function':<15}{'losses':<8}{'evals/s':>11}{'x loop':>9}{'shuffled':>11}{'B/eval':>8}"
    )
    for fn in (mrshock.pressure_drop, mrshock.damping_force, mrshock.flow_split):
        for losses in ("total", "major"):
            t = one_thread(
                lambda fn=fn, losses=losses: cpu_time(lambda: fn(design, v, grid_i, losses))
            )
            t_shuf = one_thread(
                lambda fn=fn, losses=losses: cpu_time(
                    lambda: fn(design, shuffled, grid_i, losses), 3
                )
            )
            tracemalloc.start()
            one_thread(lambda fn=fn, losses=losses: fn(design, v, grid_i, losses))
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            rate = n_evals / t
            print(
                f"  {fn.__name__:<15}{losses:<8}{rate:11.3e}{rate / rate_loop[losses]:8.0f}x"
                f"{n_evals / t_shuf:11.3e}{peak / n_evals:8.1f}"
            )
    print(
        "  aims: >= 3e8 evaluations/s, >= 1000x the loop, <= 10 B/eval "
        "(flow_split returns two arrays: 16 B)"
    )

    cores = free_cores()
    t1 = one_thread(lambda: best_of(lambda: mrshock.pressure_drop(design, v, grid_i), REPEATS)[0])
    tn = best_of(lambda: mrshock.pressure_drop(design, v, grid_i), REPEATS)[0]
    print(
        f"threads: free cores now {cores}; pressure_drop on them {n_evals / tn:.3e}/s, "
        f"{t1 / tn:.2f}x one thread (aim: > 1 with a free core, never < 1 without)"
    )

    k = valve_constants(design, "total")
    v10 = np.linspace(-1.0, 2.0, 10)
    t_plain = cpu_time(lambda: plain(-1.0, 0.5, k), 5, 20_000)
    t_plain_c = cpu_time(lambda: plain(1.0, 0.5, k), 5, 20_000)
    t_scalar = cpu_time(lambda: mrshock.pressure_drop(design, -1.0, 0.5), 5, 20_000)
    t_ten = cpu_time(lambda: mrshock.pressure_drop(design, v10, 0.5), 5, 20_000)
    print("small calls (aims: <= 5 us, <= 3x the plain-Python float evaluation)")
    print(
        f"  plain-Python float evaluation     : {t_plain * 1e6:6.2f} us rebound, "
        f"{t_plain_c * 1e6:6.2f} us compression"
    )
    print(
        f"  pressure_drop(design, -1.0, 0.5)  : {t_scalar * 1e6:6.2f} us  "
        f"{t_scalar / t_plain:5.2f}x"
    )
    print(f"  pressure_drop(design, v[10], 0.5) : {t_ten * 1e6:6.2f} us  {t_ten / t_plain:5.2f}x")

    k = valve_constants(design, "total")
    ref = np.array([valve.valve_point(a, taus[b], k)[0] for a, b in zip(vs[:2000], cs[:2000])])
    got = mrshock.pressure_drop(design, np.array(vs[:2000]), np.array(cs[:2000]))
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0)
    print("accuracy: kernel = per-point loop to rtol 1e-12 (2000 random points)")


if __name__ == "__main__":
    main()
