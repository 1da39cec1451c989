"""Axisymmetric OpenFOAM CFD of the MR valve (off-state, Newtonian): pressure drop, flow split,
entry length and the total loss coefficients through Eq 37 and 38 (paper §3.3, Fig. 5).

Set-up, as close to the paper's Fluent one as OpenFOAM v1912 allows: steady incompressible
simpleFoam (SIMPLEC), realizable k-epsilon (C2 1.9, sigma_k 1.0, sigma_eps 1.2) in the chambers
with the orifice and bypass laminar (k, epsilon held at nu_t/nu = 1e-3 in their cells: Fluent's
laminar zones), second-order upwind momentum (linearUpwind), first-order upwind k and epsilon,
least-squares gradients, 15 cells across the gaps. U, k, epsilon are under-relaxed 0.8, 0.7 in
compression and 0.5, 0.5 in rebound (``REBOUND_RELAXATION``: with 0.8 the two annular jets
hold the run in a limit cycle). The run stops as converged when the p residual is below 1e-5
or when the monitored quantities, inlet pressure and orifice flow, each vary by less than
1e-4 relative over 200 iterations (:class:`Settling`, ``[cfd] settle_tolerance``,
``settle_window``); where it does not settle within the iteration cap, fields and inlet
pressure are averaged over the last iterations, and the window and residuals are reported.
:func:`run_valves` runs several cases (compression and rebound) at once.

Geometry and what we assumed where the paper (Fig. 2-4) is silent:
- valve frame; flow always in +x: compression upper chamber -> orifice entry -> poles -> lower
  chamber, the recoil valve closed so no bypass; rebound the reverse with the bypass open;
- chambers of diameter D_1, 30 mm upstream and 100 mm downstream of the valve (``[cfd]``);
  uniform inflow at the upstream end, fixed pressure at the downstream end;
- the orifice a straight concentric annulus of length L with sharp square edges at both ends;
  poles and entry are the same gap (off-state), so they are not separate in the mesh; no
  chamfers;
- the recoil valve left out (the bypass exit open in rebound) unless ``[cfd] recoil_valve_lift``
  draws it: a flat ring from the strut in over the valve's end face, lifted off the bypass exit
  in rebound, seated in compression (:func:`mrshock.cfd.case.valve_layout`);
- the bypass's outer wall (the strut) moves at the stroke speed with the flow (annular
  Poiseuille-Couette); the chamber walls are still;
- a slip cylinder of 0.5 mm radius instead of the axis;
- P_2 of Eq 37 is the mixed-out pressure at the outlet (:func:`mixed_out_pressure`).

In compression the total loss coefficient is split into the handbook's three terms from the
computed fields (:func:`loss_terms`), and the entry length is also read the way the paper reads
it from its Fig. 5a: where the axial pressure gradient has reached the fully developed one.
"""

from __future__ import annotations

import math
import re
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..hydraulics import (
    bypass_loss_coefficient_eq38,
    flow_rate_eq5,
    orifice_loss_coefficient_eq37,
)
from ..hydraulics import loss_coefficients as core_loss_coefficients
from ..results import Result, quantity
from . import foam
from .analytic import annular_couette_flow, annular_poiseuille_gradient
from .annulus import run_annulus
from .case import (
    LAMINAR_NUT_RATIO,
    field_files,
    laminar_zone_options,
    system_files,
    valve_geometry,
    valve_layout,
    write_case,
)
from .settings import CfdSettings, cfd_settings

#: Fraction of the fully developed centreline velocity that ends the entry length.
ENTRY_FRACTION = 0.99
#: Tolerance on the axial pressure gradient vs fully developed that ends the entry length read
#: from the axial pressure (the paper's Fig. 5a: where the pressure falls linearly).
ENTRY_GRADIENT_TOLERANCE = 0.01
C_MU = 0.09
#: Under-relaxation of U and of k, epsilon in rebound (compression: 0.8, 0.7). With 0.8, 0.7
#: the rebound case (jets from two annular exits) falls into a limit cycle: p residual about
#: 1.2e-2 and inlet pressure varying by 2.5e-3 relative however long it runs.
REBOUND_RELAXATION = (0.5, 0.5)

_ROLES = {
    "inlet": "inlet",
    "outlet": "outlet",
    "axis": "axis",
    "walls": "wall",
    "strut": "moving",
    "front": "wedge",
    "back": "wedge",
}


@dataclass(frozen=True)
class CfdResult(Result):
    """What one valve CFD run gives (SI; pressures in Pa, flows in m^3/s; units and meanings in
    the field metadata, :meth:`~mrshock.results.Result.to_record` gives the JSON record, without
    the profiles, fields and settings).

    ``pressure_drop`` is P_1 - P_2: the inlet's area-averaged pressure over the averaging window
    minus the outlet's mixed-out pressure ``outlet_mixed_pressure`` (see
    :func:`mixed_out_pressure`). ``pressure_drop_std`` is the inlet pressure's standard deviation
    over the window (unsteadiness). ``axial_pressure`` is (x [m], p [Pa]) along the orifice's
    mid-radius line from inlet to outlet,
    x = 0 at the orifice's upstream end (the paper's Fig. 5 reads z from the valve's start).
    ``entry_length`` is where the gap's centreline (peak) velocity has come, and stays, within
    1 % of its fully developed value: 99 % of fully developed. The reference is the peak of fully
    developed flow at the gap's own flow rate on the same radial cells (a cyclic annulus run),
    so that the discretisation error of the peak (about 0.5 % at 15 cells) does not move the
    1 % crossing. The last two gap widths before the exit, where the expansion is felt upstream,
    are left out. None when that is not reached within the valve.
    ``entry_length_pressure`` reads it as the paper does from its Fig. 5a: where the axial
    pressure gradient (of the area-averaged orifice pressure) has come, and stays, within 1 % of the
    fully developed gradient of the cyclic reference run; None when not reached.
    ``terms`` (compression only, else empty) splits ``loss_coefficients`` into "contraction",
    "developing" and "expansion" as the handbook does (:func:`loss_terms`); they add up to it.
    ``averaging_window`` is (first, last) iteration of the averaging, or None when the run
    settled (``converged``) before the window: the p residual below ``settings.residual``, or
    inlet pressure and orifice flow steady to ``settings.settle_tolerance`` over
    ``settings.settle_window`` iterations (:class:`Settling`). ``iterations`` is how many SIMPLE
    iterations ran.
    """

    mode: str = quantity(None, '"compression" or "rebound"')
    stroke_velocity: float = quantity("m/s", "stroke speed |s_dot|")
    flow_rate: float = quantity("m^3/s", "Q through the valve (Eq 5)")
    pressure_drop: float = quantity("Pa", "P_1 - P_2, inlet average minus outlet mixed-out")
    outlet_mixed_pressure: float = quantity("Pa", "mixed-out outlet pressure")
    pressure_drop_std: float = quantity("Pa", "std of the inlet pressure over the window")
    orifice_flow: float = quantity("m^3/s", "Q_o")
    bypass_flow: float = quantity("m^3/s", "Q_b")
    entry_length: float | None = quantity("m", "99 % velocity criterion (None: not reached)")
    entry_length_pressure: float | None = quantity("m", "pressure-gradient criterion (Fig. 5a)")
    loss_coefficients: dict = quantity("-", "design loss key -> total sum k (Eq 37, 38)")
    terms: dict = quantity("-", "compression: contraction, developing, expansion")
    axial_pressure: tuple = quantity(None, "(x [m], p [Pa]) on the mid-radius", record=False)
    centreline_velocity: tuple = quantity(
        None, "(x [m], peak u [m/s], fully developed peak [m/s]) in the gap", record=False
    )
    residuals: dict = quantity("-", "final initial residual per field")
    averaging_window: tuple | None = quantity("iteration", "(first, last) averaged")
    converged: bool = quantity(None, "settled before the averaging window")
    iterations: int = quantity(None, "SIMPLE iterations run")
    bypass_loss_exact_couette: float | None = quantity("-", "rebound: exact Couette bypass k")
    cells: int = quantity(None, "mesh cells")
    wall_time: float = quantity("s", "wall time of the run")
    case_dir: Path = quantity(None, "the OpenFOAM case folder")
    settings: CfdSettings = quantity(None, "settings of the run", record=False)
    fields: dict = quantity(None, "cell fields", record=False, default_factory=dict, repr=False)

    def design_changes(self) -> dict:
        """The design fields this run determines (for ``design.updated``): its
        ``loss_coefficients``.

        In compression also the entry length, read as the paper reads it from its Fig. 5a (the
        pressure-gradient criterion, ``entry_length_pressure``), else the velocity criterion.
        """
        out = dict(self.loss_coefficients)
        entry = self.entry_length_pressure
        if entry is None:
            entry = self.entry_length
        if self.mode == "compression" and entry is not None:
            out["geometry.entry_length"] = entry
        return out


def _row_cells(layout, i, js):
    """Cell ids of radial interval ``i`` over the axial intervals ``js``, as (ny, nx) in x order."""
    return np.hstack([_block_cells(layout, (i, j)) for j in js])


def _valve_columns(layout):
    """Axial interval indices inside the valve (where the orifice zone is)."""
    return [j for j in range(len(layout.axial)) if layout.fluid.get((1, j)) == "orifice"]


def _zone_row(layout, zone):
    """Radial interval index of a gap zone ("orifice" or "bypass")."""
    return next(i for (i, _), name in layout.fluid.items() if name == zone)


def _block_cells(layout, key):
    for i, j, offset, nx, ny in layout.block_cells():
        if (i, j) == key:
            return offset + np.arange(nx * ny).reshape(ny, nx)
    raise KeyError(key)


def _gap_flow(u, r, gap):
    """Q(x) = sum_j u_j 2 pi r_j dr over a uniformly divided gap (midpoint rule)."""
    return (u * 2 * math.pi * r).sum(axis=0) * gap / u.shape[0]


def run_valve(
    design,
    stroke_velocity: float,
    mode: str = "compression",
    case_dir: str | Path | None = None,
    progress=None,
    **overrides,
) -> CfdResult:
    """Generate, mesh, run and evaluate the valve case at a stroke speed [m/s].

    Parameters
    ----------
    design : Design
    stroke_velocity : |s_dot| [m/s]; the mode sets the direction.
    mode : "compression" (orifice only, recoil valve closed) or "rebound" (orifice and bypass,
        the strut wall moving at the stroke speed with the flow, annular Poiseuille-Couette).
    case_dir : folder for the case (created; kept); a new temporary folder when None.
    progress : optional callable(iteration, total).
    overrides : CfdSettings fields replacing the design's ``[cfd]`` values.
    """
    if mode not in ("compression", "rebound"):
        raise InputError("mode", mode, '"compression" or "rebound"')
    v = float(stroke_velocity)
    if not (math.isfinite(v) and v != 0):
        raise InputError("stroke_velocity", stroke_velocity, "a finite non-zero speed in m/s")
    v = abs(v)
    settings = cfd_settings(design).updated(overrides)
    geo = valve_geometry(design, settings)
    layout = valve_layout(geo, settings, mode)
    foam.require("blockMesh")
    foam.require("simpleFoam")
    case = (
        Path(case_dir)
        if case_dir is not None
        else Path(tempfile.mkdtemp(prefix=f"mrshock-cfd-{mode}-"))
    )
    foam.clean_case(case)

    rho, nu = design.fluid.density, design.fluid.plastic_viscosity / design.fluid.density
    q = abs(flow_rate_eq5(design.geometry.strut_inner_diameter, v))
    u_in = q / (math.pi * (geo.strut**2 - geo.axis**2))
    turbulent = settings.turbulence != "laminar"
    k_in = 1.5 * (settings.turbulence_intensity * u_in) ** 2
    eps_in = C_MU**0.75 * k_in**1.5 / (settings.mixing_length_ratio * 2 * geo.strut)
    start = settings.iterations - settings.average_iterations
    files = {"system/blockMeshDict": layout.block_mesh_dict()}
    files.update(
        system_files(
            settings.iterations,
            start,
            turbulent,
            nu,
            residual=settings.residual,
            monitor_zone="orifice",
            relaxation=REBOUND_RELAXATION if mode == "rebound" else (0.8, 0.7),
        )
    )
    files.update(
        field_files(
            {name: _ROLES[name] for name in _patch_names(layout)},
            turbulent,
            u_in,
            v,
            k_in,
            eps_in,
            k_in,
            eps_in,
        )
    )
    if turbulent and settings.laminar_gaps:
        u_gap = q / (math.pi * (geo.orifice_outer**2 - geo.orifice_inner**2))
        k_lam = 1e-6 * u_gap**2
        eps_lam = C_MU * k_lam**2 / (LAMINAR_NUT_RATIO * nu)
        zones = ["orifice", "bypass"] if mode == "rebound" else ["orifice"]
        files["constant/fvOptions"] = laminar_zone_options(zones, k_lam, eps_lam)
    write_case(case, files)

    t0 = time.perf_counter()
    foam.run(case, "blockMesh")
    settling = Settling(settings.settle_tolerance, settings.settle_window)
    log = foam.run(
        case, "simpleFoam", progress=progress, total=settings.iterations, monitor=settling
    )
    foam.run(case, "postProcess", "-funcs", "(writeCellCentres writeCellVolumes)", "-latestTime")
    wall = time.perf_counter() - t0

    final = foam.check_residuals(log, case)
    tdir = foam.last_time(case)
    n = layout.cell_count
    centres = foam.read_field(tdir / "C", n)
    averaged = (tdir / "UMean").exists()
    U = foam.read_field(tdir / ("UMean" if averaged else "U"), n)
    p = foam.read_field(tdir / ("pMean" if averaged else "p"), n) * rho
    converged = settling.settled or "SIMPLE solution converged" in log.read_text()
    volumes = foam.read_field(tdir / "V", n)
    radius = centres[:, 1]
    last_j = len(layout.axial) - 1
    gap_js = _valve_columns(layout)

    series = foam.read_series(
        case / "postProcessing" / "inletPressure" / "0" / "surfaceFieldValue.dat"
    )
    if averaged:
        window = (start, int(series[-1, 0]))
        p_in = series[series[:, 0] > start, 1] * rho
        if p_in.size == 0:
            raise foam.CfdRunError(
                "openfoam.inletPressure",
                str(case),
                "inlet pressure samples in the averaging window",
            )
    else:  # settled before the averaging window: the last state; spread of the last 100
        window = None
        p_in = series[-min(100, len(series)) :, 1] * rho
    outlet = np.concatenate(
        [_block_cells(layout, (i, last_j))[:, -1] for i in range(len(layout.radial))]
    )
    p_out = mixed_out_pressure(p[outlet], U[outlet, 0], volumes[outlet], rho)
    dP = float(p_in.mean() - p_out)

    orifice = _row_cells(layout, 1, gap_js)
    u_o, r_o = U[orifice, 0], radius[orifice]
    q_o_x = _gap_flow(u_o, r_o, geo.orifice_gap)
    # the cell-centre quadrature of Q(x) is exact only where the flow is axial: use the
    # downstream half of the gap for the path's flow rate
    q_o = float(q_o_x[q_o_x.size // 2 :].mean())
    q_b = 0.0
    if mode == "rebound":
        bypass = _row_cells(layout, _zone_row(layout, "bypass"), gap_js)
        q_b_x = _gap_flow(U[bypass, 0], radius[bypass], geo.bypass_gap)
        q_b = float(q_b_x[q_b_x.size // 2 :].mean())

    x_o = centres[orifice[0], 0]
    developed = run_annulus(
        geo.orifice_inner,
        geo.orifice_outer,
        nu,
        mean_velocity=q_o / (math.pi * (geo.orifice_outer**2 - geo.orifice_inner**2)),
        cells=settings.cells_across_gap,
        case_dir=case / "developed",
    )
    # scale by the flux integrated the same way as q_o, so that quadrature errors cancel
    q_dev = float(
        (developed.u * 2 * math.pi * developed.r).sum() * geo.orifice_gap / developed.u.size
    )
    u_fd = float(developed.u.max()) * q_o_x / q_dev  # local: the same quadrature at each x
    u_c = u_o.max(axis=0)
    # the exit's own upstream influence (about one gap width) is not part of the development
    inside = x_o <= geo.valve_length - 2 * geo.orifice_gap
    entry = _settling_point(x_o[inside], (u_c / u_fd)[inside], 1.0 - ENTRY_FRACTION)
    planes = section_planes(layout, centres, U, p, volumes, rho)
    gap_planes = planes[:, (planes[0] > 0) & (planes[0] < geo.valve_length)]
    x_p, p_gap = gap_planes[0], gap_planes[1]
    gradient_fd = rho * developed.pressure_gradient
    dpdx = -np.gradient(p_gap, x_p)
    inside_p = x_p <= geo.valve_length - 2 * geo.orifice_gap
    entry_p = _settling_point(x_p[inside_p], dpdx[inside_p] / gradient_fd, ENTRY_GRADIENT_TOLERANCE)

    line = _row_cells(layout, 1, range(last_j + 1))
    idx = line[line.shape[0] // 2]
    axial_pressure = (centres[idx, 0], p[idx])

    c = core_loss_coefficients(design)
    g = design.geometry
    coefficients = {}
    if mode == "compression":
        coefficients["losses.orifice_compression"] = float(
            orifice_loss_coefficient_eq37(dP, c["C1"], q_o, g.orifice_diameter, g.orifice_gap, rho)
        )
    else:
        coefficients["losses.orifice_rebound"] = float(
            orifice_loss_coefficient_eq37(dP, c["C1"], q_o, g.orifice_diameter, g.orifice_gap, rho)
        )
        coefficients["losses.bypass_rebound"] = float(
            bypass_loss_coefficient_eq38(
                dP, c["C4"], q_o + q_b, q_o, g.bypass_diameter, g.bypass_gap, rho
            )
        )
    terms = {}
    if mode == "compression":
        developed_from = entry_p if entry_p is not None else 0.7 * geo.valve_length
        fit = inside_p & (x_p >= developed_from) & (x_p <= geo.valve_length - 4 * geo.orifice_gap)
        if np.count_nonzero(fit) < 3:
            raise foam.CfdRunError(
                "cfd.developed_region",
                f"{np.count_nonzero(fit)} gap cell columns",
                "at least three columns of developed flow before the exit to fit the linear "
                "pressure (a longer valve or finer axial cells)",
            )
        slope, intercept = np.polyfit(x_p[fit], p_gap[fit], 1)
        terms = loss_terms(
            p_in.mean() + 0.5 * rho * u_in**2,
            float(gap_planes[2, 0]),
            float(intercept + slope * geo.valve_length),
            p_out + 0.5 * rho * u_in**2,
            c["C1"] * q_o,
            0.5 * rho * (q_o / (math.pi * g.orifice_diameter * g.orifice_gap)) ** 2,
        )
    k_b_exact = None
    if mode == "rebound":
        k_b_exact = bypass_loss_exact_couette(
            dP, q_b, geo.bypass_inner, geo.strut, v, nu, rho, g.valve_length
        )
    return CfdResult(
        bypass_loss_exact_couette=k_b_exact,
        mode=mode,
        stroke_velocity=v,
        flow_rate=q,
        pressure_drop=dP,
        outlet_mixed_pressure=p_out,
        pressure_drop_std=float(p_in.std()),
        orifice_flow=q_o,
        bypass_flow=q_b,
        entry_length=entry,
        entry_length_pressure=entry_p,
        loss_coefficients=coefficients,
        terms=terms,
        axial_pressure=axial_pressure,
        centreline_velocity=(x_o, u_c, u_fd),
        residuals=final,
        averaging_window=window,
        converged=converged,
        iterations=int(series[-1, 0]),
        cells=n,
        wall_time=wall,
        case_dir=case,
        settings=settings,
        fields={"centres": centres, "U": U, "p": p, "layout": layout},
    )


class Settling:
    """Convergence criterion on the monitored quantities of a running valve case.

    Reads the solver's output lines (``foam.run``'s ``monitor``): the inlet's area-averaged
    pressure p_1 [m^2/s^2] (the pressure drop, the outlet pressure being fixed) and the volume
    integral of U_x over the orifice zone [m^4/s] (proportional to the orifice flow Q_o, hence
    the flow split). Settled when each varies over the last ``window`` iterations by less than
    ``tolerance`` relative: (max - min) / |mean| < tolerance. Returns True (stop) from then on.
    """

    _PRESSURE = re.compile(r"areaAverage\(inlet\) of p = (\S+)")
    _FLOW = re.compile(r"volIntegrate\(\w+\) of U = \((\S+)")

    def __init__(self, tolerance: float, window: int):
        self.tolerance, self.window = tolerance, window
        self.pressure: list[float] = []
        self.flow: list[float] = []
        self.settled = False

    def __call__(self, line: str) -> bool:
        for pattern, series in ((self._PRESSURE, self.pressure), (self._FLOW, self.flow)):
            m = pattern.search(line)
            if m:
                series.append(float(m.group(1)))
        n = self.window
        if not self.settled and len(self.pressure) >= n and len(self.flow) >= n:
            self.settled = all(
                np.ptp(w) < self.tolerance * abs(w.mean())
                for w in (np.asarray(self.pressure[-n:]), np.asarray(self.flow[-n:]))
            )
        return self.settled


def run_valves(design, runs, case_dirs=None, progress=None, **overrides) -> list[CfdResult]:
    """Run several valve cases at once, one OpenFOAM process each (threads around the
    subprocesses), each in its own case folder; results in the order of ``runs``.

    Parameters
    ----------
    design : Design
    runs : sequence of (mode, stroke_velocity [m/s]), e.g. (("compression", 2.5),
        ("rebound", 1.33)).
    case_dirs : one folder per run (created; kept), or None for new temporary folders.
    progress : optional callable(index, iteration, total), ``index`` into ``runs``.
    overrides : CfdSettings fields for every run (see :func:`run_valve`).

    The first run's error (CfdRunError, ...) is raised after all runs have ended.
    """
    from concurrent.futures import ThreadPoolExecutor

    runs = list(runs)
    dirs = list(case_dirs) if case_dirs is not None else [None] * len(runs)
    if len(dirs) != len(runs):
        raise InputError("case_dirs", len(dirs), f"one folder per run ({len(runs)})")
    if len({str(Path(d).resolve()) for d in dirs if d is not None}) < sum(
        d is not None for d in dirs
    ):
        raise InputError("case_dirs", [str(d) for d in dirs], "a separate folder for each run")

    def one(i):
        report = None if progress is None else (lambda done, total: progress(i, done, total))
        mode, velocity = runs[i]
        return run_valve(design, velocity, mode, dirs[i], report, **overrides)

    with ThreadPoolExecutor(max_workers=max(1, len(runs))) as pool:
        futures = [pool.submit(one, i) for i in range(len(runs))]
        for f in futures:  # wait for all, so that no OpenFOAM process outlives the call
            f.exception()
    return [f.result() for f in futures]


def bypass_loss_exact_couette(
    pressure_drop,
    bypass_flow,
    inner_radius,
    outer_radius,
    wall_velocity,
    kinematic_viscosity,
    density,
    length,
):
    """Eq 38 with the exact annular Poiseuille-Couette major loss in place of Eq 22's C4:

    dP_major = rho L G(U_p) with U_p the mean velocity of the pressure-driven part,
    Q_b - Q_Couette (the outer wall at the stroke speed carries Q_Couette at no pressure drop);
    sum k_b = 2 (pi D_b t_b)^2 / rho (dP - dP_major) / Q_b^2.

    Reported beside the Eq 38 value because Eq 22's Couette term is much smaller than the moving
    wall's real share of the flow (NOTES item 9 keeps Eq 22 as printed).
    """
    area = math.pi * (outer_radius**2 - inner_radius**2)
    q_c = annular_couette_flow(inner_radius, outer_radius, wall_velocity)
    major = (
        density
        * length
        * annular_poiseuille_gradient(
            (abs(bypass_flow) - q_c) / area, inner_radius, outer_radius, kinematic_viscosity
        )
    )
    mean_d, gap = outer_radius + inner_radius, outer_radius - inner_radius
    return float(
        2 * (math.pi * mean_d * gap) ** 2 / density * (abs(pressure_drop) - major) / bypass_flow**2
    )


def mixed_out_pressure(p, u, weights, density):
    """Pressure the outlet flow reaches once fully mixed in the constant-area chamber without wall
    friction (momentum balance, as in Borda-Carnot): p_mix = <p> + rho (<u^2> - <u>^2), area
    averages over the outlet cells (``weights`` proportional to their axial area).

    This is the P_2 of Eq 37: the jet still crossing the outlet of a finite domain carries
    kinetic energy that the mixing would turn partly into pressure and partly into loss.
    """
    w = np.asarray(weights) / np.sum(weights)
    mean_u = float(np.sum(w * u))
    return float(np.sum(w * p) + density * (np.sum(w * u * u) - mean_u**2))


def section_planes(layout, centres, U, p, volumes, density, gap_rows=(1,)):
    """Cross-section averages on each axial column of cells, upstream chamber to downstream.

    Returns an array (3, n): x [m]; area-averaged static pressure <p> [Pa]; and the total
    pressure averaged with the mechanical-energy flux, P_t = int (p + rho |u|^2 / 2) u dA /
    int u dA [Pa] (so that P_t Q is the flux of mechanical energy, the quantity a loss
    coefficient takes away). Within a column all cells have the same axial length, so cell
    volumes weight as areas. Between the chambers only the radial
    intervals ``gap_rows`` count (1: the orifice; the bypass, in rebound, is left out).
    """
    rows = []
    valve = set(_valve_columns(layout))
    for j in range(len(layout.axial)):
        radial = gap_rows if j in valve else range(len(layout.radial))
        blocks = [_block_cells(layout, (i, j)) for i in radial if (i, j) in layout.fluid]
        for k in range(blocks[0].shape[1]):
            cells = np.concatenate([b[:, k] for b in blocks])
            w, u = volumes[cells], U[cells, 0]
            energy = np.sum(w * u * (p[cells] + 0.5 * density * np.sum(U[cells] ** 2, axis=1)))
            rows.append(
                (centres[cells[0], 0], np.sum(w * p[cells]) / np.sum(w), energy / np.sum(w * u))
            )
    return np.array(rows).T


def loss_terms(
    total_upstream,
    total_gap_inlet,
    developed_exit_pressure,
    total_downstream,
    major_loss,
    velocity_head,
):
    """Split the Eq 37 loss coefficient into the handbook's three terms (velocity heads).

    Eq 37 takes sum k = (P_1 - P_2 - C_1 Q) / (rho U^2 / 2) with U = Q / (pi D_o t_o) and C_1 of
    Eq 10 over the full length L: the chambers have equal areas and uniform flow far from the
    valve, so P_1 - P_2 is the loss of total pressure and sum k the loss beyond fully developed
    friction over L. With the handbook's definitions (Shah's K(x+): static pressure drop from a
    uniform inflow of velocity head rho U^2 / 2, beyond fully developed friction):

    - contraction = (P_t1 - P_t(0+)) / q, chamber to the first cell column in the gap, P_t the
      energy-flux averaged total pressure (:func:`section_planes`);
    - developing = (P_t(0+) - q - p_L - C_1 Q) / q: from the gap inlet's total pressure less a
      uniform velocity head down to the fully developed linear pressure extrapolated to the
      exit, p_L, plus C_1 Q (the intercept of the developed line at the inlet, taken with Eq 10's
      gradient over the full length);
    - expansion = (p_L + q - P_t2) / q: the exit's static pressure plus a uniform velocity head
      to the mixed-out downstream total pressure. The kinetic-energy excess (alpha - 1) q of the
      developed profile is already in the developing term (as in Shah's K), so it is not counted
      again: the momentum balance gives 1 - 2 beta sigma + sigma^2 here.

    They add up to (P_t1 - P_t2 - C_1 Q) / q. Pressures [Pa], ``major_loss`` C_1 Q [Pa],
    ``velocity_head`` q = rho U^2 / 2 [Pa].
    """
    q = velocity_head
    return {
        "contraction": float((total_upstream - total_gap_inlet) / q),
        "developing": float((total_gap_inlet - q - developed_exit_pressure - major_loss) / q),
        "expansion": float((developed_exit_pressure + q - total_downstream) / q),
    }


def _patch_names(layout):
    names = set()
    for i, j in layout.blocks:
        for side in ("x-", "x+", "r-", "r+"):
            nb = {"x-": (i, j - 1), "x+": (i, j + 1), "r-": (i - 1, j), "r+": (i + 1, j)}[side]
            if nb not in layout.fluid:
                names.add(layout.patch(side, i, j))
    return sorted(names | {"front", "back"})


def _settling_point(x, ratio, tolerance):
    """Smallest x from which |ratio - 1| <= tolerance holds to the end (linear interpolation at
    the last crossing), None if it does not hold at the end. From below this is where the
    centreline velocity reaches 99 % of fully developed; it also covers an overshoot behind the
    vena contracta of a sharp entry."""
    dev = np.abs(np.asarray(ratio) - 1.0)
    if dev[-1] > tolerance:
        return None
    outside = np.nonzero(dev > tolerance)[0]
    if outside.size == 0:
        return float(x[0])
    k = int(outside[-1])
    return float(x[k] + (dev[k] - tolerance) * (x[k + 1] - x[k]) / (dev[k] - dev[k + 1]))
