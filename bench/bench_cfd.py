"""Benchmark and full-accuracy validation of mrshock.cfd (OpenFOAM v1912), checked output.

Prints: the annular Poiseuille check on three meshes (error vs exact, observed order); the
compression case at 2.5 m/s and the rebound case at 1.33 m/s on the default mesh next to the
paper's values, the compression loss split into contraction / developing / expansion next to
the handbook's terms, the loss coefficient with P_1 and P_2 read other ways (static pressure at
the outlet; on the orifice's mid-radius line 5 and 20 mm outside the valve) and with k-epsilon
in the gap too, and both entry
lengths (99 % velocity; pressure gradient within 1 %);
the rebound case with a recoil valve drawn at three lifts (split, loss coefficients, the added
bypass loss vs the handbook's recoil terms, the lift that gives the paper's split) and the
compression case with it seated; mesh convergence of the compression loss coefficient and its
terms on three meshes (observed order, Richardson estimate); wall times with ratios against the
handbook estimate and the coarse mesh. Exits non-zero when a check fails. Takes about 15
minutes on 2 idle cores (the 27-cell mesh alone about 4), and an hour or more on a shared
machine. The recoil-valve runs are relaxed 0.8/0.7 (`cfd.case.relaxation`): 1.1 and 1.25 mm
converge in about 570 iterations, 1.0 mm goes to the 3000-iteration cap (inlet pressure varying
about 5 %; it converges at the open bypass's 0.5).
"""

from __future__ import annotations

import itertools
import math
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import mrshock
from mrshock.cfd import run_loss_cases
from mrshock.cfd.annulus import friction_factor_reynolds, run_annulus
from mrshock.hydraulics import orifice_loss_coefficient_eq37, valve_coefficients
from mrshock.losses.analytic import annular_poiseuille_gradient
from mrshock.losses.handbook import handbook_path, recoil_valve_terms

PAPER = {
    "entry_length [mm]": 85.0,
    "orifice_compression": 2.779,
    "orifice_rebound": 3.233,
    "bypass_rebound": 14.25,
    "Q_o [L/s]": 1.886,
    "Q_b [L/s]": 1.508,
}
failures = []


def one_case(design, velocity, mode, method, case_dir=None, **options):
    """One operating point through :func:`mrshock.cfd.run_loss_cases`."""
    dirs = None if case_dir is None else [case_dir]
    return run_loss_cases(design, [(mode, velocity)], method, dirs, **options)[0]


def check(name, ok, detail):
    print(f"  [{'ok' if ok else 'FAIL'}] {name}: {detail}")
    if not ok:
        failures.append(name)


def rel(a, b):
    return f"{a:.4g} vs paper {b:.4g} ({100 * (a / b - 1):+.1f} %)"


def main() -> int:
    if shutil.which("blockMesh") is None:
        print("bench_cfd: OpenFOAM not installed (blockMesh not on PATH); skipped")
        return 0
    d = mrshock.designs.kang2021()
    g = d.geometry
    root = Path(tempfile.mkdtemp(prefix="bench-cfd-"))
    print(f"bench_cfd: cases in {root}")

    t = time.perf_counter()
    hb_c = one_case(d, 2.5, "compression", "handbook")
    t_first = time.perf_counter() - t
    t = time.perf_counter()
    for _ in range(200):
        hb_c = one_case(d, 2.5, "compression", "handbook")
    t_hb = (time.perf_counter() - t) / 200
    hb_r = one_case(d, 1.33, "rebound", "handbook")
    print(
        f"handbook estimate: {t_hb * 1e3:.3f} ms per call "
        f"(the first {t_first * 1e3:.0f} ms: imports fluids and scipy)"
    )
    for name, p in {**hb_c.paths, **{f"rebound {k}": v for k, v in hb_r.paths.items()}}.items():
        print(
            f"  {name}: sum k {p.total:.3f} = "
            + " + ".join(f"{k} {v:.3f}" for k, v in p.terms.items())
        )

    print("annular Poiseuille flow (cyclic annulus, Table 1 orifice), exact f*Re 95.98:")
    ri, ro = (g.orifice_diameter - g.orifice_gap) / 2, (g.orifice_diameter + g.orifice_gap) / 2
    nu = d.fluid.plastic_viscosity / d.fluid.density
    errs = []
    for n in (8, 16, 32):
        r = run_annulus(ri, ro, nu, mean_velocity=1.0, cells=n, case_dir=root / f"annulus{n}")
        e = r.pressure_gradient / annular_poiseuille_gradient(1.0, ri, ro, nu) - 1
        errs.append(abs(e))
        print(
            f"  {n:3d} cells: f*Re {friction_factor_reynolds(r, ri, ro, nu):.3f}, "
            f"gradient error {100 * e:+.3f} %"
        )
    orders = [math.log(errs[k] / errs[k + 1]) / math.log(2) for k in range(2)]
    check("Poiseuille within 1 % at 16 cells", errs[1] < 0.01, f"{100 * errs[1]:.3f} %")
    check(
        "Poiseuille observed order ~2",
        all(1.7 < p < 2.3 for p in orders),
        ", ".join(f"{p:.2f}" for p in orders),
    )

    print("compression, 2.5 m/s, default mesh:")
    t = time.perf_counter()
    c = one_case(d, 2.5, "compression", "cfd", case_dir=root / "compression")
    t_c = time.perf_counter() - t
    k_c = c.loss_coefficients["losses.orifice_compression"]
    print(
        f"  {c.cells} cells, {t_c:.1f} s wall ({t_c / t_hb:.3g} x handbook), residuals "
        + ", ".join(f"{k} {v:.1e}" for k, v in c.residuals.items())
    )
    print(
        f"  averaging window iterations {c.averaging_window}, inlet pressure std "
        f"{c.pressure_drop_std / 1e3:.2f} kPa of dP {c.pressure_drop / 1e6:.4f} MPa"
    )
    print(
        f"  sum k_o,c {rel(k_c, PAPER['orifice_compression'])}; handbook {hb_c.paths['orifice'].total:.3f}"
    )
    k_static = float(
        orifice_loss_coefficient_eq37(
            c.pressure_drop + c.outlet_mixed_pressure,
            valve_coefficients(d)["C1"],
            c.orifice_flow,
            g.orifice_diameter,
            g.orifice_gap,
            d.fluid.density,
        )
    )
    print(f"  with the outlet's static pressure as P_2 (no mixing-out): sum k_o,c {k_static:.3f}")
    x_line, p_line = c.axial_pressure
    for gap in (5e-3, 20e-3):
        p1 = float(np.interp(-gap, x_line, p_line))
        p2 = float(np.interp(g.valve_length + gap, x_line, p_line))
        k_line = float(
            orifice_loss_coefficient_eq37(
                p1 - p2,
                valve_coefficients(d)["C1"],
                c.orifice_flow,
                g.orifice_diameter,
                g.orifice_gap,
                d.fluid.density,
            )
        )
        print(
            f"  with P_1, P_2 read on the orifice's mid-radius line {gap * 1e3:.0f} mm before and "
            f"after the valve (in the jet): sum k_o,c {k_line:.3f}"
        )
    print(f"  converged {c.converged}")
    turb = one_case(
        d, 2.5, "compression", "cfd", case_dir=root / "turbulent-gap", laminar_gaps=False
    )
    print(
        "  with k-epsilon in the gap too (no laminar zone): sum k_o,c "
        f"{turb.loss_coefficients['losses.orifice_compression']:.3f}, converged {turb.converged}"
    )
    hb_terms = hb_c.paths["orifice"].terms
    print("  loss terms [-]      CFD   handbook   (paper: total only)")
    for name, value in c.terms.items():
        print(f"    {name:12s} {value:8.3f} {hb_terms[name]:8.3f}")
    print(
        f"    {'total':12s} {sum(c.terms.values()):8.3f} {hb_c.paths['orifice'].total:8.3f}"
        f"   {PAPER['orifice_compression']:.3f}"
    )
    check(
        "CFD terms add up to the Eq 37 total",
        abs(sum(c.terms.values()) - k_c) < 1e-9 * k_c,
        f"{sum(c.terms.values()):.6f} vs {k_c:.6f}",
    )
    check(
        "CFD expansion vs momentum balance (handbook) within 3 %",
        abs(c.terms["expansion"] / hb_terms["expansion"] - 1) < 0.03,
        f"{c.terms['expansion']:.3f} vs {hb_terms['expansion']:.3f}",
    )
    check(
        "CFD developing vs Shah K(x+) within 20 %",
        abs(c.terms["developing"] / hb_terms["developing"] - 1) < 0.2,
        f"{c.terms['developing']:.3f} vs {hb_terms['developing']:.3f}",
    )
    for name, le in (
        ("99 % velocity", c.entry_length),
        ("pressure gradient 1 %", c.entry_length_pressure),
    ):
        if le is None:
            print(f"  entry length ({name}): not reached within the valve")
        else:
            print(
                f"  entry length ({name}) [mm] {rel(le * 1e3, PAPER['entry_length [mm]'])}; "
                f"Eq 7 {mrshock.entry_length(d, 2.5) * 1e3:.1f} mm"
            )
    check(
        "entry length from the pressure gradient (Fig. 5a reading) within 10 % of 85 mm",
        c.entry_length_pressure is not None
        and abs(c.entry_length_pressure * 1e3 / PAPER["entry_length [mm]"] - 1) < 0.10,
        f"{(c.entry_length_pressure or float('nan')) * 1e3:.1f} mm",
    )
    check("one compression case under 3 minutes", t_c < 180, f"{t_c:.1f} s")
    check(
        "flow conserved through the orifice",
        abs(c.orifice_flow / c.flow_rate - 1) < 0.005,
        f"{c.orifice_flow * 1e3:.4f} vs {c.flow_rate * 1e3:.4f} L/s",
    )

    print("rebound, 1.33 m/s, default mesh:")
    t = time.perf_counter()
    r = one_case(d, 1.33, "rebound", "cfd", case_dir=root / "rebound")
    t_r = time.perf_counter() - t
    print(
        f"  {r.cells} cells, {t_r:.1f} s, residuals "
        + ", ".join(f"{k} {v:.1e}" for k, v in r.residuals.items())
    )
    print(f"  Q_o [L/s] {rel(r.orifice_flow * 1e3, PAPER['Q_o [L/s]'])}")
    print(f"  Q_b [L/s] {rel(r.bypass_flow * 1e3, PAPER['Q_b [L/s]'])}")
    for key in ("orifice_rebound", "bypass_rebound"):
        print(f"  sum k {key} {rel(r.loss_coefficients['losses.' + key], PAPER[key])}")
    print(
        f"  bypass sum k with the exact Poiseuille-Couette major loss instead of Eq 22: "
        f"{r.bypass_loss_exact_couette:.3f}; converged {r.converged}"
    )
    print(
        f"  dP {r.pressure_drop / 1e6:.4f} MPa; core model Eq 24 with the paper's k: "
        f"Q_o {abs(float(mrshock.flow_split(d, -1.33)[0])) * 1e3:.3f} L/s"
    )
    check(
        "flow conserved in rebound",
        abs((r.orifice_flow + r.bypass_flow) / r.flow_rate - 1) < 0.005,
        f"{(r.orifice_flow + r.bypass_flow) * 1e3:.4f} vs {r.flow_rate * 1e3:.4f} L/s",
    )

    print(
        "recoil valve drawn ([cfd] recoil_valve_lift; ring land 1.5 mm, 2 mm thick; the paper "
        "gives no dimensions), rebound 1.33 m/s, default mesh:"
    )
    lifts, splits = (1.0e-3, 1.1e-3, 1.25e-3), []
    k_plain_b = r.loss_coefficients["losses.bypass_rebound"]
    for lift in lifts:
        t = time.perf_counter()
        rv = one_case(
            d,
            1.33,
            "rebound",
            "cfd",
            case_dir=root / f"recoil{lift * 1e6:.0f}",
            recoil_valve_lift=lift,
        )
        splits.append(rv.orifice_flow)
        ks_rv = rv.loss_coefficients
        hb_added = sum(recoil_valve_terms(d, rv.bypass_flow, lift, 0.0015).values())
        hb_bypass = handbook_path(d, "bypass", rv.bypass_flow).total + hb_added
        print(
            f"  lift {lift * 1e3:.2f} mm: Q_o {rel(rv.orifice_flow * 1e3, PAPER['Q_o [L/s]'])}, "
            f"Q_b {rel(rv.bypass_flow * 1e3, PAPER['Q_b [L/s]'])}"
        )
        print(
            f"    sum k orifice {rel(ks_rv['losses.orifice_rebound'], PAPER['orifice_rebound'])}"
            f"; bypass {rel(ks_rv['losses.bypass_rebound'], PAPER['bypass_rebound'])}; "
            f"handbook bypass with the valve {hb_bypass:.3f}"
        )
        print(
            f"    dP {rv.pressure_drop / 1e6:.4f} MPa (inlet pressure std "
            f"{100 * rv.pressure_drop_std / rv.pressure_drop:.2f} %), converged {rv.converged}, "
            f"window {rv.averaging_window}, {time.perf_counter() - t:.1f} s"
        )
        added = ks_rv["losses.bypass_rebound"] - k_plain_b
        check(
            f"recoil valve {lift * 1e3:.2f} mm: added bypass sum k vs handbook within 25 %",
            abs(added / hb_added - 1) < 0.25,
            f"{added:.3f} vs {hb_added:.3f}",
        )
    # the lift at which the orifice carries the paper's 1.886 L/s (linear between the runs)
    target = PAPER["Q_o [L/s]"] * 1e-3
    for (a, qa), (b, qb) in itertools.pairwise(zip(lifts, splits, strict=True)):
        if (qa - target) * (qb - target) <= 0:
            lift_paper = a + (target - qa) * (b - a) / (qb - qa)
            print(f"  the paper's split needs a lift of about {lift_paper * 1e3:.2f} mm")
    seated = one_case(
        d,
        2.5,
        "compression",
        "cfd",
        case_dir=root / "compression-seated",
        recoil_valve_lift=lifts[0],
    )
    k_seated = seated.loss_coefficients["losses.orifice_compression"]
    print(
        f"  compression 2.5 m/s with the ring seated on the upstream face: sum k_o,c "
        f"{rel(k_seated, PAPER['orifice_compression'])} (without the ring {k_c:.3f})"
    )

    print("mesh convergence of sum k_o,c (compression, 2.5 m/s), refinement ratio 1.5:")
    ks, times = [], []
    for n in (12, 18, 27):
        t = time.perf_counter()
        m = one_case(d, 2.5, "compression", "cfd", case_dir=root / f"mesh{n}", cells_across_gap=n)
        times.append(time.perf_counter() - t)
        ks.append(m.loss_coefficients["losses.orifice_compression"])
        le = "-" if m.entry_length is None else f"{m.entry_length * 1e3:.1f}"
        lp = "-" if m.entry_length_pressure is None else f"{m.entry_length_pressure * 1e3:.1f}"
        print(
            f"  {n:3d} cells across: {m.cells} cells, sum k {ks[-1]:.4f} ("
            + ", ".join(f"{key} {v:.3f}" for key, v in m.terms.items())
            + f"), entry length {le} / {lp} mm (velocity / pressure), "
            f"{times[-1]:.1f} s ({times[-1] / times[0]:.2f} x coarse)"
        )
    d1, d2 = ks[1] - ks[0], ks[2] - ks[1]
    monotone = d1 * d2 > 0 and abs(d2) < abs(d1)
    order = math.log(abs(d1 / d2)) / math.log(1.5) if monotone else float("nan")
    richardson = ks[2] + d2 / (1.5**order - 1) if monotone else float("nan")
    check("monotone convergence of sum k", monotone, f"differences {d1:+.4f}, {d2:+.4f}")
    if monotone:
        print(
            f"  default mesh (15 cells) sum k {k_c:.4f}: {100 * (k_c / richardson - 1):+.2f} % "
            "from the Richardson limit"
        )
        check(
            "observed order > 0.5",
            order > 0.5,
            f"p = {order:.2f}, Richardson limit "
            f"{richardson:.4f}, GCI fine {100 * 1.25 * abs(d2 / ks[2]) / (1.5**order - 1):.2f} %",
        )
    print("FAILED: " + ", ".join(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
