"""The units read without pint (units.COMMON_UNITS) give pint's numbers to the last bit, both ways,
and anything else still goes through pint with its checks."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrshock.errors import UnitError
from mrshock.units import (
    COMMON_UNITS,
    KELVIN_OFFSETS,
    SI_UNITS,
    format_quantity,
    format_temperature,
    parse_quantity,
    parse_temperature,
    registry,
)

DIMENSION_OF = {si: dim for dim, si in reversed(list(SI_UNITS.items()))}
NUMBERS = st.floats(1e-6, 1e6, allow_nan=False) | st.sampled_from([0.0, 1.0, 2.45, 0.1, 166.3])


@pytest.mark.parametrize("unit", sorted(COMMON_UNITS))
def test_si_value_of_each_common_unit_is_pints(unit):
    si, scale = COMMON_UNITS[unit]
    assert registry().Quantity(1.0, unit).to(si).magnitude == scale


@settings(max_examples=300, deadline=None)
@given(NUMBERS, st.sampled_from(sorted(COMMON_UNITS)), st.booleans())
def test_parse_and_format_equal_pint(x, unit, negative):
    x = -x if negative else x
    si, _ = COMMON_UNITS[unit]
    dimension = DIMENSION_OF[si]
    ureg = registry()
    text = f"{x!r} {unit}"
    assert parse_quantity(text, dimension, "f") == ureg.Quantity(text).to(si).magnitude
    # what the fast path writes reads back through pint as through the fast path, to x itself
    # (or within an ulp where no decimal in the unit reads back exactly: format_quantity)
    out = format_quantity(x, unit, dimension)
    back = ureg.Quantity(out).to(si).magnitude
    assert parse_quantity(out, dimension, "f") == back
    assert math.isclose(back, x, rel_tol=2.3e-16, abs_tol=0.0)


def test_other_forms_and_errors_still_go_through_pint():
    assert parse_quantity("2.45mm", "length", "f") == parse_quantity("2.45 mm", "length", "f")
    assert parse_quantity("1 inch", "length", "f") == pytest.approx(0.0254, rel=1e-15)
    with pytest.raises(UnitError, match="a unit of length"):
        parse_quantity("3 Pa", "length", "geometry.orifice_gap")
    with pytest.raises(UnitError, match="geometry.orifice_gap"):
        parse_quantity("3 parsecs-ish", "length", "geometry.orifice_gap")
    with pytest.raises(UnitError, match="finite"):
        parse_quantity("1e999 mm", "length", "f")


@settings(max_examples=200, deadline=None)
@given(st.floats(-273.0, 1e4, allow_nan=False), st.sampled_from(sorted(KELVIN_OFFSETS)))
def test_temperatures_read_without_pint_equal_pint(x, unit):
    """Kelvin and Celsius are read and written without pint, to pint's numbers exactly."""
    if unit == "K":
        x = abs(x) + 1e-3
    expected = registry().Quantity(x, unit).to("K").magnitude
    assert parse_temperature(f"{x!r} {unit}", "f") == expected
    kelvin = expected
    assert (
        format_temperature(kelvin, unit)
        == f"{registry().Quantity(kelvin, 'K').to(unit).m:.12g} {unit}"
    )
    with pytest.raises(UnitError, match="absolute temperature"):
        parse_temperature(f"warm {unit}", "f")
