"""Stroke-velocity estimation: exactness on polynomials, error and lag on synthetic drop traces.

Noise stated: stroke 0.2 mm, accelerometers 2 m/s^2 (about 0.2 g) white with a 0.3 m/s^2 bias of
opposite sign on the two masses, at 5 kHz; the true velocity is the analytic one.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrshock.analysis import estimate_velocity, estimation_error, fused_velocity, savgol_velocity
from mrshock.analysis.synthetic import Noise, StrokeHistory, synthetic_trace
from mrshock.errors import InputError

NOISE = Noise(stroke=2e-4, pressure=1e4, accel=2.0, accel_bias=0.3)


@pytest.fixture(scope="module")
def noisy(kang):
    return synthetic_trace(kang, StrokeHistory(2.4), noise=NOISE, seed=3)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-5.0, 5.0), min_size=4, max_size=4))
def test_savgol_is_exact_for_cubics(coef):
    """A cubic local fit differentiates a cubic exactly, including at the ends (mode="interp")."""
    t = np.arange(200) / 1000.0
    s = np.polynomial.polynomial.polyval(t, coef)
    v = np.polynomial.polynomial.polyval(t, np.polynomial.polynomial.polyder(coef))
    np.testing.assert_allclose(savgol_velocity(t, s, window=0.02), v, atol=1e-9)


def test_fusion_is_exact_without_noise_and_removes_accelerometer_bias(kang):
    tr = synthetic_trace(kang, noise=Noise(accel_bias=0.5))
    v = fused_velocity(tr.time, tr.stroke, tr.accel_sprung, tr.accel_unsprung)
    rms, lag = estimation_error(tr.time, v, tr.stroke_velocity)
    assert rms < 1e-3  # 1 m/s^2 of relative bias would drift 1 m/s over the 1 s trace
    assert abs(lag) < 2e-5


def test_error_and_lag_on_noisy_trace_fusion_is_better(noisy):
    """Measured: Savitzky-Golay (10 ms, cubic) about 23 mm/s RMS, fusion (20 Hz) about 2 mm/s,
    both without lag (zero-phase); the fusion is the default when accelerations are present."""
    t, truth = noisy.time, noisy.stroke_velocity
    rms_sg, lag_sg = estimation_error(t, savgol_velocity(t, noisy.stroke), truth)
    rms_fu, lag_fu = estimation_error(t, estimate_velocity(noisy), truth)
    assert rms_fu < 0.004 < 0.015 < rms_sg < 0.04
    assert rms_fu < 0.2 * rms_sg
    assert abs(lag_sg) < 2e-5 and abs(lag_fu) < 5e-5  # 0.1 and 0.25 sample at 5 kHz
    peak = np.argmax(truth)
    assert estimate_velocity(noisy)[peak] == pytest.approx(truth[peak], abs=0.01)


def test_lag_measurement_detects_a_delay(noisy):
    """estimation_error finds a known shift of 7 samples (1.4 ms) to a tenth of a sample."""
    t, v = noisy.time, noisy.stroke_velocity
    delayed = np.r_[np.full(7, v[0]), v[:-7]]
    _, lag = estimation_error(t, delayed, v)
    assert lag == pytest.approx(7 / 5000.0, abs=2e-5)


def test_auto_falls_back_to_savgol_without_accelerometers(noisy):
    import dataclasses

    bare = dataclasses.replace(noisy, accel_sprung=None, accel_unsprung=None)
    np.testing.assert_allclose(estimate_velocity(bare), savgol_velocity(bare.time, bare.stroke))
    with pytest.raises(InputError, match="accel_sprung and accel_unsprung"):
        estimate_velocity(bare, "fusion")
    with pytest.raises(InputError, match="velocity method"):
        estimate_velocity(bare, "magic")


def test_non_uniform_sampling_and_bad_parameters(noisy):
    t = noisy.time.copy()
    t[500:] += 1e-4
    with pytest.raises(InputError, match="row 500.*uniform sampling"):
        savgol_velocity(t, noisy.stroke)
    with pytest.raises(InputError, match="crossover"):
        fused_velocity(
            noisy.time, noisy.stroke, noisy.accel_sprung, noisy.accel_unsprung, crossover=5000.0
        )
    with pytest.raises(InputError, match="polyorder"):
        savgol_velocity(noisy.time, noisy.stroke, window=2e-4)
    for order in (0, -1, 1.5, True):  # order 0 gave zero velocity everywhere, silently
        with pytest.raises(InputError, match="savgol order"):
            savgol_velocity(noisy.time, noisy.stroke, order=order)


def test_a_window_longer_than_the_trace_gives_its_span(noisy):
    """Time written in s under a "[ms]" header makes a 1 s drop 1 ms long; the fusion's 5 ms
    stroke window then exceeds the trace, and the message named only sample counts."""
    t = (noisy.time - noisy.time[0]) * 1e-3  # the unit slip
    span = f"{t[-1]:.4g}".replace(".", r"\.")
    with pytest.raises(InputError, match=rf"samples over {span} s: is the time column's unit"):
        savgol_velocity(t, noisy.stroke, window=5 * t[-1])


def test_error_and_lag_on_a_simulated_drop(kang):
    """A simulated drop (1538 J, 0 A) measured by the simulator's default sensors at 2.5 kHz:
    measured about 22 mm/s (Savitzky-Golay) and 2.3 mm/s (fusion) RMS, no lag."""
    import dataclasses

    from mrshock.droptest import SensorSet, measure, simulate_drop

    run = simulate_drop(kang, "kang2021", impact_energy=1538.0, duration=1.0)
    trace = measure(run, dataclasses.replace(SensorSet(), sample_rate=2500.0), seed=2)
    truth = run.to_trace()
    v = np.interp(trace.time, truth.time, truth.stroke_velocity)
    rms_sg, lag_sg = estimation_error(trace.time, savgol_velocity(trace.time, trace.stroke), v)
    rms_fu, lag_fu = estimation_error(trace.time, estimate_velocity(trace), v)
    assert rms_fu < 0.004 and rms_sg > 3 * rms_fu
    assert abs(lag_fu) < 4e-5 and abs(lag_sg) < 4e-5  # a tenth of a sample at 2.5 kHz


def test_damper_window_is_chosen_from_the_signal_and_exact_for_a_sine():
    """A damper test's default window is 1/25 of its motion period; on a 0.5 Hz sine at 200 Hz
    (16 samples) the derivative is within 1e-3 of the exact one; windows in samples or seconds
    parse as given."""
    from mrshock.analysis.velocity import SAVGOL_PERIOD_FRACTION, auto_window, parse_window
    from mrshock.trace import Trace

    t = np.arange(0, 8.0, 1 / 200.0)
    w = 2 * np.pi * 0.5
    tr = Trace(time=t, stroke=0.02 * np.sin(w * t), force=np.cos(w * t))
    assert auto_window(tr) == pytest.approx(SAVGOL_PERIOD_FRACTION * 2.0, rel=1e-3)
    v = estimate_velocity(tr)
    assert np.max(np.abs(v - 0.02 * w * np.cos(w * t))) < 1e-3 * 0.02 * w
    assert parse_window("21 samples") == {"samples": 21}
    assert parse_window("21") == {"samples": 21}
    assert parse_window("20 ms") == {"window": pytest.approx(0.02)}
    assert parse_window("auto") == {}
    with pytest.raises(InputError, match="odd number"):
        savgol_velocity(t, tr.stroke, samples=20)
