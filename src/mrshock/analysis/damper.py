"""Damper tests (dyno or press): the model's force, baseline models, and fits grouped by current.

A damper test drives the damper through a displacement (sine, triangle, random) at a constant coil
current and measures the force. The model's force is Eq 3 (F = (pi/4) D_1^2 (P1 - P2)) of the valve
pressure drop along the stroke velocity, plus the gas force of Eq 4 at a stated accumulator
pressure (optional: by default the measured force's offset is removed on reading instead,
:func:`mrshock.analysis.read_trace`).

Valves (``valve=``):

- ``"paper"`` (default): the paper's model (Eq 31 / 33 with the bypass and recoil valve in
  rebound), :func:`mrshock.pressure_drop`.
- ``"symmetric"``: a conventional damper, no bypass and no recoil valve: the compression drop of
  Eq 15 both ways, dP = sgn(s_dot) dP_c(|s_dot|), with Yang's c (Eq 14) in both directions. Its
  yield stress in the poles may be given per current (``yield_stress``, the fitted ``tau_y``), and
  its viscous term may follow a Herschel-Bulkley law (``flow_index`` n != 1): the plastic viscosity
  becomes mu_eff = mu (gamma_w / 1000 s^-1)^(n - 1) at the nominal wall shear rate
  gamma_w = 6 |Q| / (pi D_o t_o^2) of slit flow (:func:`mrshock.hydraulics.herschel_bulkley_viscosity`);
  mu is then the viscosity at 1000 s^-1 [Pa s]. Not in the paper.

Chamber compliance (``stiffness=``, the fitted ``k_h``; not in the paper, an option for either
valve): the pressure P = P1 - P2 across the piston is a state of the compressible fluid in the
chambers. Mass conservation with the fluid's effective bulk modulus K_eff (fluid, entrained air,
hose and cylinder compliance) over the chamber volume V gives

    dP/dt = (K_eff / V) (A s_dot - Q(P)),  F = A P,  so  dF/dt = k_h (s_dot - v_valve(F)),
    k_h = K_eff A^2 / V [N/m],

with A = (pi/4) D_1^2 (Eq 3) and v_valve the inverse of the valve's monotonic rigid force
F_valve(s_dot) (Eq 3 of the valve's drop): below the yield force the valve passes no flow and the
fluid column is a spring, so the force lags the velocity at each reversal and rolls off at low
speed, the loops real MR dampers show. This is the fluid-compressibility form used by Yang,
Spencer, Jung and Carlson 2004 ("Dynamic modeling of large-scale magnetorheological damper
systems", J. Eng. Mech. 130(9), 1107-1114); Wang and Liao 2011 (Smart Mater. Struct. 20, 023001)
review it beside Spencer's phenomenological model. As k_h -> infinity it is the rigid valve.
:func:`compliant_force` integrates it along the measured velocity (:func:`_compliance_kernel`).

Pre-yield flow (``pre_yield_damping=``, the fitted ``c_pre``; not in the paper, either valve, with
or without compliance): a laminar path in parallel with the MR valve (the fluid's pre-yield creep,
the piston's clearance or seal bypass) passes the flow of a stroke speed F / c_pre at force F, so
the valve's speed at force F is v_valve(F) + F / c_pre (:func:`bi_viscous_speed`). Below the
yield force the damper is then the bi-viscous model's pre-yield dashpot F = c_pre s_dot (Wereley,
Pang and Kamath 1998, J. Intell. Mater. Syst. Struct. 9(8), 642-649; reviewed in Wang and Liao
2011), above it the two flows add. In series with the chamber compliance the pre-yield damper is a
Maxwell element of relaxation time c_pre / k_h: the force reverses after each velocity reversal
along a steep line offset in velocity, and a damper at rest relaxes instead of holding its last
force. Without it a rigid Bingham valve below the yield force passes no flow at all.

Baselines fitted to the same samples (:func:`fit_baselines`):

- Bingham: F = c s_dot + F_y sgn(s_dot) (linear least squares).
- Bouc-Wen (Wen 1976, in the normalised form of Ikhouane and Rodellar): F = c_0 s_dot +
  k_0 (x - mean x) + alpha z, dz/dt = (s_dot - beta |s_dot| z |z| - (1 - beta) s_dot z^2) / delta
  (n = 2, |z| <= 1; delta the yield displacement [m]).
- Spencer's modified Bouc-Wen (Spencer, Dyke, Sain and Carlson 1997, "Phenomenological model for
  magnetorheological dampers", J. Eng. Mech. 123(3), 230-238, Eq 5-7): an internal displacement y
  with c_1 dy/dt = alpha z + c_0 (s_dot - dy/dt) + k_0 (x - y), the evolutionary variable z driven
  by s_dot - dy/dt (same normalised form), F = c_1 dy/dt + k_1 (x - mean x).

The Bouc-Wen states are integrated along the measured displacement with the explicit midpoint rule,
sub-stepped so that |s_dot| h / delta <= 0.2, in one numba kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._jit import compile_kernel, jitable
from ..design import as_design
from ..errors import InputError
from ..hydraulics import flow_rate_eq5, herschel_bulkley_viscosity, valve_coefficients
from ..results import Result, quantity
from ..valve import (
    compression_pressure_drop_eq15,
    damping_force_eq3,
    pneumatic_force_eq4,
    pressure_drop,
    yang_c_eq14,
)

VALVES = ("paper", "symmetric")
#: Baseline models fitted beside every damper fit.
BASELINES = ("bingham", "bouc_wen", "spencer")


def _valve(valve: str) -> str:
    if valve not in VALVES:
        raise InputError("valve", valve, f"one of {list(VALVES)}")
    return valve


def symmetric_pressure_drop(
    design,
    stroke_velocity,
    current=0.0,
    losses: str = "total",
    yield_stress=None,
    flow_index: float = 1.0,
    plastic_viscosity: float | None = None,
):
    """P1 - P2 [Pa] of a symmetric valve: Eq 15 at |s_dot|, with the sign of s_dot (see the module
    docstring).

    Parameters
    ----------
    design : Design
        Geometry, fluid and the compression loss coefficient (C2, Eq 11).
    stroke_velocity : array_like
        s_dot [m/s].
    current : float or array_like
        I [A] (for the design's yield-stress curve when ``yield_stress`` is not given).
    losses : {"total", "major"}
        ``"major"``: no minor loss (C2 = 0, Eq 33's compression branch).
    yield_stress : float or array_like, optional
        tau_y [Pa] in the poles (overrides the design's curve at ``current``).
    flow_index : float
        Herschel-Bulkley n [-]; 1 is the paper's Bingham fluid.
    plastic_viscosity : float, optional
        mu [Pa s] (the consistency for n != 1); default the design's at ``current``
        (:meth:`Design.viscosity_at_current`, its ``[fluid.plastic_viscosity_curve]`` if any).
    """
    from ..inputs import finite_array, loss_model

    v = finite_array(stroke_velocity, "stroke_velocity")
    losses = loss_model(losses)
    g, f = design.geometry, design.fluid
    mu = (
        design.viscosity_at_current(finite_array(current, "current"))
        if plastic_viscosity is None
        else float(plastic_viscosity)
    )
    tau = (
        design.yield_stress_at_current(finite_array(current, "current"))
        if yield_stress is None
        else np.asarray(yield_stress, dtype=float)
    )
    k = valve_coefficients(design)
    c1_per_mu = k["C1"] / f.plastic_viscosity  # Eq 10 is linear in mu
    c2 = 0.0 if losses == "major" else k["C2"]
    q = np.abs(flow_rate_eq5(g.strut_inner_diameter, v))
    mu_eff = mu
    if flow_index != 1.0:
        mu_eff = herschel_bulkley_viscosity(mu, q, g.orifice_diameter, g.orifice_gap, flow_index)
    c = yang_c_eq14(mu_eff, q, g.orifice_diameter, g.orifice_gap, tau)
    dp = compression_pressure_drop_eq15(
        c1_per_mu * mu_eff,
        c2,
        q,
        c,
        tau,
        f.initial_yield_stress,
        g.orifice_gap,
        g.pole_length_sum,
        g.valve_length,
    )
    return np.sign(v) * dp


def model_force(
    design,
    stroke_velocity,
    current=0.0,
    valve: str = "paper",
    losses: str = "total",
    yield_stress=None,
    flow_index: float = 1.0,
    gas_pressure: float | None = None,
):
    """Damper force [N] of the model: Eq 3 of the valve's pressure drop, plus Eq 4 at
    ``gas_pressure`` [Pa] when given (an accumulator's constant gas force on the piston's outer
    diameter D_2). ``yield_stress`` and ``flow_index`` need ``valve="symmetric"``."""
    design = as_design(design)
    valve = _valve(valve)
    if valve == "symmetric":
        dp = symmetric_pressure_drop(
            design, stroke_velocity, current, losses, yield_stress, flow_index
        )
    else:
        if yield_stress is not None or flow_index != 1.0:
            raise InputError(
                "valve",
                valve,
                '"symmetric" for a per-current yield stress tau_y or a flow index n',
            )
        dp = np.asarray(pressure_drop(design, stroke_velocity, current, losses))
    force = damping_force_eq3(design.geometry.strut_inner_diameter, dp)
    if gas_pressure is not None:
        force = force + pneumatic_force_eq4(design.geometry.piston_outer_diameter, gas_pressure)
    return force


# ---------------------------------------------------------------------------------------------
# Chamber compliance

#: Rigid valve force table for the compliance model: speeds from 1e-5 to 3 times the test's peak
#: (geometric), both signs, and an (s_dot = 1e-7 peak) point just past the yield force.
_TABLE_POINTS = 240


def valve_force_table(force_of_velocity, peak_velocity: float):
    """The rigid valve's force F_valve(s_dot) [N] tabulated for inversion: (forces, velocities),
    both increasing, odd grid in s_dot [m/s] up to 3 times ``peak_velocity`` (the valve's range
    checks and warnings see no speed the test does not come near) and extended
    linearly (last slope) to 1000 times it. InputError if the valve's force is not increasing in
    s_dot (the compliance model needs its inverse)."""
    peak = max(float(peak_velocity), 1e-6)
    # The first node stands for the knee s_dot -> 0+: with a pre-yield path c_pre in parallel
    # (bi_viscous_speed) the pre-yield slope through it is c_pre / (1 + s_1 c_pre / F_1), so at
    # s_1 = 1e-13 peak it is c_pre to 3e-8 for c_pre <= 1e7 N s/m and F_1 >= 10 N.
    pos = np.concatenate([[1e-13 * peak], np.geomspace(1e-5 * peak, 3 * peak, _TABLE_POINTS)])
    v = np.concatenate([-pos[::-1], [0.0], pos])
    f = np.asarray(force_of_velocity(v), dtype=float)
    f = f - f[pos.size]  # the valve carries no force at rest (the gas force is added apart)
    if not np.all(np.diff(f) > 0):
        k = int(np.argmin(np.diff(f)))
        raise InputError(
            "stiffness",
            f"valve force {f[k + 1]:.6g} N at {v[k + 1]:.3g} m/s after {f[k]:.6g} N at {v[k]:.3g} m/s",
            "a valve force rising with speed (the compliance model inverts it)",
        )
    far = 1000 * peak
    lo = f[0] - (f[1] - f[0]) / (v[1] - v[0]) * (v[0] + far)
    hi = f[-1] + (f[-1] - f[-2]) / (v[-1] - v[-2]) * (far - v[-1])
    return np.concatenate([[lo], f, [hi]]), np.concatenate([[-far], v, [far]])


@jitable
def _solve_implicit(forces, speeds, a, b):
    """(F, v_valve(F)) with F + a v_valve(F) = b, a >= 0: monotone and piecewise linear in F over
    the table (forces [N], speeds [m/s], both increasing), solved exactly: a bisection over the
    nodes finds the segment, a linear solve the point (linear extrapolation past the ends)."""
    lo, hi = 0, forces.size - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if forces[mid] + a * speeds[mid] <= b:
            lo = mid
        else:
            hi = mid
    p0 = forces[lo] + a * speeds[lo]
    s = (b - p0) / (forces[hi] + a * speeds[hi] - p0)
    return forces[lo] + s * (forces[hi] - forces[lo]), speeds[lo] + s * (speeds[hi] - speeds[lo])


#: TR-BDF2's stage fraction gamma = 2 - sqrt(2) (Bank et al. 1985; Hosea and Shampine 1996).
_TRBDF2_GAMMA = 2.0 - math.sqrt(2.0)


def _compliance_kernel(v, dt, forces, speeds, stiffness, substeps, f0, out):
    """dF/dt = k_h (v - v_valve(F)) along samples v [m/s] at interval dt [s] (module docstring).

    v_valve is the piecewise-linear inverse of the table (forces [N], speeds [m/s], both
    increasing); v is linear between samples. TR-BDF2 (second order and L-stable, so a stiff
    fluid column neither rings nor needs a step that follows k_h: the step count, ``substeps``
    per sample, stays fixed while a fit moves k_h, and the model is smooth in it): a
    trapezoidal stage to t + gamma h, then BDF2 to t + h, each an implicit equation
    F + a v_valve(F) = b solved exactly (:func:`_solve_implicit`). out[i] = F [N] at sample i.
    """
    gam = _TRBDF2_GAMMA
    h = dt / substeps
    a1 = 0.5 * gam * h * stiffness
    a2 = (1.0 - gam) / (2.0 - gam) * h * stiffness
    c_mid = 1.0 / (gam * (2.0 - gam))
    c_old = (1.0 - gam) ** 2 / (gam * (2.0 - gam))
    f = f0
    g = _solve_implicit(forces, speeds, 0.0, f0)[1]
    out[0] = f
    for i in range(v.size - 1):
        dv = (v[i + 1] - v[i]) / substeps
        for j in range(substeps):
            v0 = v[i] + j * dv
            vm, v1 = v0 + gam * dv, v0 + dv
            fm = _solve_implicit(forces, speeds, a1, f + a1 * (v0 - g + vm))[0]
            f, g = _solve_implicit(forces, speeds, a2, c_mid * fm - c_old * f + a2 * v1)
        out[i + 1] = f


#: Sub-step of the compliance integration [s] (at most; a whole number per sample).
COMPLIANCE_STEP = 2.5e-4


def bi_viscous_speed(force, valve_speed, pre_yield_damping: float):
    """Stroke speed [m/s] of a valve with a pre-yield flow path in parallel: s_dot = v_valve(F) +
    F / c_pre (module docstring, "Pre-yield flow").

    The two paths see the same pressure, P = F / A (Eq 3), and their flows add; the laminar path's
    flow is linear in P, Q_pre = A^2 P / c_pre. Below the yield force, where the MR valve passes
    no flow (v_valve = 0), this is the pre-yield branch of the bi-viscous model, F = c_pre s_dot
    (Wereley, Pang and Kamath 1998, J. Intell. Mater. Syst. Struct. 9(8), 642-649; reviewed in
    Wang and Liao 2011, Smart Mater. Struct. 20, 023001). Above it the post-yield slope is
    c c_pre / (c + c_pre) for a valve of slope c, not the bi-viscous model's c: the flows add,
    the forces do not.

    Parameters
    ----------
    force : array_like
        F [N] (the valve's force table, :func:`valve_force_table`).
    valve_speed : array_like
        v_valve(F) [m/s], the MR valve's speed at ``force``.
    pre_yield_damping : float
        c_pre [N s/m], the pre-yield path's damping coefficient (positive).

    Returns
    -------
    numpy.ndarray
        s_dot [m/s] at ``force``.
    """
    if not (np.isfinite(pre_yield_damping) and pre_yield_damping > 0):
        raise InputError(
            "pre_yield_damping", pre_yield_damping, "a positive pre-yield damping c_pre [N*s/m]"
        )
    return np.asarray(valve_speed, dtype=float) + np.asarray(force, dtype=float) / pre_yield_damping


def valve_with_pre_yield(force_of_velocity, stroke_velocity, pre_yield_damping: float):
    """Rigid damper force [N] at s_dot [m/s] of the valve ``force_of_velocity`` with the
    pre-yield path c_pre [N s/m] in parallel: F solving s_dot = v_valve(F) + F / c_pre
    (:func:`bi_viscous_speed`), exact on the valve's table (:func:`valve_force_table`,
    piecewise linear between its nodes)."""
    v = np.asarray(stroke_velocity, dtype=float)
    forces, speeds = valve_force_table(force_of_velocity, float(np.max(np.abs(v), initial=0.0)))
    return np.interp(v, bi_viscous_speed(forces, speeds, pre_yield_damping), forces)


def compliant_force(
    force_of_velocity, time, stroke_velocity, stiffness: float, pre_yield_damping=None
):
    """Damper force [N] with chamber compliance (module docstring): dF/dt = k_h (s_dot -
    v_valve(F)), F(t_0) = F_valve(s_dot(t_0)); with ``pre_yield_damping`` c_pre [N s/m] the
    valve's speed is v_valve(F) + F / c_pre (:func:`bi_viscous_speed`).

    Parameters
    ----------
    force_of_velocity : callable
        The rigid valve's force [N] at an array of s_dot [m/s] (e.g. :func:`model_force` without
        the gas force), increasing in s_dot.
    time : array_like
        t [s], uniformly sampled.
    stroke_velocity : array_like
        s_dot [m/s] at ``time``.
    stiffness : float
        k_h = K_eff A^2 / V [N/m], the fluid column's stiffness.
    pre_yield_damping : float, optional
        c_pre [N s/m] of a pre-yield flow path in parallel with the valve; default none.

    Returns
    -------
    numpy.ndarray
        F [N] at ``time``.
    """
    from .velocity import uniform_step

    if not (np.isfinite(stiffness) and stiffness > 0):
        raise InputError("stiffness", stiffness, "a positive stiffness k_h [N/m]")
    v = np.ascontiguousarray(stroke_velocity, dtype=float)
    dt = uniform_step(time)
    forces, speeds = valve_force_table(force_of_velocity, float(np.max(np.abs(v))))
    if pre_yield_damping is not None:
        speeds = bi_viscous_speed(forces, speeds, pre_yield_damping)
    substeps = max(1, math.ceil(dt / COMPLIANCE_STEP - 1e-9))
    f0 = float(np.interp(v[0], speeds, forces))
    out = np.empty(v.size)
    compile_kernel(_compliance_kernel)(
        v, float(dt), forces, speeds, float(stiffness), substeps, f0, out
    )
    return out


# ---------------------------------------------------------------------------------------------
# Bouc-Wen baselines


@jitable
def bouc_wen_rates(x, v, z, y, c0, k0, alpha, delta, beta, c1, spencer):
    """(dz/dt, dy/dt) of the normalised Bouc-Wen variable z and Spencer's internal displacement y
    [m] at displacement x [m] and velocity v [m/s] (y is unused, dy/dt = 0, without Spencer)."""
    yd = (alpha * z + c0 * v + k0 * (x - y)) / (c0 + c1) if spencer else 0.0
    vr = v - yd
    zd = (vr - beta * abs(vr) * z * abs(z) - (1.0 - beta) * vr * z * z) / delta
    return zd, yd


def _bouc_wen_kernel(x, v, dt, p, spencer, out):
    """Force of the (modified) Bouc-Wen model along sampled x [m], v [m/s] (see module docstring).

    p = (c0, k0, alpha, delta, beta) for Bouc-Wen; (c0, k0, alpha, delta, beta, c1, k1) for
    Spencer's model. out[i] = force [N] at sample i. Explicit midpoint rule, sub-stepped so that
    |v| h / delta <= 0.2, with x and v linear between samples.
    """
    c0, k0, alpha, delta, beta = p[0], p[1], p[2], p[3], p[4]
    c1 = p[5] if spencer else 0.0
    k1 = p[6] if spencer else 0.0
    xm = 0.0
    for i in range(x.size):
        xm += x[i]
    xm /= x.size
    z = 0.0
    y = x[0]
    for i in range(x.size):
        if spencer:
            ydot = (alpha * z + c0 * v[i] + k0 * (x[i] - y)) / (c0 + c1)
            out[i] = c1 * ydot + k1 * (x[i] - xm)
        else:
            out[i] = c0 * v[i] + k0 * (x[i] - xm) + alpha * z
        if i == x.size - 1:
            break
        vmax = max(abs(v[i]), abs(v[i + 1]))
        n = min(2000, max(1, math.ceil(5.0 * vmax * dt / delta)))
        h = dt / n
        dx, dv = x[i + 1] - x[i], v[i + 1] - v[i]
        for j in range(n):
            f0, f1 = j / n, (j + 0.5) / n
            zd, yd = bouc_wen_rates(
                x[i] + f0 * dx, v[i] + f0 * dv, z, y, c0, k0, alpha, delta, beta, c1, spencer
            )
            zd, yd = bouc_wen_rates(
                x[i] + f1 * dx,
                v[i] + f1 * dv,
                z + 0.5 * h * zd,
                y + 0.5 * h * yd,
                c0,
                k0,
                alpha,
                delta,
                beta,
                c1,
                spencer,
            )
            z += h * zd
            y += h * yd


def bouc_wen_force(params, displacement, velocity, dt: float, spencer: bool = False):
    """Force [N] of the Bouc-Wen (5 parameters) or Spencer (7) model along a uniformly sampled
    displacement [m] and velocity [m/s] with sample interval ``dt`` [s]."""
    x = np.ascontiguousarray(displacement, dtype=float)
    v = np.ascontiguousarray(velocity, dtype=float)
    out = np.empty(x.size)
    compile_kernel(_bouc_wen_kernel)(
        x, v, float(dt), np.asarray(params, dtype=float), bool(spencer), out
    )
    return out


def _bingham(v, force, mask):
    a = np.c_[v[mask], np.sign(v[mask])]
    (c, fy), *_ = np.linalg.lstsq(a, force[mask], rcond=None)
    return {"c [N*s/m]": float(c), "F_y [N]": float(fy)}, c * v + fy * np.sign(v)


def _fit_bouc_wen(x, v, force, mask, dt, start, spencer):
    from scipy.optimize import least_squares

    c, fy = start
    peak_x = float(np.ptp(x)) / 2 or 1e-3
    #          c0          k0      alpha   delta          beta
    x0 = [max(c, 1.0), 0.0, max(fy, 1.0), 0.05 * peak_x, 0.5]
    lo = [0.0, -1e7, 0.0, 1e-3 * peak_x, 0.0]
    hi = [1e7, 1e7, 1e6, peak_x, 1.0]
    names = ["c0 [N*s/m]", "k0 [N/m]", "alpha [N]", "delta [m]", "beta [-]"]
    if spencer:
        x0 += [10 * max(c, 1.0), 0.0]
        lo += [1.0, -1e7]
        hi += [1e9, 1e7]
        names += ["c1 [N*s/m]", "k1 [N/m]"]
    scale = np.maximum(np.abs(x0), [1.0, 100.0, 1.0, 1e-5, 0.1] + ([1.0, 100.0] if spencer else []))

    def res(p):
        return bouc_wen_force(p, x, v, dt, spencer)[mask] - force[mask]

    sol = least_squares(res, np.clip(x0, lo, hi), bounds=(lo, hi), x_scale=scale, max_nfev=300)
    return dict(zip(names, map(float, sol.x))), bouc_wen_force(sol.x, x, v, dt, spencer)


def fit_baselines(time, displacement, velocity, force, mask=None, models=BASELINES) -> dict:
    """Bingham, Bouc-Wen and Spencer's model (those of ``models``) fitted to one test's samples
    where ``mask``.

    Returns name -> {"params": {...}, "force": model force [N] at every sample, "rms [N]"}.
    """
    from .velocity import uniform_step

    v = np.asarray(velocity, dtype=float)
    f = np.asarray(force, dtype=float)
    x = np.asarray(displacement, dtype=float)
    mask = np.ones(v.size, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    dt = uniform_step(time)
    out = {}
    params, model = _bingham(v, f, mask)
    out["bingham"] = {"params": params, "force": model}
    start = (params["c [N*s/m]"], params["F_y [N]"])
    for name, spencer in (("bouc_wen", False), ("spencer", True)):
        if name not in models:
            continue
        params, model = _fit_bouc_wen(x, v, f, mask, dt, start, spencer)
        out[name] = {"params": params, "force": model}
    for entry in out.values():
        d = entry["force"][mask] - f[mask]
        entry["rms [N]"] = float(np.sqrt(np.mean(d * d)))
    return out


# ---------------------------------------------------------------------------------------------
# Fits grouped by current

#: Parameters of a damper fit: name -> (unit, default bounds). Design parameters
#: (:data:`mrshock.identification.PARAMETERS`) plus the symmetric valve's own.
DAMPER_PARAMETERS = {
    "tau_y": ("Pa", (0.0, 1e6)),
    "n": ("-", (0.1, 2.0)),
    "k_h": ("N/m", (1e3, 1e11)),
    "c_pre": ("N*s/m", (1e1, 1e10)),
}
GROUPINGS = ("current", "file", "none")
#: Parameters fitted by default per valve. The symmetric valve's include the chamber compliance
#: k_h and the pre-yield damping c_pre: on every one of the 35 measured UTFSM files each lowers the
#: RMS force error (docs/damper_tests.md).
DEFAULT_PARAMETERS = {"symmetric": ("mu", "tau_y", "k_h", "c_pre"), "paper": ("mu", "tau0")}


@dataclass(frozen=True)
class GroupFit(Result):
    """One group's fit (one current, one file, or all): values, intervals, diagnostics (SI; a
    parameter's unit is :data:`DAMPER_PARAMETERS`' or :data:`mrshock.identification.PARAMETERS`')."""

    key: str = quantity(None, "the group: a current, a file or all")
    current: float = quantity("A", "the group's coil current I")
    params: tuple = quantity(None, "fitted parameters, in order")
    values: dict = quantity(None, "name -> fitted value (SI)")
    initial: dict = quantity(None, "name -> starting value (SI)")
    stderr: dict = quantity(None, "name -> standard error (SI)")
    ci: dict = quantity(None, "name -> Jacobian confidence interval (SI)")
    ci_bootstrap: dict = quantity(None, "name -> block-bootstrap interval (SI)")
    correlation: np.ndarray = quantity("-", "parameter correlation matrix")
    on_bound: list = quantity(None, "parameters at a bound of the fit")
    residual_test: dict = quantity(None, "runs test of the residuals' signs")
    samples: int = quantity("-", "samples fitted")
    rms_residual: float = quantity("N", "RMS force residual")
    files: list = quantity(None, "the group's test files")
    success: bool = quantity(None, "scipy least_squares converged")
    findings: list = quantity(None, "(severity, code, message) of the fit", default_factory=list)

    @property
    def ci_model(self) -> dict:
        """name -> interval with model error (hull of the Jacobian and bootstrap intervals)."""
        from ..identification import hull

        return hull(self.ci, self.ci_bootstrap)

    def to_record(self) -> dict:
        """The group's JSON record: each parameter keyed with its unit (``"mu [Pa*s]"``), its
        start, value, standard error and intervals."""
        return {
            "group": self.key,
            "current [A]": self.current,
            "files": self.files,
            "samples": self.samples,
            "rms_residual [N]": self.rms_residual,
            "success": self.success,
            "parameters": {
                f"{p} [{parameter_unit(p)}]": {
                    "initial": self.initial[p],
                    "value": self.values[p],
                    "stderr": self.stderr[p],
                    "ci_jacobian": list(self.ci[p]),
                    "ci_bootstrap": list(self.ci_bootstrap[p]) if p in self.ci_bootstrap else None,
                    "ci_with_model_error": list(self.ci_model[p]),
                    "on_bound": p in self.on_bound,
                }
                for p in self.params
            },
            "correlation [-]": np.asarray(self.correlation).tolist(),
            "residual_test": self.residual_test,
            "findings": [list(f) for f in self.findings],
        }


def parameter_unit(name: str) -> str:
    """The unit of a fitted parameter: :data:`mrshock.identification.PARAMETERS`' (mu, tau0,
    ...) or :data:`DAMPER_PARAMETERS`' (tau_y, k_h, c_pre, n)."""
    from ..identification import PARAMETERS

    return PARAMETERS[name][1] if name in PARAMETERS else DAMPER_PARAMETERS[name][0]


@dataclass(frozen=True)
class DamperIdentification(Result):
    """Result of :func:`identify_damper`: one :class:`GroupFit` per group and one row per file
    with the RMS force error [% of peak force] of the fitted model and of the baselines on the
    same samples. :meth:`to_record` is the fit's JSON summary (parameters keyed with their
    units)."""

    valve: str = quantity(None, '"paper" or "symmetric"')
    losses: str = quantity(None, '"total" or "major"')
    grouping: str = quantity(None, '"current", "file" or "all"')
    groups: list = quantity(None, "one GroupFit per group")
    files: list = quantity(None, "per file: samples, peak force [N], RMS errors [% of peak]")
    confidence: float = quantity("-", "confidence of the intervals")
    notes: list = quantity(None, "what reading the files changed")
    design: object = quantity(None, "the design the fit started from", record=False)
    curves: dict = quantity(
        None, "by current: each parameter against the current", default_factory=dict
    )
    series: list = quantity(
        None, "per test: trace, velocity, model force", default_factory=list, record=False
    )

    def to_record(self) -> dict:
        """The JSON summary, units in the keys (each parameter with its own unit)."""
        groups = [g.to_record() for g in self.groups]
        rows = [dict(r) for r in self.files]
        total = {
            k: float(np.sqrt(np.mean([r[k] ** 2 for r in rows])))
            for k in rows[0]
            if k.startswith("rms [% of peak]")
        }
        fitted = list(self.groups[0].params) if self.groups else []
        return {
            "kind": "damper",
            "valve": self.valve,
            "model": f"{self.valve} valve"
            + (", chamber compliance k_h" if "k_h" in fitted else ", rigid")
            + (", pre-yield damping c_pre" if "c_pre" in fitted else "")
            + (", Herschel-Bulkley n" if "n" in fitted else ""),
            "fitted": fitted,
            "losses": self.losses,
            "grouping": self.grouping,
            "confidence [-]": self.confidence,
            "notes": self.notes,
            "groups": groups,
            "files": rows,
            "all_files_rms [% of peak]": total,
        }

    def design_changes(self) -> dict:
        """``{design path: SI value}`` the fit determines, for ``design.updated``: one group
        fitting design parameters only (mu, tau0, the loss coefficients) gives them
        (:func:`mrshock.identification.parameter_changes`); a fit of mu grouped by current gives
        the plastic-viscosity curve and mu at 0 A (:func:`fitted_viscosity_design`).

        Raises
        ------
        InputError
            Parameters that differ per group and make no viscosity curve (which, and why).
        """
        from ..identification import PARAMETERS, parameter_changes

        if len(self.groups) == 1 and all(p in PARAMETERS for p in self.groups[0].params):
            return parameter_changes(self.design, self.groups[0].values)
        fitted, why = fitted_viscosity_design(self)
        if fitted is None:
            params = list(self.groups[0].params) if self.groups else []
            raise InputError(
                "design_changes", f"a fit by {self.grouping} of {params}", f"{why} for a design"
            )
        return {
            "fluid.plastic_viscosity": fitted.fluid.plastic_viscosity,
            "fluid.viscosity_curve": fitted.fluid.viscosity_curve,
        }

    def table(self):
        """pandas DataFrame: per file, the RMS force error [% of peak force] of the fitted model
        and of each baseline on the same samples."""
        import pandas as pd

        return pd.DataFrame(self.files)

    def findings(self) -> list:
        """(severity, code, message) of every group."""
        return [f for g in self.groups for f in g.findings]


#: Speed bands (each direction) of a damper fit's bootstrap blocks.
SPEED_BANDS = 6


def _blocks(velocity: np.ndarray) -> np.ndarray:
    """Bootstrap block of each sample: its direction and band of |s_dot| (equal-count bands of
    the test's speeds). Identical cycles of a sine test resample to identical fits, so cycles
    alone say nothing about model error; resampling speed bands reweights the speeds, and the
    fits move as far as the model's error changes with speed."""
    speed = np.abs(velocity)
    edges = np.quantile(speed, np.linspace(0, 1, SPEED_BANDS + 1)[1:-1])
    return np.searchsorted(edges, speed) + SPEED_BANDS * (velocity < 0)


class _GroupModel:
    """The model force of one group's samples as a function of the fitted parameter vector.

    ``series`` are the group's tests (dicts with "trace", "v", "mask", "current"); the force is
    that of the masked samples, concatenated. With ``k_h`` fitted, each test is integrated over
    all its samples (the compliance state needs its history) and then masked; with ``c_pre`` the
    valve has the pre-yield path in parallel (:func:`bi_viscous_speed`).
    """

    def __init__(self, design, names, valve, losses, gas_pressure, lo, hi, x_scale, series):
        self.design, self.names, self.valve, self.losses = design, names, valve, losses
        self.gas_pressure, self.lo, self.hi, self.x_scale = gas_pressure, lo, hi, x_scale
        self.series = series

    def test_force(self, x, s, masked=True):
        """Model force [N] of one test ``s`` (its masked samples, or all)."""
        from ..identification import PARAMETERS, apply_parameters

        vals = dict(zip(self.names, x))
        dparams = {p: vals[p] for p in self.names if p in PARAMETERS}
        if "tau_y" in vals and "tau0" not in vals and s["current"] == 0:
            dparams["tau0"] = vals["tau_y"]  # without field the fluid's yield stress is tau_0
        d = apply_parameters(self.design, dparams) if dparams else self.design

        def force(v, gas=self.gas_pressure):
            return model_force(
                d,
                v,
                s["current"],
                self.valve,
                self.losses,
                yield_stress=vals.get("tau_y"),
                flow_index=vals.get("n", 1.0),
                gas_pressure=gas,
            )

        c_pre = vals.get("c_pre")
        if "k_h" not in vals and c_pre is None:
            return force(s["v"][s["mask"]] if masked else s["v"])
        if "k_h" in vals:
            f = compliant_force(
                lambda v: force(v, None), s["trace"].time, s["v"], vals["k_h"], c_pre
            )
        else:
            f = valve_with_pre_yield(lambda v: force(v, None), s["v"], c_pre)
        if self.gas_pressure is not None:
            f = f + pneumatic_force_eq4(d.geometry.piston_outer_diameter, self.gas_pressure)
        return f[s["mask"]] if masked else f

    def force(self, x):
        return np.concatenate([self.test_force(x, s) for s in self.series])

    def solve(self, x0, meas, sel=None, max_nfev=None):
        from scipy.optimize import least_squares

        sel = slice(None) if sel is None else sel
        return least_squares(
            lambda x: self.force(x)[sel] - meas[sel],
            np.clip(x0, self.lo, self.hi),
            bounds=(self.lo, self.hi),
            x_scale=self.x_scale,
            method="trf",
            max_nfev=max_nfev,
        )


def identify_damper(
    design,
    traces,
    params=None,
    valve: str = "symmetric",
    grouping: str = "current",
    windows=(),
    losses: str = "total",
    velocity_method: str = "auto",
    velocity_options: dict | None = None,
    gas_pressure: float | None = None,
    confidence: float = 0.95,
    bootstrap: int = 100,
    seed: int = 0,
    baselines=True,
    bounds=None,
) -> DamperIdentification:
    """Fit model parameters to damper tests, per current (or per file, or all together).

    Parameters
    ----------
    design : Design
        Geometry, fluid and losses held fixed; start values.
    traces : sequence of Trace
        Damper tests (``trace.kind == "damper"``), each at a constant current.
    params : sequence of str, optional
        Default :data:`DEFAULT_PARAMETERS` of the valve. Design parameters
        (:data:`mrshock.identification.PARAMETERS`: mu, tau0, k_oc, ...) and,
        with ``valve="symmetric"``, ``tau_y`` (yield stress in the poles at the group's current
        [Pa]) and ``n`` (Herschel-Bulkley flow index [-]); with either valve ``k_h``, the
        chamber compliance's stiffness K_eff A^2 / V [N/m] (:func:`compliant_force`; started at
        the peak force over 5 % of the stroke amplitude) and ``c_pre``, the pre-yield damping
        [N s/m] (:func:`bi_viscous_speed`; started at 50 times the peak force over the peak
        speed). Each is fitted once per group: with
        ``grouping="current"`` mu(I) is the field-dependent plastic viscosity.
    valve : {"symmetric", "paper"}
    grouping : {"current", "file", "none"}
    windows : sequence of Window or str
        Samples fitted (a sample in any window counts); default all samples, both directions.
    gas_pressure : float, optional
        Accumulator pressure [Pa] for the model's gas force (Eq 4); default none (the measured
        offset is removed on reading instead).
    bootstrap : int
        Block-bootstrap resamples for the interval with model error (0: none); the blocks are
        the speed bands of each direction of each file (:func:`_blocks`).
    baselines : bool or sequence of str
        Fit Bingham, Bouc-Wen and Spencer's model (or those named, of :data:`BASELINES`) to each
        file's samples too.

    Returns
    -------
    DamperIdentification
    """
    design = as_design(design)
    from ..identification import (
        PARAMETERS,
        _intervals,
        block_bootstrap,
        current_value,
        fit_findings,
        parameter_name,
        resample_count,
        residual_test,
        traces_of_kind,
    )
    from .compare import Window
    from .velocity import estimate_velocity

    bootstrap = resample_count(bootstrap)
    valve = _valve(valve)
    if grouping not in GROUPINGS:
        raise InputError("grouping", grouping, f"one of {list(GROUPINGS)}")
    traces = traces_of_kind(traces, "damper", "damper tests (a force column)")
    names = []
    for p in DEFAULT_PARAMETERS[valve] if params is None else params:
        p = p.strip()
        if p in DAMPER_PARAMETERS:
            if valve != "symmetric" and p not in ("k_h", "c_pre"):
                raise InputError("params", p, 'valve="symmetric" (tau_y, n are its parameters)')
            names.append(p)
        else:
            try:
                names.append(parameter_name(p))
            except InputError as exc:
                raise InputError(
                    "params",
                    p,
                    f"one of the damper fit's {list(DAMPER_PARAMETERS)} or the design's "
                    f"{list(PARAMETERS)} (or their design paths)",
                ) from exc
    names = tuple(dict.fromkeys(names))
    if not names:
        raise InputError("params", params, "at least one parameter")
    wins = [Window.of(w) for w in windows]

    series = []
    for j, tr in enumerate(traces):
        v = estimate_velocity(tr, velocity_method, **(velocity_options or {}))
        mask = _window_mask(v, wins)
        if mask.sum() < 10:
            raise InputError("windows", f"{int(mask.sum())} samples of {tr.source}", "10 or more")
        current = float(np.median(tr.current)) if tr.current is not None else 0.0
        name = _test_name(tr, j)
        series.append(
            {
                "name": name,
                "trace": tr,
                "v": v,
                "mask": mask,
                "current": current,
            }
        )
    if grouping == "current":
        keys = sorted({round(s["current"], 6) for s in series})
        groups = [[s for s in series if round(s["current"], 6) == k] for k in keys]
    elif grouping == "file":
        groups = [[s] for s in series]
    else:
        groups = [series]
        if "tau_y" in names and len({round(s["current"], 6) for s in series}) > 1:
            raise InputError(
                "grouping", "none", '"current" or "file" to fit tau_y (one per current)'
            )

    def start_value(p, group):
        if p == "tau_y":
            return float(design.yield_stress_at_current(group[0]["current"]))
        if p == "n":
            return 1.0
        if p == "c_pre":  # a pre-yield slope steep beside the post-yield one
            return float(
                np.median(
                    [50 * np.max(np.abs(s["trace"].force)) / np.max(np.abs(s["v"])) for s in group]
                )
            )
        if p == "k_h":  # the force reverses within 5 % of the stroke amplitude
            return float(
                np.median(
                    [
                        np.max(np.abs(s["trace"].force)) / (0.025 * np.ptp(s["trace"].stroke))
                        for s in group
                    ]
                )
            )
        return current_value(design, p)

    def bound(p):
        if bounds and p in bounds:
            return tuple(map(float, bounds[p]))
        return PARAMETERS[p][2] if p in PARAMETERS else DAMPER_PARAMETERS[p][1]

    fits, rows = [], []
    rng = np.random.default_rng(seed)
    for group in groups:
        v = np.concatenate([s["v"][s["mask"]] for s in group])
        meas = np.concatenate([s["trace"].force[s["mask"]] for s in group])
        block = np.concatenate(
            [_blocks(s["v"])[s["mask"]] + 1000000 * k for k, s in enumerate(group)]
        )
        start = {p: start_value(p, group) for p in names}
        lo = np.array([bound(p)[0] for p in names])
        hi = np.array([bound(p)[1] for p in names])
        x_start = np.clip([start[p] for p in names], lo, hi)
        x_scale = np.where(x_start != 0, np.abs(x_start), np.maximum((hi - lo) * 1e-3, 1e-12))
        x_start = np.clip(x_start, lo + 1e-9 * x_scale, hi - 1e-9 * x_scale)

        gm = _GroupModel(design, names, valve, losses, gas_pressure, lo, hi, x_scale, group)
        sol = gm.solve(x_start, meas)
        iv = _intervals(names, sol, block, confidence)
        boot = block_bootstrap(
            lambda sel, gm=gm, sol=sol, meas=meas: gm.solve(sol.x, meas, sel, max_nfev=100).x,
            names,
            block,
            bootstrap,
            rng,
            confidence,
        )
        resid = sol.fun
        test = residual_test(resid, block)
        cur0 = group[0]["current"]
        key = (
            f"{cur0:g} A"
            if grouping == "current"
            else (group[0]["name"] if grouping == "file" else "all")
        )
        rms = float(np.sqrt(np.mean(resid * resid)))
        on_bound, findings = fit_findings(
            key, names, iv, lo, hi, rms, float(np.sqrt(np.mean(meas * meas))), "N", test, boot
        )
        fits.append(
            GroupFit(
                key=key,
                current=cur0,
                params=names,
                values=iv["values"],
                initial=start,
                stderr=iv["stderr"],
                ci=iv["ci"],
                ci_bootstrap=boot,
                correlation=iv["correlation"],
                on_bound=on_bound,
                residual_test=test,
                samples=int(v.size),
                rms_residual=rms,
                files=[s["name"] for s in group],
                success=bool(sol.success),
                findings=findings,
            )
        )
        for s in group:
            tr = s["trace"]
            model = gm.test_force(sol.x, s, masked=False)
            s["model"] = model
            m = s["mask"]
            peak = float(np.max(np.abs(tr.force[m])))
            row = {
                "file": s["name"],
                "current [A]": s["current"],
                "samples": int(m.sum()),
                "peak force [N]": peak,
                f"rms [% of peak], mrshock {valve}": 100
                * float(np.sqrt(np.mean((model[m] - tr.force[m]) ** 2)))
                / peak,
            }
            if baselines:
                chosen = BASELINES if baselines is True else tuple(baselines)
                base = fit_baselines(tr.time, tr.stroke, s["v"], tr.force, m, chosen)
                for b in chosen:
                    row[f"rms [% of peak], {b}"] = 100 * base[b]["rms [N]"] / peak
            rows.append(row)
    notes = sorted({n for s in series for n in s["trace"].notes})
    curves = {}
    if grouping == "current" and len(fits) > 1:
        for p in names:
            curves[p] = {
                "current [A]": [g.current for g in fits],
                "value": [g.values[p] for g in fits],
            }
        curves["field [A/m]"] = [float(design.field_strength(g.current)) for g in fits]
    return DamperIdentification(
        valve=valve,
        losses=losses,
        grouping=grouping,
        groups=fits,
        files=rows,
        confidence=confidence,
        notes=notes,
        design=design,
        curves=curves,
        series=[{k: s[k] for k in ("trace", "v", "model", "current")} for s in series],
    )


def fitted_viscosity_design(result: DamperIdentification):
    """The design of a fit grouped by current with mu fitted, its plastic viscosity curve
    ``[fluid.plastic_viscosity_curve]`` (a table: mu of each current's group against the field
    H(I) at that current) in the fluid, and mu the 0 A group's; or (None, why not) when that
    cannot be: no 0 A group, fewer than two currents, or a viscosity falling with field (the
    curve must rise, :func:`mrshock.curves.validate_curve`). Returns (design or None, message)."""
    import dataclasses

    from ..curves import TableCurve
    from ..errors import DesignError

    fits = sorted(result.groups, key=lambda g: g.current)
    if result.grouping != "current" or len(fits) < 2 or "mu" not in fits[0].params:
        return None, "a fit grouped by current (--group current) of mu over two or more currents"
    if fits[0].current != 0:
        return None, f"a 0 A group (the lowest current is {fits[0].current:g} A)"
    d = result.design
    fields = [float(d.field_strength(g.current)) for g in fits]
    mus = [float(g.values["mu"]) for g in fits]
    source = "mrshock fit --group current: mu of each current's group against H(I)"
    curve = TableCurve(tuple(fields), tuple(mus), "kA/m", "Pa*s", 1e3, 1.0, source)
    try:
        fluid = dataclasses.replace(d.fluid, plastic_viscosity=mus[0], viscosity_curve=curve)
    except DesignError as err:
        return None, f"a viscosity rising with field ({err})"
    return dataclasses.replace(d, fluid=fluid), (
        "plastic viscosity curve [fluid.plastic_viscosity_curve]: "
        + ", ".join(f"{m:.4g} Pa*s at {h / 1e3:.4g} kA/m" for h, m in zip(fields, mus))
    )


def equivalent_valve(design, plastic_viscosity, yield_stress, gaps, fluid=None) -> list:
    """Equivalent valves of a damper without a drawing: piston area, diameter and active length
    that give the fitted force with a real fluid, one per gap (the family is not unique).

    The symmetric valve's force is, to the accuracy of Yang's c, set by two products of geometry
    and fluid: the viscous coefficient A^2 mu L / (D_o t^3) (Eq 5, 10) and the yield force
    A tau_y L_p / t (Eq 13, 15). A fit in the design's geometry (A_0, D_o0, t_0, L_0, L_p0) with
    equivalent mu_eq, tau_eq fixes both. A valve of the same shape (D_o / sqrt(A) and L_p / L
    as the design's) holding a fluid of viscosity mu_f and yield stress tau_f matches them for
    every gap t with

        A = (K_1 / K_2)^2 t^4,  L = K_2 t / A,
        K_1 = A_0^2 mu_eq L_0 (D_o0 / sqrt(A_0)) / (D_o0 t_0^3 mu_f),
        K_2 = A_0 tau_eq L_p0 / (t_0 tau_f L_p0 / L_0),

    so the data identify a one-parameter family (area ~ t^4, length ~ t^-3), not a valve: the gap
    (and the shape) must come from elsewhere. With one yield stress along the whole gap (a 0 A
    fit) the family is exact for Bingham slit flow (the plug fraction and the flow both scale
    out); at I > 0 the non-pole term (tau_0 outside the poles) is matched only through the
    shape.

    Parameters
    ----------
    design : Design
        The geometry the fit used.
    plastic_viscosity, yield_stress : float
        Fitted mu_eq [Pa s] and tau_eq [Pa] (e.g. a 0 A group's mu and tau_y).
    gaps : sequence of float
        Gaps t [m] to list.
    fluid : (float, float), optional
        The real fluid's (mu_f [Pa s], tau_f [Pa]) at the fit's current; default the design
        fluid's off-state values (mu, tau_0), right for a 0 A fit.

    Returns
    -------
    list of dict
        gap [m], piston_area [m^2], piston_diameter [m], active_length [m], pole_length_sum [m].
    """
    design = as_design(design)
    g = design.geometry
    mu_f, tau_f = fluid or (design.fluid.plastic_viscosity, design.fluid.initial_yield_stress)
    for name, value in (("plastic_viscosity", plastic_viscosity), ("fluid viscosity", mu_f)):
        if not value > 0:
            raise InputError(name, value, "a positive viscosity [Pa s]")
    if not (yield_stress > 0 and tau_f > 0):
        raise InputError("yield_stress", (yield_stress, tau_f), "positive yield stresses [Pa]")
    a0 = math.pi / 4 * g.strut_inner_diameter**2
    shape = g.orifice_diameter / math.sqrt(a0)
    share = g.pole_length_sum / g.valve_length
    k1 = (
        a0**2
        * plastic_viscosity
        * g.valve_length
        * shape
        / (g.orifice_diameter * g.orifice_gap**3 * mu_f)
    )
    k2 = a0 * yield_stress * g.pole_length_sum / (g.orifice_gap * tau_f * share)
    out = []
    for t in gaps:
        if not t > 0:
            raise InputError("gap", t, "a positive gap [m]")
        area = (k1 / k2) ** 2 * t**4
        length = k2 * t / area
        out.append(
            {
                "gap [m]": float(t),
                "piston_area [m^2]": float(area),
                "piston_diameter [m]": float(math.sqrt(4 * area / math.pi)),
                "active_length [m]": float(length),
                "pole_length_sum [m]": float(share * length),
            }
        )
    return out


def _test_name(trace, j: int = 0) -> str:
    from pathlib import Path

    src = trace.source
    return trace.name or (Path(src).stem if src else f"test {j}")


def _window_mask(v, windows) -> np.ndarray:
    from .compare import Window, phase_labels

    wins = [Window.of(w) for w in windows]
    if not wins:
        return np.ones(v.size, dtype=bool)
    phases = phase_labels(v, 0.0)
    mask = np.zeros(v.size, dtype=bool)
    for w in wins:
        mask |= w.mask(v, phases)
    return mask


def compare_damper(
    design,
    trace,
    valve: str = "paper",
    windows=(),
    losses: str = "total",
    velocity_method: str = "auto",
    velocity_options: dict | None = None,
    gas_pressure: float | None = None,
    name: str | None = None,
) -> dict:
    """The design's model force against one damper test, without fitting.

    Returns a JSON-friendly dict: name, current [A], cycles and frequency [Hz] of the motion,
    peak measured force [N], RMS error [N] and in % of the peak over the windows (all samples by
    default), energy dissipated per cycle [J] measured and modelled (integral of F dx over whole
    cycles), the force offset removed on reading [N] and the reading notes; and, under the key
    ``"series"`` (not JSON), the arrays for :func:`plot_damper`.
    """
    design = as_design(design)
    from .io import motion_period
    from .velocity import estimate_velocity

    if trace.kind != "damper":
        raise InputError("trace", trace.source, "a damper test (a force column)")
    v = estimate_velocity(trace, velocity_method, **(velocity_options or {}))
    current = float(np.median(trace.current)) if trace.current is not None else 0.0
    model = model_force(design, v, current, valve, losses, gas_pressure=gas_pressure)
    mask = _window_mask(v, windows)
    if not mask.any():
        raise InputError("windows", list(windows), "windows holding samples of the test")
    f = trace.force
    peak = float(np.max(np.abs(f[mask])))
    rms = float(np.sqrt(np.mean((model[mask] - f[mask]) ** 2)))
    period = motion_period(trace.time, trace.stroke)
    cycles = int((trace.time[-1] - trace.time[0]) // period)
    whole = trace.time - trace.time[0] < cycles * period
    dx = np.diff(trace.stroke)
    seg = whole[1:] & whole[:-1]
    energy = {
        "measured": float(np.sum((0.5 * (f[1:] + f[:-1]) * dx)[seg])) / max(cycles, 1),
        "model": float(np.sum((0.5 * (model[1:] + model[:-1]) * dx)[seg])) / max(cycles, 1),
    }
    return {
        "name": name or _test_name(trace),
        "kind": "damper",
        "valve": valve,
        "current [A]": current,
        "frequency [Hz]": 1.0 / period,
        "cycles": cycles,
        "samples": int(mask.sum()),
        "peak_force [N]": peak,
        "rms_error [N]": rms,
        "rms_error [% of peak]": 100 * rms / peak,
        "dissipated_per_cycle [J]": energy,
        "force_offset [N]": trace.force_offset or 0.0,
        "notes": list(trace.notes),
        "series": {"trace": trace, "v": v, "model": model, "current": current},
    }


def plot_damper(series, path, title: str):
    """Force against displacement (left) and against velocity (right), one row per current:
    measured (coloured band, one colour per test) and model (dashed black); ``series`` are dicts
    with "trace", "v" [m/s], "model" [N] and "current" [A]. Returns the path."""
    from .._figures import colormap, new_figure, save_figure

    currents = sorted({round(s["current"], 6) for s in series})
    fig, axes = new_figure(len(currents), 2, figsize=(11, 2.6 * len(currents) + 0.8), squeeze=False)
    colors = colormap("tab10").colors
    for row, c in zip(axes, currents):
        tests = [s for s in series if round(s["current"], 6) == c]
        for k, s in enumerate(tests):
            tr = s["trace"]
            name = tr.name or _test_name(tr, k)
            for ax, x in ((row[0], tr.stroke * 1e3), (row[1], s["v"] * 1e3)):
                ax.plot(x, tr.force, color=colors[k % 10], lw=2.2, alpha=0.45, label=name)
                ax.plot(
                    x, s["model"], color="k", lw=0.7, ls="--", label="model" if k == 0 else None
                )
        row[0].set_ylabel(f"force [N], {c:g} A")
        row[1].legend(fontsize=6, loc="upper left", ncol=2)
        for ax in row:
            ax.grid(alpha=0.3)
    axes[-1][0].set_xlabel("displacement [mm]")
    axes[-1][1].set_xlabel("velocity [mm/s]")
    fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)
