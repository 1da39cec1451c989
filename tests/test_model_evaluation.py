"""A model evaluation on a new design (a fit's parameter step) computes only what it uses, and the
kept values are the ones computed afresh: the valve's constants per loss model on first use, Eq 12's
f*Re per radius ratio; and the fitted model is per point, so that a bootstrap refit evaluates each
distinct sample once."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import designs
from mrshock import hydraulics, valve
from mrshock.errors import InputError
from mrshock.hydraulics import (
    friction_factor_reynolds,
    friction_factor_reynolds_eq12,
    valve_constants,
)
from mrshock.identification import pressure_model

pytestmark = pytest.mark.filterwarnings("ignore::mrshock.errors.ModelRangeWarning")
V = np.linspace(-2.0, 2.5, 41)


@pytest.mark.parametrize("losses", ["major", "total"])
def test_valve_computes_only_the_loss_model_used(kang, losses):
    d = kang.updated({"fluid.plastic_viscosity": 0.31})  # a new design: nothing computed yet
    valve.pressure_drop(d, V, 0.0, losses)
    kept = valve._valve(d)
    assert set(kept.constants) == set(kept.arrays) == {losses}
    assert kept.constants[losses] == valve_constants(d, losses)
    assert np.array_equal(kept.arrays[losses], np.array(valve_constants(d, losses)))
    other = ({"major", "total"} - {losses}).pop()
    valve.pressure_drop(d, 0.4, 0.0, other)
    assert set(kept.constants) == {"major", "total"}


def test_unknown_loss_model_is_named_on_a_new_design(kang):
    d = kang.updated({"fluid.plastic_viscosity": 0.32})
    with pytest.raises(InputError, match="losses"):
        valve.pressure_drop(d, V, 0.0, "minor")
    assert valve._valve(d).constants == {}


@settings(max_examples=40, deadline=None)
@given(designs(), st.sampled_from(["total", "major"]), st.floats(0.05, 2.0))
def test_kept_values_are_the_fresh_ones(base, losses, mu):
    """Values through the kept f*Re and constants equal, bit for bit, those of a process that
    computed nothing before (caches emptied); f*Re is Eq 12's at the design's radius ratio, and
    follows the geometry, not the viscosity."""
    d = base.updated({"fluid.plastic_viscosity": mu})
    kept = valve.pressure_drop(d, V, 0.0, losses)
    assert friction_factor_reynolds(d) == friction_factor_reynolds_eq12(d.geometry.radius_ratio)
    hydraulics._eq12_at.cache_clear()
    fresh = base.updated({"fluid.plastic_viscosity": mu})  # a new object: new valve, constants
    assert fresh is not d
    assert np.array_equal(valve.pressure_drop(fresh, V, 0.0, losses), kept)
    wider = d.updated({"geometry.orifice_gap": d.geometry.orifice_gap * 1.01})
    assert friction_factor_reynolds(wider) == friction_factor_reynolds_eq12(
        wider.geometry.radius_ratio
    )
    assert friction_factor_reynolds(wider) != friction_factor_reynolds(d)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=60),
    st.integers(0, 2**32 - 1),
    st.floats(0.1, 1.0),
    st.floats(50.0, 500.0),
)
def test_the_model_is_per_point(kang, speeds, seed, mu, tau0):
    """What lets a bootstrap refit run the model once per distinct sample: the fitted model's
    value at a sample does not depend on which other samples are in the call (bit for bit)."""
    v = np.asarray(speeds)
    rows = np.random.default_rng(seed).integers(0, v.size, 2 * v.size)  # repeats, any order
    x = np.array([mu, tau0])
    whole = pressure_model(kang, ("mu", "tau0"), v, np.zeros(v.size))(x)
    once, back = np.unique(rows, return_inverse=True)
    part = pressure_model(kang, ("mu", "tau0"), v[once], np.zeros(once.size))(x)
    assert np.array_equal(part[back], whole[rows])
