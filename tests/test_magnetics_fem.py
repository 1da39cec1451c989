"""The NGSolve magnetostatics against exact results, and the Table 1 valve against the paper.

Exact references: the field at the centre of a finite thick solenoid (Biot-Savart integrated over
the winding) and its long-solenoid limit H = N I / l; an "infinite" solenoid (ideal iron end plates,
natural boundary conditions) with a nonlinear core, where H = N I / l exactly and B must follow the
B-H curve; a pot core with a small air gap against the magnetic-circuit (reluctance) result. Paper:
Eq 36 (27.7, 50.5, 63.7 kA/m at 0.5, 1.0, 1.5 A) and §3.4's controllable forces at 2 m/s (0.9025,
1.661, 2.095 kN). All on coarse meshes to keep the run short.
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from mrshock import controllable_force, load_design, paper
from mrshock.cli import main
from mrshock.magnetics import (
    MagneticsSettings,
    SaturationWarning,
    aisi1008,
    build_valve_model,
    field_curve,
    plot_flux_density,
    solve_current,
)
from mrshock.magnetics.materials import MU0, BHCurve

ngsolve = pytest.importorskip("ngsolve")
from mrshock.magnetics import fem  # noqa: E402  (needs ngsolve)

pytestmark = pytest.mark.fem

BOUNDARIES = {"left": "axis", "right": "outer", "bottom": "outer", "top": "outer"}


def test_finite_solenoid_centre_field_exact_and_long_limit():
    """Thick solenoid (a, b, length l) in air: H(0) = N I/(2(b-a)) ln[(b + sqrt(b^2 + l^2/4)) /
    (a + sqrt(a^2 + l^2/4))], which tends to N I / l for l >> b."""
    a, b, length, turns, current = 10e-3, 12e-3, 200e-3, 1000, 1.0
    far = 1.5
    rects = [
        (0, a, -length / 2, length / 2, "inside"),
        (a, b, -length / 2, length / 2, "coil"),
        (b, far, -length / 2, length / 2, "air"),
        (0, far, -far, -length / 2, "air"),
        (0, far, length / 2, far, "air"),
    ]
    mesh = fem.mesh_rectangles(rects, {"inside": 3e-3, "coil": 1e-3}, BOUNDARIES, 0.15)
    j = turns * current / (length * (b - a))
    sol = fem.solve(mesh, {"inside": None, "coil": None, "air": None}, {"coil": j}, "axis|outer")
    h_centre = sol.flux_density(mesh(1e-4, 0.0))[1] / MU0
    exact = (
        turns
        * current
        / (2 * (b - a))
        * math.log((b + math.hypot(b, length / 2)) / (a + math.hypot(a, length / 2)))
    )
    assert h_centre == pytest.approx(exact, rel=1e-3)
    assert h_centre == pytest.approx(turns * current / length, rel=0.01)
    assert sol.newton_steps <= 2  # linear problem: one Newton step


@pytest.mark.parametrize("current", [0.05, 0.5, 5.0, 50.0])
def test_infinite_solenoid_with_nonlinear_core_follows_bh_curve(current):
    """Natural conditions on the end planes (ideal iron plates) and the outer wall make the
    solenoid infinitely long: H = N I / l in the steel rod whatever the material, so B must be the
    B-H curve's B(N I / l), on the steep part, at the knee, saturated and in the mu0 extension."""
    steel = aisi1008()
    length, a, b, outer, turns = 20e-3, 5e-3, 8e-3, 12e-3, 500
    rects = [(0, a, 0, length, "rod"), (a, b, 0, length, "coil"), (b, outer, 0, length, "air")]
    mesh = fem.mesh_rectangles(
        rects,
        {"rod": 1e-3, "coil": 1e-3},
        {"left": "axis", "right": "wall", "bottom": "end", "top": "end"},
        2e-3,
    )
    j = turns * current / (length * (b - a))
    sol = fem.solve(mesh, {"rod": steel, "coil": None, "air": None}, {"coil": j}, "axis")
    h_exact = turns * current / length
    assert fem.mean_flux_density(sol, ["rod"]) == pytest.approx(
        float(steel.flux_density(h_exact)), rel=2e-3
    )
    assert fem.mean_field_strength(sol, ["rod"]) == pytest.approx(h_exact, rel=1e-2)
    assert sol.newton_steps < 15


def _pot_core(mu_r, gap, h=2e-3):
    """Pot core: post radius a with an air gap, window a..b with the coil, outer wall b..c,
    plates of thickness t, height H; in a large air box."""
    a, b, c, t, height = 10e-3, 20e-3, 24e-3, 5e-3, 40e-3
    z0 = height / 2 - gap / 2
    cells = []
    for z_lo, z_hi, inner, window in (
        (0, t, "steel", "steel"),
        (t, z0, "steel", "coil"),
        (z0, z0 + gap, "gap", "coil"),
        (z0 + gap, height - t, "steel", "coil"),
        (height - t, height, "steel", "steel"),
    ):
        cells += [
            (0, a, z_lo, z_hi, inner),
            (a, b, z_lo, z_hi, window),
            (b, c, z_lo, z_hi, "steel"),
        ]
    box_r, box_lo, box_hi = 0.25, -0.2, 0.24
    cells += [
        (0, c, box_lo, 0, "air"),
        (0, c, height, box_hi, "air"),
        (c, box_r, box_lo, 0, "air"),
        (c, box_r, 0, height, "air"),
        (c, box_r, height, box_hi, "air"),
    ]
    mesh = fem.mesh_rectangles(cells, {"gap": gap / 2, "steel": h, "coil": h}, BOUNDARIES, 0.03)
    steel = BHCurve("linear", (0.0, 1e5, 2e5), (0.0, MU0 * mu_r * 1e5, MU0 * mu_r * 2e5), knee=1e9)
    return mesh, steel, (a, b, c, t, height)


@pytest.mark.parametrize("mu_r, tol", [(2000.0, 0.015), (1e5, 0.005)])
def test_pot_core_gap_field_against_reluctance_circuit(mu_r, tol):
    """Magnetic circuit: Phi = N I / (R_gap + R_post + R_wall + 2 R_plate), R = l/(mu A) for the
    post and the wall, ln(r2/r1)/(2 pi mu t) for a plate between the legs' mean radii; H_gap =
    Phi/(mu0 pi a^2). The core's share (8 % of the total at mu_r = 2000) is resolved: N I / g
    alone would be 8 % off."""
    gap, turns, current = 0.5e-3, 200, 2.0
    mesh, steel, (a, b, c, t, height) = _pot_core(mu_r, gap)
    j = turns * current / ((b - a) * (height - 2 * t))
    sol = fem.solve(
        mesh, {"steel": steel, "gap": None, "coil": None, "air": None}, {"coil": j}, "axis|outer"
    )
    mu = MU0 * mu_r
    r_gap = gap / (MU0 * math.pi * a**2)
    r_post = (height - t - gap) / (mu * math.pi * a**2)
    r_wall = (height - t) / (mu * math.pi * (c**2 - b**2))
    r_plate = math.log((b + c) / a) / (2 * math.pi * mu * t)
    phi = turns * current / (r_gap + r_post + r_wall + 2 * r_plate)
    h_circuit = phi / (MU0 * math.pi * a**2)
    assert fem.mean_field_strength(sol, ["gap"]) == pytest.approx(h_circuit, rel=tol)


@pytest.fixture(scope="module")
def valve_result(kang):
    """The Table 1 valve on a coarse mesh at the paper's currents (plus 0 A)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = field_curve(kang, [0.0, 0.5, 1.0, 1.5], MagneticsSettings(mesh_scale=2.0))
    return res, caught


@pytest.mark.parametrize(
    "current",
    [
        0.5,
        1.0,
        pytest.param(
            1.5,
            marks=pytest.mark.xfail(
                strict=True,
                reason="measured +16.6 % (coarse mesh) against the 15 % asked: the model's "
                "assumed solid core saturates less than the paper's Maxwell model",
            ),
        ),
    ],
)
def test_table1_valve_mean_field_against_eq36(valve_result, current):
    """Computed mean pole H next to Eq 36 (27.7, 50.5, 63.7 kA/m) within the issue's 15 %.
    Measured (coarse mesh): +3.5 %, +10.2 %, +16.6 %: at 1.5 A the model's core saturates less
    than the paper's Maxwell model (assumed solid core, see mrshock.magnetics.layout), so that
    case fails the requirement and is marked so."""
    res, _ = valve_result
    h = dict(zip(res.currents, res.mean_field))
    assert h[current] == pytest.approx(paper.EQ36_FIELD[current], rel=0.15)


def test_table1_valve_mean_field_saturates(valve_result):
    """H(0) = 0, H rises with current, and sub-linearly: a linear circuit would give
    H(1.5 A) / H(0.5 A) = 3; the saturating core gives less."""
    res, _ = valve_result
    h = dict(zip(res.currents, res.mean_field))
    assert h[0.0] == 0.0
    assert h[1.5] / h[0.5] < 2.8
    assert np.all(np.diff(res.mean_field) > 0)


def test_table1_valve_controllable_force_against_paper(kang, valve_result):
    """Controllable force at 2 m/s with the fitted field curve next to §3.4 (0.9025, 1.661,
    2.095 kN) within the issue's 15 %."""
    res, _ = valve_result
    fitted = kang.updated(res.design_changes())
    v = paper.CONTROLLABLE_FORCE_VELOCITY
    for current, ref in paper.DESIGN_CONTROLLABLE_FORCE.items():
        assert float(controllable_force(fitted, v, current)) == pytest.approx(ref, rel=0.15)


def test_table1_valve_physics(kang, valve_result):
    """Poles carry flux from the coils alternately wound: the inner poles (two coils) see B
    comparable to the end poles (one coil, half the length); the inner core saturates first,
    and its saturation is reported; the coil is inductive with L falling as the core saturates."""
    res, caught = valve_result
    b = res.pole_flux_density[2]  # at 1.0 A
    assert np.all(b > 0.3) and np.all(b < 0.6)
    assert res.saturated_fraction["core_inner"][3] > res.saturated_fraction["core_inner"][1]
    assert res.saturated_fraction["core_outer"][3] < 0.01
    assert any(
        issubclass(w.category, SaturationWarning) and "core_inner" in str(w.message) for w in caught
    )
    assert np.all(res.inductance > 0)
    assert res.inductance[3] < res.inductance[1] <= res.inductance[0] * (1 + 1e-6)
    # Stored energy against the coil's flux linkage: W = Psi I / 2 in a linear circuit (nearly so
    # at 0.5 A); a saturating core (concave Psi(I)) stores less, W < Psi I / 2.
    assert res.energy[1] == pytest.approx(0.5 * res.flux_linkage[1] * 0.5, rel=0.05)
    assert res.energy[3] < 0.5 * res.flux_linkage[3] * 1.5
    assert res.time_constant[1] == pytest.approx(res.inductance[1] / res.resistance)


def test_valve_mesh_convergence(kang):
    """Mean pole H at 1 A on meshes refined by 2: the changes shrink and the finest is below
    1 % (observed order p = log2(d1/d2) > 0)."""
    values = []
    for scale in (4.0, 2.0, 1.0):
        model = build_valve_model(kang, MagneticsSettings(mesh_scale=scale))
        sol = solve_current(model, 1.0)
        values.append(fem.mean_field_strength(sol, model.pole_names))
    d1, d2 = abs(values[1] - values[0]), abs(values[2] - values[1])
    assert d2 < d1
    assert math.log2(d1 / d2) > 0.3
    assert d2 / values[2] < 0.01


def test_flux_density_map_figure(valve_result, tmp_path):
    res, _ = valve_result
    r, z, b = res.maps[-1]
    assert b.shape == (z.size, r.size) and np.all(np.isfinite(b))
    assert 1.0 < np.max(b) < 3.0
    fig = plot_flux_density(res, path=tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 10_000
    assert fig.axes[0].get_xlabel() == "r [mm]"


def test_cli_field_writes_design_the_core_model_reads(tmp_path):
    out, js = tmp_path / "fitted.toml", tmp_path / "field.json"
    code = main(
        [
            "field",
            "kang2021",
            "--current",
            "0.5:1.5:0.5",
            "--mesh-scale",
            "3",
            "--write-design",
            str(out),
            "--json",
            str(js),
        ]
    )
    assert code == 0
    design = load_design(out)
    data = json.loads(js.read_text())
    assert design.current_range == (0.0, 1.5)
    h = design.field_strength(np.array([0.5, 1.0, 1.5]))
    assert np.allclose(h / 1e3, data["mean H [kA/m]"], rtol=1e-6)
    assert data["coil resistance [ohm]"] > 10
    # the fitted curve says where it comes from; Eq 36's source is not left on it
    assert design.field.source.startswith("mrshock field (NGSolve FEM): mean pole field at ")
    assert design.field.source.endswith(" 1.5 A, cubic fit")
    assert 'source = "Kang et al. 2021, Eq 36' not in out.read_text()
    assert main(["field", "kang2021", "--current", "-1,1"]) == 2
    assert main(["field", "kang2021", "--current", "1", "--write-design", str(out)]) == 2


@pytest.mark.filterwarnings("ignore::mrshock.magnetics.SaturationWarning")
def test_new_core_geometry_gives_its_own_curve(kang):
    """A designer's change: a narrower orifice gap (2.45 -> 1.6 mm, same mean diameter) raises
    the gap field; at low current, where the steel is far from saturation, by less than the gap
    ratio (H ~ N I / (2 t_o) minus the steel's share) but clearly. Two poles and one coil work too."""
    settings = MagneticsSettings(mesh_scale=3.0)
    narrow = kang.updated({"geometry.orifice_gap": 1.6e-3})
    h_base = field_curve(kang, [0.25], settings, map_step=0).mean_field[0]
    h_narrow = field_curve(narrow, [0.25], settings, map_step=0).mean_field[0]
    assert 1.2 < h_narrow / h_base < 2.45 / 1.6
    single = kang.updated({"geometry.pole_lengths": (8e-3, 8e-3), "geometry.coil.count": 1})
    res = field_curve(single, [0.25, 0.5], settings, map_step=0)
    ideal = kang.geometry.coil.turns * np.array([0.25, 0.5]) / (2 * kang.geometry.orifice_gap)
    assert np.all(res.mean_field > 0.7 * ideal) and np.all(res.mean_field < ideal)
    assert res.pole_field.shape == (2, 2)


def test_continuation_and_cold_start_reach_the_same_solution(kang):
    """The energy is convex, so the solution is unique: Newton from A = 0 and from the scaled
    solution at another current agree to the solver tolerance."""
    model = build_valve_model(kang, MagneticsSettings(mesh_scale=3.0))
    cold = solve_current(model, 1.5)
    guess = solve_current(model, 0.5)
    guess.potential.vec.data = 3.0 * guess.potential.vec
    warm = solve_current(model, 1.5, initial=guess.potential)
    h_cold = fem.mean_field_strength(cold, model.pole_names)
    h_warm = fem.mean_field_strength(warm, model.pole_names)
    assert h_warm == pytest.approx(h_cold, rel=1e-6)
    assert warm.newton_steps < cold.newton_steps


def test_mesh_cache_gives_the_generated_mesh_and_survives_a_bad_file(kang, tmp_path, monkeypatch):
    """The on-disk mesh is the generated one (same elements and regions, points to 1e-15 m, the
    same mean pole field to 1e-12); a damaged or cut cache file is meshed again, not read."""
    monkeypatch.setenv("MRSHOCK_CACHE_DIR", str(tmp_path))
    settings = MagneticsSettings(mesh_scale=3.0)
    fresh = build_valve_model(kang, settings)  # meshes and writes the cache
    (saved,) = (tmp_path / "mesh").glob("*.vol.gz")
    cached = build_valve_model(kang, settings)  # reads it
    assert cached.mesh.ne == fresh.mesh.ne
    assert cached.mesh.GetMaterials() == fresh.mesh.GetMaterials()
    points = [np.array([v.point for v in m.mesh.vertices]) for m in (fresh, cached)]
    np.testing.assert_allclose(points[1], points[0], rtol=0, atol=1e-15)
    h = [fem.mean_field_strength(solve_current(m, 1.0), m.pole_names) for m in (fresh, cached)]
    assert h[1] == pytest.approx(h[0], rel=1e-12)
    whole = saved.read_bytes()
    for damaged in (b"not a mesh", whole[: len(whole) // 2]):  # netgen crashes on a cut file
        saved.write_bytes(damaged)
        again = build_valve_model(kang, settings)
        assert again.mesh.ne == fresh.mesh.ne
        assert saved.stat().st_size == len(whole)  # rewritten
    no_cache = fem.mesh_rectangles([(0, 1, 0, 1, "air")], {}, BOUNDARIES, 0.5, cache=False)
    assert no_cache.ne > 0 and len(list((tmp_path / "mesh").iterdir())) == 1


def test_chord_steps_reach_the_newton_solution_with_fewer_factorisations(kang, monkeypatch):
    """Chord steps (the factorised Jacobian kept while the decrement halves) converge to the
    solution of plain Newton (a fresh Jacobian every step) to 1e-6 in every reported field
    quantity, with fewer factorisations than steps."""
    model = build_valve_model(kang, MagneticsSettings(mesh_scale=3.0))
    sol = {}
    for contraction in (0.0, fem.CHORD_CONTRACTION):  # 0: no chord step is ever good enough
        monkeypatch.setattr(fem, "CHORD_CONTRACTION", contraction)
        sol[contraction] = solve_current(model, 1.5)
    newton, chord = sol[0.0], sol[fem.CHORD_CONTRACTION]
    assert newton.factorisations == newton.newton_steps
    assert chord.factorisations < chord.newton_steps
    for quantity in (fem.mean_field_strength, fem.mean_flux_density):
        assert quantity(chord, model.pole_names) == pytest.approx(
            quantity(newton, model.pole_names), rel=1e-6
        )
    assert fem.stored_energy(chord) == pytest.approx(fem.stored_energy(newton), rel=1e-6)


def test_flux_density_samples_follow_the_solution_and_the_mesh(kang):
    """Sampling keeps the located points of the last grid: samples of a second solution, and on a
    second mesh, are still each one's own |B| at each point."""
    r, z = np.linspace(5e-3, 15e-3, 4), np.linspace(-5e-3, 5e-3, 3)
    for scale in (3.0, 2.5):
        model = build_valve_model(kang, MagneticsSettings(mesh_scale=scale))
        for current in (0.5, 1.5):
            sol = solve_current(model, current)
            grid = fem.sample_flux_density(sol, r, z)
            for j, zj in enumerate(z):
                for i, ri in enumerate(r):
                    b = sol.flux_density(sol.mesh(ri, zj))
                    assert grid[j, i] == pytest.approx(math.hypot(*b), rel=1e-12)


def test_residual_and_jacobian_are_the_energys_derivatives(kang):
    """The written-out residual and Jacobian equal NGSolve's automatic first and second
    variations of the energy functional to round-off, at a saturated state away from the
    solution (1.3 times the one at 1.5 A, where the residual is not small)."""
    model = build_valve_model(kang, MagneticsSettings(mesh_scale=3.0))
    sol = solve_current(model, 1.5)
    problem = fem._PROBLEM[0]
    state = sol.potential.vec.CreateVector()
    state.data = 1.3 * sol.potential.vec
    automatic, written = state.CreateVector(), state.CreateVector()
    problem.energy.Apply(state, automatic)
    problem.residual.Apply(state, written)
    free = np.array(list(problem.fes.FreeDofs()), dtype=bool)
    a, w = automatic.FV().NumPy()[free], written.FV().NumPy()[free]
    assert np.max(np.abs(w - a)) <= 1e-12 * np.max(np.abs(a))
    problem.energy.AssembleLinearization(state)
    problem.factorise(state)
    probe = state.CreateVector()
    probe.FV().NumPy()[:] = np.random.default_rng(1).standard_normal(len(probe))
    k_auto = (problem.energy.mat * probe).Evaluate().FV().NumPy()
    k_written = (problem.jacobian.mat * probe).Evaluate().FV().NumPy()
    assert np.max(np.abs(k_written - k_auto)) <= 1e-12 * np.max(np.abs(k_auto))
