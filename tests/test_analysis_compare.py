"""Model vs measurement: RMS errors, energies and Eq 39 against hand-computed values; windows,
phases and the Table 2/3 layout."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from mrshock.analysis import (
    Window,
    compare,
    dissipated_energy,
    impact_energy,
    paper_table,
    phase_labels,
)
from mrshock.analysis.compare import markdown_table, window_error
from mrshock.analysis.synthetic import Noise, StrokeHistory, synthetic_trace
from mrshock.droptest import impact_energy_eq39
from mrshock.errors import InputError

AREA = math.pi / 4 * 0.057**2


def test_window_error_by_hand():
    model = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    meas = np.array([2.0, 2.0, 2.0, 5.0, 5.0])
    e = window_error(model, meas, np.array([True, True, True, True, False]))
    # differences -1, 0, 1, -1: sqrt(3/4); relative -1/2, 0, 1/2, -1/5: sqrt((.25+.25+.04)/4)
    assert e.n == 4
    assert e.rms_error == pytest.approx(math.sqrt(0.75))
    assert e.rms_relative_error == pytest.approx(math.sqrt(0.54 / 4))
    assert window_error(model, meas, np.zeros(5, bool)).rms_error is None
    with pytest.raises(InputError, match="non-zero measured"):
        window_error(model, np.zeros(5), np.ones(5, bool))


def test_dissipated_energy_by_hand():
    # F = A dP; trapezoids: (0+1)/2*0.01 + (1+3)/2*0.01 + (3+1)/2*(-0.01) MPa*m
    dp = np.array([0.0, 1e6, 3e6, 1e6])
    s = np.array([0.0, 0.01, 0.02, 0.01])
    assert dissipated_energy(0.057, dp, s) == pytest.approx(AREA * 1e6 * 0.005 * (1 + 4 - 4))
    mask = np.array([True, True, True, False])
    assert dissipated_energy(0.057, dp, s, mask) == pytest.approx(AREA * 1e6 * 0.005 * 5)


def test_impact_energy_eq39_by_hand(kang):
    """(230 + 15)(9.806 * 0.2 + 0.5 * 3^2) - 15 * 9.806 * 0.15, with the static equilibrium
    given (sidecar keys) on a trace that has not settled."""
    tr = synthetic_trace(kang, duration=0.3)
    assert impact_energy(tr)[0] is None and "not settled" in impact_energy(tr)[1]
    tr.sprung_equilibrium, tr.stroke_equilibrium = 0.2, 0.15
    value, how = impact_energy(tr, sink_speed=3.0)
    assert value == pytest.approx(245 * (1.9612 + 4.5) - 22.0635, rel=1e-12)
    assert "given static equilibrium" in how


def test_phase_labels():
    v = np.array([0, 0.05, 0.5, 1.0, 0.2, -0.05, 0.03, -0.3, -0.2, 0.2, 0.4, -0.01, 0.05])
    np.testing.assert_array_equal(phase_labels(v), [0, 1, 1, 1, 1, 0, 0, -1, -1, 2, 2, 0, 0])
    w = Window.parse("second:0.1:0.5:compression2")
    assert w.mask(v, phase_labels(v)).tolist() == [False] * 9 + [True, True, False, False]
    assert Window.parse("fast:1.5:").v_max == math.inf
    for bad in ("x:1", "x:a:b", "x:1:0", "x:0:1:bounce"):
        with pytest.raises(InputError):
            Window.parse(bad)


@pytest.fixture(scope="module")
def exact(kang):
    return synthetic_trace(kang, StrokeHistory(2.4), duration=1.0)


def test_noiseless_trace_with_true_velocity(kang, exact):
    """Measured = total model along the true velocity: zero error for Eq 31; Eq 33 lacks the
    minor loss C2 Q^2 > 0 in compression, so it dissipates less and underestimates the peak."""
    c = compare(kang, exact, velocity=exact.stroke_velocity)
    for w in ("compression", "second_compression", "rebound"):
        assert c.errors[w]["total"].rms_error == pytest.approx(0.0, abs=1e-6)
        assert c.errors[w]["total"].n > 0
        assert c.errors[w]["major"].rms_error > 1e3
    e = c.dissipated_energy
    assert e["whole_event"]["total"] == pytest.approx(e["whole_event"]["measured"], rel=1e-12)
    assert e["first_compression"]["major"] < e["first_compression"]["measured"]
    total = c.max_pressure_drop_error["total"]
    assert (total.error, total.relative) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert c.max_pressure_drop_error["major"].error < 0


def test_compare_resolves_a_design_name_and_names_bad_arguments(kang, exact):
    """A built-in name for the design (an AttributeError of the str before), a path for the
    trace or a number for a window: InputErrors naming them (AttributeErrors before)."""
    v = exact.stroke_velocity
    by_name = compare("kang2021", exact, velocity=v)
    assert by_name.errors["compression"]["total"].rms_error == pytest.approx(
        compare(kang, exact, velocity=v).errors["compression"]["total"].rms_error, abs=0.0
    )
    with pytest.raises(InputError, match=r"^trace: got 'a str', expected a Trace"):
        compare(kang, "drop.csv")
    with pytest.raises(InputError, match=r"^window: got 5, expected a Window or its text"):
        compare(kang, exact, velocity=v, windows=[5])
    assert Window.of("fast:1.5:") == Window.parse("fast:1.5:")


def test_first_compression_energy_against_quadrature(kang, exact):
    """Trapezoid in the stroke samples vs adaptive quadrature of F v dt over the analytic
    history, from touchdown to the first stroke peak."""
    hist = StrokeHistory(2.4)
    t_peak = math.pi / hist.omega
    c = compare(kang, exact, velocity=exact.stroke_velocity)

    def power(t):
        v = hist.evaluate(t)[1]
        return AREA * float(np.asarray(__import__("mrshock").pressure_drop(kang, v))) * v

    ref, _ = quad(power, 0.0, t_peak, limit=200)
    assert c.dissipated_energy["first_compression"]["measured"] == pytest.approx(ref, rel=2e-4)


def test_impact_energy_of_synthetic_trace(kang):
    """Eq 39 from the trace vs Eq 39 with the exact equilibrium displacements of the analytic
    history (means over the last 5 %): exact from a sprung displacement channel; within 1 % from
    an accelerometer with 0.2 m/s^2 white noise and 0.3 m/s^2 bias (the bias is removed; the
    noise integrates twice to a random walk of about 3 mm in z_1 over 1.5 s)."""
    tr = synthetic_trace(kang, duration=1.5, noise=Noise(accel=0.2, accel_bias=0.3), seed=2)
    truth = tr.truth
    n = round(0.05 * tr.time.size)
    ref = impact_energy_eq39(
        230.0, 15.0, 3.0, truth["displacement_sprung"][-n:].mean(), truth["stroke"][-n:].mean()
    )
    value, how = impact_energy(tr)
    assert value == pytest.approx(ref, rel=1e-2)
    assert "accel_sprung" in how
    tr.displacement_sprung = truth["displacement_sprung"]
    value, how = impact_energy(tr)
    assert value == pytest.approx(ref, rel=1e-12) and "sprung displacement" in how
    tr.sink_speed = None
    assert impact_energy(tr) == (
        None,
        "not computed: sink_speed not given (sidecar [meta] or options)",
    )


def test_paper_table_layout_and_user_window(kang):
    trs = [
        synthetic_trace(kang, StrokeHistory(v), current=i, noise=Noise(2e-4, 1e4, 2.0), seed=k)
        for k, (v, i) in enumerate([(1.6, 0.0), (2.4, 1.0)])
    ]
    cs = [compare(kang, t, windows=["fast:1.5:"], name=f"t{k}") for k, t in enumerate(trs)]
    assert "fast" in cs[0].errors and cs[0].errors["fast"]["total"].n > 0
    t3 = paper_table(cs, "current")
    assert list(t3.columns)[:3] == [
        "Test",
        "Input current [A]",
        "Dissipated energy, experiment [J]",
    ]
    assert t3["Input current [A]"].tolist() == [0.0, 1.0]
    assert len(t3.columns) == 11
    md = markdown_table(t3)
    assert md.count("\n") == 4 and "RMS relative error, dP_maj [%]" in md
    t2 = paper_table(cs[:1])
    row = t2.iloc[0]
    e = cs[0].dissipated_energy["whole_event"]
    assert row["Relative error, dP_maj [%]"] == pytest.approx(
        100 * abs(e["major"] - e["measured"]) / e["measured"]
    )
    assert row["RMS error, dP_total [kPa]"] == pytest.approx(
        cs[0].errors["compression"]["total"].rms_error / 1e3
    )
    with pytest.raises(InputError, match="distinct"):
        compare(kang, trs[0], windows=["rebound::-0.5"])


def test_paper_reference_tables_reproduce_the_papers_relative_errors():
    """The paper's Table 2/3 relative errors follow from its energies: |model - exp| / exp
    (to 0.3 %: the paper's energies are rounded to four digits, e.g. 4.736 % for its 4.748 %)."""
    from mrshock.analysis.report import paper_reference_table

    t2 = paper_reference_table("impact_energy")
    np.testing.assert_allclose(t2["Relative error, dP_total [%]"], [4.748, 8.781, 14.18], rtol=3e-3)
    np.testing.assert_allclose(t2["Relative error, dP_maj [%]"], [27.46, 44.92, 53.61], rtol=3e-3)
    t3 = paper_reference_table("current")
    np.testing.assert_allclose(
        t3["Relative error, dP_maj [%]"], [53.61, 45.01, 41.10, 40.75], rtol=3e-3
    )


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(0.1, 10.0), min_size=3, max_size=30),
    st.floats(-5.0, 5.0),
    st.floats(0.2, 5.0),
)
def test_window_error_properties(meas, offset, scale):
    """RMS error is zero for a perfect model, scales with the data and equals |offset| for a
    constant offset; the relative error does not change when both are scaled."""
    meas = np.asarray(meas)
    mask = np.ones(meas.size, bool)
    assert window_error(meas, meas, mask).rms_error == 0.0
    e = window_error(meas + offset, meas, mask)
    assert e.rms_error == pytest.approx(abs(offset), abs=1e-12)
    model = meas * (1 + 0.1 * np.sin(np.arange(meas.size)))
    a, b = window_error(model, meas, mask), window_error(scale * model, scale * meas, mask)
    assert b.rms_error == pytest.approx(scale * a.rms_error, rel=1e-9, abs=1e-12)
    assert b.rms_relative_error == pytest.approx(a.rms_relative_error, rel=1e-9, abs=1e-12)


def test_slow_drop_test_is_compared_in_user_windows(kang):
    """A test that never reaches 0.1 m/s: the paper's windows are empty (n/a), the phases are
    counted from half the peak speed (said in the notes) and a user window holds the samples."""
    from mrshock.analysis import compare
    from mrshock.analysis.synthetic import StrokeHistory, synthetic_trace

    tr = synthetic_trace(kang, StrokeHistory(0.06), duration=0.6)
    c = compare(kang, tr, velocity=tr.stroke_velocity, windows=["slow:0.005:"])
    assert c.errors["compression"]["total"].n == 0
    assert c.errors["slow"]["total"].n > 100
    assert c.errors["slow"]["total"].rms_error < 1e-6 * c.max_pressure_drop
    assert "phases counted from" in c.notes[0]
