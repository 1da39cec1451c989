"""Batches of drops: arrays of touchdown conditions, currents and masses (or a list of rigs) run by
the compiled kernel in chunks, on forked workers for large batches; one summary table."""

from __future__ import annotations

import math

import numpy as np

from .._jit import compile_kernel
from ..errors import InputError, RangeError
from ..inputs import finite_array
from . import dynamics as dy
from .controllers import controller_from
from .prepare import (
    ADAPTIVE_RTOL,
    MAX_ADAPTIVE_STEP,
    MAX_STEPS,
    batch_time_steps,
    check_current,
    check_run_size,
    check_time_step,
    prepare,
)
from .result import (
    RESIDUAL_LIMIT,
    check_limit_load_factor,
    drop_summary,
    raise_status,
    residual_error,
)
from .rig import Rig
from .touchdown import impact_energy_eq39, sink_speed_for, static_terms


def default_chunk(n):
    """Drops per chunk of a batch of ``n``: n / 50 rounded up, within 1 to 250 (50 progress steps;
    chunks of 250 keep the per-chunk overhead below 1 % when batches are large)."""
    return int(min(250, max(1, math.ceil(n / 50))))


def _worker_count(workers, n):
    import os

    if workers is None:
        return (os.cpu_count() or 1) if n >= 1000 else 1
    if int(workers) < 1:
        raise InputError("workers", workers, "a whole number >= 1")
    return int(workers)


def simulate_drops(
    design,
    rig="kang2021",
    *,
    sink_speed=None,
    drop_height=None,
    impact_energy=None,
    current=0.0,
    sprung_mass=None,
    unsprung_mass=None,
    controller=None,
    duration=1.0,
    losses="total",
    time_step=None,
    limit_load_factor=None,
    progress=False,
    chunk=None,
    workers=None,
):
    """Run many drops and return one summary table (pandas DataFrame, ``"name [unit]"`` headers).

    Conditions broadcast against each other: ``sink_speed`` | ``drop_height`` | ``impact_energy``,
    ``current`` [A] (constant per drop; or one ``controller`` for all), ``sprung_mass`` and
    ``unsprung_mass`` [kg] overriding the rig's. ``rig`` may be a list of rigs (one per drop).
    ``progress=True`` shows a rich progress bar, advanced after each chunk. ``workers``:
    processes to run the chunks of ``chunk`` drops on (default: every core for batches of 1000
    drops or more, else 1). ``chunk`` defaults to a fiftieth of the batch (1 to 250 drops), so the
    bar moves in about 50 real steps.
    """
    import pandas as pd

    if isinstance(rig, (list, tuple)):
        frames = [
            simulate_drops(
                design,
                r,
                sink_speed=sink_speed,
                drop_height=drop_height,
                impact_energy=impact_energy,
                current=current,
                sprung_mass=sprung_mass,
                unsprung_mass=unsprung_mass,
                controller=controller,
                duration=duration,
                losses=losses,
                time_step=time_step,
                limit_load_factor=limit_load_factor,
            )
            for r in rig
        ]
        for j, f in enumerate(frames):
            f.insert(0, "rig", rig[j].name if isinstance(rig[j], Rig) else str(rig[j]))
        return pd.concat(frames, ignore_index=True)
    check_limit_load_factor(limit_load_factor)
    run = prepare(design, rig, losses)
    rig = run.rig
    duration = float(finite_array(duration, "duration"))
    if duration <= 0:
        raise InputError("duration", duration, "a time > 0 s")
    start = {"sink_speed": sink_speed, "drop_height": drop_height, "impact_energy": impact_energy}
    given = {k: finite_array(v, k) for k, v in start.items() if v is not None}
    ms = finite_array(rig.sprung_mass if sprung_mass is None else sprung_mass, "sprung_mass")
    mu = finite_array(
        rig.unsprung_mass if unsprung_mass is None else unsprung_mass, "unsprung_mass"
    )
    for name, m in (("sprung_mass", ms), ("unsprung_mass", mu)):
        if np.any(m <= 0):
            raise InputError(name, float(np.min(m)), "a mass > 0 kg")
    if controller is not None:
        ctrl = controller_from(controller)
        cur = np.zeros(1)
        check_current(design, ctrl)
    else:
        cur = finite_array(current, "current")
        lo, hi = design.current_range
        if np.any((cur < lo - 1e-12) | (cur > hi + 1e-12)):
            bad = cur[(cur < lo) | (cur > hi)].flat[0]
            raise RangeError("current", f"{bad:g} A", f"a current within {lo:g} to {hi:g} A")
        ctrl = None
    arrays = np.broadcast_arrays(*given.values(), cur, ms, mu)
    cond = arrays[0].ravel()
    cur_b, ms_b, mu_b = (a.ravel().astype(float) for a in arrays[-3:])
    v0 = np.asarray(
        sink_speed_for(
            design, rig, **{next(iter(given)): cond}, sprung_mass=ms_b, unsprung_mass=mu_b
        ),
        dtype=float,
    ).ravel()
    z1, ds, s0 = static_terms(design, rig, ms_b, mu_b)
    ie = impact_energy_eq39(ms_b, mu_b, v0, z1, ds, rig.gravity, rig.lift_fraction)
    prm, k, tau = run.prm, run.k, run.tau
    n = v0.size
    prms = np.empty(n, dy.PARAM_DTYPE)
    prms[:] = prm
    prms["sprung_mass"] = ms_b
    prms["unsprung_mass"] = mu_b
    dts = np.empty(n)
    if time_step is not None:
        check_time_step(design, rig, losses, float(time_step))
        dts[:] = float(time_step)
    else:
        dts[:] = batch_time_steps(run.stable_step, rig, ms_b, mu_b)
    adaptive = time_step is None and ctrl is None
    check_run_size(design, rig, losses, float(np.min(dts)), duration)
    steps = np.rint(duration / dts).astype(np.int64)
    if ctrl is None:
        kind, t_tab, i_tab = dy.CTRL_CONSTANT, np.zeros(1), np.zeros(1)
        cparams = np.zeros((n, 2))
        cparams[:, 0] = cur_b
    else:
        enc = [ctrl.encode(rig, design, v) for v in v0]
        kind, t_tab, i_tab = enc[0][0], enc[0][2], enc[0][3]
        cparams = np.array([e[1] for e in enc])
    y0s = np.zeros((n, dy.N_STATE))
    y0s[:, 0] = s0
    y0s[:, 1] = v0
    y0s[:, 3] = v0
    y0s[:, 4] = np.clip(
        cparams[:, 0] if kind != dy.CTRL_SCHEDULE else i_tab[0],
        prm["current_min"],
        prm["current_max"],
    )
    summaries = np.zeros(n, dy.SUMMARY_DTYPE)
    # compile (or load) once, before any worker forks
    compile_kernel(dy.run_batch_adaptive if adaptive else dy.run_batch)
    chunk = default_chunk(n) if chunk is None else max(1, int(chunk))
    spans = [(a, min(a + chunk, n)) for a in range(0, n, chunk)]
    if adaptive:
        y0s[:, 4] = np.clip(cur_b, prm["current_min"], prm["current_max"])
        jobs = [(duration, y0s[a:b], dts[a:b], prms[a:b], k, tau, y0s[a:b, 4]) for a, b in spans]
    else:
        jobs = [
            (y0s[a:b], dts[a:b], steps[a:b], prms[a:b], k, tau, kind, cparams[a:b], t_tab, i_tab)
            for a, b in spans
        ]
    workers = _worker_count(workers, n)
    bar = task = None
    if progress:
        from rich.progress import Progress

        bar = Progress(transient=True)
        bar.start()
        task = bar.add_task("drops", total=n)
    try:
        if workers > 1:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            ctx = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
                for (a, b), out in zip(spans, pool.map(_batch_chunk, jobs)):
                    summaries[a:b] = out
                    if bar is not None:
                        bar.update(task, advance=b - a)
        else:
            for (a, b), job in zip(spans, jobs):
                summaries[a:b] = _batch_chunk(job)
                if bar is not None:
                    bar.update(task, advance=b - a)
    finally:
        if bar is not None:
            bar.stop()
    if adaptive:  # the mean step each drop took
        dts = summaries["end_time"] / np.maximum(summaries["steps"], 1.0)
    rows = []
    for j in range(n):
        raise_status(
            int(summaries[j]["status"]), dts[j], summaries[j]["steps"], time_step is not None
        )
        row = drop_summary(
            summaries[j], prms[j], float(v0[j]), float(ie[j]), limit_load_factor
        ).to_record()
        row["current [A]"] = float(cur_b[j]) if ctrl is None else float("nan")
        row["time_step [s]"] = float(dts[j])
        rows.append(row)
    df = pd.DataFrame(rows)
    worst = df["energy_residual_relative [-]"].to_numpy()
    if np.any(worst > RESIDUAL_LIMIT):
        j = int(np.argmax(worst))
        raise residual_error(
            f"drop {j}: energy residual {worst[j]:.2%}", dts[j], time_step is not None
        )
    return df


def _batch_chunk(job):
    """Run one chunk of a batch (in this process or a forked worker); returns its summaries."""
    if len(job) == 7:  # constant currents, adaptive step
        duration, y0s, h0s, prms, k, tau, cmds = job
        out = np.zeros(y0s.shape[0], dy.SUMMARY_DTYPE)
        compile_kernel(dy.run_batch_adaptive)(
            y0s,
            duration,
            ADAPTIVE_RTOL,
            h0s,
            MAX_ADAPTIVE_STEP,
            MAX_STEPS,
            prms,
            k,
            tau,
            np.ascontiguousarray(cmds),
            out,
        )
        return out
    y0s, dts, steps, prms, k, tau, kind, cparams, t_tab, i_tab = job
    out = np.zeros(y0s.shape[0], dy.SUMMARY_DTYPE)
    compile_kernel(dy.run_batch)(y0s, dts, steps, prms, k, tau, kind, cparams, t_tab, i_tab, out)
    return out
