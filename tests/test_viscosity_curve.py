"""The field-dependent plastic viscosity of the design's [fluid.plastic_viscosity_curve]: read and
validated like the yield-stress table, used by the paper's valve and the symmetric valve per
current, and written by `fit` of damper tests grouped by current."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mrshock
from mrshock.analysis.damper import symmetric_pressure_drop
from mrshock.design import design_from_dict, design_to_dict, load_design, save_design
from mrshock.errors import DesignError

CURVE = {
    "kind": "table",
    "field_unit": "kA/m",
    "viscosity_unit": "Pa*s",
    "field": [0.0, 20.0, 40.0, 70.0],
    "viscosity": [0.29, 0.8, 1.4, 2.0],
    "source": "a damper fit per current",
}


def _with_curve(design, curve=CURVE):
    data = design_to_dict(design)
    data["fluid"]["plastic_viscosity_curve"] = dict(curve)
    return design_from_dict(data)


def test_the_valves_use_mu_of_the_field_per_current(kang):
    """With the curve, the paper's valve and the symmetric valve at current I are the curve-less
    design with mu set to mu(H(I)) (Eq 10's C1 and Eq 14's c through mu), for scalar currents
    and for arrays mixing currents; at 0 A nothing changes (the curve starts at the fluid's mu)."""
    d = _with_curve(kang)
    v = np.array([-1.2, -0.3, 0.05, 0.4, 2.0])
    for i in (0.0, 0.4, 1.0, 1.5):
        h = float(kang.field_strength(i)) / 1e3
        mu = float(np.interp(h, CURVE["field"], CURVE["viscosity"]))
        ref = kang.updated({"fluid.plastic_viscosity": mu})
        got = np.asarray(mrshock.pressure_drop(d, v, i))
        np.testing.assert_allclose(got, mrshock.pressure_drop(ref, v, i), rtol=1e-12)
        np.testing.assert_allclose(
            symmetric_pressure_drop(d, v, i), symmetric_pressure_drop(ref, v, i), rtol=1e-12
        )
        assert mrshock.pressure_drop(d, 0.7, i) == pytest.approx(
            mrshock.pressure_drop(ref, 0.7, i), rel=1e-12
        )
        vc = np.abs(v)  # Eq 16-18 split, compression only
        got, want = mrshock.compression_forces(d, vc, i), mrshock.compression_forces(ref, vc, i)
        for part in ("hydraulic", "mr", "total"):
            np.testing.assert_allclose(got[part], want[part], rtol=1e-12)
    currents = np.array([0.0, 1.0, 0.4, 1.0, 0.0])
    mixed = np.asarray(mrshock.pressure_drop(d, v, currents))
    one_by_one = [mrshock.pressure_drop(d, float(s), float(c)) for s, c in zip(v, currents)]
    np.testing.assert_allclose(mixed, one_by_one, rtol=1e-12)
    assert mrshock.pressure_drop(d, 0.7, 0.0) == pytest.approx(mrshock.pressure_drop(kang, 0.7))
    assert mrshock.pressure_drop(d, 0.7, 1.0) > mrshock.pressure_drop(kang, 0.7, 1.0)


def test_the_curve_scales_with_the_fluids_mu(kang):
    """mu(H) = mu curve(H) / curve(0): identification or temperature changing mu scale the curve."""
    d = _with_curve(kang)
    h = float(kang.field_strength(1.0))
    twice = d.updated({"fluid.plastic_viscosity": 2 * d.fluid.plastic_viscosity})
    assert twice.viscosity_at_current(1.0) == pytest.approx(2 * d.viscosity_at_current(1.0))
    assert d.fluid.viscosity(h) == pytest.approx(
        0.29 * np.interp(h / 1e3, CURVE["field"], CURVE["viscosity"]) / 0.29
    )


def test_the_curve_round_trips_through_a_design_file(kang, tmp_path):
    d = _with_curve(kang)
    path = save_design(d, tmp_path / "mu_curve.toml")
    back = load_design(path)
    assert back.fluid.viscosity_curve.x == d.fluid.viscosity_curve.x
    assert back.fluid.viscosity_curve.y == d.fluid.viscosity_curve.y
    assert "[fluid.plastic_viscosity_curve]" in path.read_text()


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"viscosity": [0.29, 0.8, 0.5, 2.0]}, "fluid.plastic_viscosity_curve.viscosity[2]"),
        ({"field": [5.0, 20.0, 40.0, 70.0]}, "fluid.plastic_viscosity_curve.range"),
        ({"viscosity": [-0.29, 0.8, 1.4, 2.0]}, "fluid.plastic_viscosity_curve.viscosity"),
        ({"viscosity_unit": "Pa"}, "fluid.plastic_viscosity_curve.viscosity_unit"),
        ({"kind": "spline"}, "fluid.plastic_viscosity_curve.kind"),
        ({"colour": "red"}, "fluid.plastic_viscosity_curve.colour"),
    ],
)
def test_bad_curves_name_the_field(kang, change, field):
    with pytest.raises(DesignError, match=field.replace("[", r"\[").replace("]", r"\]")):
        _with_curve(kang, CURVE | change)


def test_a_field_outside_the_curve_is_not_extrapolated(kang):
    d = _with_curve(kang, CURVE | {"field": [0.0, 5.0, 10.0, 20.0]})
    with pytest.raises(mrshock.errors.RangeError):
        mrshock.pressure_drop(d, 0.5, 1.5)
    assert math.isfinite(mrshock.pressure_drop(d, 0.5, 0.1))


def test_the_drop_simulator_refuses_a_viscosity_curve(kang):
    """Its kernel holds one mu: a design with a curve is refused naming the table, not simulated
    with the fluid's constant mu in silence."""
    from mrshock.droptest import simulate_drop
    from mrshock.errors import InputError

    with pytest.raises(InputError, match=r"^fluid\.plastic_viscosity_curve: "):
        simulate_drop(_with_curve(kang), "kang2021", current=1.0, duration=0.05)
